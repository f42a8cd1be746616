//! LipsNet (Song et al., "LipsNet: A Smooth and Robust Neural Network with
//! Adaptive Lipschitz Constant for High Accuracy Optimal Control", ICML 2023;
//! xjsong99/LipsNet `lipsnet.py`) as SAC's policy network, as the ASAP code
//! builds its LipsNet SAC actor (AIRLABkhu/ASAP `sac/models/lips_sac.py`):
//!
//! * `f`: a ReLU network `s → hidden… → |A|`, Kaiming-normal weights before
//!   each ReLU and a Xavier-normal last layer (LipsNet's `mlp`); its last
//!   hidden features also feed the raw `log σ` (SB3's `log_std` layer on
//!   LipsNet's `forward_latent`), written here as `|A|` more rows of `f`'s
//!   last layer, initialised like PyTorch's `nn.Linear`, which `J_f` does not read;
//! * `K(s) = softplus(z(s))`, `z` a `tanh` network `s → k_hidden… → 1` with
//!   Xavier-normal weights and `k_init` added to its last bias (LipsNet-L),
//!   or one parameter `z = k_init` (LipsNet-G);
//! * the mean `v = K(s)·f(s)/(‖J_f(s)‖_F + ε)`, `J_f = ∂f/∂s` (`|A| × |S|`),
//!   squashed once by SAC's `tanh` (the paper's `a = tanh(v)`,
//!   [`MeanSquash::Paper`]) or first by LipsNet's own `tanh` as the ASAP code
//!   runs it (`squash_action=True` inside SB3's squashed Gaussian,
//!   [`MeanSquash::Asap`]: a deterministic action then stays within `tanh(1)`).
//!
//! The network's output is `[μ, raw log σ, K]`: the policy reads the first
//! `2|A|` columns, the method's `λ·mean K²` the last
//! (`regularisers::lipsnet`).
//!
//! The backward pass of `v` (with `r = 1/(n + ε)`, `n = ‖J_f‖_F`):
//! `∂v/∂f = K·r`, `∂v/∂K = f·r`, `∂v/∂n = −v·r`, `∂K/∂z = sigmoid(z)`; `n`'s
//! gradient reaches `f`'s weights through [`Mlp::input_jacobian_backward`].
//! On the CPU the per-sample arithmetic is one loop in `f32` (softplus by the
//! suite's [`kernels::exp`] and [`kernels::ln`]), so every instruction set
//! gives the same bits; elsewhere, libtorch's operators with the same maths.
use serde::{Deserialize, Serialize};
use tch::{Kind, Tensor, nn};

use super::kernels;
use super::mlp::{GradWrite, Hidden, InputJacobian, Mlp, Tape, Taped};
use super::optim::FlatParams;
use super::rng::{RunRng, standard_normal, uniform};

/// How LipsNet's normalised output becomes the squashed Gaussian's mean.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MeanSquash {
    /// `μ = K·f/(‖J_f‖ + ε)`, squashed once by SAC's `tanh`: the LipsNet
    /// paper's policy `a = tanh(K·f/(‖J_f‖ + ε))`.
    #[default]
    Paper,
    /// `μ = tanh(K·f/(‖J_f‖ + ε))`, squashed again by SAC's `tanh`: the ASAP
    /// code's LipsNet SAC (LipsNet's `squash_action=True` as SB3's mean).
    Asap,
}

/// What a LipsNet actor is made of, besides SAC's hidden widths (its `f`).
#[derive(Debug, Clone, PartialEq)]
pub struct LipsNetShape {
    /// Hidden widths of the `K` network (LipsNet-L); ignored when `global`.
    pub k_hidden: Vec<i64>,
    /// One Lipschitz constant for every state (LipsNet-G) instead of `K(s)`.
    pub global: bool,
    /// Added to `K`'s last bias (LipsNet-L), or `K`'s parameter (LipsNet-G).
    pub k_init: f64,
    /// `ε` of the normalisation.
    pub eps: f64,
    /// How the mean is squashed.
    pub squash: MeanSquash,
}

/// The networks of a LipsNet actor.
#[derive(Debug)]
pub struct LipsNet {
    f: Mlp,
    /// `z(s)` (LipsNet-L), or `z` from a zero input: its last bias (LipsNet-G).
    k: Mlp,
    act_dim: i64,
    global: bool,
    eps: f32,
    squash: MeanSquash,
}

