//! The harness end to end through the CLI: determinism of result files,
//! resuming an interrupted sweep, and the report.
mod common;

use std::collections::BTreeMap;
use std::path::Path;

fn result_files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        // Hidden files are the harness's own records (`.experiment-file`), not results.
        if !name.ends_with(".timing.json") && !name.starts_with('.') {
            out.insert(name, std::fs::read(&p).unwrap());
        }
    }
    out
}

fn run_ok(args: &[&str], cwd: &Path) -> String {
    let out = common::run(args, cwd);
    assert!(out.status.success(), "bench-suite {args:?} failed:\n{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn same_yaml_and_seed_give_identical_result_files() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("tiny.yaml"), common::tiny_experiment("tiny", 600)).unwrap();
    // Once with two runs in parallel, once one at a time: scheduling must not matter.
    run_ok(&["run", "tiny.yaml", "--jobs", "2", "--results", "a", "--quiet"], dir.path());
    run_ok(&["run", "tiny.yaml", "--jobs", "1", "--results", "b", "--quiet"], dir.path());
    let a = result_files(&dir.path().join("a/tiny"));
    let b = result_files(&dir.path().join("b/tiny"));
    assert_eq!(a.len(), 6);
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    for (name, bytes) in &a {
        assert!(bytes == &b[name], "{name} differs between the two sweeps");
    }
    // Different seeds do give different results.
    assert_ne!(a["main-wave_cosine-sac-vanilla-s0.json"], a["main-wave_cosine-sac-vanilla-s1.json"]);
}

#[test]
fn a_reused_result_is_the_file_a_fresh_run_of_its_group_writes() {
    let dir = tempfile::tempdir().unwrap();
    let head = "experiment: reuse\ndefaults: {steps: 400, learning_starts: 200, eval_every: 300, eval_episodes: 2, sac: {hidden: [16, 16], batch_size: 32}}\ngroups:\n";
    let group =
        |name: &str, extra: &str| format!("  {name}: {{tasks: [wave_cosine], algorithms: [sac], regularisers: [vanilla, grad_caps], seeds: [0]{extra}}}\n");
    std::fs::write(dir.path().join("a.yaml"), format!("{head}{}", group("first", ""))).unwrap();
    // `second` is `first` under another name; `third` evaluates on one more episode.
    std::fs::write(dir.path().join("b.yaml"), format!("{head}{}{}", group("second", ""), group("third", ", settings: {eval_episodes: 3}"))).unwrap();
    run_ok(&["run", "a.yaml", "--results", "src", "--quiet"], dir.path());
    let plan = run_ok(&["plan", "b.yaml", "--results", "reused", "--reuse-from", "src"], dir.path());
    assert!(plan.contains("2 of 4 runs without a complete result in reused (besides 2 runs that --reuse-from takes)"), "{plan}");
    let out = run_ok(&["run", "b.yaml", "--results", "reused", "--reuse-from", "src", "--quiet"], dir.path());
    assert!(out.contains("2 runs reused from src") && out.contains("2 runs completed, 2 already complete"), "{out}");
    run_ok(&["run", "b.yaml", "--results", "fresh", "--quiet"], dir.path());
    let (reused, fresh) = (result_files(&dir.path().join("reused/reuse")), result_files(&dir.path().join("fresh/reuse")));
    assert_eq!(reused.len(), 4);
    assert_eq!(reused.keys().collect::<Vec<_>>(), fresh.keys().collect::<Vec<_>>());
    for (name, bytes) in &reused {
        assert!(bytes == &fresh[name], "{name}: the reused file differs from a fresh run's");
    }
    assert!(dir.path().join("reused/reuse/second-wave_cosine-sac-grad_caps-s0.timing.json").exists());

    // Another experiment's file holding the same computations takes them too, from the first
    // source that has one; a source result made with MKL's products (its sidecar without a
    // machine fingerprint) is not taken, and that run is trained.
    let other = head.replace("experiment: reuse", "experiment: other");
    std::fs::write(dir.path().join("c.yaml"), format!("{other}{}", group("fourth", ""))).unwrap();
    let timing = dir.path().join("src/reuse/first-wave_cosine-sac-vanilla-s0.timing.json");
    let mut sidecar: serde_json::Value = serde_json::from_slice(&std::fs::read(&timing).unwrap()).unwrap();
    assert!(sidecar.as_object_mut().unwrap().remove("machine").is_some());
    std::fs::write(&timing, serde_json::to_vec(&sidecar).unwrap()).unwrap();
    std::fs::create_dir(dir.path().join("empty")).unwrap();
    let out = run_ok(&["run", "c.yaml", "--results", "reused", "--reuse-from", "empty", "--reuse-from", "src", "--quiet"], dir.path());
    assert!(out.contains("1 runs reused from empty, src") && out.contains("1 runs not reused") && out.contains("fourth-wave_cosine-sac-vanilla-s0"), "{out}");
    assert!(out.contains("1 runs completed, 1 already complete"), "{out}");
    run_ok(&["run", "c.yaml", "--results", "fresh", "--quiet"], dir.path());
    let (reused, fresh) = (result_files(&dir.path().join("reused/other")), result_files(&dir.path().join("fresh/other")));
    assert_eq!(reused.len(), 2);
    for (name, bytes) in &reused {
        assert!(bytes == &fresh[name], "{name}: the file reused across experiments differs from a fresh run's");
    }
}

/// `scripts/rerun-unportable.sh`: a result whose sidecar has no machine
/// fingerprint is rerun in the staging folder and put over the old pair; a
/// fingerprinted one is left alone, and a second pass finds nothing to do.
#[test]
fn rerun_unportable_replaces_a_result_without_a_fingerprint_by_a_fresh_run_of_its_spec() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("tiny.yaml"), common::tiny_experiment("tiny", 400)).unwrap();
    let results = "reports/results/t";
    run_ok(
        &["run", "tiny.yaml", "--results", results, "--quiet", "--only", "main-wave_cosine-sac-vanilla-s0", "--only", "main-wave_cosine-sac-caps-s1"],
        dir.path(),
    );
    let folder = dir.path().join(results).join("tiny");
    let (stripped, kept) = (folder.join("main-wave_cosine-sac-vanilla-s0"), folder.join("main-wave_cosine-sac-caps-s1"));
    let fresh = std::fs::read(stripped.with_extension("json")).unwrap();
    let kept_bytes = std::fs::read(kept.with_extension("json")).unwrap();
    // As MKL's results are: no `machine` in the sidecar; and a number that is not this build's.
    let sidecar = stripped.with_extension("timing.json");
    let mut timing: serde_json::Value = serde_json::from_slice(&std::fs::read(&sidecar).unwrap()).unwrap();
    timing.as_object_mut().unwrap().remove("machine");
    std::fs::write(&sidecar, serde_json::to_vec(&timing).unwrap()).unwrap();
    let mut result: serde_json::Value = serde_json::from_slice(&fresh).unwrap();
    result["best"]["return_mean"] = serde_json::json!(123.0);
    std::fs::write(stripped.with_extension("json"), serde_json::to_vec(&result).unwrap()).unwrap();
    let script = common::repo_root().join("scripts/rerun-unportable.sh");
    let rerun = || {
        let out = std::process::Command::new("bash")
            .arg(&script)
            .args([results, "tiny.yaml", "--after", "echo swapped $1", "--keep-end-checkpoint"])
            .env("BIN", common::bin())
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    let out = rerun();
    assert!(
        out.contains("1 results in reports/results/t/tiny without a machine fingerprint") && out.contains("swapped main-wave_cosine-sac-vanilla-s0"),
        "{out}"
    );
    assert!(std::fs::read(stripped.with_extension("json")).unwrap() == fresh, "the rerun is the run's own bytes");
    assert!(std::fs::read_to_string(&sidecar).unwrap().contains("\"machine\""), "its sidecar has the fingerprint");
    assert!(dir.path().join("results/rerun/t/tiny/main-wave_cosine-sac-vanilla-s0.end.checkpoint").exists(), "the rerun's end state is kept in staging");
    assert!(std::fs::read(kept.with_extension("json")).unwrap() == kept_bytes);
    assert!(!std::fs::read_dir(&folder).unwrap().any(|e| e.unwrap().file_name().to_string_lossy().ends_with(".part")));
    assert!(rerun().contains("0 results in reports/results/t/tiny without a machine fingerprint"));
}

