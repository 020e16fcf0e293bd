//! Why code could not be generated.

/// Why code could not be generated.
#[derive(Debug, thiserror::Error)]
pub enum CodegenError {
    /// A constant is NaN or infinite (a validated model never has one).
    #[error("constant {0} cannot be written as a literal")]
    NonFinite(f64),
    /// The function name is not a valid identifier.
    #[error("`{0}` is not a valid function name")]
    BadName(String),
    /// The generated tokens did not parse (a bug in the printer).
    #[error("generated Rust does not parse: {0}")]
    Parse(String),
}
