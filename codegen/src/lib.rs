//! `eqln-codegen`: printers from eqln models.
//!
//! Now: the equations for people — plain text, LaTeX and SymPy — printed from the expanded
//! canonical form that `eqln-core` computes ([`equations`]). The Rust and C backends come with
//! the code generation work.

#![deny(missing_docs)]

pub mod c;
pub mod equations;
mod error;
pub mod rust;
pub mod schedule;

pub use error::CodegenError;
