//! The environment loop: trains one run and evaluates it. The only module
//! that steps environments during training.
//!
//! Randomness comes from three independent streams of the run's seed
//! (training-episode resets, exploration, learner), never from libtorch's
//! global generator, so a run is a pure function of its [`RunSpec`].
use std::collections::BTreeMap;
use std::time::Instant;

use rand::{Rng, RngCore};

use crate::agents::{ActorForces, Agent, AlgorithmConfig, D4pg, Ddpg, PixelSac, Sac, Td3, UpdateStats};
use crate::config::RunSpec;
use crate::metrics;
use crate::nn::{RunRng, run_rng};
use crate::replay::{ReplayBuffer, Transition};
use crate::results::{EpisodeTrace, EvalPoint, LearnerPoint, PhaseSeconds, RESULT_FORMAT, RunResult};
use envs::Env;

mod distributed;
mod resume;

use resume::{Acting, ActorState, EpisodeSoFar, RunCheckpoint as Checkpoint, Schedule};
pub use resume::{Checkpointing, Every, Interrupted, RunCheckpoint, continue_from, continues, find_continuations, load as load_checkpoint};

// The streams of a run's generator ([`run_rng`]), one per consumer.
const STREAM_ENV: u64 = 1;
const STREAM_EXPLORE: u64 = 2;
const STREAM_LEARN: u64 = 3;
const STREAM_INIT: u64 = 4;
/// D4PG's actor thread `k` resets its episodes from stream `STREAM_ACTOR_ENV + 2k`
/// and explores from `STREAM_ACTOR_EXPLORE + 2k` (at most `config::MAX_ACTORS` threads).
const STREAM_ACTOR_ENV: u64 = 100;
const STREAM_ACTOR_EXPLORE: u64 = 101;

/// The stream ids a run may use with `actors` actor threads (the test holds them distinct).
#[cfg(test)]
fn streams(actors: usize) -> Vec<u64> {
    let per_actor = (0..actors as u64).flat_map(|k| [STREAM_ACTOR_ENV + 2 * k, STREAM_ACTOR_EXPLORE + 2 * k]);
    [STREAM_ENV, STREAM_EXPLORE, STREAM_LEARN, STREAM_INIT].into_iter().chain(per_actor).collect()
}

/// The seed of evaluation episode `j` of a run with seed `seed`. The same for
/// every evaluation of the run and for every variant with that seed, so
/// variants are compared on the same episodes.
pub fn eval_seed(seed: u64, j: usize) -> u64 {
    1_000_000 + seed * 1_000 + j as u64
}

/// The seed of episode `j` of the best checkpoint's re-evaluation: seeds no
/// evaluation during training used, so its score is not selected on them.
pub fn fresh_eval_seed(seed: u64, j: usize) -> u64 {
    1_000_000_000 + seed * 1_000 + j as u64
}

/// Builds the agent a spec names.
pub fn make_agent(spec: &RunSpec, env: &dyn Env) -> anyhow::Result<Box<dyn Agent>> {
    let mut rng = run_rng(spec.seed, STREAM_INIT);
    let a = env.action_spec();
    let (reg, obs, dev) = (spec.regulariser.clone(), env.observation_spec().dim(), spec.device.tch());
    if let Some(shape) = env.image_shape() {
        return match &spec.algorithm {
            AlgorithmConfig::Sac(c) => Ok(Box::new(PixelSac::new(c.clone(), reg, shape, &a.low, &a.high, dev, &mut rng)?)),
            other => anyhow::bail!("{} has no pixel encoder; {} observes pixels", other.kind().name(), spec.task),
        };
    }
    Ok(match &spec.algorithm {
        AlgorithmConfig::Sac(c) => Box::new(Sac::new(c.clone(), reg, obs, &a.low, &a.high, dev, &mut rng)?),
        AlgorithmConfig::Td3(c) => Box::new(Td3::new(c.clone(), reg, obs, &a.low, &a.high, dev, &mut rng)?),
        AlgorithmConfig::Ddpg(c) => Box::new(Ddpg::new(c.clone(), reg, obs, &a.low, &a.high, dev, &mut rng)?),
        AlgorithmConfig::D4pg(c) => Box::new(D4pg::new(c.clone(), reg, obs, &a.low, &a.high, dev, &mut rng)?),
    })
}

