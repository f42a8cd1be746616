//! Sweeps: runs in parallel, each claimed, trained and written once (what
//! they cost is [`crate::cost`]'s).
//!
//! Runs are independent: each draws only from its own RNG streams, so
//! running them on rayon's threads in one process gives the same result files
//! as running them one by one. Every worker runs its tensor and BLAS work on
//! one thread ([`crate::nn::use_one_compute_thread`], set as the worker
//! starts), so `--jobs N` uses N cores and results do not depend on the
//! machine's core count or `OMP_NUM_THREADS`. Pending runs start in
//! seed-major order, one after another as threads come free, so that a sweep
//! stopped early leaves every cell with the same number of seeds, give or take one.
use std::panic::AssertUnwindSafe;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, LazyLock, Mutex};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};

use crate::checkpoint::{checkpoint_path, end_checkpoint_path};
use crate::config::RunSpec;
use crate::nn::isa::Fingerprint;
use crate::results::{self, RunTiming};
use crate::runner::{self, Every};

/// The stop flag of a sweep without checkpoints: never set, no signal is caught.
static NEVER: AtomicBool = AtomicBool::new(false);

/// What a sweep did.
#[derive(Debug, Default)]
pub struct SweepSummary {
    /// Runs that finished now.
    pub completed: Vec<PathBuf>,
    /// Runs skipped because a matching result already existed (or appeared,
    /// finished by another process, before this sweep reached them).
    pub skipped: usize,
    /// Runs skipped because another process holds their claim: it is
    /// training them.
    pub claimed_elsewhere: Vec<String>,
    /// Runs that failed, with the error.
    pub failed: Vec<(String, String)>,
    /// Runs stopped by a signal after writing their checkpoint, and those
    /// not started after it: the next sweep resumes or starts them.
    pub interrupted: Vec<String>,
}

/// Set by SIGTERM or SIGINT once a sweep with checkpoints has begun: each
/// run in progress writes its checkpoint and stops, and no new run starts.
/// A second SIGINT ends the process at once.
static STOP: LazyLock<Arc<AtomicBool>> = LazyLock::new(|| {
    let flag = Arc::new(AtomicBool::new(false));
    use signal_hook::consts::{SIGINT, SIGTERM};
    for signal in [SIGTERM, SIGINT] {
        // Exit on a signal that comes while the flag is already set, then set it.
        let registered = signal_hook::flag::register_conditional_shutdown(signal, 130, Arc::clone(&flag))
            .and_then(|_| signal_hook::flag::register(signal, Arc::clone(&flag)));
        if let Err(e) = registered {
            tracing::warn!("signal {signal} cannot be caught ({e}); a stop will lose the runs in progress");
        }
    }
    flag
});

/// What became of one pending run.
enum Outcome {
    Completed(PathBuf, f64),
    Complete,
    ClaimedElsewhere,
    Failed(String),
    Interrupted,
}

