//! Seeds aggregated with polars: one row per (experiment, group, task,
//! algorithm, regulariser, λ_T) with the mean and standard deviation of each
//! metric over seeds. The standard deviation is the population one (ddof 0,
//! numpy's default, which RL papers' "mean ± std" usually is); the paper does
//! not say which it used.
use std::collections::HashMap;

use polars::prelude::*;

use crate::config::Metric;
use crate::results::RunResult;

/// A cell key: which runs were aggregated.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Key {
    /// Experiment.
    pub experiment: String,
    /// Group.
    pub group: String,
    /// Task name.
    pub task: String,
    /// Algorithm name.
    pub algorithm: String,
    /// Regulariser name.
    pub regulariser: String,
    /// λ_T.
    pub lambda_t: LambdaT,
}

/// A cell's λ_T (`None`: its regulariser has none), hashable and ordered by
/// value: λ_T is never negative, and a non-negative `f64`'s bits order as it does.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct LambdaT(Option<u64>);

impl LambdaT {
    /// The key of `λ_T`.
    pub fn of(lambda_t: Option<f64>) -> Self {
        Self(lambda_t.map(f64::to_bits))
    }

    /// Its value.
    pub fn value(self) -> Option<f64> {
        self.0.map(f64::from_bits)
    }
}

impl std::fmt::Display for LambdaT {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.value() {
            Some(v) => write!(f, "{v}"),
            None => write!(f, "-"),
        }
    }
}

/// Mean and spread of one metric over seeds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stat {
    /// Mean over seeds.
    pub mean: f64,
    /// Population standard deviation over seeds.
    pub std: f64,
    /// Number of seeds.
    pub n: u32,
}

/// Aggregated metrics of one key.
#[derive(Debug, Clone, PartialEq)]
pub struct Aggregate {
    /// Best-evaluation return.
    pub score: Stat,
    /// Action fluctuation.
    pub fluctuation: Stat,
    /// Frequency-weighted smoothness `Sm`.
    pub smoothness: Stat,
    /// The best policy's return on fresh episodes (runs that recorded it).
    pub score_on_fresh_seeds: Stat,
    /// The last evaluation's return.
    pub final_score: Stat,
}

/// The per-run metrics as a polars frame.
pub fn runs_frame(results: &[RunResult]) -> PolarsResult<DataFrame> {
    let s = |f: &dyn Fn(&RunResult) -> String| results.iter().map(f).collect::<Vec<String>>();
    let x = |f: &dyn Fn(&RunResult) -> f64| results.iter().map(f).collect::<Vec<f64>>();
    df!(
        "experiment" => s(&|r| r.spec.experiment.clone()),
        "group" => s(&|r| r.spec.group.clone()),
        "task" => s(&|r| r.spec.task.name().to_owned()),
        "algorithm" => s(&|r| r.spec.algorithm.kind().name().to_owned()),
        "regulariser" => s(&|r| r.spec.regulariser.kind().name().to_owned()),
        "lambda_t" => results.iter().map(|r| r.spec.regulariser.lambda_t().map(f64::to_bits)).collect::<Vec<Option<u64>>>(),
        "seed" => results.iter().map(|r| r.spec.seed).collect::<Vec<u64>>(),
        "score" => x(&|r| r.best.return_mean),
        "fluctuation" => x(&|r| r.best.fluctuation),
        "smoothness" => x(&|r| r.best.smoothness),
        "score_on_fresh_seeds" => results.iter().map(|r| r.best_on_fresh_seeds.as_ref().map(|p| p.return_mean)).collect::<Vec<Option<f64>>>(),
        "final_score" => results.iter().map(|r| r.curve.last().map(|p| p.return_mean)).collect::<Vec<Option<f64>>>(),
    )
}

