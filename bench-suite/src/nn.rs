//! Network pieces shared by every algorithm: an MLP, target-network updates,
//! and the run's random number generator.
//!
//! **Invariant:** nothing here draws from libtorch's process-wide generator.
//! Weights are initialised from the run's own [`RunRng`], so runs sharing a
//! process (threads of a sweep, tests) stay bit-for-bit deterministic.
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use tch::{Device, Kind, Tensor, nn};

use crate::kernels::{self, Mat};

/// The per-run random number generator (PCG-64, seeded from the run's seed).
pub type RunRng = Pcg64;

/// A fresh generator for `seed`, optionally split by `stream` so that the
/// environment, exploration and learner draw independent sequences.
pub fn run_rng(seed: u64, stream: u64) -> RunRng {
    Pcg64::seed_from_u64(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ stream)
}

/// Makes the calling thread run its tensor and BLAS work on one thread.
///
/// Call it first in every thread that touches tensors (sweep workers, actor
/// threads, benchmarks). libtorch's `set_num_threads` is process-wide only
/// in name: it sets OpenMP's thread count (a per-thread setting) and MKL's
/// thread-local count for the calling thread. A thread that never calls it
/// runs MKL's `sgemm_` — which [`kernels::gemm`] calls directly, bypassing
/// ATen's lazy per-thread set-up — on as many threads as `OMP_NUM_THREADS`
/// or the core count say, and a GEMM summed in another split gives other
/// bits. One thread per run makes results independent of the machine and
/// lets `--jobs N` use N cores.
pub fn use_one_compute_thread() {
    tch::set_num_threads(1);
}

/// A fully connected network `in → hidden… → out`, ReLU between layers.
#[derive(Debug)]
pub struct Mlp {
    layers: Vec<nn::Linear>,
}

impl Mlp {
    /// Builds the layers under `path`, initialised like PyTorch's
    /// `nn.Linear` (`U(−1/√fan_in, 1/√fan_in)` for weights and biases), but
    /// from `rng`.
    pub fn new(path: &nn::Path<'_>, input: i64, hidden: &[i64], output: i64, rng: &mut RunRng) -> Self {
        let mut sizes = vec![input];
        sizes.extend_from_slice(hidden);
        sizes.push(output);
        let layers = sizes
            .windows(2)
            .enumerate()
            .map(|(i, w)| {
                let cfg = nn::LinearConfig { ws_init: nn::Init::Const(0.0), bs_init: Some(nn::Init::Const(0.0)), bias: true };
                let lin = nn::linear(path / format!("l{i}"), w[0], w[1], cfg);
                let bound = 1.0 / (w[0] as f64).sqrt();
                tch::no_grad(|| {
                    let mut ws = lin.ws.shallow_clone();
                    ws.copy_(&uniform(&[w[1], w[0]], bound, rng));
                    if let Some(bs) = &lin.bs {
                        let mut bs = bs.shallow_clone();
                        bs.copy_(&uniform(&[w[1]], bound, rng));
                    }
                });
                lin
            })
            .collect();
        Self { layers }
    }

    /// The forward pass, allocating its outputs (acting, tests).
    pub fn forward(&self, x: &Tensor) -> Tensor {
        let last = self.layers.len() - 1;
        let mut h = x.shallow_clone();
        for (i, l) in self.layers.iter().enumerate() {
            h = h.apply(l);
            if i < last {
                h = h.relu();
            }
        }
        h
    }

    /// The forward pass of a gradient step: `h_i = relu(h_{i−1}·W_iᵀ + b_i)`,
    /// the last layer linear, every `h_i` kept in `tape` for [`Mlp::backward`].
    ///
    /// The returned output lives in `tape`'s buffer: it is valid until the
    /// next pass recorded on the same tape.
    pub fn forward_taped(&self, x: &Tensor, tape: &mut Tape) -> Tensor {
        let last = self.layers.len() - 1;
        let batch = x.size()[0];
        let raw = kernels::applies(x);
        tape.input = if raw { kernels::with_contiguous_rows(x) } else { x.shallow_clone() };
        tape.outputs.resize_with(self.layers.len(), Tensor::new);
        // On the CPU a scalar head (a critic's) is folded into the ReLU pass
        // over the layer before it, which it would otherwise read again.
        let head = &self.layers[last];
        let fold_head = raw && last > 0 && head.ws.size()[0] == 1;
        for (i, l) in self.layers.iter().enumerate() {
            let out = reuse(&mut tape.outputs[i], [batch, l.ws.size()[0]], x);
            let input = if i == 0 { &tape.input } else { &tape.outputs[i - 1] };
            let bias = l.bs.as_ref().expect("Mlp layers have biases");
            if raw {
                if fold_head && i == last {
                    continue; // written with the layer before it
                }
                kernels::gemm(1.0, Mat::of(input), false, Mat::of(&l.ws), true, 0.0, Mat::of(&out));
                if fold_head && i + 1 == last {
                    let q = reuse(&mut tape.outputs[last], [batch, 1], x);
                    kernels::add_bias_relu_then_head(Mat::of(&out), bias, &head.ws, head.bs.as_ref().expect("Mlp layers have biases"), Mat::of(&q));
                } else {
                    kernels::add_bias(Mat::of(&out), bias, i < last);
                }
                continue;
            }
            let _ = bias.addmm_out(&out, input, &l.ws.tr());
            if i < last {
                let mut out = out.shallow_clone();
                let _ = out.relu_();
            }
        }
        tape.outputs[last].shallow_clone()
    }