/// A taped LipsNet pass: its networks' tapes and what the backward pass reads.
#[derive(Debug, Default)]
pub struct LipsTape {
    f: Tape,
    k: Tape,
    jacobian: Option<InputJacobian>,
    /// `f`'s first `|A|` outputs, `z`, `n = ‖J_f‖_F` and the output `[μ, raw log σ, K]`.
    f_out: Tensor,
    z: Tensor,
    out: Tensor,
}

/// PyTorch's `softplus` switches to the identity above this (its `threshold`).
const SOFTPLUS_THRESHOLD: f32 = 20.0;

impl LipsNet {
    /// The actor's networks under `path` for observations of `obs_dim` and
    /// `act_dim` actions, `f` with `hidden` layers: `f` drawn first, then `K`.
    pub fn new(path: &nn::Path<'_>, obs_dim: i64, hidden: &[i64], act_dim: i64, shape: &LipsNetShape, rng: &mut RunRng) -> Self {
        let last = hidden.len();
        let f = Mlp::initialised(
            &(path / "f"),
            obs_dim,
            hidden,
            2 * act_dim,
            Hidden::Relu,
            |i, lin, rng| {
                let (rows, fan_in) = (lin.ws.size()[0], lin.ws.size()[1]);
                let bias_bound = 1.0 / (fan_in as f64).sqrt();
                let ws = if i < last {
                    // Kaiming's normal for a ReLU: std √2/√fan_in.
                    standard_normal(&[rows, fan_in], rng, lin.ws.device()) * (2.0 / fan_in as f64).sqrt()
                } else {
                    // f's output rows: Xavier's normal on fan_in → |A|; log σ's rows: nn.Linear's.
                    let mean = standard_normal(&[act_dim, fan_in], rng, lin.ws.device()) * (2.0 / (fan_in + act_dim) as f64).sqrt();
                    Tensor::cat(&[mean, uniform(&[act_dim, fan_in], bias_bound, rng)], 0)
                };
                lin.ws.shallow_clone().copy_(&ws);
                if let Some(bs) = &lin.bs {
                    bs.shallow_clone().copy_(&uniform(&[rows], bias_bound, rng));
                }
            },
            rng,
        );
        let (k_input, k_hidden) = if shape.global { (1, &[][..]) } else { (obs_dim, &shape.k_hidden[..]) };
        let k_last = k_hidden.len();
        let k = Mlp::initialised(
            &(path / "k"),
            k_input,
            k_hidden,
            1,
            Hidden::Tanh,
            |i, lin, rng| {
                let (rows, fan_in) = (lin.ws.size()[0], lin.ws.size()[1]);
                let bias_bound = 1.0 / (fan_in as f64).sqrt();
                if shape.global {
                    // LipsNet-G: z = k_init, read from a zero input.
                    let _ = lin.ws.shallow_clone().zero_();
                    let _ = lin.bs.as_ref().expect("Mlp layers have biases").shallow_clone().fill_(shape.k_init);
                    return;
                }
                // Xavier's normal before a tanh or the softplus.
                let ws = standard_normal(&[rows, fan_in], rng, lin.ws.device()) * (2.0 / (fan_in + rows) as f64).sqrt();
                lin.ws.shallow_clone().copy_(&ws);
                let mut bias = uniform(&[rows], bias_bound, rng);
                if i == k_last {
                    bias += shape.k_init;
                }
                lin.bs.as_ref().expect("Mlp layers have biases").shallow_clone().copy_(&bias);
            },
            rng,
        );
        Self { f, k, act_dim, global: shape.global, eps: shape.eps as f32, squash: shape.squash }
    }

    /// The output's width: `[μ, raw log σ, K]`.
    pub fn outputs(&self) -> i64 {
        2 * self.act_dim + 1
    }

    /// `f`'s weight matrices, first layer first, then `K`'s.
    pub fn weights(&self) -> impl Iterator<Item = &Tensor> {
        self.f.weights().chain(self.k.weights())
    }

    /// `K`'s input: the states, or a zero column (LipsNet-G).
    fn k_input(&self, x: &Tensor) -> Tensor {
        if self.global { Tensor::zeros([x.size()[0], 1], (Kind::Float, x.device())) } else { x.shallow_clone() }
    }

