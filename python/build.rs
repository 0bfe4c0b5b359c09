//! `PYDY_CODEGEN_SOURCE`: a hash of the pydy-codegen sources (`../codegen/src`, `Cargo.toml`),
//! part of the native modules' content hash, so a change of the emitter or the IR pipeline
//! within one version never loads a module built by the older code from the cache.

use std::path::Path;

fn walk(dir: &Path, files: &mut Vec<std::path::PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            walk(&p, files);
        } else {
            files.push(p);
        }
    }
}

fn main() {
    let codegen = Path::new(env!("CARGO_MANIFEST_DIR")).join("../codegen");
    println!("cargo:rerun-if-changed={}", codegen.join("src").display());
    println!(
        "cargo:rerun-if-changed={}",
        codegen.join("Cargo.toml").display()
    );
    let mut files = vec![codegen.join("Cargo.toml")];
    walk(&codegen.join("src"), &mut files);
    files.sort();
    // FNV-1a over each file's path (relative) and bytes.
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for f in &files {
        let rel = f
            .strip_prefix(&codegen)
            .unwrap_or(f)
            .to_string_lossy()
            .into_owned();
        let bytes = std::fs::read(f).unwrap_or_default();
        for b in rel.as_bytes().iter().chain(&[0u8]).chain(&bytes) {
            h = (h ^ *b as u64).wrapping_mul(0x100_0000_01b3);
        }
    }
    println!("cargo:rustc-env=PYDY_CODEGEN_SOURCE={h:016x}");
}
