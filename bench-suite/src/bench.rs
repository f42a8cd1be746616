//! `bench-suite bench learner`: updates per second of each algorithm's
//! learner on one thread, beside the same SAC and TD3 updates in PyTorch and
//! the matmul floor, all measured in one command.
//!
//! The shape is a DMControl-sized one: observations 24, actions 6,
//! 256×256 networks, batch 256. Update rates are medians of repeats. The
//! floor is the update's FLOPs ([`bench_suite::harness::update_flops`]) over the
//! best GEMM rate measured here on a 256×256×256 product; the shape floor
//! times each layer's passes at the best rate of that layer's own shape.
use std::path::Path;
use std::process::Command;
use std::time::Instant;

use anyhow::Context;
use rand::Rng;
use tch::{Device, Kind, Tensor};

use bench_suite::agents::{Agent, AlgorithmConfig, D4pg, D4pgConfig, Ddpg, DdpgConfig, Phase, Sac, SacConfig, Td3, Td3Config};
use bench_suite::config::{DeviceKind, RunSpec};
use bench_suite::nn::run_rng;
use bench_suite::regularisers::{CapsConfig, GradCapsConfig, RegulariserConfig, RegulariserKind};
use bench_suite::replay::{ReplayBuffer, Transition};

/// Observation size of the benchmark.
pub const OBS_DIM: usize = 24;
/// Action size of the benchmark.
pub const ACT_DIM: usize = 6;

/// One measured learner.
#[derive(Debug, Clone)]
pub struct LearnerRow {
    /// Algorithm name, with the regulariser where it is not Vanilla.
    pub algorithm: &'static str,
    /// The regulariser in the update.
    pub regulariser: RegulariserKind,
    /// Median updates per second over the repeats.
    pub updates_per_second: f64,
    /// Updates per second at the matmul floor (all FLOPs at the 256³ GEMM rate).
    pub floor_updates_per_second: f64,
    /// Updates per second if every pass ran at the rate measured for its own
    /// layer's shape (thin first and last layers are far slower than 256³).
    pub shape_floor_updates_per_second: f64,
    /// PyTorch's median updates per second, where the reference ran.
    pub pytorch: Option<f64>,
}

/// One matrix product of a learner's update, by the suite's kernel and by
/// libtorch's (MKL's `sgemm`).
#[derive(Debug, Clone)]
pub struct GemmShape {
    /// What the product is in the update.
    pub label: &'static str,
    /// `m × n × k`.
    pub shape: (i64, i64, i64),
    /// The suite's FLOP/s (best of 7).
    pub ours: f64,
    /// MKL's FLOP/s (best of 7).
    pub mkl: f64,
}

