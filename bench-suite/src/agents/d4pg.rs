//! D4PG — Barth-Maron et al., "Distributed Distributional Deterministic
//! Policy Gradients" (ICLR 2018): a categorical distributional critic
//! (C51-style: `atoms` atoms on `[v_min, v_max]`), the projected n-step
//! distributional Bellman target, several actors filling one replay, and
//! optionally prioritised replay.
//!
//! The distributed part: `actors` threads act concurrently, each with its own
//! environment, noise and copy of the policy, synchronised with the learner
//! every `actor_sync_period` steps (see `runner::train_distributed`). Their
//! transitions enter the shared replay in actor order at each sync point, so
//! runs stay deterministic.
//!
//! Targets are updated by a hard copy every `target_update_period` learner
//! steps, as in Acme's D4PG. The smoothness regulariser is added to the
//! actor loss on the actor output.
use serde::{Deserialize, Serialize};
use tch::{Device, Kind, Tensor};

use super::exploration::{Exploration, NoisyActor};
use super::{ActorParams, Agent, DeterministicActorStep, DistributedActing, RegulariserStates, UpdateStats, visit_deterministic_agent};
use crate::checkpoint::{CheckpointError, StateVisitor};
use crate::nn::{ActionScale, Adam, Critic, DeterministicActor, RunRng, Tape, Torso, WithTarget, clip_grad_norm, grad, leaf};
use crate::regularisers::RegulariserConfig;
use crate::replay::{PriorityConfig, ReplayBuffer};
use crate::setting::{self, LearningRate, SettingError, UnitInterval};

/// D4PG hyperparameters. Defaults: Acme's D4PG (`acme/agents/jax/d4pg`:
/// its networks, learning rates 1e-4, n = 5, 51 atoms on ±150, Gaussian
/// exploration σ = 0.3, hard target updates every 100 steps, gradients
/// clipped at norm 40 and `∂Q/∂a` at ±1), at the suite's common 256×256
/// width, 4 actors, uniform replay, one update per environment step. Where
/// this differs from Acme, and why, is README's D4PG parameter table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct D4pgConfig {
    /// Hidden layer widths of the actor, and of the critic unless
    /// `critic_hidden` is given.
    pub hidden: Vec<i64>,
    /// The critic's hidden widths (Acme's control-suite D4PG: policy
    /// `[256, 256, 256]`, critic `[512, 512, 256]`); absent: `hidden`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub critic_hidden: Option<Vec<i64>>,
    /// The networks' torso: Acme's `LayerNormMLP` (`layer_norm`, with Acme's
    /// initialisation and the policy's near-zero last layer) or ReLU between
    /// layers (`relu`, PyTorch's initialisation).
    pub torso: Torso,
    /// Each component of `∂Q/∂a` clipped to `±dqda_clipping` in the actor
    /// step (Acme's `clipping`, `rlax.dpg_loss`'s `dqda_clipping` of 1);
    /// absent (`null`): not clipped.
    pub dqda_clipping: Option<f64>,
    /// The policy that acts in the environment and is evaluated: the online
    /// one, which the regulariser trains (every algorithm of the tables), or
    /// its target copy, as Acme's actors and evaluator use.
    pub act_with: ActingPolicy,
    /// Take the actor step on the batch's bootstrap states `s_{t+n}` rather
    /// than its `s_t`, as Acme's learner does (`transitions.next_observation`).
    pub actor_on_next_observation: bool,
    /// Adam learning rate of the actor.
    pub actor_lr: LearningRate,
    /// Adam learning rate of the critic.
    pub critic_lr: LearningRate,
    /// Discount `γ`.
    pub gamma: UnitInterval,
    /// Minibatch size.
    pub batch_size: usize,
    /// Steps `N` of the n-step return.
    pub n_step: usize,
    /// Atoms of the categorical value distribution.
    pub atoms: i64,
    /// Smallest value of the support (choose for the task's discounted return range).
    pub v_min: f64,
    /// Largest value of the support.
    pub v_max: f64,
    /// Exploration noise of every actor.
    pub exploration: Exploration,
    /// Learner steps between hard target updates.
    pub target_update_period: u64,
    /// Prioritised replay (priority: the sample's cross-entropy loss); absent: uniform.
    pub prioritized: Option<PriorityConfig>,
    /// Actor threads.
    pub actors: usize,
    /// Environment steps each actor takes between parameter synchronisations.
    pub actor_sync_period: u64,
    /// Clip the critic's and the actor's gradients, each by its global norm,
    /// to this (Acme's D4PG learner: 40); absent: no clipping.
    pub clip_grad_norm: Option<f64>,
    /// Take the actor step on the critic after this update's critic step;
    /// Acme's default (false) takes both steps from the critic as it was
    /// before the update.
    pub actor_on_updated_critic: bool,
    /// With the ReLU torso, re-draw the actor's last layer from
    /// `U(±final_layer_init)`, so that the first actions sit at the centre of
    /// the `tanh`; absent: PyTorch's initialisation. (The LayerNorm torso's
    /// last layer is Acme's near-zero one.)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub final_layer_init: Option<f64>,
}

