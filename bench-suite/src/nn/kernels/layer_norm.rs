//! The activations between the matrix products other than ReLU: Acme's
//! `LayerNormMLP` torso (the first layer's LayerNorm and `tanh`, the later
//! layers' ELU), a plain `tanh` (LipsNet's `K` network), and their backward
//! passes, row by row on a batch.
//!
//! A row's mean and variance are summed in `f64` in column order, and every
//! other operation is elementwise, so each loop has one order of arithmetic
//! on every instruction set, like the rest of [`super`].
use super::{Mat, exp, multiversioned, tanh};

/// LayerNorm's `ε`, added to the variance (Haiku's default).
pub const LAYER_NORM_EPS: f64 = 1e-5;

/// `x ← tanh(γ ⊙ x̂ + β)` row by row, `x̂ = (x − μ)/√(σ² + ε)` with the row's
/// mean `μ` and (biased) variance `σ²`; `x̂` is written to `norm` and
/// `1/√(σ² + ε)` to `rstd` (`[rows, 1]`) for the backward pass when given.
pub fn layer_norm_tanh(x: Mat, scale: &[f32], offset: &[f32], saved: Option<(Mat, Mat)>) {
    assert!(scale.len() == x.cols && offset.len() == x.cols);
    if let Some((norm, rstd)) = saved {
        assert!(norm.rows == x.rows && norm.cols == x.cols && rstd.rows == x.rows && rstd.cols == 1);
    }
    layer_norm_tanh_rows(x, scale, offset, saved);
}

multiversioned! {
    fn layer_norm_tanh_rows(x: Mat, scale: &[f32], offset: &[f32], saved: Option<(Mat, Mat)>) {
        let n = x.cols as f64;
        for r in 0..x.rows {
            // SAFETY: rows in bounds; `norm` and `rstd` are other tensors'.
            let row = unsafe { x.row_mut(r) };
            let mean = row.iter().map(|&v| f64::from(v)).sum::<f64>() / n;
            let var = row.iter().map(|&v| (f64::from(v) - mean).powi(2)).sum::<f64>() / n;
            let inv = 1.0 / (var + LAYER_NORM_EPS).sqrt();
            let (mean, inv) = (mean as f32, inv as f32);
            let norm_row = saved.map(|(norm, rstd)| {
                // SAFETY: as above.
                unsafe { rstd.row_mut(r)[0] = inv };
                unsafe { norm.row_mut(r) }
            });
            match norm_row {
                Some(norm_row) => {
                    for (((v, xh), g), b) in row.iter_mut().zip(norm_row.iter_mut()).zip(scale).zip(offset) {
                        *xh = (*v - mean) * inv;
                        *v = tanh(*g * *xh + *b);
                    }
                }
                None => {
                    for ((v, g), b) in row.iter_mut().zip(scale).zip(offset) {
                        *v = tanh(*g * ((*v - mean) * inv) + *b);
                    }
                }
            }
        }
    }
}

/// The backward pass of [`layer_norm_tanh`]: `δ ← ∂L/∂x` from `δ = ∂L/∂h`,
/// `h` the pass's output, `norm` its `x̂`, `rstd` its `1/√(σ² + ε)`:
/// `g = δ ⊙ (1 − h²)` (through `tanh`), `∂L/∂γ = Σ_rows g ⊙ x̂`,
/// `∂L/∂β = Σ_rows g` (into `scale_grad` and `offset_grad`, added to what is
/// there when `accumulate`), and with `d = g ⊙ γ`,
/// `∂L/∂x = rstd·(d − mean(d) − x̂·mean(d ⊙ x̂))`.
pub fn tanh_layer_norm_backward(delta: Mat, h: Mat, norm: Mat, rstd: Mat, scale: &[f32], grads: Option<(Mat, Mat, bool)>) {
    assert!(h.rows == delta.rows && h.cols == delta.cols && norm.rows == delta.rows && norm.cols == delta.cols && rstd.cols == 1 && scale.len() == delta.cols);
    let sums = grads.map(|(gs, go, accumulate)| {
        assert!(gs.rows == 1 && gs.cols == delta.cols && go.rows == 1 && go.cols == delta.cols);
        // SAFETY: one row each of tensors other than the pass's.
        let (gs, go) = unsafe { (gs.row_mut(0), go.row_mut(0)) };
        if !accumulate {
            gs.fill(0.0);
            go.fill(0.0);
        }
        (gs, go)
    });
    tanh_layer_norm_backward_rows(delta, h, norm, rstd, scale, sums);
}

