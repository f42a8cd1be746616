//! SAC's policy, the tanh-squashed Gaussian (Haarnoja et al. 2018, app. C;
//! CleanRL's `get_action`): the network outputs `(μ, raw log σ)`, a draw is
//! `a = tanh(μ + σε)` scaled to the bounds, with its log-probability; and the
//! two reductions over a batch of draws that SAC's update takes (the soft
//! Bellman target, the policy objective).
//!
//! Each exists as libtorch operators (any device) and, on the CPU, as one
//! vectorised loop over the batch's values in the same `f32` order; the
//! tests hold the two to each other and the gradient to autograd.
use rand::Rng;
use tch::{Device, Kind, Tensor, nn};

use super::kernels;
use super::lipsnet::{LipsNet, LipsNetShape, LipsTape};
use super::mlp::{GradWrite, Mlp, Tape, Taped, TapedNetwork};
use super::networks::ActionScale;
use super::optim::FlatParams;
use super::rng::{RunRng, standard_normal};

const LOG_STD_MIN: f64 = -5.0;
const LOG_STD_MAX: f64 = 2.0;

/// SAC's policy network: an [`Mlp`], or [`LipsNet`] for the LipsNet method.
#[derive(Debug)]
pub enum PolicyNet {
    /// A ReLU network.
    Mlp(Mlp),
    /// LipsNet's `f` and `K` networks.
    LipsNet(LipsNet),
}

/// A taped pass of a [`PolicyNet`].
#[derive(Debug, Default)]
pub struct PolicyTape {
    mlp: Tape,
    lipsnet: LipsTape,
}

impl PolicyNet {
    /// The forward pass without a tape (acting, tests' references).
    pub fn forward(&self, x: &Tensor) -> Tensor {
        match self {
            PolicyNet::Mlp(net) => net.forward(x),
            PolicyNet::LipsNet(net) => net.forward(x),
        }
    }

    /// Each weight matrix, first layer first (LipsNet: `f`'s, then `K`'s).
    pub fn weights(&self) -> Vec<&Tensor> {
        match self {
            PolicyNet::Mlp(net) => net.weights().collect(),
            PolicyNet::LipsNet(net) => net.weights().collect(),
        }
    }
}

impl TapedNetwork for PolicyNet {
    type Tape = PolicyTape;

    fn forward_taped<'t>(&self, x: &Tensor, tape: &'t mut PolicyTape) -> Taped<'t> {
        match self {
            PolicyNet::Mlp(net) => net.forward_taped(x, &mut tape.mlp),
            PolicyNet::LipsNet(net) => net.forward_taped(x, &mut tape.lipsnet),
        }
    }

    fn backward_weights(&self, tape: &mut PolicyTape, grad_output: &Tensor, grads: &FlatParams, write: GradWrite) {
        match self {
            PolicyNet::Mlp(net) => net.backward_weights(&mut tape.mlp, grad_output, grads, write),
            PolicyNet::LipsNet(net) => net.backward(&mut tape.lipsnet, grad_output, grads, write),
        }
    }
}

/// A squashed-Gaussian policy network with its action bounds.
pub struct SquashedGaussianActor {
    /// The network: `(μ, raw log σ)` per action dimension, then the
    /// columns a smoothness method reads beside the policy (ASAP's predictor
    /// head, LipsNet's `K`).
    pub net: PolicyNet,
    act_dim: i64,
    /// Those columns (none for most methods).
    extra_outputs: i64,
    bounds: ActionScale,
    /// The bounds' half-ranges and centres as values, for the CPU's loop.
    scale: Vec<f32>,
    centre: Vec<f32>,
}

/// A reparameterised draw `a = tanh(μ + σ·ε)` (scaled to the bounds) and the
/// intermediate values its gradient needs.
pub struct SquashedSample {
    /// `a` in environment units, `[B, |A|]`.
    pub action: Tensor,
    /// `log π(a|s)` with the tanh correction, `[B, 1]`.
    pub log_prob: Tensor,
    parts: DrawParts,
}

/// What the gradient needs of a draw: `ℓ = tanh(raw log σ)`, `σ`, `ε` and
/// `y = tanh(μ + σε)`.
enum DrawParts {
    /// As tensors, from libtorch's operators.
    Tensors { log_std_unit: Tensor, std: Tensor, eps: Tensor, y: Tensor },
    /// As values, from the CPU's loops.
    Values(DrawValues),
}

