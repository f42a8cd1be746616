//! Bad experiment files get an error naming the file, the line and the field,
//! and a non-zero exit from the CLI — never a panic.
mod common;

use std::path::Path;

use bench_suite::agents::AlgorithmConfig;
use bench_suite::config::{ConfigError, Experiment};

const GOOD: &str = include_str!("../experiments/wave_tracking.yaml");

fn parse_err(text: &str) -> (u64, String, String) {
    match Experiment::parse(Path::new("bad.yaml"), text) {
        Ok(_) => panic!("accepted a bad file"),
        Err(ConfigError::Invalid { line, path, message, file, .. }) => {
            assert_eq!(file, Path::new("bad.yaml"));
            (line, path, message)
        }
        Err(other) => panic!("unexpected error {other}"),
    }
}

fn line_of(text: &str, needle: &str) -> u64 {
    text.lines().position(|l| l.contains(needle)).expect("needle") as u64 + 1
}

#[test]
fn the_shipped_experiment_parses_and_expands() {
    let exp = Experiment::parse(Path::new("wave_tracking.yaml"), GOOD).unwrap();
    let full = exp.expand(None).unwrap();
    // Main: 2 waves × 3 variants × 10 seeds; ablation: 2 waves × 2 regularisers × 7 λ_T × 3
    // seeds; the other reading: 2 × 3 × 5; the scale test: 2 amplitudes × 2 × 3 × 3.
    assert_eq!(full.len(), 60 + 84 + 30 + 36);
    let count = |g: &str| full.iter().filter(|r| r.group == g).count();
    assert_eq!((count("main"), count("lambda_ablation")), (60, 84));
    let smoke = exp.expand(Some("smoke")).unwrap();
    assert_eq!(smoke.len(), 6 + 8 + 6 + 12);
    // Group settings reach the task: the other reading, the scaled amplitudes.
    use envs::WaveState;
    assert!(full.iter().all(|r| (r.task_params.wave.state == WaveState::Prediction) == (r.group == "main_prediction_state")));
    let amp = |g: &str| full.iter().find(|r| r.group == g).map(|r| (r.task_params.wave.amplitude, r.task_params.wave.action_bound)).unwrap();
    assert_eq!((amp("main"), amp("scale_amplitude_0_1"), amp("scale_amplitude_10")), ((1.0, 1.5), (0.1, 0.15), (10.0, 15.0)));
    assert!(smoke.iter().all(|r| r.steps == 3000 && r.seed == 0));
    let ids: std::collections::BTreeSet<_> = full.iter().map(|r| &r.id).collect();
    assert_eq!(ids.len(), full.len(), "run ids must be unique");
}

#[test]
fn car_racing_takes_its_own_sac_and_its_smoke_group_s_settings_win_over_the_profile() {
    let exp = Experiment::parse(Path::new("gym.yaml"), include_str!("../experiments/gym.yaml")).unwrap();
    let full = exp.expand(None).unwrap();
    let car: Vec<_> = full.iter().filter(|r| r.task == envs::TaskId::CarRacing).collect();
    assert_eq!((full.len(), car.len()), (45, 15));
    let AlgorithmConfig::Sac(c) = &car[0].algorithm else { panic!("CarRacing runs SAC") };
    assert_eq!((c.hidden.clone(), c.batch_size, c.alpha, c.encoder.filters, c.encoder.layers), (vec![1024, 1024], 128, 0.1, 32, 4));
    assert_eq!((car[0].steps, car[0].buffer_size, car[0].task_params.car_racing.map_seed), (250_000, 100_000, Some(0)));
    // The state tasks keep the file's SAC.
    let AlgorithmConfig::Sac(m) = &full[0].algorithm else { panic!() };
    assert_eq!((m.hidden.clone(), m.batch_size), (vec![256, 256], 256));
    let smoke = exp.expand(Some("smoke")).unwrap();
    let car: Vec<_> = smoke.iter().filter(|r| r.task == envs::TaskId::CarRacing).collect();
    assert_eq!((smoke.len(), car.len()), (9, 3));
    // The smoke profile's steps (3000) and hidden widths (64×64) apply to the state tasks; the
    // CarRacing smoke group's own settings come after them.
    assert!(smoke.iter().filter(|r| r.task != envs::TaskId::CarRacing).all(|r| r.steps == 3000));
    let AlgorithmConfig::Sac(c) = &car[0].algorithm else { panic!() };
    assert_eq!((car[0].steps, car[0].learning_starts, c.hidden.clone(), c.batch_size, c.encoder.filters), (300, 100, vec![32, 32], 8, 8));
}

