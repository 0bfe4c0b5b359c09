//! The seed's control workflow through the *generated* code (the bundled models), against
//! SymPy's `linearize` and python-control's `lqr` (tests/data/lqr_reference.json) and the
//! reference's tight-tolerance closed-loop runs.

use nalgebra::DMatrix;
use pydy::runtime::ode::Method;
use pydy::runtime::scenario::ScenarioError;
use pydy::runtime::scenario::{StateWeight, closed_loop, design_lqr, open_loop};
use pydy::runtime::sim::{SimError, Simulation};
use serde_json::Value;

mod common;

fn reference() -> Vec<Value> {
    common::lqr_reference_cases()
}

fn mat(v: &Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|r| match r {
            Value::Array(xs) => xs.iter().map(|x| x.as_f64().unwrap()).collect(),
            x => vec![x.as_f64().unwrap()],
        })
        .collect();
    DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

fn vecf(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// max |a − b| / max |b|.
fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    assert_eq!(a.shape(), b.shape());
    (a - b).amax() / b.amax().max(1e-300)
}

fn params(case: &Value, n: usize) -> Vec<f64> {
    let p = &case["params"];
    let mut out = vec![p["g"].as_f64().unwrap(), p["m0"].as_f64().unwrap()];
    for i in 0..n {
        out.push(p[format!("l{i}")].as_f64().unwrap());
        out.push(p[format!("m{}", i + 1)].as_f64().unwrap());
    }
    out
}

/// A, B, K, X and controllability for n = 1..6, from the generated code.
///
/// Tolerances (the issue's): A and B are exact rational functions of the parameters
/// evaluated once, so 1e-10 relative leaves ample room. K and X come from a Riccati equation
/// whose conditioning grows with n (|X| ~ 2e7 at n = 6, SciPy's own residual 2e-2):
/// 1e-8 relative for n ≤ 4, 1e-6 for n = 5, 6. Closed-loop eigenvalues are so ill-conditioned
/// (condition numbers 6e5 … 2e10 for n = 3 … 6) that a 1e-11 difference in K moves them far
/// beyond 1e-8, so for them we check the backward error: each reference eigenvalue λ makes
/// A − BK − λI singular to 1e-9 relative (σ_min / ‖A − BK‖).
#[test]
fn linearization_and_lqr_match_sympy_and_python_control() {
    for case in reference().iter().filter(|c| c["n"].as_u64().unwrap() <= 6) {
        let n = case["n"].as_u64().unwrap() as usize;
        let sys = pydy::bundled_named(&pydy::codegen::systems::cart_pendulum::name(n)).unwrap();
        let p = params(case, n);
        let x_eq = common::seed_upright(n);
        assert_eq!(x_eq, vecf(&case["x_eq"]));
        let r = DMatrix::from_element(1, 1, 1.0);
        let d = design_lqr(sys.as_ref(), &p, &x_eq, &[0.0], &StateWeight::Ones, &r).unwrap();
        let (ea, eb) = (
            rel(&d.linear.a, &mat(&case["A"])),
            rel(&d.linear.b, &mat(&case["B"])),
        );
        assert!(ea < 1e-10 && eb < 1e-10, "n = {n}: A {ea:e}, B {eb:e}");
        let tol = if n <= 4 { 1e-8 } else { 1e-6 };
        let k_ref = mat(&case["K_ones"]).transpose();
        let k_ref = DMatrix::from_row_slice(1, k_ref.len(), k_ref.as_slice());
        let ek = rel(&d.lqr.k, &k_ref);
        let ex = rel(&d.lqr.x, &mat(&case["S_ones"]));
        assert!(ek < tol && ex < tol, "n = {n}: K {ek:e}, X {ex:e}");
        assert!(
            d.lqr.residual < 1e-12,
            "n = {n}: residual {:e}",
            d.lqr.residual
        );
        assert!(d.controllability.controllable, "n = {n}");
        // The sound (staircase) rank is full for every n; NumPy's matrix_rank of the raw
        // Kalman matrix, which the reference records as `ctrb_rank`, wrongly drops to 10 of
        // 12 at n = 5 (as PyDy's notebook reports); our naive rank reproduces that number.
        assert_eq!(d.controllability.rank, 2 * n + 2, "n = {n}");
        assert_eq!(
            d.controllability.ctrb_rank_naive,
            case["ctrb_rank"].as_u64().unwrap() as usize
        );
        // Closed-loop poles: backward error of the reference's eigenvalues.
        let acl = &d.linear.a - &d.linear.b * &d.lqr.k;
        let norm = acl.norm();
        let eig = &case["eig_cl_ones"];
        for (re, im) in vecf(&eig["re"]).into_iter().zip(vecf(&eig["im"])) {
            let lam = nalgebra::Complex::new(re, im);
            let m = acl.map(|x| nalgebra::Complex::new(x, 0.0))
                - DMatrix::<nalgebra::Complex<f64>>::identity(2 * n + 2, 2 * n + 2) * lam;
            let smin = m.singular_values().min();
            assert!(
                smin / norm < 1e-9,
                "n = {n}: λ = {lam}: σ_min/‖A_cl‖ = {:e}",
                smin / norm
            );
        }
        // Q = identity against SciPy's solve_continuous_are.
        let d2 = design_lqr(sys.as_ref(), &p, &x_eq, &[0.0], &StateWeight::Identity, &r).unwrap();
        let k2 = mat(&case["K_identity"]).transpose();
        let k2 = DMatrix::from_row_slice(1, k2.len(), k2.as_slice());
        let (ek2, ex2) = (
            rel(&d2.lqr.k, &k2),
            rel(&d2.lqr.x, &mat(&case["P_identity"])),
        );
        assert!(ek2 < tol && ex2 < tol, "n = {n}: K_I {ek2:e}, X_I {ex2:e}");
    }
}

