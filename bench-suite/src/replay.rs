//! Uniform experience replay that can also hand out consecutive state triples.
//!
//! Grad-CAPS needs `(s_{t−1}, s_t, s_{t+1})` from one episode. Each stored
//! transition `t` carries `(s_t, a_t, r_t, s_{t+1}, terminated_t)` plus its
//! episode id, step index and links to the slots of steps `t−1` and `t+1`;
//! a triple (or an n-step window) is valid only while the linked slots still
//! hold those steps of the same episode. So none crosses an episode boundary,
//! nor the ring buffer's overwrite point — also when several actors'
//! episodes are interleaved in the buffer (each actor pushes on its own
//! stream).
use rand::Rng;
use serde::{Deserialize, Serialize};
use tch::{Device, Tensor};

use crate::checkpoint::{Bytes, CheckpointError, F32s, F64s, U64s};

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
    /// Whether a time limit ended the episode at `s_{t+1}`.
    pub truncated: bool,
    /// Whether this is the first transition of its episode.
    pub first_in_episode: bool,
}

/// A sampled batch, as tensors on the learner's device.
pub struct Batch {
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

/// The stored observations of every slot, one row of `obs_dim` values each.
enum ObsRows {
    /// As f32 (state observations).
    F32(Vec<f32>),
    /// As bytes: pixel observations, whose values are the integers 0–255.
    U8(Vec<u8>),
}

impl ObsRows {
    fn new(capacity: usize, width: usize, bytes: bool) -> Self {
        if bytes { ObsRows::U8(vec![0; capacity * width]) } else { ObsRows::F32(vec![0.0; capacity * width]) }
    }

    fn write(&mut self, i: usize, width: usize, values: &[f64]) {
        match self {
            ObsRows::F32(v) => copy_f32(&mut v[i * width..(i + 1) * width], values),
            ObsRows::U8(v) => {
                for (dst, &x) in v[i * width..(i + 1) * width].iter_mut().zip(values) {
                    *dst = x as u8;
                }
            }
        }
    }

    /// Rows `idx`, `[B, width]` f32 on `device`.
    fn gather(&self, width: usize, idx: &[(usize, Option<usize>)], device: Device) -> Tensor {
        let mut v = Vec::with_capacity(idx.len() * width);
        for &(i, _) in idx {
            match self {
                ObsRows::F32(src) => v.extend_from_slice(&src[i * width..(i + 1) * width]),
                ObsRows::U8(src) => v.extend(src[i * width..(i + 1) * width].iter().map(|&b| f32::from(b))),
            }
        }
        crate::nn::rows_tensor(&v, idx.len(), width, device)
    }
}

/// The filled slots of a [`ReplayBuffer`] and its bookkeeping, for a
/// checkpoint: restored into a buffer of the same shape, it samples and
/// overwrites exactly as the buffer it was taken from.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ReplaySnapshot {
    capacity: usize,
    obs_dim: usize,
    act_dim: usize,
    len: usize,
    head: usize,
    episodes_started: u64,
    streams: Vec<(u64, u64, Option<usize>)>,
    obs: RowsSnapshot,
    /// `s_{t+1}` of the slots whose successor slot does not hold it (an
    /// episode's last step, a successor overwritten); the others are that
    /// successor's `s_t` and are not stored twice (`1` in `next_is_successor`).
    next_obs: RowsSnapshot,
    next_is_successor: Bytes,
    actions: F32s,
    rewards: F32s,
    terminated: F32s,
    ended: Bytes,
    episode: U64s,
    step: U64s,
    /// `u64::MAX` for none.
    prev_slot: U64s,
    next_slot: U64s,
    /// The sum tree's leaves of the filled slots and the largest priority
    /// seen (the inner sums are rebuilt: each is its two children's sum).
    priorities: Option<(F64s, f64)>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
enum RowsSnapshot {
    F32(F32s),
    U8(Bytes),
}

impl ReplaySnapshot {
    /// Bytes its arrays take.
    pub fn bytes(&self) -> usize {
        let rows = |r: &RowsSnapshot| match r {
            RowsSnapshot::F32(v) => 4 * v.0.len(),
            RowsSnapshot::U8(v) => v.0.len(),
        };
        rows(&self.obs)
            + rows(&self.next_obs)
            + 4 * (self.actions.0.len() + self.rewards.0.len() + self.terminated.0.len())
            + self.ended.0.len()
            + 32 * self.len
            + self.priorities.as_ref().map_or(0, |(p, _)| 8 * p.0.len())
    }
}

/// A ring buffer of transitions.
pub struct ReplayBuffer {
    capacity: usize,
    obs_dim: usize,
    act_dim: usize,
    obs: ObsRows,
    next_obs: ObsRows,
    actions: Vec<f32>,
    rewards: Vec<f32>,
    terminated: Vec<f32>,
    ended: Vec<bool>,
    episode: Vec<u64>,
    step: Vec<u64>,
    prev_slot: Vec<Option<usize>>,
    next_slot: Vec<Option<usize>>,
    len: usize,
    head: usize,
    episodes_started: u64,
    /// Per stream: (episode id, next step index, last slot written).
    streams: Vec<(u64, u64, Option<usize>)>,
    priorities: Option<PrioritySampler>,
}

impl ReplayBuffer {
    /// An empty buffer for `capacity` transitions.
    pub fn new(capacity: usize, obs_dim: usize, act_dim: usize) -> Self {
        Self::with_storage(capacity, obs_dim, act_dim, false)
    }