multiversioned! {
    fn tanh_layer_norm_backward_rows(delta: Mat, h: Mat, norm: Mat, rstd: Mat, scale: &[f32], sums: Option<(&mut [f32], &mut [f32])>) {
        let n = delta.cols as f64;
        let mut sums = sums;
        for r in 0..delta.rows {
            // SAFETY: rows in bounds of four distinct tensors.
            let (d, h, xh, inv) = unsafe { (delta.row_mut(r), h.row(r), norm.row(r), rstd.row(r)[0]) };
            for (d, &h) in d.iter_mut().zip(h) {
                *d *= 1.0 - h * h;
            }
            if let Some((gs, go)) = sums.as_mut() {
                for (((gs, go), &g), &xh) in gs.iter_mut().zip(go.iter_mut()).zip(&*d).zip(xh) {
                    *gs += g * xh;
                    *go += g;
                }
            }
            let mut sum_d = 0.0f64;
            let mut sum_dx = 0.0f64;
            for ((d, &g), &xh) in d.iter_mut().zip(scale).zip(xh) {
                *d *= g;
                sum_d += f64::from(*d);
                sum_dx += f64::from(*d * xh);
            }
            let (mean_d, mean_dx) = ((sum_d / n) as f32, (sum_dx / n) as f32);
            for (d, &xh) in d.iter_mut().zip(xh) {
                *d = inv * (*d - mean_d - xh * mean_dx);
            }
        }
    }
}

multiversioned! {
    /// `x ← x` where `x > 0`, `eˣ − 1` elsewhere (ELU with `α = 1`).
    fn elu_rows(x: Mat) {
        for r in 0..x.rows {
            // SAFETY: rows in bounds; nothing else writes x meanwhile.
            let row = unsafe { x.row_mut(r) };
            row.iter_mut().for_each(|v| *v = if *v > 0.0 { *v } else { exp(*v) - 1.0 });
        }
    }
}

/// ELU (`α = 1`) in place: `x` where `x > 0`, `eˣ − 1` elsewhere.
pub fn elu(x: Mat) {
    elu_rows(x);
}

multiversioned! {
    fn elu_backward_rows(delta: Mat, h: Mat) {
        for r in 0..delta.rows {
            // SAFETY: rows in bounds of two distinct tensors.
            let (d, h) = unsafe { (delta.row_mut(r), h.row(r)) };
            for (d, &h) in d.iter_mut().zip(h) {
                if h <= 0.0 {
                    *d *= h + 1.0;
                }
            }
        }
    }
}

/// The backward pass of [`elu`] from its output `h`: `δ ← δ ⊙ elu′`, with
/// `elu′ = 1` where `h > 0` and `eˣ = h + 1` elsewhere.
pub fn elu_backward(delta: Mat, h: Mat) {
    assert!(h.rows == delta.rows && h.cols == delta.cols);
    elu_backward_rows(delta, h);
}

multiversioned! {
    fn tanh_rows(x: Mat) {
        for r in 0..x.rows {
            // SAFETY: rows in bounds; nothing else writes x meanwhile.
            let row = unsafe { x.row_mut(r) };
            row.iter_mut().for_each(|v| *v = tanh(*v));
        }
    }
}

/// `tanh` in place ([`super::tanh`]).
pub fn tanh_in_place(x: Mat) {
    tanh_rows(x);
}

multiversioned! {
    fn tanh_backward_rows(delta: Mat, h: Mat) {
        for r in 0..delta.rows {
            // SAFETY: rows in bounds of two distinct tensors.
            let (d, h) = unsafe { (delta.row_mut(r), h.row(r)) };
            for (d, &h) in d.iter_mut().zip(h) {
                *d *= 1.0 - h * h;
            }
        }
    }
}

/// The backward pass of [`tanh_in_place`] from its output `h`: `δ ← δ ⊙ (1 − h²)`.
pub fn tanh_backward(delta: Mat, h: Mat) {
    assert!(h.rows == delta.rows && h.cols == delta.cols);
    tanh_backward_rows(delta, h);
}
