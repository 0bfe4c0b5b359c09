//! The error type of the viz module and the atomic file writer.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use pydy_fsutil::{WriteError, write_atomic_with};

/// Errors of plotting, animation and file writing. Every variant that concerns a file names it.
#[derive(Debug, thiserror::Error)]
pub enum VizError {
    /// Creating, writing or renaming a file failed. The I/O error is the `source()` (not
    /// repeated in the message, so that an error chain prints it once).
    #[error("cannot write {}", path.display())]
    Io {
        /// The file that was being written.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The drawing library or an image encoder failed.
    #[error("cannot draw {}: {message}", path.display())]
    Draw {
        /// The file that was being drawn.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// The file extension names no supported format.
    #[error("cannot write {}: unsupported format (expected {expected})", path.display())]
    Format {
        /// The file that was asked for.
        path: PathBuf,
        /// The supported extensions.
        expected: &'static str,
    },
    /// The trajectory cannot be drawn (empty, ragged, non-finite, decreasing times, ...).
    #[error("invalid trajectory: {0}")]
    Trajectory(String),
    /// The scene or its options are inconsistent (wrong number of lengths, zero size, ...).
    #[error("invalid scene: {0}")]
    Scene(String),
}

impl VizError {
    /// Attaches `path` to an error that was produced without one (drawing into memory).
    pub(crate) fn at(self, path: &Path) -> Self {
        match self {
            VizError::Draw { message, .. } => VizError::Draw {
                path: path.to_path_buf(),
                message,
            },
            VizError::Io { source, .. } => VizError::Io {
                path: path.to_path_buf(),
                source,
            },
            other => other,
        }
    }

    /// A drawing error not yet tied to a file.
    #[cfg(feature = "viz")]
    pub(crate) fn draw(message: impl std::fmt::Display) -> Self {
        VizError::Draw {
            path: PathBuf::new(),
            message: message.to_string(),
        }
    }
}

/// Writes `path` atomically: `write` fills a temporary file in the same directory, which is
/// flushed, synced and renamed over `path` only if `write` succeeds. On any error the temporary
/// file is removed and `path` is left as it was, so a reader never sees a half-written file.
pub fn write_atomically<F>(path: &Path, write: F) -> Result<(), VizError>
where
    F: FnOnce(&mut BufWriter<File>) -> Result<(), VizError>,
{
    // The one implementation of "temporary sibling, fsync, rename" (devices and FIFOs written
    // in place, symlinks written through, `create_new` temporaries): pydy-fsutil.
    write_atomic_with(path, write).map_err(|e| match e {
        WriteError::Io(source) => VizError::Io {
            path: path.to_path_buf(),
            source,
        },
        WriteError::Write(e) => e.at(path),
    })
}

/// Writes all of `bytes` to `w`, mapping I/O errors to [`VizError::Io`] (path filled in later).
#[cfg(feature = "viz")]
pub(crate) fn write_all(w: &mut impl std::io::Write, bytes: &[u8]) -> Result<(), VizError> {
    w.write_all(bytes).map_err(io_err)
}

/// An I/O error whose path [`write_atomically`] fills in.
pub(crate) fn io_err(source: std::io::Error) -> VizError {
    VizError::Io {
        path: PathBuf::new(),
        source,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Proves a writer that fails half-way leaves the previous file untouched and no temporary
    /// file behind, and that the error names the target path.
    #[cfg(feature = "viz")]
    #[test]
    fn failed_write_keeps_the_old_file() {
        let dir = std::env::temp_dir().join(format!("pydy-viz-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("out.txt");
        write_atomically(&path, |w| write_all(w, b"old")).unwrap();
        let err = write_atomically(&path, |w| {
            write_all(w, b"half a new fi")?;
            Err(io_err(std::io::Error::other("disk on fire")))
        })
        .unwrap_err();
        assert!(err.to_string().contains("out.txt"), "{err}");
        assert_eq!(std::fs::read(&path).unwrap(), b"old");
        let names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("out.txt")]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
