//! `walker.run` (dm_control `suite/walker.py`, move speed 8 m/s): a planar
//! biped rewarded for standing tall, upright, and running forward.
use rand_pcg::Pcg64;

use super::{DmcTask, randomize_limited_and_rotational_joints};
use crate::physics::Physics;
use crate::rewards::{DEFAULT_VALUE_AT_MARGIN, Sigmoid, tolerance};

const STAND_HEIGHT: f64 = 1.2;
const RUN_SPEED: f64 = 8.0;

/// The run task.
pub struct WalkerRun {
    torso: usize,
    subtreelinvel: usize,
}

impl WalkerRun {
    /// Looks up the torso and its velocity sensor in the loaded model.
    pub fn new(physics: &Physics) -> Self {
        Self { torso: physics.body("torso"), subtreelinvel: physics.sensor_adr("torso_subtreelinvel") }
    }
}

impl DmcTask for WalkerRun {
    const XML: &'static str = "dm_control/dm_control/suite/walker.xml";
    const TIME_LIMIT: f64 = 25.0;
    const CONTROL_TIMESTEP: Option<f64> = Some(0.025);

    fn initialize_episode(&mut self, physics: &mut Physics, rng: &mut Pcg64) {
        randomize_limited_and_rotational_joints(physics, rng);
    }

    /// `orientations` (xx and xz of every body's `xmat` but the world's),
    /// `height` (torso z), `velocity` (qvel).
    fn observation(&self, physics: &Physics, out: &mut Vec<f64>) {
        let d = physics.data();
        for m in &d.xmat()[1..] {
            out.extend_from_slice(&[m[0], m[2]]);
        }
        out.push(d.xpos()[self.torso][2]);
        out.extend_from_slice(d.qvel());
    }

    fn reward(&self, physics: &Physics) -> f64 {
        let d = physics.data();
        let height = d.xpos()[self.torso][2];
        let standing = tolerance(height, (STAND_HEIGHT, f64::INFINITY), STAND_HEIGHT / 2.0, Sigmoid::Gaussian, DEFAULT_VALUE_AT_MARGIN);
        let upright = (1.0 + d.xmat()[self.torso][8]) / 2.0;
        let stand_reward = (3.0 * standing + upright) / 4.0;
        let speed = d.sensordata()[self.subtreelinvel];
        let move_reward = tolerance(speed, (RUN_SPEED, f64::INFINITY), RUN_SPEED / 2.0, Sigmoid::Linear, 0.5);
        stand_reward * (5.0 * move_reward + 1.0) / 6.0
    }
}
