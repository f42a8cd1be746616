//! Curves over training and over λ_T: `learning_curves` and `lambda_sweep`.
use std::collections::BTreeMap;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::wave::wave_references;
use super::{DrawResult, colour, padded, regs_of, steps_tick, tasks_of, tick};
use crate::regularisers::RegulariserKind;
use crate::report::references::Reference;
use crate::results::RunResult;

/// Evaluation return against training steps: per method the mean over seeds
/// with its 95 % bootstrap band (`report::stats`; no band with one seed), a
/// block per task — the whole curve above its last half, whose y range is that
/// half's own, so that the final differences the tables test can be seen — and
/// on the wave task its reference policies' returns as grey lines, published
/// scores of the runs' algorithms within the steps drawn as black points with
/// ± one standard deviation; the legend sits in a strip above each chart,
/// clear of the curves.
pub(super) fn learning_curves<DB: DrawingBackend>(runs: &[&RunResult], published: &[Reference<'_>], root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let tasks = tasks_of(runs);
    let regs = regs_of(runs);
    let columns = tasks.len().clamp(1, 2);
    let blocks = root.split_evenly((tasks.len().div_ceil(2).max(1), columns));
    for (j, task) in tasks.iter().enumerate() {
        // (regulariser) -> step -> returns over seeds
        let mut curves: BTreeMap<RegulariserKind, BTreeMap<u64, Vec<f64>>> = BTreeMap::new();
        for r in runs.iter().filter(|r| r.spec.task == *task) {
            for p in &r.curve {
                curves.entry(r.spec.regulariser.kind()).or_default().entry(p.step).or_default().push(p.return_mean);
            }
        }
        let bands: Vec<(RegulariserKind, Vec<BandPoint>)> = regs
            .iter()
            .filter_map(|reg| {
                curves.get(reg).map(|c| {
                    let pts = c
                        .iter()
                        .map(|(s, v)| {
                            // A band only where the seeds can give one (as the tables' intervals).
                            let e = crate::report::stats::mean_estimate(v);
                            if v.len() < crate::report::stats::MIN_SEEDS_TO_SEPARATE {
                                (*s as f64, e.point, e.point, e.point)
                            } else {
                                (*s as f64, e.point, e.low, e.high)
                            }
                        })
                        .collect();
                    (*reg, pts)
                })
            })
            .collect();
        let several_seeds = curves.values().flat_map(|c| c.values()).any(|v| v.len() > 1);
        let banded = curves.values().flat_map(|c| c.values()).any(|v| v.len() >= crate::report::stats::MIN_SEEDS_TO_SEPARATE);
        let references = runs.iter().find(|r| r.spec.task == *task).map(|r| wave_references(*task, &r.spec.task_params)).unwrap_or_default();
        let xmax = bands.iter().flat_map(|(_, v)| v.iter()).fold(1.0f64, |x, p| x.max(p.0));
        let algorithms: Vec<_> = runs.iter().filter(|r| r.spec.task == *task).map(|r| r.spec.algorithm.kind()).collect();
        let points: Vec<&Reference<'_>> =
            published.iter().filter(|r| r.point.task == *task && algorithms.contains(&r.point.algorithm) && r.point.step as f64 <= xmax).collect();
        let (whole, last_half) = blocks[j].split_vertically(blocks[j].dim_in_pixel().1 / 2);
        for (area, from, zoomed) in [(whole, 0.0, false), (last_half, xmax / 2.0, true)] {
            let inside = |p: &&BandPoint| p.0 >= from;
            let (lo, hi) = bands
                .iter()
                .flat_map(|(_, v)| v.iter().filter(inside))
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| if several_seeds { (lo.min(p.2), hi.max(p.3)) } else { (lo.min(p.1), hi.max(p.1)) });
            let shown: Vec<&&Reference<'_>> = points.iter().filter(|r| r.point.step as f64 >= from).collect();
            let (lo, hi) = shown.iter().fold((lo, hi), |(lo, hi), r| {
                let s = r.point.std.unwrap_or(0.0);
                (lo.min(r.point.mean - s), hi.max(r.point.mean + s))
            });
            // The wave task's reference policies, where they fall near the curves (so that they do not squash them).
            let (lo, hi) =
                references.iter().filter(|(_, v)| *v >= lo - (hi - lo) && *v <= hi + (hi - lo)).fold((lo, hi), |(lo, hi), (_, v)| (lo.min(*v), hi.max(*v)));
            if !lo.is_finite() {
                continue;
            }
            let (legend, plot) = area.split_vertically(28);
            for (k, (reg, _)) in bands.iter().enumerate() {
                let (x, y) = (60 + 120 * k as i32, 14);
                let c = colour(*reg);
                legend.draw(&PathElement::new(vec![(x, y), (x + 22, y)], c.stroke_width(3)))?;
                legend.draw(&Text::new(reg.paper_label(), (x + 28, y - 7), ("sans-serif", 13)))?;
            }
            let (lo, hi) = padded(lo, hi, 0.05);
            let title = if zoomed {
                format!("{}: the last half of training", task.paper_label())
            } else if banded {
                format!("{}: evaluation return (mean; 95 % t band with 3 seeds or more)", task.paper_label())
            } else if several_seeds {
                format!("{}: evaluation return (mean over seeds, too few for a band)", task.paper_label())
            } else {
                format!("{}: evaluation return (one seed)", task.paper_label())
            };
            let mut chart = ChartBuilder::on(&plot)
                .caption(title, ("sans-serif", 15))
                .margin(8)
                .margin_right(24)
                .x_label_area_size(38)
                .y_label_area_size(62)
                .build_cartesian_2d(from..xmax, lo..hi)?;
            chart
                .configure_mesh()
                .x_desc("environment steps")
                .y_desc("evaluation return")
                .x_label_formatter(&|x| steps_tick(*x, xmax))
                .y_label_formatter(&|y| tick(*y, hi - lo))
                .draw()?;
            let drawn: Vec<&(&str, f64)> = references.iter().filter(|(_, v)| (lo..=hi).contains(v)).collect();
            for (_, v) in &drawn {
                chart.draw_series(LineSeries::new([(from, *v), (xmax, *v)], RGBColor(120, 120, 120).stroke_width(1)))?;
            }
            for r in &shown {
                let (x, m, s) = (r.point.step as f64, r.point.mean, r.point.std.unwrap_or(0.0));
                chart.draw_series(std::iter::once(PathElement::new(vec![(x, m - s), (x, m + s)], BLACK.stroke_width(2))))?;
                chart.draw_series(std::iter::once(Circle::new((x, m), 4, BLACK.filled())))?;
            }
            for (reg, pts) in &bands {
                let c = colour(*reg);
                let pts: Vec<&BandPoint> = pts.iter().filter(inside).collect();
                if several_seeds {
                    let outline: Vec<(f64, f64)> = pts.iter().map(|p| (p.0, p.3)).chain(pts.iter().rev().map(|p| (p.0, p.2))).collect();
                    chart.draw_series(std::iter::once(Polygon::new(outline, c.mix(0.18).filled())))?;
                }
                chart.draw_series(LineSeries::new(pts.iter().map(|p| (p.0, p.1)), c.stroke_width(2)))?;
            }
            // Labels last, on a white ground, so that no curve strikes them through.
            // Above its point, or below it near the top of the chart.
            let label = |text: String, at: (f64, f64), right_aligned: bool| {
                let width = 7 * text.chars().count() as i32 + 6;
                let dx = if right_aligned { -width } else { 0 };
                let dy = if at.1 > hi - 0.12 * (hi - lo) { 17 } else { 0 };
                EmptyElement::at(at)
                    + Rectangle::new([(dx, dy - 16), (dx + width, dy - 1)], WHITE.mix(0.85).filled())
                    + Text::new(text, (dx + 3, dy - 15), ("sans-serif", 12))
            };
            for (name, v) in &drawn {
                chart.draw_series(std::iter::once(label(format!("{name} {v:.2}"), (from + (xmax - from) * 0.02, *v), false)))?;
            }
            for r in &shown {
                let text = format!("{} {}", r.source.label, r.point.mean);
                chart.draw_series(std::iter::once(label(text, (r.point.step as f64, r.point.mean), true)))?;
            }
        }
    }
    Ok(())
}

