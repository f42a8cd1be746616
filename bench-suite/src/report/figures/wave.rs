//! The wave task's figures: the tracked waves (`tracking`), the λ_T
//! ablation's stacked waves (`lambda_ablation`), both folded onto one period
//! of the wave, and its reference policies' returns.
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{DrawResult, colour, regs_of, tasks_of, tick};
use crate::regularisers::RegulariserKind;
use crate::results::RunResult;

/// The recorded evaluation episode of the best-scoring run among `runs`
/// matching `pick` (its best policy's; the lowest seed among equals).
fn trace_of<'a>(runs: &[&'a RunResult], pick: impl Fn(&RunResult) -> bool) -> Option<(&'a RunResult, Vec<f64>, Vec<f64>)> {
    let r = runs.iter().copied().filter(|r| pick(r)).min_by(|a, b| b.best.return_mean.total_cmp(&a.best.return_mean).then(a.spec.seed.cmp(&b.spec.seed)))?;
    let tr = r.trajectories.first()?;
    let target = tr.info.get("target")?.clone();
    let pred = tr.actions.iter().map(|a| a[0]).collect();
    Some((r, target, pred))
}

/// The offset `k` that lines `target` up with one period of the wave,
/// `reference[(t + k) mod P] ≈ target[t]` (least squares over the episode).
fn phase_offset(target: &[f64], reference: &[f64]) -> usize {
    let period = reference.len();
    let misfit = |k: usize| target.iter().enumerate().map(|(t, y)| (y - reference[(t + k) % period]).powi(2)).sum::<f64>();
    (0..period).min_by(|a, b| misfit(*a).total_cmp(&misfit(*b))).unwrap_or(0)
}

/// Every seed's recorded evaluation episode (its best policy's), folded onto
/// one period of the wave: each seed faint, the mean over seeds and periods
/// bold, the reference in black on top; one panel per method and task. The
/// episodes start at random phases, so each is lined up with the first
/// seed's by [`phase_offset`]. With a period longer than the episode (no
/// whole period to fold onto), the best seed's episode alone.
pub(super) fn tracking<DB: DrawingBackend>(runs: &[&RunResult], root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let tasks = tasks_of(runs);
    let regs = regs_of(runs);
    let panels = root.split_evenly((regs.len(), tasks.len()));
    for (i, reg) in regs.iter().enumerate() {
        for (j, task) in tasks.iter().enumerate() {
            let area = &panels[i * tasks.len() + j];
            let mut mine: Vec<&RunResult> = runs.iter().copied().filter(|r| r.spec.task == *task && r.spec.regulariser.kind() == *reg).collect();
            mine.sort_by_key(|r| r.spec.seed);
            let traces: Vec<(Vec<f64>, Vec<f64>)> = mine
                .iter()
                .filter_map(|r| {
                    let tr = r.trajectories.first()?;
                    Some((tr.info.get("target")?.clone(), tr.actions.iter().map(|a| a[0]).collect()))
                })
                .collect();
            let Some((first_target, _)) = traces.first() else { continue };
            let period = mine[0].spec.task_params.wave.period.min(first_target.len()).max(1);
            let folded = first_target.len() >= mine[0].spec.task_params.wave.period;
            let reference: Vec<f64> = first_target[..period].to_vec();
            // Each seed's actions by phase, one line per period it covers.
            let mut lines: Vec<Vec<(f64, f64)>> = Vec::new();
            let (mut sum, mut count) = (vec![0.0; period], vec![0usize; period]);
            for (target, pred) in if folded { &traces[..] } else { &traces[..1] } {
                let k = if folded { phase_offset(target, &reference) } else { 0 };
                let mut line = Vec::new();
                for (t, a) in pred.iter().enumerate() {
                    let p = (t + k) % period;
                    if p == 0 && !line.is_empty() {
                        lines.push(std::mem::take(&mut line));
                    }
                    line.push((p as f64, *a));
                    sum[p] += a;
                    count[p] += 1;
                }
                lines.push(line);
            }
            let mean: Vec<(f64, f64)> = (0..period).filter(|p| count[*p] > 0).map(|p| (p as f64, sum[p] / count[p] as f64)).collect();
            let (lo, hi) = lines
                .iter()
                .flatten()
                .map(|p| p.1)
                .chain(reference.iter().copied())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
            let (lo, hi) = (lo - 0.1, hi + 0.1);
            let title = if folded {
                format!("{} — {}: {} seeds", task.paper_label(), reg.paper_label(), traces.len())
            } else {
                format!("{} — {}: seed {}", task.paper_label(), reg.paper_label(), mine[0].spec.seed)
            };
            let mut chart = ChartBuilder::on(area)
                .caption(title, ("sans-serif", 14))
                .margin(8)
                .x_label_area_size(40)
                .y_label_area_size(58)
                .margin_right(16)
                .build_cartesian_2d(0f64..period as f64, lo..hi)?;
            chart
                .configure_mesh()
                .light_line_style(WHITE.mix(0.0))
                .y_labels(6)
                .label_style(("sans-serif", 13))
                .axis_desc_style(("sans-serif", 13))
                .x_desc(if folded { "step within the period" } else { "step" })
                .y_desc("action")
                .x_label_formatter(&|x| format!("{x:.0}"))
                .y_label_formatter(&|y| tick(*y, hi - lo))
                .draw()?;
            let c = colour(*reg);
            for line in &lines {
                chart.draw_series(LineSeries::new(line.iter().copied(), c.mix(0.25).stroke_width(1)))?;
            }
            if folded {
                chart.draw_series(LineSeries::new(mean, c.stroke_width(3)))?;
            }
            chart.draw_series(LineSeries::new(reference.iter().enumerate().map(|(t, y)| (t as f64, *y)), BLACK.stroke_width(2)))?;
        }
    }
    Ok(())
}

