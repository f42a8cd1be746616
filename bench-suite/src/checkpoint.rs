//! Checkpoints: everything that decides a run's future, so that a run
//! stopped at any moment resumes to the result file it would have written
//! uninterrupted, byte for byte.
//!
//! A run is a pure function of its [`RunSpec`], so its future is decided by
//! a finite list of things, and a checkpoint holds exactly them: the agent's
//! learned and stepped tensors (networks, targets, optimiser moments) and
//! counters ([`StateVisitor`], one `visit_state` per agent), the replay
//! buffer, every random stream's position, the environment (as the seed of
//! the episode in progress and the actions taken in it: replaying them
//! rebuilds the simulator's state exactly, and the observation reached is
//! checked against the one saved), and the evaluations and learner curve so
//! far. What the loop owns is the runner's ([`crate::runner`]); this module
//! is the file.
//!
//! `<results>/<experiment>/<run id>.checkpoint`: an 8-byte magic, the body
//! in CBOR (large arrays as byte strings of their little-endian values), and
//! the CRC-32 of the body. Written atomically beside the result it will
//! become ([`crate::results::write_atomic`]); no report or status reads it as
//! a result (its name does not end in `.json`). A checkpoint whose spec is
//! not the run's, whose format is another's, or whose bytes do not check is
//! refused with the reason, and the run starts over.
use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use tch::{Device, Kind, Tensor};

use crate::config::RunSpec;

/// Version of the checkpoint layout; a checkpoint of another is refused
/// (the run starts over). 2: the learner's running sums hold the actor
/// head's saturation, which a run resumed from format 1 would average over
/// only part of its stretch.
pub const CHECKPOINT_FORMAT: u32 = 2;

const MAGIC: &[u8; 8] = b"GCAPSCK\x01";

/// Why a checkpoint cannot be read or does not fit the run.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    /// The file could not be read.
    #[error("reading {path}: {source}")]
    Io {
        /// The checkpoint.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The bytes are not a checkpoint of this format, or were damaged.
    #[error("{path} is damaged: {reason}")]
    Corrupt {
        /// The checkpoint.
        path: PathBuf,
        /// What does not check.
        reason: String,
    },
    /// The checkpoint belongs to another computation.
    #[error("{path} was written for another spec (it differs in {fields})")]
    OtherSpec {
        /// The checkpoint.
        path: PathBuf,
        /// The top-level spec fields that differ.
        fields: String,
    },
    /// The state does not fit the run being resumed.
    #[error("the checkpoint does not fit this run: {0}")]
    Mismatch(String),
    /// A piece of the run has no checkpoint (pixel SAC's encoder).
    #[error("{0} cannot be checkpointed")]
    Unsupported(&'static str),
}

/// The checkpoint file of `spec` under `results`.
pub fn checkpoint_path(results: &Path, spec: &RunSpec) -> PathBuf {
    results.join(&spec.experiment).join(format!("{}.checkpoint", spec.id))
}

/// How an end checkpoint's name ends.
pub const END_CHECKPOINT_SUFFIX: &str = ".end.checkpoint";

/// Where `spec`'s state after its last step is kept under `results`
/// (`run --keep-end-checkpoint`), beside its result, which does not replace it.
pub fn end_checkpoint_path(results: &Path, spec: &RunSpec) -> PathBuf {
    results.join(&spec.experiment).join(format!("{}{END_CHECKPOINT_SUFFIX}", spec.id))
}

/// The bytes of a checkpoint: magic, CBOR of `body`, CRC-32 of the CBOR.
pub fn encode<T: Serialize>(body: &T) -> anyhow::Result<Vec<u8>> {
    let mut bytes = MAGIC.to_vec();
    ciborium::into_writer(body, &mut bytes)?;
    let crc = crc32fast::hash(&bytes[MAGIC.len()..]);
    bytes.extend_from_slice(&crc.to_le_bytes());
    Ok(bytes)
}

/// The body of the checkpoint at `path` (see [`encode`]).
pub fn decode<T: DeserializeOwned>(path: &Path) -> Result<T, CheckpointError> {
    let bytes = std::fs::read(path).map_err(|source| CheckpointError::Io { path: path.to_owned(), source })?;
    let corrupt = |reason: String| CheckpointError::Corrupt { path: path.to_owned(), reason };
    if bytes.len() < MAGIC.len() + 4 || &bytes[..MAGIC.len()] != MAGIC {
        return Err(corrupt("it does not start as a checkpoint of this format".into()));
    }
    let (body, crc) = bytes[MAGIC.len()..].split_at(bytes.len() - MAGIC.len() - 4);
    let want = u32::from_le_bytes(crc.try_into().expect("4 bytes"));
    if crc32fast::hash(body) != want {
        return Err(corrupt("its checksum does not match its contents (truncated or overwritten)".into()));
    }
    ciborium::from_reader(body).map_err(|e| corrupt(format!("its contents do not parse: {e}")))
}

/// `f32` values stored as one byte string of their little-endian bytes,
/// not as one CBOR item each.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct F32s(pub Vec<f32>);

/// `u64` values as one byte string (see [`F32s`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct U64s(pub Vec<u64>);

/// `f64` values as one byte string (see [`F32s`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct F64s(pub Vec<f64>);

/// Bytes as one byte string.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Bytes(pub Vec<u8>);

macro_rules! packed {
    ($name:ident, $t:ty, $width:expr) => {
        impl Serialize for $name {
            fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                let bytes: Vec<u8> = self.0.iter().flat_map(|x| x.to_le_bytes()).collect();
                s.serialize_bytes(&bytes)
            }
        }

        impl<'de> Deserialize<'de> for $name {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let bytes: ByteBuf = Deserialize::deserialize(d)?;
                if bytes.0.len() % $width != 0 {
                    return Err(serde::de::Error::custom(format!("{} bytes are not whole {}-byte values", bytes.0.len(), $width)));
                }
                Ok($name(bytes.0.chunks_exact($width).map(|c| <$t>::from_le_bytes(c.try_into().expect("a whole value"))).collect()))
            }
        }
    };
}

