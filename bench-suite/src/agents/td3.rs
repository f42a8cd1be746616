//! TD3 — Fujimoto, van Hoof & Meger, "Addressing Function Approximation
//! Error in Actor-Critic Methods" (ICML 2018): clipped double-Q learning with
//! twin critics, target policy smoothing with clipped noise, and delayed
//! actor and target updates.
//!
//! The smoothness regulariser is added to the (delayed) actor loss on the
//! deterministic actor output.
use serde::{Deserialize, Serialize};
use tch::{Device, Kind, Tensor};

use super::exploration::{Exploration, NoisyActor};
use super::{Agent, DeterministicActorStep, RegulariserStates, UpdateStats, visit_deterministic_agent};
use crate::checkpoint::{CheckpointError, StateVisitor};
use crate::nn::{ActionScale, Adam, DeterministicActor, RunRng, Tape, TwinCritic, WithTarget, standard_normal};
use crate::regularisers::RegulariserConfig;
use crate::replay::ReplayBuffer;
use crate::setting::{self, LearningRate, SettingError, UnitInterval};

/// TD3 hyperparameters. Defaults: the paper's, except learning rates and
/// network width, which follow CleanRL's `td3_continuous_action.py`
/// (3e-4 and 256×256 instead of 1e-3 and 400×300).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Td3Config {
    /// Hidden layer widths of actor and critics.
    pub hidden: Vec<i64>,
    /// Adam learning rate of the actor.
    pub actor_lr: LearningRate,
    /// Adam learning rate of the critics.
    pub critic_lr: LearningRate,
    /// Discount `γ`.
    pub gamma: UnitInterval,
    /// Target smoothing coefficient `τ`.
    pub tau: UnitInterval,
    /// Minibatch size.
    pub batch_size: usize,
    /// Exploration noise while acting.
    pub exploration: Exploration,
    /// Standard deviation `σ̃` of the target policy smoothing noise (in half-ranges).
    pub policy_noise: f64,
    /// The smoothing noise is clipped to `±c` (in half-ranges).
    pub noise_clip: f64,
    /// Actor and targets are updated every `d` critic updates.
    pub policy_delay: u64,
}

impl Td3Config {
    /// The rules of TD3's settings (keys of `td3:`).
    pub fn check(&self) -> Result<(), SettingError> {
        setting::require(self.policy_delay >= 1, "policy_delay", || format!("`policy_delay` is {}: it must be at least 1", self.policy_delay))?;
        setting::non_negative("policy_noise", "`policy_noise`", self.policy_noise)?;
        setting::non_negative("noise_clip", "`noise_clip`", self.noise_clip)
    }
}

impl Default for Td3Config {
    fn default() -> Self {
        Self {
            hidden: vec![256, 256],
            actor_lr: LearningRate::new(3e-4),
            critic_lr: LearningRate::new(3e-4),
            gamma: UnitInterval::new(0.99),
            tau: UnitInterval::new(0.005),
            batch_size: 256,
            exploration: Exploration::Gaussian { sigma: 0.1 },
            policy_noise: 0.2,
            noise_clip: 0.5,
            policy_delay: 2,
        }
    }
}

/// Target policy smoothing (TD3 eq. 14): `clip(π'(s') + clip(ε, −c, c), low, high)`
/// with `ε = σ̃·N(0, 1)` given as `unit_noise·σ̃`, in half-range units.
pub fn smoothed_target_action(target_action: &Tensor, unit_noise: &Tensor, policy_noise: f64, noise_clip: f64, bounds: &ActionScale) -> Tensor {
    let eps = (unit_noise * policy_noise).clamp(-noise_clip, noise_clip) * &bounds.scale;
    bounds.clamp(&(target_action + eps))
}

/// The clipped double-Q target `y = r + γ(1 − d)·min(Q₁', Q₂')` (TD3 eq. 10).
pub fn clipped_double_q_target(reward: &Tensor, terminated: &Tensor, q1_next: &Tensor, q2_next: &Tensor, gamma: f64) -> Tensor {
    reward + (1.0 - terminated) * gamma * q1_next.minimum(q2_next)
}

/// A TD3 agent with a smoothness regulariser.
pub struct Td3 {
    config: Td3Config,
    regulariser: RegulariserConfig,
    device: Device,
    actor: WithTarget<DeterministicActor>,
    actor_step: DeterministicActorStep,
    critic: WithTarget<TwinCritic>,
    critic_opt: Adam,
    exploring: NoisyActor,
    updates: u64,
    critic_tapes: [Tape; 2],
    target_tape: Tape,
}

impl Td3 {
    /// A new agent for observations of `obs_dim` and actions in `[low, high]`.
    pub fn new(
        config: Td3Config,
        regulariser: RegulariserConfig,
        obs_dim: usize,
        low: &[f64],
        high: &[f64],
        device: Device,
        rng: &mut RunRng,
    ) -> Result<Self, tch::TchError> {
        let (o, a) = (obs_dim as i64, low.len() as i64);
        let actor = WithTarget::new(device, rng, |vs, rng| DeterministicActor::new(&vs.root(), o, &config.hidden, ActionScale::new(low, high, device), rng))?;
        let critic = WithTarget::new(device, rng, |vs, rng| TwinCritic::new(vs, o, a, &config.hidden, rng))?;
        Ok(Self {
            actor_step: DeterministicActorStep::new(&actor, config.actor_lr.get()),
            critic_opt: Adam::new(&critic.params, config.critic_lr.get()),
            exploring: NoisyActor::new(config.exploration.clone(), low, high),
            config,
            regulariser,
            device,
            actor,
            critic,
            updates: 0,
            critic_tapes: Default::default(),
            target_tape: Tape::default(),
        })
    }
}

