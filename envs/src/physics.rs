//! The one place this crate touches MuJoCo (through mujoco-rs): model
//! loading from the MJCF files extracted at set-up, named lookups, the few
//! model edits the tasks make, and the warning counters that tell a diverged
//! simulation. Task code reads `data()` and never needs `unsafe`.
use std::path::PathBuf;
use std::sync::Once;

use mujoco_rs::prelude::{MjData, MjModel, MjtDisableBit, MjtIntegrator, MjtObjBase};

use crate::EnvError;

/// The version of the MuJoCo library loaded (`3.17.0`), for a run's fingerprint.
pub fn mujoco_version() -> &'static str {
    mujoco_rs::mujoco_version()
}

/// Where the MJCF assets live: `$GRADCAPS_ASSETS` at run time, else the
/// folder baked in at build time by `.cargo/config.toml` (`.deps/assets`).
pub fn assets_dir() -> Option<PathBuf> {
    std::env::var_os("GRADCAPS_ASSETS").map(PathBuf::from).or_else(|| option_env!("GRADCAPS_ASSETS").map(PathBuf::from))
}

/// The simulation data of one task (it owns its model).
pub type SimData = MjData<Box<MjModel>>;

static LOG_HOOK: Once = Once::new();

/// A MuJoCo model with its data, owned by one environment (one thread).
pub struct Physics {
    data: SimData,
    warnings_seen: [i32; 7],
}

/// Where a joint's coordinates start in `qpos` and `qvel`.
#[derive(Debug, Clone, Copy)]
pub struct JointAddr {
    /// Index into `qpos`.
    pub qpos: usize,
    /// Index into `qvel`.
    pub dof: usize,
}

/// The kinds of MuJoCo joint the state randomisers distinguish.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// 7 qpos (position, quaternion), 6 dofs.
    Free,
    /// 4 qpos (quaternion), 3 dofs.
    Ball,
    /// 1 qpos, 1 dof.
    Slide,
    /// 1 qpos, 1 dof.
    Hinge,
}

impl Physics {
    /// Loads `relative` (e.g. `dm_control/dm_control/suite/cartpole.xml`)
    /// from the assets folder; includes resolve relative to the file.
    pub fn load(relative: &str) -> Result<Self, EnvError> {
        let dir = assets_dir().ok_or_else(|| EnvError::Assets("GRADCAPS_ASSETS is not set and was not baked in at build time; run `make setup`".into()))?;
        let path = dir.join(relative);
        if !path.is_file() {
            return Err(EnvError::Assets(format!(
                "{} is missing; run `make setup` (it extracts the MJCF files from the dm-control and gymnasium wheels)",
                path.display()
            )));
        }
        // MuJoCo's own handler appends warnings to MUJOCO_LOG.TXT in the working
        // directory; route them to the `log` facade (tracing picks them up) instead.
        // SAFETY: `Once` blocks every other caller of `load` until the hook is
        // installed, and no MuJoCo object exists before the first `load` returns.
        LOG_HOOK.call_once(|| unsafe { mujoco_rs::logging::install_logging_hook() });
        let model = MjModel::from_xml(&path).map_err(|e| EnvError::Assets(format!("{}: {e}", path.display())))?;
        let data = MjData::new(Box::new(model));
        let mut physics = Self { data, warnings_seen: [0; 7] };
        physics.mark_warnings();
        Ok(physics)
    }

    /// The simulation data (read-only).
    pub fn data(&self) -> &SimData {
        &self.data
    }

    /// The simulation data, for setting `qpos`, `qvel`, `ctrl` and stepping.
    pub fn data_mut(&mut self) -> &mut SimData {
        &mut self.data
    }

    /// The model (read-only).
    pub fn model(&self) -> &MjModel {
        self.data.model()
    }

    /// The physics timestep in seconds.
    pub fn timestep(&self) -> f64 {
        self.model().ffi().opt.timestep
    }

    /// Whether the model integrates with RK4 (dm_control's legacy step differs).
    pub fn is_rk4(&self) -> bool {
        self.model().ffi().opt.integrator == MjtIntegrator::mjINT_RK4 as i32
    }

    fn id(&self, kind: MjtObjBase, name: &str) -> usize {
        self.model().name_to_id(kind, name).unwrap_or_else(|| panic!("the bundled MJCF has no {kind:?} named `{name}` (wrong asset version?)"))
    }

