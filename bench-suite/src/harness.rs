//! Sweeps: planning (what will run, at what cost) and running in parallel.
//!
//! Runs are independent: each draws only from its own RNG streams, so
//! running them on rayon's threads in one process gives the same result files
//! as running them one by one. Every worker runs its tensor and BLAS work on
//! one thread ([`crate::nn::use_one_compute_thread`], set as the worker
//! starts), so `--jobs N` uses N cores and results do not depend on the
//! machine's core count or `OMP_NUM_THREADS`.
use std::panic::AssertUnwindSafe;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use crate::agents::AlgorithmConfig;
use crate::config::RunSpec;
use crate::nn::isa::Fingerprint;
use crate::results::{self, RunTiming};
use crate::runner;

/// Sustained FLOP rate of a SAC update on one core of this project's 2-core
/// machine kind: 23 ms for the 0.60 GFLOP update of the learner benchmark
/// (obs 24, act 6, 256×256, batch 256).
pub const CPU_FLOPS_PER_SECOND: f64 = 26e9;
/// Fixed cost per update that does not scale with FLOPs (op dispatch,
/// autograd bookkeeping, allocation, optimiser loops): a few hundred ops of a
/// few µs each. Calibrated on the full wave run (64×64 networks, where FLOPs
/// are small): 52 s median per run of 19k updates, 2 runs in parallel.
pub const UPDATE_OVERHEAD_SECONDS: f64 = 1.8e-3;

/// How many batch-sized passes (forward, or one gradient GEMM each) one
/// update makes through the actor and through one critic network, and the
/// networks' output widths.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UpdatePasses {
    /// Passes through the actor.
    pub actor: f64,
    /// Passes through critic networks (summed over the critics).
    pub critic: f64,
    /// Actor output width.
    pub actor_out: usize,
    /// Critic output width.
    pub critic_out: usize,
}

/// The passes of one update of `spec`'s algorithm, as the agents compute it:
/// the target (actor forward, n critics forward), the critic step (3n:
/// forward, input and weight gradients), the actor step (actor forward and
/// two gradient passes; m critics forward, and their input gradients only,
/// since the step does not train them: one critic's worth for SAC, whose
/// minimum sends each sample's gradient through one of its two critics), and
/// the regulariser (k extra actor batches, 3k passes).
pub fn update_passes(spec: &RunSpec, act_dim: usize) -> UpdatePasses {
    // (actor outputs, critic outputs, critics trained, critic passes of the
    // actor step: forward and input gradient, actor steps per update)
    let (actor_out, critic_out, n, m, rate) = match &spec.algorithm {
        AlgorithmConfig::Sac(_) => (2 * act_dim, 1, 2.0, 2.0 + 1.0, 1.0),
        AlgorithmConfig::Td3(c) => (act_dim, 1, 2.0, 2.0, 1.0 / c.policy_delay.max(1) as f64),
        AlgorithmConfig::Ddpg(_) => (act_dim, 1, 1.0, 2.0, 1.0),
        AlgorithmConfig::D4pg(c) => (act_dim, c.atoms as usize, 1.0, 2.0, 1.0),
    };
    let k = match spec.regulariser.kind() {
        crate::regularisers::RegulariserKind::Vanilla => 0.0,
        crate::regularisers::RegulariserKind::Caps => 2.0,
        crate::regularisers::RegulariserKind::GradCaps => 3.0,
    };
    UpdatePasses { actor: 1.0 + rate * (3.0 + 3.0 * k), critic: n + 3.0 * n + rate * m, actor_out, critic_out }
}

/// The layer shapes `(inputs, outputs)` of an MLP with `spec`'s hidden widths.
pub fn layer_shapes(spec: &RunSpec, input: usize, output: usize) -> Vec<(usize, usize)> {
    let mut sizes = vec![input];
    sizes.extend(spec.algorithm.hidden().iter().map(|&h| h as usize));
    sizes.push(output);
    sizes.windows(2).map(|w| (w[0], w[1])).collect()
}

/// FLOPs of one gradient update of `spec`'s algorithm.
pub fn update_flops(spec: &RunSpec, obs_dim: usize, act_dim: usize) -> f64 {
    let p = update_passes(spec, act_dim);
    let flops = |shapes: Vec<(usize, usize)>| shapes.iter().map(|(i, o)| 2.0 * (*i * *o) as f64).sum::<f64>();
    let per_sample = p.actor * flops(layer_shapes(spec, obs_dim, p.actor_out)) + p.critic * flops(layer_shapes(spec, obs_dim + act_dim, p.critic_out));
    spec.algorithm.batch_size() as f64 * per_sample
}

