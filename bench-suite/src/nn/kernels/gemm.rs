//! The CPU learners' matrix product, `C ← op(A)·op(B)` or `C += op(A)·op(B)`,
//! with each output element's arithmetic fixed by this code, not by the CPU:
//!
//! ```text
//! c_ij = fma(a_i,K−1, b_K−1,j, … fma(a_i1, b_1j, fma(a_i0, b_0j, c⁰_ij)) … )
//! ```
//!
//! one fused multiply-add per term, `k` in increasing order, from `c⁰ = 0`
//! (or the old `c_ij` when accumulating). A fused multiply-add rounds once,
//! exactly as IEEE 754 defines it, so the AVX-512 kernel (sixteen lanes),
//! the AVX2 one (eight) and the portable one (`f32::mul_add`) give the same
//! bits: they differ only in how many output elements they compute side by
//! side, never in how one element is summed. BLAS libraries split the sum
//! over `k` in ways that depend on the CPU (MKL: its instruction set and
//! vendor), which is what this replaces.
//!
//! The shape is the textbook one (Goto's): a micro-kernel keeps an
//! `MR × NR` block of `C` in registers while it runs down `k`, reading `A`
//! and `B` where they lie when their rows are contiguous and from packed
//! panels (`MR` rows of `A`, `NR` columns of `B`) otherwise. A long
//! `k` is cut into blocks of [`KC`]; the next block resumes from the `f32`
//! partial sums in `C`, so the cut changes nothing. Where it is cheaper
//! (a `C` narrower than a vector, an operand that would need a transposing
//! copy), the product is computed transposed (`Cᵀ = op(B)ᵀ·op(A)ᵀ`), which
//! pairs the same operands in the same order.
use std::cell::RefCell;

use super::Mat;
use crate::nn::isa::{self, Level};

/// Rows of `k` per packed block: a `KC × NR` panel of `B` stays in L1.
const KC: usize = 256;

/// `c ← op(a)·op(b)` (`c += …` when `accumulate`), row-major; `op(x)` is
/// `xᵀ` when its flag is set.
pub fn gemm(a: Mat, trans_a: bool, b: Mat, trans_b: bool, accumulate: bool, c: Mat) {
    gemm_at(isa::level(), a, trans_a, b, trans_b, accumulate, c);
}

/// [`gemm`] on the kernel of `level` (which the CPU must have).
pub(in crate::nn) fn gemm_at(level: Level, a: Mat, trans_a: bool, b: Mat, trans_b: bool, accumulate: bool, c: Mat) {
    let (m, k) = if trans_a { (a.cols, a.rows) } else { (a.rows, a.cols) };
    let (kb, n) = if trans_b { (b.cols, b.rows) } else { (b.rows, b.cols) };
    assert!(k == kb && c.rows == m && c.cols == n, "gemm shapes: {m}×{k} · {kb}×{n} → {}×{}", c.rows, c.cols);
    assert!(level <= Level::detected(), "the {} kernels on a CPU without them", level.name());
    let a = Strided::of(a, trans_a);
    let b = Strided::of(b, trans_b);
    let c = Strided::of(c, false);
    let problem = Problem { m, n, k, a, b, c };
    // SAFETY: the views describe memory inside the three tensors (their
    // shapes are checked above and in `Mat`), the CPU has `level`'s
    // instructions (checked above), and only `c` is written.
    PACKED.with_borrow_mut(|packed| unsafe {
        match level {
            #[cfg(target_arch = "x86_64")]
            Level::Avx512 => x86::avx512(&problem, accumulate, packed),
            #[cfg(target_arch = "x86_64")]
            Level::Avx2 => x86::avx2(&problem, accumulate, packed),
            _ => portable(&problem, accumulate, packed),
        }
    })
}

/// A matrix by its element strides: `(i, j)` is at `ptr + i·rs + j·cs`.
#[derive(Clone, Copy)]
struct Strided {
    ptr: *mut f32,
    rs: usize,
    cs: usize,
}

impl Strided {
    /// `op(x)` of a row-major view.
    fn of(x: Mat, trans: bool) -> Strided {
        if trans { Strided { ptr: x.ptr, rs: 1, cs: x.ld } } else { Strided { ptr: x.ptr, rs: x.ld, cs: 1 } }
    }

    /// The transpose.
    fn t(self) -> Strided {
        Strided { rs: self.cs, cs: self.rs, ..self }
    }