    /// Backpropagates `grad_output = ∂L/∂output` through the pass on `tape`:
    /// `∂L/∂W_i = δ_iᵀ·h_{i−1}`, `∂L/∂b_i = Σ_batch δ_i`,
    /// `δ_{i−1} = (δ_i·W_i) ⊙ [h_{i−1} > 0]`.
    ///
    /// Weight gradients go to their slots in `grads` (overwriting, or added
    /// to what is there with [`GradWrite::Accumulate`]); `None` skips them,
    /// as when an actor's loss goes through a critic it does not train.
    /// With `input_grad` `Some(c)`, returns `∂L/∂input` for the input
    /// columns from `c` on (a critic's actor step wants the action's only).
    pub fn backward(&self, tape: &mut Tape, grad_output: &Tensor, grads: Option<(&FlatParams, GradWrite)>, input_grad: Option<usize>) -> Option<Tensor> {
        let n = self.layers.len();
        tape.deltas.resize_with(n, Tensor::new);
        let raw = kernels::applies(grad_output);
        let mut delta = if raw { kernels::with_contiguous_rows(grad_output) } else { grad_output.shallow_clone() };
        // On the CPU a hidden layer's bias gradient is summed while the layer
        // above writes its δ, and this layer's bias slot then has it already.
        let bias_slot = |i: usize| {
            grads.map(|(flat, write)| {
                let bias = self.layers[i].bs.as_ref().expect("Mlp layers have biases");
                (Mat::slot(&flat.grads, flat.offset_of(bias), 1, bias.numel()), write == GradWrite::Accumulate)
            })
        };
        let mut bias_summed = false;
        for i in (0..n).rev() {
            let l = &self.layers[i];
            let bias = l.bs.as_ref().expect("Mlp layers have biases");
            let input = if i == 0 { &tape.input } else { &tape.outputs[i - 1] };
            if let Some((flat, write)) = grads {
                if raw {
                    let accumulate = write == GradWrite::Accumulate;
                    let (rows, cols) = (l.ws.size()[0] as usize, l.ws.size()[1] as usize);
                    let gw = Mat::slot(&flat.grads, flat.offset_of(&l.ws), rows, cols);
                    kernels::gemm(1.0, Mat::of(&delta), true, Mat::of(input), false, if accumulate { 1.0 } else { 0.0 }, gw);
                    if !bias_summed {
                        let (gb, accumulate) = bias_slot(i).expect("grads requested");
                        kernels::column_sums(Mat::of(&delta), gb, accumulate);
                    }
                } else {
                    let (gw, gb) = (flat.grad_of(&l.ws), flat.grad_of(bias));
                    match write {
                        GradWrite::Overwrite => {
                            let _ = delta.tr().mm_out(&gw, input);
                            let _ = delta.sum_intlist_out(&gb, 0, false, Kind::Float);
                        }
                        GradWrite::Accumulate => {
                            let (mut gw, mut gb) = (gw, gb);
                            let _ = gw.addmm_(&delta.tr(), input);
                            let _ = gb.g_add_(&delta.sum_dim_intlist(0, false, Kind::Float));
                        }
                    }
                }
            }
            if i == 0 && input_grad.is_none() {
                return None;
            }
            let from = if i == 0 { input_grad.unwrap_or(0) } else { 0 };
            let prev = reuse(&mut tape.deltas[i], [delta.size()[0], l.ws.size()[1] - from as i64], &delta);
            if raw {
                bias_summed = i > 0 && grads.is_some();
                let sums = if bias_summed { bias_slot(i - 1) } else { None };
                self.backpropagate_layer_raw(tape, i, Mat::of(&delta), Mat::of(&prev), from, None, sums);
            } else {
                self.backpropagate_layer(tape, i, &delta, &prev, from, None);
            }
            delta = prev;
        }
        Some(delta)
    }

