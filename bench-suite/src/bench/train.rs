//! `bench-suite bench train`: training steps per second of SAC on
//! cartpole-swingup, beside CleanRL's SAC in PyTorch.
use std::path::Path;
use std::time::Instant;

use bench_suite::agents::{AlgorithmConfig, SacConfig};
use bench_suite::config::RunSpec;
use bench_suite::results::PhaseSeconds;

use super::learner::spec_for;
use super::pytorch_reference;

/// `bench-suite bench train`: training steps per second of SAC on
/// cartpole-swingup at 256×256 (environment, acting and update together),
/// beside a CleanRL-form PyTorch SAC on dm_control doing the same steps.
#[derive(Debug, Clone)]
pub struct TrainReport {
    /// Timed training steps per repeat (after `learning_starts` random ones).
    pub steps: u64,
    /// Our median training steps per second.
    pub ours: f64,
    /// Where our median repeat's training step went, in seconds per step.
    pub phases: StepPhases,
    /// Each of our repeats.
    pub ours_repeats: Vec<f64>,
    /// The reference's median, where it ran.
    pub pytorch: Option<f64>,
    /// Each of its repeats.
    pub pytorch_repeats: Vec<f64>,
    /// Why the reference did not run, if it did not.
    pub note: Option<String>,
}

/// A training step's time by phase, in seconds per timed step: the
/// environment loop's own clocks ([`PhaseSeconds`]) over the timed steps.
#[derive(Debug, Clone, Copy, Default)]
pub struct StepPhases {
    /// The whole step.
    pub total: f64,
    /// Choosing the action with the policy.
    pub acting: f64,
    /// The environment's step and resets.
    pub environment: f64,
    /// Writing the transition into the replay buffer.
    pub replay_insertion: f64,
    /// The gradient update (its batch sampling included).
    pub update: f64,
    /// The evaluation episode at the end, spread over the steps.
    pub evaluation: f64,
}

impl StepPhases {
    fn over(total: f64, a: &PhaseSeconds, b: &PhaseSeconds, steps: u64) -> Self {
        let per = |x: f64| x / steps as f64;
        Self {
            total: per(total),
            acting: per(b.acting - a.acting),
            environment: per((b.environment - b.replay_insertion) - (a.environment - a.replay_insertion)),
            replay_insertion: per(b.replay_insertion - a.replay_insertion),
            update: per(b.updates - a.updates),
            evaluation: per(b.evaluation - a.evaluation),
        }
    }

    /// What no phase's clock holds: the loop's own bookkeeping.
    pub fn unaccounted(&self) -> f64 {
        self.total - self.acting - self.environment - self.replay_insertion - self.update - self.evaluation
    }
}

/// The run a training benchmark times: SAC's defaults (256×256, batch 256),
/// Vanilla, `learning_starts` uniform-random steps, then `steps` training
/// steps, one evaluation episode at each end.
fn train_spec(steps: u64, learning_starts: u64) -> RunSpec {
    RunSpec {
        task: envs::TaskId::CartpoleSwingup,
        steps: learning_starts + steps,
        learning_starts,
        buffer_size: 1_000_000,
        eval_every: learning_starts,
        eval_episodes: 1,
        ..spec_for(AlgorithmConfig::Sac(SacConfig::default()))
    }
}

/// Seconds from the end of the random steps to the end of training: the
/// steps that act with the policy and update (and one evaluation episode,
/// 1000 steps of acting, at the end, as the reference also runs), and where
/// they went.
fn time_our_training(spec: &RunSpec) -> anyhow::Result<(f64, StepPhases)> {
    let started = std::cell::Cell::new(None::<(Instant, PhaseSeconds)>);
    let ended = std::cell::Cell::new(None::<(Instant, PhaseSeconds)>);
    let learning_starts = spec.learning_starts;
    bench_suite::runner::train_checkpointed(
        spec,
        &|step, phases| {
            if step == learning_starts {
                started.set(Some((Instant::now(), *phases)));
            } else {
                ended.set(Some((Instant::now(), *phases)));
            }
        },
        None,
    )?;
    let (Some((a, pa)), Some((b, pb))) = (started.get(), ended.get()) else { anyhow::bail!("the run reported no progress") };
    let seconds = (b - a).as_secs_f64();
    Ok((seconds, StepPhases::over(seconds, &pa, &pb, spec.steps - learning_starts)))
}

