//! The `performance_profile` figure: rliable's score distributions.
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{DrawResult, algorithms_of, colour, regs_of, tasks_of};
use crate::results::RunResult;

/// Thresholds of a performance profile: 0 to 1 of the normalised score.
const PROFILE_TAUS: usize = 51;

pub(super) fn performance_profiles<DB: DrawingBackend>(runs: &[&RunResult], normaliser: f64, root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let algorithms = algorithms_of(runs);
    let panels = root.split_evenly((1, algorithms.len().max(1)));
    let taus: Vec<f64> = (0..PROFILE_TAUS).map(|i| i as f64 / (PROFILE_TAUS - 1) as f64).collect();
    for (j, alg) in algorithms.iter().enumerate() {
        let (legend, plot) = panels[j].split_vertically(28);
        let alg_runs: Vec<&RunResult> = runs.iter().copied().filter(|r| r.spec.algorithm.kind() == *alg).collect();
        let tasks = tasks_of(&alg_runs);
        let mut chart = ChartBuilder::on(&plot)
            .caption(format!("{}: fraction of runs with normalised score > τ (95 % band)", alg.paper_label()), ("sans-serif", 15))
            .margin(8)
            .x_label_area_size(38)
            .y_label_area_size(46)
            .build_cartesian_2d(0f64..1f64, 0f64..1.02f64)?;
        chart.configure_mesh().x_desc("τ (score × normaliser)").y_desc("fraction of runs").draw()?;
        for (k, reg) in regs_of(&alg_runs).iter().enumerate() {
            // scores[task][seed], as the statistics module takes them.
            let scores: Vec<Vec<f64>> = tasks
                .iter()
                .map(|t| alg_runs.iter().filter(|r| r.spec.task == *t && r.spec.regulariser.kind() == *reg).map(|r| r.best.return_mean * normaliser).collect())
                .filter(|v: &Vec<f64>| !v.is_empty())
                .collect();
            if scores.is_empty() {
                continue;
            }
            let pts: Vec<(f64, crate::report::stats::Estimate)> =
                taus.iter().map(|&tau| (tau, crate::report::stats::estimate_by(&scores, &|m| crate::report::stats::performance_profile(m, tau)))).collect();
            let c = colour(*reg);
            let outline: Vec<(f64, f64)> = pts.iter().map(|(t, e)| (*t, e.high)).chain(pts.iter().rev().map(|(t, e)| (*t, e.low))).collect();
            chart.draw_series(std::iter::once(Polygon::new(outline, c.mix(0.18).filled())))?;
            chart.draw_series(LineSeries::new(pts.iter().map(|(t, e)| (*t, e.point)), c.stroke_width(2)))?;
            let (x, y) = (20 + 165 * k as i32, 14);
            legend.draw(&PathElement::new(vec![(x, y), (x + 22, y)], c.stroke_width(3)))?;
            let n: usize = scores.iter().map(Vec::len).sum();
            legend.draw(&Text::new(format!("{} ({} tasks, {n} runs)", reg.paper_label(), scores.len()), (x + 28, y - 7), ("sans-serif", 12)))?;
        }
    }
    Ok(())
}
