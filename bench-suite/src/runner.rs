//! The environment loop: trains one run and evaluates it. The only module
//! that steps environments during training.
//!
//! Randomness comes from three independent streams of the run's seed
//! (training-episode resets, exploration, learner), never from libtorch's
//! global generator, so a run is a pure function of its [`RunSpec`].
use std::collections::BTreeMap;

use rand::{Rng, RngCore};

use crate::agents::{Agent, AlgorithmConfig, Sac};
use crate::config::RunSpec;
use crate::metrics;
use crate::nn::{RunRng, run_rng};
use crate::replay::{ReplayBuffer, Transition};
use crate::results::{EpisodeTrace, EvalPoint, RunResult, RESULT_FORMAT};
use envs::Env;

const STREAM_ENV: u64 = 1;
const STREAM_EXPLORE: u64 = 2;
const STREAM_LEARN: u64 = 3;
const STREAM_INIT: u64 = 4;

/// The seed of evaluation episode `j` of a run with seed `seed`. The same for
/// every evaluation of the run and for every variant with that seed, so
/// variants are compared on the same episodes.
pub fn eval_seed(seed: u64, j: usize) -> u64 {
    1_000_000 + seed * 1_000 + j as u64
}

/// Builds the agent a spec names.
pub fn make_agent(spec: &RunSpec, env: &dyn Env) -> anyhow::Result<Box<dyn Agent>> {
    let mut rng = run_rng(spec.seed, STREAM_INIT);
    let a = env.action_spec();
    Ok(match &spec.algorithm {
        AlgorithmConfig::Sac(c) => Box::new(Sac::new(
            c.clone(),
            spec.regulariser.clone(),
            env.observation_spec().dim(),
            &a.low,
            &a.high,
            spec.device.tch(),
            &mut rng,
        )?),
    })
}

/// Runs `episodes` deterministic episodes; returns the evaluation point
/// and the traces of the first `record` episodes.
pub fn evaluate(agent: &dyn Agent, env: &mut dyn Env, seed: u64, episodes: usize, record: usize, step: u64) -> (EvalPoint, Vec<EpisodeTrace>) {
    let mut returns = Vec::with_capacity(episodes);
    let mut all_actions = Vec::with_capacity(episodes);
    let mut traces = Vec::new();
    for j in 0..episodes {
        let ep_seed = eval_seed(seed, j);
        let mut obs = env.reset(ep_seed);
        let mut ret = 0.0;
        let mut actions = Vec::new();
        let mut rewards = Vec::new();
        let mut info: BTreeMap<String, Vec<f64>> = BTreeMap::new();
        loop {
            let a = env.action_spec().clip(&agent.exploit(&obs));
            let s = env.step(&a);
            ret += s.reward;
            if j < record {
                rewards.push(s.reward);
                for (k, v) in &s.info {
                    info.entry((*k).to_owned()).or_default().push(*v);
                }
            }
            actions.push(a);
            obs = s.obs;
            if s.terminated || s.truncated {
                break;
            }
        }
        returns.push(ret);
        if j < record {
            traces.push(EpisodeTrace { seed: ep_seed, actions: actions.clone(), rewards, info });
        }
        all_actions.push(actions);
    }
    let point = EvalPoint {
        step,
        return_mean: metrics::mean(&returns),
        return_std: metrics::std_population(&returns),
        fluctuation: metrics::action_fluctuation(&all_actions),
        smoothness: metrics::smoothness(&all_actions, 1.0),
        returns,
    };
    (point, traces)
}

/// Trains the run, calling `progress(steps_done)` now and then.
pub fn train(spec: &RunSpec, progress: &dyn Fn(u64)) -> anyhow::Result<RunResult> {
    let mut env = envs::make(spec.task, &spec.task_params);
    let mut eval_env = envs::make(spec.task, &spec.task_params);
    let mut agent = make_agent(spec, env.as_ref())?;
    let act_spec = env.action_spec().clone();
    let mut replay = ReplayBuffer::new(spec.buffer_size.max(2), env.observation_spec().dim(), act_spec.dim());

    let mut env_rng = run_rng(spec.seed, STREAM_ENV);
    let mut explore_rng = run_rng(spec.seed, STREAM_EXPLORE);
    let mut learn_rng = run_rng(spec.seed, STREAM_LEARN);

    let mut obs = env.reset(env_rng.next_u64());
    let mut first = true;
    let mut episode_return = 0.0;
    let mut train_returns = Vec::new();
    let mut curve = Vec::new();
    let mut best: Option<(EvalPoint, Vec<EpisodeTrace>)> = None;

    for step in 0..spec.steps {
        let action = if step < spec.learning_starts {
            uniform_action(&act_spec, &mut explore_rng)
        } else {
            act_spec.clip(&agent.explore(&obs, &mut explore_rng))
        };
        let s = env.step(&action);
        replay.push(&Transition {
            obs: &obs,
            action: &action,
            reward: s.reward,
            next_obs: &s.obs,
            terminated: s.terminated,
            first_in_episode: first,
        });
        episode_return += s.reward;
        if s.terminated || s.truncated {
            train_returns.push((step + 1, episode_return));
            episode_return = 0.0;
            obs = env.reset(env_rng.next_u64());
            first = true;
        } else {
            obs = s.obs;
            first = false;
        }
        if step >= spec.learning_starts {
            agent.update(&replay, &mut learn_rng);
        }
        if (step + 1) % spec.eval_every.max(1) == 0 || step + 1 == spec.steps {
            let (point, traces) = evaluate(agent.as_ref(), eval_env.as_mut(), spec.seed, spec.eval_episodes, spec.record_episodes, step + 1);
            if best.as_ref().is_none_or(|(b, _)| point.return_mean > b.return_mean) {
                best = Some((point.clone(), traces));
            }
            curve.push(point);
            progress(step + 1);
        }
    }
    let (best, trajectories) = best.unwrap_or_else(|| {
        // A run of zero steps: evaluate the initial policy.
        evaluate(agent.as_ref(), eval_env.as_mut(), spec.seed, spec.eval_episodes, spec.record_episodes, 0)
    });
    Ok(RunResult { format: RESULT_FORMAT, spec: spec.clone(), curve, best, trajectories, train_returns })
}

fn uniform_action(spec: &envs::BoxSpec, rng: &mut RunRng) -> Vec<f64> {
    spec.low.iter().zip(&spec.high).map(|(l, h)| rng.random_range(*l..=*h)).collect()
}

/// The return of the all-zero action over the evaluation episodes of `spec`
/// (the reference that learning tests must beat).
pub fn zero_action_return(spec: &RunSpec) -> f64 {
    let mut env = envs::make(spec.task, &spec.task_params);
    let dim = env.action_spec().dim();
    let returns: Vec<f64> = (0..spec.eval_episodes)
        .map(|j| {
            env.reset(eval_seed(spec.seed, j));
            let mut ret = 0.0;
            loop {
                let s = env.step(&vec![0.0; dim]);
                ret += s.reward;
                if s.terminated || s.truncated {
                    break ret;
                }
            }
        })
        .collect();
    metrics::mean(&returns)
}
