//! Where an error points: serde's location where it has one, else the line
//! of the key the error is about, found in the file's own text.
use std::path::Path;

use super::{ConfigError, Experiment};

impl Experiment {
    pub(super) fn invalid(&self, at: Option<&serde_saphyr::Location>, path: String, message: String) -> ConfigError {
        let (line, column) = at.map_or((0, 0), |l| (l.line(), l.column()));
        ConfigError::Invalid { file: self.path.clone(), line, column, path, message }
    }

    /// An error at the first line of `text` that is the key `key` (the
    /// file's own text, for values serde has no location for).
    pub(super) fn invalid_at_key(&self, text: &str, key: &str, path: String, message: String) -> ConfigError {
        self.invalid_at_keys(text, &[key], path, message)
    }

    /// An error at the first mention of `group` at or after the line that
    /// names the table or figure `name` in `section` (block or flow style).
    pub(super) fn invalid_at_reference(&self, text: &str, section: &str, name: &str, group: &str, path: String, message: String) -> ConfigError {
        let lines: Vec<&str> = text.lines().collect();
        let start = lines.iter().position(|l| l.trim_start().starts_with(&format!("{section}:"))).unwrap_or(0);
        let named = (start..lines.len()).find(|&i| lines[i].contains(&format!("name: {name}")));
        let found = named.and_then(|n| {
            (n..lines.len()).find_map(|i| {
                // The name as a whole value: after `:`, `[` or `,`, and not the start of a longer name.
                let line = lines[i];
                let at = line.match_indices(group).map(|(c, _)| c).find(|&c| {
                    let whole = !line[c + group.len()..].starts_with(|ch: char| ch.is_alphanumeric() || ch == '_');
                    whole && line[..c].trim_end().ends_with([':', '[', ','])
                })?;
                Some((i as u64 + 1, at as u64 + 1))
            })
        });
        let (line, column) = found.unwrap_or((0, 0));
        ConfigError::Invalid { file: self.path.clone(), line, column, path, message }
    }

    /// An error at the line `name: <name>` of the first entry of `section`
    /// (`tables`, `figures`) with that name.
    pub(super) fn invalid_at_named(&self, text: &str, section: &str, name: &str, path: String, message: String) -> ConfigError {
        self.invalid_at_named_nth(text, section, name, 1, path, message)
    }

    /// As [`Self::invalid_at_named`], at the `nth` entry with that name.
    pub(super) fn invalid_at_named_nth(&self, text: &str, section: &str, name: &str, nth: usize, path: String, message: String) -> ConfigError {
        let lines: Vec<&str> = text.lines().collect();
        let start = lines.iter().position(|l| l.trim_start().starts_with(&format!("{section}:"))).unwrap_or(0);
        let quoted = [format!("name: {name}"), format!("name: \"{name}\""), format!("name: '{name}'")];
        let found = (start..lines.len())
            .filter_map(|i| {
                let at = quoted.iter().find_map(|q| {
                    lines[i].find(q.as_str()).filter(|&c| lines[i][c + q.len()..].starts_with([',', '}', ' ', '#']) || lines[i].len() == c + q.len())
                })?;
                Some((i as u64 + 1, at as u64 + 1))
            })
            .nth(nth.saturating_sub(1));
        let (line, column) = found.unwrap_or((0, 0));
        ConfigError::Invalid { file: self.path.clone(), line, column, path, message }
    }

    /// An error at the last of `keys`, each looked up after the one before (a
    /// section, then a key in it; block or flow style); where that chain is
    /// not in the file, at the first mention of the last key.
    pub(super) fn invalid_at_keys(&self, text: &str, keys: &[&str], path: String, message: String) -> ConfigError {
        let lines: Vec<&str> = text.lines().collect();
        // `key:` where a key can stand: first on its line (after any `- `), or
        // after `{` or `,` in a flow mapping; quoted or not.
        let is_key_at = |line: &str, at: usize, key: &str| {
            let before = line[..at].trim_end_matches(['"', '\'']).trim_end();
            let after = line[at + key.len()..].trim_start_matches(['"', '\'']);
            after.starts_with(':') && (before.is_empty() || before == "-" || before.ends_with(" -") || before.ends_with(['{', ',']))
        };
        // The first such `key` at or after byte `from.1` of line `from.0`.
        let key_at = |from: (usize, usize), key: &str| {
            (from.0..lines.len()).find_map(|i| {
                let start = if i == from.0 { from.1.min(lines[i].len()) } else { 0 };
                let at = lines[i][start..].match_indices(key).map(|(c, _)| start + c).find(|&c| is_key_at(lines[i], c, key))?;
                Some((i, at))
            })
        };
        let chain = keys.iter().try_fold(None, |at: Option<(usize, usize)>, key| key_at(at.map_or((0, 0), |(i, c)| (i, c + 1)), key).map(Some)).flatten();
        let found = chain.or_else(|| keys.last().and_then(|k| key_at((0, 0), k))).map(|(i, c)| (i, c as u64 + 1));
        let (line, column) = found.map_or((0, 0), |(i, c)| (i as u64 + 1, c));
        ConfigError::Invalid { file: self.path.clone(), line, column, path, message }
    }
}

/// `Spanned` values add a `.value` step to the path; users never write it.
pub(super) fn tidy_path(p: &str) -> String {
    let p = p.strip_suffix(".value").unwrap_or(p);
    if p.is_empty() || p == "." { "(top level)".into() } else { p.to_owned() }
}

/// serde-saphyr's message starts `error: line L column C: `, which the error
/// already says up front; its snippet names the input `<input>`: name the file.
pub(super) fn tidy_message(message: &str, file: &Path) -> String {
    let (first, rest) = message.split_once('\n').unwrap_or((message, ""));
    let first = first.trim().strip_prefix("error: ").unwrap_or(first.trim());
    let first = match first.split_once(": ") {
        Some((pos, msg)) if pos.starts_with("line ") => msg,
        _ => first,
    };
    if rest.is_empty() { first.to_owned() } else { format!("{first}\n{}", rest.replace("<input>", &file.display().to_string())) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_lose_the_spanned_step_and_messages_their_repeated_position() {
        assert_eq!(tidy_path("groups.main.tasks[1].value"), "groups.main.tasks[1]");
        assert_eq!(tidy_path(""), "(top level)");
        let message = "error: line 3 column 5: unknown field `stpes`\n --> <input>:3:5";
        assert_eq!(tidy_message(message, Path::new("e.yaml")), "unknown field `stpes`\n --> e.yaml:3:5");
    }
}
