//! Writing files so that readers only ever see the old content or the complete new content.

use std::io::Write;
use std::path::Path;

use crate::error::{Error, Result};

/// Writes a file by writing a temporary file in the same directory, syncing it, and renaming it
/// over `path`. If `write` fails, nothing at `path` changes and the temporary file is removed.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<()> {
    let io = |action, source| Error::Io {
        path: path.to_path_buf(),
        action,
        source,
    };
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let mut tmp = tempfile::Builder::new()
        .prefix(".eqln-")
        .suffix(".tmp")
        .tempfile_in(dir)
        .map_err(|e| io("creating a temporary file beside", e))?;
    {
        let mut buffered = std::io::BufWriter::new(tmp.as_file_mut());
        write(&mut buffered).map_err(|e| io("writing", e))?;
        buffered.flush().map_err(|e| io("writing", e))?;
    }
    tmp.as_file().sync_all().map_err(|e| io("syncing", e))?;
    tmp.persist(path)
        .map_err(|e| io("renaming the temporary file onto", e.error))?;
    Ok(())
}
