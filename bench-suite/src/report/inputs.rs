//! Checks on the result files a report reads, before any is aggregated: a
//! cell's runs are seeds of one configuration, each run is read once, and
//! results whose experiment file has since changed are named.
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use super::aggregate::Key;
use crate::config::{Experiment, RunSpec};
use crate::results::{RunResult, RunTiming};

/// The spec with what tells seeds apart (the seed, and the id made of it) cleared.
fn without_seed(spec: &RunSpec) -> RunSpec {
    RunSpec { seed: 0, id: String::new(), ..spec.clone() }
}

/// The first top-level field in which two specs differ, for messages.
fn first_difference(a: &RunSpec, b: &RunSpec) -> String {
    let (a, b) = (serde_json::to_value(a).unwrap_or_default(), serde_json::to_value(b).unwrap_or_default());
    let (Some(a), Some(b)) = (a.as_object(), b.as_object()) else { return "the spec".into() };
    a.iter()
        .find(|(k, v)| b.get(*k) != Some(*v))
        .map_or_else(|| "the spec".into(), |(k, v)| format!("`{k}` ({v} against {})", b.get(k).cloned().unwrap_or_default()))
}

/// Fails where two result files hold one run, or where the runs of one table
/// cell (experiment, group, task, algorithm, regulariser, λ_T) differ in
/// anything but the seed: averaging two budgets or two sets of
/// hyperparameters as if they were seeds would print a number no run made.
pub fn check_cells(located: &[(PathBuf, RunResult)]) -> anyhow::Result<()> {
    let mut by_id: HashMap<(&str, &str), &PathBuf> = HashMap::new();
    let mut cells: BTreeMap<Key, (&PathBuf, RunSpec)> = BTreeMap::new();
    for (path, r) in located {
        let s = &r.spec;
        if let Some(other) = by_id.insert((s.experiment.as_str(), s.id.as_str()), path) {
            anyhow::bail!("{} and {} both hold run `{}` of experiment `{}`: keep one of them", other.display(), path.display(), s.id, s.experiment);
        }
        let key = Key::of(s);
        let bare = without_seed(s);
        match cells.get(&key) {
            Some((first, spec)) if *spec != bare => anyhow::bail!(
                "{} and {} are runs of one table cell ({}/{}: {} {} {} on {}) that differ in more than the seed, in {}: \
                 report them from separate --results folders",
                first.display(),
                path.display(),
                s.experiment,
                s.group,
                key.algorithm.name(),
                key.regulariser.name(),
                key.lambda_t,
                key.task,
                first_difference(spec, &bare)
            ),
            Some(_) => {}
            None => {
                cells.insert(key, (path, bare));
            }
        }
    }
    Ok(())
}

/// A line for each result whose run its experiment file no longer expands to
/// (under no profile, or under any of its profiles), or expands to with
/// another spec: the file has changed since the result was made.
pub fn stale_results(located: &[(PathBuf, RunResult)], experiments: &[Experiment]) -> Vec<String> {
    let mut expanded: HashMap<&str, (&Experiment, HashMap<String, Vec<RunSpec>>)> = HashMap::new();
    for exp in experiments {
        let mut by_id: HashMap<String, Vec<RunSpec>> = HashMap::new();
        let profiles = std::iter::once(None).chain(exp.file.profiles.keys().map(|p| Some(p.as_str())));
        for runs in profiles.filter_map(|p| exp.expand(p).ok()) {
            for r in runs {
                by_id.entry(r.id.clone()).or_default().push(r);
            }
        }
        expanded.insert(exp.file.experiment.as_str(), (exp, by_id));
    }
    let mut out = Vec::new();
    for (path, r) in located {
        let Some((exp, by_id)) = expanded.get(r.spec.experiment.as_str()) else {
            out.push(format!("{}: no experiment file names `{}`", path.display(), r.spec.experiment));
            continue;
        };
        match by_id.get(&r.spec.id) {
            None => out.push(format!("{}: {} no longer has run `{}` under any profile", path.display(), exp.path.display(), r.spec.id)),
            Some(specs) if !specs.contains(&r.spec) => out.push(format!(
                "{}: {} now expands run `{}` differently, in {}: the result is of the file as it was",
                path.display(),
                exp.path.display(),
                r.spec.id,
                first_difference(&r.spec, &specs[0])
            )),
            Some(_) => {}
        }
    }
    out
}

/// Fails where two experiment files share an `experiment:` name (their
/// results would be one folder's) or where two of them name a table or a
/// figure alike (one would overwrite the other's file).
pub fn check_experiment_names(experiments: &[Experiment]) -> anyhow::Result<()> {
    let mut seen: HashMap<(&str, &str), &Experiment> = HashMap::new();
    for exp in experiments {
        let names = std::iter::once(("experiment", exp.file.experiment.as_str()))
            .chain(exp.file.tables.iter().map(|t| ("table", t.name.as_str())))
            .chain(exp.file.figures.iter().map(|f| ("figure", f.name.as_str())));
        for (kind, name) in names {
            if let Some(other) = seen.insert((kind, name), exp)
                && !std::ptr::eq(other, exp)
            {
                anyhow::bail!("{} and {} both name the {kind} `{name}`: rename one", other.path.display(), exp.path.display());
            }
        }
    }
    Ok(())
}

/// The numerics a result was made with, as its timing sidecar records them:
/// results of one label give the same bits for the same spec; results of two
/// labels may not.
pub fn numerics(result: &RunResult, timing: Option<&RunTiming>) -> String {
    match timing.and_then(|t| t.machine.as_ref()) {
        None => MKL.into(),
        Some(m) if result.spec.task == envs::TaskId::CarRacing => format!("libtorch's CPU-dependent convolutions on {}", m.cpu),
        Some(m) => format!("the fixed-order kernels with libtorch {} ({} build) and MuJoCo {}", m.libtorch, m.libtorch_kernels, m.mujoco),
    }
}

