//! The trajectory-tracking toy task of the Grad-CAPS paper (§IV-B, "Trajectory Tracking").
//!
//! The paper fixes the interface — state `s_t = [dist_t, pos_t]`, where
//! `pos_t` is "the current position of the agent" and `dist_t` "the distance
//! from the agent's position to the generated target point"; action = the
//! predicted next target point; reward `−|pred − tar_{t+1}|` — and leaves
//! the rest open. The choices made here, all of them [`WaveParams`] fields:
//!
//! * **Reference.** A wave over the axis `x` (in periods):
//!   `y(x) = A·cos(2πx)` (cosine) or `+A` on the first half of each period
//!   and `−A` on the second (square), amplitude `A = 1`, sampled every
//!   `1/P` of a period with `P = 100` steps. The episode starts at a phase
//!   `k` drawn uniformly from `0..P` at reset (`random_phase: false` starts
//!   every episode at `k = 0`), so `tar_t = y((k + t)/P)`.
//! * **State: where the agent is along the wave** ([`WaveState::Phase`], the
//!   default). The agent advances one sample along the axis per step; `pos_t
//!   = ((k + t) mod P)/P ∈ [0, 1)` is where along one period it is, its point
//!   is `(pos_t, y_t)` with `y_t` its last prediction (`y_0 = 0`), and
//!   `dist_t = tar_t − y_t` is the signed offset from its point to the
//!   target point. The next target `y(pos_t + 1/P)` is then a function of
//!   the state, so a perfect policy scores 0, and the paper's sentences
//!   about the two waves can hold: the square wave asks the policy for a
//!   jump of `2A` at a known position (its *expressiveness*; a temporal
//!   smoothness term that penalises every action change, as CAPS's does,
//!   rounds that corner off), and the cosine wave asks for a steadily
//!   changing action (its *smoothness*: a policy that reacts to its own
//!   offset `dist_t` can zigzag around the wave).
//! * **The other reading** ([`WaveState::Prediction`]): `pos_t = y_t`, the
//!   agent's position *is* its last prediction, and `dist_t = tar_t − pos_t`.
//!   Then a rising and a falling wave look the same once tracking is good
//!   (`dist = 0`, `pos = tar_t`), the next target is not determined by the
//!   state, and the best a policy can do is about the one-step lag
//!   `pred = pos + dist = tar_t` (return `−4A·T/P`, `−8` here on both waves,
//!   fluctuation `4A/P`): a task on which no regulariser can matter. Kept
//!   so that the two can be run and compared (`state: prediction`).
//! * **Actions** are clipped to `[−action_bound, action_bound]`,
//!   `action_bound = 1.5` (half again the amplitude, so the policy's tanh
//!   squashing never has to saturate to reach the wave).
//! * **Episode.** `episode_length = 200` steps (two periods), then
//!   `truncated`; the task never terminates.
//!
//! [`ReferencePolicy`] gives the policies every wave table is read against:
//! the zero action, the one-step lag and the exact oracle.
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
    /// `A·cos(2πx)`.
    Cosine,
}

/// What `pos_t` in the state `[dist_t, pos_t]` is (see the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum WaveState {
    /// Where along one period of the wave's axis the agent is, in `[0, 1)`.
    #[default]
    Phase,
    /// The agent's last prediction (the next target is then not in the state).
    Prediction,
}

/// Parameters of [`WaveTracking`] (the paper leaves them unspecified).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WaveParams {
    /// What the state's `pos` is.
    pub state: WaveState,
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
        Self { state: WaveState::Phase, amplitude: 1.0, period: 100, episode_length: 200, action_bound: 1.5, random_phase: true }
    }
}

/// A policy computed from the task itself, to read learned policies against.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReferencePolicy {
    /// Always predict 0.
    Zero,
    /// Predict the current target, `y_t + dist_t = tar_t`: one step behind.
    Lag,
    /// Predict the next target exactly (return 0).
    Oracle,
}

impl ReferencePolicy {
    /// All of them, in table order.
    pub const ALL: [ReferencePolicy; 3] = [ReferencePolicy::Zero, ReferencePolicy::Lag, ReferencePolicy::Oracle];