    /// The address of `(i, j)`.
    ///
    /// # Safety
    /// `(i, j)` must be inside the matrix.
    #[inline(always)]
    unsafe fn at(self, i: usize, j: usize) -> *mut f32 {
        // SAFETY: in bounds by the caller.
        unsafe { self.ptr.add(i * self.rs + j * self.cs) }
    }
}

/// `C (m × n) ← A (m × k) · B (k × n)`.
struct Problem {
    m: usize,
    n: usize,
    k: usize,
    a: Strided,
    b: Strided,
    c: Strided,
}

impl Problem {
    /// The same products transposed: `Cᵀ ← Bᵀ·Aᵀ` pairs the same operands,
    /// `k` in the same order, so it gives the same bits.
    fn t(&self) -> Problem {
        Problem { m: self.n, n: self.m, k: self.k, a: self.b.t(), b: self.a.t(), c: self.c.t() }
    }

    /// A rough cost in cycles on an `MR × NR` kernel of `NR / 2` lanes: its
    /// padded multiply-adds at two vectors a cycle, plus what [`drive`]
    /// copies (packed panels; blocks of a `C` with strided columns). It
    /// only chooses between a product and its transpose.
    fn cost<const MR: usize, const NR: usize>(&self) -> f64 {
        let (m, n, k) = (self.m, self.n, self.k);
        let fmas = (m.div_ceil(MR) * MR * n.div_ceil(NR) * NR * k) as f64 / NR as f64;
        let pack_a = if self.a.cs == 1 { 0.0 } else { 0.5 * (m * k) as f64 };
        let pack_b = if self.b.cs == 1 { 0.0 } else { (n * k) as f64 };
        let strided_c = if self.c.cs == 1 { 0.0 } else { (m * n) as f64 };
        fmas + pack_a + pack_b + strided_c
    }
}

thread_local! {
    /// The packed panels of `A` and of `B`, reused from product to product.
    static PACKED: RefCell<Packed> = const { RefCell::new(Packed { a: Vec::new(), b: Vec::new() }) };
}

/// Packing buffers.
struct Packed {
    a: Vec<f32>,
    b: Vec<f32>,
}

/// The blocked product on an `MR × NR` micro-kernel,
/// `block(kc, a, a_rs, a_cs, b, b_rs, c, ldc, load)`: the `MR × NR` block
/// at `c` (row stride `ldc`, columns contiguous), from `c`'s values when
/// `load`, else from zero, one fused multiply-add per `p` in `0..kc`:
/// `c[i][j] = fma(a[i·a_rs + p·a_cs], b[p·b_rs + j], c[i][j])`.
///
/// An operand is read where it lies when each of its rows is contiguous
/// along its own index (a row of `A` along `p`, a row of `B` along `j`);
/// otherwise it is packed into panels (`kc × MR` of `A`, `kc × NR` of `B`,
/// `p` major), and so are the last, partial panels of either (padded with
/// zeros, which only fill lanes that are never stored). Each instruction set's entry
/// point inlines this with its own kernel, so that the loops and the packing
/// are compiled for that instruction set too and the kernel is inlined into
/// them.
///
/// # Safety
/// The problem's views are in bounds and the CPU has the kernel's
/// instructions; `block` may assume that its operands hold `kc` steps and
/// `c` a whole block.
#[inline(always)]
unsafe fn drive<const MR: usize, const NR: usize>(
    p: &Problem,
    accumulate: bool,
    packed: &mut Packed,
    block: impl Fn(usize, *const f32, usize, usize, *const f32, usize, *mut f32, usize, bool),
) {
    // Vectorise across whichever of C's dimensions costs less.
    let transposed = p.t();
    let p = if transposed.cost::<MR, NR>() < p.cost::<MR, NR>() { &transposed } else { p };
    let (m, n, k) = (p.m, p.n, p.k);
    if m == 0 || n == 0 {
        return;
    }
    if k == 0 {
        if !accumulate {
            for i in 0..m {
                for j in 0..n {
                    // SAFETY: (i, j) is inside C.
                    unsafe { *p.c.at(i, j) = 0.0 };
                }
            }
        }
        return;
    }
    let (m_full, n_full) = (m / MR, n / NR);
    // A row of B, or MR values of A, are read in place only where they are
    // contiguous in memory; consecutive `p` a whole row apart would map
    // onto a few cache sets and evict each other.
    let (a_direct, b_direct) = (p.a.cs == 1, p.b.cs == 1);
    for k0 in (0..k).step_by(KC) {
        let kc = KC.min(k - k0);
        // SAFETY: rows k0..k0 + kc of B and columns k0..k0 + kc of A are in bounds.
        unsafe {
            pack(&mut packed.b, p.b.t(), if b_direct { n_full * NR } else { 0 }, n, k0, kc, NR);
            pack(&mut packed.a, p.a, if a_direct { m_full * MR } else { 0 }, m, k0, kc, MR);
        }
        let load = accumulate || k0 > 0;
        for jp in 0..n.div_ceil(NR) {
            let (j0, nr) = (jp * NR, NR.min(n - jp * NR));
            let (b_block, b_rs) = match (b_direct, jp < n_full) {
                // SAFETY: (k0, j0) is inside B.
                (true, true) => (unsafe { p.b.at(k0, j0) } as *const f32, p.b.rs),
                (true, false) => (packed.b.as_ptr(), NR),
                (false, _) => (packed.b[jp * kc * NR..].as_ptr(), NR),
            };
            for ip in 0..m.div_ceil(MR) {
                let (i0, mr) = (ip * MR, MR.min(m - ip * MR));
                // SAFETY: (i0, k0) is inside A.
                let (a_block, a_rs, a_cs) = match (a_direct, ip < m_full) {
                    (true, true) => (unsafe { p.a.at(i0, k0) } as *const f32, p.a.rs, p.a.cs),
                    (true, false) => (packed.a.as_ptr(), 1, MR),
                    (false, _) => (packed.a[ip * kc * MR..].as_ptr(), 1, MR),
                };
                if mr == MR && nr == NR && p.c.cs == 1 {
                    // SAFETY: the block lies inside C, with contiguous columns.
                    block(kc, a_block, a_rs, a_cs, b_block, b_rs, unsafe { p.c.at(i0, j0) }, p.c.rs, load);
                    continue;
                }
                // At C's edge (or with strided columns): the block in a
                // local one, of which the mr × nr inside C are copied.
                let mut local = [[0.0f32; NR]; MR];
                // SAFETY: (i0 + i, j0 + j) is inside C for i < mr, j < nr.
                unsafe {
                    if load {
                        for (i, row) in local.iter_mut().enumerate().take(mr) {
                            for (j, x) in row.iter_mut().enumerate().take(nr) {
                                *x = *p.c.at(i0 + i, j0 + j);
                            }
                        }
                    }
                    block(kc, a_block, a_rs, a_cs, b_block, b_rs, local.as_mut_ptr().cast(), NR, load);
                    for (i, row) in local.iter().enumerate().take(mr) {
                        for (j, x) in row.iter().enumerate().take(nr) {
                            *p.c.at(i0 + i, j0 + j) = *x;
                        }
                    }
                }
            }
        }
    }
}

