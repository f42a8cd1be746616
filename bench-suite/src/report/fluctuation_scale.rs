//! Why our action fluctuation and the paper's differ in scale: the paper's
//! metric recomputed from our recorded evaluation actions under each reading
//! its words admit, beside its printed Vanilla numbers.
//!
//! The paper calls its metric "action fluctuation" and gives no formula. The
//! readings: the mean `‖a_t − a_{t−1}‖₂` per step (ours), its square, and the
//! mean `‖a_t − a_{t−1}‖₁` over the action's dimensions. Each is computed on the best
//! evaluation's recorded episodes of every Vanilla run of a fluctuation
//! table's group, in the table's units, and set beside the paper's number as
//! a ratio. A reading explains the scale only if it comes within a factor of
//! 2 on every task at once; none is tuned per task.
use super::paper::PaperValue;
use super::table::TextTable;
use crate::config::{Experiment, Metric, TableSpec};
use crate::regularisers::RegulariserKind;
use crate::results::RunResult;

/// A reading of "action fluctuation": from one episode's actions to a number.
struct Reading {
    name: &'static str,
    of: fn(&[Vec<f64>]) -> Option<f64>,
}

/// The mean over consecutive steps of `f(a_t − a_{t−1})`.
fn mean_step(actions: &[Vec<f64>], f: fn(&[f64]) -> f64) -> Option<f64> {
    let steps: Vec<f64> = actions.windows(2).map(|w| f(&w[1].iter().zip(&w[0]).map(|(a, b)| a - b).collect::<Vec<_>>())).collect();
    (!steps.is_empty()).then(|| steps.iter().sum::<f64>() / steps.len() as f64)
}

const READINGS: [Reading; 3] = [
    Reading { name: "mean ‖Δa‖₂ (ours)", of: |a| mean_step(a, |d| d.iter().map(|x| x * x).sum::<f64>().sqrt()) },
    Reading { name: "mean ‖Δa‖₂²", of: |a| mean_step(a, |d| d.iter().map(|x| x * x).sum::<f64>()) },
    Reading { name: "mean ‖Δa‖₁ per dimension", of: |a| mean_step(a, |d| d.iter().map(|x| x.abs()).sum::<f64>() / d.len().max(1) as f64) },
];

/// The section: one row per Vanilla cell with a paper number, one column per reading.
pub fn table(experiments: &[Experiment], paper: &[&PaperValue], runs: &[&RunResult]) -> Option<TextTable> {
    let mut rows = Vec::new();
    let mut within = [true; READINGS.len()];
    // Each of the paper's tables once: at the first of our tables set beside it.
    let mut seen: Vec<&str> = Vec::new();
    for exp in experiments {
        for spec in exp.file.tables.iter().filter(|t| t.metric == Metric::Fluctuation) {
            let paper_table = spec.paper_table.as_deref().unwrap_or(&spec.name);
            if seen.contains(&paper_table) {
                continue;
            }
            let found = cells(exp, spec, paper, runs, &mut within);
            if !found.is_empty() {
                seen.push(paper_table);
                rows.extend(found);
            }
        }
    }
    if rows.is_empty() {
        return None;
    }
    let verdict: Vec<&str> = READINGS.iter().zip(within).filter(|(_, w)| *w).map(|(r, _)| r.name).collect();
    let conclusion = if verdict.is_empty() {
        "No reading comes within a factor of 2 of the paper on every task: the difference is not the formula. What the data cannot \
         test: evaluation with the sampled (stochastic) policy, the paper's budget, or another action scale."
            .to_string()
    } else {
        format!("Within a factor of 2 on every task: {}.", verdict.join(", "))
    };
    let mut header = vec!["table".to_string(), "cell".to_string(), "paper".to_string()];
    header.extend(READINGS.iter().map(|r| format!("{} (× paper)", r.name)));
    Some(TextTable {
        title: "The fluctuation scale".into(),
        intro: format!(
            "The paper's Vanilla action fluctuation beside the metric recomputed from our recorded evaluation episodes \
             (the best evaluation's, every seed) under each reading the paper's words admit, in the table's units, with the \
             ratio ours ÷ paper. {conclusion}"
        ),
        header,
        widths_cm: vec![3.0, 3.8, 1.6, 4.0, 4.0, 4.0],
        bold_column: None,
        rows,
    })
}

fn cells(exp: &Experiment, spec: &TableSpec, paper: &[&PaperValue], runs: &[&RunResult], within: &mut [bool; READINGS.len()]) -> Vec<Vec<String>> {
    let paper_table = spec.paper_table.as_deref().unwrap_or(&spec.name);
    let mut rows = Vec::new();
    for p in paper.iter().filter(|p| p.table == paper_table && p.regulariser == "vanilla") {
        let ours: Vec<&RunResult> = runs
            .iter()
            .copied()
            .filter(|r| {
                r.spec.experiment == exp.file.experiment
                    && r.spec.group == spec.group
                    && r.spec.task.name() == p.task
                    && r.spec.algorithm.kind().name() == p.algorithm
                    && r.spec.regulariser.kind() == RegulariserKind::Vanilla
            })
            .collect();
        if ours.is_empty() {
            continue;
        }
        let mut row = vec![
            spec.name.clone(),
            format!("{} {} ({} {})", p.task, p.algorithm, ours.len(), if ours.len() == 1 { "seed" } else { "seeds" }),
            format!("{:.4}", p.mean),
        ];
        for (k, reading) in READINGS.iter().enumerate() {
            let values: Vec<f64> = ours.iter().flat_map(|r| r.trajectories.iter().filter_map(|t| (reading.of)(&t.actions))).collect();
            if values.is_empty() {
                row.push("–".into());
                continue;
            }
            let value = values.iter().sum::<f64>() / values.len() as f64 * spec.scale;
            let ratio = value / p.mean;
            within[k] &= (0.5..=2.0).contains(&ratio);
            row.push(format!("{value:.4} ({ratio:.2}×)"));
        }
        rows.push(row);
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_readings_by_hand() {
        // Two dimensions; steps (3, 4) and (0, 0).
        let a = vec![vec![0.0, 0.0], vec![3.0, 4.0], vec![3.0, 4.0]];
        let got: Vec<f64> = READINGS.iter().map(|r| (r.of)(&a).unwrap()).collect();
        assert_eq!(got, vec![2.5, 12.5, 1.75]);
        assert_eq!((READINGS[0].of)(&a[..1]), None);
    }
}
