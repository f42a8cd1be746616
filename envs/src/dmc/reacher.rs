//! `reacher.easy` (dm_control `suite/reacher.py`, target size 0.05): bring the
//! two-link arm's fingertip onto a target placed at random in the plane.
use std::collections::BTreeMap;

use rand_pcg::Pcg64;

use super::{DmcTask, randomize_limited_and_rotational_joints, uniform};
use crate::physics::Physics;
use crate::rewards::{DEFAULT_VALUE_AT_MARGIN, Sigmoid, tolerance};

/// `_BIG_TARGET`, the easy variant's target radius.
const BIG_TARGET: f64 = 0.05;

/// The easy reacher; the target position is task state outside qpos.
pub struct ReacherEasy {
    target: usize,
    finger: usize,
    target_xy: [f64; 2],
}

impl ReacherEasy {
    /// Looks up the target and finger geoms in the loaded model.
    pub fn new(physics: &Physics) -> Self {
        Self { target: physics.geom("target"), finger: physics.geom("finger"), target_xy: [0.0; 2] }
    }

    fn finger_to_target(&self, physics: &Physics) -> [f64; 2] {
        let g = physics.data().geom_xpos();
        [g[self.target][0] - g[self.finger][0], g[self.target][1] - g[self.finger][1]]
    }

    fn place_target(&mut self, physics: &mut Physics, xy: [f64; 2]) {
        self.target_xy = xy;
        let z = physics.model().geom_pos()[self.target][2];
        physics.set_geom_pos(self.target, [xy[0], xy[1], z]);
    }
}

impl DmcTask for ReacherEasy {
    const XML: &'static str = "dm_control/dm_control/suite/reacher.xml";
    const TIME_LIMIT: f64 = 20.0;
    const CONTROL_TIMESTEP: Option<f64> = None;

    fn initialize_episode(&mut self, physics: &mut Physics, rng: &mut Pcg64) {
        physics.set_geom_radius(self.target, BIG_TARGET);
        randomize_limited_and_rotational_joints(physics, rng);
        let angle = uniform(rng, 0.0, 2.0 * std::f64::consts::PI);
        let radius = uniform(rng, 0.05, 0.20);
        self.place_target(physics, [radius * angle.sin(), radius * angle.cos()]);
    }

    /// `position` (qpos), `to_target` (target − finger, x and y), `velocity` (qvel).
    fn observation(&self, physics: &Physics, out: &mut Vec<f64>) {
        out.extend_from_slice(physics.data().qpos());
        out.extend_from_slice(&self.finger_to_target(physics));
        out.extend_from_slice(physics.data().qvel());
    }

    fn reward(&self, physics: &Physics) -> f64 {
        let size = physics.model().geom_size();
        let radii = size[self.target][0] + size[self.finger][0];
        let [dx, dy] = self.finger_to_target(physics);
        tolerance((dx * dx + dy * dy).sqrt(), (0.0, radii), 0.0, Sigmoid::Gaussian, DEFAULT_VALUE_AT_MARGIN)
    }

    fn extra(&self) -> BTreeMap<String, f64> {
        [("target_x".to_owned(), self.target_xy[0]), ("target_y".to_owned(), self.target_xy[1])].into()
    }

    fn set_extra(&mut self, physics: &mut Physics, extra: &BTreeMap<String, f64>) {
        physics.set_geom_radius(self.target, BIG_TARGET);
        self.place_target(physics, [extra["target_x"], extra["target_y"]]);
    }
}
