//! Integrator tests: problems with known solutions (orders of convergence, dense output), the
//! standard test problems of Hairer, Nørsett & Wanner with published reference solutions, error
//! handling, and a cross-check against an independent crate (`differential-equations`).

// Published constants (periods, initial values, references) are kept to all quoted digits.
#![allow(clippy::excessive_precision)]

use pydy_runtime::ode::{self, Method, OdeError, OdeRhs, Options, dop853, dopri5, radau5, rk4};

// ---------------------------------------------------------------- problems

/// `x'' = −ω² x`, `x(0) = 1, x'(0) = 0`: `x = cos ωt`, `x' = −ω sin ωt`.
struct Oscillator {
    w: f64,
}
impl Oscillator {
    fn exact(&self, t: f64) -> [f64; 2] {
        [(self.w * t).cos(), -self.w * (self.w * t).sin()]
    }
}
impl OdeRhs for Oscillator {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -self.w * self.w * x[0];
    }
    fn jacobian(&mut self, _t: f64, _x: &[f64], j: &mut [f64]) -> bool {
        j.copy_from_slice(&[0.0, 1.0, -self.w * self.w, 0.0]);
        true
    }
}

/// Restricted three-body problem, Arenstorf orbit (HNW I, §II.0, (0.1)–(0.2)).
struct Arenstorf;
const AREN_MU: f64 = 0.012277471;
const AREN_T: f64 = 17.065_216_560_157_962_558_891_720_624_9;
const AREN_Y0: [f64; 4] = [0.994, 0.0, 0.0, -2.001_585_106_379_082_522_405_378_622_24];
impl OdeRhs for Arenstorf {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        // y = [y1, y2, y1', y2']
        let mu = AREN_MU;
        let mup = 1.0 - mu;
        let d1 = ((y[0] + mu).powi(2) + y[1] * y[1]).powf(1.5);
        let d2 = ((y[0] - mup).powi(2) + y[1] * y[1]).powf(1.5);
        dy[0] = y[2];
        dy[1] = y[3];
        dy[2] = y[0] + 2.0 * y[3] - mup * (y[0] + mu) / d1 - mu * (y[0] - mup) / d2;
        dy[3] = y[1] - 2.0 * y[2] - mup * y[1] / d1 - mu * y[1] / d2;
    }
}

/// Brusselator (HNW I, §II.10, (16.12)): `y₁' = 1 + y₁²y₂ − 4y₁`, `y₂' = 3y₁ − y₁²y₂`,
/// `y(0) = (1.5, 3)`, reference at t = 20 computed in 32-digit arithmetic (Mathematica's
/// `NDSolve` "BrusselatorODE", as quoted by the russell_ode test suite).
struct Brusselator;
const BRUSS_REF_20: [f64; 2] = [0.498_637_071_268_347_83, 4.596_780_349_452_011];
impl OdeRhs for Brusselator {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        let y1sq_y2 = y[0] * y[0] * y[1];
        dy[0] = 1.0 + y1sq_y2 - 4.0 * y[0];
        dy[1] = 3.0 * y[0] - y1sq_y2;
    }
}

/// Van der Pol with μ = 1000 in the form of the Test Set for IVP Solvers (problem VDPOL,
/// Mazzia & Magherini): `y₁' = y₂`, `y₂' = μ(1 − y₁²)y₂ − y₁`, `y(0) = (2, 0)`, t ∈ [0, 2000].
/// It is HNW II's scaled form with ε = 1/μ² = 1e-6, t ∈ [0, 2], after `t → μt`, `y₂ → y₂/μ`.
struct VanDerPol {
    mu: f64,
    analytic_jac: bool,
}
const VDP_REF_2000: [f64; 2] = [1.706_167_732_170_469, -0.892_809_701_024_812_5e-3];
impl OdeRhs for VanDerPol {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[1];
        dy[1] = self.mu * (1.0 - y[0] * y[0]) * y[1] - y[0];
    }
    fn jacobian(&mut self, _t: f64, y: &[f64], j: &mut [f64]) -> bool {
        if self.analytic_jac {
            j[0] = 0.0;
            j[1] = 1.0;
            j[2] = -2.0 * self.mu * y[0] * y[1] - 1.0;
            j[3] = self.mu * (1.0 - y[0] * y[0]);
        }
        self.analytic_jac
    }
}

