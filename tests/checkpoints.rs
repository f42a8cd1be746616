//! A run stopped at any moment and resumed from its checkpoint writes the
//! result file it would have written uninterrupted, byte for byte: SIGKILL at
//! eight random moments, SIGTERM (a checkpoint, then exit
//! 75), and checkpoints that are damaged or another run's (refused, the run
//! starts over). SAC, TD3, DDPG with Ornstein–Uhlenbeck noise and D4PG with
//! three actor threads and priorities, SAC with ASAP's Polyak copy of its
//! actor and with spectral normalisation, on the wave task and on
//! cartpole-swingup (1000-step episodes, so every stop falls mid-episode);
//! and a longer run continued from a shorter one's end state.
mod common;

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const EXPERIMENT: &str = r#"experiment: ck
defaults:
  steps: 1600
  learning_starts: 200
  eval_every: 500
  eval_episodes: 2
  sac: {hidden: [16, 16], batch_size: 32}
  td3: {hidden: [16, 16], batch_size: 32}
  ddpg: {hidden: [16, 16], batch_size: 32, exploration: {ornstein_uhlenbeck: {theta: 0.15, sigma: 0.2, dt: 1.0}}}
  d4pg: {hidden: [16, 16], batch_size: 32, actors: 3, actor_sync_period: 40, n_step: 3}
groups:
  wave:
    tasks: [wave_cosine]
    algorithms: [sac, td3, d4pg]
    regularisers: [grad_caps]
    seeds: [0]
    # The sum tree of priorities, with one-step windows (every sampled slot has one).
    settings: {d4pg: {hidden: [16, 16], batch_size: 32, actors: 3, actor_sync_period: 40, n_step: 1, prioritized: {alpha: 0.6, beta: 0.4}}}
  mujoco:
    tasks: [cartpole_swingup]
    algorithms: [sac, ddpg, d4pg]
    regularisers: [caps]
    seeds: [1]
  # Methods that change the actor (a head and a Polyak copy; normalised
  # weights with their raw values and power iteration; LipsNet's networks),
  # which the checkpoint carries.
  asap:
    tasks: [wave_cosine]
    algorithms: [sac]
    regularisers: [asap, spectral_norm, lipsnet]
    seeds: [0]
"#;

/// Result files (not timings, not the harness's records) by name.
fn results(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        if name.ends_with(".json") && !name.ends_with(".timing.json") && !name.starts_with('.') {
            out.insert(name, std::fs::read(&p).unwrap());
        }
    }
    out
}

fn checkpoints(dir: &Path) -> Vec<String> {
    let Ok(entries) = std::fs::read_dir(dir) else { return Vec::new() };
    let mut v: Vec<String> = entries.flatten().map(|e| e.file_name().to_string_lossy().into_owned()).filter(|n| n.ends_with(".checkpoint")).collect();
    v.sort();
    v
}

fn spawn(cwd: &Path, results: &str, extra: &[&str], log: &Path) -> Child {
    Command::new(common::bin())
        .args(["run", "ck.yaml", "--jobs", "2", "--quiet", "--results", results])
        .args(extra)
        .current_dir(cwd)
        .env("RUST_LOG", "info")
        .stdout(Stdio::null())
        .stderr(std::fs::File::options().create(true).append(true).open(log).unwrap())
        .spawn()
        .unwrap()
}

fn reference(cwd: &Path) -> BTreeMap<String, Vec<u8>> {
    let out = common::run(&["run", "ck.yaml", "--jobs", "2", "--quiet", "--results", "reference", "--checkpoint-minutes", "0"], cwd);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let r = results(&cwd.join("reference/ck"));
    assert_eq!(r.len(), 9);
    r
}

fn assert_same(got: &BTreeMap<String, Vec<u8>>, want: &BTreeMap<String, Vec<u8>>, how: &str) {
    assert_eq!(got.keys().collect::<Vec<_>>(), want.keys().collect::<Vec<_>>(), "{how}");
    for (name, bytes) in want {
        assert!(&got[name] == bytes, "{name}: the result after {how} differs from the uninterrupted run's");
    }
}

