//! Reports: tables (LaTeX and Markdown) and figures from saved result files,
//! beside the paper's own numbers (`reports/paper/*.yaml`).
//!
//! Raw data first: everything here reads result files only, so reports can
//! be remade at any time without rerunning anything.
pub mod aggregate;
pub mod bolding;
pub mod claims;
pub mod figures;
pub mod inputs;
pub mod references;
pub mod stats;
pub mod table;

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use anyhow::Context;
use serde::Deserialize;

use crate::config::{Experiment, Group, Metric, TableSpec};
use crate::regularisers::RegulariserKind;
use crate::results::{self, RunResult};
use aggregate::{Aggregate, Key, Samples, Stat};
use table::{Cell, ColumnGroup, Table};

/// One number the paper reports.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperValue {
    /// The suite table it belongs to (a `tables[].name` of the experiment).
    pub table: String,
    /// Task name.
    pub task: String,
    /// Algorithm name.
    pub algorithm: String,
    /// Regulariser name.
    pub regulariser: String,
    /// Mean.
    pub mean: f64,
    /// Standard deviation (absent where the paper gives none).
    #[serde(default)]
    pub std: Option<f64>,
    /// Whether the paper prints the cell in bold (its "best" mark).
    #[serde(default)]
    pub bold: bool,
}

/// A file of the paper's numbers.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperFile {
    /// Where in the paper the numbers are.
    pub source: String,
    /// The numbers as the paper prints them (already in the table's units,
    /// e.g. fluctuation in 10^-2: `scale` is not applied to them).
    pub values: Vec<PaperValue>,
}

/// The claims audit's file in the paper folder ([`claims`]).
pub const CLAIMS_FILE: &str = "claims.yaml";

/// Short names of regularisers (YAML name to the paper's label).
pub fn short_label(reg: &str) -> &str {
    match reg {
        "vanilla" => "Vanilla",
        "caps" => "CAPS",
        "grad_caps" => "Grad-CAPS",
        other => other,
    }
}

/// Reads every `*.yaml` under `dir` but the claims as a [`PaperFile`].
pub fn load_paper(dir: &Path) -> anyhow::Result<Vec<PaperFile>> {
    Ok(read_yaml_files(dir, Some(CLAIMS_FILE))?.into_iter().map(|(_, f)| f).collect())
}

/// Every `*.yaml` file under `dir` but `skip`, in name order, parsed as `T`
/// with its path; none if `dir` does not exist. Errors name the file (and
/// serde-saphyr's line, column and field).
pub(crate) fn read_yaml_files<T: serde::de::DeserializeOwned>(dir: &Path, skip: Option<&str>) -> anyhow::Result<Vec<(PathBuf, T)>> {
    if !dir.exists() {
        return Ok(Vec::new());
    }
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("reading {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "yaml") && p.file_name().is_none_or(|n| Some(n) != skip.map(std::ffi::OsStr::new)))
        .collect();
    paths.sort();
    paths
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(&p).with_context(|| format!("reading {}", p.display()))?;
            let f = serde_saphyr::from_str(&text).map_err(|e| anyhow::anyhow!("{}: {e}", p.display()))?;
            Ok((p, f))
        })
        .collect()
}

/// Where a report reads from and writes to.
pub struct ReportPaths {
    /// Result files (searched recursively).
    pub results: PathBuf,
    /// Experiment files (`*.yaml`).
    pub experiments: PathBuf,
    /// The paper's numbers.
    pub paper: PathBuf,
    /// Published reference scores ([`references`]).
    pub references: PathBuf,
    /// Output: `tables/`, `figures/` and `README.md` go here.
    pub out: PathBuf,
}

/// What a report wrote.
#[derive(Debug, Default)]
pub struct ReportSummary {
    /// Files written.
    pub written: Vec<PathBuf>,
    /// Result files read.
    pub runs: usize,
}

/// Human names of tasks as the paper's tables print them.
pub fn task_label(task: &str) -> String {
    match task {
        "wave_square" => "Square Wave".into(),
        "wave_cosine" => "Cosine Wave".into(),
        "reacher_easy" => "Reacher".into(),
        "cartpole_swingup" => "Cartpole".into(),
        "walker_run" => "Walker".into(),
        "ball_in_cup_catch" => "Ball-In-Cup".into(),
        "half_cheetah" => "Half-Cheetah".into(),
        "humanoid" => "Humanoid".into(),
        "car_racing" => "Car Racing".into(),
        other => other.to_owned(),
    }
}

fn format_stat(mean: f64, std: Option<f64>, scale: f64, decimals: usize) -> String {
    let d = decimals;
    match std {
        Some(s) => format!("{:.d$} ± {:.d$}", mean * scale, s * scale),
        None => format!("{:.d$}", mean * scale),
    }
}

fn metric_of(a: &Aggregate, m: Metric) -> Stat {
    match m {
        Metric::Score => a.score,
        Metric::Fluctuation => a.fluctuation,
        Metric::Smoothness => a.smoothness,
        Metric::ScoreOnFreshSeeds => a.score_on_fresh_seeds,
        Metric::FinalScore => a.final_score,
    }
}

