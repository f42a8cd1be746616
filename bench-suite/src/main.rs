//! `bench-suite`: plan, run and report the Grad-CAPS experiments.
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use bench_suite::{config::Experiment, harness, report, slurm};

/// `println!` that returns the write's error instead of panicking: a reader
/// that stops early (`plan … | head -1`) closes the pipe, and the command then
/// ends quietly, as `ripgrep` and the other tools of a pipeline do.
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout().lock(), $($arg)*)?
    }};
}

/// `print!` of [`outln!`]'s kind.
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        write!(std::io::stdout().lock(), $($arg)*)?
    }};
}

/// The `bench` subcommands: what they measure is the CLI's business, not the library's.
mod bench;
use clap::{Parser, Subcommand};

/// Reproduce the experiments of "Gradient-based Regularization for Action
/// Smoothness in Robotic Control with Reinforcement Learning" (Grad-CAPS).
#[derive(Parser)]
#[command(version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// List the runs an experiment file expands into, with their estimated cost.
    Plan {
        /// Experiment file (YAML).
        file: PathBuf,
        /// Profile to apply (e.g. `smoke`); none runs the full experiment.
        #[arg(long, value_parser = profile_name)]
        profile: Option<String>,
        /// Parallel runs assumed for the wall-time estimate.
        #[arg(long, default_value_t = default_jobs())]
        jobs: usize,
        /// Learner rates measured by `bench-suite bench learner` (the built-in model without it).
        #[arg(long, default_value = "reports/bench/learner.json")]
        rates: PathBuf,
        /// Refuse any run estimated (as `plan`'s) above this many core-hours.
        #[arg(long, default_value_t = harness::DEFAULT_MAX_RUN_HOURS)]
        max_run_hours: f64,
    },
    /// Run every run of an experiment file that has no complete result yet.
    Run {
        /// Experiment file (YAML).
        file: PathBuf,
        /// Profile to apply (e.g. `smoke`); none runs the full experiment.
        #[arg(long, value_parser = profile_name)]
        profile: Option<String>,
        /// Runs in parallel (one libtorch thread each).
        #[arg(long, default_value_t = default_jobs())]
        jobs: usize,
        /// Results folder [default: reports/results/full without a profile, reports/results/<profile>
        /// for `short` and `long` (all three committed), results/<profile> for any other].
        #[arg(long)]
        results: Option<PathBuf>,
        /// Hide the progress bar.
        #[arg(long)]
        quiet: bool,
        /// Run only the run with this id (repeatable); what each Slurm array task does.
        #[arg(long, value_name = "RUN_ID")]
        only: Vec<String>,
        /// Refuse any run estimated (as `plan`'s) above this many core-hours.
        #[arg(long, default_value_t = harness::DEFAULT_MAX_RUN_HOURS)]
        max_run_hours: f64,
        /// Learner rates for that estimate (as `plan`'s).
        #[arg(long, default_value = "reports/bench/learner.json")]
        rates: PathBuf,
    },
    /// Submit every run without a complete result as one Slurm job array (one task per run).
    Submit {
        /// Experiment file (YAML).
        file: PathBuf,
        /// Profile to apply; none runs the full experiment.
        #[arg(long, value_parser = profile_name)]
        profile: Option<String>,
        /// Results folder, shared by the cluster's nodes [default: as `run`'s].
        #[arg(long)]
        results: Option<PathBuf>,
        /// Slurm partition.
        #[arg(long)]
        partition: Option<String>,
        /// At most this many array tasks at once.
        #[arg(long)]
        max_parallel: Option<usize>,
        /// `--time` is the longest run's estimate (as `plan`'s) times this factor, at least 15 minutes.
        #[arg(long, default_value_t = 2.0)]
        time_factor: f64,
        /// Learner rates for the time estimate (as `plan`'s).
        #[arg(long, default_value = "reports/bench/learner.json")]
        rates: PathBuf,
        /// Write the script and print it; do not call sbatch.
        #[arg(long)]
        dry_run: bool,
        /// Refuse any run estimated (as `plan`'s) above this many core-hours.
        #[arg(long, default_value_t = harness::DEFAULT_MAX_RUN_HOURS)]
        max_run_hours: f64,
    },
    /// Where each run of an experiment stands: complete, failed (with the reason), running, queued or missing.
    Status {
        /// Experiment file (YAML).
        file: PathBuf,
        /// Profile to apply; none means the full experiment.
        #[arg(long, value_parser = profile_name)]
        profile: Option<String>,
        /// Results folder [default: as `run`'s].
        #[arg(long)]
        results: Option<PathBuf>,
    },
    /// Aggregate result files into tables, figures and a README.
    Report {
        /// Profile whose results to read (sets the default --results and --out).
        #[arg(long, value_parser = profile_name)]
        profile: Option<String>,
        /// Results folder [default: every committed result, reports/results/, without a profile;
        /// the profile's results folder (as `run`'s) with one].
        #[arg(long)]
        results: Option<PathBuf>,
        /// Output folder [default: reports/ without a profile, reports/<profile>/ with one].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Folder of experiment files.
        #[arg(long, default_value = "experiments")]
        experiments: PathBuf,
        /// Folder of the paper's numbers.
        #[arg(long, default_value = "reports/paper")]
        paper: PathBuf,
        /// Folder of published reference scores.
        #[arg(long, default_value = "reports/reference")]
        references: PathBuf,
    },
    /// rliable's interval estimates (mean, median, IQM, probability of improvement, performance
    /// profiles; stratified bootstrap, 95 % percentile intervals) of score matrices given as JSON:
    /// `{"scores": {"name": [[run 0's task scores], …]}, "comparisons": [["x", "y"]], "taus": [0.5]}`.
    /// Prints `[point, low, high]` per estimate as JSON.
    Stats {
        /// The input (JSON).
        file: PathBuf,
    },
    /// Replay a JSON array of actions in one task and write what it observed (JSON lines):
    /// first `{"init": {qpos, qvel, act, extra}, "obs": [...]}`, then one
    /// `{"obs", "reward", "terminated", "truncated"}` per step, to the end of
    /// the actions or of the episode.
    Rollout {
        /// Task name (as in YAML).
        #[arg(long)]
        task: String,
        /// Reset seed.
        #[arg(long)]
        seed: u64,
        /// JSON file: an array of action arrays (`null` for NaN).
        #[arg(long)]
        actions: PathBuf,
        /// Output file (JSON lines).
        #[arg(long)]
        out: PathBuf,
    },
    /// Reset one task with seeds `0..seeds` and write each initial state
    /// (JSON lines `{"seed", "init", "obs"}`), for comparing initial-state
    /// distributions with a reference.
    InitStates {
        /// Task name (as in YAML).
        #[arg(long)]
        task: String,
        /// Number of resets (seeds 0, 1, ...).
        #[arg(long, default_value_t = 1000)]
        seeds: u64,
        /// Output file (JSON lines).
        #[arg(long)]
        out: PathBuf,
    },
    /// Generate CarRacing's track for seeds `0..seeds` (gymnasium 1.4.0's `_create_track` on
    /// numpy's generator) and write each (JSON lines `{"seed", "attempts", "checkpoints", "track",
    /// "polygons"}`), for comparing with the reference.
    CarRacingTrack {
        /// Number of seeds (0, 1, ...).
        #[arg(long, default_value_t = 20)]
        seeds: u64,
        /// Output file (JSON lines).
        #[arg(long)]
        out: PathBuf,
    },
    /// Drive CarRacing on the track of `seed` with a JSON array of `[steer, gas, brake]` actions
    /// and write the car's state (JSON lines): first `{"init": state}` after the reset, then one
    /// `{"state", "reward", "terminated", "truncated", "tiles_visited"}` per step, to the end of
    /// the actions or of the episode.
    CarRacingRollout {
        /// Track seed (gymnasium's `reset(seed=…)`).
        #[arg(long)]
        seed: u64,
        /// JSON file: an array of `[steer, gas, brake]`.
        #[arg(long)]
        actions: PathBuf,
        /// Output file (JSON lines).
        #[arg(long)]
        out: PathBuf,
        /// Also write every observation (96×96×3 bytes each, rows from the top, the reset's first) here.
        #[arg(long)]
        frames: Option<PathBuf>,
    },
    /// Measure the suite's speed (see also `cargo bench`).
    Bench {
        #[command(subcommand)]
        what: BenchCommand,
    },
}

