//! What the environment loop owns in a checkpoint ([`crate::checkpoint`] is
//! the file): when one is due, what it holds, and putting a run back where
//! it was.
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use super::{EvalLog, UpdateSums};
use crate::agents::Agent;
use crate::checkpoint::{self, AgentState, CHECKPOINT_FORMAT, CheckpointError, F32s, StateVisitor};
use crate::config::RunSpec;
use crate::nn::RunRng;
use crate::replay::{ReplayBuffer, ReplaySnapshot};
use crate::results::{EpisodeTrace, EvalPoint, LearnerPoint, PhaseSeconds};
use envs::Env;

/// When a run writes its checkpoint, and where.
pub struct Checkpointing<'a> {
    /// The checkpoint file ([`checkpoint::checkpoint_path`]).
    pub path: PathBuf,
    /// How often.
    pub every: Every,
    /// Set when the process is asked to stop (SIGTERM, SIGINT): the run
    /// writes its checkpoint at the next step boundary and stops.
    pub stop: &'a AtomicBool,
    /// Where to keep the run's state after its last step, which the result
    /// does not replace ([`checkpoint::end_checkpoint_path`]): a longer run of
    /// the same computation continues from it ([`continue_from`]). The one
    /// environment loop only; D4PG's actor threads keep none.
    pub end: Option<PathBuf>,
}

/// How often a checkpoint is written.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Every {
    /// After this much wall time since the last (or since the run began).
    Wall(Duration),
    /// Every this many environment steps.
    Steps(u64),
}

/// The error of a run that stopped on a signal after writing its checkpoint
/// (none where its agent cannot be checkpointed: it starts over).
#[derive(Debug, thiserror::Error)]
#[error("stopped at step {step} on a signal; {}", path.as_ref().map_or("it has no checkpoint and starts over".into(), |p| format!("its checkpoint is {}", p.display())))]
pub struct Interrupted {
    /// Environment steps done.
    pub step: u64,
    /// The checkpoint written.
    pub path: Option<PathBuf>,
}

/// Decides, at each step boundary, whether a checkpoint is due.
pub(super) struct Schedule<'a> {
    config: Option<&'a Checkpointing<'a>>,
    /// Whether the agent can be checkpointed; one that cannot still stops on a signal.
    writes: bool,
    last: Instant,
    /// When this process took the run up, and the wall seconds of the
    /// processes before it (from the checkpoint resumed).
    began: Instant,
    earlier: f64,
}

impl<'a> Schedule<'a> {
    pub(super) fn new(config: Option<&'a Checkpointing<'a>>, writes: bool) -> Self {
        Self { config, writes, last: Instant::now(), began: Instant::now(), earlier: 0.0 }
    }

    /// Wall seconds of the run so far, over every process that trained it.
    pub(super) fn wall_seconds(&self) -> f64 {
        self.earlier + self.began.elapsed().as_secs_f64()
    }

    /// Whether to checkpoint once the steps done go from `from` to `to` (of
    /// `total`; none after the last), and if so whether the run is to stop after it.
    pub(super) fn due(&self, from: u64, to: u64, total: u64) -> Option<bool> {
        let c = self.config?;
        if to >= total {
            return None;
        }
        let stop = c.stop.load(Ordering::Relaxed);
        let due = stop
            || self.writes
                && match c.every {
                    Every::Wall(d) => self.last.elapsed() >= d,
                    Every::Steps(n) => n > 0 && to / n > from / n,
                };
        due.then_some(stop)
    }

    /// Writes the checkpoint `build` makes, after `step` steps; after a stop
    /// request, ends the run with [`Interrupted`].
    pub(super) fn take(&mut self, step: u64, stop: bool, build: impl FnOnce() -> anyhow::Result<RunCheckpoint>) -> anyhow::Result<()> {
        let Some(c) = self.config else { return Ok(()) };
        if !self.writes {
            anyhow::ensure!(!stop, Interrupted { step, path: None });
            return Ok(());
        }
        let start = Instant::now();
        let checkpoint = &build()?;
        let bytes = checkpoint::encode(checkpoint)?;
        crate::results::write_atomic(&c.path, &bytes)?;
        tracing::debug!(
            "{}: checkpoint at step {} ({:.1} MB, {:.2} s)",
            checkpoint.spec.id,
            checkpoint.steps_done,
            bytes.len() as f64 / 1e6,
            start.elapsed().as_secs_f64()
        );
        self.last = Instant::now();
        if stop {
            anyhow::bail!(Interrupted { step: checkpoint.steps_done, path: Some(c.path.clone()) });
        }
        Ok(())
    }