#[test]
fn an_interrupted_sweep_resumes_and_a_changed_spec_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("tiny.yaml"), common::tiny_experiment("tiny", 400)).unwrap();
    let out = run_ok(&["run", "tiny.yaml", "--profile", "smoke", "--results", "r", "--quiet"], dir.path());
    assert!(out.contains("3 runs completed, 0 already complete"), "{out}");
    let folder = dir.path().join("r/tiny");
    // Simulate interruptions: one result lost, a temporary file a killed
    // process left an hour ago, and one a live process is writing now.
    std::fs::remove_file(folder.join("main-wave_cosine-sac-caps-s0.json")).unwrap();
    let stale = folder.join(".partial-killed");
    std::fs::write(&stale, b"half").unwrap();
    let hour_ago = std::time::SystemTime::now() - std::time::Duration::from_secs(3600);
    std::fs::File::options().write(true).open(&stale).unwrap().set_modified(hour_ago).unwrap();
    let live = folder.join(".partial-writing");
    std::fs::write(&live, b"in progress").unwrap();
    let before = std::fs::read(folder.join("main-wave_cosine-sac-vanilla-s0.json")).unwrap();
    let out = run_ok(&["run", "tiny.yaml", "--profile", "smoke", "--results", "r", "--quiet"], dir.path());
    assert!(out.contains("1 runs completed, 2 already complete"), "{out}");
    assert_eq!(before, std::fs::read(folder.join("main-wave_cosine-sac-vanilla-s0.json")).unwrap());
    assert!(!stale.exists(), "a stale temporary file is cleaned up");
    assert!(live.exists(), "a young one may be another process's write: it stays");
    // Every result file is whole JSON with its timing beside it, whose phases
    // (acting, environment, updates, evaluation) are clocked and lie within
    // the run's wall time; no claim is left.
    let mut results = 0;
    for e in std::fs::read_dir(&folder).unwrap() {
        let p = e.unwrap().path();
        assert!(p.extension().is_none_or(|x| x != "lock"), "{} left behind", p.display());
        if p.extension().is_some_and(|x| x == "json") {
            serde_json::from_slice::<serde_json::Value>(&std::fs::read(&p).unwrap()).unwrap();
            if !p.to_string_lossy().ends_with(".timing.json") {
                results += 1;
                let timing: serde_json::Value = serde_json::from_slice(&std::fs::read(p.with_extension("timing.json")).unwrap()).unwrap();
                let phases: Vec<f64> = ["acting", "environment", "updates", "evaluation"].iter().map(|k| timing["phases"][k].as_f64().unwrap()).collect();
                let wall = timing["wall_seconds"].as_f64().unwrap();
                assert!(phases.iter().all(|&t| t > 0.0) && phases.iter().sum::<f64>() <= wall, "{}: phases {phases:?}, wall {wall}", p.display());
            }
        }
    }
    assert_eq!(results, 3);
    // The same ids with another spec (the full profile) are refused, not
    // replaced: the message names the field that differs, with both values,
    // and nothing is trained or overwritten.
    let out = common::run(&["run", "tiny.yaml", "--results", "r", "--quiet"], dir.path());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("holds a complete result of run") && err.contains("`steps` is 300 there and 400 here"), "{err}");
    assert_eq!(before, std::fs::read(folder.join("main-wave_cosine-sac-vanilla-s0.json")).unwrap());
    // In a folder of its own it runs.
    let out = run_ok(&["run", "tiny.yaml", "--results", "full", "--quiet"], dir.path());
    assert!(out.contains("6 runs completed, 0 already complete"), "{out}");
}

