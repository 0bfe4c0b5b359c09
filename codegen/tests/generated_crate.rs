//! End to end through cargo: write generated crates (n = 3, normally and split into small
//! chunks), build a client crate that depends on them by path, run it, and check that the
//! compiled functions give bit-for-bit what the IR interpreter gives. Also: the generated
//! crate passes `cargo clippy -- -D warnings` (with and without the `runtime` feature) and
//! builds with `RUSTFLAGS=-D warnings`; emission is deterministic.

mod support;

use support::cargo;

use pydy_codegen::expr::Context;
use pydy_codegen::{CrateOptions, FnKind, RuntimeDependency, write_crate};
use std::path::Path;
use std::process::Command;

fn model(n: usize, name: &str) -> pydy_codegen::CompiledModel {
    let mut ctx = Context::new();
    let mut eom = pydy_codegen::systems::cart_pendulum(&mut ctx, n).unwrap();
    eom.name = name.to_string();
    // The order-n `rhs` on request (at 3 links `auto` is dense): this test pins its
    // interpreter against its compiled code, Jacobians included.
    let solve = pydy_codegen::compile::RhsSolve::OrderN;
    pydy_codegen::compile::compile_only_with_rhs(&mut ctx, &eom, &FnKind::ALL, solve).unwrap()
}

const X: [f64; 8] = [0.1, -0.7, 1.3, 0.4, 0.5, -1.1, 0.9, 0.2];
const R: [f64; 1] = [0.3];
const V: [f64; 8] = [0.2, 0.1, -0.3, 0.5, 0.7, -0.2, 0.4, 1.0];

#[test]
fn written_crate_builds_from_a_client_and_matches_the_interpreter() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path();
    let target = root.join("target");
    let plain = model(3, "cart_pendulum_3");
    let chunked = model(3, "cart_pendulum_3_chunked");
    let runtime = Path::new(env!("CARGO_MANIFEST_DIR")).join("../runtime");
    write_crate(
        &root.join("cart_pendulum_3"),
        &plain,
        &CrateOptions {
            runtime: Some(RuntimeDependency::Path(runtime.canonicalize().unwrap())),
            ..CrateOptions::default()
        },
    )
    .unwrap();
    write_crate(
        &root.join("chunked"),
        &chunked,
        &CrateOptions {
            chunk_statements: 7,
            ..CrateOptions::default()
        },
    )
    .unwrap();
    // Refuses a directory it did not write.
    let foreign = root.join("foreign");
    std::fs::create_dir_all(&foreign).unwrap();
    std::fs::write(foreign.join("keep.txt"), "mine").unwrap();
    assert!(write_crate(&foreign, &plain, &CrateOptions::default()).is_err());
    assert_eq!(
        std::fs::read_to_string(foreign.join("keep.txt")).unwrap(),
        "mine"
    );
    assert!(!foreign.join("Cargo.toml").exists());
    // Rewriting an unchanged crate touches nothing.
    let lib = root.join("cart_pendulum_3/src/lib.rs");
    let before = support::backdate(&lib);
    write_crate(
        &root.join("cart_pendulum_3"),
        &plain,
        &CrateOptions {
            runtime: Some(RuntimeDependency::Path(runtime.canonicalize().unwrap())),
            ..CrateOptions::default()
        },
    )
    .unwrap();
    assert_eq!(std::fs::metadata(&lib).unwrap().modified().unwrap(), before);

    let main = format!(
        r#"
const X: [f64; 8] = {X:?};
const R: [f64; 1] = {R:?};
const V: [f64; 8] = {V:?};
macro_rules! dump {{
    ($m:ident) => {{{{
        use $m as m;
        let p = m::DEFAULT_PARAMETERS;
        let q: [f64; m::NQ] = X[..4].try_into().unwrap();
        let u: [f64; m::NU] = X[4..].try_into().unwrap();
        println!("mass_matrix {{:?}}", m::mass_matrix(&q, &p).concat());
        println!("forcing {{:?}}", m::forcing(&q, &u, &R, 0.0, &p));
        println!("mass_matrix_full {{:?}}", m::mass_matrix_full(&X, &p).concat());
        println!("forcing_full {{:?}}", m::forcing_full(&X, &R, 0.0, &p));
        println!("forcing_full_jacobian_x {{:?}}", m::forcing_full_jacobian_x(&X, &R, 0.0, &p).concat());
        println!("forcing_full_jacobian_r {{:?}}", m::forcing_full_jacobian_r(&X, &R, 0.0, &p).concat());
        println!("mass_matrix_full_times_jacobian_x {{:?}}", m::mass_matrix_full_times_jacobian_x(&X, &V, &p).concat());
        println!("rhs {{:?}}", m::rhs(0.0, &X, &R, &p));
        println!("rhs_jacobian_x {{:?}}", m::rhs_jacobian_x(0.0, &X, &R, &p).concat());
        println!("rhs_jacobian_r {{:?}}", m::rhs_jacobian_r(0.0, &X, &R, &p).concat());
        println!("total_energy {{:?}}", [m::total_energy(&X, &p)]);
    }}}};
}}
fn main() {{
    dump!(cart_pendulum_3);
    dump!(cart_pendulum_3_chunked);
}}
"#
    );
    let client = support::client(
        root,
        "cart_pendulum_3 = { path = \"../cart_pendulum_3\" }\n\
         cart_pendulum_3_chunked = { path = \"../chunked\" }",
        &main,
    );
    cargo(&client, &target, &["build", "-q"], "-D warnings");
    let exe = target.join("debug/client");
    let out = Command::new(exe).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 22);
    let p = plain.default_parameters.clone();
    for (k, m) in [(0, &plain), (1, &chunked)] {
        // The eleven functions the client dumps, in its order (the cart pendulum has no
        // constraints and no drawn points): `rhs` and its Jacobians by the order-n path.
        assert_eq!(m.rhs_solve, pydy_codegen::compile::RhsSolve::OrderN);
        for (i, kind) in FnKind::ALL[..11].iter().enumerate() {
            let want = m.eval(*kind, &X, &R, 0.0, &p, &V).unwrap();
            let want = format!("{} {:?}", kind.name(), want);
            assert_eq!(
                lines[k * 11 + i],
                want,
                "compiled vs interpreted {}",
                kind.name()
            );
        }
    }
    // The generated crate is clippy-clean, with and without the runtime impl.
    cargo(
        &root.join("cart_pendulum_3"),
        &target,
        &["clippy", "-q", "--all-targets", "--", "-D", "warnings"],
        "",
    );
    cargo(
        &root.join("cart_pendulum_3"),
        &target,
        &[
            "clippy",
            "-q",
            "--features",
            "runtime",
            "--",
            "-D",
            "warnings",
        ],
        "",
    );
    cargo(
        &root.join("chunked"),
        &target,
        &["clippy", "-q", "--", "-D", "warnings"],
        "",
    );
}

