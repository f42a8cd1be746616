//! Curves over training and over λ_T: `learning_curves` and `lambda_sweep`.
use std::collections::BTreeMap;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::wave::wave_references;
use super::{DrawResult, colour, padded, regs_of, steps_tick, tasks_of, tick};
use crate::regularisers::RegulariserKind;
use crate::report::collapse::is_collapsed;
use crate::report::references::Reference;
use crate::report::stats;
use crate::results::RunResult;

/// The text size of the learning curves, in pixels: at least 7 pt where the
/// report's PDF prints the figure (four tasks across the landscape page).
pub(super) const CURVE_TEXT: u32 = 20;

/// The learning-curve figure's size: a column per task, the whole curve above
/// its last half, a legend block on top of each column.
pub(super) fn learning_curves_size(tasks: usize) -> (u32, u32) {
    (480 * tasks.max(1) as u32, LEGEND_HEIGHT + 2 * 330)
}

const LEGEND_HEIGHT: u32 = 6 * 27 + 12;

/// The characters of a legend note line that fit a column at [`CURVE_TEXT`].
const NOTE_LINE_CHARS: usize = 34;

/// One regulariser's runs on one task: the mean (with its 95 % t band where
/// 3 or more seeds give one) over the runs that did not collapse, and each
/// collapsed run on its own (`collapse::is_collapsed`, the tables' rule).
struct Cell {
    reg: RegulariserKind,
    band: Vec<BandPoint>,
    seeds: usize,
    collapsed: Vec<Vec<(f64, f64)>>,
}

