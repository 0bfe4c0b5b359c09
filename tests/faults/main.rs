//! Numerical faults in the runtime, through the bundled compiled cart pendulums: every one is a
//! typed error carrying the time and state where it happened, and no run returns NaN as a
//! result.
//!
//! * zero, negative and partly zero masses passed at run time (singular or indefinite mass
//!   matrix) in simulation and linearization;
//! * non-finite parameters, initial states, controller outputs;
//! * an integrator that cannot meet its tolerance (a tiny `max_steps`, an impossible `rtol`);
//! * LQR on a non-stabilizable pair;
//! * a property: random (also hostile) parameters and states give a finite trajectory or a
//!   typed error, never NaN.

use nalgebra::DMatrix;
use pydy::runtime::System;
use pydy::runtime::linearize::{LinearizeError, linearize};
use pydy::runtime::lqr::lqr;
use pydy::runtime::ode::{Method, OdeError};
use pydy::runtime::sim::{ConstantInput, Fault, LinearFeedback, SimError, Simulation};
use std::f64::consts::FRAC_PI_2;

const METHODS: [Method; 3] = [Method::Dopri5, Method::Radau5, Method::Rk4 { h: 1e-3 }];

fn system(n: usize) -> Box<dyn System> {
    pydy::bundled_named(&pydy::codegen::systems::cart_pendulum::name(n)).expect("bundled model")
}

/// Parameters `[g, m0, l0, m1, l1, …]` with every mass set to `mass(i)`.
fn with_masses(sys: &dyn System, mass: impl Fn(usize) -> f64) -> Vec<f64> {
    let mut p = sys.default_parameters();
    for (k, name) in sys.parameter_names().iter().enumerate() {
        if let Some(i) = name.strip_prefix('m') {
            p[k] = mass(i.parse().unwrap());
        }
    }
    p
}

/// The seed's start: cart at 0, links upright, speeds `u`.
fn start(n: usize, u: f64) -> Vec<f64> {
    let mut x = vec![FRAC_PI_2; n + 1];
    x[0] = 0.0;
    x.extend(vec![u; n + 1]);
    x
}

fn open_loop(
    sys: &dyn System,
    p: &[f64],
    x0: &[f64],
    sim: &Simulation,
) -> Result<Vec<Vec<f64>>, SimError> {
    sim.run_open_loop(sys, p, x0, &[0.0])
        .map(|(traj, _)| traj.x)
}

fn expect_mass_fault(e: SimError, x0: &[f64], needle: &str) {
    match e {
        SimError::Fault {
            t,
            state,
            fault: Fault::MassMatrix { reason },
        } => {
            assert_eq!(t, 0.0);
            assert_eq!(state, x0);
            assert!(reason.contains(needle), "{reason}");
        }
        other => panic!("expected a mass-matrix fault, got {other}"),
    }
}

#[test]
fn zero_and_negative_masses_in_simulation() {
    for n in [1, 2, 5] {
        let sys = system(n);
        let x0 = start(n, 0.1);
        for method in METHODS {
            let sim = Simulation::linspace(0.0, 1.0, 11).method(method);
            let zero = with_masses(sys.as_ref(), |_| 0.0);
            let e = open_loop(sys.as_ref(), &zero, &x0, &sim).unwrap_err();
            let shown = e.to_string();
            assert!(
                shown.contains("t = 0 s") && shown.contains("state x = ["),
                "{shown}"
            );
            expect_mass_fault(e, &x0, "singular");
            let negative = with_masses(sys.as_ref(), |_| -0.01);
            let e = open_loop(sys.as_ref(), &negative, &x0, &sim).unwrap_err();
            expect_mass_fault(e, &x0, "not positive definite");
            // One negative bob: indefinite.
            let one = with_masses(sys.as_ref(), |i| if i == n { -1.0 } else { 0.01 });
            let e = open_loop(sys.as_ref(), &one, &x0, &sim).unwrap_err();
            expect_mass_fault(e, &x0, "not positive definite");
        }
    }
}

/// A massless cart under upright links: `det M = m1 l² (m0 + m1 cos² q1)` for n = 1 vanishes at
/// `q1 = π/2` — singular exactly at the seed's start.
#[test]
fn massless_cart_is_singular_at_the_upright_start() {
    let sys = system(1);
    let p = with_masses(sys.as_ref(), |i| if i == 0 { 0.0 } else { 0.01 });
    let x0 = start(1, 0.0);
    let e = open_loop(sys.as_ref(), &p, &x0, &Simulation::linspace(0.0, 1.0, 3)).unwrap_err();
    expect_mass_fault(e, &x0, "singular");
    // Away from upright the same masses are fine at the start; whatever happens later is a
    // finite trajectory or a typed error, never NaN.
    let x0 = [0.0, 0.3, 0.0, 3.0];
    match open_loop(
        sys.as_ref(),
        &p,
        &x0,
        &Simulation::linspace(0.0, 2.0, 21).max_steps(20_000),
    ) {
        Ok(x) => assert!(x.iter().flatten().all(|v| v.is_finite())),
        Err(e) => {
            eprintln!("massless cart swinging through upright: {e}");
            assert_typed_with_state(&e, 4)
        }
    }
}

