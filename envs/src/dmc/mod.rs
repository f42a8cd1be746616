//! DeepMind Control Suite tasks, with dm_control 1.0.50's semantics
//! (`dm_control/rl/control.py`, `suite/base.py`, `mujoco/engine.py`):
//!
//! * **Step.** The action is written to `ctrl` unchanged: MuJoCo clamps it to
//!   the actuator's `ctrlrange` when computing forces, while rewards that read
//!   the control (cartpole's `small_control`) see the raw value. The physics
//!   then advances `n_sub_steps` with dm_control's *legacy step*: for Euler,
//!   `mj_step2` (finishing the `mj_step1` already done), `mj_step × (n − 1)`,
//!   then `mj_step1`, so positions and velocities are current when the
//!   observation is read; for RK4, `mj_step × n` then `mj_step1`.
//! * **Reset.** `mj_resetData`, `mj_forward` with actuation disabled, the
//!   task's randomisation, `mj_forward` with actuation disabled again. The
//!   distributions are dm_control's; the generator is this crate's PCG
//!   seeded by the reset seed (numpy's `RandomState` is not reproduced: parity
//!   is checked by putting the reference into our initial state).
//! * **Time limit.** `time_limit / (timestep · n_sub_steps)` steps (1000 for
//!   all four tasks), then `truncated`; none of them terminates.
//! * **Divergence.** dm_control raises `PhysicsError` when a step raises any
//!   MuJoCo warning (bad qacc, full contact buffer, ...). Here the episode
//!   ends with `truncated = true` and `info["physics_error"] = 1`: the state
//!   is not an MDP terminal, and MuJoCo has already reset it.
//! * **Observation.** dm_control's `OrderedDict` flattened in key order.
use std::collections::BTreeMap;

use rand::SeedableRng;
use rand::distr::{Distribution, Uniform};
use rand_distr::StandardNormal;
use rand_pcg::Pcg64;

use crate::physics::{JointKind, Physics};
use crate::{BoxSpec, Env, EnvError, EnvState, Step};

pub mod ball_in_cup;
pub mod cartpole;
pub mod reacher;
pub mod walker;

/// The MuJoCo actuator range dm_control reports for unlimited actuators (`mjMAXVAL`).
const MJ_MAXVAL: f64 = 1e10;

/// What a dm_control task adds to the shared environment loop.
pub trait DmcTask: Send {
    /// The MJCF file under the assets folder.
    const XML: &'static str;
    /// Episode length in simulated seconds (`_DEFAULT_TIME_LIMIT`).
    const TIME_LIMIT: f64;
    /// Seconds per agent step, or `None` for one physics step (`control_timestep`).
    const CONTROL_TIMESTEP: Option<f64>;
    /// Randomises the initial state (`Task.initialize_episode`).
    fn initialize_episode(&mut self, physics: &mut Physics, rng: &mut Pcg64);
    /// Appends the flattened observation (`Task.get_observation`).
    fn observation(&self, physics: &Physics, out: &mut Vec<f64>);
    /// The reward of the current state (`Task.get_reward`).
    fn reward(&self, physics: &Physics) -> f64;
    /// Task state outside qpos/qvel/act (e.g. a target position).
    fn extra(&self) -> BTreeMap<String, f64> {
        BTreeMap::new()
    }
    /// Puts task state back from [`DmcTask::extra`] (used by tests).
    fn set_extra(&mut self, _physics: &mut Physics, _extra: &BTreeMap<String, f64>) {}
}

/// A dm_control task behind [`Env`].
pub struct DmcEnv<T: DmcTask> {
    physics: Physics,
    task: T,
    n_sub_steps: usize,
    step_limit: f64,
    step_count: usize,
    obs_spec: BoxSpec,
    act_spec: BoxSpec,
}

/// Physics steps per agent step of task `T`, as [`DmcEnv`] computes them.
pub fn n_sub_steps<T: DmcTask>(physics: &Physics) -> usize {
    T::CONTROL_TIMESTEP.map_or(1, |c| compute_n_steps(c, physics.timestep()))
}

/// `control.compute_n_steps`: the control timestep must be a whole number of physics steps.
fn compute_n_steps(control_timestep: f64, physics_timestep: f64) -> usize {
    let ratio = control_timestep / physics_timestep;
    assert!(
        control_timestep >= physics_timestep && (ratio - ratio.round()).abs() <= 1e-8,
        "control timestep {control_timestep} is not a multiple of {physics_timestep}"
    );
    ratio.round() as usize
}

impl<T: DmcTask> DmcEnv<T> {
    /// Loads the task's model and builds the task from it (name lookups);
    /// call [`Env::reset`] before stepping.
    pub fn new(build: impl FnOnce(&Physics) -> T) -> Result<Self, EnvError> {
        let mut physics = Physics::load(T::XML)?;
        let task = build(&physics);
        let n_sub_steps = n_sub_steps::<T>(&physics);
        let step_limit = T::TIME_LIMIT / (physics.timestep() * n_sub_steps as f64);
        let m = physics.model();
        let nu = m.ffi().nu as usize;
        let (low, high) = (0..nu)
            .map(|i| if m.actuator_ctrllimited()[i] { (m.actuator_ctrlrange()[i][0], m.actuator_ctrlrange()[i][1]) } else { (-MJ_MAXVAL, MJ_MAXVAL) })
            .unzip();
        let act_spec = BoxSpec { low, high };
        physics.forward_without_actuation();
        let mut obs = Vec::new();
        task.observation(&physics, &mut obs);
        let obs_spec = BoxSpec::uniform(obs.len(), f64::NEG_INFINITY, f64::INFINITY);
        Ok(Self { physics, task, n_sub_steps, step_limit, step_count: 0, obs_spec, act_spec })
    }

