//! LQR, Riccati solution, closed-loop poles and controllability of the n-link cart pendulum
//! (n = 1..6, seed parameters) against python-control 0.10.2 / SciPy 1.17.1
//! (`tests/data/lqr_reference.json`, made by `tools/lqr_reference.py`).
//!
//! Tolerances: relative 1e-8 for n = 1..4 and 1e-6 for n = 5, 6 (the acceptance criteria of
//! issue 4). The Riccati equation gets badly conditioned as n grows (‖X‖ ≈ 2e6 at n = 5 and
//! 5e7 at n = 6, and SciPy's own absolute residual reaches 2e-2), so the reference itself is
//! only that accurate at n = 5, 6; our relative residual is printed next to SciPy's (same
//! formula, computed here from the reference's X) to show which side the difference is on.

use nalgebra::{Complex, DMatrix};
use pydy_runtime::ctrb::controllability;
use pydy_runtime::lqr::lqr;
use serde_json::Value;

mod common;
use common::{mat, vec_f};

fn load() -> Value {
    common::read_json(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/data/lqr_reference.json"
    ))
}

fn eigs(v: &Value) -> Vec<Complex<f64>> {
    let re = vec_f(&v["re"]);
    let im = vec_f(&v["im"]);
    re.iter()
        .zip(&im)
        .map(|(&r, &i)| Complex::new(r, i))
        .collect()
}

/// Normwise relative difference `max|a − b| / max|b|`.
fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).amax() / b.amax()
}

/// Largest distance of a reference eigenvalue to its nearest computed one (greedy matching),
/// relative to `max(1, |λ_ref|)`.
fn eig_rel(ours: &[Complex<f64>], reference: &[Complex<f64>]) -> f64 {
    assert_eq!(ours.len(), reference.len());
    let mut used = vec![false; ours.len()];
    let mut worst = 0.0f64;
    for r in reference {
        let (j, d) = ours
            .iter()
            .enumerate()
            .filter(|(j, _)| !used[*j])
            .map(|(j, o)| (j, (o - r).norm()))
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap();
        used[j] = true;
        worst = worst.max(d / r.norm().max(1.0));
    }
    worst
}

/// Backward error of the reference eigenvalues as eigenvalues of our closed loop:
/// `max_λ σ_min(A_cl − λ I) / ‖A_cl‖₂`, the smallest relative perturbation of our `A − BK`
/// that has `λ` as an exact eigenvalue. Unlike the forward difference, it is not amplified by
/// the eigenvalue condition numbers, which reach 6e5 at n = 3 and 2e10 at n = 6 for these
/// closed loops (clustered, nearly defective pole pairs): the forward error of *any* float64
/// eigensolver, NumPy's included, is then about cond · ε · ‖A_cl‖, far above 1e-8.
fn eig_backward(acl: &DMatrix<f64>, reference: &[Complex<f64>]) -> f64 {
    let norm = acl.clone().svd(false, false).singular_values[0];
    let n = acl.nrows();
    reference
        .iter()
        .map(|lam| {
            let mut h: DMatrix<Complex<f64>> = acl.map(|v| Complex::new(v, 0.0));
            for i in 0..n {
                h[(i, i)] -= lam;
            }
            let sv = h.svd(false, false).singular_values;
            sv.iter().copied().fold(f64::INFINITY, f64::min) / norm
        })
        .fold(0.0, f64::max)
}

/// Relative Riccati residual of a given X (Frobenius norms, R = 1).
fn residual(a: &DMatrix<f64>, b: &DMatrix<f64>, q: &DMatrix<f64>, x: &DMatrix<f64>) -> f64 {
    let g = b * b.transpose();
    let atx = a.transpose() * x;
    let xa = x * a;
    let xgx = x * &g * x;
    let res = &atx + &xa - &xgx + q;
    res.norm() / (atx.norm() + xa.norm() + xgx.norm() + q.norm())
}

