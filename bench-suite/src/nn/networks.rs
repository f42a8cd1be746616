//! The networks the algorithms are made of: action scaling, the
//! deterministic actor, critics and twin critics, and a network with its
//! target copy.
use tch::{Device, Kind, Tensor, nn};

use super::kernels::{self, Mat};
use super::mlp::{GradWrite, LastLayer, Mlp, Tape, Taped, Torso};
use super::optim::{Adam, FlatParams};
use super::rng::{RunRng, uniform};
use super::tensors::{first_row, obs_tensor};
use crate::checkpoint::{CheckpointError, StateVisitor};

/// Maps the unit box `[−1, 1]^d` onto an environment's action bounds.
#[derive(Debug)]
pub struct ActionScale {
    /// Half-range `(high − low)/2`, `[1, d]`.
    pub scale: Tensor,
    /// Centre `(high + low)/2`, `[1, d]`.
    pub bias: Tensor,
    /// Lower bounds, `[1, d]`.
    pub low: Tensor,
    /// Upper bounds, `[1, d]`.
    pub high: Tensor,
}

impl ActionScale {
    /// The scale for bounds `[low, high]`.
    pub fn new(low: &[f64], high: &[f64], device: Device) -> Self {
        let row = |v: Vec<f64>| {
            let v: Vec<f32> = v.into_iter().map(|x| x as f32).collect();
            Tensor::from_slice(&v).reshape([1, low.len() as i64]).to_device(device)
        };
        let zip = |f: fn(f64, f64) -> f64| low.iter().zip(high).map(|(l, h)| f(*l, *h)).collect::<Vec<_>>();
        Self { scale: row(zip(|l, h| (h - l) / 2.0)), bias: row(zip(|l, h| (h + l) / 2.0)), low: row(low.to_vec()), high: row(high.to_vec()) }
    }

    /// `unit · scale + bias`.
    pub fn apply(&self, unit: &Tensor) -> Tensor {
        unit * &self.scale + &self.bias
    }

    /// `x` clamped into the bounds.
    pub fn clamp(&self, x: &Tensor) -> Tensor {
        x.maximum(&self.low).minimum(&self.high)
    }

    /// Number of action dimensions.
    pub fn dim(&self) -> i64 {
        self.scale.size()[1]
    }
}

/// A deterministic actor `π(s) = tanh(MLP(s))` scaled to the action bounds
/// (TD3, DDPG, D4PG).
#[derive(Debug)]
pub struct DeterministicActor {
    /// The network before the squashing head.
    pub net: Mlp,
    /// The action bounds.
    pub bounds: ActionScale,
}

impl DeterministicActor {
    /// Builds the actor under `path`, a ReLU torso.
    pub fn new(path: &nn::Path<'_>, obs_dim: i64, hidden: &[i64], bounds: ActionScale, rng: &mut RunRng) -> Self {
        Self { net: Mlp::new(path, obs_dim, hidden, bounds.dim(), rng), bounds }
    }

    /// Builds the actor under `path` with `torso`; a LayerNorm torso is
    /// Acme's D4PG policy (`LayerNormMLP`, `NearZeroInitializedLinear`,
    /// `TanhToSpec`).
    pub fn with_torso(path: &nn::Path<'_>, obs_dim: i64, hidden: &[i64], torso: Torso, bounds: ActionScale, rng: &mut RunRng) -> Self {
        match torso {
            Torso::Relu => Self::new(path, obs_dim, hidden, bounds, rng),
            Torso::LayerNorm => Self { net: Mlp::layer_norm(path, obs_dim, hidden, bounds.dim(), LastLayer::NearZero, rng), bounds },
        }
    }

    /// The action in environment units.
    pub fn forward(&self, obs: &Tensor) -> Tensor {
        self.head(&self.net.forward(obs))
    }

    /// The squashing head: `tanh(pre)` scaled to the bounds.
    pub fn head(&self, pre: &Tensor) -> Tensor {
        self.bounds.apply(&super::autograd::tanh(pre))
    }

    /// The action for one observation, without gradient.
    pub fn act(&self, obs: &[f64], device: Device) -> Vec<f64> {
        tch::no_grad(|| first_row(&self.forward(&obs_tensor(obs, device))))
    }
}

