//! `plan`, `run`, `submit` and `status`: an experiment file's runs, costed, trained,
//! sent to Slurm or looked up.
use std::process::ExitCode;

use anyhow::Context;
use bench_suite::{config::Experiment, cost, harness, runner, slurm};

use super::results_dir;
use crate::cli::{CostArgs, PlanArgs, RunArgs, StatusArgs, SubmitArgs};

/// Lists the runs with their estimated cost.
pub fn plan(args: PlanArgs) -> anyhow::Result<ExitCode> {
    let PlanArgs { file, profile, jobs, results, reuse_from, continue_from, cost: CostArgs { rates, step_costs, max_run_hours } } = args;
    let exp = Experiment::load(&file)?;
    let mut runs = exp.expand(profile.as_deref())?;
    let expanded = runs.len();
    if let Some(dir) = &results {
        runs.retain(|spec| !bench_suite::results::is_complete(dir, spec));
    }
    let mut notes = Vec::new();
    if !reuse_from.is_empty() {
        let pending: Vec<_> = runs.iter().collect();
        let reusable = bench_suite::results::find_reusable(&reuse_from, &pending)?;
        let taken: std::collections::BTreeSet<String> = reusable.found.iter().map(|(s, ..)| s.id.clone()).collect();
        notes.push(format!("besides {} runs that --reuse-from takes", taken.len()));
        runs.retain(|s| !taken.contains(&s.id));
    }
    let continued: std::collections::BTreeMap<String, u64> = if continue_from.is_empty() {
        Default::default()
    } else {
        let pending: Vec<_> = runs.iter().collect();
        runner::find_continuations(&continue_from, &pending)?.into_iter().map(|(s, _, steps)| (s.id.clone(), steps)).collect()
    };
    if !continue_from.is_empty() {
        notes.push(format!("{} runs costed from the step --continue-from starts them at", continued.len()));
    }
    let measured = cost::Rates::load(&rates, &step_costs);
    let mut planned = cost::plan(&runs, &measured);
    // A continued run costs what its steps after the shorter run's end cost.
    for p in &mut planned {
        if let Some(&from) = continued.get(&p.spec.id) {
            p.seconds -= cost::plan(&[bench_suite::config::RunSpec { steps: from, ..p.spec.clone() }], &measured)[0].seconds;
        }
    }
    cost::check_ceiling(&planned, max_run_hours)?;
    outln!("{:<58} {:<12} {:<5} {:<10} {:>5} {:>9} {:>9}", "id", "task", "algo", "regulariser", "seed", "steps", "est. s");
    for p in &planned {
        let s = &p.spec;
        let from = continued.get(&s.id).map_or(String::new(), |k| format!("  (from step {k})"));
        outln!(
            "{:<58} {:<12} {:<5} {:<10} {:>5} {:>9} {:>9.0}{from}",
            s.id,
            s.task.name(),
            s.algorithm.kind().name(),
            s.regulariser.kind().name(),
            s.seed,
            s.steps,
            p.seconds
        );
    }
    // Folded from +0.0: an empty sum of f64 is −0.0, which would print as "-0.00".
    let total = planned.iter().map(|p| p.seconds).fold(0.0, |a, b| a + b);
    let longest = planned.iter().map(|p| p.seconds).fold(0.0, f64::max);
    let wall = (total / jobs.max(1) as f64).max(longest);
    let wall_text = if wall < 7200.0 { format!("{:.1} min", wall / 60.0) } else { format!("{:.1} h", wall / 3600.0) };
    let learner = match &measured.learner {
        Some(_) => format!("learner rates measured in {}", rates.display()),
        None => format!("built-in learner rates ({} not found: run `bench-suite bench learner --save`)", rates.display()),
    };
    let steps = match &measured.steps {
        Some(_) => format!("step costs measured in {}", step_costs.display()),
        None => format!("built-in step costs ({} not found: run `bench-suite bench env --save`)", step_costs.display()),
    };
    let source = format!("{learner}; {steps}");
    let counted = match &results {
        Some(dir) => format!("{} of {expanded} runs without a complete result in {}", planned.len(), dir.display()),
        None => format!("{} runs", planned.len()),
    };
    let notes = if notes.is_empty() { String::new() } else { format!(" ({})", notes.join("; ")) };
    outln!("{counted}{notes}; estimated {:.2} core-hours, about {wall_text} of wall time with {jobs} parallel runs ({source})", total / 3600.0);
    Ok(ExitCode::SUCCESS)
}