/// Label of the runs made before the suite's own kernels ([`numerics`]).
const MKL: &str = "MKL's products (no machine fingerprint)";

/// A table's runs by [`numerics`] label: how many, and the first file of each.
type NumericsCount<'a> = BTreeMap<String, (usize, &'a PathBuf)>;

/// Per table of `experiments`, its runs counted by [`numerics`] label.
fn table_numerics<'a>(located: &'a [(PathBuf, RunResult)], experiments: &'a [Experiment]) -> Vec<(&'a str, NumericsCount<'a>)> {
    let labelled: Vec<(&PathBuf, &RunResult, String)> =
        located.iter().map(|(path, r)| (path, r, numerics(r, crate::results::load_timing(path).as_ref()))).collect();
    let mut out = Vec::new();
    for exp in experiments {
        for table in &exp.file.tables {
            let groups: Vec<&str> = std::iter::once(&table.group).chain(&table.more_groups).chain(&table.column_groups).map(String::as_str).collect();
            let mut kinds = NumericsCount::new();
            for (path, r, label) in &labelled {
                let shown = table.algorithms.as_ref().is_none_or(|a| a.contains(&r.spec.algorithm.kind()));
                if r.spec.experiment == exp.file.experiment && groups.contains(&r.spec.group.as_str()) && shown {
                    kinds.entry(label.clone()).or_insert((0, path)).0 += 1;
                }
            }
            out.push((table.name.as_str(), kinds));
        }
    }
    out
}

/// A line for each table whose runs were made by different numerics, naming
/// a file of each (relative to `results`): such a table sets side by side
/// numbers that no single build reproduces together.
pub fn mixed_numerics(located: &[(PathBuf, RunResult)], experiments: &[Experiment], results: &Path) -> Vec<String> {
    table_numerics(located, experiments)
        .into_iter()
        .filter(|(_, kinds)| kinds.len() > 1)
        .map(|(table, kinds)| {
            let each: Vec<String> = kinds
                .iter()
                .map(|(label, (n, path))| format!("{n} runs by {label} (e.g. `{}`)", path.strip_prefix(results).unwrap_or(path).display()))
                .collect();
            format!("table `{table}` mixes numerics: {}", each.join("; "))
        })
        .collect()
}

/// Each table with runs made by MKL's products, as "`name` (k of n runs)":
/// numbers that reproduce only on a machine like the one that made them.
pub fn tables_with_mkl_runs(located: &[(PathBuf, RunResult)], experiments: &[Experiment]) -> Vec<String> {
    table_numerics(located, experiments)
        .into_iter()
        .filter_map(|(table, kinds)| {
            let (mkl, _) = kinds.get(MKL)?;
            Some(format!("`{table}` ({mkl} of {} runs)", kinds.values().map(|(n, _)| n).sum::<usize>()))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nn::isa::Fingerprint;
    use crate::results::EvalPoint;

    #[test]
    fn a_table_of_runs_made_by_two_numerics_is_named_with_a_file_of_each() {
        let yaml = "experiment: e\ngroups:\n  g:\n    tasks: [reacher_easy]\n    algorithms: [sac]\n    regularisers: [vanilla]\n    seeds: [0, 1, 2]\n\
                    tables:\n  - {name: t, caption: c, group: g, metric: score, higher_is_better: true}\n";
        let exp = Experiment::parse(Path::new("e.yaml"), yaml).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let eval = EvalPoint { step: 1, return_mean: 1.0, return_std: 0.0, fluctuation: 0.0, smoothness: 0.0, returns: vec![1.0] };
        let located = |fingerprints: [bool; 3]| -> Vec<(PathBuf, RunResult)> {
            exp.expand(None)
                .unwrap()
                .into_iter()
                .zip(fingerprints)
                .map(|(spec, fingerprinted)| {
                    let r = RunResult::of_curve(spec, vec![eval.clone()], eval.clone());
                    let timing = RunTiming { wall_seconds: 1.0, steps_per_second: 1.0, machine: fingerprinted.then(Fingerprint::here), phases: None };
                    (crate::results::save(dir.path(), &r, &timing).unwrap(), r)
                })
                .collect()
        };
        assert!(mixed_numerics(&located([true, true, true]), std::slice::from_ref(&exp), dir.path()).is_empty());
        let lines = mixed_numerics(&located([true, false, true]), std::slice::from_ref(&exp), dir.path());
        assert_eq!(lines.len(), 1, "{lines:?}");
        assert!(lines[0].starts_with("table `t` mixes numerics:"), "{}", lines[0]);
        assert!(lines[0].contains("1 runs by MKL's products (no machine fingerprint) (e.g. `e/g-reacher_easy-sac-vanilla-s1.json`)"), "{}", lines[0]);
        assert!(lines[0].contains("2 runs by the fixed-order kernels with libtorch"), "{}", lines[0]);
        // Every table with an MKL-made run is named with its count, mixed or not.
        assert_eq!(tables_with_mkl_runs(&located([true, false, true]), std::slice::from_ref(&exp)), ["`t` (1 of 3 runs)"]);
        assert_eq!(tables_with_mkl_runs(&located([false, false, false]), std::slice::from_ref(&exp)), ["`t` (3 of 3 runs)"]);
        assert!(tables_with_mkl_runs(&located([true, true, true]), std::slice::from_ref(&exp)).is_empty());
    }
}
