//! The `performance_profile` figure: rliable's score distributions.
use plotters::coord::Shift;
use plotters::prelude::*;

use super::curves::CURVE_TEXT;
use super::{DrawResult, algorithms_of, colour, regs_of, tasks_of};
use crate::results::RunResult;

/// Thresholds of a performance profile: 0 to 1 of the normalised score.
const PROFILE_TAUS: usize = 51;

/// The figure's size: algorithms two to a row, each panel a legend block above its chart.
pub(super) fn performance_profiles_size(algorithms: usize) -> (u32, u32) {
    (700 * algorithms.clamp(1, 2) as u32, (LEGEND_HEIGHT + 460) * algorithms.div_ceil(2).max(1) as u32)
}

const LEGEND_HEIGHT: u32 = 4 * 27 + 12;

/// rliable's performance profiles, a panel per algorithm (two to a row): per
/// regulariser the fraction of runs whose best return × `normaliser` exceeds
/// τ, with its 95 % stratified-bootstrap band; each legend line gives the
/// tasks and runs its curve is made of.
pub(super) fn performance_profiles<DB: DrawingBackend>(runs: &[&RunResult], normaliser: f64, root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let algorithms = algorithms_of(runs);
    let panels = root.split_evenly((algorithms.len().div_ceil(2).max(1), algorithms.len().clamp(1, 2)));
    let taus: Vec<f64> = (0..PROFILE_TAUS).map(|i| i as f64 / (PROFILE_TAUS - 1) as f64).collect();
    let text = |px: u32| ("sans-serif", px);
    for (j, alg) in algorithms.iter().enumerate() {
        let (legend, plot) = panels[j].split_vertically(LEGEND_HEIGHT);
        legend.draw(&Text::new(alg.paper_label().to_string(), (72, 8), text(CURVE_TEXT + 2).into_font().style(FontStyle::Bold)))?;
        let alg_runs: Vec<&RunResult> = runs.iter().copied().filter(|r| r.spec.algorithm.kind() == *alg).collect();
        let tasks = tasks_of(&alg_runs);
        let mut chart =
            ChartBuilder::on(&plot).margin(8).margin_right(24).x_label_area_size(50).y_label_area_size(70).build_cartesian_2d(0f64..1f64, 0f64..1.02f64)?;
        chart
            .configure_mesh()
            .x_labels(6)
            .y_labels(6)
            .label_style(text(CURVE_TEXT))
            .axis_desc_style(text(CURVE_TEXT))
            .x_desc(format!("τ (best return × {normaliser})"))
            .y_desc("fraction of runs above τ")
            .draw()?;
        let mut y = 8 + 29;
        for reg in regs_of(&alg_runs) {
            // scores[task][seed], as the statistics module takes them.
            let scores: Vec<Vec<f64>> = tasks
                .iter()
                .map(|t| alg_runs.iter().filter(|r| r.spec.task == *t && r.spec.regulariser.kind() == reg).map(|r| r.best.return_mean * normaliser).collect())
                .filter(|v: &Vec<f64>| !v.is_empty())
                .collect();
            if scores.is_empty() {
                continue;
            }
            let pts: Vec<(f64, crate::report::stats::Estimate)> =
                taus.iter().map(|&tau| (tau, crate::report::stats::estimate_by(&scores, &|m| crate::report::stats::performance_profile(m, tau)))).collect();
            let c = colour(reg);
            let outline: Vec<(f64, f64)> = pts.iter().map(|(t, e)| (*t, e.high)).chain(pts.iter().rev().map(|(t, e)| (*t, e.low))).collect();
            chart.draw_series(std::iter::once(Polygon::new(outline, c.mix(0.18).filled())))?;
            chart.draw_series(LineSeries::new(pts.iter().map(|(t, e)| (*t, e.point)), c.stroke_width(3)))?;
            legend.draw(&PathElement::new(vec![(72, y + 10), (98, y + 10)], c.stroke_width(3)))?;
            let n: usize = scores.iter().map(Vec::len).sum();
            let plural = |k: usize, what: &str| format!("{k} {what}{}", if k == 1 { "" } else { "s" });
            legend.draw(&Text::new(format!("{}: {}, {}", reg.paper_label(), plural(scores.len(), "task"), plural(n, "run")), (104, y), text(CURVE_TEXT)))?;
            y += 27;
        }
    }
    Ok(())
}
