//! The IR interpreter against SymPy's reference values (n = 1..8), on the hand-written cart
//! pendulum of `support` and on `systems::cart_pendulum` (Kane's method), after every pass
//! of the pipeline, and the op counts the README quotes as upper bounds.
//!
//! Tolerances from the reference README: relative 1e-12 on `M_full`, `F_full`, `M`, `F` and
//! the Jacobians (relative to the largest entry of the matrix, since entries that are zero
//! in exact arithmetic carry rounding noise); 1e-11 on `ẋ`, scaled by `max(1, |ẋ|_∞)`.
//! The passes are exact in real arithmetic, so every intermediate program meets the same
//! tolerances as the final one.

mod support;

use pydy_codegen::derive_outputs;
use pydy_codegen::expr::{Context, Evaluator};
use pydy_codegen::ir::{Args, Program, interpret};
use pydy_codegen::mechanics::EquationsOfMotion;
use pydy_codegen::{FnKind, compile, compile_observed};
use support::*;

fn kane(ctx: &mut Context, n: usize) -> EquationsOfMotion {
    pydy_codegen::systems::cart_pendulum(ctx, n).expect("the n-link cart pendulum derives")
}

fn check_against_reference(make: &dyn Fn(&mut Context, usize) -> EquationsOfMotion) {
    let cases = reference_cases();
    for n in 1..=8 {
        let mut ctx = Context::new();
        let eom = make(&mut ctx, n);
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
    check_against_reference(&hand_cart_pendulum);
}

#[test]
fn mechanics_model_matches_reference() {
    check_against_reference(&kane);
}

/// `rel_err` of a program's first output against `want`, at one case.
fn program_error(p: &Program, args: &Args, want: &[f64], floor: f64) -> f64 {
    let got = interpret(p, args).swap_remove(0);
    rel_err(&got, want, floor)
}

#[test]
fn every_pass_preserves_values() {
    // Every intermediate program of every function (lowered, after each pass, and the
    // Jacobians from their differentiation on) is valid IR and meets the reference
    // tolerances: SymPy's values where the reference has them, and the DAG evaluator of the
    // symbolic Jacobian for `mass_matrix_full_times_jacobian_x`.
    let cases = reference_cases();
    let mut checked = 0usize;
    for n in 1..=8 {
        let mut ctx = Context::new();
        let eom = kane(&mut ctx, n);
        let mut stages: Vec<(FnKind, &'static str, Program)> = Vec::new();
        compile_observed(&mut ctx, &eom, &FnKind::ALL, &mut |k, s, p| {
            if let Err(e) = p.validate() {
                panic!("n = {n}: {} after {s}: invalid IR: {e}", k.name());
            }
            stages.push((k, s, p.clone()));
        })
        .expect("compiles");
        let o = derive_outputs(&mut ctx, &eom)
            .and_then(|o| o.with_symbolic_jacobians(&mut ctx))
            .expect("symbolic Jacobians");
        let mvj = o
            .mass_matrix_full_times_jacobian_x
            .as_ref()
            .expect("filled");
        for c in cases.iter().filter(|c| c.n == n) {
            let nq = o.q.len();
            let v: Vec<f64> = (0..c.x.len()).map(|i| 0.7 - 0.3 * i as f64).collect();
            let mut ev = Evaluator::new();
            for (&a, &x) in o.x().iter().zip(&c.x) {
                ev.set(&ctx, a, x);
            }
            for (&a, &x) in o.p.iter().zip(&c.p).chain(o.v.iter().zip(&v)) {
                ev.set(&ctx, a, x);
            }
            let mvj_want = ev.eval(&ctx, &mvj.data).expect("every atom set");
            let r = [c.f];
            let args = Args {
                q: &c.x[..nq],
                u: &c.x[nq..],
                r: &r,
                t: 0.0,
                p: &c.p,
                v: &v,
            };
            for (kind, stage, p) in &stages {
                let (want, tol, floor) = match kind {
                    FnKind::MassMatrix => (&c.m, 1e-12, 0.0),
                    FnKind::Forcing => (&c.forcing, 1e-12, 0.0),
                    FnKind::MassMatrixFull => (&c.m_full, 1e-12, 0.0),
                    FnKind::ForcingFull => (&c.f_full, 1e-12, 0.0),
                    FnKind::ForcingFullJacobianX => (&c.jx, 1e-12, 0.0),
                    FnKind::ForcingFullJacobianR => (&c.jr, 1e-12, 0.0),
                    FnKind::MassMatrixFullTimesJacobianX => (&mvj_want, 1e-12, 0.0),
                    FnKind::Rhs => (&c.xdot, 1e-11, 1.0),
                    // No SymPy reference for these (the seed has no constraints; its drawn
                    // points are checked against the model in the viz and CLI tests, its
                    // outputs (the energies) in tests/constraint_forces.rs).
                    FnKind::Outputs
                    | FnKind::OutputsAt
                    | FnKind::TotalEnergy
                    | FnKind::PointPositions
                    | FnKind::FrameOrientations
                    | FnKind::ConfigurationConstraints
                    | FnKind::ConfigurationConstraintsJacobianQ
                    | FnKind::VelocityConstraints
                    | FnKind::VelocityConstraintsJacobianQ
                    | FnKind::VelocityConstraintsJacobianU
                    // Checked against differences and the dense identity in order_n.rs.
                    | FnKind::RhsJacobianX
                    | FnKind::RhsJacobianR => continue,
                };
                // The first stages of `mass_matrix_full_times_jacobian_x` are `M_full v`,
                // before it is differentiated: checked against `M_full · v`.
                let mv;
                let want =
                    if *kind == FnKind::MassMatrixFullTimesJacobianX && p.outputs[0].cols == 1 {
                        let nx = c.x.len();
                        mv = (0..nx)
                            .map(|i| (0..nx).map(|j| c.m_full[i * nx + j] * v[j]).sum::<f64>())
                            .collect::<Vec<f64>>();
                        &mv
                    } else {
                        want
                    };
                let e = program_error(p, &args, want, floor);
                assert!(
                    e <= tol,
                    "n = {n}: {} after {stage}: error {e:e} > {tol:e}",
                    kind.name()
                );
                checked += 1;
            }
        }
    }
    // 8 functions, at least 12 stages each, on every reference case.
    assert!(checked >= cases.len() * 8 * 12, "only {checked} checks");
}

/// Final op counts of the joint `M_full + F_full` program of the Kane model: the README's
/// performance table quotes 184 / 569 / 1939 for n = 5 / 10 / 20; they may only go down.
#[test]
fn joint_full_op_counts_stay_within_the_readme() {
    for (n, bound) in [(5usize, 184usize), (10, 569), (20, 1939)] {
        let mut ctx = Context::new();
        let eom = kane(&mut ctx, n);
        let model = compile(&mut ctx, &eom).expect("compiles");
        let total = model.joint_full.stats.last().expect("stats").counts.total();
        assert!(
            total <= bound,
            "n = {n}: M_full + F_full takes {total} ops > {bound}"
        );
    }
}

/// Final op counts of `forcing_full_jacobian_x` (Kane model) for n = 5 / 10 / 20, as the
/// README quotes them ("Compiler scaling"; 515 / 2080 / 9285 when the Jacobian was taken on
/// the DAG); they may only go down.
const JACOBIAN_BOUNDS: [(usize, usize); 3] = [(5, 400), (10, 1335), (20, 4780)];

#[test]
fn jacobian_op_counts_stay_within_the_readme() {
    for (n, bound) in JACOBIAN_BOUNDS {
        let mut ctx = Context::new();
        let eom = kane(&mut ctx, n);
        let model = compile(&mut ctx, &eom).expect("compiles");
        let f = model
            .function(FnKind::ForcingFullJacobianX)
            .expect("generated");
        let total = f.stats.last().expect("stats").counts.total();
        assert!(
            total <= bound,
            "n = {n}: forcing_full_jacobian_x takes {total} ops > {bound}"
        );
    }
}