pub(crate) fn values_of(s: &Samples, m: Metric) -> &[f64] {
    match m {
        Metric::Score => &s.score,
        Metric::Fluctuation => &s.fluctuation,
        Metric::Smoothness => &s.smoothness,
        Metric::ScoreOnFreshSeeds => &s.score_on_fresh_seeds,
        Metric::FinalScore => &s.final_score,
    }
}

/// The runs' data the tables are made of.
pub struct TableData<'a> {
    /// Mean ± std per key (polars).
    pub aggregates: &'a HashMap<Key, Aggregate>,
    /// Per-seed values per key (for intervals and ranks).
    pub samples: &'a HashMap<Key, Samples>,
    /// The runs (for the task constants of reference policies).
    pub runs: &'a [&'a RunResult],
    /// The runs that failed (their cells say how many).
    pub failures: &'a [results::FailureRecord],
}

impl TableData<'_> {
    /// How many runs of one cell failed.
    fn failed(&self, experiment: &str, group: &str, task: &str, alg: &str, reg: &str) -> usize {
        self.failures
            .iter()
            .filter(|f| {
                let s = &f.spec;
                s.experiment == experiment
                    && s.group == group
                    && s.task.name() == task
                    && s.algorithm.kind().name() == alg
                    && s.regulariser.kind().name() == reg
            })
            .count()
    }
}

/// `cell` with its failed runs noted: `failed (k)` where no run of it completed.
fn with_failures(mut cell: Cell, failed: usize) -> Cell {
    if failed > 0 {
        cell.text = if cell.text == "–" { format!("failed ({failed})") } else { format!("{} ({failed} failed)", cell.text) };
    }
    cell
}

/// One cell of ours: `mean ± std [low, high]` (the 95 % bootstrap interval of the mean).
fn our_text(stat: Stat, values: &[f64], spec: &TableSpec) -> String {
    let e = stats::mean_estimate(values);
    let d = spec.decimals;
    format!("{} [{:.d$}, {:.d$}]", format_stat(stat.mean, Some(stat.std), spec.scale, d), e.low * spec.scale, e.high * spec.scale)
}

/// Ours minus the paper's mean, `Δ [low, high]`: our mean's 95 % bootstrap
/// interval shifted by the paper's mean (the paper's own spread is not in
/// it: it prints a standard deviation of unknown seeds). An interval that
/// excludes 0 says that our mean is not the paper's.
fn difference_text(stat: Stat, values: &[f64], paper_mean: f64, spec: &TableSpec) -> String {
    let e = stats::mean_estimate(values);
    let d = spec.decimals;
    let shift = |x: f64| x * spec.scale - paper_mean;
    format!("{:+.d$} [{:+.d$}, {:+.d$}]", shift(stat.mean), shift(e.low), shift(e.high))
}

/// Cells of one column, bold and tie marks from [`stats::rank_column`].
fn ranked_cells(column: &[Option<(Stat, &[f64])>], spec: &TableSpec) -> Vec<Cell> {
    let values: Vec<Option<&[f64]>> = column.iter().map(|c| c.map(|(_, v)| v)).collect();
    let ranks = stats::rank_column(&values, spec.higher_is_better);
    column
        .iter()
        .zip(ranks)
        .map(|(c, r)| match c {
            Some((stat, v)) => Cell { text: our_text(*stat, v, spec), bold: r == stats::Rank::Best, tied: r == stats::Rank::Tied },
            None => Cell::plain("–"),
        })
        .collect()
}

/// Builds an ablation table: a section per regulariser, a row per λ_T, a
/// column per task (ours only: the paper gives the ablation as a figure).
/// Marks rank the λ_T values within each regulariser.
pub fn build_lambda_table(exp: &Experiment, spec: &TableSpec, group: &Group, data: &TableData<'_>) -> Table {
    let name = &exp.file.experiment;
    let mut sections = Vec::new();
    for alg in &group.algorithms {
        for reg in group.regularisers.iter().filter(|r| **r != crate::regularisers::RegulariserKind::Vanilla) {
            let mine: Vec<(&Key, &Aggregate)> = data
                .aggregates
                .iter()
                .filter(|(k, _)| k.experiment == *name && k.group == spec.group && k.algorithm == alg.name() && k.regulariser == reg.name())
                .collect();
            let mut lambdas: Vec<f64> = mine.iter().filter_map(|(k, _)| k.lambda_t.parse().ok()).collect();
            lambdas.sort_by(f64::total_cmp);
            lambdas.dedup();
            let cell = |task: &str, l: f64| {
                mine.iter()
                    .find(|(k, _)| k.task == task && k.lambda_t.parse::<f64>().ok() == Some(l))
                    .and_then(|(k, a)| data.samples.get(*k).map(|s| (metric_of(a, spec.metric), values_of(s, spec.metric))))
            };
            let columns: Vec<Vec<Cell>> =
                group.tasks.iter().map(|t| ranked_cells(&lambdas.iter().map(|&l| cell(t.value.name(), l)).collect::<Vec<_>>(), spec)).collect();
            let rows = lambdas
                .iter()
                .enumerate()
                .map(|(i, &l)| (format!("{} λ_T = {l}", reg.paper_label()), columns.iter().map(|c| c[i].clone()).collect()))
                .collect::<Vec<_>>();
            if !rows.is_empty() {
                sections.push(rows);
            }
        }
    }
    let arrow = if spec.higher_is_better { "↑" } else { "↓" };
    Table {
        caption: spec.caption.clone(),
        label: format!("tab:{}", spec.name),
        row_header: "Method".into(),
        groups: group.tasks.iter().map(|t| ColumnGroup { title: format!("{} {arrow}", task_label(t.value.name())), columns: vec!["ours".into()] }).collect(),
        sections,
    }
}