fn assert_typed_with_state(e: &SimError, nx: usize) {
    match e {
        SimError::Fault { state, t, .. } => {
            assert_eq!(state.len(), nx, "{e}");
            assert!(t.is_finite(), "{e}");
        }
        SimError::Integration { state, t_last, .. } => {
            assert_eq!(state.len(), nx, "{e}");
            assert!(state.iter().all(|v| v.is_finite()), "{e}");
            assert!(t_last.is_finite(), "{e}");
        }
        SimError::Diverged { t, .. } => assert!(t.is_finite(), "{e}"),
        other => panic!("unexpected error: {other}"),
    }
}

#[test]
fn non_finite_parameters_and_states() {
    let n = 3;
    let sys = system(n);
    let x0 = start(n, 0.1);
    let sim = Simulation::linspace(0.0, 1.0, 11);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for k in 0..sys.np() {
            let mut p = sys.default_parameters();
            p[k] = bad;
            match open_loop(sys.as_ref(), &p, &x0, &sim).unwrap_err() {
                SimError::Fault {
                    t,
                    state,
                    fault: Fault::NonFiniteParameter { index, name, value },
                } => {
                    assert_eq!((t, index), (0.0, k));
                    assert_eq!(state, x0);
                    assert_eq!(name, sys.parameter_names()[k]);
                    assert!(value.is_nan() == bad.is_nan());
                }
                other => panic!("p[{k}] = {bad}: {other}"),
            }
        }
        for k in 0..sys.nx() {
            let mut x = x0.clone();
            x[k] = bad;
            let e = open_loop(sys.as_ref(), &sys.default_parameters(), &x, &sim).unwrap_err();
            assert!(
                matches!(
                    e,
                    SimError::Fault { fault: Fault::NonFiniteState { index, .. }, t, .. }
                        if index == k && t == 0.0
                ),
                "x0[{k}] = {bad}: {e}"
            );
        }
        // Constant non-finite input: reported at t0 as a controller fault.
        let e = sim
            .run_open_loop(sys.as_ref(), &sys.default_parameters(), &x0, &[bad])
            .unwrap_err();
        assert!(
            matches!(
                &e,
                SimError::Fault { fault: Fault::NonFiniteInput { r }, t, state }
                    if r.len() == 1 && *t == 0.0 && state == &x0
            ),
            "{e}"
        );
    }
}

/// A controller whose output turns NaN once the cart passes x = 0.05: the fault names the
/// controller, with a time after the crossing and a finite state past it.
#[test]
fn non_finite_controller_output() {
    let n = 2;
    let sys = system(n);
    let p = sys.default_parameters();
    let x0 = start(n, 0.1);
    for method in METHODS {
        let sim = Simulation::linspace(0.0, 3.0, 31).method(method);
        let ctrl = |_t: f64, x: &[f64], r: &mut [f64]| {
            r[0] = if x[0] > 0.05 { f64::NAN } else { 0.0 };
        };
        match sim.run(sys.as_ref(), &p, &x0, ctrl).unwrap_err() {
            SimError::Fault {
                t,
                state,
                fault: Fault::NonFiniteInput { r },
            } => {
                assert!(r[0].is_nan());
                assert!(state[0] > 0.05 && state.iter().all(|v| v.is_finite()));
                assert!(t > 0.0 && t < 3.0, "{t}");
            }
            other => panic!("{method:?}: {other}"),
        }
        // Infinite output too.
        let ctrl = |t: f64, _x: &[f64], r: &mut [f64]| {
            r[0] = if t > 0.5 { f64::INFINITY } else { 0.0 };
        };
        let e = sim.run(sys.as_ref(), &p, &x0, ctrl).unwrap_err();
        assert!(
            matches!(e, SimError::Fault { fault: Fault::NonFiniteInput { .. }, t, .. } if t > 0.5),
            "{method:?}: {e}"
        );
    }
}

