//! Constrained models and drawn points through the compiler, before the mechanics layer
//! produces them: a pendulum of length `l` in Cartesian coordinates `q = [x, y]` (`y`
//! dependent), built by hand.
//!
//! ```text
//! f_c = x² + y² − l² = 0,    f_v = 2x·ux + 2y·uy = 0   (uy dependent)
//! Kane on the independent speed ux (partial velocity (y, −x)/y, row scaled by y):
//!     m y u̇x − m x u̇y = m g x
//! and the differentiated velocity constraint (halved):
//!     x u̇x + y u̇y = −(ux² + uy²)
//! ```
//! `M` is unsymmetric and its leading entry vanishes at the horizontal `y = 0`, so `rhs`
//! must be the pivoted LU.

mod support;

use pydy_codegen::RhsSolve;
use pydy_codegen::expr::{Context, Matrix};
use pydy_codegen::mechanics::{Constraints, EquationsOfMotion};
use pydy_codegen::{CompiledModel, FnKind, compile};

const G: f64 = 9.81;
const M: f64 = 0.7;
const L: f64 = 1.3;

/// The Cartesian pendulum; with `bad_point`, a drawn point that depends on a speed.
fn xy_pendulum(ctx: &mut Context, bad_point: bool) -> EquationsOfMotion {
    let x = ctx.dynamic_symbol("x").unwrap();
    let y = ctx.dynamic_symbol("y").unwrap();
    let ux = ctx.dynamic_symbol("ux").unwrap();
    let uy = ctx.dynamic_symbol("uy").unwrap();
    let g = ctx.symbol("g").unwrap();
    let m = ctx.symbol("m").unwrap();
    let l = ctx.symbol("l").unwrap();
    let (zero, one) = (ctx.zero(), ctx.one());
    let my = ctx.mul(m, y);
    let mx = ctx.mul(m, x);
    let neg_mx = ctx.neg(mx);
    let mass = Matrix {
        rows: 2,
        cols: 2,
        data: vec![my, neg_mx, x, y],
    };
    let mgx = ctx.product([m, g, x]);
    let ux2 = ctx.pow(ux, 2);
    let uy2 = ctx.pow(uy, 2);
    let v2 = ctx.add(ux2, uy2);
    let f1 = ctx.neg(v2);
    let forcing = Matrix::column(vec![mgx, f1]);
    let mut full = vec![zero; 16];
    full[0] = one;
    full[5] = one;
    for i in 0..2 {
        for j in 0..2 {
            full[(2 + i) * 4 + 2 + j] = mass.get(i, j);
        }
    }
    let x2 = ctx.pow(x, 2);
    let y2 = ctx.pow(y, 2);
    let l2 = ctx.pow(l, 2);
    let nl2 = ctx.neg(l2);
    let fc = ctx.sum([x2, y2, nl2]);
    let xux = ctx.mul(x, ux);
    let yuy = ctx.mul(y, uy);
    let s = ctx.add(xux, yuy);
    let two = ctx.int(2);
    let fv = ctx.mul(two, s);
    let bob_y = if bad_point { ctx.add(y, ux) } else { y };
    EquationsOfMotion {
        name: "xy_pendulum".into(),
        q: vec![x, y],
        u: vec![ux, uy],
        r: vec![],
        params: vec![g, m, l],
        default_params: vec![G, M, L],
        fr: Matrix::column(vec![]),
        frstar: Matrix::column(vec![]),
        mass_matrix: mass,
        forcing: forcing.clone(),
        mass_matrix_full: Matrix {
            rows: 4,
            cols: 4,
            data: full,
        },
        forcing_full: Matrix::column(vec![ux, uy, forcing.data[0], forcing.data[1]]),
        energy: None,
        constraints: Constraints {
            n_dependent_q: 1,
            n_dependent_u: 1,
            configuration: vec![fc],
            velocity: vec![fv],
        },
        points: vec![
            ("pivot".into(), [zero, zero, zero]),
            ("bob".into(), [x, bob_y, zero]),
        ],
        frames: Vec::new(),
        outputs: Vec::new(),
        order_n: None,
    }
}

fn model() -> CompiledModel {
    let mut ctx = Context::new();
    let eom = xy_pendulum(&mut ctx, false);
    compile(&mut ctx, &eom).unwrap()
}

const P: [f64; 3] = [G, M, L];

