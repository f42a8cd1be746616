//! DDPG — Lillicrap et al., "Continuous control with deep reinforcement
//! learning" (ICLR 2016): one critic, a deterministic actor trained through
//! it, and slowly tracking target networks.
//!
//! **Variant.** The defaults are the re-tuned DDPG of the TD3 paper
//! ("OurDDPG": Gaussian exploration σ = 0.1, τ = 0.005, no weight decay, no
//! small final-layer initialisation), with CleanRL's 3e-4 learning rates and
//! 256×256 layers. The original is one YAML block away (see
//! [`DdpgConfig::original`]): OU noise (θ 0.15, σ 0.2), τ = 0.001, actor
//! lr 1e-4, critic lr 1e-3 with L2 weight decay 1e-2, batch 64, 400×300
//! layers, final layers initialised in ±3e-3.
//!
//! The smoothness regulariser is added to the actor loss on the actor output.
use serde::{Deserialize, Serialize};
use tch::{Device, Kind, Tensor};

use super::exploration::{Exploration, NoisyActor};
use super::{Agent, DeterministicActorStep, RegulariserStates, UpdateStats, visit_deterministic_agent};
use crate::checkpoint::{CheckpointError, StateVisitor};
use crate::nn::{ActionScale, Adam, Critic, DeterministicActor, RunRng, Tape, WithTarget};
use crate::regularisers::RegulariserConfig;
use crate::replay::ReplayBuffer;
use crate::setting::{LearningRate, SettingError, UnitInterval};

/// DDPG hyperparameters (see the module docs for the two variants).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DdpgConfig {
    /// Hidden layer widths of actor and critic.
    pub hidden: Vec<i64>,
    /// Adam learning rate of the actor.
    pub actor_lr: LearningRate,
    /// Adam learning rate of the critic.
    pub critic_lr: LearningRate,
    /// L2 weight decay of the critic (the original: 1e-2).
    pub critic_weight_decay: f64,
    /// Discount `γ`.
    pub gamma: UnitInterval,
    /// Target tracking rate `τ`.
    pub tau: UnitInterval,
    /// Minibatch size.
    pub batch_size: usize,
    /// Exploration noise.
    pub exploration: Exploration,
    /// Re-initialise the last layer of actor and critic in `±final_layer_init`
    /// (the original: 3e-3); `None` keeps the default initialisation.
    pub final_layer_init: Option<f64>,
}

impl DdpgConfig {
    /// The rules of DDPG's settings (keys of `ddpg:`).
    /// Its learning rates and coefficients check themselves as they are read
    /// ([`LearningRate`], [`UnitInterval`]); no rule relates them.
    pub fn check(&self) -> Result<(), SettingError> {
        Ok(())
    }
}

impl Default for DdpgConfig {
    fn default() -> Self {
        Self {
            hidden: vec![256, 256],
            actor_lr: LearningRate::new(3e-4),
            critic_lr: LearningRate::new(3e-4),
            critic_weight_decay: 0.0,
            gamma: UnitInterval::new(0.99),
            tau: UnitInterval::new(0.005),
            batch_size: 256,
            exploration: Exploration::Gaussian { sigma: 0.1 },
            final_layer_init: None,
        }
    }
}

impl DdpgConfig {
    /// The hyperparameters of Lillicrap et al. (2016), §7 (low-dimensional inputs).
    pub fn original() -> Self {
        Self {
            hidden: vec![400, 300],
            actor_lr: LearningRate::new(1e-4),
            critic_lr: LearningRate::new(1e-3),
            critic_weight_decay: 1e-2,
            gamma: UnitInterval::new(0.99),
            tau: UnitInterval::new(0.001),
            batch_size: 64,
            exploration: Exploration::OrnsteinUhlenbeck { theta: 0.15, sigma: 0.2, dt: 1.0 },
            final_layer_init: Some(3e-3),
        }
    }
}

