//! The interface every code backend implements: a [`Plan`] and [`ValidOptions`] in, source
//! files out. [`crate::export`] picks the backend for a [`Lang`](crate::export::Lang); a new
//! language is a new implementation (see docs/codegen.md, "Adding a backend").

use crate::error::CodegenError;
use crate::options::ValidOptions;
use crate::schedule::Plan;

/// The generated text: for Rust one file; for C a header and (unless header-only) a source.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Exported {
    /// The Rust file, or the C source file (the header for header-only C).
    pub main: String,
    /// The C header when a separate source exists.
    pub header: Option<String>,
}

/// A code backend.
pub trait Backend {
    /// The source files for `plan`. Every statement of every function is printed in
    /// [`crate::lower`]'s order of operations, which [`crate::eval`] reproduces.
    fn emit(&self, plan: &Plan, opts: &ValidOptions) -> Result<Exported, CodegenError>;
}
