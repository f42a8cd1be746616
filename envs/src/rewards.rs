//! dm_control's soft indicator, `rewards.tolerance`, for scalars: 1 inside
//! `bounds`, falling off outside them with a sigmoid whose value at distance
//! `margin` is `value_at_margin`. Written from
//! `dm_control/utils/rewards.py` (dm-control 1.0.50); each arithmetic step is
//! in the reference's order so the two agree to rounding.

/// The fall-off shapes of `tolerance`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sigmoid {
    /// `exp(-½ (x·s)²)`, the default.
    Gaussian,
    /// `1 / cosh(x·s)`.
    Hyperbolic,
    /// `1 / ((x·s)² + 1)`.
    LongTail,
    /// `1 / (|x|·s + 1)`.
    Reciprocal,
    /// `(1 + cos(π x s)) / 2` inside `|x s| < 1`, else 0.
    Cosine,
    /// `1 − x s` inside `|x s| < 1`, else 0.
    Linear,
    /// `1 − (x s)²` inside `|x s| < 1`, else 0.
    Quadratic,
    /// `1 − tanh(x·s)²`.
    TanhSquared,
}

/// `value_at_margin` used when the reference's default applies.
pub const DEFAULT_VALUE_AT_MARGIN: f64 = 0.1;

/// A sigmoid that is 1 at `x = 0` and `value_at_1` at `x = 1`.
fn sigmoid(x: f64, value_at_1: f64, kind: Sigmoid) -> f64 {
    match kind {
        Sigmoid::Gaussian => {
            let scale = (-2.0 * value_at_1.ln()).sqrt();
            let y = x * scale;
            (-0.5 * (y * y)).exp()
        }
        Sigmoid::Hyperbolic => {
            let scale = (1.0 / value_at_1).acosh();
            1.0 / (x * scale).cosh()
        }
        Sigmoid::LongTail => {
            let scale = (1.0 / value_at_1 - 1.0).sqrt();
            let y = x * scale;
            1.0 / (y * y + 1.0)
        }
        Sigmoid::Reciprocal => {
            let scale = 1.0 / value_at_1 - 1.0;
            1.0 / (x.abs() * scale + 1.0)
        }
        Sigmoid::Cosine => {
            let scale = (2.0 * value_at_1 - 1.0).acos() / std::f64::consts::PI;
            let y = x * scale;
            if y.abs() < 1.0 { (1.0 + (std::f64::consts::PI * y).cos()) / 2.0 } else { 0.0 }
        }
        Sigmoid::Linear => {
            let y = x * (1.0 - value_at_1);
            if y.abs() < 1.0 { 1.0 - y } else { 0.0 }
        }
        Sigmoid::Quadratic => {
            let y = x * (1.0 - value_at_1).sqrt();
            if y.abs() < 1.0 { 1.0 - y * y } else { 0.0 }
        }
        Sigmoid::TanhSquared => {
            let scale = (1.0 - value_at_1).sqrt().atanh();
            let t = (x * scale).tanh();
            1.0 - t * t
        }
    }
}

/// `rewards.tolerance(x, bounds, margin, sigmoid, value_at_margin)`.
///
/// With `margin == 0` it is the indicator of `bounds`.
pub fn tolerance(x: f64, bounds: (f64, f64), margin: f64, kind: Sigmoid, value_at_margin: f64) -> f64 {
    let (lower, upper) = bounds;
    debug_assert!(lower <= upper && margin >= 0.0);
    let in_bounds = lower <= x && x <= upper;
    if in_bounds {
        1.0
    } else if margin == 0.0 {
        0.0
    } else {
        let d = if x < lower { lower - x } else { x - upper } / margin;
        sigmoid(d, value_at_margin, kind)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inside_bounds_is_one_and_margin_zero_is_an_indicator() {
        assert_eq!(tolerance(0.3, (0.0, 0.5), 0.0, Sigmoid::Gaussian, 0.1), 1.0);
        assert_eq!(tolerance(0.6, (0.0, 0.5), 0.0, Sigmoid::Gaussian, 0.1), 0.0);
        assert_eq!(tolerance(1.5, (1.2, f64::INFINITY), 0.6, Sigmoid::Gaussian, 0.1), 1.0);
    }

    #[test]
    fn value_at_the_margin_is_value_at_margin_for_every_sigmoid() {
        use Sigmoid::*;
        for kind in [Gaussian, Hyperbolic, LongTail, Reciprocal, Cosine, Linear, Quadratic, TanhSquared] {
            // One margin below the lower bound and one above the upper.
            let lo = tolerance(-2.0, (0.0, 1.0), 2.0, kind, 0.25);
            let hi = tolerance(3.0, (0.0, 1.0), 2.0, kind, 0.25);
            assert!((lo - 0.25).abs() < 1e-12 && (hi - 0.25).abs() < 1e-12, "{kind:?}: {lo} {hi}");
        }
    }

    #[test]
    fn hand_computed_cartpole_terms() {
        // centered: gaussian, margin 2, x = 1 → d = ½, exp(-½ · ¼ · (-2 ln 0.1)) = 0.1^(1/4).
        let c = tolerance(1.0, (0.0, 0.0), 2.0, Sigmoid::Gaussian, 0.1);
        assert!((c - 0.1f64.powf(0.25)).abs() < 1e-15);
        // small_control: quadratic, margin 1, value 0 → 1 − u², zero beyond |u| ≥ 1.
        assert!((tolerance(0.5, (0.0, 0.0), 1.0, Sigmoid::Quadratic, 0.0) - 0.75).abs() < 1e-15);
        assert_eq!(tolerance(-1.2, (0.0, 0.0), 1.0, Sigmoid::Quadratic, 0.0), 0.0);
        // walker move reward: linear, bounds (8, inf), margin 4, value 0.5: x = 6 → 1 − ½·½ = 0.75.
        assert!((tolerance(6.0, (8.0, f64::INFINITY), 4.0, Sigmoid::Linear, 0.5) - 0.75).abs() < 1e-15);
    }
}