/// The groups a table lists: its `group`, then `more_groups`.
fn table_groups<'a>(exp: &'a Experiment, spec: &'a TableSpec) -> Vec<(&'a str, &'a Group)> {
    std::iter::once(&spec.group).chain(&spec.more_groups).filter_map(|g| exp.file.groups.get(g).map(|grp| (g.as_str(), grp))).collect()
}

/// A table's task columns: `group`'s tasks, then each task of its
/// `column_groups` not already there, with the groups its cells may come from
/// (`None`: the row section's own group).
fn table_columns<'a>(exp: &'a Experiment, spec: &'a TableSpec) -> Vec<(envs::TaskId, Option<Vec<&'a str>>)> {
    let mut columns: Vec<(envs::TaskId, Option<Vec<&'a str>>)> = match exp.file.groups.get(&spec.group) {
        Some(g) => g.tasks.iter().map(|t| (t.value, None)).collect(),
        None => Vec::new(),
    };
    for name in &spec.column_groups {
        let Some(g) = exp.file.groups.get(name) else { continue };
        for t in &g.tasks {
            match columns.iter_mut().find(|(task, _)| *task == t.value) {
                Some((_, Some(sources))) => sources.push(name.as_str()),
                Some((_, None)) => {}
                None => columns.push((t.value, Some(vec![name.as_str()]))),
            }
        }
    }
    columns
}

/// The reference policies' rows of a wave-tracking table: each policy's
/// return (mean over every phase offset, so exact) and fluctuation, for the
/// task constants of the group's runs.
fn reference_rows(group_name: &str, group: &Group, spec: &TableSpec, data: &TableData<'_>, paper_columns: bool) -> Vec<(String, Vec<Cell>)> {
    let wave_tasks: Vec<envs::TaskId> =
        group.tasks.iter().map(|t| t.value).filter(|t| matches!(t, envs::TaskId::WaveSquare | envs::TaskId::WaveCosine)).collect();
    if wave_tasks.len() != group.tasks.len() || matches!(spec.metric, Metric::Smoothness) {
        return Vec::new();
    }
    let Some(params) = data.runs.iter().find(|r| r.spec.group == group_name).map(|r| r.spec.task_params.wave.clone()) else { return Vec::new() };
    envs::ReferencePolicy::ALL
        .iter()
        .map(|&policy| {
            let mut cells = Vec::new();
            for task in &wave_tasks {
                let shape = if *task == envs::TaskId::WaveSquare { envs::WaveShape::Square } else { envs::WaveShape::Cosine };
                let episodes = envs::WaveTracking::new(shape, params.clone()).reference_episodes(policy);
                let value = match spec.metric {
                    Metric::Fluctuation => {
                        crate::metrics::action_fluctuation(&episodes.iter().map(|e| e.0.iter().map(|a| vec![*a]).collect()).collect::<Vec<_>>())
                    }
                    _ => crate::metrics::mean(&episodes.iter().map(|e| e.1).collect::<Vec<_>>()),
                };
                cells.push(Cell::plain(format_stat(value, None, spec.scale, spec.decimals)));
                if paper_columns {
                    cells.extend([Cell::plain("–"), Cell::plain("–")]);
                }
            }
            (format!("{} (reference)", policy.label()), cells)
        })
        .collect()
}