/// Robertson's chemical kinetics (HNW II, §IV.1, (1.3)); reference values from the Test Set
/// for IVP Solvers (problem ROBER) at t = 1e11.
struct Robertson;
const ROBER_REF_1E11: [f64; 3] = [
    0.208_334_014_970_125_5e-7,
    0.833_336_077_033_471_3e-13,
    0.999_999_979_166_505_0,
];
impl OdeRhs for Robertson {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
        dy[2] = 3e7 * y[1] * y[1];
        dy[1] = -dy[0] - dy[2];
    }
    fn jacobian(&mut self, _t: f64, y: &[f64], j: &mut [f64]) -> bool {
        j[0] = -0.04;
        j[1] = 1e4 * y[2];
        j[2] = 1e4 * y[1];
        j[6] = 0.0;
        j[7] = 6e7 * y[1];
        j[8] = 0.0;
        j[3] = 0.04;
        j[4] = -1e4 * y[2] - 6e7 * y[1];
        j[5] = -1e4 * y[1];
        true
    }
}

/// Stiff linear system with known solution: `u' = 998u + 1998v`, `v' = −999u − 1999v`,
/// `u(0) = 1, v(0) = 0`; `u = 2e⁻ᵗ − e⁻¹⁰⁰⁰ᵗ`, `v = −e⁻ᵗ + e⁻¹⁰⁰⁰ᵗ` (eigenvalues −1, −1000).
struct StiffLinear;
impl OdeRhs for StiffLinear {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = 998.0 * x[0] + 1998.0 * x[1];
        dx[1] = -999.0 * x[0] - 1999.0 * x[1];
    }
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Least-squares slope of `y` against `x`.
fn slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}

fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| a + (b - a) * k as f64 / (n - 1) as f64)
        .collect()
}

// ---------------------------------------------------------------- known solutions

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

// ---------------------------------------------------------------- HNW test problems

/// Arenstorf orbit: after one period T the solution returns to the initial value. The problem
/// amplifies errors strongly (close encounters with the moon, where the local Lipschitz
/// constant is large); at rtol = atol = 1e-12 Dopri5 returns within 1e-6 (measured 3e-8 with
/// 2113 steps), and at 1e-7 within 1e-2 (measured 1.4e-3, 216 steps).
#[test]
fn arenstorf_orbit_is_periodic() {
    let s = dopri5::solve(
        &mut Arenstorf,
        0.0,
        &AREN_Y0,
        &[AREN_T],
        &Options::with_tol(1e-12, 1e-12),
    )
    .unwrap();
    let err = max_abs_diff(s.last(), &AREN_Y0);
    eprintln!("arenstorf: err {err:e}, {:?}", s.stats);
    assert!(err < 1e-6, "{err:e}");
    // DOP853 at the same tolerance: as accurate, with fewer evaluations (order 8).
    let d8 = dop853::solve(
        &mut Arenstorf,
        0.0,
        &AREN_Y0,
        &[AREN_T],
        &Options::with_tol(1e-12, 1e-12),
    )
    .unwrap();
    let err8 = max_abs_diff(d8.last(), &AREN_Y0);
    eprintln!("arenstorf dop853: err {err8:e}, {:?}", d8.stats);
    assert!(err8 < 1e-6, "{err8:e}");
    assert!(d8.stats.rhs_evals < s.stats.rhs_evals, "{:?}", d8.stats);
    // At the default-ish tolerance 1e-7 the orbit is still qualitatively right (error < 1e-2).
    let s = dopri5::solve(
        &mut Arenstorf,
        0.0,
        &AREN_Y0,
        &[AREN_T],
        &Options::with_tol(1e-7, 1e-7),
    )
    .unwrap();
    let err = max_abs_diff(s.last(), &AREN_Y0);
    eprintln!("arenstorf 1e-7: err {err:e}, {:?}", s.stats);
    assert!(err < 1e-2, "{err:e}");
}

