//! Flat parameters and their optimiser: every network's variables in one
//! buffer, Adam as PyTorch writes it in one pass over it, and clipping by
//! the global norm.
use tch::{Device, Kind, Tensor, nn};

use crate::checkpoint::{CheckpointError, StateVisitor};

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

    /// Its values and gradients, for a checkpoint.
    pub fn visit_state(&self, name: &str, v: &mut StateVisitor<'_>) -> Result<(), CheckpointError> {
        v.tensor(&format!("{name}.values"), &self.values)?;
        v.tensor(&format!("{name}.grads"), &self.grads)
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

    /// Its moments and step count, for a checkpoint.
    pub fn visit_state(&mut self, name: &str, v: &mut StateVisitor<'_>) -> Result<(), CheckpointError> {
        v.tensor(&format!("{name}.m"), &self.m)?;
        v.tensor(&format!("{name}.v"), &self.v)?;
        let mut t = u64::try_from(self.t).unwrap_or(0);
        v.count(&format!("{name}.t"), &mut t)?;
        self.t = i32::try_from(t).map_err(|_| CheckpointError::Mismatch(format!("`{name}.t` = {t} is out of range")))?;
        Ok(())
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
        // baseline x86-64 it runs them 4 wide, with AVX2 8 and AVX-512 16
        // wide, the same operations on every path.
        match super::isa::level() {
            // SAFETY: the CPU has the level's instructions (`isa::level`).
            #[cfg(target_arch = "x86_64")]
            super::isa::Level::Avx512 => unsafe { adam_loop_avx512(p, g, m, v, k, target) },
            // SAFETY: as above.
            #[cfg(target_arch = "x86_64")]
            super::isa::Level::Avx2 => unsafe { adam_loop_avx2(p, g, m, v, k, target) },
            _ => adam_loop(p, g, m, v, k, target),
        }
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

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn adam_loop_avx2(p: &mut [f32], g: &[f32], m: &mut [f32], v: &mut [f32], k: AdamConstants, target: Option<(&mut [f32], f32)>) {
    adam_loop(p, g, m, v, k, target);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nn::testing::{assert_close, flat};
    use crate::nn::{Mlp, run_rng};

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
