//! Action-smoothness regularisers, written once and used by every algorithm.
//!
//! An algorithm adds [`loss`] to its actor loss. The regulariser
//! sees the policy only through its *deterministic* action (for SAC `tanh` of
//! the mean, for deterministic actors the actor output), as both papers do.
//!
//! * [`RegulariserConfig::Vanilla`] — no term.
//! * [`CapsLoss`] (Mysore et al. 2021):
//!   `λ_T·‖π(s_t) − π(s_{t+1})‖₂ + λ_S·‖π(s_t) − π(s̃_t)‖₂`, `s̃_t ~ N(s_t, σ²)`.
//! * [`GradCapsLoss`] (Grad-CAPS, eq. of §III-B):
//!   `λ_T·‖Δa_t − Δa_{t+1}‖₂ · tanh(‖1/(δ_t + ε)‖₂)` with `Δa_t = a_t − a_{t−1}`,
//!   `δ_t = a_{t+1} − a_{t−1}` on the consecutive states `s_{t−1}, s_t, s_{t+1}`.
//!
//! Each term comes in the forms its public sources give, named by source:
//!
//! | regulariser | `reduction` | per-sample term | source |
//! |---|---|---|---|
//! | CAPS | `norm` (default) | `‖Δ‖₂` | the Grad-CAPS paper's text (eq. of §III-A; "λ_T = 1 as in CAPS") and the CAPS paper's equations |
//! | CAPS | `squared` | `½‖Δ‖₂²` | CAPS's own code: `λ·tf.nn.l2_loss(μ(s′) − μ(s)) / B`; AIRLABkhu/ASAP's CAPS (`0.5·mse`, which also averages over action dimensions) |
//! | Grad-CAPS | `norm` (default) | `‖Δa_t − Δa_{t+1}‖₂ · tanh(‖1/(δ_t + ε)‖₂)` | the Grad-CAPS paper's text and its table of loss examples (square roots written out) |
//! | Grad-CAPS | `squared` | `½‖Δa_t − Δa_{t+1}‖₂² · tanh(‖1/(δ_t + ε)‖₂)` | the paper's form squared as CAPS's code squares CAPS's (no Grad-CAPS code is public) |
//! | Grad-CAPS | `squared_elementwise` | `mean_i (Δa_t − Δa_{t+1})_i² · tanh(1/|δ_t + ε|_i)` | the element-wise reading |
//! | Grad-CAPS | `asap` | ASAP's element-wise form, whole ([`Reduction::Asap`]) | AIRLABkhu/ASAP's re-implementation |
//!
//! The norm forms' gradient keeps its size however small the change (a
//! total-variation penalty: it holds a constant policy still until the
//! critic's pull on the action exceeds `λ`); the squared forms' vanishes
//! with the change. Every per-sample term is averaged over the batch.
use rand::Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};
use tch::{Kind, Tensor};

// Not libtorch's `tanh`, whose bits depend on the CPU (see `nn::tanh`).
use crate::nn::tanh;
use crate::setting::{self, SettingError};

/// Which regulariser a run uses, by the names the YAML uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RegulariserKind {
    /// No smoothness term (the paper's "Baseline" / "Vanilla").
    Vanilla,
    /// CAPS.
    Caps,
    /// Grad-CAPS.
    GradCaps,
}

impl RegulariserKind {
    /// Every regulariser.
    pub const ALL: [RegulariserKind; 3] = [RegulariserKind::Vanilla, RegulariserKind::Caps, RegulariserKind::GradCaps];

    /// Name in YAML and result files.
    pub fn name(self) -> &'static str {
        match self {
            RegulariserKind::Vanilla => "vanilla",
            RegulariserKind::Caps => "caps",
            RegulariserKind::GradCaps => "grad_caps",
        }
    }

    /// Name in the paper's tables.
    pub fn paper_label(self) -> &'static str {
        match self {
            RegulariserKind::Vanilla => "Vanilla",
            RegulariserKind::Caps => "CAPS",
            RegulariserKind::GradCaps => "Grad-CAPS",
        }
    }
}

/// How CAPS reduces a difference of actions `Δ` (both terms).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CapsReduction {
    /// `‖Δ‖₂`: the Grad-CAPS paper's text.
    #[default]
    Norm,
    /// `½‖Δ‖₂² = ½ Σ_i Δ_i²`: CAPS's own code (`tf.nn.l2_loss`).
    Squared,
}