/// A state-action value network `Q(s, a)` with `outputs` heads (1, or the
/// atoms of a distributional critic).
#[derive(Debug)]
pub struct Critic {
    net: Mlp,
    obs_dim: i64,
}

impl Critic {
    /// Builds the critic under `path`, a ReLU torso.
    pub fn new(path: &nn::Path<'_>, obs_dim: i64, act_dim: i64, hidden: &[i64], outputs: i64, rng: &mut RunRng) -> Self {
        Self { net: Mlp::new(path, obs_dim + act_dim, hidden, outputs, rng), obs_dim }
    }

    /// Builds the critic under `path` with `torso`; a LayerNorm torso is
    /// Acme's D4PG critic (`LayerNormMLP` over `[s, a]`, its last layer the
    /// logits).
    pub fn with_torso(path: &nn::Path<'_>, obs_dim: i64, act_dim: i64, hidden: &[i64], torso: Torso, outputs: i64, rng: &mut RunRng) -> Self {
        match torso {
            Torso::Relu => Self::new(path, obs_dim, act_dim, hidden, outputs, rng),
            Torso::LayerNorm => Self { net: Mlp::layer_norm(path, obs_dim + act_dim, hidden, outputs, LastLayer::LikeTorso, rng), obs_dim },
        }
    }

    /// `Q(s, a)`, `[B, outputs]`.
    pub fn forward(&self, obs: &Tensor, action: &Tensor) -> Tensor {
        self.net.forward(&Tensor::cat(&[obs, action], -1))
    }

    /// `Q(s, a)` recorded on `tape` for a backward pass.
    pub fn forward_taped<'t>(&self, obs: &Tensor, action: &Tensor, tape: &'t mut Tape) -> Taped<'t> {
        self.net.forward_taped(&Tensor::cat(&[obs, action], -1), tape)
    }

    /// The critic step's backward pass: `∂L/∂θ` from `grad_q = ∂L/∂Q`.
    pub fn backward_weights(&self, tape: &mut Tape, grad_q: &Tensor, grads: &FlatParams) {
        self.net.backward(tape, grad_q, Some((grads, GradWrite::Overwrite)), None);
    }

    /// A regression step's gradient: `J = mse(Q(s, a), y)`, so
    /// `∂J/∂Q = 2(Q − y)/N` over the `N` outputs, then through the critic into
    /// `grads`. Returns `J`.
    pub fn mse_backward(&self, tape: &mut Tape, obs: &Tensor, action: &Tensor, target: &Tensor, grads: &FlatParams) -> Tensor {
        self.mse_backward_of_input(tape, &Tensor::cat(&[obs, action], -1), target, grads)
    }

    /// [`Critic::mse_backward`] of the input `[s, a]`.
    fn mse_backward_of_input(&self, tape: &mut Tape, input: &Tensor, target: &Tensor, grads: &FlatParams) -> Tensor {
        tch::no_grad(|| {
            let q = self.net.forward_taped(input, tape);
            let (loss, grad_q) = if kernels::applies(&q) {
                // On the CPU one loop over the batch's values instead of five operators.
                let (q_values, target) = (kernels::values(&q), target.contiguous());
                let y = kernels::values(&target);
                assert_eq!(q_values.len(), y.len(), "a target per output");
                let scale = 2.0 / y.len() as f32;
                let mut sum_sq = 0.0f64;
                let grad: Vec<f32> = q_values
                    .iter()
                    .zip(y)
                    .map(|(q, y)| {
                        let error = q - y;
                        sum_sq += f64::from(error * error);
                        error * scale
                    })
                    .collect();
                (Tensor::from((sum_sq / y.len() as f64) as f32), kernels::from_values(&grad, q.size()[0] as usize, q.size()[1] as usize))
            } else {
                let error = &*q - target;
                (error.square().mean(Kind::Float), error * (2.0 / target.numel() as f64))
            };
            self.backward_weights(tape, &grad_q, grads);
            loss
        })
    }

    /// The actor step's backward pass: `∂L/∂a` from `grad_q`, computing no
    /// weight gradients (the actor step does not train the critic).
    pub fn backward_action(&self, tape: &mut Tape, grad_q: &Tensor) -> Tensor {
        self.net.backward(tape, grad_q, None, Some(self.obs_dim as usize)).expect("input gradient requested")
    }

    /// [`Critic::backward_action`] for the samples `rows` only, each with
    /// `∂L/∂Q = grad_scale` (a scalar-output critic); `[rows, |A|]`.
    pub fn backward_action_rows(&self, tape: &mut Tape, rows: &[i64], grad_scale: f64) -> Tensor {
        let grad_q = Tensor::full([rows.len() as i64, 1], grad_scale, (Kind::Float, tape.input.device()));
        self.net.backward_rows(tape, rows, &grad_q, self.obs_dim as usize)
    }
}