/// A consistent state at angle `th` from the downward vertical, angular speed `w`.
fn consistent(th: f64, w: f64) -> [f64; 4] {
    let (s, c) = th.sin_cos();
    [L * s, -L * c, L * c * w, L * s * w]
}

fn ev(m: &CompiledModel, k: FnKind, x: &[f64]) -> Vec<f64> {
    m.eval(k, x, &[], 0.0, &P, &[]).unwrap()
}

/// Relative closeness; `1e-14` allows a few roundings on values of order 10.
fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= tol * (1.0 + x.abs().max(y.abs())))
}

#[test]
fn the_contract_has_the_constraint_and_point_functions() {
    let m = model();
    assert_eq!(m.rhs_solve, RhsSolve::Lu);
    assert_eq!(m.constraints, Some((1, 1)));
    assert_eq!(m.visual_points, ["pivot", "bob"]);
    // No energy (no potential given) and no drawn frames (no shapes): every other function.
    for k in FnKind::ALL {
        // `rhs` by LU is a numeric solve, not a program: no `rhs` Jacobians; no energy (no
        // potential given) and no drawn frames (no shapes).
        let absent = matches!(
            k,
            FnKind::TotalEnergy
                | FnKind::RhsJacobianX
                | FnKind::RhsJacobianR
                | FnKind::FrameOrientations
        );
        assert_eq!(m.has(k), !absent, "{}", k.name());
    }
    let s = m.sizes();
    assert_eq!(
        FnKind::VelocityConstraintsJacobianU.shape().rows_cols(&s),
        (1, 2)
    );
    assert_eq!(FnKind::PointPositions.shape().rows_cols(&s), (2, 3));
}

/// `rhs` is the pendulum: `θ̈ = −(g/l) sin θ` mapped to Cartesian accelerations, at
/// generic angles and at the horizontal, where `M[0][0] = m·y = 0` needs the pivot.
#[test]
fn rhs_by_lu_is_the_pendulum_and_pivots_at_the_horizontal() {
    let m = model();
    for (th, w) in [
        (0.3, 0.8),
        (-1.1, -0.4),
        (2.5, 1.7),
        (std::f64::consts::FRAC_PI_2, 0.9),
    ] {
        let x = consistent(th, w);
        let (s, c) = th.sin_cos();
        let thdd = -G / L * s;
        let want = [
            x[2],
            x[3],
            L * c * thdd - L * s * w * w,
            L * s * thdd + L * c * w * w,
        ];
        let got = ev(&m, FnKind::Rhs, &x);
        assert!(close(&got, &want, 1e-13), "θ = {th}: {got:?} vs {want:?}");
    }
    // A singular M_full (at the pivot point, x = y = 0) is NaN, not a division by zero.
    let got = ev(&m, FnKind::Rhs, &[0.0, 0.0, 0.1, 0.2]);
    assert!(got.iter().all(|v| v.is_nan()), "{got:?}");
}

#[test]
fn constraint_residuals_and_jacobians_are_exact() {
    let m = model();
    let x = consistent(0.7, -1.2);
    // Consistent: residuals at rounding (values of order l² = 1.69).
    assert!(ev(&m, FnKind::ConfigurationConstraints, &x)[0].abs() < 1e-14);
    assert!(ev(&m, FnKind::VelocityConstraints, &x)[0].abs() < 1e-14);
    // Inconsistent: the residuals are the formulas.
    let x = [0.4, -0.9, 0.3, -0.5];
    let fc = x[0] * x[0] + x[1] * x[1] - L * L;
    let fv = 2.0 * (x[0] * x[2] + x[1] * x[3]);
    let cases = [
        (FnKind::ConfigurationConstraints, vec![fc]),
        (FnKind::VelocityConstraints, vec![fv]),
        (
            FnKind::ConfigurationConstraintsJacobianQ,
            vec![2.0 * x[0], 2.0 * x[1]],
        ),
        (
            FnKind::VelocityConstraintsJacobianQ,
            vec![2.0 * x[2], 2.0 * x[3]],
        ),
        (
            FnKind::VelocityConstraintsJacobianU,
            vec![2.0 * x[0], 2.0 * x[1]],
        ),
        (FnKind::PointPositions, vec![0.0, 0.0, 0.0, x[0], x[1], 0.0]),
    ];
    for (k, want) in cases {
        let got = ev(&m, k, &x);
        assert!(
            close(&got, &want, 1e-15),
            "{}: {got:?} vs {want:?}",
            k.name()
        );
    }
}