/// A whole learner benchmark.
#[derive(Debug, Clone)]
pub struct LearnerReport {
    /// Measured GEMM rate, FLOP/s: MKL's, the floor's yardstick.
    pub gemm_flops: f64,
    /// The update's products on the suite's kernel against MKL's.
    pub gemm_shapes: Vec<GemmShape>,
    /// Rows, SAC first.
    pub rows: Vec<LearnerRow>,
    /// SAC's time per update phase, seconds per update, with the phase's
    /// shape-aware GEMM floor where it has matrix products.
    pub sac_phases: Vec<(&'static str, f64, Option<f64>)>,
    /// PyTorch's SAC with the critics frozen during the actor step, updates/s.
    pub pytorch_sac_frozen: Option<f64>,
    /// Why the PyTorch reference did not run, if it did not.
    pub pytorch_note: Option<String>,
}

fn filled_replay() -> ReplayBuffer {
    let mut rb = ReplayBuffer::new(20_000, OBS_DIM, ACT_DIM);
    let mut rng = run_rng(0, 99);
    let mut obs: Vec<f64> = (0..OBS_DIM).map(|_| rng.random_range(-1.0..1.0)).collect();
    for i in 0..20_000 {
        let next: Vec<f64> = (0..OBS_DIM).map(|_| rng.random_range(-1.0..1.0)).collect();
        let action: Vec<f64> = (0..ACT_DIM).map(|_| rng.random_range(-1.0..1.0)).collect();
        rb.push(&Transition {
            obs: &obs,
            action: &action,
            reward: rng.random_range(0.0..1.0),
            next_obs: &next,
            terminated: false,
            truncated: i % 1000 == 999,
            first_in_episode: i % 1000 == 0,
        });
        obs = next;
    }
    rb
}

/// Per agent, the median of `repeats` timings of `updates` updates, as
/// updates per second. The repeats go round the agents in turn, so that a
/// burst of load on a shared machine slows every agent's timings alike
/// instead of one agent's whole window.
fn time_updates(agents: &mut [&mut dyn Agent], replay: &mut ReplayBuffer, updates: usize, repeats: usize) -> Vec<f64> {
    let mut rngs: Vec<_> = (0..agents.len()).map(|i| run_rng(1, i as u64)).collect();
    for (agent, rng) in agents.iter_mut().zip(&mut rngs) {
        for _ in 0..10 {
            agent.update(replay, rng);
        }
    }
    let mut rates = vec![Vec::with_capacity(repeats); agents.len()];
    for _ in 0..repeats {
        for ((agent, rng), rates) in agents.iter_mut().zip(&mut rngs).zip(&mut rates) {
            let t = Instant::now();
            for _ in 0..updates {
                agent.update(replay, rng);
            }
            rates.push(updates as f64 / t.elapsed().as_secs_f64());
        }
    }
    rates
        .into_iter()
        .map(|mut r| {
            r.sort_by(f64::total_cmp);
            r[r.len() / 2]
        })
        .collect()
}

/// FLOP/s of a linear layer's GEMM `x[B, k]·W[n, k]ᵀ + b` on this thread:
/// the best of 7 repeats (a floor is the best the machine does; on a shared
/// VM the median of such short loops swings by ±20 %).
pub fn linear_rate(batch: i64, k: i64, n: i64) -> f64 {
    let mut rng = run_rng(0, 1);
    let x = bench_suite::nn::standard_normal(&[batch, k], &mut rng, Device::Cpu);
    let w = bench_suite::nn::standard_normal(&[n, k], &mut rng, Device::Cpu);
    let b = bench_suite::nn::standard_normal(&[n], &mut rng, Device::Cpu);
    let reps = (2e9 / (2 * batch * k * n) as f64).clamp(50.0, 20_000.0) as usize;
    let rates: Vec<f64> = (0..7)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..reps {
                let _ = x.linear(&w, Some(&b));
            }
            reps as f64 * 2.0 * (batch * k * n) as f64 / t.elapsed().as_secs_f64()
        })
        .collect();
    rates.into_iter().fold(0.0, f64::max)
}

/// Seconds of one pass through the actor and through one critic, each layer
/// at its own shape's measured GEMM rate.
fn pass_seconds(spec: &RunSpec) -> (f64, f64) {
    let p = bench_suite::harness::update_passes(spec, ACT_DIM);
    let b = spec.algorithm.batch_size() as i64;
    let time = |shapes: Vec<(usize, usize)>| shapes.iter().map(|&(i, o)| 2.0 * (b as f64) * (i * o) as f64 / linear_rate(b, i as i64, o as i64)).sum::<f64>();
    (time(bench_suite::harness::layer_shapes(spec, OBS_DIM, p.actor_out)), time(bench_suite::harness::layer_shapes(spec, OBS_DIM + ACT_DIM, p.critic_out)))
}

/// Seconds per update if each pass ran at its layer shape's measured rate.
fn shape_floor_seconds(spec: &RunSpec) -> f64 {
    let p = bench_suite::harness::update_passes(spec, ACT_DIM);
    let (actor, critic) = pass_seconds(spec);
    p.actor * actor + p.critic * critic
}