    /// An empty buffer for `capacity` transitions whose observations are pixels
    /// (integers 0–255), stored as one byte each.
    pub fn for_pixels(capacity: usize, obs_dim: usize, act_dim: usize) -> Self {
        Self::with_storage(capacity, obs_dim, act_dim, true)
    }

    /// Bytes a full buffer of `capacity` transitions takes, as [`Self::new`]
    /// (or, with `pixels`, [`Self::for_pixels`]) lays it out: both observation
    /// rows, the action, reward and termination as `f32`, and at most 48 bytes
    /// of bookkeeping (flags, episode and step, neighbouring slots).
    pub fn bytes_when_full(capacity: usize, obs_dim: usize, act_dim: usize, pixels: bool) -> f64 {
        let value_bytes = if pixels { 1 } else { 4 };
        capacity as f64 * (2 * obs_dim * value_bytes + (act_dim + 3) * 4 + 48) as f64
    }

    fn with_storage(capacity: usize, obs_dim: usize, act_dim: usize, bytes: bool) -> Self {
        assert!(capacity > 1, "replay capacity must exceed 1");
        Self {
            capacity,
            obs_dim,
            act_dim,
            obs: ObsRows::new(capacity, obs_dim, bytes),
            next_obs: ObsRows::new(capacity, obs_dim, bytes),
            actions: vec![0.0; capacity * act_dim],
            rewards: vec![0.0; capacity],
            terminated: vec![0.0; capacity],
            ended: vec![false; capacity],
            episode: vec![0; capacity],
            step: vec![0; capacity],
            prev_slot: vec![None; capacity],
            next_slot: vec![None; capacity],
            len: 0,
            head: 0,
            episodes_started: 0,
            streams: Vec::new(),
            priorities: None,
        }
    }

    /// Its filled slots and bookkeeping, for a checkpoint.
    pub fn snapshot(&self) -> ReplaySnapshot {
        let n = self.len;
        let rows = |r: &ObsRows| match r {
            ObsRows::F32(v) => RowsSnapshot::F32(F32s(v[..n * self.obs_dim].to_vec())),
            ObsRows::U8(v) => RowsSnapshot::U8(Bytes(v[..n * self.obs_dim].to_vec())),
        };
        let slots = |v: &[Option<usize>]| U64s(v[..n].iter().map(|s| s.map_or(u64::MAX, |i| i as u64)).collect());
        let w = self.obs_dim;
        let next_is_successor: Vec<u8> = (0..n)
            .map(|i| {
                let same = |a: &ObsRows, b: &ObsRows, j: usize| match (a, b) {
                    (ObsRows::F32(a), ObsRows::F32(b)) => a[i * w..(i + 1) * w].iter().zip(&b[j * w..(j + 1) * w]).all(|(x, y)| x.to_bits() == y.to_bits()),
                    (ObsRows::U8(a), ObsRows::U8(b)) => a[i * w..(i + 1) * w] == b[j * w..(j + 1) * w],
                    _ => false,
                };
                u8::from(self.next_of(i).is_some_and(|j| same(&self.next_obs, &self.obs, j)))
            })
            .collect();
        let kept = |r: &ObsRows| {
            let rows = (0..n).filter(|&i| next_is_successor[i] == 0);
            match r {
                ObsRows::F32(v) => RowsSnapshot::F32(F32s(rows.flat_map(|i| v[i * w..(i + 1) * w].iter().copied()).collect())),
                ObsRows::U8(v) => RowsSnapshot::U8(Bytes(rows.flat_map(|i| v[i * w..(i + 1) * w].iter().copied()).collect())),
            }
        };
        ReplaySnapshot {
            capacity: self.capacity,
            obs_dim: self.obs_dim,
            act_dim: self.act_dim,
            len: n,
            head: self.head,
            episodes_started: self.episodes_started,
            streams: self.streams.clone(),
            obs: rows(&self.obs),
            next_obs: kept(&self.next_obs),
            next_is_successor: Bytes(next_is_successor),
            actions: F32s(self.actions[..n * self.act_dim].to_vec()),
            rewards: F32s(self.rewards[..n].to_vec()),
            terminated: F32s(self.terminated[..n].to_vec()),
            ended: Bytes(self.ended[..n].iter().map(|&e| u8::from(e)).collect()),
            episode: U64s(self.episode[..n].to_vec()),
            step: U64s(self.step[..n].to_vec()),
            prev_slot: slots(&self.prev_slot),
            next_slot: slots(&self.next_slot),
            priorities: self.priorities.as_ref().map(|p| (F64s(p.tree[p.leaves..p.leaves + n].to_vec()), p.max_priority)),
        }
    }

