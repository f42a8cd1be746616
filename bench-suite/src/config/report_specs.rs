//! The tables and figures an experiment file asks the report for.
use serde::{Deserialize, Serialize};

use envs::TaskId;

use crate::agents::AlgorithmKind;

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
    /// rliable's interval estimates of the IQM, the mean and the optimality
    /// gap of the best returns × `normaliser`, per algorithm and regulariser
    /// and over every algorithm × task cell.
    AggregateIntervals,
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
    /// Only these algorithms (absent: every algorithm of the groups; a
    /// learning-curve figure per algorithm of a grid names one each).
    #[serde(default)]
    pub algorithms: Option<Vec<AlgorithmKind>>,
    /// Scores are multiplied by this before a performance profile or an
    /// aggregate (DMControl: 0.001, so that 1 is the best possible episode).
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
    /// Only these algorithms' rows (absent: every algorithm of the groups): a
    /// table of one algorithm's rows of a grid, from the grid's own runs.
    #[serde(default)]
    pub algorithms: Option<Vec<AlgorithmKind>>,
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
    /// Also a leaderboard of the table's rows (a `score` table with an
    /// `aggregate_normaliser`): per method the reward's IQM over the tasks,
    /// its probabilities of improvement over Vanilla in reward, fluctuation
    /// and Sm, and its cost per update relative to Vanilla's.
    #[serde(default)]
    pub leaderboard: bool,
}

fn one() -> f64 {
    1.0
}
fn two() -> usize {
    2
}
