//! Action-smoothness regularisers, written once and used by every algorithm.
//!
//! An algorithm adds [`loss`] to its actor loss. The regulariser
//! sees the policy only through its *deterministic* action (for SAC `tanh` of
//! the mean, for deterministic actors the actor output), as both papers do.
//!
//! A method is one file of this folder: a [`Method`] that declares
//! everything the suite needs of it (its YAML name and settings, its
//! label and colour, the comparisons it takes part in, its cost in actor
//! batches, its loss, what it changes in the actor), and one line of
//! [`registered_methods!`] below that registers it, which also makes its
//! settings section (`caps:`, `grad_caps:`, …) in `config/schema.rs`; the
//! compiler finds every other place.
//!
//! * [`RegulariserConfig::Vanilla`] — no term.
//! * [`CapsLoss`] (Mysore et al. 2021):
//!   `λ_T·‖π(s_t) − π(s_{t+1})‖₂ + λ_S·‖π(s_t) − π(s̃_t)‖₂`, `s̃_t ~ N(s_t, σ²)`.
//! * [`L2c2Loss`] (Kobayashi 2022, as ASAP's code runs it): a neighbour `s̄`
//!   in the box the transition `s → s′` spans, and `λ_π(s̄)·½‖π(s) − π(s̄)‖₂²`
//!   with a weight between its bounds.
//! * [`AsapLoss`] (Kwak & Hwang 2026, as its SAC code runs it): a predictor
//!   head and a Polyak copy of the actor, `λ_T·L_T + λ_S·L_S + λ_P·L_P`.
//! * [`SpectralNormMethod`] (Miyato et al. 2018, as PyTorch's
//!   `spectral_norm`): no term; the actor's output layer (or every layer)
//!   divided by its largest singular value.
//! * [`LipsNet`] (Song et al. 2023, as ASAP's SAC code runs it): the actor
//!   `K(s)·f(s)/(‖J_f(s)‖_F + ε)` and the term `λ·mean K(s)²`.
//! * [`GradCapsLoss`] (Grad-CAPS, eq. of §III-B):
//!   `λ_T·‖Δa_t − Δa_{t+1}‖₂ · tanh(‖1/(δ_t + ε)‖₂)` with `Δa_t = a_t − a_{t−1}`,
//!   `δ_t = a_{t+1} − a_{t−1}` on the consecutive states `s_{t−1}, s_t, s_{t+1}`.
//!
//! Each term comes in the forms its public sources give, named by source:
//!
//! | regulariser | `reduction` | per-sample term | source |
//! |---|---|---|---|
//! | CAPS | `norm` (default) | `‖Δ‖₂` | the Grad-CAPS paper's text (eq. of §III-A; "λ_T = 1 as in CAPS") and the CAPS paper's equations |
//! | CAPS | `squared` | `½‖Δ‖₂²` | CAPS's own code: `λ·tf.nn.l2_loss(μ(s′) − μ(s)) / B` |
//! | CAPS | `asap` | `½·mean_i Δ_i²` | AIRLABkhu/ASAP's CAPS (`sac/models/caps_sac.py`: `0.5·mse_loss`, which also averages over action dimensions), both terms |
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
use tch::Tensor;

pub use crate::nn::{LipsNetShape, NormalisedLayers};
use crate::setting::SettingError;

mod asap;
mod caps;
mod grad_caps;
mod l2c2;
mod lipsnet;
mod spectral_norm;

pub use asap::{Asap, AsapConfig, AsapLoss, AsapTemporal};
pub use caps::{Caps, CapsConfig, CapsLoss, CapsReduction};
pub use grad_caps::{GradCaps, GradCapsConfig, GradCapsLoss, Normalisation, Reduction};
pub use l2c2::{L2c2, L2c2Config, L2c2Loss};
pub use lipsnet::{LipsNet, LipsNetConfig};
pub use spectral_norm::{SpectralNormConfig, SpectralNormMethod};

