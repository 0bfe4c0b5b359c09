//! Hairer, Nørsett & Wanner's standard test problems against their published reference
//! solutions.

use super::problems::*;
use pydy_runtime::ode::{OdeError, Options, dop853, dopri5, radau5};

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
