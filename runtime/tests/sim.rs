//! Simulation tests on a hand-written one-link cart pendulum (the seed's n = 1 system, with
//! `M_full`, `F_full` and their Jacobians written out by hand): energy conservation in open
//! loop, convergence under stabilizing linear feedback, divergence and failure reports.

use std::f64::consts::FRAC_PI_2;

use nalgebra::{Matrix4, Vector4};
use pydy_runtime::System;
use pydy_runtime::ode::{Method, OdeRhs};
use pydy_runtime::sim::{
    ClosedLoop, ConstantInput, Fault, LinearFeedback, SimError, Simulation, energy_drift,
};

/// Cart (mass m0, position q0) with a pendulum (bob m1 at distance l0, absolute angle q1 from
/// the x axis; upright is q1 = π/2), gravity −g ŷ, force f on the cart. Lagrange's equations:
///
/// ```text
/// M = [[m0+m1, −m1 l s], [−m1 l s, m1 l²]]            (s = sin q1, c = cos q1)
/// M u̇ = [f + m1 l c u1², −m1 g l c]
/// T + V = ½(m0+m1)u0² − m1 l s u0 u1 + ½ m1 l² u1² + m1 g l s
/// ```
///
/// Parameters `[g, m0, l0, m1]`, state `[q0, q1, u0, u1]`, `M_full = diag(I₂, M)`.
struct CartPendulum1;

impl System for CartPendulum1 {
    fn nq(&self) -> usize {
        2
    }
    fn nu(&self) -> usize {
        2
    }
    fn nr(&self) -> usize {
        1
    }
    fn np(&self) -> usize {
        4
    }
    fn name(&self) -> &str {
        "cart_pendulum_1_by_hand"
    }
    fn parameter_names(&self) -> Vec<String> {
        ["g", "m0", "l0", "m1"].map(String::from).to_vec()
    }
    fn coordinate_names(&self) -> Vec<String> {
        ["q0", "q1"].map(String::from).to_vec()
    }
    fn speed_names(&self) -> Vec<String> {
        ["u0", "u1"].map(String::from).to_vec()
    }
    fn input_names(&self) -> Vec<String> {
        vec!["f".into()]
    }
    fn default_parameters(&self) -> Vec<f64> {
        vec![9.81, 1.0, 0.5, 0.3]
    }
    fn mass_matrix_full(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        let (m0, l, m1) = (p[1], p[2], p[3]);
        let s = x[1].sin();
        out.fill(0.0);
        out[0] = 1.0;
        out[5] = 1.0;
        out[10] = m0 + m1;
        out[11] = -m1 * l * s;
        out[14] = -m1 * l * s;
        out[15] = m1 * l * l;
    }
    fn forcing_full(&self, x: &[f64], r: &[f64], _t: f64, p: &[f64], out: &mut [f64]) {
        let (g, l, m1) = (p[0], p[2], p[3]);
        let c = x[1].cos();
        out[0] = x[2];
        out[1] = x[3];
        out[2] = r[0] + m1 * l * c * x[3] * x[3];
        out[3] = -m1 * g * l * c;
    }
    fn forcing_full_jacobian_x(&self, x: &[f64], _r: &[f64], _t: f64, p: &[f64], out: &mut [f64]) {
        let (g, l, m1) = (p[0], p[2], p[3]);
        let (s, c) = x[1].sin_cos();
        out.fill(0.0);
        out[2] = 1.0; // ∂F0/∂u0
        out[7] = 1.0; // ∂F1/∂u1
        out[9] = -m1 * l * s * x[3] * x[3]; // ∂F2/∂q1
        out[11] = 2.0 * m1 * l * c * x[3]; // ∂F2/∂u1
        out[13] = m1 * g * l * s; // ∂F3/∂q1
    }
    fn forcing_full_jacobian_r(
        &self,
        _x: &[f64],
        _r: &[f64],
        _t: f64,
        _p: &[f64],
        out: &mut [f64],
    ) {
        out.copy_from_slice(&[0.0, 0.0, 1.0, 0.0]);
    }
    fn mass_matrix_full_times_jacobian_x(&self, x: &[f64], v: &[f64], p: &[f64], out: &mut [f64]) {
        let (l, m1) = (p[2], p[3]);
        let c = x[1].cos();
        out.fill(0.0);
        out[9] = -m1 * l * c * v[3]; // ∂(M v)_2/∂q1
        out[13] = -m1 * l * c * v[2]; // ∂(M v)_3/∂q1
    }
    fn rhs(&self, t: f64, x: &[f64], r: &[f64], p: &[f64], out: &mut [f64]) {
        let mut m = [0.0; 16];
        let mut f = [0.0; 4];
        self.mass_matrix_full(x, p, &mut m);
        self.forcing_full(x, r, t, p, &mut f);
        // Solve the 2×2 speed block by Cramer's rule.
        let (a, b, c, d) = (m[10], m[11], m[14], m[15]);
        let det = a * d - b * c;
        out[0] = f[0];
        out[1] = f[1];
        out[2] = (d * f[2] - b * f[3]) / det;
        out[3] = (a * f[3] - c * f[2]) / det;
    }
    fn total_energy(&self, x: &[f64], p: &[f64]) -> Option<f64> {
        let (g, m0, l, m1) = (p[0], p[1], p[2], p[3]);
        let s = x[1].sin();
        let (u0, u1) = (x[2], x[3]);
        Some(
            0.5 * (m0 + m1) * u0 * u0 - m1 * l * s * u0 * u1
                + 0.5 * m1 * l * l * u1 * u1
                + m1 * g * l * s,
        )
    }
}

