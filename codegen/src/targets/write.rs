//! Change-aware atomic writes for generated files, on top of [`crate::fsutil`].
//!
//! Every file pydy-codegen writes goes to a temporary file in the same directory first and
//! is then renamed over the target ([`crate::fsutil::write_atomic`]), so an interrupted run
//! leaves either the old or the new file. A file whose content would not change is not
//! touched (its modification time stays, so cargo does not rebuild needlessly).

use crate::error::CodegenError;
use std::path::Path;

/// Write `content` to `path` atomically unless it already has exactly that content.
/// Returns whether the file was written.
pub fn write_if_changed(path: &Path, content: &[u8]) -> Result<bool, CodegenError> {
    crate::fsutil::write_if_changed(path, content).map_err(|e| CodegenError::io(path, e))
}

/// A 64-bit FNV-1a hash (for the marker of generated crates; not cryptographic).
pub(crate) fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}
