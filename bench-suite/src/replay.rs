//! Uniform experience replay that can also hand out consecutive state triples.
//!
//! Grad-CAPS needs `(s_{t−1}, s_t, s_{t+1})` from one episode. Each stored
//! transition `t` carries `(s_t, a_t, r_t, s_{t+1}, terminated_t)` plus its
//! episode id and step index; a triple is valid when slot `t−1` still holds
//! step `t−1` of the same episode. So no triple crosses an episode boundary,
//! nor the ring buffer's overwrite point.
use rand::Rng;
use tch::{Device, Tensor};

/// One environment transition, as the environment loop records it.
pub struct Transition<'a> {
    /// `s_t`.
    pub obs: &'a [f64],
    /// `a_t` as applied (in the environment's action units).
    pub action: &'a [f64],
    /// `r_t`.
    pub reward: f64,
    /// `s_{t+1}`.
    pub next_obs: &'a [f64],
    /// Whether `s_{t+1}` is terminal (truncation is not).
    pub terminated: bool,
    /// Whether this is the first transition of its episode.
    pub first_in_episode: bool,
}

/// A sampled batch, as tensors on the learner's device.
pub struct Batch {
    /// `s_{t−1}`, when sampled with previous states.
    pub prev_obs: Option<Tensor>,
    /// `s_t`, `[B, obs]`.
    pub obs: Tensor,
    /// `a_t`, `[B, act]`.
    pub actions: Tensor,
    /// `r_t`, `[B, 1]`.
    pub rewards: Tensor,
    /// `s_{t+1}`, `[B, obs]`.
    pub next_obs: Tensor,
    /// `1` where `s_{t+1}` is terminal, `[B, 1]`.
    pub terminated: Tensor,
}

/// A ring buffer of transitions.
pub struct ReplayBuffer {
    capacity: usize,
    obs_dim: usize,
    act_dim: usize,
    obs: Vec<f32>,
    next_obs: Vec<f32>,
    actions: Vec<f32>,
    rewards: Vec<f32>,
    terminated: Vec<f32>,
    episode: Vec<u64>,
    step: Vec<u64>,
    len: usize,
    head: usize,
    current_episode: u64,
    current_step: u64,
}

impl ReplayBuffer {
    /// An empty buffer for `capacity` transitions.
    pub fn new(capacity: usize, obs_dim: usize, act_dim: usize) -> Self {
        assert!(capacity > 1, "replay capacity must exceed 1");
        Self {
            capacity,
            obs_dim,
            act_dim,
            obs: vec![0.0; capacity * obs_dim],
            next_obs: vec![0.0; capacity * obs_dim],
            actions: vec![0.0; capacity * act_dim],
            rewards: vec![0.0; capacity],
            terminated: vec![0.0; capacity],
            episode: vec![0; capacity],
            step: vec![0; capacity],
            len: 0,
            head: 0,
            current_episode: 0,
            current_step: 0,
        }
    }

    /// Number of stored transitions.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether nothing is stored yet.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Stores one transition, overwriting the oldest when full.
    pub fn push(&mut self, t: &Transition<'_>) {
        if t.first_in_episode {
            self.current_episode += 1;
            self.current_step = 0;
        }
        let i = self.head;
        let (o, a) = (self.obs_dim, self.act_dim);
        copy_f32(&mut self.obs[i * o..(i + 1) * o], t.obs);
        copy_f32(&mut self.next_obs[i * o..(i + 1) * o], t.next_obs);
        copy_f32(&mut self.actions[i * a..(i + 1) * a], t.action);
        self.rewards[i] = t.reward as f32;
        self.terminated[i] = if t.terminated { 1.0 } else { 0.0 };
        self.episode[i] = self.current_episode;
        self.step[i] = self.current_step;
        self.current_step += 1;
        self.head = (self.head + 1) % self.capacity;
        self.len = (self.len + 1).min(self.capacity);
    }

    /// The slot holding step `t−1` of slot `i`'s episode, if it is still stored.
    fn previous_of(&self, i: usize) -> Option<usize> {
        if self.step[i] == 0 || self.len < 2 {
            return None;
        }
        let oldest = if self.len < self.capacity { 0 } else { self.head };
        if i == oldest {
            return None;
        }
        let p = (i + self.capacity - 1) % self.capacity;
        (self.episode[p] == self.episode[i] && self.step[p] + 1 == self.step[i]).then_some(p)
    }

