//! CarRacing as the suite's task: [`CarRacing`] behind the [`Env`] trait, on
//! one map, with the frame stack and action repeat that pixel agents take.
//!
//! The paper trains and evaluates "on a single map" and says nothing more;
//! these are choices, each a YAML field (`tasks.car_racing`), none in the
//! paper:
//! - `map_seed`: the seed of the one track every reset uses, in training and in
//!   evaluation (gymnasium's `reset(seed=map_seed)` at every episode). Without
//!   it each reset draws the track of the reset's own seed.
//! - `action_repeat`: each agent action is applied for this many frames, the
//!   rewards summed (DrQ and SAC-AE use 2–8 on pixel tasks); the episode's
//!   1000 frames become `⌈1000 / action_repeat⌉` agent steps.
//! - `frame_stack`: the observation is the last `frame_stack` frames, oldest
//!   first, each 96×96×3 in `[0, 255]` row-major (a reset repeats its first
//!   frame, as gymnasium's `FrameStackObservation` with `padding_type="reset"`).
//!
//! Physics, rewards and frames are the reference's (see [`super::env`] and
//! [`super::render`]); the map is the only randomness, so with a `map_seed`
//! every episode starts the same and differs only by the agent's actions.
use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use super::env::{CarRacing, TIME_LIMIT};
use super::render::{self, STATE_H, STATE_W};
use crate::{BoxSpec, Env, EnvState, ImageShape, Step};

/// Bytes of one frame.
pub const FRAME_LEN: usize = STATE_W * STATE_H * 3;

/// CarRacing's task parameters (none of them in the paper; see the module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CarRacingParams {
    /// The one track's seed; `None` draws the track of each reset's seed.
    pub map_seed: Option<u64>,
    /// Frames each agent action is applied for.
    pub action_repeat: usize,
    /// Frames in an observation.
    pub frame_stack: usize,
}

impl Default for CarRacingParams {
    fn default() -> Self {
        Self { map_seed: Some(0), action_repeat: 2, frame_stack: 3 }
    }
}

impl CarRacingParams {
    /// Whether every field has its default.
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

/// CarRacing with continuous actions `[steer ∈ [−1, 1], gas ∈ [0, 1], brake ∈ [0, 1]]`.
pub struct CarRacingTask {
    params: CarRacingParams,
    env: CarRacing,
    frames: VecDeque<Vec<u8>>,
    steps: usize,
    obs_spec: BoxSpec,
    act_spec: BoxSpec,
}

impl CarRacingTask {
    /// The task with `params` (clamped to at least one frame and one repeat).
    pub fn new(params: CarRacingParams) -> Self {
        let params = CarRacingParams { action_repeat: params.action_repeat.max(1), frame_stack: params.frame_stack.max(1), ..params };
        let obs_spec = BoxSpec::uniform(params.frame_stack * FRAME_LEN, 0.0, 255.0);
        let act_spec = BoxSpec { low: vec![-1.0, 0.0, 0.0], high: vec![1.0, 1.0, 1.0] };
        let env = CarRacing::new(params.map_seed.unwrap_or(0));
        Self { params, env, frames: VecDeque::new(), steps: 0, obs_spec, act_spec }
    }

    /// Agent steps in one episode: the reference's 1000 frames, `action_repeat` per step.
    pub fn agent_steps(params: &CarRacingParams) -> usize {
        TIME_LIMIT.div_ceil(params.action_repeat.max(1))
    }

    fn observation(&self) -> Vec<f64> {
        self.frames.iter().flat_map(|f| f.iter().map(|&v| f64::from(v))).collect()
    }

    fn push_frame(&mut self) {
        if self.frames.len() == self.params.frame_stack {
            self.frames.pop_front();
        }
        self.frames.push_back(render::render(&self.env));
    }
}

impl Env for CarRacingTask {
    fn observation_spec(&self) -> &BoxSpec {
        &self.obs_spec
    }

    fn action_spec(&self) -> &BoxSpec {
        &self.act_spec
    }

    fn reset(&mut self, seed: u64) -> Vec<f64> {
        self.env.reset(self.params.map_seed.unwrap_or(seed));
        self.steps = 0;
        self.frames.clear();
        let first = render::render(&self.env);
        self.frames.extend(std::iter::repeat_n(first, self.params.frame_stack));
        self.observation()
    }

