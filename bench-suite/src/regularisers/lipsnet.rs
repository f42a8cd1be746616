//! LipsNet (Song et al., "LipsNet: A Smooth and Robust Neural Network with
//! Adaptive Lipschitz Constant for High Accuracy Optimal Control", ICML 2023;
//! xjsong99/LipsNet `lipsnet.py`), as AIRLABkhu/ASAP's SAC runs it
//! (`sac/models/lips_sac.py`): SAC's actor becomes
//! `μ = K(s)·f(s)/(‖J_f(s)‖_F + ε)` ([`crate::nn::LipsNet`]), and the actor
//! loss gains `λ·mean_B K(s)²` on the batch's states, which keeps the
//! Lipschitz constant `K` from growing without bound.
//!
//! The constants are the ASAP code's for SAC (`LipsSAC`'s defaults): λ 1e-5,
//! ε 1e-4, `K_init` 50, `f` of SAC's hidden widths (ASAP: [256, 256], the
//! suite's SAC width), `K` of [32] (`tanh`, softplus output). Where the
//! ASAP code and the LipsNet paper differ — the code squashes LipsNet's
//! output by `tanh` before SB3's squashed Gaussian squashes it again — both
//! are settings ([`MeanSquash`]), the paper's the default. Where the suite
//! differs from both: SAC's `log σ` is the suite's (a `tanh`-bounded raw
//! value, as every SAC of the suite), read from `f`'s last hidden features as
//! SB3's `log_std` layer reads LipsNet's `forward_latent`.
use serde::{Deserialize, Serialize};
use tch::{Kind, Tensor};

use super::{Method, Policy, RegulariserKind, StateWindow};
use crate::nn::{LipsNetShape, MeanSquash};
use crate::setting::{self, SettingError};

/// LipsNet, as the suite runs it.
pub struct LipsNet;

/// Parameters of LipsNet.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LipsNetConfig {
    /// `λ` of `λ·mean K²` (ASAP's `lips_lam`; LipsNet's own default is 0.1).
    pub lambda: f64,
    /// `ε` of the normalisation (`lips_eps`).
    pub eps: f64,
    /// `K`'s starting value: added to its network's last bias (`lips_k_init`).
    pub k_init: f64,
    /// Hidden widths of the `K` network (`lips_k_size`).
    pub k_hidden: Vec<i64>,
    /// One Lipschitz constant for every state (LipsNet-G) instead of the
    /// network `K(s)` (LipsNet-L, ASAP's).
    pub global: bool,
    /// How the normalised output becomes the Gaussian's mean.
    pub mean: MeanSquash,
}

impl Default for LipsNetConfig {
    fn default() -> Self {
        Self { lambda: 1e-5, eps: 1e-4, k_init: 50.0, k_hidden: vec![32], global: false, mean: MeanSquash::Paper }
    }
}

impl Method for LipsNet {
    type Config = LipsNetConfig;
    const NAME: &'static str = "lipsnet";
    const LABEL: &'static str = "LipsNet";
    const COLOUR: (u8, u8, u8) = (23, 190, 207);
    const COMPARED_WITH: &'static [RegulariserKind] = &[RegulariserKind::Vanilla];
    /// Its `λ` weighs a penalty on `K`, not a smoothness term: a group's `lambda_t` axis leaves it alone.
    const WEIGHTED: bool = false;

    fn check(c: &LipsNetConfig) -> Result<(), SettingError> {
        setting::require(c.lambda.is_finite() && c.lambda >= 0.0, "lambda", || format!("λ is {}: it must be finite and not negative", c.lambda))?;
        setting::require(c.eps.is_finite() && c.eps > 0.0, "eps", || format!("ε is {}: it must be positive (it keeps the division finite)", c.eps))?;
        setting::require(c.k_init.is_finite(), "k_init", || format!("`k_init` is {}: it must be finite", c.k_init))?;
        setting::require(c.global || c.k_hidden.iter().all(|&w| w > 0), "k_hidden", || format!("`k_hidden` is {:?}: every width must be positive", c.k_hidden))
    }

