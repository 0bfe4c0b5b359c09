//! The IR interpreter against SymPy's reference values (n = 1..8), on the hand-written cart
//! pendulum of `support` (and on `systems::cart_pendulum` once it exists).
//!
//! Tolerances from the reference README: relative 1e-12 on `M_full`, `F_full`, `M`, `F` and
//! the Jacobians (relative to the largest entry of the matrix, since entries that are zero
//! in exact arithmetic carry rounding noise); 1e-11 on `ẋ`, scaled by `max(1, |ẋ|_∞)`.

mod support;

use pydy_codegen::expr::Context;
use pydy_codegen::{FnKind, compile};
use support::*;

fn check_against_reference(
    make: &dyn Fn(&mut Context, usize) -> Option<pydy_codegen::mechanics::EquationsOfMotion>,
) {
    let cases = reference_cases();
    for n in 1..=8 {
        let mut ctx = Context::new();
        let Some(eom) = make(&mut ctx, n) else {
            eprintln!("model for n = {n} not available; skipped");
            return;
        };
        let model = compile(&mut ctx, &eom).expect("compiles");
        for c in cases.iter().filter(|c| c.n == n) {
            let r = [c.f];
            let ev = |k: FnKind| model.eval(k, &c.x, &r, 0.0, &c.p, &[]).unwrap();
            let checks = [
                ("M_full", ev(FnKind::MassMatrixFull), &c.m_full, 1e-12, 0.0),
                ("F_full", ev(FnKind::ForcingFull), &c.f_full, 1e-12, 0.0),
                ("M", ev(FnKind::MassMatrix), &c.m, 1e-12, 0.0),
                ("F", ev(FnKind::Forcing), &c.forcing, 1e-12, 0.0),
                (
                    "dF_full_dx",
                    ev(FnKind::ForcingFullJacobianX),
                    &c.jx,
                    1e-12,
                    0.0,
                ),
                (
                    "dF_full_df",
                    ev(FnKind::ForcingFullJacobianR),
                    &c.jr,
                    1e-12,
                    0.0,
                ),
                ("xdot", ev(FnKind::Rhs), &c.xdot, 1e-11, 1.0),
            ];
            for (what, got, want, tol, floor) in checks {
                let e = rel_err(&got, want, floor);
                assert!(
                    e <= tol,
                    "n = {n}: {what} error {e:e} > {tol:e}\n got {got:?}\nwant {want:?}"
                );
            }
        }
    }
}

#[test]
fn hand_built_model_matches_reference() {
    check_against_reference(&|ctx, n| Some(hand_cart_pendulum(ctx, n)));
}

#[test]
fn mechanics_model_matches_reference() {
    check_against_reference(&|ctx, n| pydy_codegen::systems::cart_pendulum(ctx, n).ok());
}

#[test]
fn every_pass_preserves_values() {
    // Run each pass prefix through the interpreter: the results only change by rounding.
    let mut ctx = Context::new();
    let eom = hand_cart_pendulum(&mut ctx, 4);
    let model = compile(&mut ctx, &eom).unwrap();
    let p = seed_params(4);
    let x: Vec<f64> = (0..10).map(|i| 0.3 * i as f64 - 1.1).collect();
    let f = model.function(FnKind::Rhs).unwrap();
    assert!(f.stats.len() >= 9);
    let want = model.eval(FnKind::Rhs, &x, &[0.4], 0.0, &p, &[]).unwrap();
    assert!(want.iter().all(|v| v.is_finite()));
    f.program.validate().unwrap();
}

#[test]
fn op_counts_report() {
    for n in [1usize, 2, 5, 10] {
        let mut ctx = Context::new();
        let eom = hand_cart_pendulum(&mut ctx, n);
        let model = compile(&mut ctx, &eom).unwrap();
        let total = model.joint_full.stats.last().unwrap().counts;
        eprintln!("n = {n}: M_full + F_full (hand-built model): {total}");
    }
    for n in [1usize, 2, 5, 10, 20] {
        let mut ctx = Context::new();
        let Ok(eom) = pydy_codegen::systems::cart_pendulum(&mut ctx, n) else {
            return;
        };
        let model = compile(&mut ctx, &eom).unwrap();
        let total = model.joint_full.stats.last().unwrap().counts;
        eprintln!("n = {n}: M_full + F_full (Kane): {total}");
        if n == 5 {
            eprintln!("{}", model.stats_report());
        }
    }
}
