//! Learning against a threshold: SAC on the wave task, on a small budget,
//! must beat the zero-action policy by a clear margin — with each regulariser.
//!
//! These check that the learners learn at all, in seconds, so they run the
//! wave task's `prediction` reading, which every learner brings to about the
//! one-step lag within 3000 steps. The `phase` reading (the experiment's
//! default) asks for the whole wave and is given 20k steps there.
mod common;

use std::path::Path;

use bench_suite::config::Experiment;
use bench_suite::runner;

const YAML: &str = r#"
experiment: learning_test
defaults:
  steps: 3000
  learning_starts: 500
  eval_every: 500
  eval_episodes: 5
  sac: {hidden: [64, 64], batch_size: 128}
  tasks: {wave: {state: prediction}}
groups:
  main:
    tasks: [wave_cosine, wave_square]
    algorithms: [sac]
    regularisers: [vanilla, caps, grad_caps]
    seeds: [0]
"#;

#[test]
fn sac_beats_the_zero_action_policy_on_both_waves() {
    bench_suite::nn::use_one_compute_thread();
    let exp = Experiment::parse(Path::new("learning_test.yaml"), YAML).unwrap();
    let mut report = Vec::new();
    for spec in exp.expand(None).unwrap() {
        let zero = runner::zero_action_return(&spec).unwrap();
        let result = runner::train(&spec, &|_| {}).unwrap();
        let score = result.best.return_mean;
        report.push(format!("{}: score {score:.1} vs zero-action {zero:.1}", spec.id));
        assert_learner_curve(&spec, &result);
        // Autotuning from α = 1 lowers the temperature while the policy's
        // entropy is above the target −|A| = −1.
        let temperatures: Vec<f64> = result.learner.iter().map(|p| p.temperature.expect("SAC records α")).collect();
        assert!(temperatures.iter().all(|&t| 0.0 < t && t < 1.0) && temperatures.last() < temperatures.first(), "α by evaluation: {temperatures:?}");
        // The zero action scores about −127 (cosine) and −200 (square) per
        // 200-step episode; a policy that follows the wave scores above −40.
        assert!(zero < -100.0, "{}", report.join("\n"));
        assert!(score > zero * 0.3, "not learning:\n{}", report.join("\n"));
    }
    eprintln!("{}", report.join("\n"));
}

const DETERMINISTIC_ACTORS: &str = r#"
experiment: learning_test_deterministic
defaults:
  steps: 3000
  learning_starts: 500
  eval_every: 500
  eval_episodes: 5
  td3: {hidden: [64, 64], batch_size: 128}
  ddpg: {hidden: [64, 64], batch_size: 128}
  d4pg: {hidden: [64, 64], batch_size: 128, actor_lr: 3.0e-4, critic_lr: 3.0e-4, v_min: -60.0, v_max: 5.0, actors: 2, actor_sync_period: 50}
  tasks: {wave: {state: prediction}}
groups:
  main:
    tasks: [wave_cosine]
    algorithms: [td3, ddpg, d4pg]
    regularisers: [vanilla, grad_caps]
    seeds: [0]
"#;

#[test]
fn td3_ddpg_and_d4pg_beat_the_zero_action_policy() {
    bench_suite::nn::use_one_compute_thread();
    let exp = Experiment::parse(Path::new("learning_test_deterministic.yaml"), DETERMINISTIC_ACTORS).unwrap();
    let mut report = Vec::new();
    for spec in exp.expand(None).unwrap() {
        let zero = runner::zero_action_return(&spec).unwrap();
        let result = runner::train(&spec, &|_| {}).unwrap();
        let score = result.best.return_mean;
        report.push(format!("{}: score {score:.1} vs zero-action {zero:.1}", spec.id));
        assert_learner_curve(&spec, &result);
        assert!(result.learner.iter().all(|p| p.temperature.is_none() && p.entropy.is_none()), "only SAC has a temperature");
        assert!(score > zero * 0.3, "not learning:\n{}", report.join("\n"));
    }
    eprintln!("{}", report.join("\n"));
}

/// The result's learner curve: one point per evaluation after the first
/// update, every update counted once, the losses finite.
fn assert_learner_curve(spec: &bench_suite::config::RunSpec, result: &bench_suite::results::RunResult) {
    let evaluated_after_updates: Vec<u64> = result.curve.iter().map(|p| p.step).filter(|&s| s > spec.learning_starts).collect();
    let learner_steps: Vec<u64> = result.learner.iter().map(|p| p.step).collect();
    assert_eq!(learner_steps, evaluated_after_updates, "{}: a learner point per evaluation after updates began", spec.id);
    let updates: u64 = result.learner.iter().map(|p| p.updates).sum();
    assert_eq!(updates, spec.steps - spec.learning_starts, "{}: updates counted", spec.id);
    assert!(result.learner.iter().all(|p| p.critic_loss.is_finite() && p.actor_loss.is_finite()), "{}", spec.id);
}

/// At the settings of `experiments/dmcontrol.yaml`'s smoke profile (64×64
/// networks, updates from step 1000) but 10k steps, SAC must beat the zero
/// action on cartpole-swingup: the DMControl path learns, not only runs.
#[test]
fn sac_on_cartpole_swingup_at_the_smoke_settings_beats_the_zero_action_in_10k_steps() {
    bench_suite::nn::use_one_compute_thread();
    let exp = Experiment::load(&common::repo_root().join("experiments/dmcontrol.yaml")).unwrap();
    let mut spec = exp
        .expand(Some("smoke"))
        .unwrap()
        .into_iter()
        .find(|s| s.task == envs::TaskId::CartpoleSwingup && s.algorithm.kind().name() == "sac" && s.regulariser.kind().name() == "vanilla")
        .expect("the smoke profile has a SAC cartpole-swingup run");
    spec.steps = 10_000;
    let zero = runner::zero_action_return(&spec).unwrap();
    let score = runner::train(&spec, &|_| {}).unwrap().best.return_mean;
    eprintln!("{}: score {score:.1} vs zero-action {zero:.1}", spec.id);
    // Hanging still scores ≈ 0 per 1000-step episode (upright = (cos + 1)/2 ≈ 0).
    assert!(zero < 5.0, "zero-action return {zero}");
    assert!(score > zero + 30.0, "not learning: score {score:.1} vs zero-action {zero:.1}");
}
