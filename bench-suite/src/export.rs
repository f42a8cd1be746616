//! The results as two tidy tables that any data tool reads: `evaluations`
//! (one row per run × step × metric, the long form Open RL Benchmark and
//! rliable users expect) and `runs` (one row per run: what it was, what it
//! scored, what made it). Both are polars frames, written as Parquet and CSV.
//!
//! Column names and types are documented in `bench-suite/RESULTS.md`; a
//! change here changes that page.
use std::path::{Path, PathBuf};

use anyhow::Context;
use polars::prelude::*;
use polars_io::SerWriter;
use polars_io::csv::write::CsvWriter;
use polars_io::parquet::write::{ParquetCompression, ParquetWriter, StatisticsOptions};
use sha2::{Digest, Sha256};

use crate::results::{self, RunResult, RunTiming};

/// One result file as the exporter reads it.
#[derive(Debug, Clone)]
pub struct Located {
    /// The file, relative to the exported folder (forward slashes).
    pub path: String,
    /// SHA-256 of its bytes (hex).
    pub sha256: String,
    /// The result.
    pub result: RunResult,
    /// Its timing sidecar, where it has one.
    pub timing: Option<RunTiming>,
}

/// Reads every result file below `dir`, with its hash and timing sidecar.
pub fn locate(dir: &Path) -> anyhow::Result<Vec<Located>> {
    let mut out = Vec::new();
    for (path, result) in results::load_all_located(dir)? {
        let bytes = std::fs::read(&path).with_context(|| format!("reading {}", path.display()))?;
        let timing = results::load_timing(&path);
        let relative = path.strip_prefix(dir).unwrap_or(&path);
        let path = relative.components().map(|c| c.as_os_str().to_string_lossy()).collect::<Vec<_>>().join("/");
        out.push(Located { path, sha256: format!("{:x}", Sha256::digest(&bytes)), result, timing });
    }
    Ok(out)
}

/// The folder directly below the exported one that holds a result
/// (`grid100k`, `short`, …): run ids repeat across these, so it is part of a
/// run's identity in the tables.
fn results_set(path: &str) -> &str {
    match path.split_once('/') {
        Some((first, rest)) if rest.contains('/') => first,
        _ => "",
    }
}

/// The columns that say which run a row belongs to, one value per row.
#[derive(Default)]
struct RunColumns {
    results_set: Vec<String>,
    run_id: Vec<String>,
    experiment: Vec<String>,
    group: Vec<String>,
    env_id: Vec<&'static str>,
    algorithm: Vec<&'static str>,
    regulariser: Vec<&'static str>,
    loss_form: Vec<Option<&'static str>>,
    lambda_t: Vec<Option<f64>>,
    seed: Vec<u64>,
}

impl RunColumns {
    fn push(&mut self, run: &Located) {
        let s = &run.result.spec;
        self.results_set.push(results_set(&run.path).to_string());
        self.run_id.push(s.id.clone());
        self.experiment.push(s.experiment.clone());
        self.group.push(s.group.clone());
        self.env_id.push(s.task.name());
        self.algorithm.push(s.algorithm.kind().name());
        self.regulariser.push(s.regulariser.kind().name());
        self.loss_form.push(s.regulariser.form_label());
        self.lambda_t.push(s.regulariser.lambda_t());
        self.seed.push(s.seed);
    }

    fn into_columns(self) -> Vec<Column> {
        vec![
            Column::new("results_set".into(), self.results_set),
            Column::new("run_id".into(), self.run_id),
            Column::new("experiment".into(), self.experiment),
            Column::new("group".into(), self.group),
            Column::new("env_id".into(), self.env_id),
            Column::new("algorithm".into(), self.algorithm),
            Column::new("regulariser".into(), self.regulariser),
            Column::new("loss_form".into(), self.loss_form),
            Column::new("lambda_t".into(), self.lambda_t),
            Column::new("seed".into(), self.seed),
        ]
    }
}

/// The metrics of an evaluation point, by the names the `metric` column uses.
pub const EVALUATION_METRICS: [&str; 4] = ["episodic_return", "episodic_return_std", "action_fluctuation", "smoothness_sm"];

/// The learner's metrics, recorded at each evaluation step where the run has them.
pub const LEARNER_METRICS: [&str; 11] = [
    "critic_loss",
    "actor_loss",
    "regulariser_loss",
    "temperature",
    "entropy",
    "q_policy",
    "objective_grad_norm",
    "regulariser_grad_norm",
    "critic_pull",
    "pre_tanh_abs",
    "pre_tanh_saturated",
];

