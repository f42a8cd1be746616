//! The paper's own numbers (`reports/paper/*.yaml`) and the reader of a
//! folder of YAML files that the report's other inputs share.
use std::path::{Path, PathBuf};

use anyhow::Context;
use serde::Deserialize;

/// One number the paper reports.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperValue {
    /// The suite table it belongs to (a `tables[].name` of the experiment).
    pub table: String,
    /// Task name.
    pub task: String,
    /// Algorithm name.
    pub algorithm: String,
    /// Regulariser name.
    pub regulariser: String,
    /// Mean.
    pub mean: f64,
    /// Standard deviation (absent where the paper gives none).
    #[serde(default)]
    pub std: Option<f64>,
    /// Whether the paper prints the cell in bold (its "best" mark).
    #[serde(default)]
    pub bold: bool,
}

/// A file of the paper's numbers.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperFile {
    /// Where in the paper the numbers are.
    pub source: String,
    /// The numbers as the paper prints them (already in the table's units,
    /// e.g. fluctuation in 10^-2: `scale` is not applied to them).
    pub values: Vec<PaperValue>,
}

/// The claims audit's file in the paper folder ([`claims`]).
pub const CLAIMS_FILE: &str = "claims.yaml";

/// Reads every `*.yaml` under `dir` but the claims as a [`PaperFile`].
pub fn load_paper(dir: &Path) -> anyhow::Result<Vec<PaperFile>> {
    Ok(read_yaml_files(dir, Some(CLAIMS_FILE))?.into_iter().map(|(_, f)| f).collect())
}

/// Every `*.yaml` file under `dir` but `skip`, in name order, parsed as `T`
/// with its path; none if `dir` does not exist. Errors name the file (and
/// serde-saphyr's line, column and field).
pub(crate) fn read_yaml_files<T: serde::de::DeserializeOwned>(dir: &Path, skip: Option<&str>) -> anyhow::Result<Vec<(PathBuf, T)>> {
    if !dir.exists() {
        return Ok(Vec::new());
    }
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("reading {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "yaml") && p.file_name().is_none_or(|n| Some(n) != skip.map(std::ffi::OsStr::new)))
        .collect();
    paths.sort();
    paths
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(&p).with_context(|| format!("reading {}", p.display()))?;
            let f = serde_saphyr::from_str(&text).map_err(|e| anyhow::anyhow!("{}: {e}", p.display()))?;
            Ok((p, f))
        })
        .collect()
}
