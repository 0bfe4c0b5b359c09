//! Generates the bundled models into `OUT_DIR` with pydy-codegen's build API; `src/lib.rs`
//! includes them as `pydy::models::<name>`.
//!
//! The models are the seed's n-link cart pendulums for n = 1..8 (the reference data's
//! range), 10 and 20 (benchmarks). Each is written only when its content changes.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let mut build = pydy_codegen::Build::new().runtime(pydy_codegen::RuntimeImpl::Always);
    for n in [1, 2, 3, 4, 5, 6, 7, 8, 10, 20] {
        build = build.cart_pendulum(n);
    }
    if let Err(e) = build.write_to_out_dir() {
        eprintln!("error: generating the bundled models failed: {e}");
        std::process::exit(1);
    }
}