#[test]
fn a_point_that_depends_on_a_speed_is_refused() {
    let mut ctx = Context::new();
    let eom = xy_pendulum(&mut ctx, true);
    let e = compile(&mut ctx, &eom).unwrap_err().to_string();
    assert!(
        e.contains("point_positions") && e.contains("the speed `ux`"),
        "{e}"
    );
}

#[test]
fn emitted_code_has_the_constants_and_the_pivoted_solve() {
    let code = pydy_codegen::emit(&model(), &Default::default()).unwrap();
    for needle in [
        "pub const NQD: usize = 1;",
        "pub const NUD: usize = 1;",
        "pub const NVP: usize = 2;",
        "pub const VISUAL_POINTS: [&str; NVP] = [\"pivot\", \"bob\"];",
        "pub fn point_positions(q: &[f64; NQ], _p: &[f64; NP]) -> [[f64; 3]; NVP]",
        "pub fn velocity_constraints_jacobian_u(",
        "-> [[f64; NU]; NUD]",
        "fn lu_solve(n: usize, a: &mut [f64], b: &mut [f64])",
        "lu_solve(NX, a.as_flattened_mut(), &mut b);",
        "pub fn step_rk4(",
    ] {
        assert!(code.contains(needle), "missing {needle:?} in\n{code}");
    }
}