/// Brusselator at t = 20 against the 32-digit reference: Dopri5 and DOP853 at rtol = atol =
/// 1e-10 agree to 1e-8 (global error ≈ 10–100 × tol over this oscillatory interval), Radau5 at
/// 1e-10 to 1e-7.
#[test]
fn brusselator_reference() {
    let opts = Options::with_tol(1e-10, 1e-10);
    let d = dopri5::solve(&mut Brusselator, 0.0, &[1.5, 3.0], &[20.0], &opts).unwrap();
    let r = radau5::solve(&mut Brusselator, 0.0, &[1.5, 3.0], &[20.0], &opts).unwrap();
    let (ed, er) = (
        max_abs_diff(d.last(), &BRUSS_REF_20),
        max_abs_diff(r.last(), &BRUSS_REF_20),
    );
    eprintln!(
        "brusselator: dopri5 {ed:e} {:?}; radau5 {er:e} {:?}",
        d.stats, r.stats
    );
    assert!(ed < 1e-8, "{ed:e}");
    assert!(er < 1e-7, "{er:e}");
    let d8 = dop853::solve(&mut Brusselator, 0.0, &[1.5, 3.0], &[20.0], &opts).unwrap();
    let e8 = max_abs_diff(d8.last(), &BRUSS_REF_20);
    eprintln!("brusselator: dop853 {e8:e} {:?}", d8.stats);
    assert!(e8 < 1e-8, "{e8:e}");
}

/// Van der Pol, μ = 1000, t = 2000 (VDPOL of the Test Set for IVP Solvers): Radau5 with the
/// analytic Jacobian and with finite differences matches the reference to 1e-6 relative in
/// y₁ and y₂ at rtol = atol = 1e-10 (measured 4e-9 and 3e-8; the bound leaves room for the
/// sharp relaxation jumps, across which errors are amplified). An explicit method would need
/// of the order of 1e6 steps (stability-limited h ≈ 2/|λ|, |λ| ≈ 2000).
#[test]
fn van_der_pol_stiff_reference() {
    let opts = Options::with_tol(1e-10, 1e-10);
    for analytic_jac in [true, false] {
        let mut f = VanDerPol {
            mu: 1000.0,
            analytic_jac,
        };
        let s = radau5::solve(&mut f, 0.0, &[2.0, 0.0], &[2000.0], &opts).unwrap();
        let y = s.last();
        let rel = [
            (y[0] - VDP_REF_2000[0]).abs() / VDP_REF_2000[0].abs(),
            (y[1] - VDP_REF_2000[1]).abs() / VDP_REF_2000[1].abs(),
        ];
        eprintln!(
            "vdpol (analytic J: {analytic_jac}): rel err {rel:?}, {:?}",
            s.stats
        );
        assert!(rel[0] < 1e-6 && rel[1] < 1e-6, "{rel:?}");
        assert!(s.stats.steps < 5000, "{:?}", s.stats);
    }
    // An explicit method gives up cleanly at a step limit instead of running for minutes.
    let mut f = VanDerPol {
        mu: 1000.0,
        analytic_jac: true,
    };
    let mut o = opts.clone();
    o.max_steps = 20_000;
    let e = dopri5::solve(&mut f, 0.0, &[2.0, 0.0], &[2000.0], &o).unwrap_err();
    assert!(matches!(e, OdeError::MaxSteps { .. }), "{e}");
}

