//! The `actor_forces` figure: the force balance on the actor.
use std::collections::BTreeMap;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::curves::CURVE_TEXT;
use super::{DrawResult, steps_tick, tick};
use crate::regularisers::RegulariserKind;
use crate::results::RunResult;

/// A column of the figure: the loss form and λ_T (ordered: the forms by
/// name, then λ_T rising).
#[derive(Debug, Clone, PartialEq)]
struct Column {
    form: String,
    lambda_t: f64,
}

type Row = (envs::TaskId, RegulariserKind);

/// A panel's mean curves, one per force.
type Curves = Vec<Vec<(f64, f64)>>;

/// The figure's rows, its columns, and each panel's runs.
type Grid<'a> = (Vec<Row>, Vec<Column>, BTreeMap<(Row, usize), Vec<&'a RunResult>>);

/// The runs that recorded forces, by row (task and regulariser) and column.
fn grid<'a>(runs: &[&'a RunResult]) -> Grid<'a> {
    let recorded: Vec<&RunResult> = runs.iter().copied().filter(|r| r.learner.iter().any(|p| p.objective_grad_norm.is_some())).collect();
    let column_of =
        |r: &RunResult| Column { form: r.spec.regulariser.form_label().unwrap_or("").to_string(), lambda_t: r.spec.regulariser.lambda_t().unwrap_or(0.0) };
    let mut columns: Vec<Column> = recorded.iter().map(|r| column_of(r)).collect();
    columns.sort_by(|a, b| a.form.cmp(&b.form).then(a.lambda_t.total_cmp(&b.lambda_t)));
    columns.dedup();
    let mut rows: Vec<Row> = recorded.iter().map(|r| (r.spec.task, r.spec.regulariser.kind())).collect();
    rows.sort();
    rows.dedup();
    let mut cells: BTreeMap<(Row, usize), Vec<&RunResult>> = BTreeMap::new();
    for r in recorded {
        let c = columns.iter().position(|c| *c == column_of(r)).expect("listed above");
        cells.entry(((r.spec.task, r.spec.regulariser.kind()), c)).or_default().push(r);
    }
    (rows, columns, cells)
}

/// The figure's size: a panel per regulariser (rows) and loss form × λ_T (columns), a legend strip on top.
pub(super) fn actor_forces_size(runs: &[&RunResult]) -> (u32, u32) {
    let (rows, columns, _) = grid(runs);
    (480 * columns.len().max(1) as u32, LEGEND_HEIGHT + 380 * rows.len().max(1) as u32)
}

const LEGEND_HEIGHT: u32 = 44;

type Pick = fn(&crate::results::LearnerPoint) -> Option<f64>;

/// The three forces and their colours.
const FORCES: [(&str, RGBColor, Pick); 3] = [
    ("objective ‖∇J‖", RGBColor(31, 119, 180), |p| p.objective_grad_norm),
    ("regulariser ‖∇λL‖", RGBColor(214, 39, 40), |p| p.regulariser_grad_norm),
    ("critic pull ‖∂Q/∂a‖", RGBColor(120, 120, 120), |p| p.critic_pull),
];

/// Means over `runs` at each step of the values `pick` gives (positive, finite ones).
fn mean_curve(runs: &[&RunResult], values: impl Fn(&RunResult) -> Vec<(u64, f64)>) -> Vec<(f64, f64)> {
    let mut by_step: BTreeMap<u64, Vec<f64>> = BTreeMap::new();
    for r in runs {
        for (s, v) in values(r) {
            by_step.entry(s).or_default().push(v);
        }
    }
    by_step.into_iter().map(|(s, v)| (s as f64, v.iter().sum::<f64>() / v.len() as f64)).collect()
}