/// [`kernels::tanh`]: as accurate near ±1 as a correctly rounded `tanh`,
/// where `log(1 − y²)` is sensitive.
use kernels::tanh;

/// `k = (LOG_STD_MAX − LOG_STD_MIN)/2`, the slope of `log σ` in `ℓ`.
const LOG_STD_SLOPE: f64 = 0.5 * (LOG_STD_MAX - LOG_STD_MIN);

impl SquashedGaussianActor {
    /// The actor under `path` for observations of `obs_dim` and actions in
    /// `[low, high]`, its network initialised from `rng`.
    pub fn new(path: &nn::Path<'_>, obs_dim: i64, hidden: &[i64], low: &[f64], high: &[f64], device: Device, rng: &mut RunRng) -> Self {
        Self::with_extra_outputs(path, obs_dim, hidden, low, high, 0, device, rng)
    }

    /// [`SquashedGaussianActor::new`] with `extra_outputs` more columns in
    /// the last layer, which the policy does not read (a method's head on the
    /// same torso: the network is then the torso with two linear heads).
    #[allow(clippy::too_many_arguments)]
    pub fn with_extra_outputs(
        path: &nn::Path<'_>,
        obs_dim: i64,
        hidden: &[i64],
        low: &[f64],
        high: &[f64],
        extra_outputs: i64,
        device: Device,
        rng: &mut RunRng,
    ) -> Self {
        let act_dim = low.len() as i64;
        Self::on(PolicyNet::Mlp(Mlp::new(path, obs_dim, hidden, 2 * act_dim + extra_outputs, rng)), extra_outputs, low, high, device)
    }

    /// The actor on LipsNet's networks ([`LipsNet`], `f` with `hidden`
    /// layers): its one extra column is `K`.
    #[allow(clippy::too_many_arguments)]
    pub fn lipsnet(
        path: &nn::Path<'_>,
        obs_dim: i64,
        hidden: &[i64],
        low: &[f64],
        high: &[f64],
        shape: &LipsNetShape,
        device: Device,
        rng: &mut RunRng,
    ) -> Self {
        let net = LipsNet::new(path, obs_dim, hidden, low.len() as i64, shape, rng);
        let extra = net.outputs() - 2 * low.len() as i64;
        Self::on(PolicyNet::LipsNet(net), extra, low, high, device)
    }

    fn on(net: PolicyNet, extra_outputs: i64, low: &[f64], high: &[f64], device: Device) -> Self {
        Self {
            net,
            act_dim: low.len() as i64,
            extra_outputs,
            bounds: ActionScale::new(low, high, device),
            scale: low.iter().zip(high).map(|(l, h)| ((h - l) / 2.0) as f32).collect(),
            centre: low.iter().zip(high).map(|(l, h)| ((h + l) / 2.0) as f32).collect(),
        }
    }
}

impl SquashedGaussianActor {
    /// `(μ, ℓ = tanh(raw log σ))` from the network's output.
    fn split_output(&self, out: &Tensor) -> (Tensor, Tensor) {
        let parts = out.split(self.act_dim, -1);
        (parts[0].shallow_clone(), super::autograd::tanh(&parts[1]))
    }

    /// The mean `μ` of the Gaussian before the squashing `tanh`.
    pub fn mean(&self, out: &Tensor) -> Tensor {
        out.narrow(-1, 0, self.act_dim)
    }

    /// The network's columns after the policy's (`[B, 0]` where there are none).
    pub fn extra(&self, out: &Tensor) -> Tensor {
        out.narrow(-1, 2 * self.act_dim, self.extra_outputs)
    }

    /// The weight blocks `(offset, rows, cols)` in `params` that `layers`
    /// normalises: the mean's rows of the last layer for the output layer (the
    /// head of the action, SB3's `mu`), and for every layer each hidden
    /// layer's weights and the last layer's mean and log σ rows apart.
    pub fn normalised_blocks(&self, layers: super::NormalisedLayers, params: &super::FlatParams) -> Vec<(usize, usize, usize)> {
        let weights = self.net.weights();
        let (last, hidden) = weights.split_last().expect("a last layer");
        let (a, inputs) = (self.act_dim as usize, last.size()[1] as usize);
        let at = params.offset_of(last);
        let mean = (at, a, inputs);
        match layers {
            super::NormalisedLayers::Output => vec![mean],
            super::NormalisedLayers::All => {
                let mut blocks: Vec<_> = hidden.iter().map(|w| (params.offset_of(w), w.size()[0] as usize, w.size()[1] as usize)).collect();
                blocks.extend([mean, (at + a * inputs, a, inputs)]);
                blocks
            }
        }
    }

