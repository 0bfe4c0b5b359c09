//! Subsets of the contract (`--functions`, `Build::functions`): a crate of the subset has
//! exactly the functions asked for and those they call, builds warning-free (clippy
//! `-D warnings`, `RUSTFLAGS=-D warnings`), and what it has is bit for bit the
//! interpreter's; its docs name the subset; the closure follows the model (`rhs` by the
//! `LDLᵀ` loop brings `mass_matrix` and `forcing_full`, `outputs` brings `outputs_at` and
//! `rhs`); bad lists and impossible subsets are one clear error each.

mod support;

use pydy_codegen::expr::Context;
use pydy_codegen::parse_functions;
use pydy_codegen::{Build, CodegenError, CompiledModel, CrateOptions, RuntimeImpl, write_crate};
use pydy_codegen::{FnKind, RhsChoice, compile_subset, compile_subset_choosing};
use std::process::Command;

fn seed(n: usize, list: &str) -> Result<CompiledModel, CodegenError> {
    let mut ctx = Context::new();
    let eom = pydy_codegen::systems::cart_pendulum(&mut ctx, n).unwrap();
    compile_subset(&mut ctx, &eom, &parse_functions(list)?)
}

/// The kinds a model generates.
fn generated(m: &CompiledModel) -> Vec<FnKind> {
    FnKind::ALL.into_iter().filter(|&k| m.has(k)).collect()
}

/// Does the source define `pub fn NAME(`?
fn defines(src: &str, name: &str) -> bool {
    src.contains(&format!("pub fn {name}("))
}

/// A crate of `rhs, forcing_full_jacobian_x` at n = 3 has only those two (and `step_rk4`),
/// says so in its docs, builds warning-free, and equals the interpreter bit for bit.
#[test]
fn subset_crate_builds_and_matches_the_interpreter() {
    let m = seed(3, "rhs,forcing_full_jacobian_x").unwrap();
    assert_eq!(
        generated(&m),
        vec![FnKind::ForcingFullJacobianX, FnKind::Rhs]
    );
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path();
    let dir = root.join("cart_pendulum_3");
    write_crate(&dir, &m, &CrateOptions::default()).unwrap();
    let lib = std::fs::read_to_string(dir.join("src/lib.rs")).unwrap();
    let readme = std::fs::read_to_string(dir.join("README.md")).unwrap();
    for name in ["rhs", "forcing_full_jacobian_x", "step_rk4"] {
        assert!(defines(&lib, name), "{name} missing");
    }
    for k in FnKind::ALL {
        if !matches!(k, FnKind::Rhs | FnKind::ForcingFullJacobianX) {
            assert!(!defines(&lib, k.name()), "{} generated", k.name());
        }
    }
    let said = "A subset of the contract (`--functions forcing_full_jacobian_x,rhs`)";
    assert!(lib.contains(&format!("//! {said}")), "crate docs");
    assert!(lib.lines().take(4).any(|l| l.contains(said)), "header");
    assert!(readme.contains(said), "README");
    let x = [0.1, -0.7, 1.3, 0.4, 0.5, -1.1, 0.9, 0.2];
    let r = [0.3];
    let main = format!(
        "fn main() {{\n    use cart_pendulum_3 as m;\n    let p = m::DEFAULT_PARAMETERS;\n    \
         let x: [f64; 8] = {x:?};\n    let r = {r:?};\n    \
         println!(\"{{:?}}\", m::rhs(0.0, &x, &r, &p));\n    \
         println!(\"{{:?}}\", m::forcing_full_jacobian_x(&x, &r, 0.0, &p).concat());\n}}\n"
    );
    let client = support::client(
        root,
        "cart_pendulum_3 = { path = \"../cart_pendulum_3\" }",
        &main,
    );
    let target = root.join("target");
    support::cargo(&client, &target, &["build", "-q"], "-D warnings");
    support::cargo(
        &dir,
        &target,
        &["clippy", "-q", "--all-targets", "--", "-D", "warnings"],
        "",
    );
    let out = Command::new(target.join("debug/client")).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let p = m.default_parameters.clone();
    let v = [0.0; 8];
    for (line, kind) in lines
        .iter()
        .zip([FnKind::Rhs, FnKind::ForcingFullJacobianX])
    {
        let want = m.eval(kind, &x, &r, 0.0, &p, &v).unwrap();
        assert_eq!(*line, format!("{want:?}"), "{}", kind.name());
    }
    assert_eq!(lines.len(), 2);
}

