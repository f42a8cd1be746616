//! Slurm job arrays: one array task per run, each running exactly that run
//! through the same `bench-suite run` a local sweep uses, so a cluster writes
//! the same result files (and claims runs the same way, so an array and a
//! local sweep on one folder never train a run twice).
//!
//! `submit` writes `<results>/.slurm/<experiment>-<n>/`: `job.sbatch` (the
//! script), `submission.json` (its job id and the run of each array index)
//! and `logs/<index>.log`. `status` reads the result files, failure files and
//! claims, and asks `squeue` (then `sacct`) about the submissions it finds.
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::Context;
use serde::{Deserialize, Serialize};

use crate::config::RunSpec;
use crate::cost::{self, Rates};
use crate::results;

/// Memory every run needs beside its replay buffer: libtorch, the networks,
/// the environment and the evaluation traces.
const BASE_MEMORY_BYTES: f64 = 2.0 * (1u64 << 30) as f64;

/// How the array is asked of Slurm.
#[derive(Debug, Clone, Default)]
pub struct SubmitOptions {
    /// `--partition`, if any.
    pub partition: Option<String>,
    /// At most this many array tasks at once (`--array=…%N`).
    pub max_parallel: Option<usize>,
    /// `--time` is the longest run's estimate times this factor (at least
    /// 15 minutes); the estimate is for this project's machine kind.
    pub time_factor: f64,
}

/// One submitted array, as `submission.json` records it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Submission {
    /// Slurm's job id (absent for a dry run).
    pub job_id: Option<String>,
    /// The run id of each array index.
    pub runs: Vec<String>,
}

/// The script and the resources it asks for.
#[derive(Debug, Clone, PartialEq)]
pub struct ArrayJob {
    /// The sbatch script.
    pub script: String,
    /// `--cpus-per-task`.
    pub cpus: usize,
    /// `--mem`, MiB.
    pub mem_mib: u64,
    /// `--time`, seconds.
    pub time_seconds: u64,
    /// The run of each array index.
    pub runs: Vec<String>,
}

/// What `bench-suite run` each array task calls, and where.
#[derive(Debug, Clone)]
pub struct Invocation {
    /// The `bench-suite` binary (absolute).
    pub exe: PathBuf,
    /// The experiment file (absolute).
    pub file: PathBuf,
    /// The profile, if any.
    pub profile: Option<String>,
    /// The results folder (absolute).
    pub results: PathBuf,
    /// The working directory of every task (absolute).
    pub workdir: PathBuf,
}

/// Quotes `s` for a POSIX shell.
fn shell_quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

/// Quotes `s` as one argument of an `#SBATCH` line: sbatch reads such a line
/// as a command line of its own, where a backslash escapes the next
/// character (inside quotes too), quotes group, and an unquoted `#` begins a
/// comment; inside double quotes with `\` and `"` escaped, every character
/// stands for itself.
fn sbatch_quote(s: &str) -> String {
    format!("\"{}\"", s.replace('\\', r"\\").replace('"', "\\\""))
}

/// Refuses a value with a control character: a newline in a value written
/// into `job.sbatch` would end its line there and run the rest as a command.
fn no_control_characters(what: &str, value: &str) -> anyhow::Result<()> {
    match value.chars().find(|c| c.is_control()) {
        Some(c) => anyhow::bail!("{what} `{}` holds the control character {c:?}: it cannot be written into a job script", value.escape_debug()),
        None => Ok(()),
    }
}

/// `D-HH:MM:SS`, Slurm's `--time` form.
pub fn slurm_time(seconds: u64) -> String {
    let (d, rest) = (seconds / 86_400, seconds % 86_400);
    format!("{d}-{:02}:{:02}:{:02}", rest / 3600, rest % 3600 / 60, rest % 60)
}

