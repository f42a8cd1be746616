//! The CPU learners' inner loops, on tensors' memory: the matrix product
//! ([`gemm`], in `gemm.rs`) and the elementwise passes beside it (bias, ReLU
//! and its mask, bias gradients) as plain loops.
//!
//! Why: a learner's update is a few dozen small GEMMs, and going through
//! libtorch's operators costs each product and each elementwise pass a
//! dispatch, a view or two and often an allocation — a few microseconds
//! apiece that, cold between GEMMs, came to over a third of a SAC update on
//! one core. `nn`'s passes use these when its tensors are contiguous `f32`
//! on the CPU and libtorch's operators otherwise (CUDA), with the same maths;
//! the tests hold the two paths to each other.
//!
//! Every loop here has one order of arithmetic whatever the instruction set
//! it is compiled for ([`crate::nn::isa::level`]): elementwise passes are
//! independent per element, sums run over rows in row order with a vector
//! across columns, and Rust never fuses or reorders floating-point
//! operations on its own. So each path gives the same bits on every CPU.
//!
//! **Invariant:** a [`Mat`] is a view without a lifetime, so the module is
//! private to `nn`: every `Mat` is made from a tensor that outlives the
//! call it is passed to.
use std::cell::Cell;

use tch::{Device, Kind, Tensor};

use crate::nn::isa::{self, Level};

mod gemm;
mod layer_norm;

pub use gemm::gemm;
pub use layer_norm::{LAYER_NORM_EPS, elu, elu_backward, layer_norm_tanh, tanh_backward, tanh_in_place, tanh_layer_norm_backward};

thread_local! {
    static TENSOR_OPS_ONLY: Cell<bool> = const { Cell::new(false) };
}

/// Runs `f` with these kernels switched off on this thread, so that the
/// libtorch path (the one CUDA takes) can be checked against them on a CPU.
#[cfg(test)]
pub fn with_tensor_ops<R>(f: impl FnOnce() -> R) -> R {
    let before = TENSOR_OPS_ONLY.with(|c| c.replace(true));
    let out = f();
    TENSOR_OPS_ONLY.with(|c| c.set(before));
    out
}

/// Whether `t` is the kind of tensor these kernels work on: `f32` on the CPU.
pub fn applies(t: &Tensor) -> bool {
    t.device() == Device::Cpu && t.kind() == Kind::Float && !TENSOR_OPS_ONLY.with(Cell::get)
}

/// `t` itself when a [`Mat`] can view it (its rows may be strided), else a
/// contiguous copy.
pub fn with_contiguous_rows(t: &Tensor) -> Tensor {
    let (size, stride) = (t.size(), t.stride());
    let viewable = size.len() == 2 && (stride[1] == 1 || size[1] == 1) && (stride[0] >= size[1] || size[0] <= 1);
    if viewable { t.shallow_clone() } else { t.contiguous() }
}

/// A row-major matrix in a tensor's memory: `rows × cols`, `ld` floats
/// from one row to the next (a narrowed view keeps its parent's `ld`).
#[derive(Debug, Clone, Copy)]
pub struct Mat {
    ptr: *mut f32,
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    ld: usize,
}

impl Mat {
    /// The 2-D `f32` CPU tensor `t`, whose rows may be strided but whose
    /// columns must be contiguous.
    pub fn of(t: &Tensor) -> Mat {
        let (size, stride) = (t.size(), t.stride());
        assert!(size.len() == 2 && t.kind() == Kind::Float && t.device() == Device::Cpu, "a 2-D f32 CPU tensor, got {size:?} {:?}", t.kind());
        if size[0] == 0 || size[1] == 0 {
            // No element to address: any strides will do.
            return Mat { ptr: t.data_ptr() as *mut f32, rows: size[0] as usize, cols: size[1] as usize, ld: size[1] as usize };
        }
        assert!(stride[1] == 1 || size[1] == 1, "columns must be contiguous: strides {stride:?}");
        assert!(stride[0] >= size[1] || size[0] <= 1, "rows must not overlap: strides {stride:?}");
        Mat { ptr: t.data_ptr() as *mut f32, rows: size[0] as usize, cols: size[1] as usize, ld: stride[0].max(size[1]) as usize }
    }