/// Average reward (upper row) and action fluctuation (lower row) against λ_T
/// on a log axis, one line per regulariser with its 95 % bootstrap interval
/// over seeds as bars, one column per task.
pub(super) fn lambda_sweep<DB: DrawingBackend>(runs: &[&RunResult], root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let tasks = tasks_of(runs);
    let regs: Vec<_> = regs_of(runs).into_iter().filter(|r| *r != RegulariserKind::Vanilla).collect();
    let panels = root.split_evenly((2, tasks.len().max(1)));
    type Pick = fn(&RunResult) -> f64;
    let rows: [(&str, Pick); 2] = [("average reward", |r| r.best.return_mean), ("action fluctuation", |r| r.best.fluctuation)];
    for (i, (quantity, pick)) in rows.iter().enumerate() {
        for (j, task) in tasks.iter().enumerate() {
            // (regulariser) -> [(λ_T, estimate over seeds)]
            let lines: Vec<(RegulariserKind, Vec<(f64, crate::report::stats::Estimate)>)> = regs
                .iter()
                .map(|reg| {
                    let mut by_lambda: BTreeMap<u64, (f64, Vec<f64>)> = BTreeMap::new();
                    for r in runs.iter().filter(|r| r.spec.task == *task && r.spec.regulariser.kind() == *reg) {
                        if let Some(l) = r.spec.regulariser.lambda_t().filter(|l| *l > 0.0) {
                            by_lambda.entry(l.to_bits()).or_insert((l, Vec::new())).1.push(pick(r));
                        }
                    }
                    let mut pts: Vec<(f64, crate::report::stats::Estimate)> =
                        by_lambda.into_values().map(|(l, v)| (l, crate::report::stats::mean_estimate(&v))).collect();
                    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                    (*reg, pts)
                })
                .filter(|(_, pts)| !pts.is_empty())
                .collect();
            let all = lines.iter().flat_map(|(_, p)| p.iter());
            let (xlo, xhi, lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY), |(a, b, lo, hi), (l, e)| {
                (a.min(*l), b.max(*l), lo.min(e.low), hi.max(e.high))
            });
            if !lo.is_finite() {
                continue;
            }
            let (lo, hi) = padded(lo, hi, 0.08);
            let area = &panels[i * tasks.len() + j];
            let (legend, plot) = area.split_vertically(28);
            for (k, (reg, _)) in lines.iter().enumerate() {
                let (x, y) = (70 + 130 * k as i32, 14);
                legend.draw(&PathElement::new(vec![(x, y), (x + 22, y)], colour(*reg).stroke_width(3)))?;
                legend.draw(&Text::new(reg.paper_label(), (x + 28, y - 7), ("sans-serif", 13)))?;
            }
            let mut chart = ChartBuilder::on(&plot)
                .caption(format!("{}: {quantity} against λ_T", task.paper_label()), ("sans-serif", 15))
                .margin(8)
                .margin_right(24)
                .x_label_area_size(38)
                .y_label_area_size(66)
                .build_cartesian_2d((xlo / 1.5..xhi * 1.5).log_scale(), lo..hi)?;
            chart
                .configure_mesh()
                .x_desc("λ_T (log scale)")
                .y_desc(*quantity)
                .x_label_formatter(&|x| tick(*x, *x * 10.0))
                .y_label_formatter(&|y| tick(*y, hi - lo))
                .draw()?;
            for (reg, pts) in &lines {
                let c = colour(*reg);
                chart.draw_series(LineSeries::new(pts.iter().map(|(l, e)| (*l, e.point)), c.stroke_width(2)))?;
                chart.draw_series(pts.iter().map(|(l, e)| Circle::new((*l, e.point), 4, c.filled())))?;
                for (l, e) in pts {
                    chart.draw_series(std::iter::once(PathElement::new(vec![(*l, e.low), (*l, e.high)], c.stroke_width(2))))?;
                }
            }
        }
    }
    Ok(())
}

/// One point of a learning curve with its band: (step, mean, band low, band high).
type BandPoint = (f64, f64, f64, f64);