/// Two critics, as SAC and TD3 use against overestimation.
#[derive(Debug)]
pub struct TwinCritic {
    /// `Q₁`.
    pub q1: Critic,
    /// `Q₂`.
    pub q2: Critic,
}

impl TwinCritic {
    /// Both critics, under `vs`'s `q1` and `q2`.
    pub fn new(vs: &nn::VarStore, obs_dim: i64, act_dim: i64, hidden: &[i64], rng: &mut RunRng) -> Self {
        let root = vs.root();
        Self { q1: Critic::new(&(&root / "q1"), obs_dim, act_dim, hidden, 1, rng), q2: Critic::new(&(&root / "q2"), obs_dim, act_dim, hidden, 1, rng) }
    }

    /// `(Q₁(s, a), Q₂(s, a))`.
    pub fn forward(&self, obs: &Tensor, action: &Tensor) -> (Tensor, Tensor) {
        (self.q1.forward(obs, action), self.q2.forward(obs, action))
    }

    /// Both, recorded on `tapes` for a backward pass.
    pub fn forward_taped<'t>(&self, obs: &Tensor, action: &Tensor, tapes: &'t mut [Tape; 2]) -> (Taped<'t>, Taped<'t>) {
        let [t1, t2] = tapes;
        let input = Tensor::cat(&[obs, action], -1);
        (self.q1.net.forward_taped(&input, t1), self.q2.net.forward_taped(&input, t2))
    }

    /// The critic step of SAC and TD3, `J = mse(Q₁, y) + mse(Q₂, y)`
    /// ([`Critic::mse_backward`] of each). One critic's forward and backward
    /// pass run before the other's, on the same tape: its activations are
    /// still in cache when its backward pass reads them.
    pub fn mse_backward(&self, tape: &mut Tape, obs: &Tensor, action: &Tensor, target: &Tensor, grads: &FlatParams) -> Tensor {
        let input = Tensor::cat(&[obs, action], -1);
        self.q1.mse_backward_of_input(tape, &input, target, grads) + self.q2.mse_backward_of_input(tape, &input, target, grads)
    }

    /// `∂L/∂a` for a loss on `min(Q₁, Q₂)` with `∂L/∂min = grad_scale` for
    /// every sample: each sample's gradient goes through the critic that gave
    /// the minimum (`q1_smaller`, a boolean per sample), and only that critic's
    /// rows are backpropagated, half the work of both critics on all rows.
    pub fn backward_action_of_min(&self, tapes: &mut [Tape; 2], q1_smaller: &[bool], grad_scale: f64) -> Tensor {
        let [t1, t2] = tapes;
        let (rows1, rows2): (Vec<i64>, Vec<i64>) = (0..q1_smaller.len() as i64).partition(|&r| q1_smaller[r as usize]);
        let g1 = self.q1.backward_action_rows(t1, &rows1, grad_scale);
        let g2 = self.q2.backward_action_rows(t2, &rows2, grad_scale);
        // Every row is one of the two critics': no zeros needed.
        let grad = Tensor::empty([q1_smaller.len() as i64, g1.size()[1]], (Kind::Float, g1.device()));
        if kernels::applies(&grad) {
            kernels::scatter_rows(Mat::of(&grad), &rows1, Mat::of(&g1));
            kernels::scatter_rows(Mat::of(&grad), &rows2, Mat::of(&g2));
        } else {
            let mut grad = grad.shallow_clone();
            for (rows, g) in [(&rows1, &g1), (&rows2, &g2)] {
                let _ = grad.index_copy_(0, &Tensor::from_slice(rows).to_device(g.device()), g);
            }
        }
        grad
    }
}