#[test]
fn unknown_key() {
    let text = GOOD.replacen("  steps: 20000", "  stepz: 20000", 1);
    let (line, path, message) = parse_err(&text);
    assert_eq!(line, line_of(&text, "stepz"));
    assert_eq!(path, "defaults.stepz");
    assert!(message.contains("unknown field `stepz`"), "{message}");
}

#[test]
fn wrong_type() {
    let text = GOOD.replacen("  steps: 20000", "  steps: many", 1);
    let (line, path, message) = parse_err(&text);
    assert_eq!(line, line_of(&text, "steps: many"));
    assert_eq!(path, "defaults.steps");
    assert!(message.contains("u64"), "{message}");
}

#[test]
fn unknown_task() {
    let text = GOOD.replacen("tasks: [wave_square, wave_cosine]", "tasks: [wave_square, wave_sine]", 1);
    let (line, path, message) = parse_err(&text);
    assert_eq!(line, line_of(&text, "wave_sine"));
    assert_eq!(path, "groups.main.tasks[1]");
    assert!(message.contains("unknown variant `wave_sine`") && message.contains("wave_cosine"), "{message}");
}

#[test]
fn unknown_algorithm() {
    let text = GOOD.replacen("algorithms: [sac]", "algorithms: [sac, ppo]", 1);
    let (line, path, message) = parse_err(&text);
    assert_eq!(line, line_of(&text, "ppo"));
    assert_eq!(path, "groups.main.algorithms[1]");
    assert!(message.contains("unknown variant `ppo`"), "{message}");
}

#[test]
fn unknown_regulariser_option() {
    let text = GOOD.replacen("normalisation: tanh", "normalisation: tan", 1);
    let (_, path, message) = parse_err(&text);
    assert_eq!(path, "defaults.grad_caps.normalisation");
    assert!(message.contains("`tan`") && message.contains("divide"), "{message}");
}

#[test]
fn table_naming_a_missing_group() {
    let text = GOOD.replacen("    group: main\n    metric: score", "    group: mian\n    metric: score", 1);
    let (_, path, message) = parse_err(&text);
    assert_eq!(path, "tables.wave_reward.group");
    assert!(message.contains("no group named `mian`"), "{message}");
}

#[test]
fn names_that_would_leave_the_results_folder_are_refused() {
    for (from, to, path) in [
        ("experiment: wave_tracking", "experiment: ../x", "experiment"),
        ("experiment: wave_tracking", "experiment: /tmp/x", "experiment"),
        ("  lambda_ablation:\n", "  ../ablation:\n", "groups.../ablation"),
        ("  lambda_ablation:\n", "  a/b:\n", "groups.a/b"),
    ] {
        let text = GOOD.replacen(from, to, 1);
        let (line, got, message) = parse_err(&text);
        assert_eq!(got, path);
        assert_eq!(line, line_of(&text, to.trim_end()), "{message}");
        assert!(message.contains("is not a plain name"), "{message}");
    }
}

#[test]
fn an_empty_axis_is_refused_at_its_group() {
    let text = GOOD.replacen("    seeds: [0, 1, 2]\n", "    seeds: []\n", 1);
    let (line, path, message) = parse_err(&text);
    assert_eq!(path, "groups.lambda_ablation.seeds");
    assert_eq!(line, line_of(&text, "  lambda_ablation:"));
    assert!(message.contains("`seeds` is empty"), "{message}");
}

#[test]
fn a_profile_naming_a_missing_group_is_refused_with_its_line() {
    let text = GOOD.replacen("    lambda_t: [0.05, 3.0]\n", "    lambda_t: [0.05, 3.0]\n    groups: [main, mian]\n", 1);
    let exp = Experiment::parse(Path::new("bad.yaml"), &text).unwrap();
    match exp.expand(Some("smoke")).unwrap_err() {
        ConfigError::Invalid { line, path, message, .. } => {
            assert_eq!(line, line_of(&text, "groups: [main, mian]"));
            assert_eq!(path, "profiles.smoke.groups");
            assert!(message.contains("no group named `mian`"), "{message}");
        }
        other => panic!("{other}"),
    }
    // Naming groups restricts the profile to them.
    let text = GOOD.replacen("    lambda_t: [0.05, 3.0]\n", "    lambda_t: [0.05, 3.0]\n    groups: [main]\n", 1);
    let runs = Experiment::parse(Path::new("ok.yaml"), &text).unwrap().expand(Some("smoke")).unwrap();
    assert_eq!(runs.len(), 6);
}

