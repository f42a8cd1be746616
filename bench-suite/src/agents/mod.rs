//! Learning agents. One file per algorithm, read like its paper; the shared
//! pieces (MLP, replay, target updates, regularisers) live outside.
//!
//! The seam follows Acme: the environment loop ([`crate::runner`]) asks an
//! [`Agent`] for actions and feeds the replay buffer; [`Agent::update`]
//! samples the replay and takes gradient steps. Agents never touch an
//! environment.
pub mod d4pg;
pub mod ddpg;
pub mod exploration;
pub mod sac;
pub mod td3;

use serde::{Deserialize, Serialize};
use tch::{Device, Tensor, nn};

use crate::nn::{ActionScale, DeterministicActor, RunRng};
use crate::replay::ReplayBuffer;
use exploration::{Exploration, NoisyPolicy};

pub use d4pg::{D4pg, D4pgConfig};
pub use ddpg::{Ddpg, DdpgConfig};
pub use sac::{Sac, SacConfig};
pub use td3::{Td3, Td3Config};

/// The algorithms a YAML file may name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AlgorithmKind {
    /// Soft Actor-Critic (Haarnoja et al. 2018).
    Sac,
    /// TD3 (Fujimoto et al. 2018).
    Td3,
    /// DDPG (Lillicrap et al. 2016).
    Ddpg,
    /// D4PG (Barth-Maron et al. 2018).
    D4pg,
}

impl AlgorithmKind {
    /// Name in YAML and result files.
    pub fn name(self) -> &'static str {
        match self {
            AlgorithmKind::Sac => "sac",
            AlgorithmKind::Td3 => "td3",
            AlgorithmKind::Ddpg => "ddpg",
            AlgorithmKind::D4pg => "d4pg",
        }
    }

    /// Name in the paper's tables.
    pub fn paper_label(self) -> &'static str {
        match self {
            AlgorithmKind::Sac => "SAC",
            AlgorithmKind::Td3 => "TD3",
            AlgorithmKind::Ddpg => "DDPG",
            AlgorithmKind::D4pg => "D4PG",
        }
    }

}

/// The resolved configuration of a run's algorithm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AlgorithmConfig {
    /// SAC and its hyperparameters.
    Sac(SacConfig),
    /// TD3 and its hyperparameters.
    Td3(Td3Config),
    /// DDPG and its hyperparameters.
    Ddpg(DdpgConfig),
    /// D4PG and its hyperparameters.
    D4pg(D4pgConfig),
}

impl AlgorithmConfig {
    /// Which algorithm this is.
    pub fn kind(&self) -> AlgorithmKind {
        match self {
            AlgorithmConfig::Sac(_) => AlgorithmKind::Sac,
            AlgorithmConfig::Td3(_) => AlgorithmKind::Td3,
            AlgorithmConfig::Ddpg(_) => AlgorithmKind::Ddpg,
            AlgorithmConfig::D4pg(_) => AlgorithmKind::D4pg,
        }
    }

    /// Hidden layer widths of the networks.
    pub fn hidden(&self) -> &[i64] {
        match self {
            AlgorithmConfig::Sac(c) => &c.hidden,
            AlgorithmConfig::Td3(c) => &c.hidden,
            AlgorithmConfig::Ddpg(c) => &c.hidden,
            AlgorithmConfig::D4pg(c) => &c.hidden,
        }
    }

    /// Gradient-update batch size.
    pub fn batch_size(&self) -> usize {
        match self {
            AlgorithmConfig::Sac(c) => c.batch_size,
            AlgorithmConfig::Td3(c) => c.batch_size,
            AlgorithmConfig::Ddpg(c) => c.batch_size,
            AlgorithmConfig::D4pg(c) => c.batch_size,
        }
    }
}

/// Losses and statistics of one update, for logging.
#[derive(Debug, Clone, Default, Serialize)]
pub struct UpdateStats {
    /// Critic loss.
    pub critic_loss: f64,
    /// Actor loss, regulariser included.
    pub actor_loss: f64,
    /// The regulariser term alone (0 for Vanilla).
    pub regulariser_loss: f64,
}