/// Learner rates measured by `bench-suite bench learner`
/// (`reports/bench/learner.json`), which `plan` uses when present.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct MeasuredRates {
    /// The GEMM rate measured with them, FLOP/s.
    pub gemm_flops: f64,
    /// Per algorithm name: updates per second and FLOPs per update at the benchmark's shape.
    pub algorithms: std::collections::BTreeMap<String, MeasuredRate>,
}

/// One algorithm's measured learner rate.
#[derive(Debug, Clone, Copy, serde::Serialize, serde::Deserialize)]
pub struct MeasuredRate {
    /// Updates per second.
    pub updates_per_second: f64,
    /// FLOPs of one of those updates.
    pub flops_per_update: f64,
}

impl MeasuredRates {
    /// Reads `path`, if it exists and parses.
    pub fn load(path: &Path) -> Option<Self> {
        serde_json::from_slice(&std::fs::read(path).ok()?).ok()
    }

    /// The sustained FLOP rate of `algorithm`'s update, net of the fixed overhead.
    fn flop_rate(&self, algorithm: &str) -> Option<f64> {
        let r = self.algorithms.get(algorithm)?;
        let compute = (1.0 / r.updates_per_second - UPDATE_OVERHEAD_SECONDS).max(1e-6);
        Some(r.flops_per_update / compute)
    }
}

/// FLOPs of pixel SAC's convolutions per sample and update (`agents::pixel_sac`):
/// the critic's encoder forward and backward on `s` (3 passes), the target's
/// and the policy's on `s'` (2), and every `actor_update_every` updates the
/// policy's on `s`, the critic's features on `s` and the regulariser's 2 or 3
/// batches; heads and linear layers are small beside them.
pub fn pixel_update_flops(spec: &RunSpec) -> f64 {
    let AlgorithmConfig::Sac(c) = &spec.algorithm else { return 0.0 };
    let p = &spec.task_params.car_racing;
    let e = &c.encoder;
    let (mut channels, mut h, mut w) = ((3 * p.frame_stack) as f64, 96.0f64, 96.0f64);
    let mut conv = 0.0;
    for k in 0..e.layers.max(1) {
        let stride = if k == 0 { 2.0 } else { 1.0 };
        (h, w) = (((h - 3.0) / stride).floor() + 1.0, ((w - 3.0) / stride).floor() + 1.0);
        conv += 2.0 * h * w * e.filters as f64 * channels * 9.0;
        channels = e.filters as f64;
    }
    let k = match spec.regulariser.kind() {
        crate::regularisers::RegulariserKind::Vanilla => 0.0,
        crate::regularisers::RegulariserKind::Caps => 2.0,
        crate::regularisers::RegulariserKind::GradCaps => 3.0,
    };
    let passes = 5.0 + (2.0 + k) / e.actor_update_every.max(1) as f64;
    c.batch_size as f64 * conv * passes
}

/// The sustained rate of pixel SAC's update on one core of this project's
/// machine: DrQ's encoder and batch (128) at 1.71 s per Vanilla update, for
/// the 8.7e10 FLOPs [`pixel_update_flops`] counts.
pub const PIXEL_FLOPS_PER_SECOND: f64 = 5.1e10;

/// Estimated seconds one run takes on one core: its updates at the
/// measured rate of its algorithm (scaled by FLOPs), or at
/// [`CPU_FLOPS_PER_SECOND`] without measurements, plus its environment steps
/// and its evaluations' ([`evaluation_steps`]); a pixel task's updates at
/// [`PIXEL_FLOPS_PER_SECOND`].
pub fn estimated_seconds(spec: &RunSpec, rates: Option<&MeasuredRates>) -> f64 {
    let shape = spec.task.shape();
    let env_seconds = (spec.steps as f64 + evaluation_steps(spec)) * shape.step_micros * 1e-6;
    let updates = spec.steps.saturating_sub(spec.learning_starts) as f64;
    if spec.task == envs::TaskId::CarRacing {
        return updates * (pixel_update_flops(spec) / PIXEL_FLOPS_PER_SECOND + UPDATE_OVERHEAD_SECONDS) + env_seconds;
    }
    let rate = rates.and_then(|r| r.flop_rate(spec.algorithm.kind().name())).unwrap_or(CPU_FLOPS_PER_SECOND);
    updates * (update_flops(spec, shape.obs_dim, shape.act_dim) / rate + UPDATE_OVERHEAD_SECONDS) + env_seconds
}

