//! The Grad-CAPS reproducibility suite: harness, agents, regularisers,
//! metrics and reports.
//!
//! Data flow: an experiment file ([`config`]) expands into [`config::RunSpec`]s;
//! [`cost`] estimates what they take; the [`harness`] runs them in parallel, each through the environment loop
//! ([`runner`]) with an agent ([`agents`]) whose actor loss carries a
//! smoothness term ([`regularisers`]); every run writes one result file
//! ([`results`]); [`report`] aggregates seeds into tables and figures.
//!
//! The regularisers can be used on their own, e.g. Grad-CAPS on a batch of
//! actions on consecutive states `s_{t−1}, s_t, s_{t+1}`:
//!
//! ```
//! use bench_suite::regularisers::{GradCapsConfig, GradCapsLoss};
//! use tch::Tensor;
//!
//! let cfg = GradCapsConfig::default(); // the paper's form, λ_T = 1
//! let col = |v: &[f32]| Tensor::from_slice(v).reshape([v.len() as i64, 1]);
//! // A steady ramp costs nothing; a zigzag does.
//! let ramp = GradCapsLoss(&cfg).of_actions(&col(&[0.0]), &col(&[0.2]), &col(&[0.4]));
//! let zigzag = GradCapsLoss(&cfg).of_actions(&col(&[0.0]), &col(&[0.2]), &col(&[0.0]));
//! assert!(f64::try_from(ramp).unwrap() < 1e-6);
//! assert!(f64::try_from(zigzag).unwrap() > 0.3);
//! ```
#![deny(missing_docs)]

pub mod agents;
pub mod checkpoint;
pub mod config;
pub mod cost;
pub mod export;
pub mod harness;
pub mod metrics;
pub mod names;
pub mod nn;
pub mod regularisers;
pub mod replay;
pub mod report;
pub mod results;
pub mod runner;
pub mod setting;
pub mod slurm;
pub mod verify;
