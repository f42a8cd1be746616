//! The tables that compare regularisers across seeds: the probability of
//! improvement after each comparison, and rliable's aggregates across tasks.
use envs::TaskId;

use crate::agents::AlgorithmKind;
use crate::config::{Experiment, Metric, TableSpec};
use crate::regularisers::RegulariserKind;

use super::aggregate::{Samples, values_of};
use super::table::{Cell, ColumnGroup, Table};
use super::tables::{TableData, is_smoothness, method_label, table_columns, table_groups, table_rows};
use super::{collapse, stats};

/// Two cells' per-seed values, signed so that higher is better.
type SignedPair = (Vec<f64>, Vec<f64>);

/// The regulariser pairs whose probability of improvement a table reports:
/// each method against those it names ([`RegulariserKind::compared_with`]),
/// the last registered first.
pub(super) fn improvement_pairs() -> Vec<(RegulariserKind, RegulariserKind)> {
    RegulariserKind::ALL.iter().rev().flat_map(|&x| x.compared_with().iter().map(move |&y| (x, y))).collect()
}

/// How a probability-of-improvement cell is marked, for captions.
const PROBABILITY_BOLD: &str = "bold where the stratified permutation test tells P from ½ (p < 0.05; three seeds against three on one task \
                                cannot: its smallest p is 0.1, and the bootstrap interval, which excludes ½ whenever the seeds do not overlap, \
                                is no test at that count)";

/// `P(x better than y)` (signed values: higher is better) with its
/// stratified-bootstrap interval, bold where the stratified permutation test
/// gives p < [`stats::SIGNIFICANCE`]: at three seeds a side the bootstrap
/// interval excludes ½ whenever one task's seeds do not overlap, which
/// exchangeable seeds do one time in ten.
fn probability_cell(x: &[Vec<f64>], y: &[Vec<f64>]) -> Cell {
    let e = stats::paired_estimate(x, y, stats::probability_of_improvement);
    Cell { text: format!("{:.2} [{:.2}, {:.2}]", e.point, e.low, e.high), bold: stats::permutation_p(x, y) < stats::SIGNIFICANCE, tied: false }
}

