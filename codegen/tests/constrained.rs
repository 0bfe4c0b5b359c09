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

use pydy_codegen::compile::RhsSolve;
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
    for k in FnKind::ALL {
        assert_eq!(m.has(k), k != FnKind::TotalEnergy, "{}", k.name());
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
    for (th, w) in [(0.3, 0.8), (-1.1, -0.4), (2.5, 1.7), (std::f64::consts::FRAC_PI_2, 0.9)] {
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
        (FnKind::ConfigurationConstraintsJacobianQ, vec![2.0 * x[0], 2.0 * x[1]]),
        (FnKind::VelocityConstraintsJacobianQ, vec![2.0 * x[2], 2.0 * x[3]]),
        (FnKind::VelocityConstraintsJacobianU, vec![2.0 * x[0], 2.0 * x[1]]),
        (
            FnKind::PointPositions,
            vec![0.0, 0.0, 0.0, x[0], x[1], 0.0],
        ),
    ];
    for (k, want) in cases {
        let got = ev(&m, k, &x);
        assert!(close(&got, &want, 1e-15), "{}: {got:?} vs {want:?}", k.name());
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
