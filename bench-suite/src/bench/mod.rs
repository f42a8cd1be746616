//! The `bench` subcommands, one benchmark a file: what they measure is the
//! CLI's business, not the library's. Rates are medians of repeats (floors
//! the best of repeats); a Python reference runs where its venv exists.
use std::path::Path;
use std::process::Command;

use anyhow::Context;

pub mod calibrate;
pub mod env;
pub mod gemm;
pub mod learner;
pub mod sweep;
pub mod train;

/// Observation size of the benchmarks (a DMControl-sized shape).
pub const OBS_DIM: usize = 24;
/// Action size of the benchmarks (a DMControl-sized shape).
pub const ACT_DIM: usize = 6;

/// Runs the reference script with `python` and `args`; returns its JSON.
pub fn pytorch_reference(python: &Path, script: &Path, args: &[(&str, String)]) -> anyhow::Result<serde_json::Value> {
    let out = Command::new(python)
        .arg(script)
        .args(args.iter().flat_map(|(flag, value)| [*flag, value.as_str()]))
        .output()
        .with_context(|| format!("running {}", python.display()))?;
    anyhow::ensure!(out.status.success(), "{} failed: {}", script.display(), String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).context("reading the reference's JSON")
}

pub use bench_suite::cost::median;
