//! Helpers shared by the integration tests.
#![allow(dead_code)]
use std::path::PathBuf;
use std::process::{Command, Output};

/// The `bench-suite` binary of this build: cargo builds it before the integration tests.
pub fn bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_bench-suite"))
}

/// The repository's root (this package's manifest is `bench-suite/Cargo.toml`).
pub fn repo_root() -> &'static std::path::Path {
    std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

/// Runs `bench-suite` with `args` in `cwd`.
pub fn run(args: &[&str], cwd: &std::path::Path) -> Output {
    Command::new(bin()).args(args).current_dir(cwd).env("RUST_LOG", "warn").output().expect("running bench-suite")
}

/// A tiny wave experiment: a few hundred steps with small networks, so a
/// run takes a second or two.
pub fn tiny_experiment(name: &str, steps: u64) -> String {
    format!(
        r#"experiment: {name}
defaults:
  steps: {steps}
  learning_starts: 200
  eval_every: 300
  eval_episodes: 2
  sac: {{hidden: [16, 16], batch_size: 32}}
groups:
  main:
    tasks: [wave_cosine]
    algorithms: [sac]
    regularisers: [vanilla, caps, grad_caps]
    seeds: [0, 1]
profiles:
  smoke: {{steps: 300, seeds: [0]}}
tables:
  - {{name: {name}_reward, caption: "Reward", group: main, metric: score, higher_is_better: true}}
figures:
  - {{name: {name}_tracking, kind: tracking, group: main}}
  - {{name: {name}_curves, kind: learning_curves, group: main}}
"#
    )
}
