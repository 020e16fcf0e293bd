//! No code: this crate holds the compile-fail tests of `eqln-macros` (`tests/ui.rs`), kept
//! apart so that trybuild's project depends on the proc-macro alone.
