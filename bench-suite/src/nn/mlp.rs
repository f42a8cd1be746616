//! The MLP: a plain forward pass for acting, a taped forward pass whose
//! activations its hand-written backward pass reads, and that backward pass.
//! Each pass is written once, in the layer operations of `ops`, which run
//! through [`super::kernels`] on the CPU and libtorch's operators elsewhere.
//!
//! Two torsos: ReLU between layers (CleanRL's and Fujimoto's networks), and
//! Acme's `LayerNormMLP` (`acme/jax/networks/continuous.py`): the first
//! layer followed by LayerNorm and `tanh`, ELU after every later hidden
//! layer, so that every hidden feature is bounded below (by −1) and the first
//! one on both sides. LipsNet's `K` network has `tanh` between its layers
//! (`Hidden::Tanh`), a network no algorithm's YAML selects.
use std::marker::PhantomData;
use std::ops::Deref;

use serde::{Deserialize, Serialize};
use tch::{Kind, Tensor, nn};

use super::optim::FlatParams;
use super::rng::{RunRng, uniform};

/// What lies between an MLP's linear layers.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Torso {
    /// ReLU after every hidden layer; weights and biases initialised like
    /// PyTorch's `nn.Linear`, `U(±1/√fan_in)`.
    #[default]
    Relu,
    /// Acme's `LayerNormMLP`: LayerNorm (learned scale and offset, `ε` 1e-5)
    /// and `tanh` after the first layer, ELU after each later hidden layer;
    /// weights from Haiku's `UniformScaling(0.333)`, `U(±0.333·√(3/fan_in))`,
    /// biases zero.
    LayerNorm,
}

/// What lies between an [`Mlp`]'s layers: a [`Torso`] of the algorithms'
/// networks, or `tanh` (LipsNet's `K` network).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Hidden {
    Relu,
    LayerNorm,
    Tanh,
}

/// How the last layer of a [`Torso::LayerNorm`] network starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LastLayer {
    /// Like the torso's layers (Acme's critic).
    LikeTorso,
    /// Acme's `NearZeroInitializedLinear` (the D4PG policy's last layer):
    /// Haiku's `VarianceScaling(1e-4)`, a normal of standard deviation
    /// `√(1e-4/fan_in)/0.8796` truncated at two of them, biases zero.
    NearZero,
}

/// The activation after hidden layer `i` of a torso.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Activation {
    Relu,
    LayerNormTanh,
    Elu,
    Tanh,
}

/// A fully connected network `in → hidden… → out` with a [`Torso`] between
/// its layers.
#[derive(Debug)]
pub struct Mlp {
    layers: Vec<nn::Linear>,
    hidden: Hidden,
    /// The LayerNorm's scale `γ` and offset `β` ([`Torso::LayerNorm`]).
    layer_norm: Option<(Tensor, Tensor)>,
}

impl Mlp {
    /// Builds the layers under `path`, initialised like PyTorch's
    /// `nn.Linear` (`U(−1/√fan_in, 1/√fan_in)` for weights and biases), but
    /// from `rng`.
    pub fn new(path: &nn::Path<'_>, input: i64, hidden: &[i64], output: i64, rng: &mut RunRng) -> Self {
        let layers = linear_layers(
            path,
            input,
            hidden,
            output,
            |_, lin, rng| {
                let bound = 1.0 / (lin.ws.size()[1] as f64).sqrt();
                lin.ws.shallow_clone().copy_(&uniform(&lin.ws.size(), bound, rng));
                if let Some(bs) = &lin.bs {
                    bs.shallow_clone().copy_(&uniform(&bs.size(), bound, rng));
                }
            },
            rng,
        );
        Self { layers, hidden: Hidden::Relu, layer_norm: None }
    }

    /// Acme's `LayerNormMLP` with its initialisation ([`Torso::LayerNorm`]),
    /// the last layer started as `last` says; at least one hidden layer.
    pub fn layer_norm(path: &nn::Path<'_>, input: i64, hidden: &[i64], output: i64, last: LastLayer, rng: &mut RunRng) -> Self {
        assert!(!hidden.is_empty(), "a LayerNorm torso has a first hidden layer");
        let n = hidden.len() + 1;
        let layers = linear_layers(
            path,
            input,
            hidden,
            output,
            |i, lin, rng| {
                let (shape, fan_in) = (lin.ws.size(), lin.ws.size()[1] as f64);
                let ws = if i + 1 == n && last == LastLayer::NearZero {
                    // Haiku's truncated normal: N(0, 1) cut at ±2, scaled so that its variance is 1e-4/fan_in.
                    truncated_normal(&shape, (1e-4 / fan_in).sqrt() / 0.879_625_661_034_239_8, rng)
                } else {
                    uniform(&shape, 0.333 * (3.0 / fan_in).sqrt(), rng)
                };
                lin.ws.shallow_clone().copy_(&ws);
            },
            rng,
        );
        let norm = path / "ln0";
        let layer_norm = Some((norm.ones("weight", &[hidden[0]]), norm.zeros("bias", &[hidden[0]])));
        Self { layers, hidden: Hidden::LayerNorm, layer_norm }
    }

    /// A network with ReLU or `tanh` between its layers, each layer set by
    /// `init(i, layer, rng)` in layer order (LipsNet's networks, [`super::LipsNet`]).
    pub(super) fn initialised(
        path: &nn::Path<'_>,
        input: i64,
        hidden: &[i64],
        output: i64,
        between: Hidden,
        init: impl FnMut(usize, &nn::Linear, &mut RunRng),
        rng: &mut RunRng,
    ) -> Self {
        assert!(between != Hidden::LayerNorm, "a LayerNorm torso is Mlp::layer_norm's");
        Self { layers: linear_layers(path, input, hidden, output, init, rng), hidden: between, layer_norm: None }
    }

    /// Each layer's weight matrix, `[out, in]`, first layer first.
    pub fn weights(&self) -> impl Iterator<Item = &Tensor> {
        self.layers.iter().map(|l| &l.ws)
    }

