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

pub mod car_racing;
pub mod dmc;
pub mod gym;
pub mod physics;
pub mod rewards;
pub mod wave;

use serde::{Deserialize, Serialize};

pub use physics::mujoco_version;
pub use wave::{ReferencePolicy, WaveParams, WaveShape, WaveState, WaveTracking};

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
        x.iter().zip(self.low.iter().zip(&self.high)).map(|(v, (lo, hi))| v.clamp(*lo, *hi)).collect()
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
    /// Shape and bounds of actions. What happens outside the bounds is the
    /// reference's choice, documented per task: the wave task clips; the
    /// MuJoCo tasks pass the action to `ctrl` unchanged, as dm_control and
    /// gymnasium do.
    fn action_spec(&self) -> &BoxSpec;
    /// Starts a new episode; the seed fixes all of its randomness.
    fn reset(&mut self, seed: u64) -> Vec<f64>;
    /// Applies one action.
    fn step(&mut self, action: &[f64]) -> Step;
    /// Steps in one episode before `truncated` is set.
    fn time_limit(&self) -> usize;
    /// The simulator state, for checking against a reference implementation.
    fn state(&self) -> EnvState;
    /// Seconds of simulated time per agent step (dm_control's
    /// `control_timestep()`, gymnasium's `dt`); `None` for a task without
    /// time (the wave task advances one sample per step).
    fn control_timestep(&self) -> Option<f64> {
        None
    }
    /// For pixel observations, how the observation's values are laid out;
    /// `None` for state observations.
    fn image_shape(&self) -> Option<ImageShape> {
        None
    }
}

/// The layout of a pixel observation: `frames` images, oldest first, each
/// `height × width × channels` row-major, values the integers 0–255.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct ImageShape {
    /// Stacked frames.
    pub frames: usize,
    /// Rows of one frame.
    pub height: usize,
    /// Columns of one frame.
    pub width: usize,
    /// Channels of one pixel.
    pub channels: usize,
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

/// The tasks of the paper, by the names the YAML uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TaskId {
    /// Tracking a square wave ([`WaveTracking`]).
    WaveSquare,
    /// Tracking a cosine wave ([`WaveTracking`]).
    WaveCosine,
    /// DMControl cartpole-swingup ([`dmc::cartpole`]).
    CartpoleSwingup,
    /// DMControl reacher-easy ([`dmc::reacher`]).
    ReacherEasy,
    /// DMControl ball_in_cup-catch ([`dmc::ball_in_cup`]).
    BallInCupCatch,
    /// DMControl walker-run ([`dmc::walker`]).
    WalkerRun,
    /// Gymnasium HalfCheetah-v5 ([`gym::half_cheetah`]).
    HalfCheetah,
    /// Gymnasium Humanoid-v5 ([`gym::humanoid`]).
    Humanoid,
    /// Gymnasium CarRacing-v3 from pixels, on one map ([`car_racing::task`]).
    CarRacing,
}

/// Shape of a task, known without building it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TaskShape {
    /// Observation dimensions (dm_control's observation dict flattened; gymnasium's default observation).
    pub obs_dim: usize,
    /// Action dimensions.
    pub act_dim: usize,
    /// Steps per episode.
    pub episode_length: usize,
}

