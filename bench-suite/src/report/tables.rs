//! The tables of a report: rows of algorithms × regularisers (or of λ_T),
//! columns of tasks, our cells beside the paper's, and their captions.
use std::collections::{BTreeMap, HashMap};

use envs::TaskId;

use crate::agents::AlgorithmKind;
use crate::config::{Experiment, Group, Metric, TableSpec};
use crate::regularisers::RegulariserKind;
use crate::results::{self, RunResult};

use super::aggregate::{Aggregate, Key, Samples, Stat, values_of};
use super::paper::PaperValue;
use super::table::{Cell, ColumnGroup, Table};
use super::{collapse, stats};

pub(super) fn format_stat(mean: f64, std: Option<f64>, scale: f64, decimals: usize) -> String {
    let d = decimals;
    match std {
        Some(s) => format!("{:.d$} ± {:.d$}", mean * scale, s * scale),
        None => format!("{:.d$}", mean * scale),
    }
}

pub(super) fn metric_of(a: &Aggregate, m: Metric) -> Stat {
    match m {
        Metric::Score => a.score,
        Metric::Fluctuation => a.fluctuation,
        Metric::Smoothness => a.smoothness,
        Metric::ScoreOnFreshSeeds => a.score_on_fresh_seeds,
        Metric::FinalScore => a.final_score,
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
    fn failed(&self, experiment: &str, group: &str, task: TaskId, alg: AlgorithmKind, reg: RegulariserKind) -> usize {
        self.failures
            .iter()
            .filter(|f| {
                let s = &f.spec;
                s.experiment == experiment && s.group == group && s.task == task && s.algorithm.kind() == alg && s.regulariser.kind() == reg
            })
            .count()
    }
}

/// `cell` with its failed runs noted: `failed (k)` where no run of it completed.
pub(super) fn with_failures(mut cell: Cell, failed: usize) -> Cell {
    if failed > 0 {
        cell.text = if cell.text == "–" { format!("failed ({failed})") } else { format!("{} ({failed} failed)", cell.text) };
    }
    cell
}

/// One cell of ours: `mean ± std [low, high]` (the 95 % Student-t interval of
/// the mean); with fewer than [`stats::MIN_SEEDS_TO_SEPARATE`] seeds no
/// interval (one seed: the value alone); `‡k` where k of its runs collapsed.
pub(super) fn our_text(cell: &CellData<'_>, spec: &TableSpec) -> String {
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
    if cell.saturated > 0 {
        text += &format!("ˢ{}", cell.saturated);
    }
    text
}

/// Whether `m` measures smoothness (where a collapsed run would win).
pub(super) fn is_smoothness(m: Metric) -> bool {
    matches!(m, Metric::Fluctuation | Metric::Smoothness)
}

/// What one cell of ours is made of.
#[derive(Clone, Copy)]
pub(super) struct CellData<'a> {
    stat: Stat,
    /// The per-seed values of the table's metric.
    values: &'a [f64],
    /// How many of its runs collapsed ([`collapse`]).
    collapsed: usize,
    /// How many of those had a saturated `tanh` head.
    saturated: usize,
}

impl<'a> CellData<'a> {
    fn new(a: &Aggregate, s: &'a Samples, m: Metric, best_mean_reward: f64) -> Self {
        Self {
            stat: metric_of(a, m),
            values: values_of(s, m),
            collapsed: collapse::collapsed_runs(s, best_mean_reward),
            saturated: collapse::saturated_collapsed_runs(s, best_mean_reward),
        }
    }
}

