//! Learning agents. One file per algorithm, read like its paper; the shared
//! pieces (MLP, replay, target updates, regularisers) live outside.
//!
//! The seam follows Acme: the environment loop ([`crate::runner`]) asks an
//! [`Agent`] for actions and feeds the replay buffer; [`Agent::update`]
//! samples the replay and takes gradient steps. Agents never touch an
//! environment.
pub mod sac;

use serde::{Deserialize, Serialize};

use crate::nn::RunRng;
use crate::replay::ReplayBuffer;

pub use sac::{Sac, SacConfig};

/// The algorithms a YAML file may name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AlgorithmKind {
    /// Soft Actor-Critic (Haarnoja et al. 2018).
    Sac,
    /// TD3 (Fujimoto et al. 2018) — not implemented yet.
    Td3,
    /// DDPG (Lillicrap et al. 2015) — not implemented yet.
    Ddpg,
    /// D4PG (Barth-Maron et al. 2018) — not implemented yet.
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

    /// Whether this suite can run the algorithm yet.
    pub fn is_implemented(self) -> bool {
        matches!(self, AlgorithmKind::Sac)
    }
}

/// The resolved configuration of a run's algorithm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AlgorithmConfig {
    /// SAC and its hyperparameters.
    Sac(SacConfig),
}

impl AlgorithmConfig {
    /// Which algorithm this is.
    pub fn kind(&self) -> AlgorithmKind {
        match self {
            AlgorithmConfig::Sac(_) => AlgorithmKind::Sac,
        }
    }

    /// Gradient-update batch size.
    pub fn batch_size(&self) -> usize {
        match self {
            AlgorithmConfig::Sac(c) => c.batch_size,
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
    /// One gradient update from the replay buffer.
    fn update(&mut self, replay: &ReplayBuffer, rng: &mut RunRng) -> UpdateStats;
}
