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
//! let mut env = make(TaskId::WaveCosine, &TaskParams::default());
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
}

/// The tasks this crate provides, by the names the YAML uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TaskId {
    /// Tracking a square wave ([`WaveTracking`]).
    WaveSquare,
    /// Tracking a cosine wave ([`WaveTracking`]).
    WaveCosine,
}

impl TaskId {
    /// Every task, in the order reports list them.
    pub const ALL: [TaskId; 2] = [TaskId::WaveSquare, TaskId::WaveCosine];

    /// The name used in YAML files, result files and reports.
    pub fn name(self) -> &'static str {
        match self {
            TaskId::WaveSquare => "wave_square",
            TaskId::WaveCosine => "wave_cosine",
        }
    }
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
pub fn make(task: TaskId, params: &TaskParams) -> Box<dyn Env> {
    match task {
        TaskId::WaveSquare => Box::new(WaveTracking::new(WaveShape::Square, params.wave.clone())),
        TaskId::WaveCosine => Box::new(WaveTracking::new(WaveShape::Cosine, params.wave.clone())),
    }
}
