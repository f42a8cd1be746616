//! Reports: tables (LaTeX and Markdown) and figures from saved result files,
//! beside the paper's own numbers (`reports/paper/*.yaml`).
//!
//! Raw data first: everything here reads result files only, so reports can
//! be remade at any time without rerunning anything.
pub mod aggregate;
pub mod bolding;
pub mod claims;
pub mod collapse;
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

/// One cell of ours: `mean ± std [low, high]` (the 95 % bootstrap interval of
/// the mean); with fewer than [`stats::MIN_SEEDS_TO_SEPARATE`] seeds no
/// interval (one seed: the value alone); `‡k` where k of its runs collapsed.
fn our_text(cell: &CellData<'_>, spec: &TableSpec) -> String {
    let d = spec.decimals;
    let mut text = match cell.values.len() {
        0 | 1 => format_stat(cell.stat.mean, None, spec.scale, d),
        n if n < stats::MIN_SEEDS_TO_SEPARATE => format_stat(cell.stat.mean, Some(cell.stat.std), spec.scale, d),
        _ => {
            let e = stats::mean_estimate(cell.values);
            format!("{} [{:.d$}, {:.d$}]", format_stat(cell.stat.mean, Some(cell.stat.std), spec.scale, d), e.low * spec.scale, e.high * spec.scale)
        }
    };
    if cell.collapsed > 0 {
        text += &format!(" ‡{}", cell.collapsed);
    }
    text
}

/// Whether `m` measures smoothness (where a collapsed run would win).
fn is_smoothness(m: Metric) -> bool {
    matches!(m, Metric::Fluctuation | Metric::Smoothness)
}

/// What one cell of ours is made of.
#[derive(Clone, Copy)]
struct CellData<'a> {
    stat: Stat,
    /// The per-seed values of the table's metric.
    values: &'a [f64],
    /// How many of its runs collapsed ([`collapse`]).
    collapsed: usize,
}

impl<'a> CellData<'a> {
    fn new(a: &Aggregate, s: &'a Samples, m: Metric, best_mean_reward: f64) -> Self {
        Self { stat: metric_of(a, m), values: values_of(s, m), collapsed: collapse::collapsed_runs(s, best_mean_reward) }
    }
}

/// Cells of one column, bold and tie marks from [`stats::rank_column`]; on a
/// smoothness metric a cell with a collapsed run takes no part.
fn ranked_cells(column: &[Option<CellData<'_>>], spec: &TableSpec) -> Vec<Cell> {
    let values: Vec<Option<&[f64]>> = column.iter().map(|c| c.filter(|c| !(is_smoothness(spec.metric) && c.collapsed > 0)).map(|c| c.values)).collect();
    let ranks = stats::rank_column(&values, spec.higher_is_better);
    column
        .iter()
        .zip(ranks)
        .map(|(c, r)| match c {
            Some(c) => Cell { text: our_text(c, spec), bold: r == stats::Rank::Best, tied: r == stats::Rank::Tied },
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
            let mut lambdas: Vec<f64> = mine.iter().filter_map(|(k, _)| k.lambda_t.value()).collect();
            lambdas.sort_by(f64::total_cmp);
            lambdas.dedup();
            let cell = |task: &str, l: f64| {
                mine.iter().find(|(k, _)| k.task == task && k.lambda_t.value() == Some(l)).and_then(|(k, a)| data.samples.get(*k).map(|s| (*a, s)))
            };
            let columns: Vec<Vec<Cell>> = group
                .tasks
                .iter()
                .map(|t| {
                    let found: Vec<_> = lambdas.iter().map(|&l| cell(t.value.name(), l)).collect();
                    let best = collapse::best_mean_reward(found.iter().flatten().map(|(_, s)| *s));
                    ranked_cells(&found.iter().map(|c| c.map(|(a, s)| CellData::new(a, s, spec.metric, best))).collect::<Vec<_>>(), spec)
                })
                .collect();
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
        caption: table_caption(exp, spec, data),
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

/// Every row of a table's groups: (group, algorithm, regulariser).
fn table_rows<'a>(groups: &[(&'a str, &'a Group)]) -> Vec<(&'a str, &'a str, &'a str)> {
    groups.iter().flat_map(|(g, grp)| grp.algorithms.iter().flat_map(move |alg| grp.regularisers.iter().map(move |r| (*g, alg.name(), r.name())))).collect()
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
                    cells.push(Cell::plain("–"));
                }
            }
            (format!("{} (reference)", policy.label()), cells)
        })
        .collect()
}