/// The seed's closed loop (q_i = π/2, u = 1, Q = ones, R = 1, 10 s) balances n = 1..5 and
/// ends within 1e-6 of SciPy's odeint at rtol = atol = 1e-12 (the reference shows its
/// 1e-10 and 1e-12 runs agree to ~5e-10, so the reference itself is good to far below 1e-6;
/// we run Radau IIA at rtol 1e-10, whose global error here is ~1e-9).
#[test]
fn seed_closed_loop_balances_n_1_to_5_and_matches_odeint() {
    for case in reference().iter().filter(|c| c["n"].as_u64().unwrap() <= 5) {
        let n = case["n"].as_u64().unwrap() as usize;
        let sys = pydy::bundled_named(&pydy::codegen::systems::cart_pendulum::name(n)).unwrap();
        let p = params(case, n);
        let x_eq = common::seed_upright(n);
        let r = DMatrix::from_element(1, 1, 1.0);
        let d = design_lqr(sys.as_ref(), &p, &x_eq, &[0.0], &StateWeight::Ones, &r).unwrap();
        let sim = Simulation::linspace(0.0, 10.0, 1000)
            .method(Method::Radau5)
            .tolerances(1e-10, 1e-12);
        let (traj, _) =
            closed_loop(sys.as_ref(), &p, &d, &common::seed_start(n, true), &sim).unwrap();
        assert_eq!(traj.t.len(), 1000);
        let last = traj.x.last().unwrap();
        let want = vecf(&case["simulations"]["closed_loop_tol1e-12"]["final_state"]);
        let err = last
            .iter()
            .zip(&want)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        assert!(err < 1e-6, "n = {n}: |x(10) − x_ref(10)| = {err:e}");
        // Balanced: within 1e-2 of upright at t = 10 (the slow pole near −1 leaves a few 1e-3).
        let dev = last
            .iter()
            .zip(&x_eq)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        assert!(dev < 1e-2, "n = {n}: deviation from upright {dev:e}");
    }
}

/// For n = 6 the seed's closed loop leaves the region of attraction (SciPy: "excess work
/// done"; RK4: |x − x_eq| > 1e3 within milliseconds). The simulator must stop with a
/// divergence report, not hang or return garbage.
#[test]
fn seed_closed_loop_at_n_6_is_reported_as_divergence() {
    let n = 6;
    let sys = pydy::bundled_named(&pydy::codegen::systems::cart_pendulum::name(n)).unwrap();
    let p = pydy::codegen::systems::seed_parameters(n);
    let x_eq = common::seed_upright(n);
    let r = DMatrix::from_element(1, 1, 1.0);
    let d = design_lqr(sys.as_ref(), &p, &x_eq, &[0.0], &StateWeight::Ones, &r).unwrap();
    for method in [Method::Radau5, Method::Dopri5] {
        let sim = Simulation::linspace(0.0, 10.0, 1000)
            .method(method)
            .tolerances(1e-8, 1e-10)
            .max_steps(200_000);
        let start = std::time::Instant::now();
        let res = closed_loop(sys.as_ref(), &p, &d, &common::seed_start(n, true), &sim);
        match res {
            Err(ScenarioError::Simulation(SimError::Diverged { t, deviation, .. })) => {
                assert!(
                    t < 1.0 && deviation > 1e3,
                    "{method:?}: t = {t}, deviation {deviation:e}"
                );
            }
            Err(ScenarioError::Simulation(SimError::Integration { .. })) => {}
            other => panic!("{method:?}: expected a divergence report, got {other:?}"),
        }
        assert!(
            start.elapsed().as_secs() < 60,
            "{method:?} took too long to give up"
        );
    }
}

/// Open loop at rtol = atol = 1e-10 from the seed's start (q_i = π/2, u = 1e-3): the energy
/// drift over 10 s is below 1e-8 of the initial energy for n = 1..5 (the bound; the
/// motion is chaotic for n ≥ 2, so energy is the check, not the final state).
#[test]
fn seed_open_loop_conserves_energy() {
    for n in 1..=5 {
        let sys = pydy::bundled_named(&pydy::codegen::systems::cart_pendulum::name(n)).unwrap();
        let p = pydy::codegen::systems::seed_parameters(n);
        let sim = Simulation::linspace(0.0, 10.0, 1000)
            .method(Method::Dopri5)
            .tolerances(1e-10, 1e-10);
        let ol = open_loop(sys.as_ref(), &p, &common::seed_start(n, false), &sim).unwrap();
        let drift = ol.energy_drift.unwrap();
        assert!(drift < 1e-8, "n = {n}: energy drift {drift:e}");
    }
}