/// Builds one table of the paper's layout, ours beside the paper's numbers.
/// Ours are marked by their intervals (bold: told apart from the runner-up;
/// `=`: not told apart from the best); the paper's are printed as they are.
pub fn build_table(exp: &Experiment, spec: &TableSpec, data: &TableData<'_>, paper: &[&PaperValue]) -> Table {
    let name = &exp.file.experiment;
    let groups = table_groups(exp, spec);
    let first = groups[0].1;
    let find = |group: &str, task: &str, alg: &str, reg: &str| {
        data.aggregates
            .iter()
            .find(|(k, _)| k.experiment == *name && k.group == group && k.task == task && k.algorithm == alg && k.regulariser == reg)
            .and_then(|(k, a)| data.samples.get(k).map(|s| (metric_of(a, spec.metric), values_of(s, spec.metric))))
    };
    let paper_table = spec.paper_table.as_deref().unwrap_or(&spec.name);
    let find_paper =
        |task: &str, alg: &str, reg: &str| paper.iter().find(|p| p.table == paper_table && p.task == task && p.algorithm == alg && p.regulariser == reg);
    let single_alg = groups.iter().all(|(_, g)| g.algorithms.len() == 1 && g.algorithms == first.algorithms);
    let several_groups = groups.len() > 1;
    let task_columns = table_columns(exp, spec);
    // A column group's task has cells in the first row section only.
    let find_in = |group: &str, column: &(envs::TaskId, Option<Vec<&str>>), alg: &str, reg: &str| match &column.1 {
        None => find(group, column.0.name(), alg, reg),
        Some(sources) if group == spec.group => sources.iter().find_map(|g| find(g, column.0.name(), alg, reg)),
        Some(_) => None,
    };
    let mut sections = Vec::new();
    for (group_name, group) in &groups {
        let paper_columns = !several_groups;
        for alg in &group.algorithms {
            let columns: Vec<Vec<Cell>> = task_columns
                .iter()
                .map(|c| ranked_cells(&group.regularisers.iter().map(|r| find_in(group_name, c, alg.name(), r.name())).collect::<Vec<_>>(), spec))
                .collect();
            let mut rows = Vec::new();
            for (i, reg) in group.regularisers.iter().enumerate() {
                let mut label = if single_alg { reg.paper_label().to_owned() } else { format!("{} - {}", alg.paper_label(), reg.paper_label()) };
                if several_groups {
                    label = format!("{}: {label}", group.label.as_deref().unwrap_or(group_name));
                }
                let mut cells = Vec::new();
                for (j, column) in task_columns.iter().enumerate() {
                    let t = &column.0;
                    cells.push(with_failures(columns[j][i].clone(), data.failed(name, group_name, t.name(), alg.name(), reg.name())));
                    if paper_columns {
                        let p = find_paper(t.name(), alg.name(), reg.name());
                        cells.push(p.map_or(Cell::plain("–"), |p| Cell::plain(format_stat(p.mean, p.std, 1.0, spec.decimals))));
                        let ours = find_in(group_name, column, alg.name(), reg.name());
                        cells.push(match (ours, p) {
                            (Some((stat, values)), Some(p)) => Cell::plain(difference_text(stat, values, p.mean, spec)),
                            _ => Cell::plain("–"),
                        });
                    }
                }
                rows.push((label, cells));
            }
            sections.push(rows);
        }
        let refs = reference_rows(group_name, group, spec, data, paper_columns);
        if !refs.is_empty() {
            let refs = if several_groups {
                refs.into_iter().map(|(l, c)| (format!("{}: {l}", group.label.as_deref().unwrap_or(group_name)), c)).collect()
            } else {
                refs
            };
            sections.push(refs);
        }
    }
    let arrow = if spec.higher_is_better { "↑" } else { "↓" };
    let sub_columns: Vec<String> = if several_groups { vec!["ours".into()] } else { vec!["ours".into(), "paper".into(), "ours − paper".into()] };
    Table {
        caption: spec.caption.clone(),
        label: format!("tab:{}", spec.name),
        row_header: if single_alg { "Method".into() } else { "Algorithm".into() },
        groups: task_columns.iter().map(|(t, _)| ColumnGroup { title: format!("{} {arrow}", task_label(t.name())), columns: sub_columns.clone() }).collect(),
        sections,
    }
}

/// The regulariser pairs whose probability of improvement a table reports.
const IMPROVEMENT_PAIRS: [(RegulariserKind, RegulariserKind); 3] = [
    (RegulariserKind::GradCaps, RegulariserKind::Caps),
    (RegulariserKind::GradCaps, RegulariserKind::Vanilla),
    (RegulariserKind::Caps, RegulariserKind::Vanilla),
];