#[derive(Subcommand)]
enum BenchCommand {
    /// µs per step of every task, beside raw `mj_step` × substeps and the Python references.
    Env {
        /// Agent steps per timed repeat.
        #[arg(long, default_value_t = 2000)]
        steps: usize,
        /// Timed repeats (the median is reported).
        #[arg(long, default_value_t = 5)]
        repeats: usize,
        /// Python of the references (`make parity-setup` makes it).
        #[arg(long, default_value = ".venv-parity/bin/python")]
        python: PathBuf,
        /// The reference script.
        #[arg(long, default_value = "scripts/env_bench.py")]
        script: PathBuf,
    },
    /// Updates per second of every learner, beside PyTorch and the matmul floor.
    Learner {
        /// Updates per timed repeat.
        #[arg(long, default_value_t = 100)]
        updates: usize,
        /// Timed repeats (the median is reported).
        #[arg(long, default_value_t = 5)]
        repeats: usize,
        /// Python of the PyTorch reference (`make bench-setup` makes it).
        #[arg(long, default_value = ".venv-bench/bin/python")]
        python: PathBuf,
        /// The reference script.
        #[arg(long, default_value = "scripts/learner_bench.py")]
        script: PathBuf,
        /// Save the measured rates here for `plan` [default: reports/bench/learner.json].
        #[arg(long, default_missing_value = "reports/bench/learner.json", num_args = 0..=1)]
        save: Option<PathBuf>,
    },
    /// Training steps per second of SAC on cartpole-swingup (environment, acting and update), beside CleanRL's SAC in PyTorch.
    Train {
        /// Timed training steps per repeat.
        #[arg(long, default_value_t = 3000)]
        steps: u64,
        /// Uniform-random steps before them (not timed).
        #[arg(long, default_value_t = 1000)]
        learning_starts: u64,
        /// Repeats of each (the median is reported).
        #[arg(long, default_value_t = 3)]
        repeats: usize,
        /// Python of the reference (`make bench-setup` makes it: torch and dm_control).
        #[arg(long, default_value = ".venv-bench/bin/python")]
        python: PathBuf,
        /// The reference script.
        #[arg(long, default_value = "scripts/train_bench.py")]
        script: PathBuf,
    },
    /// The matrix products of a learner's update: the suite's fixed-order kernel against MKL's sgemm.
    Gemm,
    /// Wall time of one sweep with `--jobs 1` and with `--jobs N`, and their ratio.
    Sweep {
        /// Experiment file (YAML).
        #[arg(long, default_value = "experiments/wave_tracking.yaml")]
        file: PathBuf,
        /// Profile to apply.
        #[arg(long, default_value = "smoke")]
        profile: String,
        /// Parallel runs of the second measurement.
        #[arg(long, default_value_t = default_jobs())]
        jobs: usize,
        /// Repeats of each measurement (the median is reported).
        #[arg(long, default_value_t = 1)]
        repeats: usize,
    },
}

