//! Soft Actor-Critic — Haarnoja et al., "Soft Actor-Critic Algorithms and
//! Applications" (2018): twin Q critics with target networks, a tanh-squashed
//! Gaussian policy, and automatic entropy tuning toward `H = −|A|`.
//!
//! The smoothness regulariser is added to the actor loss on the policy's
//! deterministic action `tanh(μ(s))` (scaled to the environment's bounds).
//!
//! The policy, its draws and their gradient are [`SquashedGaussianActor`]'s;
//! the networks' backward passes are [`Mlp::backward`](crate::nn::Mlp::backward).
//! This file is the update: the soft Bellman target, the critics' step, the
//! policy's step with the regulariser, and the temperature's step.
use serde::{Deserialize, Serialize};
use tch::{Device, Tensor, nn};

use super::{ActorForces, Agent, Phase, PhaseTimer, PolicyCopy, RegulariserStates, UpdateStats, regulariser_step};
use crate::checkpoint::{CheckpointError, StateVisitor};
use crate::nn::{
    Adam, FlatParams, GradWrite, Mlp, PolicyObjective, PolicyTape, RunRng, SpectralNorm, SquashedGaussianActor, Tape, TapedNetwork, TwinCritic, WithTarget,
    first_row, obs_tensor, run_rng, soft_bellman_target,
};
use crate::regularisers::{RegulariserConfig, StateWindow};
use crate::replay::ReplayBuffer;
use crate::setting::{LearningRate, SettingError, UnitInterval};

/// SAC hyperparameters; the defaults are the paper's (Haarnoja et al. 2018, Table 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SacConfig {
    /// Hidden layer widths of actor and critics.
    pub hidden: Vec<i64>,
    /// Adam learning rate of the actor.
    pub actor_lr: LearningRate,
    /// Adam learning rate of the critics.
    pub critic_lr: LearningRate,
    /// Adam learning rate of the entropy temperature.
    pub alpha_lr: LearningRate,
    /// Discount `γ`.
    pub gamma: UnitInterval,
    /// Target smoothing coefficient `τ`.
    pub tau: UnitInterval,
    /// Minibatch size.
    pub batch_size: usize,
    /// Tune the temperature `α` toward the target entropy.
    pub autotune: bool,
    /// Initial (or, without autotune, fixed) temperature `α`.
    pub alpha: f64,
    /// Target entropy; `None` means `−|A|`.
    pub target_entropy: Option<f64>,
    /// The pixel encoder and update schedule, used only on pixel observations
    /// ([`super::pixel_sac`]).
    #[serde(skip_serializing_if = "EncoderConfig::is_default")]
    pub encoder: EncoderConfig,
}

/// The pixel encoder and the update schedule of SAC from pixels (DrQ's
/// defaults); [`super::pixel_sac`] builds and trains it, SAC's config carries it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EncoderConfig {
    /// Channels of every convolution.
    pub filters: i64,
    /// Convolutions (the first with stride 2).
    pub layers: usize,
    /// Width of the feature after the linear layer.
    pub feature_dim: i64,
    /// Random-shift augmentation: pixels of replicated border (0: none).
    pub augment_pad: i64,
    /// Updates per actor and temperature step.
    pub actor_update_every: usize,
    /// Updates per target-critic update.
    pub target_update_every: usize,
}

impl Default for EncoderConfig {
    fn default() -> Self {
        Self { filters: 32, layers: 4, feature_dim: 50, augment_pad: 0, actor_update_every: 2, target_update_every: 2 }
    }
}