/// Runs every spec without a complete result, `jobs` at a time. Each run is
/// claimed ([`results::try_claim`]) before it trains, so concurrent sweeps on
/// one results folder share the work instead of repeating it. With
/// `checkpoints`, each run writes its checkpoint that often and on SIGTERM or
/// SIGINT, and resumes from it ([`runner::train_checkpointed`]); with
/// `keep_end` too, each keeps its state after its last step
/// ([`runner::Checkpointing::end`]).
pub fn run_sweep(
    specs: &[RunSpec],
    results_dir: &Path,
    jobs: usize,
    show_progress: bool,
    checkpoints: Option<Every>,
    keep_end: bool,
) -> anyhow::Result<SweepSummary> {
    crate::nn::use_one_compute_thread();
    let stop: &AtomicBool = match checkpoints {
        Some(_) => &STOP,
        None => &NEVER,
    };
    results::check_writable(results_dir, specs)?;
    let stale = results::remove_stale_temporaries(results_dir, specs);
    if stale > 0 {
        tracing::info!("removed {stale} temporary files that killed processes left in {}", results_dir.display());
    }
    let (done, pending): (Vec<_>, Vec<_>) = specs.iter().partition(|s| results::is_complete(results_dir, s));
    let conflicts: Vec<String> = pending.iter().filter_map(|s| results::conflicting_result(results_dir, s)).collect();
    if let Some(first) = conflicts.first() {
        let more = if conflicts.len() > 1 { format!(" (and {} more runs of this sweep likewise)", conflicts.len() - 1) } else { String::new() };
        anyhow::bail!("{first}{more}");
    }
    let pending = seed_major(pending);
    let mut summary = SweepSummary { skipped: done.len(), ..Default::default() };
    if !done.is_empty() {
        tracing::info!("{} of {} runs already complete in {}; skipping them", done.len(), specs.len(), results_dir.display());
    }
    let total_steps: u64 = pending.iter().map(|s| s.steps).sum();
    let bar = if show_progress { ProgressBar::new(total_steps) } else { ProgressBar::hidden() };
    bar.set_style(ProgressStyle::with_template("{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} steps, ETA {eta} {msg}").expect("a valid template"));
    let finished = AtomicU64::new(0);
    let n_pending = pending.len();
    let sweep_start = Instant::now();
    bar.set_message(format!("0/{n_pending} runs"));
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs.max(1)).start_handler(|_| crate::nn::use_one_compute_thread()).build()?;
    let outcomes: Vec<(String, Outcome)> = {
        in_order(&pool, &pending, |spec| {
            let outcome = if stop.load(Ordering::Relaxed) { Outcome::Interrupted } else { run_claimed(spec, results_dir, &bar, checkpoints, keep_end, stop) };
            let n = finished.fetch_add(1, Ordering::Relaxed) + 1;
            bar.set_message(format!("{n}/{n_pending} runs"));
            if !matches!(outcome, Outcome::Completed(..) | Outcome::Failed(_)) {
                bar.inc(spec.steps);
            }
            // One line per run, with the count and an ETA: what a log
            // without a progress bar (nohup, Slurm) shows.
            let eta = sweep_start.elapsed().as_secs_f64() / n as f64 * (n_pending as u64 - n) as f64 / 60.0;
            match &outcome {
                Outcome::Completed(p, secs) => {
                    tracing::info!("{}: done in {secs:.1} s ({n}/{n_pending} runs, ETA {eta:.0} min) -> {}", spec.id, p.display())
                }
                Outcome::Complete => tracing::info!("{}: completed by another process ({n}/{n_pending} runs)", spec.id),
                Outcome::ClaimedElsewhere => tracing::info!("{}: being trained by another process; skipped ({n}/{n_pending} runs)", spec.id),
                Outcome::Failed(e) => tracing::error!("{}: failed: {e} ({n}/{n_pending} runs)", spec.id),
                Outcome::Interrupted => tracing::info!("{}: stopped by a signal; the next sweep resumes it ({n}/{n_pending} runs)", spec.id),
            }
            (spec.id.clone(), outcome)
        })
    };
    bar.finish_and_clear();
    for (id, o) in outcomes {
        match o {
            Outcome::Completed(p, _) => summary.completed.push(p),
            Outcome::Complete => summary.skipped += 1,
            Outcome::ClaimedElsewhere => summary.claimed_elsewhere.push(id),
            Outcome::Failed(e) => summary.failed.push((id, e)),
            Outcome::Interrupted => summary.interrupted.push(id),
        }
    }
    Ok(summary)
}

/// The order pending runs start in: seed-major (every cell's first seed,
/// then every cell's next), the file's order within a seed, so that a sweep
/// stopped early has filled its tables evenly.
fn seed_major(mut pending: Vec<&RunSpec>) -> Vec<&RunSpec> {
    pending.sort_by_key(|s| s.seed);
    pending
}

/// `f` of each item on `pool`'s threads, the items started in their order
/// (each free thread takes the next; rayon's `par_iter` would split the list
/// in halves and start the second half's first item at once); the outputs in
/// the items' order.
fn in_order<T: Sync, R: Send>(pool: &rayon::ThreadPool, items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let next = AtomicUsize::new(0);
    let outputs: Mutex<Vec<(usize, R)>> = Mutex::new(Vec::with_capacity(items.len()));
    pool.scope(|scope| {
        for _ in 0..pool.current_num_threads() {
            scope.spawn(|_| {
                loop {
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    let Some(item) = items.get(i) else { break };
                    let out = f(item);
                    outputs.lock().unwrap_or_else(|e| e.into_inner()).push((i, out));
                }
            });
        }
    });
    let mut outputs = outputs.into_inner().unwrap_or_else(|e| e.into_inner());
    outputs.sort_by_key(|(i, _)| *i);
    outputs.into_iter().map(|(_, r)| r).collect()
}

