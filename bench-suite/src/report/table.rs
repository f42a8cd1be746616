//! One table model, several markups. A [`Table`] is built once; each
//! [`Markup`] only says how to open, head, write a row, separate sections and
//! close (as hyperfine's `export/markup.rs`).

/// A table cell.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    /// Text (plain; markups escape it).
    pub text: String,
    /// Typeset in bold (the best value of its column).
    pub bold: bool,
    /// Marked as tied with the best value of its column.
    pub tied: bool,
}

impl Cell {
    /// A plain cell.
    pub fn plain(text: impl Into<String>) -> Self {
        Self { text: text.into(), bold: false, tied: false }
    }
}

/// A titled group of columns (e.g. a task with "ours" and "paper").
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnGroup {
    /// Group title.
    pub title: String,
    /// Sub-column titles.
    pub columns: Vec<String>,
}

/// A table: a header of column groups, then sections of rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Caption.
    pub caption: String,
    /// LaTeX label.
    pub label: String,
    /// Title of the row-label column.
    pub row_header: String,
    /// Column groups, left to right.
    pub groups: Vec<ColumnGroup>,
    /// Sections (separated by a rule) of `(row label, cells)`.
    pub sections: Vec<Vec<(String, Vec<Cell>)>>,
}

impl Table {
    fn width(&self) -> usize {
        self.groups.iter().map(|g| g.columns.len()).sum()
    }
}

/// The hooks of one output format.
pub trait Markup {
    /// Everything before the header.
    fn begin(&self, t: &Table) -> String;
    /// The header rows.
    fn header(&self, t: &Table) -> String;
    /// One body row.
    fn row(&self, label: &str, cells: &[Cell]) -> String;
    /// Between sections.
    fn section_break(&self, t: &Table) -> String;
    /// Everything after the last row.
    fn end(&self, t: &Table) -> String;
}

/// Renders `t` in `markup`.
pub fn render(t: &Table, markup: &dyn Markup) -> String {
    let mut out = markup.begin(t);
    out += &markup.header(t);
    for (i, section) in t.sections.iter().enumerate() {
        if i > 0 {
            out += &markup.section_break(t);
        }
        for (label, cells) in section {
            out += &markup.row(label, cells);
        }
    }
    out += &markup.end(t);
    out
}

/// LaTeX with booktabs, as the paper's tables.
pub struct Latex;

/// `s` as LaTeX text: its special characters escaped, the symbols the tables
/// use in math mode; `λ_T` as one symbol, and `10^-2` or `10⁻²` as a power.
pub fn latex_escape(s: &str) -> String {
    let mut o = String::new();
    let chars: Vec<char> = s.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        let ch = chars[i];
        i += 1;
        match ch {
            'λ' if chars.get(i) == Some(&'_') && chars.get(i + 1).is_some_and(|c| c.is_ascii_alphanumeric()) => {
                o.push_str(&format!("$\\lambda_{}$", chars[i + 1]));
                i += 2;
            }
            // An exponent: `^-2`, `^2`, or superscript characters (`⁻²`).
            '^' if chars.get(i).is_some_and(|c| *c == '-' || c.is_ascii_digit()) => {
                let mut exponent = String::from(chars[i]);
                i += 1;
                while let Some(c) = chars.get(i).filter(|c| c.is_ascii_digit()) {
                    exponent.push(*c);
                    i += 1;
                }
                o.push_str(&format!("$^{{{exponent}}}$"));
            }
            c if superscript(c).is_some() => {
                let mut exponent = String::new();
                i -= 1;
                while let Some(d) = chars.get(i).and_then(|c| superscript(*c)) {
                    exponent.push(d);
                    i += 1;
                }
                o.push_str(&format!("$^{{{exponent}}}$"));
            }
            '&' | '%' | '$' | '#' | '_' | '{' | '}' => {
                o.push('\\');
                o.push(ch);
            }
            '±' => o.push_str("$\\pm$"),
            '√' => o.push_str("$\\surd$"),
            'Δ' => o.push_str("$\\Delta$"),
            '÷' => o.push_str("$\\div$"),
            '₁' => o.push_str("$_1$"),
            '₂' => o.push_str("$_2$"),
            '·' => o.push_str("$\\cdot$"),
            '−' => o.push('-'),
            '↑' => o.push_str("$\\uparrow$"),
            '↓' => o.push_str("$\\downarrow$"),
            'λ' => o.push_str("$\\lambda$"),
            'τ' => o.push_str("$\\tau$"),
            'δ' => o.push_str("$\\delta$"),
            '×' => o.push_str("$\\times$"),
            '≈' => o.push_str("$\\approx$"),
            '≤' => o.push_str("$\\leq$"),
            '≥' => o.push_str("$\\geq$"),
            '‖' => o.push_str("$\\|$"),
            '½' => o.push_str("$\\frac{1}{2}$"),
            '⁼' => o.push_str("$^{=}$"),
            '‡' => o.push_str("\\ddag{}"),
            'ˢ' => o.push_str("$^{s}$"),
            '§' => o.push_str("\\S{}"),
            '^' => o.push_str("\\textasciicircum{}"),
            '~' => o.push_str("\\textasciitilde{}"),
            '\\' => o.push_str("\\textbackslash{}"),
            _ => o.push(ch),
        }
    }
    o
}

