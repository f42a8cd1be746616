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

/// The metrics of a run that cells aggregate, by the names of the frame's `metric` column.
const METRICS: [(Metric, &str); 5] = [
    (Metric::Score, "score"),
    (Metric::Fluctuation, "fluctuation"),
    (Metric::Smoothness, "smoothness"),
    (Metric::ScoreOnFreshSeeds, "score_on_fresh_seeds"),
    (Metric::FinalScore, "final_score"),
];

/// The `metric` value of the saturation flag: 1 saturated, 0 not, null where
/// the run cannot say. It takes part in no statistic, only in [`Samples`].
const SATURATED: &str = "saturated";

/// The per-run values as a long polars frame: a cell's typed key columns
/// (`experiment`, `group`, `task`, `algorithm`, `regulariser`, `lambda_t`),
/// `seed`, then one row per `metric` with its `value` (null where the run
/// did not record it).
pub fn runs_frame(results: &[RunResult]) -> PolarsResult<DataFrame> {
    let per_run = |r: &RunResult| -> [(&'static str, Option<f64>); 6] {
        let value = |m: Metric| match m {
            Metric::Score => Some(r.best.return_mean),
            Metric::Fluctuation => Some(r.best.fluctuation),
            Metric::Smoothness => Some(r.best.smoothness),
            Metric::ScoreOnFreshSeeds => r.best_on_fresh_seeds.as_ref().map(|p| p.return_mean),
            Metric::FinalScore => r.curve.last().map(|p| p.return_mean),
        };
        let [a, b, c, d, e] = METRICS.map(|(m, name)| (name, value(m)));
        [a, b, c, d, e, (SATURATED, super::collapse::head_saturated(r).map(|s| if s { 1.0 } else { 0.0 }))]
    };
    let rows: Vec<(&RunResult, &'static str, Option<f64>)> = results.iter().flat_map(|r| per_run(r).map(|(m, v)| (r, m, v))).collect();
    let spec = |f: &dyn Fn(&RunSpec) -> &str| rows.iter().map(|(r, ..)| f(&r.spec).to_string()).collect::<Vec<String>>();
    df!(
        "experiment" => spec(&|s| &s.experiment),
        "group" => spec(&|s| &s.group),
        "task" => spec(&|s| s.task.name()),
        "algorithm" => spec(&|s| s.algorithm.kind().name()),
        "regulariser" => spec(&|s| s.regulariser.kind().name()),
        "lambda_t" => rows.iter().map(|(r, ..)| r.spec.regulariser.lambda_t()).collect::<Vec<Option<f64>>>(),
        "seed" => rows.iter().map(|(r, ..)| r.spec.seed).collect::<Vec<u64>>(),
        "metric" => rows.iter().map(|(_, m, _)| *m).collect::<Vec<&str>>(),
        "value" => rows.iter().map(|(.., v)| *v).collect::<Vec<Option<f64>>>(),
    )
}

/// The columns that name a cell, in [`Key`]'s order.
const KEY_COLUMNS: [&str; 6] = ["experiment", "group", "task", "algorithm", "regulariser", "lambda_t"];

/// Every cell's aggregates and per-seed values, from one group-by of
/// [`runs_frame`] over the key columns and `metric`: the mean, the
/// population standard deviation and the count of the non-null values, and
/// the values and seeds in seed order.
pub fn cells(results: &[RunResult]) -> anyhow::Result<(HashMap<Key, Aggregate>, HashMap<Key, Samples>)> {
    let by: Vec<Expr> = KEY_COLUMNS.iter().chain(&["metric"]).map(|c| col(*c)).collect();
    let out = runs_frame(results)?
        .lazy()
        .group_by(by)
        .agg([
            col("value").mean().alias("mean"),
            col("value").std(0).alias("std"),
            col("value").count().alias("n"),
            col("value").sort_by([col("seed")], SortMultipleOptions::default()).alias("values"),
            col("seed").sort(SortOptions::default()).alias("seeds"),
        ])
        .collect()?;
    let text = |name: &str| -> PolarsResult<Vec<String>> { Ok(out.column(name)?.str()?.iter().map(|v| v.unwrap_or_default().to_string()).collect()) };
    let (experiment, group, task, algorithm, regulariser, metric) =
        (text("experiment")?, text("group")?, text("task")?, text("algorithm")?, text("regulariser")?, text("metric")?);
    let lambda_t: Vec<Option<f64>> = out.column("lambda_t")?.f64()?.iter().collect();
    let mean: Vec<Option<f64>> = out.column("mean")?.f64()?.iter().collect();
    let std: Vec<Option<f64>> = out.column("std")?.f64()?.iter().collect();
    let n: Vec<Option<u32>> = out.column("n")?.cast(&DataType::UInt32)?.u32()?.iter().collect();
    let list_of = |name: &str| -> PolarsResult<Vec<Vec<Option<f64>>>> {
        out.column(name)?
            .list()?
            .series_iter()
            .map(|l| match l {
                Some(s) => Ok(s.cast(&DataType::Float64)?.f64()?.iter().collect()),
                None => Ok(Vec::new()),
            })
            .collect()
    };
    let (values, seeds) = (list_of("values")?, list_of("seeds")?);

    let (mut aggregates, mut samples): (HashMap<Key, Aggregate>, HashMap<Key, Samples>) = (HashMap::new(), HashMap::new());
    for i in 0..out.height() {
        let key = Key {
            experiment: experiment[i].clone(),
            group: group[i].clone(),
            task: by_name(&task[i], &TaskId::ALL, TaskId::name)?,
            algorithm: by_name(&algorithm[i], &AlgorithmKind::ALL, AlgorithmKind::name)?,
            regulariser: by_name(&regulariser[i], RegulariserKind::ALL, RegulariserKind::name)?,
            lambda_t: LambdaT::of(lambda_t[i]),
        };
        let present: Vec<f64> = values[i].iter().flatten().copied().collect();
        let s = samples.entry(key.clone()).or_default();
        if s.seeds.is_empty() {
            s.seeds = seeds[i].iter().flatten().map(|&x| x as u64).collect();
        }
        let stat = Stat { mean: mean[i].unwrap_or(0.0), std: std[i].unwrap_or(0.0), n: n[i].unwrap_or(0) };
        let a = aggregates.entry(key).or_insert(Aggregate { score: stat, fluctuation: stat, smoothness: stat, score_on_fresh_seeds: stat, final_score: stat });
        if metric[i] == SATURATED {
            s.saturated = values[i].iter().map(|v| v.map(|x| x != 0.0)).collect();
            continue;
        }
        let m = METRICS.iter().find(|(_, name)| *name == metric[i]).map(|(m, _)| *m).expect("a metric of runs_frame");
        *values_of_mut(s, m) = present;
        *stat_of_mut(a, m) = stat;
    }
    Ok((aggregates, samples))
}

/// The variant of `all` whose name is `name` (a name this module wrote).
fn by_name<T: Copy>(name: &str, all: &[T], name_of: fn(T) -> &'static str) -> anyhow::Result<T> {
    all.iter().copied().find(|&t| name_of(t) == name).ok_or_else(|| anyhow::anyhow!("no variant named `{name}`"))
}

/// The aggregate of metric `m`.
fn stat_of_mut(a: &mut Aggregate, m: Metric) -> &mut Stat {
    match m {
        Metric::Score => &mut a.score,
        Metric::Fluctuation => &mut a.fluctuation,
        Metric::Smoothness => &mut a.smoothness,
        Metric::ScoreOnFreshSeeds => &mut a.score_on_fresh_seeds,
        Metric::FinalScore => &mut a.final_score,
    }
}

/// The per-seed values of metric `m`, to fill.
fn values_of_mut(s: &mut Samples, m: Metric) -> &mut Vec<f64> {
    match m {
        Metric::Score => &mut s.score,
        Metric::Fluctuation => &mut s.fluctuation,
        Metric::Smoothness => &mut s.smoothness,
        Metric::ScoreOnFreshSeeds => &mut s.score_on_fresh_seeds,
        Metric::FinalScore => &mut s.final_score,
    }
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

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::config::Experiment;
    use crate::results::EvalPoint;

    #[test]
    fn a_cell_holds_its_seeds_in_order_with_the_mean_and_population_std_of_what_they_recorded() {
        let yaml = "experiment: e\ngroups:\n  g:\n    tasks: [reacher_easy]\n    algorithms: [sac]\n    regularisers: [vanilla, caps]\n    seeds: [0, 1, 2]\n";
        let exp = Experiment::parse(Path::new("e.yaml"), yaml).unwrap();
        let eval = |r: f64| EvalPoint { step: 10, return_mean: r, return_std: 0.0, fluctuation: r / 100.0, smoothness: 1.0, returns: vec![r] };
        // Listed seeds 2, 0, 1; Vanilla scores 3, 1, 2 × 100; only seeds 0 and 2 re-evaluated on fresh episodes.
        let mut runs: Vec<RunResult> = exp
            .expand(None)
            .unwrap()
            .into_iter()
            .map(|spec| {
                let score = 100.0 * (spec.seed + 1) as f64 + if spec.regulariser.kind() == RegulariserKind::Caps { 1000.0 } else { 0.0 };
                let fresh = (spec.seed != 1).then(|| eval(score - 50.0));
                RunResult { best_on_fresh_seeds: fresh, ..RunResult::of_curve(spec, vec![eval(score)], eval(score)) }
            })
            .collect();
        runs.sort_by_key(|r| std::cmp::Reverse(r.spec.seed));
        let (aggs, samples) = cells(&runs).unwrap();
        assert_eq!(aggs.len(), 2);
        let vanilla = runs.iter().find(|r| r.spec.regulariser.kind() == RegulariserKind::Vanilla).map(|r| Key::of(&r.spec)).unwrap();
        let (a, s) = (&aggs[&vanilla], &samples[&vanilla]);
        assert_eq!(s.seeds, vec![0, 1, 2]);
        assert_eq!(s.score, vec![100.0, 200.0, 300.0]);
        assert_eq!(s.fluctuation, vec![1.0, 2.0, 3.0]);
        assert_eq!(s.score_on_fresh_seeds, vec![50.0, 250.0], "the runs that recorded it, in seed order");
        assert_eq!(s.saturated, vec![None, None, None]);
        assert_eq!(a.score, Stat { mean: 200.0, std: (20_000.0f64 / 3.0).sqrt(), n: 3 });
        assert_eq!(a.score_on_fresh_seeds, Stat { mean: 150.0, std: 100.0, n: 2 });
        assert_eq!(a.final_score.mean, 200.0);
        let caps = Key { regulariser: RegulariserKind::Caps, lambda_t: LambdaT::of(Some(1.0)), ..vanilla };
        assert_eq!(aggs[&caps].score.mean, 1200.0);
    }
}