    /// `rows × cols` floats of the flat `f32` CPU buffer `t` from `offset` on.
    pub fn slot(t: &Tensor, offset: usize, rows: usize, cols: usize) -> Mat {
        assert!(t.kind() == Kind::Float && t.device() == Device::Cpu && t.is_contiguous() && offset + rows * cols <= t.numel());
        // SAFETY: in bounds, checked just above.
        Mat { ptr: unsafe { (t.data_ptr() as *mut f32).add(offset) }, rows, cols, ld: cols }
    }

    /// Columns `start..start + n`.
    pub fn columns(self, start: usize, n: usize) -> Mat {
        assert!(start + n <= self.cols);
        // SAFETY: the offset stays inside the first row of the matrix.
        Mat { ptr: unsafe { self.ptr.add(start) }, cols: n, ..self }
    }

    /// Row `r`.
    ///
    /// # Safety
    /// The tensor the matrix views must outlive the slice, and nothing else
    /// may write that row meanwhile.
    unsafe fn row<'a>(self, r: usize) -> &'a [f32] {
        debug_assert!(r < self.rows);
        // SAFETY: in bounds by the matrix's shape; lifetime by the caller.
        unsafe { std::slice::from_raw_parts(self.ptr.add(r * self.ld), self.cols) }
    }

    /// Row `r`, mutably (same contract as [`Mat::row`]).
    #[allow(clippy::mut_from_ref)]
    unsafe fn row_mut<'a>(self, r: usize) -> &'a mut [f32] {
        debug_assert!(r < self.rows);
        // SAFETY: as for `row`.
        unsafe { std::slice::from_raw_parts_mut(self.ptr.add(r * self.ld), self.cols) }
    }
}

/// Defines `fn $name` to run its body compiled for the instruction set of
/// [`isa::level`]: AVX-512, AVX2 with FMA, or the baseline. The loops below
/// are bound by how many floats an instruction moves while their data sits
/// in cache; the arithmetic is the same on every path.
macro_rules! multiversioned {
    ($(#[$m:meta])* fn $name:ident($($a:ident: $t:ty),* $(,)?) $body:block) => {
        $(#[$m])*
        fn $name($($a: $t),*) {
            #[inline(always)]
            fn body($($a: $t),*) $body
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "avx512f")]
            fn avx512($($a: $t),*) {
                body($($a),*)
            }
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "avx2,fma")]
            fn avx2($($a: $t),*) {
                body($($a),*)
            }
            match $crate::nn::isa::level() {
                // SAFETY: the level is one the CPU has (`isa::level`).
                #[cfg(target_arch = "x86_64")]
                $crate::nn::isa::Level::Avx512 => unsafe { avx512($($a),*) },
                // SAFETY: as above.
                #[cfg(target_arch = "x86_64")]
                $crate::nn::isa::Level::Avx2 => unsafe { avx2($($a),*) },
                _ => body($($a),*),
            }
        }
    };
}

pub(crate) use multiversioned;

/// `eˣ` within about one unit in the last place for `x` in `[−87.3, 88.7]`
/// (0 below, ∞ above), in arithmetic a loop can vectorise: libm's `expf` is
/// a call per element, which keeps a loop over a batch's values scalar.
/// Cephes' `expf`: `x = n·ln 2 + r` with `|r| ≤ ln 2/2`, a degree-7
/// polynomial for `eʳ`, and `2ⁿ` built in the exponent bits.
#[inline(always)]
pub fn exp(x: f32) -> f32 {
    const LOG2E: f32 = std::f32::consts::LOG2_E;
    // ln 2 in two parts, so that n·LN2_HI is exact.
    const LN2_HI: f32 = 0.693_359_4;
    const LN2_LO: f32 = -2.121_944_4e-4;
    // Adding and subtracting 1.5·2²³ rounds to the nearest integer.
    const ROUND: f32 = 12_582_912.0;
    let clamped = x.clamp(-87.336_55, 88.722_83);
    let shifted = clamped * LOG2E + ROUND;
    let n = shifted - ROUND;
    // n as an integer from the bits (an `as` cast saturates, and does not vectorise).
    let n_int = shifted.to_bits() as i32 - ROUND.to_bits() as i32;
    let r = clamped - n * LN2_HI - n * LN2_LO;
    let p = ((((1.987_569_1e-4 * r + 1.398_2e-3) * r + 8.333_452e-3) * r + 4.166_579_6e-2) * r + 1.666_666_5e-1) * r + 0.5;
    let er = p * r * r + r + 1.0;
    // 2ⁿ as 2^⌊n/2⌋·2^⌈n/2⌉: each factor stays a normal float at both ends of the range.
    let pow2 = |k: i32| f32::from_bits(((k + 127) as u32) << 23);
    let (n1, n2) = (n_int >> 1, n_int - (n_int >> 1));
    let scaled = er * pow2(n1) * pow2(n2);
    if x < -87.336_55 {
        0.0
    } else if x > 88.722_83 {
        f32::INFINITY
    } else {
        scaled
    }
}