/// K and X for Q = ones and Q = I, R = 1, n = 1..6, within the tolerances (1e-8 for
/// n ≤ 4, 1e-6 for n = 5, 6) of python-control / SciPy; the reference closed-loop
/// eigenvalues are eigenvalues of our `A − BK` to a relative backward error within the same
/// tolerances (see `eig_backward` for why the forward difference, printed, is not the right
/// test); our relative Riccati residual is ≤ 1e-12 (the target). SciPy's residual on
/// the same formula is printed for comparison: both are far below the a-priori rounding bound
/// `n ε ‖|Aᵀ||X| + |X||A| + |X||G||X| + |Q|‖ / (…)` ≈ 1e-11 of the residual computation itself,
/// so differences between the two at the 1e-13 level are rounding noise.
#[test]
fn lqr_matches_python_control_and_scipy() {
    let d = load();
    println!(
        "  n |  resid ours (ones)  resid SciPy (ones) |  resid ours (I)  resid SciPy (I) | relK1     relX1     relKI     relXI     eig1 fwd  eigI fwd  eig1 bwd  eigI bwd"
    );
    for case in d["cases"].as_array().unwrap() {
        let n = case["n"].as_u64().unwrap() as usize;
        let a = mat(&case["A"]);
        let b = mat(&case["B"]);
        let nx = a.nrows();
        let tol = if n <= 4 { 1e-8 } else { 1e-6 };
        let r = DMatrix::from_element(1, 1, 1.0);
        let q1 = DMatrix::from_element(nx, nx, 1.0);
        let qi = DMatrix::identity(nx, nx);

        let l1 = lqr(&a, &b, &q1, &r).unwrap();
        let li = lqr(&a, &b, &qi, &r).unwrap();
        let k1_ref = DMatrix::from_row_slice(1, nx, &vec_f(&case["K_ones"]));
        let ki_ref = DMatrix::from_row_slice(1, nx, &vec_f(&case["K_identity"]));
        let x1_ref = mat(&case["S_ones"]);
        let xi_ref = mat(&case["P_identity"]);
        let e1 = eig_rel(&l1.closed_loop_eigs, &eigs(&case["eig_cl_ones"]));
        let ei = eig_rel(&li.closed_loop_eigs, &eigs(&case["eig_cl_identity"]));
        let b1 = eig_backward(&(&a - &b * &l1.k), &eigs(&case["eig_cl_ones"]));
        let bi = eig_backward(&(&a - &b * &li.k), &eigs(&case["eig_cl_identity"]));
        let (rk1, rx1, rki, rxi) = (
            rel(&l1.k, &k1_ref),
            rel(&l1.x, &x1_ref),
            rel(&li.k, &ki_ref),
            rel(&li.x, &xi_ref),
        );
        let s1 = residual(&a, &b, &q1, &x1_ref);
        let si = residual(&a, &b, &qi, &xi_ref);
        println!(
            "{n:3} | {:18.3e} {:18.3e} | {:15.3e} {:15.3e} | {rk1:.2e}  {rx1:.2e}  {rki:.2e}  {rxi:.2e}  {e1:.2e}  {ei:.2e}  {b1:.2e}  {bi:.2e}   (sign its {}/{}, newton {}/{})",
            l1.residual,
            s1,
            li.residual,
            si,
            l1.sign_iterations,
            li.sign_iterations,
            l1.newton_steps,
            li.newton_steps
        );
        // forward eigenvalue differences are meaningful only where the closed-loop eigenvalues
        // are well conditioned (n ≤ 2: condition numbers ≤ 1.2e4)
        if n <= 2 {
            assert!(
                e1 <= tol && ei <= tol,
                "n = {n}: forward eigenvalue difference"
            );
        }
        for (what, v) in [
            ("K ones", rk1),
            ("X ones", rx1),
            ("K I", rki),
            ("X I", rxi),
            ("eig ones (backward)", b1),
            ("eig I (backward)", bi),
        ] {
            assert!(
                v <= tol,
                "n = {n}: {what} relative difference {v:.3e} > {tol:.0e}"
            );
        }
        assert!(
            l1.residual <= 1e-12 && li.residual <= 1e-12,
            "n = {n}: residual above 1e-12"
        );
    }
}