    fn weight(c: &LipsNetConfig) -> f64 {
        c.lambda
    }

    fn with_weight(c: &LipsNetConfig, lambda: f64) -> LipsNetConfig {
        LipsNetConfig { lambda, ..c.clone() }
    }

    fn form_label(c: &LipsNetConfig) -> &'static str {
        match (c.global, c.mean) {
            (false, MeanSquash::Paper) => "local",
            (false, MeanSquash::Asap) => "local, ASAP's mean",
            (true, MeanSquash::Paper) => "global",
            (true, MeanSquash::Asap) => "global, ASAP's mean",
        }
    }

    /// The penalty's pass of the batch through the actor.
    fn policy_batches(_: &LipsNetConfig) -> f64 {
        1.0
    }

    /// Each pass also runs `J_f`'s `|A|` reverse passes, and its backward
    /// pass `|A|` more.
    fn actor_pass_cost(_: &LipsNetConfig, act_dim: usize) -> f64 {
        1.0 + 2.0 * act_dim as f64
    }

    fn lipsnet(c: &LipsNetConfig) -> Option<LipsNetShape> {
        Some(LipsNetShape { k_hidden: c.k_hidden.clone(), global: c.global, k_init: c.k_init, eps: c.eps, squash: c.mean })
    }

    /// `λ·mean_B K(s)²`, `K` the last column the actor shows the method.
    fn loss(c: &LipsNetConfig, policy: &Policy<'_>, states: &StateWindow<'_>, _: &mut impl rand::Rng) -> Option<Tensor> {
        let seen = (policy.online)(states.current);
        let k = seen.narrow(1, seen.size()[1] - 1, 1);
        Some(k.square().mean(Kind::Float) * c.lambda)
    }

    fn examples() -> Vec<LipsNetConfig> {
        // λ large enough that its gradient shows beside the policy's.
        let local = LipsNetConfig { lambda: 0.1, k_init: 1.5, k_hidden: vec![5], ..LipsNetConfig::default() };
        vec![local.clone(), LipsNetConfig { mean: MeanSquash::Asap, ..local.clone() }, LipsNetConfig { global: true, ..local }]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_penalty_is_lambda_times_the_mean_square_of_k() {
        // Two states seen as [a, K]: K = 2 and 4 → mean K² = 10, λ = 0.5 → 5.
        let seen = Tensor::from_slice(&[0.3f32, 2.0, -0.1, 4.0]).reshape([2, 2]);
        let online = |_: &Tensor| seen.shallow_clone();
        let policy = Policy { online: &online, target: None };
        let s = Tensor::zeros([2, 1], (Kind::Float, tch::Device::Cpu));
        let window = StateWindow { prev: None, current: &s, next: &s };
        let c = LipsNetConfig { lambda: 0.5, ..LipsNetConfig::default() };
        let loss = LipsNet::loss(&c, &policy, &window, &mut crate::nn::run_rng(0, 0)).unwrap();
        assert_eq!(f64::try_from(loss).unwrap(), 5.0);
    }

    #[test]
    fn its_settings_rules_name_the_key_that_breaks_them() {
        assert_eq!(LipsNet::check(&LipsNetConfig::default()), Ok(()));
        for (bad, key) in [
            (LipsNetConfig { eps: 0.0, ..LipsNetConfig::default() }, "eps"),
            (LipsNetConfig { lambda: -1.0, ..LipsNetConfig::default() }, "lambda"),
            (LipsNetConfig { k_hidden: vec![0], ..LipsNetConfig::default() }, "k_hidden"),
            (LipsNetConfig { k_init: f64::INFINITY, ..LipsNetConfig::default() }, "k_init"),
        ] {
            assert_eq!(LipsNet::check(&bad).unwrap_err().key, key);
        }
    }
}