fn cargo(dir: &std::path::Path, target: &std::path::Path, args: &[&str]) -> Vec<u8> {
    let out = std::process::Command::new(env!("CARGO"))
        .arg(args[0])
        .arg("--offline")
        .args(&args[1..])
        .current_dir(dir)
        .env("CARGO_TARGET_DIR", target)
        .env("RUSTFLAGS", "-D warnings")
        .env_remove("CARGO_ENCODED_RUSTFLAGS")
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "cargo {args:?} in {} failed:\n{}",
        dir.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

/// The constrained model as a std crate (with the runtime impl) and as a `no_std` crate
/// (libm only), both built with `-D warnings` and clippy-clean, called from a client: the
/// std crate equals the interpreter bit for bit (functions and `System` methods), the
/// no_std crate agrees to 1e-14 relative (libm's sin/cos/sqrt may differ by an ulp; the
/// values here are of order 10 and pass through a few operations). `--no-std` with the
/// runtime is refused.
#[test]
fn std_and_no_std_crates_build_and_match_the_interpreter() {
    use pydy_codegen::{CrateOptions, RuntimeDependency, write_crate};
    let m = model();
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path();
    // A persistent target dir (under cargo's target/tmp): pydy-runtime's dependencies are
    // built once, not per run.
    let target = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("constrained");
    let runtime = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../runtime")
        .canonicalize()
        .unwrap();
    let with_runtime = CrateOptions {
        runtime: Some(RuntimeDependency::Path(runtime.clone())),
        ..CrateOptions::default()
    };
    write_crate(&root.join("xy_std"), &m, &with_runtime).unwrap();
    let refused = CrateOptions {
        no_std: true,
        ..with_runtime.clone()
    };
    let e = write_crate(&root.join("refused"), &m, &refused).unwrap_err();
    assert!(e.to_string().contains("needs std"), "{e}");
    assert!(!root.join("refused").exists());
    let mut nm = m.clone();
    nm.name = "xy_nostd".into();
    let no_std = CrateOptions {
        no_std: true,
        ..CrateOptions::default()
    };
    write_crate(&root.join("xy_nostd"), &nm, &no_std).unwrap();
    let lib = std::fs::read_to_string(root.join("xy_nostd/src/lib.rs")).unwrap();
    assert!(lib.contains("#![no_std]"), "{lib}");
    assert!(!lib.contains(".sin()") && !lib.contains(".powi("));
    cargo(
        &root.join("xy_nostd"),
        &target,
        &["clippy", "-q", "--", "-D", "warnings"],
    );
    let main = r#"
use pydy_runtime::System;
const X: [f64; 4] = [0.4, -0.9, 0.3, -0.5];
macro_rules! dump {
    ($m:ident) => {{
        use $m as m;
        let p = m::DEFAULT_PARAMETERS;
        let (q, u): ([f64; 2], [f64; 2]) = ([X[0], X[1]], [X[2], X[3]]);
        println!("rhs {:?}", m::rhs(0.0, &X, &[], &p));
        println!("point_positions {:?}", m::point_positions(&q, &p).concat());
        println!("configuration_constraints {:?}", m::configuration_constraints(&q, &p));
        println!("configuration_constraints_jacobian_q {:?}", m::configuration_constraints_jacobian_q(&q, &p).concat());
        println!("velocity_constraints {:?}", m::velocity_constraints(&q, &u, &[], 0.0, &p));
        println!("velocity_constraints_jacobian_q {:?}", m::velocity_constraints_jacobian_q(&q, &u, &[], 0.0, &p).concat());
        println!("velocity_constraints_jacobian_u {:?}", m::velocity_constraints_jacobian_u(&q, &u, &[], 0.0, &p).concat());
        let mut x = X;
        m::step_rk4(0.0, &mut x, &[], 0.01, &p);
        println!("step_rk4 {:?}", x);
    }};
}
fn main() {
    dump!(xy_std);
    dump!(xy_nostd);
    let s = xy_std::XyPendulum;
    let p = xy_std::DEFAULT_PARAMETERS;
    let mut out = [0.0; 6];
    s.point_positions(&X[..2], &p, &mut out);
    let mut r = [0.0; 4];
    s.rhs(0.0, &X, &[], &p, &mut r);
    let mut j = [0.0; 2];
    s.velocity_constraints_jacobian_u(&X[..2], &X[2..], &[], 0.0, &p, &mut j);
    println!("system {} {} {:?} {:?} {:?} {:?}", s.n_dependent_q(), s.n_dependent_u(), s.visual_points(), out, r, j);
}
"#;
    let client = support::client(
        root,
        &format!(
            "xy_std = {{ package = \"xy_pendulum\", path = \"../xy_std\", features = [\"runtime\"] }}\n\
             xy_nostd = {{ path = \"../xy_nostd\" }}\npydy-runtime = {{ path = {:?} }}",
            runtime.to_string_lossy()
        ),
        main,
    );
    cargo(&client, &target, &["build", "-q"]);
    let out = std::process::Command::new(target.join("debug/client"))
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let x = [0.4, -0.9, 0.3, -0.5];
    let kinds = [
        FnKind::Rhs,
        FnKind::PointPositions,
        FnKind::ConfigurationConstraints,
        FnKind::ConfigurationConstraintsJacobianQ,
        FnKind::VelocityConstraints,
        FnKind::VelocityConstraintsJacobianQ,
        FnKind::VelocityConstraintsJacobianU,
    ];
    assert_eq!(lines.len(), 2 * (kinds.len() + 1) + 1, "{text}");
    let parse = |l: &str| -> Vec<f64> {
        let v = l.split_once(' ').unwrap().1;
        serde_json::from_str(v).unwrap()
    };
    let half = kinds.len() + 1;
    for (i, k) in kinds.iter().enumerate() {
        let want = ev(&m, *k, &x);
        assert_eq!(
            lines[i],
            format!("{} {:?}", k.name(), want),
            "std {}",
            k.name()
        );
        let got = parse(lines[half + i]);
        assert!(
            close(&got, &want, 1e-14),
            "no_std {}: {got:?} vs {want:?}",
            k.name()
        );
    }
    // step_rk4: the same four rhs calls, interpreted.
    let mut want = x;
    let f = |y: &[f64]| ev(&m, FnKind::Rhs, y);
    let h = 0.005;
    let k1 = f(&want);
    let k2 = f(&(0..4).map(|i| x[i] + h * k1[i]).collect::<Vec<_>>());
    let k3 = f(&(0..4).map(|i| x[i] + h * k2[i]).collect::<Vec<_>>());
    let k4 = f(&(0..4).map(|i| x[i] + 0.01 * k3[i]).collect::<Vec<_>>());
    for i in 0..4 {
        want[i] += 0.01 / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    }
    assert_eq!(lines[half - 1], format!("step_rk4 {want:?}"));
    assert!(close(&parse(lines[2 * half - 1]), &want, 1e-14));
    let pp = ev(&m, FnKind::PointPositions, &x);
    let rhs = ev(&m, FnKind::Rhs, &x);
    let ju = ev(&m, FnKind::VelocityConstraintsJacobianU, &x);
    assert_eq!(
        lines[2 * half],
        format!("system 1 1 [\"pivot\", \"bob\"] {pp:?} {rhs:?} {ju:?}")
    );
}
