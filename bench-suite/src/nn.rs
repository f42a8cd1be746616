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
    net: Mlp,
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
        self.bounds.apply(&self.net.forward(obs).tanh())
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
}

impl Critic {
    /// Builds the critic under `path`.
    pub fn new(path: &nn::Path<'_>, obs_dim: i64, act_dim: i64, hidden: &[i64], outputs: i64, rng: &mut RunRng) -> Self {
        Self { net: Mlp::new(path, obs_dim + act_dim, hidden, outputs, rng) }
    }

    /// `Q(s, a)`, `[B, outputs]`.
    pub fn forward(&self, obs: &Tensor, action: &Tensor) -> Tensor {
        self.net.forward(&Tensor::cat(&[obs, action], -1))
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
}

/// A network and its target copy, each in its own variable store.
pub struct WithTarget<N> {
    /// The online network.
    pub online: N,
    /// Its variables.
    pub vs: nn::VarStore,
    /// The target network (frozen; moved by [`WithTarget::soft_update`]).
    pub target: N,
    /// Its variables.
    pub target_vs: nn::VarStore,
}

impl<N> WithTarget<N> {
    /// Builds the online network and a target initialised to the same values.
    pub fn new(device: Device, rng: &mut RunRng, build: impl Fn(&nn::VarStore, &mut RunRng) -> N) -> Result<Self, tch::TchError> {
        let vs = nn::VarStore::new(device);
        let online = build(&vs, rng);
        let mut target_vs = nn::VarStore::new(device);
        let target = build(&target_vs, rng);
        target_vs.copy(&vs)?;
        target_vs.freeze();
        Ok(Self { online, vs, target, target_vs })
    }

    /// `target ← τ·online + (1 − τ)·target`.
    pub fn soft_update(&mut self, tau: f64) {
        soft_update(&mut self.target_vs, &self.vs, tau);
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

/// Mean-squared error, averaged over the batch.
pub fn mse(x: &Tensor, target: &Tensor) -> Tensor {
    x.mse_loss(target, tch::Reduction::Mean)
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
