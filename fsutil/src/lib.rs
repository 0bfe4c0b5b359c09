//! Writing files so that nothing is ever half written.
//!
//! [`write_atomic`] writes to a temporary file in the destination's directory, flushes it to
//! disk and renames it over the destination: a reader (or an interrupted run) sees either the
//! old file or the new one, never a prefix. [`write_if_changed`] additionally leaves a file
//! whose content is already right untouched, so build scripts cause no needless rebuilds.
//! [`write_atomic_with`] is the one implementation underneath: it streams through a caller's
//! writer (pydy-runtime's plots and animations) and keeps the caller's error type.
//!
//! [`output_dir`] is the one check of a directory another program wrote (a writer's marker).
//!
//! This crate is shared by pydy-codegen (no numeric dependencies) and pydy-runtime (which
//! never depends on pydy-codegen), so it depends on `std` only.
#![forbid(unsafe_code)]

mod dir;

pub use dir::{OutputDir, output_dir};

use std::fmt;
use std::fs::{self, File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// The temporary sibling used while writing `path`: `.NAME.tmp.PID.K` in the same directory
/// (same directory, so the final rename never crosses a file system).
fn temp_sibling(path: &Path) -> io::Result<PathBuf> {
    let name = path.file_name().ok_or_else(|| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("{} has no file name", path.display()),
        )
    })?;
    let k = COUNTER.fetch_add(1, Ordering::Relaxed);
    let mut tmp = std::ffi::OsString::from(".");
    tmp.push(name);
    tmp.push(format!(".tmp.{}.{k}", std::process::id()));
    Ok(path.with_file_name(tmp))
}

/// Where a write to `path` must go: `Direct` for an existing target that is not a regular file
/// or directory (a device such as `/dev/null`, a FIFO or socket, also behind a symlink such as
/// `/dev/stdout`): renaming over it would replace the node itself (as root, `/dev/null`!), so
/// it is opened and written in place. `Atomic(real)` otherwise, where `real` is the symlink's
/// resolved target for a symlink to a regular file (so the link stays a link and the file it
/// points to is replaced), else `path` itself.
#[derive(Debug, PartialEq, Eq)]
pub enum WriteTarget {
    /// Open and write in place (no temporary file, no rename).
    Direct(PathBuf),
    /// Temporary sibling of this path, then rename over it.
    Atomic(PathBuf),
}

/// Classify `path` for writing (see [`WriteTarget`]).
pub fn write_target(path: &Path) -> WriteTarget {
    if let Ok(m) = fs::metadata(path)
        && !m.is_file()
        && !m.is_dir()
    {
        return WriteTarget::Direct(path.to_path_buf());
    }
    match fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => match fs::canonicalize(path) {
            Ok(real) => WriteTarget::Atomic(real),
            // A dangling link: replaced by the new file.
            Err(_) => WriteTarget::Atomic(path.to_path_buf()),
        },
        _ => WriteTarget::Atomic(path.to_path_buf()),
    }
}

/// Why [`write_atomic_with`] failed: the file system, or the caller's writer.
#[derive(Debug)]
pub enum WriteError<E> {
    /// Opening, creating, flushing, syncing or renaming a file failed.
    Io(io::Error),
    /// The caller's `write` closure failed.
    Write(E),
}

impl<E: fmt::Display> fmt::Display for WriteError<E> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WriteError::Io(e) => e.fmt(f),
            WriteError::Write(e) => e.fmt(f),
        }
    }
}

impl<E: std::error::Error + 'static> std::error::Error for WriteError<E> {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            WriteError::Io(e) => e.source(),
            WriteError::Write(e) => e.source(),
        }
    }
}

impl From<WriteError<io::Error>> for io::Error {
    fn from(e: WriteError<io::Error>) -> Self {
        match e {
            WriteError::Io(e) | WriteError::Write(e) => e,
        }
    }
}

/// Write `bytes` to `path` atomically: a temporary file in the same directory, `fsync`, then
/// a rename over `path`. On any error the temporary file is removed and `path` is left as it
/// was (absent, or with its old content). The parent directory must exist. A symlink is
/// written through (its target replaced, the link kept); a device, FIFO or socket is written
/// in place (see [`write_target`]).
pub fn write_atomic(path: impl AsRef<Path>, bytes: &[u8]) -> io::Result<()> {
    write_atomic_with(path, |w| w.write_all(bytes)).map_err(io::Error::from)
}