/// Packs rows `from..rows` of `x` (whose columns `k0..k0 + kc` are read)
/// into panels of `width` rows, each panel `kc × width` with `p` major,
/// rows past the end zero.
///
/// # Safety
/// `x` holds `rows` rows and `k0 + kc` columns.
#[inline(always)]
unsafe fn pack(buffer: &mut Vec<f32>, x: Strided, from: usize, rows: usize, k0: usize, kc: usize, width: usize) {
    let panels = (rows - from).div_ceil(width);
    buffer.clear();
    buffer.resize(panels * kc * width, 0.0);
    for panel in 0..panels {
        let out = &mut buffer[panel * kc * width..(panel + 1) * kc * width];
        let (r0, live) = (from + panel * width, width.min(rows - from - panel * width));
        // Read along whichever index is contiguous in memory.
        if x.cs == 1 {
            for r in 0..live {
                for p in 0..kc {
                    // SAFETY: (r0 + r, k0 + p) is inside x.
                    out[p * width + r] = unsafe { *x.at(r0 + r, k0 + p) };
                }
            }
        } else {
            for p in 0..kc {
                for r in 0..live {
                    // SAFETY: as above.
                    out[p * width + r] = unsafe { *x.at(r0 + r, k0 + p) };
                }
            }
        }
    }
}

/// The portable kernel's block: 4 × 16.
const PORTABLE: (usize, usize) = (4, 16);