/// Two sweeps on one results folder at once (two users, or a sweep and a
/// Slurm array task) share the runs: each is trained by exactly one of them.
#[test]
fn two_concurrent_sweeps_train_each_run_once() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("tiny.yaml"), common::tiny_experiment("tiny", 1500)).unwrap();
    let spawn = || {
        std::process::Command::new(common::bin())
            .args(["run", "tiny.yaml", "--results", "r", "--quiet", "--jobs", "1"])
            .current_dir(dir.path())
            .env("RUST_LOG", "warn")
            .stdout(std::process::Stdio::piped())
            .spawn()
            .unwrap()
    };
    let (a, b) = (spawn(), spawn());
    let counts = |child: std::process::Child| {
        let out = child.wait_with_output().unwrap();
        assert!(out.status.success());
        let text = String::from_utf8_lossy(&out.stdout).into_owned();
        let number = |what: &str| -> usize {
            let at = text.find(what).unwrap_or_else(|| panic!("{what} in {text}"));
            text[..at].trim_end().rsplit([' ', ',']).next().unwrap().parse().unwrap()
        };
        (number(" runs completed"), number(" already complete"), number(" being trained by another process"), text)
    };
    let (ca, sa, ea, ta) = counts(a);
    let (cb, sb, eb, tb) = counts(b);
    assert_eq!(ca + cb, 6, "every run trained exactly once:\n{ta}{tb}");
    // Each sweep accounts for all six: trained, found complete, or left to the other.
    assert_eq!((ca + sa + ea, cb + sb + eb), (6, 6), "{ta}{tb}");
    // The shared folder holds what one sweep alone writes.
    let alone = tempfile::tempdir().unwrap();
    std::fs::write(alone.path().join("tiny.yaml"), common::tiny_experiment("tiny", 1500)).unwrap();
    run_ok(&["run", "tiny.yaml", "--results", "r", "--quiet"], alone.path());
    let (shared, single) = (result_files(&dir.path().join("r/tiny")), result_files(&alone.path().join("r/tiny")));
    assert_eq!(shared.keys().collect::<Vec<_>>(), single.keys().collect::<Vec<_>>(), "the same files, and no claim left behind");
    assert!(shared.iter().all(|(name, bytes)| single[name] == *bytes), "the same bytes");
}

