//! Gymnasium MuJoCo tasks, with gymnasium 1.4.0's semantics
//! (`gymnasium/envs/mujoco/mujoco_env.py` and each task's `*_v5.py`, as
//! registered with `max_episode_steps = 1000`):
//!
//! * **Step.** `ctrl = action` unchanged (MuJoCo clamps to `ctrlrange` inside
//!   the actuator model; control costs see the raw action), `mj_step` ×
//!   `frame_skip`, then `mj_rnePostConstraint` so `cfrc_ext` and friends are
//!   current.
//! * **Reset.** `mj_resetData`, then the task's noise around the model's
//!   initial `qpos`/`qvel`, written with `set_state` (which runs `mj_forward`).
//!   The generator is this crate's PCG seeded by the reset seed, not numpy's.
//! * **Time limit.** 1000 steps, then `truncated` (gymnasium's `TimeLimit`,
//!   which sets it even on the step that also terminates).
//! * **Divergence.** As in gymnasium: nothing is checked; MuJoCo resets a
//!   state with bad accelerations itself and warns (the warning goes to the
//!   log, not to `MUJOCO_LOG.TXT`).
use rand::SeedableRng;
use rand_pcg::Pcg64;

use crate::EnvState;
use crate::physics::Physics;

pub mod half_cheetah;
pub mod humanoid;

/// Where gymnasium's model `xml` lies under the assets folder.
pub fn asset_path(xml: &str) -> String {
    format!("gymnasium/gymnasium/envs/mujoco/assets/{xml}")
}

/// gymnasium's `TimeLimit` for both v5 tasks.
pub const MAX_EPISODE_STEPS: usize = 1000;

/// What `MujocoEnv` holds for every gymnasium task.
pub struct GymMujoco {
    /// The simulation.
    pub physics: Physics,
    /// Physics steps per agent step.
    pub frame_skip: usize,
    /// `qpos` of the freshly loaded model (`init_qpos`).
    pub init_qpos: Vec<f64>,
    /// `qvel` of the freshly loaded model (`init_qvel`).
    pub init_qvel: Vec<f64>,
    /// Steps since reset (`TimeLimit._elapsed_steps`).
    pub elapsed: usize,
}

impl GymMujoco {
    /// Loads `xml` from gymnasium's assets.
    pub fn load(xml: &str, frame_skip: usize) -> Result<Self, crate::EnvError> {
        let physics = Physics::load(&asset_path(xml))?;
        let init_qpos = physics.data().qpos().to_vec();
        let init_qvel = physics.data().qvel().to_vec();
        Ok(Self { physics, frame_skip, init_qpos, init_qvel, elapsed: 0 })
    }

    /// `dt = timestep · frame_skip`, the agent's time step.
    pub fn dt(&self) -> f64 {
        self.physics.timestep() * self.frame_skip as f64
    }

    /// `mj_resetData` and the step counter.
    pub fn reset_data(&mut self) {
        self.physics.reset_data();
        self.elapsed = 0;
    }

    /// `MujocoEnv.reset`: `mj_resetData`, then `reset_model`'s noise around
    /// the initial state (each coordinate's draw from the seed's generator).
    pub fn reset_with_noise(&mut self, seed: u64, qpos_noise: impl Fn(&mut Pcg64) -> f64, qvel_noise: impl Fn(&mut Pcg64) -> f64) {
        let mut rng = Pcg64::seed_from_u64(seed);
        self.reset_data();
        let qpos: Vec<f64> = self.init_qpos.iter().map(|q| q + qpos_noise(&mut rng)).collect();
        let qvel: Vec<f64> = self.init_qvel.iter().map(|v| v + qvel_noise(&mut rng)).collect();
        self.set_state(&qpos, &qvel);
    }

    /// `MujocoEnv.set_state`: qpos and qvel, then `mj_forward`.
    pub fn set_state(&mut self, qpos: &[f64], qvel: &[f64]) {
        let d = self.physics.data_mut();
        d.qpos_mut().copy_from_slice(qpos);
        d.qvel_mut().copy_from_slice(qvel);
        d.forward();
    }

    /// `MujocoEnv.do_simulation`, and counts the step; returns `truncated`.
    pub fn do_simulation(&mut self, action: &[f64]) -> bool {
        let d = self.physics.data_mut();
        assert_eq!(action.len(), d.ctrl().len(), "action has {} values, the task has {} actuators", action.len(), d.ctrl().len());
        d.ctrl_mut().copy_from_slice(action);
        for _ in 0..self.frame_skip {
            d.step();
        }
        d.rne_post_constraint();
        self.elapsed += 1;
        self.elapsed >= MAX_EPISODE_STEPS
    }

    /// The full state (gymnasium tasks keep none outside the simulator).
    pub fn state(&self) -> EnvState {
        let d = self.physics.data();
        EnvState { qpos: d.qpos().to_vec(), qvel: d.qvel().to_vec(), act: d.act().to_vec(), ..EnvState::default() }
    }

    /// The actuator ranges, as gymnasium's action space.
    pub fn action_spec(&self) -> crate::BoxSpec {
        let m = self.physics.model();
        let (low, high) = m.actuator_ctrlrange().iter().map(|r| (r[0], r[1])).unzip();
        crate::BoxSpec { low, high }
    }
}

/// `np.sum(np.square(x))`.
pub(crate) fn sum_of_squares<'a>(x: impl IntoIterator<Item = &'a f64>) -> f64 {
    x.into_iter().map(|v| v * v).sum()
}
