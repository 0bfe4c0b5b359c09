//! The IR verifier on every intermediate program of every model the project ships or tests
//! with (`models/*.toml`, `tests/data/models/*.toml`): each generated function is compiled
//! with `compile_observed`, and every program it shows (after lowering, after each pass,
//! after differentiation) must verify. The n-ary checks apply to every stage, the binary
//! stage's (no `Sum`/`Prod` left) from `linearize` on. The pipeline also verifies itself
//! after every pass (`ir::verify::verify_if`, on in this release-built test through the
//! `verify-ir` feature): a failure there panics naming the pass.

use pydy_codegen::expr::Context;
use pydy_codegen::ir::{Stage, verify::verify};
use pydy_codegen::model::Model;
use pydy_codegen::{FnKind, compile_observed};
use std::path::{Path, PathBuf};

fn model_files() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut files = Vec::new();
    for dir in ["models", "tests/data/models"] {
        for e in std::fs::read_dir(root.join(dir)).expect("model directory") {
            let p = e.expect("directory entry").path();
            if p.extension().is_some_and(|x| x == "toml") {
                files.push(p);
            }
        }
    }
    files.sort();
    files
}

/// Every program of every function of every model verifies; the binary-stage invariants
/// hold from `linearize` until the function is finished.
#[test]
fn every_intermediate_program_of_every_model_verifies() {
    assert!(
        pydy_codegen::ir::verify::enabled(),
        "the tests run with the verifier on"
    );
    let mut programs = 0usize;
    let mut models = 0usize;
    for file in model_files() {
        let shipped = file
            .parent()
            .is_some_and(|d| d.ends_with("models") && !d.ends_with("data/models"));
        let model = match Model::from_file(&file) {
            Ok(m) => m,
            Err(e) if shipped => panic!("{}: {e}", file.display()),
            // Test data may hold files refused on purpose (their own tests check the
            // message); only the models that load are compiled here.
            Err(_) => continue,
        };
        let mut ctx = Context::new();
        let eom = model
            .derive(&mut ctx)
            .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        // The stage of the program being shown: n-ary from lowering or differentiation,
        // binary from `linearize` on, per function.
        let mut current: Option<(FnKind, Stage)> = None;
        compile_observed(&mut ctx, &eom, &FnKind::ALL, &mut |kind, pass, p| {
            let stage = match (pass, current) {
                ("lower" | "diff", _) => Stage::Nary,
                ("linearize", _) => Stage::Binary,
                (_, Some((k, s))) if k == kind => s,
                _ => Stage::Nary,
            };
            current = Some((kind, stage));
            if let Err(e) = verify(p, stage) {
                panic!(
                    "{}: {} after {pass}: invalid IR: {e}",
                    file.display(),
                    kind.name()
                );
            }
            programs += 1;
        })
        .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        models += 1;
    }
    assert!(models >= 20, "only {models} models compiled");
    assert!(programs > 100 * models, "only {programs} programs seen");
}