/// rliable's probability of improvement for the table's metric, per task and
/// over all the table's tasks, with 95 % stratified-bootstrap intervals.
/// "Better" follows the metric: higher reward, lower fluctuation. Bold by
/// [`probability_cell`]. With several algorithms, also over all of them:
/// per task (each algorithm one of rliable's tasks) and over every algorithm ×
/// task cell. `None` when the table has fewer than two regularisers.
pub fn build_improvement_table(exp: &Experiment, spec: &TableSpec, data: &TableData<'_>) -> Option<Table> {
    let name = &exp.file.experiment;
    let groups = table_groups(exp, spec);
    let task_columns = table_columns(exp, spec);
    let tasks: Vec<TaskId> = task_columns.iter().map(|(t, _)| *t).collect();
    let sign = if spec.higher_is_better { 1.0 } else { -1.0 };
    let samples_in = |group: &str, task: TaskId, alg: AlgorithmKind, reg: RegulariserKind| -> Option<&Samples> {
        data.samples
            .iter()
            .find(|(k, _)| k.experiment == *name && k.group == group && k.task == task && k.algorithm == alg && k.regulariser == reg)
            .map(|(_, s)| s)
    };
    // A column group's task has values in the first row section only (as in `build_table`).
    let samples = |group: &str, task: TaskId, alg: AlgorithmKind, reg: RegulariserKind| -> Option<&Samples> {
        match task_columns.iter().find(|(t, _)| *t == task).and_then(|c| c.1.as_ref()) {
            None => samples_in(group, task, alg, reg),
            Some(sources) if group == spec.group => sources.iter().find_map(|g| samples_in(g, task, alg, reg)),
            Some(_) => None,
        }
    };
    let best_rewards: Vec<f64> =
        tasks.iter().map(|t| collapse::best_mean_reward(table_rows(&groups).into_iter().filter_map(|(g, alg, reg)| samples(g, *t, alg, reg)))).collect();
    /// Why a comparison is not reported.
    enum Missing {
        NoRuns,
        FewSeeds,
        Collapsed,
    }
    /// One algorithm's comparison per task: both sides' values, or why there are none.
    type PerTask = Vec<Result<SignedPair, Missing>>;
    let text = |m: &Missing| match m {
        Missing::NoRuns => "–",
        Missing::FewSeeds => "– (< 3 seeds)",
        Missing::Collapsed => "– (collapsed)",
    };
    let mut sections = Vec::new();
    for (group_name, group) in &groups {
        // Each pair's per-task values for every algorithm, for the rows over all algorithms.
        let mut by_pair: Vec<((RegulariserKind, RegulariserKind), Vec<PerTask>)> = Vec::new();
        for alg in &group.algorithms {
            let mut rows = Vec::new();
            for (x, y) in improvement_pairs() {
                if !group.regularisers.contains(&x) || !group.regularisers.contains(&y) {
                    continue;
                }
                // Per task: both sides' signed values, or why the comparison is left out.
                let per_task: PerTask = tasks
                    .iter()
                    .zip(&best_rewards)
                    .map(|(t, &best)| {
                        let (Some(sx), Some(sy)) = (samples(group_name, *t, *alg, x), samples(group_name, *t, *alg, y)) else {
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
                        Ok((xs, ys)) => probability_cell(std::slice::from_ref(xs), std::slice::from_ref(ys)),
                        Err(m) => Cell::plain(text(m)),
                    })
                    .collect();
                let all: Vec<(Vec<f64>, Vec<f64>)> = per_task.iter().filter_map(|p| p.as_ref().ok().cloned()).collect();
                match by_pair.iter_mut().find(|(p, _)| *p == (x, y)) {
                    Some((_, algs)) => algs.push(per_task),
                    None => by_pair.push(((x, y), vec![per_task])),
                }
                if all.is_empty() {
                    continue;
                }
                cells.push(if all.len() == tasks.len() && tasks.len() > 1 {
                    let (xs, ys): (Vec<Vec<f64>>, Vec<Vec<f64>>) = all.into_iter().unzip();
                    probability_cell(&xs, &ys)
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
        // Over all algorithms: per task, each algorithm one of rliable's tasks; then every algorithm × task cell.
        if group.algorithms.len() > 1 {
            let mut rows = Vec::new();
            for ((x, y), algs) in &by_pair {
                let over = |cells: Vec<&Result<SignedPair, Missing>>| -> Cell {
                    let pairs: Option<Vec<&SignedPair>> = cells.into_iter().map(|c| c.as_ref().ok()).collect();
                    match pairs {
                        Some(pairs) if algs.len() == group.algorithms.len() => {
                            let (xs, ys): (Vec<Vec<f64>>, Vec<Vec<f64>>) = pairs.into_iter().cloned().unzip();
                            probability_cell(&xs, &ys)
                        }
                        _ => Cell::plain("–"),
                    }
                };
                let mut cells: Vec<Cell> = (0..tasks.len()).map(|t| over(algs.iter().map(|a| &a[t]).collect())).collect();
                cells.push(if tasks.len() > 1 { over(algs.iter().flatten().collect()) } else { Cell::plain("–") });
                if cells.iter().all(|c| c.text == "–") {
                    continue;
                }
                let mut label = format!("all algorithms: P({} better than {})", x.paper_label(), y.paper_label());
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
    let mut columns: Vec<ColumnGroup> = tasks.iter().map(|t| ColumnGroup { title: t.paper_label().to_owned(), columns: vec!["P".into()] }).collect();
    columns.push(ColumnGroup { title: "all tasks".into(), columns: vec!["P".into()] });
    let better = if spec.higher_is_better { "higher" } else { "lower" };
    Some(Table {
        caption: format!(
            "Probability of improvement, {} ({better} is better), with 95 % stratified-bootstrap intervals; {PROBABILITY_BOLD}",
            metric_name(spec.metric)
        ),
        label: format!("tab:{}_improvement", spec.name),
        row_header: "Comparison".into(),
        groups: columns,
        sections,
    })
}

/// rliable's aggregates across the table's tasks, per algorithm and
/// regulariser of its first group: IQM and mean of the normalised values
/// (`aggregate_normaliser`), with 95 % stratified-bootstrap intervals; with
/// several algorithms, also per regulariser over every algorithm × task cell
/// (each cell one of rliable's tasks). Only rows with runs on every task.
pub fn build_aggregate_table(exp: &Experiment, spec: &TableSpec, data: &TableData<'_>) -> Option<Table> {
    let scale = spec.aggregate_normaliser?;
    let name = &exp.file.experiment;
    let (group_name, group) = table_groups(exp, spec).into_iter().next()?;
    let group = &group;
    let tasks: Vec<TaskId> = group.tasks.iter().map(|t| t.value).collect();
    // One algorithm's normalised values per task, if it has runs on every task.
    let scores = |alg: AlgorithmKind, reg: RegulariserKind| -> Option<Vec<Vec<f64>>> {
        tasks
            .iter()
            .map(|t| {
                data.samples
                    .iter()
                    .find(|(k, _)| k.experiment == *name && k.group == group_name && k.task == *t && k.algorithm == alg && k.regulariser == reg)
                    .map(|(_, s)| values_of(s, spec.metric).iter().map(|v| v * scale).collect())
            })
            .collect()
    };
    let cell = |e: stats::Estimate| Cell::plain(format!("{:.3} [{:.3}, {:.3}]", e.point, e.low, e.high));
    // The optimality gap reads scores normalised so that 1 is the best possible: rewards only.
    let gap = spec.higher_is_better;
    let estimates = |scores: &[Vec<f64>]| {
        let mut cells = vec![cell(stats::estimate(scores, stats::aggregate_iqm)), cell(stats::estimate(scores, stats::aggregate_mean))];
        if gap {
            cells.push(cell(stats::estimate(scores, stats::aggregate_optimality_gap)));
        }
        cells
    };
    let several = group.algorithms.len() > 1;
    let mut rows = Vec::new();
    for alg in &group.algorithms {
        for reg in &group.regularisers {
            let Some(scores) = scores(*alg, *reg) else { continue };
            let label = if several { format!("{} - {}", alg.paper_label(), reg.paper_label()) } else { reg.paper_label().to_owned() };
            rows.push((label, estimates(&scores)));
        }
    }
    if rows.is_empty() {
        return None;
    }
    let mut sections = vec![rows];
    // Over every algorithm × task cell at once (each cell a task of rliable's), where every algorithm has runs on every task.
    if several {
        let all: Vec<(String, Vec<Cell>)> = group
            .regularisers
            .iter()
            .filter_map(|reg| {
                let cells: Option<Vec<Vec<Vec<f64>>>> = group.algorithms.iter().map(|alg| scores(*alg, *reg)).collect();
                Some((format!("all algorithms - {}", reg.paper_label()), estimates(&cells?.concat())))
            })
            .collect();
        if !all.is_empty() {
            sections.push(all);
        }
    }
    let over = if several {
        format!("{} tasks per algorithm, and over all {} algorithm × task cells", tasks.len(), tasks.len() * group.algorithms.len())
    } else {
        format!("{} tasks", tasks.len())
    };
    Some(Table {
        caption: format!(
            "{}: aggregates over {over} of the values × {scale} (rliable: IQM, mean{}, 95 % stratified-bootstrap intervals)",
            metric_name(spec.metric),
            if gap { " and optimality gap, the mean shortfall below 1 (lower is better)" } else { "" },
        ),
        label: format!("tab:{}_aggregate", spec.name),
        row_header: "Method".into(),
        groups: ["IQM", "mean", "optimality gap"][..if gap { 3 } else { 2 }]
            .iter()
            .map(|t| ColumnGroup { title: (*t).into(), columns: vec!["ours".into()] })
            .collect(),
        sections,
    })
}

/// The leaderboard of a `score` table's rows (every method of its groups):
/// the IQM over the tasks of the best returns × `aggregate_normaliser`, and
/// rliable's probability that the method improves on its algorithm's Vanilla
/// (of the table's first group) in reward, in action fluctuation and in Sm,
/// over the tasks, each with its 95 % stratified-bootstrap interval; then
/// the cost model's FLOPs per update relative to Vanilla's. A row needs runs
/// on every task; a probability, 3 seeds a side on every task and, for
/// smoothness, no collapsed run. `None` unless the spec asks for one.
pub fn build_leaderboard(exp: &Experiment, spec: &TableSpec, data: &TableData<'_>) -> Option<Table> {
    let scale = spec.aggregate_normaliser.filter(|_| spec.leaderboard && spec.metric == Metric::Score)?;
    let name = &exp.file.experiment;
    let groups = table_groups(exp, spec);
    let tasks: Vec<TaskId> = exp.file.groups.get(&spec.group)?.tasks.iter().map(|t| t.value).collect();
    let samples = |group: &str, task: TaskId, alg: AlgorithmKind, reg: RegulariserKind| -> Option<&Samples> {
        data.samples
            .iter()
            .find(|(k, _)| k.experiment == *name && k.group == group && k.task == task && k.algorithm == alg && k.regulariser == reg)
            .map(|(_, s)| s)
    };
    let best_rewards: Vec<f64> =
        tasks.iter().map(|t| collapse::best_mean_reward(table_rows(&groups).into_iter().filter_map(|(g, alg, reg)| samples(g, *t, alg, reg)))).collect();
    let interval = |e: stats::Estimate, decimals: usize| format!("{:.decimals$} [{:.decimals$}, {:.decimals$}]", e.point, e.low, e.high);
    let mut sections = Vec::new();
    for (group_name, group) in &groups {
        let mut rows = Vec::new();
        for alg in &group.algorithms {
            for reg in &group.regularisers {
                let Some(cells) = tasks.iter().map(|t| samples(group_name, *t, *alg, *reg)).collect::<Option<Vec<&Samples>>>() else { continue };
                let vanilla: Option<Vec<&Samples>> = tasks.iter().map(|t| samples(&spec.group, *t, *alg, RegulariserKind::Vanilla)).collect();
                let reward: Vec<Vec<f64>> = cells.iter().map(|s| s.score.iter().map(|v| v * scale).collect()).collect();
                let mut row = vec![Cell::plain(interval(stats::estimate(&reward, stats::aggregate_iqm), 3))];
                // P(this method better than Vanilla) on `metric`, signed so that higher is better.
                for (metric, sign) in [(Metric::Score, 1.0), (Metric::Fluctuation, -1.0), (Metric::Smoothness, -1.0)] {
                    let cell = match &vanilla {
                        _ if *reg == RegulariserKind::Vanilla => Cell::plain("–"),
                        None => Cell::plain("– (no Vanilla)"),
                        Some(v) if cells.iter().chain(v).any(|s| s.seeds.len() < stats::MIN_SEEDS_TO_SEPARATE) => Cell::plain("– (< 3 seeds)"),
                        Some(v)
                            if is_smoothness(metric)
                                && cells.iter().chain(v).zip(best_rewards.iter().cycle()).any(|(s, &best)| collapse::collapsed_runs(s, best) > 0) =>
                        {
                            Cell::plain("– (collapsed)")
                        }
                        Some(v) => {
                            let signed =
                                |c: &[&Samples]| -> Vec<Vec<f64>> { c.iter().map(|s| values_of(s, metric).iter().map(|x| sign * x).collect()).collect() };
                            probability_cell(&signed(&cells), &signed(v))
                        }
                    };
                    row.push(cell);
                }
                // The cost model's FLOPs per update, relative to Vanilla's, on this row's runs.
                let ratios: Vec<f64> = data
                    .runs
                    .iter()
                    .filter(|r| {
                        r.spec.experiment == *name && r.spec.group == *group_name && r.spec.algorithm.kind() == *alg && r.spec.regulariser.kind() == *reg
                    })
                    .map(|r| {
                        let shape = r.spec.task.shape();
                        let vanilla = crate::config::RunSpec { regulariser: crate::regularisers::RegulariserConfig::Vanilla, ..r.spec.clone() };
                        crate::cost::update_flops(&r.spec, shape.obs_dim, shape.act_dim) / crate::cost::update_flops(&vanilla, shape.obs_dim, shape.act_dim)
                    })
                    .collect();
                row.push(Cell::plain(if ratios.is_empty() { "–".to_owned() } else { format!("{:.2}×", stats::mean(&ratios)) }));
                rows.push((method_label(group, *alg, *reg, group.algorithms.len() == 1, groups.len() > 1), row));
            }
        }
        if !rows.is_empty() {
            sections.push(rows);
        }
    }
    if sections.is_empty() {
        return None;
    }
    let column = |title: &str, what: &str| ColumnGroup { title: title.into(), columns: vec![what.into()] };
    Some(Table {
        caption: format!(
            "Leaderboard over the {} tasks: the IQM of the best returns × {scale}; rliable's probability that the method improves on its \
             algorithm's Vanilla in reward, and in smoothness by the action fluctuation and by Sm (lower is smoother), with 95 % stratified-bootstrap \
             intervals (3 seeds a side on every task, no collapsed run for smoothness), {PROBABILITY_BOLD}; the cost model's FLOPs per update \
             relative to Vanilla's",
            tasks.len()
        ),
        label: format!("tab:{}_leaderboard", spec.name),
        row_header: "Method".into(),
        groups: vec![
            column("reward", "IQM"),
            column("P(better reward)", "over Vanilla"),
            column("P(smoother)", "fluctuation"),
            column("P(smoother)", "Sm"),
            column("cost", "per update"),
        ],
        sections,
    })
}

pub(super) fn metric_name(m: Metric) -> &'static str {
    match m {
        Metric::Score => "average reward",
        Metric::Fluctuation => "action fluctuation",
        Metric::Smoothness => "smoothness Sm",
        Metric::ScoreOnFreshSeeds => "the best policy's reward on fresh episodes",
        Metric::FinalScore => "final reward",
    }
}
