//! The wave task's figures: the tracked waves (`tracking`) and the λ_T
//! ablation's stacked waves (`lambda_ablation`), and its reference policies' returns.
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
            let Some((r, target, pred)) = trace_of(runs, |r| r.spec.task == *task && r.spec.regulariser.kind() == *reg) else { continue };
            let n = target.len() as f64;
            let lo = target.iter().chain(&pred).cloned().fold(f64::INFINITY, f64::min) - 0.1;
            let hi = target.iter().chain(&pred).cloned().fold(f64::NEG_INFINITY, f64::max) + 0.1;
            // The reference in black, the agent in its method's colour: said in
            // the title, so that no legend covers the curves.
            let seeds = runs.iter().filter(|x| x.spec.task == *task && x.spec.regulariser.kind() == *reg).count();
            let which = if seeds > 1 { format!("best of {seeds} seeds: seed {}", r.spec.seed) } else { format!("seed {}", r.spec.seed) };
            let title = format!(
                "{} — {} ({which}, return {:.1}; black: reference)",
                task.paper_label(),
                reg.paper_label(),
                r.trajectories[0].rewards.iter().sum::<f64>()
            );
            let mut chart = ChartBuilder::on(area)
                .caption(title, ("sans-serif", 15))
                .margin(8)
                .x_label_area_size(38)
                .y_label_area_size(58)
                .margin_right(16)
                .build_cartesian_2d(0f64..n, lo..hi)?;
            chart
                .configure_mesh()
                .light_line_style(WHITE.mix(0.0))
                .x_desc("step")
                .y_desc("action")
                .x_label_formatter(&|x| format!("{x:.0}"))
                .y_label_formatter(&|y| tick(*y, hi - lo))
                .draw()?;
            chart.draw_series(LineSeries::new(target.iter().enumerate().map(|(t, y)| (t as f64, *y)), BLACK.stroke_width(1)))?;
            let c = colour(*reg);
            chart.draw_series(LineSeries::new(pred.iter().enumerate().map(|(t, y)| (t as f64, *y)), c.stroke_width(2)))?;
        }
    }
    Ok(())
}

/// The λ_T ablation as the paper draws it: the predicted waves stacked over
/// λ_T in 3D (step, λ_T rank, action), the reference in grey behind each, one
/// panel per task and method (Grad-CAPS left, CAPS right).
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
            if traces.is_empty() {
                continue;
            }
            let n = traces.iter().map(|(_, t)| t.1.len()).max().unwrap_or(1) as f64;
            let (lo, hi) =
                traces.iter().flat_map(|(_, t)| t.1.iter().chain(&t.2)).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(*v), hi.max(*v)));
            let depth = traces.len() as f64;
            let mut chart = ChartBuilder::on(area)
                .caption(format!("{} — {}", task.paper_label(), reg.paper_label()), ("sans-serif", 16))
                .margin(8)
                .build_cartesian_3d(0f64..n, lo - 0.1..hi + 0.1, -0.5..depth - 0.5)?;
            chart.with_projection(|mut p| {
                p.pitch = 0.35;
                p.yaw = 0.6;
                p.scale = 0.85;
                p.into_matrix()
            });
            let labels: Vec<String> = traces.iter().map(|(l, _)| format!("λT = {l}")).collect();
            chart
                .configure_axes()
                .light_grid_style(BLACK.mix(0.08))
                .max_light_lines(2)
                .x_labels(5)
                .z_labels(traces.len())
                .x_formatter(&|x| format!("{x:.0}"))
                .z_formatter(&|z| labels.get(z.round().max(0.0) as usize).cloned().unwrap_or_default())
                .label_style(("sans-serif", 11))
                .draw()?;
            let c = colour(*reg);
            for (k, (_, (_, target, pred))) in traces.iter().enumerate() {
                let z = k as f64;
                chart.draw_series(LineSeries::new(target.iter().enumerate().map(|(t, y)| (t as f64, *y, z)), RGBColor(160, 160, 160).stroke_width(1)))?;
                chart.draw_series(LineSeries::new(pred.iter().enumerate().map(|(t, y)| (t as f64, *y, z)), c.stroke_width(2)))?;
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