/// `ln x` within about one unit in the last place for positive normal `x`,
/// vectorisable like [`exp`]. Cephes' `logf`: `x = m·2ᵉ` with
/// `m ∈ [√½, √2)`, and a degree-9 polynomial for `ln m` in `f = m − 1`.
#[inline(always)]
pub fn ln(x: f32) -> f32 {
    const SQRT_HALF: f32 = std::f32::consts::FRAC_1_SQRT_2;
    let bits = x.to_bits();
    // m ∈ [½, 1), x = m·2^(e)
    let m = f32::from_bits((bits & 0x007f_ffff) | 0x3f00_0000);
    let e = ((bits >> 23) & 0xff) as i32 - 126;
    let (f, e) = if m < SQRT_HALF { (m + m - 1.0, e - 1) } else { (m - 1.0, e) };
    let e = e as f32;
    let z = f * f;
    let mut y = 7.037_683_6e-2;
    for c in [-1.151_461e-1, 1.167_699_9e-1, -1.242_014_1e-1, 1.424_932_3e-1, -1.666_805_8e-1, 2.000_071_4e-1, -2.499_999_4e-1, 3.333_333e-1] {
        y = y * f + c;
    }
    y = y * f * z;
    y += -2.121_944_4e-4 * e;
    y += -0.5 * z;
    f + y + 0.693_359_4 * e
}

/// `tanh x = sign(x)·(1 − 2/(e^{2|x|} + 1))`, with [`exp`]: libm's `tanhf`
/// is a call per element (through `expm1f`), which keeps a loop scalar.
/// Taken on `|x|`, the subtraction rounds like a correctly rounded `tanh`
/// near ±1; near 0 it is within 10⁻⁷ absolute.
#[inline(always)]
pub fn tanh(x: f32) -> f32 {
    (1.0 - 2.0 / (exp(2.0 * x.abs()) + 1.0)).copysign(x)
}

/// `x ← x + bias` on every row, then `max(x, 0)` when `relu`.
pub fn add_bias(x: Mat, bias: &Tensor, relu: bool) {
    assert_eq!(bias.numel(), x.cols);
    // SAFETY: one row of `bias`, a tensor other than x's.
    let b = unsafe { Mat::slot(bias, 0, 1, x.cols).row(0) };
    add_bias_rows(x, b, relu);
}

multiversioned! {
    fn add_bias_rows(x: Mat, b: &[f32], relu: bool) {
        for r in 0..x.rows {
            // SAFETY: rows in bounds; nothing else writes x meanwhile.
            let row = unsafe { x.row_mut(r) };
            if relu {
                row.iter_mut().zip(b).for_each(|(v, b)| *v = (*v + b).max(0.0));
            } else {
                row.iter_mut().zip(b).for_each(|(v, b)| *v += b);
            }
        }
    }
}

/// A hidden layer's bias and ReLU with the scalar head after it, in one
/// pass: `x ← max(x + bias, 0)` row by row, and while the row is in
/// registers `q[r] ← x[r]·w + b` (`w` the head's one row, `b` its bias).
pub fn add_bias_relu_then_head(x: Mat, bias: &Tensor, head_w: &Tensor, head_b: &Tensor, q: Mat) {
    assert!(bias.numel() == x.cols && head_w.numel() == x.cols && head_b.numel() == 1 && q.rows == x.rows && q.cols == 1);
    // SAFETY: single rows of tensors other than x's and q's.
    let (b, w, hb) = unsafe { (Mat::slot(bias, 0, 1, x.cols).row(0), Mat::slot(head_w, 0, 1, x.cols).row(0), Mat::slot(head_b, 0, 1, 1).row(0)[0]) };
    bias_relu_dot_rows(x, b, w, hb, q);
}