    /// Samples `batch_size` indices uniformly; with `with_prev`, only from
    /// transitions whose previous state is stored (rejection sampling).
    pub fn sample_indices(&self, batch_size: usize, with_prev: bool, rng: &mut impl Rng) -> Vec<(usize, Option<usize>)> {
        assert!(!self.is_empty(), "sampling from an empty replay buffer");
        let mut out = Vec::with_capacity(batch_size);
        let mut tries = 0usize;
        while out.len() < batch_size {
            let i = rng.random_range(0..self.len);
            if !with_prev {
                out.push((i, None));
                continue;
            }
            if let Some(p) = self.previous_of(i) {
                out.push((i, Some(p)));
            }
            tries += 1;
            assert!(tries < 1000 * batch_size + 1000, "no transition with a stored previous state");
        }
        out
    }

    /// Samples a batch as tensors on `device`.
    pub fn sample(&self, batch_size: usize, with_prev: bool, rng: &mut impl Rng, device: Device) -> Batch {
        let idx = self.sample_indices(batch_size, with_prev, rng);
        let (o, a) = (self.obs_dim, self.act_dim);
        let gather = |src: &[f32], width: usize, pick: &dyn Fn(&(usize, Option<usize>)) -> usize| {
            let mut v = Vec::with_capacity(idx.len() * width);
            for k in &idx {
                let i = pick(k);
                v.extend_from_slice(&src[i * width..(i + 1) * width]);
            }
            Tensor::from_slice(&v).reshape([idx.len() as i64, width as i64]).to_device(device)
        };
        let cur = |k: &(usize, Option<usize>)| k.0;
        Batch {
            prev_obs: with_prev.then(|| gather(&self.obs, o, &|k| k.1.unwrap())),
            obs: gather(&self.obs, o, &cur),
            actions: gather(&self.actions, a, &cur),
            rewards: gather(&self.rewards, 1, &cur),
            next_obs: gather(&self.next_obs, o, &cur),
            terminated: gather(&self.terminated, 1, &cur),
        }
    }
}

fn copy_f32(dst: &mut [f32], src: &[f64]) {
    for (d, s) in dst.iter_mut().zip(src) {
        *d = *s as f32;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    /// Fills a buffer with episodes of the given lengths; obs = [episode, step].
    fn filled(capacity: usize, episodes: &[usize]) -> ReplayBuffer {
        let mut rb = ReplayBuffer::new(capacity, 2, 1);
        for (e, &len) in episodes.iter().enumerate() {
            for s in 0..len {
                let obs = [e as f64, s as f64];
                let next = [e as f64, (s + 1) as f64];
                rb.push(&Transition {
                    obs: &obs,
                    action: &[0.0],
                    reward: 0.0,
                    next_obs: &next,
                    terminated: s + 1 == len,
                    first_in_episode: s == 0,
                });
            }
        }
        rb
    }

    fn check_triples(rb: &ReplayBuffer) {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(0);
        let b = rb.sample(512, true, &mut rng, Device::Cpu);
        let prev = Vec::<Vec<f32>>::try_from(b.prev_obs.unwrap()).unwrap();
        let cur = Vec::<Vec<f32>>::try_from(b.obs).unwrap();
        let next = Vec::<Vec<f32>>::try_from(b.next_obs).unwrap();
        for ((p, c), n) in prev.iter().zip(&cur).zip(&next) {
            assert_eq!(p[0], c[0], "s_(t-1) from another episode");
            assert_eq!(c[0], n[0], "s_(t+1) from another episode");
            assert_eq!(p[1] + 1.0, c[1]);
            assert_eq!(c[1] + 1.0, n[1]);
        }
    }

    #[test]
    fn triples_never_cross_episode_boundaries() {
        check_triples(&filled(1000, &[3, 1, 2, 7, 2, 50]));
    }

    #[test]
    fn triples_never_cross_the_overwrite_point() {
        // Capacity 10 with 23 transitions: the buffer wrapped mid-episode.
        check_triples(&filled(10, &[4, 6, 13]));
        check_triples(&filled(7, &[5, 5, 5, 5, 3]));
    }

    #[test]
    fn first_transitions_have_no_triple_but_are_sampled_without_one() {
        let rb = filled(100, &[1, 1, 1, 2]);
        // Only the second step of the last episode has a previous state.
        let mut rng = rand_pcg::Pcg64::seed_from_u64(3);
        let idx = rb.sample_indices(20, true, &mut rng);
        assert!(idx.iter().all(|&(i, p)| i == 4 && p == Some(3)));
        let all: std::collections::BTreeSet<_> = rb.sample_indices(200, false, &mut rng).into_iter().map(|k| k.0).collect();
        assert_eq!(all.len(), 5);
    }
}
