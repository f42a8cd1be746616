//! The `actor_forces` figure: the force balance on the actor.
use std::collections::BTreeMap;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{DrawResult, steps_tick};
use crate::regularisers::RegulariserKind;
use crate::results::RunResult;

/// The runs of one panel of an `actor_forces` figure: one task, group and
/// regulariser (with its λ_T), those that recorded forces.
type ForceSeries<'a> = ((envs::TaskId, String, RegulariserKind, String), Vec<&'a RunResult>);

pub(super) fn force_series<'a>(runs: &[&'a RunResult]) -> Vec<ForceSeries<'a>> {
    let mut series: BTreeMap<(envs::TaskId, String, RegulariserKind, String), Vec<&'a RunResult>> = BTreeMap::new();
    for r in runs.iter().filter(|r| r.learner.iter().any(|p| p.objective_grad_norm.is_some())) {
        let lambda = r.spec.regulariser.lambda_t().map_or(String::new(), |l| format!("{l}"));
        series.entry((r.spec.task, r.spec.group.clone(), r.spec.regulariser.kind(), lambda)).or_default().push(r);
    }
    series.into_iter().collect()
}

/// One panel per task, group and regulariser: `‖∇_θ J‖`, `‖∇_θ λL‖` and
/// `mean ‖∂Q/∂a‖` against steps, means over seeds, on a log scale.
pub(super) fn actor_forces<DB: DrawingBackend>(runs: &[&RunResult], root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let series = force_series(runs);
    let n = series.len().max(1);
    let panels = root.split_evenly((n.div_ceil(4), n.clamp(1, 4)));
    type Pick = fn(&crate::results::LearnerPoint) -> Option<f64>;
    let lines: [(&str, RGBColor, Pick); 3] = [
        ("objective ‖∇J‖", RGBColor(31, 119, 180), |p| p.objective_grad_norm),
        ("regulariser ‖∇λL‖", RGBColor(214, 39, 40), |p| p.regulariser_grad_norm),
        ("critic pull ‖∂Q/∂a‖", RGBColor(120, 120, 120), |p| p.critic_pull),
    ];
    for (panel, ((task, _, reg, lambda), rs)) in panels.iter().zip(&series) {
        let curves: Vec<Vec<(f64, f64)>> = lines
            .iter()
            .map(|(_, _, pick)| {
                let mut by_step: BTreeMap<u64, Vec<f64>> = BTreeMap::new();
                for r in rs {
                    for p in &r.learner {
                        if let Some(v) = pick(p).filter(|v| *v > 0.0 && v.is_finite()) {
                            by_step.entry(p.step).or_default().push(v);
                        }
                    }
                }
                by_step.into_iter().map(|(s, v)| (s as f64, v.iter().sum::<f64>() / v.len() as f64)).collect()
            })
            .collect();
        let all = curves.iter().flatten();
        let (xmax, lo, hi) = all.fold((1.0f64, f64::INFINITY, f64::NEG_INFINITY), |(x, lo, hi), p| (x.max(p.0), lo.min(p.1), hi.max(p.1)));
        if !lo.is_finite() {
            continue;
        }
        let seeds = if rs.len() == 1 { "1 seed".to_string() } else { format!("{} seeds", rs.len()) };
        let form = rs[0].spec.regulariser.form_label().map_or(String::new(), |f| format!(", {f} form"));
        let title = format!("{} · {}{form}, λ_T = {lambda} ({seeds})", task.paper_label(), reg.paper_label());
        let (legend, plot) = panel.split_vertically(28);
        for (k, (label, c, _)) in lines.iter().enumerate() {
            let (x, y) = (20 + 150 * k as i32, 14);
            legend.draw(&PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(3)))?;
            legend.draw(&Text::new(*label, (x + 22, y - 7), ("sans-serif", 12)))?;
        }
        let mut chart = ChartBuilder::on(&plot)
            .caption(title, ("sans-serif", 13))
            .margin(8)
            .x_label_area_size(34)
            .y_label_area_size(56)
            .margin_right(22)
            .build_cartesian_2d(0f64..xmax, (lo / 2.0..hi * 2.0).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("environment steps")
            .y_desc("norm (log scale)")
            .x_label_formatter(&|x| steps_tick(*x, xmax))
            .y_label_formatter(&|v: &f64| format!("{v:.0e}"))
            .draw()?;
        for ((_, c, _), pts) in lines.iter().zip(&curves) {
            chart.draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(2)))?;
            chart.draw_series(pts.iter().map(|p| Circle::new(*p, 3, c.filled())))?;
        }
    }
    Ok(())
}
