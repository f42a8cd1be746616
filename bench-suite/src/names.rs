//! The one rule for every name that becomes part of a path: an experiment's,
//! a group's, a profile's, a table's or a figure's.
//!
//! A name is a plain, portable file name: 1 to [`MAX_NAME_LEN`] characters of
//! ASCII letters, digits, `_`, `-` and `.`, beginning with a letter, a digit
//! or `_`. So it never holds a separator (every path made of it stays in its
//! folder), is never hidden (a leading `.` would hide results from `report`
//! and collide with the harness's own `.partial-` temporaries and `.slurm/`
//! records), never reads as an option (`-`), and means the same on every
//! file system the suite writes to. A run id is made of such names, a task,
//! an algorithm, a regulariser, a λ_T and a seed; [`MAX_RUN_ID_LEN`] keeps the
//! longest file derived from it (`<id>.timing.json`) within the 255 bytes
//! (`NAME_MAX`) of Linux's file systems.
use std::path::{Path, PathBuf};

/// The longest name.
pub const MAX_NAME_LEN: usize = 64;

/// The longest run id: its longest derived file, `<id>.timing.json` or
/// `<id>.failed.json`, then has at most 255 bytes.
pub const MAX_RUN_ID_LEN: usize = 255 - ".timing.json".len();

/// What names are made of, for messages.
pub const RULE: &str = "1 to 64 ASCII letters, digits, `_`, `-` or `.`, beginning with a letter, a digit or `_`";

/// Why `name` is not a plain name, if it is not: `"`x` is not a plain name
/// (it holds '/'; a name is …)"`.
pub fn check(name: &str) -> Result<(), String> {
    let why = if name.is_empty() {
        Some("it is empty".to_owned())
    } else if let Some(bad) = name.chars().find(|c| !(c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))) {
        Some(format!("it holds {bad:?}"))
    } else if let Some(first) = name.chars().next().filter(|c| !(c.is_ascii_alphanumeric() || *c == '_')) {
        Some(format!("it begins with {first:?}"))
    } else if name.len() > MAX_NAME_LEN {
        Some(format!("it has {} characters", name.len()))
    } else {
        None
    };
    match why {
        Some(why) => Err(format!("`{}` is not a plain name ({why}; a name is {RULE})", name.escape_debug())),
        None => Ok(()),
    }
}

/// Whether `name` is a plain name.
pub fn is_plain(name: &str) -> bool {
    check(name).is_ok()
}

/// `dir/name`, where `name` (a file name derived from plain names) must be
/// one path component that stays in `dir`; an error otherwise.
pub fn file_in(dir: &Path, name: &str) -> anyhow::Result<PathBuf> {
    let component_ok = !name.is_empty() && name != "." && name != ".." && !name.contains(['/', '\\', '\0']);
    anyhow::ensure!(component_ok, "`{}` is not a file name inside {}", name.escape_debug(), dir.display());
    anyhow::ensure!(name.len() <= 255, "`{name}` is longer than a file name may be (255 bytes)");
    Ok(dir.join(name))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_names_pass_and_every_kind_of_path_is_refused() {
        for ok in ["main", "short_sac", "forms_walker_lambda_0p1", "a.b-c", "_x", "9lives", &"x".repeat(MAX_NAME_LEN)] {
            assert!(is_plain(ok), "{ok}");
        }
        for bad in ["", ".", "..", "../../x", "/abs/x", "a/b", ".hidden", ".partial-x", "-rf", "a b", "a\nb", "é", "a:b", &"x".repeat(MAX_NAME_LEN + 1)] {
            assert!(!is_plain(bad), "{bad:?}");
        }
    }

    #[test]
    fn messages_name_the_character_or_the_length() {
        assert!(check("a/b").unwrap_err().starts_with("`a/b` is not a plain name (it holds '/'"), "{}", check("a/b").unwrap_err());
        assert!(check("a\nb").unwrap_err().contains("`a\\nb`"), "{}", check("a\nb").unwrap_err());
        assert!(check(".x").unwrap_err().contains("it begins with '.'"));
        assert!(check(&"y".repeat(65)).unwrap_err().contains("it has 65 characters"));
        assert!(check("").unwrap_err().contains("it is empty"));
    }

    #[test]
    fn a_file_in_a_folder_is_one_component() {
        let d = Path::new("/r/exp");
        assert_eq!(file_in(d, "a-s0.json").unwrap(), Path::new("/r/exp/a-s0.json"));
        for bad in ["", ".", "..", "../x", "a/b", "a\0b"] {
            assert!(file_in(d, bad).is_err(), "{bad:?}");
        }
        assert!(file_in(d, &"z".repeat(256)).is_err());
    }
}
