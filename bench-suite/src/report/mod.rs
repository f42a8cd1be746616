//! Reports: tables (LaTeX and Markdown) and figures from saved result files,
//! beside the paper's own numbers (`reports/paper/*.yaml`).
//!
//! Raw data first: everything here reads result files only, so reports can
//! be remade at any time without rerunning anything.
pub mod aggregate;
pub mod stats;
pub mod figures;
pub mod table;

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use anyhow::Context;
use serde::Deserialize;

use crate::config::{Experiment, Group, Metric, TableSpec};
use crate::results::{self, RunResult};
use aggregate::{Aggregate, Key, Stat};
use table::{Cell, ColumnGroup, Table};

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

/// Reads every `*.yaml` under `dir` as a [`PaperFile`].
pub fn load_paper(dir: &Path) -> anyhow::Result<Vec<PaperFile>> {
    let mut out = Vec::new();
    if !dir.exists() {
        return Ok(out);
    }
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)?.filter_map(|e| e.ok().map(|e| e.path())).filter(|p| p.extension().is_some_and(|e| e == "yaml")).collect();
    paths.sort();
    for p in paths {
        let text = std::fs::read_to_string(&p).with_context(|| format!("reading {}", p.display()))?;
        let f: PaperFile = serde_saphyr::from_str(&text).map_err(|e| anyhow::anyhow!("{}: {e}", p.display()))?;
        out.push(f);
    }
    Ok(out)
}