/// Mean ± std over seeds of every key.
pub fn aggregate(results: &[RunResult]) -> PolarsResult<HashMap<Key, Aggregate>> {
    let keys = ["experiment", "group", "task", "algorithm", "regulariser", "lambda_t"];
    let metrics = ["score", "fluctuation", "smoothness", "score_on_fresh_seeds", "final_score"];
    let mut aggs = Vec::new();
    for m in metrics {
        aggs.push(col(m).mean().alias(format!("{m}_mean")));
        aggs.push(col(m).std(0).alias(format!("{m}_std")));
        aggs.push(col(m).count().alias(format!("{m}_n")));
    }
    aggs.push(col("seed").count().alias("n"));
    let out = runs_frame(results)?.lazy().group_by(keys.map(col)).agg(aggs).collect()?;

    let text = |name: &str| -> PolarsResult<Vec<String>> { Ok(out.column(name)?.str()?.iter().map(|v| v.unwrap_or_default().to_owned()).collect()) };
    let num = |name: &str| -> PolarsResult<Vec<f64>> { Ok(out.column(name)?.cast(&DataType::Float64)?.f64()?.iter().map(|v| v.unwrap_or(0.0)).collect()) };
    let cols: Vec<Vec<String>> = keys[..5].iter().map(|k| text(k)).collect::<PolarsResult<_>>()?;
    let lambdas: Vec<LambdaT> = out.column("lambda_t")?.u64()?.iter().map(LambdaT).collect();
    let stat = |m: &str| -> PolarsResult<Vec<Stat>> {
        let (mean, std, n) = (num(&format!("{m}_mean"))?, num(&format!("{m}_std"))?, num(&format!("{m}_n"))?);
        Ok(mean.iter().zip(&std).zip(&n).map(|((&mean, &std), &n)| Stat { mean, std, n: n as u32 }).collect())
    };
    let (score, fluct, smooth, fresh, last) = (stat("score")?, stat("fluctuation")?, stat("smoothness")?, stat("score_on_fresh_seeds")?, stat("final_score")?);
    let mut map = HashMap::new();
    for i in 0..out.height() {
        let key = Key {
            experiment: cols[0][i].clone(),
            group: cols[1][i].clone(),
            task: cols[2][i].clone(),
            algorithm: cols[3][i].clone(),
            regulariser: cols[4][i].clone(),
            lambda_t: lambdas[i],
        };
        map.insert(key, Aggregate { score: score[i], fluctuation: fluct[i], smoothness: smooth[i], score_on_fresh_seeds: fresh[i], final_score: last[i] });
    }
    Ok(map)
}

/// The per-seed values of one key, in seed order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Samples {
    /// Seeds.
    pub seeds: Vec<u64>,
    /// Best-evaluation returns.
    pub score: Vec<f64>,
    /// Action fluctuations.
    pub fluctuation: Vec<f64>,
    /// `Sm`.
    pub smoothness: Vec<f64>,
    /// The best policy's return on fresh episodes, of the runs that recorded it.
    pub score_on_fresh_seeds: Vec<f64>,
    /// The last evaluation's return.
    pub final_score: Vec<f64>,
}

/// The per-seed values of every key (what the intervals resample).
pub fn samples(results: &[RunResult]) -> HashMap<Key, Samples> {
    let mut sorted: Vec<&RunResult> = results.iter().collect();
    sorted.sort_by_key(|r| r.spec.seed);
    let mut map: HashMap<Key, Samples> = HashMap::new();
    for r in sorted {
        let key = Key {
            experiment: r.spec.experiment.clone(),
            group: r.spec.group.clone(),
            task: r.spec.task.name().to_owned(),
            algorithm: r.spec.algorithm.kind().name().to_owned(),
            regulariser: r.spec.regulariser.kind().name().to_owned(),
            lambda_t: LambdaT::of(r.spec.regulariser.lambda_t()),
        };
        let s = map.entry(key).or_default();
        s.seeds.push(r.spec.seed);
        s.score.push(r.best.return_mean);
        s.fluctuation.push(r.best.fluctuation);
        s.smoothness.push(r.best.smoothness);
        s.score_on_fresh_seeds.extend(r.best_on_fresh_seeds.as_ref().map(|p| p.return_mean));
        s.final_score.extend(r.curve.last().map(|p| p.return_mean));
    }
    map
}

/// The per-seed values of metric `m`.
pub fn values_of(s: &Samples, m: Metric) -> &[f64] {
    match m {
        Metric::Score => &s.score,
        Metric::Fluctuation => &s.fluctuation,
        Metric::Smoothness => &s.smoothness,
        Metric::ScoreOnFreshSeeds => &s.score_on_fresh_seeds,
        Metric::FinalScore => &s.final_score,
    }
}