/// Each (step, metric, value) a run records: its evaluations, its learner's
/// means between evaluations, its training episodes' returns, and the best
/// policy's return on fresh episodes (at the best evaluation's step).
fn run_rows(r: &RunResult) -> Vec<(u64, &'static str, f64)> {
    let mut rows = Vec::new();
    for p in &r.curve {
        for (m, v) in EVALUATION_METRICS.into_iter().zip([p.return_mean, p.return_std, p.fluctuation, p.smoothness]) {
            rows.push((p.step, m, v));
        }
    }
    for p in &r.learner {
        let values = [
            Some(p.critic_loss),
            Some(p.actor_loss),
            Some(p.regulariser_loss),
            p.temperature,
            p.entropy,
            p.q_policy,
            p.objective_grad_norm,
            p.regulariser_grad_norm,
            p.critic_pull,
            p.pre_tanh_abs,
            p.pre_tanh_saturated,
        ];
        for (m, v) in LEARNER_METRICS.into_iter().zip(values) {
            if let Some(v) = v {
                rows.push((p.step, m, v));
            }
        }
    }
    rows.extend(r.train_returns.iter().map(|&(step, v)| (step, "train_episodic_return", v)));
    rows.extend(r.best_on_fresh_seeds.as_ref().map(|p| (p.step, "fresh_seed_return", p.return_mean)));
    rows
}

/// One row per run × step × metric.
pub fn evaluations_frame(runs: &[Located]) -> PolarsResult<DataFrame> {
    let mut ids = RunColumns::default();
    let (mut step, mut metric, mut value) = (Vec::new(), Vec::new(), Vec::new());
    for run in runs {
        for (s, m, v) in run_rows(&run.result) {
            ids.push(run);
            step.push(s);
            metric.push(m);
            value.push(v);
        }
    }
    let mut columns = ids.into_columns();
    columns.extend([Column::new("global_step".into(), step), Column::new("metric".into(), metric), Column::new("value".into(), value)]);
    DataFrame::new_infer_height(columns)
}

/// One row per run: its identity, its scores, its spec in full (JSON), and
/// what made it (commit, CPU, kernels, library versions, wall time by phase).
pub fn runs_frame(runs: &[Located]) -> PolarsResult<DataFrame> {
    let mut ids = RunColumns::default();
    for run in runs {
        ids.push(run);
    }
    let results = || runs.iter().map(|r| &r.result);
    let machine = |f: &dyn Fn(&crate::nn::isa::Fingerprint) -> String| -> Vec<Option<String>> {
        runs.iter().map(|r| r.timing.as_ref().and_then(|t| t.machine.as_ref()).map(f)).collect()
    };
    let timing = |f: &dyn Fn(&RunTiming) -> Option<f64>| -> Vec<Option<f64>> { runs.iter().map(|r| r.timing.as_ref().and_then(f)).collect() };
    let mut columns = ids.into_columns();
    columns.extend([
        Column::new("steps".into(), results().map(|r| r.spec.steps).collect::<Vec<u64>>()),
        Column::new("best_step".into(), results().map(|r| r.best.step).collect::<Vec<u64>>()),
        Column::new("best_return".into(), results().map(|r| r.best.return_mean).collect::<Vec<f64>>()),
        Column::new("best_action_fluctuation".into(), results().map(|r| r.best.fluctuation).collect::<Vec<f64>>()),
        Column::new("best_smoothness_sm".into(), results().map(|r| r.best.smoothness).collect::<Vec<f64>>()),
        Column::new("fresh_seed_return".into(), results().map(|r| r.best_on_fresh_seeds.as_ref().map(|p| p.return_mean)).collect::<Vec<Option<f64>>>()),
        Column::new("final_return".into(), results().map(|r| r.curve.last().map(|p| p.return_mean)).collect::<Vec<Option<f64>>>()),
        Column::new("spec_json".into(), results().map(|r| serde_json::to_string(&r.spec).unwrap_or_default()).collect::<Vec<String>>()),
        Column::new("result_path".into(), runs.iter().map(|r| r.path.clone()).collect::<Vec<String>>()),
        Column::new("result_sha256".into(), runs.iter().map(|r| r.sha256.clone()).collect::<Vec<String>>()),
        Column::new("suite_commit".into(), machine(&|m| m.suite_commit.clone())),
        Column::new("cpu".into(), machine(&|m| m.cpu.clone())),
        Column::new("cpu_features".into(), machine(&|m| m.cpu_features.join(" "))),
        Column::new("kernels".into(), machine(&|m| m.kernels.clone())),
        Column::new("libtorch".into(), machine(&|m| m.libtorch.clone())),
        Column::new("mujoco".into(), machine(&|m| m.mujoco.clone())),
        Column::new("wall_seconds".into(), timing(&|t| Some(t.wall_seconds))),
        Column::new("acting_seconds".into(), timing(&|t| t.phases.map(|p| p.acting))),
        Column::new("environment_seconds".into(), timing(&|t| t.phases.map(|p| p.environment))),
        Column::new("replay_insertion_seconds".into(), timing(&|t| t.phases.map(|p| p.replay_insertion))),
        Column::new("update_seconds".into(), timing(&|t| t.phases.map(|p| p.updates))),
        Column::new("evaluation_seconds".into(), timing(&|t| t.phases.map(|p| p.evaluation))),
    ]);
    DataFrame::new_infer_height(columns)
}

