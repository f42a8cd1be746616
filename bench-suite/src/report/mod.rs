//! Reports: tables (LaTeX and Markdown) and figures from saved result files,
//! beside the paper's own numbers (`reports/paper/*.yaml`).
//!
//! Raw data first: everything here reads result files only, so reports can
//! be remade at any time without rerunning anything.
pub mod aggregate;
pub mod bolding;
pub mod claims;
pub mod collapse;
mod comparisons;
mod document;
pub mod figures;
mod fluctuation_scale;
pub mod inputs;
pub mod labels;
pub mod paper;
pub mod references;
pub mod stats;
pub mod table;
mod tables;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::Context;

use crate::config::{Experiment, RunSpec, TableSpec};
use crate::results::{self, RunResult};
pub use labels::{short_label, task_label};
pub use paper::{CLAIMS_FILE, PaperFile, PaperValue, load_paper};

/// Where a report reads from and writes to.
pub struct ReportPaths {
    /// Result files (searched recursively).
    pub results: PathBuf,
    /// Experiment files (`*.yaml`).
    pub experiments: PathBuf,
    /// The paper's numbers.
    pub paper: PathBuf,
    /// Published reference scores ([`references`]).
    pub references: PathBuf,
    /// Output: `tables/`, `figures/` and `README.md` go here.
    pub out: PathBuf,
}

/// What a report wrote.
#[derive(Debug, Default)]
pub struct ReportSummary {
    /// Files written.
    pub written: Vec<PathBuf>,
    /// Result files read.
    pub runs: usize,
}
use comparisons::{build_aggregate_table, build_improvement_table, build_leaderboard};
use document::{Document, REPORT_TEX, figure_caption, legend, settings_summary};
use tables::{TableData, build_lambda_table, build_table};

/// Loads every experiment file in `dir`, in name order.
pub fn load_experiments(dir: &Path) -> anyhow::Result<Vec<Experiment>> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("reading experiments folder {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "yaml" || e == "yml"))
        .collect();
    paths.sort();
    paths.iter().map(|p| Experiment::load(p).map_err(anyhow::Error::from)).collect()
}

/// The training budget and the loss form of a claim's cells (the table's
/// groups and the claim's `regularised_group`), read from each group's runs,
/// or, for a group with none yet, from the runs the experiment plans for it
/// under the profiles that name it (a dedicated budget such as walker-run's
/// 500k steps), so that a line with no numbers still says at which budget
/// and in which form it will be read.
fn claim_cells(exp: &Experiment, spec: &TableSpec, regularised: Option<&str>, runs: &[&RunResult]) -> (String, String) {
    let groups: Vec<&str> = std::iter::once(spec.group.as_str()).chain(spec.more_groups.iter().map(String::as_str)).chain(regularised).collect();
    let in_group = |s: &RunSpec, g: &str| s.experiment == exp.file.experiment && s.group == g;
    let planned: Vec<RunSpec> = groups.iter().filter(|g| !runs.iter().any(|r| in_group(&r.spec, g))).flat_map(|g| planned_runs(exp, g)).collect();
    let specs: Vec<&RunSpec> = runs.iter().map(|r| &r.spec).filter(|s| groups.iter().any(|g| in_group(s, g))).chain(&planned).collect();
    budget_and_form(&specs, regularised.unwrap_or(&spec.group))
}

/// The runs of `group` under the profiles that name it.
fn planned_runs(exp: &Experiment, group: &str) -> Vec<RunSpec> {
    exp.file
        .profiles
        .iter()
        .filter(|(_, p)| p.groups.as_ref().is_some_and(|names| names.iter().any(|n| n.value == group)))
        .filter_map(|(name, _)| exp.expand(Some(name)).ok())
        .flatten()
        .filter(|s| s.group == group)
        .collect()
}

/// The budgets of `specs` in words, and the loss forms of those in `form_group`.
fn budget_and_form(specs: &[&RunSpec], form_group: &str) -> (String, String) {
    use crate::regularisers::RegulariserConfig;
    let mut steps: Vec<u64> = specs.iter().map(|s| s.steps).collect();
    steps.sort_unstable();
    steps.dedup();
    let budget = tables::in_words(&steps.into_iter().map(tables::steps_text).collect::<Vec<_>>());
    let word = |v: serde_json::Value| v.as_str().unwrap_or_default().to_owned();
    let forms = |caps: bool| -> Vec<String> {
        let mut v: Vec<String> = specs
            .iter()
            .filter(|s| s.group == form_group)
            .filter_map(|s| match &s.regulariser {
                RegulariserConfig::Caps(c) if caps => Some(word(serde_json::json!(c.reduction))),
                RegulariserConfig::GradCaps(g) if !caps => Some(word(serde_json::json!(g.reduction))),
                _ => None,
            })
            .collect();
        v.sort();
        v.dedup();
        v
    };
    let (caps, grad_caps) = (forms(true).join(" and "), forms(false).join(" and "));
    let form = match (caps.as_str(), grad_caps.as_str()) {
        ("", "") => "–".to_owned(),
        (c, g) if c == g || g.is_empty() => c.to_owned(),
        ("", g) => g.to_owned(),
        (c, g) => format!("CAPS {c}, Grad-CAPS {g}"),
    };
    (budget, form)
}

