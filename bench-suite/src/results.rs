//! Result files: one JSON file per run, written atomically.
//!
//! `<results>/<experiment>/<run id>.json` holds the resolved [`RunSpec`], the
//! evaluation curve, the best evaluation and its trajectories — everything
//! the report needs, and nothing that varies between identical runs (wall
//! times go to a `.timing.json` beside it). Files are written to a temporary
//! name in the same folder and renamed, so a crash never leaves a half file.
//!
//! A run being trained holds a [`Claim`]: an advisory lock on `<run id>.lock`
//! beside its result, so that two sweeps on one folder (two local `run`s, or
//! a `run` and a Slurm array task) never train the same run twice.
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Context;
use serde::{Deserialize, Serialize};

use crate::config::RunSpec;
use crate::nn::isa::Fingerprint;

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

/// The learner between two evaluations: means over its updates since the
/// previous point (none before `learning_starts`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LearnerPoint {
    /// Environment steps trained at the evaluation that ends the stretch.
    pub step: u64,
    /// Updates in the stretch.
    pub updates: u64,
    /// Mean critic loss.
    pub critic_loss: f64,
    /// Mean actor loss, regulariser included.
    pub actor_loss: f64,
    /// Mean regulariser term.
    pub regulariser_loss: f64,
    /// SAC: mean temperature `α`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub temperature: Option<f64>,
    /// SAC: mean entropy estimate `−log π(a|s)` of the policy's samples.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub entropy: Option<f64>,
    /// SAC: mean `min_k Q_k(s, a)` over the policy's samples.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q_policy: Option<f64>,
    /// Mean `‖∇_θ J‖` over the stretch's actor steps: the policy
    /// objective's gradient on the actor's parameters (absent in result
    /// files written before it was recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub objective_grad_norm: Option<f64>,
    /// Mean `‖∇_θ (λ·L)‖`: what the regulariser added to that gradient.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub regulariser_grad_norm: Option<f64>,
    /// Mean `‖∂Q/∂a‖` per sample at the policy's action: the critic's pull.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub critic_pull: Option<f64>,
    /// Mean `|x|` of the actor's `tanh` head inputs over the stretch's actor
    /// steps (SAC: of its mean `μ`); absent in older result files.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pre_tanh_abs: Option<f64>,
    /// Mean fraction of those inputs with `|x| > 5`: a saturated head, whose
    /// gradient has all but vanished.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pre_tanh_saturated: Option<f64>,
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
    /// The learner's losses and statistics between evaluations (absent in
    /// result files written before they were recorded).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub learner: Vec<LearnerPoint>,
}

#[cfg(test)]
impl RunResult {
    /// A result of `spec` with these evaluations and `best` as its score, and nothing else recorded (tests' fixtures).
    pub(crate) fn of_curve(spec: RunSpec, curve: Vec<EvalPoint>, best: EvalPoint) -> Self {
        RunResult { format: 1, spec, curve, best, best_on_fresh_seeds: None, trajectories: vec![], train_returns: vec![], learner: vec![] }
    }
}

/// Wall-clock facts of a run, kept apart from the deterministic result.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RunTiming {
    /// Seconds the run took.
    pub wall_seconds: f64,
    /// Environment steps per second, updates included.
    pub steps_per_second: f64,
    /// The CPU, instruction sets and library versions the run used (absent
    /// in sidecars written before they were recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub machine: Option<Fingerprint>,
    /// Where the wall time went (absent in sidecars written before it was recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phases: Option<PhaseSeconds>,
}

/// Seconds a run spent in each phase of its environment loop (for `cost.rs`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PhaseSeconds {
    /// Choosing training actions with the policy (`Agent::explore`).
    pub acting: f64,
    /// Training's environment steps, resets and replay insertions; with actor
    /// threads (D4PG), the learner's wait for their steps, acting included.
    pub environment: f64,
    /// The replay insertions alone, a part of `environment` (absent in
    /// sidecars written before it was recorded).
    #[serde(default)]
    pub replay_insertion: f64,
    /// Gradient updates.
    pub updates: f64,
    /// Evaluations, the best policy's on fresh episodes included.
    pub evaluation: f64,
}