/// Parameters of CAPS.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CapsConfig {
    /// Temporal weight `λ_T` (the paper uses 1).
    pub lambda_t: f64,
    /// Spatial weight `λ_S`. The Grad-CAPS paper omits the spatial term
    /// ("λ_S is ignored in this paper"), hence 0 by default.
    pub lambda_s: f64,
    /// Standard deviation `σ` of the state perturbation `s̃ ~ N(s, σ²)`.
    pub sigma: f64,
    /// Norm (the paper's text, the default) or half its square (CAPS's code).
    #[serde(skip_serializing_if = "CapsReduction::is_norm")]
    pub reduction: CapsReduction,
}

impl CapsReduction {
    /// The default, which a result file leaves out (so that result files
    /// written before the choice existed keep their specs).
    fn is_norm(&self) -> bool {
        *self == CapsReduction::Norm
    }
}

impl CapsConfig {
    /// The rules of CAPS's settings (keys of `caps:`); `λ_T` is checked where
    /// the grid sets it.
    pub fn check(&self) -> Result<(), SettingError> {
        setting::non_negative("sigma", "σ", self.sigma)
    }
}

impl Default for CapsConfig {
    fn default() -> Self {
        Self { lambda_t: 1.0, lambda_s: 0.0, sigma: 0.05, reduction: CapsReduction::Norm }
    }
}

/// How Grad-CAPS normalises the change of action change by the displacement.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Normalisation {
    /// The paper's final form: `‖Δa_t − Δa_{t+1}‖ · tanh(‖1/(δ_t + ε)‖)`.
    Tanh,
    /// The paper's intermediate form `‖(Δa_t − Δa_{t+1}) / (δ_t + ε)‖`
    /// (the "with normalization" column of its table of loss examples).
    Divide,
    /// No displacement normalisation: `‖Δa_t − Δa_{t+1}‖` (the ablation).
    None,
}

/// How the per-sample difference is reduced.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reduction {
    /// The paper: the Euclidean norm over action dimensions.
    Norm,
    /// Half the square of the paper's norm, `½‖Δa_t − Δa_{t+1}‖²`, weighted
    /// as the chosen normalisation weights the norm (for `tanh`:
    /// `tanh(‖1/(δ_t + ε)‖)`): the paper's form squared as CAPS's code
    /// squares CAPS's (for `divide`: `½‖(Δa_t − Δa_{t+1})/(δ_t + ε)‖²`).
    Squared,
    /// The element-wise square, weighted element-wise by the chosen
    /// normalisation (`tanh(1/|δ + ε|)` for `tanh`), averaged over dimensions.
    SquaredElementwise,
    /// AIRLABkhu/ASAP's form, whole:
    /// `½ · (2a_t − a_{t+1} − a_{t−1})² · tanh((1/(a_{t+1} − a_{t−1} + ε))²)`
    /// element-wise, the weight detached, averaged over dimensions (and then
    /// the batch). It differs from the paper's form in four places: the ½,
    /// the square (not the norm) inside tanh, `ε` added to the signed `δ` as
    /// is (ASAP uses `ε = 1e-4`; set `epsilon` to match), and the detached
    /// weight. `normalisation` and `detach_weight` do not apply to it.
    Asap,
}

/// Parameters of Grad-CAPS.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GradCapsConfig {
    /// Temporal weight `λ_T` (the paper uses 1).
    pub lambda_t: f64,
    /// `ε` that keeps the displacement away from zero before dividing:
    /// `δ_t + ε·sgn(δ_t)` (with `sgn(0) = 1`), which is the paper's `δ_t + ε`
    /// for `δ_t ≥ 0`. Adding `ε` to a negative `δ_t` as written would make
    /// the denominator vanish at `δ_t = −ε`, and the backward pass NaN.
    pub epsilon: f64,
    /// Displacement normalisation (default: the paper's tanh form).
    pub normalisation: Normalisation,
    /// Norm (paper) or squared element-wise form.
    pub reduction: Reduction,
    /// Stop the gradient through the normalisation weight, so it only scales
    /// the loss (a variant of public re-implementations; the paper keeps it).
    pub detach_weight: bool,
}

