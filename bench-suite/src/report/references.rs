//! Published reference scores (`reports/reference/*.yaml`): other papers'
//! numbers for the algorithms we implement, without a smoothness term, each
//! with its source and protocol. Our side of a comparison is the Vanilla
//! runs' evaluation-curve point at the reference's step (mean over seeds),
//! never the best of the curve.
use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;

use crate::agents::AlgorithmKind;
use crate::regularisers::RegulariserKind;
use crate::results::RunResult;
use envs::TaskId;

use super::stats;
use super::table::{Cell, ColumnGroup, Table};

/// One file of published numbers.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceFile {
    /// Where the numbers come from.
    pub sources: Vec<Source>,
    /// What was looked for and not found, with why.
    #[serde(default)]
    pub missing: Vec<Missing>,
}

/// One table or figure of one paper.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Source {
    /// Short key.
    pub id: String,
    /// How tables and figures name it.
    pub label: String,
    /// The paper and the place in it.
    pub citation: String,
    /// How the source measured, and where that differs from our protocol.
    pub protocol: String,
    /// The numbers, as printed.
    pub points: Vec<ReferencePoint>,
}

/// One published score.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferencePoint {
    /// Task.
    pub task: TaskId,
    /// Algorithm.
    pub algorithm: AlgorithmKind,
    /// Environment steps at which the score holds.
    pub step: u64,
    /// The score.
    pub mean: f64,
    /// Its standard deviation over seeds, where printed.
    #[serde(default)]
    pub std: Option<f64>,
}

/// A reference that was looked for and not found.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Missing {
    /// Task.
    pub task: TaskId,
    /// Algorithm.
    pub algorithm: AlgorithmKind,
    /// What was searched, and why there is no number.
    pub note: String,
}

/// A point with its source.
#[derive(Debug, Clone, Copy)]
pub struct Reference<'a> {
    /// Its source.
    pub source: &'a Source,
    /// The number.
    pub point: &'a ReferencePoint,
}

/// Reads every `*.yaml` under `dir` (none if `dir` does not exist).
pub fn load(dir: &Path) -> anyhow::Result<Vec<ReferenceFile>> {
    super::paper::read_yaml_files::<ReferenceFile>(dir, None)?
        .into_iter()
        .map(|(p, f)| {
            for s in &f.sources {
                for q in &s.points {
                    anyhow::ensure!(
                        q.mean.is_finite() && q.std.is_none_or(|s| s.is_finite() && s >= 0.0),
                        "{}: source {}: a point of {} has a non-finite mean or a negative std",
                        p.display(),
                        s.id,
                        q.task.name()
                    );
                }
            }
            Ok(f)
        })
        .collect()
}

/// Every point of `files`, with its source.
pub fn all(files: &[ReferenceFile]) -> Vec<Reference<'_>> {
    files.iter().flat_map(|f| f.sources.iter().flat_map(|s| s.points.iter().map(move |p| Reference { source: s, point: p }))).collect()
}

/// Where our mean lands against a published score.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Standing {
    /// Within two of the source's standard deviations of its mean.
    Within,
    /// Lower than that.
    Below,
    /// Higher than that.
    Above,
    /// The source prints no spread: only the difference can be said.
    NoSpread,
}

impl Standing {
    /// Our mean `ours` against `point`.
    pub fn of(ours: f64, point: &ReferencePoint) -> Self {
        match point.std {
            None => Standing::NoSpread,
            Some(s) if ours < point.mean - 2.0 * s => Standing::Below,
            Some(s) if ours > point.mean + 2.0 * s => Standing::Above,
            Some(_) => Standing::Within,
        }
    }

    fn text(self) -> &'static str {
        match self {
            Standing::Within => "within",
            Standing::Below => "below",
            Standing::Above => "above",
            Standing::NoSpread => "no spread published",
        }
    }
}

/// Our Vanilla runs of one group against one reference: their evaluation
/// returns at the reference's step, one per seed.
pub struct Comparison<'a> {
    /// The reference.
    pub reference: Reference<'a>,
    /// `(experiment, group)` of our runs.
    pub group: Option<(&'a str, &'a str)>,
    /// Our returns at the step, one per seed (empty: no run reached it).
    pub ours: Vec<f64>,
}

