//! Linearization of a hand-written n-link cart pendulum [`System`] (no generated code yet).
//!
//! The model is written directly from the mechanics (bob `i` at
//! `(q0 + Σ_{j≤i} l_{j−1} cos q_j, Σ_{j≤i} l_{j−1} sin q_j)`, `M = m0 e0 e0ᵀ + Σ m_i J_iᵀ J_i`,
//! `F = f e0 + Σ J_iᵀ ((0, −m_i g) − m_i J̇_i u)`), generic over real/complex scalars, and its
//! Jacobians are taken by the complex-step method (`∂f/∂x_j = Im f(x + i h e_j) / h`,
//! `h = 1e-30`): no subtractive cancellation, so they are exact to rounding and independent
//! of SymPy. The tests prove, in order:
//! 1. the hand model agrees with SymPy's `M_full`, `F_full`, `dF_full/dx`, `dF_full/df` at the
//!    40 random cases of `reference_public.json` (relative 1e-12, the README's tolerance),
//!    so it is a faithful stand-in for generated code;
//! 2. `linearize` at the upright equilibrium reproduces SymPy's `linearize` A and B from
//!    `lqr_reference.json` for n = 1..6 at relative 1e-10 (issue 4's acceptance tolerance);
//! 3. at random, non-equilibrium operating points `linearize` agrees with central finite
//!    differences of `rhs` (relative 1e-6: truncation O(h²) with h = 1e-5 plus rounding
//!    O(ε/h)), and *without* the `∂(M v)/∂x` term it does not — the term is needed and right;
//! 4. errors: wrong sizes and a singular mass matrix are reported, not returned as numbers.

use nalgebra::DMatrix;
use pydy_runtime::System;
use pydy_runtime::linearize::{LinearizeError, linearize, linearize_from_parts};
use serde_json::Value;

mod common;
use common::{CartPendulum, mat, read_json as read, seed_params, vec_f as vecf};

fn params_from(n: usize, v: &Value) -> Vec<f64> {
    let mut p = vec![v["g"].as_f64().unwrap(), v["m0"].as_f64().unwrap()];
    for i in 0..n {
        p.push(v[format!("l{i}")].as_f64().unwrap());
        p.push(v[format!("m{}", i + 1)].as_f64().unwrap());
    }
    p
}

fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).amax() / b.amax().max(1e-300)
}

fn eval_matrix(nx: usize, nc: usize, f: impl FnOnce(&mut [f64])) -> DMatrix<f64> {
    let mut out = vec![0.0; nx * nc];
    f(&mut out);
    DMatrix::from_row_slice(nx, nc, &out)
}

/// (1) The hand model is SymPy's model (M_full, F_full, Jacobians at relative 1e-12).
#[test]
fn hand_model_matches_sympy() {
    let d = read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/data/reference_public.json"
    ));
    let mut worst: f64 = 0.0;
    for c in d["cases"].as_array().unwrap() {
        let n = c["n"].as_u64().unwrap() as usize;
        let sys = CartPendulum { n };
        let p = params_from(n, &c["params"]);
        let mut x = vecf(&c["q"]);
        x.extend(vecf(&c["u"]));
        let r = [c["f"].as_f64().unwrap()];
        let nx = x.len();
        let m = eval_matrix(nx, nx, |o| sys.mass_matrix_full(&x, &p, o));
        let f = eval_matrix(nx, 1, |o| sys.forcing_full(&x, &r, 0.0, &p, o));
        let fx = eval_matrix(nx, nx, |o| sys.forcing_full_jacobian_x(&x, &r, 0.0, &p, o));
        let fr = eval_matrix(nx, 1, |o| sys.forcing_full_jacobian_r(&x, &r, 0.0, &p, o));
        let f_ref = DMatrix::from_column_slice(nx, 1, &vecf(&c["F_full"]));
        let fr_ref = DMatrix::from_column_slice(nx, 1, &vecf(&c["dF_full_df"]));
        for (what, e) in [
            ("M_full", rel(&m, &mat(&c["M_full"]))),
            ("F_full", rel(&f, &f_ref)),
            ("dF/dx", rel(&fx, &mat(&c["dF_full_dx"]))),
            ("dF/df", rel(&fr, &fr_ref)),
        ] {
            worst = worst.max(e);
            assert!(e <= 1e-12, "n = {n}: {what} relative error {e:.3e}");
        }
    }
    println!("hand model vs SymPy: worst relative difference {worst:.2e}");
}

