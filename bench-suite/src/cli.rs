//! The command line: every subcommand and its arguments (clap); nothing here runs.
use std::path::PathBuf;

use bench_suite::cost;
use clap::{Args, Parser, Subcommand};

/// Reproduce the experiments of "Gradient-based Regularization for Action
/// Smoothness in Robotic Control with Reinforcement Learning" (Grad-CAPS).
#[derive(Parser)]
#[command(version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
    /// List the runs an experiment file expands into, with their estimated cost.
    Plan(PlanArgs),
    /// Run every run of an experiment file that has no complete result yet.
    Run(RunArgs),
    /// Submit every run without a complete result as one Slurm job array (one task per run).
    Submit(SubmitArgs),
    /// Where each run of an experiment stands: complete, failed (with the reason), running, queued or missing.
    Status(StatusArgs),
    /// Aggregate result files into tables, figures and a README.
    Report(ReportArgs),
    /// Rerun committed result files from the specs they hold and compare the bytes: which
    /// reproduce, which differ (and at which evaluation the curves part), and which cannot be
    /// rerun by this build (made by other numerics, named by their timing sidecar).
    Verify(VerifyArgs),
    /// Write every result file below a folder as two tidy tables (Parquet, and CSV unless
    /// `--no-csv`): `evaluations` (one row per run × step × metric) and `runs` (one row per
    /// run: spec, scores, machine, wall time). Columns: bench-suite/RESULTS.md.
    Export(ExportArgs),
    /// rliable's interval estimates (mean, median, IQM, probability of improvement, performance
    /// profiles; stratified bootstrap, 95 % percentile intervals) of score matrices given as JSON:
    /// `{"scores": {"name": [[run 0's task scores], …]}, "comparisons": [["x", "y"]], "taus": [0.5]}`.
    /// Prints `[point, low, high]` per estimate as JSON.
    Stats(StatsArgs),
    /// Replay a JSON array of actions in one task and write what it observed (JSON lines):
    /// first `{"init": {qpos, qvel, act, extra}, "obs": [...]}`, then one
    /// `{"obs", "reward", "terminated", "truncated"}` per step, to the end of
    /// the actions or of the episode.
    Rollout(RolloutArgs),
    /// Reset one task with seeds `0..seeds` and write each initial state
    /// (JSON lines `{"seed", "init", "obs"}`), for comparing initial-state
    /// distributions with a reference.
    InitStates(InitStatesArgs),
    /// Generate CarRacing's track for seeds `0..seeds` (gymnasium 1.4.0's `_create_track` on
    /// numpy's generator) and write each (JSON lines `{"seed", "attempts", "checkpoints", "track",
    /// "polygons"}`), for comparing with the reference.
    CarRacingTrack(CarRacingTrackArgs),
    /// Drive CarRacing on the track of `seed` with a JSON array of `[steer, gas, brake]` actions
    /// and write the car's state (JSON lines): first `{"init": state}` after the reset, then one
    /// `{"state", "reward", "terminated", "truncated", "tiles_visited"}` per step, to the end of
    /// the actions or of the episode.
    CarRacingRollout(CarRacingRolloutArgs),
    /// Measure the suite's speed (see also `cargo bench`).
    Bench {
        #[command(subcommand)]
        what: BenchCommand,
    },
}

#[derive(Args)]
pub struct PlanArgs {
    /// Experiment file (YAML).
    pub file: PathBuf,
    /// Profile to apply (e.g. `smoke`); none runs the full experiment.
    #[arg(long, value_parser = profile_name)]
    pub profile: Option<String>,
    /// Parallel runs assumed for the wall-time estimate.
    #[arg(long, default_value_t = default_jobs())]
    pub jobs: usize,
    /// Plan only the runs without a complete result in this folder (what `run` with it would still train).
    #[arg(long)]
    pub results: Option<PathBuf>,
    /// Leave out the runs that `run --reuse-from DIR` would take instead of training (repeatable).
    #[arg(long, value_name = "DIR")]
    pub reuse_from: Vec<PathBuf>,
    /// Cost the runs that `run --continue-from DIR` would start from a shorter run's end at the
    /// steps after it (repeatable).
    #[arg(long, value_name = "DIR")]
    pub continue_from: Vec<PathBuf>,
    #[command(flatten)]
    pub cost: CostArgs,
}

