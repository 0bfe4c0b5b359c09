//! A simulated interruption of the atomic writers ([`pydy_codegen::fsutil::write_atomic`],
//! [`pydy_codegen::write_if_changed`]): the temporary file is written but cannot be
//! renamed over the target (the target is a non-empty directory). The old content stays intact
//! and no temporary file is left behind. Also: stale temporary files from an interrupted
//! earlier run neither block a write nor get clobbered, and a failed write over an existing
//! file leaves that file's old bytes.

use pydy_codegen::fsutil::{write_atomic, write_if_changed};
use std::fs;
use std::path::Path;

fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn rename_over_a_non_empty_directory_fails_cleanly() {
    let tmp = tempfile::tempdir().unwrap();
    let target = tmp.path().join("out.rs");
    fs::create_dir_all(target.join("sub")).unwrap();
    fs::write(target.join("sub/old.txt"), "old content").unwrap();
    let before = entries(tmp.path());

    let e = write_atomic(&target, b"new content").unwrap_err();
    eprintln!("fsutil::write_atomic: {e}");
    assert_eq!(
        fs::read_to_string(target.join("sub/old.txt")).unwrap(),
        "old content"
    );
    assert_eq!(entries(tmp.path()), before, "a temporary file was left");

    let e = write_if_changed(&target, b"new content").unwrap_err();
    eprintln!("fsutil::write_if_changed: {e}");
    assert_eq!(entries(tmp.path()), before);

    let e = pydy_codegen::write_if_changed(&target, b"new content").unwrap_err();
    let shown = e.to_string();
    assert!(shown.contains("out.rs"), "{shown}");
    assert!(!shown.contains('\n'), "{shown}");
    assert_eq!(
        entries(tmp.path()),
        before,
        "write: a temporary file was left"
    );
    assert_eq!(
        fs::read_to_string(target.join("sub/old.txt")).unwrap(),
        "old content"
    );
}

#[test]
fn stale_temporary_files_do_not_block_or_get_clobbered() {
    let tmp = tempfile::tempdir().unwrap();
    let target = tmp.path().join("lib.rs");
    fs::write(&target, "old").unwrap();
    // What an interrupted run of this very process could have left: `.lib.rs.tmp.PID.K`.
    let pid = std::process::id();
    for k in 0..20 {
        fs::write(tmp.path().join(format!(".lib.rs.tmp.{pid}.{k}")), "stale").unwrap();
    }
    write_atomic(&target, b"new").unwrap();
    assert_eq!(fs::read_to_string(&target).unwrap(), "new");
    for k in 0..20 {
        assert_eq!(
            fs::read_to_string(tmp.path().join(format!(".lib.rs.tmp.{pid}.{k}"))).unwrap(),
            "stale"
        );
    }
    assert_eq!(entries(tmp.path()).len(), 21);
}

#[test]
fn failed_write_into_a_missing_directory_keeps_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("afile");
    fs::write(&file, "keep").unwrap();
    // Parent is a regular file: ENOTDIR.
    assert!(write_atomic(file.join("x.rs"), b"x").is_err());
    assert!(pydy_codegen::write_if_changed(&file.join("x.rs"), b"x").is_err());
    assert_eq!(fs::read_to_string(&file).unwrap(), "keep");
    assert_eq!(entries(tmp.path()), vec!["afile".to_string()]);
}