impl EncoderConfig {
    /// Whether every field has its default (the state-based runs' result files leave it out).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

impl SacConfig {
    /// The rules of SAC's settings (keys of `sac:`).
    /// Its learning rates and coefficients check themselves as they are read
    /// ([`LearningRate`], [`UnitInterval`]); no rule relates them.
    pub fn check(&self) -> Result<(), SettingError> {
        Ok(())
    }
}

impl Default for SacConfig {
    fn default() -> Self {
        Self {
            hidden: vec![256, 256],
            actor_lr: LearningRate::new(3e-4),
            critic_lr: LearningRate::new(3e-4),
            alpha_lr: LearningRate::new(3e-4),
            gamma: UnitInterval::new(0.99),
            tau: UnitInterval::new(0.005),
            batch_size: 256,
            autotune: true,
            alpha: 1.0,
            target_entropy: None,
            encoder: EncoderConfig::default(),
        }
    }
}

/// SAC's entropy temperature `α = exp(log α)`, tuned toward a target entropy
/// `H̄` by `J(α) = E[−α(log π + H̄)]` when `autotune` is on.
pub(crate) struct Temperature {
    log_alpha: FlatParams,
    opt: Option<Adam>,
    _vs: nn::VarStore,
    target_entropy: f64,
}

impl Temperature {
    /// The temperature of `config` for `act_dim` action dimensions (`H̄ = −|A|` by default).
    pub(crate) fn new(config: &SacConfig, act_dim: i64, device: Device) -> Self {
        let mut vs = nn::VarStore::new(device);
        let _ = vs.root().var("log_alpha", &[1], nn::Init::Const(config.alpha.ln()));
        let log_alpha = FlatParams::adopt(&mut vs);
        let opt = config.autotune.then(|| Adam::new(&log_alpha, config.alpha_lr.get()));
        Self { log_alpha, opt, _vs: vs, target_entropy: config.target_entropy.unwrap_or(-(act_dim as f64)) }
    }

    /// `α`.
    pub(crate) fn alpha(&self) -> f64 {
        f64::try_from(&self.log_alpha.values).expect("one value").exp()
    }

    /// One step on the batch's `mean log π`, at the `alpha` the update used:
    /// with `α = exp(log α)`, `∂J/∂log α = −α·(mean log π + H̄)`.
    pub(crate) fn step(&mut self, alpha: f64, mean_log_pi: f64) {
        if let Some(opt) = &mut self.opt {
            let _ = self.log_alpha.grads.fill_(-alpha * (mean_log_pi + self.target_entropy));
            opt.step(&mut self.log_alpha);
        }
    }
}

/// Recorded passes of one update, kept to reuse their buffers.
#[derive(Default)]
struct Tapes {
    actor: PolicyTape,
    critics: [Tape; 2],
    regulariser: PolicyTape,
}

/// A SAC agent with a smoothness regulariser.
pub struct Sac {
    config: SacConfig,
    regulariser: RegulariserConfig,
    device: Device,
    actor: SquashedGaussianActor,
    /// Owns the actor's variables (their values live in `actor_params`).
    _actor_vs: nn::VarStore,
    actor_params: FlatParams,
    actor_opt: Adam,
    /// The smoothness method's Polyak copy of the actor, where it has one.
    actor_copy: Option<PolicyCopy>,
    /// The actor's spectrally normalised weights, where the method has them.
    spectral_norm: Option<SpectralNorm>,
    critic: WithTarget<TwinCritic>,
    critic_opt: Adam,
    temperature: Temperature,
    tapes: Tapes,
    /// Per-phase timing for the learner benchmark (off by default).
    pub timer: PhaseTimer,
}

impl Sac {
    /// A new agent for observations of `obs_dim` and actions bounded by
    /// `[low, high]` per dimension.
    pub fn new(
        config: SacConfig,
        regulariser: RegulariserConfig,
        obs_dim: usize,
        low: &[f64],
        high: &[f64],
        device: Device,
        rng: &mut RunRng,
    ) -> Result<Self, tch::TchError> {
        let act_dim = low.len() as i64;
        let obs_dim = obs_dim as i64;
        let extra = regulariser.extra_outputs(act_dim);
        let mut actor_vs = nn::VarStore::new(device);
        let actor = match regulariser.lipsnet() {
            Some(shape) => SquashedGaussianActor::lipsnet(&actor_vs.root(), obs_dim, &config.hidden, low, high, &shape, device, rng),
            None => SquashedGaussianActor::with_extra_outputs(&actor_vs.root(), obs_dim, &config.hidden, low, high, extra, device, rng),
        };
        let actor_params = FlatParams::adopt(&mut actor_vs);
        let actor_copy = PolicyCopy::of(&regulariser, &actor_params, device, |p| Mlp::new(p, obs_dim, &config.hidden, 2 * act_dim + extra, &mut run_rng(0, 0)));
        let critic = WithTarget::new(device, rng, |vs, rng| TwinCritic::new(vs, obs_dim, act_dim, &config.hidden, rng))?;
        // Drawn last, so that every network starts as Vanilla's does.
        let spectral_norm =
            regulariser.normalised_layers().map(|layers| SpectralNorm::new(&actor_params, &actor.normalised_blocks(layers, &actor_params), rng));
        Ok(Self {
            actor_opt: Adam::new(&actor_params, config.actor_lr.get()),
            actor_copy,
            spectral_norm,
            critic_opt: Adam::new(&critic.params, config.critic_lr.get()),
            temperature: Temperature::new(&config, act_dim, device),
            config,
            regulariser,
            device,
            actor,
            _actor_vs: actor_vs,
            actor_params,
            critic,
            tapes: Tapes::default(),
            timer: PhaseTimer::default(),
        })
    }