/// Environment steps of a run's evaluations at most (episodes may end
/// early): one evaluation every `eval_every` steps and one at the end, plus
/// the best policy's on fresh episodes, each `eval_episodes` whole episodes.
pub fn evaluation_steps(spec: &RunSpec) -> f64 {
    let episode = match spec.task {
        envs::TaskId::WaveSquare | envs::TaskId::WaveCosine => spec.task_params.wave.episode_length,
        task => task.shape().episode_length,
    };
    let evaluations = (spec.steps / spec.eval_every.max(1)) as f64 + 2.0;
    evaluations * spec.eval_episodes as f64 * episode as f64
}

/// The default of `--max-run-hours`: a run estimated above it is refused
/// before anything trains (the paper's longest, 1M steps of Humanoid, is
/// estimated well below it).
pub const DEFAULT_MAX_RUN_HOURS: f64 = 200.0;

/// Fails, naming the first such run, if a run's estimate exceeds
/// `max_hours` core-hours: a typo in a budget (a step count, an episode
/// length) costs an error, not a cluster's week.
pub fn check_ceiling(planned: &[PlannedRun], max_hours: f64) -> anyhow::Result<()> {
    if let Some(p) = planned.iter().find(|p| p.seconds > max_hours * 3600.0) {
        anyhow::bail!(
            "run `{}` is estimated at {:.0} core-hours, above the ceiling of {max_hours} per run: check its budget, or raise the ceiling with --max-run-hours",
            p.spec.id,
            p.seconds / 3600.0
        );
    }
    Ok(())
}

/// A planned run and its estimated cost.
pub struct PlannedRun {
    /// The run.
    pub spec: RunSpec,
    /// Estimated core-seconds.
    pub seconds: f64,
}

/// Plans `specs`: their estimated cost on one core each.
pub fn plan(specs: &[RunSpec], rates: Option<&MeasuredRates>) -> Vec<PlannedRun> {
    specs.iter().map(|s| PlannedRun { seconds: estimated_seconds(s, rates), spec: s.clone() }).collect()
}

/// What a sweep did.
#[derive(Debug, Default)]
pub struct SweepSummary {
    /// Runs that finished now.
    pub completed: Vec<PathBuf>,
    /// Runs skipped because a matching result already existed (or appeared,
    /// finished by another process, before this sweep reached them).
    pub skipped: usize,
    /// Runs skipped because another process holds their claim: it is
    /// training them.
    pub claimed_elsewhere: Vec<String>,
    /// Runs that failed, with the error.
    pub failed: Vec<(String, String)>,
}

/// What became of one pending run.
enum Outcome {
    Completed(PathBuf, f64),
    Complete,
    ClaimedElsewhere,
    Failed(String),
}