/// The array job for `pending` (non-empty): one task per run, the resources
/// of the most demanding run for every task (`submit` groups runs by thread
/// count first).
pub fn array_job(pending: &[RunSpec], how: &Invocation, logs: &Path, rates: &Rates, opts: &SubmitOptions) -> anyhow::Result<ArrayJob> {
    for (what, value) in [
        ("the bench-suite binary's path", how.exe.to_string_lossy()),
        ("the experiment file's path", how.file.to_string_lossy()),
        ("the results folder", how.results.to_string_lossy()),
        ("the working folder", how.workdir.to_string_lossy()),
        ("the logs folder", logs.to_string_lossy()),
        ("the partition", opts.partition.as_deref().unwrap_or_default().into()),
        ("the profile", how.profile.as_deref().unwrap_or_default().into()),
    ] {
        no_control_characters(what, &value)?;
    }
    let cpus = pending.iter().map(|s| s.algorithm.threads()).max().unwrap_or(1);
    let mem = pending.iter().map(RunSpec::replay_bytes).fold(0.0, f64::max) + BASE_MEMORY_BYTES;
    let mem_mib = (mem / (1u64 << 20) as f64).ceil() as u64;
    let longest = pending.iter().map(|s| cost::estimated_seconds(s, rates)).fold(0.0, f64::max);
    let time_seconds = ((longest * opts.time_factor).max(900.0) / 60.0).ceil() as u64 * 60;
    let runs: Vec<String> = pending.iter().map(|s| s.id.clone()).collect();
    let experiment = pending.first().map_or("runs", |s| s.experiment.as_str());
    let throttle = opts.max_parallel.map(|n| format!("%{n}")).unwrap_or_default();
    let mut s = String::from("#!/bin/bash\n");
    s += &format!("#SBATCH --job-name={}\n", sbatch_quote(&format!("gradcaps-{experiment}")));
    s += &format!("#SBATCH --array=0-{}{throttle}\n", runs.len() - 1);
    s += &format!("#SBATCH --cpus-per-task={cpus}\n");
    s += &format!("#SBATCH --mem={mem_mib}M\n");
    s += &format!("#SBATCH --time={}\n", slurm_time(time_seconds));
    // `%` begins one of Slurm's file-name patterns (`%a`: the array index); `%%` is a `%`.
    s += &format!("#SBATCH --output={}\n", sbatch_quote(&format!("{}/%a.log", logs.to_string_lossy().replace('%', "%%"))));
    s += &format!("#SBATCH --chdir={}\n", sbatch_quote(&how.workdir.to_string_lossy()));
    if let Some(p) = &opts.partition {
        s += &format!("#SBATCH --partition={}\n", sbatch_quote(p));
    }
    // A preempted or requeued task starts again and resumes from its
    // checkpoint: SIGTERM two minutes before the time limit (and on preemption
    // or `scontrol requeue`) makes the run write one and stop.
    s += "#SBATCH --requeue\n";
    s += &format!("#SBATCH --signal=B:TERM@{SIGNAL_SECONDS_BEFORE_LIMIT}\n");
    s += "#SBATCH --open-mode=append\n";
    s += "set -euo pipefail\n";
    s += "# Run ids are plain identifiers (the experiment file's names), one per array index.\n";
    s += "runs=(\n";
    for id in &runs {
        s += &format!("  {}\n", shell_quote(id));
    }
    s += ")\n";
    let profile = how.profile.as_ref().map(|p| format!(" --profile {}", shell_quote(p))).unwrap_or_default();
    s += &format!(
        "exec {} run {}{profile} --results {} --only \"${{runs[$SLURM_ARRAY_TASK_ID]}}\" --jobs 1 --quiet\n",
        shell_quote(&how.exe.to_string_lossy()),
        shell_quote(&how.file.to_string_lossy()),
        shell_quote(&how.results.to_string_lossy()),
    );
    Ok(ArrayJob { script: s, cpus, mem_mib, time_seconds, runs })
}

/// Seconds before the time limit at which a task is sent SIGTERM (its run
/// writes a checkpoint in well under a second; the rest is margin).
const SIGNAL_SECONDS_BEFORE_LIMIT: u64 = 120;

/// The folder of every submission under `results`.
pub fn submissions_dir(results: &Path) -> PathBuf {
    results.join(".slurm")
}