/// The closure follows the generated code's calls: from 31 speeds the dense `rhs` is the
/// `LDLᵀ` loop over `mass_matrix` and `forcing_full`, which come along (the order-n `rhs`
/// of the same tree calls nothing), and `forcing_full` calls
/// `forcing` for its block (all named as brought along); `outputs` brings `outputs_at` and `rhs`; a subset without `rhs` has no
/// `step_rk4`.
#[test]
fn subsets_close_over_the_calls() {
    let mut ctx = Context::new();
    let eom = pydy_codegen::systems::cart_pendulum(&mut ctx, 40).unwrap();
    let m = compile_subset_choosing(&mut ctx, &eom, &[FnKind::Rhs], RhsChoice::Dense).unwrap();
    assert_eq!(
        generated(&m),
        vec![
            FnKind::MassMatrix,
            FnKind::Forcing,
            FnKind::ForcingFull,
            FnKind::Rhs
        ]
    );
    let src = pydy_codegen::emit(&m, &Default::default()).unwrap();
    assert!(src.contains("with `mass_matrix`, `forcing`, `forcing_full` that they call"));
    assert!(defines(&src, "rhs") && defines(&src, "mass_matrix"));
    assert!(!defines(&src, "forcing_full_jacobian_x"));
    assert_eq!(
        seed(40, "rhs").map(|m| generated(&m)).unwrap(),
        [FnKind::Rhs]
    );

    let m = seed(2, "outputs").unwrap();
    assert_eq!(
        generated(&m),
        vec![FnKind::Rhs, FnKind::OutputsAt, FnKind::Outputs]
    );

    let m = seed(2, "mass_matrix").unwrap();
    assert_eq!(generated(&m), vec![FnKind::MassMatrix]);
    let src = pydy_codegen::emit(&m, &Default::default()).unwrap();
    assert!(defines(&src, "mass_matrix"));
    for absent in ["rhs", "step_rk4", "outputs", "forcing"] {
        assert!(!defines(&src, absent), "{absent}");
    }
}

/// Bad lists are one line naming the problem: an unknown function (with the valid ones), a
/// function the model does not have, and a runtime impl without its required methods;
/// `Build` refuses before writing anything.
#[test]
fn bad_subsets_are_clear_errors() {
    let e = seed(2, "rhs,rhs_jacobain_x").unwrap_err().to_string();
    assert!(e.contains("unknown function `rhs_jacobain_x`"), "{e}");
    assert!(e.contains("mass_matrix_full_times_jacobian_x"), "{e}");
    let e = seed(2, "configuration_constraints")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("has no function `configuration_constraints`"),
        "{e}"
    );
    let m = seed(2, "rhs").unwrap();
    let opts = pydy_codegen::EmitOptions {
        runtime: RuntimeImpl::Always,
        ..Default::default()
    };
    let e = pydy_codegen::emit(&m, &opts).unwrap_err().to_string();
    assert!(e.contains("mass_matrix_full, forcing_full"), "{e}");

    let tmp = tempfile::tempdir().unwrap();
    let e = Build::new()
        .add_model(pydy_codegen::systems::cart_pendulum::model(2))
        .functions(&["rhs", "nope"])
        .out_dir(tmp.path())
        .cargo_metadata(false)
        .write()
        .unwrap_err()
        .to_string();
    assert!(e.contains("unknown function `nope`"), "{e}");
    assert!(std::fs::read_dir(tmp.path()).unwrap().next().is_none());
    assert!(!e.contains('\n'), "{e}");
}

/// `Build::functions` writes the subset module, whose header names the subset.
#[test]
fn build_api_writes_the_subset() {
    let tmp = tempfile::tempdir().unwrap();
    let paths = Build::new()
        .add_model(pydy_codegen::systems::cart_pendulum::model(2))
        .functions(&["rhs"])
        .out_dir(tmp.path())
        .cargo_metadata(false)
        .write()
        .unwrap();
    let src = std::fs::read_to_string(&paths[0]).unwrap();
    assert!(src.contains("// A subset of the contract (`--functions rhs`)"));
    assert!(defines(&src, "rhs") && !defines(&src, "mass_matrix_full"));
}
