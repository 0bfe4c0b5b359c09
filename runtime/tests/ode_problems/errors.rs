//! Failures are reported: blow-up, NaN, limits and invalid input.

use super::problems::*;
use pydy_runtime::ode::{self, Method, OdeError, Options, dop853, dopri5, radau5, rk4};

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