    /// The activation after layer `i`; none after the last.
    fn activation(&self, i: usize) -> Option<Activation> {
        (i + 1 < self.layers.len()).then_some(match (self.hidden, i) {
            (Hidden::Relu, _) => Activation::Relu,
            (Hidden::LayerNorm, 0) => Activation::LayerNormTanh,
            (Hidden::LayerNorm, _) => Activation::Elu,
            (Hidden::Tanh, _) => Activation::Tanh,
        })
    }

    /// The LayerNorm's `(γ, β)`.
    fn norm_params(&self) -> (&Tensor, &Tensor) {
        let (scale, offset) = self.layer_norm.as_ref().expect("a LayerNorm torso");
        (scale, offset)
    }

    /// The forward pass, allocating its outputs (acting, tests). Where no
    /// gradient is recorded it runs the layer operations of the taped pass
    /// (on the CPU, the suite's own matrix product, not MKL's); where autograd
    /// records it (the tests' references), libtorch's modules.
    pub fn forward(&self, x: &Tensor) -> Tensor {
        let recorded = x.requires_grad() || self.layers.iter().any(|l| l.ws.requires_grad());
        if !recorded {
            let batch = x.size()[0];
            let mut h = ops::as_input(x);
            for (i, l) in self.layers.iter().enumerate() {
                let out = Tensor::empty([batch, l.ws.size()[0]], (Kind::Float, x.device()));
                self.layer(i, &h, &out, None);
                h = out;
            }
            return h;
        }
        let mut h = x.shallow_clone();
        for (i, l) in self.layers.iter().enumerate() {
            h = h.apply(l);
            h = match self.activation(i) {
                None => h,
                Some(Activation::Relu) => h.relu(),
                Some(Activation::Elu) => h.elu(),
                Some(Activation::Tanh) => h.tanh(),
                Some(Activation::LayerNormTanh) => {
                    let (scale, offset) = self.norm_params();
                    h.layer_norm([h.size()[1]], Some(scale), Some(offset), super::kernels::LAYER_NORM_EPS, false).tanh()
                }
            };
        }
        h
    }

    /// Layer `i` from `input` into `out`, its activation included; a
    /// LayerNorm keeps its `x̂` and `1/√(σ² + ε)` in `saved` when given.
    fn layer(&self, i: usize, input: &Tensor, out: &Tensor, saved: Option<(&Tensor, &Tensor)>) {
        let l = &self.layers[i];
        match self.activation(i) {
            None => ops::linear(input, l, false, out),
            Some(Activation::Relu) => ops::linear(input, l, true, out),
            Some(Activation::Elu) => {
                ops::linear(input, l, false, out);
                ops::elu(out);
            }
            Some(Activation::Tanh) => {
                ops::linear(input, l, false, out);
                ops::tanh(out);
            }
            Some(Activation::LayerNormTanh) => {
                ops::linear(input, l, false, out);
                let (scale, offset) = self.norm_params();
                ops::layer_norm_tanh(out, scale, offset, saved);
            }
        }
    }

