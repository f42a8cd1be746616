//! `bench-suite`: plan, run and report the Grad-CAPS experiments.
//!
//! The binary's own modules: [`cli`] (the arguments), [`commands`] (what each
//! subcommand does, on the library) and [`bench`] (the `bench` subcommands).
use std::process::ExitCode;

use clap::Parser;

/// `println!` that returns the write's error instead of panicking: a reader
/// that stops early (`plan … | head -1`) closes the pipe, and the command then
/// ends quietly, as `ripgrep` and the other tools of a pipeline do.
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout().lock(), $($arg)*)?
    }};
}

/// `print!` of [`outln!`]'s kind.
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        write!(std::io::stdout().lock(), $($arg)*)?
    }};
}

mod bench;
mod cli;
mod commands;

fn main() -> ExitCode {
    // Before any thread exists and before libtorch runs: its CPU kernels on
    // one instruction set (see `nn::isa`), so that results do not depend on
    // the CPU's vector width.
    // SAFETY: the first statement of `main`, single-threaded.
    unsafe { bench_suite::nn::isa::pin_libtorch() };
    // MuJoCo's log goes through `log` (envs installs the hook); its warnings at
    // model load are deprecation notes about the references' own MJCF, repeated
    // for every environment built. Physics trouble reaches `info` instead.
    tracing_subscriber::fmt()
        .with_env_filter(tracing_subscriber::EnvFilter::try_from_default_env().unwrap_or_else(|_| "info,mujoco=error".into()))
        .with_writer(std::io::stderr)
        .with_target(false)
        .init();
    if let Err(e) = bench_suite::nn::isa::Level::from_env() {
        eprintln!("error: {e}");
        return ExitCode::FAILURE;
    }
    match commands::dispatch(cli::Cli::parse().command) {
        Ok(code) => code,
        // The reader of standard output has gone (see `outln!`): nothing more to say.
        Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| c.downcast_ref::<std::io::Error>().is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe))
}
