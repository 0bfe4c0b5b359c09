//! The order-n `rhs` (the articulated-body algorithm on Kane's per-body quantities,
//! `RhsSolve::OrderN`) and the Jacobians of `rhs`.
//!
//! * On the seed (n = 1..10, 20, 40) and on every shipped model the recursion applies to,
//!   the order-n `ẋ` equals the dense one (`M_full ẋ = F_full` by `L D Lᵀ`) to 1e-12
//!   relative to `|ẋ|∞` at random states: both are `M⁻¹ f` in binary64, and at these
//!   sizes and states `cond(M) · ε` stays far below 1e-12 (measured: ~1e-15).
//! * `rhs_jacobian_x` and `rhs_jacobian_r` match central differences of `rhs` (step
//!   `h = 1e-6 · max(1, |x_j|)`: truncation `h² |ẋ'''| / 6 ≈ 1e-13`, rounding
//!   `ε |ẋ| / h ≈ 1e-10`, so 1e-7 relative to `max(1, |J|∞)` is safe and still fails on any
//!   wrong entry) and the dense identity `J = M_full⁻¹ (∂F_full/∂x − ∂(M_full v)/∂x)` at
//!   `v = ẋ` (and `M_full⁻¹ ∂F_full/∂r`), evaluated from the dense contract functions and
//!   solved here by Gaussian elimination, to 1e-10 (rounding amplified by `cond(M_full)`).

mod support;

use pydy_codegen::expr::Context;
use pydy_codegen::mechanics::EquationsOfMotion;
use pydy_codegen::model::Model;
use pydy_codegen::{CompiledModel, FnKind};
use pydy_codegen::{RhsSolve, compile_only_with_rhs};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A small deterministic generator of states in `[-a, a]`.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self, a: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        a * (2.0 * ((self.0 >> 11) as f64 / (1u64 << 53) as f64) - 1.0)
    }
}

fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(1e-300f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0, |m, (x, y)| m.max((x - y).abs() / scale))
}

fn state(m: &CompiledModel, g: &mut Lcg) -> (Vec<f64>, Vec<f64>) {
    let x = (0..m.nx())
        .map(|i| if i < m.nq() { g.next(1.5) } else { g.next(1.0) })
        .collect();
    let r = (0..m.nr()).map(|_| g.next(1.0)).collect();
    (x, r)
}

const RHS_ONLY: &[FnKind] = &[FnKind::Rhs];

/// Order-n against dense `ẋ` of one model at 5 random states; the worst error.
fn order_n_vs_dense(ctx: &mut Context, eom: &EquationsOfMotion) -> f64 {
    let fast = compile_only_with_rhs(ctx, eom, RHS_ONLY, RhsSolve::OrderN).unwrap();
    let dense_solve = match eom.u.len() > 30 {
        true => RhsSolve::LdltKernel,
        false => RhsSolve::Ldlt,
    };
    let dense = compile_only_with_rhs(ctx, eom, RHS_ONLY, dense_solve).unwrap();
    let p = fast.default_parameters.clone();
    let mut g = Lcg(7);
    let mut worst = 0.0f64;
    for _ in 0..5 {
        let (x, r) = state(&fast, &mut g);
        let a = fast.eval(FnKind::Rhs, &x, &r, 0.3, &p, &[]).unwrap();
        let b = dense.eval(FnKind::Rhs, &x, &r, 0.3, &p, &[]).unwrap();
        worst = worst.max(rel_err(&a, &b));
    }
    worst
}

/// The seed is a tree (particles on a chain of absolute angles) at every size, and its
/// order-n `ẋ` is the dense one.
#[test]
fn seed_order_n_equals_dense() {
    for n in (1..=10).chain([20, 40]) {
        let mut ctx = Context::new();
        let eom = pydy_codegen::systems::cart_pendulum(&mut ctx, n).unwrap();
        assert!(eom.order_n.is_some(), "the {n}-link seed is a tree");
        let err = order_n_vs_dense(&mut ctx, &eom);
        assert!(err < 1e-12, "n = {n}: order-n vs dense {err:e}");
    }
}

