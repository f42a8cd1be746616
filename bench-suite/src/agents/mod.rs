//! Learning agents. One file per algorithm, read like its paper; the shared
//! pieces (MLP, replay, target updates, regularisers) live outside.
//!
//! The seam follows Acme: the environment loop ([`crate::runner`]) asks an
//! [`Agent`] for actions and feeds the replay buffer; [`Agent::update`]
//! samples the replay and takes gradient steps. Agents never touch an
//! environment.
pub mod actor_copy;
pub mod d4pg;
pub mod ddpg;
pub mod exploration;
pub mod phases;
pub mod pixel_sac;
pub mod sac;
pub mod td3;

use std::cell::RefCell;

use serde::{Deserialize, Serialize};
use tch::{Device, Tensor};

use crate::checkpoint::{CheckpointError, StateVisitor};
use crate::nn::{Adam, Critic, DeterministicActor, FlatParams, GradWrite, Mlp, RunRng, Tape, TapedNetwork, WithTarget, clip_grad_norm, grad, leaf, vjp};
use crate::regularisers::{self, RegulariserConfig, StateWindow};
use crate::replay::{Batch, ReplayBuffer, StateTriples};
use crate::setting::SettingError;

pub use actor_copy::{ActorCopy, ActorParams, DistributedActing};
pub use d4pg::{D4pg, D4pgConfig};
pub use ddpg::{Ddpg, DdpgConfig};
pub use phases::{Phase, PhaseTimer};
pub use pixel_sac::PixelSac;
pub use sac::{EncoderConfig, Sac, SacConfig};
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
    /// Every algorithm.
    pub const ALL: [AlgorithmKind; 4] = [AlgorithmKind::Sac, AlgorithmKind::Td3, AlgorithmKind::Ddpg, AlgorithmKind::D4pg];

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

    /// Threads one run keeps busy: the learner, plus D4PG's actor threads.
    pub fn threads(&self) -> usize {
        match self {
            AlgorithmConfig::D4pg(c) if c.actors > 1 => 1 + c.actors,
            _ => 1,
        }
    }

    /// Its settings' own rules (keys of its section), each in its algorithm's file.
    pub fn check(&self) -> Result<(), SettingError> {
        match self {
            AlgorithmConfig::Sac(c) => c.check(),
            AlgorithmConfig::Td3(c) => c.check(),
            AlgorithmConfig::Ddpg(c) => c.check(),
            AlgorithmConfig::D4pg(c) => c.check(),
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

/// Losses and statistics of one update: checked for divergence at every
/// update, and averaged between evaluations into the result file's
/// `learner` curve.
#[derive(Debug, Clone, Default, Serialize)]
pub struct UpdateStats {
    /// Critic loss.
    pub critic_loss: f64,
    /// Actor loss, regulariser included.
    pub actor_loss: f64,
    /// The regulariser term alone (0 for Vanilla).
    pub regulariser_loss: f64,
    /// SAC: the policy's temperature `α` in this update.
    pub temperature: Option<f64>,
    /// SAC: the batch's entropy estimate `−mean log π(a|s)`.
    pub entropy: Option<f64>,
    /// SAC: `mean min_k Q_k(s, a)` over the policy's actions.
    pub q_policy: Option<f64>,
    /// The two pulls on the actor in this update's actor step (none in an
    /// update without one, as TD3's delayed ones).
    pub forces: Option<ActorForces>,
}

/// What steers the actor in one step, and where its `tanh` head sits: the
/// norms of the actor's parameter gradient from the policy objective and
/// from the regulariser `λ·L`, the critic's pull on the action,
/// `mean_B ‖∂Q/∂a‖` at the policy's action, and the head's input.
///
/// Two different causes hold an action still, and these tell them apart: a
/// regulariser whose gradient outweighs the objective's holds the actor
/// where it is (with the norm forms, however small the change), while a
/// saturated head (`|pre-tanh|` far past 1, where `tanh′ ≈ 4e^{−2|x|}`)
/// passes almost none of the critic's pull on to the weights, so the
/// objective's gradient vanishes although the pull does not.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct ActorForces {
    /// `‖∇_θ J‖`, the policy objective's gradient alone.
    pub objective_grad_norm: f64,
    /// `‖∇_θ (λ·L)‖`, what the regulariser added to it (0 for Vanilla).
    pub regulariser_grad_norm: f64,
    /// `mean_B ‖∂Q/∂a‖` at the policy's actions (SAC: of `min_k Q_k`).
    pub critic_pull: f64,
    /// The batch mean of `|x|` over the `tanh` head's inputs `x` (SAC: its
    /// mean `μ`), every sample and action dimension.
    #[serde(default)]
    pub pre_tanh_abs: f64,
    /// The fraction of those inputs with `|x| > 5` (`tanh′(5) ≈ 1.8e-4`).
    #[serde(default)]
    pub pre_tanh_saturated: f64,
}

/// `|x|` past which a `tanh` head counts as saturated.
pub const SATURATED_PRE_TANH: f64 = 5.0;

impl ActorForces {
    /// `‖x‖₂` of a CPU or CUDA tensor, summed in `f64` in one fixed order.
    fn norm(x: &Tensor) -> f64 {
        Vec::<f32>::try_from(x.flatten(0, -1).to_device(Device::Cpu)).map_or(f64::NAN, |v| v.iter().map(|&g| (g as f64).powi(2)).sum::<f64>().sqrt())
    }

    /// `mean_rows ‖scale·row‖₂` of a `[B, d]` gradient (`scale = −B` turns
    /// `∂J/∂a` of `J = −mean_B Q` into `∂Q/∂a`).
    fn mean_row_norm(x: &Tensor, scale: f64) -> f64 {
        let cols = x.size().last().copied().unwrap_or(1).max(1) as usize;
        let v = Vec::<f32>::try_from(x.flatten(0, -1).to_device(Device::Cpu)).unwrap_or_default();
        let rows = v.len() / cols;
        let total: f64 = v.chunks(cols).map(|r| r.iter().map(|&g| (g as f64 * scale).powi(2)).sum::<f64>().sqrt()).sum();
        total / rows.max(1) as f64
    }

    /// `(mean |x|, fraction with |x| > 5)` over every element of `pre`.
    fn saturation(pre: &Tensor) -> (f64, f64) {
        let v = Vec::<f32>::try_from(pre.flatten(0, -1).to_device(Device::Cpu)).unwrap_or_default();
        let n = v.len().max(1) as f64;
        let abs_sum: f64 = v.iter().map(|&x| (x as f64).abs()).sum();
        let saturated = v.iter().filter(|&&x| (x as f64).abs() > SATURATED_PRE_TANH).count();
        (abs_sum / n, saturated as f64 / n)
    }

    /// The forces of an actor step whose objective wrote `∇J` into
    /// `grads` (`objective_grads`, taken before the regulariser's
    /// gradient was added), whose action gradient was `grad_action`
    /// (`∂J/∂a`, `J = −mean_B Q + …`) and whose `tanh` head read `pre`.
    fn measure(objective_grads: &Tensor, grads_after: &Tensor, grad_action: &Tensor, pre: &Tensor, regularised: bool) -> Self {
        let batch = grad_action.size().first().copied().unwrap_or(1) as f64;
        let (pre_tanh_abs, pre_tanh_saturated) = Self::saturation(pre);
        ActorForces {
            objective_grad_norm: Self::norm(objective_grads),
            regulariser_grad_norm: if regularised { Self::norm(&(grads_after - objective_grads)) } else { 0.0 },
            critic_pull: Self::mean_row_norm(grad_action, -batch),
            pre_tanh_abs,
            pre_tanh_saturated,
        }
    }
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
    /// The acting network's parameters, as one flat buffer: what
    /// [`Agent::exploit`] computes with. Copying it out and back is a
    /// checkpoint of the policy.
    fn policy_parameters(&self) -> &Tensor;
    /// Everything of the agent that decides its future — networks, targets,
    /// optimiser moments and step counts, update counters, exploration
    /// noise — visited in one fixed order: saved into a checkpoint and
    /// restored from it by the same walk ([`StateVisitor`]).
    fn visit_state(&mut self, v: &mut StateVisitor<'_>) -> Result<(), CheckpointError>;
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

/// The state DDPG, TD3 and D4PG share, for a checkpoint: the actor, its
/// target and optimiser, the critic, its target and optimiser, and the
/// exploration noise.
pub(crate) fn visit_deterministic_agent<C>(
    actor: &WithTarget<DeterministicActor>,
    actor_step: &mut DeterministicActorStep,
    critic: &WithTarget<C>,
    critic_opt: &mut Adam,
    exploring: &mut exploration::NoisyActor,
    v: &mut StateVisitor<'_>,
) -> Result<(), CheckpointError> {
    actor.visit_state("actor", v)?;
    actor_step.visit_state("actor_opt", v)?;
    critic.visit_state("critic", v)?;
    critic_opt.visit_state("critic_opt", v)?;
    v.values("exploration_noise", exploring.noise_state())
}

/// Adds the regulariser's gradient to the actor's (`params.grads`) and
/// returns its value; 0 for Vanilla.
///
/// The states the regulariser sees in one update. CAPS's pairs
/// `(s_t, s_{t+1})` are in every transition, so it takes the learner's batch.
/// Grad-CAPS's `s_{t−1}` exists only after an episode's first step, so its
/// triples are a batch of their own: the critic's and the policy objective's
/// batch is then sampled from every transition, as Vanilla's is.
pub(crate) enum RegulariserStates<'a> {
    /// The learner's batch.
    Batch(&'a Batch),
    /// A batch of triples.
    Triples(StateTriples),
}

impl<'a> RegulariserStates<'a> {
    /// What `config` needs beside `batch`, sampled from `replay`.
    pub(crate) fn sample(config: &RegulariserConfig, batch: &'a Batch, replay: &ReplayBuffer, batch_size: usize, rng: &mut RunRng, device: Device) -> Self {
        if config.needs_previous_state() { Self::Triples(replay.sample_triples(batch_size, rng, device)) } else { Self::Batch(batch) }
    }

    /// The states as the regulariser takes them.
    pub(crate) fn window(&self) -> StateWindow<'_> {
        match self {
            Self::Batch(b) => StateWindow { prev: None, current: &b.obs, next: &b.next_obs },
            Self::Triples(t) => StateWindow { prev: Some(&t.prev), current: &t.current, next: &t.next },
        }
    }
}

/// A smoothness method's Polyak copy of the actor network
/// ([`RegulariserConfig::target_tau`]: ASAP's target predictor), moved
/// toward the actor after each of its steps.
pub(crate) struct PolicyCopy {
    net: Mlp,
    /// Owns the copy's variables (their values live in `params`).
    _vs: tch::nn::VarStore,
    params: FlatParams,
    tau: f64,
}

impl PolicyCopy {
    /// A copy of the actor whose values are `online`, where `config` asks for
    /// one; `build` makes a network of the actor's shape (its initial values
    /// are overwritten at once).
    pub(crate) fn of(config: &RegulariserConfig, online: &FlatParams, device: Device, build: impl FnOnce(&tch::nn::Path<'_>) -> Mlp) -> Option<Self> {
        let tau = config.target_tau()?;
        let mut vs = tch::nn::VarStore::new(device);
        let net = build(&vs.root());
        let params = FlatParams::adopt(&mut vs);
        tch::no_grad(|| params.values.shallow_clone().copy_(&online.values));
        Some(Self { net, _vs: vs, params, tau })
    }

    /// The copy's network output, without gradient.
    pub(crate) fn forward(&self, states: &Tensor) -> Tensor {
        tch::no_grad(|| self.net.forward(states))
    }

    /// `copy ← τ·online + (1 − τ)·copy`.
    pub(crate) fn track(&mut self, online: &FlatParams) {
        tch::no_grad(|| {
            let _ = self.params.values.lerp_(&online.values, self.tau);
        });
    }

    /// Its values, for a checkpoint.
    pub(crate) fn visit_state(&self, name: &str, v: &mut StateVisitor<'_>) -> Result<(), CheckpointError> {
        v.tensor(&format!("{name}.values"), &self.params.values)
    }
}

/// `head` maps the actor network's output to what the regulariser sees (the
/// deterministic action, then the method's extra columns); `target` the
/// method's Polyak copy's, where it has one. The regulariser evaluates the
/// policy once, on its states concatenated; autograd differentiates it back
/// to that pass's output, and the network's backward pass
/// ([`TapedNetwork::backward_weights`]) carries it into the weights.
#[allow(clippy::too_many_arguments)]
pub(crate) fn regulariser_step<N: TapedNetwork>(
    config: &RegulariserConfig,
    net: &N,
    head: &dyn Fn(&Tensor) -> Tensor,
    target: Option<&dyn Fn(&Tensor) -> Tensor>,
    params: &FlatParams,
    window: &StateWindow<'_>,
    rng: &mut RunRng,
    tape: &mut N::Tape,
) -> f64 {
    let recorded: RefCell<Option<Tensor>> = RefCell::new(None);
    let tape = RefCell::new(tape);
    let online = |states: &Tensor| {
        let out = leaf(&net.forward_taped(states, &mut tape.borrow_mut()));
        let action = head(&out);
        let earlier = recorded.replace(Some(out));
        assert!(earlier.is_none(), "a regulariser evaluates the policy once per loss");
        action
    };
    let policy = regularisers::Policy { online: &online, target };
    let Some(loss) = regularisers::loss(config, &policy, window, rng) else { return 0.0 };
    let out = recorded.into_inner().expect("the regulariser evaluated the policy");
    let grad_out = grad(&loss, &out);
    tch::no_grad(|| net.backward_weights(tape.into_inner(), &grad_out, params, GradWrite::Accumulate));
    f64::try_from(&loss).unwrap_or(f64::NAN)
}

/// The actor step of DDPG, TD3 and D4PG, the deterministic policy gradient
/// (Silver et al. 2014) with the smoothness term:
/// `J = objective(Q(s, π(s))) + regulariser(π)`, so
/// `∇_θ J = ∂J/∂Q · ∇_a Q(s, a)|_{a = π(s)} · ∇_θ π(s)` plus the
/// regulariser's gradient. The critic is differentiated for `∇_a Q` only;
/// its weights are not the step's to train.
#[derive(Debug)]
pub(crate) struct DeterministicActorStep {
    opt: Adam,
    clip_grad_norm: Option<f64>,
    dqda_clipping: Option<f64>,
    actor: Tape,
    critic: Tape,
    regulariser: Tape,
    /// The forces of the last step, until an update takes them.
    forces: Option<ActorForces>,
}

impl DeterministicActorStep {
    /// The step for `actor`, with Adam at learning rate `lr`.
    pub(crate) fn new(actor: &WithTarget<DeterministicActor>, lr: f64) -> Self {
        Self {
            opt: Adam::new(&actor.params, lr),
            clip_grad_norm: None,
            dqda_clipping: None,
            actor: Tape::default(),
            critic: Tape::default(),
            regulariser: Tape::default(),
            forces: None,
        }
    }

    /// Clips the actor's gradient by its global norm before each step.
    pub(crate) fn with_clip_grad_norm(mut self, max: Option<f64>) -> Self {
        self.clip_grad_norm = max;
        self
    }

    /// Clips each component of `∂Q/∂a` to `±max` (Acme's D4PG, through
    /// `rlax.dpg_loss`): a step never follows a critic's slope beyond it.
    pub(crate) fn with_dqda_clipping(mut self, max: Option<f64>) -> Self {
        self.dqda_clipping = max;
        self
    }

    /// One step: the objective on `states`, the regulariser on `window`;
    /// returns `(J, regulariser)`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn run(
        &mut self,
        actor: &mut WithTarget<DeterministicActor>,
        critic: &Critic,
        objective: &dyn Fn(&Tensor) -> Tensor,
        states: &Tensor,
        regulariser: &RegulariserConfig,
        window: &StateWindow<'_>,
        rng: &mut RunRng,
    ) -> (f64, f64) {
        let policy = &actor.online;
        let pre = leaf(&policy.net.forward_taped(states, &mut self.actor));
        let action = policy.head(&pre);
        let q = leaf(&tch::no_grad(|| critic.forward_taped(states, &action.detach(), &mut self.critic)));
        let loss = objective(&q);
        let grad_q = grad(&loss, &q);
        let grad_action = tch::no_grad(|| critic.backward_action(&mut self.critic, &grad_q));
        // `∂J/∂a = −∂Q/∂a / B` for `J = −mean_B Q`: clipping `∂Q/∂a` at ±c is clipping this at ±c/B.
        let clipped = self.dqda_clipping.map(|c| {
            let bound = c / states.size()[0] as f64;
            grad_action.clamp(-bound, bound)
        });
        let grad_pre = vjp(&action, clipped.as_ref().unwrap_or(&grad_action), &pre);
        tch::no_grad(|| policy.net.backward(&mut self.actor, &grad_pre, Some((&actor.params, GradWrite::Overwrite)), None));
        let objective_grads = actor.params.grads.copy();
        let reg = regulariser_step(regulariser, &policy.net, &|p| policy.head(p), None, &actor.params, window, rng, &mut self.regulariser);
        self.forces = Some(ActorForces::measure(&objective_grads, &actor.params.grads, &grad_action, &pre, *regulariser != RegulariserConfig::Vanilla));
        if let Some(max) = self.clip_grad_norm {
            clip_grad_norm(&actor.params.grads, max);
        }
        self.opt.step(&mut actor.params);
        (f64::try_from(&loss).unwrap_or(f64::NAN) + reg, reg)
    }

    /// Its optimiser's state, for a checkpoint.
    pub(crate) fn visit_state(&mut self, name: &str, v: &mut StateVisitor<'_>) -> Result<(), CheckpointError> {
        self.opt.visit_state(name, v)
    }

    /// The forces of the step [`DeterministicActorStep::run`] took last, once.
    pub(crate) fn take_forces(&mut self) -> Option<ActorForces> {
        self.forces.take()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nn::{ActionScale, run_rng, standard_normal};
    use tch::{Kind, nn};

    /// The whole gradient of `J + λ·L_reg` on the actor's flat parameters,
    /// as DDPG, TD3 and D4PG take it (hand-written passes, CPU kernels),
    /// against autograd through the plain tensor forward of the same actor
    /// and critic on the same batch, for every regulariser and both kinds of
    /// objective (a scalar critic's mean, a categorical critic's support mean).
    #[test]
    fn the_whole_actor_gradient_matches_autograd() {
        let (obs_dim, act_dim, batch) = (3i64, 2i64, 16i64);
        // A method that changes the actor runs on SAC's alone (the config refuses it elsewhere).
        let regularisers: Vec<_> = RegulariserConfig::examples().into_iter().filter(|r| !r.changes_the_actor()).collect();
        let support = crate::agents::d4pg::CategoricalSupport::new(-2.0, 2.0, 5, Device::Cpu);
        for outputs in [1i64, 5] {
            let objective = |q: &Tensor| if outputs == 1 { -q.mean(Kind::Float) } else { -support.mean(&q.softmax(-1, Kind::Float)).mean(Kind::Float) };
            for reg in &regularisers {
                let mut rng = run_rng(11, 0);
                let mut actor = WithTarget::new(Device::Cpu, &mut rng, |vs, rng| {
                    DeterministicActor::new(&vs.root(), obs_dim, &[8, 8], ActionScale::new(&[-1.0, -2.0], &[1.0, 0.5], Device::Cpu), rng)
                })
                .unwrap();
                let critic = WithTarget::new(Device::Cpu, &mut rng, |vs, rng| Critic::new(&vs.root(), obs_dim, act_dim, &[8, 8], outputs, rng)).unwrap();
                let states: Vec<Tensor> = (0..4).map(|_| standard_normal(&[batch, obs_dim], &mut rng, Device::Cpu)).collect();
                let window = StateWindow { prev: Some(&states[1]), current: &states[2], next: &states[3] };
                let draws = run_rng(12, 0);

                let before = actor.params.values.copy();
                let mut step = DeterministicActorStep::new(&actor, 1e-3);
                step.run(&mut actor, &critic.online, &objective, &states[0], reg, &window, &mut draws.clone());
                let ours = actor.params.grads.copy();
                tch::no_grad(|| actor.params.values.shallow_clone().copy_(&before));

                // Autograd: the same actor as plain, trainable variables.
                let ref_vs = nn::VarStore::new(Device::Cpu);
                let reference =
                    DeterministicActor::new(&ref_vs.root(), obs_dim, &[8, 8], ActionScale::new(&[-1.0, -2.0], &[1.0, 0.5], Device::Cpu), &mut run_rng(0, 0));
                let leaves = crate::nn::load_flat(&ref_vs, &before);
                let pi = |s: &Tensor| reference.forward(s);
                let j = objective(&critic.online.forward(&states[0], &pi(&states[0])));
                let total = match regularisers::loss(reg, &regularisers::Policy::of(&pi), &window, &mut draws.clone()) {
                    Some(l) => j + l,
                    None => j,
                };
                let want: Vec<Tensor> = Tensor::run_backward(&[total], &leaves, false, false).into_iter().map(|g| g.flatten(0, -1)).collect();
                let want = Tensor::cat(&want, 0);
                let err = f64::try_from((&ours - &want).abs().max()).unwrap();
                let scale = f64::try_from(want.abs().max()).unwrap();
                assert!(err <= 1e-5 * scale.max(1.0), "{reg:?}, {outputs} outputs: max |Δ∇| = {err:e} (largest {scale:e})");
            }
        }
    }
}
