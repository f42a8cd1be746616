//! Environments of the Grad-CAPS reproducibility suite, behind one trait.
//!
//! Every task implements [`Env`], whose semantics follow gymnasium's:
//! [`Env::reset`] takes a seed and returns the first observation, and
//! [`Env::step`] returns the next observation, the reward and the two episode
//! flags — `terminated` (the MDP reached a terminal state: no bootstrapping)
//! and `truncated` (a time limit cut the episode: bootstrap as usual).
//! The same seed always gives the same episode for the same actions.
//!
//! Tasks are named by [`TaskId`] and built by [`make`]; their tunable
//! parameters live in [`TaskParams`], which the harness reads from YAML.
//!
//! ```
//! use envs::{make, Env, TaskId, TaskParams};
//!
//! let mut env = make(TaskId::WaveCosine, &TaskParams::default()).unwrap();
//! let obs = env.reset(7);
//! assert_eq!(obs.len(), env.observation_spec().dim());
//! let step = env.step(&[0.0]);
//! assert!(step.reward <= 0.0);
//! assert!(!step.terminated);
//! ```
//!
//! **Invariant:** this crate knows nothing of agents, learning or the harness.
#![deny(missing_docs)]

pub mod wave;

use serde::{Deserialize, Serialize};

pub use wave::{WaveParams, WaveShape, WaveTracking};

/// A box-shaped space: one closed interval per dimension.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoxSpec {
    /// Lower bound of each dimension (may be `-inf`).
    pub low: Vec<f64>,
    /// Upper bound of each dimension (may be `+inf`).
    pub high: Vec<f64>,
}

impl BoxSpec {
    /// A space of `dim` dimensions, each bounded by `[low, high]`.
    pub fn uniform(dim: usize, low: f64, high: f64) -> Self {
        Self { low: vec![low; dim], high: vec![high; dim] }
    }

    /// Number of dimensions.
    pub fn dim(&self) -> usize {
        self.low.len()
    }

    /// `x` with every component clipped into the box.
    pub fn clip(&self, x: &[f64]) -> Vec<f64> {
        x.iter()
            .zip(self.low.iter().zip(&self.high))
            .map(|(v, (lo, hi))| v.clamp(*lo, *hi))
            .collect()
    }
}

/// What one call of [`Env::step`] returns.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// Observation after the action.
    pub obs: Vec<f64>,
    /// Reward for the transition.
    pub reward: f64,
    /// The episode reached a terminal state of the MDP.
    pub terminated: bool,
    /// A time limit ended the episode (the state itself is not terminal).
    pub truncated: bool,
    /// Named per-step quantities for logging and figures (reward terms, the
    /// reference a tracker was scored against, ...).
    pub info: Vec<(&'static str, f64)>,
}

/// An episodic environment with gymnasium semantics.
pub trait Env {
    /// Shape and bounds of observations.
    fn observation_spec(&self) -> &BoxSpec;
    /// Shape and bounds of actions. Actions outside the bounds are clipped.
    fn action_spec(&self) -> &BoxSpec;
    /// Starts a new episode; the seed fixes all of its randomness.
    fn reset(&mut self, seed: u64) -> Vec<f64>;
    /// Applies one action.
    fn step(&mut self, action: &[f64]) -> Step;
    /// Steps in one episode before `truncated` is set.
    fn time_limit(&self) -> usize;
    /// The simulator state, for checking against a reference implementation.
    fn state(&self) -> EnvState;
}

/// A task's full state: what a reference implementation needs to be put in
/// the same situation.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct EnvState {
    /// Generalised positions (MuJoCo `qpos`; the wave task: its position).
    pub qpos: Vec<f64>,
    /// Generalised velocities (MuJoCo `qvel`).
    pub qvel: Vec<f64>,
    /// Actuator activations (MuJoCo `act`).
    pub act: Vec<f64>,
    /// Task state outside the simulator (a target position, a phase, a step count).
    pub extra: std::collections::BTreeMap<String, f64>,
}