impl TaskId {
    /// Every task, in the order reports list them.
    pub const ALL: [TaskId; 9] = [
        TaskId::WaveSquare,
        TaskId::WaveCosine,
        TaskId::ReacherEasy,
        TaskId::CartpoleSwingup,
        TaskId::WalkerRun,
        TaskId::BallInCupCatch,
        TaskId::HalfCheetah,
        TaskId::Humanoid,
        TaskId::CarRacing,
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
            TaskId::CarRacing => "car_racing",
        }
    }

    /// The name the paper's tables and figures print.
    pub fn paper_label(self) -> &'static str {
        match self {
            TaskId::WaveSquare => "Square Wave",
            TaskId::WaveCosine => "Cosine Wave",
            TaskId::ReacherEasy => "Reacher",
            TaskId::CartpoleSwingup => "Cartpole",
            TaskId::WalkerRun => "Walker",
            TaskId::BallInCupCatch => "Ball-In-Cup",
            TaskId::HalfCheetah => "Half-Cheetah",
            TaskId::Humanoid => "Humanoid",
            TaskId::CarRacing => "Car Racing",
        }
    }

    /// The returns an episode can have, where the task bounds them:
    /// dm_control's rewards lie in [0, 1] per step (`rewards.tolerance` and
    /// its products), so an episode's return lies in [0, its length]. The
    /// wave and gymnasium tasks have no bound on both sides.
    pub fn return_range(self) -> Option<(f64, f64)> {
        match self {
            TaskId::CartpoleSwingup | TaskId::ReacherEasy | TaskId::BallInCupCatch | TaskId::WalkerRun => Some((0.0, self.shape().episode_length as f64)),
            TaskId::WaveSquare | TaskId::WaveCosine | TaskId::HalfCheetah | TaskId::Humanoid | TaskId::CarRacing => None,
        }
    }

    /// Shape.
    pub fn shape(self) -> TaskShape {
        let s = |obs_dim, act_dim, episode_length| TaskShape { obs_dim, act_dim, episode_length };
        match self {
            TaskId::WaveSquare | TaskId::WaveCosine => s(2, 1, 200),
            TaskId::CartpoleSwingup => s(5, 1, 1000),
            TaskId::ReacherEasy => s(6, 2, 1000),
            TaskId::BallInCupCatch => s(8, 2, 1000),
            TaskId::WalkerRun => s(24, 6, 1000),
            TaskId::HalfCheetah => s(17, 6, 1000),
            TaskId::Humanoid => s(348, 17, 1000),
            // With the default parameters: 3 stacked frames.
            TaskId::CarRacing => s(3 * car_racing::task::FRAME_LEN, 3, 500),
        }
    }
}

/// Why [`make`] could not build a task.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum EnvError {
    /// A model file is missing or does not load.
    #[error("MuJoCo model: {0}")]
    Assets(String),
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
    /// Parameters of CarRacing (left out of result files while they are the defaults, so
    /// that the other tasks' files stay as they were).
    #[serde(skip_serializing_if = "car_racing::task::CarRacingParams::is_default")]
    pub car_racing: car_racing::task::CarRacingParams,
}

/// Builds the environment for `task`.
pub fn make(task: TaskId, params: &TaskParams) -> Result<Box<dyn Env>, EnvError> {
    Ok(match task {
        TaskId::WaveSquare => Box::new(WaveTracking::new(WaveShape::Square, params.wave.clone())),
        TaskId::WaveCosine => Box::new(WaveTracking::new(WaveShape::Cosine, params.wave.clone())),
        TaskId::CartpoleSwingup => Box::new(dmc::DmcEnv::new(dmc::cartpole::CartpoleSwingup::new)?),
        TaskId::ReacherEasy => Box::new(dmc::DmcEnv::new(dmc::reacher::ReacherEasy::new)?),
        TaskId::BallInCupCatch => Box::new(dmc::DmcEnv::new(dmc::ball_in_cup::BallInCupCatch::new)?),
        TaskId::WalkerRun => Box::new(dmc::DmcEnv::new(dmc::walker::WalkerRun::new)?),
        TaskId::HalfCheetah => Box::new(gym::half_cheetah::HalfCheetah::new()?),
        TaskId::Humanoid => Box::new(gym::humanoid::Humanoid::new()?),
        TaskId::CarRacing => {
            car_racing::render::score_font()?;
            Box::new(car_racing::task::CarRacingTask::new(params.car_racing.clone()))
        }
    })
}