    /// The forward pass without a tape (acting, tests); where autograd
    /// records it (the tests' references), `J_f` by autograd's double
    /// backward through `f`'s plain forward pass.
    pub fn forward(&self, x: &Tensor) -> Tensor {
        let recorded = x.requires_grad() || self.weights().any(|w| w.requires_grad());
        if !recorded {
            let mut tape = LipsTape::default();
            return self.forward_taped(x, &mut tape).shallow_clone();
        }
        let a = self.act_dim;
        let x = if x.requires_grad() { x.shallow_clone() } else { x.detach().set_requires_grad(true) };
        let f = self.f.forward(&x);
        let rows: Vec<Tensor> = (0..a).map(|i| Tensor::run_backward(&[f.narrow(1, i, 1).sum(Kind::Float)], &[&x], true, true).remove(0)).collect();
        let n = Tensor::stack(&rows, 1).square().sum_dim_intlist([1i64, 2].as_slice(), false, Kind::Float).sqrt().unsqueeze(1);
        let k = self.k.forward(&self.k_input(&x)).softplus();
        let v = &k * f.narrow(1, 0, a) / (n + f64::from(self.eps));
        let mean = match self.squash {
            MeanSquash::Paper => v,
            MeanSquash::Asap => super::autograd::tanh(&v),
        };
        Tensor::cat(&[mean, f.narrow(1, a, a), k], 1)
    }

    /// The forward pass of a gradient step, kept in `tape` for
    /// [`LipsNet::backward`]; returns `[μ, raw log σ, K]`, `[B, 2|A| + 1]`.
    pub fn forward_taped<'t>(&self, x: &Tensor, tape: &'t mut LipsTape) -> Taped<'t> {
        let a = self.act_dim;
        let f = self.f.forward_taped(x, &mut tape.f).copy();
        let jacobian = self.f.input_jacobian(&tape.f, a);
        let z = self.k.forward_taped(&self.k_input(x), &mut tape.k).copy();
        let f_out = f.narrow(1, 0, a).contiguous();
        let out = if kernels::applies(&f_out) {
            let (batch, a) = (x.size()[0] as usize, a as usize);
            let (fv, zv, nv) = (kernels::values(&f_out), kernels::values(&z), kernels::values(&jacobian.norms));
            let raw = f.narrow(1, a as i64, a as i64).contiguous();
            let raw = kernels::values(&raw);
            let mut out = Vec::with_capacity(batch * (2 * a + 1));
            for b in 0..batch {
                let k = softplus(zv[b]);
                let r = 1.0 / (nv[b] + self.eps);
                out.extend(fv[b * a..][..a].iter().map(|&f| self.squashed(k * f * r)));
                out.extend_from_slice(&raw[b * a..][..a]);
                out.push(k);
            }
            kernels::from_values(&out, batch, 2 * a + 1)
        } else {
            let k = z.softplus();
            let v = &k * &f_out / (&jacobian.norms + f64::from(self.eps));
            let mean = match self.squash {
                MeanSquash::Paper => v,
                MeanSquash::Asap => super::autograd::tanh(&v),
            };
            Tensor::cat(&[mean, f.narrow(1, a, a), k], 1)
        };
        tape.jacobian = Some(jacobian);
        (tape.f_out, tape.z, tape.out) = (f_out, z, out);
        Taped::new(tape.out.shallow_clone())
    }

    /// `v`, or `tanh(v)` ([`MeanSquash`]).
    fn squashed(&self, v: f32) -> f32 {
        match self.squash {
            MeanSquash::Paper => v,
            MeanSquash::Asap => kernels::tanh(v),
        }
    }

    /// Backpropagates `grad_output = ∂L/∂[μ, raw log σ, K]` through the pass
    /// on `tape` into the weights' slots in `grads`, written as `write` says.
    pub fn backward(&self, tape: &mut LipsTape, grad_output: &Tensor, grads: &FlatParams, write: GradWrite) {
        let a = self.act_dim;
        let jacobian = tape.jacobian.take().expect("a taped pass before its backward pass");
        let grad_output = grad_output.contiguous();
        let (grad_f, grad_n, grad_z) = if kernels::applies(&grad_output) {
            let (batch, a) = (grad_output.size()[0] as usize, a as usize);
            let (g, out) = (kernels::values(&grad_output), kernels::values(&tape.out));
            let (fv, zv, nv) = (kernels::values(&tape.f_out), kernels::values(&tape.z), kernels::values(&jacobian.norms));
            let width = 2 * a + 1;
            let (mut grad_f, mut grad_n, mut grad_z) = (Vec::with_capacity(batch * 2 * a), Vec::with_capacity(batch), Vec::with_capacity(batch));
            for b in 0..batch {
                let (g, out, f) = (&g[b * width..][..width], &out[b * width..][..width], &fv[b * a..][..a]);
                let (k, r) = (out[2 * a], 1.0 / (nv[b] + self.eps));
                let (mut dk, mut dn) = (g[2 * a], 0.0f32);
                for i in 0..a {
                    let dv = match self.squash {
                        MeanSquash::Paper => g[i],
                        MeanSquash::Asap => g[i] * (1.0 - out[i] * out[i]),
                    };
                    let v = k * f[i] * r;
                    grad_f.push(dv * k * r);
                    dk += dv * f[i] * r;
                    dn -= dv * v * r;
                }
                grad_f.extend_from_slice(&g[a..2 * a]);
                grad_n.push(dn);
                grad_z.push(dk * softplus_slope(zv[b]));
            }
            (kernels::from_values(&grad_f, batch, 2 * a), kernels::from_values(&grad_n, batch, 1), kernels::from_values(&grad_z, batch, 1))
        } else {
            let (grad_mean, grad_raw, grad_k) = (grad_output.narrow(1, 0, a), grad_output.narrow(1, a, a), grad_output.narrow(1, 2 * a, 1));
            let mean = tape.out.narrow(1, 0, a);
            let k = tape.out.narrow(1, 2 * a, 1);
            let dv = match self.squash {
                MeanSquash::Paper => grad_mean.shallow_clone(),
                MeanSquash::Asap => &grad_mean * (mean.square() * -1.0 + 1.0),
            };
            let r = (&jacobian.norms + f64::from(self.eps)).reciprocal();
            let v = &k * &tape.f_out * &r;
            let grad_f = Tensor::cat(&[&dv * &k * &r, grad_raw], 1);
            let dk = (&dv * &tape.f_out * &r).sum_dim_intlist(1, true, Kind::Float) + grad_k;
            let dn = -(&dv * v * &r).sum_dim_intlist(1, true, Kind::Float);
            let slope = tape.z.sigmoid().where_self(&tape.z.le(f64::from(SOFTPLUS_THRESHOLD)), &tape.z.ones_like());
            (grad_f, dn, dk * slope)
        };
        self.f.backward(&mut tape.f, &grad_f, Some((grads, write)), None);
        self.f.input_jacobian_backward(&jacobian, &grad_n, grads);
        self.k.backward(&mut tape.k, &grad_z, Some((grads, write)), None);
    }
}