/// What [`export`] wrote.
#[derive(Debug, Clone)]
pub struct Exported {
    /// Runs read.
    pub runs: usize,
    /// Rows of the evaluations table.
    pub evaluation_rows: usize,
    /// Each file written, with its size in bytes.
    pub files: Vec<(PathBuf, u64)>,
}

/// Writes `df` as Parquet (zstd at its default level, no statistics: the files are read whole)
/// to `path` and returns its size.
fn write_parquet(df: &mut DataFrame, path: &Path) -> anyhow::Result<u64> {
    let mut bytes = Vec::new();
    ParquetWriter::new(&mut bytes)
        .with_compression(ParquetCompression::Zstd(None))
        .with_statistics(StatisticsOptions::empty())
        .finish(df)
        .map_err(|e| anyhow::anyhow!("writing {}: {e}", path.display()))?;
    results::write_atomic(path, &bytes)?;
    Ok(bytes.len() as u64)
}

/// Writes `df` as CSV (a header line, floats in their shortest exact form) to `path`.
fn write_csv(df: &mut DataFrame, path: &Path) -> anyhow::Result<u64> {
    let mut bytes = Vec::new();
    CsvWriter::new(&mut bytes).include_header(true).finish(df).map_err(|e| anyhow::anyhow!("writing {}: {e}", path.display()))?;
    results::write_atomic(path, &bytes)?;
    Ok(bytes.len() as u64)
}