/// A network and its target copy, each in its own variable store, both
/// flattened ([`FlatParams`]) in the same layout.
pub struct WithTarget<N> {
    /// The online network.
    pub online: N,
    /// Its variables.
    pub vs: nn::VarStore,
    /// The online network's values and gradients.
    pub params: FlatParams,
    /// The target network (moved only by [`WithTarget::soft_update`]).
    pub target: N,
    /// Its variables.
    pub target_vs: nn::VarStore,
    target_params: FlatParams,
}

impl<N> WithTarget<N> {
    /// Builds the online network and a target with the same values.
    pub fn new(device: Device, rng: &mut RunRng, build: impl Fn(&nn::VarStore, &mut RunRng) -> N) -> Result<Self, tch::TchError> {
        Self::new_adjusted(device, rng, build, |_, _| {})
    }

    /// [`WithTarget::new`], with `adjust` applied to the online variables
    /// before the target copies them.
    pub fn new_adjusted(
        device: Device,
        rng: &mut RunRng,
        build: impl Fn(&nn::VarStore, &mut RunRng) -> N,
        adjust: impl FnOnce(&nn::VarStore, &mut RunRng),
    ) -> Result<Self, tch::TchError> {
        let mut vs = nn::VarStore::new(device);
        let online = build(&vs, rng);
        adjust(&vs, rng);
        let mut target_vs = nn::VarStore::new(device);
        let target = build(&target_vs, rng);
        target_vs.copy(&vs)?;
        let params = FlatParams::adopt(&mut vs);
        let target_params = FlatParams::adopt(&mut target_vs);
        Ok(Self { online, vs, params, target, target_vs, target_params })
    }

    /// `opt`'s step on the online network, then [`WithTarget::soft_update`],
    /// in one pass over memory: for a network that does not change again
    /// before its target is next read, the same as updating the target later.
    pub fn step_and_soft_update(&mut self, opt: &mut Adam, tau: f64) {
        opt.step_and_track(&mut self.params, &mut self.target_params, tau);
    }

    /// The target network's values, as one flat buffer.
    pub fn target_values(&self) -> &Tensor {
        &self.target_params.values
    }

    /// The online network's values and gradients and the target's values, for a checkpoint.
    pub fn visit_state(&self, name: &str, v: &mut StateVisitor<'_>) -> Result<(), CheckpointError> {
        self.params.visit_state(name, v)?;
        v.tensor(&format!("{name}.target"), &self.target_params.values)
    }

    /// `target ← τ·online + (1 − τ)·target`, one pass over the flat buffers.
    pub fn soft_update(&mut self, tau: f64) {
        tch::no_grad(|| {
            let _ = self.target_params.values.lerp_(&self.params.values, tau);
        });
    }
}

/// Re-draws every weight and bias of `vs` (linear and convolution layers,
/// by name `<layer>.weight` / `<layer>.bias`) from PyTorch's default
/// `U(−1/√fan_in, 1/√fan_in)`, with `fan_in` the weight's inputs per output
/// (`in · k · k` for a convolution), from the run's RNG instead of
/// libtorch's; layer norms keep their ones and zeros.
pub fn init_like_pytorch(vs: &nn::VarStore, rng: &mut RunRng) {
    let vars: std::collections::BTreeMap<String, Tensor> = vs.variables().into_iter().collect();
    tch::no_grad(|| {
        for (name, t) in &vars {
            let Some(layer) = name.strip_suffix(".weight").or_else(|| name.strip_suffix(".bias")) else { continue };
            let Some(weight) = vars.get(&format!("{layer}.weight")) else { continue };
            let size = weight.size();
            if size.len() < 2 {
                continue; // a layer norm's scale
            }
            let fan_in: i64 = size[1..].iter().product();
            let mut t = t.shallow_clone();
            t.copy_(&uniform(&t.size(), 1.0 / (fan_in as f64).sqrt(), rng).to_device(t.device()));
        }
    });
}

