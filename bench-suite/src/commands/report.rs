//! `report` and `stats`: tables, figures and the document from result files;
//! rliable's estimates of a score matrix; `verify`: committed results rerun and compared;
//! `export`: the results as tidy tables.
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use bench_suite::report;

use super::results_dir;
use crate::cli::{ExportArgs, ReportArgs, StatsArgs, VerifyArgs};

/// Writes the report from the results.
pub fn report(args: ReportArgs) -> anyhow::Result<ExitCode> {
    let ReportArgs { profile, results, out, experiments, paper, references } = args;
    let out = out.unwrap_or_else(|| match &profile {
        None => PathBuf::from("reports"),
        Some(p) => PathBuf::from("reports").join(p),
    });
    let results = results.unwrap_or_else(|| if profile.is_none() { PathBuf::from("reports/results") } else { results_dir(&profile, None) });
    let paths = report::ReportPaths { results, experiments, paper, references, out };
    let summary = report::make_report(&paths).context("making the report")?;
    outln!("report: {} runs read; wrote {} files under {}", summary.runs, summary.written.len(), paths.out.display());
    Ok(ExitCode::SUCCESS)
}

/// Prints the interval estimates of a score matrix (JSON).
pub fn stats(args: StatsArgs) -> anyhow::Result<ExitCode> {
    let StatsArgs { file } = args;
    let text = std::fs::read_to_string(&file).with_context(|| format!("reading {}", file.display()))?;
    let input: report::stats::StatsInput = serde_json::from_str(&text).with_context(|| format!("{}: not a stats input", file.display()))?;
    let out = report::stats::estimates(&input).with_context(|| file.display().to_string())?;
    outln!("{}", serde_json::to_string_pretty(&out)?);
    Ok(ExitCode::SUCCESS)
}

/// Reruns result files and compares the bytes; fails if any differs.
pub fn verify(args: VerifyArgs) -> anyhow::Result<ExitCode> {
    use bench_suite::verify::{self, Verdict};
    let VerifyArgs { results, sample, seed, jobs } = args;
    let chosen = verify::choose(&results, sample, seed)?;
    outln!("verify: rerunning {} result files under {} ({jobs} at a time)", chosen.len(), results.display());
    // As each rerun finishes (a closed pipe only stops the lines).
    let verdicts = verify::verify(&chosen, jobs, &|path, v| {
        use std::io::Write;
        let line = match v {
            Verdict::Reproduced => format!("reproduced  {} (byte for byte)", path.display()),
            Verdict::ReproducedWithNewFields(added) => {
                format!("reproduced  {} (every value of the file; the rerun adds {}, which the file predates)", path.display(), added.join(", "))
            }
            Verdict::Differs(at) => format!("DIFFERS     {}: first at {at}", path.display()),
            Verdict::Refused(why) => format!("not rerun   {}: {why}", path.display()),
        };
        let _ = writeln!(std::io::stdout().lock(), "{line}");
    })?;
    let count = |f: &dyn Fn(&Verdict) -> bool| verdicts.iter().filter(|v| f(v)).count();
    let (same, differ) = (count(&|v| matches!(v, Verdict::Reproduced | Verdict::ReproducedWithNewFields(_))), count(&|v| matches!(v, Verdict::Differs(_))));
    outln!(
        "verify: {same} of {} reproduced (every value the file holds), {differ} differ, {} not rerun (other numerics)",
        verdicts.len(),
        verdicts.len() - same - differ
    );
    Ok(if differ == 0 { ExitCode::SUCCESS } else { ExitCode::FAILURE })
}

/// Writes the results below a folder as the two tidy tables.
pub fn export(args: ExportArgs) -> anyhow::Result<ExitCode> {
    let ExportArgs { results, out, no_csv } = args;
    let done = bench_suite::export::export(&results, &out, !no_csv).with_context(|| format!("exporting {}", results.display()))?;
    outln!("export: {} runs, {} evaluation rows, from {}", done.runs, done.evaluation_rows, results.display());
    for (path, bytes) in &done.files {
        outln!("  {} ({:.1} MiB)", path.display(), *bytes as f64 / (1024.0 * 1024.0));
    }
    Ok(ExitCode::SUCCESS)
}