#[test]
fn run_only_trains_the_named_runs_and_refuses_an_unknown_id() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("tiny.yaml"), common::tiny_experiment("tiny", 400)).unwrap();
    let out = run_ok(&["run", "tiny.yaml", "--profile", "smoke", "--results", "r", "--quiet", "--only", "main-wave_cosine-sac-caps-s0"], dir.path());
    assert!(out.contains("1 runs completed, 0 already complete"), "{out}");
    assert!(dir.path().join("r/tiny/main-wave_cosine-sac-caps-s0.json").exists());
    let out = common::run(&["run", "tiny.yaml", "--profile", "smoke", "--results", "r", "--only", "main-nope-s0"], dir.path());
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("no run `main-nope-s0` under profile smoke"), "{err}");
}

/// `submit --dry-run` writes the array script of the runs not yet complete
/// (no Slurm needed), and `status` lists where each run stands.
#[test]
fn submit_writes_one_array_task_per_missing_run_and_status_lists_them() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("tiny.yaml"), common::tiny_experiment("tiny", 400)).unwrap();
    run_ok(&["run", "tiny.yaml", "--profile", "smoke", "--results", "r", "--quiet", "--only", "main-wave_cosine-sac-caps-s0"], dir.path());
    // A failure record as a diverged run leaves it (its spec from the dry run's plan).
    let exp = bench_suite::config::Experiment::load(&dir.path().join("tiny.yaml")).unwrap();
    let spec = exp.expand(Some("smoke")).unwrap().into_iter().find(|s| s.id == "main-wave_cosine-sac-vanilla-s0").unwrap();
    bench_suite::results::save_failure(&dir.path().join("r"), &spec, "non-finite critic loss at step 250").unwrap();
    let out = run_ok(&["submit", "tiny.yaml", "--profile", "smoke", "--results", "r", "--dry-run"], dir.path());
    assert!(out.contains("2 of 3 runs written (dry run, not submitted) as one array (1 CPUs"), "{out}");
    assert!(out.contains("#SBATCH --array=0-1\n"), "{out}");
    let script = std::fs::read_to_string(dir.path().join("r/.slurm/tiny-001/job.sbatch")).unwrap();
    assert!(script.contains("  'main-wave_cosine-sac-vanilla-s0'\n  'main-wave_cosine-sac-grad_caps-s0'\n"), "{script}");
    let record: serde_json::Value = serde_json::from_slice(&std::fs::read(dir.path().join("r/.slurm/tiny-001/submission.json")).unwrap()).unwrap();
    assert_eq!(record["job_id"], serde_json::Value::Null);
    let out = run_ok(&["status", "tiny.yaml", "--profile", "smoke", "--results", "r"], dir.path());
    assert!(out.contains("complete  main-wave_cosine-sac-caps-s0\n"), "{out}");
    assert!(out.contains("failed    main-wave_cosine-sac-vanilla-s0: non-finite critic loss at step 250\n"), "{out}");
    assert!(out.contains("missing   main-wave_cosine-sac-grad_caps-s0\n"), "{out}");
    assert!(out.contains("3 runs: 1 complete, 1 failed, 1 missing"), "{out}");
    // `plan --results` costs what a resumed `run` would still train: the failed run and the missing one.
    let out = run_ok(&["plan", "tiny.yaml", "--profile", "smoke", "--results", "r"], dir.path());
    assert!(out.contains("2 of 3 runs without a complete result in r; estimated"), "{out}");
    assert!(out.contains("main-wave_cosine-sac-vanilla-s0") && !out.contains("main-wave_cosine-sac-caps-s0"), "{out}");
}

/// A failed run's cell says so, the README lists the failure, and the rest
/// of the report is written.
#[test]
fn report_marks_failed_cells_and_lists_the_failures() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(dir.path().join("experiments")).unwrap();
    std::fs::create_dir_all(dir.path().join("paper")).unwrap();
    std::fs::write(dir.path().join("experiments/tiny.yaml"), common::tiny_experiment("tiny", 400)).unwrap();
    for id in ["main-wave_cosine-sac-caps-s0", "main-wave_cosine-sac-grad_caps-s0"] {
        run_ok(&["run", "experiments/tiny.yaml", "--profile", "smoke", "--results", "r", "--quiet", "--only", id], dir.path());
    }
    let exp = bench_suite::config::Experiment::load(&dir.path().join("experiments/tiny.yaml")).unwrap();
    let spec = exp.expand(Some("smoke")).unwrap().into_iter().find(|s| s.id == "main-wave_cosine-sac-vanilla-s0").unwrap();
    bench_suite::results::save_failure(&dir.path().join("r"), &spec, "diverged: the critic loss is NaN at step 320").unwrap();
    run_ok(&["report", "--results", "r", "--out", "out", "--experiments", "experiments", "--paper", "paper"], dir.path());
    let readme = std::fs::read_to_string(dir.path().join("out/README.md")).unwrap();
    let row = readme.lines().find(|l| l.starts_with("| Vanilla ")).unwrap_or_else(|| panic!("{readme}"));
    assert!(row.contains("failed (1)"), "{row}");
    assert!(readme.lines().any(|l| l.starts_with("| CAPS ") && !l.contains("failed")), "{readme}");
    assert!(
        readme.contains("## Failed runs") && readme.contains("| tiny/main-wave_cosine-sac-vanilla-s0 | diverged: the critic loss is NaN at step 320 |"),
        "{readme}"
    );
    assert!(dir.path().join("out/tables/tiny_reward.tex").exists() && dir.path().join("out/figures/tiny_curves.png").exists());
}