    /// The forward pass of a gradient step: `h_i = relu(h_{i−1}·W_iᵀ + b_i)`,
    /// the last layer linear, every `h_i` kept in `tape` for [`Mlp::backward`].
    ///
    /// The output lives in `tape`'s buffer, which the next pass on the tape
    /// overwrites: it is returned as a [`Taped`], a borrow of the tape.
    pub fn forward_taped<'t>(&self, x: &Tensor, tape: &'t mut Tape) -> Taped<'t> {
        let last = self.layers.len() - 1;
        let batch = x.size()[0];
        tape.input = ops::as_input(x);
        tape.outputs.resize_with(self.layers.len(), Tensor::new);
        // A scalar head (a critic's) is computed in the pass over the layer
        // before it, which it would otherwise read again.
        let fold_head = self.hidden == Hidden::Relu && last > 0 && self.layers[last].ws.size()[0] == 1;
        if self.hidden == Hidden::LayerNorm {
            let width = self.layers[0].ws.size()[0];
            let _ = reuse(&mut tape.norm, [batch, width], x);
            let _ = reuse(&mut tape.rstd, [batch, 1], x);
        }
        for (i, l) in self.layers.iter().enumerate() {
            if fold_head && i == last {
                break; // written with the layer before it
            }
            let out = reuse(&mut tape.outputs[i], [batch, l.ws.size()[0]], x);
            let head = (fold_head && i + 1 == last).then(|| reuse(&mut tape.outputs[last], [batch, 1], x));
            let input = if i == 0 { &tape.input } else { &tape.outputs[i - 1] };
            if let Some(q) = head {
                ops::linear_relu_then_head(input, l, &self.layers[last], &out, &q);
            } else {
                self.layer(i, input, &out, (i == 0 && self.hidden == Hidden::LayerNorm).then_some((&tape.norm, &tape.rstd)));
            }
        }
        Taped { output: tape.outputs[last].shallow_clone(), _tape: PhantomData }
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
        if self.hidden != Hidden::Relu {
            return self.backward_through_activations(tape, grad_output, grads, input_grad);
        }
        let n = self.layers.len();
        tape.deltas.resize_with(n, Tensor::new);
        let mut delta = ops::as_input(grad_output);
        let slots = |i: usize| {
            grads.map(|(flat, write)| {
                let l = &self.layers[i];
                (flat.grad_of(&l.ws), flat.grad_of(l.bs.as_ref().expect("Mlp layers have biases")), write == GradWrite::Accumulate)
            })
        };
        // A hidden layer's bias gradient is summed while the layer above
        // writes its δ; this layer's bias slot then has it already.
        let mut bias_summed = false;
        for i in (0..n).rev() {
            let l = &self.layers[i];
            let input = if i == 0 { &tape.input } else { &tape.outputs[i - 1] };
            if let Some((gw, gb, accumulate)) = slots(i) {
                ops::weight_gradient(&delta, input, &gw, accumulate);
                if !bias_summed {
                    ops::bias_gradient(&delta, &gb, accumulate);
                }
            }
            if i == 0 && input_grad.is_none() {
                return None;
            }
            let from = if i == 0 { input_grad.unwrap_or(0) } else { 0 };
            let prev = reuse(&mut tape.deltas[i], [delta.size()[0], l.ws.size()[1] - from as i64], &delta);
            bias_summed = i > 0 && grads.is_some();
            let below_bias = if bias_summed { slots(i - 1).map(|(_, gb, accumulate)| (gb, accumulate)) } else { None };
            let h = (i > 0).then(|| &tape.outputs[i - 1]);
            ops::propagate(&delta, &l.ws, from, h, None, &prev, below_bias.as_ref().map(|(gb, a)| (gb, *a)));
            delta = prev;
        }
        Some(delta)
    }

    /// [`Mlp::backward`] through a [`Torso::LayerNorm`] or `tanh` between layers:
    /// `δ_{i−1} = (δ_i·W_i) ⊙ elu′` after an ELU, `⊙ (1 − h²)` after a `tanh`,
    /// and after a LayerNorm's first layer back through its `tanh` and
    /// LayerNorm ([`ops::tanh_layer_norm_backward`]), whose `∂L/∂γ`, `∂L/∂β`
    /// go to their slots in `grads`.
    fn backward_through_activations(
        &self,
        tape: &mut Tape,
        grad_output: &Tensor,
        grads: Option<(&FlatParams, GradWrite)>,
        input_grad: Option<usize>,
    ) -> Option<Tensor> {
        let n = self.layers.len();
        tape.deltas.resize_with(n, Tensor::new);
        let mut delta = ops::as_input(grad_output);
        let accumulate = grads.is_some_and(|(_, w)| w == GradWrite::Accumulate);
        for i in (0..n).rev() {
            let l = &self.layers[i];
            let input = if i == 0 { &tape.input } else { &tape.outputs[i - 1] };
            if let Some((flat, _)) = grads {
                ops::weight_gradient(&delta, input, &flat.grad_of(&l.ws), accumulate);
                ops::bias_gradient(&delta, &flat.grad_of(l.bs.as_ref().expect("Mlp layers have biases")), accumulate);
            }
            if i == 0 && input_grad.is_none() {
                return None;
            }
            let from = if i == 0 { input_grad.unwrap_or(0) } else { 0 };
            let prev = reuse(&mut tape.deltas[i], [delta.size()[0], l.ws.size()[1] - from as i64], &delta);
            ops::propagate(&delta, &l.ws, from, None, None, &prev, None);
            if i > 0 {
                let h = &tape.outputs[i - 1];
                match self.activation(i - 1) {
                    Some(Activation::Elu) => ops::elu_backward(&prev, h),
                    Some(Activation::Tanh) => ops::tanh_backward(&prev, h),
                    Some(Activation::LayerNormTanh) => {
                        let (scale, offset) = self.norm_params();
                        let slots = grads.map(|(flat, _)| (flat.grad_of(scale), flat.grad_of(offset), accumulate));
                        ops::tanh_layer_norm_backward(&prev, h, &tape.norm, &tape.rstd, scale, slots.as_ref().map(|(s, o, a)| (s, o, *a)));
                    }
                    Some(Activation::Relu) | None => unreachable!("the hidden layers of a torso other than ReLU"),
                }
            }
            delta = prev;
        }
        Some(delta)
    }

    /// `∂L/∂input` of the samples `rows` of the pass on `tape`, from their
    /// `grad_output` (`[rows, out]`), for the input columns from `from` on,
    /// without weight gradients: the other rows' gradients are zero and cost
    /// nothing.
    /// ReLU torsos only (the twin critics' minimum).
    pub fn backward_rows(&self, tape: &mut Tape, rows: &[i64], grad_output: &Tensor, from: usize) -> Tensor {
        assert_eq!(self.hidden, Hidden::Relu, "row-subset backward passes are written for ReLU torsos");
        let (n, batch) = (rows.len() as i64, tape.input.size()[0]);
        tape.deltas.resize_with(self.layers.len(), Tensor::new);
        let selected = ops::Rows::new(rows, grad_output);
        let mut delta = ops::as_input(grad_output);
        for i in (0..self.layers.len()).rev() {
            let from = if i == 0 { from } else { 0 };
            // The first `n` rows of batch-sized buffers, kept warm like the tape's outputs.
            let prev = reuse(&mut tape.deltas[i], [batch, self.layers[i].ws.size()[1] - from as i64], grad_output).narrow(0, 0, n);
            let h = (i > 0).then(|| &tape.outputs[i - 1]);
            ops::propagate(&delta, &self.layers[i].ws, from, h, Some(&selected), &prev, None);
            delta = prev;
        }
        delta
    }
}

/// The input Jacobian of a ReLU network's first `columns` outputs on the
/// samples of a taped pass, `J_b = ∂f(x_b)/∂x_b` (`columns × in`), with its
/// Frobenius norm: LipsNet's `‖J_f(x)‖_F` (Song et al. 2023). It is the
/// reverse pass of each output `i` through the pass's ReLU masks, `δ_L = e_i`,
/// `δ_{l−1} = (δ_l·W_l) ⊙ [h_{l−1} > 0]`, `J = δ_0·W_0`, all `columns` at once
/// (rows `i·B + b`), on the layer operations every pass uses.
#[derive(Debug)]
pub struct InputJacobian {
    columns: i64,
    /// `δ_l` of layers `0..=L`, `[columns·B, width_l]`.
    deltas: Vec<Tensor>,
    /// Each hidden layer's output, once per column: its ReLU masks, `[columns·B, width_l]`.
    masks: Vec<Tensor>,
    /// `J`: row `i·B + b` is `∂f_i(x_b)/∂x_b`, `[columns·B, in]`.
    pub jacobian: Tensor,
    /// `‖J_b‖_F`, `[B, 1]`.
    pub norms: Tensor,
}