#[test]
fn emission_is_deterministic() {
    for n in [1usize, 4] {
        let a = pydy_codegen::emit(&model(n, "m"), &Default::default()).unwrap();
        let b = pydy_codegen::emit(&model(n, "m"), &Default::default()).unwrap();
        assert_eq!(a, b);
        assert!(a.starts_with("// @generated by pydy-codegen"));
        assert!(a.contains("generated, do not edit"));
    }
}

#[test]
fn hostile_names_are_rejected() {
    for bad in [
        "x\"; }",
        "a/*",
        "#[cfg(x)]",
        "use_std::process",
        "fn",
        "cart\u{202e}",
        "саrt",
        "",
        "std",
        "1abc",
    ] {
        let mut ctx = Context::new();
        let mut eom = pydy_codegen::systems::cart_pendulum(&mut ctx, 1).unwrap();
        eom.name = bad.to_string();
        let r = pydy_codegen::compile(&mut ctx, &eom);
        assert!(r.is_err(), "{bad:?} accepted");
    }
}

#[test]
fn build_api_writes_only_on_change() {
    let tmp = tempfile::tempdir().unwrap();
    let write = || {
        pydy_codegen::Build::new()
            .add_model(pydy_codegen::systems::cart_pendulum::model(2))
            .out_dir(tmp.path())
            .cargo_metadata(false)
            .index("models.rs")
            .write()
            .unwrap()
    };
    let paths = write();
    assert_eq!(
        paths,
        vec![
            tmp.path().join("cart_pendulum_2.rs"),
            tmp.path().join("models.rs")
        ]
    );
    let index = std::fs::read_to_string(&paths[1]).unwrap();
    assert!(index.contains("pub mod cart_pendulum_2 {"));
    let t0 = support::backdate(&paths[0]);
    write();
    assert_eq!(
        std::fs::metadata(&paths[0]).unwrap().modified().unwrap(),
        t0
    );
    // No temporary files are left behind.
    assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 2);
    // Two models of one name are an error.
    let r = pydy_codegen::Build::new()
        .add_model(pydy_codegen::systems::cart_pendulum::model(1))
        .add_model(pydy_codegen::systems::cart_pendulum::model(1))
        .out_dir(tmp.path())
        .cargo_metadata(false)
        .write();
    assert!(r.is_err());
}