    /// The policy's columns `(μ, raw log σ)` of the network's output.
    fn policy_columns(&self, out: &Tensor) -> Tensor {
        if self.extra_outputs == 0 { out.shallow_clone() } else { out.narrow(-1, 0, 2 * self.act_dim) }
    }

    /// `∂J/∂out` from the policy columns' gradient: none reaches the others.
    fn padded(&self, grad: Tensor) -> Tensor {
        if self.extra_outputs == 0 {
            return grad;
        }
        let zeros = Tensor::zeros([grad.size()[0], self.extra_outputs], (grad.kind(), grad.device()));
        Tensor::cat(&[grad, zeros], -1)
    }

    /// `log σ = LOG_STD_MIN + (ℓ + 1)·k`.
    fn log_std(log_std_unit: &Tensor) -> Tensor {
        (log_std_unit + 1.0) * LOG_STD_SLOPE + LOG_STD_MIN
    }

    /// The deterministic action `tanh(μ)` in environment units.
    pub fn deterministic(&self, out: &Tensor) -> Tensor {
        let (mean, _) = self.split_output(out);
        self.bounds.apply(&super::autograd::tanh(&mean))
    }

    /// A reparameterised sample and its log-probability:
    /// `log π = Σ_j [−ε²/2 − log σ − log(2π)/2 − log((1 − y²)·scale + 10⁻⁶)]`.
    pub fn sample(&self, out: &Tensor, rng: &mut RunRng) -> SquashedSample {
        let out = &self.policy_columns(out);
        if kernels::applies(out) {
            return self.sample_in_loops(out, rng);
        }
        let (mean, log_std_unit) = self.split_output(out);
        let log_std = Self::log_std(&log_std_unit);
        let std = log_std.exp();
        let eps = standard_normal(&mean.size(), rng, mean.device());
        // libtorch's `tanh` on the tensor path (CUDA), as accurate near ±1 as
        // the CPU loop's, where `log(1 − y²)` is sensitive.
        let y = (&mean + &std * &eps).tanh();
        let action = self.bounds.apply(&y);
        let log_normal = eps.square() * -0.5 - &log_std - 0.5 * (2.0 * std::f64::consts::PI).ln();
        let squash_jacobian: Tensor = (y.square() * -1.0 + 1.0) * &self.bounds.scale + 1e-6;
        let log_prob = (log_normal - squash_jacobian.log()).sum_dim_intlist(-1, true, Kind::Float);
        SquashedSample { action, log_prob, parts: DrawParts::Tensors { log_std_unit, std, eps, y } }
    }

    /// `∂J/∂out` for `J = mean_B[α·log π − Q]`, given `grad_action = ∂J/∂a`
    /// (the critics' part) and `alpha_over_b = α/B`. With `D = (1 − y²)·scale + 10⁻⁶`:
    /// `∂J/∂y = ∂J/∂a·scale + (α/B)·2y·scale/D`, `∂J/∂μ = ∂J/∂y·(1 − y²)`,
    /// `∂J/∂log σ = ∂J/∂μ·σε − α/B`, `∂J/∂raw = ∂J/∂log σ·k·(1 − ℓ²)`.
    /// The gradient has the network's width: zero in the columns after the policy's.
    pub fn policy_gradient(&self, s: &SquashedSample, grad_action: &Tensor, alpha_over_b: f64) -> Tensor {
        let DrawParts::Tensors { log_std_unit, std, eps, y } = &s.parts else {
            return self.padded(self.policy_gradient_in_loops(s, grad_action, alpha_over_b));
        };
        let scale = &self.bounds.scale;
        let one_minus_y2 = y.square() * -1.0 + 1.0;
        let d = &one_minus_y2 * scale + 1e-6;
        let grad_y = grad_action * scale + y * (alpha_over_b * 2.0) * scale / d;
        let grad_mean = grad_y * one_minus_y2;
        let grad_log_std = &grad_mean * std * eps - alpha_over_b;
        let grad_raw = grad_log_std * LOG_STD_SLOPE * (log_std_unit.square() * -1.0 + 1.0);
        self.padded(Tensor::cat(&[grad_mean, grad_raw], -1))
    }
}

