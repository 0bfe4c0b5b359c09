//! The side-by-side anchor's premise: Pinocchio and MuJoCo compute the same dynamics as we
//! do on the seed's chain, so timing them beside our `rhs` (benches/compare/anchor.sh)
//! compares equal work.
//!
//! For n = 1, 3, 10 links at random states, random parameters (each seed value scaled by a
//! factor in [0.5, 2], so a mass or length in the wrong place shows) and a random cart
//! force, our interpreter (the programs the generated crate compiles) gives `u̇` from `rhs`
//! and `∂ẋ/∂x = M_full⁻¹ (∂F_full/∂x − ∂(M_full v)/∂x |_{v = ẋ})` from the contract
//! functions (`pydy_runtime::linearize`); benches/compare/anchor_check.py converts them to
//! Pinocchio's and MuJoCo's relative joint angles and compares with Pinocchio's `aba` and
//! `computeABADerivatives` and MuJoCo's `mj_forward`, to the forward-error bound of a
//! backward-stable solve, `8 (n + 1) κ∞(M) ε` relative (justified in the script).
//!
//! Needs python3 with `pin` and `mujoco` (pip): a failure under `CI=true` without them,
//! locally a skip.

mod common;

use pydy::InterpretedModel;
use pydy::codegen::expr::Context;
use pydy::codegen::systems::{cart_pendulum, seed_parameters};
use pydy::codegen::{FnKind, compile_only};
use serde_json::json;
use std::path::Path;
use std::process::Command;

fn have_engines() -> bool {
    let ok = Command::new("python3")
        .args(["-c", "import numpy, pinocchio, mujoco"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        common::skip_or_fail_under_ci(
            "anchor_check",
            "python3 with numpy, pinocchio and mujoco is not installed (pip install pin mujoco)",
        );
    }
    ok
}

/// A small deterministic generator in [0, 1).
fn uniform(state: &mut u64) -> f64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    (*state >> 11) as f64 / (1u64 << 53) as f64
}

/// Our `u̇`, `M` and `∂ẋ/∂x` at three random states of the `n`-link seed, as JSON cases.
fn our_cases(n: usize, rng: &mut u64) -> Vec<serde_json::Value> {
    let mut ctx = Context::new();
    let eom = cart_pendulum(&mut ctx, n).unwrap();
    let kinds = [
        FnKind::MassMatrix,
        FnKind::MassMatrixFull,
        FnKind::ForcingFull,
        FnKind::ForcingFullJacobianX,
        FnKind::ForcingFullJacobianR,
        FnKind::MassMatrixFullTimesJacobianX,
        FnKind::Rhs,
    ];
    let model = InterpretedModel::new(compile_only(&mut ctx, &eom, &kinds).unwrap());
    let m = model.model();
    let (nq, nx) = (m.nq(), m.nx());
    let pi = std::f64::consts::PI;
    let v0 = vec![0.0; nx];
    (0..3)
        .map(|_| {
            let p: Vec<f64> = seed_parameters(n)
                .iter()
                .map(|v| v * (0.5 + 1.5 * uniform(rng)))
                .collect();
            let x: Vec<f64> = (0..nx)
                .map(|i| match i {
                    0 => 2.0 * uniform(rng) - 1.0,
                    i if i < nq => pi * (2.0 * uniform(rng) - 1.0),
                    _ => 4.0 * uniform(rng) - 2.0,
                })
                .collect();
            let f = 2.0 * uniform(rng) - 1.0;
            let r = [f];
            let xdot = m.eval(FnKind::Rhs, &x, &r, 0.0, &p, &v0).unwrap();
            let mass = m.eval(FnKind::MassMatrix, &x, &r, 0.0, &p, &v0).unwrap();
            let lin = pydy::runtime::linearize::linearize(&model, &x, &r, 0.0, &p).unwrap();
            let rows = |v: &[f64], k: usize| v.chunks(k).map(<[f64]>::to_vec).collect::<Vec<_>>();
            let jac: Vec<Vec<f64>> = (0..nx)
                .map(|i| (0..nx).map(|j| lin.a[(i, j)]).collect())
                .collect();
            json!({
                "n": n, "params": p, "q": &x[..nq], "u": &x[nq..], "f": f,
                "udot": &xdot[nq..], "mass_matrix": rows(&mass, nq),
                "jacobian_x": jac,
            })
        })
        .collect()
}

/// Our `u̇` equals Pinocchio's `aba` and MuJoCo's `mj_forward`, and our `∂ẋ/∂x` equals
/// Pinocchio's `computeABADerivatives`, at n = 1, 3, 10 (see the module docs).
#[test]
fn pinocchio_and_mujoco_compute_our_dynamics() {
    if !have_engines() {
        return;
    }
    let mut rng = 0x9E37_79B9_7F4A_7C15u64;
    let cases: Vec<_> = [1, 3, 10]
        .into_iter()
        .flat_map(|n| our_cases(n, &mut rng))
        .collect();
    let scratch = common::Scratch::new("anchor_check");
    let file = scratch.path().join("cases.json");
    std::fs::write(&file, json!({ "cases": cases }).to_string()).unwrap();
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/compare/anchor_check.py");
    let out = Command::new("python3")
        .arg(&script)
        .arg(&file)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    eprintln!("{stdout}");
    assert!(
        out.status.success(),
        "anchor_check.py failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Every case was checked against all three (the script prints one line each).
    assert_eq!(stdout.matches(" ok").count(), 3 * cases.len(), "{stdout}");
}
