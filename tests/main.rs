//! End-to-end tests of the `eqln` binary and of generated code, one test binary for all.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod binary;
mod bless;
mod builtin_math;
mod cli;
mod export;
mod firmware;
mod generated_code;
mod golden_generated;
mod hostile;
mod reliability;
mod show;
mod skip;
mod untrusted_names;
