//! `Humanoid-v5` (gymnasium `humanoid_v5.py`, default arguments): walk
//! forward without falling. Reward `1.25·v_x(com) + 5·healthy − 0.1·|ctrl|²
//! − min(5e-7·|cfrc_ext|², 10)`; terminates when the torso height leaves
//! (1, 2). The observation is the default 348: qpos without x/y, qvel, and
//! `cinert`, `cvel`, `qfrc_actuator` (actuated dofs) and `cfrc_ext` of every
//! body but the world.
use rand::distr::{Distribution, Uniform};

use super::{GymMujoco, sum_of_squares};
use crate::{BoxSpec, Env, EnvError, EnvState, Step};

/// The model, under gymnasium's assets.
pub const XML: &str = "humanoid.xml";
/// Physics steps per agent step.
pub const FRAME_SKIP: usize = 5;
const FORWARD_REWARD_WEIGHT: f64 = 1.25;
const CTRL_COST_WEIGHT: f64 = 0.1;
const CONTACT_COST_WEIGHT: f64 = 5e-7;
const CONTACT_COST_MAX: f64 = 10.0;
const HEALTHY_REWARD: f64 = 5.0;
const HEALTHY_Z_RANGE: (f64, f64) = (1.0, 2.0);
const RESET_NOISE_SCALE: f64 = 1e-2;

/// The humanoid.
pub struct Humanoid {
    sim: GymMujoco,
    obs_spec: BoxSpec,
    act_spec: BoxSpec,
    total_mass: f64,
}

impl Humanoid {
    /// Loads `humanoid.xml` with frame skip 5.
    pub fn new() -> Result<Self, EnvError> {
        let mut sim = GymMujoco::load(XML, FRAME_SKIP)?;
        sim.physics.data_mut().forward();
        let total_mass = sim.physics.model().body_mass().iter().sum();
        let act_spec = sim.action_spec();
        let mut env = Self { sim, obs_spec: BoxSpec::uniform(0, 0.0, 0.0), act_spec, total_mass };
        env.obs_spec = BoxSpec::uniform(env.observation().len(), f64::NEG_INFINITY, f64::INFINITY);
        Ok(env)
    }

    /// `mass_center`: the mass-weighted mean of the bodies' centres of mass, x and y.
    fn mass_center(&self) -> [f64; 2] {
        let m = self.sim.physics.model().body_mass();
        let xipos = self.sim.physics.data().xipos();
        let mut num = [0.0; 2];
        for (mass, p) in m.iter().zip(xipos) {
            num[0] += mass * p[0];
            num[1] += mass * p[1];
        }
        [num[0] / self.total_mass, num[1] / self.total_mass]
    }

    fn is_healthy(&self) -> bool {
        let z = self.sim.physics.data().qpos()[2];
        HEALTHY_Z_RANGE.0 < z && z < HEALTHY_Z_RANGE.1
    }

    fn observation(&self) -> Vec<f64> {
        let d = self.sim.physics.data();
        let mut obs = Vec::with_capacity(self.obs_spec.dim());
        obs.extend_from_slice(&d.qpos()[2..]);
        obs.extend_from_slice(d.qvel());
        obs.extend(d.cinert()[1..].iter().flatten());
        obs.extend(d.cvel()[1..].iter().flatten());
        obs.extend_from_slice(&d.qfrc_actuator()[6..]);
        obs.extend(d.cfrc_ext()[1..].iter().flatten());
        obs
    }
}

impl Env for Humanoid {
    fn observation_spec(&self) -> &BoxSpec {
        &self.obs_spec
    }

    fn action_spec(&self) -> &BoxSpec {
        &self.act_spec
    }

    /// `qpos = init + U(−0.01, 0.01)` (the quaternion too, unnormalised, as
    /// the reference does), `qvel = init + U(−0.01, 0.01)`.
    fn reset(&mut self, seed: u64) -> Vec<f64> {
        let uniform = Uniform::new(-RESET_NOISE_SCALE, RESET_NOISE_SCALE).expect("valid range");
        self.sim.reset_with_noise(seed, |rng| uniform.sample(rng), |rng| uniform.sample(rng));
        self.observation()
    }

    fn step(&mut self, action: &[f64]) -> Step {
        let before = self.mass_center();
        let truncated = self.sim.do_simulation(action);
        let after = self.mass_center();
        let dt = self.sim.dt();
        let (x_velocity, y_velocity) = ((after[0] - before[0]) / dt, (after[1] - before[1]) / dt);
        let d = self.sim.physics.data();
        let healthy = self.is_healthy();
        let forward = FORWARD_REWARD_WEIGHT * x_velocity;
        let survive = if healthy { HEALTHY_REWARD } else { 0.0 };
        let ctrl_cost = CTRL_COST_WEIGHT * sum_of_squares(d.ctrl());
        let contact_cost = (CONTACT_COST_WEIGHT * sum_of_squares(d.cfrc_ext().iter().flatten())).min(CONTACT_COST_MAX);
        let reward = (forward + survive) - (ctrl_cost + contact_cost);
        let (x, y) = (d.qpos()[0], d.qpos()[1]);
        Step {
            obs: self.observation(),
            reward,
            terminated: !healthy,
            truncated,
            info: vec![
                ("x_position", x),
                ("y_position", y),
                ("distance_from_origin", (x * x + y * y).sqrt()),
                ("x_velocity", x_velocity),
                ("y_velocity", y_velocity),
                ("reward_survive", survive),
                ("reward_forward", forward),
                ("reward_ctrl", -ctrl_cost),
                ("reward_contact", -contact_cost),
            ],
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
