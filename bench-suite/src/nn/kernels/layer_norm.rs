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

/// Rows whose sums run side by side. A row's mean, variance and backward
/// sums are each one chain of `f64` additions in column order, as many
/// adds long as the row is wide and each waiting on the one before; four
/// rows' chains at once keep the adder busy. Each chain, and so each bit,
/// is the one a row at a time computes.
const ROWS_TOGETHER: usize = 4;

/// `Σ_j f(i, rows[i][j])` in `f64` for each of the `R` rows (of one
/// width), each sum in column order from the value `Iterator::sum` starts
/// from, so that it is the `.sum::<f64>()` of the row's mapped values.
#[inline(always)]
fn row_sums<const R: usize>(rows: &[&[f32]; R], f: impl Fn(usize, f32) -> f64) -> [f64; R] {
    let width = rows[0].len();
    assert!(rows.iter().all(|r| r.len() == width));
    let mut sums = [std::iter::empty::<f64>().sum::<f64>(); R];
    for j in 0..width {
        for (i, (sum, row)) in sums.iter_mut().zip(rows).enumerate() {
            *sum += f(i, row[j]);
        }
    }
    sums
}

/// [`layer_norm_tanh`] on the `R` rows from `r0`.
#[inline(always)]
fn layer_norm_tanh_block<const R: usize>(x: Mat, r0: usize, scale: &[f32], offset: &[f32], saved: Option<(Mat, Mat)>) {
    let n = x.cols as f64;
    // SAFETY: rows in bounds; read before any is written.
    let rows: [&[f32]; R] = std::array::from_fn(|i| unsafe { x.row(r0 + i) });
    let means = row_sums(&rows, |_, v| f64::from(v)).map(|s| s / n);
    let vars = row_sums(&rows, |i, v| (f64::from(v) - means[i]).powi(2)).map(|s| s / n);
    for i in 0..R {
        normalise_tanh_row(x, r0 + i, means[i], vars[i], scale, offset, saved);
    }
}