/// Trains every run without a complete result.
pub fn run(args: RunArgs) -> anyhow::Result<ExitCode> {
    let RunArgs {
        file,
        profile,
        jobs,
        results,
        quiet,
        only,
        reuse_from,
        keep_end_checkpoint,
        continue_from,
        checkpoint_minutes,
        checkpoint_steps,
        cost: CostArgs { rates, step_costs, max_run_hours },
    } = args;
    anyhow::ensure!(
        checkpoint_minutes.is_finite() && checkpoint_minutes >= 0.0,
        "--checkpoint-minutes must be a number of minutes ≥ 0, not {checkpoint_minutes}"
    );
    let checkpoints = match checkpoint_steps {
        Some(0) => anyhow::bail!("--checkpoint-steps must be at least 1"),
        Some(n) => Some(runner::Every::Steps(n)),
        None if checkpoint_minutes == 0.0 => None,
        None => Some(runner::Every::Wall(std::time::Duration::from_secs_f64(checkpoint_minutes * 60.0))),
    };
    anyhow::ensure!(
        checkpoints.is_some() || !keep_end_checkpoint && continue_from.is_empty(),
        "--keep-end-checkpoint and --continue-from work through checkpoints, which --checkpoint-minutes 0 turns off"
    );
    let exp = Experiment::load(&file)?;
    let mut runs = exp.expand(profile.as_deref())?;
    if !only.is_empty() {
        if let Some(missing) = only.iter().find(|id| !runs.iter().any(|r| &r.id == *id)) {
            anyhow::bail!("{}: no run `{missing}` under profile {} (`bench-suite plan` lists them)", file.display(), profile.as_deref().unwrap_or("full"));
        }
        runs.retain(|r| only.contains(&r.id));
    }
    cost::check_ceiling(&cost::plan(&runs, &cost::Rates::load(&rates, &step_costs)), max_run_hours)?;
    let dir = results_dir(&profile, results);
    bench_suite::results::claim_namespace(&dir, &exp.file.experiment, &file)?;
    if !reuse_from.is_empty() {
        let reused = bench_suite::results::reuse(&dir, &reuse_from, &runs)?;
        let sources: Vec<String> = reuse_from.iter().map(|s| s.display().to_string()).collect();
        outln!("{}: {} runs reused from {} (the same computation under another group or experiment)", file.display(), reused.taken.len(), sources.join(", "));
        if !reused.unportable.is_empty() {
            outln!(
                "{}: {} runs not reused, since their only match there was made with MKL's products (no machine fingerprint), which this build does not compute: {}",
                file.display(),
                reused.unportable.len(),
                reused.unportable.join(", ")
            );
        }
    }
    if !continue_from.is_empty() {
        let continued = bench_suite::runner::continue_from(&dir, &continue_from, &runs)?;
        outln!("{}: {} runs continue from the end of a shorter run of the same computation", file.display(), continued.len());
        for (id, from, steps) in &continued {
            outln!("  {id}: from step {steps} of {}", from.display());
        }
    }
    let start = std::time::Instant::now();
    let summary = harness::run_sweep(&runs, &dir, jobs, !quiet, checkpoints, keep_end_checkpoint)?;
    outln!(
        "{}: {} runs completed, {} already complete, {} failed, {} being trained by another process, in {:.1} s; results in {}",
        file.display(),
        summary.completed.len(),
        summary.skipped,
        summary.failed.len(),
        summary.claimed_elsewhere.len(),
        start.elapsed().as_secs_f64(),
        dir.join(&exp.file.experiment).display()
    );
    for (id, e) in &summary.failed {
        eprintln!("failed: {id}: {e}");
    }
    if !summary.interrupted.is_empty() {
        eprintln!(
            "stopped by a signal: {} runs left to do ({}); the same command resumes them from their checkpoints",
            summary.interrupted.len(),
            summary.interrupted.join(", ")
        );
        // EX_TEMPFAIL: try again.
        return Ok(ExitCode::from(75));
    }
    Ok(if summary.failed.is_empty() { ExitCode::SUCCESS } else { ExitCode::FAILURE })
}