/// What the suite needs of a smoothness method: everything about it lives
/// in its own file, in one `impl Method`.
pub trait Method {
    /// Its settings: the YAML section named [`Method::NAME`], and what a
    /// result file records of the run's regulariser.
    type Config: Clone + PartialEq + Default + Serialize + for<'de> Deserialize<'de>;
    /// Its name in YAML and result files (the serde name of its
    /// [`RegulariserKind`] variant; a test holds them equal).
    const NAME: &'static str;
    /// Its name in tables and figures, as its paper writes it.
    const LABEL: &'static str;
    /// Its colour in every figure.
    const COLOUR: (u8, u8, u8);
    /// The regularisers whose runs the report compares it with
    /// (probabilities of improvement of it over each).
    const COMPARED_WITH: &'static [RegulariserKind];
    /// Its settings' own rules.
    fn check(c: &Self::Config) -> Result<(), SettingError>;
    /// Whether it has a weight for a group's `lambda_t` axis to sweep (a
    /// group's axis leaves a method without one at a single run, as Vanilla).
    const WEIGHTED: bool = true;
    /// The weight a group's `lambda_t` axis sweeps.
    fn weight(c: &Self::Config) -> f64;
    /// Its settings with that weight.
    fn with_weight(c: &Self::Config, weight: f64) -> Self::Config;
    /// The form of its loss in words (`norm`, `squared`, …).
    fn form_label(c: &Self::Config) -> &'static str;
    /// Whether the loss needs `s_{t−1}`, i.e. the replay must sample triples.
    fn needs_previous_state(_: &Self::Config) -> bool {
        false
    }
    /// Batches of states the loss sends through the actor per update (the
    /// cost model's count of its extra forward and backward passes; a
    /// forward pass alone counts a third).
    fn policy_batches(c: &Self::Config) -> f64;
    /// Columns the method adds to the actor network's last layer, read by
    /// its loss beside the action ([`Policy::online`]): a second linear head
    /// on the policy's torso (ASAP's predictor). Only SAC's actor has them.
    fn extra_outputs(_: &Self::Config, _act_dim: i64) -> i64 {
        0
    }
    /// The rate `τ` of a Polyak copy of the actor network that the loss
    /// reads ([`Policy::target`]), moved after every actor step. Only SAC's
    /// actor has one.
    fn target_tau(_: &Self::Config) -> Option<f64> {
        None
    }
    /// The actor's weights it normalises spectrally (only SAC's actor has them).
    fn normalised_layers(_: &Self::Config) -> Option<NormalisedLayers> {
        None
    }
    /// The LipsNet networks that replace the actor's MLP (only SAC's actor has them).
    fn lipsnet(_: &Self::Config) -> Option<LipsNetShape> {
        None
    }
    /// The cost of each pass through the actor relative to a plain MLP's
    /// (the cost model's; a Jacobian's reverse passes, say).
    fn actor_pass_cost(_: &Self::Config, _act_dim: usize) -> f64 {
        1.0
    }
    /// The term added to the actor loss (none for a method that only changes the actor).
    fn loss(c: &Self::Config, policy: &Policy<'_>, states: &StateWindow<'_>, rng: &mut impl Rng) -> Option<Tensor>;
    /// Settings that reach every branch of the loss: the tests that hold
    /// each algorithm's hand-written actor gradient to autograd run them all.
    fn examples() -> Vec<Self::Config>;
}

/// Every smoothness method, one line each: `Variant(MethodType) in section`,
/// `section` the name of its settings in YAML (its [`Method::NAME`]; a test
/// holds them equal). Hands the list to the macro `$callback`, after the
/// tokens given: [`methods!`] below makes the regulariser types of it, and
/// `config/schema.rs` the settings' sections. Adding a method is its file and
/// its line here.
macro_rules! registered_methods {
    ($callback:ident { $($rest:tt)* }) => {
        $callback! {
            $($rest)*
            methods {
                /// CAPS.
                Caps($crate::regularisers::Caps) in caps,
                /// Grad-CAPS.
                GradCaps($crate::regularisers::GradCaps) in grad_caps,
                /// L2C2.
                L2c2($crate::regularisers::L2c2) in l2c2,
                /// ASAP.
                Asap($crate::regularisers::Asap) in asap,
                /// Spectral normalisation of the actor.
                SpectralNorm($crate::regularisers::SpectralNormMethod) in spectral_norm,
                /// LipsNet's actor.
                Lipsnet($crate::regularisers::LipsNet) in lipsnet,
            }
        }
    };
}
pub(crate) use registered_methods;