#[derive(Args)]
pub struct RunArgs {
    /// Experiment file (YAML).
    pub file: PathBuf,
    /// Profile to apply (e.g. `smoke`); none runs the full experiment.
    #[arg(long, value_parser = profile_name)]
    pub profile: Option<String>,
    /// Runs in parallel (one libtorch thread each).
    #[arg(long, default_value_t = default_jobs())]
    pub jobs: usize,
    /// Results folder [default: reports/results/full without a profile, reports/results/<profile>
    /// for `short` and `long` (all three committed), results/<profile> for any other].
    #[arg(long)]
    pub results: Option<PathBuf>,
    /// Hide the progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Run only the run with this id (repeatable); what each Slurm array task does.
    #[arg(long, value_name = "RUN_ID")]
    pub only: Vec<String>,
    /// Before training, take a run's result from this results folder (repeatable; the first that
    /// holds one gives it) where it holds the same computation under another group or experiment (a
    /// spec equal but for experiment, group and id) made with the portable kernels, with this run's
    /// experiment, group and id.
    #[arg(long, value_name = "DIR")]
    pub reuse_from: Vec<PathBuf>,
    /// Keep each run's state after its last step (`<id>.end.checkpoint` beside its result), from
    /// which a longer run of the same computation continues (`--continue-from`).
    #[arg(long)]
    pub keep_end_checkpoint: bool,
    /// Before training, start each run that has no checkpoint of its own from the end checkpoint
    /// (`--keep-end-checkpoint`) of a shorter run of the same computation below this folder
    /// (repeatable): a spec equal but for experiment, group, id and a budget of fewer steps, a
    /// multiple of its `eval_every`. The result is the one a run from the first step writes.
    #[arg(long, value_name = "DIR")]
    pub continue_from: Vec<PathBuf>,
    /// Write each run's checkpoint (`<id>.checkpoint` beside its result) after this many minutes of
    /// wall time since the last, and on SIGTERM or SIGINT; a run resumes from its checkpoint to the
    /// result it would have had uninterrupted. 0 turns checkpoints off.
    #[arg(long, value_name = "MINUTES", default_value_t = 5.0)]
    pub checkpoint_minutes: f64,
    /// Write the checkpoint every this many environment steps instead of by wall time.
    #[arg(long, value_name = "STEPS")]
    pub checkpoint_steps: Option<u64>,
    #[command(flatten)]
    pub cost: CostArgs,
}

#[derive(Args)]
pub struct VerifyArgs {
    /// A results folder (every result file below it is a candidate).
    pub results: PathBuf,
    /// Verify this many result files drawn at random (all without it).
    #[arg(long, value_name = "N")]
    pub sample: Option<usize>,
    /// The seed of the draw.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Reruns in parallel (one thread each).
    #[arg(long, default_value_t = default_jobs())]
    pub jobs: usize,
}

#[derive(Args)]
pub struct ExportArgs {
    /// A results folder (every result file below it is exported).
    pub results: PathBuf,
    /// Where the tables go.
    #[arg(long, default_value = "reports/data")]
    pub out: PathBuf,
    /// Parquet only.
    #[arg(long)]
    pub no_csv: bool,
}

#[derive(Args)]
pub struct SubmitArgs {
    /// Experiment file (YAML).
    pub file: PathBuf,
    /// Profile to apply; none runs the full experiment.
    #[arg(long, value_parser = profile_name)]
    pub profile: Option<String>,
    /// Results folder, shared by the cluster's nodes [default: as `run`'s].
    #[arg(long)]
    pub results: Option<PathBuf>,
    /// Slurm partition.
    #[arg(long)]
    pub partition: Option<String>,
    /// At most this many array tasks at once.
    #[arg(long)]
    pub max_parallel: Option<usize>,
    /// `--time` is the longest run's estimate (as `plan`'s) times this factor, at least 15 minutes.
    #[arg(long, default_value_t = 2.0)]
    pub time_factor: f64,
    /// Write the script and print it; do not call sbatch.
    #[arg(long)]
    pub dry_run: bool,
    #[command(flatten)]
    pub cost: CostArgs,
}

/// The cost model and its ceiling, shared by `plan`, `run` and `submit`.
#[derive(Args)]
pub struct CostArgs {
    /// Learner rates measured by `bench-suite bench learner` for the cost estimate (the built-in model without them).
    #[arg(long, default_value = "reports/bench/learner.json")]
    pub rates: PathBuf,
    /// Step costs measured by `bench-suite bench env --save` (the built-in ones without them).
    #[arg(long, default_value = "reports/bench/env.json")]
    pub step_costs: PathBuf,
    /// Refuse any run estimated above this many core-hours.
    #[arg(long, default_value_t = cost::DEFAULT_MAX_RUN_HOURS)]
    pub max_run_hours: f64,
}