#[test]
fn plan_lists_every_run_with_a_cost() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("tiny.yaml"), common::tiny_experiment("tiny", 400)).unwrap();
    let out = run_ok(&["plan", "tiny.yaml"], dir.path());
    for id in ["main-wave_cosine-sac-vanilla-s0", "main-wave_cosine-sac-grad_caps-s1"] {
        assert!(out.contains(id), "{out}");
    }
    assert!(out.contains("6 runs; estimated"), "{out}");
}

#[test]
fn report_writes_tables_figures_and_readme_beside_the_paper() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir_all(d.join("experiments")).unwrap();
    std::fs::create_dir_all(d.join("paper")).unwrap();
    std::fs::write(d.join("experiments/tiny.yaml"), common::tiny_experiment("tiny", 400)).unwrap();
    std::fs::write(
        d.join("paper/tiny.yaml"),
        "source: test\nvalues:\n  - {table: tiny_reward, task: wave_cosine, algorithm: sac, regulariser: grad_caps, mean: -14.2, std: 1.8}\n",
    )
    .unwrap();
    run_ok(&["run", "experiments/tiny.yaml", "--results", "r", "--quiet"], d);
    let out = run_ok(&["report", "--results", "r", "--out", "out", "--experiments", "experiments", "--paper", "paper"], d);
    assert!(out.contains("6 runs read"), "{out}");
    let tex = std::fs::read_to_string(d.join("out/tables/tiny_reward.tex")).unwrap();
    assert!(tex.contains("\\toprule") && tex.contains("\\bottomrule") && tex.contains("Grad-CAPS"), "{tex}");
    // The paper's numbers are printed as they are (no bold: they have no seeds to rank).
    assert!(tex.contains(" & -14.20 $\\pm$ 1.80"), "the paper's number beside ours:\n{tex}");
    assert!(tex.contains("one-step lag (reference) & -8.00"), "the reference policies:\n{tex}");
    let md = std::fs::read_to_string(d.join("out/README.md")).unwrap();
    assert!(md.contains("| Vanilla |") && md.contains("-14.20 ± 1.80"), "{md}");
    for f in ["tiny_tracking.png", "tiny_tracking.svg", "tiny_curves.png", "tiny_curves.svg"] {
        let len = std::fs::metadata(d.join("out/figures").join(f)).map(|m| m.len()).unwrap_or(0);
        assert!(len > 1000, "{f} missing or empty");
    }
    let png = std::fs::read(d.join("out/figures/tiny_tracking.png")).unwrap();
    assert_eq!(&png[..4], b"\x89PNG");
}

#[test]
fn rollout_replays_actions_and_records_the_initial_state() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("a.json"), "[[0.5], [2.0], [-0.25]]").unwrap();
    run_ok(&["rollout", "--task", "wave_cosine", "--seed", "4", "--actions", "a.json", "--out", "o.jsonl"], dir.path());
    let text = std::fs::read_to_string(dir.path().join("o.jsonl")).unwrap();
    let lines: Vec<serde_json::Value> = text.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.len(), 4);
    assert_eq!(lines[0]["init"]["qpos"], serde_json::json!([0.0]));
    assert!(lines[0]["init"]["extra"]["phase"].is_number());
    // The position advances one sample (1/P = 0.01) along the wave per step,
    // and the offset is from the (clipped) prediction: 0.5, then 1.5 (2.0 clipped), then -0.25.
    let phase = lines[0]["init"]["extra"]["phase"].as_f64().unwrap();
    let pos: Vec<f64> = lines[1..].iter().map(|l| l["obs"][1].as_f64().unwrap()).collect();
    for (i, p) in pos.iter().enumerate() {
        assert!((p - ((phase + i as f64 + 1.0) % 100.0) / 100.0).abs() < 1e-12, "{pos:?}");
    }
    let target = |p: f64| (2.0 * std::f64::consts::PI * p).cos();
    let dist: Vec<f64> = lines[1..].iter().map(|l| l["obs"][0].as_f64().unwrap()).collect();
    for ((d, p), y) in dist.iter().zip(&pos).zip([0.5, 1.5, -0.25]) {
        assert!((d - (target(*p) - y)).abs() < 1e-9, "{dist:?}");
    }
    assert!(lines[1..].iter().all(|l| l["reward"].as_f64().unwrap() <= 0.0 && l["truncated"] == false));
    let out = common::run(&["rollout", "--task", "wave_sine", "--seed", "0", "--actions", "a.json", "--out", "x"], dir.path());
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("unknown task `wave_sine`"));
    // A wrong action length is an error naming the action, not a panic.
    let out = common::run(&["rollout", "--task", "half_cheetah", "--seed", "0", "--actions", "a.json", "--out", "x"], dir.path());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("action 0 has 1 values; half_cheetah takes 6") && !err.contains("panicked"), "{err}");
}