/// Writes array jobs for the runs of `specs` that are not complete, one
/// array per thread count (so D4PG's runs ask for their actor threads and no
/// other run does), each into a new submission folder, and unless `dry_run`
/// submits them with `sbatch`. Returns each folder and what was recorded;
/// none when every run is complete.
pub fn submit(specs: &[RunSpec], how: &Invocation, rates: &Rates, opts: &SubmitOptions, dry_run: bool) -> anyhow::Result<Vec<(PathBuf, ArrayJob, Submission)>> {
    results::check_writable(&how.results, specs)?;
    let pending: Vec<RunSpec> = specs.iter().filter(|s| !results::is_complete(&how.results, s)).cloned().collect();
    let mut by_threads: BTreeMap<usize, Vec<RunSpec>> = BTreeMap::new();
    for s in pending {
        by_threads.entry(s.algorithm.threads()).or_default().push(s);
    }
    let base = submissions_dir(&how.results);
    let mut submitted = Vec::new();
    for runs in by_threads.values() {
        let n = std::fs::read_dir(&base).map(|d| d.count()).unwrap_or(0) + 1;
        let dir = base.join(format!("{}-{n:03}", runs[0].experiment));
        let logs = dir.join("logs");
        std::fs::create_dir_all(&logs).with_context(|| format!("creating {}", logs.display()))?;
        let job = array_job(runs, how, &logs, rates, opts)?;
        let script = dir.join("job.sbatch");
        results::write_atomic(&script, job.script.as_bytes())?;
        let mut submission = Submission { job_id: None, runs: job.runs.clone() };
        if !dry_run {
            let out = Command::new("sbatch").arg("--parsable").arg(&script).output().context("running sbatch (is Slurm installed, and this a submit host?)")?;
            anyhow::ensure!(out.status.success(), "sbatch {} failed: {}", script.display(), String::from_utf8_lossy(&out.stderr).trim());
            // `--parsable` prints `jobid[;cluster]`.
            let text = String::from_utf8_lossy(&out.stdout);
            let id = text.trim().split(';').next().unwrap_or_default().to_owned();
            anyhow::ensure!(!id.is_empty(), "sbatch printed no job id");
            submission.job_id = Some(id);
        }
        results::write_atomic(&dir.join("submission.json"), &serde_json::to_vec_pretty(&submission)?)?;
        submitted.push((dir, job, submission));
    }
    Ok(submitted)
}

/// Where one run stands.
#[derive(Debug, Clone, PartialEq)]
pub enum RunState {
    /// A result with exactly this spec.
    Complete,
    /// A failure file, with its reason; or Slurm's end state of the task
    /// that ran it, when the task died before it could record one.
    Failed(String),
    /// Some process holds the run's claim.
    Running,
    /// An array task for it waits in Slurm's queue.
    Queued,
    /// None of the above.
    Missing,
}

impl RunState {
    /// A short name for listings.
    pub fn name(&self) -> &'static str {
        match self {
            RunState::Complete => "complete",
            RunState::Failed(_) => "failed",
            RunState::Running => "running",
            RunState::Queued => "queued",
            RunState::Missing => "missing",
        }
    }
}

/// Slurm's state of each `(job id, array index)` of the submissions, from
/// `squeue` (jobs still known to the controller) or else `sacct`; empty
/// where neither is installed.
fn slurm_states(submissions: &[Submission]) -> BTreeMap<(String, usize), String> {
    let mut states = BTreeMap::new();
    for job in submissions.iter().filter_map(|s| s.job_id.as_deref()) {
        let queue = Command::new("squeue").args(["-h", "-r", "-t", "all", "-j", job, "-o", "%K|%T"]).output();
        let mut lines: Vec<(usize, String)> = match queue {
            Ok(o) if o.status.success() => parse_states(&String::from_utf8_lossy(&o.stdout), |k| k.parse().ok()),
            _ => Vec::new(),
        };
        if lines.is_empty() {
            let acct = Command::new("sacct").args(["-n", "-P", "-X", "-j", job, "-o", "JobID,State"]).output();
            if let Ok(o) = acct.as_ref()
                && o.status.success()
            {
                lines = parse_states(&String::from_utf8_lossy(&o.stdout), |k| k.rsplit_once('_').and_then(|(_, i)| i.parse().ok()));
            }
        }
        for (i, state) in lines {
            states.insert((job.to_owned(), i), state);
        }
    }
    states
}