/// `softplus z = ln(1 + eᶻ)`, `z` above PyTorch's threshold as it is.
fn softplus(z: f32) -> f32 {
    if z > SOFTPLUS_THRESHOLD { z } else { kernels::ln(1.0 + kernels::exp(z)) }
}

/// `∂softplus/∂z = eᶻ/(1 + eᶻ)`, 1 above the threshold.
fn softplus_slope(z: f32) -> f32 {
    if z > SOFTPLUS_THRESHOLD {
        1.0
    } else {
        let e = kernels::exp(z);
        e / (1.0 + e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nn::{load_flat, run_rng};
    use tch::Device;

    fn flat(t: &Tensor) -> Vec<f32> {
        Vec::<f32>::try_from(t.flatten(0, -1)).unwrap()
    }

    fn assert_close(got: &[f32], want: &[f32], tol: f32) {
        assert_eq!(got.len(), want.len());
        let scale = want.iter().fold(1.0f32, |m, w| m.max(w.abs()));
        for (i, (g, w)) in got.iter().zip(want).enumerate() {
            assert!((g - w).abs() <= tol * scale, "[{i}] {g} vs {w} (scale {scale})");
        }
    }

    fn shape(global: bool, squash: MeanSquash) -> LipsNetShape {
        LipsNetShape { k_hidden: vec![5], global, k_init: 1.5, eps: 1e-4, squash }
    }

    /// A one-layer `f` by hand: `f(s) = W·s + b` has `J_f = W` everywhere,
    /// so `v = K·f/(‖W‖_F + ε)`; with LipsNet-G, `K = softplus(k_init)`.
    #[test]
    fn a_linear_f_is_divided_by_the_frobenius_norm_of_its_weights() {
        let vs = nn::VarStore::new(Device::Cpu);
        let net = LipsNet::new(&vs.root(), 2, &[], 1, &shape(true, MeanSquash::Paper), &mut run_rng(0, 0));
        let vars = vs.variables();
        tch::no_grad(|| {
            vars["f.l0.weight"].shallow_clone().copy_(&Tensor::from_slice(&[3.0f32, 4.0, 0.5, -0.5]).reshape([2, 2]));
            vars["f.l0.bias"].shallow_clone().copy_(&Tensor::from_slice(&[1.0f32, 0.25]));
        });
        let x = Tensor::from_slice(&[1.0f32, 2.0, -1.0, 0.5]).reshape([2, 2]);
        for tensor_ops in [false, true] {
            let run = || flat(&net.forward(&x));
            let out = if tensor_ops { crate::nn::with_tensor_ops(run) } else { run() };
            // ‖J_f‖ = ‖(3, 4)‖ = 5; K = ln(1 + e^1.5) = 1.701413; raw log σ = 0.5·s₀ − 0.5·s₁ + 0.25.
            let k = (1.0f64 + 1.5f64.exp()).ln() as f32;
            let want = [k * (3.0 + 8.0 + 1.0) / 5.0001, 0.5 - 1.0 + 0.25, k, k * (-3.0 + 2.0 + 1.0) / 5.0001, -0.5 - 0.25 + 0.25, k];
            assert_close(&out, &want, 1e-6);
        }
    }

    /// The hand-written backward pass of `[μ, raw log σ, K]` (both squashes,
    /// LipsNet-L and -G) against autograd's double backward through the plain
    /// forward pass, on the CPU kernels and on the tensor ops; the CPU's
    /// output against the tensor ops'.
    #[test]
    fn its_gradient_matches_autograd_through_the_jacobian() {
        for (global, squash) in [(false, MeanSquash::Paper), (false, MeanSquash::Asap), (true, MeanSquash::Paper)] {
            let mut vs = nn::VarStore::new(Device::Cpu);
            let net = LipsNet::new(&vs.root(), 3, &[7, 6], 2, &shape(global, squash), &mut run_rng(3, 0));
            let mut rng = run_rng(3, 1);
            let x = standard_normal(&[6, 3], &mut rng, Device::Cpu);
            let g = standard_normal(&[6, 5], &mut rng, Device::Cpu);
            let params = FlatParams::adopt(&mut vs);
            let ref_vs = nn::VarStore::new(Device::Cpu);
            let reference = LipsNet::new(&ref_vs.root(), 3, &[7, 6], 2, &shape(global, squash), &mut run_rng(3, 0));
            let leaves = load_flat(&ref_vs, &params.values);
            let (want_out, want) = crate::nn::with_tensor_ops(|| {
                let out = reference.forward(&x);
                let grads = Tensor::run_backward(&[(&out * &g).sum(Kind::Float)], &leaves, false, true);
                (flat(&out), grads.iter().flat_map(flat).collect::<Vec<f32>>())
            });
            for tensor_ops in [false, true] {
                let run = || {
                    let mut tape = LipsTape::default();
                    let out = flat(&net.forward_taped(&x, &mut tape));
                    net.backward(&mut tape, &g, &params, GradWrite::Overwrite);
                    (out, flat(&params.grads))
                };
                let (out, grads) = if tensor_ops { crate::nn::with_tensor_ops(run) } else { run() };
                assert_close(&out, &want_out, 1e-5);
                assert_close(&grads, &want, 1e-4);
            }
        }
    }

    #[test]
    fn k_starts_near_softplus_of_k_init_and_the_asap_mean_is_the_paper_mean_squashed() {
        let vs = nn::VarStore::new(Device::Cpu);
        let big = LipsNetShape { k_hidden: vec![32], global: false, k_init: 50.0, eps: 1e-4, squash: MeanSquash::Paper };
        let x = standard_normal(&[64, 4], &mut run_rng(1, 1), Device::Cpu);
        let paper = LipsNet::new(&vs.root(), 4, &[16, 16], 2, &big, &mut run_rng(1, 0)).forward(&x);
        let k = flat(&paper.narrow(1, 4, 1));
        assert!(k.iter().all(|k| (k - 50.0).abs() < 6.0), "{k:?}");
        // With K ≈ 50 the paper's mean leaves ±1 easily; the same weights under ASAP's form give its tanh.
        let mean = flat(&paper.narrow(1, 0, 2));
        assert!(mean.iter().any(|m| m.abs() > 1.0));
        let asap = LipsNet::new(&vs.root(), 4, &[16, 16], 2, &LipsNetShape { squash: MeanSquash::Asap, ..big }, &mut run_rng(1, 0)).forward(&x);
        let want: Vec<f32> = mean.iter().map(|m| m.tanh()).collect();
        assert_close(&flat(&asap.narrow(1, 0, 2)), &want, 1e-6);
    }
}