#[test]
fn rollout_of_a_mujoco_task_stops_at_termination_and_init_states_cover_seeds() {
    let dir = tempfile::tempdir().unwrap();
    // Reacher: the target is task state outside qpos, reported in `extra`.
    std::fs::write(dir.path().join("a.json"), "[[0.1, -0.2], [3.0, 3.0]]").unwrap();
    run_ok(&["rollout", "--task", "reacher_easy", "--seed", "1", "--actions", "a.json", "--out", "o.jsonl"], dir.path());
    let lines: Vec<serde_json::Value> =
        std::fs::read_to_string(dir.path().join("o.jsonl")).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.len(), 3);
    let init = &lines[0]["init"];
    assert_eq!(init["qpos"].as_array().unwrap().len(), 2);
    assert!(init["extra"]["target_x"].is_number() && init["extra"]["target_y"].is_number());
    assert_eq!(lines[0]["obs"].as_array().unwrap().len(), 6);
    // Humanoid with no actuation falls and terminates; the rollout stops there.
    let zeros = serde_json::to_string(&vec![vec![0.0; 17]; 500]).unwrap();
    std::fs::write(dir.path().join("z.json"), zeros).unwrap();
    run_ok(&["rollout", "--task", "humanoid", "--seed", "0", "--actions", "z.json", "--out", "h.jsonl"], dir.path());
    let lines: Vec<serde_json::Value> =
        std::fs::read_to_string(dir.path().join("h.jsonl")).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert!(lines.len() < 200, "{} lines", lines.len());
    assert_eq!(lines.last().unwrap()["terminated"], true);
    assert!(lines[1..lines.len() - 1].iter().all(|l| l["terminated"] == false));

    run_ok(&["init-states", "--task", "cartpole_swingup", "--seeds", "20", "--out", "i.jsonl"], dir.path());
    let states: Vec<serde_json::Value> =
        std::fs::read_to_string(dir.path().join("i.jsonl")).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(states.len(), 20);
    assert_eq!(states[7]["seed"], 7);
    // hinge = π + 0.01·N(0, 1): the pole hangs down in every initial state.
    assert!(states.iter().all(|s| (s["init"]["qpos"][1].as_f64().unwrap() - std::f64::consts::PI).abs() < 0.06));
}

#[test]
fn result_files_do_not_depend_on_the_thread_environment() {
    // The networks and batch of the wave task's profiles: large enough that
    // MKL would split a GEMM over threads if a worker let it.
    let yaml = r#"experiment: threads
defaults:
  steps: 700
  learning_starts: 300
  eval_every: 350
  eval_episodes: 2
  sac: {hidden: [64, 64], batch_size: 256}
groups:
  main:
    tasks: [wave_cosine]
    algorithms: [sac]
    regularisers: [vanilla, grad_caps]
    seeds: [0]
"#;
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("threads.yaml"), yaml).unwrap();
    let mut sweeps = Vec::new();
    for threads in [None, Some("1"), Some("4")] {
        let results = format!("r-{}", threads.unwrap_or("unset"));
        let mut cmd = std::process::Command::new(common::bin());
        cmd.args(["run", "threads.yaml", "--jobs", "2", "--results", &results, "--quiet"]).current_dir(dir.path()).env("RUST_LOG", "warn");
        for var in ["OMP_NUM_THREADS", "MKL_NUM_THREADS"] {
            match threads {
                None => cmd.env_remove(var),
                Some(n) => cmd.env(var, n),
            };
        }
        let out = cmd.output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        sweeps.push((results.clone(), result_files(&dir.path().join(&results).join("threads"))));
    }
    let (first_name, first) = &sweeps[0];
    assert_eq!(first.len(), 2);
    for (name, files) in &sweeps[1..] {
        assert_eq!(first.keys().collect::<Vec<_>>(), files.keys().collect::<Vec<_>>());
        for (file, bytes) in first {
            assert!(bytes == &files[file], "{file} differs between {first_name} and {name}");
        }
    }
}