    /// `∂L/∂input` of the samples `rows` of the pass on `tape`, from their
    /// `grad_output` (`[rows, out]`), for the input columns from `from` on,
    /// without weight gradients: the other rows' gradients are zero and cost
    /// nothing.
    pub fn backward_rows(&self, tape: &mut Tape, rows: &[i64], grad_output: &Tensor, from: usize) -> Tensor {
        let (n, batch) = (rows.len() as i64, tape.input.size()[0]);
        tape.deltas.resize_with(self.layers.len(), Tensor::new);
        tape.gathered.resize_with(self.layers.len(), Tensor::new);
        let raw = kernels::applies(grad_output);
        let index = (!raw).then(|| Tensor::from_slice(rows).to_device(grad_output.device()));
        let mut delta = if raw { kernels::with_contiguous_rows(grad_output) } else { grad_output.shallow_clone() };
        let mut delta_mat = raw.then(|| Mat::of(&delta));
        for i in (0..self.layers.len()).rev() {
            let from = if i == 0 { from } else { 0 };
            // The first `n` rows of batch-sized buffers, kept warm like the tape's outputs.
            let buffer = reuse(&mut tape.deltas[i], [batch, self.layers[i].ws.size()[1] - from as i64], grad_output);
            if let Some(d) = delta_mat {
                // CPU: views, no tensor until the result.
                let prev = Mat::of(&buffer).top(n as usize);
                self.backpropagate_layer_raw(tape, i, d, prev, from, Some(rows), None);
                delta_mat = Some(prev);
                if i == 0 {
                    return buffer.narrow(0, 0, n);
                }
                continue;
            }
            let prev = buffer.narrow(0, 0, n);
            self.backpropagate_layer(tape, i, &delta, &prev, from, Some((rows, index.as_ref())));
            delta = prev;
        }
        delta
    }

    /// `prev ← (δ·W_i[:, from..]) ⊙ [h_{i−1} > 0]` (no mask at the input),
    /// where `δ`'s row `r` is the pass's row `rows[r]` when `rows` is given
    /// (with the index as a tensor on the libtorch path).
    fn backpropagate_layer(&self, tape: &mut Tape, i: usize, delta: &Tensor, prev: &Tensor, from: usize, rows: Option<(&[i64], Option<&Tensor>)>) {
        let w = &self.layers[i].ws;
        if kernels::applies(delta) {
            return self.backpropagate_layer_raw(tape, i, Mat::of(delta), Mat::of(prev), from, rows.map(|r| r.0), None);
        }
        let w = if from > 0 { w.narrow(1, from as i64, w.size()[1] - from as i64) } else { w.shallow_clone() };
        let _ = delta.mm_out(prev, &w);
        if i > 0 {
            let h = match rows {
                None => tape.outputs[i - 1].shallow_clone(),
                Some((_, index)) => {
                    let h = reuse(&mut tape.gathered[i], [tape.input.size()[0], w.size()[1]], delta).narrow(0, 0, prev.size()[0]);
                    let _ = tape.outputs[i - 1].index_select_out(&h, 0, index.expect("the libtorch path's index"));
                    h
                }
            };
            let _ = h.threshold_backward_grad_input(prev, prev, 0.0);
        }
    }

    /// [`Mlp::backpropagate_layer`] on CPU memory, with the result's column
    /// sums (layer `i − 1`'s bias gradient) written to `column_sums` when given.
    #[allow(clippy::too_many_arguments)]
    fn backpropagate_layer_raw(&self, tape: &Tape, i: usize, delta: Mat, prev: Mat, from: usize, rows: Option<&[i64]>, column_sums: Option<(Mat, bool)>) {
        let w = Mat::of(&self.layers[i].ws);
        let w = w.columns(from, w.cols - from);
        if i == 0 {
            kernels::gemm(1.0, delta, false, w, false, 0.0, prev);
        } else {
            // A rank-one δ·W (a scalar head) is written straight into the masked result.
            kernels::backprop_relu(delta, w, Mat::of(&tape.outputs[i - 1]), rows, prev, column_sums);
        }
    }
}

/// How [`Mlp::backward`] writes weight gradients.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GradWrite {
    /// Replace the gradient slots (the first pass of a step).
    Overwrite,
    /// Add to them (a second loss term through the same network).
    Accumulate,
}