    /// `α = exp(log α)`.
    fn alpha(&self) -> f64 {
        self.temperature.alpha()
    }
}

impl Sac {
    /// Writes `∇_θ J_π` on `obs` into the actor's gradient buffer; returns
    /// the objective and `∂J/∂a` of its critic part.
    fn policy_gradient_step(&mut self, obs: &Tensor, alpha: f64, rng: &mut RunRng) -> (PolicyObjective, Tensor, Tensor) {
        let (actor, critic, tapes) = (&self.actor, &self.critic, &mut self.tapes);
        let batch = obs.size()[0] as f64;
        tch::no_grad(|| {
            let out = actor.net.forward_taped(obs, &mut tapes.actor);
            let pi = actor.sample(&out, rng);
            let mean = actor.mean(&out).copy();
            let (q1_pi, q2_pi) = critic.online.forward_taped(obs, &pi.action, &mut tapes.critics);
            let policy = PolicyObjective::of(&pi.log_prob, &q1_pi, &q2_pi, alpha);
            let grad_action = critic.online.backward_action_of_min(&mut tapes.critics, &policy.q1_smaller, -1.0 / batch);
            let grad_out = actor.policy_gradient(&pi, &grad_action, alpha / batch);
            actor.net.backward_weights(&mut tapes.actor, &grad_out, &self.actor_params, GradWrite::Overwrite);
            (policy, grad_action, mean)
        })
    }

    /// Adds the regulariser's gradient on `window` to the actor's; returns its value.
    fn regulariser_gradient_step(&mut self, window: &StateWindow<'_>, rng: &mut RunRng) -> f64 {
        let actor = &self.actor;
        // The deterministic action, then the method's own columns (none for most).
        let seen = |out: &Tensor| {
            let action = actor.deterministic(out);
            let extra = actor.extra(out);
            if extra.size()[1] == 0 { action } else { Tensor::cat(&[action, extra], -1) }
        };
        let seen = &seen;
        let copy = self.actor_copy.as_ref().map(|c| move |s: &Tensor| seen(&c.forward(s)));
        let target = copy.as_ref().map(|f| f as &dyn Fn(&Tensor) -> Tensor);
        regulariser_step(&self.regulariser, &actor.net, &seen, target, &self.actor_params, window, rng, &mut self.tapes.regulariser)
    }
}

impl Agent for Sac {
    fn policy_parameters(&self) -> &Tensor {
        &self.actor_params.values
    }

    fn visit_state(&mut self, v: &mut StateVisitor<'_>) -> Result<(), CheckpointError> {
        self.actor_params.visit_state("actor", v)?;
        self.actor_opt.visit_state("actor_opt", v)?;
        if let Some(copy) = &self.actor_copy {
            copy.visit_state("actor_copy", v)?;
        }
        if let Some(sn) = &mut self.spectral_norm {
            sn.visit_state("actor_spectral_norm", v)?;
        }
        self.critic.visit_state("critic", v)?;
        self.critic_opt.visit_state("critic_opt", v)?;
        self.temperature.log_alpha.visit_state("log_alpha", v)?;
        match &mut self.temperature.opt {
            Some(opt) => opt.visit_state("log_alpha_opt", v),
            None => Ok(()),
        }
    }

    fn explore(&mut self, obs: &[f64], rng: &mut RunRng) -> Vec<f64> {
        tch::no_grad(|| first_row(&self.actor.sample(&self.actor.net.forward(&obs_tensor(obs, self.device)), rng).action))
    }