/// Where a report reads from and writes to.
pub struct ReportPaths {
    /// Result files (searched recursively).
    pub results: PathBuf,
    /// Experiment files (`*.yaml`).
    pub experiments: PathBuf,
    /// The paper's numbers.
    pub paper: PathBuf,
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

/// Human names of tasks as the paper's tables print them.
pub fn task_label(task: &str) -> String {
    match task {
        "wave_square" => "Square Wave".into(),
        "wave_cosine" => "Cosine Wave".into(),
        "reacher_easy" => "Reacher".into(),
        "cartpole_swingup" => "Cartpole".into(),
        "walker_run" => "Walker".into(),
        "ball_in_cup_catch" => "Ball-In-Cup".into(),
        "half_cheetah" => "Half-Cheetah".into(),
        "humanoid" => "Humanoid".into(),
        other => other.to_owned(),
    }
}

fn format_stat(mean: f64, std: Option<f64>, scale: f64, decimals: usize) -> String {
    let d = decimals;
    match std {
        Some(s) => format!("{:.d$} ± {:.d$}", mean * scale, s * scale),
        None => format!("{:.d$}", mean * scale),
    }
}

fn metric_of(a: &Aggregate, m: Metric) -> Stat {
    match m {
        Metric::Score => a.score,
        Metric::Fluctuation => a.fluctuation,
        Metric::Smoothness => a.smoothness,
    }
}

/// Builds an ablation table: a section per regulariser, a row per λ_T, a
/// column per task (ours only: the paper gives the ablation as a figure).
pub fn build_lambda_table(exp: &Experiment, spec: &TableSpec, group: &Group, aggs: &HashMap<Key, Aggregate>) -> Table {
    let name = &exp.file.experiment;
    let better = |a: f64, b: f64| if spec.higher_is_better { a > b } else { a < b };
    let mut sections = Vec::new();
    for alg in &group.algorithms {
        for reg in group.regularisers.iter().filter(|r| **r != crate::regularisers::RegulariserKind::Vanilla) {
            let mine: Vec<(&Key, Stat)> = aggs
                .iter()
                .filter(|(k, _)| k.experiment == *name && k.group == spec.group && k.algorithm == alg.name() && k.regulariser == reg.name())
                .map(|(k, a)| (k, metric_of(a, spec.metric)))
                .collect();
            let mut lambdas: Vec<f64> = mine.iter().filter_map(|(k, _)| k.lambda_t.parse().ok()).collect();
            lambdas.sort_by(f64::total_cmp);
            lambdas.dedup();
            let cell = |task: &str, l: f64| mine.iter().find(|(k, _)| k.task == task && k.lambda_t.parse::<f64>().ok() == Some(l)).map(|(_, s)| *s);
            let best: Vec<Option<f64>> = group
                .tasks
                .iter()
                .map(|t| lambdas.iter().filter_map(|&l| cell(t.value.name(), l)).map(|s| s.mean).fold(None, |b: Option<f64>, m| Some(b.map_or(m, |b| if better(m, b) { m } else { b }))))
                .collect();
            let rows = lambdas
                .iter()
                .map(|&l| {
                    let cells = group
                        .tasks
                        .iter()
                        .enumerate()
                        .map(|(j, t)| match cell(t.value.name(), l) {
                            Some(s) => Cell { text: format_stat(s.mean, Some(s.std), spec.scale, spec.decimals), bold: best[j] == Some(s.mean) },
                            None => Cell::plain("–"),
                        })
                        .collect();
                    (format!("{} λ_T = {l}", reg.paper_label()), cells)
                })
                .collect::<Vec<_>>();
            if !rows.is_empty() {
                sections.push(rows);
            }
        }
    }
    let arrow = if spec.higher_is_better { "↑" } else { "↓" };
    Table {
        caption: spec.caption.clone(),
        label: format!("tab:{}", spec.name),
        row_header: "Method".into(),
        groups: group.tasks.iter().map(|t| ColumnGroup { title: format!("{} {arrow}", task_label(t.value.name())), columns: vec!["ours".into()] }).collect(),
        sections,
    }
}

/// Builds one table of the paper's layout, ours beside the paper's numbers.
pub fn build_table(exp: &Experiment, spec: &TableSpec, group: &Group, aggs: &HashMap<Key, Aggregate>, paper: &[&PaperValue]) -> Table {
    let name = &exp.file.experiment;
    let find = |task: &str, alg: &str, reg: &str| {
        aggs.iter()
            .filter(|(k, _)| k.experiment == *name && k.group == spec.group && k.task == task && k.algorithm == alg && k.regulariser == reg)
            .map(|(_, a)| metric_of(a, spec.metric))
            .next()
    };
    let find_paper = |task: &str, alg: &str, reg: &str| {
        paper.iter().find(|p| p.table == spec.name && p.task == task && p.algorithm == alg && p.regulariser == reg)
    };
    let better = |a: f64, b: f64| if spec.higher_is_better { a > b } else { a < b };
    let single_alg = group.algorithms.len() == 1;
    let mut sections = Vec::new();
    for alg in &group.algorithms {
        let alg = *alg;
        // Best per column, ours and paper's, to mark in bold.
        let mut best_ours: Vec<Option<f64>> = vec![None; group.tasks.len()];
        let mut best_paper: Vec<Option<f64>> = vec![None; group.tasks.len()];
        for reg in &group.regularisers {
            for (j, t) in group.tasks.iter().map(|t| &t.value).enumerate() {
                if let Some(s) = find(t.name(), alg.name(), reg.name())
                    && best_ours[j].is_none_or(|b| better(s.mean, b))
                {
                    best_ours[j] = Some(s.mean);
                }
                if let Some(p) = find_paper(t.name(), alg.name(), reg.name())
                    && best_paper[j].is_none_or(|b| better(p.mean, b))
                {
                    best_paper[j] = Some(p.mean);
                }
            }
        }
        let mut rows = Vec::new();
        for reg in &group.regularisers {
            let label = if single_alg { reg.paper_label().to_owned() } else { format!("{} - {}", alg.paper_label(), reg.paper_label()) };
            let mut cells = Vec::new();
            for (j, t) in group.tasks.iter().map(|t| &t.value).enumerate() {
                match find(t.name(), alg.name(), reg.name()) {
                    Some(s) => cells.push(Cell { text: format_stat(s.mean, Some(s.std), spec.scale, spec.decimals), bold: best_ours[j] == Some(s.mean) }),
                    None => cells.push(Cell::plain("–")),
                }
                match find_paper(t.name(), alg.name(), reg.name()) {
                    Some(p) => cells.push(Cell { text: format_stat(p.mean, p.std, 1.0, spec.decimals), bold: best_paper[j] == Some(p.mean) }),
                    None => cells.push(Cell::plain("–")),
                }
            }
            rows.push((label, cells));
        }
        sections.push(rows);
    }
    let arrow = if spec.higher_is_better { "↑" } else { "↓" };
    Table {
        caption: spec.caption.clone(),
        label: format!("tab:{}", spec.name),
        row_header: if single_alg { "Method".into() } else { "Algorithm".into() },
        groups: group
            .tasks
            .iter()
            .map(|t| &t.value)
            .map(|t| ColumnGroup { title: format!("{} {arrow}", task_label(t.name())), columns: vec!["ours".into(), "paper".into()] })
            .collect(),
        sections,
    }
}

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

/// Writes tables, figures and `README.md` under `paths.out`.
pub fn make_report(paths: &ReportPaths) -> anyhow::Result<ReportSummary> {
    let runs = results::load_all(&paths.results).with_context(|| "no results to report on: run `bench-suite run` first")?;
    let experiments = load_experiments(&paths.experiments)?;
    let paper_files = load_paper(&paths.paper)?;
    let paper: Vec<&PaperValue> = paper_files.iter().flat_map(|f| &f.values).collect();
    let aggs = aggregate::aggregate(&runs)?;
    let mut summary = ReportSummary { runs: runs.len(), ..Default::default() };

    let tables_dir = paths.out.join("tables");
    let figures_dir = paths.out.join("figures");
    std::fs::create_dir_all(&tables_dir)?;
    std::fs::create_dir_all(&figures_dir)?;
    figures::register_font()?;

    let mut md = String::from(
        "# Reproduced results\n\nGenerated by `bench-suite report` from the result files; do not edit by hand.\n\
         Each cell is mean ± standard deviation over seeds (population std); *ours* are this suite's runs, \
         *paper* the numbers printed in the Grad-CAPS paper. Bold marks the best value of each column and source.\n\n",
    );
    let mut by_exp: BTreeMap<&str, Vec<&RunResult>> = BTreeMap::new();
    for r in &runs {
        by_exp.entry(r.spec.experiment.as_str()).or_default().push(r);
    }
    for exp in &experiments {
        let Some(exp_runs) = by_exp.get(exp.file.experiment.as_str()) else { continue };
        md += &format!("## {}\n\n{}\n\n", exp.file.experiment, exp.file.description.trim());
        md += &settings_summary(exp_runs);
        for spec in &exp.file.tables {
            let group = exp.file.groups.get(&spec.group).expect("validated");
            if !exp_runs.iter().any(|r| r.spec.group == spec.group) {
                continue;
            }
            let t = if spec.by_lambda_t { build_lambda_table(exp, spec, group, &aggs) } else { build_table(exp, spec, group, &aggs, &paper) };
            let path = tables_dir.join(format!("{}.tex", spec.name));
            results::write_atomic(&path, table::render(&t, &table::Latex).as_bytes())?;
            summary.written.push(path);
            md += &table::render(&t, &table::Markdown);
            md += &format!("LaTeX: [`tables/{0}.tex`](tables/{0}.tex)\n\n", spec.name);
        }
        for fig in &exp.file.figures {
            let group_runs: Vec<&RunResult> = exp_runs.iter().copied().filter(|r| r.spec.group == fig.group).collect();
            if group_runs.is_empty() {
                continue;
            }
            let written = figures::draw(fig, &group_runs, &figures_dir)?;
            for w in &written {
                summary.written.push(w.clone());
            }
            md += &format!("![{0}](figures/{0}.png)\n\n`figures/{0}.png`, `figures/{0}.svg`\n\n", fig.name);
        }
    }
    let readme = paths.out.join("README.md");
    results::write_atomic(&readme, md.as_bytes())?;
    summary.written.push(readme);
    Ok(summary)
}

fn settings_summary(runs: &[&RunResult]) -> String {
    let mut by_group: BTreeMap<&str, (usize, std::collections::BTreeSet<u64>, std::collections::BTreeSet<u64>)> = BTreeMap::new();
    for r in runs {
        let e = by_group.entry(r.spec.group.as_str()).or_default();
        e.0 += 1;
        e.1.insert(r.spec.seed);
        e.2.insert(r.spec.steps);
    }
    let mut s = String::from("| group | runs | seeds | training steps |\n|---|---:|---|---|\n");
    for (g, (n, seeds, steps)) in by_group {
        let join = |v: &std::collections::BTreeSet<u64>| v.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(", ");
        s += &format!("| {g} | {n} | {} | {} |\n", join(&seeds), join(&steps));
    }
    s + "\n"
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lambda_table_has_a_row_per_lambda_and_bolds_the_best() {
        let yaml = "experiment: e\ngroups:\n  abl:\n    tasks: [wave_cosine]\n    algorithms: [sac]\n    regularisers: [caps, grad_caps]\n    lambda_t: [0.5, 2.0]\n    seeds: [0]\n\
                    tables:\n  - {name: t, caption: c, group: abl, metric: score, higher_is_better: true, by_lambda_t: true}\n";
        let exp = Experiment::parse(Path::new("e.yaml"), yaml).unwrap();
        let stat = |mean| Stat { mean, std: 0.0, n: 1 };
        let mut aggs = HashMap::new();
        for (reg, l, m) in [("caps", "0.5", -7.0), ("caps", "2", -9.0), ("grad_caps", "0.5", -8.0), ("grad_caps", "2", -7.5)] {
            let key = Key { experiment: "e".into(), group: "abl".into(), task: "wave_cosine".into(), algorithm: "sac".into(), regulariser: reg.into(), lambda_t: l.into() };
            aggs.insert(key, Aggregate { score: stat(m), fluctuation: stat(0.0), smoothness: stat(0.0) });
        }
        let spec = &exp.file.tables[0];
        let t = build_lambda_table(&exp, spec, exp.file.groups.get("abl").unwrap(), &aggs);
        let rows: Vec<(String, String, bool)> = t.sections.iter().flatten().map(|(l, c)| (l.clone(), c[0].text.clone(), c[0].bold)).collect();
        assert_eq!(
            rows,
            vec![
                ("CAPS λ_T = 0.5".into(), "-7.00 ± 0.00".into(), true),
                ("CAPS λ_T = 2".into(), "-9.00 ± 0.00".into(), false),
                ("Grad-CAPS λ_T = 0.5".into(), "-8.00 ± 0.00".into(), false),
                ("Grad-CAPS λ_T = 2".into(), "-7.50 ± 0.00".into(), true),
            ]
        );
    }
}