/// Evaluation return against training steps: a column per task, the whole
/// curve above its last half, whose y range is that half's own, so that the
/// final differences the tables test can be seen. Per regulariser the mean
/// over the seeds that did not collapse, with its 95 % Student-t band where
/// 3 or more give one; a collapsed run (the tables' `‡`) is drawn dashed on
/// its own and counted in the legend, never averaged in. On the wave task
/// its reference policies' returns are grey lines; published scores of the
/// runs' algorithms within the steps drawn are black points with ± one
/// standard deviation. Every label is in the legend block above its column,
/// with the seed counts of the runs drawn, so no text lies over a curve.
pub(super) fn learning_curves<DB: DrawingBackend>(runs: &[&RunResult], published: &[Reference<'_>], root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let tasks = tasks_of(runs);
    let regs = regs_of(runs);
    let text = |px: u32| ("sans-serif", px);
    let columns = root.split_evenly((1, tasks.len().max(1)));
    for (column, task) in columns.iter().zip(&tasks) {
        let here: Vec<&&RunResult> = runs.iter().filter(|r| r.spec.task == *task).collect();
        let cell_means = regs.iter().filter_map(|reg| {
            let scores: Vec<f64> = here.iter().filter(|r| r.spec.regulariser.kind() == *reg).map(|r| r.best.return_mean).collect();
            (!scores.is_empty()).then(|| scores.iter().sum::<f64>() / scores.len() as f64)
        });
        let best_mean = cell_means.fold(f64::NEG_INFINITY, f64::max);
        let cells: Vec<Cell> = regs
            .iter()
            .filter_map(|reg| {
                let mine: Vec<&RunResult> = here.iter().filter(|r| r.spec.regulariser.kind() == *reg).map(|r| **r).collect();
                if mine.is_empty() {
                    return None;
                }
                let (down, up): (Vec<&RunResult>, Vec<&RunResult>) =
                    mine.into_iter().partition(|r| is_collapsed(r.best.return_mean, r.best.fluctuation, best_mean));
                let mut by_step: BTreeMap<u64, Vec<f64>> = BTreeMap::new();
                for r in &up {
                    for p in &r.curve {
                        by_step.entry(p.step).or_default().push(p.return_mean);
                    }
                }
                let band = by_step.iter().map(|(s, v)| band_point(*s, v, task.return_range())).collect();
                let collapsed = down.iter().map(|r| r.curve.iter().map(|p| (p.step as f64, p.return_mean)).collect()).collect();
                Some(Cell { reg: *reg, band, seeds: up.len(), collapsed })
            })
            .collect();
        let references = here.first().map(|r| wave_references(*task, &r.spec.task_params)).unwrap_or_default();
        let xmax = here.iter().flat_map(|r| r.curve.iter()).fold(1.0f64, |x, p| x.max(p.step as f64));
        let algorithms: Vec<_> = here.iter().map(|r| r.spec.algorithm.kind()).collect();
        let points: Vec<&Reference<'_>> =
            published.iter().filter(|r| r.point.task == *task && algorithms.contains(&r.point.algorithm) && r.point.step as f64 <= xmax).collect();

        // The legend block: a line per regulariser, then the reference lines and published points.
        let (legend, charts) = column.split_vertically(LEGEND_HEIGHT);
        legend.draw(&Text::new(task.paper_label().to_string(), (62, 8), text(CURVE_TEXT + 2).into_font().style(FontStyle::Bold)))?;
        let mut y = 8 + 29;
        let mut line = |sample: &dyn Fn(i32, i32) -> DrawResult, words: String| -> DrawResult {
            sample(62, y + 10)?;
            legend.draw(&Text::new(words, (62 + 34, y), text(CURVE_TEXT)))?;
            y += 27;
            Ok(())
        };
        for c in &cells {
            let colour = colour(c.reg);
            let seeds = match (c.seeds, c.collapsed.len()) {
                (n, 0) => format!("{}: {n} seed{}", c.reg.paper_label(), if n == 1 { "" } else { "s" }),
                (0, k) => format!("{}: {k} collapsed (dashed)", c.reg.paper_label()),
                (n, k) => format!("{}: {n} + {k} collapsed (dashed)", c.reg.paper_label()),
            };
            let sample = |x: i32, y: i32| -> DrawResult {
                if c.seeds > 0 {
                    legend.draw(&PathElement::new(vec![(x, y), (x + 26, y)], colour.stroke_width(3)))?;
                } else {
                    legend.draw(&PathElement::new(vec![(x, y), (x + 10, y)], colour.stroke_width(3)))?;
                    legend.draw(&PathElement::new(vec![(x + 16, y), (x + 26, y)], colour.stroke_width(3)))?;
                }
                Ok(())
            };
            line(&sample, seeds)?;
        }
        let mut notes: Vec<String> = references.iter().map(|(name, v)| format!("{name} {v:.2}")).collect();
        notes.extend(points.iter().map(|r| format!("● {} {}{}", r.source.label, r.point.mean, r.point.std.map(|s| format!(" ± {s}")).unwrap_or_default())));
        if !notes.is_empty() {
            let grey = RGBColor(120, 120, 120);
            let sample = |x: i32, y: i32| -> DrawResult {
                if references.is_empty() { Ok(()) } else { Ok(legend.draw(&PathElement::new(vec![(x, y), (x + 26, y)], grey.stroke_width(2)))?) }
            };
            // Wrapped to the column's width, the sample on the first line only.
            let mut wrapped: Vec<String> = vec![String::new()];
            for note in &notes {
                let last = wrapped.last_mut().expect("one line at least");
                if !last.is_empty() && last.chars().count() + note.chars().count() > NOTE_LINE_CHARS {
                    last.push(',');
                    wrapped.push(note.clone());
                } else {
                    *last = if last.is_empty() { note.clone() } else { format!("{last}, {note}") };
                }
            }
            for (i, words) in wrapped.into_iter().enumerate() {
                if i == 0 { line(&sample, words)? } else { line(&|_, _| Ok(()), words)? }
            }
        }

        let (whole, last_half) = charts.split_vertically(charts.dim_in_pixel().1 / 2);
        for (area, from, zoomed) in [(whole, 0.0, false), (last_half, xmax / 2.0, true)] {
            let inside = |x: f64| x >= from;
            let lines = cells.iter().flat_map(|c| c.band.iter().filter(|p| inside(p.0)).flat_map(|p| [p.2, p.3]));
            let dashed = cells.iter().flat_map(|c| c.collapsed.iter().flatten().filter(|p| inside(p.0)).map(|p| p.1));
            let shown: Vec<&&Reference<'_>> = points.iter().filter(|r| r.point.step as f64 >= from).collect();
            let spread = shown.iter().flat_map(|r| {
                let s = r.point.std.unwrap_or(0.0);
                [r.point.mean - s, r.point.mean + s]
            });
            let (lo, hi) = lines.chain(dashed).chain(spread).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
            // The wave task's reference policies, where they fall near the curves (so that they do not squash them).
            let (lo, hi) =
                references.iter().filter(|(_, v)| *v >= lo - (hi - lo) && *v <= hi + (hi - lo)).fold((lo, hi), |(lo, hi), (_, v)| (lo.min(*v), hi.max(*v)));
            if !lo.is_finite() {
                continue;
            }
            let (lo, hi) = padded(lo, hi, 0.05);
            let title = if zoomed { "the last half of training" } else { "evaluation return" };
            let mut chart = ChartBuilder::on(&area)
                .caption(title, text(CURVE_TEXT))
                .margin(8)
                .margin_right(20)
                .x_label_area_size(50)
                .y_label_area_size(70)
                .build_cartesian_2d(from..xmax, lo..hi)?;
            chart
                .configure_mesh()
                .x_labels(5)
                .y_labels(6)
                .label_style(text(CURVE_TEXT))
                .axis_desc_style(text(CURVE_TEXT))
                .x_desc("environment steps")
                .x_label_formatter(&|x| steps_tick(*x, xmax))
                .y_label_formatter(&|y| tick(*y, hi - lo))
                .draw()?;
            for (_, v) in references.iter().filter(|(_, v)| (lo..=hi).contains(v)) {
                chart.draw_series(LineSeries::new([(from, *v), (xmax, *v)], RGBColor(120, 120, 120).stroke_width(2)))?;
            }
            for r in &shown {
                let (x, m, s) = (r.point.step as f64, r.point.mean, r.point.std.unwrap_or(0.0));
                chart.draw_series(std::iter::once(PathElement::new(vec![(x, m - s), (x, m + s)], BLACK.stroke_width(2))))?;
                chart.draw_series(std::iter::once(Circle::new((x, m), 5, BLACK.filled())))?;
            }
            for c in &cells {
                let colour = colour(c.reg);
                for run in &c.collapsed {
                    let pts: Vec<(f64, f64)> = run.iter().copied().filter(|p| inside(p.0)).collect();
                    chart.draw_series(DashedLineSeries::new(pts, 8, 6, colour.stroke_width(2)))?;
                }
                let pts: Vec<&BandPoint> = c.band.iter().filter(|p| inside(p.0)).collect();
                if pts.iter().any(|p| p.2 < p.3) {
                    let outline: Vec<(f64, f64)> = pts.iter().map(|p| (p.0, p.3)).chain(pts.iter().rev().map(|p| (p.0, p.2))).collect();
                    chart.draw_series(std::iter::once(Polygon::new(outline, colour.mix(0.18).filled())))?;
                }
                chart.draw_series(LineSeries::new(pts.iter().map(|p| (p.0, p.1)), colour.stroke_width(3)))?;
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

/// The mean of `returns` at `step` with its 95 % Student-t band (none under
/// [`stats::MIN_SEEDS_TO_SEPARATE`] seeds), the band cut to the returns the
/// task can have: at three seeds the interval is the mean ± 2.48 sample
/// standard deviations, which on dm_control's tasks reaches past 0 and 1000,
/// returns no run can have, and would stretch the axis over them.
fn band_point(step: u64, returns: &[f64], range: Option<(f64, f64)>) -> BandPoint {
    let e = stats::mean_estimate(returns);
    if returns.len() < stats::MIN_SEEDS_TO_SEPARATE {
        return (step as f64, e.point, e.point, e.point);
    }
    let (low, high) = range.map_or((e.low, e.high), |(min, max)| (e.low.max(min), e.high.min(max)));
    (step as f64, e.point, low, high)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_band_is_cut_to_the_returns_the_task_can_have() {
        // Mean 500, sample std 500: t(2) 4.303 · 500/√3 = 1242.1 each way.
        let returns = [0.0, 500.0, 1000.0];
        let (step, mean, low, high) = band_point(10_000, &returns, envs::TaskId::CartpoleSwingup.return_range());
        assert_eq!((step, mean, low, high), (10_000.0, 500.0, 0.0, 1000.0));
        let (_, _, low, high) = band_point(10_000, &returns, envs::TaskId::HalfCheetah.return_range());
        assert!((low + 742.1).abs() < 0.1 && (high - 1742.1).abs() < 0.1, "{low} {high}");
        // Inside the range, the band is the interval itself; under three seeds there is none.
        let (_, _, low, high) = band_point(0, &[600.0, 610.0, 620.0], Some((0.0, 1000.0)));
        assert!((low - 585.2).abs() < 0.1 && (high - 634.8).abs() < 0.1, "{low} {high}");
        assert_eq!(band_point(0, &[0.0, 1000.0], Some((0.0, 1000.0))), (0.0, 500.0, 500.0, 500.0));
    }
}