/// The λ_T ablation as a stack, as the paper draws it but flat: per task
/// and method (Grad-CAPS left, CAPS right) one wave per λ_T, rising upward,
/// each the best seed's recorded episode folded onto one period and lined up
/// on the first one's phase (the mean of the periods it covers), its
/// reference in grey behind it.
pub(super) fn lambda_ablation<DB: DrawingBackend>(runs: &[&RunResult], root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let tasks = tasks_of(runs);
    let mut regs: Vec<_> = regs_of(runs).into_iter().filter(|r| *r != RegulariserKind::Vanilla).collect();
    regs.reverse();
    let panels = root.split_evenly((tasks.len(), regs.len()));
    for (i, task) in tasks.iter().enumerate() {
        for (j, reg) in regs.iter().enumerate() {
            let area = &panels[i * regs.len() + j];
            let mut lambdas: Vec<f64> =
                runs.iter().filter(|r| r.spec.task == *task && r.spec.regulariser.kind() == *reg).filter_map(|r| r.spec.regulariser.lambda_t()).collect();
            lambdas.sort_by(f64::total_cmp);
            lambdas.dedup();
            let traces: Vec<_> = lambdas
                .iter()
                .filter_map(|&l| {
                    trace_of(runs, |r| r.spec.task == *task && r.spec.regulariser.kind() == *reg && r.spec.regulariser.lambda_t() == Some(l)).map(|t| (l, t))
                })
                .collect();
            let Some((_, (first, first_target, _))) = traces.first() else { continue };
            let period = first.spec.task_params.wave.period.clamp(1, first_target.len().max(1));
            let reference = &first_target[..period];
            let (lo, hi) =
                traces.iter().flat_map(|(_, t)| t.1.iter().chain(&t.2)).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(*v), hi.max(*v)));
            let gap = (hi - lo) * 1.5;
            let top = gap * traces.len() as f64;
            let labels: Vec<String> = traces.iter().map(|(l, _)| format!("λ_T = {l}")).collect();
            let mut chart = ChartBuilder::on(area)
                .caption(format!("{} — {}", task.paper_label(), reg.paper_label()), ("sans-serif", 16))
                .margin(8)
                .margin_right(16)
                .x_label_area_size(40)
                .y_label_area_size(40)
                .build_cartesian_2d(0f64..period as f64, lo - 0.1 * gap..lo + top)?;
            chart
                .configure_mesh()
                .disable_y_mesh()
                .light_line_style(WHITE.mix(0.0))
                .y_labels(0)
                .label_style(("sans-serif", 13))
                .axis_desc_style(("sans-serif", 13))
                .x_desc("step within the period")
                .y_desc("action, one wave per λ_T (λ_T rising upward)")
                .x_label_formatter(&|x| format!("{x:.0}"))
                .draw()?;
            // Each λ_T's label in the space above its wave.
            for (k, label) in labels.iter().enumerate() {
                let at = (period as f64 * 0.01, lo + k as f64 * gap + (hi - lo) + 0.45 * (gap - (hi - lo)));
                chart.draw_series(std::iter::once(Text::new(label.clone(), at, ("sans-serif", 13))))?;
            }
            let c = colour(*reg);
            for (k, (_, (_, target, pred))) in traces.iter().enumerate() {
                let offset = k as f64 * gap;
                let shift = phase_offset(target, reference);
                let (mut sum, mut count) = (vec![0.0; period], vec![0usize; period]);
                for (t, a) in pred.iter().enumerate() {
                    sum[(t + shift) % period] += a;
                    count[(t + shift) % period] += 1;
                }
                let folded = (0..period).filter(|p| count[*p] > 0).map(|p| (p as f64, sum[p] / count[p] as f64 + offset));
                chart
                    .draw_series(LineSeries::new(reference.iter().enumerate().map(|(t, y)| (t as f64, y + offset)), RGBColor(150, 150, 150).stroke_width(3)))?;
                chart.draw_series(LineSeries::new(folded, c.stroke_width(2)))?;
            }
        }
    }
    Ok(())
}

/// The mean returns of the wave task's reference policies (none for other tasks).
pub(super) fn wave_references(task: envs::TaskId, params: &envs::TaskParams) -> Vec<(&'static str, f64)> {
    let shape = match task {
        envs::TaskId::WaveSquare => envs::WaveShape::Square,
        envs::TaskId::WaveCosine => envs::WaveShape::Cosine,
        _ => return Vec::new(),
    };
    envs::ReferencePolicy::ALL
        .iter()
        .map(|&p| {
            let episodes = envs::WaveTracking::new(shape, params.wave.clone()).reference_episodes(p);
            (p.label(), episodes.iter().map(|e| e.1).sum::<f64>() / episodes.len() as f64)
        })
        .collect()
}
