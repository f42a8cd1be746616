//! The distributed environment loop (D4PG): actor threads that step their
//! own environments with copies of the policy, and the learner that takes
//! their transitions in actor order.
use std::sync::mpsc;

use rand::RngCore;

use super::{EvalLog, STREAM_ACTOR_ENV, STREAM_ACTOR_EXPLORE, STREAM_LEARN, timed, uniform_action};
use crate::agents::{ActorCopy, ActorParams, Agent, DistributedActing};
use crate::config::RunSpec;
use crate::nn::run_rng;
use crate::replay::{ReplayBuffer, Transition};
use crate::results::{PhaseSeconds, RunResult};

/// A transition an actor thread recorded.
struct OwnedTransition {
    obs: Vec<f64>,
    action: Vec<f64>,
    reward: f64,
    next_obs: Vec<f64>,
    terminated: bool,
    truncated: bool,
    first: bool,
}

/// What the learner asks of an actor thread for one round.
struct ActorTask {
    params: ActorParams,
    steps: u64,
    random: bool,
}

/// What an actor thread returns after a round.
struct ActorOutput {
    transitions: Vec<OwnedTransition>,
    episode_returns: Vec<f64>,
}

/// One actor thread: its own environment (built here, so environments need
/// not be `Send`), noise and RNG streams, acting with the latest parameters.
fn actor_loop(spec: &RunSpec, actor: usize, tasks: mpsc::Receiver<ActorTask>, out: mpsc::Sender<ActorOutput>) {
    crate::nn::use_one_compute_thread();
    // The learner built this task already, so it exists.
    let Ok(mut env) = envs::make(spec.task, &spec.task_params) else { return };
    let act_spec = env.action_spec().clone();
    let mut env_rng = run_rng(spec.seed, STREAM_ACTOR_ENV + 2 * actor as u64);
    let mut explore_rng = run_rng(spec.seed, STREAM_ACTOR_EXPLORE + 2 * actor as u64);
    let mut obs = env.reset(env_rng.next_u64());
    let mut first = true;
    let mut episode_return = 0.0;
    let mut policy: Option<ActorCopy> = None;
    while let Ok(task) = tasks.recv() {
        match &mut policy {
            None => policy = Some(ActorCopy::new(&task.params)),
            Some(p) => p.load(&task.params),
        }
        let p = policy.as_mut().expect("set above");
        let mut transitions = Vec::with_capacity(task.steps as usize);
        let mut episode_returns = Vec::new();
        for _ in 0..task.steps {
            let action = if task.random { uniform_action(&act_spec, &mut explore_rng) } else { act_spec.clip(&p.explore(&obs, &mut explore_rng)) };
            let s = env.step(&action);
            episode_return += s.reward;
            let done = s.terminated || s.truncated;
            transitions.push(OwnedTransition {
                obs: obs.clone(),
                action,
                reward: s.reward,
                next_obs: s.obs.clone(),
                terminated: s.terminated,
                truncated: s.truncated,
                first,
            });
            if done {
                episode_returns.push(episode_return);
                episode_return = 0.0;
                obs = env.reset(env_rng.next_u64());
                p.episode_start();
                first = true;
            } else {
                obs = s.obs;
                first = false;
            }
        }
        if out.send(ActorOutput { transitions, episode_returns }).is_err() {
            return;
        }
    }
}

/// The distributed environment loop (D4PG): actor threads act concurrently
/// with copies of the policy; at each synchronisation the learner appends
/// their transitions to the replay in actor order (deterministic), then takes
/// one update per environment step collected.
pub(super) fn train(
    spec: &RunSpec,
    mut agent: Box<dyn Agent>,
    mut replay: ReplayBuffer,
    d: DistributedActing,
    progress: &dyn Fn(u64),
) -> anyhow::Result<(RunResult, PhaseSeconds)> {
    let mut eval_env = envs::make(spec.task, &spec.task_params)?;
    let mut learn_rng = run_rng(spec.seed, STREAM_LEARN);
    let mut train_returns = Vec::new();
    let mut log = EvalLog::new();
    let mut phases = PhaseSeconds::default();
    std::thread::scope(|scope| -> anyhow::Result<()> {
        let mut links = Vec::new();
        for a in 0..d.actors {
            let (task_tx, task_rx) = mpsc::channel::<ActorTask>();
            let (out_tx, out_rx) = mpsc::channel::<ActorOutput>();
            scope.spawn(move || actor_loop(spec, a, task_rx, out_tx));
            links.push((task_tx, out_rx));
        }
        let mut env_steps = 0u64;
        let mut next_eval = spec.eval_every.max(1);
        while env_steps < spec.steps {
            let remaining = spec.steps - env_steps;
            let per_actor = d.sync_period.min(remaining.div_ceil(d.actors as u64));
            let random = env_steps < spec.learning_starts;
            let mut assigned = 0;
            for (task_tx, _) in &links {
                let steps = per_actor.min(remaining - assigned);
                assigned += steps;
                let params = agent.actor_params().ok_or_else(|| anyhow::anyhow!("this algorithm cannot act from actor threads"))?;
                task_tx.send(ActorTask { params, steps, random }).map_err(|_| anyhow::anyhow!("an actor thread stopped"))?;
            }
            for (a, (_, out_rx)) in links.iter().enumerate() {
                let out = timed(&mut phases.environment, || out_rx.recv()).map_err(|_| anyhow::anyhow!("actor thread {a} stopped (it panicked?)"))?;
                for t in &out.transitions {
                    replay.push_stream(
                        a,
                        &Transition {
                            obs: &t.obs,
                            action: &t.action,
                            reward: t.reward,
                            next_obs: &t.next_obs,
                            terminated: t.terminated,
                            truncated: t.truncated,
                            first_in_episode: t.first,
                        },
                    );
                    env_steps += 1;
                    if env_steps > spec.learning_starts {
                        let stats = timed(&mut phases.updates, || agent.update(&mut replay, &mut learn_rng));
                        log.update(stats, env_steps)?;
                    }
                }
                train_returns.extend(out.episode_returns.iter().map(|r| (env_steps, *r)));
            }
            if env_steps >= next_eval || env_steps >= spec.steps {
                while next_eval <= env_steps {
                    next_eval += spec.eval_every.max(1);
                }
                timed(&mut phases.evaluation, || log.evaluate(spec, agent.as_ref(), eval_env.as_mut(), env_steps))?;
                progress(env_steps);
            }
        }
        Ok(())
        // Dropping the task senders ends the actor threads.
    })?;
    let result = timed(&mut phases.evaluation, || log.finish(spec, agent.as_ref(), eval_env.as_mut(), train_returns));
    Ok((result, phases))
}