/// What a forward pass keeps for its backward pass. Its buffers are reused
/// from one gradient step to the next: writing into warm memory rather than
/// freshly allocated 256×256 outputs is what makes a ReLU cost what its
/// arithmetic costs.
#[derive(Debug)]
pub struct Tape {
    input: Tensor,
    outputs: Vec<Tensor>,
    deltas: Vec<Tensor>,
    gathered: Vec<Tensor>,
}

impl Default for Tape {
    fn default() -> Self {
        Self { input: Tensor::new(), outputs: Vec::new(), deltas: Vec::new(), gathered: Vec::new() }
    }
}

/// `slot`, if it already has `shape`; otherwise a new buffer like `like`.
fn reuse(slot: &mut Tensor, shape: [i64; 2], like: &Tensor) -> Tensor {
    if !slot.defined() || slot.size() != shape || slot.device() != like.device() {
        *slot = Tensor::empty(shape, (Kind::Float, like.device()));
    }
    slot.shallow_clone()
}

/// A network's output cut loose from it, as a leaf autograd differentiates
/// the loss to: the small tensor maths after a network (squashing, losses)
/// runs through autograd, the network's own passes through [`Mlp::backward`].
pub fn leaf(t: &Tensor) -> Tensor {
    t.detach().set_requires_grad(true)
}

/// `∂loss/∂input` of a scalar `loss`, through autograd (typically to a
/// [`leaf`]).
pub fn grad(loss: &Tensor, input: &Tensor) -> Tensor {
    Tensor::run_backward(&[loss], &[input], false, false).remove(0)
}

/// `∂output/∂input` applied to `grad_output` (a vector-Jacobian product
/// through autograd).
pub fn vjp(output: &Tensor, grad_output: &Tensor, input: &Tensor) -> Tensor {
    grad(&(output * grad_output.detach()).sum(Kind::Float), input)
}

/// The variables of a [`nn::VarStore`] moved into one flat buffer, with a
/// gradient buffer of the same layout, so that an optimiser step or a target
/// update is one pass over memory instead of one per tensor.
///
/// Every variable keeps its tensor (layers hold them) but now shares the
/// flat buffer's storage; the variables are frozen, since gradients come
/// from [`Mlp::backward`], not autograd.
#[derive(Debug)]
pub struct FlatParams {
    /// All values, in the variables' name order.
    pub values: Tensor,
    /// All gradients, same layout.
    pub grads: Tensor,
}

impl FlatParams {
    /// Moves `vs`'s variables into one buffer.
    pub fn adopt(vs: &mut nn::VarStore) -> Self {
        let mut vars: Vec<(String, Tensor)> = vs.variables().into_iter().collect();
        vars.sort_by(|a, b| a.0.cmp(&b.0));
        let total: i64 = vars.iter().map(|(_, t)| t.numel() as i64).sum();
        let values = Tensor::zeros([total], (Kind::Float, vs.device()));
        tch::no_grad(|| {
            let mut offset = 0;
            for (_, t) in &mut vars {
                let n = t.numel() as i64;
                let view = values.narrow(0, offset, n).view(t.size().as_slice());
                view.shallow_clone().copy_(t);
                t.set_data(&view);
                offset += n;
            }
        });
        vs.freeze();
        let grads = values.zeros_like();
        Self { values, grads }
    }

    /// Where `param`, one of the adopted variables, starts in the flat
    /// buffers, in floats.
    pub fn offset_of(&self, param: &Tensor) -> usize {
        let offset = (param.data_ptr() as usize - self.values.data_ptr() as usize) / std::mem::size_of::<f32>();
        assert!(offset + param.numel() <= self.values.numel(), "not one of the adopted variables");
        offset
    }

    /// The gradient slot of `param`, one of the adopted variables.
    pub fn grad_of(&self, param: &Tensor) -> Tensor {
        self.grads.narrow(0, self.offset_of(param) as i64, param.numel() as i64).view(param.size().as_slice())
    }
}

/// Adam (Kingma & Ba 2015) as PyTorch writes it, on a [`FlatParams`]:
/// `m ← β₁m + (1−β₁)g`, `v ← β₂v + (1−β₂)g²`,
/// `θ ← θ − lr/(1−β₁ᵗ) · m / (√v/√(1−β₂ᵗ) + ε)`, with optional L2 weight
/// decay `g ← g + wd·θ`.
#[derive(Debug)]
pub struct Adam {
    lr: f64,
    beta1: f64,
    beta2: f64,
    eps: f64,
    weight_decay: f64,
    m: Tensor,
    v: Tensor,
    t: i32,
}

