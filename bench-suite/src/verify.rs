//! `bench-suite verify`: a reader's check of a committed number. A result
//! file is rerun from the spec it holds and the new file compared with it
//! byte for byte; where they differ, the first evaluation where the curves
//! part is named.
//!
//! A result reproduces only under the numerics that made it (the timing
//! sidecar's [`Fingerprint`]): one without a fingerprint was made with MKL's
//! products before the suite's own kernels, one with another libtorch or
//! MuJoCo version or libtorch kernel build rounds differently, and CarRacing's
//! pixel SAC runs on libtorch's CPU-dependent convolutions. Those are refused
//! with the reason, not rerun.
use std::path::{Path, PathBuf};

use rand::seq::SliceRandom;

use crate::nn::isa::Fingerprint;
use crate::results::{self, RunResult, RunTiming};

/// What became of one result file.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// The rerun wrote the same bytes.
    Reproduced,
    /// The rerun wrote every field of the file with the same value, and
    /// these fields the file predates (a diagnostic added to the format
    /// since; the numbers the file has are reproduced).
    ReproducedWithNewFields(Vec<String>),
    /// The rerun wrote other bytes; where they first differ.
    Differs(String),
    /// Not rerun, and why.
    Refused(String),
}

/// Why `timing`'s numerics cannot be reproduced by this build, if they cannot.
pub fn refusal(result: &RunResult, timing: Option<&RunTiming>, here: &Fingerprint) -> Option<String> {
    let Some(made) = timing.and_then(|t| t.machine.as_ref()) else {
        return Some("its timing sidecar has no machine fingerprint: it was made with MKL's products before the suite's own kernels, and reproduces only on a machine like the one that made it".into());
    };
    if result.spec.task == envs::TaskId::CarRacing {
        return Some(format!("CarRacing's pixel SAC runs on libtorch's convolutions, whose arithmetic depends on the CPU ({} made it)", made.cpu));
    }
    let differs = [
        ("libtorch", &made.libtorch, &here.libtorch),
        ("libtorch's kernel build", &made.libtorch_kernels, &here.libtorch_kernels),
        ("MuJoCo", &made.mujoco, &here.mujoco),
    ];
    differs.iter().find(|(_, a, b)| a != b).map(|(what, a, b)| format!("it was made with {what} {a}; this build has {b}"))
}

/// Where two result files first differ: the first evaluation whose numbers
/// differ, else the first top-level field that does.
pub fn first_difference(got: &[u8], want: &[u8]) -> String {
    let parse = |b: &[u8]| serde_json::from_slice::<serde_json::Value>(b).unwrap_or(serde_json::Value::Null);
    let (got, want) = (parse(got), parse(want));
    if let (Some(g), Some(w)) = (got["curve"].as_array(), want["curve"].as_array())
        && let Some((g, w)) = g.iter().zip(w).find(|(g, w)| g != w)
    {
        return format!("the evaluation at step {}: return {} against the file's {}", w["step"], g["return_mean"], w["return_mean"]);
    }
    let field = want.as_object().and_then(|o| o.keys().find(|k| got.get(k.as_str()) != want.get(k.as_str())).cloned());
    format!("field {}", field.unwrap_or_else(|| "(formatting only)".into()))
}

/// Where `got` is `want` with fields added (objects only, at any depth),
/// the added fields' names, deduplicated, in first-seen order; `None` where
/// any value of `want` differs or is missing from `got`.
pub fn fields_added(got: &[u8], want: &[u8]) -> Option<Vec<String>> {
    use serde_json::Value;
    fn strip(got: &Value, want: &Value, added: &mut Vec<String>) -> Option<()> {
        match (got, want) {
            (Value::Object(g), Value::Object(w)) => {
                for k in g.keys().filter(|k| !w.contains_key(*k)) {
                    if !added.contains(k) {
                        added.push(k.clone());
                    }
                }
                w.iter().try_for_each(|(k, wv)| strip(g.get(k)?, wv, added))
            }
            (Value::Array(g), Value::Array(w)) if g.len() == w.len() => g.iter().zip(w).try_for_each(|(g, w)| strip(g, w, added)),
            (g, w) => (g == w).then_some(()),
        }
    }
    let (got, want): (Value, Value) = (serde_json::from_slice(got).ok()?, serde_json::from_slice(want).ok()?);
    let mut added = Vec::new();
    strip(&got, &want, &mut added)?;
    (!added.is_empty()).then_some(added)
}