impl GradCapsConfig {
    /// The rules of Grad-CAPS's settings (keys of `grad_caps:`).
    pub fn check(&self) -> Result<(), SettingError> {
        setting::require(self.epsilon.is_finite() && self.epsilon > 0.0, "epsilon", || {
            format!("ε is {}: it must be positive and finite (it keeps the normalisation away from 0/0)", self.epsilon)
        })
    }
}

impl Default for GradCapsConfig {
    fn default() -> Self {
        Self { lambda_t: 1.0, epsilon: 1e-6, normalisation: Normalisation::Tanh, reduction: Reduction::Norm, detach_weight: false }
    }
}

/// The regulariser of one run, with its parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum RegulariserConfig {
    /// No smoothness term.
    Vanilla,
    /// CAPS.
    Caps(CapsConfig),
    /// Grad-CAPS.
    GradCaps(GradCapsConfig),
}

impl RegulariserConfig {
    /// Which regulariser this is.
    pub fn kind(&self) -> RegulariserKind {
        match self {
            RegulariserConfig::Vanilla => RegulariserKind::Vanilla,
            RegulariserConfig::Caps(_) => RegulariserKind::Caps,
            RegulariserConfig::GradCaps(_) => RegulariserKind::GradCaps,
        }
    }

    /// Its settings' own rules (keys of its section).
    pub fn check(&self) -> Result<(), SettingError> {
        match self {
            RegulariserConfig::Vanilla => Ok(()),
            RegulariserConfig::Caps(c) => c.check(),
            RegulariserConfig::GradCaps(c) => c.check(),
        }
    }

    /// `λ_T`, where the regulariser has one.
    pub fn lambda_t(&self) -> Option<f64> {
        match self {
            RegulariserConfig::Vanilla => None,
            RegulariserConfig::Caps(c) => Some(c.lambda_t),
            RegulariserConfig::GradCaps(c) => Some(c.lambda_t),
        }
    }

    /// The form of the smoothness loss in words (`norm`, `squared`, …), where there is one.
    pub fn form_label(&self) -> Option<&'static str> {
        match self {
            RegulariserConfig::Vanilla => None,
            RegulariserConfig::Caps(c) => Some(match c.reduction {
                CapsReduction::Norm => "norm",
                CapsReduction::Squared => "squared",
            }),
            RegulariserConfig::GradCaps(c) => Some(match c.reduction {
                Reduction::Norm => "norm",
                Reduction::Squared => "squared",
                Reduction::SquaredElementwise => "squared element-wise",
                Reduction::Asap => "ASAP's",
            }),
        }
    }

    /// Whether the loss needs `s_{t−1}`, i.e. the replay must sample triples.
    pub fn needs_previous_state(&self) -> bool {
        matches!(self, RegulariserConfig::GradCaps(_))
    }
}

/// Consecutive states of one episode, batched `[B, obs_dim]`.
pub struct StateWindow<'a> {
    /// `s_{t−1}`; present when [`RegulariserConfig::needs_previous_state`].
    pub prev: Option<&'a Tensor>,
    /// `s_t`.
    pub current: &'a Tensor,
    /// `s_{t+1}`.
    pub next: &'a Tensor,
}

/// The regulariser term of the actor loss, or `None` for Vanilla.
///
/// `policy` maps a batch of states to the policy's deterministic actions.
/// The three (or two) batches go through it as one concatenated forward pass.
pub fn loss(config: &RegulariserConfig, policy: &dyn Fn(&Tensor) -> Tensor, states: &StateWindow<'_>, rng: &mut impl Rng) -> Option<Tensor> {
    match config {
        RegulariserConfig::Vanilla => None,
        RegulariserConfig::Caps(c) => Some(CapsLoss(c).compute(policy, states, rng)),
        RegulariserConfig::GradCaps(c) => {
            let prev = states.prev.expect("Grad-CAPS needs s_{t-1}: sample the replay with previous states");
            let b = states.current.size()[0];
            let actions = policy(&Tensor::cat(&[prev, states.current, states.next], 0));
            let parts = actions.split(b, 0);
            Some(GradCapsLoss(c).of_actions(&parts[0], &parts[1], &parts[2]))
        }
    }
}

