//! An export written to files: one Rust file, a C source with its header beside it (`.h`), or
//! one C header; atomically, so that a crash leaves the old files or the new, never half of
//! either. Shared by `eqln export` and the Python package.

use std::path::{Path, PathBuf};

use eqln_core::atomic_file::{write_all_atomically, write_atomically};

use crate::backend::Exported;

/// Why an export could not be written.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// A C source would overwrite its own header.
    #[error("{}: the C source needs a name other than its header's", .0.display())]
    SameName(PathBuf),
    /// A file could not be written.
    #[error(transparent)]
    Io(#[from] eqln_core::Error),
}

/// The file name of the header beside a C source written to `path` (`traj.c` → `traj.h`).
pub fn header_name_for(path: &Path) -> Option<String> {
    path.with_extension("h")
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
}

/// Writes `exported` to `path`, and its header (if it has one) beside it as `.h`; returns the
/// files written, the header first.
pub fn write_exported(exported: &Exported, path: &Path) -> Result<Vec<PathBuf>, WriteError> {
    let Some(header) = &exported.header else {
        write_atomically(path, |w| w.write_all(exported.main.as_bytes()))?;
        return Ok(vec![path.to_path_buf()]);
    };
    let header_path = path.with_extension("h");
    if header_path == path {
        return Err(WriteError::SameName(path.to_path_buf()));
    }
    // The source first: killed between the two renames, a new source beside an old header
    // fails to compile on the pair id instead of a new header's sizes meeting an old source.
    write_all_atomically(&[
        (path, exported.main.as_bytes()),
        (&header_path, header.as_bytes()),
    ])?;
    Ok(vec![header_path, path.to_path_buf()])
}
