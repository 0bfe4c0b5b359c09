//! Problems with known solutions: every method on the oscillator, orders of convergence,
//! dense output, a stiff linear system.

use super::problems::*;
use pydy_runtime::ode::{self, Method, Options, dop853, dopri5, radau5, rk4};

/// All four methods reproduce the harmonic oscillator (ω = 2, 3 periods) at every output
/// time. Bounds: at rtol = atol = 1e-10 the adaptive methods' global error is a small multiple
/// of the tolerance times the number of periods (measured ≈ 1e-9 for Dopri5); RK4's global
/// error is ≈ T·(ωh)⁴/… ≈ 1e-10 for h = 1e-3.
#[test]
fn harmonic_oscillator_all_methods() {
    let t_eval = linspace(0.0, 3.0 * std::f64::consts::PI, 101);
    let opts = Options::with_tol(1e-10, 1e-10);
    for (method, bound) in [
        (Method::Dopri5, 1e-8),
        (Method::Dop853, 1e-8),
        (Method::Radau5, 1e-8),
        (Method::Rk4 { h: 1e-3 }, 1e-9),
    ] {
        let mut f = Oscillator { w: 2.0 };
        let s = ode::solve(method, &mut f, 0.0, &[1.0, 0.0], &t_eval, &opts).unwrap();
        let err = (0..s.len())
            .map(|k| max_abs_diff(s.state(k), &f.exact(s.t[k])))
            .fold(0.0, f64::max);
        eprintln!("{method:?}: max error {err:.3e}, {:?}", s.stats);
        assert!(err < bound, "{method:?}: {err:e}");
    }
}

/// Dopri5 converges at order 5: over rtol = atol = 1e-4 … 1e-11 the global error at t = 10
/// falls like (rhs evaluations)^(−5) (fitted slope within [−6, −4]; the work per unit time is
/// ∝ 1/h), and it is proportional to the tolerance (slope of log err vs log tol within
/// [0.8, 1.2]: the local error per step ∝ tol, as expected of error-per-step control with
/// local extrapolation).
#[test]
fn dopri5_order_of_convergence() {
    let (mut lt, mut le, mut ln) = (vec![], vec![], vec![]);
    for e in 4..=11 {
        let tol = 10f64.powi(-e);
        let mut f = Oscillator { w: 1.0 };
        let s = dopri5::solve(
            &mut f,
            0.0,
            &[1.0, 0.0],
            &[10.0],
            &Options::with_tol(tol, tol),
        )
        .unwrap();
        let err = max_abs_diff(s.last(), &f.exact(10.0));
        lt.push(tol.ln());
        le.push(err.ln());
        ln.push((s.stats.rhs_evals as f64).ln());
    }
    let s_tol = slope(&lt, &le);
    let s_work = slope(&ln, &le);
    eprintln!("dopri5: slope vs tol {s_tol:.3}, vs rhs evals {s_work:.3}");
    assert!((0.8..=1.2).contains(&s_tol), "{s_tol}");
    assert!((-6.0..=-4.0).contains(&s_work), "{s_work}");
}

/// DOP853 converges at order 8: over rtol = atol = 1e-8 … 1e-13 the global error at t = 10
/// falls like (accepted steps)^(−8) (fitted slope within [−9.5, −6.5]; at looser tolerances a
/// whole period takes fewer than 15 steps, too few for the asymptotic regime, where the
/// steps grow by 10^(1/8) per decade of tolerance), and it is proportional to the tolerance
/// (slope within [0.8, 1.2], error-per-step control with local extrapolation).
#[test]
fn dop853_order_of_convergence() {
    let (mut lt, mut le, mut ln) = (vec![], vec![], vec![]);
    for e in 8..=13 {
        let tol = 10f64.powi(-e);
        let mut f = Oscillator { w: 1.0 };
        let s = dop853::solve(
            &mut f,
            0.0,
            &[1.0, 0.0],
            &[10.0],
            &Options::with_tol(tol, tol),
        )
        .unwrap();
        let err = max_abs_diff(s.last(), &f.exact(10.0));
        lt.push(tol.ln());
        le.push(err.ln());
        ln.push((s.stats.steps as f64).ln());
    }
    let s_tol = slope(&lt, &le);
    let s_work = slope(&ln, &le);
    eprintln!("dop853: slope vs tol {s_tol:.3}, vs steps {s_work:.3}");
    assert!((0.8..=1.2).contains(&s_tol), "{s_tol}");
    assert!((-9.5..=-6.5).contains(&s_work), "{s_work}");
}