/// Measures ours and, when `python` exists, the reference, in alternating repeats.
pub fn train(steps: u64, learning_starts: u64, repeats: usize, python: &Path, script: &Path) -> anyhow::Result<TrainReport> {
    anyhow::ensure!(
        steps > 0 && learning_starts > 0,
        "bench train needs --steps and --learning-starts of at least 1 (the timing starts after the random steps)"
    );
    bench_suite::nn::use_one_compute_thread();
    let spec = train_spec(steps, learning_starts);
    let mut note = (!python.exists()).then(|| format!("{} not found: run `make bench-setup` for the PyTorch reference", python.display()));
    let (mut ours, mut theirs, mut phases) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..repeats.max(1) {
        let (seconds, split) = time_our_training(&spec)?;
        ours.push(steps as f64 / seconds);
        phases.push(split);
        if note.is_some() {
            continue;
        }
        let reference = pytorch_reference(python, script, &[("--steps", steps.to_string()), ("--learning-starts", learning_starts.to_string())]);
        match reference.map(|v| v.get("steps_per_second").and_then(|x| x.as_f64())) {
            Ok(Some(rate)) => theirs.push(rate),
            Ok(None) => note = Some("the reference printed no steps_per_second".into()),
            Err(e) => note = Some(format!("{e:#}")),
        }
    }
    let med = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (ours_repeats, pytorch_repeats) = (ours.clone(), theirs.clone());
    phases.sort_by(|a, b| a.total.total_cmp(&b.total));
    let phases = phases[phases.len() / 2];
    Ok(TrainReport { steps, ours: med(&mut ours), phases, ours_repeats, pytorch: (!theirs.is_empty()).then(|| med(&mut theirs)), pytorch_repeats, note })
}

impl std::fmt::Display for TrainReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let list = |v: &[f64]| v.iter().map(|x| format!("{x:.1}")).collect::<Vec<_>>().join(", ");
        writeln!(f, "train benchmark: SAC on cartpole-swingup, 256x256, batch 256, 1 thread, {} timed steps (environment, acting, update)", self.steps)?;
        writeln!(f, "ours:    {:.1} steps/s (median of {})", self.ours, list(&self.ours_repeats))?;
        let p = &self.phases;
        let ms = |x: f64| format!("{:>8.3} ms  {:>5.1} %", x * 1e3, 100.0 * x / p.total);
        writeln!(f, "ours, one training step by phase (the median repeat; the loop's own clocks):")?;
        for (name, x) in [
            ("acting", p.acting),
            ("environment step", p.environment),
            ("replay insertion", p.replay_insertion),
            ("update (sampling included)", p.update),
            ("evaluation (spread)", p.evaluation),
            ("the rest (bookkeeping)", p.unaccounted()),
            ("training step", p.total),
        ] {
            writeln!(f, "  {name:<28}{}", ms(x))?;
        }
        writeln!(f, "  training step / update: {:.3}", p.total / p.update)?;
        match self.pytorch {
            Some(p) => {
                writeln!(f, "PyTorch: {p:.1} steps/s (median of {}; CleanRL's SAC on dm_control)", list(&self.pytorch_repeats))?;
                writeln!(f, "ours / PyTorch: {:.2}x", self.ours / p)?;
            }
            None => writeln!(f, "PyTorch: -")?,
        }
        if let Some(n) = &self.note {
            writeln!(f, "PyTorch reference: {n}")?;
        }
        Ok(())
    }
}