packed!(F32s, f32, 4);
packed!(U64s, u64, 8);
packed!(F64s, f64, 8);

impl Serialize for Bytes {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_bytes(&self.0)
    }
}

impl<'de> Deserialize<'de> for Bytes {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Ok(Bytes(ByteBuf::deserialize(d)?.0))
    }
}

/// A byte string read back (CBOR gives it whole or in chunks).
struct ByteBuf(Vec<u8>);

impl<'de> Deserialize<'de> for ByteBuf {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = ByteBuf;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a byte string")
            }
            fn visit_bytes<E: serde::de::Error>(self, v: &[u8]) -> Result<ByteBuf, E> {
                Ok(ByteBuf(v.to_vec()))
            }
            fn visit_byte_buf<E: serde::de::Error>(self, v: Vec<u8>) -> Result<ByteBuf, E> {
                Ok(ByteBuf(v))
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<ByteBuf, A::Error> {
                let mut v = Vec::new();
                while let Some(b) = seq.next_element::<u8>()? {
                    v.push(b);
                }
                Ok(ByteBuf(v))
            }
        }
        d.deserialize_byte_buf(Visitor)
    }
}

/// An agent's state: named tensors, counters and value lists, in the order
/// its `visit_state` visits them.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct AgentState(Vec<(String, StateValue)>);

impl AgentState {
    /// Bytes the state's values take.
    pub fn bytes(&self) -> usize {
        self.0
            .iter()
            .map(|(_, v)| match v {
                StateValue::Tensor { values, .. } => 4 * values.0.len(),
                StateValue::Count(_) => 8,
                StateValue::Values(v) => 8 * v.0.len(),
            })
            .sum()
    }
}