/// Re-draws the variables of layer `layer` (e.g. `l2`) of `vs` from
/// `U(−bound, bound)` — the small final-layer initialisation of DDPG.
pub fn reinit_uniform(vs: &nn::VarStore, layer: &str, bound: f64, rng: &mut RunRng) {
    let prefix = format!("{layer}.");
    let mut vars: Vec<(String, Tensor)> = vs.variables().into_iter().filter(|(n, _)| n.starts_with(&prefix)).collect();
    vars.sort_by(|a, b| a.0.cmp(&b.0));
    tch::no_grad(|| {
        for (_, mut t) in vars {
            t.copy_(&uniform(&t.size(), bound, rng));
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nn::testing::{assert_close, flat};
    use crate::nn::{run_rng, standard_normal};

    #[test]
    fn soft_update_moves_by_tau() {
        let mut net = WithTarget::new(Device::Cpu, &mut run_rng(0, 0), |vs, rng| Mlp::new(&vs.root(), 2, &[3], 1, rng)).unwrap();
        let before = net.target_params.values.copy();
        tch::no_grad(|| {
            let _ = net.params.values.g_add_scalar_(1.0);
        });
        net.soft_update(0.25);
        let moved = f64::try_from((&net.target_params.values - before - 0.25).abs().max()).unwrap();
        assert!(moved < 1e-6, "{moved}");
        // The layers see the flat buffer: the target's forward pass moved too.
        let x = Tensor::ones([1, 2], (Kind::Float, Device::Cpu));
        let (online, target) = (first_row(&net.online.forward(&x))[0], first_row(&net.target.forward(&x))[0]);
        assert_ne!(online, target);
    }

    #[test]
    fn the_critic_regression_loss_and_gradient_match_on_both_paths() {
        // J = mse(Q, y) and ∂J/∂θ through the CPU's loop and libtorch's operators.
        let run = || {
            let mut vs = nn::VarStore::new(Device::Cpu);
            let critic = Critic::new(&vs.root(), 3, 2, &[8, 8], 1, &mut run_rng(6, 0));
            let params = FlatParams::adopt(&mut vs);
            let mut rng = run_rng(7, 0);
            let (obs, act, y) = (
                standard_normal(&[5, 3], &mut rng, Device::Cpu),
                standard_normal(&[5, 2], &mut rng, Device::Cpu),
                standard_normal(&[5, 1], &mut rng, Device::Cpu),
            );
            let loss = critic.mse_backward(&mut Tape::default(), &obs, &act, &y, &params);
            let q = critic.forward(&obs, &act);
            let want = f64::try_from((&q - &y).square().mean(Kind::Float)).unwrap();
            (f64::try_from(&loss).unwrap(), want, params.grads.copy())
        };
        let ((loss, want, grads), (ref_loss, _, ref_grads)) = (run(), kernels::with_tensor_ops(run));
        assert!((loss - want).abs() < 1e-6 * want && (loss - ref_loss).abs() < 1e-6 * want, "{loss} {ref_loss} {want}");
        assert_close(&flat(&grads), &flat(&ref_grads), 1e-6);
        assert!(f64::try_from(grads.abs().sum(Kind::Float)).unwrap() > 0.0);
    }

    #[test]
    fn a_step_with_its_soft_update_is_the_step_then_the_soft_update() {
        let build = || WithTarget::new(Device::Cpu, &mut run_rng(2, 0), |vs, rng| Mlp::new(&vs.root(), 3, &[17], 2, rng)).unwrap();
        let (mut apart, mut fused) = (build(), build());
        let (mut opt_apart, mut opt_fused) = (Adam::new(&apart.params, 1e-2), Adam::new(&fused.params, 1e-2));
        for step in 1..=3 {
            for net in [&mut apart, &mut fused] {
                tch::no_grad(|| {
                    net.params.grads.copy_(&(Tensor::arange(net.params.grads.numel() as i64, (Kind::Float, Device::Cpu)) * (0.7 * step as f64)).sin())
                });
            }
            opt_apart.step(&mut apart.params);
            apart.soft_update(0.1);
            fused.step_and_soft_update(&mut opt_fused, 0.1);
        }
        assert_close(&flat(&fused.params.values), &flat(&apart.params.values), 1e-7);
        assert_close(&flat(&fused.target_params.values), &flat(&apart.target_params.values), 1e-6);
        assert_ne!(flat(&fused.target_params.values), flat(&fused.params.values));
    }
}
