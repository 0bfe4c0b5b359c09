//! Atomic, change-aware file writes.
//!
//! Every file pydy-codegen writes goes to a temporary file in the same directory first and
//! is then renamed over the target, so an interrupted run leaves either the old or the new
//! file, never half of one. A file whose content would not change is not touched at all
//! (its modification time stays, so cargo does not rebuild needlessly).

use crate::error::CodegenError;
use std::io::Write as _;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// Write `content` to `path` atomically unless it already has exactly that content.
/// Returns whether the file was written.
pub fn write_if_changed(path: &Path, content: &[u8]) -> Result<bool, CodegenError> {
    if let Ok(old) = std::fs::read(path) {
        if old == content {
            return Ok(false);
        }
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let file = path
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let tmp = dir.join(format!(
        ".{file}.tmp-{}-{}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    let result = (|| -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(content)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(CodegenError::io(path, e));
    }
    Ok(true)
}

/// A 64-bit FNV-1a hash (for the marker of generated crates; not cryptographic).
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}