/// (2) A, B at the upright equilibrium equal SymPy's `linearize` for n = 1..6 (relative 1e-10).
#[test]
fn upright_equilibrium_matches_sympy_linearize() {
    let d = read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/data/lqr_reference.json"
    ));
    for c in d["cases"].as_array().unwrap() {
        let n = c["n"].as_u64().unwrap() as usize;
        let sys = CartPendulum { n };
        let p = params_from(n, &c["params"]);
        assert_eq!(p, seed_params(n));
        let x0 = vecf(&c["x_eq"]);
        let lin = linearize(&sys, &x0, &[0.0], 0.0, &p).unwrap();
        let (ea, eb) = (rel(&lin.a, &mat(&c["A"])), rel(&lin.b, &mat(&c["B"])));
        println!(
            "n = {n}: A relative difference {ea:.2e}, B {eb:.2e}, |ẋ0| = {:.1e}",
            lin.xdot0.amax()
        );
        assert!(
            ea <= 1e-10 && eb <= 1e-10,
            "n = {n}: A {ea:.3e}, B {eb:.3e}"
        );
    }
}

/// Central differences of `rhs` in x and r.
fn fd_jacobians(
    sys: &CartPendulum,
    x: &[f64],
    r: &[f64],
    p: &[f64],
) -> (DMatrix<f64>, DMatrix<f64>) {
    let nx = x.len();
    let h = 1e-5;
    let mut a = DMatrix::zeros(nx, nx);
    let (mut fp, mut fm) = (vec![0.0; nx], vec![0.0; nx]);
    for j in 0..nx {
        let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
        xp[j] += h;
        xm[j] -= h;
        sys.rhs(0.0, &xp, r, p, &mut fp);
        sys.rhs(0.0, &xm, r, p, &mut fm);
        for i in 0..nx {
            a[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    sys.rhs(0.0, x, &[r[0] + h], p, &mut fp);
    sys.rhs(0.0, x, &[r[0] - h], p, &mut fm);
    let b = DMatrix::from_fn(nx, 1, |i, _| (fp[i] - fm[i]) / (2.0 * h));
    (a, b)
}

/// (3) Away from equilibrium: agreement with finite differences of ẋ, and the ∂(Mv)/∂x term
/// is what makes it agree.
#[test]
fn off_equilibrium_matches_finite_differences() {
    let d = read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/data/reference_public.json"
    ));
    for c in d["cases"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["index"] == 0)
    {
        let n = c["n"].as_u64().unwrap() as usize;
        let sys = CartPendulum { n };
        let p = params_from(n, &c["params"]);
        let mut x = vecf(&c["q"]);
        x.extend(vecf(&c["u"]));
        let r = [c["f"].as_f64().unwrap()];
        let lin = linearize(&sys, &x, &r, 0.0, &p).unwrap();
        let (a_fd, b_fd) = fd_jacobians(&sys, &x, &r, &p);
        let (ea, eb) = (rel(&lin.a, &a_fd), rel(&lin.b, &b_fd));
        // the same without the ∂(M v)/∂x term
        let nx = x.len();
        let m = eval_matrix(nx, nx, |o| sys.mass_matrix_full(&x, &p, o));
        let fx = eval_matrix(nx, nx, |o| sys.forcing_full_jacobian_x(&x, &r, 0.0, &p, o));
        let fr = eval_matrix(nx, 1, |o| sys.forcing_full_jacobian_r(&x, &r, 0.0, &p, o));
        let (a_wrong, _) = linearize_from_parts(&m, &fx, None, &fr).unwrap();
        let e_wrong = rel(&a_wrong, &a_fd);
        println!(
            "n = {n}: A vs FD {ea:.2e}, B vs FD {eb:.2e}; without the d(Mv)/dx term {e_wrong:.2e}"
        );
        assert!(ea <= 1e-6 && eb <= 1e-6, "n = {n}: A {ea:.3e}, B {eb:.3e}");
        assert!(
            e_wrong > 1e-3,
            "n = {n}: the d(Mv)/dx term should matter off equilibrium"
        );
        // xdot0 really is M⁻¹F
        let mut xd = vec![0.0; nx];
        sys.rhs(0.0, &x, &r, &p, &mut xd);
        assert!(
            lin.xdot0
                .iter()
                .zip(&xd)
                .all(|(a, b)| (a - b).abs() <= 1e-12 * b.abs().max(1.0))
        );
    }
}

/// (4) Size errors and a singular mass matrix are errors.
#[test]
fn errors_are_reported() {
    let sys = CartPendulum { n: 2 };
    let p = seed_params(2);
    assert!(matches!(
        linearize(&sys, &[0.0; 5], &[0.0], 0.0, &p),
        Err(LinearizeError::Dimensions { what: "x0", .. })
    ));
    assert!(matches!(
        linearize(&sys, &[0.0; 6], &[0.0, 1.0], 0.0, &p),
        Err(LinearizeError::Dimensions { what: "r0", .. })
    ));
    let m = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 4.0]);
    let fx = DMatrix::identity(2, 2);
    let fr = DMatrix::zeros(2, 1);
    assert!(matches!(
        linearize_from_parts(&m, &fx, None, &fr),
        Err(LinearizeError::SingularMassMatrix { .. })
    ));
    let mut bad = DMatrix::identity(2, 2);
    bad[(0, 1)] = f64::NAN;
    assert!(matches!(
        linearize_from_parts(&bad, &fx, None, &fr),
        Err(LinearizeError::NonFinite { .. })
    ));
}
