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
    /// Interval bounds cannot prove every value of the code finite over the feature box ×
    /// time range (an `exp` of an unbounded argument), and outputs are not clamped.
    #[error("the generated code could overflow inside the feature box × time range: a sub-expression ({what}) has the guaranteed bound [{lo}, {hi}]; export with --clamp (outputs saturated to the workspace) or retrain")]
    Unbounded {
        /// The sub-expression, abbreviated.
        what: String,
        /// Its lower bound.
        lo: f64,
        /// Its upper bound.
        hi: f64,
    },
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
