//! The paper's metrics, computed from recorded evaluation episodes.
//!
//! * **Average reward** — the return of the deterministic policy, averaged
//!   over the evaluation episodes; a run's score is that of its best
//!   evaluation (the paper: "evaluated with the best policy").
//! * **Action fluctuation** — the mean of `‖a_t − a_{t−1}‖₂` over every step
//!   `t ≥ 1` of every evaluation episode (pooled over episodes).
//! * **Frequency-weighted smoothness** `Sm` of the CAPS paper, as the CAPS
//!   code computes it: the one-sided amplitude spectrum `M_i = 2/N · |X_i|`
//!   of the action sequence's discrete Fourier transform `X` for the
//!   `n = ⌊N/2⌋` bins `i = 0 … n−1` (the Nyquist bin left out), weighted by
//!   the normalised frequencies `w = linspace(0, 1, n)`, and averaged:
//!   `Sm = mean_i M_i · w_i`. It is dimensionless (the sampling rate cancels
//!   in `w`). Averaged over action dimensions, then over episodes.
use rustfft::{FftPlanner, num_complex::Complex};

/// Mean of `‖a_t − a_{t−1}‖₂` over all consecutive pairs of all episodes.
/// Each episode is a sequence of action vectors.
pub fn action_fluctuation(episodes: &[Vec<Vec<f64>>]) -> f64 {
    let mut sum = 0.0;
    let mut count = 0usize;
    for ep in episodes {
        for w in ep.windows(2) {
            sum += w[1].iter().zip(&w[0]).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
            count += 1;
        }
    }
    if count == 0 { 0.0 } else { sum / count as f64 }
}

/// The CAPS paper's `Sm` of one action signal (see the module docs).
pub fn smoothness_1d(signal: &[f64]) -> f64 {
    let n_samples = signal.len();
    let bins = n_samples / 2;
    if bins == 0 {
        return 0.0;
    }
    let mut buf: Vec<Complex<f64>> = signal.iter().map(|&x| Complex::new(x, 0.0)).collect();
    FftPlanner::new().plan_fft_forward(n_samples).process(&mut buf);
    // linspace(0, 1, n): i / (n − 1), and [0] for a single bin.
    let weight = |i: usize| if bins == 1 { 0.0 } else { i as f64 / (bins - 1) as f64 };
    let weighted: f64 = (0..bins).map(|i| 2.0 / n_samples as f64 * buf[i].norm() * weight(i)).sum();
    weighted / bins as f64
}

/// `Sm` averaged over action dimensions and episodes.
pub fn smoothness(episodes: &[Vec<Vec<f64>>]) -> f64 {
    let per_episode: Vec<f64> = episodes
        .iter()
        .filter(|ep| !ep.is_empty())
        .map(|ep| {
            let dims = ep[0].len();
            (0..dims).map(|d| smoothness_1d(&ep.iter().map(|a| a[d]).collect::<Vec<_>>())).sum::<f64>() / dims.max(1) as f64
        })
        .collect();
    mean(&per_episode)
}

/// Arithmetic mean (0 for an empty slice).
pub fn mean(xs: &[f64]) -> f64 {
    if xs.is_empty() { 0.0 } else { xs.iter().sum::<f64>() / xs.len() as f64 }
}

/// Population standard deviation (0 for fewer than two values).
pub fn std_population(xs: &[f64]) -> f64 {
    if xs.len() < 2 {
        return 0.0;
    }
    let m = mean(xs);
    (xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / xs.len() as f64).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fluctuation_by_hand() {
        // Steps of (3,4) and (0,0): norms 5 and 0; second episode one step of 1.
        let eps = vec![vec![vec![0.0, 0.0], vec![3.0, 4.0], vec![3.0, 4.0]], vec![vec![1.0, 0.0], vec![2.0, 0.0]]];
        assert!((action_fluctuation(&eps) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn smoothness_of_a_constant_is_zero() {
        assert!(smoothness_1d(&[0.7; 64]).abs() < 1e-12);
    }

    #[test]
    fn smoothness_of_a_pure_tone_by_hand() {
        // x_t = A cos(2π k t / N): |X_k| = A N / 2, so M_k = 2/N · A N / 2 = A;
        // every other bin is 0. n = N/2 bins, w_k = k / (n − 1):
        // Sm = A · k / (n − 1) / n.
        let (n, k, a) = (64usize, 5usize, 0.8);
        let x: Vec<f64> = (0..n).map(|t| a * (2.0 * std::f64::consts::PI * (k * t) as f64 / n as f64).cos()).collect();
        let bins = n / 2;
        let want = a * k as f64 / (bins - 1) as f64 / bins as f64;
        assert!((smoothness_1d(&x) - want).abs() < 1e-12, "{} vs {want}", smoothness_1d(&x));
        // A constant offset lands in bin 0, whose weight is 0.
        let shifted: Vec<f64> = x.iter().map(|v| v + 3.0).collect();
        assert!((smoothness_1d(&shifted) - want).abs() < 1e-12);
        // Higher frequency, same amplitude: less smooth.
        let y: Vec<f64> = (0..n).map(|t| a * (2.0 * std::f64::consts::PI * (3 * k * t) as f64 / n as f64).cos()).collect();
        assert!(smoothness_1d(&y) > smoothness_1d(&x));
    }

    #[test]
    fn smoothness_of_an_alternating_signal_by_hand() {
        // ±1 alternating, N = 8: all energy in the Nyquist bin (k = 4), which
        // the CAPS code leaves out: Sm = 0.
        assert!(smoothness_1d(&[1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0]).abs() < 1e-12);
        let sq = [1.0, 1.0, -1.0, -1.0, 1.0, 1.0, -1.0, -1.0];
        // A period-4 square wave: X_2 = 4 − 4i is the only non-zero bin of
        // 0..4, |X_2| = 4√2, M_2 = 2/8 · 4√2 = √2, w_2 = 2/3; Sm = M_2 w_2 / 4.
        let want = 2f64.sqrt() * (2.0 / 3.0) / 4.0;
        assert!((smoothness_1d(&sq) - want).abs() < 1e-12, "{}", smoothness_1d(&sq));
    }
}
