//! `eqln-macros`: compile-time inclusion of eqln models.
//!
//! Not yet implemented: this crate is a placeholder in the workspace layout of SPEC §1 and is
//! filled by the compile-time inclusion issue. It exports no macro yet.

#![deny(missing_docs)]