/// A panel per task and regulariser (rows) and loss form × λ_T (columns, λ_T rising):
/// `‖∇_θ J‖`, `‖∇_θ λL‖` and `mean ‖∂Q/∂a‖` against steps, means over seeds,
/// on one log scale per row, with the evaluation return (dashed, right axis,
/// one range per task) beside them.
pub(super) fn actor_forces<DB: DrawingBackend>(runs: &[&RunResult], root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let (rows, columns, cells) = grid(runs);
    let text = |px: u32| ("sans-serif", px);
    let (legend, body) = root.split_vertically(LEGEND_HEIGHT);
    let mut x = 70;
    for (label, c, _) in FORCES {
        legend.draw(&PathElement::new(vec![(x, 22), (x + 26, 22)], c.stroke_width(3)))?;
        legend.draw(&Text::new(label, (x + 32, 10), text(CURVE_TEXT)))?;
        x += 32 + 11 * label.chars().count() as i32 + 30;
    }
    legend.draw(&PathElement::new(vec![(x, 22), (x + 8, 22)], BLACK.stroke_width(2)))?;
    legend.draw(&PathElement::new(vec![(x + 14, 22), (x + 22, 22)], BLACK.stroke_width(2)))?;
    legend.draw(&Text::new("evaluation return (right axis)", (x + 32, 10), text(CURVE_TEXT)))?;

    let panels = body.split_evenly((rows.len().max(1), columns.len().max(1)));
    let return_range = |task: envs::TaskId| {
        let values = cells
            .iter()
            .filter(|(((t, _), _), _)| *t == task)
            .flat_map(|(_, rs)| mean_curve(rs, |r| r.curve.iter().map(|p| (p.step, p.return_mean)).collect()));
        let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p.1), hi.max(p.1)));
        if lo.is_finite() { super::padded(lo, hi, 0.05) } else { (0.0, 1.0) }
    };
    for (i, row) in rows.iter().enumerate() {
        let (task, reg) = row;
        let forces: Vec<(usize, Curves)> = (0..columns.len())
            .filter_map(|j| {
                cells.get(&(*row, j)).map(|rs| {
                    (
                        j,
                        FORCES
                            .iter()
                            .map(|(_, _, pick)| {
                                mean_curve(rs, |r| {
                                    r.learner.iter().filter_map(|p| pick(p).filter(|v| *v > 0.0 && v.is_finite()).map(|v| (p.step, v))).collect()
                                })
                            })
                            .collect(),
                    )
                })
            })
            .collect();
        // One y range for the row, so that its panels compare by eye.
        let (lo, hi) = forces.iter().flat_map(|(_, f)| f.iter().flatten()).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p.1), hi.max(p.1)));
        if !lo.is_finite() {
            continue;
        }
        for (j, curves) in &forces {
            let rs = &cells[&(*row, *j)];
            let returns = mean_curve(rs, |r| r.curve.iter().map(|p| (p.step, p.return_mean)).collect());
            let xmax = curves.iter().flatten().chain(&returns).fold(1.0f64, |x, p| x.max(p.0));
            let (rlo, rhi) = return_range(*task);
            let seeds = if rs.len() == 1 { "1 seed".to_string() } else { format!("{} seeds", rs.len()) };
            let column = &columns[*j];
            let title = format!("{} · {}, {} form, λ_T = {} ({seeds})", task.paper_label(), reg.paper_label(), column.form, column.lambda_t);
            let mut chart = ChartBuilder::on(&panels[i * columns.len() + j])
                .caption(title, text(CURVE_TEXT))
                .margin(8)
                .x_label_area_size(48)
                .y_label_area_size(72)
                .right_y_label_area_size(64)
                .margin_right(8)
                .build_cartesian_2d(0f64..xmax, (lo / 2.0..hi * 2.0).log_scale())?
                .set_secondary_coord(0f64..xmax, rlo..rhi);
            chart
                .configure_mesh()
                .x_labels(5)
                .label_style(text(CURVE_TEXT))
                .axis_desc_style(text(CURVE_TEXT))
                .x_desc("environment steps")
                .y_desc("norm (log scale)")
                .x_label_formatter(&|x| steps_tick(*x, xmax))
                .y_label_formatter(&|v: &f64| format!("{v:.0e}"))
                .draw()?;
            chart.configure_secondary_axes().label_style(text(CURVE_TEXT)).y_labels(5).y_label_formatter(&|y| tick(*y, rhi - rlo)).draw()?;
            for ((_, c, _), pts) in FORCES.iter().zip(curves) {
                chart.draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(3)))?;
                chart.draw_series(pts.iter().map(|p| Circle::new(*p, 4, c.filled())))?;
            }
            chart.draw_secondary_series(DashedLineSeries::new(returns, 8, 6, BLACK.stroke_width(2)))?;
        }
    }
    Ok(())
}