#[test]
fn a_diverging_run_fails_with_a_reason_and_writes_no_result() {
    let yaml = r#"experiment: diverge
defaults:
  steps: 600
  learning_starts: 200
  eval_every: 300
  eval_episodes: 2
  sac: {hidden: [16, 16], batch_size: 32, actor_lr: 1.0e6, critic_lr: 1.0e6, alpha_lr: 1.0e6}
groups:
  main:
    tasks: [wave_cosine]
    algorithms: [sac]
    regularisers: [vanilla, grad_caps]
    seeds: [0]
"#;
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("diverge.yaml"), yaml).unwrap();
    let out = common::run(&["run", "diverge.yaml", "--jobs", "2", "--results", "r", "--quiet"], dir.path());
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(!out.status.success(), "{stdout}");
    assert!(stdout.contains("0 runs completed, 0 already complete, 2 failed"), "{stdout}");
    let folder = dir.path().join("r/diverge");
    for id in ["main-wave_cosine-sac-vanilla-s0", "main-wave_cosine-sac-grad_caps-s0"] {
        assert!(!folder.join(format!("{id}.json")).exists(), "{id}: a diverged run has no result file");
        let record: serde_json::Value = serde_json::from_slice(&std::fs::read(folder.join(format!("{id}.failed.json"))).unwrap()).unwrap();
        let reason = record["reason"].as_str().unwrap();
        assert!(reason.contains("diverged: the") && reason.contains("at step"), "{reason}");
        assert_eq!(record["spec"]["id"], id);
    }
    // `report` on a folder with no results is an error, not an empty report.
    let out = common::run(&["report", "--results", "r", "--out", "out"], dir.path());
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("nothing to report"));
    assert!(!dir.path().join("out/README.md").exists());
    // A result file it cannot parse is named with its error, and nothing says "run first".
    std::fs::write(folder.join("broken.json"), b"{\"format\": 1,").unwrap();
    let out = common::run(&["report", "--results", "r", "--out", "out"], dir.path());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("parsing result file") && err.contains("broken.json") && !err.contains("run `bench-suite run` first"),
        "{err}"
    );
}

/// Two experiment files of one file name in two folders, one `experiment:`
/// name and other task settings, run into one results folder: the second is
/// refused, naming the setting, and the first one's result stays.
#[test]
fn a_same_named_file_with_other_settings_does_not_replace_a_result() {
    let dir = tempfile::tempdir().unwrap();
    let yaml = |settings: &str| {
        format!(
            "experiment: probe\ndefaults: {{steps: 300, learning_starts: 200, eval_every: 300, eval_episodes: 2, sac: {{hidden: [16, 16], batch_size: 32}}}}\n\
             groups:\n  main: {{tasks: [wave_square], algorithms: [sac], regularisers: [grad_caps], seeds: [0]{settings}}}\n"
        )
    };
    for (folder, settings) in [("a", ""), ("b", ", settings: {tasks: {wave: {amplitude: 2.0}}}")] {
        std::fs::create_dir(dir.path().join(folder)).unwrap();
        std::fs::write(dir.path().join(folder).join("wave.yaml"), yaml(settings)).unwrap();
    }
    run_ok(&["run", "a/wave.yaml", "--results", "r", "--quiet"], dir.path());
    let result = dir.path().join("r/probe/main-wave_square-sac-grad_caps-s0.json");
    let first = std::fs::read(&result).unwrap();
    let out = common::run(&["run", "b/wave.yaml", "--results", "r", "--quiet"], dir.path());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("`task_params.wave.amplitude` is 1.0 there and 2.0 here"), "{err}");
    assert_eq!(first, std::fs::read(&result).unwrap(), "the first file's result is untouched");
}

#[test]
fn an_unwritable_results_folder_fails_before_anything_trains() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("tiny.yaml"), common::tiny_experiment("tiny", 400)).unwrap();
    std::fs::write(dir.path().join("blocked"), b"a file where the folder would be").unwrap();
    let out = common::run(&["run", "tiny.yaml", "--results", "blocked", "--quiet"], dir.path());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("cannot be created"), "{err}");
    assert!(!String::from_utf8_lossy(&out.stdout).contains("runs completed"), "nothing may train first");
}

#[test]
fn the_committed_reports_are_made_from_the_committed_results() {
    // `bench-suite report` with no flags reads every committed result
    // (reports/results/); here into a fresh folder, compared byte for byte
    // with the committed reports/.
    let root = common::repo_root();
    if !root.join("reports/results").exists() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("reports");
    run_ok(&["report", "--out", out.to_str().unwrap()], root);
    let mut made = Vec::new();
    for sub in ["", "tables", "figures"] {
        for e in std::fs::read_dir(out.join(sub)).unwrap() {
            let p = e.unwrap().path();
            if p.is_file() {
                made.push(Path::new(sub).join(p.file_name().unwrap()));
            }
        }
    }
    assert!(made.iter().any(|p| p == Path::new("README.md")));
    for rel in &made {
        let committed = std::fs::read(root.join("reports").join(rel)).unwrap_or_default();
        assert!(
            committed == std::fs::read(out.join(rel)).unwrap(),
            "reports/{} differs from what `bench-suite report` makes of the committed results: run `make report`",
            rel.display()
        );
    }
    // Nothing stale: every committed table and figure is one the report makes.
    for sub in ["tables", "figures"] {
        for e in std::fs::read_dir(root.join("reports").join(sub)).unwrap() {
            let name = Path::new(sub).join(e.unwrap().file_name());
            assert!(made.contains(&name), "reports/{} is not made by the report any more", name.display());
        }
    }
}

