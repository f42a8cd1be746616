//! `bench-suite bench learner`: updates per second of each algorithm's
//! learner on one thread, beside the same SAC and TD3 updates in PyTorch and
//! the matmul floor, all measured in one command.
//!
//! The shape is a DMControl-sized one: observations 24, actions 6,
//! 256×256 networks, batch 256. Update rates are medians of repeats. The
//! floor is the update's FLOPs ([`bench_suite::cost::update_flops`]) over the
//! best GEMM rate measured here on a 256×256×256 product; the shape floor
//! times each layer's passes at the best rate of that layer's own shape.
use std::path::Path;
use std::time::Instant;

use rand::Rng;
use tch::Device;

use bench_suite::agents::{Agent, AlgorithmConfig, D4pg, D4pgConfig, Ddpg, DdpgConfig, Phase, Sac, SacConfig, Td3, Td3Config};
use bench_suite::config::{DeviceKind, RunSpec};
use bench_suite::nn::run_rng;
use bench_suite::regularisers::{RegulariserConfig, RegulariserKind};
use bench_suite::replay::{ReplayBuffer, Transition};

use super::gemm::{GemmShape, gemm_rate, gemm_shapes, gemm_table, linear_rate};
use super::{ACT_DIM, OBS_DIM, pytorch_reference};