impl Mlp {
    /// The input Jacobian of the first `columns` outputs of the pass on
    /// `tape` (a ReLU torso's).
    pub fn input_jacobian(&self, tape: &Tape, columns: i64) -> InputJacobian {
        assert_eq!(self.hidden, Hidden::Relu, "the input Jacobian is written for ReLU torsos");
        let n = self.layers.len();
        let (x, last) = (&tape.input, &self.layers[n - 1].ws);
        let (batch, outputs) = (x.size()[0], last.size()[0]);
        assert!(columns <= outputs, "{columns} of {outputs} outputs");
        let rows = columns * batch;
        let empty = |cols: i64| Tensor::zeros([rows, cols], (Kind::Float, x.device()));
        let masks: Vec<Tensor> = tape.outputs[..n - 1].iter().map(|h| ops::as_input(&h.repeat([columns, 1]))).collect();
        // δ_L = e_i on the rows of output i.
        let mut one_hot = vec![0.0f32; (rows * outputs) as usize];
        for i in 0..columns {
            for b in 0..batch {
                one_hot[((i * batch + b) * outputs + i) as usize] = 1.0;
            }
        }
        let mut deltas = vec![Tensor::from_slice(&one_hot).reshape([rows, outputs]).to_device(x.device())];
        for l in (1..n).rev() {
            let prev = empty(self.layers[l].ws.size()[1]);
            ops::propagate(deltas.last().expect("δ_L"), &self.layers[l].ws, 0, Some(&masks[l - 1]), None, &prev, None);
            deltas.push(prev);
        }
        deltas.reverse();
        let jacobian = empty(self.layers[0].ws.size()[1]);
        ops::propagate(&deltas[0], &self.layers[0].ws, 0, None, None, &jacobian, None);
        let norms = ops::frobenius_norms(&jacobian, columns, batch);
        InputJacobian { columns, deltas, masks, jacobian, norms }
    }

    /// Adds to the weights' slots in `grads` the gradient of `Σ_b g_b·‖J_b‖_F`
    /// (`grad_norms`, `[B, 1]`), the masks held (their derivative is zero
    /// almost everywhere; the biases do not reach `J`): with
    /// `G = (g_b/‖J_b‖)·J` (zero where `‖J_b‖ = 0`, as autograd's norm),
    /// `∂W_0 = δ_0ᵀ·G`, `s_0 = (G·W_0ᵀ) ⊙ [h_0 > 0]`, `∂W_l = δ_lᵀ·s_{l−1}`,
    /// `s_l = (s_{l−1}·W_lᵀ) ⊙ [h_l > 0]`.
    pub fn input_jacobian_backward(&self, j: &InputJacobian, grad_norms: &Tensor, grads: &FlatParams) {
        let n = self.layers.len();
        let scale = (grad_norms / &j.norms).where_self(&j.norms.gt(0.0), &j.norms.zeros_like()).repeat([j.columns, 1]);
        let mut s = ops::as_input(&(&j.jacobian * scale));
        ops::weight_gradient(&j.deltas[0], &s, &grads.grad_of(&self.layers[0].ws), true);
        for l in 1..n {
            let transposed = self.layers[l - 1].ws.tr().contiguous();
            let next = Tensor::zeros([s.size()[0], transposed.size()[1]], (Kind::Float, s.device()));
            ops::propagate(&s, &transposed, 0, Some(&j.masks[l - 1]), None, &next, None);
            s = next;
            ops::weight_gradient(&j.deltas[l], &s, &grads.grad_of(&self.layers[l].ws), true);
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
    pub(super) input: Tensor,
    outputs: Vec<Tensor>,
    deltas: Vec<Tensor>,
    /// A LayerNorm's `x̂`, `[B, width]`.
    norm: Tensor,
    /// A LayerNorm's `1/√(σ² + ε)`, `[B, 1]`.
    rstd: Tensor,
}

/// A network's output recorded on a [`Tape`]: it lives in the tape's buffer,
/// so it holds the tape's borrow, and no other pass on that tape — the next
/// forward pass, or the backward pass — can run while it is read. What must
/// outlive that is copied out (`.copy()`).
#[derive(Debug)]
pub struct Taped<'t> {
    output: Tensor,
    _tape: PhantomData<&'t mut Tape>,
}

impl Taped<'_> {
    /// `output`, kept in a tape's buffer (another network's pass).
    pub(super) fn new(output: Tensor) -> Self {
        Self { output, _tape: PhantomData }
    }
}

/// A network whose gradient steps record a pass on a tape of their own and
/// write the weight gradients of its backward pass: an [`Mlp`], SAC's
/// [`super::PolicyNet`].
pub trait TapedNetwork {
    /// What its pass keeps for its backward pass.
    type Tape: Default;
    /// The forward pass of a gradient step.
    fn forward_taped<'t>(&self, x: &Tensor, tape: &'t mut Self::Tape) -> Taped<'t>;
    /// `∂L/∂weights` from `grad_output = ∂L/∂output` of the pass on `tape`, into `grads`.
    fn backward_weights(&self, tape: &mut Self::Tape, grad_output: &Tensor, grads: &FlatParams, write: GradWrite);
}

impl TapedNetwork for Mlp {
    type Tape = Tape;

    fn forward_taped<'t>(&self, x: &Tensor, tape: &'t mut Tape) -> Taped<'t> {
        Mlp::forward_taped(self, x, tape)
    }

    fn backward_weights(&self, tape: &mut Tape, grad_output: &Tensor, grads: &FlatParams, write: GradWrite) {
        self.backward(tape, grad_output, Some((grads, write)), None);
    }
}

impl Deref for Taped<'_> {
    type Target = Tensor;

    fn deref(&self) -> &Tensor {
        &self.output
    }
}

impl Default for Tape {
    fn default() -> Self {
        Self { input: Tensor::new(), outputs: Vec::new(), deltas: Vec::new(), norm: Tensor::new(), rstd: Tensor::new() }
    }
}