/// `key|STATE` lines; `index` turns the key into an array index.
fn parse_states(text: &str, index: impl Fn(&str) -> Option<usize>) -> Vec<(usize, String)> {
    text.lines()
        .filter_map(|l| {
            let (k, state) = l.trim().split_once('|')?;
            // sacct writes `CANCELLED by 0`: the state is the first word.
            Some((index(k.trim())?, state.split_whitespace().next()?.to_owned()))
        })
        .collect()
}

/// The submissions recorded under `results`, oldest first.
pub fn load_submissions(results: &Path) -> Vec<Submission> {
    let Ok(dirs) = std::fs::read_dir(submissions_dir(results)) else { return Vec::new() };
    let mut dirs: Vec<PathBuf> = dirs.flatten().map(|e| e.path()).collect();
    dirs.sort();
    dirs.iter().filter_map(|d| serde_json::from_slice(&std::fs::read(d.join("submission.json")).ok()?).ok()).collect()
}

/// Where each of `specs` stands under `results`.
pub fn status(specs: &[RunSpec], results: &Path) -> Vec<(String, RunState)> {
    let submissions = load_submissions(results);
    let states = slurm_states(&submissions);
    // The latest submission of each run decides its Slurm state.
    let mut slurm: BTreeMap<&str, &str> = BTreeMap::new();
    for s in &submissions {
        let Some(job) = &s.job_id else { continue };
        for (i, id) in s.runs.iter().enumerate() {
            if let Some(state) = states.get(&(job.clone(), i)) {
                slurm.insert(id, state);
            }
        }
    }
    specs
        .iter()
        .map(|spec| {
            let state = if results::is_complete(results, spec) {
                RunState::Complete
            } else if let Some(f) = results::load_failure(results, spec).filter(|f| &f.spec == spec) {
                RunState::Failed(f.reason.lines().next().unwrap_or_default().to_owned())
            } else if results::is_claimed_elsewhere(results, spec) {
                RunState::Running
            } else {
                match slurm.get(spec.id.as_str()).copied() {
                    Some("PENDING" | "CONFIGURING" | "REQUEUED") => RunState::Queued,
                    Some("RUNNING" | "COMPLETING") => RunState::Running,
                    Some(s @ ("FAILED" | "CANCELLED" | "TIMEOUT" | "NODE_FAIL" | "OUT_OF_MEMORY" | "PREEMPTED" | "BOOT_FAIL" | "DEADLINE")) => {
                        RunState::Failed(format!("the Slurm task ended {s} without a result"))
                    }
                    _ => RunState::Missing,
                }
            };
            (spec.id.clone(), state)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Experiment;

    fn specs(yaml: &str, profile: Option<&str>) -> Vec<RunSpec> {
        let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(yaml)).unwrap();
        Experiment::parse(Path::new(yaml), &text).unwrap().expand(profile).unwrap()
    }

    fn how() -> Invocation {
        Invocation {
            exe: "/opt/suite/bench-suite".into(),
            file: "/home/me/it's/wave.yaml".into(),
            profile: Some("smoke".into()),
            results: "/scratch/r".into(),
            workdir: "/home/me".into(),
        }
    }

    #[test]
    fn slurm_time_is_days_hours_minutes_seconds() {
        assert_eq!(slurm_time(0), "0-00:00:00");
        assert_eq!(slurm_time(3661), "0-01:01:01");
        assert_eq!(slurm_time(2 * 86_400 + 59), "2-00:00:59");
    }

    #[test]
    fn one_array_task_per_run_with_the_runs_own_command() {
        let runs = specs("experiments/wave_tracking.yaml", Some("smoke"));
        let opts = SubmitOptions { time_factor: 2.0, max_parallel: Some(8), partition: Some("cpu".into()) };
        let job = array_job(&runs, &how(), Path::new("/scratch/r/.slurm/x/logs"), &Rates::default(), &opts).unwrap();
        assert_eq!(job.runs.len(), runs.len());
        assert!(job.script.contains(&format!("#SBATCH --array=0-{}%8\n", runs.len() - 1)), "{}", job.script);
        assert!(job.script.contains("#SBATCH --cpus-per-task=1\n"));
        assert!(job.script.contains("#SBATCH --partition=\"cpu\"\n"));
        assert!(job.script.contains("#SBATCH --time=0-00:15:00\n"), "short runs get the 15-minute floor: {}", job.script);
        assert!(job.script.contains("#SBATCH --output=\"/scratch/r/.slurm/x/logs/%a.log\"\n"));
        assert!(job.script.contains("#SBATCH --requeue\n#SBATCH --signal=B:TERM@120\n#SBATCH --open-mode=append\n"), "{}", job.script);
        // Every run id once, in order, and the task's command: the local `run`
        // of exactly one run, paths quoted for the shell.
        let listed: Vec<&str> = job.script.lines().skip_while(|l| *l != "runs=(").skip(1).take_while(|l| *l != ")").map(str::trim).collect();
        assert_eq!(listed, runs.iter().map(|r| format!("'{}'", r.id)).collect::<Vec<_>>());
        assert!(
            job.script.contains(
                "exec '/opt/suite/bench-suite' run '/home/me/it'\\''s/wave.yaml' --profile 'smoke' --results '/scratch/r' --only \"${runs[$SLURM_ARRAY_TASK_ID]}\" --jobs 1 --quiet\n"
            ),
            "{}",
            job.script
        );
    }

    #[test]
    fn d4pg_asks_for_its_actor_threads_and_a_long_run_for_its_time() {
        let runs = specs("experiments/dmcontrol.yaml", None);
        let d4pg: Vec<RunSpec> = runs.iter().filter(|r| r.algorithm.kind().name() == "d4pg").cloned().collect();
        let sac: Vec<RunSpec> = runs.iter().filter(|r| r.algorithm.kind().name() == "sac").cloned().collect();
        let opts = SubmitOptions { time_factor: 1.5, ..Default::default() };
        let job = array_job(&d4pg, &how(), Path::new("/l"), &Rates::default(), &opts).unwrap();
        assert_eq!(job.cpus, 1 + 4, "the learner and D4PG's four actor threads");
        let sac_job = array_job(&sac, &how(), Path::new("/l"), &Rates::default(), &opts).unwrap();
        assert_eq!(sac_job.cpus, 1);
        let longest = sac.iter().map(|s| cost::estimated_seconds(s, &Rates::default())).fold(0.0, f64::max);
        assert!(sac_job.time_seconds as f64 >= 1.5 * longest && (sac_job.time_seconds as f64) < 1.5 * longest + 60.0);
        // A 1M-transition buffer of walker (24 + 24 + 6 + 3 floats, 48 bytes of
        // bookkeeping) plus the 2 GiB base.
        let walker = sac.iter().filter(|s| s.task.name() == "walker_run").cloned().collect::<Vec<_>>();
        let mem = array_job(&walker, &how(), Path::new("/l"), &Rates::default(), &opts).unwrap().mem_mib;
        assert_eq!(mem, ((1e6 * ((2 * 24 + 6 + 3) * 4 + 48) as f64 + BASE_MEMORY_BYTES) / 1048576.0).ceil() as u64);
    }

    /// One `#SBATCH` line's arguments as sbatch reads them (its rules, see
    /// [`sbatch_quote`]): the stand-in for sbatch's parser.
    fn sbatch_arguments(line: &str) -> Vec<String> {
        let (mut args, mut cur, mut quote, mut escaped, mut any) = (Vec::new(), String::new(), None, false, false);
        for c in line.chars() {
            if escaped {
                cur.push(c);
                escaped = false;
            } else if c == '\\' {
                (escaped, any) = (true, true);
            } else if let Some(q) = quote {
                if c == q { quote = None } else { cur.push(c) }
            } else if c == '"' || c == '\'' {
                (quote, any) = (Some(c), true);
            } else if c == '#' {
                break;
            } else if c.is_whitespace() {
                if any {
                    args.push(std::mem::take(&mut cur));
                    any = false;
                }
            } else {
                cur.push(c);
                any = true;
            }
        }
        if any {
            args.push(cur);
        }
        args
    }

    #[test]
    fn hostile_paths_reach_sbatch_and_bash_as_themselves_and_run_nothing_else() {
        let tmp = tempfile::tempdir().unwrap();
        let weird = tmp.path().join("a b'c\"d$(touch PWNED)`touch PWNED2`#e %x;f");
        std::fs::create_dir_all(&weird).unwrap();
        // The stand-in for bench-suite: writes its arguments, one per line.
        let exe = weird.join("stand-in bench-suite");
        let argv = tmp.path().join("argv");
        std::fs::write(&exe, format!("#!/bin/bash\nprintf '%s\\n' \"$@\" > {}\n", shell_quote(&argv.to_string_lossy()))).unwrap();
        std::fs::set_permissions(&exe, std::os::unix::fs::PermissionsExt::from_mode(0o755)).unwrap();
        let how =
            Invocation { exe: exe.clone(), file: weird.join("x.yaml"), profile: Some("smoke".into()), results: weird.join("results"), workdir: weird.clone() };
        let logs = weird.join("logs");
        let runs = specs("experiments/wave_tracking.yaml", Some("smoke"));
        let opts = SubmitOptions { time_factor: 2.0, max_parallel: None, partition: Some("p q\"#r".into()) };
        let job = array_job(&runs[..2], &how, &logs, &Rates::default(), &opts).unwrap();
        let directive = |key: &str| -> Vec<String> {
            let line = job.script.lines().find(|l| l.starts_with(&format!("#SBATCH --{key}="))).unwrap();
            sbatch_arguments(&line["#SBATCH ".len()..])
        };
        assert_eq!(directive("chdir"), vec![format!("--chdir={}", weird.display())]);
        assert_eq!(directive("output"), vec![format!("--output={}/%a.log", logs.display().to_string().replace('%', "%%"))]);
        assert_eq!(directive("partition"), vec!["--partition=p q\"#r".to_owned()]);
        // The script as Slurm's second array task would run it.
        let status = std::process::Command::new("bash").arg("-c").arg(&job.script).current_dir(tmp.path()).env("SLURM_ARRAY_TASK_ID", "1").status().unwrap();
        assert!(status.success());
        let got: Vec<String> = std::fs::read_to_string(&argv).unwrap().lines().map(str::to_owned).collect();
        let want = [
            "run",
            &how.file.to_string_lossy(),
            "--profile",
            "smoke",
            "--results",
            &how.results.to_string_lossy(),
            "--only",
            &runs[1].id,
            "--jobs",
            "1",
            "--quiet",
        ];
        assert_eq!(got, want);
        for canary in ["PWNED", "PWNED2"] {
            assert!(!tmp.path().join(canary).exists() && !weird.join(canary).exists(), "the script ran `touch {canary}`");
        }
    }

    #[test]
    fn a_control_character_in_any_value_is_refused() {
        let runs = specs("experiments/wave_tracking.yaml", Some("smoke"));
        let opts = SubmitOptions { time_factor: 2.0, max_parallel: None, partition: Some("cpu\ntouch /tmp/x".into()) };
        let e = array_job(&runs, &how(), Path::new("/l"), &Rates::default(), &opts).unwrap_err().to_string();
        assert!(e.contains("the partition") && e.contains("control character"), "{e}");
        let mut h = how();
        h.results = "/scratch/r\n#SBATCH --x".into();
        let e = array_job(&runs, &h, Path::new("/l"), &Rates::default(), &SubmitOptions { time_factor: 2.0, ..Default::default() }).unwrap_err().to_string();
        assert!(e.contains("the results folder"), "{e}");
    }

    #[test]
    fn queue_and_accounting_lines_give_each_array_index_its_state() {
        assert_eq!(parse_states("0|COMPLETED\n3|PENDING\nN/A|RUNNING\n", |k| k.parse().ok()), vec![(0, "COMPLETED".into()), (3, "PENDING".into())]);
        let acct = "41_0|COMPLETED\n41_2|CANCELLED by 0\n41_[3-5]|PENDING\n";
        assert_eq!(parse_states(acct, |k| k.rsplit_once('_').and_then(|(_, i)| i.parse().ok())), vec![(0, "COMPLETED".into()), (2, "CANCELLED".into())]);
    }
}
