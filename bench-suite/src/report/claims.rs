//! The claims audit: the paper's sentences as checkable statements about its
//! tables (`reports/paper/claims.yaml`), each checked against the paper's own
//! numbers and against ours.
//!
//! Against the paper's numbers a claim is checked on the means it prints.
//! Against ours it is checked with the intervals, one of four verdicts per
//! cell: it *holds* where Welch's 95 % interval of the difference excludes 0,
//! *does not hold* where it excludes 0 the other way, is *not told apart*
//! where it includes 0 with `MIN_SEEDS_TO_SEPARATE` seeds or more on each
//! side, and has *too few seeds* otherwise — the rule the tables' bold
//! follows.
use std::collections::HashMap;
use std::path::Path;

use anyhow::Context;
use serde::Deserialize;

use super::aggregate::values_of;
use super::aggregate::{Key, Samples};
use super::paper::PaperValue;
use super::table::TextTable;
use super::{collapse, labels, stats};
use crate::agents::AlgorithmKind;
use crate::config::{Experiment, Metric, TableSpec};

/// What a claim says about a table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ClaimKind {
    /// `regulariser` has the best value of every column (task) of every algorithm.
    Best,
    /// `regulariser` has the worst value of every column.
    Worst,
    /// `regulariser` is better than `than` in every column.
    Better,
    /// Across λ_T (a `by_lambda_t` table), the spread of `regulariser`'s means
    /// (largest − smallest) is smaller than that of `than`, in every column.
    LessSensitiveToLambda,
    /// `regulariser` is not worse than `than`: on the paper's numbers, the
    /// means lie within the larger printed spread; on ours, the interval of
    /// the difference lies within the larger spread over seeds (a
    /// non-inferiority test with the paper's rule as its margin).
    Comparable,
    /// `algorithm` is better than each other algorithm of the table, in every
    /// column and for every regulariser (or the one named).
    AlgorithmBetter,
    /// `regulariser` at the smallest λ_T of a `by_lambda_t` table is better
    /// than at the largest.
    LowerLambdaBetter,
    /// `regulariser` at the smallest λ_T is worse than at the largest.
    LowerLambdaWorse,
}

/// How many of a claim's cells must hold for it to hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantifier {
    /// Every cell (the paper: "clearly", "consistently", "in all tasks").
    #[default]
    Every,
    /// More than half of them (the paper: "generally").
    Most,
}

/// One of the paper's claims.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Claim {
    /// The paper's sentence, quoted.
    pub sentence: String,
    /// Where it is (e.g. "§IV-B").
    pub section: String,
    /// The suite table whose cells decide it.
    pub table: String,
    /// Restrict to these tasks (default: every task of the table).
    #[serde(default)]
    pub tasks: Vec<String>,
    /// What it says.
    pub kind: ClaimKind,
    /// Of how many cells (default: every).
    #[serde(default)]
    pub quantifier: Quantifier,
    /// The regulariser it is about (`algorithm_better`: the one compared;
    /// none: every regulariser of the table).
    #[serde(default)]
    pub regulariser: String,
    /// The algorithm it is about (`algorithm_better`).
    #[serde(default)]
    pub algorithm: Option<String>,
    /// The regulariser it is compared with (`better`, `less_sensitive_to_lambda`).
    #[serde(default)]
    pub than: Option<String>,
    /// Check the claim under another form of the smoothness loss: the
    /// regularised cells (CAPS's, Grad-CAPS's) come from this group of the
    /// table's experiment, Vanilla's from the table's own group (default:
    /// every cell from the table's groups).
    #[serde(default)]
    pub regularised_group: Option<String>,
}

/// `reports/paper/claims.yaml`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClaimsFile {
    /// The claims, in the paper's order.
    pub claims: Vec<Claim>,
}

/// Reads the claims file, if there is one.
pub fn load(path: &Path) -> anyhow::Result<Vec<Claim>> {
    if !path.exists() {
        return Ok(Vec::new());
    }
    let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let file: ClaimsFile = serde_saphyr::from_str(&text).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    Ok(file.claims)
}

/// The verdict on one claim from one source.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// "holds", "does not hold", "not told apart", "too few seeds", "no numbers".
    pub outcome: &'static str,
    /// The counts of the cells' verdicts and the cell that decides it, as text.
    pub evidence: String,
    /// Every cell: its verdict and its numbers (the audit's appendix).
    pub cells: Vec<(&'static str, String)>,
    /// The cell the evidence names, by its index in `cells`.
    pub deciding: Option<usize>,
    /// The deciding cell's effect: the difference the claim is about, with
    /// its 95 % interval where each side has the seeds for one (ours only).
    pub effect: Option<String>,
}

fn verdict(outcome: &'static str, evidence: Vec<String>) -> Verdict {
    Verdict { outcome, evidence: evidence.join("; "), cells: Vec::new(), deciding: None, effect: None }
}

/// A cell's verdict where a side has fewer than `MIN_SEEDS_TO_SEPARATE` seeds.
const TOO_FEW_SEEDS: &str = "too few seeds";

