//! `bench calibrate`: `plan`'s estimate of each finished run beside the wall
//! time it took, before and after the in-run learner rates are refitted to
//! the runs' measured update seconds ([`bench_suite::cost::calibrated`]).
use std::collections::BTreeMap;
use std::path::Path;

use anyhow::Context;
use bench_suite::cost::{self, MeasuredRates, MeasuredRun, Rates, StepCosts};
use bench_suite::results::RunTiming;

/// One finished run: what it took and what the model says, before and after.
pub struct Row {
    /// The run's id.
    pub id: String,
    /// Its algorithm's name.
    pub algorithm: String,
    /// Measured wall seconds.
    pub measured: f64,
    /// `plan`'s estimate with the rates read.
    pub before: f64,
    /// `plan`'s estimate with the refitted rates.
    pub after: f64,
}

/// Every run read and the two sets of rates.
pub struct CalibrationReport {
    /// One row per run whose timing records its phases.
    pub rows: Vec<Row>,
    /// The rates read.
    pub before: MeasuredRates,
    /// The rates refitted to the runs.
    pub after: MeasuredRates,
}

/// Reads every result below `results` whose timing sidecar records its
/// phases (a copy that `run --reuse-from` made, with the same timing as its
/// source, is counted once) and refits the rates of `rates` to them.
pub fn calibrate(results: &Path, rates: &Path, step_costs: &Path) -> anyhow::Result<CalibrationReport> {
    let before = MeasuredRates::load(rates)
        .with_context(|| format!("reading the learner rates {} (`bench-suite bench learner --save` writes them)", rates.display()))?;
    let mut runs = Vec::new();
    let mut seen = std::collections::HashSet::new();
    for (path, result) in bench_suite::results::load_all_located(results)? {
        let timing_path = path.with_extension("timing.json");
        let Ok(bytes) = std::fs::read(&timing_path) else { continue };
        let timing: RunTiming = serde_json::from_slice(&bytes).with_context(|| format!("parsing {}", timing_path.display()))?;
        let Some(phases) = timing.phases else { continue };
        if seen.insert(timing.wall_seconds.to_bits()) {
            runs.push((MeasuredRun { spec: result.spec, update_seconds: phases.updates }, timing.wall_seconds));
        }
    }
    anyhow::ensure!(!runs.is_empty(), "no result below {} has a timing sidecar with its phases", results.display());
    let measured: Vec<MeasuredRun> = runs.iter().map(|(r, _)| r.clone()).collect();
    let after = cost::calibrated(&before, &measured);
    let steps = StepCosts::load(step_costs);
    let (with_before, with_after) = (Rates { learner: Some(before.clone()), steps: steps.clone() }, Rates { learner: Some(after.clone()), steps });
    let rows = runs
        .into_iter()
        .map(|(run, wall)| Row {
            id: run.spec.id.clone(),
            algorithm: run.spec.algorithm.kind().name().to_owned(),
            measured: wall,
            before: cost::estimated_seconds(&run.spec, &with_before),
            after: cost::estimated_seconds(&run.spec, &with_after),
        })
        .collect();
    Ok(CalibrationReport { rows, before, after })
}

impl CalibrationReport {
    /// Per algorithm: runs, and the median measured/planned ratio before and after.
    pub fn ratios(&self) -> BTreeMap<String, (usize, f64, f64)> {
        let mut by: BTreeMap<String, (Vec<f64>, Vec<f64>)> = BTreeMap::new();
        for r in &self.rows {
            let e = by.entry(r.algorithm.clone()).or_default();
            e.0.push(r.measured / r.before);
            e.1.push(r.measured / r.after);
        }
        by.into_iter().map(|(a, (mut b, mut f))| (a, (b.len(), super::median(&mut b), super::median(&mut f)))).collect()
    }
}

impl std::fmt::Display for CalibrationReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(f, "{:<52} {:>9} {:>9} {:>6} {:>9} {:>6}", "run", "measured", "planned", "ratio", "refitted", "ratio")?;
        for r in &self.rows {
            writeln!(f, "{:<52} {:>9.0} {:>9.0} {:>6.2} {:>9.0} {:>6.2}", r.id, r.measured, r.before, r.measured / r.before, r.after, r.measured / r.after)?;
        }
        writeln!(f)?;
        writeln!(f, "{:<6} {:>5} {:>15} {:>15} {:>22}", "algo", "runs", "median ratio", "refitted ratio", "in-run updates/s")?;
        for (algorithm, (n, before, after)) in self.ratios() {
            let rate = |m: &MeasuredRates| m.algorithms.get(&algorithm).and_then(|r| r.in_run_updates_per_second).map_or("-".into(), |u| format!("{u:.1}"));
            writeln!(f, "{algorithm:<6} {n:>5} {before:>15.2} {after:>15.2} {:>22}", format!("{} -> {}", rate(&self.before), rate(&self.after)))?;
        }
        Ok(())
    }
}
