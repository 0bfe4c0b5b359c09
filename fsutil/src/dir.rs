//! The one check of "a directory someone else wrote": writers that fill a whole directory
//! (`pydy-gen`'s crates, `pydy-gen report`) leave a marker file in it, and refuse to write
//! into a non-empty directory without their marker unless told to (`--force`).

use std::io;
use std::path::Path;

/// What a directory is to a writer that marks the directories it writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputDir {
    /// Nothing is there yet.
    Absent,
    /// Something that is not a directory (a file).
    NotADirectory,
    /// An empty directory.
    Empty,
    /// A directory with the writer's marker.
    Ours,
    /// A non-empty directory without the marker: another's files.
    Foreign,
}

/// What `dir` is to the writer whose marker file is `marker` (a name inside `dir`).
/// Fails only if `dir` is a directory that cannot be listed.
pub fn output_dir(dir: &Path, marker: &str) -> io::Result<OutputDir> {
    if !dir.exists() {
        return Ok(OutputDir::Absent);
    }
    if !dir.is_dir() {
        return Ok(OutputDir::NotADirectory);
    }
    if dir.join(marker).is_file() {
        return Ok(OutputDir::Ours);
    }
    let empty = std::fs::read_dir(dir)?.next().is_none();
    Ok(if empty {
        OutputDir::Empty
    } else {
        OutputDir::Foreign
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each state is told apart: absent, a file, empty, marked, and foreign (a file
    /// without the marker), and a marker that is a directory does not count.
    #[test]
    fn states() {
        let base = std::env::temp_dir().join(format!("pydy_fsutil_dir_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&base);
        std::fs::create_dir_all(&base).unwrap();
        let m = ".marker";
        assert_eq!(
            output_dir(&base.join("none"), m).unwrap(),
            OutputDir::Absent
        );
        std::fs::write(base.join("file"), b"x").unwrap();
        assert_eq!(
            output_dir(&base.join("file"), m).unwrap(),
            OutputDir::NotADirectory
        );
        let d = base.join("d");
        std::fs::create_dir(&d).unwrap();
        assert_eq!(output_dir(&d, m).unwrap(), OutputDir::Empty);
        std::fs::create_dir(d.join(m)).unwrap();
        assert_eq!(output_dir(&d, m).unwrap(), OutputDir::Foreign);
        std::fs::remove_dir(d.join(m)).unwrap();
        std::fs::write(d.join(m), b"").unwrap();
        assert_eq!(output_dir(&d, m).unwrap(), OutputDir::Ours);
        std::fs::remove_dir_all(&base).unwrap();
    }
}