    /// Applies the action `action_repeat` times (as given: the reference
    /// neither clips steering nor brake), summing the rewards, and stops at
    /// the first frame that ends the episode.
    fn step(&mut self, action: &[f64]) -> Step {
        let a = [action[0], action[1], action[2]];
        let (mut reward, mut terminated, mut truncated) = (0.0, false, false);
        for _ in 0..self.params.action_repeat {
            let o = self.env.step(a);
            reward += o.reward;
            (terminated, truncated) = (o.terminated, o.truncated);
            if terminated || truncated {
                break;
            }
        }
        self.steps += 1;
        self.push_frame();
        let info = vec![("tiles_visited", self.env.tiles_visited() as f64)];
        Step { obs: self.observation(), reward, terminated, truncated, info }
    }

    fn time_limit(&self) -> usize {
        Self::agent_steps(&self.params)
    }

    fn control_timestep(&self) -> Option<f64> {
        Some(self.params.action_repeat as f64 / super::env::FPS)
    }

    /// The hull's and the wheels' coordinates as `qpos` (positions, angles, joint
    /// angles, axle phases) and `qvel` (velocities, axle speeds); the time and the
    /// visited tiles as `extra`.
    fn state(&self) -> EnvState {
        let s = self.env.car_state();
        let mut qpos = s.hull[..3].to_vec();
        let mut qvel = s.hull[3..].to_vec();
        for w in &s.wheels {
            qpos.extend([w[0], w[1], w[2], w[6], w[8]]);
            qvel.extend([w[3], w[4], w[5], w[7]]);
        }
        let extra = [("time".to_string(), self.env.time()), ("tiles_visited".to_string(), self.env.tiles_visited() as f64)].into();
        EnvState { qpos, qvel, act: vec![], extra }
    }

    fn image_shape(&self) -> Option<ImageShape> {
        Some(ImageShape { frames: self.params.frame_stack, height: STATE_H, width: STATE_W, channels: 3 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_observation_stacks_frames_oldest_first_and_a_reset_repeats_its_first() {
        let mut task = CarRacingTask::new(CarRacingParams { frame_stack: 3, action_repeat: 2, map_seed: Some(4) });
        let obs = task.reset(99);
        assert_eq!(obs.len(), 3 * FRAME_LEN);
        assert!(obs[..FRAME_LEN] == obs[FRAME_LEN..2 * FRAME_LEN] && obs[..FRAME_LEN] == obs[2 * FRAME_LEN..]);
        let next = task.step(&[0.0, 1.0, 0.0]).obs;
        assert_eq!(next[..2 * FRAME_LEN], obs[FRAME_LEN..]);
        assert_ne!(next[2 * FRAME_LEN..], obs[2 * FRAME_LEN..]);
        assert!(next.iter().all(|v| (0.0..=255.0).contains(v) && v.fract() == 0.0));
    }

    #[test]
    fn one_map_for_every_reset_and_action_repeat_sums_the_frames_rewards() {
        let params = CarRacingParams { frame_stack: 1, action_repeat: 4, map_seed: Some(2) };
        let mut task = CarRacingTask::new(params.clone());
        assert_eq!(task.reset(1), task.reset(7));
        let mut frames = CarRacing::new(2);
        let summed: f64 = (0..4).map(|_| frames.step([0.1, 0.5, 0.0]).reward).sum();
        assert_eq!(task.step(&[0.1, 0.5, 0.0]).reward, summed);
        assert_eq!(task.time_limit(), 250);
        let mut random_maps = CarRacingTask::new(CarRacingParams { map_seed: None, ..params });
        assert_ne!(random_maps.reset(1), random_maps.reset(7));
    }

    #[test]
    fn the_episode_ends_at_the_frame_that_ends_it() {
        // Seed 0's car leaves the playfield at frame 285 under gas 0.4 (env.rs's test):
        // with 3 frames per action, in agent step 95, whose reward sums frames 283–285.
        let gas = [0.0, 0.4f32 as f64, 0.0];
        let mut frames = CarRacing::new(0);
        let rewards: Vec<f64> = (0..285).map(|_| frames.step(gas).reward).collect();
        let mut task = CarRacingTask::new(CarRacingParams { frame_stack: 1, action_repeat: 3, map_seed: Some(0) });
        task.reset(0);
        let steps: Vec<Step> = (0..95).map(|_| task.step(&gas)).collect();
        assert!(steps[..94].iter().all(|s| !s.terminated) && steps[94].terminated);
        assert_eq!(steps[94].reward, rewards[282..].iter().sum::<f64>());
    }
}