const X_UP: [f64; 4] = [0.0, FRAC_PI_2, 0.0, 0.0];

fn fd_jacobian(f: &mut dyn FnMut(&[f64], &mut [f64]), x: &[f64], n_out: usize) -> Vec<f64> {
    let n = x.len();
    let mut j = vec![0.0; n_out * n];
    let (mut fp, mut fm) = (vec![0.0; n_out], vec![0.0; n_out]);
    for k in 0..n {
        let h = 1e-6 * x[k].abs().max(1.0);
        let mut xp = x.to_vec();
        xp[k] += h;
        f(&xp, &mut fp);
        xp[k] -= 2.0 * h;
        f(&xp, &mut fm);
        for i in 0..n_out {
            j[i * n + k] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    j
}

/// `A = M⁻¹ ∂F/∂x`, `B = M⁻¹ ∂F/∂r` at the upright equilibrium (where ẋ = 0, so the
/// `∂(M v)/∂x` term vanishes).
fn linearize_upright(p: &[f64]) -> (Matrix4<f64>, Vector4<f64>) {
    let sys = CartPendulum1;
    let (mut m, mut fx, mut fr) = ([0.0; 16], [0.0; 16], [0.0; 4]);
    sys.mass_matrix_full(&X_UP, p, &mut m);
    sys.forcing_full_jacobian_x(&X_UP, &[0.0], 0.0, p, &mut fx);
    sys.forcing_full_jacobian_r(&X_UP, &[0.0], 0.0, p, &mut fr);
    let minv = Matrix4::from_row_slice(&m).try_inverse().unwrap();
    (
        minv * Matrix4::from_row_slice(&fx),
        minv * Vector4::from_row_slice(&fr),
    )
}

/// Ackermann's formula: the gain `K` (1 × 4) with `eig(A − B K) = poles`.
fn place(a: &Matrix4<f64>, b: &Vector4<f64>, poles: [f64; 4]) -> Vec<f64> {
    let mut ctrb = Matrix4::zeros();
    let mut col = *b;
    for k in 0..4 {
        ctrb.set_column(k, &col);
        col = a * col;
    }
    let mut phi = Matrix4::identity();
    for p in poles {
        phi *= a - Matrix4::identity() * p;
    }
    let e4 = nalgebra::RowVector4::new(0.0, 0.0, 0.0, 1.0);
    let k = e4 * ctrb.try_inverse().unwrap() * phi;
    k.iter().copied().collect()
}

fn stabilizing_gain(p: &[f64]) -> Vec<f64> {
    let (a, b) = linearize_upright(p);
    let k = place(&a, &b, [-2.0, -3.0, -4.0, -5.0]);
    // The gain really places the poles (guards the test fixture).
    let kk = nalgebra::RowVector4::from_row_slice(&k);
    let eig = (a - b * kk).complex_eigenvalues();
    for e in eig.iter() {
        assert!(e.re < -1.9 && e.im.abs() < 1e-6, "{eig}");
    }
    k
}

/// The fixture's hand-written Jacobians agree with central differences of `forcing_full` and
/// `M_full·v` at a generic state (relative 1e-7: central differences with h = 1e-6 have
/// truncation error ≈ h² and rounding ≈ ε/h).
#[test]
fn fixture_jacobians_match_finite_differences() {
    let sys = CartPendulum1;
    let p = sys.default_parameters();
    let x = [0.3, 1.1, -0.7, 2.3];
    let v = [0.5, -1.2, 0.9, 0.4];
    let r = [0.8];
    let mut an = vec![0.0; 16];
    sys.forcing_full_jacobian_x(&x, &r, 0.0, &p, &mut an);
    let fd = fd_jacobian(&mut |x, out| sys.forcing_full(x, &r, 0.0, &p, out), &x, 4);
    for (a, b) in an.iter().zip(&fd) {
        assert!((a - b).abs() < 1e-7 * (1.0 + b.abs()), "{an:?} vs {fd:?}");
    }
    sys.mass_matrix_full_times_jacobian_x(&x, &v, &p, &mut an);
    let fd = fd_jacobian(
        &mut |x, out| {
            let mut m = [0.0; 16];
            sys.mass_matrix_full(x, &p, &mut m);
            for i in 0..4 {
                out[i] = (0..4).map(|j| m[i * 4 + j] * v[j]).sum();
            }
        },
        &x,
        4,
    );
    for (a, b) in an.iter().zip(&fd) {
        assert!((a - b).abs() < 1e-7 * (1.0 + b.abs()), "{an:?} vs {fd:?}");
    }
}

/// The closed-loop Jacobian `M⁻¹(∂F/∂x + ∂F/∂r·∂r/∂x − ∂(Mv)/∂x|v=ẋ)` computed by
/// `ClosedLoop` from the model's Jacobians equals central differences of the closed-loop
/// right-hand side at a state far from equilibrium (where the `∂(Mv)/∂x` term matters).
#[test]
fn closed_loop_jacobian_matches_finite_differences() {
    let sys = CartPendulum1;
    let p = sys.default_parameters();
    let k = stabilizing_gain(&p);
    let x = [0.3, 1.1, -0.7, 2.3];
    let mut cl = ClosedLoop::new(&sys, &p, LinearFeedback::new(k.clone(), X_UP.to_vec()));
    let mut jac = vec![0.0; 16];
    assert!(cl.jacobian(0.0, &x, &mut jac));
    let mut cl2 = ClosedLoop::new(&sys, &p, LinearFeedback::new(k, X_UP.to_vec()));
    let fd = fd_jacobian(&mut |x, out| cl2.rhs(0.0, x, out), &x, 4);
    for (a, b) in jac.iter().zip(&fd) {
        assert!((a - b).abs() < 1e-6 * (1.0 + b.abs()), "{jac:?} vs {fd:?}");
    }
    // A closure controller has no ∂r/∂x: the integrator is told to use finite differences.
    let mut cl3 = ClosedLoop::new(&sys, &p, |_t: f64, _x: &[f64], r: &mut [f64]| r[0] = 0.0);
    assert!(!cl3.jacobian(0.0, &x, &mut jac));
}

/// Open loop, f = 0, the pendulum swinging through large angles with the cart free: total
/// energy is conserved. At rtol = atol = 1e-10 over 10 s the relative drift of T + V at the
/// 1001 output times stays below 1e-8 for Dopri5 (measured 3e-9; it is not symplectic, so
/// the drift is its accumulated global error ≈ tol per unit time) and for RK4 with h = 1e-3
/// (error ≈ (ωh)⁴ per unit time, ω ≈ 5 rad/s). Radau5 controls an order-3 error estimate
/// against the mapped tolerance rtol' = 0.1·rtol^(2/3) ≈ 2e-8 (as Hairer's RADAU5 does) and is
/// slightly dissipative, so at 1e-10 its drift is larger (measured 3.7e-8, bound 1e-7); at
/// rtol = atol = 1e-12 (rtol' ≈ 1e-9) it is below 1e-8 too.
#[test]
fn open_loop_energy_conserved() {
    let sys = CartPendulum1;
    let p = sys.default_parameters();
    let x0 = [0.0, 0.3, 0.2, 1.0];
    let e0 = sys.total_energy(&x0, &p).unwrap();
    for (method, tol, bound) in [
        (Method::Dopri5, 1e-10, 1e-8),
        (Method::Rk4 { h: 1e-3 }, 1e-10, 1e-8),
        (Method::Radau5, 1e-10, 1e-7),
        (Method::Radau5, 1e-12, 1e-8),
    ] {
        let sim = Simulation::linspace(0.0, 10.0, 1001)
            .method(method)
            .tolerances(tol, tol);
        let (traj, stats) = sim.run_open_loop(&sys, &p, &x0, &[0.0]).unwrap();
        assert_eq!(traj.t.len(), 1001);
        let drift = traj
            .x
            .iter()
            .map(|x| (sys.total_energy(x, &p).unwrap() - e0).abs() / e0.abs())
            .fold(0.0, f64::max);
        assert_eq!(energy_drift(&sys, &p, &traj), Some(drift));
        eprintln!("{method:?} at {tol:e}: energy drift {drift:.3e}, {stats:?}");
        assert!(drift < bound, "{method:?}: {drift:e}");
        // The motion is not trivial: the pendulum angle sweeps more than a radian.
        let q1: Vec<f64> = traj.x.iter().map(|x| x[1]).collect();
        let range = q1.iter().cloned().fold(f64::MIN, f64::max)
            - q1.iter().cloned().fold(f64::MAX, f64::min);
        assert!(range > 1.0, "{range}");
    }
}

/// A pole-placement gain (poles −2…−5) balances the pendulum from 0.2 rad off upright with the
/// cart 0.1 m away: at t = 10 s the deviation is below 1e-6 for every method (the slowest mode
/// decays like e⁻²ᵗ ≈ 2e-9 · initial size). Radau5 with the exact closed-loop Jacobian and
/// with finite differences gives the same trajectory (to 1e-7, well inside the tolerance's
/// effect on a decaying solution) and the analytic one needs fewer rhs evaluations.
#[test]
fn linear_feedback_stabilizes() {
    let sys = CartPendulum1;
    let p = sys.default_parameters();
    let k = stabilizing_gain(&p);
    let x0 = [0.1, FRAC_PI_2 + 0.2, 0.0, 0.0];
    let mut finals = vec![];
    for (method, analytic) in [
        (Method::Dopri5, true),
        (Method::Rk4 { h: 1e-3 }, true),
        (Method::Radau5, true),
        (Method::Radau5, false),
    ] {
        let mut sim = Simulation::linspace(0.0, 10.0, 101)
            .method(method)
            .tolerances(1e-9, 1e-9)
            .divergence(10.0, Some(X_UP.to_vec()));
        sim.analytic_jacobian = analytic;
        let (traj, stats) = sim
            .run(&sys, &p, &x0, LinearFeedback::new(k.clone(), X_UP.to_vec()))
            .unwrap();
        let xf = traj.x.last().unwrap();
        let dev = xf
            .iter()
            .zip(&X_UP)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        eprintln!("{method:?} (analytic J {analytic}): final deviation {dev:.3e}, {stats:?}");
        assert!(dev < 1e-6, "{method:?}: {dev:e}");
        finals.push((traj, stats));
    }
    let (ra, rf) = (&finals[2], &finals[3]);
    for (xa, xf) in ra.0.x.iter().zip(&rf.0.x) {
        for (a, b) in xa.iter().zip(xf) {
            assert!((a - b).abs() < 1e-7);
        }
    }
    assert!(ra.1.rhs_evals < rf.1.rhs_evals, "{:?} vs {:?}", ra.1, rf.1);
}

/// A destabilizing feedback (positive feedback on the cart) makes the state grow like e^{5t}:
/// every method stops with `SimError::Diverged` once ‖x − x_eq‖ passes 1e6 — early (t < 5 s),
/// with the time, the deviation, the state norm and the step reported — instead of running on
/// or hanging.
#[test]
fn divergence_is_reported() {
    let sys = CartPendulum1;
    let p = sys.default_parameters();
    let k = vec![-5.0, 0.0, -5.0, 0.0];
    let x0 = [0.01, FRAC_PI_2, 0.0, 0.0];
    for method in [Method::Dopri5, Method::Radau5, Method::Rk4 { h: 1e-3 }] {
        let sim = Simulation::linspace(0.0, 100.0, 1001)
            .method(method)
            .divergence(1e6, Some(X_UP.to_vec()));
        let e = sim
            .run(&sys, &p, &x0, LinearFeedback::new(k.clone(), X_UP.to_vec()))
            .unwrap_err();
        eprintln!("{method:?}: {e}");
        match e {
            SimError::Diverged {
                t,
                deviation,
                state_norm,
                step,
                limit,
            } => {
                assert!(t > 0.0 && t < 5.0, "{t}");
                assert!(deviation > 1e6 && deviation.is_finite());
                assert!(state_norm >= deviation * 0.5);
                assert!(step > 0);
                assert_eq!(limit, 1e6);
            }
            other => panic!("{method:?}: {other}"),
        }
    }
}

/// A controller that returns NaN after t = 1 s is reported as a typed fault (non-finite
/// controller output) at its time and state, not as garbage output.
#[test]
fn nan_controller_is_reported() {
    let sys = CartPendulum1;
    let p = sys.default_parameters();
    let x0 = [0.0, 0.3, 0.0, 0.0];
    for method in [Method::Dopri5, Method::Radau5, Method::Rk4 { h: 1e-2 }] {
        let sim = Simulation::linspace(0.0, 5.0, 11).method(method);
        let ctrl = |t: f64, _x: &[f64], r: &mut [f64]| r[0] = if t > 1.0 { f64::NAN } else { 0.0 };
        let e = sim.run(&sys, &p, &x0, ctrl).unwrap_err();
        eprintln!("{method:?}: {e}");
        // A typed fault naming the controller, with the time and state where its output
        // stopped being finite (just after t = 1).
        match e {
            SimError::Fault {
                t,
                state,
                fault: Fault::NonFiniteInput { r },
            } => {
                assert!((1.0..=1.5).contains(&t), "{t}");
                assert!(r[0].is_nan() && state.len() == 4);
                assert!(state.iter().all(|v| v.is_finite()));
            }
            other => panic!("{method:?}: {other}"),
        }
    }
}

/// The trajectory is named coordinates-then-speeds, has one row per output time, and starts at
/// x0; size errors are reported before integrating.
#[test]
fn trajectory_shape_and_invalid_input() {
    let sys = CartPendulum1;
    let p = sys.default_parameters();
    let x0 = [0.0, 0.3, 0.0, 0.0];
    let (traj, _) = Simulation::linspace(0.0, 1.0, 5)
        .run_open_loop(&sys, &p, &x0, &[0.0])
        .unwrap();
    assert_eq!(traj.names, ["q0", "q1", "u0", "u1"]);
    assert_eq!(traj.nq, 2);
    assert_eq!(traj.t, [0.0, 0.25, 0.5, 0.75, 1.0]);
    assert_eq!(traj.x[0], x0);
    assert!(traj.x.iter().all(|r| r.len() == 4));
    let sim = Simulation::linspace(0.0, 1.0, 5);
    let err = |r: Result<_, SimError>| matches!(r, Err(SimError::InvalidInput(_)));
    assert!(err(sim.run_open_loop(&sys, &p, &x0[..3], &[0.0])));
    assert!(err(sim.run_open_loop(&sys, &p[..3], &x0, &[0.0])));
    assert!(err(sim.run_open_loop(&sys, &p, &x0, &[0.0, 1.0])));
    assert!(err(sim.run(
        &sys,
        &p,
        &x0,
        LinearFeedback::new(vec![1.0; 3], X_UP.to_vec())
    )));
    assert!(err(sim.run(&sys, &p, &x0, ConstantInput(vec![]))));
    assert!(err(Simulation::new(vec![]).run_open_loop(
        &sys,
        &p,
        &x0,
        &[0.0]
    )));
}

/// A stiff closed loop, like the seed's LQR loop (poles near −3000): a gain placing the poles
/// at −2, −3, −4, −3000. Radau5 with the exact closed-loop Jacobian follows the slow dynamics
/// with a step size set by accuracy, Dopri5 is stability-limited (h ≲ 3.3/3000), so Radau5
/// needs far fewer steps (measured: see the printed stats) and both converge to upright. The
/// divergence reference comes from the `LinearFeedback` controller (no `x_ref` given).
#[test]
fn stiff_closed_loop_radau5_vs_dopri5() {
    let sys = CartPendulum1;
    let p = sys.default_parameters();
    let (a, b) = linearize_upright(&p);
    let k = place(&a, &b, [-2.0, -3.0, -4.0, -3000.0]);
    let x0 = [0.1, FRAC_PI_2 + 0.2, 0.0, 0.0];
    let mut stats = vec![];
    for method in [Method::Dopri5, Method::Radau5] {
        let sim = Simulation::linspace(0.0, 10.0, 1001)
            .method(method)
            .tolerances(1e-8, 1e-8)
            .divergence(10.0, None);
        let (traj, st) = sim
            .run(&sys, &p, &x0, LinearFeedback::new(k.clone(), X_UP.to_vec()))
            .unwrap();
        let xf = traj.x.last().unwrap();
        let dev = xf
            .iter()
            .zip(&X_UP)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        eprintln!("stiff loop {method:?}: final deviation {dev:.3e}, {st:?}");
        assert!(dev < 1e-6, "{method:?}: {dev:e}");
        stats.push(st);
    }
    assert!(stats[0].steps > 5000, "{:?}", stats[0]);
    assert!(stats[1].steps * 10 < stats[0].steps, "{:?}", stats[1]);
}