    /// Index of a body by name. Names are fixed by the bundled MJCF, so a
    /// missing one is a programming error, not bad input.
    pub fn body(&self, name: &str) -> usize {
        self.id(MjtObjBase::mjOBJ_BODY, name)
    }

    /// Index of a geom by name.
    pub fn geom(&self, name: &str) -> usize {
        self.id(MjtObjBase::mjOBJ_GEOM, name)
    }

    /// Index of a site by name.
    pub fn site(&self, name: &str) -> usize {
        self.id(MjtObjBase::mjOBJ_SITE, name)
    }

    /// Address of a sensor's first value in `sensordata`.
    pub fn sensor_adr(&self, name: &str) -> usize {
        let id = self.id(MjtObjBase::mjOBJ_SENSOR, name);
        self.model().sensor_adr()[id] as usize
    }

    /// Where a joint's coordinates start.
    pub fn joint(&self, name: &str) -> JointAddr {
        let id = self.id(MjtObjBase::mjOBJ_JOINT, name);
        JointAddr { qpos: self.model().jnt_qposadr()[id] as usize, dof: self.model().jnt_dofadr()[id] as usize }
    }

    /// Every joint: kind, limited, range, qpos address.
    pub fn joints(&self) -> Vec<(JointKind, bool, [f64; 2], usize)> {
        let m = self.model();
        (0..m.ffi().njnt as usize)
            .map(|j| {
                let kind = match m.jnt_type()[j] as i32 {
                    0 => JointKind::Free,
                    1 => JointKind::Ball,
                    2 => JointKind::Slide,
                    _ => JointKind::Hinge,
                };
                (kind, m.jnt_limited()[j], m.jnt_range()[j], m.jnt_qposadr()[j] as usize)
            })
            .collect()
    }

    /// Sets a geom's local position (reacher moves its target this way).
    pub fn set_geom_pos(&mut self, geom: usize, pos: [f64; 3]) {
        // SAFETY: writes one in-bounds model field; no pipeline stage is running
        // and the model is owned by this `Physics` alone.
        unsafe { self.data.model_mut().ffi_mut().geom_pos.add(3 * geom).cast::<[f64; 3]>().write(pos) }
    }

    /// Sets the first size parameter of a geom (a sphere's radius).
    pub fn set_geom_radius(&mut self, geom: usize, radius: f64) {
        // SAFETY: as in `set_geom_pos`.
        unsafe { self.data.model_mut().ffi_mut().geom_size.add(3 * geom).write(radius) }
    }

    /// `mj_resetData`.
    pub fn reset_data(&mut self) {
        self.data.reset();
    }

    /// `mj_forward` with actuation disabled, as dm_control runs it around a
    /// reset ("we don't yet have meaningful control inputs").
    pub fn forward_without_actuation(&mut self) {
        let bit = MjtDisableBit::mjDSBL_ACTUATION as i32;
        // SAFETY: toggles one option flag of the model this `Physics` owns; no
        // pipeline stage is running.
        let saved = unsafe {
            let opt = &mut self.data.model_mut().ffi_mut().opt;
            let saved = opt.disableflags;
            opt.disableflags |= bit;
            saved
        };
        self.data.forward();
        // SAFETY: as above.
        unsafe { self.data.model_mut().ffi_mut().opt.disableflags = saved };
    }

    /// Forgets warnings raised so far (see [`Physics::new_warnings`]).
    pub fn mark_warnings(&mut self) {
        for (seen, w) in self.warnings_seen.iter_mut().zip(self.data.ffi().warning.iter()) {
            *seen = w.number;
        }
    }

    /// Names of the MuJoCo warnings raised since the last
    /// [`Physics::mark_warnings`]: dm_control treats any as a diverged
    /// simulation (its `PhysicsError`).
    pub fn new_warnings(&self) -> Vec<&'static str> {
        const NAMES: [&str; 7] =
            ["mjWARN_INERTIA", "mjWARN_CONTACTFULL", "mjWARN_CNSTRFULL", "mjWARN_BADQPOS", "mjWARN_BADQVEL", "mjWARN_BADQACC", "mjWARN_BADCTRL"];
        self.data.ffi().warning.iter().zip(&self.warnings_seen).zip(NAMES).filter(|((w, seen), _)| w.number > **seen).map(|(_, n)| n).collect()
    }
}