fn parse_task(name: &str) -> anyhow::Result<envs::TaskId> {
    serde_json::from_value(serde_json::Value::String(name.to_owned()))
        .map_err(|_| anyhow::anyhow!("unknown task `{name}` (tasks: {})", envs::TaskId::ALL.map(|t| t.name()).join(", ")))
}

fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// The profiles whose results are kept in the repository (`reports/results/<profile>/`);
/// every other profile's go to the ignored `results/<profile>/`.
const COMMITTED_PROFILES: [&str; 3] = ["full", "short", "long"];

fn results_dir(profile: &Option<String>, explicit: Option<PathBuf>) -> PathBuf {
    explicit.unwrap_or_else(|| {
        let p = profile.as_deref().unwrap_or("full");
        if COMMITTED_PROFILES.contains(&p) { PathBuf::from("reports/results").join(p) } else { PathBuf::from("results").join(p) }
    })
}

fn main() -> ExitCode {
    // Before any thread exists and before libtorch runs: its CPU kernels on
    // one instruction set (see `nn::isa`), so that results do not depend on
    // the CPU's vector width.
    // SAFETY: the first statement of `main`, single-threaded.
    unsafe { bench_suite::nn::isa::pin_libtorch() };
    // MuJoCo's log goes through `log` (envs installs the hook); its warnings at
    // model load are deprecation notes about the references' own MJCF, repeated
    // for every environment built. Physics trouble reaches `info` instead.
    tracing_subscriber::fmt()
        .with_env_filter(tracing_subscriber::EnvFilter::try_from_default_env().unwrap_or_else(|_| "info,mujoco=error".into()))
        .with_writer(std::io::stderr)
        .with_target(false)
        .init();
    if let Err(e) = bench_suite::nn::isa::Level::from_env() {
        eprintln!("error: {e}");
        return ExitCode::FAILURE;
    }
    match real_main(Cli::parse()) {
        Ok(code) => code,
        // The reader of standard output has gone (see `outln!`): nothing more to say.
        Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| c.downcast_ref::<std::io::Error>().is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe))
}

