//! The paper's bolding, checked from its stored numbers: each table bolds
//! the best mean of an algorithm's rows in each column, and a reader takes
//! the bold at its word. A bold cell that another row of its block beats, a
//! row that ties the bold one without being bold, and a spread larger than
//! the mean of a quantity that cannot be negative are listed.
use super::paper::PaperValue;
use super::table::TextTable;
use crate::config::Metric;

/// What is wrong with one bold cell.
#[derive(Debug, Clone, PartialEq)]
pub enum Finding {
    /// `bold` is bold, but `better` is better in the same block.
    BoldNotBest {
        /// The bold row (regulariser) and its mean.
        bold: (String, f64),
        /// The better row and its mean.
        better: (String, f64),
    },
    /// `tie` prints the bold row's mean but is not bold.
    UnmarkedTie {
        /// The bold row and its mean.
        bold: (String, f64),
        /// The row that ties it.
        tie: String,
    },
    /// A non-negative quantity printed as `mean ± std` with `std > mean`
    /// (a symmetric spread that reaches below 0 says little of the runs).
    SpreadAboveMean {
        /// The row.
        row: String,
        /// Its mean.
        mean: f64,
        /// Its spread.
        std: f64,
    },
}

/// One finding, where it is.
#[derive(Debug, Clone, PartialEq)]
pub struct Located {
    /// The paper table (the suite's table name).
    pub table: String,
    /// The column.
    pub task: String,
    /// The algorithm whose rows the bold compares.
    pub algorithm: String,
    /// What is wrong.
    pub finding: Finding,
}

/// How a table ranks: whether higher is better, and its metric.
pub type Ranking = (bool, Metric);

/// Every finding of the stored values; `ranking` says how each table name
/// ranks (tables it does not know are skipped). In table, column and
/// algorithm order as stored.
pub fn check(values: &[&PaperValue], ranking: &dyn Fn(&str) -> Option<Ranking>) -> Vec<Located> {
    // (table, column, algorithm) → its rows, in the order stored.
    type Block<'a> = ((&'a str, &'a str, &'a str), Vec<&'a PaperValue>);
    let mut blocks: Vec<Block<'_>> = Vec::new();
    for v in values {
        let key = (v.table.as_str(), v.task.as_str(), v.algorithm.as_str());
        match blocks.iter_mut().find(|(k, _)| *k == key) {
            Some((_, rows)) => rows.push(v),
            None => blocks.push((key, vec![v])),
        }
    }
    let mut out = Vec::new();
    for ((table, task, algorithm), rows) in blocks {
        let Some((higher_is_better, metric)) = ranking(table) else { continue };
        let better = |a: f64, b: f64| if higher_is_better { a > b } else { a < b };
        let at = |finding| Located { table: table.into(), task: task.into(), algorithm: algorithm.into(), finding };
        for b in rows.iter().filter(|r| r.bold) {
            if let Some(best) = rows.iter().filter(|r| better(r.mean, b.mean)).reduce(|x, y| if better(y.mean, x.mean) { y } else { x }) {
                out.push(at(Finding::BoldNotBest { bold: (b.regulariser.clone(), b.mean), better: (best.regulariser.clone(), best.mean) }));
            }
            for t in rows.iter().filter(|r| !r.bold && r.mean == b.mean) {
                out.push(at(Finding::UnmarkedTie { bold: (b.regulariser.clone(), b.mean), tie: t.regulariser.clone() }));
            }
        }
        if matches!(metric, Metric::Fluctuation | Metric::Smoothness) {
            for r in &rows {
                if let Some(std) = r.std.filter(|s| *s > r.mean) {
                    out.push(at(Finding::SpreadAboveMean { row: r.regulariser.clone(), mean: r.mean, std }));
                }
            }
        }
    }
    out
}

/// The paper's number of the table a suite table transcribes.
pub fn paper_table_label(table: &str) -> String {
    match table {
        "wave_reward" => "Table II (reward)".into(),
        "wave_fluctuation" => "Table II (fluctuation)".into(),
        "dmc_reward" => "Table III".into(),
        "dmc_fluctuation" => "Table IV".into(),
        "gym_reward" => "Table V (reward)".into(),
        "gym_fluctuation" => "Table V (fluctuation)".into(),
        other => other.into(),
    }
}

