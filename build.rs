//! Generates the bundled models into `OUT_DIR` with pydy-codegen's build API, and an index
//! `models.rs` that `src/lib.rs` includes as `pydy::models::<name>`.
//!
//! Bundled: every `models/*.toml` (when model files are supported), plus the seed's n-link
//! cart pendulums for n = 1..8 (the reference data's range), 10 and 20 (benchmarks) unless a
//! model file of that name exists. Each file is rewritten only when its content changes.

use std::path::Path;

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    if Path::new("models").is_dir() {
        println!("cargo:rerun-if-changed=models");
    }
    let mut build = pydy_codegen::Build::new()
        .runtime(pydy_codegen::RuntimeImpl::Always)
        .index("models.rs");
    let mut files: Vec<_> = std::fs::read_dir("models")
        .map(|d| {
            d.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "toml"))
                .collect()
        })
        .unwrap_or_default();
    files.sort();
    let model_files = pydy_codegen::build::MODEL_FILES_SUPPORTED;
    if model_files {
        for f in &files {
            build = build.model(f);
        }
    }
    for n in [1, 2, 3, 4, 5, 6, 7, 8, 10, 20] {
        let file = format!("models/cart_pendulum_{n}.toml");
        if !(model_files && Path::new(&file).exists()) {
            build = build.cart_pendulum(n);
        }
    }
    if let Err(e) = build.write_to_out_dir() {
        eprintln!("error: generating the bundled models failed: {e}");
        std::process::exit(1);
    }
}