/// Cells of one column, bold and tie marks from [`stats::rank_column`]; on a
/// smoothness metric a cell with a collapsed run takes no part.
pub(super) fn ranked_cells(column: &[Option<CellData<'_>>], spec: &TableSpec) -> Vec<Cell> {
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
        for reg in group.regularisers.iter().filter(|r| **r != RegulariserKind::Vanilla) {
            let mine: Vec<(&Key, &Aggregate)> = data
                .aggregates
                .iter()
                .filter(|(k, _)| k.experiment == *name && k.group == spec.group && k.algorithm == *alg && k.regulariser == *reg)
                .collect();
            let mut lambdas: Vec<f64> = mine.iter().filter_map(|(k, _)| k.lambda_t.value()).collect();
            lambdas.sort_by(f64::total_cmp);
            lambdas.dedup();
            let cell = |task: TaskId, l: f64| {
                mine.iter().find(|(k, _)| k.task == task && k.lambda_t.value() == Some(l)).and_then(|(k, a)| data.samples.get(*k).map(|s| (*a, s)))
            };
            let columns: Vec<Vec<Cell>> = group
                .tasks
                .iter()
                .map(|t| {
                    let found: Vec<_> = lambdas.iter().map(|&l| cell(t.value, l)).collect();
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
        caption: table_caption(exp, spec, data, false),
        label: format!("tab:{}", spec.name),
        row_header: "Method".into(),
        groups: group.tasks.iter().map(|t| ColumnGroup { title: format!("{} {arrow}", t.value.paper_label()), columns: vec!["ours".into()] }).collect(),
        sections,
    }
}

/// The groups a table lists: its `group`, then `more_groups`, each with only
/// the algorithms of the table's `algorithms` filter (a group none of whose
/// algorithms pass is left out).
pub(super) fn table_groups<'a>(exp: &'a Experiment, spec: &'a TableSpec) -> Vec<(&'a str, Group)> {
    std::iter::once(&spec.group)
        .chain(&spec.more_groups)
        .filter_map(|g| exp.file.groups.get(g).map(|grp| (g.as_str(), table_group(grp, spec))))
        .filter(|(_, grp)| !grp.algorithms.is_empty())
        .collect()
}

/// `group` as `spec` shows it: its algorithms that pass the table's filter.
pub(super) fn table_group(group: &Group, spec: &TableSpec) -> Group {
    let shown = |a: &AlgorithmKind| spec.algorithms.as_ref().is_none_or(|only| only.contains(a));
    Group { algorithms: group.algorithms.iter().copied().filter(shown).collect(), ..group.clone() }
}

/// A row's label: the regulariser, after the algorithm unless the rows have
/// one, after the group's label where the table has several groups.
pub(super) fn method_label(group: &Group, alg: AlgorithmKind, reg: RegulariserKind, single_alg: bool, several_groups: bool) -> String {
    let label = if single_alg { reg.paper_label().to_owned() } else { format!("{} - {}", alg.paper_label(), reg.paper_label()) };
    match (several_groups, &group.label) {
        (true, Some(group_label)) => format!("{group_label}: {label}"),
        _ => label,
    }
}

/// Every row of a table's groups: (group, algorithm, regulariser).
pub(super) fn table_rows<'a>(groups: &[(&'a str, Group)]) -> Vec<(&'a str, AlgorithmKind, RegulariserKind)> {
    groups.iter().flat_map(|(g, grp)| grp.algorithms.iter().flat_map(move |alg| grp.regularisers.iter().map(move |r| (*g, *alg, *r)))).collect()
}

