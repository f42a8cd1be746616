//! A sweep nothing can corrupt: the cases of a hostile user that are not a
//! YAML file (those are `tests/bad_inputs/`), through the CLI.
mod common;

use std::path::Path;
use std::process::{Command, Stdio};

fn run_ok(args: &[&str], cwd: &Path) -> String {
    let out = common::run(args, cwd);
    assert!(out.status.success(), "bench-suite {args:?} failed:\n{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn stderr_of(args: &[&str], cwd: &Path) -> (bool, String) {
    let out = common::run(args, cwd);
    (out.status.success(), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// `plan … | head -1`: the reader closes the pipe; the command ends quietly.
#[test]
fn a_closed_pipe_ends_plan_and_status_quietly() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("tiny.yaml"), common::tiny_experiment("tiny", 400)).unwrap();
    for args in [&["plan", "tiny.yaml"][..], &["status", "tiny.yaml", "--results", "r"]] {
        let mut child = Command::new(common::bin()).args(args).current_dir(dir.path()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
        // The reader goes before the first line is written.
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success() && !stderr.contains("panicked") && !stderr.contains("Broken pipe"), "{args:?}: {:?} {stderr}", out.status);
    }
}

/// A second experiment file with the first one's `experiment:` name is
/// refused, naming both, instead of replacing the first one's results.
#[test]
fn a_second_file_claiming_an_experiment_name_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("tiny.yaml"), common::tiny_experiment("tiny", 400)).unwrap();
    std::fs::write(dir.path().join("copy.yaml"), common::tiny_experiment("tiny", 500)).unwrap();
    let only = ["--only", "main-wave_cosine-sac-vanilla-s0"];
    run_ok(&[&["run", "tiny.yaml", "--profile", "smoke", "--results", "r", "--quiet"][..], &only].concat(), dir.path());
    let before = std::fs::read(dir.path().join("r/tiny/main-wave_cosine-sac-vanilla-s0.json")).unwrap();
    let (ok, err) = stderr_of(&[&["run", "copy.yaml", "--results", "r", "--quiet"][..], &only].concat(), dir.path());
    assert!(!ok && err.contains("copy.yaml") && err.contains("`tiny.yaml`"), "{err}");
    assert_eq!(before, std::fs::read(dir.path().join("r/tiny/main-wave_cosine-sac-vanilla-s0.json")).unwrap(), "the first file's result stays");
    // The same file again, from another folder (a clone, a cluster node), is the same experiment.
    std::fs::create_dir_all(dir.path().join("elsewhere")).unwrap();
    std::fs::copy(dir.path().join("tiny.yaml"), dir.path().join("elsewhere/tiny.yaml")).unwrap();
    let out = run_ok(&[&["run", "elsewhere/tiny.yaml", "--profile", "smoke", "--results", "r", "--quiet"][..], &only].concat(), dir.path());
    assert!(out.contains("1 already complete"), "{out}");
}

/// A link planted where a run's lock goes is refused, its target never
/// created; a folder where a result goes fails that run before it trains;
/// the runs beside them complete.
#[test]
fn planted_links_and_folders_fail_their_run_only_and_create_nothing() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("tiny.yaml"), common::tiny_experiment("tiny", 400)).unwrap();
    let folder = dir.path().join("r/tiny");
    std::fs::create_dir_all(&folder).unwrap();
    let target = dir.path().join("outside-target");
    std::os::unix::fs::symlink(&target, folder.join("main-wave_cosine-sac-vanilla-s0.lock")).unwrap();
    std::fs::create_dir(folder.join("main-wave_cosine-sac-caps-s0.json")).unwrap();
    let out = common::run(&["run", "tiny.yaml", "--profile", "smoke", "--results", "r", "--quiet"], dir.path());
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(!out.status.success(), "{stdout}");
    assert!(stdout.contains("1 runs completed") && stdout.contains("2 failed"), "{stdout}\n{stderr}");
    assert!(stderr.contains("main-wave_cosine-sac-vanilla-s0.lock exists and is not a plain file"), "{stderr}");
    assert!(stderr.contains("main-wave_cosine-sac-caps-s0.json exists and is not a plain file"), "{stderr}");
    assert!(!target.exists(), "the link's target was created");
    assert!(folder.join("main-wave_cosine-sac-grad_caps-s0.json").is_file());
}