/// A DDPG agent with a smoothness regulariser.
pub struct Ddpg {
    config: DdpgConfig,
    regulariser: RegulariserConfig,
    device: Device,
    actor: WithTarget<DeterministicActor>,
    actor_step: DeterministicActorStep,
    critic: WithTarget<Critic>,
    critic_opt: Adam,
    exploring: NoisyActor,
    critic_tape: Tape,
    target_tape: Tape,
}

impl Ddpg {
    /// A new agent for observations of `obs_dim` and actions in `[low, high]`.
    pub fn new(
        config: DdpgConfig,
        regulariser: RegulariserConfig,
        obs_dim: usize,
        low: &[f64],
        high: &[f64],
        device: Device,
        rng: &mut RunRng,
    ) -> Result<Self, tch::TchError> {
        let (o, a) = (obs_dim as i64, low.len() as i64);
        let last = format!("l{}", config.hidden.len());
        let final_layer = |vs: &tch::nn::VarStore, rng: &mut RunRng| {
            if let Some(bound) = config.final_layer_init {
                crate::nn::reinit_uniform(vs, &last, bound, rng);
            }
        };
        let actor = WithTarget::new_adjusted(
            device,
            rng,
            |vs, rng| DeterministicActor::new(&vs.root(), o, &config.hidden, ActionScale::new(low, high, device), rng),
            final_layer,
        )?;
        let critic = WithTarget::new_adjusted(device, rng, |vs, rng| Critic::new(&vs.root(), o, a, &config.hidden, 1, rng), final_layer)?;
        Ok(Self {
            actor_step: DeterministicActorStep::new(&actor, config.actor_lr.get()),
            critic_opt: Adam::new(&critic.params, config.critic_lr.get()).with_weight_decay(config.critic_weight_decay),
            critic_tape: Tape::default(),
            target_tape: Tape::default(),
            exploring: NoisyActor::new(config.exploration.clone(), low, high),
            config,
            regulariser,
            device,
            actor,
            critic,
        })
    }
}

impl Agent for Ddpg {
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
        visit_deterministic_agent(&self.actor, &mut self.actor_step, &self.critic, &mut self.critic_opt, &mut self.exploring, v)
    }

    fn update(&mut self, replay: &mut ReplayBuffer, rng: &mut RunRng) -> UpdateStats {
        let c = &self.config;
        let b = replay.sample(c.batch_size, rng, self.device);

        // y = r + γ(1 − d)·Q'(s', π'(s')) (Lillicrap et al., Algorithm 1).
        let (actor, critic) = (&self.actor, &self.critic);
        let y = tch::no_grad(|| {
            let next_action = actor.target.head(&actor.target.net.forward_taped(&b.next_obs, &mut self.target_tape));
            let next_q = critic.target.forward_taped(&b.next_obs, &next_action, &mut self.critic_tape);
            &b.rewards + (1.0 - &b.terminated) * c.gamma.get() * &*next_q
        });
        let critic_loss = critic.online.mse_backward(&mut self.critic_tape, &b.obs, &b.actions, &y, &critic.params);
        self.critic_opt.step(&mut self.critic.params);

        // J = −E[Q(s, π(s))].
        let states = RegulariserStates::sample(&self.regulariser, &b, replay, c.batch_size, rng, self.device);
        let window = states.window();
        let objective = |q: &Tensor| -q.mean(Kind::Float);
        let (actor_loss, regulariser_loss) = self.actor_step.run(&mut self.actor, &self.critic.online, &objective, &b.obs, &self.regulariser, &window, rng);

        self.actor.soft_update(c.tau.get());
        self.critic.soft_update(c.tau.get());
        UpdateStats {
            critic_loss: f64::try_from(&critic_loss).unwrap_or(f64::NAN),
            actor_loss,
            regulariser_loss,
            forces: self.actor_step.take_forces(),
            ..Default::default()
        }
    }
}
