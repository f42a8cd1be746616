//! Seeds aggregated with polars: one row per (experiment, group, task,
//! algorithm, regulariser, λ_T) with the mean and standard deviation of each
//! metric over seeds. The standard deviation is the population one (ddof 0,
//! numpy's default, which RL papers' "mean ± std" usually is); the paper does
//! not say which it used.
use std::collections::HashMap;

use polars::prelude::*;

use envs::TaskId;

use crate::agents::AlgorithmKind;
use crate::config::{Metric, RunSpec};
use crate::regularisers::RegulariserKind;
use crate::results::RunResult;

/// A cell key: which runs were aggregated.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Key {
    /// Experiment.
    pub experiment: String,
    /// Group.
    pub group: String,
    /// Task.
    pub task: TaskId,
    /// Algorithm.
    pub algorithm: AlgorithmKind,
    /// Regulariser.
    pub regulariser: RegulariserKind,
    /// λ_T.
    pub lambda_t: LambdaT,
}

impl Key {
    /// The cell `spec`'s run belongs to.
    pub fn of(spec: &RunSpec) -> Self {
        Self {
            experiment: spec.experiment.clone(),
            group: spec.group.clone(),
            task: spec.task,
            algorithm: spec.algorithm.kind(),
            regulariser: spec.regulariser.kind(),
            lambda_t: LambdaT::of(spec.regulariser.lambda_t()),
        }
    }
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

/// The per-run metrics as a polars frame, each run's cell as its index in `cells`.
pub fn runs_frame(results: &[RunResult], cells: &[Key]) -> PolarsResult<DataFrame> {
    let index: HashMap<&Key, u32> = cells.iter().enumerate().map(|(i, k)| (k, i as u32)).collect();
    let keys: Vec<Key> = results.iter().map(|r| Key::of(&r.spec)).collect();
    let x = |f: &dyn Fn(&RunResult) -> f64| results.iter().map(f).collect::<Vec<f64>>();
    df!(
        "cell" => keys.iter().map(|k| index.get(k).copied()).collect::<Vec<Option<u32>>>(),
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
    let mut cells: Vec<Key> = results.iter().map(|r| Key::of(&r.spec)).collect();
    cells.sort();
    cells.dedup();
    let metrics = ["score", "fluctuation", "smoothness", "score_on_fresh_seeds", "final_score"];
    let mut aggs = Vec::new();
    for m in metrics {
        aggs.push(col(m).mean().alias(format!("{m}_mean")));
        aggs.push(col(m).std(0).alias(format!("{m}_std")));
        aggs.push(col(m).count().alias(format!("{m}_n")));
    }
    aggs.push(col("seed").count().alias("n"));
    let out = runs_frame(results, &cells)?.lazy().group_by([col("cell")]).agg(aggs).collect()?;

    let num = |name: &str| -> PolarsResult<Vec<f64>> { Ok(out.column(name)?.cast(&DataType::Float64)?.f64()?.iter().map(|v| v.unwrap_or(0.0)).collect()) };
    let cell_of: Vec<Option<u32>> = out.column("cell")?.u32()?.iter().collect();
    let stat = |m: &str| -> PolarsResult<Vec<Stat>> {
        let (mean, std, n) = (num(&format!("{m}_mean"))?, num(&format!("{m}_std"))?, num(&format!("{m}_n"))?);
        Ok(mean.iter().zip(&std).zip(&n).map(|((&mean, &std), &n)| Stat { mean, std, n: n as u32 }).collect())
    };
    let (score, fluct, smooth, fresh, last) = (stat("score")?, stat("fluctuation")?, stat("smoothness")?, stat("score_on_fresh_seeds")?, stat("final_score")?);
    let mut map = HashMap::new();
    for (i, cell) in cell_of.iter().enumerate() {
        let Some(key) = cell.and_then(|c| cells.get(c as usize)) else { continue };
        map.insert(
            key.clone(),
            Aggregate { score: score[i], fluctuation: fluct[i], smoothness: smooth[i], score_on_fresh_seeds: fresh[i], final_score: last[i] },
        );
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
    /// Per seed, whether the actor's `tanh` head was saturated in the
    /// updates before its best evaluation ([`collapse::head_saturated`]);
    /// `None` where the result predates the diagnostic or has no actor steps.
    pub saturated: Vec<Option<bool>>,
}

/// The per-seed values of every key (what the intervals resample).
pub fn samples(results: &[RunResult]) -> HashMap<Key, Samples> {
    let mut sorted: Vec<&RunResult> = results.iter().collect();
    sorted.sort_by_key(|r| r.spec.seed);
    let mut map: HashMap<Key, Samples> = HashMap::new();
    for r in sorted {
        let s = map.entry(Key::of(&r.spec)).or_default();
        s.seeds.push(r.spec.seed);
        s.score.push(r.best.return_mean);
        s.fluctuation.push(r.best.fluctuation);
        s.smoothness.push(r.best.smoothness);
        s.score_on_fresh_seeds.extend(r.best_on_fresh_seeds.as_ref().map(|p| p.return_mean));
        s.final_score.extend(r.curve.last().map(|p| p.return_mean));
        s.saturated.push(super::collapse::head_saturated(r));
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
