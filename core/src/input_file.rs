//! Opening the files eqln reads (model files, CSV demonstrations, shard files, configuration
//! files), all of them untrusted: only regular files, and never more than a stated number of
//! bytes, whatever the file is.
//!
//! A size taken from `metadata().len()` is 0 for a device or a FIFO, and a symbolic link can
//! point at `/dev/zero`: so the kind of file is checked before it is opened (opening a FIFO
//! would block until someone writes to it), and the bytes are read through a reader that fails
//! past the cap, so that the cap holds even for a file that grows while it is read.

use std::fs::File;
use std::io::Read;
use std::path::Path;

use crate::error::{Error, Result};

/// A reader that fails with [`std::io::ErrorKind::FileTooLarge`] once more than `limit` bytes
/// have been read, instead of silently stopping there.
pub struct CappedReader<R> {
    inner: R,
    left: u64,
    limit: u64,
}

impl<R: Read> CappedReader<R> {
    /// `inner`, capped at `limit` bytes.
    pub fn new(inner: R, limit: u64) -> CappedReader<R> {
        CappedReader {
            inner,
            left: limit,
            limit,
        }
    }
}

impl<R: Read> Read for CappedReader<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        if buf.is_empty() {
            return Ok(0);
        }
        // One byte more than is left tells a file that ends at the cap from one that goes on.
        let room = usize::try_from(self.left.saturating_add(1))
            .unwrap_or(usize::MAX)
            .min(buf.len());
        let n = self.inner.read(&mut buf[..room])?;
        if n as u64 > self.left {
            return Err(std::io::Error::new(
                std::io::ErrorKind::FileTooLarge,
                format!("over the limit of {} bytes", self.limit),
            ));
        }
        self.left -= n as u64;
        Ok(n)
    }
}

fn io(path: &Path, cause: std::io::Error) -> Error {
    Error::Io {
        path: path.to_path_buf(),
        action: "reading",
        cause,
    }
}

fn not_regular(path: &Path, kind: &str) -> Error {
    io(
        path,
        std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!("not a regular file but {kind}"),
        ),
    )
}

fn kind_of(meta: &std::fs::Metadata) -> &'static str {
    let t = meta.file_type();
    if t.is_dir() {
        return "a folder";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() || t.is_block_device() {
            return "a device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "not a regular file"
}

/// Opens `path` for reading if it is (or links to) a regular file, capped at `limit` bytes.
pub fn open_capped(path: &Path, limit: u64) -> Result<CappedReader<File>> {
    // stat() follows links and does not block on a FIFO, as opening it would.
    let meta = std::fs::metadata(path).map_err(|e| io(path, e))?;
    if !meta.is_file() {
        return Err(not_regular(path, kind_of(&meta)));
    }
    let file = File::open(path).map_err(|e| io(path, e))?;
    // The file may have been replaced between the two looks.
    let meta = file.metadata().map_err(|e| io(path, e))?;
    if !meta.is_file() {
        return Err(not_regular(path, kind_of(&meta)));
    }
    Ok(CappedReader::new(file, limit))
}

/// The whole text of the regular file `path`, refused (with the limit named) past `limit`
/// bytes or if it is not UTF-8.
pub fn read_capped(path: &Path, limit: u64) -> Result<String> {
    let mut reader = open_capped(path, limit)?;
    let mut bytes = Vec::new();
    reader.read_to_end(&mut bytes).map_err(|e| io(path, e))?;
    String::from_utf8(bytes).map_err(|e| {
        io(
            path,
            std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!("not UTF-8 text (at byte {})", e.utf8_error().valid_up_to()),
            ),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_up_to_the_cap_is_read_and_one_past_it_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("f.txt");
        std::fs::write(&p, "12345").unwrap();
        assert_eq!(read_capped(&p, 5).unwrap(), "12345");
        let e = read_capped(&p, 4).unwrap_err().to_string();
        assert!(e.contains("over the limit of 4 bytes"), "{e}");
    }

    #[cfg(unix)]
    #[test]
    fn devices_folders_and_links_to_devices_are_refused_without_reading() {
        let dir = tempfile::tempdir().unwrap();
        let link = dir.path().join("zero.json");
        std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
        for (p, kind) in [
            (Path::new("/dev/zero"), "a device"),
            (link.as_path(), "a device"),
            (dir.path(), "a folder"),
        ] {
            let e = read_capped(p, 1 << 20).unwrap_err().to_string();
            assert!(e.contains(&format!("not a regular file but {kind}")), "{e}");
        }
    }

    #[cfg(unix)]
    #[test]
    fn a_fifo_is_refused_instead_of_blocking() {
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("shard-0-of-1.json");
        let status = std::process::Command::new("mkfifo").arg(&fifo).status();
        assert!(status.unwrap().success(), "mkfifo (coreutils) failed");
        let e = read_capped(&fifo, 1 << 20).unwrap_err().to_string();
        assert!(e.contains("a FIFO"), "{e}");
    }
}