#[test]
fn unknown_profile() {
    let exp = Experiment::parse(Path::new("x.yaml"), GOOD).unwrap();
    let err = exp.expand(Some("tiny")).unwrap_err().to_string();
    assert!(err.contains("x.yaml") && err.contains("no profile named `tiny`") && err.contains("smoke"), "{err}");
}

#[test]
fn cli_exits_non_zero_with_a_located_message() {
    let dir = tempfile::tempdir().unwrap();
    let text = GOOD.replacen("  eval_every: 2000", "  eval_every: 2000\n  evaluation: 3", 1);
    std::fs::write(dir.path().join("bad.yaml"), &text).unwrap();
    let out = common::run(&["plan", "bad.yaml"], dir.path());
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    let line = line_of(&text, "evaluation: 3");
    assert!(err.contains(&format!("bad.yaml:{line}:")), "{err}");
    assert!(err.contains("`defaults.evaluation`"), "{err}");
    assert!(!err.contains("panicked"), "{err}");

    let out = common::run(&["run", "no_such_file.yaml"], dir.path());
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("cannot read experiment file no_such_file.yaml") && err.contains("No such file"), "{err}");
}

#[test]
fn dmcontrol_and_gym_plan_every_run() {
    let dmc = Experiment::load(&common::repo_root().join("experiments/dmcontrol.yaml")).unwrap();
    let runs = dmc.expand(None).unwrap();
    // 4 tasks × 4 algorithms × 3 regularisers × 5 seeds.
    assert_eq!(runs.len(), 240);
    assert_eq!(runs.iter().filter(|r| r.algorithm.kind().name() == "d4pg").count(), 60);
    assert!(runs.iter().all(|r| r.steps == 500_000));
    let gym = Experiment::load(&common::repo_root().join("experiments/gym.yaml")).unwrap();
    // HalfCheetah and Humanoid × 3 × 5, and CarRacing × 3 × 5.
    assert_eq!(gym.expand(None).unwrap().len(), 30 + 15);
    // The smoke profile's `hidden` reaches every algorithm's networks; the full runs keep 256×256.
    let smoke = dmc.expand(Some("smoke")).unwrap();
    assert_eq!(smoke.len(), 48);
    let hidden = |a: &AlgorithmConfig| match a {
        AlgorithmConfig::Sac(c) => c.hidden.clone(),
        AlgorithmConfig::Td3(c) => c.hidden.clone(),
        AlgorithmConfig::Ddpg(c) => c.hidden.clone(),
        AlgorithmConfig::D4pg(c) => c.hidden.clone(),
    };
    assert!(smoke.iter().all(|r| hidden(&r.algorithm) == vec![64, 64] && r.steps == 3000));
    assert!(runs.iter().all(|r| hidden(&r.algorithm) == vec![256, 256]));
    // The grid100k profile: the main grid (4 tasks × 4 algorithms × 3 regularisers) with seeds 0–2,
    // full networks, 100k steps; Gym's: HalfCheetah and Humanoid × 3 regularisers × 3 seeds.
    let grid = dmc.expand(Some("grid100k")).unwrap();
    assert_eq!(grid.len(), 4 * 4 * 3 * 3);
    assert!(grid.iter().all(|r| r.steps == 100_000 && hidden(&r.algorithm) == vec![256, 256] && r.group == "main" && r.seed <= 2));
    // The other groups expand under their own profiles only.
    assert!(runs.iter().chain(&smoke).all(|r| r.group == "main"));
    let gym_grid = gym.expand(Some("grid100k")).unwrap();
    assert_eq!(gym_grid.len(), 2 * 3 * 3);
    assert!(gym_grid.iter().all(|r| ["half_cheetah", "humanoid"].contains(&r.task.name()) && r.steps == 100_000));

    let out = common::run(&["plan", "experiments/dmcontrol.yaml"], common::repo_root());
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("240 runs; estimated"), "{text}");
    assert!(text.contains("learner rates measured in reports/bench/learner.json"), "{text}");
}

