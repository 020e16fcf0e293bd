//! `eqln-generated`: committed models of the built-in tasks and their generated code.
//!
//! Not yet implemented: this crate is a placeholder in the workspace layout of SPEC §1 and is
//! filled by the code generation issue. It builds for `no_std` targets and exports nothing.

#![no_std]
#![deny(missing_docs)]