/// Generates [`RegulariserKind`] and [`RegulariserConfig`] (with Vanilla,
/// which has no term) and their dispatch to each method's [`Method`], from
/// [`registered_methods!`]'s list.
macro_rules! methods {
    (methods { $($(#[doc = $doc:literal])+ $variant:ident($method:ty) in $section:ident,)+ }) => {
        /// Which regulariser a run uses, by the names the YAML uses.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
        #[serde(rename_all = "snake_case")]
        pub enum RegulariserKind {
            /// No smoothness term (the paper's "Baseline" / "Vanilla").
            Vanilla,
            $($(#[doc = $doc])+ $variant,)+
        }

        impl RegulariserKind {
            /// Every regulariser, Vanilla first, then in registration order.
            pub const ALL: &'static [RegulariserKind] = &[RegulariserKind::Vanilla, $(RegulariserKind::$variant,)+];

            /// The name of its settings' section in YAML ([`registered_methods!`]).
            pub fn section(self) -> Option<&'static str> {
                match self {
                    RegulariserKind::Vanilla => None,
                    $(RegulariserKind::$variant => Some(stringify!($section)),)+
                }
            }

            /// Name in YAML and result files.
            pub fn name(self) -> &'static str {
                match self {
                    RegulariserKind::Vanilla => "vanilla",
                    $(RegulariserKind::$variant => <$method as Method>::NAME,)+
                }
            }

            /// Whether it has a weight a group's `lambda_t` axis sweeps.
            pub fn weighted(self) -> bool {
                match self {
                    RegulariserKind::Vanilla => false,
                    $(RegulariserKind::$variant => <$method as Method>::WEIGHTED,)+
                }
            }

            /// Name in the paper's tables.
            pub fn paper_label(self) -> &'static str {
                match self {
                    RegulariserKind::Vanilla => "Vanilla",
                    $(RegulariserKind::$variant => <$method as Method>::LABEL,)+
                }
            }

            /// Colour in every figure, `(r, g, b)`.
            pub fn colour(self) -> (u8, u8, u8) {
                match self {
                    RegulariserKind::Vanilla => (31, 119, 180),
                    $(RegulariserKind::$variant => <$method as Method>::COLOUR,)+
                }
            }

            /// The regularisers the report compares this one with.
            pub fn compared_with(self) -> &'static [RegulariserKind] {
                match self {
                    RegulariserKind::Vanilla => &[],
                    $(RegulariserKind::$variant => <$method as Method>::COMPARED_WITH,)+
                }
            }
        }

        /// The regulariser of one run, with its parameters.
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        #[serde(rename_all = "snake_case", deny_unknown_fields)]
        pub enum RegulariserConfig {
            /// No smoothness term.
            Vanilla,
            $($(#[doc = $doc])+ $variant(<$method as Method>::Config),)+
        }

        impl RegulariserConfig {
            /// `kind` with `settings`' section of it, its weight set to `weight` where given.
            pub fn resolve(kind: RegulariserKind, settings: &MethodSettings<'_>, weight: Option<f64>) -> Self {
                match kind {
                    RegulariserKind::Vanilla => RegulariserConfig::Vanilla,
                    $(RegulariserKind::$variant => {
                        let c = settings.$variant;
                        RegulariserConfig::$variant(weight.map_or_else(|| c.clone(), |w| <$method as Method>::with_weight(c, w)))
                    })+
                }
            }

            /// Which regulariser this is.
            pub fn kind(&self) -> RegulariserKind {
                match self {
                    RegulariserConfig::Vanilla => RegulariserKind::Vanilla,
                    $(RegulariserConfig::$variant(_) => RegulariserKind::$variant,)+
                }
            }

            /// Its settings' own rules (keys of its section).
            pub fn check(&self) -> Result<(), SettingError> {
                match self {
                    RegulariserConfig::Vanilla => Ok(()),
                    $(RegulariserConfig::$variant(c) => <$method as Method>::check(c),)+
                }
            }

            /// The weight the `lambda_t` axis sweeps (`λ_T` for CAPS and Grad-CAPS), where there is one.
            pub fn lambda_t(&self) -> Option<f64> {
                match self {
                    RegulariserConfig::Vanilla => None,
                    $(RegulariserConfig::$variant(c) => <$method as Method>::WEIGHTED.then(|| <$method as Method>::weight(c)),)+
                }
            }

            /// The form of the smoothness loss in words (`norm`, `squared`, …), where there is one.
            pub fn form_label(&self) -> Option<&'static str> {
                match self {
                    RegulariserConfig::Vanilla => None,
                    $(RegulariserConfig::$variant(c) => Some(<$method as Method>::form_label(c)),)+
                }
            }

            /// Whether the loss needs `s_{t−1}`, i.e. the replay must sample triples.
            pub fn needs_previous_state(&self) -> bool {
                match self {
                    RegulariserConfig::Vanilla => false,
                    $(RegulariserConfig::$variant(c) => <$method as Method>::needs_previous_state(c),)+
                }
            }

            /// Vanilla and every method's [`Method::examples`].
            pub fn examples() -> Vec<RegulariserConfig> {
                let mut all = vec![RegulariserConfig::Vanilla];
                $(all.extend(<$method as Method>::examples().into_iter().map(RegulariserConfig::$variant));)+
                all
            }

            /// Batches of states the loss sends through the actor per update (0 for Vanilla).
            pub fn policy_batches(&self) -> f64 {
                match self {
                    RegulariserConfig::Vanilla => 0.0,
                    $(RegulariserConfig::$variant(c) => <$method as Method>::policy_batches(c),)+
                }
            }

            /// Columns the method adds to the actor network's last layer ([`Method::extra_outputs`]).
            pub fn extra_outputs(&self, act_dim: i64) -> i64 {
                match self {
                    RegulariserConfig::Vanilla => 0,
                    $(RegulariserConfig::$variant(c) => <$method as Method>::extra_outputs(c, act_dim),)+
                }
            }

            /// The rate of the method's Polyak copy of the actor, where it has one ([`Method::target_tau`]).
            pub fn target_tau(&self) -> Option<f64> {
                match self {
                    RegulariserConfig::Vanilla => None,
                    $(RegulariserConfig::$variant(c) => <$method as Method>::target_tau(c),)+
                }
            }

            /// The actor's weights the method normalises spectrally ([`Method::normalised_layers`]).
            pub fn normalised_layers(&self) -> Option<NormalisedLayers> {
                match self {
                    RegulariserConfig::Vanilla => None,
                    $(RegulariserConfig::$variant(c) => <$method as Method>::normalised_layers(c),)+
                }
            }

            /// The LipsNet networks that replace the actor's MLP ([`Method::lipsnet`]).
            pub fn lipsnet(&self) -> Option<LipsNetShape> {
                match self {
                    RegulariserConfig::Vanilla => None,
                    $(RegulariserConfig::$variant(c) => <$method as Method>::lipsnet(c),)+
                }
            }

            /// The cost of each actor pass relative to a plain MLP's ([`Method::actor_pass_cost`]).
            pub fn actor_pass_cost(&self, act_dim: usize) -> f64 {
                match self {
                    RegulariserConfig::Vanilla => 1.0,
                    $(RegulariserConfig::$variant(c) => <$method as Method>::actor_pass_cost(c, act_dim),)+
                }
            }

            /// Whether the method changes the actor network (a head, a Polyak
            /// copy, normalised weights, another network), which only SAC's actor takes.
            pub fn changes_the_actor(&self) -> bool {
                self.extra_outputs(1) > 0 || self.target_tau().is_some() || self.normalised_layers().is_some() || self.lipsnet().is_some()
            }
        }

        /// The regulariser term of the actor loss, or `None` for Vanilla.
        ///
        /// The three (or two) batches go through [`Policy::online`] as one
        /// concatenated forward pass.
        pub fn loss(config: &RegulariserConfig, policy: &Policy<'_>, states: &StateWindow<'_>, rng: &mut impl Rng) -> Option<Tensor> {
            match config {
                RegulariserConfig::Vanilla => None,
                $(RegulariserConfig::$variant(c) => <$method as Method>::loss(c, policy, states, rng),)+
            }
        }

        /// Each method's settings section of a run's settings, by variant name.
        #[allow(non_snake_case)]
        pub struct MethodSettings<'a> {
            $(#[doc = concat!("The `", stringify!($variant), "` section.")] pub $variant: &'a <$method as Method>::Config,)+
        }
    };
}

registered_methods!(methods {});

/// The policy as a regulariser sees it.
pub struct Policy<'a> {
    /// A batch of states to the policy's deterministic actions `[B, |A|]`,
    /// followed by the method's extra columns ([`Method::extra_outputs`]);
    /// evaluated once per loss, with gradient.
    pub online: &'a dyn Fn(&Tensor) -> Tensor,
    /// The same of the method's Polyak copy of the actor, without gradient;
    /// present where [`Method::target_tau`] asks for one.
    pub target: Option<&'a dyn Fn(&Tensor) -> Tensor>,
}

impl<'a> Policy<'a> {
    /// A policy without extra columns or a target copy.
    pub fn of(online: &'a dyn Fn(&Tensor) -> Tensor) -> Self {
        Self { online, target: None }
    }

    /// [`Policy::online`] on `states`.
    pub fn actions(&self, states: &Tensor) -> Tensor {
        (self.online)(states)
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

/// `‖x‖₂` over the last dimension (the action dimensions).
pub(super) fn vector_norm(x: &Tensor) -> Tensor {
    x.norm_scalaropt_dim(2.0, [-1i64].as_slice(), false)
}

pub(super) fn pairwise_norm(a: &Tensor, b: &Tensor) -> Tensor {
    vector_norm(&(a - b))
}

/// `x + ε·sgn(x)` with `sgn(0) = 1`: `|…| ≥ ε`, so dividing by it stays
/// finite, where `x + ε` as written would vanish at `x = −ε`.
pub(super) fn away_from_zero(x: &Tensor, epsilon: f64) -> Tensor {
    let sign = x.ge(0.0).to_kind(x.kind()) * 2.0 - 1.0;
    x + sign * epsilon
}

/// `½‖x‖₂² = ½ Σ_i x_i²` over the last dimension.
pub(super) fn half_squared_norm(x: &Tensor) -> Tensor {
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
    use tch::Kind;

    #[test]
    fn every_name_is_the_serde_name_of_its_kind() {
        for &kind in RegulariserKind::ALL {
            assert_eq!(serde_json::to_value(kind).unwrap(), serde_json::Value::String(kind.name().into()), "{kind:?}");
            // Its settings' section in YAML has its name.
            assert!(kind.section().is_none_or(|s| s == kind.name()), "{kind:?}");
        }
        // A result file's regulariser keeps its shape: the name alone, or the name over the settings.
        assert_eq!(serde_json::to_string(&RegulariserConfig::Vanilla).unwrap(), "\"vanilla\"");
        let caps = serde_json::to_value(RegulariserConfig::Caps(CapsConfig::default())).unwrap();
        assert_eq!(caps, serde_json::json!({"caps": {"lambda_t": 1.0, "lambda_s": 0.0, "sigma": 0.05}}));
    }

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
        // ASAP's: ½ · mean(9, 16) = 6.25, with gradient Δ / 2 dimensions.
        let (v, g) = caps_value_and_grad(CapsReduction::Asap);
        assert_close(&[v], &[6.25]);
        assert_close(&g, &[1.5, 2.0]);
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
            f64::try_from(loss(&cfg, &Policy::of(&identity), &window, &mut rng).unwrap()).unwrap()
        };
        assert_eq!(run(1), run(1));
        assert_ne!(run(1), run(2));
        // E‖N(0, σ²I₂)‖ = σ·√(π/2) ≈ 0.125; 8 samples stay well within (0.03, 0.3).
        assert!((0.03..0.3).contains(&run(1)), "{}", run(1));
    }
}