#[test]
fn example_build_rs_user_builds_and_runs() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/build_rs_user");
    let tmp = tempfile::tempdir().unwrap();
    let target = tmp.path().join("target");
    cargo(&dir, &target, &["build", "-q"], "-D warnings");
    let out = Command::new(target.join("debug/build_rs_user"))
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.starts_with("cart_pendulum_5 xdot = ["), "{text}");
}

#[test]
fn hostile_names_write_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    for bad in [
        "x\"; }",
        "a/*",
        "#[cfg(x)]",
        "x\nuse std::process;",
        "cart\u{202e}",
        "саrt",
    ] {
        let mut ctx = Context::new();
        let mut eom = pydy_codegen::systems::cart_pendulum(&mut ctx, 1).unwrap();
        eom.name = bad.to_string();
        let r = pydy_codegen::Build::new()
            .equations(ctx, eom)
            .out_dir(tmp.path())
            .cargo_metadata(false)
            .write();
        assert!(r.is_err(), "{bad:?} accepted");
        let mut ctx = Context::new();
        let mut eom = pydy_codegen::systems::cart_pendulum(&mut ctx, 1).unwrap();
        eom.name = bad.to_string();
        let dir = tmp.path().join("crate");
        let r = pydy_codegen::write_crate_from_equations(
            &dir,
            &mut ctx,
            &eom,
            &CrateOptions::default(),
        );
        assert!(r.is_err(), "{bad:?} accepted");
        assert!(!dir.exists());
    }
    assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 0);
}

#[test]
fn build_from_model_files() {
    let tmp = tempfile::tempdir().unwrap();
    let good = tmp.path().join("m.toml");
    std::fs::write(
        &good,
        "name = \"my_pendulum\"\n[system]\nkind = \"cart_pendulum\"\nlinks = 2\n[parameters]\ng = 9.81\nm = 0.5\nl = 1.0\n",
    )
    .unwrap();
    let out = tmp.path().join("out");
    let paths = pydy_codegen::Build::new()
        .model(&good)
        .out_dir(&out)
        .cargo_metadata(false)
        .write()
        .unwrap();
    let code = std::fs::read_to_string(&paths[0]).unwrap();
    assert!(paths[0].ends_with("my_pendulum.rs"));
    assert!(code.contains("pub const DEFAULT_PARAMETERS: [f64; NP] = [9.81f64, 0.5f64, 1f64"));
    // A malformed model is an error naming the file, and writes nothing.
    let bad = tmp.path().join("bad.toml");
    std::fs::write(
        &bad,
        "name = \"evil\\\"; }\"\n[system]\nkind = \"cart_pendulum\"\nlinks = 2\n",
    )
    .unwrap();
    let out2 = tmp.path().join("out2");
    let err = pydy_codegen::Build::new()
        .model(&bad)
        .out_dir(&out2)
        .cargo_metadata(false)
        .write()
        .unwrap_err();
    assert!(err.to_string().contains("bad.toml"), "{err}");
    assert!(!out2.exists());
}