/// The digit or minus sign a superscript character stands for.
fn superscript(c: char) -> Option<char> {
    match c {
        '⁻' => Some('-'),
        '⁰' => Some('0'),
        '¹' => Some('1'),
        '²' => Some('2'),
        '³' => Some('3'),
        '⁴'..='⁹' => char::from_u32(c as u32 - '⁴' as u32 + '4' as u32),
        _ => None,
    }
}

impl Markup for Latex {
    fn begin(&self, t: &Table) -> String {
        format!(
            // A table wider than the text is scaled down to its width (graphicx's
            // \resizebox, which reads the box's natural \width); a narrower one is not.
            "% Generated by `bench-suite report`; do not edit. Needs booktabs and graphicx.\n\\begin{{table}}\n\\centering\n\\resizebox{{\\ifdim\\width>\\linewidth\\linewidth\\else\\width\\fi}}{{!}}{{%\n\\begin{{tabular}}{{@{{}}l{}@{{}}}}\n\\toprule\n",
            "c".repeat(t.width())
        )
    }
    fn header(&self, t: &Table) -> String {
        let mut top = latex_escape(&t.row_header);
        let mut rules = String::new();
        let mut sub = String::new();
        let mut col = 2;
        for g in &t.groups {
            let n = g.columns.len();
            top += &format!(" & \\multicolumn{{{n}}}{{c}}{{{}}}", latex_escape(&g.title));
            rules += &format!("\\cmidrule(lr){{{col}-{}}}", col + n - 1);
            for c in &g.columns {
                sub += &format!(" & {}", latex_escape(c));
            }
            col += n;
        }
        format!("{top} \\\\\n{rules}\n{sub} \\\\\n\\midrule\n")
    }
    fn row(&self, label: &str, cells: &[Cell]) -> String {
        let mut s = latex_escape(label);
        for c in cells {
            let text = latex_escape(&c.text);
            let text = if c.tied { format!("{text}$^{{=}}$") } else { text };
            s += &if c.bold { format!(" & \\textbf{{{text}}}") } else { format!(" & {text}") };
        }
        s + " \\\\\n"
    }
    fn section_break(&self, _t: &Table) -> String {
        "\\midrule\n".into()
    }
    fn end(&self, t: &Table) -> String {
        format!("\\bottomrule\n\\end{{tabular}}}}%\n\\caption{{{}}}\n\\label{{{}}}\n\\end{{table}}\n", latex_escape(&t.caption), t.label)
    }
}

/// GitHub-flavoured Markdown.
pub struct Markdown;

fn md_escape(s: &str) -> String {
    s.replace('|', "\\|")
}

