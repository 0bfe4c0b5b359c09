//! Values printed by SymPy's own mechanics test suite (SymPy 1.14,
//! `sympy/physics/mechanics/tests/`), reproduced by the shipped model files through the CLI.
//! These are independent of `model_sympy.py`: SymPy's authors derived them by hand or with
//! other solvers.

mod common;

use serde_json::Value;

/// Run `pydy-gen args…` in a scratch directory holding `m.toml` = `text`; its stdout.
fn run_on(text: &str, args: &[&str], stdin: &str) -> Value {
    let dir = common::Scratch::new("suite");
    std::fs::write(dir.path().join("m.toml"), text).unwrap();
    let r = common::run_in(dir.path(), args, stdin);
    assert_eq!(r.code, 0, "{args:?}: {}", r.stderr);
    common::json(&r.stdout)
}

/// `test_linearize.py::test_linearize_rolling_disc_kane`: the non-minimal rolling disc
/// linearized about upright rolling (q2 = 0, yaw rate 0) with m = r = g = 1 has the exact
/// `A_sol` printed there, a function of the yaw angle q1 and the spin rate q3' (= u2 here).
/// Checked at q1 = 0 with SymPy's critical spin 1/√3 (the shipped operating point) and at
/// q1 = 0.7, q3' = 0.9. The entries are small integers, rationals and sin/cos: exact Jacobians
/// leave only rounding, so 1e-12 absolute.
#[test]
fn nonminimal_rolling_disc_is_sympys_exact_a() {
    let base = std::fs::read_to_string("models/rolling_disc_nonminimal.toml").unwrap();
    let op = "q = { q6 = \"-r\" }\nu = { u2 = \"1/sqrt(3)\" }";
    assert!(base.contains(op), "the shipped operating point changed");
    for (q1, w) in [(0.0f64, 1.0 / 3f64.sqrt()), (0.7, 0.9)] {
        let text = base.replace(
            op,
            &format!("q = {{ q6 = \"-r\", q1 = {q1} }}\nu = {{ u2 = {w} }}"),
        );
        let d = run_on(&text, &["linearize", "m.toml"], "");
        let names: Vec<&str> = d["states"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s.as_str().unwrap())
            .collect();
        assert_eq!(names, ["q1", "q2", "q3", "q4", "q5", "u1", "u2", "u3"]);
        let (s, c) = q1.sin_cos();
        let expected = [
            [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
            [0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0],
            [s * w, 0.0, 0.0, 0.0, 0.0, -s, -c, 0.0],
            [-c * w, 0.0, 0.0, 0.0, 0.0, c, -s, 0.0],
            [0.0, 0.8, 0.0, 0.0, 0.0, 0.0, 0.0, 1.2 * w],
            [0.0; 8],
            [0.0, 0.0, 0.0, 0.0, 0.0, -2.0 * w, 0.0, 0.0],
        ];
        let a = common::rows(&d["A"]);
        for (i, (got, want)) in a.iter().zip(&expected).enumerate() {
            for (j, (g, e)) in got.iter().zip(want).enumerate() {
                assert!(
                    (g - e).abs() < 1e-12,
                    "q1 = {q1}, q3' = {w}: A[{i}][{j}] = {g}, SymPy {e}"
                );
            }
        }
    }
}

/// `test_jointsmethod.py::test_four_bar_linkage_with_manual_constraints` prints SymPy's
/// numeric M and f at a consistent state (q, u satisfy the loop and its derivative). With
/// dependent speeds M and f are unique only up to row scaling (`docs/model-format.md`, constraints), so what
/// must agree is the motion `u̇ = M⁻¹ f`. SymPy's values carry 13–16 significant digits
/// and M's condition number is 470, so 1e-9 relative.
#[test]
fn four_bar_moves_as_sympys_numeric_m_and_f() {
    let m = nalgebra::Matrix3::new(
        3.452709815256506e+01,
        7.003948798374735e+00,
        -4.939690970641498e+00,
        -2.203792703880936e-14,
        2.071702479957077e-01,
        2.842917573033711e-01,
        -1.300000000000123e-01,
        -8.836934896046506e-03,
        1.864891330060847e-01,
    );
    let f = nalgebra::Vector3::new(-0.031211821321648, -0.00066022608181, 0.001813559741243);
    let udot_sympy = m.lu().solve(&f).expect("SymPy's M is regular");
    let text = std::fs::read_to_string("models/four_bar.toml").unwrap();
    let case = r#"{"cases": [{"params": {"l1": 0.13, "l2": 0.24, "l3": 0.21, "l4": 0.34, "rho": 997},
        "q": [2.1, 0.6655470375077588, 2.527408138024188],
        "u": [0.2, -0.17963733938852067, 0.1309060540601612], "r": [], "t": 0}]}"#;
    let d = run_on(&text, &["eval", "m.toml"], case);
    let r = &d["cases"][0];
    let xdot: Vec<f64> = r["xdot"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let udot = &xdot[3..];
    let scale = udot_sympy.amax();
    for (i, (g, e)) in udot.iter().zip(udot_sympy.iter()).enumerate() {
        assert!(
            (g - e).abs() <= 1e-9 * scale,
            "u{}' = {g}, SymPy {e}",
            i + 1
        );
    }
    for v in r["velocity_residual"].as_array().unwrap() {
        assert!(
            v.as_f64().unwrap().abs() < 1e-10,
            "the test's state is consistent: {v}"
        );
    }
}