    /// Whether the run keeps its state after its last step.
    pub(super) fn keeps_end(&self) -> bool {
        self.writes && self.config.is_some_and(|c| c.end.is_some())
    }

    /// Writes the state `build` makes after the last step to the end checkpoint.
    pub(super) fn keep_end(&mut self, build: impl FnOnce() -> anyhow::Result<RunCheckpoint>) -> anyhow::Result<()> {
        let Some(path) = self.config.and_then(|c| c.end.as_ref()).filter(|_| self.writes) else { return Ok(()) };
        let ck = build()?;
        crate::results::write_atomic(path, &checkpoint::encode(&ck)?)?;
        tracing::info!("{}: its state after step {} is kept in {}", ck.spec.id, ck.steps_done, path.display());
        Ok(())
    }

    /// The run's checkpoint, if it has one that fits `spec`; one that does
    /// not is reported, removed, and the run starts over.
    pub(super) fn resume(&mut self, spec: &RunSpec) -> Option<RunCheckpoint> {
        let c = self.config.filter(|_| self.writes)?;
        if !c.path.exists() {
            return None;
        }
        match load(&c.path, spec) {
            Ok(ck) => {
                tracing::info!("{}: resuming from its checkpoint at step {}", spec.id, ck.steps_done);
                self.earlier = ck.wall_seconds;
                Some(ck)
            }
            Err(e) => {
                self.refuse(spec, &e);
                None
            }
        }
    }

    /// Reports why the run's checkpoint is not taken up and removes it.
    pub(super) fn refuse(&mut self, spec: &RunSpec, why: &CheckpointError) {
        tracing::warn!("{}: refusing its checkpoint, the run starts over: {why}", spec.id);
        self.earlier = 0.0;
        if let Some(c) = self.config {
            let _ = std::fs::remove_file(&c.path);
        }
    }
}

/// Reads a checkpoint and holds it to `spec`.
pub fn load(path: &Path, spec: &RunSpec) -> Result<RunCheckpoint, CheckpointError> {
    let ck = decode_checked(path)?;
    if &ck.spec != spec {
        return Err(CheckpointError::OtherSpec {
            path: path.to_owned(),
            fields: crate::results::spec_differences(&ck.spec, spec).into_iter().map(|(k, ..)| k).collect::<Vec<_>>().join(", "),
        });
    }
    Ok(ck)
}

/// Whether a run of `long` continues one of `short` from its last step: the
/// same computation ([`crate::results::same_computation`]) with a budget of
/// more steps, where the shorter run's last evaluation is one the longer run
/// makes too (its steps a multiple of `eval_every`). Nothing the one
/// environment loop draws or computes before its last step depends on its
/// budget but that last evaluation, so the longer run's state at that step
/// is the shorter run's end state, bit for bit.
pub fn continues(short: &RunSpec, long: &RunSpec) -> bool {
    short.steps < long.steps
        && short.steps.is_multiple_of(short.eval_every.max(1))
        && crate::results::same_computation(&RunSpec { steps: long.steps, ..short.clone() }, long)
}