/// `x ← max(x + b, 0)` row by row and `q[r] ← x[r]·w + hb`: with AVX-512
/// written in its intrinsics, since a dot product is a reduction that the
/// compiler vectorises only by its own judgement, which changed from one
/// build to the next (five times slower when it did not); the same
/// arithmetic in the same order on both paths.
fn bias_relu_dot_rows(x: Mat, b: &[f32], w: &[f32], hb: f32, q: Mat) {
    bias_relu_dot_rows_at(isa::level(), x, b, w, hb, q);
}

fn bias_relu_dot_rows_at(level: Level, x: Mat, b: &[f32], w: &[f32], hb: f32, q: Mat) {
    assert!(b.len() == x.cols && w.len() == x.cols && level <= Level::detected());
    match level {
        // SAFETY: the CPU has AVX-512F, checked just above.
        #[cfg(target_arch = "x86_64")]
        Level::Avx512 => unsafe { bias_relu_dot_rows_avx512(x, b, w, hb, q) },
        // SAFETY: the CPU has AVX2 and FMA, checked just above.
        #[cfg(target_arch = "x86_64")]
        Level::Avx2 => unsafe { bias_relu_dot_rows_avx2(x, b, w, hb, q) },
        _ => bias_relu_dot_rows_portable(x, b, w, hb, q),
    }
}

/// The portable loop compiled for AVX2: its sixteen lanes are two registers.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn bias_relu_dot_rows_avx2(x: Mat, b: &[f32], w: &[f32], hb: f32, q: Mat) {
    bias_relu_dot_rows_portable(x, b, w, hb, q);
}

#[inline(always)]
fn bias_relu_dot_rows_portable(x: Mat, b: &[f32], w: &[f32], hb: f32, q: Mat) {
    for r in 0..x.rows {
        // SAFETY: rows in bounds; x and q are distinct tensors.
        let (row, q) = unsafe { (x.row_mut(r), q.row_mut(r)) };
        // Sixteen partial sums, lane k taking columns k, k + 16, …
        let mut acc = [0.0f32; LANES];
        let split = row.len() - row.len() % LANES;
        let (head, tail) = row.split_at_mut(split);
        for ((v, b), w) in head.chunks_exact_mut(LANES).zip(b.chunks_exact(LANES)).zip(w.chunks_exact(LANES)) {
            for k in 0..LANES {
                v[k] = (v[k] + b[k]).max(0.0);
                acc[k] += v[k] * w[k];
            }
        }
        for (v, b) in tail.iter_mut().zip(&b[split..]) {
            *v = (*v + b).max(0.0);
        }
        q[0] = dot_tail(&acc, tail, &w[split..]) + hb;
    }
}

const LANES: usize = 16;

