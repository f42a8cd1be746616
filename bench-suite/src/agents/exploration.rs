//! Exploration noise for deterministic actors, in units of the action's
//! half-range (so `sigma: 0.1` is 10 % of each dimension's range / 2).
use rand::Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

use tch::Device;

use crate::nn::{DeterministicActor, RunRng};

/// Which noise process perturbs the actor's actions while training.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Exploration {
    /// Independent `N(0, σ²)` per step (TD3; the TD3 paper's DDPG).
    Gaussian {
        /// Standard deviation.
        sigma: f64,
    },
    /// Ornstein–Uhlenbeck `x ← x + θ(−x)dt + σ√dt·N(0, 1)`, reset every
    /// episode (the original DDPG: θ = 0.15, σ = 0.2, dt = 1).
    OrnsteinUhlenbeck {
        /// Mean reversion.
        theta: f64,
        /// Scale.
        sigma: f64,
        /// Time step.
        dt: f64,
    },
}

/// The running state of an [`Exploration`] process.
#[derive(Debug, Clone)]
pub struct NoiseProcess {
    kind: Exploration,
    state: Vec<f64>,
}

impl NoiseProcess {
    /// A process over `dim` action dimensions.
    pub fn new(kind: Exploration, dim: usize) -> Self {
        Self { kind, state: vec![0.0; dim] }
    }

    /// Restarts the process (at an episode start).
    pub fn reset(&mut self) {
        self.state.iter_mut().for_each(|x| *x = 0.0);
    }

    /// The next noise vector.
    pub fn sample(&mut self, rng: &mut RunRng) -> Vec<f64> {
        match self.kind {
            Exploration::Gaussian { sigma } => self.state.iter().map(|_| sigma * rng.sample::<f64, _>(StandardNormal)).collect(),
            Exploration::OrnsteinUhlenbeck { theta, sigma, dt } => {
                for x in &mut self.state {
                    *x += -theta * *x * dt + sigma * dt.sqrt() * rng.sample::<f64, _>(StandardNormal);
                }
                self.state.clone()
            }
        }
    }
}

/// Acme's exploring actor over a deterministic policy (DDPG, TD3, D4PG,
/// and D4PG's actor threads): in training the policy's action plus the
/// noise, scaled to each dimension's half-range (the environment loop clips
/// the result); the noise restarts at every episode start. Evaluation acts
/// with the policy alone ([`DeterministicActor::act`]).
#[derive(Debug, Clone)]
pub struct NoisyActor {
    noise: NoiseProcess,
    half_range: Vec<f64>,
}

impl NoisyActor {
    /// Noise of `kind` for actions bounded by `[low, high]`.
    pub fn new(kind: Exploration, low: &[f64], high: &[f64]) -> Self {
        Self { noise: NoiseProcess::new(kind, low.len()), half_range: low.iter().zip(high).map(|(l, h)| (h - l) / 2.0).collect() }
    }

    /// `π(obs) + noise · half-range`.
    pub fn explore(&mut self, policy: &DeterministicActor, obs: &[f64], device: Device, rng: &mut RunRng) -> Vec<f64> {
        let action = policy.act(obs, device);
        let n = self.noise.sample(rng);
        action.iter().zip(&n).zip(&self.half_range).map(|((a, n), h)| a + n * h).collect()
    }

    /// Restarts the noise (at an episode start).
    pub fn episode_start(&mut self) {
        self.noise.reset();
    }

    /// The noise process's running state (Ornstein–Uhlenbeck's `x`), for a checkpoint.
    pub fn noise_state(&mut self) -> &mut [f64] {
        &mut self.noise.state
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nn::run_rng;

    #[test]
    fn gaussian_has_the_configured_spread() {
        let mut p = NoiseProcess::new(Exploration::Gaussian { sigma: 0.3 }, 1);
        let mut rng = run_rng(0, 0);
        let xs: Vec<f64> = (0..20_000).map(|_| p.sample(&mut rng)[0]).collect();
        let sd = crate::metrics::std_population(&xs);
        assert!((sd - 0.3).abs() < 0.01, "{sd}");
    }

    #[test]
    fn ornstein_uhlenbeck_is_correlated_and_resets() {
        let mut p = NoiseProcess::new(Exploration::OrnsteinUhlenbeck { theta: 0.15, sigma: 0.2, dt: 1.0 }, 1);
        let mut rng = run_rng(1, 0);
        let xs: Vec<f64> = (0..5_000).map(|_| p.sample(&mut rng)[0]).collect();
        let m = crate::metrics::mean(&xs);
        let lag1: f64 = xs.windows(2).map(|w| (w[0] - m) * (w[1] - m)).sum::<f64>() / xs.iter().map(|x| (x - m).powi(2)).sum::<f64>();
        assert!((lag1 - 0.85).abs() < 0.05, "lag-1 autocorrelation {lag1} should be 1 − θ");
        p.reset();
        assert_eq!(p.state, vec![0.0]);
    }
}
