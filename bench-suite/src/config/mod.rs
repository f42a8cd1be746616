//! Experiment files (YAML) and their expansion into [`RunSpec`]s.
//!
//! An experiment file holds `defaults` (every setting of a run), `groups`
//! (each a product of tasks × algorithms × regularisers × λ_T × seeds) and
//! `profiles` (named overrides such as `smoke`, applied on top). Unknown keys
//! are errors, as are wrong types, unknown tasks, algorithms, regularisers,
//! profiles, and algorithms this suite does not implement yet. Every error
//! names the file, the line and column, and the path of the field.
//!
//! YAML is read with `serde-saphyr` (maintained, panic-free, located errors)
//! rather than the archived `serde_yaml`; `serde_path_to_error` adds the field
//! path to its errors.
//!
//! `schema.rs` is the file's shape (serde), `report_specs.rs` its tables and
//! figures, `check.rs` the rules a file and each of its runs must keep,
//! `expand.rs` the grid, `locate.rs` how an error finds its line.
use std::path::{Path, PathBuf};

mod check;
mod expand;
mod locate;
mod report_specs;
mod schema;

use locate::{tidy_message, tidy_path};

pub use check::{MAX_ACTORS, MAX_ATOMS, MAX_BATCH, MAX_EPISODE_LENGTH, MAX_EVAL_EPISODES, MAX_LAYERS, MAX_SEED, MAX_STEPS, MAX_WIDTH};
pub use report_specs::{FigureKind, FigureSpec, Metric, TableSpec};
pub use schema::{DeviceKind, ExperimentFile, Group, Overrides, Profile, RunSettings, RunSpec};

/// An error in an experiment file.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// The file could not be read.
    #[error("cannot read experiment file {}", file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The YAML is malformed, or a field has the wrong name, type or value.
    #[error("{}: field `{path}`: {message}", located(file, *line, *column))]
    Invalid {
        /// The file.
        file: PathBuf,
        /// 1-based line (0 when unknown).
        line: u64,
        /// 1-based column (0 when unknown).
        column: u64,
        /// Dotted path of the field, e.g. `groups.main.tasks[1]`.
        path: String,
        /// What is wrong, and how to fix it (with a snippet of the file where known).
        message: String,
    },
}

fn located(file: &Path, line: u64, column: u64) -> String {
    if line == 0 { file.display().to_string() } else { format!("{}:{line}:{column}", file.display()) }
}

/// A loaded experiment: the parsed file and where it came from.
#[derive(Debug, Clone)]
pub struct Experiment {
    /// The file.
    pub path: PathBuf,
    /// Its contents.
    pub file: ExperimentFile,
    /// Its text (to locate errors found after parsing).
    text: String,
}

impl Experiment {
    /// Reads and validates `path`.
    pub fn load(path: &Path) -> Result<Self, ConfigError> {
        let io = |source| ConfigError::Io { file: path.to_owned(), source };
        // A FIFO or a device would block the read, or never end it.
        if !std::fs::metadata(path).map_err(io)?.is_file() {
            return Err(io(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "not a regular file (a folder, a FIFO or a device): an experiment file is read whole",
            )));
        }
        let text = std::fs::read_to_string(path).map_err(io)?;
        Self::parse(path, &text)
    }

    /// Parses `text` as the contents of `path`.
    pub fn parse(path: &Path, text: &str) -> Result<Self, ConfigError> {
        let mut field_path = String::new();
        let parsed = serde_saphyr::with_deserializer_from_str(text, |de| {
            serde_path_to_error::deserialize::<_, ExperimentFile>(de).map_err(|e| {
                field_path = e.path().to_string();
                e.into_inner()
            })
        });
        let file = parsed.map_err(|e| {
            let (line, column) = e.location().map_or((0, 0), |l| (l.line(), l.column()));
            ConfigError::Invalid { file: path.to_owned(), line, column, path: tidy_path(&field_path), message: tidy_message(&e.to_string(), path) }
        })?;
        let exp = Self { path: path.to_owned(), file, text: text.to_owned() };
        exp.validate(text)?;
        Ok(exp)
    }
}
