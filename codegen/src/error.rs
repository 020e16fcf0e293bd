//! Why code could not be generated.

/// Why code could not be generated.
#[derive(Debug, thiserror::Error)]
pub enum CodegenError {
    /// A constant is NaN or infinite (a validated model never has one).
    #[error("constant {0} cannot be written as a literal")]
    NonFinite(f64),
    /// The function name is not a valid identifier.
    #[error("`{0}` is not a valid function name (lower case letters, digits and `_`, not a Rust keyword)")]
    BadName(String),
    /// The C header's file name cannot stand in `#include "…"`.
    #[error(
        "`{0}` cannot be #included: a header name has only letters, digits, `_`, `-`, `.` and `+`"
    )]
    BadHeaderName(String),
    /// `--clamp` was asked for a model without workspace bounds.
    #[error("the model has no workspace bounds to clamp to")]
    NoWorkspace,
    /// The model cannot be written as straight-line code.
    #[error("the model cannot be written as straight-line code: {0}")]
    Unsupported(String),
    /// The generated tokens did not parse (a bug in the printer).
    #[error("generated Rust does not parse: {0}")]
    Parse(String),
}
