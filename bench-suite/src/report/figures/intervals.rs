//! The `aggregate_intervals` figure: rliable's interval estimates of the
//! IQM, the mean and the optimality gap, per algorithm and regulariser and
//! over every algorithm × task cell, as rliable's `plot_interval_estimates`
//! draws them.
use plotters::coord::Shift;
use plotters::prelude::*;

use super::curves::CURVE_TEXT;
use super::{DrawResult, algorithms_of, colour, padded, regs_of, tasks_of, tick};
use crate::agents::AlgorithmKind;
use crate::regularisers::RegulariserKind;
use crate::report::stats::{self, Estimate};
use crate::results::RunResult;

/// Pixels per row of intervals, per gap between blocks, and for the labels' column.
const ROW: u32 = 34;
const BLOCK_GAP: u32 = 18;
const LABELS: u32 = 400;
/// Room above the rows (panel titles) and below them (the x axis).
const TOP: u32 = 44;
const BOTTOM: u32 = 86;

/// An aggregate over tasks of a score matrix (`scores[task][run]`).
type Statistic = fn(&[Vec<f64>]) -> f64;

/// The three aggregates, with the sense of each.
const STATISTICS: [(&str, Statistic); 3] =
    [("IQM", stats::aggregate_iqm), ("mean", stats::aggregate_mean), ("optimality gap (lower is better)", stats::aggregate_optimality_gap)];

/// One row: a regulariser's runs under one algorithm, or under all of them.
struct Row {
    label: String,
    reg: RegulariserKind,
    /// The estimate of each of [`STATISTICS`].
    estimates: Vec<Estimate>,
}

/// The rows in blocks: one block per algorithm, then one over every
/// algorithm × task cell (each cell one of rliable's tasks) where there are
/// several algorithms. A score is a run's best return × `normaliser`. Only
/// the cells where every regulariser has runs take part, so that the rows
/// of a block are aggregates over the same cells.
fn blocks(runs: &[&RunResult], normaliser: f64) -> Vec<Vec<Row>> {
    let algorithms = algorithms_of(runs);
    let tasks = tasks_of(runs);
    let regs = regs_of(runs);
    let cell = |a: AlgorithmKind, t: envs::TaskId, reg: RegulariserKind| -> Vec<f64> {
        runs.iter()
            .filter(|r| r.spec.algorithm.kind() == a && r.spec.task == t && r.spec.regulariser.kind() == reg)
            .map(|r| r.best.return_mean * normaliser)
            .collect()
    };
    let common: Vec<(AlgorithmKind, envs::TaskId)> =
        algorithms.iter().flat_map(|a| tasks.iter().map(move |t| (*a, *t))).filter(|(a, t)| regs.iter().all(|reg| !cell(*a, *t, *reg).is_empty())).collect();
    // scores[cell][seed] of a regulariser under some algorithms.
    let scores = |algs: &[AlgorithmKind], reg: RegulariserKind| -> Vec<Vec<f64>> {
        common.iter().filter(|(a, _)| algs.contains(a)).map(|(a, t)| cell(*a, *t, reg)).collect()
    };
    let plural = |k: usize, what: &str| format!("{k} {what}{}", if k == 1 { "" } else { "s" });
    let row = |label: String, reg: RegulariserKind, s: &[Vec<f64>]| -> Row {
        let runs: usize = s.iter().map(Vec::len).sum();
        let estimates = STATISTICS.iter().map(|(_, f)| stats::estimate(s, *f)).collect();
        Row { label: format!("{label} ({}, {})", plural(s.len(), "cell"), plural(runs, "run")), reg, estimates }
    };
    let block = |algs: &[AlgorithmKind], name: &str| -> Vec<Row> {
        regs.iter()
            .copied()
            .filter_map(|reg| {
                let s = scores(algs, reg);
                (!s.is_empty()).then(|| row(format!("{name} {}", reg.paper_label()), reg, &s))
            })
            .collect()
    };
    let mut out: Vec<Vec<Row>> = algorithms.iter().map(|a| block(std::slice::from_ref(a), a.paper_label())).collect();
    if algorithms.len() > 1 {
        out.push(block(&algorithms, "all"));
    }
    out.retain(|b| !b.is_empty());
    out
}

/// The figure's size: a labels column and three panels; a row per interval.
pub(super) fn aggregate_intervals_size(runs: &[&RunResult]) -> (u32, u32) {
    let algorithms = algorithms_of(runs).len();
    let blocks = algorithms + usize::from(algorithms > 1);
    let rows = blocks * regs_of(runs).len();
    (LABELS + 3 * 420, TOP + BOTTOM + ROW * rows.max(1) as u32 + BLOCK_GAP * blocks.saturating_sub(1) as u32)
}