/// Which copy of D4PG's policy acts and is evaluated.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActingPolicy {
    /// The online policy.
    #[default]
    Online,
    /// The target policy (Acme's `get_variables` hands actors the target).
    Target,
}

/// D4PG's atoms at most: far above the paper's 51, far below a support that
/// would exhaust memory.
pub const MAX_ATOMS: i64 = 10_000;
/// D4PG's actor threads at most.
pub const MAX_ACTORS: usize = 64;

impl D4pgConfig {
    /// The rules of D4PG's settings (keys of `d4pg:`).
    pub fn check(&self) -> Result<(), SettingError> {
        setting::require((1..=1000).contains(&self.n_step), "n_step", || format!("`n_step` is {}: it must be at least 1 and at most 1000", self.n_step))?;
        setting::require((2..=MAX_ATOMS).contains(&self.atoms), "atoms", || {
            format!("`atoms` is {}: a categorical distribution needs at least 2 (and at most {MAX_ATOMS})", self.atoms)
        })?;
        setting::require(self.actors <= MAX_ACTORS, "actors", || format!("`actors` is {}: at most {MAX_ACTORS} actor threads", self.actors))?;
        setting::require(self.v_min.is_finite() && self.v_max.is_finite() && self.v_min < self.v_max, "v_max", || {
            format!("the support [{}, {}] must be finite with v_min < v_max", self.v_min, self.v_max)
        })?;
        setting::require(self.final_layer_init.is_none_or(|b| b.is_finite() && b > 0.0), "final_layer_init", || {
            format!("`final_layer_init` is {:?}: a bound must be finite and above 0", self.final_layer_init.unwrap_or_default())
        })?;
        setting::require(self.final_layer_init.is_none() || self.torso == Torso::Relu, "final_layer_init", || {
            "`final_layer_init` re-draws the ReLU torso's last layer; the layer_norm torso's last layer is Acme's near-zero one: drop the key or set `torso: relu`".into()
        })?;
        setting::require(self.dqda_clipping.is_none_or(|c| c.is_finite() && c > 0.0), "dqda_clipping", || {
            format!("`dqda_clipping` is {:?}: a clipping bound must be finite and above 0 (null: no clipping)", self.dqda_clipping.unwrap_or_default())
        })?;
        for (key, widths) in [("hidden", Some(&self.hidden)), ("critic_hidden", self.critic_hidden.as_ref())] {
            if let Some(w) = widths {
                setting::require(!w.is_empty() || self.torso == Torso::Relu, key, || {
                    format!("`{key}` is empty: the layer_norm torso begins with a hidden layer")
                })?;
            }
        }
        setting::require(self.target_update_period >= 1, "target_update_period", || {
            format!("`target_update_period` is {}: it must be at least 1", self.target_update_period)
        })
    }
}