/// Every shipped model the recursion applies to gives the dense `ẋ`; the trees among them
/// include the joint models and rigid-body chains, not only the seed.
#[test]
fn shipped_tree_models_order_n_equals_dense() {
    let mut names: Vec<PathBuf> = std::fs::read_dir(root().join("models"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    names.sort();
    let mut trees = Vec::new();
    for path in &names {
        let stem = path.file_stem().unwrap().to_str().unwrap().to_string();
        let model = Model::from_file(path).unwrap_or_else(|e| panic!("{e}"));
        let mut ctx = Context::new();
        let eom = model.derive(&mut ctx).unwrap();
        if eom.order_n.is_none() {
            assert!(
                compile_only_with_rhs(&mut ctx, &eom, RHS_ONLY, RhsSolve::OrderN).is_err(),
                "{stem}: no order-n rhs without the recursion"
            );
            continue;
        }
        let err = order_n_vs_dense(&mut ctx, &eom);
        assert!(err < 1e-12, "{stem}: order-n vs dense {err:e}");
        trees.push(stem);
    }
    eprintln!("order-n trees: {trees:?}");
    for must in [
        "cart_pendulum_5",
        "double_pendulum_spring_damper",
        "joints_double_pendulum",
    ] {
        assert!(
            trees.iter().any(|t| t == must),
            "{must} is a tree: {trees:?}"
        );
    }
}

/// `A⁻¹ B` by Gaussian elimination with partial pivoting (`a` is `n × n`, `b` `n × m`).
fn solve(n: usize, mut a: Vec<f64>, mut b: Vec<f64>, m: usize) -> Vec<f64> {
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| a[i * n + k].abs().total_cmp(&a[j * n + k].abs()))
            .unwrap();
        for j in 0..n {
            a.swap(k * n + j, p * n + j);
        }
        for j in 0..m {
            b.swap(k * m + j, p * m + j);
        }
        for i in k + 1..n {
            let f = a[i * n + k] / a[k * n + k];
            for j in k..n {
                a[i * n + j] -= f * a[k * n + j];
            }
            for j in 0..m {
                b[i * m + j] -= f * b[k * m + j];
            }
        }
    }
    for k in (0..n).rev() {
        for j in 0..m {
            let s: f64 = (k + 1..n).map(|i| a[k * n + i] * b[i * m + j]).sum();
            b[k * m + j] = (b[k * m + j] - s) / a[k * n + k];
        }
    }
    b
}

/// Both Jacobians of one compiled model against central differences of its `rhs` and
/// against the dense identity, at 3 random states.
fn check_jacobians(m: &CompiledModel, what: &str) {
    let p = m.default_parameters.clone();
    let (nx, nr) = (m.nx(), m.nr());
    let mut g = Lcg(11);
    for _ in 0..3 {
        let (x, r) = state(m, &mut g);
        let t = 0.3;
        let ev = |k: FnKind, x: &[f64], r: &[f64], v: &[f64]| m.eval(k, x, r, t, &p, v).unwrap();
        let xdot = ev(FnKind::Rhs, &x, &r, &[]);
        let jx = ev(FnKind::RhsJacobianX, &x, &r, &[]);
        let jr = ev(FnKind::RhsJacobianR, &x, &r, &[]);
        // Central differences, column by column.
        let mut fd_x = vec![0.0; nx * nx];
        for j in 0..nx {
            let h = 1e-6 * x[j].abs().max(1.0);
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[j] += h;
            xm[j] -= h;
            let (fp, fm) = (ev(FnKind::Rhs, &xp, &r, &[]), ev(FnKind::Rhs, &xm, &r, &[]));
            for i in 0..nx {
                fd_x[i * nx + j] = (fp[i] - fm[i]) / (2.0 * h);
            }
        }
        let mut fd_r = vec![0.0; nx * nr];
        for j in 0..nr {
            let h = 1e-6 * r[j].abs().max(1.0);
            let (mut rp, mut rm) = (r.clone(), r.clone());
            rp[j] += h;
            rm[j] -= h;
            let (fp, fm) = (ev(FnKind::Rhs, &x, &rp, &[]), ev(FnKind::Rhs, &x, &rm, &[]));
            for i in 0..nx {
                fd_r[i * nr + j] = (fp[i] - fm[i]) / (2.0 * h);
            }
        }
        let fd_err = |a: &[f64], b: &[f64]| {
            let scale = b.iter().fold(1.0f64, |s, v| s.max(v.abs()));
            a.iter()
                .zip(b)
                .fold(0.0f64, |e, (x, y)| e.max((x - y).abs() / scale))
        };
        let e = fd_err(&jx, &fd_x);
        assert!(
            e < 1e-7,
            "{what}: rhs_jacobian_x vs central differences {e:e}"
        );
        let e = fd_err(&jr, &fd_r);
        assert!(
            e < 1e-7,
            "{what}: rhs_jacobian_r vs central differences {e:e}"
        );
        // The dense identity.
        let mfull = ev(FnKind::MassMatrixFull, &x, &r, &[]);
        let dfx = ev(FnKind::ForcingFullJacobianX, &x, &r, &[]);
        let dmv = ev(FnKind::MassMatrixFullTimesJacobianX, &x, &r, &xdot);
        let dfr = ev(FnKind::ForcingFullJacobianR, &x, &r, &[]);
        let rhs_x: Vec<f64> = dfx.iter().zip(&dmv).map(|(a, b)| a - b).collect();
        let want_x = solve(nx, mfull.clone(), rhs_x, nx);
        let want_r = solve(nx, mfull, dfr, nr);
        let e = fd_err(&jx, &want_x);
        assert!(
            e < 1e-10,
            "{what}: rhs_jacobian_x vs M_full⁻¹(∂F − ∂(Mv)) {e:e}"
        );
        let e = fd_err(&jr, &want_r);
        assert!(e < 1e-10, "{what}: rhs_jacobian_r vs M_full⁻¹ ∂F/∂r {e:e}");
    }
}