/// A table's task columns: `group`'s tasks, then each task of its
/// `column_groups` not already there, with the groups its cells may come from
/// (`None`: the row section's own group).
pub(super) fn table_columns<'a>(exp: &'a Experiment, spec: &'a TableSpec) -> Vec<(TaskId, Option<Vec<&'a str>>)> {
    let mut columns: Vec<(TaskId, Option<Vec<&'a str>>)> = match exp.file.groups.get(&spec.group) {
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
pub(super) fn reference_rows(group_name: &str, group: &Group, spec: &TableSpec, data: &TableData<'_>, paper_columns: bool) -> Vec<(String, Vec<Cell>)> {
    let wave_tasks: Vec<TaskId> = group.tasks.iter().map(|t| t.value).filter(|t| matches!(t, TaskId::WaveSquare | TaskId::WaveCosine)).collect();
    if wave_tasks.len() != group.tasks.len() || matches!(spec.metric, Metric::Smoothness) {
        return Vec::new();
    }
    let Some(params) = data.runs.iter().find(|r| r.spec.group == group_name).map(|r| r.spec.task_params.wave.clone()) else { return Vec::new() };
    envs::ReferencePolicy::ALL
        .iter()
        .map(|&policy| {
            let mut cells = Vec::new();
            for task in &wave_tasks {
                let shape = if *task == TaskId::WaveSquare { envs::WaveShape::Square } else { envs::WaveShape::Cosine };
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
    let first = &groups[0].1;
    let find = |group: &str, task: TaskId, alg: AlgorithmKind, reg: RegulariserKind| {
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
    let find_in = |group: &str, column: &(TaskId, Option<Vec<&str>>), alg: AlgorithmKind, reg: RegulariserKind| match &column.1 {
        None => find(group, column.0, alg, reg),
        Some(sources) if group == spec.group => sources.iter().find_map(|g| find(g, column.0, alg, reg)),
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
                    let cells: Vec<_> =
                        group.regularisers.iter().map(|r| find_in(group_name, c, *alg, *r).map(|(a, s)| CellData::new(a, s, spec.metric, best))).collect();
                    ranked_cells(&cells, spec)
                })
                .collect();
            let mut rows = Vec::new();
            for (i, reg) in group.regularisers.iter().enumerate() {
                let label = method_label(group, *alg, *reg, single_alg, several_groups);
                let seeds: std::collections::BTreeSet<usize> =
                    task_columns.iter().filter_map(|c| find_in(group_name, c, *alg, *reg)).map(|(_, s)| s.seeds.len()).collect();
                row_seeds.push(seeds.clone());
                let mut cells = Vec::new();
                for (j, column) in task_columns.iter().enumerate() {
                    let t = &column.0;
                    cells.push(with_failures(columns[j][i].clone(), data.failed(name, group_name, *t, *alg, *reg)));
                    if paper_columns {
                        // The paper's numbers stand beside the rows of the table's own group only: the
                        // further sections change a constant the paper's runs did not.
                        let p = (*group_name == spec.group).then(|| find_paper(t.name(), alg.name(), reg.name())).flatten();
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
        caption: table_caption(exp, spec, data, paper_columns),
        label: format!("tab:{}", spec.name),
        row_header: if single_alg { "Method".into() } else { "Algorithm".into() },
        groups: task_columns.iter().map(|(t, _)| ColumnGroup { title: format!("{} {arrow}", t.paper_label()), columns: sub_columns.clone() }).collect(),
        sections,
    }
}

/// What a table's score is, for its caption.
pub(super) fn score_sentence(m: Metric, eval_episodes: &str) -> String {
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
pub(super) fn steps_text(steps: u64) -> String {
    match steps {
        s if s >= 1_000_000 && s % 1_000_000 == 0 => format!("{}M", s / 1_000_000),
        s if s >= 1_000 && s % 1_000 == 0 => format!("{}k", s / 1_000),
        s => s.to_string(),
    }
}

/// A list of values in words: `a`, `a and b`, `a, b and c`.
pub(super) fn in_words(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [a] => a.clone(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}

/// A table's caption: the experiment file's, then what the numbers are — the
/// score, the training budget and the seeds — read from the runs it shows;
/// beside the paper's numbers, whether ours are at a smaller budget than the
/// experiment's full profile (the suite's stand-in for the paper's).
pub(super) fn table_caption(exp: &Experiment, spec: &TableSpec, data: &TableData<'_>, beside_paper: bool) -> String {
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
    let mut per_cell: BTreeMap<Key, usize> = BTreeMap::new();
    for r in &runs {
        *per_cell.entry(Key::of(&r.spec)).or_default() += 1;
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
    let full = exp.file.defaults.steps;
    let budget = if beside_paper && distinct(&|r| r.spec.steps).iter().any(|&s| s < full) {
        format!(
            " Ours at {steps} steps; the paper states no budget (this experiment's full profile assumes {}, the field's usual one): the budgets may differ.",
            steps_text(full)
        )
    } else {
        String::new()
    };
    format!("{caption}. {}. {steps} training steps; {seeds}.{budget}", score_sentence(spec.metric, &episodes))
}
