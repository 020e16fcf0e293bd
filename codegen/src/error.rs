//! Why code could not be generated.

/// Why code could not be generated.
#[derive(Debug, thiserror::Error)]
pub enum CodegenError {
    /// A constant is NaN or infinite (a validated model never has one).
    #[error("constant {0} cannot be written as a literal")]
    NonFinite(f64),
    /// The function name is not a valid identifier.
    #[error("`{0}` is not a valid function name: {1}")]
    BadName(String, String),
    /// The C header's file name cannot stand in `#include "…"`.
    #[error(
        "`{0}` cannot be #included: a header name has only letters, digits, `_`, `-`, `.` and `+`"
    )]
    BadHeaderName(String),
    /// Interval bounds cannot prove every value of the code finite in its precision over the
    /// feature box × time range (an `exp` of an unbounded argument, or a value beyond `f32`'s
    /// range), and outputs are not clamped.
    #[error("the generated {precision} code could overflow inside the feature box × time range: a value in {function} ({what}) has the guaranteed bound [{lo:.3e}, {hi:.3e}], beyond {precision}'s largest finite number; export with --clamp (outputs saturated to the workspace){alternative} or retrain")]
    Unbounded {
        /// The sub-expression, abbreviated.
        what: String,
        /// The generated function it is in.
        function: &'static str,
        /// `f32` or `f64`.
        precision: &'static str,
        /// `, or in f64` where f64 would not overflow.
        alternative: &'static str,
        /// Its lower bound.
        lo: f64,
        /// Its upper bound.
        hi: f64,
    },
    /// The deviation of the generated code from the network, measured at export, is not
    /// finite (or not a number) at some grid point: the code would compute something else.
    #[error("the generated code does not compute the network: at gamma = {gamma:?}, t = {t:e} it gives {got:e} where the network gives {want:e}")]
    Inaccurate {
        /// Task parameters of the point.
        gamma: Vec<f64>,
        /// Time of the point.
        t: f64,
        /// What the generated code computes there (the first output that differs).
        got: f64,
        /// What the network computes there.
        want: f64,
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