/// rliable's probability of improvement for the table's metric, per task and
/// over all the table's tasks, with 95 % stratified-bootstrap intervals.
/// "Better" follows the metric: higher reward, lower fluctuation. Bold where
/// the interval excludes ½. `None` when the table has fewer than two
/// regularisers.
pub fn build_improvement_table(exp: &Experiment, spec: &TableSpec, data: &TableData<'_>) -> Option<Table> {
    let name = &exp.file.experiment;
    let groups = table_groups(exp, spec);
    let task_columns = table_columns(exp, spec);
    let tasks: Vec<&str> = task_columns.iter().map(|(t, _)| t.name()).collect();
    let sign = if spec.higher_is_better { 1.0 } else { -1.0 };
    let values_in = |group: &str, task: &str, alg: &str, reg: RegulariserKind| -> Option<Vec<f64>> {
        data.samples
            .iter()
            .find(|(k, _)| k.experiment == *name && k.group == group && k.task == task && k.algorithm == alg && k.regulariser == reg.name())
            .map(|(_, s)| values_of(s, spec.metric).iter().map(|v| sign * v).collect())
    };
    // A column group's task has values in the first row section only (as in `build_table`).
    let values = |group: &str, task: &str, alg: &str, reg: RegulariserKind| -> Option<Vec<f64>> {
        match task_columns.iter().find(|(t, _)| t.name() == task).and_then(|c| c.1.as_ref()) {
            None => values_in(group, task, alg, reg),
            Some(sources) if group == spec.group => sources.iter().find_map(|g| values_in(g, task, alg, reg)),
            Some(_) => None,
        }
    };
    // With a single seed on either side the interval is a point: never bold.
    let cell = |e: stats::Estimate, seeds: usize| Cell {
        text: format!("{:.2} [{:.2}, {:.2}]", e.point, e.low, e.high),
        bold: seeds >= stats::MIN_SEEDS_TO_SEPARATE && (e.low > 0.5 || e.high < 0.5),
        tied: false,
    };
    let mut sections = Vec::new();
    for (group_name, group) in &groups {
        for alg in &group.algorithms {
            let mut rows = Vec::new();
            for (x, y) in IMPROVEMENT_PAIRS {
                if !group.regularisers.contains(&x) || !group.regularisers.contains(&y) {
                    continue;
                }
                let per_task: Vec<Option<(Vec<f64>, Vec<f64>)>> =
                    tasks.iter().map(|t| Some((values(group_name, t, alg.name(), x)?, values(group_name, t, alg.name(), y)?))).collect();
                let mut cells: Vec<Cell> = per_task
                    .iter()
                    .map(|p| match p {
                        Some((xs, ys)) => cell(
                            stats::paired_estimate(std::slice::from_ref(xs), std::slice::from_ref(ys), stats::probability_of_improvement),
                            xs.len().min(ys.len()),
                        ),
                        None => Cell::plain("–"),
                    })
                    .collect();
                let all: Vec<(Vec<f64>, Vec<f64>)> = per_task.into_iter().flatten().collect();
                cells.push(if all.len() == tasks.len() && tasks.len() > 1 {
                    let seeds = all.iter().map(|(x, y)| x.len().min(y.len())).min().unwrap_or(0);
                    let (xs, ys): (Vec<Vec<f64>>, Vec<Vec<f64>>) = all.into_iter().unzip();
                    cell(stats::paired_estimate(&xs, &ys, stats::probability_of_improvement), seeds)
                } else {
                    Cell::plain("–")
                });
                let mut label = format!("P({} better than {})", x.paper_label(), y.paper_label());
                if group.algorithms.len() > 1 {
                    label = format!("{}: {label}", alg.paper_label());
                }
                if groups.len() > 1 {
                    label = format!("{}: {label}", group.label.as_deref().unwrap_or(group_name));
                }
                rows.push((label, cells));
            }
            if !rows.is_empty() {
                sections.push(rows);
            }
        }
    }
    if sections.is_empty() {
        return None;
    }
    let mut columns: Vec<ColumnGroup> = tasks.iter().map(|t| ColumnGroup { title: task_label(t), columns: vec!["P".into()] }).collect();
    columns.push(ColumnGroup { title: "all tasks".into(), columns: vec!["P".into()] });
    let better = if spec.higher_is_better { "higher" } else { "lower" };
    Some(Table {
        caption: format!("Probability of improvement, {} ({better} is better), with 95 % stratified-bootstrap intervals", metric_name(spec.metric)),
        label: format!("tab:{}_improvement", spec.name),
        row_header: "Comparison".into(),
        groups: columns,
        sections,
    })
}

/// rliable's aggregates across the table's tasks, per algorithm and
/// regulariser of its first group: IQM and mean of the normalised values
/// (`aggregate_normaliser`), with 95 % stratified-bootstrap intervals. Only
/// rows with runs on every task.
pub fn build_aggregate_table(exp: &Experiment, spec: &TableSpec, data: &TableData<'_>) -> Option<Table> {
    let scale = spec.aggregate_normaliser?;
    let name = &exp.file.experiment;
    let (group_name, group) = table_groups(exp, spec)[0];
    let tasks: Vec<&str> = group.tasks.iter().map(|t| t.value.name()).collect();
    let mut rows = Vec::new();
    for alg in &group.algorithms {
        for reg in &group.regularisers {
            let scores: Option<Vec<Vec<f64>>> = tasks
                .iter()
                .map(|t| {
                    data.samples
                        .iter()
                        .find(|(k, _)| {
                            k.experiment == *name && k.group == group_name && k.task == *t && k.algorithm == alg.name() && k.regulariser == reg.name()
                        })
                        .map(|(_, s)| values_of(s, spec.metric).iter().map(|v| v * scale).collect())
                })
                .collect();
            let Some(scores) = scores else { continue };
            let cell = |e: stats::Estimate| Cell::plain(format!("{:.3} [{:.3}, {:.3}]", e.point, e.low, e.high));
            let label = if group.algorithms.len() > 1 { format!("{} - {}", alg.paper_label(), reg.paper_label()) } else { reg.paper_label().to_owned() };
            rows.push((label, vec![cell(stats::estimate(&scores, stats::aggregate_iqm)), cell(stats::estimate(&scores, stats::aggregate_mean))]));
        }
    }
    if rows.is_empty() {
        return None;
    }
    Some(Table {
        caption: format!(
            "{}: aggregates over {} tasks of the values × {scale} (rliable: IQM and mean, 95 % stratified-bootstrap intervals)",
            metric_name(spec.metric),
            tasks.len()
        ),
        label: format!("tab:{}_aggregate", spec.name),
        row_header: "Method".into(),
        groups: vec![ColumnGroup { title: "IQM".into(), columns: vec!["ours".into()] }, ColumnGroup { title: "mean".into(), columns: vec!["ours".into()] }],
        sections: vec![rows],
    })
}