/// Runs `episodes` deterministic episodes; returns the evaluation point
/// and the traces of the first `record` episodes.
pub fn evaluate(agent: &dyn Agent, env: &mut dyn Env, seed: u64, episodes: usize, record: usize, step: u64) -> (EvalPoint, Vec<EpisodeTrace>) {
    evaluate_on(agent, env, &|j| eval_seed(seed, j), episodes, record, step)
}

/// [`evaluate`] on the episodes `seed_of(0..episodes)`.
fn evaluate_on(
    agent: &dyn Agent,
    env: &mut dyn Env,
    seed_of: &dyn Fn(usize) -> u64,
    episodes: usize,
    record: usize,
    step: u64,
) -> (EvalPoint, Vec<EpisodeTrace>) {
    let mut returns = Vec::with_capacity(episodes);
    let mut all_actions = Vec::with_capacity(episodes);
    let mut traces = Vec::new();
    for j in 0..episodes {
        let ep_seed = seed_of(j);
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
        smoothness: metrics::smoothness(&all_actions),
        returns,
    };
    (point, traces)
}

/// The evaluations of a run so far, the best of them (the run's score), and
/// the policy that scored it.
struct EvalLog {
    curve: Vec<EvalPoint>,
    best: Option<(EvalPoint, Vec<EpisodeTrace>)>,
    best_policy: Option<tch::Tensor>,
    learner: Vec<LearnerPoint>,
    since_last: UpdateSums,
}

impl EvalLog {
    fn new() -> Self {
        Self { curve: Vec::new(), best: None, best_policy: None, learner: Vec::new(), since_last: UpdateSums::default() }
    }

    /// Takes one update's statistics; a non-finite loss ends the run with
    /// the quantity that went non-finite, and where.
    fn update(&mut self, stats: UpdateStats, step: u64) -> anyhow::Result<()> {
        for (name, v) in [("critic loss", stats.critic_loss), ("actor loss", stats.actor_loss), ("regulariser term", stats.regulariser_loss)] {
            anyhow::ensure!(v.is_finite(), "diverged: the {name} is {v} at step {step}");
        }
        self.since_last.add(&stats);
        Ok(())
    }

    /// Evaluates `agent` after `step` training steps and keeps the best;
    /// an evaluation whose return or fluctuation is not finite ends the run.
    fn evaluate(&mut self, spec: &RunSpec, agent: &dyn Agent, env: &mut dyn Env, step: u64) -> anyhow::Result<()> {
        let (point, traces) = evaluate(agent, env, spec.seed, spec.eval_episodes, spec.record_episodes, step);
        anyhow::ensure!(
            point.return_mean.is_finite() && point.fluctuation.is_finite(),
            "diverged: the evaluation at step {step} has return {} and fluctuation {}",
            point.return_mean,
            point.fluctuation
        );
        if let Some(p) = std::mem::take(&mut self.since_last).point(step) {
            self.learner.push(p);
        }
        if self.best.as_ref().is_none_or(|(b, _)| point.return_mean > b.return_mean) {
            self.best = Some((point.clone(), traces));
            self.best_policy = Some(agent.policy_parameters().copy());
        }
        self.curve.push(point);
        Ok(())
    }

    /// The run's result; a run of zero steps is scored on its initial policy.
    /// The best checkpoint is put back into the agent and evaluated again on
    /// fresh episodes ([`fresh_eval_seed`]), the unselected estimate of its score.
    fn finish(mut self, spec: &RunSpec, agent: &dyn Agent, env: &mut dyn Env, train_returns: Vec<(u64, f64)>) -> RunResult {
        if self.best.is_none() {
            self.best = Some(evaluate(agent, env, spec.seed, spec.eval_episodes, spec.record_episodes, 0));
        }
        let (best, trajectories) = self.best.expect("set above");
        if let Some(p) = &self.best_policy {
            tch::no_grad(|| agent.policy_parameters().shallow_clone().copy_(p));
        }
        let (fresh, _) = evaluate_on(agent, env, &|j| fresh_eval_seed(spec.seed, j), spec.eval_episodes, 0, best.step);
        RunResult {
            format: RESULT_FORMAT,
            spec: spec.clone(),
            curve: self.curve,
            best,
            best_on_fresh_seeds: Some(fresh),
            trajectories,
            train_returns,
            learner: self.learner,
        }
    }
}