    /// Takes the contents of `s`, a snapshot of a buffer of the same shape
    /// (capacity, widths, storage, priorities on or off).
    pub fn restore(&mut self, s: &ReplaySnapshot) -> Result<(), CheckpointError> {
        let pixels = matches!(self.obs, ObsRows::U8(_));
        let same_shape = s.capacity == self.capacity
            && s.obs_dim == self.obs_dim
            && s.act_dim == self.act_dim
            && matches!(s.obs, RowsSnapshot::U8(_)) == pixels
            && s.priorities.is_some() == self.priorities.is_some()
            && s.len <= s.capacity
            && s.head < s.capacity;
        if !same_shape {
            return Err(CheckpointError::Mismatch(format!(
                "the replay buffer was saved as {} slots of {}+{} values, this run's has {} of {}+{}",
                s.capacity, s.obs_dim, s.act_dim, self.capacity, self.obs_dim, self.act_dim
            )));
        }
        let n = s.len;
        let bad = |what: &str| CheckpointError::Mismatch(format!("the replay buffer's {what} has the wrong length"));
        let restore_rows = |dst: &mut ObsRows, src: &RowsSnapshot, what: &str| match (dst, src) {
            (ObsRows::F32(d), RowsSnapshot::F32(v)) if v.0.len() == n * s.obs_dim => {
                d[..v.0.len()].copy_from_slice(&v.0);
                Ok(())
            }
            (ObsRows::U8(d), RowsSnapshot::U8(v)) if v.0.len() == n * s.obs_dim => {
                d[..v.0.len()].copy_from_slice(&v.0);
                Ok(())
            }
            _ => Err(bad(what)),
        };
        restore_rows(&mut self.obs, &s.obs, "observations")?;
        let lengths = [
            (s.next_is_successor.0.len(), n, "successor marks"),
            (s.actions.0.len(), n * s.act_dim, "actions"),
            (s.rewards.0.len(), n, "rewards"),
            (s.terminated.0.len(), n, "terminations"),
            (s.ended.0.len(), n, "episode ends"),
            (s.episode.0.len(), n, "episode ids"),
            (s.step.0.len(), n, "step indices"),
            (s.prev_slot.0.len(), n, "links"),
            (s.next_slot.0.len(), n, "links"),
        ];
        if let Some((_, _, what)) = lengths.iter().find(|(got, want, _)| got != want) {
            return Err(bad(what));
        }
        self.actions[..n * s.act_dim].copy_from_slice(&s.actions.0);
        self.rewards[..n].copy_from_slice(&s.rewards.0);
        self.terminated[..n].copy_from_slice(&s.terminated.0);
        for (d, &e) in self.ended.iter_mut().zip(&s.ended.0) {
            *d = e != 0;
        }
        self.episode[..n].copy_from_slice(&s.episode.0);
        self.step[..n].copy_from_slice(&s.step.0);
        let slot = |v: u64| (v != u64::MAX).then_some(v as usize);
        for (d, &v) in self.prev_slot.iter_mut().zip(&s.prev_slot.0) {
            *d = slot(v);
        }
        for (d, &v) in self.next_slot.iter_mut().zip(&s.next_slot.0) {
            *d = slot(v);
        }
        (self.len, self.head, self.episodes_started, self.streams) = (n, s.head, s.episodes_started, s.streams.clone());
        // `s_{t+1}`: stored, or the successor's `s_t` (the links are restored above).
        let w = s.obs_dim;
        let stored = s.next_is_successor.0.iter().filter(|&&m| m == 0).count();
        let mut from = 0;
        for i in 0..n {
            let successor = if s.next_is_successor.0[i] == 1 { Some(self.next_of(i).ok_or_else(|| bad("successor links"))?) } else { None };
            match (&mut self.next_obs, &self.obs, &s.next_obs, successor) {
                (ObsRows::F32(d), ObsRows::F32(o), _, Some(j)) => d[i * w..(i + 1) * w].copy_from_slice(&o[j * w..(j + 1) * w]),
                (ObsRows::U8(d), ObsRows::U8(o), _, Some(j)) => d[i * w..(i + 1) * w].copy_from_slice(&o[j * w..(j + 1) * w]),
                (ObsRows::F32(d), _, RowsSnapshot::F32(v), None) if v.0.len() == stored * w => {
                    d[i * w..(i + 1) * w].copy_from_slice(&v.0[from * w..(from + 1) * w]);
                    from += 1;
                }
                (ObsRows::U8(d), _, RowsSnapshot::U8(v), None) if v.0.len() == stored * w => {
                    d[i * w..(i + 1) * w].copy_from_slice(&v.0[from * w..(from + 1) * w]);
                    from += 1;
                }
                _ => return Err(bad("next observations")),
            }
        }
        if let (Some(p), Some((leaves, max))) = (&mut self.priorities, &s.priorities) {
            if leaves.0.len() != n {
                return Err(bad("priorities"));
            }
            p.tree.iter_mut().for_each(|x| *x = 0.0);
            p.tree[p.leaves..p.leaves + n].copy_from_slice(&leaves.0);
            for k in (1..p.leaves).rev() {
                p.tree[k] = p.tree[2 * k] + p.tree[2 * k + 1];
            }
            p.max_priority = *max;
        }
        Ok(())
    }

