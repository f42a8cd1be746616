//! `bench-suite bench sweep`: one sweep's wall time with one job and with N.
use std::time::Instant;

use anyhow::Context;

use bench_suite::config::RunSpec;

use super::median;

/// `bench sweep`: one sweep's wall time with one job and with `jobs`.
#[derive(Debug, Clone)]
pub struct SweepScaling {
    /// The runs of the sweep.
    pub runs: usize,
    /// Parallel runs of the second measurement.
    pub jobs: usize,
    /// Wall seconds of each repeat with one job.
    pub one_job: Vec<f64>,
    /// Wall seconds of each repeat with `jobs` jobs.
    pub many_jobs: Vec<f64>,
}

impl SweepScaling {
    /// Median wall time with one job over median wall time with `jobs`.
    pub fn speed_up(&self) -> f64 {
        median(&mut self.one_job.clone()) / median(&mut self.many_jobs.clone())
    }
}

impl std::fmt::Display for SweepScaling {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let list = |v: &[f64]| v.iter().map(|s| format!("{s:.1}")).collect::<Vec<_>>().join(", ");
        writeln!(f, "sweep scaling: {} runs, fresh results folder each time", self.runs)?;
        writeln!(f, "  --jobs 1: median {:.1} s  ({})", median(&mut self.one_job.clone()), list(&self.one_job))?;
        writeln!(f, "  --jobs {}: median {:.1} s  ({})", self.jobs, median(&mut self.many_jobs.clone()), list(&self.many_jobs))?;
        writeln!(f, "  speed-up with {} jobs: {:.2}x", self.jobs, self.speed_up())
    }
}

/// Runs `specs` from scratch `repeats` times with one job and with `jobs`
/// jobs, alternating, each into a fresh temporary results folder.
pub fn sweep(specs: &[RunSpec], jobs: usize, repeats: usize) -> anyhow::Result<SweepScaling> {
    let mut scaling = SweepScaling { runs: specs.len(), jobs, one_job: Vec::new(), many_jobs: Vec::new() };
    for _ in 0..repeats.max(1) {
        for (n, times) in [(1, &mut scaling.one_job), (jobs, &mut scaling.many_jobs)] {
            let dir = tempfile::tempdir().context("a temporary results folder")?;
            let start = Instant::now();
            let summary = bench_suite::harness::run_sweep(specs, dir.path(), n, false, None, false)?;
            anyhow::ensure!(summary.failed.is_empty(), "{} runs failed, e.g. {:?}", summary.failed.len(), summary.failed[0]);
            times.push(start.elapsed().as_secs_f64());
        }
    }
    Ok(scaling)
}