#[test]
fn integrator_that_cannot_meet_its_tolerance() {
    let n = 3;
    let sys = system(n);
    let p = sys.default_parameters();
    let x0 = start(n, 1e-3);
    for method in [Method::Dopri5, Method::Radau5, Method::Rk4 { h: 1e-3 }] {
        let sim = Simulation::linspace(0.0, 10.0, 11)
            .method(method)
            .max_steps(5);
        match open_loop(sys.as_ref(), &p, &x0, &sim).unwrap_err() {
            SimError::Integration {
                source: OdeError::MaxSteps { t, steps },
                t_last,
                state,
                ..
            } => {
                assert!(
                    steps >= 5 && t < 10.0 && t_last <= t,
                    "{t} {steps} {t_last}"
                );
                assert_eq!(state.len(), sys.nx());
                assert!(state.iter().all(|v| v.is_finite()));
            }
            other => panic!("{method:?}: {other}"),
        }
    }
    // A relative tolerance far below the resolution of f64: the step size underflows (or the
    // step budget runs out) — a typed error, not a silently inaccurate result.
    let sim = Simulation::linspace(0.0, 1.0, 3)
        .tolerances(1e-300, 1e-300)
        .max_steps(100_000);
    match open_loop(sys.as_ref(), &p, &x0, &sim).unwrap_err() {
        SimError::Integration {
            source: OdeError::StepSizeUnderflow { .. } | OdeError::MaxSteps { .. },
            state,
            ..
        } => assert_eq!(state.len(), sys.nx()),
        other => panic!("{other}"),
    }
}

#[test]
fn linearization_faults() {
    for n in [1, 3] {
        let sys = system(n);
        let x0 = start(n, 0.0);
        for (p, needle) in [
            (with_masses(sys.as_ref(), |_| 0.0), "singular"),
            (with_masses(sys.as_ref(), |_| -0.5), "not positive definite"),
            (
                with_masses(sys.as_ref(), |i| if i == 0 { 0.0 } else { 0.01 }),
                "singular",
            ),
        ] {
            match linearize(sys.as_ref(), &x0, &[0.0], 0.0, &p) {
                Err(LinearizeError::MassMatrix { t, state, reason }) => {
                    assert_eq!(t, 0.0);
                    assert_eq!(state, x0);
                    assert!(reason.contains(needle), "{reason}");
                }
                other => panic!("n = {n}: expected a mass-matrix error, got {other:?}"),
            }
        }
        let mut p = sys.default_parameters();
        p[0] = f64::NAN;
        assert_eq!(
            linearize(sys.as_ref(), &x0, &[0.0], 0.0, &p).unwrap_err(),
            LinearizeError::NonFinite { what: "p" }
        );
        let mut x = x0.clone();
        x[1] = f64::INFINITY;
        assert_eq!(
            linearize(sys.as_ref(), &x, &[0.0], 0.0, &sys.default_parameters()).unwrap_err(),
            LinearizeError::NonFinite { what: "x0" }
        );
        assert_eq!(
            linearize(
                sys.as_ref(),
                &x0,
                &[f64::NAN],
                0.0,
                &sys.default_parameters()
            )
            .unwrap_err(),
            LinearizeError::NonFinite { what: "r0" }
        );
    }
}

/// The upright pendulum is unstable; with the input removed (B = 0, or an input that only
/// reaches stable directions) no feedback can stabilize it: LQR is a typed error, never a NaN
/// gain.
#[test]
fn lqr_on_a_non_stabilizable_pair() {
    for n in [1, 2] {
        let sys = system(n);
        let p = sys.default_parameters();
        let lin = linearize(sys.as_ref(), &start(n, 0.0), &[0.0], 0.0, &p).unwrap();
        let nx = sys.nx();
        let q = DMatrix::identity(nx, nx);
        let r = DMatrix::identity(1, 1);
        let zero_b = DMatrix::zeros(nx, 1);
        let e = lqr(&lin.a, &zero_b, &q, &r).unwrap_err();
        eprintln!("n = {n}, B = 0: {e}");
        // Input only on the cart's position equation (q̇0 = u0 + f): the links stay unstable.
        let mut b = DMatrix::zeros(nx, 1);
        b[(0, 0)] = 1.0;
        match lqr(&lin.a, &b, &q, &r) {
            Err(e) => eprintln!("n = {n}, B = e0: {e}"),
            Ok(sol) => panic!("n = {n}: a non-stabilizable pair gave K = {}", sol.k),
        }
        // The real B stabilizes (sanity).
        let k = lqr(&lin.a, &lin.b, &q, &r).unwrap().k;
        assert!(k.iter().all(|v| v.is_finite()));
    }
}

/// Closed loop with a gain that blows up: divergence is reported with its time, never NaN.
#[test]
fn destabilizing_feedback_is_a_typed_divergence() {
    let n = 2;
    let sys = system(n);
    let p = sys.default_parameters();
    let x_eq = start(n, 0.0);
    let k = vec![-1e3; sys.nx()]; // positive feedback
    let mut x0 = x_eq.clone();
    x0[1] += 1e-3;
    let sim = Simulation::linspace(0.0, 10.0, 101).divergence(1e3, None);
    let e = sim
        .run(sys.as_ref(), &p, &x0, LinearFeedback::new(k, x_eq))
        .unwrap_err();
    assert_typed_with_state(&e, sys.nx());
}

mod degenerate;
mod properties;
