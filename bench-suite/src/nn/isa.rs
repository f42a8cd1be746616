//! Which instruction set the CPU learners' arithmetic runs on, and the one
//! setting that keeps libtorch's own kernels from choosing theirs by CPU.
//!
//! The suite's kernels (`kernels`) have three paths — AVX-512, AVX2 with
//! FMA, and portable Rust — that compute the same operations in the same
//! order, so they give the same bits; [`level`] says which one runs: the
//! widest the CPU has, or the one named by `GRADCAPS_KERNELS`
//! (`avx512`, `avx2`, `portable`), which is how a test holds the paths to
//! each other on one machine.
//!
//! libtorch's elementwise kernels and reductions (the autograd of the
//! squashing heads, the regularisers, D4PG's cross-entropy, the soft
//! target update) are compiled for several instruction sets too, and those
//! differ in their fused multiply-adds and in how many lanes a reduction
//! sums at once. [`pin_libtorch`] fixes them to libtorch's AVX2 build, which
//! every x86-64 CPU with AVX2 and FMA runs the same way.
use std::sync::OnceLock;

/// The environment variable that forces a kernel path.
pub const KERNELS_VAR: &str = "GRADCAPS_KERNELS";
/// libtorch's switch for its CPU kernels, read once, when it first dispatches.
pub const ATEN_VAR: &str = "ATEN_CPU_CAPABILITY";

/// An instruction-set level of the suite's CPU kernels, narrowest first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Level {
    /// Plain Rust for the baseline x86-64 (or any other architecture);
    /// fused multiply-adds through `f32::mul_add`.
    Portable,
    /// AVX2 with FMA: eight lanes.
    Avx2,
    /// AVX-512F: sixteen lanes.
    Avx512,
}

impl Level {
    /// The name `GRADCAPS_KERNELS` takes and the timing sidecar records.
    pub fn name(self) -> &'static str {
        match self {
            Level::Portable => "portable",
            Level::Avx2 => "avx2",
            Level::Avx512 => "avx512",
        }
    }

    /// Every level, narrowest first.
    pub const ALL: [Level; 3] = [Level::Portable, Level::Avx2, Level::Avx512];

    /// The widest level this CPU runs.
    pub fn detected() -> Level {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                return Level::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
                return Level::Avx2;
            }
        }
        Level::Portable
    }

    /// The level `GRADCAPS_KERNELS` names, or the detected one when it is
    /// unset; an error for a name it does not know or a level this CPU lacks.
    pub fn from_env() -> Result<Level, String> {
        let detected = Level::detected();
        let Ok(name) = std::env::var(KERNELS_VAR) else { return Ok(detected) };
        let Some(level) = Level::ALL.into_iter().find(|l| l.name() == name) else {
            return Err(format!("{KERNELS_VAR}={name:?}: expected one of portable, avx2, avx512"));
        };
        if level > detected {
            return Err(format!("{KERNELS_VAR}={name}: this CPU runs at most {}", detected.name()));
        }
        Ok(level)
    }
}

/// The level the kernels run at in this process, fixed at its first use:
/// [`Level::from_env`], or the detected level if that is an error (the
/// binary reports the error before any kernel runs).
pub fn level() -> Level {
    static LEVEL: OnceLock<Level> = OnceLock::new();
    *LEVEL.get_or_init(|| Level::from_env().unwrap_or_else(|_| Level::detected()))
}

/// Pins libtorch's CPU kernels to its AVX2 build (its baseline build on a
/// CPU without AVX2 and FMA) unless `ATEN_CPU_CAPABILITY` is set already,
/// and returns the value in effect.
///
/// # Safety
/// Sets an environment variable: call it before any other thread exists
/// and before libtorch runs its first operator (first thing in `main`).
pub unsafe fn pin_libtorch() -> String {
    if let Ok(set) = std::env::var(ATEN_VAR) {
        return set;
    }
    let value = if Level::detected() >= Level::Avx2 { "avx2" } else { "default" };
    // SAFETY: single-threaded, by the caller's contract.
    unsafe { std::env::set_var(ATEN_VAR, value) };
    value.to_string()
}

/// What a result's numbers depend on, for the timing sidecar: equal
/// fingerprints (but for the CPU model) mean equal result files.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Fingerprint {
    /// The CPU's vendor and model, as `/proc/cpuinfo` names them.
    pub cpu: String,
    /// The instruction sets the CPU has, of those that matter here.
    pub cpu_features: Vec<String>,
    /// The suite's kernel path ([`level`]).
    pub kernels: String,
    /// libtorch's CPU kernel build (`ATEN_CPU_CAPABILITY`), `"unset"` if not pinned.
    pub libtorch_kernels: String,
    /// libtorch's version.
    pub libtorch: String,
    /// MuJoCo's version.
    pub mujoco: String,
    /// The suite's commit when the binary was built.
    pub suite_commit: String,
}

impl Fingerprint {
    /// This process's fingerprint.
    pub fn here() -> Fingerprint {
        let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
        let field = |key: &str| {
            cpuinfo.lines().find(|l| l.split(':').next().is_some_and(|k| k.trim() == key)).and_then(|l| l.split_once(':')).map(|(_, v)| v.trim().to_string())
        };
        let cpu = match (field("vendor_id"), field("model name")) {
            (Some(vendor), Some(model)) => format!("{vendor} {model}"),
            (_, Some(model)) => model,
            _ => std::env::consts::ARCH.to_string(),
        };
        let flags = field("flags").unwrap_or_default();
        let cpu_features = ["sse4_2", "avx", "avx2", "fma", "avx512f", "avx512bw", "avx512vl"]
            .into_iter()
            .filter(|f| flags.split_whitespace().any(|x| x == *f))
            .map(String::from)
            .collect();
        Fingerprint {
            cpu,
            cpu_features,
            kernels: level().name().to_string(),
            libtorch_kernels: std::env::var(ATEN_VAR).unwrap_or_else(|_| "unset".into()),
            libtorch: option_env!("GRADCAPS_LIBTORCH_VERSION").unwrap_or("unknown").to_string(),
            mujoco: envs::mujoco_version().to_string(),
            suite_commit: option_env!("GRADCAPS_COMMIT").unwrap_or("unknown").to_string(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_are_ordered_and_named_for_the_variable() {
        assert!(Level::Portable < Level::Avx2 && Level::Avx2 < Level::Avx512);
        assert_eq!(Level::ALL.map(Level::name), ["portable", "avx2", "avx512"]);
        assert!(level() <= Level::detected());
    }
}