/// The products of an update (batch 256, 256×256 networks, the benchmark's
/// observation and action sizes) on the suite's kernel and on MKL's, as
/// `(label, m, n, k, trans_a, trans_b)` with `op(x)` stored transposed when
/// its flag is set, as the passes store them.
pub fn gemm_shapes() -> Vec<GemmShape> {
    let (b, h, obs, act) = (256i64, 256i64, OBS_DIM as i64, ACT_DIM as i64);
    let shapes = [
        ("first layer forward x·Wᵀ", b, h, obs, false, true),
        ("hidden layer forward x·Wᵀ", b, h, h, false, true),
        ("actor head forward x·Wᵀ", b, 2 * act, h, false, true),
        ("hidden weight gradient δᵀ·x", h, h, b, true, false),
        ("first-layer weight gradient δᵀ·x", h, obs, b, true, false),
        ("hidden backward δ·W", b, h, h, false, false),
        ("head backward δ·W", b, h, 2 * act, false, false),
    ];
    let mut rng = run_rng(0, 4);
    shapes
        .into_iter()
        .map(|(label, m, n, k, ta, tb)| {
            let mut stored = |rows: i64, cols: i64, t: bool| {
                let shape = if t { [cols, rows] } else { [rows, cols] };
                bench_suite::nn::standard_normal(&shape, &mut rng, Device::Cpu)
            };
            let (a, bm) = (stored(m, k, ta), stored(k, n, tb));
            let out = Tensor::zeros([m, n], (Kind::Float, Device::Cpu));
            let (a_op, b_op) = (if ta { a.tr() } else { a.shallow_clone() }, if tb { bm.tr() } else { bm.shallow_clone() });
            let reps = (2e9 / (2 * m * n * k) as f64).clamp(50.0, 20_000.0) as usize;
            let best = |f: &dyn Fn()| {
                (0..7)
                    .map(|_| {
                        let t = Instant::now();
                        for _ in 0..reps {
                            f();
                        }
                        reps as f64 * 2.0 * (m * n * k) as f64 / t.elapsed().as_secs_f64()
                    })
                    .fold(0.0, f64::max)
            };
            let ours = best(&|| bench_suite::nn::matmul_into(&a, ta, &bm, tb, &out));
            let mkl = best(&|| {
                let _ = a_op.matmul_out(&out, &b_op);
            });
            GemmShape { label, shape: (m, n, k), ours, mkl }
        })
        .collect()
}

/// The products of [`gemm_shapes`] as `bench learner` and `bench gemm` print them.
pub fn gemm_table(shapes: &[GemmShape]) -> String {
    let mut out = format!("matrix products of an update, the suite's fixed-order kernel ({}) against MKL's sgemm:\n", bench_suite::nn::isa::level().name());
    for g in shapes {
        let (m, n, k) = g.shape;
        out += &format!(
            "  {:<34} {:>12} {:>7.1} GFLOP/s  MKL {:>7.1}  ours/MKL {:.2}\n",
            g.label,
            format!("{m}x{n}x{k}"),
            g.ours / 1e9,
            g.mkl / 1e9,
            g.ours / g.mkl
        );
    }
    out
}

/// FLOP/s of a 256×256×256 single-precision matmul on this thread (best of 7).
pub fn gemm_rate() -> f64 {
    let a = bench_suite::nn::standard_normal(&[256, 256], &mut run_rng(0, 2), Device::Cpu);
    let b = bench_suite::nn::standard_normal(&[256, 256], &mut run_rng(0, 3), Device::Cpu);
    let out = Tensor::zeros([256, 256], (Kind::Float, Device::Cpu));
    let n = 400;
    let rates: Vec<f64> = (0..7)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..n {
                let _ = a.matmul_out(&out, &b);
            }
            n as f64 * 2.0 * 256f64.powi(3) / t.elapsed().as_secs_f64()
        })
        .collect();
    rates.into_iter().fold(0.0, f64::max)
}

fn spec_for(algorithm: AlgorithmConfig) -> RunSpec {
    spec_with(algorithm, RegulariserConfig::Vanilla)
}

fn spec_with(algorithm: AlgorithmConfig, regulariser: RegulariserConfig) -> RunSpec {
    RunSpec {
        experiment: "bench".into(),
        group: "learner".into(),
        id: "bench".into(),
        task: envs::TaskId::WaveCosine,
        task_params: Default::default(),
        algorithm,
        regulariser,
        seed: 0,
        steps: 1,
        learning_starts: 0,
        buffer_size: 1,
        eval_every: 1,
        eval_episodes: 1,
        record_episodes: 0,
        device: DeviceKind::Cpu,
    }
}