/// For each of `pending`, the end checkpoint ([`Checkpointing::end`]) below
/// `sources` of the longest shorter run it continues ([`continues`]), with
/// that run's steps.
pub fn find_continuations<'a>(sources: &[PathBuf], pending: &[&'a RunSpec]) -> anyhow::Result<Vec<(&'a RunSpec, PathBuf, u64)>> {
    if pending.is_empty() {
        return Ok(Vec::new());
    }
    // Every end checkpoint below the sources, by its spec (the arrays are read again for the one taken).
    let mut ends = Vec::new();
    for source in sources {
        anyhow::ensure!(source.is_dir(), "--continue-from {}: no such results folder", source.display());
        let mut files = Vec::new();
        crate::results::collect_with(source, &mut files, &|name| name.ends_with(checkpoint::END_CHECKPOINT_SUFFIX))?;
        files.sort();
        for path in files {
            match decode_checked(&path) {
                Ok(ck) => ends.push((path, ck.spec)),
                Err(e) => tracing::warn!("not continuing from {}: {e}", path.display()),
            }
        }
    }
    Ok(pending
        .iter()
        .filter_map(|&spec| {
            let (path, short) = ends.iter().filter(|(_, short)| continues(short, spec)).max_by_key(|(_, short)| short.steps)?;
            Some((spec, path.clone(), short.steps))
        })
        .collect())
}

/// For each of `specs` with neither a complete result nor a checkpoint of
/// its own in `results`, puts the end checkpoint [`find_continuations`]
/// finds in place as the run's checkpoint, its spec made the run's: the run
/// then resumes at that step instead of training the shared steps again, to
/// the result it would have had from its first step (`tests/checkpoints.rs`).
/// Returns each run taken up, with the end checkpoint and its step.
pub fn continue_from(results: &Path, sources: &[PathBuf], specs: &[RunSpec]) -> anyhow::Result<Vec<(String, PathBuf, u64)>> {
    let pending: Vec<&RunSpec> =
        specs.iter().filter(|s| !crate::results::is_complete(results, s) && !checkpoint::checkpoint_path(results, s).exists()).collect();
    let mut taken = Vec::new();
    for (spec, path, steps) in find_continuations(sources, &pending)? {
        let mut ck = decode_checked(&path)?;
        ck.spec = spec.clone();
        crate::results::write_atomic(&checkpoint::checkpoint_path(results, spec), &checkpoint::encode(&ck)?)?;
        taken.push((spec.id.clone(), path, steps));
    }
    Ok(taken)
}

/// A checkpoint of this build's format, whatever its spec.
fn decode_checked(path: &Path) -> Result<RunCheckpoint, CheckpointError> {
    let ck: RunCheckpoint = checkpoint::decode(path)?;
    if ck.format != CHECKPOINT_FORMAT {
        return Err(CheckpointError::Corrupt { path: path.to_owned(), reason: format!("it has format {}, this build reads {CHECKPOINT_FORMAT}", ck.format) });
    }
    Ok(ck)
}

/// Everything that decides the rest of a run.
#[derive(Serialize, Deserialize)]
pub struct RunCheckpoint {
    /// [`CHECKPOINT_FORMAT`].
    pub format: u32,
    /// The run.
    pub spec: RunSpec,
    /// The commit of the binary that wrote it (for the reader; resuming does not depend on it).
    pub suite_commit: String,
    /// Environment steps done.
    pub steps_done: u64,
    pub(super) agent: AgentState,
    pub(super) replay: ReplaySnapshot,
    pub(super) learn_rng: RunRng,
    pub(super) log: EvalLogState,
    pub(super) train_returns: Vec<(u64, f64)>,
    pub(super) acting: Acting,
    /// Wall seconds per phase so far, and in all (the timing sidecar adds them up).
    pub(super) phases: PhaseSeconds,
    pub(super) wall_seconds: f64,
}

impl RunCheckpoint {
    /// Bytes of the replay buffer's and the agent's arrays.
    pub fn array_bytes(&self) -> (usize, usize) {
        (self.replay.bytes(), self.agent.bytes())
    }
}

/// The acting side of a run.
#[derive(Serialize, Deserialize)]
pub(super) enum Acting {
    /// The one environment loop.
    Single(ActorState),
    /// D4PG's actor threads, in order, and the next evaluation's step.
    Threads { actors: Vec<ActorState>, next_eval: u64 },
}

/// One acting environment's position: its random streams, the episode in
/// progress, and the exploration noise of a thread's own policy copy.
#[derive(Clone, Serialize, Deserialize)]
pub(super) struct ActorState {
    pub(super) env_rng: RunRng,
    pub(super) explore_rng: RunRng,
    pub(super) episode: EpisodeSoFar,
    pub(super) episode_return: f64,
    pub(super) noise: Vec<f64>,
}

