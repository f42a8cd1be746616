//! The cost model: how many core-seconds a run takes, from its update's
//! FLOPs at its learner's measured rate (`reports/bench/learner.json`, which
//! `bench-suite bench learner --save` writes) and its environment steps at its
//! task's measured step cost (`reports/bench/env.json`, from
//! `bench-suite bench env --save`). `plan`, `run`'s ceiling and `submit`'s
//! Slurm time limits read it; the environments know nothing of it.
use std::collections::BTreeMap;
use std::path::Path;

use envs::TaskId;

use crate::agents::AlgorithmConfig;
use crate::config::RunSpec;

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
/// the regulariser (k extra actor batches, 3k passes); each actor pass at
/// the method's cost relative to a plain network's (LipsNet's Jacobian).
pub fn update_passes(spec: &RunSpec, act_dim: usize) -> UpdatePasses {
    // (actor outputs, critic outputs, critics trained, critic passes of the
    // actor step: forward and input gradient, actor steps per update)
    let (actor_out, critic_out, n, m, rate) = match &spec.algorithm {
        AlgorithmConfig::Sac(_) => (2 * act_dim, 1, 2.0, 2.0 + 1.0, 1.0),
        AlgorithmConfig::Td3(c) => (act_dim, 1, 2.0, 2.0, 1.0 / c.policy_delay.max(1) as f64),
        AlgorithmConfig::Ddpg(_) => (act_dim, 1, 1.0, 2.0, 1.0),
        AlgorithmConfig::D4pg(c) => (act_dim, c.atoms as usize, 1.0, 2.0, 1.0),
    };
    let k = spec.regulariser.policy_batches();
    let actor = (1.0 + rate * (3.0 + 3.0 * k)) * spec.regulariser.actor_pass_cost(act_dim);
    UpdatePasses { actor, critic: n + 3.0 * n + rate * m, actor_out, critic_out }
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
    /// Updates per second, back to back on a small replay.
    pub updates_per_second: f64,
    /// Updates per second inside a run (the environment loop's, between its
    /// acting and stepping, from a large replay): what a run's updates cost,
    /// and what the model charges where it was measured.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub in_run_updates_per_second: Option<f64>,
    /// FLOPs of one of those updates.
    pub flops_per_update: f64,
}

impl MeasuredRates {
    /// Reads `path`, if it exists and parses.
    pub fn load(path: &Path) -> Option<Self> {
        serde_json::from_slice(&std::fs::read(path).ok()?).ok()
    }

    /// The sustained FLOP rate of `algorithm`'s update, net of the fixed
    /// overhead: inside a run where that was measured, else back to back.
    fn flop_rate(&self, algorithm: &str) -> Option<f64> {
        let r = self.algorithms.get(algorithm)?;
        let compute = (1.0 / r.in_run_updates_per_second.unwrap_or(r.updates_per_second) - UPDATE_OVERHEAD_SECONDS).max(1e-6);
        Some(r.flops_per_update / compute)
    }
}

/// µs per agent step of every task on this project's 2-core machine
/// (`bench-suite bench env`, as `reports/bench/env.json` records them): the
/// step costs where no file gives one.
pub fn default_step_micros(task: TaskId) -> f64 {
    match task {
        TaskId::WaveSquare | TaskId::WaveCosine => 0.05,
        TaskId::CartpoleSwingup => 4.1,
        TaskId::ReacherEasy => 1.2,
        TaskId::BallInCupCatch => 21.6,
        TaskId::WalkerRun => 67.3,
        TaskId::HalfCheetah => 24.6,
        TaskId::Humanoid => 171.5,
        // With the default parameters: 3 stacked frames, 2 physics steps and one frame per agent step.
        TaskId::CarRacing => 360.0,
    }
}

/// Step costs measured by `bench-suite bench env --save` (`reports/bench/env.json`).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepCosts {
    /// µs per agent step, by task name.
    pub step_micros: BTreeMap<String, f64>,
}

impl StepCosts {
    /// Reads `path`, if it exists and parses.
    pub fn load(path: &Path) -> Option<Self> {
        serde_json::from_slice(&std::fs::read(path).ok()?).ok()
    }
}

/// What the cost model is fed: measured learner rates and step costs, each
/// where its file was read.
#[derive(Debug, Clone, Default)]
pub struct Rates {
    /// Learner rates (none: [`CPU_FLOPS_PER_SECOND`] for every algorithm).
    pub learner: Option<MeasuredRates>,
    /// Step costs (none, or a task missing: [`default_step_micros`]).
    pub steps: Option<StepCosts>,
}

impl Rates {
    /// Reads the learner rates at `learner` and the step costs at `steps`, each if present.
    pub fn load(learner: &Path, steps: &Path) -> Self {
        Self { learner: MeasuredRates::load(learner), steps: StepCosts::load(steps) }
    }