impl Adam {
    /// Adam with PyTorch's defaults (β = (0.9, 0.999), ε = 1e-8) for `params`.
    pub fn new(params: &FlatParams, lr: f64) -> Self {
        Self { lr, beta1: 0.9, beta2: 0.999, eps: 1e-8, weight_decay: 0.0, m: params.values.zeros_like(), v: params.values.zeros_like(), t: 0 }
    }

    /// With L2 weight decay `wd` (PyTorch's `weight_decay`).
    pub fn with_weight_decay(mut self, wd: f64) -> Self {
        self.weight_decay = wd;
        self
    }

    /// One step from the gradients in `params.grads`.
    pub fn step(&mut self, params: &mut FlatParams) {
        self.step_tracking(params, None);
    }

    /// One step, then `target ← τ·θ + (1 − τ)·target` (Polyak averaging)
    /// in the same pass over memory: [`WithTarget::step_and_soft_update`].
    pub fn step_and_track(&mut self, params: &mut FlatParams, target: &mut FlatParams, tau: f64) {
        self.step_tracking(params, Some((target, tau)));
    }

    fn step_tracking(&mut self, params: &mut FlatParams, target: Option<(&mut FlatParams, f64)>) {
        self.t += 1;
        let bc1 = 1.0 - self.beta1.powi(self.t);
        let bc2_sqrt = (1.0 - self.beta2.powi(self.t)).sqrt();
        let step_size = self.lr / bc1;
        tch::no_grad(|| {
            if self.weight_decay != 0.0 {
                let _ = params.grads.g_add_(&(&params.values * self.weight_decay));
            }
            if params.values.device() == Device::Cpu {
                return self.step_cpu(params, step_size, bc2_sqrt, target);
            }
            let _ = self.m.lerp_(&params.grads, 1.0 - self.beta1);
            let _ = self.v.g_mul_scalar_(self.beta2).addcmul_(&(&params.grads * (1.0 - self.beta2)), &params.grads);
            let denom = self.v.sqrt() / bc2_sqrt + self.eps;
            let _ = params.values.addcdiv_(&(&self.m * -step_size), &denom);
            if let Some((target, tau)) = target {
                let _ = target.values.lerp_(&params.values, tau);
            }
        });
    }

    /// The same update in one pass over the four buffers (five with a
    /// target): a CPU's Adam is bound by memory traffic, and libtorch's takes
    /// six passes.
    fn step_cpu(&mut self, params: &mut FlatParams, step_size: f64, bc2_sqrt: f64, target: Option<(&mut FlatParams, f64)>) {
        let n = params.values.numel();
        let mut buffers = vec![&params.values, &params.grads, &self.m, &self.v];
        buffers.extend(target.as_ref().map(|t| &t.0.values));
        assert!(buffers.iter().all(|t| t.kind() == Kind::Float && t.device() == Device::Cpu && t.is_contiguous() && t.numel() == n));
        // SAFETY: the buffers are distinct contiguous f32 CPU buffers of `n`
        // elements that this optimiser, `params` and `target` own; nothing
        // else reads or writes them during the loop.
        let slice = |t: &Tensor| unsafe { std::slice::from_raw_parts_mut(t.data_ptr() as *mut f32, n) };
        let (p, g, m, v) = (slice(&params.values), &*slice(&params.grads), slice(&self.m), slice(&self.v));
        let target = target.map(|(t, tau)| (slice(&t.values), tau as f32));
        let k = AdamConstants {
            b1: self.beta1 as f32,
            b2: self.beta2 as f32,
            step_size: step_size as f32,
            inv_bc2_sqrt: (1.0 / bc2_sqrt) as f32,
            eps: self.eps as f32,
        };
        // The loop is bound by its square roots and divisions: built for the
        // baseline x86-64 it runs them 4 wide, with AVX-512 16 wide.
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU has AVX-512F, checked just above.
            return unsafe { adam_loop_avx512(p, g, m, v, k, target) };
        }
        adam_loop(p, g, m, v, k, target);
    }
}

#[derive(Clone, Copy)]
struct AdamConstants {
    b1: f32,
    b2: f32,
    step_size: f32,
    inv_bc2_sqrt: f32,
    eps: f32,
}

#[inline(always)]
fn adam_element(p: &mut f32, g: f32, m: &mut f32, v: &mut f32, k: AdamConstants) {
    *m = k.b1 * *m + (1.0 - k.b1) * g;
    *v = k.b2 * *v + (1.0 - k.b2) * g * g;
    *p -= k.step_size * *m / (v.sqrt() * k.inv_bc2_sqrt + k.eps);
}