    /// Switches to proportional prioritised sampling (Schaul et al. 2016)
    /// for [`ReplayBuffer::sample_n_step`]; new transitions get the largest
    /// priority seen so far.
    pub fn enable_priorities(&mut self, config: PriorityConfig) {
        self.priorities = Some(PrioritySampler::new(self.capacity, config));
    }

    /// Sets the priorities of sampled slots (e.g. to their losses).
    pub fn update_priorities(&mut self, slots: &[usize], values: &[f64]) {
        if let Some(p) = &mut self.priorities {
            for (&i, &v) in slots.iter().zip(values) {
                p.set(i, v);
            }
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
        self.push_stream(0, t);
    }

    /// Stores one transition of actor `stream`; each stream's transitions
    /// must come in episode order, but streams may interleave freely.
    pub fn push_stream(&mut self, stream: usize, t: &Transition<'_>) {
        if self.streams.len() <= stream {
            self.streams.resize(stream + 1, (0, 0, None));
        }
        if t.first_in_episode || self.streams[stream].2.is_none() {
            self.episodes_started += 1;
            self.streams[stream] = (self.episodes_started, 0, None);
        }
        let (episode, step, last) = self.streams[stream];
        let i = self.head;
        let (o, a) = (self.obs_dim, self.act_dim);
        self.obs.write(i, o, t.obs);
        self.next_obs.write(i, o, t.next_obs);
        copy_f32(&mut self.actions[i * a..(i + 1) * a], t.action);
        self.rewards[i] = t.reward as f32;
        self.terminated[i] = if t.terminated { 1.0 } else { 0.0 };
        self.ended[i] = t.terminated || t.truncated;
        self.episode[i] = episode;
        self.step[i] = step;
        self.prev_slot[i] = last;
        self.next_slot[i] = None;
        if let Some(p) = last {
            self.next_slot[p] = Some(i);
        }
        self.streams[stream] = (episode, step + 1, Some(i));
        if let Some(p) = &mut self.priorities {
            p.set_max(i);
        }
        self.head = (self.head + 1) % self.capacity;
        self.len = (self.len + 1).min(self.capacity);
    }

    /// The slot holding step `t−1` of slot `i`'s episode, if it is still stored.
    fn previous_of(&self, i: usize) -> Option<usize> {
        let p = self.prev_slot[i]?;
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

    /// Samples a batch uniformly from every stored transition, as tensors on `device`.
    pub fn sample(&self, batch_size: usize, rng: &mut impl Rng, device: Device) -> Batch {
        let idx = self.sample_indices(batch_size, false, rng);
        self.gather(&idx, device)
    }

    /// Samples `batch_size` triples `(s_{t−1}, s_t, s_{t+1})` of one episode
    /// each, uniformly over the transitions that have a stored `s_{t−1}`.
    pub fn sample_triples(&self, batch_size: usize, rng: &mut impl Rng, device: Device) -> StateTriples {
        let idx = self.sample_indices(batch_size, true, rng);
        let prev: Vec<(usize, Option<usize>)> = idx.iter().map(|k| (k.1.expect("sampled with a previous state"), None)).collect();
        StateTriples {
            prev: self.obs.gather(self.obs_dim, &prev, device),
            current: self.obs.gather(self.obs_dim, &idx, device),
            next: self.next_obs.gather(self.obs_dim, &idx, device),
        }
    }
}

/// Consecutive states of one episode per row, `[B, obs]` each.
pub struct StateTriples {
    /// `s_{t−1}`.
    pub prev: Tensor,
    /// `s_t`.
    pub current: Tensor,
    /// `s_{t+1}`.
    pub next: Tensor,
}

/// `Σ_{k<m} γ^k r_{t+k}` over the `m ≤ n` steps of one episode from a slot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NStepWindow {
    /// The discounted reward sum.
    pub ret: f64,
    /// `γ^m` to bootstrap from `s_{t+m}`, or 0 when the episode terminated inside the window.
    pub discount: f64,
    /// The slot whose `next_obs` is `s_{t+m}`.
    pub last: usize,
}

/// A batch for n-step (and possibly prioritised) learning.
pub struct NStepBatch {
    /// The one-step fields of the sampled slots (the regularisers use them).
    pub batch: Batch,
    /// n-step discounted reward sums, `[B, 1]`.
    pub returns: Tensor,
    /// `s_{t+m}`, `[B, obs]`.
    pub bootstrap_obs: Tensor,
    /// `γ^m`, or 0 after a terminal state, `[B, 1]`.
    pub bootstrap_discount: Tensor,
    /// The sampled slots (for priority updates).
    pub slots: Vec<usize>,
    /// Importance-sampling weights, normalised to a maximum of 1 (all 1
    /// without priorities), `[B, 1]`.
    pub weights: Tensor,
}

impl ReplayBuffer {
    /// The slot holding the next step of slot `i`'s episode, if stored yet.
    fn next_of(&self, i: usize) -> Option<usize> {
        let j = self.next_slot[i]?;
        (self.episode[j] == self.episode[i] && self.step[j] == self.step[i] + 1).then_some(j)
    }