/// The tasks of the paper, by the names the YAML uses. Those not yet ported
/// to Rust are known by name and shape (so experiments can be planned) but
/// [`make`] refuses them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TaskId {
    /// Tracking a square wave ([`WaveTracking`]).
    WaveSquare,
    /// Tracking a cosine wave ([`WaveTracking`]).
    WaveCosine,
    /// DMControl cartpole-swingup (not ported yet).
    CartpoleSwingup,
    /// DMControl reacher-easy (not ported yet).
    ReacherEasy,
    /// DMControl ball_in_cup-catch (not ported yet).
    BallInCupCatch,
    /// DMControl walker-run (not ported yet).
    WalkerRun,
    /// Gymnasium HalfCheetah-v5 (not ported yet).
    HalfCheetah,
    /// Gymnasium Humanoid-v5 (not ported yet).
    Humanoid,
}

/// Shape and cost of a task, known without building it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskShape {
    /// Observation dimensions (dm_control's observation dict flattened; gymnasium's default observation).
    pub obs_dim: usize,
    /// Action dimensions.
    pub act_dim: usize,
    /// Steps per episode.
    pub episode_length: usize,
    /// Estimated microseconds per environment step on this project's
    /// machine: measured for ported tasks; for the others, the raw
    /// `mj_step` time of SETUP-FACTS.md times the physics substeps.
    pub step_micros: f64,
}

impl TaskId {
    /// Every task, in the order reports list them.
    pub const ALL: [TaskId; 8] = [
        TaskId::WaveSquare,
        TaskId::WaveCosine,
        TaskId::ReacherEasy,
        TaskId::CartpoleSwingup,
        TaskId::WalkerRun,
        TaskId::BallInCupCatch,
        TaskId::HalfCheetah,
        TaskId::Humanoid,
    ];

    /// The name used in YAML files, result files and reports.
    pub fn name(self) -> &'static str {
        match self {
            TaskId::WaveSquare => "wave_square",
            TaskId::WaveCosine => "wave_cosine",
            TaskId::CartpoleSwingup => "cartpole_swingup",
            TaskId::ReacherEasy => "reacher_easy",
            TaskId::BallInCupCatch => "ball_in_cup_catch",
            TaskId::WalkerRun => "walker_run",
            TaskId::HalfCheetah => "half_cheetah",
            TaskId::Humanoid => "humanoid",
        }
    }

    /// Whether [`make`] can build it.
    pub fn is_available(self) -> bool {
        matches!(self, TaskId::WaveSquare | TaskId::WaveCosine)
    }

    /// Shape and estimated step cost.
    pub fn shape(self) -> TaskShape {
        let s = |obs_dim, act_dim, episode_length, step_micros| TaskShape { obs_dim, act_dim, episode_length, step_micros };
        match self {
            // Measured: `cargo bench -p bench-suite --bench regularisers` (wave_cosine_step).
            TaskId::WaveSquare | TaskId::WaveCosine => s(2, 1, 200, 0.05),
            // dm_control: control timestep / physics timestep substeps × ≈8 µs (cartpole measured).
            TaskId::CartpoleSwingup => s(5, 1, 1000, 8.0 * 10.0),
            TaskId::ReacherEasy => s(6, 2, 1000, 8.0 * 2.0),
            TaskId::BallInCupCatch => s(8, 2, 1000, 8.0 * 10.0),
            TaskId::WalkerRun => s(24, 6, 1000, 10.0 * 10.0),
            // gymnasium frame_skip 5 × ≈10 µs (half_cheetah measured); Humanoid ≈3× the model.
            TaskId::HalfCheetah => s(17, 6, 1000, 10.0 * 5.0),
            TaskId::Humanoid => s(348, 17, 1000, 30.0 * 5.0),
        }
    }
}

/// Why [`make`] could not build a task.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum EnvError {
    /// The task is known but has no Rust implementation yet.
    #[error("task `{0}` is not ported to Rust yet (tracked in the MuJoCo-tasks issue); it can be planned but not run")]
    NotPorted(TaskId),
}

impl std::fmt::Display for TaskId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Tunable parameters of every task family, with documented defaults.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TaskParams {
    /// Parameters of the wave-tracking tasks.
    pub wave: WaveParams,
}

/// Builds the environment for `task`.
pub fn make(task: TaskId, params: &TaskParams) -> Result<Box<dyn Env>, EnvError> {
    Ok(match task {
        TaskId::WaveSquare => Box::new(WaveTracking::new(WaveShape::Square, params.wave.clone())),
        TaskId::WaveCosine => Box::new(WaveTracking::new(WaveShape::Cosine, params.wave.clone())),
        other => return Err(EnvError::NotPorted(other)),
    })
}