/// The result file of `spec` under `results`.
pub fn result_path(results: &Path, spec: &RunSpec) -> PathBuf {
    results.join(&spec.experiment).join(format!("{}.json", spec.id))
}

/// The prefix of [`write_atomic`]'s temporary files, which
/// [`remove_stale_temporaries`] recognises.
const TEMP_PREFIX: &str = ".partial-";

/// A temporary file older than this was left by a killed process: a write
/// takes milliseconds.
const STALE_TEMP_SECONDS: u64 = 600;

/// Writes `bytes` to `path` through a temporary file in the same folder.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let dir = path.parent().context("result path has no folder")?;
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    // 0o666 before the umask, as `File::create` would (a temporary file is 0o600 by default).
    let mut builder = tempfile::Builder::new();
    builder.prefix(TEMP_PREFIX);
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    let mut tmp = builder.tempfile_in(dir).with_context(|| format!("creating a temporary file in {}", dir.display()))?;
    tmp.write_all(bytes)?;
    tmp.as_file().sync_all()?;
    tmp.persist(path).with_context(|| format!("renaming into {}", path.display()))?;
    Ok(())
}

/// Saves a run's result and its timing beside it. The timing goes first: the
/// result's rename is what makes the run complete, so a complete run always
/// has its timing (a kill between the two leaves only a timing, which the
/// rerun replaces).
pub fn save(results: &Path, result: &RunResult, timing: &RunTiming) -> anyhow::Result<PathBuf> {
    let path = result_path(results, &result.spec);
    write_atomic(&path.with_extension("timing.json"), &serde_json::to_vec_pretty(timing)?)?;
    write_atomic(&path, &serde_json::to_vec_pretty(result)?)?;
    Ok(path)
}

/// Removes the temporary files that killed processes left in the experiment
/// folders of `specs` (those older than [`STALE_TEMP_SECONDS`]; a younger
/// one may be another process's write in progress). Returns how many.
pub fn remove_stale_temporaries(results: &Path, specs: &[RunSpec]) -> usize {
    let mut folders: Vec<PathBuf> = specs.iter().map(|s| results.join(&s.experiment)).collect();
    folders.dedup();
    let mut removed = 0;
    for dir in folders {
        let Ok(entries) = std::fs::read_dir(&dir) else { continue };
        for entry in entries.flatten() {
            let stale = entry.file_name().to_string_lossy().starts_with(TEMP_PREFIX)
                && entry.metadata().and_then(|m| m.modified()).is_ok_and(|t| t.elapsed().is_ok_and(|age| age.as_secs() > STALE_TEMP_SECONDS));
            if stale && std::fs::remove_file(entry.path()).is_ok() {
                removed += 1;
            }
        }
    }
    removed
}

/// The timing sidecar beside the result file at `result`, where there is a
/// readable one (results made before it was written have none).
pub fn load_timing(result: &Path) -> Option<RunTiming> {
    std::fs::read(result.with_extension("timing.json")).ok().and_then(|b| serde_json::from_slice(&b).ok())
}

/// The lock file that claims `spec` while it trains.
pub fn claim_path(results: &Path, spec: &RunSpec) -> PathBuf {
    results.join(&spec.experiment).join(format!("{}.lock", spec.id))
}

/// A held claim on one run: an exclusive advisory lock (`flock`) on its lock
/// file, released when dropped, and by the kernel when the process dies, so
/// a killed sweep leaves no claim behind.
#[derive(Debug)]
pub struct Claim {
    file: std::fs::File,
    path: PathBuf,
}

/// What [`try_claim`] found.
#[derive(Debug)]
pub enum ClaimOutcome {
    /// The run is ours to train.
    Claimed(Claim),
    /// Another process holds the run's claim: it is being trained.
    HeldElsewhere,
    /// The run completed (elsewhere) since the sweep looked.
    AlreadyComplete,
}

