//! Experiment files (YAML) and their expansion into [`RunSpec`]s.
//!
//! An experiment file holds `defaults` (every setting of a run), `groups`
//! (each a product of tasks × algorithms × regularisers × λ_T × seeds) and
//! `profiles` (named overrides such as `smoke`, applied on top). Unknown keys
//! are errors, as are wrong types, unknown tasks, algorithms, regularisers,
//! profiles, and algorithms this suite does not implement yet. Every error
//! names the file, the line and column, and the path of the field.
//!
//! YAML is read with `serde-saphyr` (maintained, panic-free, located errors)
//! rather than the archived `serde_yaml`; `serde_path_to_error` adds the field
//! path to its errors.
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use indexmap::IndexMap;
use serde::{Deserialize, Serialize};
use serde_saphyr::Spanned;

use crate::agents::{AlgorithmConfig, AlgorithmKind, D4pgConfig, DdpgConfig, SacConfig, Td3Config};
use crate::names;
use crate::regularisers::{CapsConfig, GradCapsConfig, RegulariserConfig, RegulariserKind};
use envs::{TaskId, TaskParams};

/// An error in an experiment file.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// The file could not be read.
    #[error("cannot read experiment file {}", file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The YAML is malformed, or a field has the wrong name, type or value.
    #[error("{}: field `{path}`: {message}", located(file, *line, *column))]
    Invalid {
        /// The file.
        file: PathBuf,
        /// 1-based line (0 when unknown).
        line: u64,
        /// 1-based column (0 when unknown).
        column: u64,
        /// Dotted path of the field, e.g. `groups.main.tasks[1]`.
        path: String,
        /// What is wrong, and how to fix it (with a snippet of the file where known).
        message: String,
    },
}

fn located(file: &Path, line: u64, column: u64) -> String {
    if line == 0 { file.display().to_string() } else { format!("{}:{line}:{column}", file.display()) }
}

/// The device a run's networks live on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum DeviceKind {
    /// The CPU, one libtorch thread per run.
    #[default]
    Cpu,
    /// The first CUDA device.
    Cuda,
}

impl DeviceKind {
    /// The tch device.
    pub fn tch(self) -> tch::Device {
        match self {
            DeviceKind::Cpu => tch::Device::Cpu,
            DeviceKind::Cuda => tch::Device::Cuda(0),
        }
    }
}