impl Default for D4pgConfig {
    fn default() -> Self {
        Self {
            hidden: vec![256, 256],
            actor_lr: LearningRate::new(1e-4),
            critic_lr: LearningRate::new(1e-4),
            gamma: UnitInterval::new(0.99),
            batch_size: 256,
            n_step: 5,
            atoms: 51,
            v_min: -150.0,
            v_max: 150.0,
            exploration: Exploration::Gaussian { sigma: 0.3 },
            target_update_period: 100,
            prioritized: None,
            actors: 4,
            actor_sync_period: 100,
            clip_grad_norm: Some(40.0),
            actor_on_updated_critic: false,
            final_layer_init: None,
            critic_hidden: None,
            torso: Torso::LayerNorm,
            dqda_clipping: Some(1.0),
            act_with: ActingPolicy::Online,
            actor_on_next_observation: false,
        }
    }
}

/// The support `z_i = v_min + i·Δz`, `i = 0..atoms`.
#[derive(Debug)]
pub struct CategoricalSupport {
    /// `v_min`.
    pub v_min: f64,
    /// `v_max`.
    pub v_max: f64,
    /// The atoms `z`, `[1, atoms]`.
    pub z: Tensor,
}

impl CategoricalSupport {
    /// `atoms` evenly spaced atoms on `[v_min, v_max]`.
    pub fn new(v_min: f64, v_max: f64, atoms: i64, device: Device) -> Self {
        Self { v_min, v_max, z: Tensor::linspace(v_min, v_max, atoms, (Kind::Float, device)).reshape([1, atoms]) }
    }

    fn delta(&self) -> f64 {
        (self.v_max - self.v_min) / (self.z.size()[1] - 1) as f64
    }

    /// The mean `Σ p_i z_i` of distributions `probs`, `[B, 1]`.
    pub fn mean(&self, probs: &Tensor) -> Tensor {
        (probs * &self.z).sum_dim_intlist(-1, true, Kind::Float)
    }
}

/// Projects the target distribution `r + γ^m z` (probabilities `next_probs`
/// on the support) back onto the support (Bellemare et al. 2017, Algorithm 1):
/// each shifted atom is clipped to `[v_min, v_max]` and its mass split
/// between the two neighbouring atoms in proportion to closeness.
/// `discounts` is `γ^m`, or 0 after a terminal state (all mass at `r`).
pub fn categorical_projection(next_probs: &Tensor, returns: &Tensor, discounts: &Tensor, support: &CategoricalSupport) -> Tensor {
    let tz = (returns + discounts * &support.z).clamp(support.v_min, support.v_max);
    let b = (tz - support.v_min) / support.delta();
    // Clamped: rounding can put `b` a hair past the last atom.
    let last = (support.z.size()[1] - 1) as f64;
    let lower = b.floor().clamp(0.0, last);
    let upper = b.ceil().clamp(0.0, last);
    // Where b lands on an atom, lower == upper and both weights below are 0:
    // all of the mass goes to that atom.
    let on_atom = lower.eq_tensor(&upper).to_kind(Kind::Float);
    let w_lower = (&upper - &b) + on_atom;
    let w_upper = &b - &lower;
    let zeros = next_probs.zeros_like();
    zeros.scatter_add(1, &lower.to_kind(Kind::Int64), &(next_probs * w_lower)).scatter_add(1, &upper.to_kind(Kind::Int64), &(next_probs * w_upper))
}

/// A D4PG agent with a smoothness regulariser.
pub struct D4pg {
    config: D4pgConfig,
    regulariser: RegulariserConfig,
    device: Device,
    obs_dim: i64,
    low: Vec<f64>,
    high: Vec<f64>,
    actor: WithTarget<DeterministicActor>,
    actor_step: DeterministicActorStep,
    critic: WithTarget<Critic>,
    critic_opt: Adam,
    support: CategoricalSupport,
    exploring: NoisyActor,
    updates: u64,
    critic_tape: Tape,
    target_tape: Tape,
}