/// Sends the runs without a complete result to Slurm as job arrays.
pub fn submit(args: SubmitArgs) -> anyhow::Result<ExitCode> {
    let SubmitArgs { file, profile, results, partition, max_parallel, time_factor, dry_run, cost: CostArgs { rates, step_costs, max_run_hours } } = args;
    let exp = Experiment::load(&file)?;
    let runs = exp.expand(profile.as_deref())?;
    let measured = cost::Rates::load(&rates, &step_costs);
    cost::check_ceiling(&cost::plan(&runs, &measured), max_run_hours)?;
    let dir = results_dir(&profile, results);
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    bench_suite::results::claim_namespace(&dir, &exp.file.experiment, &file)?;
    let absolute = |p: &std::path::Path| std::path::absolute(p).with_context(|| format!("resolving {}", p.display()));
    let how = slurm::Invocation {
        exe: std::env::current_exe().context("locating this binary")?,
        file: absolute(&file)?,
        profile: profile.clone(),
        results: absolute(&dir)?,
        workdir: absolute(std::path::Path::new("."))?,
    };
    let opts = slurm::SubmitOptions { partition, max_parallel, time_factor };
    let submitted = slurm::submit(&runs, &how, &measured, &opts, dry_run)?;
    if submitted.is_empty() {
        outln!("{}: all {} runs are complete in {}; nothing to submit", file.display(), runs.len(), dir.display());
    }
    for (folder, job, submission) in &submitted {
        if dry_run {
            out!("{}", job.script);
        }
        outln!(
            "{}: {} of {} runs {} as one array ({} CPUs, {} MiB, {} each); script, logs and record in {}",
            file.display(),
            job.runs.len(),
            runs.len(),
            match &submission.job_id {
                Some(id) => format!("submitted as job {id}"),
                None => "written (dry run, not submitted)".into(),
            },
            job.cpus,
            job.mem_mib,
            slurm::slurm_time(job.time_seconds),
            folder.display()
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// Says where each run stands.
pub fn status(args: StatusArgs) -> anyhow::Result<ExitCode> {
    let StatusArgs { file, profile, results } = args;
    let exp = Experiment::load(&file)?;
    let runs = exp.expand(profile.as_deref())?;
    let dir = results_dir(&profile, results);
    let states = slurm::status(&runs, &dir);
    let mut counts = std::collections::BTreeMap::<&str, usize>::new();
    for ((id, state), spec) in states.iter().zip(&runs) {
        *counts.entry(state.name()).or_default() += 1;
        // A checkpoint is not a result: the run is still to do, from there.
        let checkpoint = std::fs::metadata(bench_suite::checkpoint::checkpoint_path(&dir, spec))
            .ok()
            .filter(|_| !matches!(state, slurm::RunState::Complete))
            .and_then(|m| m.modified().ok()?.elapsed().ok())
            .map(|age| format!(" (resumes from its checkpoint, written {:.0} min ago)", age.as_secs_f64() / 60.0))
            .unwrap_or_default();
        match state {
            slurm::RunState::Failed(why) => outln!("{:<9} {id}: {why}{checkpoint}", state.name()),
            _ => outln!("{:<9} {id}{checkpoint}", state.name()),
        }
    }
    let counts: Vec<String> = counts.iter().map(|(k, v)| format!("{v} {k}")).collect();
    outln!("{}: {} runs: {}", file.display(), states.len(), counts.join(", "));
    Ok(ExitCode::SUCCESS)
}
