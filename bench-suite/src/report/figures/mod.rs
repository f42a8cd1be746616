//! Figures drawn with plotters from result files, each as PNG and SVG: this
//! module draws a spec's figure to both files; one module per kind of figure.
//!
//! Text in PNGs is rasterised with `ab_glyph` from DejaVu Sans, which
//! `make setup` unpacks into `.deps/fonts/` (no system font libraries).
use std::path::{Path, PathBuf};

use anyhow::{Context, anyhow};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::config::{FigureKind, FigureSpec};
use crate::regularisers::RegulariserKind;
use crate::report::references::Reference;
use crate::results::RunResult;

mod curves;
mod forces;
mod intervals;
mod profiles;
mod wave;

use curves::{lambda_sweep, learning_curves, learning_curves_size};
use forces::{actor_forces, actor_forces_size};
use intervals::{aggregate_intervals, aggregate_intervals_size};
use profiles::{performance_profiles, performance_profiles_size};
use wave::{lambda_ablation, tracking};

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

pub(super) fn colour(reg: RegulariserKind) -> RGBColor {
    let (r, g, b) = reg.colour();
    RGBColor(r, g, b)
}

pub(super) type DrawResult = Result<(), Box<dyn std::error::Error>>;

/// A tick label for an axis spanning `range`: as many decimals as ten ticks
/// over it need to differ, and never `-0`.
pub(super) fn tick(v: f64, range: f64) -> String {
    let decimals = if range > 0.0 && range.is_finite() { (-(range / 10.0).log10()).ceil().max(0.0) as usize } else { 1 };
    let text = format!("{v:.decimals$}");
    if text.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') { text.trim_start_matches('-').to_string() } else { text }
}

/// The y range `lo..hi` widened by `share` of its span on each side. A span
/// below a ten-thousandth of the values' size is float noise around one value
/// (a policy holding one action scores the same at every evaluation): it is
/// drawn as flat, 2 % of the value either side, so that noise in the fifth
/// decimal does not fill the panel and read as a trend.
pub(super) fn padded(lo: f64, hi: f64, share: f64) -> (f64, f64) {
    let size = lo.abs().max(hi.abs());
    let pad = if hi - lo < 1e-4 * size { 0.02 * size } else { (hi - lo) * share };
    let pad = pad.max(1e-4);
    (lo - pad, hi + pad)
}

/// `x` environment steps as a tick label (`100k` from 10,000 steps up).
pub(super) fn steps_tick(x: f64, xmax: f64) -> String {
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

pub(super) fn tasks_of(runs: &[&RunResult]) -> Vec<envs::TaskId> {
    let mut t: Vec<_> = runs.iter().map(|r| r.spec.task).collect();
    t.sort();
    t.dedup();
    t
}

pub(super) fn regs_of(runs: &[&RunResult]) -> Vec<RegulariserKind> {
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
        FigureKind::LearningCurves => learning_curves_size(t as usize),
        FigureKind::PerformanceProfile => performance_profiles_size(algorithms_of(runs).len()),
        FigureKind::AggregateIntervals => aggregate_intervals_size(runs),
        FigureKind::ActorForces => actor_forces_size(runs),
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
        FigureKind::AggregateIntervals => aggregate_intervals(runs, spec.normaliser, root),
        FigureKind::ActorForces => actor_forces(runs, root),
    }
}

pub(super) fn algorithms_of(runs: &[&RunResult]) -> Vec<crate::agents::AlgorithmKind> {
    let mut v: Vec<_> = runs.iter().map(|r| r.spec.algorithm.kind()).collect();
    v.sort();
    v.dedup();
    v
}

#[cfg(test)]
mod tests {
    use super::padded;

    #[test]
    fn a_flat_curve_keeps_a_visible_range_and_a_moving_one_gets_its_share() {
        // D4PG's cartpole runs: 74.53162 to 74.53194 over ten evaluations.
        let (lo, hi) = padded(74.53162, 74.53194, 0.05);
        assert!((lo - (74.53162 - 0.02 * 74.53194)).abs() < 1e-9 && (hi - 74.53194 * 1.02).abs() < 1e-9, "{lo}..{hi}");
        // Reacher from 0 to 960: 5 % of the span, 48, either side.
        assert_eq!(padded(0.0, 960.0, 0.05), (-48.0, 1008.0));
        // Ball-in-cup's last half, 962 to 972: a real difference, still zoomed.
        let (lo, hi) = padded(962.0, 972.0, 0.05);
        assert!((lo - 961.5).abs() < 1e-9 && (hi - 972.5).abs() < 1e-9, "{lo}..{hi}");
        // One value at zero still gets a range.
        assert_eq!(padded(0.0, 0.0, 0.05), (-1e-4, 1e-4));
    }
}