/// [`write_atomic`] with the content produced by `write` into a buffered writer on the
/// temporary file. The file is renamed over `path` only if `write` succeeds and the data
/// reached the disk; otherwise the temporary file is removed and `path` keeps its old
/// content. The temporary file is created with `create_new` (never an existing file: a stale
/// temporary of an interrupted run is neither reused nor clobbered).
pub fn write_atomic_with<E>(
    path: impl AsRef<Path>,
    write: impl FnOnce(&mut BufWriter<File>) -> Result<(), E>,
) -> Result<(), WriteError<E>> {
    let path = match write_target(path.as_ref()) {
        WriteTarget::Direct(p) => {
            let file = OpenOptions::new()
                .write(true)
                .open(&p)
                .map_err(WriteError::Io)?;
            let mut w = BufWriter::new(file);
            write(&mut w).map_err(WriteError::Write)?;
            return w
                .into_inner()
                .map(drop)
                .map_err(|e| WriteError::Io(e.into_error()));
        }
        WriteTarget::Atomic(p) => p,
    };
    let (tmp, file) = create_temp_sibling(&path).map_err(WriteError::Io)?;
    let mut w = BufWriter::new(file);
    let result = write(&mut w).map_err(WriteError::Write).and_then(|()| {
        let file = w.into_inner().map_err(|e| WriteError::Io(e.into_error()))?;
        file.sync_all().map_err(WriteError::Io)?;
        drop(file);
        fs::rename(&tmp, &path).map_err(WriteError::Io)
    });
    if result.is_err() {
        // Best effort: the write already failed, and that error is the one to report.
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// A new temporary sibling of `path` ([`temp_sibling`]), opened with `create_new`; names
/// that exist already are skipped (up to 100 of them).
fn create_temp_sibling(path: &Path) -> io::Result<(PathBuf, File)> {
    let mut attempts = 0;
    loop {
        let tmp = temp_sibling(path)?;
        match OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Ok(f) => return Ok((tmp, f)),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists && attempts < 100 => {
                attempts += 1;
            }
            Err(e) => return Err(e),
        }
    }
}

/// Like [`write_atomic`], but does nothing when `path` already holds exactly `bytes`
/// (so its modification time is kept). Returns whether the file was written.
pub fn write_if_changed(path: impl AsRef<Path>, bytes: &[u8]) -> io::Result<bool> {
    let path = path.as_ref();
    match fs::read(path) {
        Ok(old) if old == bytes => return Ok(false),
        Ok(_) => {}
        Err(e) if e.kind() == io::ErrorKind::NotFound => {}
        Err(e) => return Err(e),
    }
    write_atomic(path, bytes)?;
    Ok(true)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!(
            "pydy-fsutil-{tag}-{}-{}",
            std::process::id(),
            COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn writes_and_replaces_without_leftovers() {
        let d = scratch("write");
        let p = d.join("out.rs");
        write_atomic(&p, b"one").unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"one");
        write_atomic(&p, b"two").unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"two");
        let names: Vec<_> = fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("out.rs")]);
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn unchanged_content_is_not_rewritten() {
        let d = scratch("same");
        let p = d.join("x");
        assert!(write_if_changed(&p, b"a").unwrap());
        assert!(!write_if_changed(&p, b"a").unwrap());
        assert!(write_if_changed(&p, b"b").unwrap());
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn symlinks_are_written_through_and_devices_in_place() {
        let d = scratch("links");
        let target = d.join("real.json");
        fs::write(&target, "old").unwrap();
        let link = d.join("link.json");
        std::os::unix::fs::symlink(&target, &link).unwrap();
        write_atomic(&link, b"new").unwrap();
        assert!(
            fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(fs::read(&target).unwrap(), b"new");
        // A link to /dev/null: written in place, the link (and /dev/null) stay what they are.
        let null = d.join("null.json");
        std::os::unix::fs::symlink("/dev/null", &null).unwrap();
        assert_eq!(write_target(&null), WriteTarget::Direct(null.clone()));
        write_atomic(&null, b"discarded").unwrap();
        assert!(
            fs::symlink_metadata(&null)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert!(!fs::metadata("/dev/null").unwrap().is_file());
        assert_eq!(
            write_target(Path::new("/dev/null")),
            WriteTarget::Direct("/dev/null".into())
        );
        let mut names: Vec<_> = fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        names.sort();
        assert_eq!(names, ["link.json", "null.json", "real.json"]);
        fs::remove_dir_all(&d).unwrap();
    }

    /// A writer that fails half-way: its own error comes back, the old content stays and no
    /// temporary file is left.
    #[test]
    fn failing_writer_keeps_the_old_file() {
        let d = scratch("failing");
        let p = d.join("out.txt");
        write_atomic(&p, b"old").unwrap();
        let e = write_atomic_with(&p, |w| {
            w.write_all(b"half a new fi").map_err(|e| e.to_string())?;
            Err("disk on fire".to_string())
        })
        .unwrap_err();
        assert!(
            matches!(&e, WriteError::Write(m) if m == "disk on fire"),
            "{e}"
        );
        assert_eq!(fs::read(&p).unwrap(), b"old");
        let names: Vec<_> = fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("out.txt")]);
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn missing_directory_is_an_error_and_leaves_nothing() {
        let d = scratch("missing");
        let p = d.join("no/such/dir/file");
        assert!(write_atomic(&p, b"x").is_err());
        assert_eq!(fs::read_dir(&d).unwrap().count(), 0);
        fs::remove_dir_all(&d).unwrap();
    }
}