/// Trains the run, calling `progress(steps_done)` now and then.
pub fn train(spec: &RunSpec, progress: &dyn Fn(u64)) -> anyhow::Result<RunResult> {
    train_timed(spec, progress).map(|(result, _)| result)
}

/// What a run tells its caller after each evaluation: the steps done and
/// the seconds per phase so far.
pub type Progress<'a> = &'a dyn Fn(u64, &PhaseSeconds);

/// Adds the seconds `f` takes to `slot`.
fn timed<T>(slot: &mut f64, f: impl FnOnce() -> T) -> T {
    let start = Instant::now();
    let out = f();
    *slot += start.elapsed().as_secs_f64();
    out
}

/// [`train`], and where its wall time went (for the timing sidecar; the
/// result does not depend on it).
pub fn train_timed(spec: &RunSpec, progress: &dyn Fn(u64)) -> anyhow::Result<(RunResult, PhaseSeconds)> {
    train_checkpointed(spec, &|step, _| progress(step), None).map(|t| (t.result, t.phases))
}

/// A trained run and where its wall time went, over every process that trained it.
pub struct Trained {
    /// The result.
    pub result: RunResult,
    /// Seconds per phase.
    pub phases: PhaseSeconds,
    /// Wall seconds in all.
    pub wall_seconds: f64,
}