#[derive(Args)]
pub struct StatusArgs {
    /// Experiment file (YAML).
    pub file: PathBuf,
    /// Profile to apply; none means the full experiment.
    #[arg(long, value_parser = profile_name)]
    pub profile: Option<String>,
    /// Results folder [default: as `run`'s].
    #[arg(long)]
    pub results: Option<PathBuf>,
}

#[derive(Args)]
pub struct ReportArgs {
    /// Profile whose results to read (sets the default --results and --out).
    #[arg(long, value_parser = profile_name)]
    pub profile: Option<String>,
    /// Results folder [default: every committed result, reports/results/, without a profile;
    /// the profile's results folder (as `run`'s) with one].
    #[arg(long)]
    pub results: Option<PathBuf>,
    /// Output folder [default: reports/ without a profile, reports/<profile>/ with one].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Folder of experiment files.
    #[arg(long, default_value = "experiments")]
    pub experiments: PathBuf,
    /// Folder of the paper's numbers.
    #[arg(long, default_value = "reports/paper")]
    pub paper: PathBuf,
    /// Folder of published reference scores.
    #[arg(long, default_value = "reports/reference")]
    pub references: PathBuf,
}

#[derive(Args)]
pub struct StatsArgs {
    /// The input (JSON).
    pub file: PathBuf,
}

#[derive(Args)]
pub struct RolloutArgs {
    /// Task name (as in YAML).
    #[arg(long)]
    pub task: String,
    /// Reset seed.
    #[arg(long)]
    pub seed: u64,
    /// JSON file: an array of action arrays (`null` for NaN).
    #[arg(long)]
    pub actions: PathBuf,
    /// Output file (JSON lines).
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(Args)]
pub struct InitStatesArgs {
    /// Task name (as in YAML).
    #[arg(long)]
    pub task: String,
    /// Number of resets (seeds 0, 1, ...).
    #[arg(long, default_value_t = 1000)]
    pub seeds: u64,
    /// Output file (JSON lines).
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(Args)]
pub struct CarRacingTrackArgs {
    /// Number of seeds (0, 1, ...).
    #[arg(long, default_value_t = 20)]
    pub seeds: u64,
    /// Output file (JSON lines).
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(Args)]
pub struct CarRacingRolloutArgs {
    /// Track seed (gymnasium's `reset(seed=…)`).
    #[arg(long)]
    pub seed: u64,
    /// JSON file: an array of `[steer, gas, brake]`.
    #[arg(long)]
    pub actions: PathBuf,
    /// Output file (JSON lines).
    #[arg(long)]
    pub out: PathBuf,
    /// Also write every observation (96×96×3 bytes each, rows from the top, the reset's first) here.
    #[arg(long)]
    pub frames: Option<PathBuf>,
}

#[derive(Subcommand)]
pub enum BenchCommand {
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
        /// Save the measured step costs here for `plan` [default: reports/bench/env.json].
        #[arg(long, default_missing_value = "reports/bench/env.json", num_args = 0..=1)]
        save: Option<PathBuf>,
    },
    /// Updates per second of every learner, beside PyTorch and the matmul floor.
    Learner {
        /// Updates per timed repeat.
        #[arg(long, default_value_t = 100)]
        updates: usize,
        /// Updates of each algorithm's timed run on walker-run (the in-run rate `plan` charges).
        #[arg(long, default_value_t = 2000)]
        in_run_updates: u64,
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
    /// `plan`'s estimate of every finished run beside the wall time it took, and the in-run
    /// learner rates refitted to the runs' measured update seconds (the median per algorithm).
    Calibrate {
        /// Results folder whose runs to read (those whose timing sidecar records its phases).
        #[arg(long, default_value = "reports/results")]
        results: PathBuf,
        /// The learner rates to refit.
        #[arg(long, default_value = "reports/bench/learner.json")]
        rates: PathBuf,
        /// Step costs of the estimates.
        #[arg(long, default_value = "reports/bench/env.json")]
        step_costs: PathBuf,
        /// Save the refitted rates here for `plan` [default: reports/bench/learner.json].
        #[arg(long, default_missing_value = "reports/bench/learner.json", num_args = 0..=1)]
        save: Option<PathBuf>,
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

/// The default of `--jobs`: every core.
pub fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// A `--profile` value: a plain name (`bench_suite::names`), since it names folders.
fn profile_name(s: &str) -> Result<String, String> {
    bench_suite::names::check(s).map(|()| s.to_owned())
}