const JACOBIAN_CHECK: &[FnKind] = &[
    FnKind::Rhs,
    FnKind::RhsJacobianX,
    FnKind::RhsJacobianR,
    FnKind::MassMatrixFull,
    FnKind::ForcingFullJacobianX,
    FnKind::ForcingFullJacobianR,
    FnKind::MassMatrixFullTimesJacobianX,
];

/// The Jacobians of the order-n and of the written-out dense `rhs`, on the seed and on a
/// rigid-body joint chain.
#[test]
fn rhs_jacobians_match_differences_and_the_dense_identity() {
    for (n, solve) in [
        (3, RhsSolve::OrderN),
        (3, RhsSolve::Ldlt),
        (12, RhsSolve::OrderN),
    ] {
        let mut ctx = Context::new();
        let eom = pydy_codegen::systems::cart_pendulum(&mut ctx, n).unwrap();
        let m = compile_only_with_rhs(&mut ctx, &eom, JACOBIAN_CHECK, solve).unwrap();
        assert_eq!(m.rhs_solve, solve);
        check_jacobians(&m, &format!("seed n = {n}, {}", solve.name()));
    }
    for stem in [
        "joints_double_pendulum",
        "double_pendulum_spring_damper",
        "joints_chaos_pendulum",
    ] {
        let model = Model::from_file(root().join(format!("models/{stem}.toml"))).unwrap();
        let mut ctx = Context::new();
        let eom = model.derive(&mut ctx).unwrap();
        for solve in [RhsSolve::OrderN, RhsSolve::Ldlt] {
            let Ok(m) = compile_only_with_rhs(&mut ctx, &eom, JACOBIAN_CHECK, solve) else {
                assert_eq!(
                    solve,
                    RhsSolve::OrderN,
                    "{stem}: the dense rhs always compiles"
                );
                continue;
            };
            check_jacobians(&m, &format!("{stem}, {}", solve.name()));
        }
    }
}

/// The collar (`models/joints_cylindrical_collar.toml`, held back until now): its
/// `forcing_full_jacobian_x` was wrong because `factor` divided a base out of both copies of
/// a product's repeated factor (two operands a rebuild had mapped to one value). Now it
/// matches central differences of `forcing_full` (tolerance as for the `rhs` Jacobians
/// above), and `rhs_jacobian_x` too.
#[test]
fn collar_jacobian_matches_differences() {
    let path = root().join("models/joints_cylindrical_collar.toml");
    let model = Model::from_file(path).unwrap();
    let mut ctx = Context::new();
    let eom = model.derive(&mut ctx).unwrap();
    let kinds = [FnKind::ForcingFull, FnKind::ForcingFullJacobianX];
    let m = pydy_codegen::compile_only(&mut ctx, &eom, &kinds).unwrap();
    let p = m.default_parameters.clone();
    let nx = m.nx();
    let mut g = Lcg(5);
    for _ in 0..3 {
        let (x, r) = state(&m, &mut g);
        let ev = |k: FnKind, x: &[f64]| m.eval(k, x, &r, 0.0, &p, &[]).unwrap();
        let j = ev(FnKind::ForcingFullJacobianX, &x);
        let mut worst = 0.0f64;
        let scale = j.iter().fold(1.0f64, |s, v| s.max(v.abs()));
        for c in 0..nx {
            let h = 1e-6 * x[c].abs().max(1.0);
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[c] += h;
            xm[c] -= h;
            let (fp, fm) = (ev(FnKind::ForcingFull, &xp), ev(FnKind::ForcingFull, &xm));
            for i in 0..nx {
                let fd = (fp[i] - fm[i]) / (2.0 * h);
                worst = worst.max((j[i * nx + c] - fd).abs() / scale);
            }
        }
        assert!(
            worst < 1e-7,
            "collar: forcing_full_jacobian_x vs differences {worst:e}"
        );
    }
    let m = compile_only_with_rhs(&mut ctx, &eom, JACOBIAN_CHECK, RhsSolve::Ldlt).unwrap();
    check_jacobians(&m, "collar, dense");
}