    /// Name in tables.
    pub fn label(self) -> &'static str {
        match self {
            ReferencePolicy::Zero => "zero action",
            ReferencePolicy::Lag => "one-step lag",
            ReferencePolicy::Oracle => "oracle",
        }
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
    /// `y_t`: the agent's last prediction.
    y: f64,
}

impl WaveTracking {
    /// A new task; call [`Env::reset`] before stepping.
    pub fn new(shape: WaveShape, params: WaveParams) -> Self {
        let b = params.action_bound;
        let a = params.amplitude.abs();
        let (pos_low, pos_high) = match params.state {
            WaveState::Phase => (0.0, 1.0),
            WaveState::Prediction => (-b, b),
        };
        Self {
            shape,
            obs_spec: BoxSpec { low: vec![-(a + b), pos_low], high: vec![a + b, pos_high] },
            act_spec: BoxSpec::uniform(1, -b, b),
            params,
            phase: 0,
            t: 0,
            y: 0.0,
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

    /// Resets to phase offset `phase` (what [`Env::reset`] draws from its seed).
    pub fn reset_at_phase(&mut self, phase: usize) -> Vec<f64> {
        self.phase = phase % self.params.period.max(1);
        self.t = 0;
        self.y = 0.0;
        self.observation()
    }

    /// The action `policy` takes now.
    pub fn reference_action(&self, policy: ReferencePolicy) -> f64 {
        match policy {
            ReferencePolicy::Zero => 0.0,
            ReferencePolicy::Lag => self.target(self.t),
            ReferencePolicy::Oracle => self.target(self.t + 1),
        }
    }

    /// The action sequences and returns of `policy` from every phase offset
    /// `0..P`: each offset is equally likely at reset, so their mean is the
    /// policy's expected return.
    pub fn reference_episodes(&mut self, policy: ReferencePolicy) -> Vec<(Vec<f64>, f64)> {
        (0..self.params.period.max(1))
            .map(|phase| {
                self.reset_at_phase(phase);
                let (mut actions, mut ret) = (Vec::new(), 0.0);
                loop {
                    let a = self.reference_action(policy);
                    let s = self.step(&[a]);
                    actions.push(a);
                    ret += s.reward;
                    if s.truncated {
                        break (actions, ret);
                    }
                }
            })
            .collect()
    }

    fn observation(&self) -> Vec<f64> {
        let pos = match self.params.state {
            WaveState::Phase => {
                let p = self.params.period.max(1);
                ((self.t + self.phase) % p) as f64 / p as f64
            }
            WaveState::Prediction => self.y,
        };
        vec![self.target(self.t) - self.y, pos]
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
        let phase = if self.params.random_phase { rng.random_range(0..self.params.period.max(1)) } else { 0 };
        self.reset_at_phase(phase)
    }

    fn step(&mut self, action: &[f64]) -> Step {
        let b = self.params.action_bound;
        let pred = action.first().copied().unwrap_or(0.0).clamp(-b, b);
        let next_target = self.target(self.t + 1);
        let reward = -(pred - next_target).abs();
        self.y = pred;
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
        EnvState { qpos: vec![self.y], extra: extra.into_iter().map(|(k, v)| (k.to_owned(), v)).collect(), ..EnvState::default() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fixed(shape: WaveShape, state: WaveState) -> WaveTracking {
        WaveTracking::new(shape, WaveParams { random_phase: false, state, ..WaveParams::default() })
    }

    fn mean_return(env: &mut WaveTracking, policy: ReferencePolicy) -> f64 {
        let eps = env.reference_episodes(policy);
        eps.iter().map(|e| e.1).sum::<f64>() / eps.len() as f64
    }

    #[test]
    fn square_wave_switches_every_half_period() {
        let env = fixed(WaveShape::Square, WaveState::Phase);
        assert_eq!(env.target(0), 1.0);
        assert_eq!(env.target(49), 1.0);
        assert_eq!(env.target(50), -1.0);
        assert_eq!(env.target(99), -1.0);
        assert_eq!(env.target(100), 1.0);
    }

    #[test]
    fn cosine_wave_values() {
        let env = fixed(WaveShape::Cosine, WaveState::Phase);
        assert!((env.target(0) - 1.0).abs() < 1e-12);
        assert!(env.target(25).abs() < 1e-12);
        assert!((env.target(50) + 1.0).abs() < 1e-12);
    }

    #[test]
    fn the_phase_state_carries_the_position_along_the_wave() {
        let mut env = fixed(WaveShape::Cosine, WaveState::Phase);
        let obs = env.reset_at_phase(98);
        assert_eq!(obs, vec![env.target(0), 0.98]); // dist = tar_0 − y_0, y_0 = 0
        let s = env.step(&[0.25]);
        assert!((s.obs[0] - (env.target(1) - 0.25)).abs() < 1e-12);
        assert_eq!(s.obs[1], 0.99);
        assert_eq!(env.step(&[0.0]).obs[1], 0.0); // wraps at the end of a period
        // The next target is a function of the state: y(pos + 1/P).
        for phase in 0..100 {
            let obs = env.reset_at_phase(phase);
            let want = (2.0 * std::f64::consts::PI * (obs[1] + 0.01)).cos();
            assert!((env.target(1) - want).abs() < 1e-9);
        }
    }

    #[test]
    fn the_default_task_is_not_degenerate() {
        // Means over every phase offset, so exact: the oracle scores 0, the
        // one-step lag −Σ|tar_{t+1} − tar_t| = −4A per period (−8 in 200
        // steps) on both waves, the zero action −Σ|tar_{t+1}|.
        for shape in [WaveShape::Square, WaveShape::Cosine] {
            let mut env = WaveTracking::new(shape, WaveParams::default());
            let oracle = mean_return(&mut env, ReferencePolicy::Oracle);
            let lag = mean_return(&mut env, ReferencePolicy::Lag);
            let zero = mean_return(&mut env, ReferencePolicy::Zero);
            assert!(oracle.abs() < 1e-12, "{shape:?}: oracle {oracle}");
            assert!((lag + 8.0).abs() < 1e-9, "{shape:?}: lag {lag}");
            let want_zero = match shape {
                WaveShape::Square => -200.0,
                // 200 · mean |cos| over 100 samples = 200 · (1/100)·Σ|cos(2πk/100)|.
                WaveShape::Cosine => -2.0 * (0..100).map(|k| (2.0 * std::f64::consts::PI * k as f64 / 100.0).cos().abs()).sum::<f64>(),
            };
            assert!((zero - want_zero).abs() < 1e-9, "{shape:?}: zero {zero} vs {want_zero}");
            assert!(lag < oracle - 4.0 && zero < lag);
        }
    }

    #[test]
    fn the_prediction_reading_hides_the_next_target() {
        // With perfect tracking (dist = 0) a rising and a falling cosine give
        // the same state and different next targets.
        let mut env = fixed(WaveShape::Cosine, WaveState::Prediction);
        env.reset_at_phase(10);
        for _ in 0..30 {
            let a = env.reference_action(ReferencePolicy::Oracle);
            env.step(&[a]);
        }
        let rising = (env.observation(), env.target(env.t + 1));
        env.reset_at_phase(10);
        for _ in 0..50 {
            let a = env.reference_action(ReferencePolicy::Oracle);
            env.step(&[a]);
        }
        // t = 50 from phase 10 is at k = 60, the mirror of t = 30's k = 40
        // (the cosine is even about k = 50).
        let falling = (env.observation(), env.target(env.t + 1));
        assert!((rising.0[0] - falling.0[0]).abs() < 1e-12 && (rising.0[1] - falling.0[1]).abs() < 1e-12, "{rising:?} {falling:?}");
        assert!((rising.1 - falling.1).abs() > 0.05, "{rising:?} {falling:?}");
    }

    #[test]
    fn perfect_prediction_scores_zero_in_both_readings() {
        for state in [WaveState::Phase, WaveState::Prediction] {
            let mut env = fixed(WaveShape::Cosine, state);
            env.reset(0);
            let mut total = 0.0;
            for t in 0..200 {
                let s = env.step(&[env.target(t + 1)]);
                total += s.reward;
                // y_{t+1} = pred, so dist_{t+1} = tar_{t+1} − pred = 0.
                assert!(s.obs[0].abs() < 1e-12);
                assert_eq!(s.truncated, t == 199);
                assert!(!s.terminated);
            }
            assert!(total.abs() < 1e-12);
        }
    }

    #[test]
    fn actions_are_clipped_and_reward_is_the_negative_error() {
        let mut env = fixed(WaveShape::Square, WaveState::Prediction);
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