impl Markup for Markdown {
    fn begin(&self, t: &Table) -> String {
        format!("**{}**\n\n", md_escape(&t.caption))
    }
    fn header(&self, t: &Table) -> String {
        let mut head = format!("| {} |", md_escape(&t.row_header));
        let mut rule = String::from("|---|");
        for g in &t.groups {
            for c in &g.columns {
                head += &format!(" {} ({}) |", md_escape(&g.title), md_escape(c));
                rule += "---:|";
            }
        }
        format!("{head}\n{rule}\n")
    }
    fn row(&self, label: &str, cells: &[Cell]) -> String {
        let mut s = format!("| {} |", md_escape(label));
        for c in cells {
            let text = md_escape(&c.text);
            let text = if c.tied { format!("{text} ⁼") } else { text };
            s += &if c.bold && !text.is_empty() { format!(" **{text}** |") } else { format!(" {text} |") };
        }
        s + "\n"
    }
    fn section_break(&self, t: &Table) -> String {
        // Markdown has no mid-table rule: an empty row stands in for it.
        format!("|{}\n", " |".repeat(t.width() + 1))
    }
    fn end(&self, _t: &Table) -> String {
        "\n".into()
    }
}

/// A table of sentences (the claims audit, the paper's bolding): a section of
/// its own, with an introduction, in both outputs; in LaTeX a `longtable`
/// whose columns wrap at the given widths and which breaks across pages.
#[derive(Debug, Clone, PartialEq)]
pub struct TextTable {
    /// The section's title.
    pub title: String,
    /// The paragraph before the table (Markdown's `*…*` and `` `…` `` are dropped in LaTeX).
    pub intro: String,
    /// Column titles.
    pub header: Vec<String>,
    /// Column widths in LaTeX, in cm.
    pub widths_cm: Vec<f64>,
    /// A column typeset in bold (the verdict).
    pub bold_column: Option<usize>,
    /// Rows of cells.
    pub rows: Vec<Vec<String>>,
}

impl TextTable {
    /// The Markdown section.
    pub fn markdown(&self) -> String {
        let mut md = format!("## {}\n\n{}\n\n| {} |\n|{}\n", self.title, self.intro, self.header.join(" | "), "---|".repeat(self.header.len()));
        for row in &self.rows {
            let cells: Vec<String> = row
                .iter()
                .enumerate()
                .map(|(i, c)| {
                    let c = c.replace('|', "\\|");
                    if Some(i) == self.bold_column { format!("**{c}**") } else { c }
                })
                .collect();
            md += &format!("| {} |\n", cells.join(" | "));
        }
        md + "\n"
    }