fn metric_name(m: Metric) -> &'static str {
    match m {
        Metric::Score => "average reward",
        Metric::Fluctuation => "action fluctuation",
        Metric::Smoothness => "smoothness Sm",
        Metric::ScoreOnFreshSeeds => "the best policy's reward on fresh episodes",
        Metric::FinalScore => "final reward",
    }
}

/// Loads every experiment file in `dir`, in name order.
pub fn load_experiments(dir: &Path) -> anyhow::Result<Vec<Experiment>> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("reading experiments folder {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "yaml" || e == "yml"))
        .collect();
    paths.sort();
    paths.iter().map(|p| Experiment::load(p).map_err(anyhow::Error::from)).collect()
}

/// Writes tables, figures and `README.md` under `paths.out`.
pub fn make_report(paths: &ReportPaths) -> anyhow::Result<ReportSummary> {
    let located = results::load_all_located(&paths.results).with_context(|| "no results to report on: run `bench-suite run` first")?;
    anyhow::ensure!(!located.is_empty(), "no result files under {}: nothing to report (run `bench-suite run` first)", paths.results.display());
    inputs::check_cells(&located)?;
    let experiments = load_experiments(&paths.experiments)?;
    inputs::check_experiment_names(&experiments)?;
    for warning in inputs::stale_results(&located, &experiments) {
        tracing::warn!("{warning}");
    }
    let runs: Vec<RunResult> = located.into_iter().map(|(_, r)| r).collect();
    let paper_files = load_paper(&paths.paper)?;
    let paper: Vec<&PaperValue> = paper_files.iter().flat_map(|f| &f.values).collect();
    let reference_files = references::load(&paths.references)?;
    let published = references::all(&reference_files);
    let aggs = aggregate::aggregate(&runs)?;
    let samples = aggregate::samples(&runs);
    let all_runs: Vec<&RunResult> = runs.iter().collect();
    let failures = results::load_failures(&paths.results);
    let data = TableData { aggregates: &aggs, samples: &samples, runs: &all_runs, failures: &failures };
    let mut summary = ReportSummary { runs: runs.len(), ..Default::default() };

    let tables_dir = paths.out.join("tables");
    let figures_dir = paths.out.join("figures");
    std::fs::create_dir_all(&tables_dir)?;
    std::fs::create_dir_all(&figures_dir)?;
    figures::register_font()?;

    let mut md = String::from(
        "# Reproduced results\n\nGenerated by `bench-suite report` from the result files; do not edit by hand.\n\
         Each cell of ours is mean ± standard deviation over seeds (population std) and, in brackets, the 95 % \
         bootstrap interval of the mean; *paper* are the numbers printed in the Grad-CAPS paper; *ours − paper* is the \
         difference of the means with our interval shifted by the paper's mean (the paper's spread is not in it), so \
         an interval that excludes 0 says our mean is not the paper's. \
         **Bold**: the best mean of its column, told apart from the runner-up (both have 3 seeds or more, and the 95 % \
         bootstrap interval of their difference excludes 0); ⁼: not told apart from the best. Rows marked *(reference)* are policies \
         computed from the task itself. Probability-of-improvement tables follow rliable (Mann–Whitney \
         form, stratified bootstrap, 2,000 replicates); bold where the interval excludes ½ (3 seeds or more).\n\n",
    );
    let claims = claims::load(&paths.paper.join(CLAIMS_FILE))?;
    let specs: Vec<(&Experiment, &TableSpec)> = experiments.iter().flat_map(|e| e.file.tables.iter().map(move |t| (e, t))).collect();
    if !claims.is_empty() {
        md += &claims::audit_markdown(&claims, &specs, &paper, &samples);
    }
    if paper.iter().any(|v| v.bold) {
        let ranking = |table: &str| specs.iter().find(|(_, s)| s.name == table).map(|(_, s)| (s.higher_is_better, s.metric));
        let found = bolding::check(&paper, &ranking);
        md += &bolding::markdown(&found, &|r| short_label(r).to_owned(), &task_label);
    }
    let mut doc = Document::default();
    let mut by_exp: BTreeMap<&str, Vec<&RunResult>> = BTreeMap::new();
    for r in &runs {
        by_exp.entry(r.spec.experiment.as_str()).or_default().push(r);
    }
    for exp in &experiments {
        let Some(exp_runs) = by_exp.get(exp.file.experiment.as_str()) else { continue };
        md += &format!("## {}\n\n{}\n\n", exp.file.experiment, exp.file.description.trim());
        doc.section(&exp.file.experiment, exp.file.description.trim());
        md += &settings_summary(exp_runs);
        for spec in &exp.file.tables {
            let group = exp.file.groups.get(&spec.group).expect("validated");
            if !exp_runs.iter().any(|r| r.spec.group == spec.group) {
                continue;
            }
            let t = if spec.by_lambda_t { build_lambda_table(exp, spec, group, &data) } else { build_table(exp, spec, &data, &paper) };
            doc.table(&tables_dir, &spec.name, &t, &mut md, &mut summary.written)?;
            if let Some(t) = build_aggregate_table(exp, spec, &data) {
                doc.table(&tables_dir, &format!("{}_aggregate", spec.name), &t, &mut md, &mut summary.written)?;
            }
            if let Some(t) = (!spec.by_lambda_t).then(|| build_improvement_table(exp, spec, &data)).flatten() {
                doc.table(&tables_dir, &format!("{}_improvement", spec.name), &t, &mut md, &mut summary.written)?;
            }
        }
        for fig in &exp.file.figures {
            let group_runs: Vec<&RunResult> = exp_runs
                .iter()
                .copied()
                .filter(|r| r.spec.group == fig.group || fig.more_groups.contains(&r.spec.group))
                .filter(|r| fig.tasks.as_ref().is_none_or(|t| t.contains(&r.spec.task)))
                .collect();
            if group_runs.is_empty() {
                continue;
            }
            let written = figures::draw(fig, &group_runs, &published, &figures_dir)?;
            for w in &written {
                summary.written.push(w.clone());
            }
            md += &format!("![{0}](figures/{0}.png)\n\n`figures/{0}.png`, `figures/{0}.svg`\n\n", fig.name);
            doc.figure(&fig.name, &format!("{} of group {}", figure_title(fig.kind), fig.group));
        }
    }
    if !published.is_empty() {
        let comparisons = references::compare(&published, &all_runs);
        let title = "Against published references";
        md += &format!("## {title}\n\n");
        doc.section(title, "Our Vanilla runs beside other papers' numbers for the same algorithm and task (reports/reference/).");
        doc.table(&tables_dir, "published_references", &references::table(&comparisons), &mut md, &mut summary.written)?;
        md += &references::markdown(&reference_files, &comparisons);
    }
    if !failures.is_empty() {
        md +=
            "## Failed runs\n\nRuns that stopped without a result (their cells say how many); `bench-suite run` retries them.\n\n| run | reason |\n|---|---|\n";
        for f in &failures {
            md += &format!("| {}/{} | {} |\n", f.spec.experiment, f.spec.id, f.reason.lines().next().unwrap_or_default().replace('|', "\\|"));
        }
        md += "\n";
    }
    let readme = paths.out.join("README.md");
    results::write_atomic(&readme, md.as_bytes())?;
    summary.written.push(readme);
    let tex = paths.out.join(REPORT_TEX);
    results::write_atomic(&tex, doc.finish().as_bytes())?;
    summary.written.push(tex);
    Ok(summary)
}

