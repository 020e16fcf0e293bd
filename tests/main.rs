//! End-to-end tests of the `eqln` binary, one test binary for all of them.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod cli;
mod export;
mod show;