/// Robertson to t = 1e11 (ROBER of the Test Set): Radau5 matches the reference at t = 1e11 to
/// 1e-7 relative in every component (y₂ ≈ 8e-14, so atol is set to 1e-20 to control it in
/// relative terms; measured agreement ≈ 1e-10 relative), and conserves
/// y₁ + y₂ + y₃ = 1 to 1e-12 at all output times. At t = 40 it agrees to 1e-8 relative with
/// the commonly quoted values (0.7158270687193, 9.185534764746e-6, 0.2841637457292), which
/// themselves sum to 1 − 1.7e-11, so they are good to ≈ 1e-10 only (measured: ≤ 2e-9).
#[test]
fn robertson_stiff_reference() {
    let t_eval = [40.0, 1e5, 1e11];
    let opts = Options::with_tol(1e-10, 1e-20);
    let s = radau5::solve(&mut Robertson, 0.0, &[1.0, 0.0, 0.0], &t_eval, &opts).unwrap();
    eprintln!("robertson: {:?}", s.stats);
    for k in 0..s.len() {
        let y = s.state(k);
        eprintln!("  t = {:e}: {y:?}", s.t[k]);
        assert!((y.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    }
    let y = s.state(2);
    for i in 0..3 {
        let rel = (y[i] - ROBER_REF_1E11[i]).abs() / ROBER_REF_1E11[i];
        assert!(rel < 1e-7, "component {i}: {rel:e}");
    }
    let y40 = s.state(0);
    for (i, r) in [
        0.715_827_068_719_3,
        9.185_534_764_746e-6,
        0.284_163_745_729_2,
    ]
    .iter()
    .enumerate()
    {
        assert!(
            (y40[i] - r).abs() / r < 1e-8,
            "t=40 component {i}: {}",
            y40[i]
        );
    }
    assert!(s.stats.steps < 2000, "{:?}", s.stats);
}

// ---------------------------------------------------------------- failures are reported

/// `x' = x²`, `x(0) = 1` blows up at t = 1: every method stops with a typed error (step-size
/// underflow or non-finite state) instead of hanging or returning garbage.
#[test]
fn blow_up_is_reported() {
    let blow = |_t: f64, x: &[f64], dx: &mut [f64]| dx[0] = x[0] * x[0];
    for method in [
        Method::Dopri5,
        Method::Dop853,
        Method::Radau5,
        Method::Rk4 { h: 1e-3 },
    ] {
        let mut f = ode::FnRhs::new(1, blow);
        let e = ode::solve(method, &mut f, 0.0, &[1.0], &[2.0], &Options::default()).unwrap_err();
        eprintln!("{method:?}: {e}");
        let t = match e {
            OdeError::StepSizeUnderflow { t, .. }
            | OdeError::NonFinite { t, .. }
            | OdeError::MaxSteps { t, .. } => t,
            other => panic!("{method:?}: unexpected {other}"),
        };
        assert!(t > 0.9 && t <= 1.0 + 1e-2, "{method:?}: t = {t}");
    }
}

/// A right-hand side that returns NaN past t = 0.5 is reported as `NonFinite` near t = 0.5.
#[test]
fn nan_rhs_is_reported() {
    for method in [
        Method::Dopri5,
        Method::Dop853,
        Method::Radau5,
        Method::Rk4 { h: 1e-2 },
    ] {
        let mut f = ode::FnRhs::new(2, |t: f64, x: &[f64], dx: &mut [f64]| {
            dx[0] = x[1];
            dx[1] = if t > 0.5 { f64::NAN } else { -x[0] };
        });
        let e = ode::solve(
            method,
            &mut f,
            0.0,
            &[1.0, 0.0],
            &[1.0],
            &Options::default(),
        )
        .unwrap_err();
        eprintln!("{method:?}: {e}");
        match e {
            OdeError::NonFinite { t, state_norm } => {
                assert!((0.4..=0.5 + 1e-9).contains(&t), "{method:?}: t = {t}");
                assert!(state_norm.is_finite());
            }
            other => panic!("{method:?}: unexpected {other}"),
        }
    }
}

/// Step limits, invalid inputs and output-time validation.
#[test]
fn limits_and_invalid_input() {
    let mut f = Oscillator { w: 1.0 };
    let mut o = Options::with_tol(1e-10, 1e-10);
    o.max_steps = 10;
    assert!(matches!(
        dopri5::solve(&mut f, 0.0, &[1.0, 0.0], &[100.0], &o),
        Err(OdeError::MaxSteps { steps: 10, .. })
    ));
    assert!(matches!(
        radau5::solve(&mut f, 0.0, &[1.0, 0.0], &[100.0], &o),
        Err(OdeError::MaxSteps { .. })
    ));
    assert!(matches!(
        dop853::solve(&mut f, 0.0, &[1.0, 0.0], &[1e4], &o),
        Err(OdeError::MaxSteps { steps: 10, .. })
    ));
    assert!(matches!(
        rk4::solve(&mut f, 0.0, &[1.0, 0.0], &[100.0], 0.01, 10),
        Err(OdeError::MaxSteps { .. })
    ));
    let o = Options::default();
    for bad in [&[][..], &[1.0, 0.5][..], &[-1.0][..], &[f64::NAN][..]] {
        assert!(matches!(
            dopri5::solve(&mut f, 0.0, &[1.0, 0.0], bad, &o),
            Err(OdeError::InvalidInput(_))
        ));
    }
    assert!(matches!(
        dopri5::solve(&mut f, 0.0, &[1.0], &[1.0], &o),
        Err(OdeError::InvalidInput(_))
    ));
    // Output at t0 only, and repeated output times.
    let s = dopri5::solve(&mut f, 0.0, &[1.0, 0.0], &[0.0, 0.0, 1.0, 1.0], &o).unwrap();
    assert_eq!(s.state(0), &[1.0, 0.0]);
    assert_eq!(s.state(2), s.state(3));
}

// ---------------------------------------------------------------- independent cross-check

mod cross_check {
    use super::*;
    use differential_equations::prelude::*;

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
}