/// Runs the reference script with `python` and `args`; returns its JSON.
fn pytorch_reference(python: &Path, script: &Path, args: &[(&str, String)]) -> anyhow::Result<serde_json::Value> {
    let out = Command::new(python)
        .arg(script)
        .args(args.iter().flat_map(|(flag, value)| [*flag, value.as_str()]))
        .output()
        .with_context(|| format!("running {}", python.display()))?;
    anyhow::ensure!(out.status.success(), "{} failed: {}", script.display(), String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).context("reading the reference's JSON")
}

/// Measures every learner (and the PyTorch reference when `python` exists).
pub fn learner(updates: usize, repeats: usize, python: &Path, script: &Path) -> anyhow::Result<LearnerReport> {
    bench_suite::nn::use_one_compute_thread();
    let mut replay = filled_replay();
    let (low, high) = (vec![-1.0; ACT_DIM], vec![1.0; ACT_DIM]);
    let mut rng = run_rng(0, 0);
    let reg = RegulariserConfig::Vanilla;
    let dev = Device::Cpu;
    let gemm_before = gemm_rate();

    let mut sac = Sac::new(SacConfig::default(), reg.clone(), OBS_DIM, &low, &high, dev, &mut rng)?;
    let mut td3 = Td3::new(Td3Config::default(), reg.clone(), OBS_DIM, &low, &high, dev, &mut rng)?;
    let mut ddpg = Ddpg::new(DdpgConfig::default(), reg.clone(), OBS_DIM, &low, &high, dev, &mut rng)?;
    let d4pg_cfg = D4pgConfig { actors: 1, ..D4pgConfig::default() };
    let mut d4pg = D4pg::new(d4pg_cfg.clone(), reg, OBS_DIM, &low, &high, dev, &mut rng)?;
    // The paper's regularised SAC updates (λ_T = 1), timed in the same rounds.
    let (caps, grad_caps) = (RegulariserConfig::Caps(CapsConfig::default()), RegulariserConfig::GradCaps(GradCapsConfig::default()));
    let mut sac_caps = Sac::new(SacConfig::default(), caps.clone(), OBS_DIM, &low, &high, dev, &mut rng)?;
    let mut sac_grad_caps = Sac::new(SacConfig::default(), grad_caps.clone(), OBS_DIM, &low, &high, dev, &mut rng)?;
    let rates = time_updates(&mut [&mut sac, &mut td3, &mut ddpg, &mut d4pg, &mut sac_caps, &mut sac_grad_caps], &mut replay, updates, repeats);
    let [sac_rate, td3_rate, ddpg_rate, d4pg_rate, sac_caps_rate, sac_grad_caps_rate] = rates[..] else { unreachable!("six agents, six rates") };

    sac.timer.enable();
    let n_profiled = updates * 2;
    let mut prng = run_rng(2, 2);
    for _ in 0..n_profiled {
        sac.update(&mut replay, &mut prng);
    }
    // Passes per phase (see harness::update_passes): target A + 2C, critic step 6C, actor step 3A + 3C.
    let (ta, tc) = pass_seconds(&spec_for(AlgorithmConfig::Sac(SacConfig::default())));
    let phase_floor = |p: Phase| match p {
        Phase::BellmanTarget => Some(ta + 2.0 * tc),
        Phase::CriticStep => Some(6.0 * tc),
        Phase::ActorStep => Some(3.0 * ta + 3.0 * tc),
        _ => None,
    };
    let sac_phases = sac.timer.totals().iter().map(|(p, t)| (p.label(), t / n_profiled as f64, phase_floor(*p))).collect();
    // The floor is the best the machine does: the better of the rates
    // measured before and after the learners.
    let gemm = gemm_before.max(gemm_rate());

    let (reference, note) = if python.exists() {
        match pytorch_reference(python, script, &[("--updates", updates.to_string()), ("--repeats", repeats.to_string())]) {
            Ok(v) => (Some(v), None),
            Err(e) => (None, Some(format!("{e:#}"))),
        }
    } else {
        (None, Some(format!("{} not found: run `make bench-setup` for the PyTorch reference", python.display())))
    };
    let py = |k: &str| reference.as_ref().and_then(|v| v.get(k)).and_then(|x| x.as_f64());
    let regularised_row = |algorithm, updates_per_second, a: AlgorithmConfig, r: RegulariserConfig, pytorch| {
        let spec = spec_with(a, r);
        LearnerRow {
            algorithm,
            regulariser: spec.regulariser.kind(),
            updates_per_second,
            floor_updates_per_second: gemm / bench_suite::harness::update_flops(&spec, OBS_DIM, ACT_DIM),
            shape_floor_updates_per_second: 1.0 / shape_floor_seconds(&spec),
            pytorch,
        }
    };
    let row =
        |algorithm, updates_per_second, a: AlgorithmConfig, pytorch| regularised_row(algorithm, updates_per_second, a, RegulariserConfig::Vanilla, pytorch);
    let rows = vec![
        row("SAC", sac_rate, AlgorithmConfig::Sac(SacConfig::default()), py("sac")),
        row("TD3", td3_rate, AlgorithmConfig::Td3(Td3Config::default()), py("td3")),
        row("DDPG", ddpg_rate, AlgorithmConfig::Ddpg(DdpgConfig::default()), None),
        row("D4PG", d4pg_rate, AlgorithmConfig::D4pg(d4pg_cfg), None),
        regularised_row("SAC+CAPS", sac_caps_rate, AlgorithmConfig::Sac(SacConfig::default()), caps, None),
        regularised_row("SAC+Grad-CAPS", sac_grad_caps_rate, AlgorithmConfig::Sac(SacConfig::default()), grad_caps, None),
    ];
    Ok(LearnerReport { gemm_flops: gemm, gemm_shapes: gemm_shapes(), rows, sac_phases, pytorch_sac_frozen: py("sac_frozen_critics"), pytorch_note: note })
}

