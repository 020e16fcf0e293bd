//! `eqln-codegen`: printers from eqln models to Rust, C, text, LaTeX and SymPy.
//!
//! Not yet implemented: this crate is a placeholder in the workspace layout of SPEC §1 and is
//! filled by the code generation issue. It exports nothing.

#![deny(missing_docs)]
