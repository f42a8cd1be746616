//! The trajectory-tracking toy task of the Grad-CAPS paper (§IV, "Trajectory Tracking").
//!
//! The paper fixes the interface — state `s_t = [dist_t, pos_t]`, action = the
//! predicted next target point, reward `−|pred − tar_{t+1}|` — and leaves the
//! rest open. The choices made here, all of them [`WaveParams`] fields:
//!
//! * **Reference.** `tar_t = A·cos(2π(t + k)/P)` (cosine) or `±A`, `+A` on the
//!   first half of each period (square), with amplitude `A = 1` and period
//!   `P = 100` steps. The phase offset `k` is drawn uniformly from `0..P` at
//!   reset, so seeds differ by where in the wave the episode starts
//!   (`random_phase: false` starts every episode at `k = 0`).
//! * **Position update.** The agent moves to the point it predicted:
//!   `pos_{t+1} = pred_t`, the action clipped to `[−action_bound, action_bound]`
//!   with `action_bound = 1.5` (half again the amplitude, so the policy's tanh
//!   squashing never has to saturate to reach the wave). `pos_0 = 0`.
//! * **Distance.** `dist_t = tar_t − pos_t`, signed, so the state tells the
//!   agent where the target is, not only how far.
//! * **Episode.** `episode_length = 200` steps (two periods), then `truncated`;
//!   the task never terminates.
//!
//! The agent sees the current target only through `pos + dist`, and has no
//! clock: where the wave goes next must be inferred from its own last
//! prediction, which is what makes zigzagging possible and smoothness matter.
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};

use crate::{BoxSpec, Env, EnvState, Step};

/// Which reference trajectory to track.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WaveShape {
    /// `±A`, switching every half period.
    Square,
    /// `A·cos(2π t / P)`.
    Cosine,
}

/// Parameters of [`WaveTracking`] (the paper leaves them unspecified).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WaveParams {
    /// Amplitude `A` of the reference.
    pub amplitude: f64,
    /// Period `P` of the reference, in steps.
    pub period: usize,
    /// Steps per episode (then `truncated`).
    pub episode_length: usize,
    /// Actions are clipped to `[-action_bound, action_bound]`.
    pub action_bound: f64,
    /// Draw the phase offset from the reset seed (else always 0).
    pub random_phase: bool,
}

impl Default for WaveParams {
    fn default() -> Self {
        Self { amplitude: 1.0, period: 100, episode_length: 200, action_bound: 1.5, random_phase: true }
    }
}

/// Square- or cosine-wave tracking; see the [module docs](self).
#[derive(Debug, Clone)]
pub struct WaveTracking {
    shape: WaveShape,
    params: WaveParams,
    obs_spec: BoxSpec,
    act_spec: BoxSpec,
    phase: usize,
    t: usize,
    pos: f64,
}

impl WaveTracking {
    /// A new task; call [`Env::reset`] before stepping.
    pub fn new(shape: WaveShape, params: WaveParams) -> Self {
        let b = params.action_bound;
        let a = params.amplitude.abs();
        Self {
            shape,
            obs_spec: BoxSpec { low: vec![-(a + b), -b], high: vec![a + b, b] },
            act_spec: BoxSpec::uniform(1, -b, b),
            params,
            phase: 0,
            t: 0,
            pos: 0.0,
        }
    }

    /// The reference trajectory at step `t` of the current episode.
    pub fn target(&self, t: usize) -> f64 {
        let p = self.params.period.max(1);
        let k = (t + self.phase) % p;
        let a = self.params.amplitude;
        match self.shape {
            WaveShape::Square => {
                if 2 * k < p {
                    a
                } else {
                    -a
                }
            }
            WaveShape::Cosine => a * (2.0 * std::f64::consts::PI * k as f64 / p as f64).cos(),
        }
    }

    fn observation(&self) -> Vec<f64> {
        vec![self.target(self.t) - self.pos, self.pos]
    }
}