/// Builds one table of the paper's layout, ours beside the paper's numbers
/// where the paper has the table. Ours are marked by their intervals (bold:
/// told apart from the runner-up; `⁼`: not told apart from the best); the
/// paper's are printed as they are.
pub fn build_table(exp: &Experiment, spec: &TableSpec, data: &TableData<'_>, paper: &[&PaperValue]) -> Table {
    let name = &exp.file.experiment;
    let groups = table_groups(exp, spec);
    let first = groups[0].1;
    let find = |group: &str, task: &str, alg: &str, reg: &str| {
        data.aggregates
            .iter()
            .find(|(k, _)| k.experiment == *name && k.group == group && k.task == task && k.algorithm == alg && k.regulariser == reg)
            .and_then(|(k, a)| data.samples.get(k).map(|s| (a, s)))
    };
    let paper_table = spec.paper_table.as_deref().unwrap_or(&spec.name);
    let find_paper =
        |task: &str, alg: &str, reg: &str| paper.iter().find(|p| p.table == paper_table && p.task == task && p.algorithm == alg && p.regulariser == reg);
    let paper_columns = paper.iter().any(|p| p.table == paper_table);
    let single_alg = groups.iter().all(|(_, g)| g.algorithms.len() == 1 && g.algorithms == first.algorithms);
    let several_groups = groups.len() > 1;
    let task_columns = table_columns(exp, spec);
    // A column group's task has cells in the first row section only.
    let find_in = |group: &str, column: &(envs::TaskId, Option<Vec<&str>>), alg: &str, reg: &str| match &column.1 {
        None => find(group, column.0.name(), alg, reg),
        Some(sources) if group == spec.group => sources.iter().find_map(|g| find(g, column.0.name(), alg, reg)),
        Some(_) => None,
    };
    // The best mean reward of each column, over every row of the table (what a collapse is judged against).
    let best_rewards: Vec<f64> = task_columns
        .iter()
        .map(|c| collapse::best_mean_reward(table_rows(&groups).into_iter().filter_map(|(g, alg, reg)| find_in(g, c, alg, reg).map(|(_, s)| s))))
        .collect();
    let mut sections: Vec<Vec<(String, Vec<Cell>)>> = Vec::new();
    // The seed counts of each row's cells, in row order (to say them where rows differ).
    let mut row_seeds: Vec<std::collections::BTreeSet<usize>> = Vec::new();
    for (group_name, group) in &groups {
        for alg in &group.algorithms {
            let columns: Vec<Vec<Cell>> = task_columns
                .iter()
                .zip(&best_rewards)
                .map(|(c, &best)| {
                    let cells: Vec<_> = group
                        .regularisers
                        .iter()
                        .map(|r| find_in(group_name, c, alg.name(), r.name()).map(|(a, s)| CellData::new(a, s, spec.metric, best)))
                        .collect();
                    ranked_cells(&cells, spec)
                })
                .collect();
            let mut rows = Vec::new();
            for (i, reg) in group.regularisers.iter().enumerate() {
                let mut label = if single_alg { reg.paper_label().to_owned() } else { format!("{} - {}", alg.paper_label(), reg.paper_label()) };
                if let (true, Some(group_label)) = (several_groups, &group.label) {
                    label = format!("{group_label}: {label}");
                }
                let seeds: std::collections::BTreeSet<usize> =
                    task_columns.iter().filter_map(|c| find_in(group_name, c, alg.name(), reg.name())).map(|(_, s)| s.seeds.len()).collect();
                row_seeds.push(seeds.clone());
                let mut cells = Vec::new();
                for (j, column) in task_columns.iter().enumerate() {
                    let t = &column.0;
                    cells.push(with_failures(columns[j][i].clone(), data.failed(name, group_name, t.name(), alg.name(), reg.name())));
                    if paper_columns {
                        let p = find_paper(t.name(), alg.name(), reg.name());
                        cells.push(p.map_or(Cell::plain("–"), |p| Cell::plain(format_stat(p.mean, p.std, 1.0, spec.decimals))));
                    }
                }
                rows.push((label, cells));
            }
            sections.push(rows);
        }
        let refs = reference_rows(group_name, group, spec, data, paper_columns);
        if !refs.is_empty() {
            let refs = match (several_groups, &group.label) {
                (true, Some(group_label)) => refs.into_iter().map(|(l, c)| (format!("{group_label}: {l}"), c)).collect(),
                _ => refs,
            };
            sections.push(refs);
        }
    }
    // Where rows have different numbers of seeds, each says its own (the caption gives the range).
    let counts: std::collections::BTreeSet<usize> = row_seeds.iter().flatten().copied().collect();
    if counts.len() > 1 {
        let mut seeds = row_seeds.iter();
        for section in &mut sections {
            for (label, _) in section.iter_mut().filter(|(l, _)| !l.ends_with("(reference)")) {
                let Some(n) = seeds.next() else { break };
                let n: Vec<String> = n.iter().map(usize::to_string).collect();
                if !n.is_empty() {
                    let plural = if n.len() == 1 && n[0] == "1" { "seed" } else { "seeds" };
                    *label = format!("{label} ({} {plural})", n.join("–"));
                }
            }
        }
    }
    let arrow = if spec.higher_is_better { "↑" } else { "↓" };
    let sub_columns: Vec<String> = if paper_columns { vec!["ours".into(), "paper".into()] } else { vec!["ours".into()] };
    Table {
        caption: table_caption(exp, spec, data),
        label: format!("tab:{}", spec.name),
        row_header: if single_alg { "Method".into() } else { "Algorithm".into() },
        groups: task_columns.iter().map(|(t, _)| ColumnGroup { title: format!("{} {arrow}", task_label(t.name())), columns: sub_columns.clone() }).collect(),
        sections,
    }
}