/// The portable micro-kernel (see [`drive`]): `f32::mul_add` on each element.
///
/// # Safety
/// As for [`drive`]'s `block`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
unsafe fn portable_block(kc: usize, a: *const f32, a_rs: usize, a_cs: usize, b: *const f32, b_rs: usize, c: *mut f32, ldc: usize, load: bool) {
    const MR: usize = PORTABLE.0;
    const NR: usize = PORTABLE.1;
    let mut acc = [[0.0f32; NR]; MR];
    // SAFETY: the block and the operands are in bounds by the contract.
    unsafe {
        if load {
            for (i, row) in acc.iter_mut().enumerate() {
                row.copy_from_slice(std::slice::from_raw_parts(c.add(i * ldc), NR));
            }
        }
        for p in 0..kc {
            let bp = std::slice::from_raw_parts(b.add(p * b_rs), NR);
            for (i, row) in acc.iter_mut().enumerate() {
                let ai = *a.add(i * a_rs + p * a_cs);
                for (c, &bj) in row.iter_mut().zip(bp) {
                    *c = ai.mul_add(bj, *c);
                }
            }
        }
        for (i, row) in acc.iter().enumerate() {
            std::slice::from_raw_parts_mut(c.add(i * ldc), NR).copy_from_slice(row);
        }
    }
}

/// The product on the portable kernel.
///
/// # Safety
/// The problem's views are in bounds.
unsafe fn portable(p: &Problem, accumulate: bool, packed: &mut Packed) {
    // SAFETY: by this function's contract.
    unsafe {
        drive::<{ PORTABLE.0 }, { PORTABLE.1 }>(p, accumulate, packed, |kc, a, a_rs, a_cs, b, b_rs, c, ldc, load| {
            portable_block(kc, a, a_rs, a_cs, b, b_rs, c, ldc, load)
        })
    }
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    use std::arch::x86_64::*;

    use super::{Packed, Problem, drive};

    /// AVX-512F: an 8 × 32 block of C in sixteen registers (two per row).
    ///
    /// # Safety
    /// As for [`super::drive`]'s `block`.
    #[target_feature(enable = "avx512f")]
    #[inline]
    #[allow(clippy::too_many_arguments)]
    unsafe fn avx512_block(kc: usize, a: *const f32, a_rs: usize, a_cs: usize, b: *const f32, b_rs: usize, c: *mut f32, ldc: usize, load: bool) {
        // SAFETY: in bounds by the contract.
        unsafe {
            let mut acc = [[_mm512_setzero_ps(); 2]; 8];
            if load {
                for (i, row) in acc.iter_mut().enumerate() {
                    *row = [_mm512_loadu_ps(c.add(i * ldc)), _mm512_loadu_ps(c.add(i * ldc + 16))];
                }
            }
            let rows: [usize; 8] = std::array::from_fn(|i| i * a_rs);
            for p in 0..kc {
                let (bp, ap) = (b.add(p * b_rs), a.add(p * a_cs));
                let (b0, b1) = (_mm512_loadu_ps(bp), _mm512_loadu_ps(bp.add(16)));
                for (row, &offset) in acc.iter_mut().zip(&rows) {
                    let ai = _mm512_set1_ps(*ap.add(offset));
                    *row = [_mm512_fmadd_ps(ai, b0, row[0]), _mm512_fmadd_ps(ai, b1, row[1])];
                }
            }
            for (i, row) in acc.iter().enumerate() {
                _mm512_storeu_ps(c.add(i * ldc), row[0]);
                _mm512_storeu_ps(c.add(i * ldc + 16), row[1]);
            }
        }
    }

    /// AVX2 with FMA: a 6 × 16 block of C in twelve registers (two per row).
    ///
    /// # Safety
    /// As for [`super::drive`]'s `block`.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    #[allow(clippy::too_many_arguments)]
    unsafe fn avx2_block(kc: usize, a: *const f32, a_rs: usize, a_cs: usize, b: *const f32, b_rs: usize, c: *mut f32, ldc: usize, load: bool) {
        // SAFETY: in bounds by the contract.
        unsafe {
            let mut acc = [[_mm256_setzero_ps(); 2]; 6];
            if load {
                for (i, row) in acc.iter_mut().enumerate() {
                    *row = [_mm256_loadu_ps(c.add(i * ldc)), _mm256_loadu_ps(c.add(i * ldc + 8))];
                }
            }
            let rows: [usize; 6] = std::array::from_fn(|i| i * a_rs);
            for p in 0..kc {
                let (bp, ap) = (b.add(p * b_rs), a.add(p * a_cs));
                let (b0, b1) = (_mm256_loadu_ps(bp), _mm256_loadu_ps(bp.add(8)));
                for (row, &offset) in acc.iter_mut().zip(&rows) {
                    let ai = _mm256_set1_ps(*ap.add(offset));
                    *row = [_mm256_fmadd_ps(ai, b0, row[0]), _mm256_fmadd_ps(ai, b1, row[1])];
                }
            }
            for (i, row) in acc.iter().enumerate() {
                _mm256_storeu_ps(c.add(i * ldc), row[0]);
                _mm256_storeu_ps(c.add(i * ldc + 8), row[1]);
            }
        }
    }

    /// The product on the AVX-512 kernel.
    ///
    /// # Safety
    /// The CPU has AVX-512F; the problem's views are in bounds.
    #[target_feature(enable = "avx512f")]
    pub(super) unsafe fn avx512(p: &Problem, accumulate: bool, packed: &mut Packed) {
        // SAFETY: by this function's contract.
        unsafe { drive::<8, 32>(p, accumulate, packed, |kc, a, a_rs, a_cs, b, b_rs, c, ldc, load| avx512_block(kc, a, a_rs, a_cs, b, b_rs, c, ldc, load)) }
    }

    /// The product on the AVX2 kernel.
    ///
    /// # Safety
    /// The CPU has AVX2 and FMA; the problem's views are in bounds.
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn avx2(p: &Problem, accumulate: bool, packed: &mut Packed) {
        // SAFETY: by this function's contract.
        unsafe { drive::<6, 16>(p, accumulate, packed, |kc, a, a_rs, a_cs, b, b_rs, c, ldc, load| avx2_block(kc, a, a_rs, a_cs, b, b_rs, c, ldc, load)) }
    }
}