/// On the CPU, [`SquashedGaussianActor::sample`] and [`SquashedGaussianActor::policy_gradient`] as loops over
/// the `B × |A|` elements (the noise drawn first, in the operators' order,
/// then one vectorised pass of the formulas, in the same `f32`), instead of
/// some twenty libtorch operators on `[B, |A|]` tensors.
impl SquashedGaussianActor {
    fn sample_in_loops(&self, out: &Tensor, rng: &mut RunRng) -> SquashedSample {
        let a = self.act_dim as usize;
        let out = out.contiguous();
        let out = kernels::values(&out);
        let (rows, n) = (out.len() / (2 * a), out.len() / 2);
        // The noise first, in the order the operators draw it (row-major).
        let eps: Vec<f32> = (0..n).map(|_| rng.sample(rand_distr::StandardNormal)).collect();
        let (mut mean, mut raw) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for row in out.chunks_exact(2 * a) {
            mean.extend_from_slice(&row[..a]);
            raw.extend_from_slice(&row[a..]);
        }
        let (scale, centre) = (repeated(&self.scale, rows), repeated(&self.centre, rows));
        let mut parts = DrawValues { log_std_unit: vec![0.0; n], std: vec![0.0; n], eps, y: vec![0.0; n] };
        let (mut action, mut term) = (vec![0.0f32; n], vec![0.0f32; n]);
        squash(&mean, &raw, &scale, &centre, &mut parts, &mut action, &mut term);
        // Summed per sample, in dimension order.
        let log_prob: Vec<f32> = term.chunks_exact(a).map(|t| t.iter().fold(0.0, |acc, x| acc + x)).collect();
        SquashedSample { action: kernels::from_values(&action, rows, a), log_prob: kernels::from_values(&log_prob, rows, 1), parts: DrawParts::Values(parts) }
    }

    fn policy_gradient_in_loops(&self, s: &SquashedSample, grad_action: &Tensor, alpha_over_b: f64) -> Tensor {
        let DrawParts::Values(parts) = &s.parts else { unreachable!("called for a draw made by the loops") };
        let a = self.act_dim as usize;
        let grad_action = grad_action.contiguous();
        let grad_action = kernels::values(&grad_action);
        let (n, rows) = (parts.y.len(), parts.y.len() / a);
        let scale = repeated(&self.scale, rows);
        let (mut grad_mean, mut grad_raw) = (vec![0.0f32; n], vec![0.0f32; n]);
        squash_gradient(parts, grad_action, &scale, alpha_over_b as f32, &mut grad_mean, &mut grad_raw);
        let mut grad = Vec::with_capacity(2 * n);
        for (m, r) in grad_mean.chunks_exact(a).zip(grad_raw.chunks_exact(a)) {
            grad.extend_from_slice(m);
            grad.extend_from_slice(r);
        }
        kernels::from_values(&grad, rows, 2 * a)
    }
}

/// Per-dimension values repeated for `rows` samples, row-major.
fn repeated(per_dim: &[f32], rows: usize) -> Vec<f32> {
    let mut out = Vec::with_capacity(rows * per_dim.len());
    for _ in 0..rows {
        out.extend_from_slice(per_dim);
    }
    out
}

/// A draw's `ℓ`, `σ`, `ε` and `y` from the CPU's loops, each over the batch's
/// `B × |A|` values, row-major.
struct DrawValues {
    log_std_unit: Vec<f32>,
    std: Vec<f32>,
    eps: Vec<f32>,
    y: Vec<f32>,
}