    /// The LaTeX section (needs booktabs and longtable).
    pub fn latex(&self) -> String {
        let plain = |s: &str| latex_escape(&s.replace(['*', '`'], ""));
        // Ragged right: justified text in a narrow column spreads two words across it.
        let columns: String = self.widths_cm.iter().map(|w| format!(">{{\\raggedright\\arraybackslash}}p{{{w}cm}}")).collect();
        let header = self.header.iter().map(|h| plain(h)).collect::<Vec<_>>().join(" & ");
        let mut out = format!(
            "\\section{{{}}}\n{}\n\n{{\\small\n\\begin{{longtable}}{{@{{}}{columns}@{{}}}}\n\\toprule\n{header} \\\\\n\\midrule\n\\endhead\n",
            plain(&self.title),
            plain(&self.intro)
        );
        for row in &self.rows {
            let cells: Vec<String> =
                row.iter().enumerate().map(|(i, c)| if Some(i) == self.bold_column { format!("\\textbf{{{}}}", plain(c)) } else { plain(c) }).collect();
            out += &format!("{} \\\\\n", cells.join(" & "));
        }
        out + "\\bottomrule\n\\end{longtable}\n}\n"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Table {
        Table {
            caption: "Average reward ↑".into(),
            label: "tab:x".into(),
            row_header: "Method".into(),
            groups: vec![ColumnGroup { title: "Square_wave".into(), columns: vec!["ours".into(), "paper".into()] }],
            sections: vec![
                vec![("Vanilla".into(), vec![Cell::plain("-1.0 ± 0.5"), Cell { text: "-2.0".into(), bold: true, tied: false }])],
                vec![("CAPS".into(), vec![Cell { text: "3".into(), bold: false, tied: true }, Cell::plain("")])],
            ],
        }
    }

    #[test]
    fn latex_text_writes_symbols_and_powers_as_maths() {
        assert_eq!(latex_escape("in units of 10^-2"), "in units of 10$^{-2}$");
        assert_eq!(latex_escape("in units of 10⁻² (λ_T = 1)"), "in units of 10$^{-2}$ ($\\lambda_T$ = 1)");
        assert_eq!(latex_escape("λ = 0.1, a^b, x_1"), "$\\lambda$ = 0.1, a\\textasciicircum{}b, x\\_1");
        assert_eq!(latex_escape("‡2 § 50 %"), "\\ddag{}2 \\S{} 50 \\%");
        assert_eq!(latex_escape("‡2ˢ1"), "\\ddag{}2$^{s}$1");
    }

    #[test]
    fn a_text_table_is_a_section_in_both_outputs() {
        let t = TextTable {
            title: "Claims audit".into(),
            intro: "Checked *with* `intervals`.".into(),
            header: vec!["§".into(), "claim".into(), "ours".into()],
            widths_cm: vec![1.0, 6.0, 2.0],
            bold_column: Some(2),
            rows: vec![vec!["§IV-B".into(), "a | b, 50 %".into(), "holds".into()]],
        };
        assert_eq!(
            t.markdown(),
            "## Claims audit\n\nChecked *with* `intervals`.\n\n| § | claim | ours |\n|---|---|---|\n| §IV-B | a \\| b, 50 % | **holds** |\n\n"
        );
        let tex = t.latex();
        assert!(tex.starts_with("\\section{Claims audit}\nChecked with intervals.\n"), "{tex}");
        let column = |w: &str| format!(">{{\\raggedright\\arraybackslash}}p{{{w}cm}}");
        assert!(tex.contains(&format!("\\begin{{longtable}}{{@{{}}{}{}{}@{{}}}}", column("1"), column("6"), column("2"))), "{tex}");
        assert!(tex.contains("\\S{}IV-B & a | b, 50 \\% & \\textbf{holds} \\\\\n"), "{tex}");
    }

    #[test]
    fn latex_hooks() {
        let t = sample();
        assert_eq!(Latex.row("A_b", &[Cell::plain("1 ± 2")]), "A\\_b & 1 $\\pm$ 2 \\\\\n");
        assert_eq!(Latex.row("x", &[Cell { text: "5".into(), bold: true, tied: false }]), "x & \\textbf{5} \\\\\n");
        assert_eq!(Latex.row("x", &[Cell { text: "5".into(), bold: false, tied: true }]), "x & 5$^{=}$ \\\\\n");
        assert_eq!(Latex.header(&t), "Method & \\multicolumn{2}{c}{Square\\_wave} \\\\\n\\cmidrule(lr){2-3}\n & ours & paper \\\\\n\\midrule\n");
        assert!(Latex.begin(&t).contains("\\begin{tabular}{@{}lcc@{}}"));
        assert!(Latex.end(&t).contains("\\caption{Average reward $\\uparrow$}"));
        let full = render(&t, &Latex);
        assert_eq!(full.matches("\\midrule").count(), 2);
        // Scaled to the text width only when wider: the tabular is the box's one argument.
        assert!(full.contains("\\resizebox{\\ifdim\\width>\\linewidth\\linewidth\\else\\width\\fi}{!}{%\n\\begin{tabular}"), "{full}");
        assert!(full.contains("\\end{tabular}}%\n\\caption"), "{full}");
    }

    #[test]
    fn markdown_hooks() {
        let t = sample();
        assert_eq!(Markdown.header(&t), "| Method | Square_wave (ours) | Square_wave (paper) |\n|---|---:|---:|\n");
        assert_eq!(Markdown.row("a|b", &[Cell { text: "1".into(), bold: true, tied: false }, Cell::plain("")]), "| a\\|b | **1** |  |\n");
        assert_eq!(Markdown.row("a", &[Cell { text: "1".into(), bold: false, tied: true }]), "| a | 1 ⁼ |\n");
        assert_eq!(Markdown.section_break(&t), "| | | |\n");
    }
}