    /// The physics, for tests and benchmarks.
    pub fn physics(&self) -> &Physics {
        &self.physics
    }

    /// Physics steps per agent step.
    pub fn n_sub_steps(&self) -> usize {
        self.n_sub_steps
    }

    fn observe(&self) -> Vec<f64> {
        let mut obs = Vec::with_capacity(self.obs_spec.dim());
        self.task.observation(&self.physics, &mut obs);
        obs
    }

    /// Puts the environment into `state` as a fresh episode (dm_control's
    /// `reset_context` with the state written inside it).
    pub fn set_initial_state(&mut self, state: &EnvState) -> Vec<f64> {
        self.physics.reset_data();
        self.physics.forward_without_actuation();
        let d = self.physics.data_mut();
        d.qpos_mut().copy_from_slice(&state.qpos);
        d.qvel_mut().copy_from_slice(&state.qvel);
        d.act_mut().copy_from_slice(&state.act);
        self.task.set_extra(&mut self.physics, &state.extra);
        self.physics.forward_without_actuation();
        self.step_count = 0;
        self.observe()
    }

    fn physics_step(&mut self) {
        let rk4 = self.physics.is_rk4();
        let d = self.physics.data_mut();
        if rk4 {
            for _ in 0..self.n_sub_steps {
                d.step();
            }
        } else {
            d.step2();
            for _ in 1..self.n_sub_steps {
                d.step();
            }
        }
        d.step1();
    }
}

impl<T: DmcTask> Env for DmcEnv<T> {
    fn observation_spec(&self) -> &BoxSpec {
        &self.obs_spec
    }

    fn action_spec(&self) -> &BoxSpec {
        &self.act_spec
    }

    fn reset(&mut self, seed: u64) -> Vec<f64> {
        let mut rng = Pcg64::seed_from_u64(seed);
        self.physics.reset_data();
        self.physics.forward_without_actuation();
        self.task.initialize_episode(&mut self.physics, &mut rng);
        self.physics.forward_without_actuation();
        self.physics.mark_warnings();
        self.step_count = 0;
        self.observe()
    }

    fn step(&mut self, action: &[f64]) -> Step {
        let ctrl = self.physics.data_mut().ctrl_mut();
        assert_eq!(action.len(), ctrl.len(), "action has {} values, the task has {} actuators", action.len(), ctrl.len());
        ctrl.copy_from_slice(action);
        self.physics.mark_warnings();
        self.physics_step();
        let diverged = !self.physics.new_warnings().is_empty();
        let reward = self.task.reward(&self.physics);
        let obs = self.observe();
        self.step_count += 1;
        let mut info = Vec::new();
        if diverged {
            info.push(("physics_error", 1.0));
        }
        Step { obs, reward, terminated: false, truncated: self.step_count as f64 >= self.step_limit || diverged, info }
    }

    fn time_limit(&self) -> usize {
        self.step_limit.ceil() as usize
    }

    fn control_timestep(&self) -> Option<f64> {
        Some(self.physics.timestep() * self.n_sub_steps as f64)
    }

    fn state(&self) -> EnvState {
        let d = self.physics.data();
        EnvState { qpos: d.qpos().to_vec(), qvel: d.qvel().to_vec(), act: d.act().to_vec(), extra: self.task.extra() }
    }
}

/// `randomizers.randomize_limited_and_rotational_joints`: limited hinges and
/// slides uniform in their range, unlimited hinges uniform in [−π, π], ball
/// joints uniform on the (limited) sphere of rotations, free joints' rotation
/// from normalised `rand(4)` (dm_control's documented quirk); translations of
/// free joints and unlimited slides are left alone.
pub fn randomize_limited_and_rotational_joints(physics: &mut Physics, rng: &mut Pcg64) {
    let unit = Uniform::new(0.0f64, 1.0).expect("valid range");
    let joints = physics.joints();
    let qpos = physics.data_mut().qpos_mut();
    for (kind, limited, [lo, hi], adr) in joints {
        match (kind, limited) {
            (JointKind::Hinge | JointKind::Slide, true) => qpos[adr] = uniform(rng, lo, hi),
            (JointKind::Hinge, false) => qpos[adr] = uniform(rng, -std::f64::consts::PI, std::f64::consts::PI),
            (JointKind::Ball, true) => {
                let axis: [f64; 3] = std::array::from_fn(|_| StandardNormal.sample(rng));
                let norm = axis.iter().map(|a| a * a).sum::<f64>().sqrt();
                let angle = unit.sample(rng) * hi;
                let (s, c) = (angle / 2.0).sin_cos();
                qpos[adr..adr + 4].copy_from_slice(&[c, s * axis[0] / norm, s * axis[1] / norm, s * axis[2] / norm]);
            }
            (JointKind::Ball, false) | (JointKind::Free, _) => {
                let q: [f64; 4] = std::array::from_fn(|_| if kind == JointKind::Ball { StandardNormal.sample(rng) } else { unit.sample(rng) });
                let norm = q.iter().map(|a| a * a).sum::<f64>().sqrt();
                let start = if kind == JointKind::Ball { adr } else { adr + 3 };
                for (i, v) in q.iter().enumerate() {
                    qpos[start + i] = v / norm;
                }
            }
            (JointKind::Slide, false) => {}
        }
    }
}

/// One standard normal draw (numpy's `randn()`).
pub(crate) fn randn(rng: &mut Pcg64) -> f64 {
    StandardNormal.sample(rng)
}

/// A uniform draw in `[low, high)`, as numpy's `uniform(low, high)`.
pub(crate) fn uniform(rng: &mut Pcg64, low: f64, high: f64) -> f64 {
    low + (high - low) * Uniform::new(0.0f64, 1.0).expect("valid range").sample(rng)
}
