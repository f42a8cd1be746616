//! Figures drawn with plotters from result files, each as PNG and SVG.
//!
//! Text in PNGs is rasterised with `ab_glyph` from DejaVu Sans, which
//! `make setup` unpacks into `.deps/fonts/` (no system font libraries).
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{Context, anyhow};
use plotters::coord::Shift;
use plotters::prelude::*;

use super::references::Reference;
use crate::config::{FigureKind, FigureSpec};
use crate::regularisers::RegulariserKind;
use crate::results::RunResult;

/// The font file: `$GRADCAPS_FONT` at run time, else the path baked in at build time.
pub fn font_path() -> Option<PathBuf> {
    std::env::var_os("GRADCAPS_FONT").map(PathBuf::from).or_else(|| option_env!("GRADCAPS_FONT").map(PathBuf::from))
}

/// Registers the figure font once per process.
pub fn register_font() -> anyhow::Result<()> {
    static DONE: std::sync::OnceLock<Result<(), String>> = std::sync::OnceLock::new();
    DONE.get_or_init(|| {
        let path = font_path().ok_or("no font path: set GRADCAPS_FONT or run `make setup`")?;
        let bytes = std::fs::read(&path).map_err(|e| format!("reading font {}: {e} (run `make setup`)", path.display()))?;
        let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
        plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).map_err(|_| format!("{} is not a usable font", path.display()))
    })
    .clone()
    .map_err(|e| anyhow!(e))
}

fn colour(reg: RegulariserKind) -> RGBColor {
    match reg {
        RegulariserKind::Vanilla => RGBColor(31, 119, 180),
        RegulariserKind::Caps => RGBColor(214, 39, 40),
        RegulariserKind::GradCaps => RGBColor(44, 160, 44),
    }
}

type DrawResult = Result<(), Box<dyn std::error::Error>>;

/// A tick label for an axis spanning `range`: as many decimals as ten ticks
/// over it need to differ, and never `-0`.
fn tick(v: f64, range: f64) -> String {
    let decimals = if range > 0.0 && range.is_finite() { (-(range / 10.0).log10()).ceil().max(0.0) as usize } else { 1 };
    let text = format!("{v:.decimals$}");
    if text.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') { text.trim_start_matches('-').to_string() } else { text }
}

/// `x` environment steps as a tick label (`100k` from 10,000 steps up).
fn steps_tick(x: f64, xmax: f64) -> String {
    if xmax >= 10_000.0 { format!("{:.0}k", x / 1000.0) } else { format!("{x:.0}") }
}

