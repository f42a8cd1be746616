//! `ball_in_cup.catch` (dm_control `suite/ball_in_cup.py`): swing a ball on a
//! string into the cup; reward 1 while the ball is inside it.
use rand_pcg::Pcg64;

use super::{DmcTask, uniform};
use crate::physics::{JointAddr, Physics};

/// The catch task.
pub struct BallInCupCatch {
    ball_x: JointAddr,
    ball_z: JointAddr,
    target: usize,
    ball_body: usize,
    ball_geom: usize,
}

impl BallInCupCatch {
    /// Looks up the ball joints, the target site and the ball in the loaded model.
    pub fn new(physics: &Physics) -> Self {
        Self {
            ball_x: physics.joint("ball_x"),
            ball_z: physics.joint("ball_z"),
            target: physics.site("target"),
            ball_body: physics.body("ball"),
            ball_geom: physics.geom("ball"),
        }
    }
}

impl DmcTask for BallInCupCatch {
    const XML: &'static str = "dm_control/dm_control/suite/ball_in_cup.xml";
    const TIME_LIMIT: f64 = 20.0;
    const CONTROL_TIMESTEP: Option<f64> = Some(0.02);

    /// Rejection sampling: redraw the ball position until nothing is in contact.
    fn initialize_episode(&mut self, physics: &mut Physics, rng: &mut Pcg64) {
        loop {
            let (x, z) = (uniform(rng, -0.2, 0.2), uniform(rng, 0.2, 0.5));
            let qpos = physics.data_mut().qpos_mut();
            qpos[self.ball_x.qpos] = x;
            qpos[self.ball_z.qpos] = z;
            physics.forward_without_actuation();
            if physics.data().ffi().ncon == 0 {
                break;
            }
        }
    }

    /// `position` (qpos), `velocity` (qvel).
    fn observation(&self, physics: &Physics, out: &mut Vec<f64>) {
        out.extend_from_slice(physics.data().qpos());
        out.extend_from_slice(physics.data().qvel());
    }

    fn reward(&self, physics: &Physics) -> f64 {
        let d = physics.data();
        let m = physics.model();
        let (target, ball) = (d.site_xpos()[self.target], d.xpos()[self.ball_body]);
        let site = m.site_size()[self.target];
        let radius = m.geom_size()[self.ball_geom][0];
        let inside = (target[0] - ball[0]).abs() < site[0] - radius && (target[2] - ball[2]).abs() < site[2] - radius;
        if inside { 1.0 } else { 0.0 }
    }
}