/// DOP853's dense output (order 7) does not change the steps: 1 or 1000 output times give the
/// same steps and bit-identical final states (only the three dense-output evaluations per
/// step with outputs are added), and the interpolated values are as accurate as the steps
/// (bound 5e-9 at tol 1e-10, as for Dopri5).
#[test]
fn dop853_dense_output() {
    let opts = Options::with_tol(1e-10, 1e-10);
    let mut f = Oscillator { w: 1.0 };
    let one = dop853::solve(&mut f, 0.0, &[1.0, 0.0], &[10.0], &opts).unwrap();
    let t_eval = linspace(0.0, 10.0, 1000);
    let many = dop853::solve(&mut f, 0.0, &[1.0, 0.0], &t_eval, &opts).unwrap();
    assert_eq!(one.stats.steps, many.stats.steps);
    assert_eq!(one.stats.rejected, many.stats.rejected);
    assert_eq!(one.last(), many.last());
    assert!(many.stats.rhs_evals <= one.stats.rhs_evals + 3 * many.stats.steps);
    let step_err = max_abs_diff(one.last(), &f.exact(10.0));
    let dense_err = (0..many.len())
        .map(|k| max_abs_diff(many.state(k), &f.exact(many.t[k])))
        .fold(0.0, f64::max);
    eprintln!(
        "dop853 dense {dense_err:e} vs step {step_err:e}; {:?}",
        one.stats
    );
    assert!(dense_err < 5e-9, "{dense_err}");
}

/// RK4 is 4th order in h: halving h divides the global error by ≈ 16 (fitted slope of
/// log err vs log h within [3.8, 4.2] over h = 0.2 … 0.0125, all in the asymptotic regime).
#[test]
fn rk4_order_of_convergence() {
    let (mut lh, mut le) = (vec![], vec![]);
    for k in 0..5 {
        let h = 0.2 / 2f64.powi(k);
        let mut f = Oscillator { w: 1.0 };
        let s = rk4::solve(&mut f, 0.0, &[1.0, 0.0], &[10.0], h, 1_000_000).unwrap();
        lh.push(h.ln());
        le.push(max_abs_diff(s.last(), &f.exact(10.0)).ln());
    }
    let p = slope(&lh, &le);
    eprintln!("rk4: order {p:.3}");
    assert!((3.8..=4.2).contains(&p), "{p}");
}

/// RK4's Hermite output between grid points keeps 4th order: with h = 0.01 the error at 1000
/// off-grid times is of the same size as at grid points (≤ 1e-9 vs ≈ 2e-10 at t = 10).
#[test]
fn rk4_output_between_steps() {
    let t_eval = linspace(0.0, 10.0, 997); // not aligned with the h = 0.01 grid
    let mut f = Oscillator { w: 1.0 };
    let s = rk4::solve(&mut f, 0.0, &[1.0, 0.0], &t_eval, 0.01, 10_000).unwrap();
    let err = (0..s.len())
        .map(|k| max_abs_diff(s.state(k), &f.exact(s.t[k])))
        .fold(0.0, f64::max);
    assert!(err < 1e-9, "{err:e}");
    assert_eq!(s.stats.steps, 1000);
}

/// Radau5 converges at order 5 on a non-stiff problem: error vs accepted steps has slope
/// within [−6, −4] over rtol = 1e-5 … 1e-11.
#[test]
fn radau5_order_of_convergence() {
    let (mut ln, mut le) = (vec![], vec![]);
    for e in 5..=11 {
        let tol = 10f64.powi(-e);
        let mut f = Oscillator { w: 1.0 };
        let s = radau5::solve(
            &mut f,
            0.0,
            &[1.0, 0.0],
            &[10.0],
            &Options::with_tol(tol, tol),
        )
        .unwrap();
        ln.push((s.stats.steps as f64).ln());
        le.push(max_abs_diff(s.last(), &f.exact(10.0)).ln());
    }
    let p = slope(&ln, &le);
    eprintln!("radau5: slope vs steps {p:.3}");
    assert!((-6.0..=-4.0).contains(&p), "{p}");
}

