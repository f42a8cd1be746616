//! `bench-suite bench gemm`: the matrix products of a learner's update, the
//! suite's fixed-order kernel against libtorch's (MKL's `sgemm`), and the
//! GEMM rates the learner benchmark's floors are measured in.
use std::time::Instant;

use tch::{Device, Kind, Tensor};

use bench_suite::nn::run_rng;

use super::{ACT_DIM, OBS_DIM};

/// One matrix product of a learner's update, by the suite's kernel and by
/// libtorch's (MKL's `sgemm`).
#[derive(Debug, Clone)]
pub struct GemmShape {
    /// What the product is in the update.
    pub label: &'static str,
    /// `m × n × k`.
    pub shape: (i64, i64, i64),
    /// The suite's FLOP/s (best of 7).
    pub ours: f64,
    /// MKL's FLOP/s (best of 7).
    pub mkl: f64,
}

/// FLOP/s of a linear layer's GEMM `x[B, k]·W[n, k]ᵀ + b` on this thread:
/// the best of 7 repeats (a floor is the best the machine does; on a shared
/// VM the median of such short loops swings by ±20 %).
pub fn linear_rate(batch: i64, k: i64, n: i64) -> f64 {
    let mut rng = run_rng(0, 1);
    let x = bench_suite::nn::standard_normal(&[batch, k], &mut rng, Device::Cpu);
    let w = bench_suite::nn::standard_normal(&[n, k], &mut rng, Device::Cpu);
    let b = bench_suite::nn::standard_normal(&[n], &mut rng, Device::Cpu);
    let reps = (2e9 / (2 * batch * k * n) as f64).clamp(50.0, 20_000.0) as usize;
    let rates: Vec<f64> = (0..7)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..reps {
                let _ = x.linear(&w, Some(&b));
            }
            reps as f64 * 2.0 * (batch * k * n) as f64 / t.elapsed().as_secs_f64()
        })
        .collect();
    rates.into_iter().fold(0.0, f64::max)
}

/// The products of an update (batch 256, 256×256 networks, the benchmark's
/// observation and action sizes) on the suite's kernel and on MKL's, as
/// `(label, m, n, k, trans_a, trans_b)` with `op(x)` stored transposed when
/// its flag is set, as the passes store them.
pub fn gemm_shapes() -> Vec<GemmShape> {
    let (b, h, obs, act) = (256i64, 256i64, OBS_DIM as i64, ACT_DIM as i64);
    let shapes = [
        ("first layer forward x·Wᵀ", b, h, obs, false, true),
        ("hidden layer forward x·Wᵀ", b, h, h, false, true),
        ("actor head forward x·Wᵀ", b, 2 * act, h, false, true),
        ("hidden weight gradient δᵀ·x", h, h, b, true, false),
        ("first-layer weight gradient δᵀ·x", h, obs, b, true, false),
        ("hidden backward δ·W", b, h, h, false, false),
        ("head backward δ·W", b, h, 2 * act, false, false),
    ];
    let mut rng = run_rng(0, 4);
    shapes
        .into_iter()
        .map(|(label, m, n, k, ta, tb)| {
            let mut stored = |rows: i64, cols: i64, t: bool| {
                let shape = if t { [cols, rows] } else { [rows, cols] };
                bench_suite::nn::standard_normal(&shape, &mut rng, Device::Cpu)
            };
            let (a, bm) = (stored(m, k, ta), stored(k, n, tb));
            let out = Tensor::zeros([m, n], (Kind::Float, Device::Cpu));
            let (a_op, b_op) = (if ta { a.tr() } else { a.shallow_clone() }, if tb { bm.tr() } else { bm.shallow_clone() });
            let reps = (2e9 / (2 * m * n * k) as f64).clamp(50.0, 20_000.0) as usize;
            let best = |f: &dyn Fn()| {
                (0..7)
                    .map(|_| {
                        let t = Instant::now();
                        for _ in 0..reps {
                            f();
                        }
                        reps as f64 * 2.0 * (m * n * k) as f64 / t.elapsed().as_secs_f64()
                    })
                    .fold(0.0, f64::max)
            };
            let ours = best(&|| bench_suite::nn::matmul_into(&a, ta, &bm, tb, &out));
            let mkl = best(&|| {
                let _ = a_op.matmul_out(&out, &b_op);
            });
            GemmShape { label, shape: (m, n, k), ours, mkl }
        })
        .collect()
}

/// The products of [`gemm_shapes`] as `bench learner` and `bench gemm` print them.
pub fn gemm_table(shapes: &[GemmShape]) -> String {
    let mut out = format!("matrix products of an update, the suite's fixed-order kernel ({}) against MKL's sgemm:\n", bench_suite::nn::isa::level().name());
    for g in shapes {
        let (m, n, k) = g.shape;
        out += &format!(
            "  {:<34} {:>12} {:>7.1} GFLOP/s  MKL {:>7.1}  ours/MKL {:.2}\n",
            g.label,
            format!("{m}x{n}x{k}"),
            g.ours / 1e9,
            g.mkl / 1e9,
            g.ours / g.mkl
        );
    }
    out
}

/// FLOP/s of a 256×256×256 single-precision matmul on this thread (best of 7).
pub fn gemm_rate() -> f64 {
    let a = bench_suite::nn::standard_normal(&[256, 256], &mut run_rng(0, 2), Device::Cpu);
    let b = bench_suite::nn::standard_normal(&[256, 256], &mut run_rng(0, 3), Device::Cpu);
    let out = Tensor::zeros([256, 256], (Kind::Float, Device::Cpu));
    let n = 400;
    let rates: Vec<f64> = (0..7)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..n {
                let _ = a.matmul_out(&out, &b);
            }
            n as f64 * 2.0 * 256f64.powi(3) / t.elapsed().as_secs_f64()
        })
        .collect();
    rates.into_iter().fold(0.0, f64::max)
}