/// Row `r` of [`layer_norm_tanh`] from its mean and variance (in `f64`).
#[inline(always)]
fn normalise_tanh_row(x: Mat, r: usize, mean: f64, var: f64, scale: &[f32], offset: &[f32], saved: Option<(Mat, Mat)>) {
    let inv = 1.0 / (var + LAYER_NORM_EPS).sqrt();
    let (mean, inv) = (mean as f32, inv as f32);
    // SAFETY: rows in bounds; `norm` and `rstd` are other tensors'.
    let row = unsafe { x.row_mut(r) };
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

multiversioned! {
    fn layer_norm_tanh_rows(x: Mat, scale: &[f32], offset: &[f32], saved: Option<(Mat, Mat)>) {
        let mut r = 0;
        while r + ROWS_TOGETHER <= x.rows {
            layer_norm_tanh_block::<ROWS_TOGETHER>(x, r, scale, offset, saved);
            r += ROWS_TOGETHER;
        }
        for r in r..x.rows {
            layer_norm_tanh_block::<1>(x, r, scale, offset, saved);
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

/// [`tanh_layer_norm_backward`] on the `R` rows from `r0`.
#[inline(always)]
fn tanh_layer_norm_backward_block<const R: usize>(
    delta: Mat,
    h: Mat,
    norm: Mat,
    rstd: Mat,
    scale: &[f32],
    sums: &mut Option<(&mut [f32], &mut [f32])>,
    r0: usize,
) {
    let n = delta.cols as f64;
    for r in r0..r0 + R {
        // SAFETY: rows in bounds of distinct tensors.
        let (d, h, xh) = unsafe { (delta.row_mut(r), h.row(r), norm.row(r)) };
        for (d, &h) in d.iter_mut().zip(h) {
            *d *= 1.0 - h * h;
        }
        // The parameters' gradients add the rows in order.
        if let Some((gs, go)) = sums.as_mut() {
            for (((gs, go), &g), &xh) in gs.iter_mut().zip(go.iter_mut()).zip(&*d).zip(xh) {
                *gs += g * xh;
                *go += g;
            }
        }
    }
    // d ← g ⊙ γ, with the sums of d and d ⊙ x̂ of each row, side by side.
    let mut sum_d = [0.0f64; R];
    let mut sum_dx = [0.0f64; R];
    // SAFETY: rows in bounds of distinct tensors; each row once.
    let ds: [&mut [f32]; R] = std::array::from_fn(|i| unsafe { delta.row_mut(r0 + i) });
    let xhs: [&[f32]; R] = std::array::from_fn(|i| unsafe { norm.row(r0 + i) });
    for (j, &g) in scale.iter().enumerate() {
        for i in 0..R {
            let d = &mut ds[i][j];
            *d *= g;
            sum_d[i] += f64::from(*d);
            sum_dx[i] += f64::from(*d * xhs[i][j]);
        }
    }
    for i in 0..R {
        // SAFETY: as above.
        let inv = unsafe { rstd.row(r0 + i)[0] };
        let (mean_d, mean_dx) = ((sum_d[i] / n) as f32, (sum_dx[i] / n) as f32);
        for (d, &xh) in ds[i].iter_mut().zip(xhs[i]) {
            *d = inv * (*d - mean_d - xh * mean_dx);
        }
    }
}

multiversioned! {
    fn tanh_layer_norm_backward_rows(delta: Mat, h: Mat, norm: Mat, rstd: Mat, scale: &[f32], sums: Option<(&mut [f32], &mut [f32])>) {
        let mut sums = sums;
        let mut r = 0;
        while r + ROWS_TOGETHER <= delta.rows {
            tanh_layer_norm_backward_block::<ROWS_TOGETHER>(delta, h, norm, rstd, scale, &mut sums, r);
            r += ROWS_TOGETHER;
        }
        for r in r..delta.rows {
            tanh_layer_norm_backward_block::<1>(delta, h, norm, rstd, scale, &mut sums, r);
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

#[cfg(test)]
mod tests {
    use super::*;

    // The row-at-a-time loops: each row's sums one chain after another (the
    // forward pass's elementwise part is the kernel's own).
    fn reference_forward(x: Mat, scale: &[f32], offset: &[f32], saved: Option<(Mat, Mat)>) {
        let n = x.cols as f64;
        for r in 0..x.rows {
            // SAFETY: rows in bounds.
            let row = unsafe { x.row(r) };
            let mean = row.iter().map(|&v| f64::from(v)).sum::<f64>() / n;
            let var = row.iter().map(|&v| (f64::from(v) - mean).powi(2)).sum::<f64>() / n;
            normalise_tanh_row(x, r, mean, var, scale, offset, saved);
        }
    }

    fn reference_backward(delta: Mat, h: Mat, norm: Mat, rstd: Mat, scale: &[f32], sums: Option<(&mut [f32], &mut [f32])>) {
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

    fn matrix(rows: usize, cols: usize, seed: u64) -> Vec<f32> {
        let mut state = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 40) as f32 / (1u64 << 24) as f32 - 0.5
        };
        let mut v: Vec<f32> = (0..rows * cols).map(|k| next() * if k % 7 == 0 { 300.0 } else { 3.0 }).collect();
        // A row of zeros, a row of negative zeros, and a row of one value: the edges of the sums.
        for (r, fill) in [(1, 0.0f32), (2, -0.0), (3, 1.5)] {
            if r < rows {
                v[r * cols..(r + 1) * cols].fill(fill);
            }
        }
        // Rows whose f64 sums round (1 is below half an ulp of 10²⁰), so that their bits depend
        // on the order of the additions.
        for r in (4..rows).step_by(2) {
            for (j, x) in v[r * cols..(r + 1) * cols].iter_mut().enumerate() {
                *x = [1e20, 1.0, -1e20, 1.0][j % 4];
            }
        }
        v
    }

    fn mat(v: &mut [f32], rows: usize, cols: usize) -> Mat {
        Mat { ptr: v.as_mut_ptr(), rows, cols, ld: cols }
    }

    fn bits(v: &[f32]) -> Vec<u32> {
        v.iter().map(|x| x.to_bits()).collect()
    }

    /// Side by side or a row at a time, every output bit is the same: for
    /// row counts below, at and between the block of four, widths narrower
    /// and wider than a vector, with and without the saved statistics and
    /// parameter gradients.
    #[test]
    fn rows_side_by_side_give_the_bits_of_a_row_at_a_time() {
        for (rows, cols) in [(1, 5), (3, 37), (4, 8), (5, 256), (9, 3), (17, 64)] {
            let (scale, offset) = (matrix(1, cols, 1), matrix(1, cols, 2));
            let x = matrix(rows, cols, 3 + rows as u64);
            type Forward = fn(Mat, &[f32], &[f32], Option<(Mat, Mat)>);
            let run_forward = |f: Forward, save: bool| {
                let (mut x, mut norm, mut rstd) = (x.clone(), vec![0.0; rows * cols], vec![0.0; rows]);
                let saved = save.then(|| (mat(&mut norm, rows, cols), mat(&mut rstd, rows, 1)));
                f(mat(&mut x, rows, cols), &scale, &offset, saved);
                (bits(&x), bits(&norm), bits(&rstd))
            };
            for save in [false, true] {
                assert_eq!(run_forward(layer_norm_tanh_rows, save), run_forward(reference_forward, save), "forward, {rows}×{cols}, saved {save}");
            }
            let (h, norm, rstd) = {
                let (mut h, mut norm, mut rstd) = (x.clone(), vec![0.0; rows * cols], vec![0.0; rows]);
                layer_norm_tanh_rows(mat(&mut h, rows, cols), &scale, &offset, Some((mat(&mut norm, rows, cols), mat(&mut rstd, rows, 1))));
                (h, norm, rstd)
            };
            let delta = matrix(rows, cols, 99);
            type Backward = fn(Mat, Mat, Mat, Mat, &[f32], Option<(&mut [f32], &mut [f32])>);
            let run_backward = |f: Backward, grads: bool| {
                let (mut d, mut h, mut norm, mut rstd) = (delta.clone(), h.clone(), norm.clone(), rstd.clone());
                let (mut gs, mut go) = (matrix(1, cols, 5), matrix(1, cols, 6));
                let sums = grads.then_some((gs.as_mut_slice(), go.as_mut_slice()));
                f(mat(&mut d, rows, cols), mat(&mut h, rows, cols), mat(&mut norm, rows, cols), mat(&mut rstd, rows, 1), &scale, sums);
                (bits(&d), bits(&gs), bits(&go))
            };
            for grads in [false, true] {
                assert_eq!(
                    run_backward(tanh_layer_norm_backward_rows, grads),
                    run_backward(reference_backward, grads),
                    "backward, {rows}×{cols}, grads {grads}"
                );
            }
        }
    }
}