impl Env for WaveTracking {
    fn observation_spec(&self) -> &BoxSpec {
        &self.obs_spec
    }

    fn action_spec(&self) -> &BoxSpec {
        &self.act_spec
    }

    fn reset(&mut self, seed: u64) -> Vec<f64> {
        let mut rng = Pcg64::seed_from_u64(seed);
        self.phase = if self.params.random_phase { rng.random_range(0..self.params.period.max(1)) } else { 0 };
        self.t = 0;
        self.pos = 0.0;
        self.observation()
    }

    fn step(&mut self, action: &[f64]) -> Step {
        let b = self.params.action_bound;
        let pred = action.first().copied().unwrap_or(0.0).clamp(-b, b);
        let next_target = self.target(self.t + 1);
        let reward = -(pred - next_target).abs();
        self.pos = pred;
        self.t += 1;
        Step {
            obs: self.observation(),
            reward,
            terminated: false,
            truncated: self.t >= self.params.episode_length,
            info: vec![("target", next_target), ("prediction", pred)],
        }
    }

    fn time_limit(&self) -> usize {
        self.params.episode_length
    }

    fn state(&self) -> EnvState {
        let extra = [("phase", self.phase as f64), ("t", self.t as f64), ("target", self.target(self.t))];
        EnvState { qpos: vec![self.pos], extra: extra.into_iter().map(|(k, v)| (k.to_owned(), v)).collect(), ..EnvState::default() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fixed(shape: WaveShape) -> WaveTracking {
        WaveTracking::new(shape, WaveParams { random_phase: false, ..WaveParams::default() })
    }

    #[test]
    fn square_wave_switches_every_half_period() {
        let env = fixed(WaveShape::Square);
        assert_eq!(env.target(0), 1.0);
        assert_eq!(env.target(49), 1.0);
        assert_eq!(env.target(50), -1.0);
        assert_eq!(env.target(99), -1.0);
        assert_eq!(env.target(100), 1.0);
    }

    #[test]
    fn cosine_wave_values() {
        let env = fixed(WaveShape::Cosine);
        assert!((env.target(0) - 1.0).abs() < 1e-12);
        assert!(env.target(25).abs() < 1e-12);
        assert!((env.target(50) + 1.0).abs() < 1e-12);
    }

    #[test]
    fn perfect_prediction_scores_zero_and_state_follows_the_paper() {
        let mut env = fixed(WaveShape::Cosine);
        let obs = env.reset(0);
        assert_eq!(obs, vec![1.0, 0.0]); // dist = tar_0 - pos_0, pos_0 = 0
        let mut total = 0.0;
        for t in 0..200 {
            let s = env.step(&[env.target(t + 1)]);
            total += s.reward;
            // pos_{t+1} = pred, so dist_{t+1} = tar_{t+1} - pred = 0.
            assert!(s.obs[0].abs() < 1e-12);
            assert_eq!(s.truncated, t == 199);
            assert!(!s.terminated);
        }
        assert!(total.abs() < 1e-12);
    }

    #[test]
    fn actions_are_clipped_and_reward_is_the_negative_error() {
        let mut env = fixed(WaveShape::Square);
        env.reset(0);
        let s = env.step(&[10.0]);
        assert_eq!(s.obs[1], 1.5);
        assert!((s.reward - -(1.5 - 1.0)).abs() < 1e-12);
    }

    #[test]
    fn reset_is_deterministic_per_seed_and_seeds_differ() {
        let mut env = WaveTracking::new(WaveShape::Cosine, WaveParams::default());
        let a = env.reset(3);
        let b = env.reset(3);
        assert_eq!(a, b);
        let phases: std::collections::BTreeSet<_> = (0..20)
            .map(|s| {
                env.reset(s);
                env.phase
            })
            .collect();
        assert!(phases.len() > 10, "phase offsets should vary across seeds: {phases:?}");
    }
}
