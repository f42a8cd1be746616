//! The glue to libtorch's autograd: the small tensor maths after a network
//! (squashing heads, losses) is differentiated by autograd from a [`leaf`] at
//! the network's output; the networks' own passes by [`Mlp::backward`](super::Mlp::backward).
use tch::{Kind, Tensor};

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

/// Copies a flat buffer in [`FlatParams`]'s layout (the variables in name
/// order) into `vs`'s variables, and returns them in that order: a network
/// of plain, trainable variables with the values of an adopted one, for
/// holding hand-written gradients to autograd.
#[cfg(test)]
pub(crate) fn load_flat(vs: &tch::nn::VarStore, values: &Tensor) -> Vec<Tensor> {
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

/// `tanh x`, differentiable, as `e/(e + 2)` with `e = expm1(2x)` and `x`
/// clamped to ±10 first (where `tanh` is ±1 in `f32`).
///
/// Why not libtorch's `tanh`: on the CPU it calls MKL's vector maths
/// library, which picks its arithmetic by the CPU's instruction set and
/// vendor (as its `exp`, `log` and `sqrt` do), so the same input gives other
/// bits on another machine. `expm1`, the clamp and the division are
/// libtorch's own kernels, fixed by its pinned instruction set
/// ([`super::isa::pin_libtorch`]).
pub fn tanh(x: &Tensor) -> Tensor {
    let e = (x.clamp(-10.0, 10.0) * 2.0).expm1();
    &e / (&e + 2.0)
}

#[cfg(test)]
mod tests {
    use tch::{Device, Kind, Tensor};

    #[test]
    fn tanh_is_tanh_and_differentiates_like_it() {
        let xs: Vec<f32> = (-1200..=1200).map(|i| i as f32 * 0.01).collect();
        let x = Tensor::from_slice(&xs).set_requires_grad(true);
        let y = super::tanh(&x);
        y.sum(Kind::Float).backward();
        let (y, g) = (Vec::<f32>::try_from(&y).unwrap(), Vec::<f32>::try_from(x.grad()).unwrap());
        for ((x, y), g) in xs.iter().zip(&y).zip(&g) {
            let (want, dwant) = ((*x as f64).tanh(), 1.0 - (*x as f64).tanh().powi(2));
            assert!((*y as f64 - want).abs() <= 2.0 * f32::EPSILON as f64 * want.abs().max(1e-3), "tanh({x}) = {y}, want {want}");
            assert!((*g as f64 - dwant).abs() < 1e-6, "tanh'({x}) = {g}, want {dwant}");
        }
        let zero = super::tanh(&Tensor::zeros([1], (Kind::Float, Device::Cpu)));
        assert_eq!(f32::try_from(zero).unwrap(), 0.0);
    }
}
