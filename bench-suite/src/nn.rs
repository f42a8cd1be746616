//! Network pieces shared by every algorithm: an MLP, target-network updates,
//! and the run's random number generator.
//!
//! **Invariant:** nothing here draws from libtorch's process-wide generator.
//! Weights are initialised from the run's own [`RunRng`], so runs sharing a
//! process (threads of a sweep, tests) stay bit-for-bit deterministic.
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use tch::{Device, Kind, Tensor, nn};

/// The per-run random number generator (PCG-64, seeded from the run's seed).
pub type RunRng = Pcg64;

/// A fresh generator for `seed`, optionally split by `stream` so that the
/// environment, exploration and learner draw independent sequences.
pub fn run_rng(seed: u64, stream: u64) -> RunRng {
    Pcg64::seed_from_u64(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ stream)
}

/// Activation between hidden layers.
#[derive(Debug, Clone, Copy)]
pub enum Activation {
    /// `max(0, x)`.
    Relu,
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

    /// The forward pass.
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
}

fn uniform(shape: &[i64], bound: f64, rng: &mut RunRng) -> Tensor {
    let n: i64 = shape.iter().product();
    let v: Vec<f32> = (0..n).map(|_| rng.random_range(-bound..bound) as f32).collect();
    Tensor::from_slice(&v).reshape(shape)
}

/// Polyak averaging `target ← τ·online + (1 − τ)·target`, variable by name.
pub fn soft_update(target: &mut nn::VarStore, online: &nn::VarStore, tau: f64) {
    tch::no_grad(|| {
        let online = online.variables();
        for (name, mut t) in target.variables() {
            let o = &online[&name];
            t.copy_(&(o * tau + &t * (1.0 - tau)));
        }
    });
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
        let online = nn::VarStore::new(Device::Cpu);
        let mut target = nn::VarStore::new(Device::Cpu);
        let _ = online.root().var("w", &[1], nn::Init::Const(1.0));
        let _ = target.root().var("w", &[1], nn::Init::Const(0.0));
        soft_update(&mut target, &online, 0.25);
        let w = f64::try_from(&target.variables()["w"]).unwrap();
        assert!((w - 0.25).abs() < 1e-7);
    }
}