/// One comparison per reference and per group of Vanilla runs that evaluated
/// at its step; a reference no group reached gets one comparison without runs.
pub fn compare<'a>(references: &[Reference<'a>], runs: &[&'a RunResult]) -> Vec<Comparison<'a>> {
    let mut out = Vec::new();
    for r in references {
        let mut by_group: BTreeMap<(&str, &str), Vec<f64>> = BTreeMap::new();
        for run in runs.iter().filter(|run| {
            run.spec.task == r.point.task && run.spec.algorithm.kind() == r.point.algorithm && run.spec.regulariser.kind() == RegulariserKind::Vanilla
        }) {
            if let Some(p) = run.curve.iter().find(|p| p.step == r.point.step) {
                by_group.entry((run.spec.experiment.as_str(), run.spec.group.as_str())).or_default().push(p.return_mean);
            }
        }
        if by_group.is_empty() {
            out.push(Comparison { reference: *r, group: None, ours: Vec::new() });
        }
        out.extend(by_group.into_iter().map(|(g, ours)| Comparison { reference: *r, group: Some(g), ours }));
    }
    out
}

fn seeds_text(n: usize) -> String {
    format!("{n} seed{}", if n == 1 { "" } else { "s" })
}

fn steps_label(step: u64) -> String {
    if step.is_multiple_of(1_000_000) { format!("{}M", step / 1_000_000) } else { format!("{}k", step / 1000) }
}

fn published_text(p: &ReferencePoint) -> String {
    match p.std {
        Some(s) => format!("{} ± {}", p.mean, s),
        None => p.mean.to_string(),
    }
}

/// How a reader knows a group: its `label:` in the experiment file, else its name.
pub type GroupLabel<'a> = &'a dyn Fn(&str, &str) -> String;

/// The comparison table: one row per reference and group.
pub fn table(comparisons: &[Comparison<'_>], group_label: GroupLabel<'_>) -> Table {
    let rows = comparisons
        .iter()
        .map(|c| {
            let p = c.reference.point;
            let label = format!("{}, {}", p.task.paper_label(), p.algorithm.paper_label());
            let (ours, group, diff, standing) = if c.ours.is_empty() {
                ("–".to_string(), "no run at this budget".to_string(), "–".to_string(), "–".to_string())
            } else {
                let e = stats::mean_estimate(&c.ours);
                let (x, g) = c.group.expect("runs have a group");
                (
                    format!("{:.1} [{:.1}, {:.1}]", e.point, e.low, e.high),
                    format!("{} ({})", group_label(x, g), seeds_text(c.ours.len())),
                    format!("{:+.1}", e.point - p.mean),
                    Standing::of(e.point, p).text().to_string(),
                )
            };
            let cells = [steps_label(p.step), published_text(p), c.reference.source.label.clone(), ours, group, diff, standing];
            (label, cells.into_iter().map(Cell::plain).collect())
        })
        .collect();
    Table {
        caption: "Our Vanilla runs against published scores: our evaluation return at the same step (mean over seeds, 95 % Student-t interval); \
                  within: our mean lies within two of the source's standard deviations of its mean"
            .into(),
        label: "tab:published_references".into(),
        row_header: "Task, algorithm".into(),
        groups: vec![
            ColumnGroup { title: "published".into(), columns: ["steps", "score", "source"].map(String::from).to_vec() },
            ColumnGroup { title: "ours, Vanilla".into(), columns: ["return", "runs", "− published", "standing"].map(String::from).to_vec() },
        ],
        sections: vec![rows],
    }
}

/// One sentence per task on where we stand, then each source's citation and
/// protocol, then what is missing (Markdown).
pub fn markdown(files: &[ReferenceFile], comparisons: &[Comparison<'_>], group_label: GroupLabel<'_>) -> String {
    let mut by_task: BTreeMap<TaskId, Vec<String>> = BTreeMap::new();
    for c in comparisons.iter().filter(|c| !c.ours.is_empty()) {
        let p = c.reference.point;
        let mean = stats::mean_estimate(&c.ours).point;
        let (x, g) = c.group.expect("runs have a group");
        let g = group_label(x, g);
        let how = match Standing::of(mean, p) {
            Standing::NoSpread => format!("{:+.1} from", mean - p.mean),
            s => format!("{} the range (± 2 std) of", s.text()),
        };
        by_task.entry(p.task).or_default().push(format!(
            "our {} Vanilla ({g}, {}) scores {mean:.1} at {} steps, {how} {} ({})",
            p.algorithm.paper_label(),
            seeds_text(c.ours.len()),
            steps_label(p.step),
            published_text(p),
            c.reference.source.label,
        ));
    }
    // References that no committed run reaches, per task: said once, beside the sentences above.
    let mut unreached: BTreeMap<TaskId, Vec<String>> = BTreeMap::new();
    for c in comparisons.iter().filter(|c| c.ours.is_empty()) {
        let p = c.reference.point;
        unreached.entry(p.task).or_default().push(format!(
            "{} {} at {} ({})",
            p.algorithm.paper_label(),
            published_text(p),
            steps_label(p.step),
            c.reference.source.label
        ));
    }
    for (task, items) in unreached {
        by_task.entry(task).or_default().push(format!("no run of ours reaches the budget of {}", items.join(", ")));
    }
    for m in files.iter().flat_map(|f| &f.missing) {
        by_task.entry(m.task).or_default().push(format!("no published {} number: {}", m.algorithm.paper_label(), m.note.trim().trim_end_matches('.')));
    }
    let mut md = String::new();
    for (task, sentences) in &by_task {
        md += &format!("- **{}**: {}.\n", task.paper_label(), sentences.join("; "));
    }
    md += "\nSources:\n\n";
    for s in files.iter().flat_map(|f| &f.sources) {
        md += &format!("- *{}*: {} {}\n", s.label, s.citation.trim(), s.protocol.trim());
    }
    md + "\n"
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(mean: f64, std: Option<f64>) -> ReferencePoint {
        ReferencePoint { task: TaskId::CartpoleSwingup, algorithm: AlgorithmKind::Sac, step: 100_000, mean, std }
    }

    #[test]
    fn standing_is_two_standard_deviations_either_side() {
        let p = point(835.0, Some(22.0));
        // 835 ± 44 = [791, 879]
        assert_eq!(Standing::of(791.0, &p), Standing::Within);
        assert_eq!(Standing::of(879.0, &p), Standing::Within);
        assert_eq!(Standing::of(790.9, &p), Standing::Below);
        assert_eq!(Standing::of(879.1, &p), Standing::Above);
        assert_eq!(Standing::of(0.0, &point(835.0, None)), Standing::NoSpread);
    }

    #[test]
    fn our_side_is_the_vanilla_curve_point_at_the_step_per_group() {
        let yaml = "experiment: e\ngroups:\n  a:\n    tasks: [cartpole_swingup]\n    algorithms: [sac]\n    regularisers: [vanilla, caps]\n    seeds: [0, 1]\n\
                    \x20 b:\n    tasks: [cartpole_swingup]\n    algorithms: [sac]\n    regularisers: [vanilla]\n    seeds: [0]\n";
        let exp = crate::config::Experiment::parse(Path::new("e.yaml"), yaml).unwrap();
        let eval = |step, r| crate::results::EvalPoint { step, return_mean: r, return_std: 0.0, fluctuation: 0.0, smoothness: 0.0, returns: vec![r] };
        let runs: Vec<RunResult> = exp
            .expand(None)
            .unwrap()
            .into_iter()
            .map(|spec| {
                // Vanilla seed s of group a: 800 + s at 100k; group b stops at 50k; CAPS: 0.
                let at_100k = if spec.regulariser.kind() == RegulariserKind::Vanilla { 800.0 + spec.seed as f64 } else { 0.0 };
                let curve = if spec.group == "a" { vec![eval(50_000, 999.0), eval(100_000, at_100k)] } else { vec![eval(50_000, 500.0)] };
                RunResult::of_curve(spec, curve.clone(), curve[0].clone())
            })
            .collect();
        let refs: Vec<&RunResult> = runs.iter().collect();
        let source = Source { id: "s".into(), label: "S".into(), citation: String::new(), protocol: String::new(), points: vec![point(835.0, Some(22.0))] };
        let published = [Reference { source: &source, point: &source.points[0] }];
        let c = compare(&published, &refs);
        assert_eq!(c.len(), 1, "group b never evaluated at 100k");
        assert_eq!(c[0].group, Some(("e", "a")));
        let mut ours = c[0].ours.clone();
        ours.sort_by(f64::total_cmp);
        assert_eq!(ours, vec![800.0, 801.0]);
        let t = table(&c, &|_, g| g.to_string());
        let row = &t.sections[0][0].1;
        // Two seeds: Student's t with one degree of freedom, 800.5 ± 12.706·0.5.
        assert_eq!(row[3].text, "800.5 [794.1, 806.9]");
        assert_eq!(row[5].text, "-34.5");
        assert_eq!(row[6].text, "within");
        // A step nobody reached: one row without runs.
        let far = point(848.0, Some(15.0));
        let far = ReferencePoint { step: 500_000, ..far };
        let c = compare(&[Reference { source: &source, point: &far }], &refs);
        assert!(c.len() == 1 && c[0].group.is_none() && c[0].ours.is_empty());
    }

    #[test]
    fn the_committed_references_load_and_name_known_tasks() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../reports/reference");
        let files = load(&dir).unwrap();
        let refs = all(&files);
        assert!(refs.iter().any(|r| r.point.task == TaskId::CartpoleSwingup && r.point.step == 100_000 && r.point.mean == 835.0));
        assert!(files.iter().all(|f| f.sources.iter().all(|s| !s.points.is_empty())));
    }

    #[test]
    fn a_misspelt_field_is_an_error_naming_the_file_and_line() {
        let dir = tempfile::tempdir().unwrap();
        let text = "sources:\n  - id: x\n    label: X\n    citation: c\n    protocol: p\n    points:\n      - {task: cartpole_swingup, algorithm: sac, step: 1, mean: 1, sdt: 2}\n";
        std::fs::write(dir.path().join("bad.yaml"), text).unwrap();
        let e = format!("{:#}", load(dir.path()).unwrap_err());
        assert!(e.contains("bad.yaml") && e.contains("sdt") && e.contains('7'), "{e}");
    }
}
