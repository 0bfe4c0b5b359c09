//! An independent cross-check against the `differential-equations` crate.

use super::problems::*;
use differential_equations::prelude::*;
use pydy_runtime::ode::{OdeRhs, Options, dopri5, radau5};

struct DeBruss;
impl ODE<f64, [f64; 2]> for DeBruss {
    fn diff(&self, t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
        Brusselator.rhs(t, y, dy);
    }
}
struct DeAren;
impl ODE<f64, [f64; 4]> for DeAren {
    fn diff(&self, t: f64, y: &[f64; 4], dy: &mut [f64; 4]) {
        Arenstorf.rhs(t, y, dy);
    }
}
struct DeVdp;
impl ODE<f64, [f64; 2]> for DeVdp {
    fn diff(&self, _t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
        dy[0] = y[1];
        dy[1] = 1000.0 * (1.0 - y[0] * y[0]) * y[1] - y[0];
    }
    fn jacobian(&self, _t: f64, y: &[f64; 2], j: &mut Matrix<f64>) {
        j[(0, 0)] = 0.0;
        j[(0, 1)] = 1.0;
        j[(1, 0)] = -2000.0 * y[0] * y[1] - 1.0;
        j[(1, 1)] = 1000.0 * (1.0 - y[0] * y[0]);
    }
}

/// Our Dopri5 and differential-equations' DOP853 agree on the Brusselator trajectory at 20
/// output times to 1e-9 (both at 1e-11; each is within ≈ 1e-11 of the reference at t = 20).
/// The other crate is run to each output time separately and read at its final step: its
/// `t_eval` interpolation for DOP853 was measured 6e-8 off at t = 1, while ours agrees with a
/// 1e-13 run to 2e-11 there. Our Dopri5's step count is within a factor 1.5 of the other
/// crate's DOPRI5 at 1e-8 (same method and controller family, independent code).
#[test]
fn brusselator_vs_differential_equations() {
    let t_eval = linspace(0.0, 20.0, 21);
    let ours = dopri5::solve(
        &mut Brusselator,
        0.0,
        &[1.5, 3.0],
        &t_eval,
        &Options::with_tol(1e-11, 1e-11),
    )
    .unwrap();
    for (k, &tk) in t_eval.iter().enumerate().skip(1) {
        let theirs = IVP::ode(&DeBruss, 0.0, tk, [1.5, 3.0])
            .method(ExplicitRungeKutta::dop853().rtol(1e-11).atol(1e-11))
            .solve()
            .unwrap();
        let (t_last, y_last) = theirs.last().unwrap();
        assert!((t_last - tk).abs() < 1e-12);
        let d = max_abs_diff(ours.state(k), y_last);
        assert!(d < 1e-9, "t = {}: {d:e}", ours.t[k]);
    }
    assert!(max_abs_diff(ours.last(), &BRUSS_REF_20) < 1e-10);
    let theirs5 = IVP::ode(&DeBruss, 0.0, 20.0, [1.5, 3.0])
        .t_eval([20.0])
        .method(ExplicitRungeKutta::dopri5().rtol(1e-8).atol(1e-8))
        .solve()
        .unwrap();
    let ours5 = dopri5::solve(
        &mut Brusselator,
        0.0,
        &[1.5, 3.0],
        &[20.0],
        &Options::with_tol(1e-8, 1e-8),
    )
    .unwrap();
    let (a, b) = (ours5.stats.steps as f64, theirs5.steps.accepted as f64);
    eprintln!(
        "bruss 1e-8: ours {:?}, theirs accepted {} rejected {} fevals {}",
        ours5.stats, theirs5.steps.accepted, theirs5.steps.rejected, theirs5.evals.function
    );
    assert!(a / b < 1.5 && b / a < 1.5, "{a} vs {b}");
}

/// Arenstorf over one period: our Dopri5 at 1e-12 and the other crate's DOP853 at 1e-13
/// agree at 50 output times to 1e-6 (the orbit's error amplification dominates).
#[test]
fn arenstorf_vs_differential_equations() {
    let t_eval = linspace(0.0, AREN_T, 50);
    let theirs = IVP::ode(&DeAren, 0.0, AREN_T, AREN_Y0)
        .t_eval(&t_eval)
        .method(ExplicitRungeKutta::dop853().rtol(1e-13).atol(1e-13))
        .solve()
        .unwrap();
    let ours = dopri5::solve(
        &mut Arenstorf,
        0.0,
        &AREN_Y0,
        &t_eval,
        &Options::with_tol(1e-12, 1e-12),
    )
    .unwrap();
    for k in 0..ours.len() {
        let d = max_abs_diff(ours.state(k), &theirs.y[k]);
        assert!(d < 1e-6, "t = {}: {d:e}", ours.t[k]);
    }
}

/// Van der Pol μ = 1000: our Radau5 and the other crate's Radau5 (both at 1e-8) agree at 11
/// output times in [0, 2000] to 1e-4 absolute (bounded by the other crate's accuracy:
/// measured at t = 2000 against the Test Set reference, ours is 6e-8 off with 713 steps,
/// theirs 1.2e-6 with 383 steps), and ours is within 1e-6 of the reference.
#[test]
fn van_der_pol_vs_differential_equations() {
    let t_eval = linspace(0.0, 2000.0, 11);
    let theirs = IVP::ode(&DeVdp, 0.0, 2000.0, [2.0, 0.0])
        .t_eval(&t_eval)
        .method(ImplicitRungeKutta::radau5().rtol(1e-8).atol(1e-8))
        .solve()
        .unwrap();
    let mut f = VanDerPol {
        mu: 1000.0,
        analytic_jac: true,
    };
    let ours = radau5::solve(
        &mut f,
        0.0,
        &[2.0, 0.0],
        &t_eval,
        &Options::with_tol(1e-8, 1e-8),
    )
    .unwrap();
    eprintln!(
        "vdpol 1e-8: ours {:?}; theirs accepted {} rejected {} fevals {} jac {} lu {}",
        ours.stats,
        theirs.steps.accepted,
        theirs.steps.rejected,
        theirs.evals.function,
        theirs.evals.jacobian,
        theirs.evals.decompositions
    );
    eprintln!(
        "vdpol 1e-8 at t=2000 vs reference: ours {:e}, theirs {:e}",
        max_abs_diff(ours.last(), &VDP_REF_2000),
        max_abs_diff(theirs.y.last().unwrap(), &VDP_REF_2000)
    );
    assert!(max_abs_diff(ours.last(), &VDP_REF_2000) < 1e-6);
    for k in 0..ours.len() {
        let d = max_abs_diff(ours.state(k), &theirs.y[k]);
        assert!(
            d < 1e-4,
            "t = {}: {d:e} ({:?} vs {:?})",
            ours.t[k],
            ours.state(k),
            theirs.y[k]
        );
    }
}