/// The plain settings of a run, each written once here: each becomes a field
/// of [`RunSettings`] (with its default), an optional field of [`Overrides`]
/// (so groups and profiles can set it), and a field of [`RunSpec`] (in this
/// order, which is the order of the result file's keys), which
/// [`RunSpec::new`] copies from the settings.
macro_rules! plain_settings {
    ($($(#[doc = $doc:literal])+ $name:ident: $ty:ty = $default:expr,)+) => {
        /// Every setting of a run except the sweep axes; all fields have defaults.
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        #[serde(default, deny_unknown_fields)]
        pub struct RunSettings {
            $($(#[doc = $doc])+ pub $name: $ty,)+
            /// SAC hyperparameters.
            pub sac: SacConfig,
            /// TD3 hyperparameters.
            pub td3: Td3Config,
            /// DDPG hyperparameters.
            pub ddpg: DdpgConfig,
            /// D4PG hyperparameters.
            pub d4pg: D4pgConfig,
            /// CAPS parameters.
            pub caps: CapsConfig,
            /// Grad-CAPS parameters.
            pub grad_caps: GradCapsConfig,
            /// Task parameters.
            pub tasks: TaskParams,
        }

        impl Default for RunSettings {
            fn default() -> Self {
                Self {
                    $($name: $default,)+
                    sac: SacConfig::default(),
                    td3: Td3Config::default(),
                    ddpg: DdpgConfig::default(),
                    d4pg: D4pgConfig::default(),
                    caps: CapsConfig::default(),
                    grad_caps: GradCapsConfig::default(),
                    tasks: TaskParams::default(),
                }
            }
        }

        /// Overrides of a profile or group (any subset of the keys).
        #[derive(Debug, Clone, Default, Deserialize, Serialize)]
        #[serde(deny_unknown_fields)]
        pub struct Overrides {
            $($(#[doc = $doc])+ pub $name: Option<$ty>,)+
            /// Hidden layer widths of every algorithm's networks (smaller networks
            /// let a smoke profile run more steps in the same time).
            pub hidden: Option<Vec<i64>>,
            /// Task parameters; they replace the file's `tasks` whole (a field not
            /// given takes its built-in default, not the file's).
            pub tasks: Option<TaskParams>,
            /// SAC's hyperparameters; they replace the file's `sac` whole (a field
            /// not given takes its built-in default). For a group whose task needs
            /// its own (CarRacing's pixel SAC).
            pub sac: Option<SacConfig>,
            /// CAPS's parameters; they replace the file's `caps` whole. For a
            /// group that runs another form of the loss (`reduction: squared`).
            pub caps: Option<CapsConfig>,
            /// Grad-CAPS's parameters; they replace the file's `grad_caps` whole.
            pub grad_caps: Option<GradCapsConfig>,
        }

        impl Overrides {
            fn apply(&self, s: &mut RunSettings) {
                $(if let Some(v) = &self.$name {
                    s.$name = v.clone();
                })+
                if let Some(c) = &self.sac {
                    s.sac = c.clone();
                }
                if let Some(c) = &self.caps {
                    s.caps = c.clone();
                }
                if let Some(c) = &self.grad_caps {
                    s.grad_caps = c.clone();
                }
                if let Some(h) = &self.hidden {
                    s.sac.hidden = h.clone();
                    s.td3.hidden = h.clone();
                    s.ddpg.hidden = h.clone();
                    s.d4pg.hidden = h.clone();
                }
                if let Some(t) = &self.tasks {
                    s.tasks = t.clone();
                }
            }
        }

        /// Everything one run needs, fully resolved; saved in its result file.
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        pub struct RunSpec {
            /// Experiment name.
            pub experiment: String,
            /// Group name.
            pub group: String,
            /// Unique id within the experiment (also the result file's stem).
            pub id: String,
            /// Task.
            pub task: TaskId,
            /// Task parameters.
            pub task_params: TaskParams,
            /// Algorithm and its hyperparameters.
            pub algorithm: AlgorithmConfig,
            /// Regulariser and its parameters.
            pub regulariser: RegulariserConfig,
            /// Seed of everything random in the run.
            pub seed: u64,
            $($(#[doc = $doc])+ pub $name: $ty,)+
        }

        impl RunSpec {
            /// A run of `settings`' plain values and task parameters with the given identity,
            /// algorithm and regulariser.
            #[allow(clippy::too_many_arguments)]
            fn new(experiment: String, group: String, id: String, task: TaskId, algorithm: AlgorithmConfig, regulariser: RegulariserConfig, seed: u64, settings: &RunSettings) -> Self {
                Self { experiment, group, id, task, task_params: settings.tasks.clone(), algorithm, regulariser, seed, $($name: settings.$name.clone(),)+ }
            }
        }
    };
}

plain_settings! {
    /// Environment steps of training.
    steps: u64 = 100_000,
    /// Steps of uniformly random actions before learning starts.
    learning_starts: u64 = 5_000,
    /// Replay capacity in transitions.
    buffer_size: usize = 1_000_000,
    /// Evaluate every this many environment steps.
    eval_every: u64 = 5_000,
    /// Deterministic evaluation episodes per evaluation (the paper: 10).
    eval_episodes: usize = 10,
    /// Evaluation episodes of the best evaluation whose trajectories are saved.
    record_episodes: usize = 1,
    /// Device of the networks.
    device: DeviceKind = DeviceKind::Cpu,
}

/// One sweep: the product of its axes.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Group {
    /// Tasks.
    pub tasks: Vec<Spanned<TaskId>>,
    /// Algorithms.
    pub algorithms: Vec<AlgorithmKind>,
    /// Regularisers.
    pub regularisers: Vec<RegulariserKind>,
    /// Seeds.
    pub seeds: Vec<u64>,
    /// λ_T values to sweep (for CAPS and Grad-CAPS); absent: the defaults'.
    #[serde(default)]
    pub lambda_t: Option<Vec<f64>>,
    /// Settings of this group that differ from the file's defaults
    /// (e.g. `steps`); the same keys as `defaults`, applied after them, and before
    /// a profile's — after it, for a group with `only_in` (written for those profiles).
    #[serde(default)]
    pub settings: Option<Overrides>,
    /// How tables that list several groups name this one (default: its name).
    #[serde(default)]
    pub label: Option<String>,
    /// The profiles under which this group expands (absent: the full run and every profile).
    #[serde(default)]
    pub only_in: Option<Vec<String>>,
}

/// A named profile: overrides of settings, seeds and λ_T for every group.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Profile {
    /// Setting overrides.
    #[serde(flatten)]
    pub overrides: Overrides,
    /// Seeds for every group.
    pub seeds: Option<Vec<u64>>,
    /// λ_T values for the groups that sweep λ_T.
    pub lambda_t: Option<Vec<f64>>,
    /// The groups this profile runs (absent: every group).
    pub groups: Option<Vec<Spanned<String>>>,
}

/// A whole experiment file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExperimentFile {
    /// Name; result folders and reports use it.
    pub experiment: String,
    /// What the report's section of it is called (default: `experiment`).
    #[serde(default)]
    pub title: Option<String>,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Settings of every run.
    #[serde(default)]
    pub defaults: RunSettings,
    /// Named sweeps, expanded in file order.
    pub groups: IndexMap<String, Group>,
    /// Named profiles.
    #[serde(default)]
    pub profiles: BTreeMap<String, Profile>,
    /// Tables the report makes of this experiment.
    #[serde(default)]
    pub tables: Vec<TableSpec>,
    /// Figures the report makes of this experiment.
    #[serde(default)]
    pub figures: Vec<FigureSpec>,
}

/// The kinds of figure the report can draw.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FigureKind {
    /// Recorded trajectory against the reference, one panel per regulariser
    /// (tasks whose info has a `target`, i.e. wave tracking).
    Tracking,
    /// The λ_T ablation: trajectories for each λ_T stacked as waves.
    LambdaAblation,
    /// The λ_T ablation in two dimensions: average reward and action
    /// fluctuation against λ_T (log scale), one line per regulariser, with
    /// 95 % intervals over seeds; one column per task.
    LambdaSweep,
    /// Evaluation return against training steps, mean over seeds.
    LearningCurves,
    /// rliable's score-distribution performance profile: the fraction of runs
    /// (of every task) whose score × `normaliser` exceeds τ, with its 95 %
    /// band; one panel per algorithm.
    PerformanceProfile,
    /// The actor's force balance against training steps (means over seeds):
    /// the policy objective's gradient norm, the regulariser's, and the
    /// critic's pull on the action; one panel per task, group and regulariser.
    ActorForces,
}

/// A report figure of one group.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FigureSpec {
    /// File name stem under `reports/figures/` (`.png` and `.svg` are written).
    pub name: String,
    /// What to draw.
    pub kind: FigureKind,
    /// The group whose runs it shows.
    pub group: String,
    /// Further groups whose runs it shows beside them (`actor_forces`).
    #[serde(default)]
    pub more_groups: Vec<String>,
    /// Only these tasks (absent: every task of the groups).
    #[serde(default)]
    pub tasks: Option<Vec<TaskId>>,
    /// Scores are multiplied by this before a performance profile (DMControl: 0.001).
    #[serde(default = "one")]
    pub normaliser: f64,
}

/// A metric a table shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Metric {
    /// The best evaluation's average return.
    Score,
    /// Action fluctuation at the best evaluation.
    Fluctuation,
    /// The CAPS paper's `Sm` at the best evaluation.
    Smoothness,
    /// The best evaluation's policy re-evaluated on fresh episodes.
    ScoreOnFreshSeeds,
    /// The last evaluation's average return.
    FinalScore,
}

/// A report table: rows are the group's algorithms × regularisers, columns its tasks.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TableSpec {
    /// File name stem under `reports/tables/`.
    pub name: String,
    /// Caption (the paper's).
    pub caption: String,
    /// The group whose runs fill it.
    pub group: String,
    /// Further groups, each a section of rows after `group`'s (e.g. the same
    /// comparison at other task constants).
    #[serde(default)]
    pub more_groups: Vec<String>,
    /// Groups whose tasks are further columns of `group`'s rows (a task that
    /// needs settings of its own, as the paper's Gym table's Car Racing); a
    /// cell comes from the first of them with results for it.
    #[serde(default)]
    pub column_groups: Vec<String>,
    /// The table of the paper's numbers printed beside ours (default: this
    /// table's name), for the same comparison at another budget.
    #[serde(default)]
    pub paper_table: Option<String>,
    /// The metric.
    pub metric: Metric,
    /// Whether higher is better (bold marks the best per algorithm and column).
    pub higher_is_better: bool,
    /// Values are multiplied by this before printing (the paper prints
    /// fluctuation "in units of 10^-2" on DMControl: scale 100).
    #[serde(default = "one")]
    pub scale: f64,
    /// Decimal places.
    #[serde(default = "two")]
    pub decimals: usize,
    /// One row per λ_T value (sections: regularisers) instead of per
    /// algorithm × regulariser; for ablations, which the paper shows only as figures.
    #[serde(default)]
    pub by_lambda_t: bool,
    /// Also aggregate across the table's tasks, rliable's way (IQM and mean
    /// with stratified-bootstrap intervals), of the values multiplied by this
    /// (DMControl: 0.001, so that 1 is the best possible episode).
    #[serde(default)]
    pub aggregate_normaliser: Option<f64>,
}

fn one() -> f64 {
    1.0
}
fn two() -> usize {
    2
}

/// Bytes the replay buffer of `spec` takes when full: each transition's
/// observations, action, reward and flags as `f32`, and its bookkeeping.
pub fn replay_bytes(spec: &RunSpec) -> f64 {
    let shape = spec.task.shape();
    // Pixel observations are stored as one byte per value (replay::ReplayBuffer::for_pixels).
    let obs_bytes = match spec.task {
        envs::TaskId::CarRacing => 2 * spec.task_params.car_racing.frame_stack * envs::car_racing::task::FRAME_LEN,
        _ => 2 * shape.obs_dim * 4,
    };
    spec.buffer_size as f64 * (obs_bytes + (shape.act_dim + 3) * 4 + 48) as f64
}

/// A loaded experiment: the parsed file and where it came from.
#[derive(Debug, Clone)]
pub struct Experiment {
    /// The file.
    pub path: PathBuf,
    /// Its contents.
    pub file: ExperimentFile,
    /// Its text (to locate errors found after parsing).
    text: String,
}

/// The largest replay buffer a run may ask for, in bytes.
const MAX_REPLAY_BYTES: f64 = 16.0 * (1u64 << 30) as f64;

// Bounds on every size a run allocates or loops over, checked before it
// trains, so that a typo costs an error and not a machine: far above anything
// the paper or a workstation sweep asks for, far below what would exhaust one.
/// Training steps: 100 times the paper's longest run (1M steps).
pub const MAX_STEPS: u64 = 100_000_000;
/// Evaluation episodes per evaluation (evaluation seeds are `seed·1000 + j`).
pub const MAX_EVAL_EPISODES: usize = 1000;
/// A run's seed: its evaluation episodes' seeds (`10⁶ + seed·1000 + j`,
/// [`crate::runner::eval_seed`]) stay below the fresh re-evaluation's (`10⁹ + …`).
pub const MAX_SEED: u64 = 99_999;
/// Gradient-update batch.
pub const MAX_BATCH: usize = 65_536;
/// Hidden layer width.
pub const MAX_WIDTH: i64 = 16_384;
/// Hidden layers.
pub const MAX_LAYERS: usize = 16;
/// D4PG's atoms.
pub const MAX_ATOMS: i64 = 10_000;
/// D4PG's actor threads.
pub const MAX_ACTORS: usize = 64;
/// The wave task's steps per episode.
pub const MAX_EPISODE_LENGTH: usize = 1_000_000;

impl Experiment {
    /// Reads and validates `path`.
    pub fn load(path: &Path) -> Result<Self, ConfigError> {
        let io = |source| ConfigError::Io { file: path.to_owned(), source };
        // A FIFO or a device would block the read, or never end it.
        if !std::fs::metadata(path).map_err(io)?.is_file() {
            return Err(io(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "not a regular file (a folder, a FIFO or a device): an experiment file is read whole",
            )));
        }
        let text = std::fs::read_to_string(path).map_err(io)?;
        Self::parse(path, &text)
    }

    /// Parses `text` as the contents of `path`.
    pub fn parse(path: &Path, text: &str) -> Result<Self, ConfigError> {
        let mut field_path = String::new();
        let parsed = serde_saphyr::with_deserializer_from_str(text, |de| {
            serde_path_to_error::deserialize::<_, ExperimentFile>(de).map_err(|e| {
                field_path = e.path().to_string();
                e.into_inner()
            })
        });
        let file = parsed.map_err(|e| {
            let (line, column) = e.location().map_or((0, 0), |l| (l.line(), l.column()));
            ConfigError::Invalid { file: path.to_owned(), line, column, path: tidy_path(&field_path), message: tidy_message(&e.to_string(), path) }
        })?;
        let exp = Self { path: path.to_owned(), file, text: text.to_owned() };
        exp.validate(text)?;
        Ok(exp)
    }

    fn invalid(&self, at: Option<&serde_saphyr::Location>, path: String, message: String) -> ConfigError {
        let (line, column) = at.map_or((0, 0), |l| (l.line(), l.column()));
        ConfigError::Invalid { file: self.path.clone(), line, column, path, message }
    }

    /// An error at the first line of `text` that is the key `key` (the
    /// file's own text, for values serde has no location for).
    fn invalid_at_key(&self, text: &str, key: &str, path: String, message: String) -> ConfigError {
        self.invalid_at_keys(text, &[key], path, message)
    }

    /// An error at the first mention of `group` at or after the line that
    /// names the table or figure `name` in `section` (block or flow style).
    fn invalid_at_reference(&self, text: &str, section: &str, name: &str, group: &str, path: String, message: String) -> ConfigError {
        let lines: Vec<&str> = text.lines().collect();
        let start = lines.iter().position(|l| l.trim_start().starts_with(&format!("{section}:"))).unwrap_or(0);
        let named = (start..lines.len()).find(|&i| lines[i].contains(&format!("name: {name}")));
        let found = named.and_then(|n| {
            (n..lines.len()).find_map(|i| {
                let at = lines[i]
                    .find(&format!(" {group}"))
                    .filter(|&c| lines[i][..c].trim_end().ends_with(':') || lines[i][..c].trim_end().ends_with(['[', ',']))?;
                Some((i as u64 + 1, at as u64 + 2))
            })
        });
        let (line, column) = found.unwrap_or((0, 0));
        ConfigError::Invalid { file: self.path.clone(), line, column, path, message }
    }

    /// An error at the line `name: <name>` of the first entry of `section`
    /// (`tables`, `figures`) with that name.
    fn invalid_at_named(&self, text: &str, section: &str, name: &str, path: String, message: String) -> ConfigError {
        self.invalid_at_named_nth(text, section, name, 1, path, message)
    }

    /// As [`Self::invalid_at_named`], at the `nth` entry with that name.
    fn invalid_at_named_nth(&self, text: &str, section: &str, name: &str, nth: usize, path: String, message: String) -> ConfigError {
        let lines: Vec<&str> = text.lines().collect();
        let start = lines.iter().position(|l| l.trim_start().starts_with(&format!("{section}:"))).unwrap_or(0);
        let quoted = [format!("name: {name}"), format!("name: \"{name}\""), format!("name: '{name}'")];
        let found = (start..lines.len())
            .filter_map(|i| {
                let at = quoted.iter().find_map(|q| {
                    lines[i].find(q.as_str()).filter(|&c| lines[i][c + q.len()..].starts_with([',', '}', ' ', '#']) || lines[i].len() == c + q.len())
                })?;
                Some((i as u64 + 1, at as u64 + 1))
            })
            .nth(nth.saturating_sub(1));
        let (line, column) = found.unwrap_or((0, 0));
        ConfigError::Invalid { file: self.path.clone(), line, column, path, message }
    }

    /// An error at the line of the last of `keys`, each looked up after the
    /// line of the one before (a section, then a key in it); where that
    /// chain is not in the file, at the first line of the last key.
    fn invalid_at_keys(&self, text: &str, keys: &[&str], path: String, message: String) -> ConfigError {
        let lines: Vec<&str> = text.lines().collect();
        let key_at = |from: usize, key: &str| {
            (from..lines.len()).find_map(|i| {
                let trimmed = lines[i].trim_start().trim_start_matches("- ");
                let name = trimmed.strip_prefix(key)?.trim_start_matches(['"', '\'']);
                name.starts_with(':').then(|| (i, (lines[i].len() - trimmed.len()) as u64 + 1))
            })
        };
        let chain = keys.iter().try_fold(None, |at: Option<(usize, u64)>, key| key_at(at.map_or(0, |(i, _)| i + 1), key).map(Some)).flatten();
        let found = chain.or_else(|| keys.last().and_then(|k| key_at(0, k)));
        let (line, column) = found.map_or((0, 0), |(i, c)| (i as u64 + 1, c));
        ConfigError::Invalid { file: self.path.clone(), line, column, path, message }
    }

    /// Range checks on one resolved run: every number a run would choke on,
    /// located at the first line of the field's key. `group` names where the
    /// settings came from (defaults, the group's settings, the profile).
    fn check_run(&self, spec: &RunSpec, profile: Option<&str>) -> Result<(), ConfigError> {
        let origin = match profile {
            Some(p) => format!("group `{}` under profile `{p}`", spec.group),
            None => format!("group `{}`", spec.group),
        };
        // Located at the first line of the key, looked up under the given sections in turn
        // (e.g. `grad_caps`, then `lambda_t`), or at the key's first line anywhere.
        let fail = |keys: &[&str], path: String, what: String| {
            Err(self.invalid_at_keys(&self.text, keys, path, format!("{what} (the value {origin} gets from defaults, its settings and the profile)")))
        };
        let alg = spec.algorithm.kind().name();
        if spec.task == envs::TaskId::CarRacing && !matches!(spec.algorithm, AlgorithmConfig::Sac(_)) {
            // Only SAC has a pixel encoder (agents::pixel_sac); the paper runs SAC alone on Gym.
            return fail(
                &["groups", &spec.group, "algorithms"],
                format!("groups.{}.algorithms", spec.group),
                format!("`car_racing` observes pixels, and only `sac` has a pixel encoder (not `{alg}`)"),
            );
        }
        for (key, v, min, max, why) in [
            ("steps", spec.steps, 1, MAX_STEPS, "100 times the paper's longest run"),
            ("eval_every", spec.eval_every, 1, u64::MAX, ""),
            (
                "eval_episodes",
                spec.eval_episodes as u64,
                1,
                MAX_EVAL_EPISODES as u64,
                "evaluation seeds are `seed·1000 + episode`: more would reuse the next seed's",
            ),
        ] {
            if v < min {
                return fail(&[key], key.into(), format!("`{key}` is {v}: it must be at least {min}"));
            }
            if v > max {
                return fail(&[key], key.into(), format!("`{key}` is {v}: at most {max} ({why})"));
            }
        }
        if spec.seed > MAX_SEED {
            return fail(
                &["seeds"],
                "seeds".into(),
                format!(
                    "seed {} is too large: at most {MAX_SEED} (evaluation seeds are `10⁶ + seed·1000 + episode`, below the fresh re-evaluation's `10⁹ + …`)",
                    spec.seed
                ),
            );
        }
        let batch = spec.algorithm.batch_size();
        if batch == 0 {
            return fail(&[alg, "batch_size"], format!("{alg}.batch_size"), "`batch_size` is 0".into());
        }
        if batch > MAX_BATCH {
            return fail(&[alg, "batch_size"], format!("{alg}.batch_size"), format!("`batch_size` is {batch}: at most {MAX_BATCH}"));
        }
        if spec.buffer_size < batch {
            return fail(&["buffer_size"], "buffer_size".into(), format!("`buffer_size` {} is smaller than the batch ({batch})", spec.buffer_size));
        }
        let bytes = replay_bytes(spec);
        if bytes > MAX_REPLAY_BYTES {
            return fail(
                &["buffer_size"],
                "buffer_size".into(),
                format!(
                    "`buffer_size` {} would take {:.0} GiB of memory on {} (at most {:.0} GiB)",
                    spec.buffer_size,
                    bytes / (1u64 << 30) as f64,
                    spec.task.name(),
                    MAX_REPLAY_BYTES / (1u64 << 30) as f64
                ),
            );
        }
        if let Some(w) = spec.algorithm.hidden().iter().find(|w| **w < 1 || **w > MAX_WIDTH) {
            return fail(&[alg, "hidden"], format!("{alg}.hidden"), format!("a hidden width of {w}: widths must be at least 1 and at most {MAX_WIDTH}"));
        }
        if spec.algorithm.hidden().len() > MAX_LAYERS {
            return fail(&[alg, "hidden"], format!("{alg}.hidden"), format!("{} hidden layers: at most {MAX_LAYERS}", spec.algorithm.hidden().len()));
        }
        let (lrs, gamma, tau): (Vec<(&str, f64)>, f64, Option<f64>) = match &spec.algorithm {
            AlgorithmConfig::Sac(c) => (vec![("actor_lr", c.actor_lr), ("critic_lr", c.critic_lr), ("alpha_lr", c.alpha_lr)], c.gamma, Some(c.tau)),
            AlgorithmConfig::Td3(c) => (vec![("actor_lr", c.actor_lr), ("critic_lr", c.critic_lr)], c.gamma, Some(c.tau)),
            AlgorithmConfig::Ddpg(c) => (vec![("actor_lr", c.actor_lr), ("critic_lr", c.critic_lr)], c.gamma, Some(c.tau)),
            AlgorithmConfig::D4pg(c) => (vec![("actor_lr", c.actor_lr), ("critic_lr", c.critic_lr)], c.gamma, None),
        };
        for (key, lr) in lrs {
            if !(lr.is_finite() && lr > 0.0) {
                return fail(&[alg, key], format!("{alg}.{key}"), format!("`{key}` is {lr}: a learning rate must be positive and finite"));
            }
        }
        if !(gamma > 0.0 && gamma <= 1.0) {
            return fail(&[alg, "gamma"], format!("{alg}.gamma"), format!("`gamma` is {gamma}: it must be in (0, 1]"));
        }
        if let Some(t) = tau.filter(|t| !(*t > 0.0 && *t <= 1.0)) {
            return fail(&[alg, "tau"], format!("{alg}.tau"), format!("`tau` is {t}: it must be in (0, 1]"));
        }
        if let Some(l) = spec.regulariser.lambda_t().filter(|l| !(l.is_finite() && *l >= 0.0)) {
            let group_axis = self.file.groups.get(&spec.group).is_some_and(|g| g.lambda_t.is_some());
            let keys = if group_axis { ["groups", spec.group.as_str(), "lambda_t"].to_vec() } else { [spec.regulariser.kind().name(), "lambda_t"].to_vec() };
            return fail(&keys, "lambda_t".into(), format!("λ_T is {l}: it must be finite and at least 0"));
        }
        if spec.record_episodes > spec.eval_episodes {
            return fail(
                &["record_episodes"],
                "record_episodes".into(),
                format!("`record_episodes` is {}: at most the {} evaluation episodes can be recorded", spec.record_episodes, spec.eval_episodes),
            );
        }
        // Algorithm-specific counts and ranges: (key, whether it holds, what it must be).
        let specific: Vec<(&str, bool, String)> = match &spec.algorithm {
            AlgorithmConfig::Td3(c) => vec![
                ("policy_delay", c.policy_delay >= 1, format!("`policy_delay` is {}: it must be at least 1", c.policy_delay)),
                (
                    "policy_noise",
                    c.policy_noise.is_finite() && c.policy_noise >= 0.0,
                    format!("`policy_noise` is {}: it must be finite and at least 0", c.policy_noise),
                ),
                ("noise_clip", c.noise_clip.is_finite() && c.noise_clip >= 0.0, format!("`noise_clip` is {}: it must be finite and at least 0", c.noise_clip)),
            ],
            AlgorithmConfig::D4pg(c) => vec![
                ("n_step", (1..=1000).contains(&c.n_step), format!("`n_step` is {}: it must be at least 1 and at most 1000", c.n_step)),
                (
                    "atoms",
                    (2..=MAX_ATOMS).contains(&c.atoms),
                    format!("`atoms` is {}: a categorical distribution needs at least 2 (and at most {MAX_ATOMS})", c.atoms),
                ),
                ("actors", c.actors <= MAX_ACTORS, format!("`actors` is {}: at most {MAX_ACTORS} actor threads", c.actors)),
                (
                    "v_max",
                    c.v_min.is_finite() && c.v_max.is_finite() && c.v_min < c.v_max,
                    format!("the support [{}, {}] must be finite with v_min < v_max", c.v_min, c.v_max),
                ),
                ("target_update_period", c.target_update_period >= 1, format!("`target_update_period` is {}: it must be at least 1", c.target_update_period)),
            ],
            _ => Vec::new(),
        };
        if let Some((key, _, what)) = specific.into_iter().find(|(_, ok, _)| !ok) {
            return fail(&[alg, key], format!("{alg}.{key}"), what);
        }
        let reg_specific: Vec<(&str, bool, String)> = match &spec.regulariser {
            RegulariserConfig::Caps(c) => vec![("sigma", c.sigma.is_finite() && c.sigma >= 0.0, format!("σ is {}: it must be finite and at least 0", c.sigma))],
            RegulariserConfig::GradCaps(c) => {
                vec![(
                    "epsilon",
                    c.epsilon.is_finite() && c.epsilon > 0.0,
                    format!("ε is {}: it must be positive and finite (it keeps the normalisation away from 0/0)", c.epsilon),
                )]
            }
            RegulariserConfig::Vanilla => Vec::new(),
        };
        if let Some((key, _, what)) = reg_specific.into_iter().find(|(_, ok, _)| !ok) {
            return fail(&[spec.regulariser.kind().name(), key], format!("{}.{key}", spec.regulariser.kind().name()), what);
        }
        if matches!(spec.task, TaskId::WaveSquare | TaskId::WaveCosine) {
            let w = &spec.task_params.wave;
            let wave: [(&str, bool, String); 4] = [
                ("amplitude", w.amplitude.is_finite() && w.amplitude > 0.0, format!("`amplitude` is {}: it must be positive and finite", w.amplitude)),
                ("period", w.period >= 2, format!("`period` is {}: a wave needs at least 2 steps per period", w.period)),
                (
                    "episode_length",
                    (1..=MAX_EPISODE_LENGTH).contains(&w.episode_length),
                    format!("`episode_length` is {}: it must be at least 1 and at most {MAX_EPISODE_LENGTH}", w.episode_length),
                ),
                (
                    "action_bound",
                    w.action_bound.is_finite() && w.action_bound > 0.0,
                    format!("`action_bound` is {}: it must be positive and finite", w.action_bound),
                ),
            ];
            if let Some((key, _, what)) = wave.into_iter().find(|(_, ok, _)| !ok) {
                return fail(&["wave", key], format!("tasks.wave.{key}"), what);
            }
        }
        if spec.task == TaskId::CarRacing {
            let c = &spec.task_params.car_racing;
            let car: [(&str, bool, String); 2] = [
                (
                    "action_repeat",
                    (1..=100).contains(&c.action_repeat),
                    format!("`action_repeat` is {}: it must be at least 1 and at most 100", c.action_repeat),
                ),
                ("frame_stack", (1..=16).contains(&c.frame_stack), format!("`frame_stack` is {}: it must be at least 1 and at most 16", c.frame_stack)),
            ];
            if let Some((key, _, what)) = car.into_iter().find(|(_, ok, _)| !ok) {
                return fail(&["car_racing", key], format!("tasks.car_racing.{key}"), what);
            }
        }
        if spec.id.len() > names::MAX_RUN_ID_LEN {
            return fail(
                &["groups", &spec.group],
                format!("groups.{}", spec.group),
                format!(
                    "the run id `{}…` has {} characters: its files' names would pass the 255 bytes a file name may have (at most {}; λ_T is written out in full)",
                    &spec.id[..40],
                    spec.id.len(),
                    names::MAX_RUN_ID_LEN
                ),
            );
        }
        if spec.device == DeviceKind::Cuda && !tch::Cuda::is_available() {
            return fail(&["device"], "device".into(), "`device: cuda`, but no CUDA device is usable here (the set-up fetches libtorch's CPU part)".into());
        }
        Ok(())
    }

    fn validate(&self, text: &str) -> Result<(), ConfigError> {
        for (name, g) in self.file.groups.iter() {
            let mut seen = std::collections::BTreeSet::new();
            if let Some(s) = g.seeds.iter().find(|s| !seen.insert(**s)) {
                return Err(self.invalid_at_keys(
                    text,
                    &["groups", name, "seeds"],
                    format!("groups.{name}.seeds"),
                    format!("seed {s} is listed twice: it would be trained twice into one file"),
                ));
            }
            if let Some(ls) = &g.lambda_t
                && let Some(l) = ls.iter().enumerate().find(|(i, l)| ls[..*i].iter().any(|m| m == *l)).map(|(_, l)| l)
            {
                return Err(self.invalid_at_keys(text, &["groups", name, "lambda_t"], format!("groups.{name}.lambda_t"), format!("λ_T {l} is listed twice")));
            }
        }
        // Names become folder and file names (`names`): plain names only, so
        // that no file is ever written outside the folder it belongs in.
        if let Err(why) = names::check(&self.file.experiment) {
            return Err(self.invalid_at_key(text, "experiment", "experiment".into(), format!("{why}: it names the results folder")));
        }
        for name in self.file.profiles.keys() {
            if let Err(why) = names::check(name) {
                return Err(self.invalid_at_keys(
                    text,
                    &["profiles", name],
                    format!("profiles.{name}"),
                    format!("{why}: it names its results and report folders"),
                ));
            }
        }
        for (section, named) in [
            ("tables", self.file.tables.iter().map(|t| t.name.as_str()).collect::<Vec<_>>()),
            ("figures", self.file.figures.iter().map(|f| f.name.as_str()).collect()),
        ] {
            for (i, name) in named.iter().enumerate() {
                if let Err(why) = names::check(name) {
                    return Err(self.invalid_at_named(text, section, name, format!("{section}[{i}].name"), format!("{why}: it names the report's files")));
                }
                if named[..i].contains(name) {
                    return Err(self.invalid_at_named_nth(
                        text,
                        section,
                        name,
                        2,
                        format!("{section}[{i}].name"),
                        format!("`{name}` names two {section}: the second would overwrite the first"),
                    ));
                }
            }
        }
        for (name, g) in self.file.groups.iter() {
            if let Err(why) = names::check(name) {
                return Err(self.invalid_at_key(text, name, format!("groups.{name}"), format!("{why}: it is part of every result file's name")));
            }
            // A repeated entry would give two runs one id (one result file).
            if let Some(t) = g.tasks.iter().enumerate().find(|(i, t)| g.tasks[..*i].iter().any(|u| u.value == t.value)).map(|(_, t)| t) {
                return Err(self.invalid(Some(&t.referenced), format!("groups.{name}.tasks"), format!("`{}` is listed twice", t.value)));
            }
            let twice = |names: Vec<&'static str>| names.iter().enumerate().find(|(i, n)| names[..*i].contains(n)).map(|(_, n)| *n);
            for (axis, repeated) in [
                ("algorithms", twice(g.algorithms.iter().map(|a| a.name()).collect())),
                ("regularisers", twice(g.regularisers.iter().map(|r| r.name()).collect())),
            ] {
                if let Some(n) = repeated {
                    return Err(self.invalid_at_keys(text, &["groups", name, axis], format!("groups.{name}.{axis}"), format!("`{n}` is listed twice")));
                }
            }
            for (axis, empty) in [
                ("tasks", g.tasks.is_empty()),
                ("algorithms", g.algorithms.is_empty()),
                ("regularisers", g.regularisers.is_empty()),
                ("seeds", g.seeds.is_empty()),
            ] {
                if empty {
                    return Err(self.invalid_at_key(
                        text,
                        name,
                        format!("groups.{name}.{axis}"),
                        format!("`{axis}` is empty: the group would expand to no runs"),
                    ));
                }
            }
        }
        for (name, p) in &self.file.profiles {
            if let Some(ls) = &p.lambda_t
                && let Some(l) = ls.iter().enumerate().find(|(i, l)| ls[..*i].iter().any(|m| m == *l)).map(|(_, l)| l)
            {
                return Err(self.invalid_at_keys(
                    text,
                    &["profiles", name, "lambda_t"],
                    format!("profiles.{name}.lambda_t"),
                    format!("λ_T {l} is listed twice"),
                ));
            }
        }
        let refs =
            self.file.tables.iter().flat_map(|t| std::iter::once(&t.group).chain(&t.more_groups).chain(&t.column_groups).map(move |g| ("tables", &t.name, g)));
        let refs = refs.chain(self.file.figures.iter().flat_map(|f| std::iter::once(&f.group).chain(&f.more_groups).map(move |g| ("figures", &f.name, g))));
        for (section, name, group) in refs {
            if self.file.groups.get(group).is_none() {
                return Err(self.invalid_at_reference(
                    text,
                    section,
                    name,
                    group,
                    format!("{section}.{name}.group"),
                    format!("no group named `{group}` (groups: {})", self.file.groups.keys().cloned().collect::<Vec<_>>().join(", ")),
                ));
            }
        }
        Ok(())
    }

    /// The runs of this experiment under `profile` (none: the full experiment).
    pub fn expand(&self, profile: Option<&str>) -> Result<Vec<RunSpec>, ConfigError> {
        let prof = match profile {
            None => Profile::default(),
            Some(p) => self.file.profiles.get(p).cloned().ok_or_else(|| {
                self.invalid_at_key(
                    &self.text,
                    "profiles",
                    "profiles".into(),
                    format!("no profile named `{p}` (profiles in this file: {})", self.file.profiles.keys().cloned().collect::<Vec<_>>().join(", ")),
                )
            })?,
        };
        if let Some(names) = &prof.groups {
            for n in names {
                if !self.file.groups.contains_key(&n.value) {
                    return Err(self.invalid(
                        Some(&n.referenced),
                        format!("profiles.{}.groups", profile.unwrap_or_default()),
                        format!("no group named `{}` (groups: {})", n.value, self.file.groups.keys().cloned().collect::<Vec<_>>().join(", ")),
                    ));
                }
            }
        }
        let mut runs = Vec::new();
        for (group_name, g) in self.file.groups.iter() {
            if prof.groups.as_ref().is_some_and(|names| !names.iter().any(|n| n.value == *group_name)) {
                continue;
            }
            if g.only_in.as_ref().is_some_and(|only| !profile.is_some_and(|p| only.iter().any(|o| o == p))) {
                continue;
            }
            // A group's settings refine the defaults, and a profile's refine both;
            // but a group that runs only in some profiles (`only_in`) is written for
            // them, so its settings come last.
            let mut settings = self.file.defaults.clone();
            let group_settings = |s: &mut RunSettings| {
                if let Some(o) = &g.settings {
                    o.apply(s);
                }
            };
            if g.only_in.is_some() {
                prof.overrides.apply(&mut settings);
                group_settings(&mut settings);
            } else {
                group_settings(&mut settings);
                prof.overrides.apply(&mut settings);
            }
            let seeds = prof.seeds.as_ref().unwrap_or(&g.seeds);
            if let Some(s) = seeds.iter().enumerate().find(|(i, s)| seeds[..*i].contains(s)).map(|(_, s)| s) {
                // The profile's own list if it has one, else the group's.
                let keys = if prof.seeds.is_some() { ["profiles", profile.unwrap_or_default(), "seeds"] } else { ["groups", group_name.as_str(), "seeds"] };
                return Err(self.invalid_at_keys(
                    &self.text,
                    &keys,
                    format!("profiles.{}.seeds", profile.unwrap_or_default()),
                    format!("seed {s} is listed twice"),
                ));
            }
            let lambdas: Vec<Option<f64>> = match &g.lambda_t {
                None => vec![None],
                Some(v) => prof.lambda_t.as_ref().unwrap_or(v).iter().map(|&l| Some(l)).collect(),
            };
            for task in g.tasks.iter().map(|t| t.value) {
                for alg in &g.algorithms {
                    for &reg in &g.regularisers {
                        let lambda_axis: &[Option<f64>] = if reg == RegulariserKind::Vanilla { &[None] } else { &lambdas };
                        for &lambda in lambda_axis {
                            for &seed in seeds {
                                let run = self.resolve(group_name, &settings, task, *alg, reg, lambda, seed);
                                self.check_run(&run, profile)?;
                                runs.push(run);
                            }
                        }
                    }
                }
            }
        }
        Ok(runs)
    }

    #[allow(clippy::too_many_arguments)]
    fn resolve(&self, group: &str, s: &RunSettings, task: TaskId, alg: AlgorithmKind, reg: RegulariserKind, lambda: Option<f64>, seed: u64) -> RunSpec {
        let regulariser = match reg {
            RegulariserKind::Vanilla => RegulariserConfig::Vanilla,
            RegulariserKind::Caps => RegulariserConfig::Caps(CapsConfig { lambda_t: lambda.unwrap_or(s.caps.lambda_t), ..s.caps.clone() }),
            RegulariserKind::GradCaps => {
                RegulariserConfig::GradCaps(GradCapsConfig { lambda_t: lambda.unwrap_or(s.grad_caps.lambda_t), ..s.grad_caps.clone() })
            }
        };
        let algorithm = match alg {
            AlgorithmKind::Sac => AlgorithmConfig::Sac(s.sac.clone()),
            AlgorithmKind::Td3 => AlgorithmConfig::Td3(s.td3.clone()),
            AlgorithmKind::Ddpg => AlgorithmConfig::Ddpg(s.ddpg.clone()),
            AlgorithmKind::D4pg => AlgorithmConfig::D4pg(s.d4pg.clone()),
        };
        let lambda_part = lambda.map(|l| format!("-lt{l}")).unwrap_or_default();
        let id = format!("{group}-{task}-{}-{}{lambda_part}-s{seed}", alg.name(), reg.name());
        RunSpec::new(self.file.experiment.clone(), group.to_owned(), id, task, algorithm, regulariser, seed, s)
    }
}

/// `Spanned` values add a `.value` step to the path; users never write it.
fn tidy_path(p: &str) -> String {
    let p = p.strip_suffix(".value").unwrap_or(p);
    if p.is_empty() || p == "." { "(top level)".into() } else { p.to_owned() }
}

/// serde-saphyr's message starts `error: line L column C: `, which the error
/// already says up front; its snippet names the input `<input>`: name the file.
fn tidy_message(message: &str, file: &Path) -> String {
    let (first, rest) = message.split_once('\n').unwrap_or((message, ""));
    let first = first.trim().strip_prefix("error: ").unwrap_or(first.trim());
    let first = match first.split_once(": ") {
        Some((pos, msg)) if pos.starts_with("line ") => msg,
        _ => first,
    };
    if rest.is_empty() { first.to_owned() } else { format!("{first}\n{}", rest.replace("<input>", &file.display().to_string())) }
}