/// The linear layers `l0, l1, …` of `input → hidden… → output` under
/// `path`, weights and biases zero, each then set by `init(i, layer, rng)`
/// in layer order, without gradient.
fn linear_layers(
    path: &nn::Path<'_>,
    input: i64,
    hidden: &[i64],
    output: i64,
    mut init: impl FnMut(usize, &nn::Linear, &mut RunRng),
    rng: &mut RunRng,
) -> Vec<nn::Linear> {
    let mut sizes = vec![input];
    sizes.extend_from_slice(hidden);
    sizes.push(output);
    let zero = nn::LinearConfig { ws_init: nn::Init::Const(0.0), bs_init: Some(nn::Init::Const(0.0)), bias: true };
    let layers: Vec<nn::Linear> = sizes.windows(2).enumerate().map(|(i, w)| nn::linear(path / format!("l{i}"), w[0], w[1], zero)).collect();
    tch::no_grad(|| layers.iter().enumerate().for_each(|(i, l)| init(i, l, rng)));
    layers
}

/// `N(0, 1)` draws cut at ±2 (redrawn beyond), times `stddev`: Haiku's
/// `TruncatedNormal`, from the run's RNG.
fn truncated_normal(shape: &[i64], stddev: f64, rng: &mut RunRng) -> Tensor {
    use rand::Rng;
    let n: i64 = shape.iter().product();
    let v: Vec<f32> = (0..n)
        .map(|_| {
            loop {
                let z: f64 = rng.sample(rand_distr::StandardNormal);
                if z.abs() <= 2.0 {
                    break (z * stddev) as f32;
                }
            }
        })
        .collect();
    Tensor::from_slice(&v).reshape(shape)
}

/// `slot`, if it already has `shape`; otherwise a new buffer like `like`.
fn reuse(slot: &mut Tensor, shape: [i64; 2], like: &Tensor) -> Tensor {
    if !slot.defined() || slot.size() != shape || slot.device() != like.device() {
        *slot = Tensor::empty(shape, (Kind::Float, like.device()));
    }
    slot.shallow_clone()
}

/// The layer operations the passes are written in, each in its two forms:
/// on `f32` CPU tensors through [`kernels`] (the suite's own matrix product
/// and vectorised loops on the tensors' memory), elsewhere (CUDA) through libtorch's operators, with
/// the same maths. The tests hold the two forms to each other.
mod ops {
    use tch::{Kind, Tensor, nn};

    use super::super::kernels::{self, Mat};

    /// `x` as a pass reads it: on the CPU with rows a [`Mat`] can view.
    pub(super) fn as_input(x: &Tensor) -> Tensor {
        if kernels::applies(x) { kernels::with_contiguous_rows(x) } else { x.shallow_clone() }
    }

    /// `‖J_b‖_F` of the rows `i·B + b` (`i < columns`) of `j`, `[B, 1]`:
    /// summed in `f64` in row order on the CPU.
    pub(super) fn frobenius_norms(j: &Tensor, columns: i64, batch: i64) -> Tensor {
        if !kernels::applies(j) {
            return j.reshape([columns, batch, -1]).square().sum_dim_intlist([0i64, 2].as_slice(), false, Kind::Float).sqrt().unsqueeze(1);
        }
        let values = kernels::values(j);
        let width = (values.len() as i64 / (columns * batch)) as usize;
        let norms: Vec<f32> = (0..batch as usize)
            .map(|b| {
                let sum = (0..columns as usize).fold(0.0f64, |acc, i| {
                    let row = &values[(i * batch as usize + b) * width..][..width];
                    row.iter().fold(acc, |acc, &v| acc + f64::from(v) * f64::from(v))
                });
                sum.sqrt() as f32
            })
            .collect();
        kernels::from_values(&norms, batch as usize, 1)
    }

    /// `out ← input·Wᵀ + b`, then `max(·, 0)` when `relu`.
    pub(super) fn linear(input: &Tensor, l: &nn::Linear, relu: bool, out: &Tensor) {
        let bias = l.bs.as_ref().expect("Mlp layers have biases");
        if kernels::applies(out) {
            kernels::gemm(Mat::of(input), false, Mat::of(&l.ws), true, false, Mat::of(out));
            return kernels::add_bias(Mat::of(out), bias, relu);
        }
        let _ = bias.addmm_out(out, input, &l.ws.tr());
        if relu {
            let _ = out.shallow_clone().relu_();
        }
    }

    /// ELU (`α = 1`) on `x` in place.
    pub(super) fn elu(x: &Tensor) {
        if kernels::applies(x) {
            return kernels::elu(Mat::of(x));
        }
        let _ = x.shallow_clone().elu_();
    }

    /// `tanh` on `x` in place.
    pub(super) fn tanh(x: &Tensor) {
        if kernels::applies(x) {
            return kernels::tanh_in_place(Mat::of(x));
        }
        x.shallow_clone().copy_(&super::super::autograd::tanh(x));
    }

    /// `δ ← δ ⊙ (1 − h²)`, read from the `tanh`'s output `h`.
    pub(super) fn tanh_backward(delta: &Tensor, h: &Tensor) {
        if kernels::applies(delta) {
            return kernels::tanh_backward(Mat::of(delta), Mat::of(h));
        }
        let _ = delta.shallow_clone().g_mul_(&(h.square() * -1.0 + 1.0));
    }

    /// `δ ← δ ⊙ elu′`, read from the ELU's output `h`: 1 where `h > 0`, `h + 1` elsewhere.
    pub(super) fn elu_backward(delta: &Tensor, h: &Tensor) {
        if kernels::applies(delta) {
            return kernels::elu_backward(Mat::of(delta), Mat::of(h));
        }
        let slope = h.ones_like().where_self(&h.gt(0.0), &(h + 1.0));
        let _ = delta.shallow_clone().g_mul_(&slope);
    }