/// The episode in progress: its reset seed and the actions taken so far
/// rebuild the simulator's state exactly; `obs` is where that must arrive.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub(super) struct EpisodeSoFar {
    pub(super) seed: u64,
    pub(super) actions: Vec<Vec<f64>>,
    pub(super) obs: Vec<f64>,
}

impl EpisodeSoFar {
    /// A new episode of `seed`, starting at `obs`.
    pub(super) fn start(seed: u64, obs: &[f64]) -> Self {
        Self { seed, actions: Vec::new(), obs: obs.to_vec() }
    }

    /// Whether no step of it is taken yet.
    pub(super) fn first(&self) -> bool {
        self.actions.is_empty()
    }

    /// Resets `env` to the episode's seed and takes its actions again; the
    /// observation reached must be the saved one, bit for bit.
    pub(super) fn replay(&self, env: &mut dyn Env) -> Result<Vec<f64>, CheckpointError> {
        let mut obs = env.reset(self.seed);
        for (k, a) in self.actions.iter().enumerate() {
            let s = env.step(a);
            if s.terminated || s.truncated {
                return Err(CheckpointError::Mismatch(format!("the saved episode ended at its step {} on replay", k + 1)));
            }
            obs = s.obs;
        }
        let same = obs.len() == self.obs.len() && obs.iter().zip(&self.obs).all(|(a, b)| a.to_bits() == b.to_bits());
        if !same {
            return Err(CheckpointError::Mismatch(format!("replaying the episode's {} actions does not reach the saved observation", self.actions.len())));
        }
        Ok(obs)
    }
}

/// [`EvalLog`] as saved.
#[derive(Serialize, Deserialize)]
pub(super) struct EvalLogState {
    curve: Vec<EvalPoint>,
    best: Option<(EvalPoint, Vec<EpisodeTrace>)>,
    best_policy: Option<F32s>,
    learner: Vec<LearnerPoint>,
    since_last: UpdateSums,
}

impl EvalLog {
    pub(super) fn state(&self) -> EvalLogState {
        EvalLogState {
            curve: self.curve.clone(),
            best: self.best.clone(),
            best_policy: self.best_policy.as_ref().map(|t| F32s(Vec::<f32>::try_from(t.flatten(0, -1).to_device(tch::Device::Cpu)).unwrap_or_default())),
            learner: self.learner.clone(),
            since_last: self.since_last.clone(),
        }
    }

    pub(super) fn restore(s: EvalLogState, agent: &dyn Agent) -> Result<Self, CheckpointError> {
        let policy = agent.policy_parameters();
        let best_policy = match s.best_policy {
            Some(v) if v.0.len() == policy.numel() => Some(tch::Tensor::from_slice(&v.0).to_device(policy.device())),
            Some(_) => return Err(CheckpointError::Mismatch("the best policy has another size than the agent's".into())),
            None => None,
        };
        Ok(Self { curve: s.curve, best: s.best, best_policy, learner: s.learner, since_last: s.since_last })
    }
}

/// The agent's state, saved.
pub(super) fn agent_state(agent: &mut dyn Agent) -> Result<AgentState, CheckpointError> {
    let mut state = AgentState::default();
    let mut v = StateVisitor::saving(&mut state);
    agent.visit_state(&mut v)?;
    v.finish()?;
    Ok(state)
}

/// A run put back at its checkpoint: what the loop takes up again.
pub(super) struct Restored {
    pub(super) steps_done: u64,
    pub(super) learn_rng: RunRng,
    pub(super) log: EvalLog,
    pub(super) train_returns: Vec<(u64, f64)>,
    pub(super) phases: PhaseSeconds,
    pub(super) acting: Acting,
    /// The one loop's observation, reached by replaying its episode.
    pub(super) obs: Vec<f64>,
}