impl D4pg {
    /// A new agent for observations of `obs_dim` and actions in `[low, high]`.
    pub fn new(
        config: D4pgConfig,
        regulariser: RegulariserConfig,
        obs_dim: usize,
        low: &[f64],
        high: &[f64],
        device: Device,
        rng: &mut RunRng,
    ) -> Result<Self, tch::TchError> {
        let (o, a) = (obs_dim as i64, low.len() as i64);
        let last = format!("l{}", config.hidden.len());
        let actor = WithTarget::new_adjusted(
            device,
            rng,
            |vs, rng| DeterministicActor::with_torso(&vs.root(), o, &config.hidden, config.torso, ActionScale::new(low, high, device), rng),
            |vs, rng| {
                if let Some(bound) = config.final_layer_init {
                    crate::nn::reinit_uniform(vs, &last, bound, rng);
                }
            },
        )?;
        let critic_hidden = config.critic_hidden.as_ref().unwrap_or(&config.hidden);
        let critic = WithTarget::new(device, rng, |vs, rng| Critic::with_torso(&vs.root(), o, a, critic_hidden, config.torso, config.atoms, rng))?;
        Ok(Self {
            actor_step: DeterministicActorStep::new(&actor, config.actor_lr.get())
                .with_clip_grad_norm(config.clip_grad_norm)
                .with_dqda_clipping(config.dqda_clipping),
            critic_opt: Adam::new(&critic.params, config.critic_lr.get()),
            critic_tape: Tape::default(),
            target_tape: Tape::default(),
            support: CategoricalSupport::new(config.v_min, config.v_max, config.atoms, device),
            exploring: NoisyActor::new(config.exploration.clone(), low, high),
            obs_dim: o,
            low: low.to_vec(),
            high: high.to_vec(),
            config,
            regulariser,
            device,
            actor,
            critic,
            updates: 0,
        })
    }
}

impl D4pg {
    /// The actor step: `J = −E[mean of Z(s, π(s))]` on `policy_states`
    /// plus the regulariser.
    fn actor_update(&mut self, b: &crate::replay::Batch, policy_states: &Tensor, replay: &ReplayBuffer, rng: &mut RunRng) -> (f64, f64) {
        let states = RegulariserStates::sample(&self.regulariser, b, replay, self.config.batch_size, rng, self.device);
        let window = states.window();
        let support = &self.support;
        let objective = |logits: &Tensor| -support.mean(&logits.softmax(-1, Kind::Float)).mean(Kind::Float);
        self.actor_step.run(&mut self.actor, &self.critic.online, &objective, policy_states, &self.regulariser, &window, rng)
    }
}

/// The copy of `actor` that acts and is evaluated ([`ActingPolicy`]): the
/// network, its variables and its flat values.
fn acting(actor: &WithTarget<DeterministicActor>, how: ActingPolicy) -> (&DeterministicActor, &tch::nn::VarStore, &Tensor) {
    match how {
        ActingPolicy::Online => (&actor.online, &actor.vs, &actor.params.values),
        ActingPolicy::Target => (&actor.target, &actor.target_vs, actor.target_values()),
    }
}

impl Agent for D4pg {
    fn policy_parameters(&self) -> &Tensor {
        acting(&self.actor, self.config.act_with).2
    }

    fn explore(&mut self, obs: &[f64], rng: &mut RunRng) -> Vec<f64> {
        self.exploring.explore(acting(&self.actor, self.config.act_with).0, obs, self.device, rng)
    }

    fn exploit(&self, obs: &[f64]) -> Vec<f64> {
        acting(&self.actor, self.config.act_with).0.act(obs, self.device)
    }

    fn episode_start(&mut self) {
        self.exploring.episode_start();
    }

    fn visit_state(&mut self, v: &mut StateVisitor<'_>) -> Result<(), CheckpointError> {
        visit_deterministic_agent(&self.actor, &mut self.actor_step, &self.critic, &mut self.critic_opt, &mut self.exploring, v)?;
        v.count("updates", &mut self.updates)
    }

    fn configure_replay(&self, replay: &mut ReplayBuffer) {
        if let Some(p) = &self.config.prioritized {
            replay.enable_priorities(p.clone());
        }
    }

    fn distributed_acting(&self) -> Option<DistributedActing> {
        (self.config.actors > 1).then_some(DistributedActing { actors: self.config.actors, sync_period: self.config.actor_sync_period.max(1) })
    }

