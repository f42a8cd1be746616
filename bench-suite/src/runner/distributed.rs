//! The distributed environment loop (D4PG): actor threads that step their
//! own environments with copies of the policy, and the learner that takes
//! their transitions in actor order.
use std::sync::mpsc;

use rand::RngCore;

use super::resume::{self, Acting, ActorState, EpisodeSoFar, Restored, RunCheckpoint as Checkpoint, Schedule};
use super::{EvalLog, STREAM_ACTOR_ENV, STREAM_ACTOR_EXPLORE, STREAM_LEARN, Trained, timed, uniform_action};
use crate::agents::{ActorCopy, ActorParams, Agent, DistributedActing};
use crate::config::RunSpec;
use crate::nn::run_rng;
use crate::replay::{ReplayBuffer, Transition};
use crate::results::PhaseSeconds;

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
    /// Return the thread's state after the round (for a checkpoint).
    snapshot: bool,
}

/// What an actor thread returns after a round.
struct ActorOutput {
    transitions: Vec<OwnedTransition>,
    episode_returns: Vec<f64>,
    state: Option<ActorState>,
}

/// One actor thread: its own environment (built here, so environments need
/// not be `Send`), noise and RNG streams, acting with the latest parameters;
/// from `resumed`, a checkpoint's state, where there is one.
fn actor_loop(spec: &RunSpec, actor: usize, resumed: Option<ActorState>, tasks: mpsc::Receiver<ActorTask>, out: mpsc::Sender<ActorOutput>) {
    crate::nn::use_one_compute_thread();
    // The learner built this task already, so it exists.
    let Ok(mut env) = envs::make(spec.task, &spec.task_params) else { return };
    let act_spec = env.action_spec().clone();
    let (mut me, mut obs) = match resumed {
        // The learner checked the episode on resuming (`resume::restore`); replayed here, it arrives there again.
        Some(state) => match state.episode.replay(env.as_mut()) {
            Ok(obs) => (state, obs),
            Err(_) => return,
        },
        None => {
            let mut env_rng = run_rng(spec.seed, STREAM_ACTOR_ENV + 2 * actor as u64);
            let seed = env_rng.next_u64();
            let obs = env.reset(seed);
            let explore_rng = run_rng(spec.seed, STREAM_ACTOR_EXPLORE + 2 * actor as u64);
            (ActorState { env_rng, explore_rng, episode: EpisodeSoFar::start(seed, &obs), episode_return: 0.0, noise: Vec::new() }, obs)
        }
    };
    let mut policy: Option<ActorCopy> = None;
    while let Ok(task) = tasks.recv() {
        let p = match &mut policy {
            Some(p) => {
                p.load(&task.params);
                p
            }
            None => {
                let p = policy.insert(ActorCopy::new(&task.params));
                if me.noise.len() == p.noise_state().len() {
                    p.noise_state().copy_from_slice(&me.noise);
                }
                p
            }
        };
        let mut transitions = Vec::with_capacity(task.steps as usize);
        let mut episode_returns = Vec::new();
        for _ in 0..task.steps {
            let action = if task.random { uniform_action(&act_spec, &mut me.explore_rng) } else { act_spec.clip(&p.explore(&obs, &mut me.explore_rng)) };
            let s = env.step(&action);
            me.episode_return += s.reward;
            let done = s.terminated || s.truncated;
            transitions.push(OwnedTransition {
                obs: obs.clone(),
                action: action.clone(),
                reward: s.reward,
                next_obs: s.obs.clone(),
                terminated: s.terminated,
                truncated: s.truncated,
                first: me.episode.first(),
            });
            if done {
                episode_returns.push(me.episode_return);
                me.episode_return = 0.0;
                let seed = me.env_rng.next_u64();
                obs = env.reset(seed);
                me.episode = EpisodeSoFar::start(seed, &obs);
                p.episode_start();
            } else {
                obs = s.obs;
                me.episode.actions.push(action);
            }
        }
        let state = task.snapshot.then(|| {
            me.episode.obs.clone_from(&obs);
            me.noise = p.noise_state().to_vec();
            me.clone()
        });
        if out.send(ActorOutput { transitions, episode_returns, state }).is_err() {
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
    progress: super::Progress<'_>,
    mut schedule: Schedule<'_>,
    restored: Option<Restored>,
) -> anyhow::Result<Trained> {
    let mut eval_env = envs::make(spec.task, &spec.task_params)?;
    let mut learn_rng = run_rng(spec.seed, STREAM_LEARN);
    let mut train_returns = Vec::new();
    let mut log = EvalLog::new();
    let mut phases = PhaseSeconds::default();
    let mut env_steps = 0u64;
    let mut next_eval = spec.eval_every.max(1);
    let mut resumed: Vec<Option<ActorState>> = vec![None; d.actors];
    if let Some(r) = restored {
        let Acting::Threads { actors, next_eval: saved_next_eval } = r.acting else { unreachable!("resume::restore checks the acting side against the run") };
        (env_steps, next_eval, learn_rng, log, train_returns, phases) = (r.steps_done, saved_next_eval, r.learn_rng, r.log, r.train_returns, r.phases);
        resumed = actors.into_iter().map(Some).collect();
        progress(env_steps, &phases);
    }
    std::thread::scope(|scope| -> anyhow::Result<()> {
        let mut links = Vec::new();
        for (a, state) in resumed.into_iter().enumerate() {
            let (task_tx, task_rx) = mpsc::channel::<ActorTask>();
            let (out_tx, out_rx) = mpsc::channel::<ActorOutput>();
            scope.spawn(move || actor_loop(spec, a, state, task_rx, out_tx));
            links.push((task_tx, out_rx));
        }
        while env_steps < spec.steps {
            let remaining = spec.steps - env_steps;
            let per_actor = d.sync_period.min(remaining.div_ceil(d.actors as u64));
            let random = env_steps < spec.learning_starts;
            // Whether a checkpoint is due after this round is decided before
            // it, so that the threads report their state at its end.
            let round_end = (env_steps + remaining.min(per_actor * d.actors as u64)).min(spec.steps);
            let checkpoint = schedule.due(env_steps, round_end, spec.steps);
            let mut assigned = 0;
            for (task_tx, _) in &links {
                let steps = per_actor.min(remaining - assigned);
                assigned += steps;
                let params = agent.actor_params().ok_or_else(|| anyhow::anyhow!("this algorithm cannot act from actor threads"))?;
                task_tx.send(ActorTask { params, steps, random, snapshot: checkpoint.is_some() }).map_err(|_| anyhow::anyhow!("an actor thread stopped"))?;
            }
            let mut states = Vec::new();
            for (a, (_, out_rx)) in links.iter().enumerate() {
                let out = timed(&mut phases.environment, || out_rx.recv()).map_err(|_| anyhow::anyhow!("actor thread {a} stopped (it panicked?)"))?;
                for t in &out.transitions {
                    // Insertion counts in the environment phase too, as in the one loop.
                    let before = phases.replay_insertion;
                    timed(&mut phases.replay_insertion, || {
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
                        )
                    });
                    phases.environment += phases.replay_insertion - before;
                    env_steps += 1;
                    if env_steps > spec.learning_starts {
                        let stats = timed(&mut phases.updates, || agent.update(&mut replay, &mut learn_rng));
                        log.update(stats, env_steps)?;
                    }
                }
                train_returns.extend(out.episode_returns.iter().map(|r| (env_steps, *r)));
                states.extend(out.state);
            }
            if env_steps >= next_eval || env_steps >= spec.steps {
                while next_eval <= env_steps {
                    next_eval += spec.eval_every.max(1);
                }
                timed(&mut phases.evaluation, || log.evaluate(spec, agent.as_ref(), eval_env.as_mut(), env_steps))?;
                progress(env_steps, &phases);
            }
            if let Some(stop) = checkpoint.filter(|_| states.len() == d.actors) {
                let wall_seconds = schedule.wall_seconds();
                schedule.take(env_steps, stop, || {
                    Ok(Checkpoint {
                        format: crate::checkpoint::CHECKPOINT_FORMAT,
                        spec: spec.clone(),
                        suite_commit: resume::commit(),
                        steps_done: env_steps,
                        agent: resume::agent_state(agent.as_mut())?,
                        replay: replay.snapshot(),
                        learn_rng: learn_rng.clone(),
                        log: log.state(),
                        train_returns: train_returns.clone(),
                        acting: Acting::Threads { actors: std::mem::take(&mut states), next_eval },
                        phases,
                        wall_seconds,
                    })
                })?;
            }
        }
        Ok(())
        // Dropping the task senders ends the actor threads.
    })?;
    let result = timed(&mut phases.evaluation, || log.finish(spec, agent.as_ref(), eval_env.as_mut(), train_returns));
    Ok(Trained { result, phases, wall_seconds: schedule.wall_seconds() })
}