kernels::multiversioned! {
    /// [`SquashedGaussianActor::sample`]'s elementwise part, written so that it vectorises:
    /// `ℓ = tanh(raw)`, `log σ = LOG_STD_MIN + (ℓ + 1)·k`, `σ = e^{log σ}`,
    /// `y = tanh(μ + σε)`, `a = y·scale + centre`, and each dimension's term
    /// `−ε²/2 − log σ − log(2π)/2 − log((1 − y²)·scale + 10⁻⁶)` of `log π`.
    fn squash(mean: &[f32], raw: &[f32], scale: &[f32], centre: &[f32], parts: &mut DrawValues, action: &mut [f32], term: &mut [f32]) {
        let (k, min, half_ln_2pi) = (LOG_STD_SLOPE as f32, LOG_STD_MIN as f32, (0.5 * (2.0 * std::f64::consts::PI).ln()) as f32);
        let n = mean.len();
        let (raw, scale, centre, action, term) = (&raw[..n], &scale[..n], &centre[..n], &mut action[..n], &mut term[..n]);
        let (ell, std, eps, y) = (&mut parts.log_std_unit[..n], &mut parts.std[..n], &parts.eps[..n], &mut parts.y[..n]);
        for i in 0..n {
            ell[i] = tanh(raw[i]);
            let log_std = (ell[i] + 1.0) * k + min;
            std[i] = kernels::exp(log_std);
            y[i] = tanh(mean[i] + std[i] * eps[i]);
            action[i] = y[i] * scale[i] + centre[i];
            term[i] = eps[i] * eps[i] * -0.5 - log_std - half_ln_2pi - kernels::ln((1.0 - y[i] * y[i]) * scale[i] + 1e-6);
        }
    }
}

kernels::multiversioned! {
    /// [`SquashedGaussianActor::policy_gradient`]'s formulas over the batch's values.
    fn squash_gradient(parts: &DrawValues, grad_action: &[f32], scale: &[f32], alpha_over_b: f32, grad_mean: &mut [f32], grad_raw: &mut [f32]) {
        let n = grad_mean.len();
        let (grad_action, scale, grad_raw) = (&grad_action[..n], &scale[..n], &mut grad_raw[..n]);
        let (ell, std, eps, y) = (&parts.log_std_unit[..n], &parts.std[..n], &parts.eps[..n], &parts.y[..n]);
        for i in 0..n {
            let one_minus_y2 = 1.0 - y[i] * y[i];
            let d = one_minus_y2 * scale[i] + 1e-6;
            let grad_y = grad_action[i] * scale[i] + y[i] * (alpha_over_b * 2.0) * scale[i] / d;
            grad_mean[i] = grad_y * one_minus_y2;
            let grad_log_std = grad_mean[i] * std[i] * eps[i] - alpha_over_b;
            grad_raw[i] = grad_log_std * LOG_STD_SLOPE as f32 * (1.0 - ell[i] * ell[i]);
        }
    }
}

/// The soft Bellman target (Haarnoja et al. 2018, eq. 3):
/// `y = r + γ(1 − d)·(min(Q̄₁, Q̄₂)(s′, a′) − α·log π(a′|s′))`, `[B, 1]`.
pub fn soft_bellman_target(reward: &Tensor, terminated: &Tensor, q1: &Tensor, q2: &Tensor, log_prob: &Tensor, alpha: f64, gamma: f64) -> Tensor {
    if !kernels::applies(q1) {
        let min_qf_next_target = q1.minimum(q2) - log_prob * alpha;
        return reward + (1.0 - terminated) * gamma * min_qf_next_target;
    }
    // On the CPU one loop over the batch, in the operators' order and precision.
    let (reward, terminated) = (reward.contiguous(), terminated.contiguous());
    let [r, d, q1, q2, log_prob] = [&reward, &terminated, q1, q2, log_prob].map(kernels::values);
    let (alpha, gamma) = (alpha as f32, gamma as f32);
    let y: Vec<f32> = (0..r.len()).map(|i| r[i] + (1.0 - d[i]) * gamma * (q1[i].min(q2[i]) - log_prob[i] * alpha)).collect();
    kernels::from_values(&y, y.len(), 1)
}

/// The policy step's objective `J_π = mean_B[α·log π − min(Q₁, Q₂)]`, read
/// back with what the rest of the update needs of it.
pub struct PolicyObjective {
    /// `J_π`.
    pub loss: f64,
    /// `mean_B log π`, for the temperature's step.
    pub mean_log_pi: f64,
    /// Per sample, whether `Q₁` gave the minimum (`Q₁ ≤ Q₂`).
    pub q1_smaller: Vec<bool>,
}