/// CAPS with its parameters.
pub struct CapsLoss<'a>(pub &'a CapsConfig);

impl CapsLoss<'_> {
    fn compute(&self, policy: &dyn Fn(&Tensor) -> Tensor, s: &StateWindow<'_>, rng: &mut impl Rng) -> Tensor {
        let c = self.0;
        let b = s.current.size()[0];
        if c.lambda_s == 0.0 {
            let actions = policy(&Tensor::cat(&[s.current, s.next], 0));
            let parts = actions.split(b, 0);
            return self.temporal(&parts[0], &parts[1]) * c.lambda_t;
        }
        let perturbed = s.current + gaussian_like(s.current, c.sigma, rng);
        let actions = policy(&Tensor::cat(&[s.current, s.next, &perturbed], 0));
        let parts = actions.split(b, 0);
        self.temporal(&parts[0], &parts[1]) * c.lambda_t + self.per_sample(&parts[0], &parts[2]).mean(Kind::Float) * c.lambda_s
    }

    /// `mean_B ‖a_t − a_{t+1}‖₂` (or `mean_B ½‖a_t − a_{t+1}‖₂²`), unweighted.
    pub fn temporal(&self, a_t: &Tensor, a_next: &Tensor) -> Tensor {
        self.per_sample(a_t, a_next).mean(Kind::Float)
    }

    /// The reduced difference of each sample, shape `[B]`.
    pub fn per_sample(&self, a: &Tensor, b: &Tensor) -> Tensor {
        match self.0.reduction {
            CapsReduction::Norm => pairwise_norm(a, b),
            CapsReduction::Squared => half_squared_norm(&(a - b)),
        }
    }
}

/// Grad-CAPS with its parameters.
pub struct GradCapsLoss<'a>(pub &'a GradCapsConfig);

impl GradCapsLoss<'_> {
    /// `λ_T · mean_B L_temp` from the actions on `s_{t−1}, s_t, s_{t+1}`.
    pub fn of_actions(&self, a_prev: &Tensor, a_t: &Tensor, a_next: &Tensor) -> Tensor {
        let per_sample = self.per_sample(a_prev, a_t, a_next);
        per_sample.mean(per_sample.kind()) * self.0.lambda_t
    }

    /// The unweighted `L_temp` of each sample, shape `[B]`.
    pub fn per_sample(&self, a_prev: &Tensor, a_t: &Tensor, a_next: &Tensor) -> Tensor {
        let c = self.0;
        let delta_a_t = a_t - a_prev; // Δa_t
        let delta_a_next = a_next - a_t; // Δa_{t+1}
        let change = &delta_a_t - &delta_a_next;
        let displacement = a_next - a_prev; // δ_t = Δa_{t+1} + Δa_t
        if c.reduction == Reduction::Asap {
            let weight = tanh(&(displacement + c.epsilon).reciprocal().square()).detach();
            return (change.square() * weight * 0.5).mean_dim(-1, false, change.kind());
        }
        // δ_t + ε·sgn(δ_t): |δ_t + ε·sgn(δ_t)| ≥ ε, so 1/(…) stays finite.
        let away_from_zero = displacement.ge(0.0).to_kind(displacement.kind()) * 2.0 - 1.0;
        let shifted = &displacement + away_from_zero * c.epsilon;
        let maybe_detach = |w: Tensor| if c.detach_weight { w.detach() } else { w };
        match (c.reduction, c.normalisation) {
            (Reduction::Norm, Normalisation::None) => vector_norm(&change),
            (Reduction::Norm, Normalisation::Divide) => vector_norm(&(&change / maybe_detach(shifted))),
            (Reduction::Norm, Normalisation::Tanh) => vector_norm(&change) * maybe_detach(tanh(&vector_norm(&shifted.reciprocal()))),
            (Reduction::Squared, Normalisation::None) => half_squared_norm(&change),
            (Reduction::Squared, Normalisation::Divide) => half_squared_norm(&(&change / maybe_detach(shifted))),
            (Reduction::Squared, Normalisation::Tanh) => half_squared_norm(&change) * maybe_detach(tanh(&vector_norm(&shifted.reciprocal()))),
            (Reduction::SquaredElementwise | Reduction::Asap, n) => {
                let sq = change.square();
                let weighted = match n {
                    Normalisation::None => sq,
                    Normalisation::Divide => sq * maybe_detach(shifted.square().reciprocal()),
                    Normalisation::Tanh => sq * maybe_detach(tanh(&shifted.abs().reciprocal())),
                };
                weighted.mean_dim(-1, false, change.kind())
            }
        }
    }
}

