//! Writing output files: checked up front, written atomically (temp file + rename), errors
//! naming the file.

use super::error::input;
use anyhow::Context as _;
use pydy::fsutil::{self, OutputDir, output_dir};
use pydy::sanitize;
use std::path::Path;

/// The path for messages (control and bidi characters escaped).
pub(super) fn shown(path: &Path) -> String {
    sanitize(&path.display().to_string())
}

/// Check before any work that `path` can be written: its directory exists and it is not a
/// directory itself. `flag` names the option in the message (e.g. `--plot`). An input error
/// (exit 2) otherwise, so that a long run does not fail at its very end.
pub(super) fn check_output_path(flag: &str, path: &Path) -> anyhow::Result<()> {
    if path.is_dir() {
        return Err(input(format!(
            "{flag} {}: is a directory; give a file name",
            shown(path)
        )));
    }
    let parent = path.parent().filter(|p| !p.as_os_str().is_empty());
    if let Some(dir) = parent {
        if dir.exists() && !dir.is_dir() {
            return Err(input(format!(
                "{flag} {}: {} is not a directory",
                shown(path),
                shown(dir)
            )));
        }
        if !dir.is_dir() {
            return Err(input(format!(
                "{flag} {}: the directory {} does not exist",
                shown(path),
                shown(dir)
            )));
        }
    }
    Ok(())
}

/// Check before any work that the directory `-o dir` may be written: not a file, and,
/// unless `force`, not a non-empty directory without the writer's `marker`
/// ([`fsutil::output_dir`]); `refusal` says why not (after `-o DIR: `). A directory that
/// cannot be listed is left to fail when written.
pub(super) fn check_output_dir(
    dir: &Path,
    force: bool,
    marker: &str,
    refusal: &str,
) -> anyhow::Result<()> {
    match output_dir(dir, marker) {
        Ok(OutputDir::NotADirectory) => Err(input(format!(
            "-o {}: is a file, not a directory",
            shown(dir)
        ))),
        Ok(OutputDir::Foreign) if !force => Err(input(format!("-o {}: {refusal}", shown(dir)))),
        _ => Ok(()),
    }
}

/// Write `bytes` to `path` atomically (see [`fsutil::write_atomic`]); a failure is a runtime
/// error (exit 1) naming the file, and leaves any old file intact.
pub(super) fn write_file(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    fsutil::write_atomic(path, bytes).with_context(|| format!("cannot write {}", shown(path)))
}

/// Print `text` and a newline on stdout (a closed pipe is not an error, see
/// [`super::error::is_broken_pipe`]).
pub(super) fn print_stdout(text: &str) -> anyhow::Result<()> {
    use std::io::Write as _;
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    writeln!(out, "{text}")?;
    out.flush()?;
    Ok(())
}