/// Claims `spec` unless another process holds it. The completeness check is
/// repeated under the lock: a process that claims a run just after another
/// finished it sees the result, since results are written before the claim
/// is released.
pub fn try_claim(results: &Path, spec: &RunSpec) -> anyhow::Result<ClaimOutcome> {
    let path = claim_path(results, spec);
    let dir = path.parent().context("claim path has no folder")?;
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    loop {
        let file = match open_lock(&path)? {
            Some(f) => f,
            None => continue,
        };
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => return Ok(ClaimOutcome::HeldElsewhere),
            Err(std::fs::TryLockError::Error(e)) => return Err(e).with_context(|| format!("locking {}", path.display())),
        }
        // The holder before us removes the file as it lets go: a lock on a
        // file no longer at `path` claims nothing, so open the new one.
        if !same_file(&file, &path) {
            continue;
        }
        let claim = Claim { file, path };
        if is_complete(results, spec) {
            // Dropping the claim removes the lock file this call may have created.
            drop(claim);
            return Ok(ClaimOutcome::AlreadyComplete);
        }
        return Ok(ClaimOutcome::Claimed(claim));
    }
}

/// Opens (or creates) the lock file at `path` without following a symbolic
/// link there: a link is refused, not opened, so that a planted link never
/// makes a run create or lock its target. `None`: the file changed between
/// looking and opening; look again.
fn open_lock(path: &Path) -> anyhow::Result<Option<std::fs::File>> {
    match std::fs::symlink_metadata(path) {
        Ok(m) if !m.file_type().is_file() => {
            anyhow::bail!("{} exists and is not a plain file (a link or a folder): it is not opened as a run's lock; remove it", path.display())
        }
        Ok(_) => match std::fs::OpenOptions::new().write(true).open(path) {
            Ok(f) => Ok(Some(f)),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
            Err(e) => Err(e).with_context(|| format!("opening {}", path.display())),
        },
        // `create_new` (O_CREAT | O_EXCL) creates the file itself, and fails on
        // anything already there, a dangling link included.
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => match std::fs::OpenOptions::new().write(true).create_new(true).open(path) {
            Ok(f) => Ok(Some(f)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => Ok(None),
            Err(e) => Err(e).with_context(|| format!("creating {}", path.display())),
        },
        Err(e) => Err(e).with_context(|| format!("looking at {}", path.display())),
    }
}

/// Fails unless every file a finished run of `spec` writes (its result, its
/// timing, its failure record) can be put in place: a folder or a link where
/// one of them belongs is found before the run trains, not at the rename.
pub fn check_destinations(results: &Path, spec: &RunSpec) -> anyhow::Result<()> {
    let result = result_path(results, spec);
    for path in [result.with_extension("timing.json"), failure_path(results, spec), result] {
        if let Ok(m) = std::fs::symlink_metadata(&path)
            && !m.file_type().is_file()
        {
            anyhow::bail!("{} exists and is not a plain file: the run's result could not be saved there; move it away", path.display());
        }
    }
    Ok(())
}

/// The file in an experiment's results folder that names the experiment file
/// whose results it holds.
pub const SOURCE_FILE: &str = ".experiment-file";

/// Claims `<results>/<experiment>/` for the experiment file `file`: the
/// first file to run into it is recorded (by its file name, so that a clone
/// elsewhere or a cluster node is the same file), and a second file with the
/// same `experiment:` name is refused, naming both, instead of overwriting
/// the first one's results run by run.
pub fn claim_namespace(results: &Path, experiment: &str, file: &Path) -> anyhow::Result<()> {
    let dir = crate::names::file_in(results, experiment)?;
    std::fs::create_dir_all(&dir).with_context(|| format!("the results folder {} cannot be created", dir.display()))?;
    let marker = dir.join(SOURCE_FILE);
    let ours = file.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    if !marker.exists() {
        let mut tmp = tempfile::Builder::new().prefix(TEMP_PREFIX).tempfile_in(&dir).with_context(|| format!("writing in {}", dir.display()))?;
        writeln!(tmp, "{ours}")?;
        // Without replacing: of two sweeps starting at once, one records its file.
        if let Err(e) = tmp.persist_noclobber(&marker)
            && e.error.kind() != std::io::ErrorKind::AlreadyExists
        {
            return Err(e.error).with_context(|| format!("writing {}", marker.display()));
        }
    }
    let recorded = std::fs::read_to_string(&marker).with_context(|| format!("reading {}", marker.display()))?;
    let recorded = recorded.trim();
    anyhow::ensure!(
        recorded == ours,
        "{}: its experiment `{experiment}` already names {}, which holds the results of another file, `{recorded}` (recorded in {}): \
         rename this file's `experiment:` or use another --results folder",
        file.display(),
        dir.display(),
        marker.display()
    );
    Ok(())
}

#[cfg(unix)]
fn same_file(file: &std::fs::File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    // `symlink_metadata`: a link put at `path` is not the file we hold.
    match (file.metadata(), std::fs::symlink_metadata(path)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_file(_: &std::fs::File, path: &Path) -> bool {
    path.exists()
}

/// Whether another process holds `spec`'s claim now.
pub fn is_claimed_elsewhere(results: &Path, spec: &RunSpec) -> bool {
    let Ok(file) = std::fs::File::open(claim_path(results, spec)) else { return false };
    matches!(file.try_lock(), Err(std::fs::TryLockError::WouldBlock))
}

impl Drop for Claim {
    fn drop(&mut self) {
        // Removed while still locked: whoever opened it before and locks it
        // next finds it gone from `path` and starts over (see `try_claim`).
        let _ = std::fs::remove_file(&self.path);
        let _ = self.file.unlock();
    }
}

/// Where a failed run's record is written: beside where its result would be.
pub fn failure_path(results: &Path, spec: &RunSpec) -> PathBuf {
    results.join(&spec.experiment).join(format!("{}.failed.json", spec.id))
}

/// Why a run failed, with its spec, so that `status` can say why and the
/// report can mark its table cell.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FailureRecord {
    /// The resolved configuration of the run.
    pub spec: RunSpec,
    /// What went wrong (a diverged run: the quantity that went non-finite, and the step).
    pub reason: String,
}

/// Records why `spec` failed (never a result file: nothing non-finite is a score).
pub fn save_failure(results: &Path, spec: &RunSpec, reason: &str) -> anyhow::Result<()> {
    let record = FailureRecord { spec: spec.clone(), reason: reason.to_owned() };
    write_atomic(&failure_path(results, spec), &serde_json::to_vec_pretty(&record)?)
}

/// The failure recorded for `spec`, if any.
pub fn load_failure(results: &Path, spec: &RunSpec) -> Option<FailureRecord> {
    parse_record(&std::fs::read(failure_path(results, spec)).ok()?).ok()
}

/// A result or failure record as any version of the suite wrote it. A
/// setting added later reads, where a file lacks it, as what the file was
/// made with, which is not always the setting's default for new runs: a
/// D4PG spec without `torso` ran the ReLU networks without `∂Q/∂a` clipping
/// (the LayerNorm torso and Acme's clipping, the defaults since, came with
/// those keys).
pub fn parse_record<T: serde::de::DeserializeOwned>(bytes: &[u8]) -> serde_json::Result<T> {
    let mut value: serde_json::Value = serde_json::from_slice(bytes)?;
    if let Some(d4pg) = value.pointer_mut("/spec/algorithm/d4pg").and_then(serde_json::Value::as_object_mut)
        && !d4pg.contains_key("torso")
    {
        d4pg.insert("torso".into(), "relu".into());
        d4pg.insert("dqda_clipping".into(), serde_json::Value::Null);
    }
    // A file that does not fit is reported where it breaks, by line and column.
    serde_json::from_value(value).map_err(|e| serde_json::from_slice::<T>(bytes).err().unwrap_or(e))
}

/// Every failure record below `dir` (sorted by path); unreadable ones are skipped.
pub fn load_failures(dir: &Path) -> Vec<FailureRecord> {
    let mut files = Vec::new();
    let _ = collect_with(dir, &mut files, &|name| name.ends_with(".failed.json"));
    files.sort();
    files.iter().filter_map(|p| parse_record(&std::fs::read(p).ok()?).ok()).collect()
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
    parse_record(&text).with_context(|| format!("parsing result file {}", path.display()))
}

/// Whether `spec` already has a complete result with exactly this spec.
/// A result from another spec under the same id (say, a smoke run in the
/// same folder) does not count, and a sweep refuses to replace it
/// ([`conflicting_result`]).
pub fn is_complete(results: &Path, spec: &RunSpec) -> bool {
    let path = result_path(results, spec);
    path.exists() && load(&path).is_ok_and(|r| r.format == RESULT_FORMAT && &r.spec == spec)
}

/// The fields in which `a` and `b` differ, each as its path into the spec
/// (`task_params.wave.amplitude`) with its value in `a` and in `b` (as JSON,
/// long values shortened).
pub fn spec_differences(a: &RunSpec, b: &RunSpec) -> Vec<(String, String, String)> {
    fn walk(path: &str, a: Option<&serde_json::Value>, b: Option<&serde_json::Value>, out: &mut Vec<(String, String, String)>) {
        if let (Some(serde_json::Value::Object(a)), Some(serde_json::Value::Object(b))) = (a, b) {
            let mut keys: Vec<&String> = a.keys().chain(b.keys()).collect();
            keys.sort();
            keys.dedup();
            for k in keys {
                let inner = if path.is_empty() { k.clone() } else { format!("{path}.{k}") };
                walk(&inner, a.get(k), b.get(k), out);
            }
        } else if a != b {
            let show = |v: Option<&serde_json::Value>| {
                let text = v.map_or_else(|| "(absent)".to_owned(), |v| v.to_string());
                if text.chars().count() > 80 { format!("{}…", text.chars().take(79).collect::<String>()) } else { text }
            };
            out.push((path.to_owned(), show(a), show(b)));
        }
    }
    let mut out = Vec::new();
    walk("", serde_json::to_value(a).ok().as_ref(), serde_json::to_value(b).ok().as_ref(), &mut out);
    out
}

/// Where `spec`'s result file holds a complete result of another spec under
/// the same id: the message that refuses to replace it, naming the fields
/// that differ. A run never silently overwrites another computation's result.
pub fn conflicting_result(results: &Path, spec: &RunSpec) -> Option<String> {
    let path = result_path(results, spec);
    let found = load(&path).ok().filter(|r| r.format == RESULT_FORMAT && &r.spec != spec)?;
    let fields: Vec<String> =
        spec_differences(&found.spec, spec).into_iter().map(|(k, there, here)| format!("`{k}` is {there} there and {here} here")).collect();
    Some(format!(
        "{} holds a complete result of run `{}` with another spec ({}); remove it, or name another results folder (--results)",
        path.display(),
        spec.id,
        fields.join("; ")
    ))
}

/// Whether `a` and `b` are one computation: equal specs but for the
/// experiment, the group and the id, which nothing a run draws or computes
/// depends on (its random streams and evaluation seeds come from its seed
/// alone: `nn::run_rng`, `runner::eval_seed`).
pub fn same_computation(a: &RunSpec, b: &RunSpec) -> bool {
    let bare = |s: &RunSpec| RunSpec { experiment: String::new(), group: String::new(), id: String::new(), ..s.clone() };
    bare(a) == bare(b)
}

/// What [`reuse`] did: the ids it took, and the ids whose only match was
/// made with MKL's products (no machine fingerprint), which it leaves to be
/// trained, since this build would not compute the same bits.
#[derive(Debug, Default, PartialEq)]
pub struct Reused {
    /// The runs whose result was taken.
    pub taken: Vec<String>,
    /// The runs whose only match was made with MKL's products.
    pub unportable: Vec<String>,
}

/// What [`find_reusable`] found for the pending runs.
pub struct Reusable<'a> {
    /// Each run with the result (another spec's) and timing it would take.
    pub found: Vec<(&'a RunSpec, RunResult, RunTiming)>,
    /// The runs whose only match was made with MKL's products.
    pub unportable: Vec<String>,
}

/// For each of `pending`, a result below one of `sources` of the same
/// computation ([`same_computation`]) under another group or experiment,
/// made with the portable kernels; the first source that holds one gives it.
pub fn find_reusable<'a>(sources: &[PathBuf], pending: &[&'a RunSpec]) -> anyhow::Result<Reusable<'a>> {
    let mut out = Reusable { found: Vec::new(), unportable: Vec::new() };
    if pending.is_empty() {
        return Ok(out);
    }
    // Every result of every experiment below each source.
    let mut candidates = Vec::new();
    for source in sources {
        anyhow::ensure!(source.is_dir(), "--reuse-from {}: no such results folder", source.display());
        candidates.extend(load_all_located(source)?.into_iter().filter(|(_, r)| r.format == RESULT_FORMAT));
    }
    // A match's timing, read when it matches; one without a sidecar has no fingerprint.
    let timing = |path: &Path| -> anyhow::Result<Option<RunTiming>> {
        let timing_path = path.with_extension("timing.json");
        if !timing_path.exists() {
            return Ok(None);
        }
        let bytes = std::fs::read(&timing_path).with_context(|| format!("reading {}", timing_path.display()))?;
        Ok(Some(serde_json::from_slice(&bytes).with_context(|| format!("parsing {}", timing_path.display()))?))
    };
    'runs: for &spec in pending {
        let mut matched = false;
        for (path, found) in candidates.iter().filter(|(_, r)| same_computation(&r.spec, spec)) {
            matched = true;
            if let Some(t) = timing(path)?.filter(|t| t.machine.is_some()) {
                out.found.push((spec, found.clone(), t));
                continue 'runs;
            }
        }
        if matched {
            out.unportable.push(spec.id.clone());
        }
    }
    Ok(out)
}

