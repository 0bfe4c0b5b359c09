//! Writing files so that nothing is ever half written.
//!
//! [`write_atomic`] writes to a temporary file in the destination's directory, flushes it to
//! disk and renames it over the destination: a reader (or an interrupted run) sees either the
//! old file or the new one, never a prefix. [`write_if_changed`] additionally leaves a file
//! whose content is already right untouched, so build scripts cause no needless rebuilds.

use std::fs::{self, OpenOptions};
use std::io::{self, Write};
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

/// Write `bytes` to `path` atomically: a temporary file in the same directory, `fsync`, then
/// a rename over `path`. On any error the temporary file is removed and `path` is left as it
/// was (absent, or with its old content). The parent directory must exist. A symlink is
/// written through (its target replaced, the link kept); a device, FIFO or socket is written
/// in place (see [`write_target`]).
pub fn write_atomic(path: impl AsRef<Path>, bytes: &[u8]) -> io::Result<()> {
    let path = match write_target(path.as_ref()) {
        WriteTarget::Direct(p) => {
            let mut f = OpenOptions::new().write(true).open(&p)?;
            return f.write_all(bytes).and_then(|()| f.flush());
        }
        WriteTarget::Atomic(p) => p,
    };
    let path = path.as_path();
    let mut attempts = 0;
    let (tmp, mut file) = loop {
        let tmp = temp_sibling(path)?;
        match OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Ok(f) => break (tmp, f),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists && attempts < 100 => {
                attempts += 1;
            }
            Err(e) => return Err(e),
        }
    };
    let result = file
        .write_all(bytes)
        .and_then(|()| file.sync_all())
        .and_then(|()| {
            drop(file);
            fs::rename(&tmp, path)
        });
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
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

    #[test]
    fn missing_directory_is_an_error_and_leaves_nothing() {
        let d = scratch("missing");
        let p = d.join("no/such/dir/file");
        assert!(write_atomic(&p, b"x").is_err());
        assert_eq!(fs::read_dir(&d).unwrap().count(), 0);
        fs::remove_dir_all(&d).unwrap();
    }
}