/// Values that would make a run panic, loop, allocate without bound or train
/// twice are refused at `plan` time, at the line of their key.
#[test]
fn out_of_range_values_are_refused_with_their_line() {
    let cases: [(&str, &str, &str, &str); 14] = [
        ("  eval_episodes: 10", "  eval_episodes: 0", "eval_episodes", "at least 1"),
        ("  eval_every: 2000", "  eval_every: 0", "eval_every", "at least 1"),
        ("  steps: 20000", "  steps: 0", "steps", "at least 1"),
        ("    batch_size: 256", "    batch_size: 0", "sac.batch_size", "is 0"),
        ("  buffer_size: 1000000", "  buffer_size: 100", "buffer_size", "smaller than the batch"),
        ("  buffer_size: 1000000", "  buffer_size: 1000000000000000", "buffer_size", "GiB of memory"),
        ("    hidden: [64, 64]", "    hidden: [64, 0]", "sac.hidden", "at least 1"),
        ("    hidden: [64, 64]", "    hidden: [-3]", "sac.hidden", "at least 1"),
        ("    actor_lr: 3.0e-4", "    actor_lr: -3.0e-4", "defaults.sac.actor_lr", "positive and finite"),
        ("    critic_lr: 3.0e-4", "    critic_lr: .inf", "defaults.sac.critic_lr", "positive and finite"),
        ("    gamma: 0.99", "    gamma: 1.5", "defaults.sac.gamma", "(0, 1]"),
        ("    tau: 0.005", "    tau: 0", "defaults.sac.tau", "(0, 1]"),
        ("    lambda_t: 1.0      # the paper", "    lambda_t: -1.0      # the paper", "lambda_t", "at least 0"),
        ("  device: cpu", "  device: cuda", "device", "no CUDA device"),
    ];
    for (from, to, path, needle) in cases {
        assert!(GOOD.contains(from), "{from}");
        let text = GOOD.replacen(from, to, 1);
        // A value whose type holds its rule is refused as it is read; the others when the runs expand.
        let err = match Experiment::parse(Path::new("bad.yaml"), &text) {
            Ok(exp) => exp.expand(None).unwrap_err(),
            Err(e) => e,
        };
        match err {
            ConfigError::Invalid { line, path: got, message, .. } => {
                assert_eq!(got, path, "{to}: {message}");
                assert!(message.contains(needle), "{to}: {message}");
                let key = to.trim_start().split(':').next().unwrap();
                assert_eq!(line, line_of(&text, &format!("{key}:")), "{to}: {message}");
            }
            other => panic!("{to}: {other}"),
        }
    }
}

#[test]
fn duplicate_seeds_and_lambdas_are_refused() {
    let text = GOOD.replacen("    seeds: [0, 1, 2]\n", "    seeds: [0, 1, 1]\n", 1);
    let (_, path, message) = parse_err(&text);
    assert_eq!(path, "groups.lambda_ablation.seeds");
    assert!(message.contains("1 is listed twice"), "{message}");
    let text = GOOD.replacen("lambda_t: [0.05, 0.1,", "lambda_t: [0.05, 0.05,", 1);
    let (_, path, message) = parse_err(&text);
    assert_eq!(path, "groups.lambda_ablation.lambda_t");
    assert!(message.contains("listed twice"), "{message}");
    let text = GOOD.replacen("    seeds: [0]\n    lambda_t: [0.05, 3.0]", "    seeds: [0, 0]\n    lambda_t: [0.05, 3.0]", 1);
    let err = Experiment::parse(Path::new("bad.yaml"), &text).unwrap_err().to_string();
    assert!(err.contains("profiles.smoke.seeds") && err.contains("0 is listed twice"), "{err}");
}

/// The bad-input corpus (`tests/bad_inputs/`): every file is refused by
/// `plan`-time checks with its field path, a message naming the problem and
/// the line marked `# <- the error's line`; the CLI exits non-zero with
/// `file:line:column` and never panics. Each file's header says what it
/// breaks: `# expect: <field path> | <message fragment>`, and
/// `# profile: <name>` where it breaks a profile.
#[test]
fn every_file_of_the_bad_input_corpus_is_refused_located() {
    let dir = common::repo_root().join("tests/bad_inputs");
    let mut files: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|e| e == "yaml")).collect();
    files.sort();
    assert!(files.len() >= 40, "the corpus has {} files", files.len());
    let failures: Vec<String> = files.iter().filter_map(|f| check_bad_input(f, &dir).err()).collect();
    assert!(failures.is_empty(), "{} of {} corpus files are not refused as their header says:\n{}", failures.len(), files.len(), failures.join("\n"));
}