/// The bare simulation behind a MuJoCo task, freshly loaded, and its physics
/// steps per agent step: what `bench-suite bench env` times as the floor
/// (`mj_step` × substeps, nothing else). `None` for tasks without MuJoCo.
pub fn raw_simulation(task: TaskId) -> Result<Option<(physics::Physics, usize)>, EnvError> {
    use dmc::DmcTask;
    fn dmc<T: DmcTask>() -> Result<Option<(physics::Physics, usize)>, EnvError> {
        let p = physics::Physics::load(T::XML)?;
        let n = dmc::n_sub_steps::<T>(&p);
        Ok(Some((p, n)))
    }
    let gym = |xml: &str, skip| Ok(Some((physics::Physics::load(&gym::asset_path(xml))?, skip)));
    match task {
        TaskId::WaveSquare | TaskId::WaveCosine | TaskId::CarRacing => Ok(None),
        TaskId::CartpoleSwingup => dmc::<dmc::cartpole::CartpoleSwingup>(),
        TaskId::ReacherEasy => dmc::<dmc::reacher::ReacherEasy>(),
        TaskId::BallInCupCatch => dmc::<dmc::ball_in_cup::BallInCupCatch>(),
        TaskId::WalkerRun => dmc::<dmc::walker::WalkerRun>(),
        TaskId::HalfCheetah => gym(gym::half_cheetah::XML, gym::half_cheetah::FRAME_SKIP),
        TaskId::Humanoid => gym(gym::humanoid::XML, gym::humanoid::FRAME_SKIP),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_task_builds_with_the_shape_it_declares() {
        for task in TaskId::ALL {
            let mut env = make(task, &TaskParams::default()).unwrap();
            let shape = task.shape();
            let obs = env.reset(1);
            assert_eq!(obs.len(), shape.obs_dim, "{task}");
            assert_eq!(env.observation_spec().dim(), shape.obs_dim, "{task}");
            assert_eq!(env.action_spec().dim(), shape.act_dim, "{task}");
            assert_eq!(env.time_limit(), shape.episode_length, "{task}");
        }
    }

    #[test]
    fn every_task_has_its_references_control_timestep() {
        // dm_control: cartpole and reacher act every physics step of their XML (0.01 s, 0.02 s), ball_in_cup and walker
        // set control_timestep 0.02 s and 0.025 s; gymnasium: dt = timestep · frame_skip, HalfCheetah 0.01 · 5 and
        // Humanoid 0.003 · 5; CarRacing: 1/50 s a frame, two frames an action here.
        let want = [
            (TaskId::WaveSquare, None),
            (TaskId::WaveCosine, None),
            (TaskId::CartpoleSwingup, Some(0.01)),
            (TaskId::ReacherEasy, Some(0.02)),
            (TaskId::BallInCupCatch, Some(0.02)),
            (TaskId::WalkerRun, Some(0.025)),
            (TaskId::HalfCheetah, Some(0.05)),
            (TaskId::Humanoid, Some(0.015)),
            (TaskId::CarRacing, Some(0.04)),
        ];
        assert_eq!(want.len(), TaskId::ALL.len());
        for (task, dt) in want {
            let got = make(task, &TaskParams::default()).unwrap().control_timestep();
            match (got, dt) {
                (Some(g), Some(w)) => assert!((g - w).abs() < 1e-12, "{task}: {g} s, want {w} s"),
                (g, w) => assert_eq!(g, w, "{task}"),
            }
        }
    }

    #[test]
    fn same_seed_same_episode_and_seeds_differ() {
        for task in TaskId::ALL {
            let mut env = make(task, &TaskParams::default()).unwrap();
            let a = env.reset(3);
            let state = env.state();
            let action: Vec<f64> = env.action_spec().high.iter().map(|h| 0.5 * h.min(1.0)).collect();
            let sa = env.step(&action);
            let b = env.reset(3);
            assert_eq!(a, b, "{task}");
            assert_eq!(state, env.state(), "{task}");
            assert_eq!(sa, env.step(&action), "{task}");
            // CarRacing trains on one map: its resets are alike by design (car_racing::task's tests).
            assert!(task == TaskId::CarRacing || (4..12).any(|s| env.reset(s) != a), "{task}: every seed starts alike");
        }
    }

    #[test]
    fn dmc_tasks_truncate_at_1000_steps_and_never_terminate() {
        for task in [TaskId::CartpoleSwingup, TaskId::ReacherEasy, TaskId::BallInCupCatch, TaskId::WalkerRun] {
            let mut env = make(task, &TaskParams::default()).unwrap();
            env.reset(0);
            let zero = vec![0.0; env.action_spec().dim()];
            for t in 1..=1000 {
                let s = env.step(&zero);
                assert!(!s.terminated, "{task}");
                assert_eq!(s.truncated, t == 1000, "{task} step {t}");
                assert!((0.0..=1.0).contains(&s.reward), "{task}: dm_control rewards lie in [0, 1], got {}", s.reward);
            }
        }
    }

    #[test]
    fn cartpole_starts_hanging_down_and_scores_almost_nothing_there() {
        let mut env = make(TaskId::CartpoleSwingup, &TaskParams::default()).unwrap();
        let obs = env.reset(0);
        // position: cart x ≈ 0, cos(angle) ≈ −1 (pole down), sin ≈ 0.
        assert!(obs[0].abs() < 0.05 && obs[1] < -0.99 && obs[2].abs() < 0.1, "{obs:?}");
        let s = env.step(&[0.0]);
        assert!(s.reward < 1e-3, "upright = (cos + 1) / 2 ≈ 0: {}", s.reward);
    }

    #[test]
    fn out_of_range_actions_are_clamped_by_mujoco_but_cost_in_the_reward() {
        // The same state with ctrl 1 and ctrl 5 moves identically (MuJoCo
        // clamps to ctrlrange), but the raw 5 stays in `ctrl`, where
        // cartpole's small_control reads it.
        let mut env = dmc::DmcEnv::new(dmc::cartpole::CartpoleSwingup::new).unwrap();
        env.reset(0);
        let a = env.step(&[1.0]);
        env.reset(0);
        let b = env.step(&[5.0]);
        assert_eq!(a.obs, b.obs);
        assert_eq!(env.physics().data().ctrl()[0], 5.0);
        // gymnasium: the control cost is on the raw action too.
        let mut env = make(TaskId::HalfCheetah, &TaskParams::default()).unwrap();
        env.reset(0);
        let a = env.step(&[1.0; 6]);
        env.reset(0);
        let b = env.step(&[3.0; 6]);
        assert_eq!(a.obs, b.obs);
        let ctrl = |s: &Step| s.info.iter().find(|(k, _)| *k == "reward_ctrl").unwrap().1;
        assert!((ctrl(&a) - -0.6).abs() < 1e-12 && (ctrl(&b) - -5.4).abs() < 1e-12);
    }

    #[test]
    fn humanoid_falls_and_terminates_when_unpowered() {
        let mut env = make(TaskId::Humanoid, &TaskParams::default()).unwrap();
        env.reset(0);
        let zero = vec![0.0; 17];
        let steps = (1..=1000).find(|_| env.step(&zero).terminated).expect("falls within an episode");
        assert!((5..200).contains(&steps), "fell after {steps} steps");
    }

    #[test]
    fn reacher_keeps_its_target_in_the_state_and_restores_it() {
        let mut env = dmc::DmcEnv::new(dmc::reacher::ReacherEasy::new).unwrap();
        let obs = env.reset(5);
        let state = env.state();
        let (x, y) = (state.extra["target_x"], state.extra["target_y"]);
        let r = (x * x + y * y).sqrt();
        assert!((0.05..=0.20).contains(&r), "target radius {r}");
        env.reset(6);
        assert_eq!(env.set_initial_state(&state), obs);
    }
}

#[cfg(test)]
mod divergence_tests {
    use super::*;

    #[test]
    fn a_step_that_raises_a_mujoco_warning_ends_the_dmc_episode() {
        // dm_control raises PhysicsError here; the suite truncates and says so.
        let mut env = make(TaskId::CartpoleSwingup, &TaskParams::default()).unwrap();
        env.reset(0);
        assert!(env.step(&[0.3]).info.is_empty());
        let s = env.step(&[f64::NAN]);
        assert!(s.truncated && !s.terminated);
        assert_eq!(s.info, vec![("physics_error", 1.0)]);
        // The next episode starts clean.
        env.reset(1);
        let s = env.step(&[0.3]);
        assert!(!s.truncated && s.info.is_empty());
    }
}