/// The lanes' sum in lane order, then the tail's products in column order.
fn dot_tail(acc: &[f32; LANES], tail: &[f32], w: &[f32]) -> f32 {
    let sum: f32 = acc.iter().sum();
    tail.iter().zip(w).fold(sum, |s, (v, w)| s + v * w)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn bias_relu_dot_rows_avx512(x: Mat, b: &[f32], w: &[f32], hb: f32, q: Mat) {
    use std::arch::x86_64::{_mm512_add_ps, _mm512_loadu_ps, _mm512_max_ps, _mm512_mul_ps, _mm512_setzero_ps, _mm512_storeu_ps};
    let split = x.cols - x.cols % LANES;
    for r in 0..x.rows {
        // SAFETY: rows in bounds; x and q are distinct tensors.
        let (row, q) = unsafe { (x.row_mut(r), q.row_mut(r)) };
        let mut acc = _mm512_setzero_ps();
        for c in (0..split).step_by(LANES) {
            // SAFETY: columns c..c + 16 are inside the row, `b` and `w` (all x.cols long).
            unsafe {
                // max(v, 0) is 0 for a NaN v, as f32::max is.
                let v = _mm512_max_ps(_mm512_add_ps(_mm512_loadu_ps(row.as_ptr().add(c)), _mm512_loadu_ps(b.as_ptr().add(c))), _mm512_setzero_ps());
                _mm512_storeu_ps(row.as_mut_ptr().add(c), v);
                acc = _mm512_add_ps(acc, _mm512_mul_ps(v, _mm512_loadu_ps(w.as_ptr().add(c))));
            }
        }
        for (v, b) in row[split..].iter_mut().zip(&b[split..]) {
            *v = (*v + b).max(0.0);
        }
        // SAFETY: a __m512 is sixteen f32s.
        let acc: [f32; LANES] = unsafe { std::mem::transmute(acc) };
        q[0] = dot_tail(&acc, &row[split..], &w[split..]) + hb;
    }
}

/// `prev ← (δ·w) ⊙ [h > 0]`: the gradient through a layer `w` and the ReLU
/// whose output was `h`, with `h`'s row `rows[r]` masking row `r` (`rows`
/// `None`: row `r`). For a scalar head (`δ` one column) the product is
/// rank one and is written straight into the masked result. With
/// `column_sums` (`(out, accumulate)`), the result's column sums go to `out`
/// in the same pass (the bias gradient of the layer below).
pub fn backprop_relu(delta: Mat, w: Mat, h: Mat, rows: Option<&[i64]>, prev: Mat, column_sums: Option<(Mat, bool)>) {
    assert!(prev.rows == delta.rows && prev.cols == w.cols && h.cols == w.cols);
    for r in 0..prev.rows {
        assert!(rows.map_or(r, |rows| rows[r] as usize) < h.rows);
    }
    // SAFETY: one row of a gradient buffer, a tensor other than the others.
    let sums = column_sums.map(|(out, accumulate)| {
        assert!(out.rows == 1 && out.cols == prev.cols);
        let out = unsafe { out.row_mut(0) };
        if !accumulate {
            out.fill(0.0);
        }
        out
    });
    if delta.cols != 1 {
        gemm(delta, false, w, false, false, prev);
        return relu_mask(prev, h, rows, sums);
    }
    assert!(w.rows == 1);
    // SAFETY: one row of w, a tensor other than prev's.
    rank_one_relu(delta, unsafe { w.row(0) }, h, rows, prev, sums);
}

multiversioned! {
    /// `δ ← δ ⊙ [h > 0]`, `h`'s row `rows[r]` masking `δ`'s row `r`; `sums += Σ_rows δ`.
    fn relu_mask(delta: Mat, h: Mat, rows: Option<&[i64]>, sums: Option<&mut [f32]>) {
        let mut sums = sums;
        for r in 0..delta.rows {
            let src = rows.map_or(r, |rows| rows[r] as usize);
            // SAFETY: distinct tensors, rows in bounds (checked by the caller).
            let (d, h) = unsafe { (delta.row_mut(r), h.row(src)) };
            // A select, not a branch: it vectorises.
            d.iter_mut().zip(h).for_each(|(d, &h)| *d = if h > 0.0 { *d } else { 0.0 });
            if let Some(sums) = sums.as_deref_mut() {
                sums.iter_mut().zip(&*d).for_each(|(s, d)| *s += d);
            }
        }
    }
}

multiversioned! {
    /// `prev[r] ← δ[r]·w ⊙ [h[rows[r]] > 0]` for a one-column `δ`; `sums += Σ_rows prev`.
    fn rank_one_relu(delta: Mat, w: &[f32], h: Mat, rows: Option<&[i64]>, prev: Mat, sums: Option<&mut [f32]>) {
        let mut sums = sums;
        for r in 0..prev.rows {
            let src = rows.map_or(r, |rows| rows[r] as usize);
            // SAFETY: distinct tensors, rows in bounds (checked by the caller).
            let (p, h, d) = unsafe { (prev.row_mut(r), h.row(src), delta.row(r)[0]) };
            for ((p, &h), &w) in p.iter_mut().zip(h).zip(w) {
                *p = if h > 0.0 { d * w } else { 0.0 };
            }
            if let Some(sums) = sums.as_deref_mut() {
                sums.iter_mut().zip(&*p).for_each(|(s, p)| *s += p);
            }
        }
    }
}

/// `out ← Σ_rows x` (or `out += Σ_rows x` when `accumulate`), `out` one row
/// of `x.cols` floats.
pub fn column_sums(x: Mat, out: Mat, accumulate: bool) {
    assert!(out.rows == 1 && out.cols == x.cols);
    // SAFETY: one row of a tensor other than x's.
    let out = unsafe { out.row_mut(0) };
    if !accumulate {
        out.fill(0.0);
    }
    add_rows(x, out);
}

multiversioned! {
    fn add_rows(x: Mat, out: &mut [f32]) {
        for r in 0..x.rows {
            // SAFETY: rows in bounds; out is another tensor's.
            let row = unsafe { x.row(r) };
            out.iter_mut().zip(row).for_each(|(o, v)| *o += v);
        }
    }
}

/// The floats of the contiguous `f32` CPU tensor `t`, for the short loops
/// of a loss or a target over a batch's values. Like a [`Mat`], the slice
/// must not outlive a write to `t` through another handle.
pub fn values(t: &Tensor) -> &[f32] {
    assert!(t.kind() == Kind::Float && t.device() == Device::Cpu && t.is_contiguous(), "a contiguous f32 CPU tensor");
    if t.numel() == 0 {
        return &[];
    }
    // SAFETY: `numel` contiguous floats of a tensor that outlives the borrow.
    unsafe { std::slice::from_raw_parts(t.data_ptr() as *const f32, t.numel()) }
}

/// A new `rows × cols` `f32` CPU tensor holding `values`, row-major.
pub fn from_values(values: &[f32], rows: usize, cols: usize) -> Tensor {
    assert_eq!(values.len(), rows * cols);
    let t = Tensor::empty([rows as i64, cols as i64], (Kind::Float, Device::Cpu));
    // SAFETY: a fresh contiguous tensor of exactly values.len() floats.
    unsafe { std::slice::from_raw_parts_mut(t.data_ptr() as *mut f32, values.len()) }.copy_from_slice(values);
    t
}

/// Row `rows[r]` of `dst` ← row `r` of `src`.
pub fn scatter_rows(dst: Mat, rows: &[i64], src: Mat) {
    assert!(dst.cols == src.cols && rows.len() == src.rows);
    for (r, &to) in rows.iter().enumerate() {
        assert!((to as usize) < dst.rows);
        // SAFETY: distinct tensors, rows in bounds.
        unsafe { dst.row_mut(to as usize).copy_from_slice(src.row(r)) };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Standard-normal test data from a fixed stream (never libtorch's global generator).
    fn randn(shape: [i64; 2], seed: u64) -> Tensor {
        crate::nn::standard_normal(&shape, &mut crate::nn::run_rng(seed, 0), Device::Cpu)
    }

    /// Units in the last place between `a` and the correctly rounded `b`.
    fn ulps(a: f32, b: f64) -> f64 {
        let b32 = b as f32;
        (a as f64 - b).abs() / (f32::from_bits(b32.to_bits() + 1) as f64 - b32 as f64).abs()
    }

    #[test]
    fn exp_and_ln_are_within_two_ulps() {
        // Against f64 results rounded once, over the ranges a squashed
        // Gaussian feeds them and beyond.
        let mut worst = (0.0f64, 0.0f64);
        for i in -870_000..=887_000 {
            // (e^88.7 is just under f32's largest value.)
            let x = i as f32 * 1e-4;
            worst.0 = worst.0.max(ulps(exp(x), (x as f64).exp()));
        }
        for i in 1..=2_000_000 {
            let x = i as f32 * 1e-6 * (1.0 + i as f32 * 1e-4);
            worst.1 = worst.1.max(ulps(ln(x), (x as f64).ln()));
        }
        assert!(worst.0 <= 2.0 && worst.1 <= 2.0, "worst ulps: exp {}, ln {}", worst.0, worst.1);
        assert_eq!((exp(-100.0), exp(100.0), exp(0.0), ln(1.0)), (0.0, f32::INFINITY, 1.0, 0.0));
    }

    #[test]
    fn the_fused_head_is_the_same_on_every_path() {
        // 37 columns: two blocks of sixteen lanes and a tail; bitwise equal.
        let o = (Kind::Float, Device::Cpu);
        let (x, b, w) = (randn([5, 37], 6), randn([1, 37], 7).view([-1]), randn([1, 37], 8).view([-1]));
        let (b, w) = (Vec::<f32>::try_from(&b).unwrap(), Vec::<f32>::try_from(&w).unwrap());
        let run = |f: fn(Mat, &[f32], &[f32], f32, Mat)| {
            let (x, q) = (x.copy(), Tensor::zeros([5, 1], o));
            f(Mat::of(&x), &b, &w, 0.25, Mat::of(&q));
            (Vec::<f32>::try_from(x.flatten(0, -1)).unwrap(), Vec::<f32>::try_from(q.flatten(0, -1)).unwrap())
        };
        let (x_ours, q_ours) = run(bias_relu_dot_rows_portable);
        for level in Level::ALL.into_iter().filter(|l| *l <= Level::detected()) {
            assert_eq!(
                (x_ours.clone(), q_ours.clone()),
                run(match level {
                    Level::Portable => |x, b, w, hb, q| bias_relu_dot_rows_at(Level::Portable, x, b, w, hb, q),
                    Level::Avx2 => |x, b, w, hb, q| bias_relu_dot_rows_at(Level::Avx2, x, b, w, hb, q),
                    Level::Avx512 => |x, b, w, hb, q| bias_relu_dot_rows_at(Level::Avx512, x, b, w, hb, q),
                }),
                "{}",
                level.name()
            );
        }
        let relu: Vec<f32> = Vec::<f32>::try_from(x.flatten(0, -1))
            .unwrap()
            .chunks(37)
            .flat_map(|r| r.iter().zip(&b).map(|(v, b)| (v + b).max(0.0)).collect::<Vec<_>>())
            .collect();
        assert_eq!(x_ours, relu);
        for (r, q) in q_ours.iter().enumerate() {
            let want: f64 = relu[r * 37..(r + 1) * 37].iter().zip(&w).map(|(v, w)| (*v as f64) * (*w as f64)).sum::<f64>() + 0.25;
            assert!((*q as f64 - want).abs() < 1e-4, "{q} vs {want}");
        }
    }

    #[test]
    fn elementwise_passes() {
        let x = Tensor::from_slice(&[1.0f32, -2.0, 0.5, -0.25]).reshape([2, 2]);
        let b = Tensor::from_slice(&[0.5f32, 1.0]);
        add_bias(Mat::of(&x), &b, true);
        assert_eq!(Vec::<f32>::try_from(x.flatten(0, -1)).unwrap(), [1.5, 0.0, 1.0, 0.75]);
        let d = Tensor::from_slice(&[3.0f32, 4.0]).reshape([1, 2]);
        relu_mask(Mat::of(&d), Mat::of(&x), Some(&[0]), None);
        let w = Tensor::from_slice(&[2.0f32, 3.0]).reshape([1, 2]);
        let prev = Tensor::zeros([1, 2], (Kind::Float, Device::Cpu));
        let bias_grad = Tensor::from_slice(&[1.0f32, 1.0]);
        backprop_relu(
            Mat::of(&Tensor::from_slice(&[-1.0f32]).reshape([1, 1])),
            Mat::of(&w),
            Mat::of(&x),
            Some(&[1]),
            Mat::of(&prev),
            Some((Mat::slot(&bias_grad, 0, 1, 2), true)),
        );
        assert_eq!(Vec::<f32>::try_from(prev.flatten(0, -1)).unwrap(), [-2.0, -3.0]);
        assert_eq!(Vec::<f32>::try_from(&bias_grad).unwrap(), [-1.0, -2.0]);
        assert_eq!(Vec::<f32>::try_from(d.flatten(0, -1)).unwrap(), [3.0, 0.0]);
        let sums = Tensor::from_slice(&[10.0f32, 10.0]);
        column_sums(Mat::of(&x), Mat::slot(&sums, 0, 1, 2), true);
        assert_eq!(Vec::<f32>::try_from(&sums).unwrap(), [12.5, 10.75]);
    }
}