/// Runs every spec without a complete result, `jobs` at a time. Each run is
/// claimed ([`results::try_claim`]) before it trains, so concurrent sweeps on
/// one results folder share the work instead of repeating it.
pub fn run_sweep(specs: &[RunSpec], results_dir: &Path, jobs: usize, show_progress: bool) -> anyhow::Result<SweepSummary> {
    crate::nn::use_one_compute_thread();
    results::check_writable(results_dir, specs)?;
    let stale = results::remove_stale_temporaries(results_dir, specs);
    if stale > 0 {
        tracing::info!("removed {stale} temporary files that killed processes left in {}", results_dir.display());
    }
    let (done, pending): (Vec<_>, Vec<_>) = specs.iter().partition(|s| results::is_complete(results_dir, s));
    let mut summary = SweepSummary { skipped: done.len(), ..Default::default() };
    if !done.is_empty() {
        tracing::info!("{} of {} runs already complete in {}; skipping them", done.len(), specs.len(), results_dir.display());
    }
    let total_steps: u64 = pending.iter().map(|s| s.steps).sum();
    let bar = if show_progress { ProgressBar::new(total_steps) } else { ProgressBar::hidden() };
    bar.set_style(ProgressStyle::with_template("{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} steps, ETA {eta} {msg}").expect("a valid template"));
    let finished = AtomicU64::new(0);
    let n_pending = pending.len();
    let sweep_start = Instant::now();
    bar.set_message(format!("0/{n_pending} runs"));
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs.max(1)).start_handler(|_| crate::nn::use_one_compute_thread()).build()?;
    let outcomes: Vec<(String, Outcome)> = pool.install(|| {
        pending
            .par_iter()
            .map(|spec| {
                let outcome = run_claimed(spec, results_dir, &bar);
                let n = finished.fetch_add(1, Ordering::Relaxed) + 1;
                bar.set_message(format!("{n}/{n_pending} runs"));
                if !matches!(outcome, Outcome::Completed(..) | Outcome::Failed(_)) {
                    bar.inc(spec.steps);
                }
                // One line per run, with the count and an ETA: what a log
                // without a progress bar (nohup, Slurm) shows.
                let eta = sweep_start.elapsed().as_secs_f64() / n as f64 * (n_pending as u64 - n) as f64 / 60.0;
                match &outcome {
                    Outcome::Completed(p, secs) => {
                        tracing::info!("{}: done in {secs:.1} s ({n}/{n_pending} runs, ETA {eta:.0} min) -> {}", spec.id, p.display())
                    }
                    Outcome::Complete => tracing::info!("{}: completed by another process ({n}/{n_pending} runs)", spec.id),
                    Outcome::ClaimedElsewhere => tracing::info!("{}: being trained by another process; skipped ({n}/{n_pending} runs)", spec.id),
                    Outcome::Failed(e) => tracing::error!("{}: failed: {e} ({n}/{n_pending} runs)", spec.id),
                }
                (spec.id.clone(), outcome)
            })
            .collect()
    });
    bar.finish_and_clear();
    for (id, o) in outcomes {
        match o {
            Outcome::Completed(p, _) => summary.completed.push(p),
            Outcome::Complete => summary.skipped += 1,
            Outcome::ClaimedElsewhere => summary.claimed_elsewhere.push(id),
            Outcome::Failed(e) => summary.failed.push((id, e)),
        }
    }
    Ok(summary)
}

/// Claims, trains and saves one run; a failure is recorded beside where its
/// result would be.
fn run_claimed(spec: &RunSpec, results_dir: &Path, bar: &ProgressBar) -> Outcome {
    let _claim = match results::try_claim(results_dir, spec) {
        Ok(results::ClaimOutcome::Claimed(c)) => c,
        Ok(results::ClaimOutcome::HeldElsewhere) => return Outcome::ClaimedElsewhere,
        Ok(results::ClaimOutcome::AlreadyComplete) => return Outcome::Complete,
        Err(e) => return Outcome::Failed(format!("{e:#}")),
    };
    if let Err(e) = results::check_destinations(results_dir, spec) {
        return Outcome::Failed(format!("{e:#}"));
    }
    let reported = AtomicU64::new(0);
    let progress = |steps: u64| {
        let before = reported.swap(steps, Ordering::Relaxed);
        bar.inc(steps.saturating_sub(before));
    };
    let start = Instant::now();
    let outcome = std::panic::catch_unwind(AssertUnwindSafe(|| runner::train(spec, &progress)))
        .map_err(|p| panic_message(&p))
        .and_then(|r| r.map_err(|e| format!("{e:#}")))
        .and_then(|result| {
            let wall = start.elapsed().as_secs_f64();
            let timing = RunTiming { wall_seconds: wall, steps_per_second: spec.steps as f64 / wall.max(1e-9), machine: Some(Fingerprint::here()) };
            results::save(results_dir, &result, &timing).map_err(|e| format!("{e:#}"))
        });
    match outcome {
        Ok(p) => {
            results::clear_failure(results_dir, spec);
            Outcome::Completed(p, start.elapsed().as_secs_f64())
        }
        Err(e) => {
            if let Err(w) = results::save_failure(results_dir, spec, &e) {
                tracing::error!("{}: the failure could not be recorded: {w:#}", spec.id);
            }
            Outcome::Failed(e)
        }
    }
}

fn panic_message(p: &Box<dyn std::any::Any + Send>) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        format!("panicked: {s}")
    } else if let Some(s) = p.downcast_ref::<String>() {
        format!("panicked: {s}")
    } else {
        "panicked".into()
    }
}
