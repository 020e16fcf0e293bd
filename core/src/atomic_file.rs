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
    let io = |action, cause| Error::Io {
        path: path.to_path_buf(),
        action,
        cause,
    };
    let mut tmp = temporary_beside(path)?;
    {
        let mut buffered = std::io::BufWriter::new(tmp.as_file_mut());
        write(&mut buffered).map_err(|e| io("writing", e))?;
        buffered.flush().map_err(|e| io("writing", e))?;
    }
    tmp.as_file().sync_all().map_err(|e| io("syncing", e))?;
    persist(tmp, path)
}

/// Writes several files that belong together (a C header and its source): every one goes to
/// a temporary file beside its target first, and only when all are complete and synced are
/// they renamed into place, in the order given. A failure before the renames changes no file;
/// a process killed between two renames leaves the earlier files new and the later ones old,
/// so callers put the file that detects a mismatch (the C source, which checks its header's
/// pair id) first. Refuses, before writing anything, a target that is a folder.
pub fn write_all_atomically(files: &[(&Path, &[u8])]) -> Result<()> {
    for (path, _) in files {
        if path.is_dir() {
            return Err(Error::Io {
                path: path.to_path_buf(),
                action: "writing",
                cause: std::io::Error::new(std::io::ErrorKind::IsADirectory, "it is a folder"),
            });
        }
    }
    let mut finished = Vec::with_capacity(files.len());
    for (path, bytes) in files {
        let io = |action, cause| Error::Io {
            path: path.to_path_buf(),
            action,
            cause,
        };
        let mut tmp = temporary_beside(path)?;
        tmp.as_file_mut()
            .write_all(bytes)
            .map_err(|e| io("writing", e))?;
        tmp.as_file().sync_all().map_err(|e| io("syncing", e))?;
        finished.push((tmp, *path));
    }
    for (tmp, path) in finished {
        persist(tmp, path)?;
    }
    Ok(())
}

/// Checks, before any work is done, that [`write_atomically`] can put a file at `path`: its
/// folder exists and is a folder, and `path` itself is not a folder.
pub fn check_target(path: &Path) -> Result<()> {
    let refuse = |reason: &str| Error::Io {
        path: path.to_path_buf(),
        action: "writing",
        cause: std::io::Error::new(std::io::ErrorKind::NotFound, reason.to_string()),
    };
    if path.is_dir() {
        return Err(refuse("it is a folder"));
    }
    let dir = parent_of(path);
    if !dir.is_dir() {
        return Err(refuse(&format!(
            "the folder {} does not exist",
            dir.display()
        )));
    }
    Ok(())
}

/// A new private temporary file in `path`'s folder (so that renaming it onto `path` is atomic).
fn temporary_beside(path: &Path) -> Result<tempfile::NamedTempFile> {
    tempfile::Builder::new()
        .prefix(".eqln-")
        .suffix(".tmp")
        .tempfile_in(parent_of(path))
        .map_err(|cause| Error::Io {
            path: path.to_path_buf(),
            action: "creating a temporary file beside",
            cause,
        })
}

fn parent_of(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Renames a finished temporary file onto `path`, first giving it the permissions the file it
/// replaces had, or `rw-r--r--` for a new file (a temporary file is created private).
pub fn persist(tmp: tempfile::NamedTempFile, path: &Path) -> Result<()> {
    let io = |action, cause| Error::Io {
        path: path.to_path_buf(),
        action,
        cause,
    };
    let permissions = match std::fs::metadata(path) {
        Ok(m) => Some(m.permissions()),
        Err(_) => new_file_permissions(),
    };
    if let Some(p) = permissions {
        tmp.as_file()
            .set_permissions(p)
            .map_err(|e| io("setting the permissions of the temporary file for", e))?;
    }
    tmp.persist(path)
        .map_err(|e| io("renaming the temporary file onto", e.error))?;
    Ok(())
}

#[cfg(unix)]
fn new_file_permissions() -> Option<std::fs::Permissions> {
    use std::os::unix::fs::PermissionsExt;
    Some(std::fs::Permissions::from_mode(0o644))
}

#[cfg(not(unix))]
fn new_file_permissions() -> Option<std::fs::Permissions> {
    None
}

#[cfg(all(test, unix))]
mod tests {
    use std::os::unix::fs::PermissionsExt;

    use super::*;

    #[test]
    fn new_files_are_world_readable_and_replaced_files_keep_their_mode() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.txt");
        write_atomically(&path, |w| w.write_all(b"one")).unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&path), 0o644);
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o600)).unwrap();
        write_atomically(&path, |w| w.write_all(b"two")).unwrap();
        assert_eq!(mode(&path), 0o600);
        assert_eq!(std::fs::read(&path).unwrap(), b"two");
    }
}