/// The standalone LaTeX document of every table and figure (`make report-pdf` compiles it).
pub const REPORT_TEX: &str = "report.tex";

/// What a figure kind shows, for its caption in the document.
fn figure_title(kind: crate::config::FigureKind) -> &'static str {
    use crate::config::FigureKind;
    match kind {
        FigureKind::Tracking => "Recorded trajectories against the target",
        FigureKind::LambdaAblation => "Trajectories for each λ_T",
        FigureKind::LearningCurves => "Evaluation return against environment steps (mean and 95 % band over seeds)",
        FigureKind::PerformanceProfile => "Performance profiles (fraction of runs above τ, 95 % bands)",
        FigureKind::ActorForces => "The actor's force balance: gradient norms of the objective and of the regulariser, and the critic's pull on the action",
    }
}

/// The LaTeX document being assembled beside the Markdown: one `\input` per
/// table, one figure per figure, a page break every few floats so that LaTeX
/// never holds too many.
#[derive(Default)]
struct Document {
    body: String,
    floats: usize,
}

impl Document {
    const FLOATS_PER_PAGE_BREAK: usize = 3;

    fn section(&mut self, title: &str, text: &str) {
        if self.floats > 0 {
            self.body += "\\clearpage\n";
            self.floats = 0;
        }
        // No float of this section above its heading: none at the top of this page.
        self.body += &format!("\\section{{{}}}\n{}\n\\suppressfloats[t]\n\n", table::latex_escape(title), table::latex_escape(text));
    }

    fn float(&mut self, text: String) {
        self.body += &text;
        self.floats += 1;
        if self.floats == Self::FLOATS_PER_PAGE_BREAK {
            self.body += "\\clearpage\n";
            self.floats = 0;
        }
    }

    /// Writes `t` as `tables/<name>.tex`, adds it to the Markdown and to the document.
    fn table(&mut self, dir: &Path, name: &str, t: &table::Table, md: &mut String, written: &mut Vec<PathBuf>) -> anyhow::Result<()> {
        let path = dir.join(format!("{name}.tex"));
        results::write_atomic(&path, table::render(t, &table::Latex).as_bytes())?;
        written.push(path);
        *md += &table::render(t, &table::Markdown);
        *md += &format!("LaTeX: [`tables/{name}.tex`](tables/{name}.tex)\n\n");
        self.float(format!("\\input{{tables/{name}.tex}}\n"));
        Ok(())
    }