    /// The n-step window starting at slot `i`, or `None` while the episode
    /// has not yet produced `n` more steps (nor ended).
    pub fn n_step_window(&self, i: usize, n: usize, gamma: f64) -> Option<NStepWindow> {
        let (mut j, mut ret, mut g) = (i, 0.0, 1.0);
        for k in 0..n.max(1) {
            ret += g * self.rewards[j] as f64;
            g *= gamma;
            if self.terminated[j] > 0.5 {
                return Some(NStepWindow { ret, discount: 0.0, last: j });
            }
            if self.ended[j] || k + 1 == n.max(1) {
                return Some(NStepWindow { ret, discount: g, last: j });
            }
            j = self.next_of(j)?;
        }
        unreachable!("the loop returns by its last step")
    }

    /// Samples `batch_size` slots with complete n-step windows, by priority when enabled.
    pub fn sample_n_step(&self, batch_size: usize, n: usize, gamma: f64, rng: &mut impl Rng, device: Device) -> NStepBatch {
        assert!(!self.is_empty(), "sampling from an empty replay buffer");
        let valid = |i: usize| self.n_step_window(i, n, gamma).map(|w| (i, w));
        let mut picked = Vec::with_capacity(batch_size);
        let mut probs = Vec::with_capacity(batch_size);
        // Prioritised: the slots drawn without a complete window yet (the
        // newest of each actor's stream, which enter at the largest priority)
        // are masked out of the mass for the rest of the batch, so that the
        // batch is drawn from the valid slots' priorities, and a slice whose
        // mass lies wholly on such slots is not redrawn for ever.
        let mut masked: Vec<(f64, f64, usize)> = Vec::new();
        let mut tries = 0usize;
        while picked.len() < batch_size {
            tries += 1;
            assert!(tries < 1000 * batch_size + 1000, "no transition with a complete n-step window");
            let (i, p) = match &self.priorities {
                Some(pr) => {
                    // Stratified: one draw in each of `batch_size` equal slices of the valid mass.
                    let k = picked.len();
                    let total = pr.total() - masked.iter().map(|m| m.1).sum::<f64>();
                    let mut u = (k as f64 + rng.random::<f64>()) / batch_size as f64 * total;
                    for &(start, mass, _) in &masked {
                        if u >= start {
                            u += mass;
                        }
                    }
                    let i = pr.find(u).min(self.len - 1);
                    (i, pr.get(i) / total)
                }
                None => (rng.random_range(0..self.len), 1.0 / self.len as f64),
            };
            match valid(i) {
                Some(v) => {
                    picked.push(v);
                    probs.push(p);
                }
                None => {
                    if let Some(pr) = &self.priorities
                        && pr.get(i) > 0.0
                        && !masked.iter().any(|m| m.2 == i)
                    {
                        masked.push((pr.prefix(i), pr.get(i), i));
                        masked.sort_by(|a, b| a.0.total_cmp(&b.0));
                    }
                }
            }
        }
        let weights: Vec<f32> = match &self.priorities {
            Some(pr) => {
                let w: Vec<f64> = probs.iter().map(|p| (self.len as f64 * p.max(1e-12)).powf(-pr.config.beta)).collect();
                let max = w.iter().cloned().fold(f64::MIN_POSITIVE, f64::max);
                w.iter().map(|x| (x / max) as f32).collect()
            }
            None => vec![1.0; picked.len()],
        };
        let idx: Vec<(usize, Option<usize>)> = picked.iter().map(|(i, _)| (*i, None)).collect();
        let batch = self.gather(&idx, device);
        let col = |v: Vec<f32>| Tensor::from_slice(&v).reshape([v.len() as i64, 1]).to_device(device);
        let lasts: Vec<(usize, Option<usize>)> = picked.iter().map(|(_, w)| (w.last, None)).collect();
        NStepBatch {
            returns: col(picked.iter().map(|(_, w)| w.ret as f32).collect()),
            bootstrap_discount: col(picked.iter().map(|(_, w)| w.discount as f32).collect()),
            bootstrap_obs: self.next_obs.gather(self.obs_dim, &lasts, device),
            slots: picked.iter().map(|(i, _)| *i).collect(),
            weights: col(weights),
            batch,
        }
    }