impl Agent for Td3 {
    fn policy_parameters(&self) -> &Tensor {
        &self.actor.params.values
    }

    fn explore(&mut self, obs: &[f64], rng: &mut RunRng) -> Vec<f64> {
        self.exploring.explore(&self.actor.online, obs, self.device, rng)
    }

    fn exploit(&self, obs: &[f64]) -> Vec<f64> {
        self.actor.online.act(obs, self.device)
    }

    fn episode_start(&mut self) {
        self.exploring.episode_start();
    }

    fn visit_state(&mut self, v: &mut StateVisitor<'_>) -> Result<(), CheckpointError> {
        visit_deterministic_agent(&self.actor, &mut self.actor_step, &self.critic, &mut self.critic_opt, &mut self.exploring, v)?;
        v.count("updates", &mut self.updates)
    }

    fn update(&mut self, replay: &mut ReplayBuffer, rng: &mut RunRng) -> UpdateStats {
        let c = &self.config;
        let b = replay.sample(c.batch_size, rng, self.device);

        let (actor, critic) = (&self.actor, &self.critic);
        let next_q_value = tch::no_grad(|| {
            let target_action = actor.target.head(&actor.target.net.forward_taped(&b.next_obs, &mut self.target_tape));
            let unit_noise = standard_normal(&target_action.size(), rng, self.device);
            let next_action = smoothed_target_action(&target_action, &unit_noise, c.policy_noise, c.noise_clip, &actor.target.bounds);
            let (q1_next_target, q2_next_target) = critic.target.forward_taped(&b.next_obs, &next_action, &mut self.critic_tapes);
            clipped_double_q_target(&b.rewards, &b.terminated, &q1_next_target, &q2_next_target, c.gamma.get())
        });
        let qf_loss = critic.online.mse_backward(&mut self.critic_tapes[0], &b.obs, &b.actions, &next_q_value, &critic.params);
        self.critic_opt.step(&mut self.critic.params);
        self.updates += 1;

        let mut stats = UpdateStats { critic_loss: f64::try_from(&qf_loss).unwrap_or(f64::NAN), ..Default::default() };
        if self.updates.is_multiple_of(c.policy_delay.max(1)) {
            // Only Q₁ drives the actor (TD3 §4.2): J = −E[Q₁(s, π(s))].
            let states = RegulariserStates::sample(&self.regulariser, &b, replay, c.batch_size, rng, self.device);
            let window = states.window();
            let objective = |q: &Tensor| -q.mean(Kind::Float);
            let (actor_loss, regulariser_loss) =
                self.actor_step.run(&mut self.actor, &self.critic.online.q1, &objective, &b.obs, &self.regulariser, &window, rng);
            stats.actor_loss = actor_loss;
            stats.regulariser_loss = regulariser_loss;
            stats.forces = self.actor_step.take_forces();
            self.actor.soft_update(c.tau.get());
            self.critic.soft_update(c.tau.get());
        }
        stats
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(v: &[f32]) -> Tensor {
        Tensor::from_slice(v).reshape([v.len() as i64, 1])
    }

    #[test]
    fn target_smoothing_clips_the_noise_then_the_action() {
        // Bounds [−2, 2]: half-range 2. σ̃ = 0.2, c = 0.5.
        let bounds = ActionScale::new(&[-2.0], &[2.0], Device::Cpu);
        // Unit noise 1 → ε = 0.2 (·2 = 0.4); unit noise 10 → 2.0, clipped to 0.5 (·2 = 1.0);
        // −10 → −1.0; and 1.8 + 1.0 = 2.8 is clipped to the bound 2.
        let a = smoothed_target_action(&t(&[0.0, 0.0, 0.0, 1.8]), &t(&[1.0, 10.0, -10.0, 10.0]), 0.2, 0.5, &bounds);
        let got = Vec::<f32>::try_from(a.flatten(0, -1)).unwrap();
        let want = [0.4f32, 1.0, -1.0, 2.0];
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 1e-6, "{got:?}");
        }
    }

    #[test]
    fn target_takes_the_minimum_critic_and_masks_terminals() {
        // y = r + γ(1 − d) min(Q₁', Q₂'), γ = 0.9.
        let y = clipped_double_q_target(&t(&[1.0, 1.0, -0.5]), &t(&[0.0, 1.0, 0.0]), &t(&[10.0, 10.0, 2.0]), &t(&[4.0, 4.0, 3.0]), 0.9);
        let got = Vec::<f32>::try_from(y.flatten(0, -1)).unwrap();
        let want = [1.0 + 0.9 * 4.0, 1.0, -0.5 + 0.9 * 2.0];
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 1e-5, "{got:?}");
        }
    }
}