/// From [`LDLT_KERNEL_MIN_SPEEDS`](pydy_codegen::compile::LDLT_KERNEL_MIN_SPEEDS) speeds on
/// (here the 30-link seed, 31 speeds), `rhs` factors the mass matrix by the numeric loop:
/// the interpreted `rhs` solves `M u̇ = f` (residual relative 1e-12: `M` of the seed at this
/// state has a condition number near 1e3, so rounding leaves ~1e-13), its first `NQ` entries
/// are `forcing_full`'s, and the compiled crate (clippy-clean) gives the interpreter's
/// numbers bit for bit. From [`EMBED_MIN_SPEEDS`](pydy_codegen::compile::EMBED_MIN_SPEEDS)
/// speeds on, `mass_matrix_full` and `forcing_full` call `mass_matrix` and `forcing` for
/// their lower blocks: in both the interpreter and the crate they are still exactly the
/// seed's `diag(I, M)` and `[u; f]` (its kinematics are `q̇ = u`), bit for bit alike.
#[test]
fn large_model_rhs_by_the_ldlt_loop_matches_the_interpreter() {
    use pydy_codegen::compile::RhsSolve;
    let n = 30;
    let mut ctx = Context::new();
    let mut eom = pydy_codegen::systems::cart_pendulum(&mut ctx, n).unwrap();
    eom.name = "cart_pendulum_30".to_string();
    let m = pydy_codegen::compile::compile_only_with_rhs(
        &mut ctx,
        &eom,
        &FnKind::ALL,
        RhsSolve::LdltKernel,
    )
    .unwrap();
    assert_eq!(m.rhs_solve, RhsSolve::LdltKernel);
    assert!(
        m.function(FnKind::Rhs).is_none(),
        "no written-out rhs program"
    );
    let (nq, nu) = (m.nq(), m.nu());
    let x: Vec<f64> = (0..nq + nu)
        .map(|i| match i {
            0 => 0.1,
            i if i < nq => 1.5 + 0.03 * i as f64,
            i => 0.2 - 0.01 * i as f64,
        })
        .collect();
    let p = m.default_parameters.clone();
    let ev = |k: FnKind| m.eval(k, &x, &R, 0.0, &p, &[]).unwrap();
    let (xdot, mm, f, ff) = (
        ev(FnKind::Rhs),
        ev(FnKind::MassMatrix),
        ev(FnKind::Forcing),
        ev(FnKind::ForcingFull),
    );
    assert_eq!(&xdot[..nq], &ff[..nq]);
    let mfull = ev(FnKind::MassMatrixFull);
    let nx = nq + nu;
    for i in 0..nx {
        for j in 0..nx {
            let want = match (i < nq, j < nq) {
                (true, true) => f64::from(u8::from(i == j)),
                (false, false) => mm[(i - nq) * nu + j - nq],
                _ => 0.0,
            };
            assert_eq!(mfull[i * nx + j], want, "M_full[{i}][{j}]");
        }
    }
    assert_eq!(&ff[..nq], &x[nq..], "the kinematic rows of F_full are u");
    assert_eq!(&ff[nq..], &f[..], "the dynamic rows of F_full are forcing");
    let scale = f.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    for i in 0..nu {
        let mu: f64 = (0..nu).map(|j| mm[i * nu + j] * xdot[nq + j]).sum();
        assert!(
            (mu - f[i]).abs() <= 1e-12 * scale,
            "row {i}: {mu} vs {}",
            f[i]
        );
    }

    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path();
    let target = root.join("target");
    write_crate(&root.join("big"), &m, &CrateOptions::default()).unwrap();
    let lib = std::fs::read_to_string(root.join("big/src/lib.rs")).unwrap();
    assert!(lib.contains("fn ldlt_solve("), "the loop is in the crate");
    assert!(
        lib.contains("let block = mass_matrix(&q, p);"),
        "M_full calls M"
    );
    assert!(
        lib.contains("let block = forcing(&q, &u, r, t, p);"),
        "F_full calls f"
    );
    let client = support::client(
        root,
        "cart_pendulum_30 = { path = \"../big\" }",
        &format!(
            "fn main() {{\n    use cart_pendulum_30 as m;\n    let x: [f64; m::NX] = {x:?};\n    \
             let p = m::DEFAULT_PARAMETERS;\n    \
             println!(\"{{:?}}\", m::rhs(0.0, &x, &{R:?}, &p));\n    \
             println!(\"{{:?}}\", m::mass_matrix_full(&x, &p).as_flattened());\n    \
             println!(\"{{:?}}\", m::forcing_full(&x, &{R:?}, 0.0, &p));\n}}\n"
        ),
    );
    cargo(&client, &target, &["build", "-q"], "-D warnings");
    let out = Command::new(target.join("debug/client")).output().unwrap();
    assert!(out.status.success());
    let stdout = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), 3, "{stdout}");
    assert_eq!(lines[0], format!("{xdot:?}"), "compiled vs interpreted rhs");
    assert_eq!(
        lines[1],
        format!("{mfull:?}"),
        "compiled vs interpreted M_full"
    );
    assert_eq!(
        lines[2],
        format!("{ff:?}"),
        "compiled vs interpreted F_full"
    );
    cargo(
        &root.join("big"),
        &target,
        &["clippy", "-q", "--", "-D", "warnings"],
        "",
    );
}