impl LearnerReport {
    /// The rates `bench-suite plan` reads.
    pub fn measured_rates(&self) -> bench_suite::harness::MeasuredRates {
        let mut algorithms = std::collections::BTreeMap::new();
        // `plan` scales the Vanilla rates by each regulariser's FLOPs.
        for r in self.rows.iter().filter(|r| r.regulariser == RegulariserKind::Vanilla) {
            algorithms.insert(
                r.algorithm.to_lowercase(),
                bench_suite::harness::MeasuredRate { updates_per_second: r.updates_per_second, flops_per_update: self.gemm_flops / r.floor_updates_per_second },
            );
        }
        bench_suite::harness::MeasuredRates { gemm_flops: self.gemm_flops, algorithms }
    }
}

impl std::fmt::Display for LearnerReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(f, "learner benchmark: obs {OBS_DIM}, act {ACT_DIM}, 256x256, batch 256, 1 thread; GEMM 256^3: {:.1} GFLOP/s", self.gemm_flops / 1e9)?;
        writeln!(
            f,
            "{:<14} {:>10} {:>13} {:>12} {:>11} {:>10} {:>16} {:>15}",
            "algo", "ours upd/s", "PyTorch upd/s", "ours/PyTorch", "floor upd/s", "time/floor", "shape-floor upd/s", "time/shape-floor"
        )?;
        for r in &self.rows {
            let (py, ratio) = match r.pytorch {
                Some(p) => (format!("{p:.1}"), format!("{:.2}x", r.updates_per_second / p)),
                None => ("-".into(), "-".into()),
            };
            writeln!(
                f,
                "{:<14} {:>10.1} {:>13} {:>12} {:>11.1} {:>9.2}x {:>16.1} {:>14.2}x",
                r.algorithm,
                r.updates_per_second,
                py,
                ratio,
                r.floor_updates_per_second,
                r.floor_updates_per_second / r.updates_per_second,
                r.shape_floor_updates_per_second,
                r.shape_floor_updates_per_second / r.updates_per_second
            )?;
        }
        if let Some(vanilla) = self.rows.iter().find(|r| r.algorithm == "SAC") {
            let ratios: Vec<String> = self
                .rows
                .iter()
                .filter(|r| r.algorithm.starts_with("SAC+"))
                .map(|r| format!("{} {:.2}x", r.regulariser.paper_label(), vanilla.updates_per_second / r.updates_per_second))
                .collect();
            writeln!(f, "SAC update time with a regulariser / without: {}", ratios.join(", "))?;
        }
        if let Some(p) = self.pytorch_sac_frozen {
            writeln!(f, "PyTorch SAC with critics frozen in the actor step: {p:.1} upd/s")?;
        }
        if let Some(n) = &self.pytorch_note {
            writeln!(f, "PyTorch reference: {n}")?;
        }
        write!(f, "{}", gemm_table(&self.gemm_shapes))?;
        let total: f64 = self.sac_phases.iter().map(|(_, t, _)| t).sum();
        writeln!(f, "SAC update, time by phase ({:.2} ms per update; floor: its GEMMs at their shapes' rates):", total * 1e3)?;
        for (p, t, floor) in &self.sac_phases {
            let floor = floor.map_or(String::new(), |fl| format!("  floor {:.3} ms ({:.2}x)", fl * 1e3, t / fl));
            writeln!(f, "  {:<36} {:>7.3} ms {:>5.1} %{floor}", p, t * 1e3, 100.0 * t / total)?;
        }
        Ok(())
    }
}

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

