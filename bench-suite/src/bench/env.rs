//! `bench-suite bench env`: µs per step of every task, beside raw `mj_step`
//! × substeps and the Python references.
use std::path::Path;
use std::process::Command;
use std::time::Instant;

use anyhow::Context;
use rand::Rng;

use bench_suite::nn::run_rng;

use super::median;

/// One task of `bench-suite bench env`.
#[derive(Debug, Clone)]
pub struct EnvRow {
    /// Task name.
    pub task: &'static str,
    /// Physics steps per agent step.
    pub substeps: usize,
    /// Median µs per `Env::step`.
    pub ours_us: f64,
    /// Median µs of `mj_step` × substeps on the same states and actions.
    pub floor_us: Option<f64>,
    /// The Python reference's median µs per `env.step`, where it ran.
    pub python_us: Option<f64>,
}

/// A whole environment benchmark.
#[derive(Debug, Clone)]
pub struct EnvReport {
    /// Rows in [`envs::TaskId::ALL`] order.
    pub rows: Vec<EnvRow>,
    /// Why the Python reference did not run, if it did not.
    pub python_note: Option<String>,
}

/// Times `steps` agent steps per repeat of every task: ours, then the bare
/// simulation from the same states with the same actions (copied in every
/// 100 steps, so both follow one trajectory), and the Python reference.
pub fn env(steps: usize, repeats: usize, python: &Path, script: &Path) -> anyhow::Result<EnvReport> {
    const BLOCK: usize = 100;
    let mut rows = Vec::new();
    for task in envs::TaskId::ALL {
        let mut env = envs::make(task, &envs::TaskParams::default())?;
        let mut raw = envs::raw_simulation(task)?;
        // Replays our resets for the floor, untimed; built on the first reset.
        let mut twin: Option<Box<dyn envs::Env>> = None;
        let spec = env.action_spec().clone();
        let mut rng = run_rng(0, 7);
        let (mut ours, mut floor) = (Vec::new(), Vec::new());
        let mut episode = 0;
        env.reset(episode);
        for _ in 0..repeats {
            let (mut t_ours, mut t_floor) = (0.0, 0.0);
            for _ in 0..steps.div_ceil(BLOCK) {
                let actions: Vec<Vec<f64>> =
                    (0..BLOCK).map(|_| spec.low.iter().zip(&spec.high).map(|(l, h)| rng.random_range(l.max(-1.0)..=h.min(1.0))).collect()).collect();
                let start_state = env.state();
                let mut reset_after = Vec::new();
                let t = Instant::now();
                for (i, a) in actions.iter().enumerate() {
                    let s = env.step(a);
                    if s.terminated || s.truncated {
                        episode += 1;
                        env.reset(episode);
                        reset_after.push(i);
                    }
                }
                t_ours += t.elapsed().as_secs_f64();
                // The floor follows the same episodes: our states at the block's
                // start and after each reset (re-created untimed, same seeds).
                let mut restarts = Vec::new();
                if !reset_after.is_empty() {
                    let twin = match twin.as_mut() {
                        Some(t) => t,
                        None => twin.insert(envs::make(task, &envs::TaskParams::default())?),
                    };
                    for k in 0..reset_after.len() {
                        twin.reset(episode - (reset_after.len() - 1 - k) as u64);
                        restarts.push(twin.state());
                    }
                }
                if let Some((physics, substeps)) = raw.as_mut() {
                    let d = physics.data_mut();
                    let restart = |d: &mut envs::physics::SimData, state: &envs::EnvState| {
                        d.qpos_mut().copy_from_slice(&state.qpos);
                        d.qvel_mut().copy_from_slice(&state.qvel);
                    };
                    restart(d, &start_state);
                    let mut next = 0;
                    let t = Instant::now();
                    for (i, a) in actions.iter().enumerate() {
                        d.ctrl_mut().copy_from_slice(a);
                        for _ in 0..*substeps {
                            d.step();
                        }
                        if reset_after.get(next) == Some(&i) {
                            restart(d, &restarts[next]);
                            next += 1;
                        }
                    }
                    t_floor += t.elapsed().as_secs_f64();
                }
            }
            let n = (steps.div_ceil(BLOCK) * BLOCK) as f64;
            ours.push(t_ours / n * 1e6);
            floor.push(t_floor / n * 1e6);
        }
        rows.push(EnvRow {
            task: task.name(),
            substeps: raw.as_ref().map_or(0, |r| r.1),
            ours_us: median(&mut ours),
            floor_us: raw.as_ref().map(|_| median(&mut floor)),
            python_us: None,
        });
    }
    let python_note = if python.exists() {
        let run = || -> anyhow::Result<serde_json::Value> {
            let out = Command::new(python)
                .arg(script)
                .args(["--steps", &steps.to_string(), "--repeats", &repeats.to_string()])
                .output()
                .with_context(|| format!("running {}", python.display()))?;
            anyhow::ensure!(out.status.success(), "{} failed: {}", script.display(), String::from_utf8_lossy(&out.stderr));
            serde_json::from_slice(&out.stdout).context("reading the reference's JSON")
        };
        match run() {
            Ok(v) => {
                for r in &mut rows {
                    r.python_us = v.get(r.task).and_then(|x| x.as_f64());
                }
                None
            }
            Err(e) => Some(format!("{e:#}")),
        }
    } else {
        Some(format!("{} not found: run `make parity-setup` for the Python references", python.display()))
    };
    Ok(EnvReport { rows, python_note })
}

impl EnvReport {
    /// The step costs `bench-suite plan` reads.
    pub fn step_costs(&self) -> bench_suite::cost::StepCosts {
        bench_suite::cost::StepCosts { step_micros: self.rows.iter().map(|r| (r.task.to_owned(), r.ours_us)).collect() }
    }
}

impl std::fmt::Display for EnvReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(f, "environment benchmark: µs per agent step (median of repeats), random actions in the bounds, 1 thread")?;
        writeln!(
            f,
            "{:<18} {:>8} {:>9} {:>13} {:>11} {:>10} {:>14}",
            "task", "substeps", "ours µs", "mj_step floor", "ours/floor", "Python µs", "Python/ours"
        )?;
        for r in &self.rows {
            let (floor, ratio) = match r.floor_us {
                Some(fl) => (format!("{fl:.2}"), format!("{:.2}x", r.ours_us / fl)),
                None => ("-".into(), "-".into()),
            };
            let (py, speedup) = match r.python_us {
                Some(p) => (format!("{p:.1}"), format!("{:.1}x", p / r.ours_us)),
                None => ("-".into(), "-".into()),
            };
            writeln!(f, "{:<18} {:>8} {:>9.2} {:>13} {:>11} {:>10} {:>14}", r.task, r.substeps, r.ours_us, floor, ratio, py, speedup)?;
        }
        if let Some(n) = &self.python_note {
            writeln!(f, "Python reference: {n}")?;
        }
        Ok(())
    }
}