/// What a table's score is, for its caption.
fn score_sentence(m: Metric, eval_episodes: &str) -> String {
    match m {
        Metric::Score => {
            format!("Score: the best evaluation's average return over {eval_episodes} episodes (the policy selected on those same episodes, so it reads high)")
        }
        Metric::ScoreOnFreshSeeds => "Score: the best evaluation's policy re-evaluated on fresh episodes (not those that selected it)".into(),
        Metric::FinalScore => format!("Score: the last evaluation's average return over {eval_episodes} episodes"),
        Metric::Fluctuation => "Action fluctuation (the mean Euclidean norm of a(t) − a(t−1)) of the best evaluation's policy".into(),
        Metric::Smoothness => "Sm (the CAPS paper's frequency-weighted smoothness) of the best evaluation's policy".into(),
    }
}

/// `100000` as `100k`, `1000000` as `1M`.
fn steps_text(steps: u64) -> String {
    match steps {
        s if s >= 1_000_000 && s % 1_000_000 == 0 => format!("{}M", s / 1_000_000),
        s if s >= 1_000 && s % 1_000 == 0 => format!("{}k", s / 1_000),
        s => s.to_string(),
    }
}

/// A list of values in words: `a`, `a and b`, `a, b and c`.
fn in_words(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [a] => a.clone(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}

/// A table's caption: the experiment file's, then what the numbers are — the
/// score, the training budget and the seeds — read from the runs it shows.
fn table_caption(exp: &Experiment, spec: &TableSpec, data: &TableData<'_>) -> String {
    let groups: Vec<&str> = std::iter::once(&spec.group).chain(&spec.more_groups).chain(&spec.column_groups).map(String::as_str).collect();
    let runs: Vec<&&RunResult> = data.runs.iter().filter(|r| r.spec.experiment == exp.file.experiment && groups.contains(&r.spec.group.as_str())).collect();
    let distinct = |f: &dyn Fn(&RunResult) -> u64| -> Vec<u64> {
        let mut v: Vec<u64> = runs.iter().map(|r| f(r)).collect();
        v.sort_unstable();
        v.dedup();
        v
    };
    let caption = spec.caption.trim_end_matches('.');
    if runs.is_empty() {
        return format!("{caption}. {}.", score_sentence(spec.metric, "the evaluation's"));
    }
    let steps = in_words(&distinct(&|r| r.spec.steps).into_iter().map(steps_text).collect::<Vec<_>>());
    let episodes = in_words(&distinct(&|r| r.spec.eval_episodes as u64).into_iter().map(|e| e.to_string()).collect::<Vec<_>>());
    let mut per_cell: BTreeMap<(&str, envs::TaskId, &str, &str, String), usize> = BTreeMap::new();
    for r in &runs {
        let lambda = r.spec.regulariser.lambda_t().map_or(String::new(), |l| l.to_string());
        *per_cell.entry((r.spec.group.as_str(), r.spec.task, r.spec.algorithm.kind().name(), r.spec.regulariser.kind().name(), lambda)).or_default() += 1;
    }
    let (fewest, most) = (per_cell.values().min().copied().unwrap_or(0), per_cell.values().max().copied().unwrap_or(0));
    let seeds = if fewest == most {
        let list = distinct(&|r| r.spec.seed);
        let consecutive = list.len() > 2 && list.windows(2).all(|w| w[1] == w[0] + 1);
        let named =
            if consecutive { format!("{}–{}", list[0], list[list.len() - 1]) } else { in_words(&list.iter().map(u64::to_string).collect::<Vec<_>>()) };
        format!("{most} seed{} per cell (seed{} {named})", if most == 1 { "" } else { "s" }, if list.len() == 1 { "" } else { "s" })
    } else {
        format!("{fewest} to {most} seeds per cell (rows say how many)")
    };
    format!("{caption}. {}. {steps} training steps; {seeds}.", score_sentence(spec.metric, &episodes))
}

/// Two cells' per-seed values, signed so that higher is better.
type SignedPair = (Vec<f64>, Vec<f64>);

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
    let samples_in = |group: &str, task: &str, alg: &str, reg: &str| -> Option<&Samples> {
        data.samples
            .iter()
            .find(|(k, _)| k.experiment == *name && k.group == group && k.task == task && k.algorithm == alg && k.regulariser == reg)
            .map(|(_, s)| s)
    };
    // A column group's task has values in the first row section only (as in `build_table`).
    let samples = |group: &str, task: &str, alg: &str, reg: &str| -> Option<&Samples> {
        match task_columns.iter().find(|(t, _)| t.name() == task).and_then(|c| c.1.as_ref()) {
            None => samples_in(group, task, alg, reg),
            Some(sources) if group == spec.group => sources.iter().find_map(|g| samples_in(g, task, alg, reg)),
            Some(_) => None,
        }
    };
    let best_rewards: Vec<f64> =
        tasks.iter().map(|t| collapse::best_mean_reward(table_rows(&groups).into_iter().filter_map(|(g, alg, reg)| samples(g, t, alg, reg)))).collect();
    /// Why a comparison is not reported.
    enum Missing {
        NoRuns,
        FewSeeds,
        Collapsed,
    }
    let text = |m: &Missing| match m {
        Missing::NoRuns => "–",
        Missing::FewSeeds => "– (< 3 seeds)",
        Missing::Collapsed => "– (collapsed)",
    };
    let cell = |e: stats::Estimate| Cell { text: format!("{:.2} [{:.2}, {:.2}]", e.point, e.low, e.high), bold: e.low > 0.5 || e.high < 0.5, tied: false };
    let mut sections = Vec::new();
    for (group_name, group) in &groups {
        for alg in &group.algorithms {
            let mut rows = Vec::new();
            for (x, y) in IMPROVEMENT_PAIRS {
                if !group.regularisers.contains(&x) || !group.regularisers.contains(&y) {
                    continue;
                }
                // Per task: both sides' signed values, or why the comparison is left out.
                let per_task: Vec<Result<SignedPair, Missing>> = tasks
                    .iter()
                    .zip(&best_rewards)
                    .map(|(t, &best)| {
                        let (Some(sx), Some(sy)) = (samples(group_name, t, alg.name(), x.name()), samples(group_name, t, alg.name(), y.name())) else {
                            return Err(Missing::NoRuns);
                        };
                        if sx.seeds.len().min(sy.seeds.len()) < stats::MIN_SEEDS_TO_SEPARATE {
                            return Err(Missing::FewSeeds);
                        }
                        if is_smoothness(spec.metric) && collapse::collapsed_runs(sx, best) + collapse::collapsed_runs(sy, best) > 0 {
                            return Err(Missing::Collapsed);
                        }
                        let signed = |s: &Samples| values_of(s, spec.metric).iter().map(|v| sign * v).collect();
                        Ok((signed(sx), signed(sy)))
                    })
                    .collect();
                let mut cells: Vec<Cell> = per_task
                    .iter()
                    .map(|p| match p {
                        Ok((xs, ys)) => cell(stats::paired_estimate(std::slice::from_ref(xs), std::slice::from_ref(ys), stats::probability_of_improvement)),
                        Err(m) => Cell::plain(text(m)),
                    })
                    .collect();
                let all: Vec<(Vec<f64>, Vec<f64>)> = per_task.into_iter().flatten().collect();
                if all.is_empty() {
                    continue;
                }
                cells.push(if all.len() == tasks.len() && tasks.len() > 1 {
                    let (xs, ys): (Vec<Vec<f64>>, Vec<Vec<f64>>) = all.into_iter().unzip();
                    cell(stats::paired_estimate(&xs, &ys, stats::probability_of_improvement))
                } else {
                    Cell::plain("–")
                });
                let mut label = format!("P({} better than {})", x.paper_label(), y.paper_label());
                if group.algorithms.len() > 1 {
                    label = format!("{}: {label}", alg.paper_label());
                }
                if let (true, Some(group_label)) = (groups.len() > 1, &group.label) {
                    label = format!("{group_label}: {label}");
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

    let mut md = format!("# Reproduced results\n\nGenerated by `bench-suite report` from the result files; do not edit by hand.\n{}\n\n", legend());
    let claims = claims::load(&paths.paper.join(CLAIMS_FILE))?;
    let specs: Vec<(&Experiment, &TableSpec)> = experiments.iter().flat_map(|e| e.file.tables.iter().map(move |t| (e, t))).collect();
    let mut doc = Document::default();
    if !claims.is_empty() {
        let audit = claims::audit(&claims, &specs, &paper, &samples);
        md += &audit.markdown();
        doc.text_table(&audit);
    }
    if paper.iter().any(|v| v.bold) {
        let ranking = |table: &str| specs.iter().find(|(_, s)| s.name == table).map(|(_, s)| (s.higher_is_better, s.metric));
        let found = bolding::check(&paper, &ranking);
        let section = bolding::section(&found, &|r| short_label(r).to_owned(), &task_label);
        md += &section.markdown();
        doc.text_table(&section);
    }
    let mut by_exp: BTreeMap<&str, Vec<&RunResult>> = BTreeMap::new();
    for r in &runs {
        by_exp.entry(r.spec.experiment.as_str()).or_default().push(r);
    }
    for exp in &experiments {
        let Some(exp_runs) = by_exp.get(exp.file.experiment.as_str()) else { continue };
        let title = exp.file.title.as_deref().unwrap_or(&exp.file.experiment);
        md += &format!("## {title}\n\n{}\n\n", exp.file.description.trim());
        doc.section(title, exp.file.description.trim());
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
            doc.figure(&fig.name, &figure_caption(exp, fig, &group_runs));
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

/// How to read every table, for the Markdown and the LaTeX alike (plain text;
/// each markup escapes it).
fn legend() -> String {
    format!(
        "Each cell of ours is mean ± standard deviation over seeds (population std) and, in brackets, the 95 % bootstrap interval \
         of the mean; a cell with fewer than {min} seeds shows no interval (one seed: its value alone) and takes no part in \
         bold, ⁼ or probabilities of improvement. Each table's caption says which score it shows, the training budget and the \
         seeds. *paper* are the numbers printed in the Grad-CAPS paper, at the paper's budget and on the paper's task constants, \
         which are not always ours: they stand beside ours for reading, not as a test. Bold: the best mean of one algorithm's \
         rows in a column, told apart from every other such row (the 95 % bootstrap interval of the difference excludes 0); \
         ⁼: not told apart from the best. {collapse}. Rows marked (reference) are policies computed from the task itself. \
         Probability-of-improvement tables follow rliable (Mann–Whitney form, stratified bootstrap, 2,000 replicates); bold \
         where the interval excludes ½.",
        min = stats::MIN_SEEDS_TO_SEPARATE,
        collapse = collapse::LEGEND
    )
}

/// The standalone LaTeX document of every table and figure (`make report-pdf` compiles it).
pub const REPORT_TEX: &str = "report.tex";

/// A figure's caption: what it shows, for which groups (by their labels), the
/// training budget and the seeds.
fn figure_caption(exp: &Experiment, fig: &crate::config::FigureSpec, runs: &[&RunResult]) -> String {
    use crate::config::FigureKind;
    let mut seeds: Vec<u64> = runs.iter().map(|r| r.spec.seed).collect();
    seeds.sort_unstable();
    seeds.dedup();
    let mut steps: Vec<u64> = runs.iter().map(|r| r.spec.steps).collect();
    steps.sort_unstable();
    steps.dedup();
    let band = if seeds.len() > 1 { "mean and 95 % bootstrap band over seeds" } else { "one seed, so no band" };
    let what = match fig.kind {
        FigureKind::Tracking => "The recorded evaluation episode against the target, for each method the seed with the best score".to_string(),
        FigureKind::LambdaAblation => {
            "The recorded evaluation episode for each λ_T (the seed with the best score), as the paper draws its ablation".to_string()
        }
        FigureKind::LambdaSweep => "Average reward and action fluctuation against λ_T (mean and 95 % bootstrap interval over seeds)".to_string(),
        FigureKind::LearningCurves => format!("Evaluation return against environment steps ({band}); the lower row zooms into the last half of training"),
        FigureKind::PerformanceProfile => "Performance profiles: the fraction of runs whose normalised score exceeds τ, with 95 % bands".to_string(),
        FigureKind::ActorForces => format!(
            "The actor's force balance ({}): gradient norms of the policy objective and of the regulariser, and the critic's pull on the action",
            if seeds.len() > 1 { "means over seeds" } else { "one seed" }
        ),
    };
    let labels: Vec<String> =
        std::iter::once(&fig.group).chain(&fig.more_groups).filter_map(|g| exp.file.groups.get(g).and_then(|g| g.label.clone())).collect();
    let of = if labels.is_empty() { String::new() } else { format!(" ({})", in_words(&labels)) };
    let steps = in_words(&steps.into_iter().map(steps_text).collect::<Vec<_>>());
    let n = seeds.len();
    format!("{what}{of}. {steps} training steps; {n} seed{}.", if n == 1 { "" } else { "s" })
}

/// The LaTeX document being assembled beside the Markdown: one `\\input` per
/// table, one figure per figure. The tables' files leave their placement to
/// the document that inputs them; this one sets it to `H` (the float
/// package's "here"), so that they flow in order and LaTeX never holds a
/// queue of floats or leaves a page half empty for one.
#[derive(Default)]
struct Document {
    body: String,
}

impl Document {
    fn section(&mut self, title: &str, text: &str) {
        if !self.body.is_empty() {
            self.body += "\\clearpage\n";
        }
        self.body += &format!("\\section{{{}}}\n{}\n\n", table::latex_escape(title), table::latex_escape(text));
    }

    /// A section that is one table of sentences.
    fn text_table(&mut self, t: &table::TextTable) {
        if !self.body.is_empty() {
            self.body += "\\clearpage\n";
        }
        self.body += &t.latex();
        self.body += "\n";
    }

    fn float(&mut self, text: String) {
        self.body += &text;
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
            "\\begin{{figure}}\n\\centering\n\\includegraphics[width=\\textwidth,height=0.85\\textheight,keepaspectratio]{{figures/{name}.png}}\n\\caption{{{}}}\n\\end{{figure}}\n",
            table::latex_escape(caption)
        ));
    }

    fn finish(self) -> String {
        format!(
            "% Generated by `bench-suite report`; do not edit. `make report-pdf` compiles it.\n\\documentclass[10pt]{{article}}\n\\usepackage[T1]{{fontenc}}\n\\usepackage[margin=2cm,landscape]{{geometry}}\n\\usepackage{{booktabs,graphicx,longtable,float}}\n\\floatplacement{{table}}{{H}}\n\\floatplacement{{figure}}{{H}}\n\\title{{Grad-CAPS reproducibility suite: reproduced results}}\n\\date{{}}\n\\begin{{document}}\n\\maketitle\n{}\n\n{}\\end{{document}}\n",
            table::latex_escape(&legend().replace('*', "")),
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
    use crate::report::aggregate::LambdaT;

    /// One cell: regulariser, task, per-seed (score, fluctuation).
    type CellRuns<'a> = (&'a str, &'a str, &'a [(f64, f64)]);

    /// Aggregates and samples of `cells` in experiment `e`, group `g`.
    fn table_data(cells: &[CellRuns<'_>]) -> (HashMap<Key, Aggregate>, HashMap<Key, Samples>) {
        let mut aggs = HashMap::new();
        let mut samples = HashMap::new();
        for (reg, task, runs) in cells {
            let key = Key {
                experiment: "e".into(),
                group: "g".into(),
                task: (*task).into(),
                algorithm: "sac".into(),
                regulariser: (*reg).into(),
                lambda_t: LambdaT::of((*reg != "vanilla").then_some(1.0)),
            };
            let stat = |v: &[f64]| {
                let mean = v.iter().sum::<f64>() / v.len() as f64;
                Stat { mean, std: (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / v.len() as f64).sqrt(), n: v.len() as u32 }
            };
            let score: Vec<f64> = runs.iter().map(|r| r.0).collect();
            let fluctuation: Vec<f64> = runs.iter().map(|r| r.1).collect();
            aggs.insert(
                key.clone(),
                Aggregate {
                    score: stat(&score),
                    fluctuation: stat(&fluctuation),
                    smoothness: stat(&score),
                    score_on_fresh_seeds: stat(&score),
                    final_score: stat(&score),
                },
            );
            samples.insert(key, Samples { seeds: (0..runs.len() as u64).collect(), score, fluctuation, ..Default::default() });
        }
        (aggs, samples)
    }

    #[test]
    fn few_seeds_show_no_interval_and_collapsed_runs_are_marked_and_never_win_smoothness() {
        let yaml = "experiment: e\ngroups:\n  g:\n    tasks: [walker_run, reacher_easy]\n    algorithms: [sac]\n    regularisers: [vanilla, caps, grad_caps]\n    seeds: [0, 1, 2]\n\
                    tables:\n  - {name: f, caption: c, group: g, metric: fluctuation, higher_is_better: false}\n  - {name: r, caption: c, group: g, metric: score, higher_is_better: true, decimals: 1}\n";
        let exp = Experiment::parse(Path::new("e.yaml"), yaml).unwrap();
        let (aggs, samples) = table_data(&[
            // walker-run: Vanilla moves; CAPS holds one action on the floor (all three runs); Grad-CAPS has one seed.
            ("vanilla", "walker_run", &[(275.4, 0.915), (372.3, 1.082), (421.4, 0.931)]),
            ("caps", "walker_run", &[(37.8, 1e-5), (37.7, 8.7e-4), (41.2, 1.04e-3)]),
            ("grad_caps", "walker_run", &[(300.0, 0.5)]),
            // reacher-easy: all three move; CAPS is the smoothest, told apart.
            ("vanilla", "reacher_easy", &[(788.0, 0.0061), (672.1, 0.0076), (870.9, 0.0056)]),
            ("caps", "reacher_easy", &[(977.2, 0.0045), (786.8, 0.0040), (877.2, 0.0051)]),
            ("grad_caps", "reacher_easy", &[(879.4, 0.0055), (886.0, 0.0050), (784.8, 0.0063)]),
        ]);
        let data = TableData { aggregates: &aggs, samples: &samples, runs: &[], failures: &[] };
        let cells = |t: &Table| -> Vec<Vec<(String, bool, bool)>> {
            t.sections.iter().flatten().map(|(_, c)| c.iter().map(|c| (c.text.clone(), c.bold, c.tied)).collect()).collect()
        };
        let fluctuation = build_table(&exp, &exp.file.tables[0], &data, &[]);
        let f = cells(&fluctuation);
        // Walker: CAPS has the lowest fluctuation, but collapsed: marked, not ranked; Grad-CAPS's one seed: no interval, not ranked.
        assert!(f[1][0].0.ends_with(" ‡3") && !f[1][0].1 && !f[1][0].2, "{:?}", f[1][0]);
        assert_eq!(f[2][0], ("0.50".to_string(), false, false));
        assert!(!f[0][0].1 && !f[0][0].2, "Vanilla alone in the ranking is not bold: {:?}", f[0][0]);
        // Reacher: nothing collapsed (rewards are high); CAPS is bold.
        assert!(f[1][1].1 && !f[1][1].0.contains('‡'), "{:?}", f[1][1]);
        // In the reward table the collapse is marked too, and ranks as a reward.
        let reward = cells(&build_table(&exp, &exp.file.tables[1], &data, &[]));
        assert!(reward[1][0].0.ends_with(" ‡3"), "{:?}", reward[1][0]);
        // Probability of improvement of fluctuation: no number where a side collapsed or has one seed.
        let p = build_improvement_table(&exp, &exp.file.tables[0], &data).unwrap();
        let rows: Vec<(String, Vec<String>)> = p.sections.iter().flatten().map(|(l, c)| (l.clone(), c.iter().map(|c| c.text.clone()).collect())).collect();
        let row = |label: &str| rows.iter().find(|(l, _)| l == label).map(|(_, c)| c.clone()).unwrap();
        assert_eq!(row("P(Grad-CAPS better than CAPS)")[0], "– (< 3 seeds)");
        assert_eq!(row("P(Grad-CAPS better than Vanilla)")[0], "– (< 3 seeds)");
        assert_eq!(row("P(CAPS better than Vanilla)")[0], "– (collapsed)");
        assert!(row("P(CAPS better than Vanilla)")[1].starts_with("1.00 ["), "{:?}", row("P(CAPS better than Vanilla)"));
        // "all tasks" needs every task.
        assert_eq!(row("P(CAPS better than Vanilla)")[2], "–");
    }

    #[test]
    fn lambda_table_has_a_row_per_lambda_and_bolds_the_best() {
        let yaml = "experiment: e\ngroups:\n  abl:\n    tasks: [wave_cosine]\n    algorithms: [sac]\n    regularisers: [caps, grad_caps]\n    lambda_t: [0.5, 2.0]\n    seeds: [0]\n\
                    tables:\n  - {name: t, caption: c, group: abl, metric: score, higher_is_better: true, by_lambda_t: true}\n";
        let exp = Experiment::parse(Path::new("e.yaml"), yaml).unwrap();
        // Three seeds each: CAPS's two λ_T are told apart, Grad-CAPS's are not.
        let mut aggs = HashMap::new();
        let mut samples = HashMap::new();
        for (reg, l, v) in [
            ("caps", 0.5, [-7.0, -7.2, -7.1]),
            ("caps", 2.0, [-9.0, -9.2, -9.1]),
            ("grad_caps", 0.5, [-8.0, -7.0, -7.5]),
            ("grad_caps", 2.0, [-7.5, -7.3, -7.4]),
        ] {
            let key = Key {
                experiment: "e".into(),
                group: "abl".into(),
                task: "wave_cosine".into(),
                algorithm: "sac".into(),
                regulariser: reg.into(),
                lambda_t: LambdaT::of(Some(l)),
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
