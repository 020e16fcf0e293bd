//! The rule for the names a model carries (task parameters, time, outputs).
//!
//! Names travel from CSV headers and command lines into model files, and from model files into
//! generated source code, printed equations and terminals. They are checked where they enter
//! (the model-file loader, [`crate::data::Task::new`], the CSV reader), so that no name can
//! carry markup, line breaks or control characters into any of those. The backends escape what
//! they print as well (defence in depth); this rule is what keeps the names readable.
//!
//! A name is 1 to [`MAX_NAME_CHARS`] characters: a letter or `_` first, then letters, digits,
//! `_`, `.` and `-`. "Letter" and "digit" are Unicode's alphabetic and numeric characters, so
//! `γ1` or `Δx` are names; punctuation, spaces, symbols, control and formatting characters
//! (including the bidirectional overrides) are not.

use std::fmt;

/// Most characters a name may have.
pub const MAX_NAME_CHARS: usize = 64;

/// Why a name breaks the rule.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NameProblem(String);

impl fmt::Display for NameProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for NameProblem {}

/// The rule in one sentence, for error messages and documentation.
pub const NAME_RULE: &str =
    "a name is a letter or `_` followed by letters, digits, `_`, `.` or `-`, \
                             at most 64 characters";

/// `name` quoted for a message: Rust's escaping, so control and formatting characters show as
/// `\u{…}` instead of acting on the terminal.
pub fn quoted(name: &str) -> String {
    format!("\"{}\"", name.escape_debug())
}

fn allowed_first(c: char) -> bool {
    c.is_alphabetic() || c == '_'
}

fn allowed_rest(c: char) -> bool {
    c.is_alphanumeric() || matches!(c, '_' | '.' | '-')
}

/// Checks `name` against the rule, naming the first offending character and its position.
pub fn check_name(name: &str) -> Result<(), NameProblem> {
    let count = name.chars().count();
    if count == 0 {
        return Err(NameProblem("empty name".into()));
    }
    for (i, c) in name.chars().enumerate() {
        let ok = if i == 0 {
            allowed_first(c)
        } else {
            allowed_rest(c)
        };
        if !ok {
            return Err(NameProblem(format!(
                "{} has `{}` (U+{:04X}) at character {}: {NAME_RULE}",
                quoted(name),
                c.escape_debug(),
                c as u32,
                i + 1
            )));
        }
    }
    if count > MAX_NAME_CHARS {
        return Err(NameProblem(format!(
            "{} is {count} characters long, over the limit of {MAX_NAME_CHARS}",
            quoted(name)
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ordinary_names_pass() {
        for name in [
            "g",
            "g1",
            "t",
            "s",
            "x",
            "qw",
            "pos_x",
            "joint-1.angle",
            "_tmp",
            "γ1",
            "Δx",
            "τ",
            "X2",
        ] {
            assert_eq!(check_name(name), Ok(()), "{name}");
        }
        assert_eq!(check_name(&"a".repeat(MAX_NAME_CHARS)), Ok(()));
    }

    #[test]
    fn markup_control_and_formatting_characters_are_refused() {
        let cases = [
            ("", "empty name"),
            ("x */ __asm__(\"\")", "U+0020"),
            ("x*/", "U+002A"),
            ("a\nb", "U+000A"),
            ("a\\", "U+005C"),
            ("a??/", "U+003F"),
            ("a\u{202e}b", "U+202E"),
            ("a\u{200b}", "U+200B"),
            ("a\0", "U+0000"),
            ("1x", "U+0031"),
            ("-x", "U+002D"),
            ("x y", "U+0020"),
            ("a,b", "U+002C"),
            ("a=b", "U+003D"),
            ("\"x\"", "U+0022"),
        ];
        for (name, expect) in cases {
            let err = check_name(name).expect_err(name).to_string();
            assert!(err.contains(expect), "{name:?}: `{err}` lacks `{expect}`");
            assert!(!err.contains('\n') && !err.contains('\u{202e}'), "{err:?}");
        }
        let long = "a".repeat(MAX_NAME_CHARS + 1);
        assert!(check_name(&long).unwrap_err().to_string().contains("65"));
    }
}