/// An acting-and-learning agent over continuous actions in environment units.
pub trait Agent {
    /// An exploration action for `obs`.
    fn explore(&mut self, obs: &[f64], rng: &mut RunRng) -> Vec<f64>;
    /// The deterministic action for `obs` (evaluation; the action the
    /// regularisers see).
    fn exploit(&self, obs: &[f64]) -> Vec<f64>;
    /// One gradient update from the replay buffer (which it may re-prioritise).
    fn update(&mut self, replay: &mut ReplayBuffer, rng: &mut RunRng) -> UpdateStats;
    /// Called by the environment loop when a new episode starts (resets
    /// temporally correlated exploration noise).
    fn episode_start(&mut self) {}
    /// Sets the replay up as the algorithm needs (e.g. priorities).
    fn configure_replay(&self, _replay: &mut ReplayBuffer) {}
    /// Whether the algorithm acts from several actor threads, and how.
    fn distributed_acting(&self) -> Option<DistributedActing> {
        None
    }
    /// A copy of the acting policy for actor threads.
    fn actor_params(&self) -> Option<ActorParams> {
        None
    }
}

/// Wall time per named phase of an update, for the learner benchmark's
/// breakdown. Off unless enabled; libtorch's CPU ops are synchronous, so a
/// lap measures the phase's own work.
#[derive(Debug, Default)]
pub struct PhaseTimer {
    enabled: bool,
    last: Option<std::time::Instant>,
    totals: Vec<(&'static str, f64)>,
}

impl PhaseTimer {
    /// Starts recording.
    pub fn enable(&mut self) {
        self.enabled = true;
    }

    /// Marks the start of an update.
    pub fn start(&mut self) {
        if self.enabled {
            self.last = Some(std::time::Instant::now());
        }
    }

    /// Adds the time since the last mark to `phase`.
    pub fn lap(&mut self, phase: &'static str) {
        let Some(last) = self.last else { return };
        let now = std::time::Instant::now();
        let dt = (now - last).as_secs_f64();
        match self.totals.iter_mut().find(|(p, _)| *p == phase) {
            Some((_, t)) => *t += dt,
            None => self.totals.push((phase, dt)),
        }
        self.last = Some(now);
    }

    /// Seconds per phase, in first-seen order.
    pub fn totals(&self) -> &[(&'static str, f64)] {
        &self.totals
    }
}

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
    low: Vec<f64>,
    high: Vec<f64>,
    exploration: Exploration,
    values: Vec<(String, Tensor)>,
}

impl ActorParams {
    /// A snapshot of the deterministic actor in `vs`.
    pub fn of(vs: &nn::VarStore, obs_dim: i64, hidden: &[i64], low: &[f64], high: &[f64], exploration: &Exploration) -> Self {
        let values = tch::no_grad(|| vs.variables().into_iter().map(|(n, t)| (n, t.detach().to_device(Device::Cpu).copy())).collect());
        Self { obs_dim, hidden: hidden.to_vec(), low: low.to_vec(), high: high.to_vec(), exploration: exploration.clone(), values }
    }
}

/// An actor thread's own copy of a deterministic policy with exploration noise.
pub struct ActorCopy {
    vs: nn::VarStore,
    actor: DeterministicActor,
    noise: NoisyPolicy,
}

impl ActorCopy {
    /// A copy with the architecture and values of `p`.
    pub fn new(p: &ActorParams) -> Self {
        let vs = nn::VarStore::new(Device::Cpu);
        // The initial values are overwritten by `load` at once.
        let actor = DeterministicActor::new(&vs.root(), p.obs_dim, &p.hidden, ActionScale::new(&p.low, &p.high, Device::Cpu), &mut crate::nn::run_rng(0, 0));
        let mut copy = Self { vs, actor, noise: NoisyPolicy::new(p.exploration.clone(), &p.low, &p.high) };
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
        let a = self.actor.act(obs, Device::Cpu);
        self.noise.perturb(a, rng)
    }

    /// Restarts the exploration noise.
    pub fn episode_start(&mut self) {
        self.noise.reset();
    }
}