    /// `x ← tanh(γ ⊙ x̂ + β)`, `x̂` the row-wise LayerNorm of `x`; `x̂` and
    /// `1/√(σ² + ε)` kept in `saved` when given.
    pub(super) fn layer_norm_tanh(x: &Tensor, scale: &Tensor, offset: &Tensor, saved: Option<(&Tensor, &Tensor)>) {
        if kernels::applies(x) {
            return kernels::layer_norm_tanh(Mat::of(x), kernels::values(scale), kernels::values(offset), saved.map(|(n, r)| (Mat::of(n), Mat::of(r))));
        }
        let mean = x.mean_dim(-1, true, Kind::Float);
        let centred = x - &mean;
        let rstd = (centred.square().mean_dim(-1, true, Kind::Float) + kernels::LAYER_NORM_EPS).rsqrt();
        let norm = &centred * &rstd;
        x.shallow_clone().copy_(&super::super::autograd::tanh(&(&norm * scale + offset)));
        if let Some((n, r)) = saved {
            n.shallow_clone().copy_(&norm);
            r.shallow_clone().copy_(&rstd);
        }
    }

    /// The backward pass of [`layer_norm_tanh`] in place on `δ = ∂L/∂h`
    /// (`h` its output, `norm` and `rstd` what it kept), the scale's and
    /// offset's gradients into `grads` (added when its flag is set).
    pub(super) fn tanh_layer_norm_backward(delta: &Tensor, h: &Tensor, norm: &Tensor, rstd: &Tensor, scale: &Tensor, grads: Option<(&Tensor, &Tensor, bool)>) {
        if kernels::applies(delta) {
            let slots = grads.map(|(gs, go, a)| (Mat::slot(gs, 0, 1, gs.numel()), Mat::slot(go, 0, 1, go.numel()), a));
            return kernels::tanh_layer_norm_backward(Mat::of(delta), Mat::of(h), Mat::of(norm), Mat::of(rstd), kernels::values(scale), slots);
        }
        let g = delta * (1.0 - h.square());
        if let Some((gs, go, accumulate)) = grads {
            let (ds, doff) = ((&g * norm).sum_dim_intlist(0, false, Kind::Float), g.sum_dim_intlist(0, false, Kind::Float));
            for (slot, value) in [(gs, ds), (go, doff)] {
                let mut slot = slot.shallow_clone();
                if accumulate {
                    let _ = slot.g_add_(&value);
                } else {
                    slot.copy_(&value);
                }
            }
        }
        let d = &g * scale;
        let dx = rstd * (&d - d.mean_dim(-1, true, Kind::Float) - norm * (&d * norm).mean_dim(-1, true, Kind::Float));
        delta.shallow_clone().copy_(&dx);
    }

    /// [`linear`] with ReLU into `out`, then the scalar head `q ← out·wᵀ + b`
    /// (on the CPU in the same pass over `out`'s rows).
    pub(super) fn linear_relu_then_head(input: &Tensor, l: &nn::Linear, head: &nn::Linear, out: &Tensor, q: &Tensor) {
        if !kernels::applies(out) {
            linear(input, l, true, out);
            return linear(out, head, false, q);
        }
        let (bias, head_bias) = (l.bs.as_ref().expect("Mlp layers have biases"), head.bs.as_ref().expect("Mlp layers have biases"));
        kernels::gemm(Mat::of(input), false, Mat::of(&l.ws), true, false, Mat::of(out));
        kernels::add_bias_relu_then_head(Mat::of(out), bias, &head.ws, head_bias, Mat::of(q));
    }

    /// `gw ← δᵀ·input` (`gw += δᵀ·input` when `accumulate`).
    pub(super) fn weight_gradient(delta: &Tensor, input: &Tensor, gw: &Tensor, accumulate: bool) {
        if kernels::applies(delta) {
            return kernels::gemm(Mat::of(delta), true, Mat::of(input), false, accumulate, Mat::of(gw));
        }
        if accumulate {
            let _ = gw.shallow_clone().addmm_(&delta.tr(), input);
        } else {
            let _ = delta.tr().mm_out(gw, input);
        }
    }

    /// `gb ← Σ_batch δ` (`gb +=` when `accumulate`); `gb` one-dimensional.
    pub(super) fn bias_gradient(delta: &Tensor, gb: &Tensor, accumulate: bool) {
        if kernels::applies(delta) {
            return kernels::column_sums(Mat::of(delta), Mat::slot(gb, 0, 1, gb.numel()), accumulate);
        }
        if accumulate {
            let _ = gb.shallow_clone().g_add_(&delta.sum_dim_intlist(0, false, Kind::Float));
        } else {
            let _ = delta.sum_intlist_out(gb, 0, false, Kind::Float);
        }
    }