#[test]
fn runs_killed_at_random_moments_resume_to_the_uninterrupted_result() {
    let dir = tempfile::tempdir().unwrap();
    let cwd = dir.path();
    std::fs::write(cwd.join("ck.yaml"), EXPERIMENT).unwrap();
    let want = reference(cwd);

    let log = cwd.join("killed.log");
    let folder = cwd.join("killed/ck");
    // Kill times from a fixed sequence (milliseconds after the start): the
    // moments fall anywhere in a step, an update, an evaluation or a write.
    // After `KILLS` kills the sweep is left to finish, however loaded the
    // machine (each start makes progress only past its next checkpoint).
    const KILLS: usize = 8;
    let mut x: u64 = 0x2545_F491_4F6C_DD1D;
    let (mut kills, mut killed_with_checkpoint) = (0, 0);
    let finished = loop {
        let mut child = spawn(cwd, "killed", &["--checkpoint-steps", "150"], &log);
        if kills == KILLS {
            break child.wait().unwrap();
        }
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        let after = Duration::from_millis(400 + x % 1800);
        let start = Instant::now();
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break Some(s);
            }
            if start.elapsed() >= after {
                break None;
            }
            std::thread::sleep(Duration::from_millis(5));
        };
        match status {
            Some(s) => break s,
            None => {
                killed_with_checkpoint += usize::from(!checkpoints(&folder).is_empty());
                child.kill().unwrap(); // SIGKILL: nothing gets to clean up
                child.wait().unwrap();
                kills += 1;
            }
        }
    };
    let text = std::fs::read_to_string(&log).unwrap();
    assert!(finished.success(), "{text}");
    assert!(kills >= 3 && killed_with_checkpoint >= 2, "{kills} kills, {killed_with_checkpoint} with a checkpoint on disk");
    let resumed = text.matches("resuming from its checkpoint").count();
    assert!(resumed >= 2, "only {resumed} resumes in:\n{text}");
    assert!(!text.contains("refusing its checkpoint"), "{text}");
    assert_same(&results(&folder), &want, &format!("{kills} kills and {resumed} resumes"));
    assert!(checkpoints(&folder).is_empty(), "checkpoints are removed once the result is written: {:?}", checkpoints(&folder));
}

#[test]
fn sigterm_checkpoints_and_exits_and_bad_checkpoints_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let cwd = dir.path();
    std::fs::write(cwd.join("ck.yaml"), EXPERIMENT).unwrap();
    let want = reference(cwd);

    let log = cwd.join("term.log");
    let folder = cwd.join("term/ck");
    // Checkpoints on the signal only; the signal once two runs are under way.
    let mut child = spawn(cwd, "term", &["--checkpoint-minutes", "600"], &log);
    let start = Instant::now();
    while std::fs::read_dir(&folder).map_or(true, |d| !d.flatten().any(|e| e.file_name().to_string_lossy().ends_with(".lock"))) {
        assert!(start.elapsed() < Duration::from_secs(60), "no run started");
        std::thread::sleep(Duration::from_millis(10));
    }
    std::thread::sleep(Duration::from_millis(300));
    assert!(Command::new("kill").args(["-TERM", &child.id().to_string()]).status().unwrap().success());
    let status = child.wait().unwrap();
    let text = std::fs::read_to_string(&log).unwrap();
    assert_eq!(status.code(), Some(75), "{text}");
    let written = checkpoints(&folder);
    assert!(!written.is_empty() && written.len() <= 2, "{written:?}\n{text}");
    assert!(text.contains("stopped at step") && text.contains("the same command resumes them"), "{text}");

    // One checkpoint resumes; a copy of it under another run's name and a
    // damaged file are refused, and those runs start over.
    let mine = &written[0];
    let others: Vec<&String> = want.keys().filter(|k| !written.contains(&k.replace(".json", ".checkpoint"))).collect();
    let (foreign, damaged) = (others[0].replace(".json", ".checkpoint"), others[1].replace(".json", ".checkpoint"));
    std::fs::copy(folder.join(mine), folder.join(&foreign)).unwrap();
    let mut bytes = std::fs::read(folder.join(mine)).unwrap();
    bytes.truncate(bytes.len() / 2);
    std::fs::write(folder.join(&damaged), bytes).unwrap();
    let status = spawn(cwd, "term", &[], &log).wait().unwrap();
    let text = std::fs::read_to_string(&log).unwrap();
    assert!(status.success(), "{text}");
    assert!(text.contains("resuming from its checkpoint"), "{text}");
    let stem = |f: &str| f.trim_end_matches(".checkpoint").to_owned();
    let refused_foreign = text.lines().find(|l| l.contains(&stem(&foreign)) && l.contains("refusing its checkpoint")).unwrap_or_else(|| panic!("{text}"));
    assert!(refused_foreign.contains("written for another spec (it differs in"), "{refused_foreign}");
    let refused_damaged = text.lines().find(|l| l.contains(&stem(&damaged)) && l.contains("refusing its checkpoint")).unwrap_or_else(|| panic!("{text}"));
    assert!(refused_damaged.contains("is damaged"), "{refused_damaged}");
    assert_same(&results(&folder), &want, "SIGTERM and a resume");
    assert!(checkpoints(&folder).is_empty(), "{:?}", checkpoints(&folder));
    // The timing sidecar of the resumed run counts both processes' time.
    let timing: serde_json::Value = serde_json::from_slice(&std::fs::read(folder.join(mine.replace(".checkpoint", ".timing.json"))).unwrap()).unwrap();
    let phases: f64 = ["acting", "environment", "updates", "evaluation"].iter().map(|k| timing["phases"][k].as_f64().unwrap()).sum();
    assert!(phases <= timing["wall_seconds"].as_f64().unwrap(), "{timing}");
}

