//! The rule for the generated function's name (`--name`, the macro's `name = …`): which
//! identifiers it and the names derived from it (`traj_dt`, `traj_state`, `TRAJ_OUTPUTS`,
//! `Traj`, …) may not be, in Rust and in C.
//!
//! A name that passes is `[a-z][a-z0-9_]*`, at most 64 characters, without `__` and not
//! ending in `_` (C and C++ reserve identifiers with a double underscore or a leading
//! underscore, and `name_dt` of a name ending in `_` has one); not a keyword of
//! Rust (every edition), C (C89 to C23) or C++ (the header is C++-compatible); not `main`; not
//! a name of the C standard library (a function or macro of `<math.h>`, `<stdlib.h>`,
//! `<stdio.h>`, `<string.h>`, `<time.h>`, `<ctype.h>`, `<assert.h>`, `<errno.h>` or the type
//! names of `<stdint.h>`, `<stddef.h>`, `<stdbool.h>`), which a controller's translation
//! unit includes beside the header; and not beginning with `eqln` (the generated helpers'
//! prefix). Every derived identifier is checked against the same lists.

use crate::error::CodegenError;
use crate::outline::DERIVED_SUFFIXES;

mod words;

use words::{C_KEYWORDS, C_LIBRARY, RUST_KEYWORDS, RUST_TYPES};

/// Most characters of a function name.
pub const MAX_FUNCTION_NAME: usize = 64;

fn c_library(word: &str) -> bool {
    // `sinf`, `sinl` and the like are the float and long double forms of a <math.h> name.
    let stem = word
        .strip_suffix('f')
        .or_else(|| word.strip_suffix('l'))
        .filter(|s| C_LIBRARY.contains(s));
    C_LIBRARY.contains(&word) || stem.is_some()
}

/// The reason `word` cannot be an identifier of the generated code, if there is one.
fn reserved(word: &str) -> Option<&'static str> {
    if RUST_KEYWORDS.contains(&word) {
        Some("a Rust keyword")
    } else if C_KEYWORDS.contains(&word) {
        Some("a C or C++ keyword")
    } else if c_library(word) {
        Some("a name of the C standard library")
    } else if RUST_TYPES.contains(&word) {
        Some("a type of Rust's prelude")
    } else {
        None
    }
}

/// The UpperCamelCase struct name of a function name: `traj` → `Traj`, `phi1_traj` →
/// `Phi1Traj`.
pub fn struct_name(name: &str) -> String {
    name.split('_')
        .filter(|p| !p.is_empty())
        .map(|p| {
            let mut c = p.chars();
            c.next()
                .map(|f| f.to_ascii_uppercase().to_string() + c.as_str())
                .unwrap_or_default()
        })
        .collect()
}

/// Every identifier the backends derive from `name`: the functions and tables of both
/// languages, the C state type, and the Rust struct.
fn derived(name: &str) -> Vec<String> {
    let mut all: Vec<String> = DERIVED_SUFFIXES
        .iter()
        .map(|s| format!("{name}{s}"))
        .collect();
    all.push(struct_name(name));
    all
}

/// Checks `name` against the rule of this module.
pub fn check_function_name(name: &str) -> Result<(), CodegenError> {
    let bad = |why: String| Err(CodegenError::BadName(eqln_core::names::shown(name), why));
    if name.is_empty() || name.len() > MAX_FUNCTION_NAME {
        return bad(format!("a name has 1 to {MAX_FUNCTION_NAME} characters"));
    }
    if !name.starts_with(|c: char| c.is_ascii_lowercase()) {
        return bad("a name starts with a lower-case letter a-z".into());
    }
    if let Some(c) = name
        .chars()
        .find(|c| !(c.is_ascii_lowercase() || c.is_ascii_digit() || *c == '_'))
    {
        return bad(format!(
            "`{}` is not a lower-case letter, digit or `_`",
            c.escape_debug()
        ));
    }
    if name.contains("__") || name.ends_with('_') {
        // A trailing `_` gives `__` in `name_dt`.
        return bad(
            "C and C++ reserve identifiers with `__`, and a name ending in `_` makes them".into(),
        );
    }
    if name.starts_with("eqln") {
        return bad("`eqln` begins the generated code's own helpers".into());
    }
    for word in derived(name) {
        if let Some(why) = reserved(&word) {
            let what = if word == name {
                "it is".to_string()
            } else {
                format!("it would define `{word}`, which is")
            };
            return bad(format!("{what} {why}"));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_function_names_are_accepted() {
        for name in [
            "traj",
            "phi1_traj",
            "a2b",
            "x",
            "reach_v2",
            "sine",
            "cosine",
            "expo",
        ] {
            assert!(check_function_name(name).is_ok(), "{name}");
        }
    }

    #[test]
    fn reserved_and_malformed_names_are_refused_with_a_reason() {
        for (name, why) in [
            ("", "1 to 64"),
            ("_1", "starts with"),
            ("_1x", "starts with"),
            ("_x", "starts with"),
            ("1x", "starts with"),
            ("Traj", "starts with"),
            ("a-b", "`-`"),
            ("a__b", "`__`"),
            ("a_", "`__`"),
            ("int", "C or C++ keyword"),
            ("double", "C or C++ keyword"),
            ("main", "C or C++ keyword"),
            ("class", "C or C++ keyword"),
            ("fn", "Rust keyword"),
            ("gen", "Rust keyword"),
            ("sin", "C standard library"),
            ("sinf", "C standard library"),
            ("expl", "C standard library"),
            ("printf", "C standard library"),
            ("uint32_t", "C standard library"),
            ("eqln_sigmoid", "helpers"),
            ("option", "prelude"),
        ] {
            let e = check_function_name(name).unwrap_err().to_string();
            assert!(e.contains(why), "{name:?}: {e}");
        }
        assert!(check_function_name(&"a".repeat(65)).is_err());
    }

    #[test]
    fn struct_names_are_upper_camel_case() {
        for (name, strukt) in [("traj", "Traj"), ("phi1_traj", "Phi1Traj"), ("a_b_", "AB")] {
            assert_eq!(struct_name(name), strukt);
        }
    }
}