/// rliable's interval estimates: per row (a regulariser under an algorithm,
/// or under all of them) the 95 % stratified-bootstrap interval of the IQM,
/// the mean and the optimality gap of the normalised best returns, as a bar,
/// the point estimate a black stroke across it. Each label gives the cells
/// (algorithm × task) and runs its row is made of; a block holds the cells
/// where every regulariser has runs.
pub(super) fn aggregate_intervals<DB: DrawingBackend>(runs: &[&RunResult], normaliser: f64, root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let blocks = blocks(runs, normaliser);
    let text = |px: u32| ("sans-serif", px);
    // Each row's vertical position in chart units: rows from the top, blocks apart.
    let gap = BLOCK_GAP as f64 / ROW as f64;
    let mut y = 0.0;
    let mut placed: Vec<(f64, &Row)> = Vec::new();
    for (k, b) in blocks.iter().enumerate() {
        if k > 0 {
            y += gap;
        }
        for r in b {
            placed.push((y + 0.5, r));
            y += 1.0;
        }
    }
    let height = y.max(1.0);
    let (labels, panels) = root.split_horizontally(LABELS);
    let panels = panels.split_evenly((1, STATISTICS.len()));
    for (s, (panel, (title, _))) in panels.iter().zip(STATISTICS.iter()).enumerate() {
        let lo = placed.iter().map(|(_, r)| r.estimates[s].low).fold(f64::INFINITY, f64::min);
        let hi = placed.iter().map(|(_, r)| r.estimates[s].high).fold(f64::NEG_INFINITY, f64::max);
        let (lo, hi) = padded(lo, hi, 0.08);
        let mut chart = ChartBuilder::on(panel)
            .margin_top(TOP - 8)
            .margin_right(24)
            .margin_left(8)
            .x_label_area_size(BOTTOM - 16)
            .y_label_area_size(0)
            .caption(*title, text(CURVE_TEXT + 2))
            .build_cartesian_2d(lo..hi, height..0f64)?;
        let range = hi - lo;
        chart
            .configure_mesh()
            .disable_y_mesh()
            .disable_y_axis()
            .x_labels(5)
            .x_label_formatter(&|v| tick(*v, range))
            .label_style(text(CURVE_TEXT))
            .axis_desc_style(text(CURVE_TEXT))
            .x_desc(format!("best return × {normaliser}"))
            .draw()?;
        for (yc, r) in &placed {
            let e = r.estimates[s];
            let c = colour(r.reg);
            chart.draw_series(std::iter::once(Rectangle::new([(e.low, yc - 0.32), (e.high, yc + 0.32)], c.mix(0.55).filled())))?;
            chart.draw_series(std::iter::once(PathElement::new(vec![(e.point, yc - 0.42), (e.point, yc + 0.42)], BLACK.stroke_width(3))))?;
        }
        // The labels line up with the first panel's rows.
        if s == 0 {
            let offset = labels.get_base_pixel();
            for (yc, r) in &placed {
                let (_, py) = chart.backend_coord(&(lo, *yc));
                let at = (8, py - offset.1 - CURVE_TEXT as i32 / 2 - 2);
                labels.draw(&Text::new(r.label.clone(), at, text(CURVE_TEXT).into_font().color(&colour(r.reg))))?;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::config::Experiment;
    use crate::results::EvalPoint;

    #[test]
    fn a_block_aggregates_the_cells_every_regulariser_has_and_the_last_every_algorithm() {
        let yaml = "experiment: e\ngroups:\n  g:\n    tasks: [reacher_easy, walker_run]\n    algorithms: [sac, td3]\n    regularisers: [vanilla, grad_caps]\n    seeds: [0, 1]\n";
        let exp = Experiment::parse(Path::new("e.yaml"), yaml).unwrap();
        let eval = |r: f64| EvalPoint { step: 10, return_mean: r, return_std: 0.0, fluctuation: 0.0, smoothness: 0.0, returns: vec![r] };
        // Returns 100 · (seed + 1), +500 for Grad-CAPS; TD3 Grad-CAPS has no walker runs.
        let runs: Vec<RunResult> = exp
            .expand(None)
            .unwrap()
            .into_iter()
            .filter(|s| !(s.algorithm.kind() == AlgorithmKind::Td3 && s.regulariser.kind() == RegulariserKind::GradCaps && s.task == envs::TaskId::WalkerRun))
            .map(|spec| {
                let r = 100.0 * (spec.seed + 1) as f64 + if spec.regulariser.kind() == RegulariserKind::GradCaps { 500.0 } else { 0.0 };
                RunResult::of_curve(spec, vec![eval(r)], eval(r))
            })
            .collect();
        let refs: Vec<&RunResult> = runs.iter().collect();
        let b = blocks(&refs, 0.001);
        let labels: Vec<Vec<&str>> = b.iter().map(|b| b.iter().map(|r| r.label.as_str()).collect()).collect();
        assert_eq!(
            labels,
            vec![
                vec!["SAC Vanilla (2 cells, 4 runs)", "SAC Grad-CAPS (2 cells, 4 runs)"],
                vec!["TD3 Vanilla (1 cell, 2 runs)", "TD3 Grad-CAPS (1 cell, 2 runs)"],
                vec!["all Vanilla (3 cells, 6 runs)", "all Grad-CAPS (3 cells, 6 runs)"],
            ],
            "TD3's walker cell, which Grad-CAPS lacks, takes part nowhere"
        );
        // Vanilla over its three cells: every run scores 0.1 or 0.2, so the mean is 0.15 and the gap 0.85.
        let all_vanilla = &b[2][0].estimates;
        assert!((all_vanilla[1].point - 0.15).abs() < 1e-12 && (all_vanilla[2].point - 0.85).abs() < 1e-12, "{all_vanilla:?}");
        // Grad-CAPS at 0.6 and 0.7: IQM of six values (one cut from each end) 0.65.
        assert!((b[2][1].estimates[0].point - 0.65).abs() < 1e-12);
    }
}
