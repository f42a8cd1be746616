//! `cartpole.swingup` (dm_control `suite/cartpole.py`, `Balance(swing_up=True, sparse=False)`):
//! swing the pole up from hanging down and balance it, the cart near the
//! centre, with little control and angular velocity.
use rand_pcg::Pcg64;

use super::{DmcTask, randn};
use crate::physics::{JointAddr, Physics};
use crate::rewards::{DEFAULT_VALUE_AT_MARGIN, Sigmoid, tolerance};

/// The swing-up task; one pole.
pub struct CartpoleSwingup {
    slider: JointAddr,
    hinge: JointAddr,
    pole: usize,
}

impl CartpoleSwingup {
    /// Looks up the joints and the pole body in the loaded model.
    pub fn new(physics: &Physics) -> Self {
        Self { slider: physics.joint("slider"), hinge: physics.joint("hinge_1"), pole: physics.body("pole_1") }
    }

    fn pole_angle_cosine(&self, physics: &Physics) -> f64 {
        physics.data().xmat()[self.pole][8] // zz
    }
}

impl DmcTask for CartpoleSwingup {
    const XML: &'static str = "dm_control/dm_control/suite/cartpole.xml";
    const TIME_LIMIT: f64 = 10.0;
    const CONTROL_TIMESTEP: Option<f64> = None;

    fn initialize_episode(&mut self, physics: &mut Physics, rng: &mut Pcg64) {
        let d = physics.data_mut();
        d.qpos_mut()[self.slider.qpos] = 0.01 * randn(rng);
        d.qpos_mut()[self.hinge.qpos] = std::f64::consts::PI + 0.01 * randn(rng);
        for v in d.qvel_mut() {
            *v = 0.01 * randn(rng);
        }
    }

    /// `position`: cart x, pole `xmat` zz and xz (cos and sin of the angle); `velocity`: qvel.
    fn observation(&self, physics: &Physics, out: &mut Vec<f64>) {
        let d = physics.data();
        let m = d.xmat()[self.pole];
        out.extend_from_slice(&[d.qpos()[self.slider.qpos], m[8], m[2]]);
        out.extend_from_slice(d.qvel());
    }

    fn reward(&self, physics: &Physics) -> f64 {
        let d = physics.data();
        let upright = (self.pole_angle_cosine(physics) + 1.0) / 2.0;
        let centered = (1.0 + tolerance(d.qpos()[self.slider.qpos], (0.0, 0.0), 2.0, Sigmoid::Gaussian, DEFAULT_VALUE_AT_MARGIN)) / 2.0;
        // The raw control, not the clamped one: the reference reads `data.ctrl`.
        let small_control = (4.0 + tolerance(d.ctrl()[0], (0.0, 0.0), 1.0, Sigmoid::Quadratic, 0.0)) / 5.0;
        let angular_vel = d.qvel()[self.hinge.dof];
        let small_velocity = (1.0 + tolerance(angular_vel, (0.0, 0.0), 5.0, Sigmoid::Gaussian, DEFAULT_VALUE_AT_MARGIN)) / 2.0;
        upright * small_control * small_velocity * centered
    }
}