fn median(xs: &mut [f64]) -> f64 {
    xs.sort_by(f64::total_cmp);
    xs[xs.len() / 2]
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

/// `bench sweep`: one sweep's wall time with one job and with `jobs`.
#[derive(Debug, Clone)]
pub struct SweepScaling {
    /// The runs of the sweep.
    pub runs: usize,
    /// Parallel runs of the second measurement.
    pub jobs: usize,
    /// Wall seconds of each repeat with one job.
    pub one_job: Vec<f64>,
    /// Wall seconds of each repeat with `jobs` jobs.
    pub many_jobs: Vec<f64>,
}

impl SweepScaling {
    /// Median wall time with one job over median wall time with `jobs`.
    pub fn speed_up(&self) -> f64 {
        median(&mut self.one_job.clone()) / median(&mut self.many_jobs.clone())
    }
}

impl std::fmt::Display for SweepScaling {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let list = |v: &[f64]| v.iter().map(|s| format!("{s:.1}")).collect::<Vec<_>>().join(", ");
        writeln!(f, "sweep scaling: {} runs, fresh results folder each time", self.runs)?;
        writeln!(f, "  --jobs 1: median {:.1} s  ({})", median(&mut self.one_job.clone()), list(&self.one_job))?;
        writeln!(f, "  --jobs {}: median {:.1} s  ({})", self.jobs, median(&mut self.many_jobs.clone()), list(&self.many_jobs))?;
        writeln!(f, "  speed-up with {} jobs: {:.2}x", self.jobs, self.speed_up())
    }
}

/// Runs `specs` from scratch `repeats` times with one job and with `jobs`
/// jobs, alternating, each into a fresh temporary results folder.
pub fn sweep(specs: &[RunSpec], jobs: usize, repeats: usize) -> anyhow::Result<SweepScaling> {
    let mut scaling = SweepScaling { runs: specs.len(), jobs, one_job: Vec::new(), many_jobs: Vec::new() };
    for _ in 0..repeats.max(1) {
        for (n, times) in [(1, &mut scaling.one_job), (jobs, &mut scaling.many_jobs)] {
            let dir = tempfile::tempdir().context("a temporary results folder")?;
            let start = Instant::now();
            let summary = bench_suite::harness::run_sweep(specs, dir.path(), n, false)?;
            anyhow::ensure!(summary.failed.is_empty(), "{} runs failed, e.g. {:?}", summary.failed.len(), summary.failed[0]);
            times.push(start.elapsed().as_secs_f64());
        }
    }
    Ok(scaling)
}

/// `bench-suite bench train`: training steps per second of SAC on
/// cartpole-swingup at 256×256 (environment, acting and update together),
/// beside a CleanRL-form PyTorch SAC on dm_control doing the same steps.
#[derive(Debug, Clone)]
pub struct TrainReport {
    /// Timed training steps per repeat (after `learning_starts` random ones).
    pub steps: u64,
    /// Our median training steps per second.
    pub ours: f64,
    /// Each of our repeats.
    pub ours_repeats: Vec<f64>,
    /// The reference's median, where it ran.
    pub pytorch: Option<f64>,
    /// Each of its repeats.
    pub pytorch_repeats: Vec<f64>,
    /// Why the reference did not run, if it did not.
    pub note: Option<String>,
}