/// The result files under `dir` to verify: all, or `sample` of them drawn
/// with `seed`, in path order.
pub fn choose(dir: &Path, sample: Option<usize>, seed: u64) -> anyhow::Result<Vec<(PathBuf, RunResult)>> {
    let mut all = results::load_all_located(dir)?;
    anyhow::ensure!(!all.is_empty(), "no result files under {}", dir.display());
    if let Some(n) = sample.filter(|&n| n < all.len()) {
        all.shuffle(&mut crate::nn::run_rng(seed, 0));
        all.truncate(n);
        all.sort_by(|a, b| a.0.cmp(&b.0));
    }
    Ok(all)
}

/// Reruns the result at `path` and compares the bytes.
pub fn verify_one(path: &Path, result: &RunResult, here: &Fingerprint) -> Verdict {
    let timing = crate::results::load_timing(path);
    if let Some(why) = refusal(result, timing.as_ref(), here) {
        return Verdict::Refused(why);
    }
    let want = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) => return Verdict::Refused(format!("it cannot be read: {e}")),
    };
    let rerun = match crate::runner::train(&result.spec, &|_| {}) {
        Ok(r) => r,
        Err(e) => return Verdict::Differs(format!("the rerun failed: {e:#}")),
    };
    match serde_json::to_vec_pretty(&rerun) {
        Ok(got) if got == want => Verdict::Reproduced,
        Ok(got) => match fields_added(&got, &want) {
            Some(added) => Verdict::ReproducedWithNewFields(added),
            None => Verdict::Differs(first_difference(&got, &want)),
        },
        Err(e) => Verdict::Differs(format!("the rerun's result does not serialise: {e}")),
    }
}

/// [`verify_one`] over `chosen`, `jobs` at a time (one compute thread each),
/// calling `report` as each finishes; the verdicts in `chosen`'s order.
pub fn verify(chosen: &[(PathBuf, RunResult)], jobs: usize, report: &(dyn Fn(&Path, &Verdict) + Sync)) -> anyhow::Result<Vec<Verdict>> {
    crate::nn::use_one_compute_thread();
    let here = Fingerprint::here();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs.max(1)).start_handler(|_| crate::nn::use_one_compute_thread()).build()?;
    Ok(pool.install(|| {
        use rayon::prelude::*;
        chosen
            .par_iter()
            .map(|(path, result)| {
                let v = verify_one(path, result, &here);
                report(path, &v);
                v
            })
            .collect()
    }))
}

#[cfg(test)]
mod tests {
    use super::fields_added;

    #[test]
    fn a_rerun_that_only_adds_fields_reproduces_and_one_that_changes_a_value_does_not() {
        let want = br#"{"a": 1, "learner": [{"step": 5, "loss": 0.5}]}"#;
        let added = br#"{"a": 1, "learner": [{"step": 5, "loss": 0.5, "pre_tanh_abs": 2.0}], "z": []}"#;
        assert_eq!(fields_added(added, want), Some(vec!["z".to_string(), "pre_tanh_abs".to_string()]));
        let changed = br#"{"a": 1, "learner": [{"step": 5, "loss": 0.6, "pre_tanh_abs": 2.0}]}"#;
        assert_eq!(fields_added(changed, want), None);
        let dropped = br#"{"learner": [{"step": 5, "loss": 0.5}]}"#;
        assert_eq!(fields_added(dropped, want), None);
        assert_eq!(fields_added(want, want), None, "nothing added is byte equality's case, not this one");
    }
}