/// Draws `spec` from `runs` (the runs of its group), learning curves with the
/// `published` points of their tasks and algorithms; returns the files written.
pub fn draw(spec: &FigureSpec, runs: &[&RunResult], published: &[Reference<'_>], dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let png = dir.join(format!("{}.png", spec.name));
    let svg = dir.join(format!("{}.svg", spec.name));
    let (w, h) = size(spec, runs);
    {
        let root = BitMapBackend::new(&png, (w, h)).into_drawing_area();
        render(spec, runs, published, &root).map_err(|e| anyhow!("drawing {}: {e}", png.display()))?;
        root.present().map_err(|e| anyhow!("writing {}: {e}", png.display()))?;
    }
    {
        let root = SVGBackend::new(&svg, (w, h)).into_drawing_area();
        render(spec, runs, published, &root).map_err(|e| anyhow!("drawing {}: {e}", svg.display()))?;
        root.present().map_err(|e| anyhow!("writing {}: {e}", svg.display()))?;
    }
    std::fs::metadata(&png).with_context(|| format!("{} was not written", png.display()))?;
    Ok(vec![png, svg])
}

fn tasks_of(runs: &[&RunResult]) -> Vec<envs::TaskId> {
    let mut t: Vec<_> = runs.iter().map(|r| r.spec.task).collect();
    t.sort();
    t.dedup();
    t
}

fn regs_of(runs: &[&RunResult]) -> Vec<RegulariserKind> {
    let mut v: Vec<_> = runs.iter().map(|r| r.spec.regulariser.kind()).collect();
    v.sort();
    v.dedup();
    v
}

fn size(spec: &FigureSpec, runs: &[&RunResult]) -> (u32, u32) {
    let (t, r) = (tasks_of(runs).len() as u32, regs_of(runs).len() as u32);
    match spec.kind {
        FigureKind::Tracking => (560 * t.max(1), 220 * r.max(1)),
        FigureKind::LambdaAblation => (600 * r.max(1), 480 * t.max(1)),
        FigureKind::LambdaSweep => (560 * t.max(1), 2 * 340),
        // Tasks two to a row of blocks, each block the whole curve above its last half.
        FigureKind::LearningCurves => (600 * t.clamp(1, 2), 2 * 320 * t.div_ceil(2).max(1)),
        FigureKind::PerformanceProfile => (520 * algorithms_of(runs).len().max(1) as u32, 420),
        FigureKind::ActorForces => {
            let n = force_series(runs).len() as u32;
            (480 * n.clamp(1, 4), 360 * n.div_ceil(4).max(1))
        }
    }
}

fn render<DB: DrawingBackend>(spec: &FigureSpec, runs: &[&RunResult], published: &[Reference<'_>], root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    match spec.kind {
        FigureKind::Tracking => tracking(runs, root),
        FigureKind::LambdaAblation => lambda_ablation(runs, root),
        FigureKind::LambdaSweep => lambda_sweep(runs, root),
        FigureKind::LearningCurves => learning_curves(runs, published, root),
        FigureKind::PerformanceProfile => performance_profiles(runs, spec.normaliser, root),
        FigureKind::ActorForces => actor_forces(runs, root),
    }
}

/// The runs of one panel of an `actor_forces` figure: one task, group and
/// regulariser (with its λ_T), those that recorded forces.
type ForceSeries<'a> = ((envs::TaskId, String, RegulariserKind, String), Vec<&'a RunResult>);

fn force_series<'a>(runs: &[&'a RunResult]) -> Vec<ForceSeries<'a>> {
    let mut series: BTreeMap<(envs::TaskId, String, RegulariserKind, String), Vec<&'a RunResult>> = BTreeMap::new();
    for r in runs.iter().filter(|r| r.learner.iter().any(|p| p.objective_grad_norm.is_some())) {
        let lambda = r.spec.regulariser.lambda_t().map_or(String::new(), |l| format!("{l}"));
        series.entry((r.spec.task, r.spec.group.clone(), r.spec.regulariser.kind(), lambda)).or_default().push(r);
    }
    series.into_iter().collect()
}

/// One panel per task, group and regulariser: `‖∇_θ J‖`, `‖∇_θ λL‖` and
/// `mean ‖∂Q/∂a‖` against steps, means over seeds, on a log scale.
fn actor_forces<DB: DrawingBackend>(runs: &[&RunResult], root: &DrawingArea<DB, Shift>) -> DrawResult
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
        let title = format!("{} · {}{form}, λ_T = {lambda} ({seeds})", super::labels::task_label(task.name()), reg.paper_label());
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

fn algorithms_of(runs: &[&RunResult]) -> Vec<crate::agents::AlgorithmKind> {
    let mut v: Vec<_> = runs.iter().map(|r| r.spec.algorithm.kind()).collect();
    v.sort();
    v.dedup();
    v
}

/// Thresholds of a performance profile: 0 to 1 of the normalised score.
const PROFILE_TAUS: usize = 51;

fn performance_profiles<DB: DrawingBackend>(runs: &[&RunResult], normaliser: f64, root: &DrawingArea<DB, Shift>) -> DrawResult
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
            let pts: Vec<(f64, super::stats::Estimate)> =
                taus.iter().map(|&tau| (tau, super::stats::estimate_by(&scores, &|m| super::stats::performance_profile(m, tau)))).collect();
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