#[test]
fn the_committed_report_document_prints_maths_as_maths_and_no_internal_names_in_captions() {
    let root = common::repo_root();
    let Ok(tex) = std::fs::read_to_string(root.join("reports/report.tex")) else { return };
    let tables: Vec<String> = std::fs::read_dir(root.join("reports/tables")).unwrap().map(|e| std::fs::read_to_string(e.unwrap().path()).unwrap()).collect();
    for text in std::iter::once(&tex).chain(&tables) {
        assert!(!text.contains("textasciicircum"), "a caret printed literally (10^-2):\n{text}");
        assert!(!text.contains("\\_T"), "λ_T with a literal underscore:\n{text}");
    }
    // The groups' names (those a reader could not take for words) appear in no caption and no section title.
    let mut ids = Vec::new();
    for e in std::fs::read_dir(root.join("experiments")).unwrap() {
        let path = e.unwrap().path();
        if path.extension().is_none_or(|x| x != "yaml") {
            continue; // experiments/README.md
        }
        let exp = bench_suite::config::Experiment::load(&path).unwrap();
        ids.extend(exp.file.groups.keys().filter(|g| g.contains('_')).map(|g| g.replace('_', "\\_")));
        ids.push(exp.file.experiment.replace('_', "\\_"));
    }
    let headings = tex.lines().chain(tables.iter().flat_map(|t| t.lines())).filter(|l| l.contains("\\caption{") || l.starts_with("\\section{"));
    for line in headings {
        for id in &ids {
            let word = line.match_indices(id.as_str()).any(|(i, _)| {
                let after = line[i + id.len()..].chars().next();
                !after.is_some_and(|c| c.is_ascii_alphanumeric() || c == '\\')
            });
            assert!(!word, "the internal name {id} in: {line}");
        }
    }
    assert!(tex.contains("\\section{Claims audit}") && tex.contains("\\begin{longtable}"), "the claims audit is in the PDF");
}

#[test]
fn the_best_checkpoint_is_re_evaluated_on_fresh_episodes() {
    // With every episode starting at phase 0, fresh seeds give the same
    // episodes: the re-evaluation must then reproduce the best evaluation
    // exactly, which it does only if the best policy was put back.
    let yaml = r#"experiment: fresh
defaults:
  steps: 1600
  learning_starts: 200
  eval_every: 100
  eval_episodes: 1
  sac: {hidden: [16, 16], batch_size: 32, actor_lr: 3.0e-3, critic_lr: 3.0e-3}
  tasks: {wave: {random_phase: false}}
groups:
  main:
    tasks: [wave_cosine, wave_square]
    algorithms: [sac]
    regularisers: [vanilla]
    seeds: [0, 1]
"#;
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("fresh.yaml"), yaml).unwrap();
    run_ok(&["run", "fresh.yaml", "--results", "r", "--quiet"], dir.path());
    let mut best_before_last = 0;
    for (name, bytes) in result_files(&dir.path().join("r/fresh")) {
        let r: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
        let (best, fresh, last) = (&r["best"], &r["best_on_fresh_seeds"], r["curve"].as_array().unwrap().last().unwrap());
        assert_eq!(fresh["step"], best["step"], "{name}");
        assert_eq!(fresh["return_mean"], best["return_mean"], "{name}");
        if best["step"] != last["step"] {
            assert_ne!(best["return_mean"], last["return_mean"], "{name}");
            best_before_last += 1;
        }
    }
    assert!(best_before_last > 0, "the test needs a run whose best evaluation is not its last");
}

#[test]
#[cfg(target_os = "linux")]
fn result_files_take_the_umask_s_permissions() {
    use std::os::unix::fs::PermissionsExt;
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    let umask = status.lines().find_map(|l| l.strip_prefix("Umask:")).map(|v| u32::from_str_radix(v.trim(), 8).unwrap()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("tiny.yaml"), common::tiny_experiment("tiny", 400)).unwrap();
    run_ok(&["run", "tiny.yaml", "--profile", "smoke", "--results", "r", "--quiet"], dir.path());
    let mode = std::fs::metadata(dir.path().join("r/tiny/main-wave_cosine-sac-vanilla-s0.json")).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, 0o666 & !umask, "mode {mode:o} with umask {umask:o}");
}
