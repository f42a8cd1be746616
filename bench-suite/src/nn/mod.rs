//! Network pieces shared by every algorithm, one job per file:
//!
//! - `rng` — the run's random number generator ([`RunRng`]) and tensors drawn from it;
//! - `mlp` — the [`Mlp`] (a ReLU torso or Acme's LayerNorm torso, [`Torso`]),
//!   its taped forward pass and hand-written backward pass, its input Jacobian;
//! - `lipsnet` — [`LipsNet`], SAC's policy network for the LipsNet method;
//! - `autograd` — the glue to libtorch's autograd for the maths after a network;
//! - `optim` — [`FlatParams`], [`Adam`], clipping by the global norm;
//! - `networks` — [`ActionScale`], [`DeterministicActor`], [`Critic`],
//!   [`TwinCritic`], and [`WithTarget`] (a network with its target copy);
//! - `squashed_gaussian` — SAC's policy ([`SquashedGaussianActor`] on a
//!   [`PolicyNet`]) and the reductions SAC's update takes over its draws;
//! - `tensors` — observations in, actions out, replay rows;
//! - `isa` — which instruction set the CPU kernels run on ([`isa::level`]),
//!   libtorch's kernels pinned to one ([`isa::pin_libtorch`]), and a run's
//!   [`isa::Fingerprint`];
//! - `kernels` (private) — the CPU path: the matrix product and vectorised
//!   loops on tensors' memory, behind the tensor forms above, with the same
//!   bits on every CPU.
//!
//! **Invariant:** nothing here draws from libtorch's process-wide generator.
//! Weights are initialised from the run's own [`RunRng`], so runs sharing a
//! process (threads of a sweep, tests) stay bit-for-bit deterministic.
use tch::Tensor;

mod autograd;
pub mod isa;
mod kernels;
mod lipsnet;
mod mlp;
mod networks;
mod optim;
mod rng;
mod spectral_norm;
mod squashed_gaussian;
mod tensors;

#[cfg(test)]
pub(crate) use autograd::load_flat;
pub use autograd::{grad, leaf, tanh, vjp};
/// Runs `f` on the libtorch operators' path (the one CUDA takes) on a CPU,
/// so that tests can hold the CPU path to it.
#[cfg(test)]
pub(crate) use kernels::with_tensor_ops;
pub use lipsnet::{LipsNet, LipsNetShape, LipsTape, MeanSquash};
pub use mlp::{GradWrite, InputJacobian, LastLayer, Mlp, Tape, Taped, TapedNetwork, Torso};
pub use networks::{ActionScale, Critic, DeterministicActor, TwinCritic, WithTarget, init_like_pytorch, reinit_uniform};
pub use optim::{Adam, FlatParams, clip_grad_norm};
pub use rng::{RunRng, run_rng, standard_normal};
pub use spectral_norm::{NormalisedLayers, SpectralNorm};
pub use squashed_gaussian::{PolicyNet, PolicyObjective, PolicyTape, SquashedGaussianActor, SquashedSample, soft_bellman_target};
pub use tensors::{first_row, obs_tensor, rows_tensor};

/// Makes the calling thread run its tensor work on one thread.
///
/// Call it first in every thread that touches tensors (sweep workers, actor
/// threads, benchmarks). libtorch's `set_num_threads` is process-wide only
/// in name: it sets OpenMP's thread count (a per-thread setting) and MKL's
/// thread-local count for the calling thread; a reduction split over
/// threads sums in another order and gives other bits. One thread per run
/// makes results independent of the machine and lets `--jobs N` use N
/// cores. (The suite's own kernels run on the calling thread only.)
pub fn use_one_compute_thread() {
    tch::set_num_threads(1);
}

/// `out ← op(a)·op(b)` through the CPU learners' own matrix product (fixed
/// arithmetic, the same bits on every CPU; see `kernels/gemm.rs`), where
/// `op(x)` is `xᵀ` when its flag is set and `x` is stored as `op(x)`'s
/// transpose then. All three are 2-D `f32` CPU tensors with contiguous rows;
/// for benchmarks and for agents of one's own.
pub fn matmul_into(a: &Tensor, trans_a: bool, b: &Tensor, trans_b: bool, out: &Tensor) {
    kernels::gemm(kernels::Mat::of(a), trans_a, kernels::Mat::of(b), trans_b, false, kernels::Mat::of(out));
}

/// Helpers of the tests that hold hand-written passes to autograd.
#[cfg(test)]
pub(crate) mod testing {
    use tch::Tensor;

    /// `t`'s values, flattened.
    pub(crate) fn flat(t: &Tensor) -> Vec<f32> {
        Vec::<f32>::try_from(t.flatten(0, -1)).unwrap()
    }

    /// Each `got` within `tol` of `want`, relative to `1 + |want|`.
    pub(crate) fn assert_close(got: &[f32], want: &[f32], tol: f32) {
        assert_eq!(got.len(), want.len());
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() <= tol * (1.0 + w.abs()), "got {g}, want {w}");
        }
    }
}
