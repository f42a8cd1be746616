//! What each subcommand does: each reads its arguments, calls the library and
//! writes what it says to standard output through `outln!`.
use std::path::PathBuf;
use std::process::ExitCode;

use crate::bench;
use crate::cli::{BenchCommand, Command};

mod experiment;
mod parity;
mod report;

/// Runs one subcommand.
pub fn dispatch(command: Command) -> anyhow::Result<ExitCode> {
    match command {
        Command::Plan(args) => experiment::plan(args),
        Command::Run(args) => experiment::run(args),
        Command::Submit(args) => experiment::submit(args),
        Command::Status(args) => experiment::status(args),
        Command::Report(args) => report::report(args),
        Command::Verify(args) => report::verify(args),
        Command::Export(args) => report::export(args),
        Command::Stats(args) => report::stats(args),
        Command::Rollout(args) => parity::rollout(args),
        Command::InitStates(args) => parity::init_states(args),
        Command::CarRacingTrack(args) => parity::car_racing_track(args),
        Command::CarRacingRollout(args) => parity::car_racing_rollout(args),
        Command::Bench { what } => run_bench(what),
    }
}

fn run_bench(what: BenchCommand) -> anyhow::Result<ExitCode> {
    match what {
        BenchCommand::Env { steps, repeats, python, script, save } => {
            let report = bench::env::env(steps, repeats, &python, &script)?;
            out!("{report}");
            save_for_plan(save.as_deref(), &report.step_costs(), "step costs")?;
        }
        BenchCommand::Train { steps, learning_starts, repeats, python, script } => {
            out!("{}", bench::train::train(steps, learning_starts, repeats, &python, &script)?)
        }
        BenchCommand::Calibrate { results, rates, step_costs, save } => {
            let report = bench::calibrate::calibrate(&results, &rates, &step_costs)?;
            out!("{report}");
            save_for_plan(save.as_deref(), &report.after, "refitted rates")?;
        }
        BenchCommand::Gemm => {
            bench_suite::nn::use_one_compute_thread();
            out!("{}", bench::gemm::gemm_table(&bench::gemm::gemm_shapes()));
        }
        BenchCommand::Sweep { file, profile, jobs, repeats } => {
            let runs = bench_suite::config::Experiment::load(&file)?.expand(Some(&profile))?;
            out!("{}", bench::sweep::sweep(&runs, jobs, repeats)?);
        }
        BenchCommand::Learner { updates, in_run_updates, repeats, python, script, save } => {
            let report = bench::learner::learner(updates, repeats, in_run_updates, &python, &script)?;
            out!("{report}");
            save_for_plan(save.as_deref(), &report.measured_rates(), "rates")?;
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// Writes a benchmark's measurements for the cost model to `path`, if given.
fn save_for_plan(path: Option<&std::path::Path>, measured: &impl serde::Serialize, what: &str) -> anyhow::Result<()> {
    if let Some(path) = path {
        bench_suite::results::write_atomic(path, &serde_json::to_vec_pretty(measured)?)?;
        outln!("{what} saved to {} (`bench-suite plan` uses them)", path.display());
    }
    Ok(())
}

/// The profiles whose results are kept in the repository (`reports/results/<profile>/`);
/// every other profile's go to the ignored `results/<profile>/`.
const COMMITTED_PROFILES: [&str; 2] = ["full", "long"];

/// `--results` if given, else the profile's folder.
fn results_dir(profile: &Option<String>, explicit: Option<PathBuf>) -> PathBuf {
    explicit.unwrap_or_else(|| {
        let p = profile.as_deref().unwrap_or("full");
        if COMMITTED_PROFILES.contains(&p) { PathBuf::from("reports/results").join(p) } else { PathBuf::from("results").join(p) }
    })
}