impl PolicyObjective {
    /// The objective of draws with `log_prob` under critics `q1`, `q2` at temperature `alpha`.
    pub fn of(log_prob: &Tensor, q1: &Tensor, q2: &Tensor, alpha: f64) -> Self {
        if !kernels::applies(q1) {
            let loss = f64::try_from((log_prob * alpha - q1.minimum(q2)).mean(Kind::Float)).unwrap_or(f64::NAN);
            let mean_log_pi = f64::try_from(log_prob.mean(Kind::Float)).expect("one value");
            let q1_smaller = Vec::<bool>::try_from(q1.le_tensor(q2).flatten(0, -1).to_device(Device::Cpu)).expect("a boolean tensor");
            return Self { loss, mean_log_pi, q1_smaller };
        }
        let [log_prob, q1, q2] = [log_prob, q1, q2].map(kernels::values);
        let alpha = alpha as f32;
        let (mut loss, mut sum_log_pi) = (0.0f64, 0.0f64);
        let q1_smaller = (0..q1.len())
            .map(|i| {
                loss += f64::from(log_prob[i] * alpha - q1[i].min(q2[i]));
                sum_log_pi += f64::from(log_prob[i]);
                q1[i] <= q2[i]
            })
            .collect();
        let n = q1.len() as f64;
        Self { loss: loss / n, mean_log_pi: sum_log_pi / n, q1_smaller }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nn::run_rng;

    fn actor() -> SquashedGaussianActor {
        let vs = nn::VarStore::new(Device::Cpu);
        SquashedGaussianActor::new(&vs.root(), 3, &[16, 16], &[-1.5, -0.5], &[1.5, 2.0], Device::Cpu, &mut run_rng(5, 1))
    }

    #[test]
    fn tanh_by_exp_matches_libm() {
        for i in -20_000..=20_000 {
            let x = i as f32 * 1e-3;
            let (ours, libm) = (tanh(x), x.tanh());
            assert!((ours - libm).abs() <= 1.2e-7, "tanh({x}): {ours} vs {libm}");
            // Where 1 − y² matters, within one unit in the last place.
            if x.abs() > 3.0 {
                assert!((1.0 - ours * ours - (1.0 - libm * libm)).abs() <= 1.2e-7, "1 − tanh²({x})");
            }
        }
    }

    #[test]
    fn the_cpu_loop_draws_and_differentiates_like_the_tensor_ops() {
        let actor = actor();
        let out = standard_normal(&[32, 4], &mut run_rng(2, 0), Device::Cpu) * 2.0;
        let grad_action = standard_normal(&[32, 2], &mut run_rng(3, 0), Device::Cpu);
        let run = || {
            let s = actor.sample(&out, &mut run_rng(1, 1));
            let g = actor.policy_gradient(&s, &grad_action, 0.3 / 32.0);
            [s.action, s.log_prob, g]
        };
        let (ours, reference) = (run(), kernels::with_tensor_ops(run));
        assert!(matches!(actor.sample(&out, &mut run_rng(1, 1)).parts, DrawParts::Values(_)));
        for (x, y) in ours.iter().zip(&reference) {
            assert_eq!(x.size(), y.size());
            let err = f64::try_from((x - y).abs().max()).unwrap();
            assert!(err < 1e-5 * (1.0 + f64::try_from(y.abs().max()).unwrap()), "max |Δ| {err}");
        }
    }

    #[test]
    fn the_cpu_loops_of_the_target_and_the_objective_match_the_tensor_ops() {
        // Hand-worked: r + γ(1 − d)(min(Q̄₁, Q̄₂) − α·log π) with γ = 0.5, α = 2.
        let col = |v: &[f32]| Tensor::from_slice(v).reshape([v.len() as i64, 1]);
        let (r, d, q1, q2, lp) = (col(&[1.0, 0.5]), col(&[0.0, 1.0]), col(&[3.0, -1.0]), col(&[2.0, 4.0]), col(&[0.25, 7.0]));
        for y in [soft_bellman_target(&r, &d, &q1, &q2, &lp, 2.0, 0.5), kernels::with_tensor_ops(|| soft_bellman_target(&r, &d, &q1, &q2, &lp, 2.0, 0.5))] {
            assert_eq!(Vec::<f32>::try_from(y.flatten(0, -1)).unwrap(), [1.0 + 0.5 * (2.0 - 0.5), 0.5]);
        }
        // J_π = mean(α·log π − min Q) = ((0.5 − 2) + (14 + 1))/2, mean log π = 3.625.
        for j in [PolicyObjective::of(&lp, &q1, &q2, 2.0), kernels::with_tensor_ops(|| PolicyObjective::of(&lp, &q1, &q2, 2.0))] {
            assert_eq!((j.loss, j.mean_log_pi, j.q1_smaller), (6.75, 3.625, vec![false, true]));
        }
    }
}
