//! Result files: one JSON file per run, written atomically.
//!
//! `<results>/<experiment>/<run id>.json` holds the resolved [`RunSpec`], the
//! evaluation curve, the best evaluation and its trajectories — everything
//! the report needs, and nothing that varies between identical runs (wall
//! times go to a `.timing.json` beside it). Files are written to a temporary
//! name in the same folder and renamed, so a crash never leaves a half file.
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Context;
use serde::{Deserialize, Serialize};

use crate::config::RunSpec;

/// Version of the result-file layout.
pub const RESULT_FORMAT: u32 = 1;

/// One evaluation of the deterministic policy.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EvalPoint {
    /// Environment steps trained when evaluated.
    pub step: u64,
    /// Mean return over the evaluation episodes.
    pub return_mean: f64,
    /// Population standard deviation of those returns.
    pub return_std: f64,
    /// Action fluctuation over those episodes.
    pub fluctuation: f64,
    /// The CAPS paper's `Sm` over those episodes.
    pub smoothness: f64,
    /// Each episode's return.
    pub returns: Vec<f64>,
}

/// A recorded evaluation episode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EpisodeTrace {
    /// Reset seed.
    pub seed: u64,
    /// Actions as applied.
    pub actions: Vec<Vec<f64>>,
    /// Rewards.
    pub rewards: Vec<f64>,
    /// The environment's per-step info (e.g. the wave's `target`).
    pub info: BTreeMap<String, Vec<f64>>,
}

/// Everything a finished run produced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// [`RESULT_FORMAT`].
    pub format: u32,
    /// The resolved configuration.
    pub spec: RunSpec,
    /// Every evaluation, in order.
    pub curve: Vec<EvalPoint>,
    /// The best evaluation by mean return: the run's score (the paper's
    /// "best policy" protocol; optimistic, since it is selected on the
    /// episodes it is measured on).
    pub best: EvalPoint,
    /// The best evaluation's policy evaluated again on fresh episodes (absent
    /// in result files written before it was recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub best_on_fresh_seeds: Option<EvalPoint>,
    /// Recorded episodes of the best evaluation.
    pub trajectories: Vec<EpisodeTrace>,
    /// `(step, return)` of each finished training episode.
    pub train_returns: Vec<(u64, f64)>,
}

/// Wall-clock facts of a run, kept apart from the deterministic result.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RunTiming {
    /// Seconds the run took.
    pub wall_seconds: f64,
    /// Environment steps per second, updates included.
    pub steps_per_second: f64,
}

/// The result file of `spec` under `results`.
pub fn result_path(results: &Path, spec: &RunSpec) -> PathBuf {
    results.join(&spec.experiment).join(format!("{}.json", spec.id))
}

/// Writes `bytes` to `path` through a temporary file in the same folder.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let dir = path.parent().context("result path has no folder")?;
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    // 0o666 before the umask, as `File::create` would (a temporary file is 0o600 by default).
    let mut builder = tempfile::Builder::new();
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    let mut tmp = builder.tempfile_in(dir).with_context(|| format!("creating a temporary file in {}", dir.display()))?;
    tmp.write_all(bytes)?;
    tmp.as_file().sync_all()?;
    tmp.persist(path).with_context(|| format!("renaming into {}", path.display()))?;
    Ok(())
}

/// Saves a run's result (and its timing beside it).
pub fn save(results: &Path, result: &RunResult, timing: &RunTiming) -> anyhow::Result<PathBuf> {
    let path = result_path(results, &result.spec);
    write_atomic(&path, &serde_json::to_vec_pretty(result)?)?;
    write_atomic(&path.with_extension("timing.json"), &serde_json::to_vec_pretty(timing)?)?;
    Ok(path)
}

/// Where a failed run's reason is written: beside where its result would be.
pub fn failure_path(results: &Path, spec: &RunSpec) -> PathBuf {
    results.join(&spec.experiment).join(format!("{}.failed.txt", spec.id))
}

/// Records why `spec` failed (never a result file: nothing non-finite is a score).
pub fn save_failure(results: &Path, spec: &RunSpec, reason: &str) -> anyhow::Result<()> {
    write_atomic(&failure_path(results, spec), format!("{reason}\n").as_bytes())
}

/// Removes a recorded failure of `spec`, once it has a result.
pub fn clear_failure(results: &Path, spec: &RunSpec) {
    let _ = std::fs::remove_file(failure_path(results, spec));
}

/// Fails unless every experiment folder of `specs` under `results` can be
/// created and written, before anything trains.
pub fn check_writable(results: &Path, specs: &[RunSpec]) -> anyhow::Result<()> {
    let mut folders: Vec<PathBuf> = specs.iter().map(|s| results.join(&s.experiment)).collect();
    folders.dedup();
    for dir in folders {
        std::fs::create_dir_all(&dir).with_context(|| format!("the results folder {} cannot be created", dir.display()))?;
        tempfile::NamedTempFile::new_in(&dir).with_context(|| format!("the results folder {} is not writable", dir.display()))?;
    }
    Ok(())
}

/// Loads one result file.
pub fn load(path: &Path) -> anyhow::Result<RunResult> {
    let text = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
    serde_json::from_slice(&text).with_context(|| format!("parsing result file {}", path.display()))
}

/// Whether `spec` already has a complete result with exactly this spec.
/// A result from another spec under the same id (say, a smoke run in the
/// same folder) does not count: the run is redone and the file replaced.
pub fn is_complete(results: &Path, spec: &RunSpec) -> bool {
    let path = result_path(results, spec);
    path.exists() && load(&path).is_ok_and(|r| r.format == RESULT_FORMAT && &r.spec == spec)
}

/// Every result file below `dir` (sorted by path), skipping timing files.
pub fn load_all(dir: &Path) -> anyhow::Result<Vec<RunResult>> {
    let mut files = Vec::new();
    collect(dir, &mut files)?;
    files.sort();
    files.iter().map(|p| load(p)).collect()
}

fn collect(dir: &Path, out: &mut Vec<PathBuf>) -> anyhow::Result<()> {
    for entry in std::fs::read_dir(dir).with_context(|| format!("reading results folder {}", dir.display()))? {
        let p = entry?.path();
        if p.is_dir() {
            collect(&p, out)?;
        } else if p.extension().is_some_and(|e| e == "json") && !p.to_string_lossy().ends_with(".timing.json") {
            out.push(p);
        }
    }
    Ok(())
}
