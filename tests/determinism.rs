//! The output of the same model is byte-identical across runs: `pydy-gen` is run as two
//! separate processes writing the same model's crate into two directories, and every file
//! (`src/lib.rs`, `Cargo.toml`, `README.md`, the marker) is compared byte for byte. Covers a
//! model file with unusual (but valid) parameter values and `--links N`. Nothing in the output
//! depends on the process (ids, hash seeds, addresses), the time, or the output path.

mod common;

use common::{Scratch, run_in};
use std::path::Path;

fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    for rel in ["Cargo.toml", "README.md", "src/lib.rs", ".pydy-gen"] {
        let p = dir.join(rel);
        out.push((
            rel.to_string(),
            std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display())),
        ));
    }
    out
}

fn same_output(args_a: &[&str], args_b: &[&str], dir: &Scratch) {
    let a = run_in(dir.path(), args_a, "");
    assert_eq!(a.code, 0, "{}", a.stderr);
    let b = run_in(dir.path(), args_b, "");
    assert_eq!(b.code, 0, "{}", b.stderr);
    let fa = files(&dir.path().join(args_a.last().unwrap()));
    let fb = files(&dir.path().join(args_b.last().unwrap()));
    for ((name, x), (_, y)) in fa.iter().zip(&fb) {
        assert!(x == y, "{name} differs between two runs of {args_a:?}");
        assert!(!x.is_empty(), "{name} is empty");
    }
}

#[test]
fn same_model_file_gives_identical_crates_in_two_processes() {
    let dir = Scratch::new("det");
    let model = "name = \"det_model\"\n[system]\nkind = \"cart_pendulum\"\nlinks = 3\n\
                 [parameters]\ng = -3.7e-2\nm = [1e-300, 0.3333333333333333, 7.0, 1e300]\n\
                 l = [0.1, 2.5e-7, 123456.789]\n";
    std::fs::write(dir.path().join("m.toml"), model).unwrap();
    same_output(
        &["m.toml", "-o", "dir_qz7a"],
        &["m.toml", "-o", "dir_qz7b"],
        &dir,
    );
    let lib = std::fs::read_to_string(dir.path().join("dir_qz7a/src/lib.rs")).unwrap();
    assert!(lib.contains("pub const NAME: &str = \"det_model\";"));
    // The output directory's name appears nowhere in the generated files.
    for (_, bytes) in files(&dir.path().join("dir_qz7a")) {
        assert!(!String::from_utf8_lossy(&bytes).contains("qz7"));
    }
}

#[test]
fn links_gives_identical_crates_in_two_processes() {
    let dir = Scratch::new("det-links");
    same_output(
        &["--links", "4", "-o", "a"],
        &["--links", "4", "-o", "b"],
        &dir,
    );
}