    fn actor_params(&self) -> Option<ActorParams> {
        Some(ActorParams::of(
            acting(&self.actor, self.config.act_with).1,
            self.obs_dim,
            &self.config.hidden,
            self.config.torso,
            &self.low,
            &self.high,
            &self.config.exploration,
        ))
    }

    fn update(&mut self, replay: &mut ReplayBuffer, rng: &mut RunRng) -> UpdateStats {
        let c = &self.config;
        let nb = replay.sample_n_step(c.batch_size, c.n_step, c.gamma.get(), rng, self.device);
        let b = &nb.batch;

        // The projected n-step distributional target Φ(R + γ^m Z'(s_{t+m}, π'(s_{t+m}))).
        let (actor, critic) = (&self.actor, &self.critic);
        let target = tch::no_grad(|| {
            let next_action = actor.target.head(&actor.target.net.forward_taped(&nb.bootstrap_obs, &mut self.target_tape));
            let next_probs = critic.target.forward_taped(&nb.bootstrap_obs, &next_action, &mut self.critic_tape).softmax(-1, Kind::Float);
            categorical_projection(&next_probs, &nb.returns, &nb.bootstrap_discount, &self.support)
        });
        // Acme takes the actor step on the critic as it was before this update.
        let actor_first = !c.actor_on_updated_critic;
        let policy_states = if c.actor_on_next_observation { nb.bootstrap_obs.shallow_clone() } else { b.obs.shallow_clone() };
        let mut actor_losses = if actor_first { Some(self.actor_update(b, &policy_states, replay, rng)) } else { None };

        let (critic, c) = (&self.critic, &self.config);
        let logits = leaf(&tch::no_grad(|| critic.online.forward_taped(&b.obs, &b.actions, &mut self.critic_tape)));
        let cross_entropy = -(target * logits.log_softmax(-1, Kind::Float)).sum_dim_intlist(-1, true, Kind::Float);
        let critic_loss = (&cross_entropy * &nb.weights).mean(Kind::Float);
        let grad_logits = grad(&critic_loss, &logits);
        tch::no_grad(|| critic.online.backward_weights(&mut self.critic_tape, &grad_logits, &critic.params));
        if let Some(max) = c.clip_grad_norm {
            clip_grad_norm(&self.critic.params.grads, max);
        }
        self.critic_opt.step(&mut self.critic.params);
        if c.prioritized.is_some() {
            let priorities = Vec::<f64>::try_from(cross_entropy.detach().to_kind(Kind::Double).flatten(0, -1)).unwrap_or_default();
            replay.update_priorities(&nb.slots, &priorities);
        }
        if !actor_first {
            actor_losses = Some(self.actor_update(b, &policy_states, replay, rng));
        }
        let (actor_loss, regulariser_loss) = actor_losses.expect("the actor step ran");
        let c = &self.config;

        self.updates += 1;
        if self.updates.is_multiple_of(c.target_update_period.max(1)) {
            self.actor.soft_update(1.0);
            self.critic.soft_update(1.0);
        }
        UpdateStats {
            critic_loss: f64::try_from(&critic_loss).unwrap_or(f64::NAN),
            actor_loss,
            regulariser_loss,
            forces: self.actor_step.take_forces(),
            ..Default::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn its_settings_rules_name_the_key_that_breaks_them() {
        assert_eq!(D4pgConfig::default().check(), Ok(()));
        for (bad, key) in [
            (D4pgConfig { atoms: 1, ..D4pgConfig::default() }, "atoms"),
            (D4pgConfig { v_min: 5.0, v_max: 5.0, ..D4pgConfig::default() }, "v_max"),
            (D4pgConfig { n_step: 0, ..D4pgConfig::default() }, "n_step"),
            (D4pgConfig { actors: MAX_ACTORS + 1, ..D4pgConfig::default() }, "actors"),
            (D4pgConfig { final_layer_init: Some(0.0), torso: Torso::Relu, ..D4pgConfig::default() }, "final_layer_init"),
            (D4pgConfig { final_layer_init: Some(f64::NAN), torso: Torso::Relu, ..D4pgConfig::default() }, "final_layer_init"),
            (D4pgConfig { final_layer_init: Some(1e-4), ..D4pgConfig::default() }, "final_layer_init"),
            (D4pgConfig { dqda_clipping: Some(0.0), ..D4pgConfig::default() }, "dqda_clipping"),
            (D4pgConfig { critic_hidden: Some(vec![]), ..D4pgConfig::default() }, "critic_hidden"),
        ] {
            assert_eq!(bad.check().unwrap_err().key, key);
        }
    }

    #[test]
    fn a_near_zero_final_layer_starts_every_action_at_the_centre_of_tanh() {
        // Cartpole-swingup's sizes: 5 observations, 1 action in [−1, 1]. Acme's
        // torso ends in a near-zero layer (variance 1e-4/256); the ReLU torso
        // with its last layer in ±1e-4 gives at most 1e-4·(256 + 1)·max h;
        // PyTorch's initialisation (±1/√256 on 256 units) puts it far from 0.
        let obs: Vec<Vec<f64>> = (0..32).map(|i| (0..5).map(|j| ((i * 5 + j) as f64 * 0.7).sin() * 3.0).collect()).collect();
        let largest = |torso, final_layer_init| {
            let config = D4pgConfig { torso, final_layer_init, ..D4pgConfig::default() };
            let agent = D4pg::new(config, RegulariserConfig::Vanilla, 5, &[-1.0], &[1.0], Device::Cpu, &mut crate::nn::run_rng(0, 0)).unwrap();
            obs.iter().map(|o| agent.exploit(o)[0].abs()).fold(0.0, f64::max)
        };
        let (acme, near_zero, default) = (largest(Torso::LayerNorm, None), largest(Torso::Relu, Some(1e-4)), largest(Torso::Relu, None));
        assert!(acme < 0.02, "Acme's torso: |a| up to {acme}");
        assert!(near_zero < 0.02, "near-zero final layer: |a| up to {near_zero}");
        assert!(default > 0.05, "default final layer: |a| up to {default}");
    }

    #[test]
    fn the_target_policy_acts_when_asked_and_the_online_one_otherwise() {
        let agent = |act_with| {
            let config = D4pgConfig { act_with, hidden: vec![8, 8], target_update_period: 1000, ..D4pgConfig::default() };
            D4pg::new(config, RegulariserConfig::Vanilla, 3, &[-1.0], &[1.0], Device::Cpu, &mut crate::nn::run_rng(4, 0)).unwrap()
        };
        let (mut online, target) = (agent(ActingPolicy::Online), agent(ActingPolicy::Target));
        // Move the online actor away from its target.
        tch::no_grad(|| {
            let _ = online.actor.params.values.g_add_scalar_(0.01);
        });
        let mut target_moved = agent(ActingPolicy::Target);
        tch::no_grad(|| {
            let _ = target_moved.actor.params.values.g_add_scalar_(0.01);
        });
        let obs = [0.3, -0.2, 0.5];
        assert_ne!(online.exploit(&obs), target.exploit(&obs));
        assert_eq!(target_moved.exploit(&obs), target.exploit(&obs), "the target acts, not the online actor");
        assert_eq!(target_moved.policy_parameters().size(), target.policy_parameters().size());
    }

    fn project(probs: &[f32], ret: f32, discount: f32) -> Vec<f32> {
        // Support {−2, −1, 0, 1, 2}: Δz = 1.
        let support = CategoricalSupport::new(-2.0, 2.0, 5, Device::Cpu);
        let p = Tensor::from_slice(probs).reshape([1, 5]);
        let r = Tensor::from_slice(&[ret]).reshape([1, 1]);
        let d = Tensor::from_slice(&[discount]).reshape([1, 1]);
        Vec::<f32>::try_from(categorical_projection(&p, &r, &d, &support).flatten(0, -1)).unwrap()
    }

    fn close(got: &[f32], want: &[f32]) {
        assert!(got.iter().zip(want).all(|(g, w)| (g - w).abs() < 1e-6), "got {got:?}, want {want:?}");
    }

    #[test]
    fn identity_when_nothing_changes() {
        close(&project(&[0.1, 0.2, 0.3, 0.25, 0.15], 0.0, 1.0), &[0.1, 0.2, 0.3, 0.25, 0.15]);
    }

    #[test]
    fn shift_between_atoms_splits_the_mass() {
        // All mass at z = 0, r = 0.25, γ = 1: Tz = 0.25 → 0.75 on 0, 0.25 on 1.
        close(&project(&[0.0, 0.0, 1.0, 0.0, 0.0], 0.25, 1.0), &[0.0, 0.0, 0.75, 0.25, 0.0]);
        // Mass ½ at −1 and ½ at 1, r = 0.5, γ = 0.5: Tz = 0 and 1 → exactly on atoms.
        close(&project(&[0.0, 0.5, 0.0, 0.5, 0.0], 0.5, 0.5), &[0.0, 0.0, 0.5, 0.5, 0.0]);
    }

    #[test]
    fn terminal_transitions_put_all_mass_at_the_reward() {
        // γ^m = 0: every atom maps to r = −0.5 → half on −1, half on 0, whatever p was.
        close(&project(&[0.2, 0.2, 0.2, 0.2, 0.2], -0.5, 0.0), &[0.0, 0.5, 0.5, 0.0, 0.0]);
    }

    #[test]
    fn values_outside_the_support_are_clipped_to_its_ends() {
        // r = 3 lands every atom above v_max = 2; r = −7 below v_min.
        close(&project(&[0.2, 0.2, 0.2, 0.2, 0.2], 3.0, 0.5), &[0.0, 0.0, 0.0, 0.0, 1.0]);
        close(&project(&[0.2, 0.2, 0.2, 0.2, 0.2], -7.0, 1.0), &[1.0, 0.0, 0.0, 0.0, 0.0]);
        // Partly out: mass ½ at 2 with r = 1 (→ 3, clipped to 2) and ½ at −2 (→ −1).
        close(&project(&[0.5, 0.0, 0.0, 0.0, 0.5], 1.0, 1.0), &[0.0, 0.5, 0.0, 0.0, 0.5]);
    }

    #[test]
    fn projection_stays_on_the_support_at_its_ends() {
        // r + γz past v_max (and v_min) lands on the end atoms, never beyond.
        let support = CategoricalSupport::new(-1.0, 1.0, 3, Device::Cpu);
        let p = Tensor::from_slice(&[0.2f32, 0.3, 0.5]).reshape([1, 3]);
        for r in [1.0e-7f32, 5.0, -5.0] {
            let m = categorical_projection(&p, &Tensor::from_slice(&[r]).reshape([1, 1]), &Tensor::from_slice(&[1.0f32]).reshape([1, 1]), &support);
            let v = Vec::<f32>::try_from(m.view([-1])).unwrap();
            assert!((v.iter().sum::<f32>() - 1.0).abs() < 1e-6, "{r}: {v:?}");
        }
    }

    #[test]
    fn acme_defaults_clip_at_40_and_step_the_actor_on_the_critic_before_its_update() {
        let c = D4pgConfig::default();
        assert_eq!((c.clip_grad_norm, c.actor_on_updated_critic), (Some(40.0), false));
        assert_eq!((c.torso, c.dqda_clipping), (Torso::LayerNorm, Some(1.0)));
    }

    #[test]
    fn projection_conserves_probability() {
        let support = CategoricalSupport::new(-10.0, 10.0, 51, Device::Cpu);
        let mut rng = crate::nn::run_rng(3, 0);
        let p = crate::nn::standard_normal(&[64, 51], &mut rng, Device::Cpu).softmax(-1, Kind::Float);
        let r = crate::nn::standard_normal(&[64, 1], &mut rng, Device::Cpu).clamp(-3.0, 3.0);
        let d = crate::nn::standard_normal(&[64, 1], &mut rng, Device::Cpu).abs().clamp(0.0, 1.0);
        let m = categorical_projection(&p, &r, &d, &support);
        let sums = Vec::<f32>::try_from(m.sum_dim_intlist(-1, false, Kind::Float)).unwrap();
        assert!(sums.iter().all(|s| (s - 1.0).abs() < 1e-5), "{sums:?}");
    }
}