/// Exports every result below `results` into `out`: `evaluations.parquet`,
/// `runs.parquet` and, with `csv`, the same two tables as CSV.
pub fn export(results: &Path, out: &Path, csv: bool) -> anyhow::Result<Exported> {
    let runs = locate(results)?;
    anyhow::ensure!(!runs.is_empty(), "no result files below {}", results.display());
    let mut evaluations = evaluations_frame(&runs)?;
    let mut table = runs_frame(&runs)?;
    let mut files = Vec::new();
    for (name, df) in [("evaluations", &mut evaluations), ("runs", &mut table)] {
        let path = out.join(format!("{name}.parquet"));
        files.push((path.clone(), write_parquet(df, &path)?));
        if csv {
            let path = out.join(format!("{name}.csv"));
            files.push((path.clone(), write_csv(df, &path)?));
        }
    }
    Ok(Exported { runs: runs.len(), evaluation_rows: evaluations.height(), files })
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use polars_io::SerReader;
    use polars_io::parquet::read::ParquetReader;

    use super::*;
    use crate::config::Experiment;
    use crate::results::{EvalPoint, LearnerPoint, RunResult, RunTiming};

    fn eval(step: u64, r: f64, fluctuation: f64) -> EvalPoint {
        EvalPoint { step, return_mean: r, return_std: 1.5, fluctuation, smoothness: 0.25, returns: vec![r] }
    }

    /// A run of two evaluations, one learner point with three of its
    /// optional fields recorded, two training episodes and a fresh-seed
    /// re-evaluation, saved under `dir/grid/e/`.
    fn saved_run(dir: &Path) -> (RunResult, PathBuf) {
        let yaml = "experiment: e\ngroups:\n  g:\n    tasks: [cartpole_swingup]\n    algorithms: [td3]\n    regularisers: [grad_caps]\n    seeds: [4]\n";
        let spec = Experiment::parse(Path::new("e.yaml"), yaml).unwrap().expand(None).unwrap().remove(0);
        let learner = LearnerPoint {
            step: 20_000,
            updates: 10_000,
            critic_loss: 0.5,
            actor_loss: -7.0,
            regulariser_loss: 0.125,
            temperature: None,
            entropy: None,
            q_policy: None,
            objective_grad_norm: Some(0.03),
            regulariser_grad_norm: Some(0.4),
            critic_pull: Some(0.05),
            pre_tanh_abs: None,
            pre_tanh_saturated: None,
        };
        let result = RunResult {
            format: 1,
            spec,
            curve: vec![eval(10_000, 100.0, 0.5), eval(20_000, 300.0, 0.75)],
            best: eval(20_000, 300.0, 0.75),
            best_on_fresh_seeds: Some(eval(20_000, 280.0, 0.7)),
            trajectories: vec![],
            train_returns: vec![(1000, 12.0), (2000, 30.0)],
            learner: vec![learner],
        };
        let timing = RunTiming { wall_seconds: 60.0, steps_per_second: 333.0, machine: None, phases: None };
        let path = results::save(&dir.join("grid"), &result, &timing).unwrap();
        (result, path)
    }

    fn read(path: &Path) -> DataFrame {
        ParquetReader::new(std::fs::File::open(path).unwrap()).finish().unwrap()
    }

    #[test]
    fn the_parquet_tables_hold_every_recorded_value_of_a_result_once() {
        let dir = tempfile::tempdir().unwrap();
        let (result, path) = saved_run(dir.path());
        let out = dir.path().join("data");
        let done = export(dir.path(), &out, true).unwrap();
        // 2 evaluations × 4 metrics, 3 + 3 learner values, 2 training episodes, 1 fresh-seed return.
        assert_eq!(done.evaluation_rows, 8 + 6 + 2 + 1);
        assert_eq!(done.runs, 1);
        assert!(out.join("evaluations.csv").exists() && out.join("runs.csv").exists());

        let ev = read(&out.join("evaluations.parquet"));
        assert_eq!(ev.height(), 17);
        let value_of = |metric: &str, step: u64| -> Vec<f64> {
            let (m, s, v) =
                (ev.column("metric").unwrap().str().unwrap(), ev.column("global_step").unwrap().u64().unwrap(), ev.column("value").unwrap().f64().unwrap());
            (0..ev.height()).filter(|&i| m.get(i) == Some(metric) && s.get(i) == Some(step)).map(|i| v.get(i).unwrap()).collect()
        };
        assert_eq!(value_of("episodic_return", 10_000), vec![100.0]);
        assert_eq!(value_of("action_fluctuation", 20_000), vec![0.75]);
        assert_eq!(value_of("critic_pull", 20_000), vec![0.05]);
        assert_eq!(value_of("temperature", 20_000), Vec::<f64>::new(), "an unrecorded value has no row");
        assert_eq!(value_of("train_episodic_return", 2000), vec![30.0]);
        assert_eq!(value_of("fresh_seed_return", 20_000), vec![280.0]);
        let first = |c: &str| ev.column(c).unwrap().get(0).unwrap().to_string();
        assert_eq!(first("results_set"), "\"grid\"");
        assert_eq!(first("env_id"), "\"cartpole_swingup\"");
        assert_eq!(first("algorithm"), "\"td3\"");
        assert_eq!(first("regulariser"), "\"grad_caps\"");
        assert_eq!(first("loss_form"), "\"norm\"");
        assert_eq!(ev.column("lambda_t").unwrap().f64().unwrap().get(0), Some(1.0));
        assert_eq!(ev.column("seed").unwrap().u64().unwrap().get(0), Some(4));

        let runs = read(&out.join("runs.parquet"));
        assert_eq!(runs.height(), 1);
        assert_eq!(runs.column("best_return").unwrap().f64().unwrap().get(0), Some(300.0));
        assert_eq!(runs.column("fresh_seed_return").unwrap().f64().unwrap().get(0), Some(280.0));
        assert_eq!(runs.column("result_path").unwrap().str().unwrap().get(0), Some(format!("grid/e/{}.json", result.spec.id).as_str()));
        let sha = format!("{:x}", Sha256::digest(std::fs::read(&path).unwrap()));
        assert_eq!(runs.column("result_sha256").unwrap().str().unwrap().get(0), Some(sha.as_str()));
        assert_eq!(runs.column("wall_seconds").unwrap().f64().unwrap().get(0), Some(60.0));
        assert_eq!(runs.column("cpu").unwrap().str().unwrap().get(0), None, "a sidecar without a fingerprint leaves the machine columns null");
        let spec: crate::config::RunSpec = serde_json::from_str(runs.column("spec_json").unwrap().str().unwrap().get(0).unwrap()).unwrap();
        assert_eq!(spec, result.spec);
    }

    #[test]
    fn an_empty_folder_is_an_error_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir_all(dir.path().join("r")).unwrap();
        let e = export(&dir.path().join("r"), &dir.path().join("out"), false).unwrap_err();
        assert!(format!("{e:#}").contains("no result files below"), "{e:#}");
        assert!(!dir.path().join("out").exists(), "nothing written");
    }
}
