//! `bench-suite`: plan, run and report the Grad-CAPS experiments.
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use bench_suite::{config::Experiment, harness, report};
use clap::{Parser, Subcommand};

/// Reproduce the experiments of "Gradient-based Regularization for Action
/// Smoothness in Robotic Control with Reinforcement Learning" (Grad-CAPS).
#[derive(Parser)]
#[command(version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// List the runs an experiment file expands into, with their estimated cost.
    Plan {
        /// Experiment file (YAML).
        file: PathBuf,
        /// Profile to apply (e.g. `smoke`); none runs the full experiment.
        #[arg(long)]
        profile: Option<String>,
        /// Parallel runs assumed for the wall-time estimate.
        #[arg(long, default_value_t = default_jobs())]
        jobs: usize,
    },
    /// Run every run of an experiment file that has no complete result yet.
    Run {
        /// Experiment file (YAML).
        file: PathBuf,
        /// Profile to apply (e.g. `smoke`); none runs the full experiment.
        #[arg(long)]
        profile: Option<String>,
        /// Runs in parallel (one libtorch thread each).
        #[arg(long, default_value_t = default_jobs())]
        jobs: usize,
        /// Results folder [default: results/<profile>, results/full without one].
        #[arg(long)]
        results: Option<PathBuf>,
        /// Hide the progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// Aggregate result files into tables, figures and a README.
    Report {
        /// Profile whose results to read (sets the default --results and --out).
        #[arg(long)]
        profile: Option<String>,
        /// Results folder [default: results/<profile>, results/full without one].
        #[arg(long)]
        results: Option<PathBuf>,
        /// Output folder [default: reports/ for the full profile, reports/<profile>/ otherwise].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Folder of experiment files.
        #[arg(long, default_value = "experiments")]
        experiments: PathBuf,
        /// Folder of the paper's numbers.
        #[arg(long, default_value = "reports/paper")]
        paper: PathBuf,
    },
}

fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

fn results_dir(profile: &Option<String>, explicit: Option<PathBuf>) -> PathBuf {
    explicit.unwrap_or_else(|| PathBuf::from("results").join(profile.as_deref().unwrap_or("full")))
}

fn main() -> ExitCode {
    tracing_subscriber::fmt()
        .with_env_filter(tracing_subscriber::EnvFilter::try_from_default_env().unwrap_or_else(|_| "info".into()))
        .with_writer(std::io::stderr)
        .with_target(false)
        .init();
    match real_main(Cli::parse()) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn real_main(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        Command::Plan { file, profile, jobs } => {
            let exp = Experiment::load(&file)?;
            let runs = exp.expand(profile.as_deref())?;
            let planned = harness::plan(&runs);
            println!("{:<58} {:<12} {:<5} {:<10} {:>5} {:>9} {:>9}", "id", "task", "algo", "regulariser", "seed", "steps", "est. s");
            for p in &planned {
                let s = &p.spec;
                println!(
                    "{:<58} {:<12} {:<5} {:<10} {:>5} {:>9} {:>9.0}",
                    s.id,
                    s.task.name(),
                    s.algorithm.kind().name(),
                    s.regulariser.kind().name(),
                    s.seed,
                    s.steps,
                    p.seconds
                );
            }
            let total: f64 = planned.iter().map(|p| p.seconds).sum();
            let longest = planned.iter().map(|p| p.seconds).fold(0.0, f64::max);
            let wall = (total / jobs.max(1) as f64).max(longest);
            println!(
                "{} runs; estimated {:.2} core-hours, about {:.1} min of wall time with {jobs} parallel runs (model: harness::estimated_seconds)",
                planned.len(),
                total / 3600.0,
                wall / 60.0
            );
            Ok(ExitCode::SUCCESS)
        }
        Command::Run { file, profile, jobs, results, quiet } => {
            let exp = Experiment::load(&file)?;
            let runs = exp.expand(profile.as_deref())?;
            let dir = results_dir(&profile, results);
            let start = std::time::Instant::now();
            let summary = harness::run_sweep(&runs, &dir, jobs, !quiet)?;
            println!(
                "{}: {} runs completed, {} already complete, {} failed, in {:.1} s; results in {}",
                file.display(),
                summary.completed.len(),
                summary.skipped,
                summary.failed.len(),
                start.elapsed().as_secs_f64(),
                dir.join(&exp.file.experiment).display()
            );
            for (id, e) in &summary.failed {
                eprintln!("failed: {id}: {e}");
            }
            Ok(if summary.failed.is_empty() { ExitCode::SUCCESS } else { ExitCode::FAILURE })
        }
        Command::Report { profile, results, out, experiments, paper } => {
            let out = out.unwrap_or_else(|| match &profile {
                None => PathBuf::from("reports"),
                Some(p) => PathBuf::from("reports").join(p),
            });
            let paths = report::ReportPaths { results: results_dir(&profile, results), experiments, paper, out };
            let summary = report::make_report(&paths).context("making the report")?;
            println!("report: {} runs read; wrote {} files under {}", summary.runs, summary.written.len(), paths.out.display());
            Ok(ExitCode::SUCCESS)
        }
    }
}
