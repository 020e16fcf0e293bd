//! What the `eqln` and `eqln-export` binaries share: the export command and how a command's
//! end becomes an exit status. Not a public API; the library is `eqln-core`.

pub mod exit;
pub mod export;
