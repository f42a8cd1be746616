//! Distributed acting (D4PG's actor threads): a snapshot of the learner's
//! deterministic policy, and each thread's own exploring copy of it.
use tch::{Device, Tensor, nn};

use super::exploration::{Exploration, NoisyActor};
use crate::nn::{ActionScale, DeterministicActor, RunRng, Torso};

/// How many actor threads act, and how often they fetch new parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DistributedActing {
    /// Actor threads.
    pub actors: usize,
    /// Environment steps per actor between synchronisations.
    pub sync_period: u64,
}

/// The parameters an actor thread needs to act like the learner's policy:
/// the architecture, and deep copies of the actor's variables (on the CPU).
pub struct ActorParams {
    obs_dim: i64,
    hidden: Vec<i64>,
    torso: Torso,
    low: Vec<f64>,
    high: Vec<f64>,
    exploration: Exploration,
    values: Vec<(String, Tensor)>,
}

impl ActorParams {
    /// A snapshot of the deterministic actor in `vs`.
    pub fn of(vs: &nn::VarStore, obs_dim: i64, hidden: &[i64], torso: Torso, low: &[f64], high: &[f64], exploration: &Exploration) -> Self {
        let values = tch::no_grad(|| vs.variables().into_iter().map(|(n, t)| (n, t.detach().to_device(Device::Cpu).copy())).collect());
        Self { obs_dim, hidden: hidden.to_vec(), torso, low: low.to_vec(), high: high.to_vec(), exploration: exploration.clone(), values }
    }
}

/// An actor thread's own copy of a deterministic policy with exploration noise.
pub struct ActorCopy {
    vs: nn::VarStore,
    actor: DeterministicActor,
    exploring: NoisyActor,
}

impl ActorCopy {
    /// A copy with the architecture and values of `p`.
    pub fn new(p: &ActorParams) -> Self {
        let mut vs = nn::VarStore::new(Device::Cpu);
        // The initial values are overwritten by `load` at once.
        let actor = DeterministicActor::with_torso(
            &vs.root(),
            p.obs_dim,
            &p.hidden,
            p.torso,
            ActionScale::new(&p.low, &p.high, Device::Cpu),
            &mut crate::nn::run_rng(0, 0),
        );
        // Frozen, as the learner's networks are: no gradient is recorded, so
        // acting takes the suite's own kernels (`Mlp::forward`).
        vs.freeze();
        let mut copy = Self { vs, actor, exploring: NoisyActor::new(p.exploration.clone(), &p.low, &p.high) };
        copy.load(p);
        copy
    }

    /// Takes the values of `p`.
    pub fn load(&mut self, p: &ActorParams) {
        let vars = self.vs.variables();
        tch::no_grad(|| {
            for (name, value) in &p.values {
                let mut t = vars[name].shallow_clone();
                t.copy_(value);
            }
        });
    }

    /// An exploration action.
    pub fn explore(&mut self, obs: &[f64], rng: &mut RunRng) -> Vec<f64> {
        self.exploring.explore(&self.actor, obs, Device::Cpu, rng)
    }

    /// Restarts the exploration noise.
    pub fn episode_start(&mut self) {
        self.exploring.episode_start();
    }

    /// The exploration noise's running state, for a checkpoint.
    pub fn noise_state(&mut self) -> &mut [f64] {
        self.exploring.noise_state()
    }
}