/// Combines per-cell outcomes by the claim's quantifier. `Every`: any
/// failure fails, else any undecided cell leaves it undecided. `Most`: more
/// than half holding holds, half or more failing fails, else undecided.
/// Undecided is *not told apart* where a cell with the seeds for it
/// included 0, else *too few seeds*. The evidence gives the count of each
/// verdict, then the first cell of the kind that decides it; every cell goes
/// to the appendix ([`Verdict::cells`]).
fn combine(quantifier: Quantifier, outcomes: &[&'static str], evidence: Vec<String>) -> Verdict {
    if outcomes.is_empty() {
        return verdict("no numbers", evidence);
    }
    let n = outcomes.len();
    let count = |o: &str| outcomes.iter().filter(|x| **x == o).count();
    let (holds, fails, apart) = (count("holds"), count("does not hold"), count("not told apart"));
    // Undecided: "not told apart" where a cell with the seeds included 0, else "too few seeds".
    let undecided = if apart > 0 { "not told apart" } else { TOO_FEW_SEEDS };
    let o = match quantifier {
        Quantifier::Every if fails > 0 => "does not hold",
        Quantifier::Every if holds < n => undecided,
        Quantifier::Every => "holds",
        Quantifier::Most if 2 * holds > n => "holds",
        Quantifier::Most if 2 * fails >= n => "does not hold",
        Quantifier::Most => undecided,
    };
    let deciding = if o == "holds" && quantifier == Quantifier::Most { "does not hold" } else { o };
    let cells: Vec<(&'static str, String)> = outcomes.iter().copied().zip(evidence).collect();
    // The counts, then the first cell of the deciding kind; every cell is in the appendix.
    let mut counts = format!("{holds} of {n} cells hold");
    for (k, what) in [(fails, "fail"), (apart, "not told apart"), (count(TOO_FEW_SEEDS), TOO_FEW_SEEDS)] {
        if k > 0 {
            counts += &format!(", {k} {what}");
        }
    }
    let first_at = cells.iter().position(|(x, _)| *x == deciding);
    let first = first_at.map(|k| cells[k].1.clone());
    let (evidence, named) = match (o, quantifier, first) {
        ("holds", Quantifier::Most, Some(cell)) => (format!("{counts}; not: {cell}"), first_at),
        ("holds", Quantifier::Most, None) => (counts, Some(0)),
        ("holds", _, _) if n == 1 => (cells[0].1.clone(), Some(0)),
        ("holds", _, _) => (format!("{counts}; e.g. {}", cells[0].1), Some(0)),
        ("does not hold", _, Some(cell)) => (format!("{counts}; fail: {cell}"), first_at),
        (_, _, Some(cell)) => (format!("{counts}; {o}: {cell}"), first_at),
        (_, _, None) => (counts, None),
    };
    Verdict { outcome: o, evidence, cells, deciding: named, effect: None }
}

fn better_sign(spec: &TableSpec) -> f64 {
    if spec.higher_is_better { 1.0 } else { -1.0 }
}

/// The claim against the paper's printed means.
pub fn check_paper(claim: &Claim, spec: &TableSpec, tasks: &[String], paper: &[&PaperValue]) -> Verdict {
    let sign = better_sign(spec);
    let mut outcomes = Vec::new();
    let mut evidence = Vec::new();
    let reg = claim.regulariser.as_str();
    if matches!(claim.kind, ClaimKind::LessSensitiveToLambda | ClaimKind::LowerLambdaBetter | ClaimKind::LowerLambdaWorse) {
        return verdict("no numbers", vec!["the paper shows the ablation as a figure only".into()]);
    }
    // A table at another budget than the paper's may name the paper's table it stands beside.
    let table = spec.paper_table.as_deref().unwrap_or(&spec.name);
    // The paper's rows of the algorithms the table shows.
    let shown = |alg: &str| spec.algorithms.as_ref().is_none_or(|only| only.iter().any(|a| a.name() == alg));
    let mut algorithms: Vec<&str> = paper.iter().filter(|p| p.table == table && shown(&p.algorithm)).map(|p| p.algorithm.as_str()).collect();
    algorithms.sort();
    algorithms.dedup();
    if claim.kind == ClaimKind::AlgorithmBetter {
        let Some(me) = claim.algorithm.as_deref() else { return verdict("no numbers", vec!["the claim names no algorithm".into()]) };
        let mut regularisers: Vec<&str> = Vec::new();
        for p in paper.iter().filter(|p| p.table == table && (reg.is_empty() || p.regulariser == reg)) {
            if !regularisers.contains(&p.regulariser.as_str()) {
                regularisers.push(&p.regulariser);
            }
        }
        for task in tasks {
            for r in &regularisers {
                let row: Vec<&PaperValue> = paper.iter().copied().filter(|p| p.table == table && &p.task == task && p.regulariser == *r).collect();
                let Some(mine) = row.iter().find(|p| p.algorithm == me) else { continue };
                let ok = row.iter().all(|p| p.algorithm == me || sign * mine.mean > sign * p.mean);
                outcomes.push(if ok { "holds" } else { "does not hold" });
                let cells: Vec<String> = row.iter().map(|p| format!("{} {}", p.algorithm.to_uppercase(), p.mean)).collect();
                evidence.push(format!("{} {}: {}", labels::task_label(task), labels::short_label(r), cells.join(", ")));
            }
        }
        return combine(claim.quantifier, &outcomes, evidence);
    }
    for alg in algorithms {
        for task in tasks {
            let column: Vec<&PaperValue> = paper.iter().copied().filter(|p| p.table == table && p.algorithm == alg && &p.task == task).collect();
            let Some(mine) = column.iter().find(|p| p.regulariser == reg) else { continue };
            let than = column.iter().find(|p| Some(&p.regulariser) == claim.than.as_ref());
            let ok = match claim.kind {
                ClaimKind::Better => match than {
                    Some(o) => sign * mine.mean > sign * o.mean,
                    None => continue,
                },
                // Within the larger printed spread, or better; without spreads, nothing to judge by.
                ClaimKind::Comparable => match (than, mine.std) {
                    (Some(o), Some(sd)) => sign * (mine.mean - o.mean) >= -sd.max(o.std.unwrap_or(0.0)),
                    _ => continue,
                },
                ClaimKind::Best => column.iter().all(|p| p.regulariser == reg || sign * mine.mean > sign * p.mean),
                _ => column.iter().all(|p| p.regulariser == reg || sign * mine.mean < sign * p.mean),
            };
            outcomes.push(if ok { "holds" } else { "does not hold" });
            let cells: Vec<String> = column
                .iter()
                .map(|p| match (claim.kind, p.std) {
                    (ClaimKind::Comparable, Some(sd)) => format!("{} {} ± {sd}", labels::short_label(&p.regulariser), p.mean),
                    _ => format!("{} {}", labels::short_label(&p.regulariser), p.mean),
                })
                .collect();
            evidence.push(format!("{}{}: {}", alg_prefix(alg), labels::task_label(task), cells.join(", ")));
        }
    }
    combine(claim.quantifier, &outcomes, evidence)
}

fn alg_prefix(alg: &str) -> String {
    if alg == "sac" { String::new() } else { format!("{} ", alg.to_uppercase()) }
}

/// A claim in a few words, from what it is checked as: "Grad-CAPS best in
/// reward, every cell".
fn statement(claim: &Claim, spec: &TableSpec) -> String {
    let who = labels::short_label(&claim.regulariser);
    let than = claim.than.as_deref().map(labels::short_label).unwrap_or_default();
    let what = match claim.kind {
        ClaimKind::Best => format!("{who} best"),
        ClaimKind::Worst => format!("{who} worst"),
        ClaimKind::Better => format!("{who} better than {than}"),
        ClaimKind::Comparable => format!("{who} not worse than {than}"),
        ClaimKind::AlgorithmBetter => {
            let alg = claim.algorithm.as_deref().unwrap_or_default().to_uppercase();
            if claim.regulariser.is_empty() {
                format!("{alg} better than the other algorithms")
            } else {
                format!("{alg} better than the other algorithms, {who}")
            }
        }
        ClaimKind::LessSensitiveToLambda => format!("{who} less sensitive to λ_T than {than}"),
        ClaimKind::LowerLambdaBetter => format!("{who} better at the smallest λ_T than at the largest"),
        ClaimKind::LowerLambdaWorse => format!("{who} worse at the smallest λ_T than at the largest"),
    };
    let measure = match spec.metric {
        Metric::Fluctuation | Metric::Smoothness => "smoothness",
        _ => "reward",
    };
    let cells = match claim.quantifier {
        Quantifier::Every => "every cell",
        Quantifier::Most => "most cells",
    };
    let tasks =
        if claim.tasks.is_empty() { String::new() } else { format!(", {}", claim.tasks.iter().map(|t| labels::task_label(t)).collect::<Vec<_>>().join(", ")) };
    format!("{what} in {measure}, {cells}{tasks}")
}

/// The claim against our runs, with intervals.
pub fn check_ours(claim: &Claim, exp: &Experiment, spec: &TableSpec, tasks: &[String], samples: &HashMap<Key, Samples>) -> Verdict {
    let name = &exp.file.experiment;
    let sign = better_sign(spec);
    let metric = spec.metric;
    // A task of a column group (the Gym table's Car Racing) has its runs there.
    let in_table = |group: &str| group == spec.group || spec.column_groups.iter().any(|g| g == group);
    // Under another form of the loss, the regularised cells come from that form's group.
    let form = claim.regularised_group.as_deref();
    let in_cell_group = |group: &str, reg: &str| match form {
        Some(g) if reg != "vanilla" => group == g,
        _ => in_table(group),
    };
    // The table's rows: its `algorithms` filter's, if it has one.
    let shown = |alg: AlgorithmKind| spec.algorithms.as_ref().is_none_or(|a| a.contains(&alg));
    // On a smoothness metric a cell with a collapsed run is left out (and named in the evidence).
    let smoothness = matches!(metric, Metric::Fluctuation | Metric::Smoothness);
    let best_reward = |task: &str| {
        collapse::best_mean_reward(
            samples
                .iter()
                .filter(|(k, _)| k.experiment == *name && in_cell_group(&k.group, k.regulariser.name()) && k.task.name() == task && shown(k.algorithm))
                .map(|(_, s)| s),
        )
    };
    let left_out: std::cell::RefCell<Vec<String>> = std::cell::RefCell::new(Vec::new());
    let cell = |task: &str, alg: &str, reg: &str| -> Option<Vec<f64>> {
        let s = samples
            .iter()
            .find(|(k, _)| {
                k.experiment == *name && in_cell_group(&k.group, reg) && k.task.name() == task && k.algorithm.name() == alg && k.regulariser.name() == reg
            })
            .map(|(_, s)| s)?;
        if smoothness && collapse::collapsed_runs(s, best_reward(task)) > 0 {
            let text = format!("{}{} {}", alg_prefix(alg), labels::task_label(task), labels::short_label(reg));
            let mut left = left_out.borrow_mut();
            if !left.contains(&text) {
                left.push(text);
            }
            return None;
        }
        Some(values_of(s, metric).to_vec())
    };
    let Some(group) = exp.file.groups.get(&spec.group).map(|g| super::tables::table_group(g, spec)) else { return verdict("no numbers", vec![]) };
    let mut outcomes = Vec::new();
    let mut evidence = Vec::new();
    // Per cell, the difference the claim is about (`x − y`, in the table's units).
    let mut effects: Vec<String> = Vec::new();
    // Where Welch's interval of `x − y`, turned the claim's way (above 0: `x`
    // better), lies against `threshold`: wholly above it holds, wholly below
    // does not, across it is not told apart. As the tables bold: with fewer
    // than `MIN_SEEDS_TO_SEPARATE` seeds on a side, seeds that merely do not
    // overlap decide nothing.
    let against = |x: &[f64], y: &[f64], threshold: f64| -> &'static str {
        if x.len() < stats::MIN_SEEDS_TO_SEPARATE || y.len() < stats::MIN_SEEDS_TO_SEPARATE {
            return TOO_FEW_SEEDS;
        }
        let d = stats::difference_of_means(x, y);
        let (lo, hi) = if sign > 0.0 { (d.low, d.high) } else { (-d.high, -d.low) };
        if lo > threshold {
            "holds"
        } else if hi < threshold {
            "does not hold"
        } else {
            "not told apart"
        }
    };
    // `x` better than `y`.
    let compare = |x: &[f64], y: &[f64]| against(x, y, 0.0);
    // `x` not worse than `y`, by the rule the paper's numbers are read by: worse by no
    // more than the larger of the two spreads (here the seeds' population std, as the
    // tables print it). At three seeds a side the interval is about 2.8 of those
    // spreads wide each way, so equal means are not told apart: three seeds cannot
    // show two methods comparable, only one clearly not worse.
    let not_worse = |x: &[f64], y: &[f64]| against(x, y, -stats::population_std(x).max(stats::population_std(y)));
    let d = spec.decimals;
    let fmt = |v: &[f64]| format!("{:.d$}", stats::mean(v) * spec.scale);
    // "Grad-CAPS − Vanilla: −0.80 [−1.41, −0.19]": Welch's interval where each side has the seeds.
    let effect = |what: String, x: &[f64], y: &[f64]| -> String {
        let e = stats::difference_of_means(x, y);
        // Never "-0.00": a difference that rounds to zero has no sign.
        let v = |z: f64| {
            let t = format!("{:.d$}", z * spec.scale);
            if t.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') { t.trim_start_matches('-').to_owned() } else { t }
        };
        if x.len() < stats::MIN_SEEDS_TO_SEPARATE || y.len() < stats::MIN_SEEDS_TO_SEPARATE {
            format!("{what}: {} (no interval: fewer than {} seeds a side)", v(e.point), stats::MIN_SEEDS_TO_SEPARATE)
        } else {
            format!("{what}: {} [{}, {}]", v(e.point), v(e.low), v(e.high))
        }
    };
    // Of the other cells, the one closest to `x` in the claim's direction (the runner-up of a "best").
    let closest = |x: &[f64], others: &[(String, Vec<f64>)]| -> Option<(String, Vec<f64>)> {
        others.iter().min_by(|a, b| (sign * (stats::mean(x) - stats::mean(&a.1))).total_cmp(&(sign * (stats::mean(x) - stats::mean(&b.1))))).cloned()
    };
    for alg in &group.algorithms {
        let alg = alg.name();
        // "TD3 Walker: CAPS 31.20": one cell of ours.
        let cell_text = |task: &str, reg: &str, x: &[f64]| format!("{}{}: {} {}", alg_prefix(alg), labels::task_label(task), labels::short_label(reg), fmt(x));
        for task in tasks {
            let (regulariser, than) = (&claim.regulariser, claim.than.as_deref().unwrap_or(""));
            match claim.kind {
                ClaimKind::Better | ClaimKind::Comparable => {
                    let (Some(x), Some(y)) = (cell(task, alg, regulariser), cell(task, alg, than)) else { continue };
                    let few = x.len() < stats::MIN_SEEDS_TO_SEPARATE || y.len() < stats::MIN_SEEDS_TO_SEPARATE;
                    outcomes.push(if claim.kind == ClaimKind::Better { compare(&x, &y) } else { not_worse(&x, &y) });
                    // A probability of improvement only where each side has the seeds for one.
                    let p = if few { String::new() } else { format!(" (P = {:.2})", poi(&x, &y, sign)) };
                    evidence.push(format!("{} vs {} {}{p}", cell_text(task, regulariser, &x), labels::short_label(than), fmt(&y)));
                    effects.push(effect(
                        format!("{}{}, {} − {}", alg_prefix(alg), labels::task_label(task), labels::short_label(regulariser), labels::short_label(than)),
                        &x,
                        &y,
                    ));
                }
                ClaimKind::Best | ClaimKind::Worst => {
                    let Some(x) = cell(task, alg, regulariser) else { continue };
                    let best = claim.kind == ClaimKind::Best;
                    // One outcome per cell: better (or worse) than every other row.
                    let mut column = Vec::new();
                    let mut against = Vec::new();
                    let mut others = Vec::new();
                    for other in group.regularisers.iter().map(|r| r.name()).filter(|r| *r != regulariser.as_str()) {
                        let Some(y) = cell(task, alg, other) else { continue };
                        column.push(if best { compare(&x, &y) } else { compare(&y, &x) });
                        against.push(format!("{} {}", labels::short_label(other), fmt(&y)));
                        others.push((labels::short_label(other).to_owned(), y));
                    }
                    if column.is_empty() {
                        continue;
                    }
                    outcomes.push(combine(Quantifier::Every, &column, vec![String::new(); column.len()]).outcome);
                    evidence.push(format!("{} vs {}", cell_text(task, regulariser, &x), against.join(", ")));
                    // Best: against the runner-up; worst: against the next-worst.
                    let near = if best {
                        closest(&x, &others)
                    } else {
                        others.iter().min_by(|a, b| (sign * stats::mean(&a.1)).total_cmp(&(sign * stats::mean(&b.1)))).cloned()
                    };
                    let (name, y) = near.expect("a cell to compare with");
                    effects.push(effect(format!("{}{}, {} − {name}", alg_prefix(alg), labels::task_label(task), labels::short_label(regulariser)), &x, &y));
                }
                ClaimKind::AlgorithmBetter => {
                    let Some(me) = claim.algorithm.as_deref() else { continue };
                    if alg != me {
                        continue;
                    }
                    for r in group.regularisers.iter().map(|r| r.name()).filter(|r| regulariser.is_empty() || r == regulariser) {
                        let Some(x) = cell(task, me, r) else { continue };
                        let mut row = Vec::new();
                        let mut against = Vec::new();
                        let mut others = Vec::new();
                        for other in group.algorithms.iter().map(|a| a.name()).filter(|a| *a != me) {
                            let Some(y) = cell(task, other, r) else { continue };
                            row.push(compare(&x, &y));
                            against.push(format!("{} {}", other.to_uppercase(), fmt(&y)));
                            others.push((other.to_uppercase(), y));
                        }
                        if row.is_empty() {
                            continue;
                        }
                        let (name, y) = closest(&x, &others).expect("a cell to compare with");
                        effects.push(effect(format!("{} {}, {} − {name}", labels::task_label(task), labels::short_label(r), me.to_uppercase()), &x, &y));
                        outcomes.push(combine(Quantifier::Every, &row, vec![String::new(); row.len()]).outcome);
                        evidence.push(format!(
                            "{} {}: {} {} vs {}",
                            labels::task_label(task),
                            labels::short_label(r),
                            me.to_uppercase(),
                            fmt(&x),
                            against.join(", ")
                        ));
                    }
                }
                ClaimKind::LowerLambdaBetter | ClaimKind::LowerLambdaWorse => {
                    let mut ls: Vec<(f64, Vec<f64>)> = samples
                        .iter()
                        .filter(|(k, _)| {
                            k.experiment == *name
                                && k.group == spec.group
                                && k.task.name() == task
                                && k.algorithm.name() == alg
                                && k.regulariser.name() == regulariser
                        })
                        .filter_map(|(k, s)| Some((k.lambda_t.value()?, values_of(s, metric).to_vec())))
                        .collect();
                    ls.sort_by(|a, b| a.0.total_cmp(&b.0));
                    let (Some(low), Some(high)) = (ls.first(), ls.last()) else { continue };
                    if ls.len() < 2 {
                        continue;
                    }
                    let lower_better = claim.kind == ClaimKind::LowerLambdaBetter;
                    outcomes.push(if lower_better { compare(&low.1, &high.1) } else { compare(&high.1, &low.1) });
                    effects.push(effect(
                        format!("{}{}, {} at λ_T {} − at {}", alg_prefix(alg), labels::task_label(task), labels::short_label(regulariser), low.0, high.0),
                        &low.1,
                        &high.1,
                    ));
                    evidence.push(format!(
                        "{}{}: {} at λ_T {} {} vs at {} {}",
                        alg_prefix(alg),
                        labels::task_label(task),
                        labels::short_label(regulariser),
                        low.0,
                        fmt(&low.1),
                        high.0,
                        fmt(&high.1)
                    ));
                }
                ClaimKind::LessSensitiveToLambda => {
                    let spread_cells = |reg: &str| -> Vec<Vec<f64>> {
                        let mut ls: Vec<(f64, Vec<f64>)> = samples
                            .iter()
                            .filter(|(k, _)| {
                                k.experiment == *name
                                    && k.group == spec.group
                                    && k.task.name() == task
                                    && k.algorithm.name() == alg
                                    && k.regulariser.name() == reg
                            })
                            .filter_map(|(k, s)| Some((k.lambda_t.value()?, values_of(s, metric).to_vec())))
                            .collect();
                        ls.sort_by(|a, b| a.0.total_cmp(&b.0));
                        ls.into_iter().map(|(_, v)| v).collect()
                    };
                    let (x, y) = (spread_cells(regulariser), spread_cells(than));
                    if x.len() < 2 || y.len() < 2 {
                        continue;
                    }
                    // spread(than) − spread(regulariser), each λ_T's seeds resampled.
                    let e = stats::paired_estimate(&y, &x, |a, b| spread(a) - spread(b));
                    outcomes.push(if x.iter().chain(&y).any(|c| c.len() < stats::MIN_SEEDS_TO_SEPARATE) {
                        TOO_FEW_SEEDS
                    } else if e.low > 0.0 {
                        "holds"
                    } else if e.high < 0.0 {
                        "does not hold"
                    } else {
                        "not told apart"
                    });
                    effects.push(format!(
                        "{}{}, spread over λ_T {} − {}: {:.3} [{:.3}, {:.3}] (bootstrap)",
                        alg_prefix(alg),
                        labels::task_label(task),
                        labels::short_label(than),
                        labels::short_label(regulariser),
                        e.point * spec.scale,
                        e.low * spec.scale,
                        e.high * spec.scale
                    ));
                    evidence.push(format!(
                        "{}{}: spread over λ_T {} {:.3} vs {} {:.3} (the second minus the first: [{:.3}, {:.3}])",
                        alg_prefix(alg),
                        labels::task_label(task),
                        labels::short_label(regulariser),
                        spread(&x) * spec.scale,
                        labels::short_label(than),
                        spread(&y) * spec.scale,
                        e.low * spec.scale,
                        e.high * spec.scale
                    ));
                }
            }
        }
    }
    let mut v = combine(claim.quantifier, &outcomes, evidence);
    v.effect = v.deciding.and_then(|k| effects.get(k).cloned());
    let left = left_out.into_inner();
    if !left.is_empty() {
        let sep = if v.evidence.is_empty() { "" } else { "; " };
        v.evidence += &format!("{sep}left out as collapsed (‡): {}", left.join(", "));
    }
    v
}

/// Largest minus smallest of the cells' means.
fn spread(cells: &[Vec<f64>]) -> f64 {
    let means: Vec<f64> = cells.iter().map(|c| stats::mean(c)).collect();
    means.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - means.iter().cloned().fold(f64::INFINITY, f64::min)
}

fn poi(x: &[f64], y: &[f64], sign: f64) -> f64 {
    let s = |v: &[f64]| vec![v.iter().map(|a| sign * a).collect::<Vec<f64>>()];
    stats::probability_of_improvement(&s(x), &s(y))
}

/// Whether two tables are made of the same runs: the same group and further
/// sections (a column group of one, as the Gym table's Car Racing, may be
/// missing from the other, whose cells the claim then lacks).
fn same_runs(a: &TableSpec, b: &TableSpec) -> bool {
    a.group == b.group && a.more_groups == b.more_groups && a.algorithms == b.algorithms
}

/// The training budget and the loss form of a claim's cells: the table's and
/// the claim's `regularised_group`, read from the runs.
pub type Describe<'a> = dyn Fn(&Experiment, &TableSpec, Option<&str>) -> (String, String) + 'a;

/// The audit, as three tables: the summary (a line per claim with its
/// budget, loss form, verdicts and the deciding cell's effect), the audit
/// (each claim checked against the paper's printed means and against our
/// runs, with the evidence) and its appendix (every cell). A claim whose
/// `regularised_group` its table's experiment lacks is an error.
pub fn audit(
    claims: &[Claim],
    specs: &[(&Experiment, &TableSpec)],
    paper: &[&PaperValue],
    samples: &HashMap<Key, Samples>,
    describe: &Describe<'_>,
) -> anyhow::Result<(TextTable, TextTable, TextTable)> {
    let mut rows = Vec::new();
    let mut cell_rows = Vec::new();
    let mut summary_rows = Vec::new();
    for c in claims {
        let Some((exp, spec)) = specs.iter().find(|(_, s)| s.name == c.table) else { continue };
        if let Some(g) = c.regularised_group.as_deref().filter(|g| !exp.file.groups.contains_key(*g)) {
            anyhow::bail!("the claim \"{}\" ({}): regularised_group `{g}` is not a group of experiment `{}`", c.sentence, c.section, exp.file.experiment);
        }
        let tasks: Vec<String> = if c.tasks.is_empty() {
            // The table's columns: its group's tasks, then its column groups' (the Gym table's Car Racing).
            let mut tasks: Vec<String> = Vec::new();
            for g in std::iter::once(&spec.group).chain(&spec.column_groups).filter_map(|g| exp.file.groups.get(g)) {
                for t in &g.tasks {
                    if !tasks.iter().any(|x| x == t.value.name()) {
                        tasks.push(t.value.name().to_owned());
                    }
                }
            }
            tasks
        } else {
            c.tasks.clone()
        };
        let p = check_paper(c, spec, &tasks, paper);
        let o = check_ours(c, exp, spec, &tasks, samples);
        // A claim on the fluctuation is also read by the CAPS paper's Sm, on
        // the experiment's Sm table of the same runs, where it has one.
        let by_sm = (spec.metric == Metric::Fluctuation)
            .then(|| specs.iter().find(|(e, t)| std::ptr::eq(*e, *exp) && t.metric == Metric::Smoothness && same_runs(t, spec)))
            .flatten()
            .map(|(_, sm)| check_ours(c, exp, sm, &tasks, samples));
        let paper_text = if p.evidence.is_empty() { p.outcome.to_owned() } else { format!("{} ({})", p.outcome, p.evidence) };
        for (k, (outcome, cell)) in o.cells.iter().enumerate() {
            let (section, sentence) = if k == 0 { (c.section.clone(), c.sentence.clone()) } else { (String::new(), String::new()) };
            cell_rows.push(vec![section, sentence, (*outcome).to_owned(), cell.clone()]);
        }
        if let Some(sm) = &by_sm {
            for (k, (outcome, cell)) in sm.cells.iter().enumerate() {
                let sentence = if k == 0 { format!("{} [by Sm]", c.sentence) } else { String::new() };
                cell_rows.push(vec![if k == 0 { c.section.clone() } else { String::new() }, sentence, (*outcome).to_owned(), cell.clone()]);
            }
        }
        let sm_outcome = by_sm.as_ref().map_or("–".to_owned(), |v| v.outcome.to_owned());
        let (budget, form) = describe(exp, spec, c.regularised_group.as_deref());
        let check = (c.table.clone(), c.regularised_group.clone());
        summary_rows.push((
            check,
            vec![
                c.section.clone(),
                statement(c, spec),
                budget,
                form,
                p.outcome.to_owned(),
                o.outcome.to_owned(),
                sm_outcome.clone(),
                o.effect.clone().unwrap_or_else(|| "–".to_owned()),
            ],
        ));
        rows.push(vec![c.section.clone(), c.sentence.clone(), paper_text, o.outcome.to_owned(), sm_outcome, o.evidence]);
    }
    let summary = TextTable {
        title: "Summary".into(),
        intro: format!(
            "Every claim of the paper's §IV in a line (sentences that make the same check on the same cells share one): at our budget and \
             loss form, the verdict on the paper's own numbers, on ours and, \
             for a smoothness claim, on ours read by the CAPS paper's Sm; then the effect in the cell that decides our verdict (the one the \
             audit below names): the difference of means the claim is about, in the table's units (reward: higher is better; fluctuation \
             and Sm: lower is smoother), with Welch's 95 % interval where each side has {} seeds or more. The four verdicts: *holds* (every \
             interval the claim needs excludes 0 its way), *does not hold* (one excludes 0 the other way), *not told apart* (an interval \
             includes 0), *too few seeds*. A claim that one is *not worse than* another (the paper's \"comparable\") takes as its margin the \
             larger spread, as the paper's numbers are read: on ours it *holds* where the interval lies within that spread over seeds, \
             *does not hold* where it lies wholly beyond it, and is *not told apart* across it, which is where equal means at three seeds \
             fall (the interval is nearly three spreads wide each way). The claims' sentences and every cell are in the audit below and its appendix.",
            stats::MIN_SEEDS_TO_SEPARATE
        ),
        header: ["§", "claim, as checked", "budget", "loss form", "paper's numbers", "ours", "ours, by Sm", "effect in the deciding cell (ours)"]
            .map(String::from)
            .to_vec(),
        widths_cm: vec![1.6, 4.6, 1.2, 1.6, 1.7, 1.7, 1.7, 6.7],
        bold_column: Some(5),
        rows: one_line_per_check(summary_rows),
    };
    let appendix = TextTable {
        title: "Claims audit, every cell".into(),
        intro: "Every cell of ours behind each verdict of the claims audit, with its verdict.".into(),
        header: ["§", "claim", "cell's verdict", "the cell (ours)"].map(String::from).to_vec(),
        widths_cm: vec![1.4, 7.0, 2.4, 10.9],
        bold_column: None,
        rows: cell_rows,
    };
    let table = TextTable {
        title: "Claims audit".into(),
        intro: format!(
            "Each of the paper's claims, checked against the numbers it prints (means) and against ours \
             (Welch's 95 % intervals of the differences: *not told apart* where an interval includes 0, or for *not worse than* where it \
             crosses the margin of the larger spread over seeds; *too few seeds* where a side has fewer than {} seeds). \
             A claim on the action fluctuation is also read by the CAPS paper's Sm on the same runs (*ours, by Sm*; its cells in the appendix).",
            stats::MIN_SEEDS_TO_SEPARATE
        ),
        header: ["§", "claim", "paper's numbers", "ours", "ours, by Sm", "the cells that decide it (ours)"].map(String::from).to_vec(),
        widths_cm: vec![1.4, 5.0, 5.0, 1.9, 1.9, 6.5],
        bold_column: Some(3),
        rows,
    };
    Ok((summary, table, appendix))
}

/// The summary's lines with each repeated line kept once: some of the
/// paper's sentences make the same claim (§IV-B says in two paragraphs that
/// Grad-CAPS has the best reward), and a reader should see a check once,
/// with how many sentences it stands for, not two lines alike. A line is
/// the same check when its claim reads the same table and the same
/// regularised group: two lines alike without runs (both *no numbers*) can
/// be two checks.
fn one_line_per_check<K: PartialEq>(rows: Vec<(K, Vec<String>)>) -> Vec<Vec<String>> {
    let mut merged: Vec<(K, Vec<String>, usize)> = Vec::new();
    for (check, row) in rows {
        match merged.iter_mut().find(|(k, kept, _)| *k == check && *kept == row) {
            Some((_, _, sentences)) => *sentences += 1,
            None => merged.push((check, row, 1)),
        }
    }
    merged
        .into_iter()
        .map(|(_, mut row, sentences)| {
            if sentences > 1 {
                row[1] = format!("{} ({sentences} of the paper's sentences)", row[1]);
            }
            row
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::aggregate::LambdaT;

    fn key(reg: &str, task: &str, lambda: Option<f64>) -> Key {
        let named = |name: &str| serde_json::Value::String(name.into());
        Key {
            experiment: "e".into(),
            group: "g".into(),
            task: serde_json::from_value(named(task)).unwrap(),
            algorithm: crate::agents::AlgorithmKind::Sac,
            regulariser: serde_json::from_value(named(reg)).unwrap(),
            lambda_t: LambdaT::of(lambda),
        }
    }

    fn samples(cells: &[(&str, &str, Option<f64>, &[f64])]) -> HashMap<Key, Samples> {
        cells
            .iter()
            .map(|(r, t, l, v)| {
                (
                    key(r, t, *l),
                    Samples { seeds: (0..v.len() as u64).collect(), score: v.to_vec(), fluctuation: v.to_vec(), smoothness: v.to_vec(), ..Default::default() },
                )
            })
            .collect()
    }

    fn experiment(by_lambda: bool) -> Experiment {
        let lambda = if by_lambda { "    lambda_t: [0.1, 1.0]\n" } else { "" };
        let yaml = format!(
            "experiment: e\ngroups:\n  g:\n    tasks: [wave_square, wave_cosine]\n    algorithms: [sac]\n    regularisers: [vanilla, caps, grad_caps]\n{lambda}    seeds: [0]\n\
             tables:\n  - {{name: t, caption: c, group: g, metric: score, higher_is_better: true}}\n"
        );
        Experiment::parse(Path::new("e.yaml"), &yaml).unwrap()
    }

    /// A printed SAC value of table `t`, with a spread of 1.
    fn paper_value(reg: &str, task: &str, mean: f64) -> PaperValue {
        PaperValue { table: "t".into(), task: task.into(), algorithm: "sac".into(), regulariser: reg.into(), mean, std: Some(1.0), bold: false }
    }

    fn no_description(_: &Experiment, _: &TableSpec, _: Option<&str>) -> (String, String) {
        (String::new(), String::new())
    }

    fn claim(yaml: &str) -> Claim {
        serde_saphyr::from_str(yaml).unwrap()
    }

    #[test]
    fn best_holds_fails_or_ties_by_the_intervals() {
        let exp = experiment(false);
        let spec = &exp.file.tables[0];
        let tasks = vec!["wave_square".to_owned(), "wave_cosine".to_owned()];
        let c = claim("{sentence: s, section: x, table: t, kind: best, regulariser: grad_caps}");
        let clear = samples(&[
            ("grad_caps", "wave_square", Some(1.0), &[5.0, 5.1, 5.2]),
            ("caps", "wave_square", Some(1.0), &[1.0, 1.1, 1.2]),
            ("vanilla", "wave_square", None, &[2.0, 2.1, 2.2]),
            ("grad_caps", "wave_cosine", Some(1.0), &[5.0, 5.1, 5.2]),
            ("caps", "wave_cosine", Some(1.0), &[1.0, 1.1, 1.2]),
            ("vanilla", "wave_cosine", None, &[2.0, 2.1, 2.2]),
        ]);
        assert_eq!(check_ours(&c, &exp, spec, &tasks, &clear).outcome, "holds");
        let mut tie = clear.clone();
        tie.insert(key("vanilla", "wave_cosine", None), Samples { seeds: vec![0, 1, 2], score: vec![4.0, 5.1, 6.2], ..Default::default() });
        assert_eq!(check_ours(&c, &exp, spec, &tasks, &tie).outcome, "not told apart");
        let mut lose = clear.clone();
        lose.insert(key("caps", "wave_square", Some(1.0)), Samples { seeds: vec![0, 1, 2], score: vec![9.0, 9.1, 9.2], ..Default::default() });
        assert_eq!(check_ours(&c, &exp, spec, &tasks, &lose).outcome, "does not hold");
        // Two seeds a side decide nothing, however far apart (as the tables' bold).
        let two = samples(&[
            ("grad_caps", "wave_square", Some(1.0), &[5.0, 5.1]),
            ("caps", "wave_square", Some(1.0), &[9.0, 9.1]),
            ("vanilla", "wave_square", None, &[9.0, 9.1]),
        ]);
        assert_eq!(check_ours(&c, &exp, spec, &tasks[..1], &two).outcome, "too few seeds");
        // The paper's printed means: a tie in a column is not "best".
        let pv = |reg: &str, task: &str, mean: f64| PaperValue { std: None, ..paper_value(reg, task, mean) };
        let paper = [pv("grad_caps", "wave_square", -14.3), pv("vanilla", "wave_square", -14.3), pv("caps", "wave_square", -18.6)];
        let refs: Vec<&PaperValue> = paper.iter().collect();
        assert_eq!(check_paper(&c, spec, &tasks, &refs).outcome, "does not hold");
        // A table at another budget reads the paper's numbers of the table it names.
        let other = TableSpec { name: "t_100k".into(), paper_table: Some("t".into()), ..spec.clone() };
        assert_eq!(check_paper(&c, &other, &tasks, &refs).outcome, "does not hold");
        let unnamed = TableSpec { name: "t_100k".into(), ..spec.clone() };
        assert_eq!(check_paper(&c, &unnamed, &tasks, &refs).outcome, "no numbers");
    }

    #[test]
    fn generally_is_most_cells_with_the_count() {
        let exp = experiment(false);
        let spec = &exp.file.tables[0];
        let tasks = vec!["wave_square".to_owned(), "wave_cosine".to_owned()];
        let pv = paper_value;
        let paper = [pv("grad_caps", "wave_square", 5.0), pv("caps", "wave_square", 4.0), pv("grad_caps", "wave_cosine", 1.0), pv("caps", "wave_cosine", 4.0)];
        let refs: Vec<&PaperValue> = paper.iter().collect();
        let every = claim("{sentence: s, section: x, table: t, kind: best, regulariser: grad_caps}");
        let most = claim("{sentence: s, section: x, table: t, kind: best, quantifier: most, regulariser: grad_caps}");
        let v = check_paper(&every, spec, &tasks, &refs);
        assert_eq!((v.outcome, v.evidence.starts_with("1 of 2 cells hold, 1 fail; fail: Cosine Wave")), ("does not hold", true), "{v:?}");
        // One of two is not more than half.
        assert_eq!(check_paper(&most, spec, &tasks, &refs).outcome, "does not hold");
        let three = [&paper[..], &[pv("grad_caps", "wave_x", 9.0), pv("caps", "wave_x", 1.0)]].concat();
        let tasks3 = vec!["wave_square".to_owned(), "wave_cosine".to_owned(), "wave_x".to_owned()];
        let v = check_paper(&most, spec, &tasks3, &three.iter().collect::<Vec<_>>());
        assert_eq!((v.outcome, v.evidence.as_str()), ("holds", "2 of 3 cells hold, 1 fail; not: Cosine Wave: Grad-CAPS 1, CAPS 4"), "{v:?}");
        // Comparable: within the larger printed spread, or better.
        let c = claim("{sentence: s, section: x, table: t, kind: comparable, regulariser: caps, than: grad_caps}");
        let v = check_paper(&c, spec, &tasks, &refs);
        assert_eq!(v.outcome, "holds", "5 − 4 ≤ 1, and 4 > 1: {v:?}");
        let c = claim("{sentence: s, section: x, table: t, kind: comparable, regulariser: grad_caps, than: caps}");
        assert_eq!(check_paper(&c, spec, &tasks, &refs).outcome, "does not hold", "1 is 3 below 4");
        // One algorithm against the others, row by row (regulariser × task).
        let td3 = |reg: &str, task: &str, mean: f64| PaperValue { algorithm: "td3".into(), ..pv(reg, task, mean) };
        let both = [
            &paper[..],
            &[td3("grad_caps", "wave_square", 4.0), td3("caps", "wave_square", 3.0), td3("grad_caps", "wave_cosine", 0.5), td3("caps", "wave_cosine", 4.5)],
        ]
        .concat();
        let c = claim("{sentence: s, section: x, table: t, kind: algorithm_better, algorithm: sac}");
        let v = check_paper(&c, spec, &tasks, &both.iter().collect::<Vec<_>>());
        assert_eq!((v.outcome, v.evidence.as_str()), ("does not hold", "3 of 4 cells hold, 1 fail; fail: Cosine Wave CAPS: SAC 4, TD3 4.5"), "{v:?}");
    }

    #[test]
    fn comparable_algorithm_and_lambda_trend_by_the_intervals() {
        let exp = experiment(false);
        let spec = &exp.file.tables[0];
        let tasks = vec!["wave_square".to_owned()];
        let s = samples(&[
            ("grad_caps", "wave_square", Some(1.0), &[5.0, 5.1, 5.2]),
            ("caps", "wave_square", Some(1.0), &[5.0, 5.2, 5.1]),
            ("vanilla", "wave_square", None, &[1.0, 1.1, 1.2]),
        ]);
        // Not worse, with the larger spread over seeds as the margin. Equal means at three seeds:
        // the margin is the population std 0.0816, Welch's half-width 2.776·√(2·0.01/3) = 0.227.
        let c = claim("{sentence: s, section: x, table: t, kind: comparable, regulariser: grad_caps, than: caps}");
        assert_eq!(check_ours(&c, &exp, spec, &tasks, &s).outcome, "not told apart", "three seeds cannot show equal means comparable");
        let c = claim("{sentence: s, section: x, table: t, kind: comparable, regulariser: vanilla, than: caps}");
        assert_eq!(check_ours(&c, &exp, spec, &tasks, &s).outcome, "does not hold", "4 worse, the interval wholly beyond the margin");
        let c = claim("{sentence: s, section: x, table: t, kind: comparable, regulariser: caps, than: vanilla}");
        assert_eq!(check_ours(&c, &exp, spec, &tasks, &s).outcome, "holds", "better is comparable");
        // Ten equal seeds a side: margin √0.0825 = 0.2872, half-width t(18) 2.101·√(2·0.09167/10) = 0.2845, inside it.
        let ten: Vec<f64> = (0..10).map(|i| f64::from(i) / 10.0).collect();
        let s10 = samples(&[("grad_caps", "wave_square", Some(1.0), &ten), ("caps", "wave_square", Some(1.0), &ten)]);
        let c = claim("{sentence: s, section: x, table: t, kind: comparable, regulariser: grad_caps, than: caps}");
        assert_eq!(check_ours(&c, &exp, spec, &tasks, &s10).outcome, "holds", "ten seeds can show it");
        // λ_T trend: the smallest λ_T against the largest.
        let exp = experiment(true);
        let spec = &exp.file.tables[0];
        let s = samples(&[("caps", "wave_square", Some(0.1), &[5.0, 5.1, 5.2]), ("caps", "wave_square", Some(1.0), &[1.0, 1.1, 1.2])]);
        let better = claim("{sentence: s, section: x, table: t, kind: lower_lambda_better, regulariser: caps}");
        let worse = claim("{sentence: s, section: x, table: t, kind: lower_lambda_worse, regulariser: caps}");
        let v = check_ours(&better, &exp, spec, &tasks, &s);
        assert_eq!((v.outcome, v.evidence.as_str()), ("holds", "Square Wave: CAPS at λ_T 0.1 5.10 vs at 1 1.10"), "{v:?}");
        assert_eq!(check_ours(&worse, &exp, spec, &tasks, &s).outcome, "does not hold");
    }

    #[test]
    fn a_claim_under_another_form_takes_the_regularised_cells_from_its_group_and_vanilla_from_the_table() {
        let exp = experiment(false);
        let spec = &exp.file.tables[0];
        let tasks = vec!["wave_square".to_owned()];
        let in_group = |group: &str, cells: &[(&str, &[f64])]| -> Vec<(Key, Samples)> {
            cells
                .iter()
                .map(|(r, v)| {
                    let k = Key { group: group.into(), ..key(r, "wave_square", if *r == "vanilla" { None } else { Some(1.0) }) };
                    (k, Samples { seeds: (0..v.len() as u64).collect(), score: v.to_vec(), ..Default::default() })
                })
                .collect()
        };
        // The table's group: Grad-CAPS best. The squared group: CAPS best, and a Vanilla there that is ignored.
        let s: HashMap<Key, Samples> = in_group("g", &[("grad_caps", &[5.0, 5.1, 5.2]), ("caps", &[1.0, 1.1, 1.2]), ("vanilla", &[2.0, 2.1, 2.2])])
            .into_iter()
            .chain(in_group("sq", &[("grad_caps", &[3.0, 3.1, 3.2]), ("caps", &[4.0, 4.1, 4.2]), ("vanilla", &[9.0, 9.1, 9.2])]))
            .collect();
        let norm = claim("{sentence: s, section: x, table: t, kind: best, regulariser: grad_caps}");
        let squared = claim("{sentence: s, section: x, table: t, kind: best, regulariser: grad_caps, regularised_group: sq}");
        assert_eq!(check_ours(&norm, &exp, spec, &tasks, &s).outcome, "holds");
        let v = check_ours(&squared, &exp, spec, &tasks, &s);
        assert_eq!(
            (v.outcome, v.evidence.as_str()),
            ("does not hold", "0 of 1 cells hold, 1 fail; fail: Square Wave: Grad-CAPS 3.10 vs Vanilla 2.10, CAPS 4.10"),
            "{v:?}"
        );
        // A group the experiment lacks is an error, not an empty row.
        let unknown = claim("{sentence: s, section: x, table: t, kind: best, regulariser: grad_caps, regularised_group: nowhere}");
        let e = audit(&[unknown], &[(&exp, spec)], &[], &s, &no_description).unwrap_err().to_string();
        assert!(e.contains("regularised_group `nowhere` is not a group of experiment `e`"), "{e}");
    }

    #[test]
    fn lambda_sensitivity_compares_spreads() {
        let exp = experiment(true);
        let spec = &exp.file.tables[0];
        let tasks = vec!["wave_square".to_owned()];
        let c = claim("{sentence: s, section: x, table: t, kind: less_sensitive_to_lambda, regulariser: grad_caps, than: caps}");
        let s = samples(&[
            ("grad_caps", "wave_square", Some(0.1), &[5.0, 5.1, 5.2]),
            ("grad_caps", "wave_square", Some(1.0), &[5.1, 5.2, 5.3]),
            ("caps", "wave_square", Some(0.1), &[5.0, 5.1, 5.2]),
            ("caps", "wave_square", Some(1.0), &[1.0, 1.1, 1.2]),
        ]);
        let v = check_ours(&c, &exp, spec, &tasks, &s);
        assert_eq!(v.outcome, "holds", "{v:?}");
        assert!(v.evidence.contains("spread over λ_T Grad-CAPS 0.100 vs CAPS 4.000"), "{}", v.evidence);
    }

    #[test]
    fn a_fluctuation_claim_is_also_read_by_sm_on_the_same_runs() {
        let yaml = "experiment: e\ngroups:\n  g:\n    tasks: [wave_square]\n    algorithms: [sac]\n    regularisers: [vanilla, caps, grad_caps]\n    seeds: [0]\n\
                    tables:\n  - {name: f, caption: c, group: g, metric: fluctuation, higher_is_better: false}\n  - {name: sm, caption: c, group: g, metric: smoothness, higher_is_better: false}\n";
        let exp = Experiment::parse(Path::new("e.yaml"), yaml).unwrap();
        let specs: Vec<(&Experiment, &TableSpec)> = exp.file.tables.iter().map(|t| (&exp, t)).collect();
        // CAPS fluctuates least, told apart; by Sm it is the roughest, told apart.
        let mut s = samples(&[
            ("caps", "wave_square", Some(1.0), &[1.0, 1.1, 1.2]),
            ("grad_caps", "wave_square", Some(1.0), &[5.0, 5.1, 5.2]),
            ("vanilla", "wave_square", None, &[6.0, 6.1, 6.2]),
        ]);
        for (k, v) in s.iter_mut() {
            v.smoothness = if k.regulariser == crate::regularisers::RegulariserKind::Caps { vec![9.0, 9.1, 9.2] } else { vec![1.0, 1.1, 1.2] };
        }
        let on_fluctuation = claim("{sentence: s, section: x, table: f, kind: best, regulariser: caps}");
        let on_reward_table = claim("{sentence: s, section: x, table: sm, kind: best, regulariser: caps}");
        let (summary, table, appendix) = audit(&[on_fluctuation, on_reward_table], &specs, &[], &s, &no_description).unwrap();
        // The summary's line: the claim in words, both readings, and CAPS against the runner-up, Grad-CAPS, with
        // Welch's interval (equal variances 0.01, n = 3: ν = 4, t = 2.776, half-width 2.776·√(0.02/3) = 0.23).
        assert_eq!(summary.rows[0][1], "CAPS best in smoothness, every cell");
        assert_eq!((summary.rows[0][5].as_str(), summary.rows[0][6].as_str()), ("holds", "does not hold"));
        assert_eq!(summary.rows[0][7], "Square Wave, CAPS − Grad-CAPS: -4.00 [-4.23, -3.77]");
        assert_eq!(table.header[4], "ours, by Sm");
        assert_eq!((table.rows[0][3].as_str(), table.rows[0][4].as_str()), ("holds", "does not hold"));
        assert_eq!(table.rows[1][4], "–", "a claim on Sm itself has no second reading");
        assert!(appendix.rows.iter().any(|r| r[1] == "s [by Sm]"), "the Sm cells are in the appendix");
    }

    #[test]
    fn two_sentences_that_make_the_same_check_share_one_summary_line() {
        let exp = experiment(false);
        let specs: Vec<(&Experiment, &TableSpec)> = exp.file.tables.iter().map(|t| (&exp, t)).collect();
        let s = samples(&[
            ("grad_caps", "wave_square", Some(1.0), &[5.0, 5.1, 5.2]),
            ("caps", "wave_square", Some(1.0), &[1.0, 1.1, 1.2]),
            ("vanilla", "wave_square", None, &[2.0, 2.1, 2.2]),
        ]);
        let best = |sentence: &str| claim(&format!("{{sentence: {sentence}, section: x, table: t, kind: best, regulariser: grad_caps}}"));
        let worst = claim("{sentence: w, section: x, table: t, kind: worst, regulariser: caps}");
        // The same words on another group's regularised runs are another check, even where the lines read alike.
        let in_group = claim("{sentence: third, section: x, table: t, kind: best, regulariser: grad_caps, regularised_group: g}");
        let (summary, table, _) = audit(&[best("first"), worst, best("second"), in_group], &specs, &[], &s, &no_description).unwrap();
        let claims: Vec<&str> = summary.rows.iter().map(|r| r[1].as_str()).collect();
        assert_eq!(
            claims,
            ["Grad-CAPS best in reward, every cell (2 of the paper's sentences)", "CAPS worst in reward, every cell", "Grad-CAPS best in reward, every cell"]
        );
        assert_eq!(table.rows.len(), 4, "the audit keeps every sentence");
    }
}