/// A `--profile` value: a plain name (`bench_suite::names`), since it names folders.
fn profile_name(s: &str) -> Result<String, String> {
    bench_suite::names::check(s).map(|()| s.to_owned())
}

fn real_main(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        Command::Plan { file, profile, jobs, rates, max_run_hours } => {
            let exp = Experiment::load(&file)?;
            let runs = exp.expand(profile.as_deref())?;
            let measured = harness::MeasuredRates::load(&rates);
            let planned = harness::plan(&runs, measured.as_ref());
            harness::check_ceiling(&planned, max_run_hours)?;
            outln!("{:<58} {:<12} {:<5} {:<10} {:>5} {:>9} {:>9}", "id", "task", "algo", "regulariser", "seed", "steps", "est. s");
            for p in &planned {
                let s = &p.spec;
                outln!(
                    "{:<58} {:<12} {:<5} {:<10} {:>5} {:>9} {:>9.0}",
                    s.id,
                    s.task.name(),
                    s.algorithm.kind().name(),
                    s.regulariser.kind().name(),
                    s.seed,
                    s.steps,
                    p.seconds
                );
            }
            // Folded from +0.0: an empty sum of f64 is −0.0, which would print as "-0.00".
            let total = planned.iter().map(|p| p.seconds).fold(0.0, |a, b| a + b);
            let longest = planned.iter().map(|p| p.seconds).fold(0.0, f64::max);
            let wall = (total / jobs.max(1) as f64).max(longest);
            let wall_text = if wall < 7200.0 { format!("{:.1} min", wall / 60.0) } else { format!("{:.1} h", wall / 3600.0) };
            let source = match &measured {
                Some(_) => format!("learner rates measured in {}", rates.display()),
                None => format!("built-in cost model ({} not found: run `bench-suite bench learner`)", rates.display()),
            };
            outln!("{} runs; estimated {:.2} core-hours, about {wall_text} of wall time with {jobs} parallel runs ({source})", planned.len(), total / 3600.0);
            Ok(ExitCode::SUCCESS)
        }
        Command::Run { file, profile, jobs, results, quiet, only, max_run_hours, rates } => {
            let exp = Experiment::load(&file)?;
            let mut runs = exp.expand(profile.as_deref())?;
            if !only.is_empty() {
                if let Some(missing) = only.iter().find(|id| !runs.iter().any(|r| &r.id == *id)) {
                    anyhow::bail!(
                        "{}: no run `{missing}` under profile {} (`bench-suite plan` lists them)",
                        file.display(),
                        profile.as_deref().unwrap_or("full")
                    );
                }
                runs.retain(|r| only.contains(&r.id));
            }
            harness::check_ceiling(&harness::plan(&runs, harness::MeasuredRates::load(&rates).as_ref()), max_run_hours)?;
            let dir = results_dir(&profile, results);
            bench_suite::results::claim_namespace(&dir, &exp.file.experiment, &file)?;
            let start = std::time::Instant::now();
            let summary = harness::run_sweep(&runs, &dir, jobs, !quiet)?;
            outln!(
                "{}: {} runs completed, {} already complete, {} failed, {} being trained by another process, in {:.1} s; results in {}",
                file.display(),
                summary.completed.len(),
                summary.skipped,
                summary.failed.len(),
                summary.claimed_elsewhere.len(),
                start.elapsed().as_secs_f64(),
                dir.join(&exp.file.experiment).display()
            );
            for (id, e) in &summary.failed {
                eprintln!("failed: {id}: {e}");
            }
            Ok(if summary.failed.is_empty() { ExitCode::SUCCESS } else { ExitCode::FAILURE })
        }
        Command::Submit { file, profile, results, partition, max_parallel, time_factor, rates, dry_run, max_run_hours } => {
            let exp = Experiment::load(&file)?;
            let runs = exp.expand(profile.as_deref())?;
            harness::check_ceiling(&harness::plan(&runs, harness::MeasuredRates::load(&rates).as_ref()), max_run_hours)?;
            let dir = results_dir(&profile, results);
            std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
            bench_suite::results::claim_namespace(&dir, &exp.file.experiment, &file)?;
            let absolute = |p: &std::path::Path| std::path::absolute(p).with_context(|| format!("resolving {}", p.display()));
            let how = slurm::Invocation {
                exe: std::env::current_exe().context("locating this binary")?,
                file: absolute(&file)?,
                profile: profile.clone(),
                results: absolute(&dir)?,
                workdir: absolute(std::path::Path::new("."))?,
            };
            let opts = slurm::SubmitOptions { partition, max_parallel, time_factor };
            let submitted = slurm::submit(&runs, &how, harness::MeasuredRates::load(&rates).as_ref(), &opts, dry_run)?;
            if submitted.is_empty() {
                outln!("{}: all {} runs are complete in {}; nothing to submit", file.display(), runs.len(), dir.display());
            }
            for (folder, job, submission) in &submitted {
                if dry_run {
                    out!("{}", job.script);
                }
                outln!(
                    "{}: {} of {} runs {} as one array ({} CPUs, {} MiB, {} each); script, logs and record in {}",
                    file.display(),
                    job.runs.len(),
                    runs.len(),
                    match &submission.job_id {
                        Some(id) => format!("submitted as job {id}"),
                        None => "written (dry run, not submitted)".into(),
                    },
                    job.cpus,
                    job.mem_mib,
                    slurm::slurm_time(job.time_seconds),
                    folder.display()
                );
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Status { file, profile, results } => {
            let exp = Experiment::load(&file)?;
            let runs = exp.expand(profile.as_deref())?;
            let dir = results_dir(&profile, results);
            let states = slurm::status(&runs, &dir);
            let mut counts = std::collections::BTreeMap::<&str, usize>::new();
            for (id, state) in &states {
                *counts.entry(state.name()).or_default() += 1;
                match state {
                    slurm::RunState::Failed(why) => outln!("{:<9} {id}: {why}", state.name()),
                    _ => outln!("{:<9} {id}", state.name()),
                }
            }
            let counts: Vec<String> = counts.iter().map(|(k, v)| format!("{v} {k}")).collect();
            outln!("{}: {} runs: {}", file.display(), states.len(), counts.join(", "));
            Ok(ExitCode::SUCCESS)
        }
        Command::Report { profile, results, out, experiments, paper, references } => {
            let out = out.unwrap_or_else(|| match &profile {
                None => PathBuf::from("reports"),
                Some(p) => PathBuf::from("reports").join(p),
            });
            let results = results.unwrap_or_else(|| if profile.is_none() { PathBuf::from("reports/results") } else { results_dir(&profile, None) });
            let paths = report::ReportPaths { results, experiments, paper, references, out };
            let summary = report::make_report(&paths).context("making the report")?;
            outln!("report: {} runs read; wrote {} files under {}", summary.runs, summary.written.len(), paths.out.display());
            Ok(ExitCode::SUCCESS)
        }
        Command::Stats { file } => {
            let text = std::fs::read_to_string(&file).with_context(|| format!("reading {}", file.display()))?;
            let input: report::stats::StatsInput = serde_json::from_str(&text).with_context(|| format!("{}: not a stats input", file.display()))?;
            let out = report::stats::estimates(&input).with_context(|| file.display().to_string())?;
            outln!("{}", serde_json::to_string_pretty(&out)?);
            Ok(ExitCode::SUCCESS)
        }
        Command::Rollout { task, seed, actions, out } => {
            let task = parse_task(&task)?;
            let text = std::fs::read_to_string(&actions).with_context(|| format!("reading {}", actions.display()))?;
            // JSON has no NaN: `null` stands for it (how a divergence is provoked).
            let actions: Vec<Vec<Option<f64>>> = serde_json::from_str(&text)
                .with_context(|| format!("{}: expected a JSON array of action arrays (numbers, or null for NaN)", actions.display()))?;
            let actions: Vec<Vec<f64>> = actions.into_iter().map(|a| a.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect()).collect();
            let mut env = envs::make(task, &envs::TaskParams::default())?;
            let dim = env.action_spec().dim();
            if let Some((i, a)) = actions.iter().enumerate().find(|(_, a)| a.len() != dim) {
                anyhow::bail!("action {i} has {} values; {task} takes {dim}", a.len());
            }
            let obs = env.reset(seed);
            let mut lines = vec![serde_json::json!({"init": env.state(), "obs": obs}).to_string()];
            for a in &actions {
                let s = env.step(a);
                lines.push(serde_json::json!({"obs": s.obs, "reward": s.reward, "terminated": s.terminated, "truncated": s.truncated}).to_string());
                if s.terminated || s.truncated {
                    break;
                }
            }
            bench_suite::results::write_atomic(&out, (lines.join("\n") + "\n").as_bytes())?;
            outln!("{}: {} steps of {task} from seed {seed}", out.display(), lines.len() - 1);
            Ok(ExitCode::SUCCESS)
        }
        Command::InitStates { task, seeds, out } => {
            let task = parse_task(&task)?;
            let mut env = envs::make(task, &envs::TaskParams::default())?;
            let lines: Vec<String> = (0..seeds)
                .map(|seed| {
                    let obs = env.reset(seed);
                    serde_json::json!({"seed": seed, "init": env.state(), "obs": obs}).to_string()
                })
                .collect();
            bench_suite::results::write_atomic(&out, (lines.join("\n") + "\n").as_bytes())?;
            outln!("{}: {seeds} initial states of {task}", out.display());
            Ok(ExitCode::SUCCESS)
        }
        Command::CarRacingTrack { seeds, out } => {
            use envs::car_racing::{numpy_rng::NumpyRng, track};
            let lines: Vec<String> = (0..seeds)
                .map(|seed| {
                    let t = track::generate(&mut NumpyRng::new(u128::from(seed)));
                    // Road tiles and kerbs in the order gymnasium appends them to `road_poly`.
                    let mut polygons = Vec::new();
                    for (i, tile) in t.tiles.iter().enumerate() {
                        polygons.push(serde_json::json!({"kind": "tile", "vertices": tile}));
                        for k in t.kerbs.iter().filter(|k| k.tile == i) {
                            polygons.push(serde_json::json!({"kind": if k.red { "red" } else { "white" }, "vertices": k.vertices}));
                        }
                    }
                    let points: Vec<[f64; 4]> = t.points.iter().map(|p| [p.alpha, p.beta, p.x, p.y]).collect();
                    serde_json::json!({"seed": seed, "attempts": t.attempts, "checkpoints": t.checkpoints, "track": points, "polygons": polygons}).to_string()
                })
                .collect();
            bench_suite::results::write_atomic(&out, (lines.join("\n") + "\n").as_bytes())?;
            outln!("{}: CarRacing tracks of seeds 0..{seeds}", out.display());
            Ok(ExitCode::SUCCESS)
        }
        Command::CarRacingRollout { seed, actions, out, frames } => {
            let text = std::fs::read_to_string(&actions).with_context(|| format!("reading {}", actions.display()))?;
            let actions: Vec<[f64; 3]> =
                serde_json::from_str(&text).with_context(|| format!("{}: expected an array of [steer, gas, brake]", actions.display()))?;
            let mut env = envs::car_racing::CarRacing::new(seed);
            let mut lines = vec![serde_json::json!({"init": env.car_state()}).to_string()];
            let mut pixels = envs::car_racing::render::render(&env);
            for action in actions {
                let o = env.step(action);
                if frames.is_some() {
                    pixels.extend(envs::car_racing::render::render(&env));
                }
                lines.push(
                    serde_json::json!({"state": env.car_state(), "reward": o.reward, "terminated": o.terminated, "truncated": o.truncated, "tiles_visited": env.tiles_visited()})
                        .to_string(),
                );
                if o.terminated || o.truncated {
                    break;
                }
            }
            bench_suite::results::write_atomic(&out, (lines.join("\n") + "\n").as_bytes())?;
            if let Some(frames) = &frames {
                bench_suite::results::write_atomic(frames, &pixels)?;
            }
            outln!("{}: {} CarRacing steps on the track of seed {seed}", out.display(), lines.len() - 1);
            Ok(ExitCode::SUCCESS)
        }
        Command::Bench { what: BenchCommand::Env { steps, repeats, python, script } } => {
            out!("{}", bench::env(steps, repeats, &python, &script)?);
            Ok(ExitCode::SUCCESS)
        }
        Command::Bench { what: BenchCommand::Train { steps, learning_starts, repeats, python, script } } => {
            out!("{}", bench::train(steps, learning_starts, repeats, &python, &script)?);
            Ok(ExitCode::SUCCESS)
        }
        Command::Bench { what: BenchCommand::Gemm } => {
            bench_suite::nn::use_one_compute_thread();
            out!("{}", bench::gemm_table(&bench::gemm_shapes()));
            Ok(ExitCode::SUCCESS)
        }
        Command::Bench { what: BenchCommand::Sweep { file, profile, jobs, repeats } } => {
            let runs = Experiment::load(&file)?.expand(Some(&profile))?;
            out!("{}", bench::sweep(&runs, jobs, repeats)?);
            Ok(ExitCode::SUCCESS)
        }
        Command::Bench { what: BenchCommand::Learner { updates, repeats, python, script, save } } => {
            let report = bench::learner(updates, repeats, &python, &script)?;
            out!("{report}");
            if let Some(path) = save {
                bench_suite::results::write_atomic(&path, &serde_json::to_vec_pretty(&report.measured_rates())?)?;
                outln!("rates saved to {} (`bench-suite plan` uses them)", path.display());
            }
            Ok(ExitCode::SUCCESS)
        }
    }
}