    fn gather_rows(&self, src: &[f32], width: usize, idx: &[(usize, Option<usize>)], device: Device) -> Tensor {
        let mut v = Vec::with_capacity(idx.len() * width);
        for &(i, _) in idx {
            v.extend_from_slice(&src[i * width..(i + 1) * width]);
        }
        crate::nn::rows_tensor(&v, idx.len(), width, device)
    }

    fn gather(&self, idx: &[(usize, Option<usize>)], device: Device) -> Batch {
        let (o, a) = (self.obs_dim, self.act_dim);
        Batch {
            obs: self.obs.gather(o, idx, device),
            actions: self.gather_rows(&self.actions, a, idx, device),
            rewards: self.gather_rows(&self.rewards, 1, idx, device),
            next_obs: self.next_obs.gather(o, idx, device),
            terminated: self.gather_rows(&self.terminated, 1, idx, device),
        }
    }
}

/// Parameters of prioritised replay.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PriorityConfig {
    /// Priority exponent `α` (0: uniform).
    pub alpha: f64,
    /// Importance-sampling exponent `β` (1: full correction).
    pub beta: f64,
    /// Added to every priority so none is zero.
    pub epsilon: f64,
}

impl Default for PriorityConfig {
    fn default() -> Self {
        Self { alpha: 0.6, beta: 0.4, epsilon: 1e-6 }
    }
}

/// Proportional priorities `p_i^α` in a sum tree.
#[derive(Debug, Clone)]
struct PrioritySampler {
    config: PriorityConfig,
    leaves: usize,
    tree: Vec<f64>,
    max_priority: f64,
}

impl PrioritySampler {
    fn new(capacity: usize, config: PriorityConfig) -> Self {
        let leaves = capacity.next_power_of_two();
        Self { config, leaves, tree: vec![0.0; 2 * leaves], max_priority: 1.0 }
    }

    fn total(&self) -> f64 {
        self.tree[1]
    }

    fn get(&self, i: usize) -> f64 {
        self.tree[self.leaves + i]
    }

    fn set_raw(&mut self, i: usize, value: f64) {
        let mut k = self.leaves + i;
        self.tree[k] = value;
        while k > 1 {
            k /= 2;
            self.tree[k] = self.tree[2 * k] + self.tree[2 * k + 1];
        }
    }

    fn set(&mut self, i: usize, priority: f64) {
        let p = priority.abs() + self.config.epsilon;
        self.max_priority = self.max_priority.max(p);
        self.set_raw(i, p.powf(self.config.alpha));
    }

    fn set_max(&mut self, i: usize) {
        self.set_raw(i, self.max_priority.powf(self.config.alpha));
    }

    /// The sum of the leaves before leaf `i`.
    fn prefix(&self, i: usize) -> f64 {
        let (mut k, mut sum) = (self.leaves + i, 0.0);
        while k > 1 {
            if k % 2 == 1 {
                sum += self.tree[k - 1];
            }
            k /= 2;
        }
        sum
    }

