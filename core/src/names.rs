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

/// `name` quoted for a message: `"` and `\` escaped, then [`shown`], so control and formatting
/// characters show as `\u{…}` instead of acting on the terminal.
pub fn quoted(name: &str) -> String {
    // Quotes and backslashes escaped first, so the quoted text reads unambiguously.
    format!(
        "\"{}\"",
        shown(&name.replace('\\', "\\\\").replace('"', "\\\""))
    )
}

/// Most characters of a user-supplied value echoed in a message by [`shown`].
pub const MAX_SHOWN_CHARS: usize = 80;

/// Whether `c` must not reach a terminal as it is: control characters (C0, DEL, C1: ESC
/// starts terminal escape sequences), and the formatting characters that reorder or hide text
/// (bidirectional embeddings, overrides and isolates, zero-width characters, the BOM).
pub fn is_unsafe_for_terminal(c: char) -> bool {
    c.is_control()
        || matches!(c,
            '\u{200B}'..='\u{200F}'
            | '\u{202A}'..='\u{202E}'
            | '\u{2060}'..='\u{2069}'
            | '\u{061C}'
            | '\u{FEFF}'
            | '\u{FFF9}'..='\u{FFFB}')
}

/// `text` made safe for a terminal: every character of [`is_unsafe_for_terminal`] written as
/// `\u{…}`, but for line breaks and tabs, which a message's layout uses. For whole messages;
/// a single value echoed in one goes through [`shown`].
pub fn terminal_safe(text: &str) -> String {
    escaped(text, true)
}

fn escaped(text: &str, keep_layout: bool) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '\n' | '\t' if keep_layout => out.push(c),
            '\t' => out.push_str("\\t"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            c if is_unsafe_for_terminal(c) => out.push_str(&format!("\\u{{{:x}}}", c as u32)),
            c => out.push(c),
        }
    }
    out
}

/// A user-supplied value (a cell, an option's text, a task name) as a message echoes it: every
/// character of [`is_unsafe_for_terminal`] (line breaks and tabs too) as `\u{…}`, `\n` or
/// `\t`, and cut to [`MAX_SHOWN_CHARS`] characters with the length said, so that
/// a 10 MB cell does not become a 10 MB message. The one function every such value goes
/// through.
pub fn shown(text: &str) -> String {
    let count = text.chars().count();
    if count <= MAX_SHOWN_CHARS {
        return escaped(text, false);
    }
    let head: String = text.chars().take(MAX_SHOWN_CHARS).collect();
    format!("{}… ({count} characters)", escaped(&head, false))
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