/// A run kept at its end (`--keep-end-checkpoint`) is taken up by a longer
/// run of the same computation under another experiment and group
/// (`--continue-from`), which writes the result a run from the first step
/// writes: SAC on cartpole-swingup (stopped mid-episode) and on the wave task
/// with Grad-CAPS. A budget that is not a multiple of `eval_every`, whose run
/// ends on an evaluation the longer run does not make, is not taken up.
#[test]
fn a_longer_run_continues_from_a_shorter_runs_end_to_the_result_of_a_run_from_the_start() {
    let dir = tempfile::tempdir().unwrap();
    let file = |experiment: &str, group: &str, steps: u64| {
        format!(
            "experiment: {experiment}\ndefaults: {{steps: {steps}, learning_starts: 200, eval_every: 300, eval_episodes: 2, sac: {{hidden: [16, 16], batch_size: 32}}}}\n\
             groups:\n  {group}: {{tasks: [cartpole_swingup, wave_cosine], algorithms: [sac], regularisers: [grad_caps], seeds: [3]}}\n"
        )
    };
    std::fs::write(dir.path().join("short.yaml"), file("short", "first", 600)).unwrap();
    std::fs::write(dir.path().join("odd.yaml"), file("odd", "first", 700)).unwrap();
    std::fs::write(dir.path().join("long.yaml"), file("long", "second", 1500)).unwrap();
    let run = |args: &[&str]| {
        let out = common::run(args, dir.path());
        assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    run(&["run", "short.yaml", "--results", "src", "--quiet", "--keep-end-checkpoint"]);
    run(&["run", "odd.yaml", "--results", "src", "--quiet", "--keep-end-checkpoint"]);
    assert_eq!(
        checkpoints(&dir.path().join("src/short")),
        ["first-cartpole_swingup-sac-grad_caps-s3.end.checkpoint", "first-wave_cosine-sac-grad_caps-s3.end.checkpoint"]
    );
    assert_eq!(checkpoints(&dir.path().join("src/odd")).len(), 2);
    let plan = run(&["plan", "long.yaml", "--results", "continued", "--continue-from", "src"]);
    assert!(plan.contains("second-wave_cosine-sac-grad_caps-s3") && plan.contains("(from step 600)"), "{plan}");
    assert!(plan.contains("2 runs costed from the step --continue-from starts them at"), "{plan}");
    let out = run(&["run", "long.yaml", "--results", "continued", "--quiet", "--continue-from", "src"]);
    assert!(out.contains("2 runs continue from the end of a shorter run"), "{out}");
    assert!(
        out.contains("second-cartpole_swingup-sac-grad_caps-s3: from step 600 of src/short/first-cartpole_swingup-sac-grad_caps-s3.end.checkpoint"),
        "{out}"
    );
    assert!(!out.contains("src/odd"), "a 700-step run ends on an evaluation the longer run does not make: {out}");
    run(&["run", "long.yaml", "--results", "fresh", "--quiet"]);
    let (continued, fresh) = (results(&dir.path().join("continued/long")), results(&dir.path().join("fresh/long")));
    assert_eq!(continued.len(), 2);
    assert_same(&continued, &fresh, "continued from a shorter run's end");
    assert!(checkpoints(&dir.path().join("continued/long")).is_empty(), "a completed run leaves no checkpoint");
}