/// One entry of an [`AgentState`].
#[derive(Debug, Clone, Serialize, Deserialize)]
enum StateValue {
    /// An `f32` tensor's shape and values.
    Tensor { shape: Vec<i64>, values: F32s },
    /// A counter (an optimiser's step, an agent's updates).
    Count(u64),
    /// Plain values (an exploration process's state).
    Values(F64s),
}

/// Walks an agent's state once, for both directions: saving copies each
/// visited item out, loading copies the saved item of the same name and
/// shape back in. Each agent writes one `visit_state`, so what is saved and
/// what is restored cannot drift apart.
pub struct StateVisitor<'a> {
    mode: Mode<'a>,
}

enum Mode<'a> {
    Save(&'a mut AgentState),
    Load(std::slice::Iter<'a, (String, StateValue)>),
}

impl<'a> StateVisitor<'a> {
    /// A visitor that appends what it visits to `into`.
    pub fn saving(into: &'a mut AgentState) -> Self {
        Self { mode: Mode::Save(into) }
    }

    /// A visitor that writes `from`'s entries back, in order.
    pub fn loading(from: &'a AgentState) -> Self {
        Self { mode: Mode::Load(from.0.iter()) }
    }

    fn next(&mut self, name: &str) -> Result<Option<&'a StateValue>, CheckpointError> {
        let Mode::Load(it) = &mut self.mode else { return Ok(None) };
        match it.next() {
            Some((n, v)) if n == name => Ok(Some(v)),
            Some((n, _)) => Err(CheckpointError::Mismatch(format!("expected the agent's `{name}`, found `{n}`"))),
            None => Err(CheckpointError::Mismatch(format!("the agent's `{name}` is missing"))),
        }
    }

    /// An `f32` tensor, in place (its storage is kept: flat buffers' views stay valid).
    pub fn tensor(&mut self, name: &str, t: &Tensor) -> Result<(), CheckpointError> {
        if t.kind() != Kind::Float {
            return Err(CheckpointError::Mismatch(format!("`{name}` is {:?}, not f32", t.kind())));
        }
        if let Mode::Save(into) = &mut self.mode {
            let values = Vec::<f32>::try_from(t.detach().flatten(0, -1).to_device(Device::Cpu))
                .map_err(|e| CheckpointError::Mismatch(format!("`{name}` cannot be read: {e}")))?;
            into.0.push((name.to_owned(), StateValue::Tensor { shape: t.size(), values: F32s(values) }));
            return Ok(());
        }
        match self.next(name)? {
            Some(StateValue::Tensor { shape, values }) if *shape == t.size() => {
                let saved = Tensor::from_slice(&values.0).view(shape.as_slice()).to_device(t.device());
                tch::no_grad(|| t.shallow_clone().copy_(&saved));
                Ok(())
            }
            Some(StateValue::Tensor { shape, .. }) => Err(CheckpointError::Mismatch(format!("`{name}` has shape {:?}, saved {shape:?}", t.size()))),
            _ => Err(CheckpointError::Mismatch(format!("`{name}` was saved as another kind of value"))),
        }
    }

    /// A counter.
    pub fn count(&mut self, name: &str, v: &mut u64) -> Result<(), CheckpointError> {
        if let Mode::Save(into) = &mut self.mode {
            into.0.push((name.to_owned(), StateValue::Count(*v)));
            return Ok(());
        }
        match self.next(name)? {
            Some(StateValue::Count(c)) => {
                *v = *c;
                Ok(())
            }
            _ => Err(CheckpointError::Mismatch(format!("`{name}` was saved as another kind of value"))),
        }
    }

    /// A list of values of a fixed length.
    pub fn values(&mut self, name: &str, v: &mut [f64]) -> Result<(), CheckpointError> {
        if let Mode::Save(into) = &mut self.mode {
            into.0.push((name.to_owned(), StateValue::Values(F64s(v.to_vec()))));
            return Ok(());
        }
        match self.next(name)? {
            Some(StateValue::Values(saved)) if saved.0.len() == v.len() => {
                v.copy_from_slice(&saved.0);
                Ok(())
            }
            _ => Err(CheckpointError::Mismatch(format!("`{name}` was saved with another length or kind"))),
        }
    }

    /// Ends a load: every saved entry was taken.
    pub fn finish(self) -> Result<(), CheckpointError> {
        match self.mode {
            Mode::Load(mut it) => match it.next() {
                Some((n, _)) => Err(CheckpointError::Mismatch(format!("the checkpoint has `{n}`, which this agent does not"))),
                None => Ok(()),
            },
            Mode::Save(_) => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    struct Body {
        floats: F32s,
        ints: U64s,
        doubles: F64s,
        bytes: Bytes,
        rng: crate::nn::RunRng,
    }

    fn body() -> Body {
        Body {
            floats: F32s(vec![0.0, -0.0, 1.5, f32::MIN_POSITIVE, f32::NAN.copysign(-1.0), 3.0e38]),
            ints: U64s(vec![0, 1, u64::MAX]),
            doubles: F64s(vec![0.1, -1e-300, f64::INFINITY]),
            bytes: Bytes(vec![0, 255, 7]),
            rng: crate::nn::run_rng(7, 3),
        }
    }

    fn bits(b: &Body) -> (Vec<u32>, Vec<u64>) {
        (b.floats.0.iter().map(|x| x.to_bits()).collect(), b.doubles.0.iter().map(|x| x.to_bits()).collect())
    }

    #[test]
    fn a_body_comes_back_bit_for_bit_and_damage_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x.checkpoint");
        let bytes = encode(&body()).unwrap();
        std::fs::write(&path, &bytes).unwrap();
        let back: Body = decode(&path).unwrap();
        assert_eq!(bits(&back), bits(&body()));
        assert_eq!((back.ints, back.bytes, back.rng), (body().ints, body().bytes, body().rng));

        for (what, damaged) in [
            ("truncated", bytes[..bytes.len() - 9].to_vec()),
            ("one bit flipped", {
                let mut b = bytes.clone();
                b[20] ^= 0x10;
                b
            }),
        ] {
            std::fs::write(&path, &damaged).unwrap();
            let e = decode::<Body>(&path).unwrap_err();
            assert!(matches!(e, CheckpointError::Corrupt { .. }), "{what}: {e}");
        }
    }

    #[test]
    fn the_visitor_restores_in_place_and_refuses_another_layout() {
        let t = Tensor::from_slice(&[1.0f32, 2.0, 3.0, 4.0]).view([2, 2]);
        let view = t.narrow(0, 1, 1);
        let (mut count, mut noise) = (5u64, [0.25, -0.5]);
        let mut state = AgentState::default();
        let mut v = StateVisitor::saving(&mut state);
        v.tensor("w", &t).unwrap();
        v.count("t", &mut count).unwrap();
        v.values("noise", &mut noise).unwrap();

        let _ = tch::no_grad(|| t.shallow_clone().fill_(0.0));
        (count, noise) = (0, [0.0, 0.0]);
        let mut v = StateVisitor::loading(&state);
        v.tensor("w", &t).unwrap();
        v.count("t", &mut count).unwrap();
        v.values("noise", &mut noise).unwrap();
        v.finish().unwrap();
        assert_eq!(Vec::<f32>::try_from(view.flatten(0, -1)).unwrap(), vec![3.0, 4.0], "a view of the tensor sees the restored values");
        assert_eq!((count, noise), (5, [0.25, -0.5]));

        let mut v = StateVisitor::loading(&state);
        assert!(v.tensor("w", &Tensor::zeros([4], (Kind::Float, Device::Cpu))).is_err(), "another shape");
        let mut v = StateVisitor::loading(&state);
        assert!(v.count("w", &mut count).is_err(), "another name or kind");
        let mut v = StateVisitor::loading(&state);
        v.tensor("w", &t).unwrap();
        assert!(v.finish().is_err(), "entries left over");
    }
}
