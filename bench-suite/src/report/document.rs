//! The report's document: the legend written once for both outputs, figure
//! captions, and `report.tex` assembled beside the Markdown.
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::config::Experiment;
use crate::results::{self, RunResult};

use super::tables::{in_words, steps_text};
use super::{collapse, stats, table};

/// How to read every table, for the Markdown and the LaTeX alike (plain text;
/// each markup escapes it).
pub(super) fn legend() -> String {
    format!(
        "Each cell of ours is mean ± standard deviation over seeds (population std) and, in brackets, the 95 % Student-t interval \
         of the mean (mean ± t(n − 1)·s/√n; at three seeds a bootstrap interval would be the seeds' range, which covers far less \
         than 95 %); a cell with fewer than {min} seeds shows no interval (one seed: its value alone) and takes no part in \
         bold, ⁼ or probabilities of improvement. Each table's caption says which score it shows, the training budget and the \
         seeds. *paper* are the numbers printed in the Grad-CAPS paper, at the paper's budget and on the paper's task constants, \
         which are not always ours: they stand beside ours for reading, not as a test. Bold: the best mean of one algorithm's \
         rows in a column, told apart from every other such row (Welch's 95 % interval of the difference excludes 0); \
         ⁼: not told apart from the best. {collapse}. Rows marked (reference) are policies computed from the task itself. \
         Probability-of-improvement tables and aggregates over tasks follow rliable (Mann–Whitney form, stratified bootstrap, \
         2,000 replicates); bold where the stratified permutation test tells P from ½ (p < 0.05), which three seeds against \
         three on one task cannot (its smallest p is 0.1): the bootstrap interval excludes ½ whenever such seeds do not overlap, \
         one time in ten by chance.",
        min = stats::MIN_SEEDS_TO_SEPARATE,
        collapse = collapse::LEGEND
    )
}

/// The standalone LaTeX document of every table and figure (`make report-pdf` compiles it).
pub const REPORT_TEX: &str = "report.tex";

/// A figure's caption: what it shows, for which groups (by their labels), the
/// training budget and the seeds.
pub(super) fn figure_caption(exp: &Experiment, fig: &crate::config::FigureSpec, runs: &[&RunResult]) -> String {
    use crate::config::FigureKind;
    let mut seeds: Vec<u64> = runs.iter().map(|r| r.spec.seed).collect();
    seeds.sort_unstable();
    seeds.dedup();
    let mut steps: Vec<u64> = runs.iter().map(|r| r.spec.steps).collect();
    steps.sort_unstable();
    steps.dedup();
    let what = match fig.kind {
        FigureKind::Tracking => "Every seed's recorded evaluation episode (its best policy's) folded onto one period of the wave and lined up on its \
             phase: each seed faint, the mean over seeds bold, the reference in black on top"
            .to_string(),
        FigureKind::LambdaAblation => "One wave per λ_T, rising upward, as the paper stacks its ablation: the best seed's recorded evaluation episode \
             folded onto one period and lined up on the lowest λ_T's phase, its reference in grey behind it"
            .to_string(),
        FigureKind::LambdaSweep => "Average reward and action fluctuation against λ_T (mean and 95 % bootstrap interval over seeds)".to_string(),
        FigureKind::LearningCurves => "Evaluation return against environment steps: per method the mean over the runs that did not collapse, with its 95 % \
             Student-t band where 3 or more give one (cut to the returns the task can have: dm_control's 0 to 1000), and each collapsed run (the tables' ‡) dashed on its own; the lower row zooms into \
             the last half of training; each legend line gives the seeds its curve is made of"
            .to_string(),
        FigureKind::PerformanceProfile => format!(
            "Performance profiles (rliable): the fraction of runs whose best return × {} exceeds τ, with 95 % stratified-bootstrap bands; \
             each legend line gives the tasks and runs its curve is made of",
            fig.normaliser
        ),
        FigureKind::AggregateIntervals => format!(
            "Aggregates over tasks (rliable): the IQM, mean and optimality gap of the best returns × {}, each bar the 95 % \
             stratified-bootstrap interval and the black stroke the point estimate; per algorithm, and over every algorithm × task cell \
             (each cell one of rliable's tasks), on the cells where every regulariser has runs; each label gives the cells and runs its row is made of",
            fig.normaliser
        ),
        FigureKind::ActorForces => "The actor's force balance, means over each panel's seeds: gradient norms of the policy objective and of the \
             regulariser and the critic's pull on the action (one log scale per row), with the evaluation return (dashed, right axis); a row \
             per regulariser, the loss forms and λ_T rising left to right"
            .to_string(),
    };
    let labels: Vec<String> =
        std::iter::once(&fig.group).chain(&fig.more_groups).filter_map(|g| exp.file.groups.get(g).and_then(|g| g.label.clone())).collect();
    let of = if labels.is_empty() { String::new() } else { format!(" ({})", in_words(&labels)) };
    let of = match &fig.algorithms {
        Some(a) => format!("{of}, {}", in_words(&a.iter().map(|a| a.paper_label().to_owned()).collect::<Vec<_>>())),
        None => of,
    };
    let steps = in_words(&steps.into_iter().map(steps_text).collect::<Vec<_>>());
    let n = seeds.len();
    match fig.kind {
        FigureKind::LearningCurves => format!("{what}{of}. {steps} training steps."),
        _ => format!("{what}{of}. {steps} training steps; {n} seed{}.", if n == 1 { "" } else { "s" }),
    }
}