    fn exploit(&self, obs: &[f64]) -> Vec<f64> {
        tch::no_grad(|| first_row(&self.actor.deterministic(&self.actor.net.forward(&obs_tensor(obs, self.device)))))
    }

    fn update(&mut self, replay: &mut ReplayBuffer, rng: &mut RunRng) -> UpdateStats {
        self.timer.start();
        let c = &self.config;
        let b = replay.sample(c.batch_size, rng, self.device);
        let alpha = self.alpha();
        let (actor, critic, tapes) = (&self.actor, &self.critic, &mut self.tapes);
        self.timer.lap(Phase::SampleBatch);

        // Soft Bellman target (Haarnoja et al. 2018, eq. 3): no gradient.
        let next_q_value = tch::no_grad(|| {
            let next = actor.sample(&actor.net.forward_taped(&b.next_obs, &mut tapes.actor), rng);
            let (q1_next_target, q2_next_target) = critic.target.forward_taped(&b.next_obs, &next.action, &mut tapes.critics);
            soft_bellman_target(&b.rewards, &b.terminated, &q1_next_target, &q2_next_target, &next.log_prob, alpha, c.gamma.get())
        });
        self.timer.lap(Phase::BellmanTarget);

        // Critic step: J_Q = mse(Q₁, y) + mse(Q₂, y).
        let qf_loss = critic.online.mse_backward(&mut tapes.critics[0], &b.obs, &b.actions, &next_q_value, &critic.params);
        // The targets' Polyak update, θ̄ ← τθ + (1 − τ)θ̄, rides on Adam's pass:
        // the critics do not change again in this update.
        self.critic.step_and_soft_update(&mut self.critic_opt, c.tau.get());
        self.timer.lap(Phase::CriticStep);

        // Policy step: J_π = E[α·log π(a|s) − min_k Q_k(s, a)], a = tanh(μ + σε).
        // The critics give ∂J/∂a (no weight gradients: the step does not
        // train them), each sample through the smaller critic only, which is
        // all the minimum's gradient reaches; the squashed Gaussian's
        // derivative is written out in `policy_gradient`.
        let (policy, grad_action, mean) = self.policy_gradient_step(&b.obs, alpha, rng);
        let objective_grads = self.actor_params.grads.copy();
        let states = RegulariserStates::sample(&self.regulariser, &b, replay, self.config.batch_size, rng, self.device);
        let regulariser_loss = self.regulariser_gradient_step(&states.window(), rng);
        let forces = ActorForces::measure(&objective_grads, &self.actor_params.grads, &grad_action, &mean, self.regulariser != RegulariserConfig::Vanilla);
        // Spectral normalisation: the step trains the raw weights, the network then uses them normalised.
        if let Some(sn) = &self.spectral_norm {
            sn.to_raw(&self.actor_params);
        }
        self.actor_opt.step(&mut self.actor_params);
        if let Some(sn) = &mut self.spectral_norm {
            sn.to_normalised(&self.actor_params);
        }
        if let Some(copy) = &mut self.actor_copy {
            copy.track(&self.actor_params);
        }
        self.timer.lap(Phase::ActorStep);

        // Temperature: J(α) = E[−α(log π + H̄)]; with α = exp(log α),
        // ∂J/∂log α = −α·E[log π + H̄].
        self.temperature.step(alpha, policy.mean_log_pi);
        self.timer.lap(Phase::TemperatureStep);

        let stats = UpdateStats {
            critic_loss: f64::try_from(&qf_loss).unwrap_or(f64::NAN),
            actor_loss: policy.loss + regulariser_loss,
            regulariser_loss,
            temperature: Some(alpha),
            entropy: Some(-policy.mean_log_pi),
            // J_π = α·mean log π − mean min Q.
            q_policy: Some(alpha * policy.mean_log_pi - policy.loss),
            forces: Some(forces),
        };
        self.timer.lap(Phase::LossReadBack);
        stats
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nn::{Mlp, leaf, run_rng};
    use crate::replay::Transition;
    use tch::Kind;

    fn agent(seed: u64) -> Sac {
        let cfg = SacConfig { hidden: vec![16, 16], batch_size: 8, ..SacConfig::default() };
        Sac::new(cfg, RegulariserConfig::Vanilla, 2, &[-1.5], &[1.5], Device::Cpu, &mut run_rng(seed, 1)).unwrap()
    }

    #[test]
    fn policy_gradient_matches_autograd() {
        // Two action dimensions with different bounds; the gradient written
        // out (squashed Gaussian, each sample through its smaller critic)
        // against autograd through the same sample.
        let cfg = SacConfig { hidden: vec![16, 16], ..SacConfig::default() };
        let a = Sac::new(cfg, RegulariserConfig::Vanilla, 3, &[-1.5, -0.5], &[1.5, 2.0], Device::Cpu, &mut run_rng(5, 1)).unwrap();
        let obs = crate::nn::standard_normal(&[32, 3], &mut run_rng(5, 2), Device::Cpu);
        let out = a.actor.net.forward(&obs);
        let (alpha, batch) = (0.3, 32.0);
        // Shift Q₂ so that each critic is the smaller one for about half the batch.
        let (q1, q2) = a.critic.online.forward(&obs, &a.actor.deterministic(&out));
        let shift = f64::try_from((q1 - q2).median()).unwrap();
        tch::no_grad(|| {
            let _ = a.critic.vs.variables()["q2.l2.bias"].shallow_clone().g_add_scalar_(shift);
        });

        let mut tapes = Tapes::default();
        let pi = a.actor.sample(&out, &mut run_rng(1, 1));
        let (q1, q2) = a.critic.online.forward_taped(&obs, &pi.action, &mut tapes.critics);
        let smaller = Vec::<bool>::try_from(q1.le_tensor(&q2).flatten(0, -1)).unwrap();
        let grad_action = a.critic.online.backward_action_of_min(&mut tapes.critics, &smaller, -1.0 / batch);
        let ours = a.actor.policy_gradient(&pi, &grad_action, alpha / batch);
        let n_smaller = smaller.iter().filter(|&&s| s).count();
        assert!(0 < n_smaller && n_smaller < 32, "both critics should be the minimum somewhere: {n_smaller}");

        // Autograd through libtorch's operators (the CPU loop records no graph).
        let want = crate::nn::with_tensor_ops(|| {
            let out = leaf(&out);
            let pi = a.actor.sample(&out, &mut run_rng(1, 1));
            let (q1, q2) = a.critic.online.forward(&obs, &pi.action);
            let loss = (pi.log_prob * alpha - q1.minimum(&q2)).mean(Kind::Float);
            Tensor::run_backward(&[&loss], &[&out], false, false).remove(0)
        });
        let err = f64::try_from((&ours - &want).abs().max()).unwrap();
        let scale = f64::try_from(want.abs().max()).unwrap();
        assert!(err < 1e-5 * scale.max(1.0), "max |Δ| {err} (gradient scale {scale})");
    }

    /// The whole gradient of `J_π + λ·L_reg` on the actor's flat parameters,
    /// as the update takes it, against autograd through the tensor ops of
    /// the same actor and critics, same draws, for every regulariser.
    #[test]
    fn the_whole_actor_gradient_matches_autograd() {
        let regularisers = RegulariserConfig::examples();
        for reg in regularisers {
            let cfg = SacConfig { hidden: vec![16, 16], ..SacConfig::default() };
            let mut a = Sac::new(cfg.clone(), reg.clone(), 3, &[-1.5, -0.5], &[1.5, 2.0], Device::Cpu, &mut run_rng(5, 1)).unwrap();
            let mut data = run_rng(6, 0);
            let states: Vec<Tensor> = (0..4).map(|_| crate::nn::standard_normal(&[24, 3], &mut data, Device::Cpu)).collect();
            let window = StateWindow { prev: Some(&states[1]), current: &states[2], next: &states[3] };
            let alpha = 0.3;
            let draws = run_rng(7, 0);
            let mut r = draws.clone();
            let _ = a.policy_gradient_step(&states[0], alpha, &mut r);
            a.regulariser_gradient_step(&window, &mut r);
            let ours = a.actor_params.grads.copy();

            // The same actor as plain, trainable variables.
            let ref_vs = nn::VarStore::new(Device::Cpu);
            let net = match reg.lipsnet() {
                Some(shape) => crate::nn::PolicyNet::LipsNet(crate::nn::LipsNet::new(&ref_vs.root(), 3, &cfg.hidden, 2, &shape, &mut run_rng(0, 0))),
                None => crate::nn::PolicyNet::Mlp(Mlp::new(&ref_vs.root(), 3, &cfg.hidden, 4 + reg.extra_outputs(2), &mut run_rng(0, 0))),
            };
            let leaves = crate::nn::load_flat(&ref_vs, &a.actor_params.values);
            let want = crate::nn::with_tensor_ops(|| {
                let mut r = draws.clone();
                let pi = a.actor.sample(&net.forward(&states[0]), &mut r);
                let (q1, q2) = a.critic.online.forward(&states[0], &pi.action);
                let j = (&pi.log_prob * alpha - q1.minimum(&q2)).mean(Kind::Float);
                // The action, then the method's columns, by plain tensor operations.
                let seen = |out: Tensor| {
                    let action = a.actor.deterministic(&out);
                    if out.size()[1] == 4 { action } else { Tensor::cat(&[action, out.narrow(1, 4, out.size()[1] - 4)], -1) }
                };
                let online = |s: &Tensor| seen(net.forward(s));
                let copy = |s: &Tensor| seen(a.actor_copy.as_ref().expect("a copy").forward(s));
                let policy = crate::regularisers::Policy { online: &online, target: a.actor_copy.is_some().then_some(&copy as &dyn Fn(&Tensor) -> Tensor) };
                let total = match crate::regularisers::loss(&reg, &policy, &window, &mut r) {
                    Some(l) => j + l,
                    None => j,
                };
                let g: Vec<Tensor> = Tensor::run_backward(&[total], &leaves, false, false).into_iter().map(|g| g.flatten(0, -1)).collect();
                Tensor::cat(&g, 0)
            });
            let err = f64::try_from((&ours - &want).abs().max()).unwrap();
            let scale = f64::try_from(want.abs().max()).unwrap();
            assert!(err <= 1e-5 * scale.max(1.0), "{reg:?}: max |Δ∇| = {err:e} (largest {scale:e})");
        }
    }

    #[test]
    fn actions_stay_inside_the_bounds() {
        let mut a = agent(0);
        let mut rng = run_rng(0, 2);
        for i in 0..50 {
            let x = a.explore(&[i as f64, -3.0 * i as f64], &mut rng)[0];
            assert!((-1.5..=1.5).contains(&x), "{x}");
        }
        assert!(a.exploit(&[0.3, 0.2])[0].abs() <= 1.5);
    }

    #[test]
    fn terminal_transitions_are_not_bootstrapped() {
        // One transition, terminal, reward 1: the critic's target is exactly 1
        // whatever the next state's value, so Q(s, a) converges to 1.
        let mut a = agent(3);
        let mut rb = ReplayBuffer::new(10, 2, 1);
        rb.push(&Transition {
            obs: &[0.5, 0.5],
            action: &[0.2],
            reward: 1.0,
            next_obs: &[9.0, 9.0],
            terminated: true,
            truncated: false,
            first_in_episode: true,
        });
        let mut rng = run_rng(3, 4);
        a.config.gamma = UnitInterval::new(0.99);
        for _ in 0..800 {
            a.update(&mut rb, &mut rng);
        }
        let (q1, q2) = tch::no_grad(|| a.critic.online.forward(&obs_tensor(&[0.5, 0.5], Device::Cpu), &obs_tensor(&[0.2], Device::Cpu)));
        let (q1, q2) = (f64::try_from(q1).unwrap(), f64::try_from(q2).unwrap());
        assert!((q1 - 1.0).abs() < 0.05 && (q2 - 1.0).abs() < 0.05, "{q1} {q2}");
    }

    /// A replay of consecutive transitions of one episode (every one has a previous state).
    fn episode_replay(obs_dim: usize, act_dim: usize, steps: usize) -> ReplayBuffer {
        let mut rb = ReplayBuffer::new(steps, obs_dim, act_dim);
        let state = |t: usize| (0..obs_dim).map(|i| ((t * (i + 1)) as f64 * 0.37).sin()).collect::<Vec<f64>>();
        for t in 0..steps {
            let action: Vec<f64> = (0..act_dim).map(|i| ((t + i) as f64 * 0.5).cos() * 0.8).collect();
            rb.push(&Transition {
                obs: &state(t),
                action: &action,
                reward: 0.1 * t as f64,
                next_obs: &state(t + 1),
                terminated: false,
                truncated: false,
                first_in_episode: t == 0,
            });
        }
        rb
    }

    #[test]
    fn the_policy_copy_follows_the_actor_at_its_tau() {
        // ASAP's copy starts as the actor and moves τ of the way to it after each actor step.
        let cfg = SacConfig { hidden: vec![16, 16], batch_size: 8, ..SacConfig::default() };
        let reg = RegulariserConfig::Asap(crate::regularisers::AsapConfig { tau: 0.25, ..Default::default() });
        let mut a = Sac::new(cfg, reg, 3, &[-1.0, -1.0], &[1.0, 1.0], Device::Cpu, &mut run_rng(2, 1)).unwrap();
        let copy = |a: &Sac| a.actor_copy.as_ref().unwrap().params.values.copy();
        let before = a.actor_params.values.copy();
        assert!(bool::try_from(copy(&a).eq_tensor(&before).all()).unwrap());
        let mut rb = episode_replay(3, 2, 40);
        a.update(&mut rb, &mut run_rng(2, 2));
        let after = a.actor_params.values.copy();
        assert!(!bool::try_from(after.eq_tensor(&before).all()).unwrap(), "the actor moved");
        assert!(bool::try_from(copy(&a).eq_tensor(&before.lerp(&after, 0.25)).all()).unwrap());
    }

    #[test]
    fn spectral_normalisation_keeps_the_mean_head_at_unit_spectral_norm() {
        // The mean's rows of the last layer, as the network uses them: σ_max ≈ 1 after every update
        // (one power iteration each), while the log σ rows and the hidden layers are left alone.
        let cfg = SacConfig { hidden: vec![16, 16], batch_size: 8, ..SacConfig::default() };
        let reg = RegulariserConfig::SpectralNorm(crate::regularisers::SpectralNormConfig::default());
        let mut a = Sac::new(cfg, reg, 3, &[-1.0, -1.0], &[1.0, 1.0], Device::Cpu, &mut run_rng(4, 1)).unwrap();
        let largest = |w: &Tensor| f64::try_from(w.to_kind(Kind::Double).svd(true, false).1.max()).unwrap();
        let last = |a: &Sac| a.actor.net.weights().last().unwrap().copy();
        let mut rb = episode_replay(3, 2, 40);
        let mut rng = run_rng(4, 2);
        for _ in 0..20 {
            a.update(&mut rb, &mut rng);
            let w = last(&a);
            let mean_rows = largest(&w.narrow(0, 0, 2));
            assert!((mean_rows - 1.0).abs() < 1e-3, "σ_max of the mean head {mean_rows}");
        }
        assert!((largest(&last(&a).narrow(0, 2, 2)) - 1.0).abs() > 1e-2, "the log σ rows are not normalised");
    }

    #[test]
    fn learning_rates_reach_the_optimisers() {
        // Adam's steps are about the learning rate in size: at 1e-30, far below
        // f32's resolution of the weights, the critics must not move at all.
        let cfg = SacConfig { hidden: vec![8], batch_size: 4, critic_lr: LearningRate::new(1e-30), ..SacConfig::default() };
        let mut a = Sac::new(cfg, RegulariserConfig::Vanilla, 2, &[-1.0], &[1.0], Device::Cpu, &mut run_rng(0, 1)).unwrap();
        let mut rb = ReplayBuffer::new(10, 2, 1);
        rb.push(&Transition {
            obs: &[0.1, 0.1],
            action: &[0.1],
            reward: 1.0,
            next_obs: &[0.2, 0.2],
            terminated: false,
            truncated: false,
            first_in_episode: true,
        });
        let before: Vec<f64> = a.critic.vs.trainable_variables().iter().map(|t| f64::try_from(t.sum(Kind::Double)).unwrap()).collect();
        let actor_before = f64::try_from(a.actor_params.values.sum(Kind::Double)).unwrap();
        a.update(&mut rb, &mut run_rng(0, 2));
        let after: Vec<f64> = a.critic.vs.trainable_variables().iter().map(|t| f64::try_from(t.sum(Kind::Double)).unwrap()).collect();
        let actor_after = f64::try_from(a.actor_params.values.sum(Kind::Double)).unwrap();
        assert_eq!(before, after);
        assert_ne!(actor_before, actor_after);
    }
}