/// Claims, trains and saves one run; a failure is recorded beside where its
/// result would be.
fn run_claimed(spec: &RunSpec, results_dir: &Path, bar: &ProgressBar, every: Option<Every>, keep_end: bool, stop: &AtomicBool) -> Outcome {
    let _claim = match results::try_claim(results_dir, spec) {
        Ok(results::ClaimOutcome::Claimed(c)) => c,
        Ok(results::ClaimOutcome::HeldElsewhere) => return Outcome::ClaimedElsewhere,
        Ok(results::ClaimOutcome::AlreadyComplete) => return Outcome::Complete,
        Err(e) => return Outcome::Failed(format!("{e:#}")),
    };
    if let Err(e) = results::check_destinations(results_dir, spec) {
        return Outcome::Failed(format!("{e:#}"));
    }
    let reported = AtomicU64::new(0);
    let progress = |steps: u64, _: &crate::results::PhaseSeconds| {
        let before = reported.swap(steps, Ordering::Relaxed);
        bar.inc(steps.saturating_sub(before));
    };
    let start = Instant::now();
    let end = keep_end.then(|| end_checkpoint_path(results_dir, spec));
    let checkpointing = every.map(|every| runner::Checkpointing { path: checkpoint_path(results_dir, spec), every, stop, end });
    let trained = std::panic::catch_unwind(AssertUnwindSafe(|| runner::train_checkpointed(spec, &progress, checkpointing.as_ref())));
    if let Ok(Err(e)) = &trained
        && e.is::<runner::Interrupted>()
    {
        tracing::info!("{}: {e}", spec.id);
        return Outcome::Interrupted;
    }
    let outcome = trained.map_err(|p| panic_message(&p)).and_then(|r| r.map_err(|e| format!("{e:#}"))).and_then(
        |runner::Trained { result, phases, wall_seconds: wall }| {
            let timing = RunTiming {
                wall_seconds: wall,
                steps_per_second: spec.steps as f64 / wall.max(1e-9),
                machine: Some(Fingerprint::here()),
                phases: Some(phases),
            };
            results::save(results_dir, &result, &timing).map_err(|e| format!("{e:#}"))
        },
    );
    // Complete or failed, the run has no future to resume.
    let _ = std::fs::remove_file(checkpoint_path(results_dir, spec));
    match outcome {
        Ok(p) => {
            results::clear_failure(results_dir, spec);
            Outcome::Completed(p, start.elapsed().as_secs_f64())
        }
        Err(e) => {
            if let Err(w) = results::save_failure(results_dir, spec, &e) {
                tracing::error!("{}: the failure could not be recorded: {w:#}", spec.id);
            }
            Outcome::Failed(e)
        }
    }
}

fn panic_message(p: &Box<dyn std::any::Any + Send>) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        format!("panicked: {s}")
    } else if let Some(s) = p.downcast_ref::<String>() {
        format!("panicked: {s}")
    } else {
        "panicked".into()
    }
}

#[cfg(test)]
mod tests {
    use std::collections::HashSet;
    use std::sync::{Condvar, Mutex};
    use std::time::Duration;

    use super::*;

    #[test]
    fn pending_runs_start_seed_major_in_the_files_order_within_a_seed() {
        let exp = crate::config::Experiment::parse(
            std::path::Path::new("e.yaml"),
            "experiment: e\ngroups:\n  g:\n    tasks: [wave_square, wave_cosine]\n    algorithms: [sac]\n    regularisers: [vanilla, caps]\n    seeds: [0, 1, 2]\n",
        )
        .unwrap();
        let specs = exp.expand(None).unwrap();
        let order: Vec<(u64, &str)> = seed_major(specs.iter().collect()).iter().map(|s| (s.seed, s.id.as_str())).collect();
        let first_of_each_seed: Vec<&str> = specs.iter().filter(|s| s.seed == 0).map(|s| s.id.as_str()).collect();
        assert_eq!(order.iter().take(4).map(|(_, id)| *id).collect::<Vec<_>>(), first_of_each_seed);
        assert!(order.windows(2).all(|w| w[0].0 <= w[1].0), "{order:?}");
    }

    #[test]
    fn the_first_items_start_first_and_every_output_comes_back_in_order() {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        let items: Vec<usize> = (0..8).collect();
        let started = (Mutex::new(Vec::new()), Condvar::new());
        // Items 0 and 1 each wait (up to 10 s) for the other to have started, so that
        // neither thread can take a later item before both have: the log's first two
        // are 0 and 1 exactly when the scheduler starts the items in their order.
        let outputs = in_order(&pool, &items, |&i| {
            let (log, cv) = &started;
            let mut l = log.lock().unwrap();
            l.push(i);
            cv.notify_all();
            if i < 2 {
                drop(cv.wait_timeout_while(l, Duration::from_secs(10), |l| !(l.contains(&0) && l.contains(&1))).unwrap());
            }
            i * 10
        });
        assert_eq!(outputs, items.iter().map(|i| i * 10).collect::<Vec<_>>());
        let log = started.0.into_inner().unwrap();
        let first: HashSet<usize> = log[..2].iter().copied().collect();
        assert_eq!(first, HashSet::from([0, 1]), "start order {log:?}");
    }
}