/// Controllability: every n = 1..6 is controllable by the staircase rank (rank = 2(n+1)),
/// PBH margins match the reference's NumPy values (relative 1e-8: they are well-conditioned
/// singular values of [A − λI, B]), the large Kalman-matrix singular values match NumPy's,
/// and the naive NumPy-style rank reproduces the reference's misleading `ctrb_rank`
/// (10 of 12 at n = 5, 8 of 14 at n = 6) where the value is not within rounding of the
/// threshold.
#[test]
fn controllability_matches_reference() {
    let d = load();
    for case in d["cases"].as_array().unwrap() {
        let n = case["n"].as_u64().unwrap();
        let a = mat(&case["A"]);
        let b = mat(&case["B"]);
        let c = controllability(&a, &b).unwrap();
        let pbh = case["pbh_min_singular_value"].as_f64().unwrap();
        let pbh_rel = case["pbh_min_singular_value_rel"].as_f64().unwrap();
        let sv_ref = vec_f(&case["ctrb_singular_values"]);
        let rank_ref = case["ctrb_rank"].as_u64().unwrap() as usize;
        println!(
            "n = {n}: staircase rank {}/{} (blocks {:?}, margin {:.3e}), PBH min σ {:.6e} (ref {:.6e}), rel {:.6e} (ref {:.6e}) at λ = {:.4}, naive Kalman rank {} (ref {rank_ref}), σ_min/σ_max of Kalman matrix {:.2e}",
            c.rank,
            c.n,
            c.staircase_blocks,
            c.staircase_margin,
            c.pbh_min_singular_value,
            pbh,
            c.pbh_min_singular_value_rel,
            pbh_rel,
            c.pbh_worst_eigenvalue,
            c.ctrb_rank_naive,
            c.ctrb_singular_values.last().unwrap() / c.ctrb_singular_values[0]
        );
        assert!(c.controllable && c.rank == c.n);
        assert!((c.pbh_min_singular_value - pbh).abs() <= 1e-8 * pbh);
        assert!((c.pbh_min_singular_value_rel - pbh_rel).abs() <= 1e-8 * pbh_rel);
        let smax = sv_ref[0];
        for (k, (&s, &sr)) in c.ctrb_singular_values.iter().zip(&sv_ref).enumerate() {
            if sr > 1e-6 * smax {
                assert!((s - sr).abs() <= 1e-8 * sr, "n = {n}: σ_{k} {s} vs {sr}");
            }
        }
        assert_eq!(c.ctrb_rank_naive, rank_ref, "n = {n}: naive rank");
    }
}

/// The issue asks for the relative Riccati residual for n = 1..10: A, B for n = 7..10 come
/// from `linearize` of the hand-written model (validated against SymPy in `linearize.rs`) at
/// the seed's upright equilibrium and parameters; LQR with Q = ones, R = 1. Target ≤ 1e-12.
/// With `PYDY_DUMP_AB=FILE` the A, B matrices are written as JSON (to run SciPy on them).
#[test]
fn riccati_residual_n1_to_10() {
    use pydy_runtime::linearize::linearize;
    // the 1e-12 target is asserted for every n here (n = 9, 10 take the double-double route)
    const LIMIT: usize = 10;
    let mut dump = Vec::new();
    let mut worst = 0.0f64;
    for n in 1..=10usize {
        let sys = common::CartPendulum { n };
        let p = common::seed_params(n);
        let mut x0 = vec![0.0; 2 * (n + 1)];
        for q in x0.iter_mut().take(n + 1).skip(1) {
            *q = std::f64::consts::FRAC_PI_2;
        }
        let lin = linearize(&sys, &x0, &[0.0], 0.0, &p).unwrap();
        let nx = lin.a.nrows();
        let t = std::time::Instant::now();
        let l = match lqr(
            &lin.a,
            &lin.b,
            &DMatrix::from_element(nx, nx, 1.0),
            &DMatrix::from_element(1, 1, 1.0),
        ) {
            Ok(l) => l,
            Err(e) => {
                println!("n = {n:2}: error {e}");
                if n <= LIMIT {
                    worst = f64::INFINITY;
                }
                continue;
            }
        };
        let us = t.elapsed().as_secs_f64() * 1e6;
        println!(
            "n = {n:2}: relative residual {:.2e}, max|X| {:.2e}, max|K| {:.2e}, sign its {}, newton {}, {:?}, max Re λ_cl {:.3e}, {us:.0} µs",
            l.residual,
            l.x.amax(),
            l.k.amax(),
            l.sign_iterations,
            l.newton_steps,
            l.method,
            l.closed_loop_eigs
                .iter()
                .map(|e| e.re)
                .fold(f64::MIN, f64::max)
        );
        if n <= LIMIT {
            worst = worst.max(l.residual);
        }
        let rows = |m: &DMatrix<f64>| -> Vec<Vec<f64>> {
            (0..m.nrows())
                .map(|i| m.row(i).iter().copied().collect())
                .collect()
        };
        dump.push(
            serde_json::json!({"n": n, "A": rows(&lin.a), "B": rows(&lin.b), "X": rows(&l.x)}),
        );
    }
    if let Ok(path) = std::env::var("PYDY_DUMP_AB") {
        std::fs::write(path, serde_json::to_string(&dump).unwrap()).unwrap();
    }
    assert!(
        worst <= 1e-12,
        "worst relative residual (n ≤ {LIMIT}) {worst:.3e} > 1e-12"
    );
}