    /// A subset of a pass's samples: their indices, and on the libtorch
    /// path the same as a tensor.
    pub(super) struct Rows<'a> {
        rows: &'a [i64],
        index: Option<Tensor>,
    }

    impl<'a> Rows<'a> {
        /// The samples `rows` of a pass whose gradients are like `like`.
        pub(super) fn new(rows: &'a [i64], like: &Tensor) -> Self {
            Self { rows, index: (!kernels::applies(like)).then(|| Tensor::from_slice(rows).to_device(like.device())) }
        }
    }

    /// `prev ← δ·W[:, from..]`, masked by `[h > 0]` where the layer below has
    /// a ReLU (`h` its output; its row `rows[r]` masks row `r` when `rows`
    /// is given), with `prev`'s column sums (the bias gradient of the layer
    /// below) written to `sums` when given.
    pub(super) fn propagate(
        delta: &Tensor,
        w: &Tensor,
        from: usize,
        h: Option<&Tensor>,
        rows: Option<&Rows<'_>>,
        prev: &Tensor,
        sums: Option<(&Tensor, bool)>,
    ) {
        if kernels::applies(delta) {
            let w = Mat::of(w);
            let w = w.columns(from, w.cols - from);
            let sums = sums.map(|(gb, accumulate)| (Mat::slot(gb, 0, 1, gb.numel()), accumulate));
            return match h {
                None => kernels::gemm(Mat::of(delta), false, w, false, false, Mat::of(prev)),
                // A rank-one δ·W (a scalar head) is written straight into the masked result.
                Some(h) => kernels::backprop_relu(Mat::of(delta), w, Mat::of(h), rows.map(|r| r.rows), Mat::of(prev), sums),
            };
        }
        let w = if from > 0 { w.narrow(1, from as i64, w.size()[1] - from as i64) } else { w.shallow_clone() };
        let _ = delta.mm_out(prev, &w);
        if let Some(h) = h {
            let h = match rows {
                None => h.shallow_clone(),
                Some(r) => h.index_select(0, r.index.as_ref().expect("the libtorch path's index")),
            };
            let _ = h.threshold_backward_grad_input(prev, prev, 0.0);
            if let Some((gb, accumulate)) = sums {
                bias_gradient(prev, gb, accumulate);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nn::testing::{assert_close, flat};
    use crate::nn::{first_row, run_rng, standard_normal};
    use tch::Device;

    fn grad_of_var(vs: &nn::VarStore, name: &str) -> Vec<f32> {
        Vec::<f32>::try_from(vs.variables()[name].grad().flatten(0, -1)).unwrap()
    }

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

    /// LipsNet's `‖J_f(x)‖_F` of the first 2 of 3 outputs and its gradient
    /// into the weights, against autograd's double backward through the
    /// plain forward (rows of `J` by `∂f_i/∂x` with a graph, then the norm),
    /// on two and three hidden layers; on the CPU kernels and the tensor ops.
    #[test]
    fn the_input_jacobian_and_its_gradient_match_double_backward() {
        for hidden in [vec![7, 6], vec![8, 7, 5]] {
            let mut vs = nn::VarStore::new(Device::Cpu);
            let mlp = Mlp::new(&vs.root(), 4, &hidden, 3, &mut run_rng(9, 0));
            let mut rng = run_rng(9, 1);
            let x = standard_normal(&[5, 4], &mut rng, Device::Cpu);
            let g = standard_normal(&[5, 1], &mut rng, Device::Cpu);
            let names: Vec<String> = (0..=hidden.len()).map(|i| format!("l{i}.weight")).collect();
            // Autograd: J_i = ∂(Σ_b f_i(x_b))/∂x with a graph, ‖J_b‖ over i and the inputs, Σ_b g_b‖J_b‖.
            let (want_norms, want) = crate::nn::with_tensor_ops(|| {
                let x = x.copy().set_requires_grad(true);
                let out = mlp.forward(&x);
                let rows: Vec<Tensor> = (0..2).map(|i| Tensor::run_backward(&[out.narrow(1, i, 1).sum(Kind::Float)], &[&x], true, true).remove(0)).collect();
                let norms = Tensor::stack(&rows, 1).square().sum_dim_intlist([1i64, 2].as_slice(), false, Kind::Float).sqrt().unsqueeze(1);
                (&norms * &g).sum(Kind::Float).backward();
                let vars = vs.variables();
                (flat(&norms), names.iter().map(|n| flat(&vars[n].grad())).collect::<Vec<_>>())
            });
            let params = FlatParams::adopt(&mut vs);
            for tensor_ops in [false, true] {
                let run = || {
                    let _ = params.grads.shallow_clone().zero_();
                    let mut tape = Tape::default();
                    let _ = mlp.forward_taped(&x, &mut tape);
                    let j = mlp.input_jacobian(&tape, 2);
                    mlp.input_jacobian_backward(&j, &g, &params);
                    flat(&j.norms)
                };
                let norms = if tensor_ops { crate::nn::with_tensor_ops(run) } else { run() };
                assert_close(&norms, &want_norms, 1e-5);
                let vars = vs.variables();
                for (n, w) in names.iter().zip(&want) {
                    assert_close(&flat(&params.grad_of(&vars[n])), w, 1e-5);
                }
                // The biases do not reach J.
                assert!(flat(&params.grad_of(&vars["l0.bias"])).iter().all(|&v| v == 0.0));
            }
        }
    }

    /// Acme's torso, one and two layers after the first: the hand-written
    /// pass against autograd through libtorch's `layer_norm`, `tanh` and
    /// `elu`, weight, LayerNorm and input gradients, overwritten then
    /// accumulated.
    #[test]
    fn the_layer_norm_torso_backward_matches_autograd() {
        for hidden in [vec![6, 5], vec![7, 6, 5]] {
            let mut vs = nn::VarStore::new(Device::Cpu);
            let mlp = Mlp::layer_norm(&vs.root(), 3, &hidden, 2, LastLayer::LikeTorso, &mut run_rng(7, 0));
            // Scale and offset away from 1 and 0, so that their gradients are tested in general.
            tch::no_grad(|| {
                let (scale, offset) = mlp.norm_params();
                scale.shallow_clone().copy_(&(standard_normal(&[hidden[0]], &mut run_rng(8, 0), Device::Cpu) * 0.5 + 1.0));
                offset.shallow_clone().copy_(&(standard_normal(&[hidden[0]], &mut run_rng(9, 0), Device::Cpu) * 0.3));
            });
            let mut rng = run_rng(7, 1);
            let x = (standard_normal(&[6, 3], &mut rng, Device::Cpu) * 2.0).set_requires_grad(true);
            let grad_out = standard_normal(&[6, 2], &mut rng, Device::Cpu);
            (mlp.forward(&x) * &grad_out).sum(Kind::Float).backward();
            let mut names: Vec<String> = vs.variables().into_keys().collect();
            names.sort();
            assert!(names.contains(&"ln0.weight".to_string()) && names.contains(&"ln0.bias".to_string()), "{names:?}");
            let want: Vec<Vec<f32>> = names.iter().map(|n| grad_of_var(&vs, n)).collect();
            let want_dx = flat(&x.grad());
            let want_y = flat(&mlp.forward(&x.detach()));

            let params = FlatParams::adopt(&mut vs);
            let mut tape = Tape::default();
            let x = x.detach();
            let y = mlp.forward_taped(&x, &mut tape).copy();
            assert_close(&flat(&y), &want_y, 1e-6);
            let dx = mlp.backward(&mut tape, &grad_out, Some((&params, GradWrite::Overwrite)), Some(0)).unwrap();
            assert_close(&flat(&dx), &want_dx, 1e-5);
            let vars = vs.variables();
            for (n, w) in names.iter().zip(&want) {
                assert!(w.iter().any(|g| *g != 0.0), "{n} has a gradient");
                assert_close(&flat(&params.grad_of(&vars[n])), w, 1e-5);
            }
            let _ = mlp.forward_taped(&x, &mut tape);
            mlp.backward(&mut tape, &grad_out, Some((&params, GradWrite::Accumulate)), None);
            for (n, w) in names.iter().zip(&want) {
                let doubled: Vec<f32> = w.iter().map(|g| 2.0 * g).collect();
                assert_close(&flat(&params.grad_of(&vars[n])), &doubled, 1e-5);
            }
        }
    }

    #[test]
    fn the_layer_norm_torso_is_bounded_and_starts_like_acme() {
        // Acme's initialisation: U(±0.333·√(3/fan_in)) weights, zero biases,
        // LayerNorm scale 1 and offset 0; a near-zero last layer.
        let vs = nn::VarStore::new(Device::Cpu);
        let mlp = Mlp::layer_norm(&vs.root(), 16, &[256, 256], 4, LastLayer::NearZero, &mut run_rng(1, 0));
        let vars = vs.variables();
        let max = |n: &str| f64::try_from(vars[n].abs().max()).unwrap();
        let bound0 = 0.333 * (3.0f64 / 16.0).sqrt();
        assert!(max("l0.weight") <= bound0 && max("l0.weight") > 0.9 * bound0);
        assert!(max("l1.weight") <= 0.333 * (3.0f64 / 256.0).sqrt());
        let near_zero_std = (1e-4f64 / 256.0).sqrt() / 0.879_625_661_034_239_8;
        assert!(max("l2.weight") <= 2.0 * near_zero_std + 1e-9 && max("l2.weight") > near_zero_std);
        let std = f64::try_from(vars["l2.weight"].std(true)).unwrap();
        assert!((std / (1e-4f64 / 256.0).sqrt() - 1.0).abs() < 0.1, "the last layer's variance is 1e-4/fan_in: std {std}");
        for b in ["l0.bias", "l1.bias", "l2.bias", "ln0.bias"] {
            assert_eq!(max(b), 0.0, "{b}");
        }
        assert_eq!(f64::try_from(vars["ln0.weight"].min()).unwrap(), 1.0);
        // Inputs of any size: the first features in (−1, 1), the next above −1.
        let x = standard_normal(&[8, 16], &mut run_rng(2, 0), Device::Cpu) * 1000.0;
        let mut tape = Tape::default();
        let _ = mlp.forward_taped(&x, &mut tape);
        let (h0, h1) = (flat(&tape.outputs[0]), flat(&tape.outputs[1]));
        assert!(h0.iter().all(|v| v.abs() <= 1.0) && h1.iter().all(|v| *v >= -1.0));
    }

    #[test]
    fn cpu_kernels_match_tensor_ops() {
        // The same passes through BLAS and the loops of `kernels`, and through
        // libtorch's operators (the path CUDA takes): outputs, weight
        // gradients (overwritten, then accumulated) and input gradients,
        // whole-batch and row-subset, for a vector and a scalar head (20 wide
        // before it: the fused head's sixteen lanes and a tail).
        for (outputs, torso) in [(3, Torso::Relu), (1, Torso::Relu), (3, Torso::LayerNorm), (1, Torso::LayerNorm)] {
            let run = || {
                let mut vs = nn::VarStore::new(Device::Cpu);
                let mlp = match torso {
                    Torso::Relu => Mlp::new(&vs.root(), 5, &[8, 20], outputs, &mut run_rng(3, 0)),
                    Torso::LayerNorm => Mlp::layer_norm(&vs.root(), 5, &[8, 20], outputs, LastLayer::LikeTorso, &mut run_rng(3, 0)),
                };
                let params = FlatParams::adopt(&mut vs);
                let mut rng = run_rng(4, 0);
                let x = standard_normal(&[6, 5], &mut rng, Device::Cpu) * 2.0;
                let g = standard_normal(&[6, outputs], &mut rng, Device::Cpu);
                let mut tape = Tape::default();
                let y = mlp.forward_taped(&x, &mut tape).copy();
                let dx = mlp.backward(&mut tape, &g, Some((&params, GradWrite::Overwrite)), Some(0)).unwrap().copy();
                mlp.backward(&mut tape, &(&g * 0.5), Some((&params, GradWrite::Accumulate)), None);
                let dx_tail = mlp.backward(&mut tape, &g, None, Some(2)).unwrap().copy();
                // Column tails are the whole gradient's tails.
                assert_close(&flat(&dx_tail), &flat(&dx.narrow(1, 2, 3)), 1e-6);
                if torso == Torso::LayerNorm {
                    return vec![y, dx, params.grads.copy()];
                }
                let rows = [4i64, 0, 2];
                let dx_rows = mlp.backward_rows(&mut tape, &rows, &g.narrow(0, 0, 3), 0).copy();
                let dx_rows_tail = mlp.backward_rows(&mut tape, &rows, &g.narrow(0, 0, 3), 3).copy();
                vec![y, dx, params.grads.copy(), dx_rows, dx_rows_tail]
            };
            let ours = run();
            let reference = crate::nn::with_tensor_ops(run);
            for (a, b) in ours.iter().zip(&reference) {
                assert_eq!(a.size(), b.size());
                assert_close(&flat(a), &flat(b), 1e-5);
            }
        }
    }
}