/// The section: one row per finding; `label` names a regulariser, `column` a task.
pub fn section(found: &[Located], label: &dyn Fn(&str) -> String, column: &dyn Fn(&str) -> String) -> TextTable {
    let mut rows: Vec<Vec<String>> = found
        .iter()
        .map(|f| {
            let text = match &f.finding {
                Finding::BoldNotBest { bold, better } => {
                    format!("{} {} is bold, but {} {} is better", label(&bold.0), bold.1, label(&better.0), better.1)
                }
                Finding::UnmarkedTie { bold, tie } => format!("{} {} is bold; {} prints the same mean and is not", label(&bold.0), bold.1, label(tie)),
                Finding::SpreadAboveMean { row, mean, std } => format!("{} {mean} ± {std}: the spread exceeds the mean of a non-negative quantity", label(row)),
            };
            vec![paper_table_label(&f.table), column(&f.task), f.algorithm.to_uppercase(), text]
        })
        .collect();
    if rows.is_empty() {
        rows.push(["–", "–", "–", "none"].map(String::from).to_vec());
    }
    TextTable {
        title: "The paper's bolding".into(),
        intro: "Each of the paper's tables bolds the best mean of an algorithm's rows in a column. Checked from its numbers as printed \
                (`reports/paper/*.yaml`, `bold: true` where the paper bolds): a bold cell another row beats, a row that ties the bold one \
                unmarked, and a spread above the mean of a quantity that cannot be negative."
            .into(),
        header: ["table", "column", "algorithm", "finding"].map(String::from).to_vec(),
        widths_cm: vec![4.0, 3.0, 2.5, 13.0],
        bold_column: None,
        rows,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ranking(table: &str) -> Option<Ranking> {
        match table {
            "wave_reward" | "dmc_reward" | "gym_reward" => Some((true, Metric::Score)),
            "wave_fluctuation" | "dmc_fluctuation" | "gym_fluctuation" => Some((false, Metric::Fluctuation)),
            _ => None,
        }
    }

    /// From the stored numbers alone: the four cells the paper bolds wrongly
    /// or ties unmarked, and the spreads above their means.
    #[test]
    fn the_papers_four_misbolded_cells_are_found_from_its_numbers() {
        let files = super::super::paper::load_paper(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../reports/paper")).unwrap();
        let values: Vec<&PaperValue> = files.iter().flat_map(|f| &f.values).collect();
        assert_eq!(values.iter().filter(|v| v.bold).count(), 42, "the paper bolds 42 cells");
        let found = check(&values, &ranking);
        let bolding: Vec<(&str, &str, &str, &Finding)> = found
            .iter()
            .filter(|f| !matches!(f.finding, Finding::SpreadAboveMean { .. }))
            .map(|f| (f.table.as_str(), f.task.as_str(), f.algorithm.as_str(), &f.finding))
            .collect();
        let s = |r: &str, m: f64| (r.to_owned(), m);
        assert_eq!(
            bolding,
            vec![
                ("dmc_reward", "reacher_easy", "ddpg", &Finding::BoldNotBest { bold: s("grad_caps", 928.26), better: s("caps", 928.82) }),
                ("dmc_fluctuation", "reacher_easy", "td3", &Finding::BoldNotBest { bold: s("grad_caps", 66.20), better: s("caps", 40.39) }),
                ("wave_reward", "wave_square", "sac", &Finding::UnmarkedTie { bold: s("grad_caps", -14.3), tie: "vanilla".into() }),
                ("wave_fluctuation", "wave_square", "sac", &Finding::UnmarkedTie { bold: s("caps", 0.14), tie: "grad_caps".into() }),
            ]
        );
        let spreads: Vec<(&str, &str, &str)> = found
            .iter()
            .filter_map(|f| match &f.finding {
                Finding::SpreadAboveMean { row, .. } => Some((f.table.as_str(), f.task.as_str(), row.as_str())),
                _ => None,
            })
            .collect();
        assert_eq!(
            spreads,
            vec![
                ("dmc_fluctuation", "ball_in_cup_catch", "grad_caps"),
                ("wave_fluctuation", "wave_square", "vanilla"),
                ("wave_fluctuation", "wave_square", "caps"),
                ("wave_fluctuation", "wave_square", "grad_caps"),
            ]
        );
    }

    #[test]
    fn a_correct_bold_has_no_finding_and_lower_is_better_is_respected() {
        let v = |reg: &str, mean: f64, bold: bool| PaperValue {
            table: "dmc_fluctuation".into(),
            task: "t".into(),
            algorithm: "sac".into(),
            regulariser: reg.into(),
            mean,
            std: Some(0.1),
            bold,
        };
        let rows = [v("vanilla", 3.0, false), v("caps", 1.0, true), v("grad_caps", 2.0, false)];
        assert!(check(&rows.iter().collect::<Vec<_>>(), &ranking).is_empty());
        let rows = [v("vanilla", 3.0, false), v("caps", 1.0, false), v("grad_caps", 2.0, true)];
        assert_eq!(
            check(&rows.iter().collect::<Vec<_>>(), &ranking)[0].finding,
            Finding::BoldNotBest { bold: ("grad_caps".into(), 2.0), better: ("caps".into(), 1.0) }
        );
    }
}