/// [`train_timed`], writing checkpoints as `checkpoints` says and resuming
/// from the run's checkpoint where it has one; a stop request ends it with
/// [`Interrupted`] after a checkpoint. The result is the same file whether
/// the run was stopped and resumed or not (`tests/checkpoints.rs`).
pub fn train_checkpointed(spec: &RunSpec, progress: Progress<'_>, checkpoints: Option<&Checkpointing<'_>>) -> anyhow::Result<Trained> {
    crate::nn::use_one_compute_thread();
    let mut env = envs::make(spec.task, &spec.task_params)?;
    let mut eval_env = envs::make(spec.task, &spec.task_params)?;
    let (mut agent, mut replay) = learner(spec, env.as_ref())?;
    let mut schedule = Schedule::new(checkpoints, resume::supported(agent.as_mut()));
    let threads = agent.distributed_acting().map_or(0, |d| d.actors);
    let restored = match schedule.resume(spec).map(|ck| resume::restore(ck, agent.as_mut(), &mut replay, env.as_mut(), threads)) {
        Some(Ok(r)) => Some(r),
        Some(Err(e)) => {
            // Part of the checkpoint may be in the agent already: it starts from its first state again.
            schedule.refuse(spec, &e);
            (agent, replay) = learner(spec, env.as_ref())?;
            None
        }
        None => None,
    };
    if let Some(d) = agent.distributed_acting() {
        return distributed::train(spec, agent, replay, d, progress, schedule, restored);
    }

    let act_spec = env.action_spec().clone();
    let mut learn_rng = run_rng(spec.seed, STREAM_LEARN);
    let mut actor = ActorState {
        env_rng: run_rng(spec.seed, STREAM_ENV),
        explore_rng: run_rng(spec.seed, STREAM_EXPLORE),
        episode: EpisodeSoFar::default(),
        episode_return: 0.0,
        noise: Vec::new(),
    };
    let mut train_returns = Vec::new();
    let mut log = EvalLog::new();
    let mut phases = PhaseSeconds::default();
    let mut start = 0;
    let mut obs = match restored {
        Some(r) => {
            let Acting::Single(a) = r.acting else { unreachable!("resume::restore checks the acting side against the run") };
            (start, learn_rng, actor, log, train_returns, phases) = (r.steps_done, r.learn_rng, a, r.log, r.train_returns, r.phases);
            progress(start, &phases);
            r.obs
        }
        None => {
            let seed = actor.env_rng.next_u64();
            let obs = env.reset(seed);
            actor.episode = EpisodeSoFar::start(seed, &obs);
            obs
        }
    };

    for step in start..spec.steps {
        let action = if step < spec.learning_starts {
            uniform_action(&act_spec, &mut actor.explore_rng)
        } else {
            timed(&mut phases.acting, || act_spec.clip(&agent.explore(&obs, &mut actor.explore_rng)))
        };
        let env_start = Instant::now();
        let s = env.step(&action);
        let insert_start = Instant::now();
        replay.push(&Transition {
            obs: &obs,
            action: &action,
            reward: s.reward,
            next_obs: &s.obs,
            terminated: s.terminated,
            truncated: s.truncated,
            first_in_episode: actor.episode.first(),
        });
        phases.replay_insertion += insert_start.elapsed().as_secs_f64();
        actor.episode_return += s.reward;
        if s.terminated || s.truncated {
            train_returns.push((step + 1, actor.episode_return));
            actor.episode_return = 0.0;
            let seed = actor.env_rng.next_u64();
            obs = env.reset(seed);
            actor.episode = EpisodeSoFar::start(seed, &obs);
            agent.episode_start();
        } else {
            obs = s.obs;
            actor.episode.actions.push(action);
        }
        phases.environment += env_start.elapsed().as_secs_f64();
        if step >= spec.learning_starts {
            let stats = timed(&mut phases.updates, || agent.update(&mut replay, &mut learn_rng));
            log.update(stats, step + 1)?;
        }
        if (step + 1) % spec.eval_every.max(1) == 0 || step + 1 == spec.steps {
            timed(&mut phases.evaluation, || log.evaluate(spec, agent.as_ref(), eval_env.as_mut(), step + 1))?;
            progress(step + 1, &phases);
        }
        let due = schedule.due(step, step + 1, spec.steps);
        let end = step + 1 == spec.steps && schedule.keeps_end();
        if due.is_some() || end {
            let wall_seconds = schedule.wall_seconds();
            let build = || {
                actor.episode.obs.clone_from(&obs);
                Ok(Checkpoint {
                    format: crate::checkpoint::CHECKPOINT_FORMAT,
                    spec: spec.clone(),
                    suite_commit: resume::commit(),
                    steps_done: step + 1,
                    agent: resume::agent_state(agent.as_mut())?,
                    replay: replay.snapshot(),
                    learn_rng: learn_rng.clone(),
                    log: log.state(),
                    train_returns: train_returns.clone(),
                    acting: Acting::Single(actor.clone()),
                    phases,
                    wall_seconds,
                })
            };
            match due {
                Some(stop) => schedule.take(step + 1, stop, build)?,
                None => schedule.keep_end(build)?,
            }
        }
    }
    let result = timed(&mut phases.evaluation, || log.finish(spec, agent.as_ref(), eval_env.as_mut(), train_returns));
    Ok(Trained { result, phases, wall_seconds: schedule.wall_seconds() })
}

/// The agent a spec names, in its first state, and its empty replay buffer.
fn learner(spec: &RunSpec, env: &dyn Env) -> anyhow::Result<(Box<dyn Agent>, ReplayBuffer)> {
    let agent = make_agent(spec, env)?;
    let (capacity, obs_dim, act_dim) = (spec.buffer_size.max(2), env.observation_spec().dim(), env.action_spec().dim());
    let mut replay =
        if env.image_shape().is_some() { ReplayBuffer::for_pixels(capacity, obs_dim, act_dim) } else { ReplayBuffer::new(capacity, obs_dim, act_dim) };
    agent.configure_replay(&mut replay);
    Ok((agent, replay))
}

/// Sums of [`UpdateStats`] over a stretch of updates.
#[derive(Debug, Default, Clone, serde::Serialize, serde::Deserialize)]
struct UpdateSums {
    updates: u64,
    critic_loss: f64,
    actor_loss: f64,
    regulariser_loss: f64,
    temperature: Option<f64>,
    entropy: Option<f64>,
    q_policy: Option<f64>,
    /// Updates with an actor step, and the sums of their forces.
    actor_steps: u64,
    forces: ActorForces,
}