/// One measured learner.
#[derive(Debug, Clone)]
pub struct LearnerRow {
    /// Algorithm name, with the regulariser where it is not Vanilla.
    pub algorithm: String,
    /// The regulariser in the update.
    pub regulariser: RegulariserKind,
    /// Median updates per second over the repeats.
    pub updates_per_second: f64,
    /// Updates per second inside a run (Vanilla rows only; see [`in_run_rates`]).
    pub in_run_updates_per_second: Option<f64>,
    /// Updates per second at the matmul floor (all FLOPs at the 256³ GEMM rate).
    pub floor_updates_per_second: f64,
    /// Updates per second if every pass ran at the rate measured for its own
    /// layer's shape (thin first and last layers are far slower than 256³).
    pub shape_floor_updates_per_second: f64,
    /// PyTorch's median updates per second, where the reference ran.
    pub pytorch: Option<f64>,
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

/// Updates per second of SAC, TD3, DDPG and D4PG (Vanilla, their defaults)
/// inside a run: walker-run, whose observation and action sizes are the
/// benchmark's, `updates` updates after 1000 random steps, timed by the
/// environment loop's own clock ([`bench_suite::results::PhaseSeconds`]).
/// Updates there run slower than back to back on a small replay (acting,
/// stepping and a large replay between them evict the networks from the
/// caches), and a run is what `plan` estimates.
fn in_run_rates(updates: u64) -> anyhow::Result<[f64; 4]> {
    let algorithms = [
        AlgorithmConfig::Sac(SacConfig::default()),
        AlgorithmConfig::Td3(Td3Config::default()),
        AlgorithmConfig::Ddpg(DdpgConfig::default()),
        AlgorithmConfig::D4pg(D4pgConfig::default()),
    ];
    let mut rates = [0.0; 4];
    for (rate, algorithm) in rates.iter_mut().zip(algorithms) {
        let learning_starts = 1000;
        let spec = RunSpec {
            id: format!("in-run-{}", algorithm.kind().name()),
            task: envs::TaskId::WalkerRun,
            steps: learning_starts + updates,
            learning_starts,
            buffer_size: 1_000_000,
            eval_every: learning_starts + updates,
            ..spec_for(algorithm)
        };
        let (_, phases) = bench_suite::runner::train_timed(&spec, &|_| {})?;
        *rate = updates as f64 / phases.updates.max(1e-9);
    }
    Ok(rates)
}

/// Seconds of one pass through the actor and through one critic, each layer
/// at its own shape's measured GEMM rate.
fn pass_seconds(spec: &RunSpec) -> (f64, f64) {
    let p = bench_suite::cost::update_passes(spec, ACT_DIM);
    let b = spec.algorithm.batch_size() as i64;
    let time = |shapes: Vec<(usize, usize)>| shapes.iter().map(|&(i, o)| 2.0 * (b as f64) * (i * o) as f64 / linear_rate(b, i as i64, o as i64)).sum::<f64>();
    (time(bench_suite::cost::layer_shapes(spec, OBS_DIM, p.actor_out)), time(bench_suite::cost::layer_shapes(spec, OBS_DIM + ACT_DIM, p.critic_out)))
}

/// Seconds per update if each pass ran at its layer shape's measured rate.
fn shape_floor_seconds(spec: &RunSpec) -> f64 {
    let p = bench_suite::cost::update_passes(spec, ACT_DIM);
    let (actor, critic) = pass_seconds(spec);
    p.actor * actor + p.critic * critic
}

pub(super) fn spec_for(algorithm: AlgorithmConfig) -> RunSpec {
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

/// Measures every learner (and the PyTorch reference when `python` exists).
pub fn learner(updates: usize, repeats: usize, in_run_updates: u64, python: &Path, script: &Path) -> anyhow::Result<LearnerReport> {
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
    // SAC's update with each smoothness method at its default settings (CAPS and
    // Grad-CAPS: the paper's λ_T = 1), timed in the same rounds.
    let defaults = bench_suite::config::RunSettings::default();
    let methods: Vec<RegulariserConfig> =
        RegulariserKind::ALL.iter().filter(|k| **k != RegulariserKind::Vanilla).map(|&k| RegulariserConfig::resolve(k, &defaults.methods(), None)).collect();
    let mut regularised: Vec<Sac> =
        methods.iter().map(|m| Sac::new(SacConfig::default(), m.clone(), OBS_DIM, &low, &high, dev, &mut rng)).collect::<Result<_, _>>()?;
    let mut agents: Vec<&mut dyn Agent> = vec![&mut sac, &mut td3, &mut ddpg, &mut d4pg];
    agents.extend(regularised.iter_mut().map(|a| a as &mut dyn Agent));
    let rates = time_updates(&mut agents, &mut replay, updates, repeats);
    let [sac_rate, td3_rate, ddpg_rate, d4pg_rate] = rates[..4] else { unreachable!("four learners, four rates") };

    sac.timer.enable();
    let n_profiled = updates * 2;
    let mut prng = run_rng(2, 2);
    for _ in 0..n_profiled {
        sac.update(&mut replay, &mut prng);
    }
    // Passes per phase (see cost::update_passes): target A + 2C, critic step 6C, actor step 3A + 3C.
    let (ta, tc) = pass_seconds(&spec_for(AlgorithmConfig::Sac(SacConfig::default())));
    let phase_floor = |p: Phase| match p {
        Phase::BellmanTarget => Some(ta + 2.0 * tc),
        Phase::CriticStep => Some(6.0 * tc),
        Phase::ActorStep => Some(3.0 * ta + 3.0 * tc),
        _ => None,
    };
    let sac_phases = sac.timer.totals().iter().map(|(p, t)| (p.label(), t / n_profiled as f64, phase_floor(*p))).collect();
    let [sac_in_run, td3_in_run, ddpg_in_run, d4pg_in_run] = in_run_rates(in_run_updates)?;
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
    let regularised_row = |algorithm: String, updates_per_second, in_run_updates_per_second, a: AlgorithmConfig, r: RegulariserConfig, pytorch| {
        let spec = spec_with(a, r);
        LearnerRow {
            algorithm,
            regulariser: spec.regulariser.kind(),
            updates_per_second,
            in_run_updates_per_second,
            floor_updates_per_second: gemm / bench_suite::cost::update_flops(&spec, OBS_DIM, ACT_DIM),
            shape_floor_updates_per_second: 1.0 / shape_floor_seconds(&spec),
            pytorch,
        }
    };
    let row = |algorithm: &str, updates_per_second, in_run, a: AlgorithmConfig, pytorch| {
        regularised_row(algorithm.to_owned(), updates_per_second, Some(in_run), a, RegulariserConfig::Vanilla, pytorch)
    };
    let mut rows = vec![
        row("SAC", sac_rate, sac_in_run, AlgorithmConfig::Sac(SacConfig::default()), py("sac")),
        row("TD3", td3_rate, td3_in_run, AlgorithmConfig::Td3(Td3Config::default()), py("td3")),
        row("DDPG", ddpg_rate, ddpg_in_run, AlgorithmConfig::Ddpg(DdpgConfig::default()), None),
        row("D4PG", d4pg_rate, d4pg_in_run, AlgorithmConfig::D4pg(d4pg_cfg), None),
    ];
    for (m, &rate) in methods.into_iter().zip(&rates[4..]) {
        let label = format!("SAC+{}", m.kind().paper_label());
        rows.push(regularised_row(label, rate, None, AlgorithmConfig::Sac(SacConfig::default()), m, None));
    }
    Ok(LearnerReport { gemm_flops: gemm, gemm_shapes: gemm_shapes(), rows, sac_phases, pytorch_sac_frozen: py("sac_frozen_critics"), pytorch_note: note })
}

impl LearnerReport {
    /// The rates `bench-suite plan` reads.
    pub fn measured_rates(&self) -> bench_suite::cost::MeasuredRates {
        let mut algorithms = std::collections::BTreeMap::new();
        // `plan` scales the Vanilla rates by each regulariser's FLOPs.
        for r in self.rows.iter().filter(|r| r.regulariser == RegulariserKind::Vanilla) {
            algorithms.insert(
                r.algorithm.to_lowercase(),
                bench_suite::cost::MeasuredRate {
                    updates_per_second: r.updates_per_second,
                    in_run_updates_per_second: r.in_run_updates_per_second,
                    flops_per_update: self.gemm_flops / r.floor_updates_per_second,
                },
            );
        }
        bench_suite::cost::MeasuredRates { gemm_flops: self.gemm_flops, algorithms }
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
        let in_run: Vec<String> = self
            .rows
            .iter()
            .filter_map(|r| {
                r.in_run_updates_per_second.map(|u| format!("{} {u:.1} upd/s ({:.2}x the benchmark's time)", r.algorithm, r.updates_per_second / u))
            })
            .collect();
        writeln!(f, "inside a run (walker-run, the rates plan charges): {}", in_run.join(", "))?;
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