/// The LaTeX document being assembled beside the Markdown: one `\\input` per
/// table, one figure per figure. The tables' files leave their placement to
/// the document that inputs them; this one sets it to `H` (the float
/// package's "here"), so that they flow in order and LaTeX never holds a
/// queue of floats or leaves a page half empty for one.
#[derive(Default)]
pub(super) struct Document {
    body: String,
}

impl Document {
    pub(super) fn section(&mut self, title: &str, text: &str) {
        if !self.body.is_empty() {
            self.body += "\\clearpage\n";
        }
        self.body += &format!("\\section{{{}}}\n{}\n\n", table::latex_escape(title), table::latex_escape(text));
    }

    /// A section that is one table of sentences.
    pub(super) fn text_table(&mut self, t: &table::TextTable) {
        if !self.body.is_empty() {
            self.body += "\\clearpage\n";
        }
        self.body += &t.latex();
        self.body += "\n";
    }

    pub(super) fn float(&mut self, text: String) {
        self.body += &text;
    }

    /// Writes `t` as `tables/<name>.tex`, adds it to the Markdown and to the document.
    pub(super) fn table(&mut self, dir: &Path, name: &str, t: &table::Table, md: &mut String, written: &mut Vec<PathBuf>) -> anyhow::Result<()> {
        let path = dir.join(format!("{name}.tex"));
        results::write_atomic(&path, table::render(t, &table::Latex).as_bytes())?;
        written.push(path);
        *md += &table::render(t, &table::Markdown);
        *md += &format!("LaTeX: [`tables/{name}.tex`](tables/{name}.tex)\n\n");
        self.float(format!("\\input{{tables/{name}.tex}}\n"));
        Ok(())
    }

    pub(super) fn figure(&mut self, name: &str, caption: &str) {
        self.float(format!(
            "\\begin{{figure}}\n\\centering\n\\includegraphics[width=\\textwidth,height=0.85\\textheight,keepaspectratio]{{figures/{name}.png}}\n\\caption{{{}}}\n\\end{{figure}}\n",
            table::latex_escape(caption)
        ));
    }

    pub(super) fn finish(self) -> String {
        format!(
            "% Generated by `bench-suite report`; do not edit. `make report-pdf` compiles it.\n\\documentclass[10pt]{{article}}\n\\usepackage[T1]{{fontenc}}\n\\usepackage{{lmodern}}\n\\usepackage[margin=2cm,landscape]{{geometry}}\n\\usepackage{{array,booktabs,graphicx,longtable,float}}\n\\floatplacement{{table}}{{H}}\n\\floatplacement{{figure}}{{H}}\n\\title{{Grad-CAPS reproducibility suite: reproduced results}}\n\\date{{}}\n\\begin{{document}}\n\\maketitle\n{}\n\n{}\\end{{document}}\n",
            table::latex_escape(&legend().replace('*', "")),
            self.body
        )
    }
}

pub(super) fn settings_summary(runs: &[&RunResult]) -> String {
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