/// Dense output does not shorten steps and agrees with the step values: asking for 1 or 1000
/// output times gives bit-identical step sequences (same stats, same final state), and the
/// interpolated values match the exact solution to the same accuracy as the steps (the
/// interpolant is of order 4 with error ∝ h⁵ ≈ tol, measured ≈ 1e-9 at tol 1e-10).
#[test]
fn dopri5_dense_output() {
    let opts = Options::with_tol(1e-10, 1e-10);
    let mut f = Oscillator { w: 1.0 };
    let one = dopri5::solve(&mut f, 0.0, &[1.0, 0.0], &[10.0], &opts).unwrap();
    let t_eval = linspace(0.0, 10.0, 1000);
    let many = dopri5::solve(&mut f, 0.0, &[1.0, 0.0], &t_eval, &opts).unwrap();
    assert_eq!(one.stats, many.stats);
    assert_eq!(one.last(), many.last());
    let step_err = max_abs_diff(one.last(), &f.exact(10.0));
    let dense_err = (0..many.len())
        .map(|k| max_abs_diff(many.state(k), &f.exact(many.t[k])))
        .fold(0.0, f64::max);
    eprintln!("dense {dense_err:e} vs step {step_err:e}; {:?}", one.stats);
    assert!(dense_err < 5e-9, "{dense_err}");
    assert!(
        dense_err < 10.0 * step_err.max(1e-10),
        "{dense_err} vs {step_err}"
    );
}

/// Radau5's collocation-polynomial output agrees with its step values in the same way.
#[test]
fn radau5_dense_output() {
    let opts = Options::with_tol(1e-9, 1e-9);
    let mut f = Oscillator { w: 1.0 };
    let one = radau5::solve(&mut f, 0.0, &[1.0, 0.0], &[10.0], &opts).unwrap();
    let t_eval = linspace(0.0, 10.0, 1000);
    let many = radau5::solve(&mut f, 0.0, &[1.0, 0.0], &t_eval, &opts).unwrap();
    assert_eq!(one.stats, many.stats);
    assert_eq!(one.last(), many.last());
    let dense_err = (0..many.len())
        .map(|k| max_abs_diff(many.state(k), &f.exact(many.t[k])))
        .fold(0.0, f64::max);
    eprintln!("radau5 dense {dense_err:e}; {:?}", one.stats);
    assert!(dense_err < 1e-7, "{dense_err}");
}

/// A stiff linear system with known solution (eigenvalues −1, −1000): Radau5 follows it with
/// few steps (the step size is set by the slow mode only), while Dopri5 needs ≈ 1000× more
/// (stability-limited, h ≈ 3.3/1000).
#[test]
fn stiff_linear_known_solution() {
    let exact = |t: f64| {
        let (a, b) = ((-t).exp(), (-1000.0 * t).exp());
        [2.0 * a - b, -a + b]
    };
    let t_eval = linspace(0.0, 10.0, 51);
    let opts = Options::with_tol(1e-8, 1e-10);
    let r = radau5::solve(&mut StiffLinear, 0.0, &[1.0, 0.0], &t_eval, &opts).unwrap();
    let d = dopri5::solve(&mut StiffLinear, 0.0, &[1.0, 0.0], &t_eval, &opts).unwrap();
    for s in [&r, &d] {
        let err = (0..s.len())
            .map(|k| max_abs_diff(s.state(k), &exact(s.t[k])))
            .fold(0.0, f64::max);
        assert!(err < 1e-7, "{err:e}");
    }
    eprintln!("stiff linear: radau5 {:?}, dopri5 {:?}", r.stats, d.stats);
    assert!(r.stats.steps < 200, "{:?}", r.stats);
    assert!(d.stats.steps > 2000, "{:?}", d.stats);
}