    /// µs per agent step of `task`.
    pub fn step_micros(&self, task: TaskId) -> f64 {
        self.steps.as_ref().and_then(|s| s.step_micros.get(task.name()).copied()).unwrap_or_else(|| default_step_micros(task))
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
    let k = spec.regulariser.policy_batches();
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
/// and its evaluations' ([`evaluation_steps`]) at the task's step cost; a
/// pixel task's updates at [`PIXEL_FLOPS_PER_SECOND`].
pub fn estimated_seconds(spec: &RunSpec, rates: &Rates) -> f64 {
    let shape = spec.task.shape();
    let env_seconds = (spec.steps as f64 + evaluation_steps(spec)) * rates.step_micros(spec.task) * 1e-6;
    let updates = spec.steps.saturating_sub(spec.learning_starts) as f64;
    if spec.task == TaskId::CarRacing {
        return updates * (pixel_update_flops(spec) / PIXEL_FLOPS_PER_SECOND + UPDATE_OVERHEAD_SECONDS) + env_seconds;
    }
    let rate = rates.learner.as_ref().and_then(|r| r.flop_rate(spec.algorithm.kind().name())).unwrap_or(CPU_FLOPS_PER_SECOND);
    updates * (update_flops(spec, shape.obs_dim, shape.act_dim) / rate + UPDATE_OVERHEAD_SECONDS) + env_seconds
}

/// A finished run's measured update seconds (its sidecar's
/// [`crate::results::PhaseSeconds::updates`]), what calibration is fitted to.
#[derive(Debug, Clone)]
pub struct MeasuredRun {
    /// The run.
    pub spec: RunSpec,
    /// Seconds its updates took inside the run.
    pub update_seconds: f64,
}

/// The FLOP rate at which the model would charge `run`'s updates exactly
/// what they took: `U·F / (t − U·o)` for `U` updates of `F` FLOPs and the
/// fixed overhead `o` each. None for a pixel task (its own model) or a run
/// without updates.
pub fn implied_flop_rate(run: &MeasuredRun) -> Option<f64> {
    let spec = &run.spec;
    let updates = spec.steps.saturating_sub(spec.learning_starts) as f64;
    if spec.task == TaskId::CarRacing || updates == 0.0 {
        return None;
    }
    let shape = spec.task.shape();
    let compute = (run.update_seconds - updates * UPDATE_OVERHEAD_SECONDS).max(1e-9);
    Some(updates * update_flops(spec, shape.obs_dim, shape.act_dim) / compute)
}

/// `measured` with each algorithm's in-run rate refitted to `runs`: the
/// median over its runs of [`implied_flop_rate`], expressed as updates per
/// second of the benchmark's own update (`flops_per_update`), which is how
/// [`MeasuredRates::flop_rate`] reads it back. Finished runs are what `plan`
/// estimates (two at once, a regulariser's extra batches, the replay of a
/// whole run), where the learner benchmark times one short run alone. An
/// algorithm without runs, or absent from `measured`, is left as it is.
pub fn calibrated(measured: &MeasuredRates, runs: &[MeasuredRun]) -> MeasuredRates {
    let mut out = measured.clone();
    for (name, rate) in out.algorithms.iter_mut() {
        let mut implied: Vec<f64> = runs.iter().filter(|r| r.spec.algorithm.kind().name() == name).filter_map(implied_flop_rate).collect();
        if implied.is_empty() {
            continue;
        }
        rate.in_run_updates_per_second = Some(1.0 / (rate.flops_per_update / median(&mut implied) + UPDATE_OVERHEAD_SECONDS));
    }
    out
}

/// The median of `xs` (sorted in place; of an even count, the mean of the middle two).
pub fn median(xs: &mut [f64]) -> f64 {
    xs.sort_by(f64::total_cmp);
    let n = xs.len();
    if n % 2 == 1 { xs[n / 2] } else { 0.5 * (xs[n / 2 - 1] + xs[n / 2]) }
}

/// Environment steps of a run's evaluations at most (episodes may end
/// early): one evaluation every `eval_every` steps and one at the end, plus
/// the best policy's on fresh episodes, each `eval_episodes` whole episodes.
pub fn evaluation_steps(spec: &RunSpec) -> f64 {
    let episode = match spec.task {
        TaskId::WaveSquare | TaskId::WaveCosine => spec.task_params.wave.episode_length,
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
pub fn plan(specs: &[RunSpec], rates: &Rates) -> Vec<PlannedRun> {
    specs.iter().map(|s| PlannedRun { seconds: estimated_seconds(s, rates), spec: s.clone() }).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_committed_step_costs_name_every_task_and_are_read() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../reports/bench/env.json");
        let costs = StepCosts::load(&path).expect("reports/bench/env.json parses");
        for task in TaskId::ALL {
            assert!(costs.step_micros.get(task.name()).is_some_and(|us| *us > 0.0), "{task} has no step cost in {}", path.display());
        }
        let rates = Rates { learner: None, steps: Some(costs.clone()) };
        assert_eq!(rates.step_micros(TaskId::WalkerRun), costs.step_micros["walker_run"]);
    }

    fn walker_sac() -> RunSpec {
        let yaml = "experiment: t\ndefaults: {steps: 20000, learning_starts: 5000, eval_every: 10000, eval_episodes: 10}\n\
                    groups:\n  g: {tasks: [walker_run], algorithms: [sac], regularisers: [vanilla], seeds: [0]}\n";
        crate::config::Experiment::parse(Path::new("t.yaml"), yaml).unwrap().expand(None).unwrap().remove(0)
    }

    #[test]
    fn the_in_run_rate_is_charged_where_it_was_measured_and_older_files_still_read() {
        let spec = walker_sac();
        let shape = spec.task.shape();
        let flops_per_update = update_flops(&spec, shape.obs_dim, shape.act_dim);
        let rates = |in_run| Rates {
            learner: Some(MeasuredRates {
                gemm_flops: 1e11,
                algorithms: BTreeMap::from([("sac".into(), MeasuredRate { updates_per_second: 150.0, in_run_updates_per_second: in_run, flops_per_update })]),
            }),
            steps: None,
        };
        // At the benchmark's own shape an update costs 1/rate: 15000 updates at 100/s
        // instead of 150/s are 50 s more.
        let (back_to_back, in_run) = (estimated_seconds(&spec, &rates(None)), estimated_seconds(&spec, &rates(Some(100.0))));
        assert!((in_run - back_to_back - 50.0).abs() < 1e-6, "{back_to_back} {in_run}");
        let old: MeasuredRates =
            serde_json::from_str(r#"{"gemm_flops": 1e11, "algorithms": {"sac": {"updates_per_second": 150.0, "flops_per_update": 5e8}}}"#).unwrap();
        assert_eq!(old.algorithms["sac"].in_run_updates_per_second, None);
    }

    #[test]
    fn calibration_recovers_the_rate_that_made_the_runs_and_takes_the_median() {
        let spec = walker_sac();
        let shape = spec.task.shape();
        let (f, updates) = (update_flops(&spec, shape.obs_dim, shape.act_dim), 15000.0);
        // The benchmark's update is half this run's: at 5e9 FLOP/s it takes F/2/5e9 + o.
        let bench_flops = 0.5 * f;
        let measured = MeasuredRates {
            gemm_flops: 1e11,
            algorithms: BTreeMap::from([
                ("sac".into(), MeasuredRate { updates_per_second: 150.0, in_run_updates_per_second: Some(100.0), flops_per_update: bench_flops }),
                ("td3".into(), MeasuredRate { updates_per_second: 180.0, in_run_updates_per_second: Some(170.0), flops_per_update: bench_flops }),
            ]),
        };
        // Three runs whose updates ran at 4, 5 and 9 GFLOP/s: the median, 5, is fitted.
        let run = |flop_rate: f64| MeasuredRun { spec: spec.clone(), update_seconds: updates * (f / flop_rate + UPDATE_OVERHEAD_SECONDS) };
        let runs = [run(4e9), run(5e9), run(9e9)];
        assert!((implied_flop_rate(&runs[1]).unwrap() - 5e9).abs() < 1.0);
        let fitted = calibrated(&measured, &runs);
        let sac = fitted.algorithms["sac"].in_run_updates_per_second.unwrap();
        assert!((sac - 1.0 / (bench_flops / 5e9 + UPDATE_OVERHEAD_SECONDS)).abs() < 1e-9, "{sac}");
        // The refitted model charges the median run what it took; TD3, without runs, is untouched.
        let rates = Rates { learner: Some(fitted.clone()), steps: None };
        let env = (spec.steps as f64 + evaluation_steps(&spec)) * rates.step_micros(spec.task) * 1e-6;
        assert!((estimated_seconds(&spec, &rates) - env - runs[1].update_seconds).abs() < 1e-6);
        assert_eq!(fitted.algorithms["td3"].in_run_updates_per_second, Some(170.0));
        assert_eq!(fitted.algorithms["sac"].updates_per_second, 150.0);
        // A run without updates says nothing.
        let idle = MeasuredRun { spec: RunSpec { learning_starts: spec.steps, ..spec.clone() }, update_seconds: 0.0 };
        assert_eq!(implied_flop_rate(&idle), None);
        assert_eq!(median(&mut [3.0, 10.0, 1.0, 2.0]), 2.5);
    }

    #[test]
    fn a_task_without_a_measured_cost_takes_the_default() {
        let rates = Rates { learner: None, steps: Some(StepCosts { step_micros: BTreeMap::from([("walker_run".to_string(), 1.0)]) }) };
        assert_eq!(rates.step_micros(TaskId::WalkerRun), 1.0);
        assert_eq!(rates.step_micros(TaskId::Humanoid), default_step_micros(TaskId::Humanoid));
        assert_eq!(Rates::default().step_micros(TaskId::ReacherEasy), default_step_micros(TaskId::ReacherEasy));
    }
}