#[inline(always)]
fn adam_loop(p: &mut [f32], g: &[f32], m: &mut [f32], v: &mut [f32], k: AdamConstants, target: Option<(&mut [f32], f32)>) {
    let params = p.iter_mut().zip(g).zip(m.iter_mut()).zip(v.iter_mut());
    match target {
        None => params.for_each(|(((p, &g), m), v)| adam_element(p, g, m, v, k)),
        // libtorch's lerp for τ < 0.5: t + τ(θ − t).
        Some((target, tau)) => params.zip(target.iter_mut()).for_each(|((((p, &g), m), v), t)| {
            adam_element(p, g, m, v, k);
            *t += tau * (*p - *t);
        }),
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn adam_loop_avx512(p: &mut [f32], g: &[f32], m: &mut [f32], v: &mut [f32], k: AdamConstants, target: Option<(&mut [f32], f32)>) {
    adam_loop(p, g, m, v, k, target);
}

fn uniform(shape: &[i64], bound: f64, rng: &mut RunRng) -> Tensor {
    let n: i64 = shape.iter().product();
    let v: Vec<f32> = (0..n).map(|_| rng.random_range(-bound..bound) as f32).collect();
    Tensor::from_slice(&v).reshape(shape)
}

/// Copies a flat buffer in [`FlatParams`]'s layout (the variables in name
/// order) into `vs`'s variables, and returns them in that order: a network
/// of plain, trainable variables with the values of an adopted one, for
/// holding hand-written gradients to autograd.
#[cfg(test)]
pub(crate) fn load_flat(vs: &nn::VarStore, values: &Tensor) -> Vec<Tensor> {
    let mut vars: Vec<(String, Tensor)> = vs.variables().into_iter().collect();
    vars.sort_by(|a, b| a.0.cmp(&b.0));
    let mut offset = 0;
    tch::no_grad(|| {
        for (_, v) in &vars {
            let n = v.numel() as i64;
            v.shallow_clone().copy_(&values.narrow(0, offset, n).view(v.size().as_slice()));
            offset += n;
        }
    });
    vars.into_iter().map(|(_, v)| v).collect()
}

/// Scales `grads` (a flat gradient buffer) in place so that its Euclidean
/// norm is at most `max` (TensorFlow's `clip_by_global_norm` over one network).
pub fn clip_grad_norm(grads: &Tensor, max: f64) {
    let norm = f64::try_from(grads.norm()).unwrap_or(f64::NAN);
    if norm > max {
        tch::no_grad(|| {
            let _ = grads.shallow_clone().g_mul_scalar_(max / norm);
        });
    }
}

/// Standard-normal noise of `shape` from the run's RNG.
pub fn standard_normal(shape: &[i64], rng: &mut RunRng, device: Device) -> Tensor {
    let n: i64 = shape.iter().product();
    let v: Vec<f32> = (0..n).map(|_| rng.sample::<f32, _>(rand_distr::StandardNormal)).collect();
    Tensor::from_slice(&v).reshape(shape).to_device(device)
}

/// A tensor of one observation, `[1, dim]`.
pub fn obs_tensor(obs: &[f64], device: Device) -> Tensor {
    let v: Vec<f32> = obs.iter().map(|&x| x as f32).collect();
    Tensor::from_slice(&v).reshape([1, obs.len() as i64]).to_device(device)
}

/// The first row of a `[1, dim]` tensor as `f64`s.
pub fn first_row(t: &Tensor) -> Vec<f64> {
    Vec::<f64>::try_from(t.to_kind(Kind::Double).flatten(0, -1)).expect("a float tensor")
}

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
    /// Builds the actor under `path`.
    pub fn new(path: &nn::Path<'_>, obs_dim: i64, hidden: &[i64], bounds: ActionScale, rng: &mut RunRng) -> Self {
        Self { net: Mlp::new(path, obs_dim, hidden, bounds.dim(), rng), bounds }
    }

    /// The action in environment units.
    pub fn forward(&self, obs: &Tensor) -> Tensor {
        self.head(&self.net.forward(obs))
    }

    /// The squashing head: `tanh(pre)` scaled to the bounds.
    pub fn head(&self, pre: &Tensor) -> Tensor {
        self.bounds.apply(&pre.tanh())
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
    /// Builds the critic under `path`.
    pub fn new(path: &nn::Path<'_>, obs_dim: i64, act_dim: i64, hidden: &[i64], outputs: i64, rng: &mut RunRng) -> Self {
        Self { net: Mlp::new(path, obs_dim + act_dim, hidden, outputs, rng), obs_dim }
    }

    /// `Q(s, a)`, `[B, outputs]`.
    pub fn forward(&self, obs: &Tensor, action: &Tensor) -> Tensor {
        self.net.forward(&Tensor::cat(&[obs, action], -1))
    }

    /// `Q(s, a)` recorded on `tape` for a backward pass.
    pub fn forward_taped(&self, obs: &Tensor, action: &Tensor, tape: &mut Tape) -> Tensor {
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
                let error = q - target;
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
    pub fn forward_taped(&self, obs: &Tensor, action: &Tensor, tapes: &mut [Tape; 2]) -> (Tensor, Tensor) {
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

    /// `target ← τ·online + (1 − τ)·target`, one pass over the flat buffers.
    pub fn soft_update(&mut self, tau: f64) {
        tch::no_grad(|| {
            let _ = self.target_params.values.lerp_(&self.params.values, tau);
        });
    }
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

    #[test]
    fn init_is_deterministic_and_bounded() {
        let build = |seed| {
            let vs = nn::VarStore::new(Device::Cpu);
            let mut rng = run_rng(seed, 0);
            let mlp = Mlp::new(&vs.root(), 4, &[8], 2, &mut rng);
            let x = Tensor::ones([1, 4], (Kind::Float, Device::Cpu));
            first_row(&mlp.forward(&x))
        };
        assert_eq!(build(1), build(1));
        assert_ne!(build(1), build(2));
        let vs = nn::VarStore::new(Device::Cpu);
        let _ = Mlp::new(&vs.root(), 16, &[], 3, &mut run_rng(0, 0));
        for (_, t) in vs.variables() {
            assert!(f64::try_from(t.abs().max()).unwrap() <= 0.25);
        }
    }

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

    fn grad_of_var(vs: &nn::VarStore, name: &str) -> Vec<f32> {
        Vec::<f32>::try_from(vs.variables()[name].grad().flatten(0, -1)).unwrap()
    }

    fn flat(t: &Tensor) -> Vec<f32> {
        Vec::<f32>::try_from(t.flatten(0, -1)).unwrap()
    }

    fn assert_close(got: &[f32], want: &[f32], tol: f32) {
        assert_eq!(got.len(), want.len());
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() <= tol * (1.0 + w.abs()), "got {g}, want {w}");
        }
    }

    #[test]
    fn clipping_by_global_norm_by_hand() {
        // (3, 4) has norm 5: clipped to 1 it is (0.6, 0.8); to 10 it is unchanged.
        let g = Tensor::from_slice(&[3.0f32, 4.0]);
        clip_grad_norm(&g, 10.0);
        assert_eq!(Vec::<f32>::try_from(&g).unwrap(), vec![3.0, 4.0]);
        clip_grad_norm(&g, 1.0);
        let v = Vec::<f32>::try_from(&g).unwrap();
        assert!((v[0] - 0.6).abs() < 1e-7 && (v[1] - 0.8).abs() < 1e-7, "{v:?}");
    }

    #[test]
    fn backward_matches_autograd() {
        let mut vs = nn::VarStore::new(Device::Cpu);
        let mlp = Mlp::new(&vs.root(), 3, &[5, 4], 2, &mut run_rng(7, 0));
        let mut rng = run_rng(7, 1);
        let x = standard_normal(&[6, 3], &mut rng, Device::Cpu).set_requires_grad(true);
        let grad_out = standard_normal(&[6, 2], &mut rng, Device::Cpu);
        (mlp.forward(&x) * &grad_out).sum(Kind::Float).backward();
        let names = ["l0.weight", "l0.bias", "l1.weight", "l1.bias", "l2.weight", "l2.bias"];
        let want: Vec<Vec<f32>> = names.iter().map(|n| grad_of_var(&vs, n)).collect();
        let want_dx = flat(&x.grad());

        let params = FlatParams::adopt(&mut vs);
        let mut tape = Tape::default();
        let x = x.detach();
        let _ = mlp.forward_taped(&x, &mut tape);
        let dx = mlp.backward(&mut tape, &grad_out, Some((&params, GradWrite::Overwrite)), Some(0)).unwrap();
        assert_close(&flat(&dx), &want_dx, 1e-5);
        let vars = vs.variables();
        for (n, w) in names.iter().zip(&want) {
            assert_close(&flat(&params.grad_of(&vars[*n])), w, 1e-5);
        }
        // A second pass accumulates; an Overwrite pass starts again.
        let _ = mlp.forward_taped(&x, &mut tape);
        mlp.backward(&mut tape, &grad_out, Some((&params, GradWrite::Accumulate)), None);
        let doubled: Vec<f32> = want[2].iter().map(|g| 2.0 * g).collect();
        assert_close(&flat(&params.grad_of(&vars["l1.weight"])), &doubled, 1e-5);
        let _ = mlp.forward_taped(&x, &mut tape);
        mlp.backward(&mut tape, &grad_out, Some((&params, GradWrite::Overwrite)), None);
        assert_close(&flat(&params.grad_of(&vars["l1.weight"])), &want[2], 1e-5);
    }

    #[test]
    fn cpu_kernels_match_tensor_ops() {
        // The same passes through BLAS and the loops of `kernels`, and through
        // libtorch's operators (the path CUDA takes): outputs, weight
        // gradients (overwritten, then accumulated) and input gradients,
        // whole-batch and row-subset, for a vector and a scalar head (20 wide
        // before it: the fused head's sixteen lanes and a tail).
        for outputs in [3, 1] {
            let run = || {
                let mut vs = nn::VarStore::new(Device::Cpu);
                let mlp = Mlp::new(&vs.root(), 5, &[8, 20], outputs, &mut run_rng(3, 0));
                let params = FlatParams::adopt(&mut vs);
                let mut rng = run_rng(4, 0);
                let x = standard_normal(&[6, 5], &mut rng, Device::Cpu) * 2.0;
                let g = standard_normal(&[6, outputs], &mut rng, Device::Cpu);
                let mut tape = Tape::default();
                let y = mlp.forward_taped(&x, &mut tape).copy();
                let dx = mlp.backward(&mut tape, &g, Some((&params, GradWrite::Overwrite)), Some(0)).unwrap().copy();
                mlp.backward(&mut tape, &(&g * 0.5), Some((&params, GradWrite::Accumulate)), None);
                let dx_tail = mlp.backward(&mut tape, &g, None, Some(2)).unwrap().copy();
                let rows = [4i64, 0, 2];
                let dx_rows = mlp.backward_rows(&mut tape, &rows, &g.narrow(0, 0, 3), 0).copy();
                let dx_rows_tail = mlp.backward_rows(&mut tape, &rows, &g.narrow(0, 0, 3), 3).copy();
                // Column tails are the whole gradient's tails.
                assert_close(&flat(&dx_tail), &flat(&dx.narrow(1, 2, 3)), 1e-6);
                [y, dx, params.grads.copy(), dx_rows, dx_rows_tail]
            };
            let ours = run();
            let reference = kernels::with_tensor_ops(run);
            for (a, b) in ours.iter().zip(&reference) {
                assert_eq!(a.size(), b.size());
                assert_close(&flat(a), &flat(b), 1e-5);
            }
        }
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

    #[test]
    fn adam_matches_libtorch_adam() {
        use tch::nn::OptimizerConfig;
        for wd in [0.0, 0.1] {
            let build = |seed| {
                let vs = nn::VarStore::new(Device::Cpu);
                let _ = Mlp::new(&vs.root(), 3, &[4], 2, &mut run_rng(seed, 0));
                vs
            };
            let reference = build(1);
            let mut ours_vs = build(1);
            let mut opt = nn::Adam { wd, ..Default::default() }.build(&reference, 1e-2).unwrap();
            let mut ours = FlatParams::adopt(&mut ours_vs);
            let mut adam = Adam::new(&ours, 1e-2).with_weight_decay(wd);
            let mut names: Vec<String> = reference.variables().into_keys().collect();
            names.sort();
            for step in 1..=20 {
                // A gradient that changes sign and scale from step to step.
                let grads: Vec<Tensor> = names
                    .iter()
                    .map(|n| (Tensor::arange(reference.variables()[n].numel() as i64, (Kind::Float, Device::Cpu)) * (0.3 * step as f64)).sin() * (step as f64))
                    .collect();
                opt.zero_grad();
                let loss: Tensor = names.iter().zip(&grads).map(|(n, g)| (reference.variables()[n].flatten(0, -1) * g).sum(Kind::Float)).sum();
                loss.backward();
                opt.step();
                tch::no_grad(|| {
                    ours.grads.copy_(&Tensor::cat(&grads, 0));
                });
                adam.step(&mut ours);
            }
            let want: Vec<f32> = names.iter().flat_map(|n| flat(&reference.variables()[n])).collect();
            assert_close(&flat(&ours.values), &want, 1e-5);
        }
    }
}