/// `‖x‖₂` over the last dimension (the action dimensions).
fn vector_norm(x: &Tensor) -> Tensor {
    x.norm_scalaropt_dim(2.0, [-1i64].as_slice(), false)
}

fn pairwise_norm(a: &Tensor, b: &Tensor) -> Tensor {
    vector_norm(&(a - b))
}

/// `½‖x‖₂² = ½ Σ_i x_i²` over the last dimension.
fn half_squared_norm(x: &Tensor) -> Tensor {
    x.square().sum_dim_intlist(-1, false, x.kind()) * 0.5
}

/// `N(0, σ²)` noise shaped like `like`, drawn from the run's own RNG (never
/// from libtorch's process-wide generator, so runs sharing a process stay
/// deterministic).
pub fn gaussian_like(like: &Tensor, sigma: f64, rng: &mut impl Rng) -> Tensor {
    let shape = like.size();
    let n: i64 = shape.iter().product();
    let v: Vec<f32> = (0..n).map(|_| (rng.sample::<f64, _>(StandardNormal) * sigma) as f32).collect();
    Tensor::from_slice(&v).reshape(&shape).to_device(like.device())
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn t(v: &[f32]) -> Tensor {
        Tensor::from_slice(v).reshape([v.len() as i64, 1])
    }

    fn grad_caps(normalisation: Normalisation) -> GradCapsConfig {
        GradCapsConfig { epsilon: 0.0, normalisation, ..GradCapsConfig::default() }
    }

    /// The paper's table of loss examples: (a_{t-1}, a_t, a_{t+1}) sequences whose
    /// action changes are (15, −10), (3, −2), (15, 10), (3, 2).
    const EXAMPLES: [[f32; 3]; 4] = [[0.0, 15.0, 5.0], [0.0, 3.0, 1.0], [0.0, 15.0, 25.0], [0.0, 3.0, 5.0]];

    fn per_sample(cfg: &GradCapsConfig) -> Vec<f64> {
        let col = |i: usize| t(&EXAMPLES.map(|e| e[i]));
        let out = GradCapsLoss(cfg).per_sample(&col(0), &col(1), &col(2));
        Vec::<f64>::try_from(out.to_kind(Kind::Double)).unwrap()
    }

    fn assert_close(got: &[f64], want: &[f64]) {
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 1e-5, "got {got:?}, want {want:?}");
        }
    }

    #[test]
    fn paper_table_without_normalisation() {
        let want = [625f64.sqrt(), 25f64.sqrt(), 25f64.sqrt(), 1f64.sqrt()];
        assert_close(&per_sample(&grad_caps(Normalisation::None)), &want);
    }

    #[test]
    fn paper_table_with_normalisation_before_tanh() {
        let want = [25f64.sqrt(), 25f64.sqrt(), (1.0f64 / 25.0).sqrt(), (1.0f64 / 25.0).sqrt()];
        assert_close(&per_sample(&grad_caps(Normalisation::Divide)), &want);
    }

    #[test]
    fn paper_form_weights_by_tanh_of_inverse_displacement() {
        // δ = 5, 1, 25, 5 → weight tanh(1/δ).
        let want = [25.0 * (0.2f64).tanh(), 5.0 * 1f64.tanh(), 5.0 * (0.04f64).tanh(), 1.0 * (0.2f64).tanh()];
        assert_close(&per_sample(&grad_caps(Normalisation::Tanh)), &want);
    }

    #[test]
    fn constant_velocity_costs_nothing() {
        let cfg = GradCapsConfig::default();
        let (a0, a1, a2) = (t(&[0.1, -0.3]), t(&[0.3, -0.2]), t(&[0.5, -0.1]));
        let loss = f64::try_from(GradCapsLoss(&cfg).of_actions(&a0, &a1, &a2)).unwrap();
        assert!(loss.abs() < 1e-6, "{loss}");
    }

    #[test]
    fn zigzag_and_ramp_tell_caps_and_grad_caps_apart() {
        // Same step size 0.2: a zigzag 0, .2, 0 and a ramp 0, .2, .4.
        let caps = CapsConfig::default();
        let zig = (t(&[0.0]), t(&[0.2]), t(&[0.0]));
        let ramp = (t(&[0.0]), t(&[0.2]), t(&[0.4]));
        let caps_loss = |s: &(Tensor, Tensor, Tensor)| {
            // CAPS sees the pairs (a_{t-1}, a_t) and (a_t, a_{t+1}).
            f64::try_from(CapsLoss(&caps).temporal(&s.0, &s.1) + CapsLoss(&caps).temporal(&s.1, &s.2)).unwrap()
        };
        assert!((caps_loss(&zig) - caps_loss(&ramp)).abs() < 1e-7);
        let g = GradCapsConfig::default();
        let gc = |s: &(Tensor, Tensor, Tensor)| f64::try_from(GradCapsLoss(&g).of_actions(&s.0, &s.1, &s.2)).unwrap();
        assert!(gc(&zig) > 0.3, "zigzag must be penalised: {}", gc(&zig));
        assert!(gc(&ramp) < 1e-6, "a steady ramp must not be: {}", gc(&ramp));
    }

    #[test]
    fn squared_and_detached_variants() {
        let sq = GradCapsConfig { reduction: Reduction::SquaredElementwise, epsilon: 0.0, ..GradCapsConfig::default() };
        // Zigzag 0, 3, 1: change 3 − (−2) = 5, δ = 1 → 25 · tanh(1).
        let v = f64::try_from(GradCapsLoss(&sq).of_actions(&t(&[0.0]), &t(&[3.0]), &t(&[1.0]))).unwrap();
        assert!((v - 25.0 * 1f64.tanh()).abs() < 1e-4, "{v}");

        // Detaching the weight keeps the value but changes the gradient.
        let value_and_grad = |detach: bool| {
            let cfg = GradCapsConfig { detach_weight: detach, ..GradCapsConfig::default() };
            let a_next = Tensor::from_slice(&[1.0f32]).reshape([1, 1]).set_requires_grad(true);
            let l = GradCapsLoss(&cfg).of_actions(&t(&[0.0]), &t(&[3.0]), &a_next);
            l.backward();
            (f64::try_from(&l).unwrap(), f64::try_from(a_next.grad()).unwrap())
        };
        let (v0, g0) = value_and_grad(false);
        let (v1, g1) = value_and_grad(true);
        assert!((v0 - v1).abs() < 1e-6);
        assert!((g0 - g1).abs() > 1e-3, "{g0} vs {g1}");
    }

    fn d(v: &[f64]) -> Tensor {
        Tensor::from_slice(v).reshape([v.len() as i64, 1])
    }

    fn value(cfg: &GradCapsConfig, a: [f64; 3]) -> f64 {
        f64::try_from(GradCapsLoss(cfg).per_sample(&d(&[a[0]]), &d(&[a[1]]), &d(&[a[2]])).sum(Kind::Double)).unwrap()
    }

    #[test]
    fn asap_form_by_hand_in_each_of_its_four_differences() {
        let asap = GradCapsConfig { reduction: Reduction::Asap, epsilon: 1e-4, ..GradCapsConfig::default() };
        let sq = GradCapsConfig { reduction: Reduction::SquaredElementwise, epsilon: 1e-4, ..GradCapsConfig::default() };
        // 0, 3, 2: change 2·3 − 2 − 0 = 4, δ = 2.
        let want = 0.5 * 16.0 * (1.0 / (2.0f64 + 1e-4).powi(2)).tanh();
        assert!((value(&asap, [0.0, 3.0, 2.0]) - want).abs() < 1e-12, "{}", value(&asap, [0.0, 3.0, 2.0]));
        // The ½ and the square inside tanh: the element-wise form has 16 · tanh(1/2.0001).
        let elementwise = 16.0 * (1.0 / (2.0f64 + 1e-4)).tanh();
        assert!((value(&sq, [0.0, 3.0, 2.0]) - elementwise).abs() < 1e-12);
        assert!((want / elementwise - 0.5 * (0.25f64).tanh() / 0.5f64.tanh()).abs() < 1e-3);
        // ε on the signed δ: 1, 1, 0 has change 1 and δ = −1, weighted by
        // tanh(1/(−1 + ε)²), not tanh(1/(−1 − ε)²).
        let neg = 0.5 * (1.0 / (-1.0f64 + 1e-4).powi(2)).tanh();
        assert!((value(&asap, [1.0, 1.0, 0.0]) - neg).abs() < 1e-12);
        assert!((value(&asap, [1.0, 1.0, 0.0]) - 0.5 * (1.0 / (-1.0f64 - 1e-4).powi(2)).tanh()).abs() > 1e-6);
        // The weight is detached: the gradient is that of ½ w · change² with w constant.
        let a_next = d(&[2.0]).set_requires_grad(true);
        GradCapsLoss(&asap).of_actions(&d(&[0.0]), &d(&[3.0]), &a_next).backward();
        let w = (1.0 / (2.0f64 + 1e-4).powi(2)).tanh();
        // ∂/∂a_{t+1} of ½ w (2a_t − a_{t+1} − a_{t−1})² = −w · change.
        let g = f64::try_from(a_next.grad().sum(Kind::Double)).unwrap();
        assert!((g - -w * 4.0).abs() < 1e-9, "{g} vs {}", -w * 4.0);
    }

    #[test]
    fn a_displacement_of_minus_epsilon_has_a_finite_gradient() {
        // δ = a_{t+1} − a_{t−1} = −ε exactly: δ + ε would be 0.
        for normalisation in [Normalisation::Tanh, Normalisation::Divide] {
            for reduction in [Reduction::Norm, Reduction::SquaredElementwise] {
                let cfg = GradCapsConfig { epsilon: 0.25, normalisation, reduction, ..GradCapsConfig::default() };
                let a_prev = d(&[0.5]).set_requires_grad(true);
                let a_t = d(&[1.0]).set_requires_grad(true);
                let a_next = d(&[0.25]).set_requires_grad(true);
                let l = GradCapsLoss(&cfg).of_actions(&a_prev, &a_t, &a_next);
                l.backward();
                let v = f64::try_from(&l).unwrap();
                assert!(v.is_finite(), "{normalisation:?} {reduction:?}: {v}");
                for g in [a_prev.grad(), a_t.grad(), a_next.grad()] {
                    assert!(f64::try_from(g.sum(Kind::Double)).unwrap().is_finite(), "{normalisation:?} {reduction:?}");
                }
                // |δ − ε| = 0.5 is what the weight sees: tanh(1/0.5) for the norm form.
                if (normalisation, reduction) == (Normalisation::Tanh, Reduction::Norm) {
                    let change: f64 = (1.0 - 0.5) - (0.25 - 1.0);
                    assert!((v - change * 2f64.tanh()).abs() < 1e-12, "{v}");
                }
            }
        }
    }

    #[test]
    fn gradient_is_finite_where_actions_coincide() {
        let cfg = GradCapsConfig::default();
        let a = Tensor::zeros([4, 2], (Kind::Float, tch::Device::Cpu)).set_requires_grad(true);
        let l = GradCapsLoss(&cfg).of_actions(&a, &a, &a);
        l.backward();
        let g = a.grad();
        assert!(bool::try_from(g.isfinite().all()).unwrap());
    }

    /// Value and `∂/∂a_{t+1}` of a CAPS term on `a_t = (0, 0)`, `a_{t+1} = (3, 4)`.
    fn caps_value_and_grad(reduction: CapsReduction) -> (f64, Vec<f64>) {
        let cfg = CapsConfig { reduction, ..CapsConfig::default() };
        let a_t = Tensor::from_slice(&[0.0f64, 0.0]).reshape([1, 2]);
        let a_next = Tensor::from_slice(&[3.0f64, 4.0]).reshape([1, 2]).set_requires_grad(true);
        let l = CapsLoss(&cfg).temporal(&a_t, &a_next);
        l.backward();
        (f64::try_from(&l).unwrap(), Vec::<f64>::try_from(a_next.grad().flatten(0, -1)).unwrap())
    }

    #[test]
    fn caps_norm_and_squared_forms_by_hand() {
        // ‖(3, 4)‖ = 5, with gradient (3, 4)/5: a unit vector however small Δ is.
        let (v, g) = caps_value_and_grad(CapsReduction::Norm);
        assert_close(&[v], &[5.0]);
        assert_close(&g, &[0.6, 0.8]);
        // CAPS's code: ½‖Δ‖² = 12.5, with gradient Δ itself.
        let (v, g) = caps_value_and_grad(CapsReduction::Squared);
        assert_close(&[v], &[12.5]);
        assert_close(&g, &[3.0, 4.0]);
        // The batch mean: two one-dimensional samples, Δ = 3 and Δ = 1.
        let cfg = CapsConfig { reduction: CapsReduction::Squared, ..CapsConfig::default() };
        let v = f64::try_from(CapsLoss(&cfg).temporal(&d(&[0.0, 0.0]), &d(&[3.0, 1.0]))).unwrap();
        assert_close(&[v], &[(4.5 + 0.5) / 2.0]);
    }

    #[test]
    fn grad_caps_squared_form_by_hand() {
        // The paper's table, squared and halved: ½·25²·tanh(1/5), ½·5²·tanh(1), ½·5²·tanh(1/25), ½·tanh(1/5).
        let sq = |n| GradCapsConfig { reduction: Reduction::Squared, ..grad_caps(n) };
        let want = [0.5 * 625.0 * (0.2f64).tanh(), 0.5 * 25.0 * 1f64.tanh(), 0.5 * 25.0 * (0.04f64).tanh(), 0.5 * (0.2f64).tanh()];
        assert_close(&per_sample(&sq(Normalisation::Tanh)), &want);
        assert_close(&per_sample(&sq(Normalisation::None)), &[312.5, 12.5, 12.5, 0.5]);
        assert_close(&per_sample(&sq(Normalisation::Divide)), &[12.5, 12.5, 0.5 / 25.0, 0.5 / 25.0]);
        // ∂/∂a_{t+1} on 0, 3, 1 (ε = 0): c = 2a_t − a_{t−1} − a_{t+1} = 5, δ = 1,
        // L = ½c²·tanh(1/δ): ∂L/∂a_{t+1} = −c·tanh(1) + ½c²·(1 − tanh²(1))·(−1/δ²).
        let cfg = sq(Normalisation::Tanh);
        let a_next = d(&[1.0]).set_requires_grad(true);
        GradCapsLoss(&cfg).of_actions(&d(&[0.0]), &d(&[3.0]), &a_next).backward();
        let t = 1f64.tanh();
        let want = -5.0 * t - 12.5 * (1.0 - t * t);
        let g = f64::try_from(a_next.grad().sum(Kind::Double)).unwrap();
        assert!((g - want).abs() < 1e-9, "{g} vs {want}");
    }

    #[test]
    fn an_unknown_reduction_names_the_choices() {
        let err = serde_json::from_str::<CapsConfig>(r#"{"reduction": "cube"}"#).unwrap_err().to_string();
        assert!(err.contains("norm") && err.contains("squared"), "{err}");
        let err = serde_json::from_str::<GradCapsConfig>(r#"{"reduction": "cube"}"#).unwrap_err().to_string();
        assert!(["norm", "squared", "squared_elementwise", "asap"].iter().all(|c| err.contains(c)), "{err}");
    }

    #[test]
    fn caps_spatial_term_uses_the_run_rng() {
        let cfg = RegulariserConfig::Caps(CapsConfig { lambda_t: 0.0, lambda_s: 1.0, sigma: 0.1, ..CapsConfig::default() });
        let s = Tensor::zeros([8, 2], (Kind::Float, tch::Device::Cpu));
        let identity = |x: &Tensor| x.shallow_clone();
        let window = StateWindow { prev: None, current: &s, next: &s };
        let run = |seed| {
            let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
            f64::try_from(loss(&cfg, &identity, &window, &mut rng).unwrap()).unwrap()
        };
        assert_eq!(run(1), run(1));
        assert_ne!(run(1), run(2));
        // E‖N(0, σ²I₂)‖ = σ·√(π/2) ≈ 0.125; 8 samples stay well within (0.03, 0.3).
        assert!((0.03..0.3).contains(&run(1)), "{}", run(1));
    }
}
