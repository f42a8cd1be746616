//! Why our action fluctuation and the paper's differ in scale: the paper's
//! metric recomputed from our recorded evaluation actions under each reading
//! its words admit, beside its printed Vanilla numbers.
//!
//! The paper calls its metric "action fluctuation" and gives no formula. The
//! readings: the mean `‖a_t − a_{t−1}‖₂` per step (ours), its square, the
//! mean `‖a_t − a_{t−1}‖₁` over the action's dimensions, and ours per second
//! of simulated time (÷ the task's control timestep; the wave task has no
//! time, so this reading has no value there). Each is computed on the best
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
    /// Divided by the task's control timestep: a rate per second of simulated time.
    per_second: bool,
}

/// The mean over consecutive steps of `f(a_t − a_{t−1})`.
fn mean_step(actions: &[Vec<f64>], f: fn(&[f64]) -> f64) -> Option<f64> {
    let steps: Vec<f64> = actions.windows(2).map(|w| f(&w[1].iter().zip(&w[0]).map(|(a, b)| a - b).collect::<Vec<_>>())).collect();
    (!steps.is_empty()).then(|| steps.iter().sum::<f64>() / steps.len() as f64)
}

fn l2(d: &[f64]) -> f64 {
    d.iter().map(|x| x * x).sum::<f64>().sqrt()
}

const READINGS: [Reading; 4] = [
    Reading { name: "mean ‖Δa‖₂ (ours)", of: |a| mean_step(a, l2), per_second: false },
    Reading { name: "mean ‖Δa‖₂²", of: |a| mean_step(a, |d| d.iter().map(|x| x * x).sum::<f64>()), per_second: false },
    Reading {
        name: "mean ‖Δa‖₁ per dimension", of: |a| mean_step(a, |d| d.iter().map(|x| x.abs()).sum::<f64>() / d.len().max(1) as f64), per_second: false
    },
    Reading { name: "mean ‖Δa‖₂ per second", of: |a| mean_step(a, l2), per_second: true },
];

/// The run's task's seconds of simulated time per step (`None` for the wave task).
fn control_timestep(run: &RunResult) -> Option<f64> {
    envs::make(run.spec.task, &run.spec.task_params).ok()?.control_timestep()
}

/// The section: one row per Vanilla cell with a paper number, one column per reading.
pub fn table(experiments: &[Experiment], paper: &[&PaperValue], runs: &[&RunResult]) -> Option<TextTable> {
    let mut rows = Vec::new();
    // Per reading, the cells it comes within a factor of 2 on.
    let mut within = [0usize; READINGS.len()];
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
    let verdict: Vec<&str> = READINGS.iter().zip(within).filter(|(_, w)| *w == rows.len()).map(|(r, _)| r.name).collect();
    let counts: Vec<String> = READINGS.iter().zip(within).map(|(r, w)| format!("{} on {w}", r.name)).collect();
    let conclusion = if verdict.is_empty() {
        format!(
            "No reading comes within a factor of 2 of the paper on every task (of the {} cells: {}): the difference is not the formula. \
             What the data cannot test: evaluation with the sampled (stochastic) policy, the paper's budget, or another action scale.",
            rows.len(),
            counts.join(", ")
        )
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
        widths_cm: vec![2.6, 3.6, 1.4, 3.3, 3.3, 3.3, 3.3],
        bold_column: None,
        rows,
    })
}

fn cells(exp: &Experiment, spec: &TableSpec, paper: &[&PaperValue], runs: &[&RunResult], within: &mut [usize; READINGS.len()]) -> Vec<Vec<String>> {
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
                    && spec.algorithms.as_ref().is_none_or(|a| a.contains(&r.spec.algorithm.kind()))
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
        let dt = control_timestep(ours[0]);
        for (k, reading) in READINGS.iter().enumerate() {
            let per = match (reading.per_second, dt) {
                (false, _) => Some(1.0),
                (true, dt) => dt,
            };
            let values: Vec<f64> = match per {
                Some(dt) => ours.iter().flat_map(|r| r.trajectories.iter().filter_map(|t| (reading.of)(&t.actions))).map(|v| v / dt).collect(),
                None => Vec::new(),
            };
            if values.is_empty() {
                // A reading without a value on a task cannot explain its scale.
                row.push("–".into());
                continue;
            }
            let value = values.iter().sum::<f64>() / values.len() as f64 * spec.scale;
            let ratio = value / p.mean;
            within[k] += usize::from((0.5..=2.0).contains(&ratio));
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
        assert_eq!(got, vec![2.5, 12.5, 1.75, 2.5], "the rate per second is ours, divided by the timestep where the table is made");
        assert!(READINGS[3].per_second && !READINGS[..3].iter().any(|r| r.per_second));
        assert_eq!((READINGS[0].of)(&a[..1]), None);
    }
}
