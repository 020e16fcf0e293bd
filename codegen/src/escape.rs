//! Text on its way into generated source: the one place where anything that is not the
//! generator's own syntax (names from the model file, the model's file name, printed
//! equations, which contain those names) is made inert for the context it lands in.
//!
//! Model files are untrusted input. The loader already refuses names outside the rule of
//! [`eqln_core::names`]; the backends still pass every piece of such text through these
//! functions, so that a model built in memory, an older file or a file name chosen by someone
//! else cannot close a comment or a literal and put code into a robot controller.
//!
//! * [`comment_text`]: one line of a comment in any language — no line breaks, no control or
//!   formatting characters (bidirectional overrides included: `rustc` refuses them in comments
//!   and they hide code from reviewers). Everything outside printable ASCII, Unicode letters and
//!   digits and a few mathematical signs is written as `<U+XXXX>`.
//! * [`c_comment`]: that, and nothing that ends or starts a C comment (`*/`, `/*`), starts a
//!   trigraph (`??`, where `??/` is a backslash) or splices lines (a backslash).
//! * [`rust_doc`]: that, for a `#[doc = …]` attribute built as a token literal.
//! * [`rust_string`]: a Rust string literal of any text, escaped by `proc_macro2`.
//! * [`c_header_name`]: the header file name a C source `#include`s, which C cannot escape at
//!   all, so it is checked instead.

use crate::error::CodegenError;

/// Non-ASCII signs the equation printer uses, kept as they are in comments.
const MATH_SIGNS: [char; 13] = [
    '·', '−', '⁻', '⁺', '–', '…', '≤', '≥', '×', '≈', '∈', '°', '√',
];

fn kept(c: char) -> bool {
    (' '..='~').contains(&c) || (!c.is_ascii() && c.is_alphanumeric()) || MATH_SIGNS.contains(&c)
}

/// `text` as one line of comment text: characters outside printable ASCII, Unicode letters and
/// digits and the equation printer's signs become `<U+XXXX>`.
pub fn comment_text(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if kept(c) {
            out.push(c);
        } else {
            out.push_str(&format!("<U+{:04X}>", c as u32));
        }
    }
    out
}

/// `text` as the inside of one line of a C block comment: [`comment_text`], with a space
/// breaking every `*/`, `/*` and `??`, and backslashes written as `<U+005C>`.
pub fn c_comment(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in comment_text(text).chars() {
        if c == '\\' {
            out.push_str("<U+005C>");
            continue;
        }
        // Checked against what was already written, so overlapping pairs (`*/*/`, `???`) are
        // broken too.
        if matches!(
            (out.chars().last(), c),
            (Some('*'), '/') | (Some('/'), '*') | (Some('?'), '?')
        ) {
            out.push(' ');
        }
        out.push(c);
    }
    out
}

/// `text` as one line of a Rust doc attribute's string (itself emitted as a token literal):
/// [`comment_text`].
pub fn rust_doc(text: &str) -> String {
    comment_text(text)
}

/// A Rust string literal token whose value is exactly `text`.
pub fn rust_string(text: &str) -> proc_macro2::Literal {
    proc_macro2::Literal::string(text)
}

/// Checks that `name` can stand between the quotes of `#include "…"`: C has no escapes there,
/// so only letters, digits, `_`, `-`, `.` and `+` are accepted.
pub fn c_header_name(name: &str) -> Result<(), CodegenError> {
    let ok = !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.' | '+'));
    if ok {
        Ok(())
    } else {
        Err(CodegenError::BadHeaderName(eqln_core::names::shown(name)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comment_text_keeps_equations_and_marks_the_rest() {
        let eq = "z = 0.57 − 0.174·s + 1e-7·γ₁² + sin(π·t) ≤ 1… (x – y) + sin(10°)/√(2π)";
        assert_eq!(comment_text(eq), eq);
        assert_eq!(comment_text("a\nb\r\tc"), "a<U+000A>b<U+000D><U+0009>c");
        assert_eq!(comment_text("x\u{202e}y\u{2066}"), "x<U+202E>y<U+2066>");
        assert_eq!(comment_text("\0\u{7f}\u{85}"), "<U+0000><U+007F><U+0085>");
        assert_eq!(comment_text("a\u{2028}b\u{feff}"), "a<U+2028>b<U+FEFF>");
    }

    #[test]
    fn c_comment_cannot_close_open_or_splice() {
        let cases = [
            ("x */ evil(); /*", "x * / evil(); / *"),
            ("*/*/", "* / * /"),
            ("/**/", "/ ** /"),
            ("a??/", "a? ?/"),
            ("???", "? ? ?"),
            ("end\\", "end<U+005C>"),
            ("a\\\nb", "a<U+005C><U+000A>b"),
            ("ok / * fine", "ok / * fine"),
        ];
        for (input, want) in cases {
            let got = c_comment(input);
            assert_eq!(got, want, "{input:?}");
            assert!(!got.contains("*/") && !got.contains("/*") && !got.contains("??"));
            assert!(!got.contains('\\') && !got.contains('\n'));
        }
    }

    #[test]
    fn rust_strings_round_trip_through_the_parser() {
        for text in [
            "x",
            "a\"b",
            "back\\slash",
            "new\nline",
            "\u{202e}",
            "γ₁",
            "\0",
            "'",
        ] {
            let lit = rust_string(text).to_string();
            let parsed: syn::LitStr = syn::parse_str(&lit).expect("a literal");
            assert_eq!(parsed.value(), text, "{lit}");
        }
    }

    #[test]
    fn header_names_are_plain_file_names() {
        assert!(c_header_name("traj.h").is_ok());
        assert!(c_header_name("phi1_f32-v2.h").is_ok());
        for bad in ["", "a\".h", "a\nb.h", "dir/x.h", "x\\y.h", "a b.h", "γ.h"] {
            assert!(c_header_name(bad).is_err(), "{bad:?}");
        }
    }
}