impl UpdateSums {
    fn add(&mut self, s: &UpdateStats) {
        fn add_some(sum: &mut Option<f64>, v: Option<f64>) {
            if let Some(v) = v {
                *sum = Some(sum.unwrap_or(0.0) + v);
            }
        }
        self.updates += 1;
        self.critic_loss += s.critic_loss;
        self.actor_loss += s.actor_loss;
        self.regulariser_loss += s.regulariser_loss;
        add_some(&mut self.temperature, s.temperature);
        add_some(&mut self.entropy, s.entropy);
        add_some(&mut self.q_policy, s.q_policy);
        if let Some(f) = &s.forces {
            self.actor_steps += 1;
            self.forces.objective_grad_norm += f.objective_grad_norm;
            self.forces.regulariser_grad_norm += f.regulariser_grad_norm;
            self.forces.critic_pull += f.critic_pull;
            self.forces.pre_tanh_abs += f.pre_tanh_abs;
            self.forces.pre_tanh_saturated += f.pre_tanh_saturated;
        }
    }

    /// The means, as the point ending at `step`; none without updates.
    fn point(self, step: u64) -> Option<LearnerPoint> {
        let n = self.updates as f64;
        (self.updates > 0).then(|| LearnerPoint {
            step,
            updates: self.updates,
            critic_loss: self.critic_loss / n,
            actor_loss: self.actor_loss / n,
            regulariser_loss: self.regulariser_loss / n,
            temperature: self.temperature.map(|v| v / n),
            entropy: self.entropy.map(|v| v / n),
            q_policy: self.q_policy.map(|v| v / n),
            objective_grad_norm: (self.actor_steps > 0).then(|| self.forces.objective_grad_norm / self.actor_steps as f64),
            regulariser_grad_norm: (self.actor_steps > 0).then(|| self.forces.regulariser_grad_norm / self.actor_steps as f64),
            critic_pull: (self.actor_steps > 0).then(|| self.forces.critic_pull / self.actor_steps as f64),
            pre_tanh_abs: (self.actor_steps > 0).then(|| self.forces.pre_tanh_abs / self.actor_steps as f64),
            pre_tanh_saturated: (self.actor_steps > 0).then(|| self.forces.pre_tanh_saturated / self.actor_steps as f64),
        })
    }
}

fn uniform_action(spec: &envs::BoxSpec, rng: &mut RunRng) -> Vec<f64> {
    spec.low.iter().zip(&spec.high).map(|(l, h)| rng.random_range(*l..=*h)).collect()
}

/// The return of the all-zero action over the evaluation episodes of `spec`
/// (the reference that learning tests must beat).
pub fn zero_action_return(spec: &RunSpec) -> anyhow::Result<f64> {
    let mut env = envs::make(spec.task, &spec.task_params)?;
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
    Ok(metrics::mean(&returns))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{MAX_ACTORS, MAX_EVAL_EPISODES, MAX_SEED};

    #[test]
    fn no_two_consumers_share_a_stream() {
        let s = streams(MAX_ACTORS);
        let distinct: std::collections::BTreeSet<u64> = s.iter().copied().collect();
        assert_eq!(distinct.len(), s.len(), "{s:?}");
    }

    #[test]
    fn no_two_runs_or_episodes_share_an_evaluation_seed() {
        let last = MAX_EVAL_EPISODES - 1;
        // Within the bounds the config allows: episodes of one seed stay below the next seed's,
        // and every evaluation seed below every fresh re-evaluation seed.
        for seed in [0, 1, 9, 999, MAX_SEED - 1] {
            assert!(eval_seed(seed, last) < eval_seed(seed + 1, 0));
            assert!(fresh_eval_seed(seed, last) < fresh_eval_seed(seed + 1, 0));
        }
        assert!(eval_seed(MAX_SEED, last) < fresh_eval_seed(0, 0));
        // A grid's worth, all of them.
        let mut seen = std::collections::HashSet::new();
        for seed in 0..10 {
            for j in 0..MAX_EVAL_EPISODES {
                assert!(seen.insert(eval_seed(seed, j)) && seen.insert(fresh_eval_seed(seed, j)), "seed {seed}, episode {j}");
            }
        }
    }
}