/// `report` refuses to average runs of one cell that differ in more than the
/// seed (two budgets), and names results whose file has changed since.
#[test]
fn report_refuses_mixed_budgets_and_names_stale_results() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(dir.path().join("experiments")).unwrap();
    std::fs::create_dir_all(dir.path().join("paper")).unwrap();
    let yaml = dir.path().join("experiments/tiny.yaml");
    std::fs::write(&yaml, common::tiny_experiment("tiny", 400)).unwrap();
    // Seed 0 at the smoke budget, seed 1 at the full one, in two folders.
    run_ok(&["run", "experiments/tiny.yaml", "--profile", "smoke", "--results", "r/a", "--quiet", "--only", "main-wave_cosine-sac-vanilla-s0"], dir.path());
    run_ok(&["run", "experiments/tiny.yaml", "--results", "r/b", "--quiet", "--only", "main-wave_cosine-sac-vanilla-s1"], dir.path());
    let report = |results: &str| stderr_of(&["report", "--results", results, "--out", "out", "--experiments", "experiments", "--paper", "paper"], dir.path());
    let (ok, err) = report("r");
    assert!(!ok && err.contains("differ in more than the seed") && err.contains("`steps` (300 against 400)"), "{err}");
    assert!(err.contains("r/a/tiny/main-wave_cosine-sac-vanilla-s0.json") && err.contains("r/b/tiny/main-wave_cosine-sac-vanilla-s1.json"), "{err}");
    // One budget reports; after the file changes, the result is named as stale.
    let (ok, err) = report("r/b");
    assert!(ok && !err.contains("differently"), "{err}");
    std::fs::write(&yaml, common::tiny_experiment("tiny", 500)).unwrap();
    let (ok, err) = report("r/b");
    assert!(
        ok && err.contains("main-wave_cosine-sac-vanilla-s1.json") && err.contains("now expands run `main-wave_cosine-sac-vanilla-s1` differently, in `steps`"),
        "{err}"
    );
}

/// A run estimated above the per-run ceiling is refused before it trains.
#[test]
fn a_run_above_the_cost_ceiling_is_refused_unless_raised() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("tiny.yaml"), common::tiny_experiment("tiny", 400)).unwrap();
    for cmd in [&["plan", "tiny.yaml"][..], &["run", "tiny.yaml", "--results", "r", "--quiet"]] {
        let (ok, err) = stderr_of(&[cmd, &["--max-run-hours", "0.00001"]].concat(), dir.path());
        assert!(!ok && err.contains("above the ceiling of 0.00001 per run"), "{err}");
    }
    assert!(!dir.path().join("r").exists(), "nothing was written");
    run_ok(&["plan", "tiny.yaml", "--max-run-hours", "1"], dir.path());
}

/// A FIFO given as the experiment file is refused at once, not read forever.
#[test]
fn a_fifo_as_the_experiment_file_is_refused_without_blocking() {
    let dir = tempfile::tempdir().unwrap();
    assert!(Command::new("mkfifo").arg(dir.path().join("pipe.yaml")).status().unwrap().success());
    let out = Command::new("timeout").arg("60").arg(common::bin()).args(["plan", "pipe.yaml"]).current_dir(dir.path()).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("cannot read experiment file pipe.yaml") && err.contains("not a regular file"), "{err}");
}

/// Two experiment files of one `experiment:` name, or naming a table alike,
/// cannot both be reported: one folder of results, one table file.
#[test]
fn report_refuses_two_experiment_files_naming_one_thing_alike() {
    let dir = tempfile::tempdir().unwrap();
    for d in ["experiments", "paper"] {
        std::fs::create_dir_all(dir.path().join(d)).unwrap();
    }
    std::fs::write(dir.path().join("experiments/tiny.yaml"), common::tiny_experiment("tiny", 400)).unwrap();
    run_ok(&["run", "experiments/tiny.yaml", "--profile", "smoke", "--results", "r", "--quiet", "--only", "main-wave_cosine-sac-vanilla-s0"], dir.path());
    let other = common::tiny_experiment("other", 400).replace("name: other_reward", "name: tiny_reward");
    std::fs::write(dir.path().join("experiments/other.yaml"), other).unwrap();
    let (ok, err) = stderr_of(&["report", "--results", "r", "--out", "out", "--experiments", "experiments", "--paper", "paper"], dir.path());
    assert!(!ok && err.contains("other.yaml and") && err.contains("tiny.yaml both name the table `tiny_reward`"), "{err}");
}