/// Takes into `results` a result for each of `specs` that has none, where a
/// folder of `sources` holds one of the same computation ([`find_reusable`]):
/// a copy with this run's experiment, group and id, its timing copied beside
/// it (timing first, as [`save`] writes them).
pub fn reuse(results: &Path, sources: &[PathBuf], specs: &[RunSpec]) -> anyhow::Result<Reused> {
    let pending: Vec<&RunSpec> = specs.iter().filter(|s| !is_complete(results, s)).collect();
    let Reusable { found, unportable } = find_reusable(sources, &pending)?;
    let mut taken = Vec::new();
    for (spec, result, timing) in found {
        save(results, &RunResult { spec: spec.clone(), ..result }, &timing)?;
        taken.push(spec.id.clone());
    }
    Ok(Reused { taken, unportable })
}

/// Every result file below `dir` (sorted by path), skipping timing files,
/// failure records and hidden entries.
pub fn load_all(dir: &Path) -> anyhow::Result<Vec<RunResult>> {
    Ok(load_all_located(dir)?.into_iter().map(|(_, r)| r).collect())
}

/// [`load_all`], each result with its file.
pub fn load_all_located(dir: &Path) -> anyhow::Result<Vec<(PathBuf, RunResult)>> {
    let mut files = Vec::new();
    collect_with(dir, &mut files, &|name| name.ends_with(".json") && !name.ends_with(".timing.json") && !name.ends_with(".failed.json"))?;
    files.sort();
    files.into_iter().map(|p| load(&p).map(|r| (p, r))).collect()
}

/// Every file below `dir` whose name is `wanted`, hidden entries skipped.
pub(crate) fn collect_with(dir: &Path, out: &mut Vec<PathBuf>, wanted: &dyn Fn(&str) -> bool) -> anyhow::Result<()> {
    for entry in std::fs::read_dir(dir).with_context(|| format!("reading results folder {}", dir.display()))? {
        let p = entry?.path();
        let name = p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        // Hidden entries are not results: Slurm's records (`.slurm/`), temporary files.
        if name.starts_with('.') {
            continue;
        }
        if p.is_dir() {
            collect_with(&p, out, wanted)?;
        } else if wanted(&name) {
            out.push(p);
        }
    }
    Ok(())
}