    /// The leaf where the prefix sum reaches `u`.
    fn find(&self, mut u: f64) -> usize {
        let mut k = 1;
        while k < self.leaves {
            if u < self.tree[2 * k] || self.tree[2 * k + 1] == 0.0 {
                k *= 2;
            } else {
                u -= self.tree[2 * k];
                k = 2 * k + 1;
            }
        }
        k - self.leaves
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
                    truncated: false,
                    first_in_episode: s == 0,
                });
            }
        }
        rb
    }

    fn check_triples(rb: &ReplayBuffer) {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(0);
        let b = rb.sample_triples(512, &mut rng, Device::Cpu);
        let prev = Vec::<Vec<f32>>::try_from(b.prev).unwrap();
        let cur = Vec::<Vec<f32>>::try_from(b.current).unwrap();
        let next = Vec::<Vec<f32>>::try_from(b.next).unwrap();
        for ((p, c), n) in prev.iter().zip(&cur).zip(&next) {
            assert_eq!(p[0], c[0], "s_(t-1) from another episode");
            assert_eq!(c[0], n[0], "s_(t+1) from another episode");
            assert_eq!(p[1] + 1.0, c[1]);
            assert_eq!(c[1] + 1.0, n[1]);
        }
    }

    /// A snapshot restored into a fresh buffer (through a checkpoint's
    /// bytes) samples, prioritises and overwrites as the original does, both
    /// before the buffer is full and after it wrapped.
    #[test]
    fn a_restored_snapshot_behaves_as_the_original() {
        for (capacity, episodes) in [(1000, &[3usize, 1, 2, 7][..]), (10, &[4, 6, 13][..])] {
            let mut a = filled(capacity, episodes);
            a.enable_priorities(PriorityConfig::default());
            let mut b = ReplayBuffer::new(capacity, 2, 1);
            b.enable_priorities(PriorityConfig::default());
            a.update_priorities(&[0, 1, 2], &[0.5, 3.0, 0.01]);
            let dir = tempfile::tempdir().unwrap();
            let path = dir.path().join("r.checkpoint");
            std::fs::write(&path, crate::checkpoint::encode(&a.snapshot()).unwrap()).unwrap();
            b.restore(&crate::checkpoint::decode(&path).unwrap()).unwrap();
            for rb in [&mut a, &mut b] {
                rb.push(&Transition {
                    obs: &[9.0, 0.0],
                    action: &[0.5],
                    reward: 1.0,
                    next_obs: &[9.0, 1.0],
                    terminated: false,
                    truncated: false,
                    first_in_episode: false,
                });
            }
            let draw = |rb: &ReplayBuffer| {
                let mut rng = rand_pcg::Pcg64::seed_from_u64(5);
                let n = rb.sample_n_step(64, 1, 0.9, &mut rng, Device::Cpu);
                let t = rb.sample_triples(64, &mut rng, Device::Cpu);
                (n.slots, Vec::<f32>::try_from(n.weights.flatten(0, -1)).unwrap(), Vec::<f32>::try_from(t.prev.flatten(0, -1)).unwrap())
            };
            assert_eq!(draw(&a), draw(&b), "capacity {capacity}");
            assert_eq!(a.priorities.as_ref().unwrap().tree, b.priorities.as_ref().unwrap().tree);
            let rows = |r: &ObsRows| match r {
                ObsRows::F32(v) => v.iter().map(|x| x.to_bits()).collect::<Vec<u32>>(),
                ObsRows::U8(_) => unreachable!(),
            };
            assert_eq!((rows(&a.obs), rows(&a.next_obs)), (rows(&b.obs), rows(&b.next_obs)), "capacity {capacity}");
        }
        let mut other = ReplayBuffer::new(10, 3, 1);
        assert!(other.restore(&filled(10, &[4]).snapshot()).is_err(), "another width is refused");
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

    /// Episodes A (rewards 1, 2, 3, terminal), B (10, 20, truncated), C (5, 6, still running).
    fn three_episodes() -> ReplayBuffer {
        let mut rb = ReplayBuffer::new(100, 1, 1);
        let eps: [(&[f64], bool, bool); 3] = [(&[1.0, 2.0, 3.0], true, false), (&[10.0, 20.0], false, true), (&[5.0, 6.0], false, false)];
        for (rewards, term, trunc) in eps {
            for (k, &r) in rewards.iter().enumerate() {
                let last = k + 1 == rewards.len();
                rb.push(&Transition {
                    obs: &[k as f64],
                    action: &[0.0],
                    reward: r,
                    next_obs: &[k as f64 + 1.0],
                    terminated: last && term,
                    truncated: last && trunc,
                    first_in_episode: k == 0,
                });
            }
        }
        rb
    }

    #[test]
    fn n_step_returns_by_hand_across_episode_ends() {
        let rb = three_episodes();
        let w = |i, n| rb.n_step_window(i, n, 0.5);
        // Terminal inside the window: no bootstrap.
        assert_eq!(w(0, 5), Some(NStepWindow { ret: 1.0 + 0.5 * 2.0 + 0.25 * 3.0, discount: 0.0, last: 2 }));
        assert_eq!(w(1, 5), Some(NStepWindow { ret: 2.0 + 0.5 * 3.0, discount: 0.0, last: 2 }));
        // A full window: bootstrap with γ^n.
        assert_eq!(w(0, 2), Some(NStepWindow { ret: 1.0 + 0.5 * 2.0, discount: 0.25, last: 1 }));
        // Truncated inside the window: bootstrap from the last state with γ^m.
        assert_eq!(w(3, 5), Some(NStepWindow { ret: 10.0 + 0.5 * 20.0, discount: 0.25, last: 4 }));
        // Never into the next episode, and not before the running episode has n steps.
        assert_eq!(w(5, 2), Some(NStepWindow { ret: 5.0 + 0.5 * 6.0, discount: 0.25, last: 6 }));
        assert_eq!(w(5, 3), None);
        assert_eq!(w(6, 1), Some(NStepWindow { ret: 6.0, discount: 0.5, last: 6 }));
    }

    #[test]
    fn n_step_batches_bootstrap_from_the_window_end() {
        let rb = three_episodes();
        let mut rng = rand_pcg::Pcg64::seed_from_u64(0);
        let b = rb.sample_n_step(64, 5, 0.5, &mut rng, Device::Cpu);
        assert!(!b.slots.contains(&5) && !b.slots.contains(&6), "incomplete windows are not sampled");
        let disc = Vec::<f32>::try_from(b.bootstrap_discount.flatten(0, -1)).unwrap();
        for (slot, d) in b.slots.iter().zip(disc) {
            // A terminates (slots 0–2); B is truncated at slot 4: γ² from slot 3, γ from slot 4.
            let want = match slot {
                0..=2 => 0.0,
                3 => 0.25,
                _ => 0.5,
            };
            assert_eq!(d, want, "slot {slot}");
        }
    }

    #[test]
    fn priorities_bias_sampling_and_weights_correct_it() {
        let mut rb = filled(8, &[8]);
        rb.enable_priorities(PriorityConfig { alpha: 1.0, beta: 1.0, epsilon: 0.0 });
        // Slot 3 gets 10× the priority of the others.
        rb.update_priorities(&[0, 1, 2, 3, 4, 5, 6, 7], &[1.0, 1.0, 1.0, 10.0, 1.0, 1.0, 1.0, 1.0]);
        let mut rng = rand_pcg::Pcg64::seed_from_u64(1);
        let mut hits = 0;
        let mut total = 0;
        for _ in 0..200 {
            let b = rb.sample_n_step(17, 1, 0.9, &mut rng, Device::Cpu);
            hits += b.slots.iter().filter(|&&s| s == 3).count();
            total += b.slots.len();
            let w = Vec::<f32>::try_from(b.weights.flatten(0, -1)).unwrap();
            for (s, w) in b.slots.iter().zip(w) {
                // w ∝ 1/P: the favoured slot is weighted down tenfold.
                let want = if *s == 3 { 0.1 } else { 1.0 };
                if b.slots.iter().any(|&x| x != 3) {
                    assert!((w - want).abs() < 1e-5, "slot {s}: weight {w}");
                }
            }
        }
        let frac = hits as f64 / total as f64;
        assert!((frac - 10.0 / 17.0).abs() < 0.03, "slot 3 drawn {frac}");
    }

    #[test]
    fn a_slice_whose_mass_has_no_complete_window_gives_way_to_the_whole_mass() {
        // Slots 5 and 6 (episode C, still running) hold nearly all the
        // priority but have no complete 3-step window: they leave the mass,
        // and the batch comes from the other five by their priorities.
        let mut rb = three_episodes();
        rb.enable_priorities(PriorityConfig { alpha: 1.0, beta: 1.0, epsilon: 0.0 });
        rb.update_priorities(&[0, 1, 2, 3, 4, 5, 6], &[1.0, 1.0, 1.0, 1.0, 1.0, 1e6, 1e6]);
        let mut rng = rand_pcg::Pcg64::seed_from_u64(2);
        let b = rb.sample_n_step(8, 3, 0.5, &mut rng, Device::Cpu);
        assert_eq!(b.slots.len(), 8);
        assert!(b.slots.iter().all(|s| *s < 5), "{:?}", b.slots);
        // Equal priorities among the valid slots: equal weights.
        assert!(Vec::<f32>::try_from(b.weights.flatten(0, -1)).unwrap().iter().all(|w| (w - 1.0).abs() < 1e-6));
        assert_eq!(rb.priorities.as_ref().unwrap().prefix(5), 5.0f64.powf(1.0));
    }

    #[test]
    fn interleaved_actors_keep_their_own_triples_and_windows() {
        // Two actors push alternately; obs = [actor, step], reward = step.
        let mut rb = ReplayBuffer::new(64, 2, 1);
        for step in 0..10 {
            for actor in 0..2 {
                let obs = [actor as f64, step as f64];
                let next = [actor as f64, step as f64 + 1.0];
                rb.push_stream(
                    actor,
                    &Transition {
                        obs: &obs,
                        action: &[0.0],
                        reward: step as f64,
                        next_obs: &next,
                        terminated: false,
                        truncated: step == 9,
                        first_in_episode: step == 0,
                    },
                );
            }
        }
        check_triples(&rb);
        // Slot 4 is actor 0, step 2: rewards 2, 3, 4 with γ = 1, then bootstrap from actor 0's s_5.
        assert_eq!(rb.n_step_window(4, 3, 1.0), Some(NStepWindow { ret: 9.0, discount: 1.0, last: 8 }));
    }
}