#[cfg(test)]
mod tests {
    use tch::{Device, Kind, Tensor};

    use super::*;

    fn randn(shape: [i64; 2], seed: u64) -> Tensor {
        crate::nn::standard_normal(&shape, &mut crate::nn::run_rng(seed, 0), Device::Cpu)
    }

    fn values(t: &Tensor) -> Vec<f32> {
        Vec::<f32>::try_from(t.flatten(0, -1)).unwrap()
    }

    /// The definition, element by element: a chain of `f32::mul_add` over `k`.
    fn reference(a: &[f32], b: &[f32], c: &mut [f32], (m, n, k): (usize, usize, usize), accumulate: bool) {
        for i in 0..m {
            for j in 0..n {
                let mut s = if accumulate { c[i * n + j] } else { 0.0 };
                for p in 0..k {
                    s = a[i * k + p].mul_add(b[p * n + j], s);
                }
                c[i * n + j] = s;
            }
        }
    }

    /// Every level this CPU has, on shapes with edges in every dimension,
    /// both transposes, both orientations, a `k` longer than one block, and
    /// accumulation: each equal bit for bit to the element-wise definition.
    #[test]
    fn every_kernel_is_the_fused_chain_over_k_in_order() {
        let levels: Vec<Level> = Level::ALL.into_iter().filter(|l| *l <= Level::detected()).collect();
        for (m, n, k) in [(1, 1, 1), (5, 3, 7), (13, 37, 19), (256, 6, 24), (6, 256, 256), (40, 33, 600), (17, 64, 0)] {
            let (a, b, c0) = (randn([m, k], 1), randn([k, n], 2), randn([m, n], 3));
            let (av, bv) = (values(&a), values(&b));
            for accumulate in [false, true] {
                let mut want = values(&c0);
                reference(&av, &bv, &mut want, (m as usize, n as usize, k as usize), accumulate);
                for &level in &levels {
                    for (ta, tb) in [(false, false), (true, false), (false, true), (true, true)] {
                        // op(x) = x with x stored transposed when its flag is set.
                        let a_in = if ta { a.tr().contiguous() } else { a.shallow_clone() };
                        let b_in = if tb { b.tr().contiguous() } else { b.shallow_clone() };
                        let c = c0.copy();
                        gemm_at(level, Mat::of(&a_in), ta, Mat::of(&b_in), tb, accumulate, Mat::of(&c));
                        assert!(values(&c) == want, "{} {m}×{n}×{k} transposes ({ta}, {tb}) accumulate {accumulate}", level.name());
                    }
                }
            }
        }
    }

    #[test]
    fn gemm_writes_only_its_block_of_a_wider_matrix() {
        let (a, b) = (randn([7, 5], 4), randn([3, 7], 5));
        let wide = Tensor::zeros([5, 40], (Kind::Float, Device::Cpu));
        gemm(Mat::of(&a), true, Mat::of(&b), true, false, Mat::of(&wide).columns(1, 3));
        let want = a.tr().matmul(&b.tr());
        assert!(f64::try_from((wide.narrow(1, 1, 3) - want).abs().max()).unwrap() < 1e-5);
        assert_eq!(f64::try_from(wide.narrow(1, 4, 36).abs().sum(Kind::Float)).unwrap(), 0.0);
        assert_eq!(f64::try_from(wide.narrow(1, 0, 1).abs().sum(Kind::Float)).unwrap(), 0.0);
    }
}