/// The run a training benchmark times: SAC's defaults (256×256, batch 256),
/// Vanilla, `learning_starts` uniform-random steps, then `steps` training
/// steps, one evaluation episode at each end.
fn train_spec(steps: u64, learning_starts: u64) -> RunSpec {
    RunSpec {
        task: envs::TaskId::CartpoleSwingup,
        steps: learning_starts + steps,
        learning_starts,
        buffer_size: 1_000_000,
        eval_every: learning_starts,
        eval_episodes: 1,
        ..spec_for(AlgorithmConfig::Sac(SacConfig::default()))
    }
}

/// Seconds from the end of the random steps to the end of training: the
/// steps that act with the policy and update (and one evaluation episode,
/// 1000 steps of acting, at the end, as the reference also runs).
fn time_our_training(spec: &RunSpec) -> anyhow::Result<f64> {
    let started = std::cell::Cell::new(None::<Instant>);
    let ended = std::cell::Cell::new(None::<Instant>);
    let learning_starts = spec.learning_starts;
    bench_suite::runner::train(spec, &|step| {
        if step == learning_starts {
            started.set(Some(Instant::now()));
        } else {
            ended.set(Some(Instant::now()));
        }
    })?;
    let (Some(a), Some(b)) = (started.get(), ended.get()) else { anyhow::bail!("the run reported no progress") };
    Ok((b - a).as_secs_f64())
}

/// Measures ours and, when `python` exists, the reference, in alternating repeats.
pub fn train(steps: u64, learning_starts: u64, repeats: usize, python: &Path, script: &Path) -> anyhow::Result<TrainReport> {
    anyhow::ensure!(
        steps > 0 && learning_starts > 0,
        "bench train needs --steps and --learning-starts of at least 1 (the timing starts after the random steps)"
    );
    bench_suite::nn::use_one_compute_thread();
    let spec = train_spec(steps, learning_starts);
    let mut note = (!python.exists()).then(|| format!("{} not found: run `make bench-setup` for the PyTorch reference", python.display()));
    let (mut ours, mut theirs) = (Vec::new(), Vec::new());
    for _ in 0..repeats.max(1) {
        ours.push(steps as f64 / time_our_training(&spec)?);
        if note.is_some() {
            continue;
        }
        let reference = pytorch_reference(python, script, &[("--steps", steps.to_string()), ("--learning-starts", learning_starts.to_string())]);
        match reference.map(|v| v.get("steps_per_second").and_then(|x| x.as_f64())) {
            Ok(Some(rate)) => theirs.push(rate),
            Ok(None) => note = Some("the reference printed no steps_per_second".into()),
            Err(e) => note = Some(format!("{e:#}")),
        }
    }
    let med = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (ours_repeats, pytorch_repeats) = (ours.clone(), theirs.clone());
    Ok(TrainReport { steps, ours: med(&mut ours), ours_repeats, pytorch: (!theirs.is_empty()).then(|| med(&mut theirs)), pytorch_repeats, note })
}

impl std::fmt::Display for TrainReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let list = |v: &[f64]| v.iter().map(|x| format!("{x:.1}")).collect::<Vec<_>>().join(", ");
        writeln!(f, "train benchmark: SAC on cartpole-swingup, 256x256, batch 256, 1 thread, {} timed steps (environment, acting, update)", self.steps)?;
        writeln!(f, "ours:    {:.1} steps/s (median of {})", self.ours, list(&self.ours_repeats))?;
        match self.pytorch {
            Some(p) => {
                writeln!(f, "PyTorch: {p:.1} steps/s (median of {}; CleanRL's SAC on dm_control)", list(&self.pytorch_repeats))?;
                writeln!(f, "ours / PyTorch: {:.2}x", self.ours / p)?;
            }
            None => writeln!(f, "PyTorch: -")?,
        }
        if let Some(n) = &self.note {
            writeln!(f, "PyTorch reference: {n}")?;
        }
        Ok(())
    }
}
