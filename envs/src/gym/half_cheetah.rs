//! `HalfCheetah-v5` (gymnasium `half_cheetah_v5.py`, default arguments): run
//! forward; reward `x_velocity − 0.1·|a|²`; never terminates.
use rand::distr::{Distribution, Uniform};
use rand_distr::StandardNormal;

use super::{GymMujoco, sum_of_squares};
use crate::{BoxSpec, Env, EnvError, EnvState, Step};

/// The model, under gymnasium's assets.
pub const XML: &str = "half_cheetah.xml";
/// Physics steps per agent step.
pub const FRAME_SKIP: usize = 5;
const FORWARD_REWARD_WEIGHT: f64 = 1.0;
const CTRL_COST_WEIGHT: f64 = 0.1;
const RESET_NOISE_SCALE: f64 = 0.1;

/// The half cheetah.
pub struct HalfCheetah {
    sim: GymMujoco,
    obs_spec: BoxSpec,
    act_spec: BoxSpec,
}

impl HalfCheetah {
    /// Loads `half_cheetah.xml` with frame skip 5.
    pub fn new() -> Result<Self, EnvError> {
        let sim = GymMujoco::load(XML, FRAME_SKIP)?;
        let dim = sim.init_qpos.len() - 1 + sim.init_qvel.len();
        let act_spec = sim.action_spec();
        Ok(Self { sim, obs_spec: BoxSpec::uniform(dim, f64::NEG_INFINITY, f64::INFINITY), act_spec })
    }

    /// `qpos` without the x position, then `qvel`.
    fn observation(&self) -> Vec<f64> {
        let d = self.sim.physics.data();
        d.qpos()[1..].iter().chain(d.qvel()).copied().collect()
    }
}

impl Env for HalfCheetah {
    fn observation_spec(&self) -> &BoxSpec {
        &self.obs_spec
    }

    fn action_spec(&self) -> &BoxSpec {
        &self.act_spec
    }

    /// `qpos = init + U(−0.1, 0.1)`, `qvel = init + 0.1·N(0, 1)`.
    fn reset(&mut self, seed: u64) -> Vec<f64> {
        let uniform = Uniform::new(-RESET_NOISE_SCALE, RESET_NOISE_SCALE).expect("valid range");
        self.sim.reset_with_noise(
            seed,
            |rng| uniform.sample(rng),
            |rng| {
                let z: f64 = StandardNormal.sample(rng);
                RESET_NOISE_SCALE * z
            },
        );
        self.observation()
    }

    fn step(&mut self, action: &[f64]) -> Step {
        let x_before = self.sim.physics.data().qpos()[0];
        let truncated = self.sim.do_simulation(action);
        let x_after = self.sim.physics.data().qpos()[0];
        let x_velocity = (x_after - x_before) / self.sim.dt();
        let forward = FORWARD_REWARD_WEIGHT * x_velocity;
        let ctrl_cost = CTRL_COST_WEIGHT * sum_of_squares(action);
        Step {
            obs: self.observation(),
            reward: forward - ctrl_cost,
            terminated: false,
            truncated,
            info: vec![("x_position", x_after), ("x_velocity", x_velocity), ("reward_forward", forward), ("reward_ctrl", -ctrl_cost)],
        }
    }

    fn time_limit(&self) -> usize {
        super::MAX_EPISODE_STEPS
    }

    fn control_timestep(&self) -> Option<f64> {
        Some(self.sim.dt())
    }

    fn state(&self) -> EnvState {
        self.sim.state()
    }
}