    fn figure(&mut self, name: &str, caption: &str) {
        self.float(format!(
            "\\begin{{figure}}[p]\n\\centering\n\\includegraphics[width=\\textwidth,height=0.85\\textheight,keepaspectratio]{{figures/{name}.png}}\n\\caption{{{}}}\n\\end{{figure}}\n",
            table::latex_escape(caption)
        ));
    }

    fn finish(self) -> String {
        format!(
            "% Generated by `bench-suite report`; do not edit. `make report-pdf` compiles it.\n\\documentclass[10pt]{{article}}\n\\usepackage[T1]{{fontenc}}\n\\usepackage[margin=2cm,landscape]{{geometry}}\n\\usepackage{{booktabs,graphicx}}\n\\title{{Grad-CAPS reproducibility suite: reproduced results}}\n\\date{{}}\n\\begin{{document}}\n\\maketitle\nEach cell of ours is mean $\\pm$ standard deviation over seeds and, in brackets, the 95\\,\\% bootstrap interval of the mean; bold: the best of its column, told apart from the runner-up (3 seeds or more on each side); $^{{=}}$: not told apart from the best. \\texttt{{reports/README.md}} has the claims audit and the settings of every group.\n\n{}\\end{{document}}\n",
            self.body
        )
    }
}

fn settings_summary(runs: &[&RunResult]) -> String {
    let mut by_group: BTreeMap<&str, (usize, std::collections::BTreeSet<u64>, std::collections::BTreeSet<u64>)> = BTreeMap::new();
    for r in runs {
        let e = by_group.entry(r.spec.group.as_str()).or_default();
        e.0 += 1;
        e.1.insert(r.spec.seed);
        e.2.insert(r.spec.steps);
    }
    let mut s = String::from("| group | runs | seeds | training steps |\n|---|---:|---|---|\n");
    for (g, (n, seeds, steps)) in by_group {
        let join = |v: &std::collections::BTreeSet<u64>| v.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(", ");
        s += &format!("| {g} | {n} | {} | {} |\n", join(&seeds), join(&steps));
    }
    s + "\n"
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lambda_table_has_a_row_per_lambda_and_bolds_the_best() {
        let yaml = "experiment: e\ngroups:\n  abl:\n    tasks: [wave_cosine]\n    algorithms: [sac]\n    regularisers: [caps, grad_caps]\n    lambda_t: [0.5, 2.0]\n    seeds: [0]\n\
                    tables:\n  - {name: t, caption: c, group: abl, metric: score, higher_is_better: true, by_lambda_t: true}\n";
        let exp = Experiment::parse(Path::new("e.yaml"), yaml).unwrap();
        // Three seeds each: CAPS's two λ_T are told apart, Grad-CAPS's are not.
        let mut aggs = HashMap::new();
        let mut samples = HashMap::new();
        for (reg, l, v) in [
            ("caps", "0.5", [-7.0, -7.2, -7.1]),
            ("caps", "2", [-9.0, -9.2, -9.1]),
            ("grad_caps", "0.5", [-8.0, -7.0, -7.5]),
            ("grad_caps", "2", [-7.5, -7.3, -7.4]),
        ] {
            let key = Key {
                experiment: "e".into(),
                group: "abl".into(),
                task: "wave_cosine".into(),
                algorithm: "sac".into(),
                regulariser: reg.into(),
                lambda_t: l.into(),
            };
            let mean = v.iter().sum::<f64>() / 3.0;
            let std = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 3.0).sqrt();
            let stat = |mean, std| Stat { mean, std, n: 3 };
            aggs.insert(
                key.clone(),
                Aggregate {
                    score: stat(mean, std),
                    fluctuation: stat(0.0, 0.0),
                    smoothness: stat(0.0, 0.0),
                    score_on_fresh_seeds: stat(0.0, 0.0),
                    final_score: stat(0.0, 0.0),
                },
            );
            samples.insert(key, Samples { seeds: vec![0, 1, 2], score: v.to_vec(), fluctuation: vec![0.0; 3], smoothness: vec![0.0; 3], ..Default::default() });
        }
        let spec = &exp.file.tables[0];
        let data = TableData { aggregates: &aggs, samples: &samples, runs: &[], failures: &[] };
        let t = build_lambda_table(&exp, spec, exp.file.groups.get("abl").unwrap(), &data);
        let rows: Vec<(String, String, bool, bool)> = t.sections.iter().flatten().map(|(l, c)| (l.clone(), c[0].text.clone(), c[0].bold, c[0].tied)).collect();
        assert_eq!(
            rows,
            vec![
                ("CAPS λ_T = 0.5".into(), "-7.10 ± 0.08 [-7.20, -7.00]".into(), true, false),
                ("CAPS λ_T = 2".into(), "-9.10 ± 0.08 [-9.20, -9.00]".into(), false, false),
                ("Grad-CAPS λ_T = 0.5".into(), "-7.50 ± 0.41 [-8.00, -7.00]".into(), false, true),
                ("Grad-CAPS λ_T = 2".into(), "-7.40 ± 0.08 [-7.50, -7.30]".into(), false, true),
            ]
        );
    }
}
