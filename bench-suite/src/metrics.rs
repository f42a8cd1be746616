//! The paper's metrics, computed from recorded evaluation episodes.
//!
//! * **Average reward** — the return of the deterministic policy, averaged
//!   over the evaluation episodes; a run's score is that of its best
//!   evaluation (the paper: "evaluated with the best policy").
//! * **Action fluctuation** — the mean of `‖a_t − a_{t−1}‖₂` over every step
//!   `t ≥ 1` of every evaluation episode (pooled over episodes).
//! * **Frequency-weighted smoothness** `Sm` of the CAPS paper,
//!   `Sm = 2/(n·f_s) · Σ_i M_i f_i`, per action dimension, with
//!   `N` the episode length, `M_i = |X_i| / N` the amplitude of bin `i` of the
//!   discrete Fourier transform `X` of the action sequence, `f_i = i·f_s/N`
//!   for the `n = ⌊N/2⌋ + 1` non-negative frequencies, and `f_s = 1` (one
//!   sample per control step, so `Sm` is in units of cycles per step).
//!   Averaged over action dimensions, then over episodes.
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
pub fn smoothness_1d(signal: &[f64], sampling_hz: f64) -> f64 {
    let n_samples = signal.len();
    if n_samples < 2 {
        return 0.0;
    }
    let mut buf: Vec<Complex<f64>> = signal.iter().map(|&x| Complex::new(x, 0.0)).collect();
    FftPlanner::new().plan_fft_forward(n_samples).process(&mut buf);
    let bins = n_samples / 2 + 1;
    let weighted: f64 = (0..bins)
        .map(|i| {
            let amplitude = buf[i].norm() / n_samples as f64;
            let freq = i as f64 * sampling_hz / n_samples as f64;
            amplitude * freq
        })
        .sum();
    2.0 / (bins as f64 * sampling_hz) * weighted
}

/// `Sm` averaged over action dimensions and episodes.
pub fn smoothness(episodes: &[Vec<Vec<f64>>], sampling_hz: f64) -> f64 {
    let per_episode: Vec<f64> = episodes
        .iter()
        .filter(|ep| !ep.is_empty())
        .map(|ep| {
            let dims = ep[0].len();
            (0..dims).map(|d| smoothness_1d(&ep.iter().map(|a| a[d]).collect::<Vec<_>>(), sampling_hz)).sum::<f64>()
                / dims.max(1) as f64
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
        assert!(smoothness_1d(&[0.7; 64], 1.0).abs() < 1e-12);
    }

    #[test]
    fn smoothness_of_a_pure_tone_by_hand() {
        // x_t = A cos(2π k t / N): |X_k| = |X_{N−k}| = A N / 2, so M_k = A/2 at
        // f_k = k/N; n = N/2 + 1 bins → Sm = 2/n · (A/2) · (k/N).
        let (n, k, a) = (64usize, 5usize, 0.8);
        let x: Vec<f64> = (0..n).map(|t| a * (2.0 * std::f64::consts::PI * (k * t) as f64 / n as f64).cos()).collect();
        let want = 2.0 / (n / 2 + 1) as f64 * (a / 2.0) * (k as f64 / n as f64);
        assert!((smoothness_1d(&x, 1.0) - want).abs() < 1e-10);
        // Higher frequency, same amplitude: less smooth.
        let y: Vec<f64> = (0..n).map(|t| a * (2.0 * std::f64::consts::PI * (3 * k * t) as f64 / n as f64).cos()).collect();
        assert!(smoothness_1d(&y, 1.0) > smoothness_1d(&x, 1.0));
    }
}