/// Writes tables, figures and `README.md` under `paths.out`.
pub fn make_report(paths: &ReportPaths) -> anyhow::Result<ReportSummary> {
    anyhow::ensure!(paths.results.is_dir(), "no results to report on: {} is not a folder (run `bench-suite run` first)", paths.results.display());
    // A file that does not parse is named with its error, as it is: the folder is there.
    let located = results::load_all_located(&paths.results)?;
    anyhow::ensure!(!located.is_empty(), "no result files under {}: nothing to report (run `bench-suite run` first)", paths.results.display());
    inputs::check_cells(&located)?;
    let experiments = load_experiments(&paths.experiments)?;
    inputs::check_experiment_names(&experiments)?;
    for warning in inputs::stale_results(&located, &experiments) {
        tracing::warn!("{warning}");
    }
    let mixed = inputs::mixed_numerics(&located, &experiments, &paths.results);
    let with_mkl = inputs::tables_with_mkl_runs(&located, &experiments);
    for warning in &mixed {
        tracing::warn!("{warning}");
    }
    let runs: Vec<RunResult> = located.into_iter().map(|(_, r)| r).collect();
    let paper_files = load_paper(&paths.paper)?;
    let paper: Vec<&PaperValue> = paper_files.iter().flat_map(|f| &f.values).collect();
    let reference_files = references::load(&paths.references)?;
    let published = references::all(&reference_files);
    let (aggs, samples) = aggregate::cells(&runs)?;
    let all_runs: Vec<&RunResult> = runs.iter().collect();
    let failures = results::load_failures(&paths.results);
    let data = TableData { aggregates: &aggs, samples: &samples, runs: &all_runs, failures: &failures };
    let mut summary = ReportSummary { runs: runs.len(), ..Default::default() };

    let tables_dir = paths.out.join("tables");
    let figures_dir = paths.out.join("figures");
    std::fs::create_dir_all(&tables_dir)?;
    std::fs::create_dir_all(&figures_dir)?;
    figures::register_font()?;

    let mut md = format!("# Reproduced results\n\nGenerated by `bench-suite report` from the result files; do not edit by hand.\n{}\n\n", legend());
    if !with_mkl.is_empty() {
        md += &format!(
            "**Made with MKL's products.** These tables hold runs whose timing sidecars have no machine fingerprint: they were made \
             with MKL's products before the suite's own kernels and reproduce only on a machine like the one that made them \
             (`bench-suite verify` does not rerun them; `scripts/rerun-unportable.sh` reruns them with this build): {}.\n\n",
            with_mkl.join(", ")
        );
    }
    if !mixed.is_empty() {
        md += "**Mixed numerics.** These tables set side by side runs made by different numerics (the timing sidecars' machine fingerprints), which no single build reproduces together; `bench-suite verify` reruns the ones this build can:\n\n";
        md += &mixed.iter().map(|m| format!("- {m}\n")).collect::<String>();
        md += "\n";
    }
    let claims_path = paths.paper.join(CLAIMS_FILE);
    let claims = claims::load(&claims_path)?;
    let specs: Vec<(&Experiment, &TableSpec)> = experiments.iter().flat_map(|e| e.file.tables.iter().map(move |t| (e, t))).collect();
    let mut doc = Document::default();
    let mut audit_cells = None;
    if !claims.is_empty() {
        let describe = |exp: &Experiment, spec: &TableSpec, regularised: Option<&str>| claim_cells(exp, spec, regularised, &all_runs);
        let (summary, audit, cells) = claims::audit(&claims, &specs, &paper, &samples, &describe).with_context(|| claims_path.display().to_string())?;
        md += &summary.markdown();
        doc.text_table(&summary);
        md += &audit.markdown();
        doc.text_table(&audit);
        audit_cells = Some(cells);
    }
    if paper.iter().any(|v| v.bold) {
        let ranking = |table: &str| specs.iter().find(|(_, s)| s.name == table).map(|(_, s)| (s.higher_is_better, s.metric));
        let found = bolding::check(&paper, &ranking);
        let section = bolding::section(&found, &|r| short_label(r).to_owned(), &task_label);
        md += &section.markdown();
        doc.text_table(&section);
    }
    let mut by_exp: BTreeMap<&str, Vec<&RunResult>> = BTreeMap::new();
    for r in &runs {
        by_exp.entry(r.spec.experiment.as_str()).or_default().push(r);
    }
    for exp in &experiments {
        let Some(exp_runs) = by_exp.get(exp.file.experiment.as_str()) else { continue };
        let title = exp.file.title.as_deref().unwrap_or(&exp.file.experiment);
        md += &format!("## {title}\n\n{}\n\n", exp.file.description.trim());
        doc.section(title, exp.file.description.trim());
        md += &settings_summary(exp_runs);
        for spec in &exp.file.tables {
            let group = tables::table_group(exp.file.groups.get(&spec.group).expect("validated"), spec);
            if !exp_runs.iter().any(|r| r.spec.group == spec.group) {
                continue;
            }
            let t = if spec.by_lambda_t { build_lambda_table(exp, spec, &group, &data) } else { build_table(exp, spec, &data, &paper) };
            doc.table(&tables_dir, &spec.name, &t, &mut md, &mut summary.written)?;
            if let Some(t) = build_aggregate_table(exp, spec, &data) {
                doc.table(&tables_dir, &format!("{}_aggregate", spec.name), &t, &mut md, &mut summary.written)?;
            }
            if let Some(t) = build_leaderboard(exp, spec, &data) {
                doc.table(&tables_dir, &format!("{}_leaderboard", spec.name), &t, &mut md, &mut summary.written)?;
            }
            if let Some(t) = (!spec.by_lambda_t).then(|| build_improvement_table(exp, spec, &data)).flatten() {
                doc.table(&tables_dir, &format!("{}_improvement", spec.name), &t, &mut md, &mut summary.written)?;
            }
        }
        for fig in &exp.file.figures {
            let group_runs: Vec<&RunResult> = exp_runs
                .iter()
                .copied()
                .filter(|r| r.spec.group == fig.group || fig.more_groups.contains(&r.spec.group))
                .filter(|r| fig.tasks.as_ref().is_none_or(|t| t.contains(&r.spec.task)))
                .filter(|r| fig.algorithms.as_ref().is_none_or(|a| a.contains(&r.spec.algorithm.kind())))
                .collect();
            if group_runs.is_empty() {
                continue;
            }
            let written = figures::draw(fig, &group_runs, &published, &figures_dir)?;
            for w in &written {
                summary.written.push(w.clone());
            }
            let caption = figure_caption(exp, fig, &group_runs);
            md += &format!("![{0}](figures/{0}.png)\n\n*{1}* (`figures/{0}.png`, `figures/{0}.svg`)\n\n", fig.name, caption);
            doc.figure(&fig.name, &caption);
        }
    }
    if let Some(scale) = fluctuation_scale::table(&experiments, &paper, &all_runs) {
        md += &scale.markdown();
        doc.text_table(&scale);
    }
    if !published.is_empty() {
        let comparisons = references::compare(&published, &all_runs);
        let title = "Against published references";
        md += &format!("## {title}\n\n");
        doc.section(title, "Our Vanilla runs beside other papers' numbers for the same algorithm and task (reports/reference/).");
        let group_label = |experiment: &str, group: &str| {
            let defined = experiments.iter().find(|e| e.file.experiment == experiment).and_then(|e| e.file.groups.get(group));
            defined.and_then(|g| g.label.clone()).unwrap_or_else(|| group.to_string())
        };
        doc.table(&tables_dir, "published_references", &references::table(&comparisons, &group_label), &mut md, &mut summary.written)?;
        md += &references::markdown(&reference_files, &comparisons, &group_label);
    }
    // The appendix: every cell behind the audit's verdicts.
    if let Some(cells) = &audit_cells {
        md += &cells.markdown();
        doc.text_table(cells);
    }
    if !failures.is_empty() {
        md +=
            "## Failed runs\n\nRuns that stopped without a result (their cells say how many); `bench-suite run` retries them.\n\n| run | reason |\n|---|---|\n";
        for f in &failures {
            md += &format!("| {}/{} | {} |\n", f.spec.experiment, f.spec.id, f.reason.lines().next().unwrap_or_default().replace('|', "\\|"));
        }
        md += "\n";
    }
    let readme = paths.out.join("README.md");
    results::write_atomic(&readme, md.as_bytes())?;
    summary.written.push(readme);
    let tex = paths.out.join(REPORT_TEX);
    results::write_atomic(&tex, doc.finish().as_bytes())?;
    summary.written.push(tex);
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use std::collections::HashMap;

    use super::aggregate::{Aggregate, Key, Samples, Stat};
    use super::paper::PaperValue;
    use super::table::Table;
    use super::*;
    use crate::agents::AlgorithmKind;
    use crate::regularisers::RegulariserKind;
    use crate::report::aggregate::LambdaT;
    use envs::TaskId;

    /// One cell: regulariser, task, per-seed (score, fluctuation).
    type CellRuns<'a> = (RegulariserKind, TaskId, &'a [(f64, f64)]);

    /// Aggregates and samples of `cells` in experiment `e`, group `g`.
    fn table_data(cells: &[CellRuns<'_>]) -> (HashMap<Key, Aggregate>, HashMap<Key, Samples>) {
        let mut aggs = HashMap::new();
        let mut samples = HashMap::new();
        for (reg, task, runs) in cells {
            let key = Key {
                experiment: "e".into(),
                group: "g".into(),
                task: *task,
                algorithm: AlgorithmKind::Sac,
                regulariser: *reg,
                lambda_t: LambdaT::of((*reg != RegulariserKind::Vanilla).then_some(1.0)),
            };
            let stat = |v: &[f64]| {
                let mean = v.iter().sum::<f64>() / v.len() as f64;
                Stat { mean, std: (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / v.len() as f64).sqrt(), n: v.len() as u32 }
            };
            let score: Vec<f64> = runs.iter().map(|r| r.0).collect();
            let fluctuation: Vec<f64> = runs.iter().map(|r| r.1).collect();
            aggs.insert(
                key.clone(),
                Aggregate {
                    score: stat(&score),
                    fluctuation: stat(&fluctuation),
                    smoothness: stat(&score),
                    score_on_fresh_seeds: stat(&score),
                    final_score: stat(&score),
                },
            );
            samples.insert(key, Samples { seeds: (0..runs.len() as u64).collect(), score, fluctuation, ..Default::default() });
        }
        (aggs, samples)
    }

    /// A claim's line names the budget and loss form of its cells' runs; for a
    /// group with none yet, those its profile plans (here 500k steps, the
    /// squared form), not a blank.
    #[test]
    fn a_claim_line_reads_its_budget_and_form_from_its_runs_or_else_from_its_profile() {
        let yaml = "experiment: e\ndefaults: {steps: 20000}\ngroups:\n  g:\n    tasks: [wave_square]\n    algorithms: [sac]\n    regularisers: [vanilla, grad_caps]\n    seeds: [0]\n  \
                    long:\n    only_in: [long]\n    tasks: [wave_square]\n    algorithms: [sac]\n    regularisers: [vanilla, grad_caps]\n    seeds: [0]\n    \
                    settings: {grad_caps: {lambda_t: 1.0, reduction: squared}}\nprofiles:\n  long: {groups: [long], steps: 500000}\n\
                    tables:\n  - {name: t, caption: c, group: g, metric: score, higher_is_better: true}\n  - {name: u, caption: c, group: long, metric: score, higher_is_better: true}\n";
        let exp = Experiment::parse(Path::new("e.yaml"), yaml).unwrap();
        let table = |name: &str| exp.file.tables.iter().find(|t| t.name == name).unwrap().clone();
        let result = |spec: RunSpec| RunResult {
            format: results::RESULT_FORMAT,
            spec,
            curve: Vec::new(),
            best: results::EvalPoint { step: 0, return_mean: 0.0, return_std: 0.0, fluctuation: 0.0, smoothness: 0.0, returns: Vec::new() },
            best_on_fresh_seeds: None,
            trajectories: Vec::new(),
            train_returns: Vec::new(),
            learner: Vec::new(),
        };
        let done: Vec<RunResult> = exp.expand(None).unwrap().into_iter().map(result).collect();
        let runs: Vec<&RunResult> = done.iter().collect();
        assert_eq!(claim_cells(&exp, &table("t"), None, &runs), ("20k".to_owned(), "norm".to_owned()));
        assert_eq!(claim_cells(&exp, &table("u"), None, &runs), ("500k".to_owned(), "squared".to_owned()));
        assert_eq!(claim_cells(&exp, &table("t"), Some("long"), &runs), ("20k and 500k".to_owned(), "squared".to_owned()));
    }

    #[test]
    fn few_seeds_show_no_interval_and_collapsed_runs_are_marked_and_never_win_smoothness() {
        let yaml = "experiment: e\ngroups:\n  g:\n    tasks: [walker_run, reacher_easy]\n    algorithms: [sac]\n    regularisers: [vanilla, caps, grad_caps]\n    seeds: [0, 1, 2]\n\
                    tables:\n  - {name: f, caption: c, group: g, metric: fluctuation, higher_is_better: false}\n  - {name: r, caption: c, group: g, metric: score, higher_is_better: true, decimals: 1}\n";
        let exp = Experiment::parse(Path::new("e.yaml"), yaml).unwrap();
        let (aggs, samples) = table_data(&[
            // walker-run: Vanilla moves; CAPS holds one action on the floor (all three runs); Grad-CAPS has one seed.
            (RegulariserKind::Vanilla, TaskId::WalkerRun, &[(275.4, 0.915), (372.3, 1.082), (421.4, 0.931)]),
            (RegulariserKind::Caps, TaskId::WalkerRun, &[(37.8, 1e-5), (37.7, 8.7e-4), (41.2, 1.04e-3)]),
            (RegulariserKind::GradCaps, TaskId::WalkerRun, &[(300.0, 0.5)]),
            // reacher-easy: all three move; CAPS is the smoothest, told apart.
            (RegulariserKind::Vanilla, TaskId::ReacherEasy, &[(788.0, 0.0061), (672.1, 0.0064), (870.9, 0.0067)]),
            (RegulariserKind::Caps, TaskId::ReacherEasy, &[(977.2, 0.0040), (786.8, 0.0041), (877.2, 0.0042)]),
            (RegulariserKind::GradCaps, TaskId::ReacherEasy, &[(879.4, 0.0055), (886.0, 0.0056), (784.8, 0.0057)]),
        ]);
        let data = TableData { aggregates: &aggs, samples: &samples, runs: &[], failures: &[] };
        let cells = |t: &Table| -> Vec<Vec<(String, bool, bool)>> {
            t.sections.iter().flatten().map(|(_, c)| c.iter().map(|c| (c.text.clone(), c.bold, c.tied)).collect()).collect()
        };
        let fluctuation = build_table(&exp, &exp.file.tables[0], &data, &[]);
        let f = cells(&fluctuation);
        // Walker: CAPS has the lowest fluctuation, but collapsed: marked, not ranked; Grad-CAPS's one seed: no interval, not ranked.
        assert!(f[1][0].0.ends_with(" ‡3") && !f[1][0].1 && !f[1][0].2, "{:?}", f[1][0]);
        assert_eq!(f[2][0], ("0.50".to_string(), false, false));
        assert!(!f[0][0].1 && !f[0][0].2, "Vanilla alone in the ranking is not bold: {:?}", f[0][0]);
        // Reacher: nothing collapsed (rewards are high); CAPS is bold.
        assert!(f[1][1].1 && !f[1][1].0.contains('‡'), "{:?}", f[1][1]);
        // In the reward table the collapse is marked too, and ranks as a reward.
        let reward = cells(&build_table(&exp, &exp.file.tables[1], &data, &[]));
        assert!(reward[1][0].0.ends_with(" ‡3"), "{:?}", reward[1][0]);
        // Probability of improvement of fluctuation: no number where a side collapsed or has one seed.
        let p = build_improvement_table(&exp, &exp.file.tables[0], &data).unwrap();
        let rows: Vec<(String, Vec<String>)> = p.sections.iter().flatten().map(|(l, c)| (l.clone(), c.iter().map(|c| c.text.clone()).collect())).collect();
        let row = |label: &str| rows.iter().find(|(l, _)| l == label).map(|(_, c)| c.clone()).unwrap();
        assert_eq!(row("P(Grad-CAPS better than CAPS)")[0], "– (< 3 seeds)");
        assert_eq!(row("P(Grad-CAPS better than Vanilla)")[0], "– (< 3 seeds)");
        assert_eq!(row("P(CAPS better than Vanilla)")[0], "– (collapsed)");
        assert!(row("P(CAPS better than Vanilla)")[1].starts_with("1.00 ["), "{:?}", row("P(CAPS better than Vanilla)"));
        // "all tasks" needs every task.
        assert_eq!(row("P(CAPS better than Vanilla)")[2], "–");
    }

    /// Three seeds of SAC and TD3 × walker-run and reacher-easy × Vanilla and
    /// Grad-CAPS in experiment `e`, group `g`: score `value(algorithm, task,
    /// regulariser, seed)` (indices in that order), fluctuation 0.5.
    fn two_algorithm_samples(value: impl Fn(usize, usize, usize, usize) -> f64) -> HashMap<Key, Samples> {
        let mut samples = HashMap::new();
        for (a, alg) in [AlgorithmKind::Sac, AlgorithmKind::Td3].into_iter().enumerate() {
            for (t, task) in [TaskId::WalkerRun, TaskId::ReacherEasy].into_iter().enumerate() {
                for (r, reg) in [RegulariserKind::Vanilla, RegulariserKind::GradCaps].into_iter().enumerate() {
                    let key = Key {
                        experiment: "e".into(),
                        group: "g".into(),
                        task,
                        algorithm: alg,
                        regulariser: reg,
                        lambda_t: LambdaT::of((r == 1).then_some(1.0)),
                    };
                    let score: Vec<f64> = (0..3).map(|s| value(a, t, r, s)).collect();
                    samples.insert(key, Samples { seeds: vec![0, 1, 2], score, fluctuation: vec![0.5; 3], ..Default::default() });
                }
            }
        }
        samples
    }

    #[test]
    fn aggregates_and_improvements_cover_every_algorithm_task_cell_at_once() {
        let yaml = "experiment: e\ngroups:\n  g:\n    tasks: [walker_run, reacher_easy]\n    algorithms: [sac, td3]\n    regularisers: [vanilla, grad_caps]\n    seeds: [0, 1, 2]\n\
                    tables:\n  - {name: r, caption: c, group: g, metric: score, higher_is_better: true, aggregate_normaliser: 0.001}\n";
        let exp = Experiment::parse(Path::new("e.yaml"), yaml).unwrap();
        // Grad-CAPS above Vanilla in every cell; TD3 on reacher has no Grad-CAPS runs at first.
        let value = |alg: usize, task: usize, reg: usize, seed: usize| (100 * (1 + alg) + 10 * task + 500 * reg + seed) as f64;
        let mut samples = two_algorithm_samples(value);
        let td3_reacher_gc = samples
            .keys()
            .find(|k| k.algorithm == AlgorithmKind::Td3 && k.task == TaskId::ReacherEasy && k.regulariser == RegulariserKind::GradCaps)
            .cloned()
            .unwrap();
        let full = samples.clone();
        samples.remove(&td3_reacher_gc);
        let aggs = HashMap::new();
        let spec = &exp.file.tables[0];
        let rows = |t: &Table| -> Vec<(String, Vec<String>)> {
            t.sections.iter().flatten().map(|(l, c)| (l.clone(), c.iter().map(|c| c.text.clone()).collect())).collect()
        };
        let partial = TableData { aggregates: &aggs, samples: &samples, runs: &[], failures: &[] };
        // Without TD3's Grad-CAPS reacher cell: no "all algorithms" row for Grad-CAPS, and the pair's all-cell column is empty.
        let agg = rows(&build_aggregate_table(&exp, spec, &partial).unwrap());
        assert!(agg.iter().any(|(l, _)| l == "all algorithms - Vanilla") && !agg.iter().any(|(l, _)| l == "all algorithms - Grad-CAPS"), "{agg:?}");
        let p = rows(&build_improvement_table(&exp, spec, &partial).unwrap());
        let all = p.iter().find(|(l, _)| l == "all algorithms: P(Grad-CAPS better than Vanilla)").map(|(_, c)| c.clone()).unwrap();
        assert_eq!((all[0].as_str(), all[1].as_str(), all[2].as_str()), ("1.00 [1.00, 1.00]", "–", "–"), "{all:?}");
        // With every cell: the mean over the 12 runs of each side, × 0.001, and P = 1 over all four cells.
        let data = TableData { aggregates: &aggs, samples: &full, runs: &[], failures: &[] };
        let agg = rows(&build_aggregate_table(&exp, spec, &data).unwrap());
        let vanilla = agg.iter().find(|(l, _)| l == "all algorithms - Vanilla").map(|(_, c)| c.clone()).unwrap();
        let mean: f64 = (0..2).flat_map(|a| (0..2).flat_map(move |t| (0..3).map(move |s| value(a, t, 0, s)))).sum::<f64>() / 12.0 * 0.001;
        assert!(vanilla[1].starts_with(&format!("{mean:.3} [")), "{vanilla:?} against {mean}");
        // Every value is below 1: the optimality gap is 1 − the mean.
        assert!(vanilla[2].starts_with(&format!("{:.3} [", 1.0 - mean)), "{vanilla:?} against {}", 1.0 - mean);
        let p = rows(&build_improvement_table(&exp, spec, &data).unwrap());
        let all = p.iter().find(|(l, _)| l == "all algorithms: P(Grad-CAPS better than Vanilla)").map(|(_, c)| c.clone()).unwrap();
        assert_eq!(all, vec!["1.00 [1.00, 1.00]"; 3]);
    }

    #[test]
    fn a_table_filtered_to_one_algorithm_shows_only_its_rows_from_the_grids_runs() {
        let yaml = "experiment: e\ngroups:\n  g:\n    tasks: [walker_run, reacher_easy]\n    algorithms: [sac, td3]\n    regularisers: [vanilla, grad_caps]\n    seeds: [0, 1, 2]\n\
                    tables:\n  - {name: all, caption: c, group: g, metric: score, higher_is_better: true, aggregate_normaliser: 0.001}\n\
                    \x20 - {name: sac_rows, caption: c, group: g, algorithms: [sac], metric: score, higher_is_better: true, aggregate_normaliser: 0.001}\n";
        let exp = Experiment::parse(Path::new("e.yaml"), yaml).unwrap();
        // TD3's runs score far above SAC's, so that a TD3 row or value leaking into SAC's table would show.
        let value = |alg: usize, task: usize, reg: usize, seed: usize| 100.0 + 800.0 * alg as f64 + 10.0 * task as f64 + 50.0 * reg as f64 + seed as f64;
        let samples = two_algorithm_samples(value);
        let aggs: HashMap<Key, Aggregate> = samples
            .iter()
            .map(|(k, s)| {
                let stat = Stat { mean: s.score.iter().sum::<f64>() / 3.0, std: 1.0, n: 3 };
                (k.clone(), Aggregate { score: stat, fluctuation: stat, smoothness: stat, score_on_fresh_seeds: stat, final_score: stat })
            })
            .collect();
        let data = TableData { aggregates: &aggs, samples: &samples, runs: &[], failures: &[] };
        let labels = |t: &Table| -> Vec<String> { t.sections.iter().flatten().map(|(l, _)| l.clone()).collect() };
        let (all, sac) = (&exp.file.tables[0], &exp.file.tables[1]);
        assert_eq!(labels(&build_table(&exp, all, &data, &[])), ["SAC - Vanilla", "SAC - Grad-CAPS", "TD3 - Vanilla", "TD3 - Grad-CAPS"]);
        // One algorithm's rows are labelled by the regulariser alone, and hold SAC's means.
        let table = build_table(&exp, sac, &data, &[]);
        assert_eq!(labels(&table), ["Vanilla", "Grad-CAPS"]);
        let walker_vanilla = &table.sections[0][0].1[0].text;
        assert!(walker_vanilla.starts_with("101.0"), "SAC's walker-run Vanilla mean is (100 + 101 + 102) / 3: {walker_vanilla}");
        // Its aggregate has SAC's rows and no row over all algorithms; the improvement table, SAC's pair alone.
        let agg = labels(&build_aggregate_table(&exp, sac, &data).unwrap());
        assert!(!agg.iter().any(|l| l.contains("all algorithms") || l.contains("TD3")), "{agg:?}");
        let improvement = labels(&build_improvement_table(&exp, sac, &data).unwrap());
        assert!(!improvement.iter().any(|l| l.contains("all algorithms") || l.contains("TD3")), "{improvement:?}");

        // With a further group (another constant) and the paper's numbers: the paper's cell stands
        // beside the table's own group's row, not beside the further group's.
        let yaml = format!(
            "{}  h: {{tasks: [walker_run, reacher_easy], algorithms: [sac], regularisers: [grad_caps], seeds: [0, 1, 2], label: other}}\n\
             tables:\n  - {{name: t, caption: c, group: g, algorithms: [sac], more_groups: [h], paper_table: p, metric: score, higher_is_better: true}}\n",
            yaml.split("tables:").next().unwrap()
        );
        let exp = Experiment::parse(Path::new("e.yaml"), &yaml).unwrap();
        let further =
            |k: &Key| (k.algorithm == AlgorithmKind::Sac && k.regulariser == RegulariserKind::GradCaps).then(|| Key { group: "h".into(), ..k.clone() });
        let mut aggs = aggs.clone();
        aggs.extend(aggs.clone().iter().filter_map(|(k, a)| further(k).map(|k| (k, a.clone()))));
        let mut samples = samples.clone();
        samples.extend(samples.clone().iter().filter_map(|(k, s)| further(k).map(|k| (k, s.clone()))));
        let data = TableData { aggregates: &aggs, samples: &samples, runs: &[], failures: &[] };
        let paper = PaperValue {
            table: "p".into(),
            task: "walker_run".into(),
            algorithm: "sac".into(),
            regulariser: "grad_caps".into(),
            mean: 555.0,
            std: None,
            bold: false,
        };
        let table = build_table(&exp, &exp.file.tables[0], &data, &[&paper]);
        let paper_cell = |section: usize, row: usize| table.sections[section][row].1[1].text.clone();
        assert_eq!((paper_cell(0, 1), paper_cell(1, 0)), ("555.00".to_string(), "–".to_string()), "{:?}", table.sections);
    }

    #[test]
    fn the_leaderboard_gives_each_method_its_iqm_its_probabilities_over_vanilla_and_its_cost() {
        let yaml = "experiment: e\ngroups:\n  g:\n    tasks: [walker_run, reacher_easy]\n    algorithms: [sac]\n    regularisers: [vanilla, l2c2]\n    seeds: [0, 1, 2]\n\
                    tables:\n  - {name: r, caption: c, group: g, metric: score, higher_is_better: true, aggregate_normaliser: 0.001, leaderboard: true}\n";
        let exp = Experiment::parse(Path::new("e.yaml"), yaml).unwrap();
        let specs = exp.expand(None).unwrap();
        // L2C2 scores above Vanilla on every seed of both tasks, and fluctuates more; its Sm is the same.
        let mut samples = HashMap::new();
        for spec in &specs {
            let l2c2 = spec.regulariser.kind() == RegulariserKind::L2c2;
            let score: Vec<f64> = (0..3).map(|s| 500.0 + if l2c2 { 100.0 } else { 0.0 } + s as f64).collect();
            let fluctuation = vec![if l2c2 { 0.5 } else { 0.2 }; 3];
            samples.entry(Key::of(spec)).or_insert(Samples { seeds: vec![0, 1, 2], score, fluctuation, smoothness: vec![1.0; 3], ..Default::default() });
        }
        let results: Vec<crate::results::RunResult> = specs
            .iter()
            .map(|spec| {
                let e = crate::results::EvalPoint { step: 1, return_mean: 0.0, return_std: 0.0, fluctuation: 0.0, smoothness: 0.0, returns: vec![] };
                crate::results::RunResult::of_curve(spec.clone(), vec![e.clone()], e)
            })
            .collect();
        let runs: Vec<&crate::results::RunResult> = results.iter().collect();
        let aggs = HashMap::new();
        let data = TableData { aggregates: &aggs, samples: &samples, runs: &runs, failures: &[] };
        let t = build_leaderboard(&exp, &exp.file.tables[0], &data).unwrap();
        let rows: Vec<(String, Vec<String>)> = t.sections.iter().flatten().map(|(l, c)| (l.clone(), c.iter().map(|c| c.text.clone()).collect())).collect();
        assert_eq!(rows[0].1, vec!["0.501 [0.500, 0.502]", "–", "–", "–", "1.00×"], "{rows:?}");
        let l2c2 = &rows[1].1;
        assert_eq!(rows[1].0, "L2C2");
        assert_eq!(l2c2[0], "0.601 [0.600, 0.602]");
        assert_eq!((l2c2[1].as_str(), l2c2[2].as_str(), l2c2[3].as_str()), ("1.00 [1.00, 1.00]", "0.00 [0.00, 0.00]", "0.50 [0.50, 0.50]"));
        // Two batches through SAC's actor per update: more than Vanilla's FLOPs, less than twice.
        let cost: f64 = l2c2[4].trim_end_matches('×').parse().unwrap();
        assert!(cost > 1.0 && cost < 2.0, "{cost}");
        // No leaderboard where the spec does not ask for one.
        let mut plain = exp.file.tables[0].clone();
        plain.leaderboard = false;
        assert!(build_leaderboard(&exp, &plain, &data).is_none());
    }

    #[test]
    fn lambda_table_has_a_row_per_lambda_and_bolds_the_best() {
        let yaml = "experiment: e\ngroups:\n  abl:\n    tasks: [wave_cosine]\n    algorithms: [sac]\n    regularisers: [caps, grad_caps]\n    lambda_t: [0.5, 2.0]\n    seeds: [0]\n\
                    tables:\n  - {name: t, caption: c, group: abl, metric: score, higher_is_better: true, by_lambda_t: true}\n";
        let exp = Experiment::parse(Path::new("e.yaml"), yaml).unwrap();
        // Three seeds each: CAPS's two λ_T are told apart, Grad-CAPS's are not.
        let mut aggs = HashMap::new();
        let mut samples = HashMap::new();
        for (reg, l, v) in [
            (RegulariserKind::Caps, 0.5, [-7.0, -7.2, -7.1]),
            (RegulariserKind::Caps, 2.0, [-9.0, -9.2, -9.1]),
            (RegulariserKind::GradCaps, 0.5, [-8.0, -7.0, -7.5]),
            (RegulariserKind::GradCaps, 2.0, [-7.5, -7.3, -7.4]),
        ] {
            let key = Key {
                experiment: "e".into(),
                group: "abl".into(),
                task: TaskId::WaveCosine,
                algorithm: AlgorithmKind::Sac,
                regulariser: reg,
                lambda_t: LambdaT::of(Some(l)),
            };
            let mean = v.iter().sum::<f64>() / 3.0;
            let std = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 3.0).sqrt();
            let stat = |mean, std| Stat { mean, std, n: 3 };
            aggs.insert(
                key.clone(),
                Aggregate {
                    score: stat(mean, std),
                    fluctuation: stat(0.0, 0.0),
                    smoothness: stat(0.0, 0.0),
                    score_on_fresh_seeds: stat(0.0, 0.0),
                    final_score: stat(0.0, 0.0),
                },
            );
            samples.insert(key, Samples { seeds: vec![0, 1, 2], score: v.to_vec(), fluctuation: vec![0.0; 3], smoothness: vec![0.0; 3], ..Default::default() });
        }
        let spec = &exp.file.tables[0];
        let data = TableData { aggregates: &aggs, samples: &samples, runs: &[], failures: &[] };
        let t = build_lambda_table(&exp, spec, exp.file.groups.get("abl").unwrap(), &data);
        let rows: Vec<(String, String, bool, bool)> = t.sections.iter().flatten().map(|(l, c)| (l.clone(), c[0].text.clone(), c[0].bold, c[0].tied)).collect();
        assert_eq!(
            rows,
            vec![
                ("CAPS λ_T = 0.5".into(), "-7.10 ± 0.08 [-7.35, -6.85]".into(), true, false),
                ("CAPS λ_T = 2".into(), "-9.10 ± 0.08 [-9.35, -8.85]".into(), false, false),
                ("Grad-CAPS λ_T = 0.5".into(), "-7.50 ± 0.41 [-8.74, -6.26]".into(), false, true),
                ("Grad-CAPS λ_T = 2".into(), "-7.40 ± 0.08 [-7.65, -7.15]".into(), false, true),
            ]
        );
    }
}