/// Checks one corpus file; the error says what differs from its header.
fn check_bad_input(file: &Path, dir: &Path) -> Result<(), String> {
    let text = std::fs::read_to_string(file).unwrap();
    let header = |key: &str| text.lines().find_map(|l| l.strip_prefix(&format!("# {key}: ")).map(str::to_owned));
    let name = file.file_name().unwrap().to_string_lossy().into_owned();
    let expect = header("expect").ok_or(format!("{name}: no `# expect:` line"))?;
    let (want_path, want_message) = expect.split_once(" | ").map(|(a, b)| (a.trim(), b.trim())).unwrap_or((expect.trim(), ""));
    let profile = header("profile");
    let marked = text.lines().position(|l| l.contains("# <- the error's line")).map(|i| i as u64 + 1);
    let err = match Experiment::parse(file, &text) {
        Ok(exp) => exp.expand(profile.as_deref()).err().ok_or(format!("{name}: accepted"))?,
        Err(e) => e,
    };
    let ConfigError::Invalid { line, column, path, message, .. } = &err else { return Err(format!("{name}: {err}")) };
    if path != want_path {
        return Err(format!("{name}: field `{path}`, expected `{want_path}`: {err}"));
    }
    if !message.contains(want_message) {
        return Err(format!("{name}: `{want_message}` not in: {message}"));
    }
    match marked {
        Some(m) if *line != m => return Err(format!("{name}: line {line}, expected {m}: {err}")),
        None if *line == 0 => return Err(format!("{name}: no line in: {err}")),
        _ => {}
    }
    let mut args = vec!["plan".to_owned(), file.to_string_lossy().into_owned()];
    if let Some(p) = &profile {
        args.extend(["--profile".to_owned(), p.clone()]);
    }
    let out = common::run(&args.iter().map(String::as_str).collect::<Vec<_>>(), dir);
    let stderr = String::from_utf8_lossy(&out.stderr);
    if out.status.success() || stderr.contains("panicked") || !stderr.contains(&format!("{name}:{line}:{column}")) {
        return Err(format!("{name}: the CLI did not refuse it, located, without a panic: {stderr}"));
    }
    Ok(())
}

/// The committed files' shared computations, which `run --reuse-from` and
/// `--continue-from` take instead of training them again, stay shared: a
/// setting changed in one file and not the other would make them train anew.
#[test]
fn the_experiment_files_share_the_runs_they_are_meant_to() {
    let load = |file: &str, profile: Option<&str>| Experiment::load(&common::repo_root().join(file)).unwrap().expand(profile).unwrap();
    let methods = load("experiments/smoothness_methods.yaml", None);
    let by_id = |runs: &[bench_suite::config::RunSpec], id: &str| runs.iter().find(|r| r.id == id).cloned().unwrap_or_else(|| panic!("no run {id}"));
    let (grid, forms) = (load("experiments/dmcontrol.yaml", Some("grid100k")), load("experiments/dmcontrol.yaml", Some("forms")));
    let (wave, wave_long) = (load("experiments/wave_tracking.yaml", None), load("experiments/wave_tracking.yaml", Some("long")));
    let walker500k = load("experiments/dmcontrol.yaml", Some("walker500k"));
    let same = bench_suite::results::same_computation;
    for task in ["reacher_easy", "cartpole_swingup", "walker_run", "ball_in_cup_catch"] {
        for reg in ["vanilla", "caps", "grad_caps"] {
            let id = format!("{task}-sac-{reg}-s2");
            assert!(same(&by_id(&grid, &format!("main-{id}")), &by_id(&methods, &format!("dmc_main-{id}"))), "{id}: grid100k and the methods' dmc_main");
        }
        for reg in ["caps", "grad_caps"] {
            let id = format!("{task}-sac-{reg}-s1");
            assert!(same(&by_id(&forms, &format!("forms_squared-{id}")), &by_id(&methods, &format!("dmc_squared-{id}"))), "{id}: forms and dmc_squared");
        }
    }
    for wave_task in ["wave_square", "wave_cosine"] {
        for reg in ["vanilla", "caps", "grad_caps"] {
            let id = format!("{wave_task}-sac-{reg}-s7");
            let full = by_id(&wave, &format!("main-{id}"));
            assert!(same(&full, &by_id(&methods, &format!("wave_main-{id}"))), "{id}: the wave experiment and the methods' wave_main");
            assert!(bench_suite::runner::continues(&full, &by_id(&wave_long, &format!("main_100k-{id}"))), "{id}: the long wave runs continue the 20k ones");
        }
    }
    for reg in ["vanilla", "caps", "grad_caps"] {
        let id = format!("walker_run-sac-{reg}-s1");
        assert!(
            bench_suite::runner::continues(&by_id(&grid, &format!("main-{id}")), &by_id(&walker500k, &format!("walker500k_norm-{id}"))),
            "{id}: walker500k continues the grid"
        );
    }
}