/// The recorded evaluation episode of the best-scoring run among `runs`
/// matching `pick` (its best policy's; the lowest seed among equals).
fn trace_of<'a>(runs: &[&'a RunResult], pick: impl Fn(&RunResult) -> bool) -> Option<(&'a RunResult, Vec<f64>, Vec<f64>)> {
    let r = runs.iter().copied().filter(|r| pick(r)).min_by(|a, b| b.best.return_mean.total_cmp(&a.best.return_mean).then(a.spec.seed.cmp(&b.spec.seed)))?;
    let tr = r.trajectories.first()?;
    let target = tr.info.get("target")?.clone();
    let pred = tr.actions.iter().map(|a| a[0]).collect();
    Some((r, target, pred))
}

fn tracking<DB: DrawingBackend>(runs: &[&RunResult], root: &DrawingArea<DB, Shift>) -> DrawResult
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
                super::labels::task_label(task.name()),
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
fn lambda_ablation<DB: DrawingBackend>(runs: &[&RunResult], root: &DrawingArea<DB, Shift>) -> DrawResult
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
                .caption(format!("{} — {}", super::labels::task_label(task.name()), reg.paper_label()), ("sans-serif", 16))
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
fn wave_references(task: envs::TaskId, params: &envs::TaskParams) -> Vec<(&'static str, f64)> {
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

/// Evaluation return against training steps: per method the mean over seeds
/// with its 95 % bootstrap band (`report::stats`; no band with one seed), a
/// block per task — the whole curve above its last half, whose y range is that
/// half's own, so that the final differences the tables test can be seen — and
/// on the wave task its reference policies' returns as grey lines, published
/// scores of the runs' algorithms within the steps drawn as black points with
/// ± one standard deviation; the legend sits in a strip above each chart,
/// clear of the curves.
fn learning_curves<DB: DrawingBackend>(runs: &[&RunResult], published: &[Reference<'_>], root: &DrawingArea<DB, Shift>) -> DrawResult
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
                            let e = super::stats::mean_estimate(v);
                            (*s as f64, e.point, e.low, e.high)
                        })
                        .collect();
                    (*reg, pts)
                })
            })
            .collect();
        let several_seeds = curves.values().flat_map(|c| c.values()).any(|v| v.len() > 1);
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
            let pad = ((hi - lo) * 0.05).max(1e-3);
            let (lo, hi) = (lo - pad, hi + pad);
            let title = if zoomed {
                format!("{}: the last half of training", super::labels::task_label(task.name()))
            } else if several_seeds {
                format!("{}: evaluation return (mean, 95 % band over seeds)", super::labels::task_label(task.name()))
            } else {
                format!("{}: evaluation return (one seed)", super::labels::task_label(task.name()))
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
fn lambda_sweep<DB: DrawingBackend>(runs: &[&RunResult], root: &DrawingArea<DB, Shift>) -> DrawResult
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
            let lines: Vec<(RegulariserKind, Vec<(f64, super::stats::Estimate)>)> = regs
                .iter()
                .map(|reg| {
                    let mut by_lambda: BTreeMap<u64, (f64, Vec<f64>)> = BTreeMap::new();
                    for r in runs.iter().filter(|r| r.spec.task == *task && r.spec.regulariser.kind() == *reg) {
                        if let Some(l) = r.spec.regulariser.lambda_t().filter(|l| *l > 0.0) {
                            by_lambda.entry(l.to_bits()).or_insert((l, Vec::new())).1.push(pick(r));
                        }
                    }
                    let mut pts: Vec<(f64, super::stats::Estimate)> = by_lambda.into_values().map(|(l, v)| (l, super::stats::mean_estimate(&v))).collect();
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
            let pad = ((hi - lo) * 0.08).max(1e-4);
            let (lo, hi) = (lo - pad, hi + pad);
            let area = &panels[i * tasks.len() + j];
            let (legend, plot) = area.split_vertically(28);
            for (k, (reg, _)) in lines.iter().enumerate() {
                let (x, y) = (70 + 130 * k as i32, 14);
                legend.draw(&PathElement::new(vec![(x, y), (x + 22, y)], colour(*reg).stroke_width(3)))?;
                legend.draw(&Text::new(reg.paper_label(), (x + 28, y - 7), ("sans-serif", 13)))?;
            }
            let mut chart = ChartBuilder::on(&plot)
                .caption(format!("{}: {quantity} against λ_T", super::labels::task_label(task.name())), ("sans-serif", 15))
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