/// Puts `ck` back into `agent` and `replay`, with `actors` actor threads
/// (0: the one loop), replaying each episode in progress on `env` to its
/// saved observation. On an error the agent and replay may hold part of the
/// checkpoint: the caller builds them afresh.
pub(super) fn restore(
    ck: RunCheckpoint,
    agent: &mut dyn Agent,
    replay: &mut ReplayBuffer,
    env: &mut dyn Env,
    actors: usize,
) -> Result<Restored, CheckpointError> {
    let mut obs = Vec::new();
    match &ck.acting {
        Acting::Single(_) if actors > 0 => {
            return Err(CheckpointError::Mismatch("it was written by the one environment loop, this run has actor threads".into()));
        }
        Acting::Threads { .. } if actors == 0 => return Err(CheckpointError::Mismatch("it was written by actor threads, this run has none".into())),
        Acting::Threads { actors: saved, .. } if saved.len() != actors => {
            return Err(CheckpointError::Mismatch(format!("it has {} actor threads, this run {actors}", saved.len())));
        }
        Acting::Single(a) => obs = a.episode.replay(env)?,
        // Each thread replays its episode again in its own environment; a mismatch is found here, where it can be reported.
        Acting::Threads { actors: saved, .. } => {
            for a in saved {
                a.episode.replay(env)?;
            }
        }
    }
    let mut v = StateVisitor::loading(&ck.agent);
    agent.visit_state(&mut v)?;
    v.finish()?;
    replay.restore(&ck.replay)?;
    Ok(Restored {
        steps_done: ck.steps_done,
        learn_rng: ck.learn_rng,
        log: EvalLog::restore(ck.log, agent)?,
        train_returns: ck.train_returns,
        phases: ck.phases,
        acting: ck.acting,
        obs,
    })
}

/// Whether `agent` can be checkpointed at all (pixel SAC cannot): a run
/// that cannot trains without checkpoints, and a stop request ends it.
pub(super) fn supported(agent: &mut dyn Agent) -> bool {
    match agent_state(agent) {
        Err(CheckpointError::Unsupported(what)) => {
            tracing::info!("{what} cannot be checkpointed; this run trains without checkpoints");
            false
        }
        _ => true,
    }
}

/// The commit this binary was built from.
pub(super) fn commit() -> String {
    option_env!("GRADCAPS_COMMIT").unwrap_or("unknown").to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Experiment;

    fn spec() -> RunSpec {
        let yaml = "experiment: r\ndefaults: {steps: 700, learning_starts: 200, eval_every: 300, eval_episodes: 2, sac: {hidden: [8, 8], batch_size: 16}}\n\
                    groups:\n  main: {tasks: [wave_cosine], algorithms: [sac], regularisers: [grad_caps], seeds: [4]}\n";
        Experiment::parse(Path::new("r.yaml"), yaml).unwrap().expand(None).unwrap().remove(0)
    }

    /// A checkpoint whose spec and bytes check but whose episode does not
    /// replay to its saved observation (say, a simulator that changed) is
    /// refused after part of it went into the agent: the run starts over
    /// with a fresh agent and gives the uninterrupted result.
    #[test]
    fn a_checkpoint_that_does_not_fit_is_refused_and_the_run_starts_over() {
        let spec = spec();
        let want = serde_json::to_vec(&super::super::train(&spec, &|_| {}).unwrap()).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.checkpoint");
        let stop = AtomicBool::new(false);
        let stopping = Checkpointing { path: path.clone(), every: Every::Steps(1_000_000), stop: &stop, end: None };
        stop.store(true, Ordering::Relaxed);
        let e = super::super::train_checkpointed(&spec, &|_, _| {}, Some(&stopping)).err().unwrap();
        assert!(e.is::<Interrupted>(), "{e}");
        let mut ck = load(&path, &spec).unwrap();
        assert_eq!(ck.steps_done, 1, "it stopped at the first step boundary");
        let Acting::Single(a) = &mut ck.acting else { panic!("one loop") };
        a.episode.obs[0] += 1.0;
        std::fs::write(&path, checkpoint::encode(&ck).unwrap()).unwrap();
        stop.store(false, Ordering::Relaxed);
        let got = super::super::train_checkpointed(&spec, &|_, _| {}, Some(&stopping)).unwrap();
        assert_eq!(serde_json::to_vec(&got.result).unwrap(), want);
        assert!(!path.exists(), "the refused checkpoint is removed");
    }
}
