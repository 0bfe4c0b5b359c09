//! Every command works on every shipped general model, through the binary:
//!
//! * `simulate` (2 s, JSON) runs and every state is finite; every model also animates (a
//!   GIF) and writes the viewer, from its `[visual]` section or the default drawing;
//! * `lqr` designs a gain for every model with inputs (constrained ones in their independent
//!   states), with a closed-loop spectrum in the open left half-plane, or, where the
//!   independent states have uncontrollable marginal modes (the Whipple bicycle's yaw and
//!   wheel speed with every independent state designed in; the two-wheeled cart's zero and
//!   undamped ±2.3i modes, which its inputs do not reach), says it cannot in one line with
//!   exit code 1; models without inputs are refused with exit code 2;
//! * `report` writes a page for the rolling disc (no inputs) and for the 3D gimbal (Z-X-Y
//!   body with products of inertia, three torque inputs);
//! * `eval` reproduces the SymPy reference of the public examples (the rolling disc, the
//!   seed written out) at 1e-12 on M_full and F_full.

mod common;

use serde_json::Value;
use std::path::{Path, PathBuf};

fn models() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .filter(|p| {
            // General files only (the [system] shorthand pendulums have their own tests).
            !std::fs::read_to_string(p).unwrap().contains("[system]")
        })
        .collect();
    out.sort();
    out
}

#[test]
fn every_general_model_simulates_and_draws() {
    let models = models();
    assert!(models.len() >= 14, "{models:?}");
    for m in &models {
        let dir = common::Scratch::new("gen-sim");
        let js = dir.path().join("run.json");
        let gif = dir.path().join("run.gif");
        let html = dir.path().join("run.html");
        let args = [
            "simulate",
            m.to_str().unwrap(),
            "--t-end",
            "2",
            "--points",
            "101",
            "--json",
            js.to_str().unwrap(),
            "--animate",
            gif.to_str().unwrap(),
            "--html",
            html.to_str().unwrap(),
        ];
        let r = common::run(&args, "");
        assert_eq!(r.code, 0, "{}: {}", m.display(), r.stderr);
        let out = common::json(&std::fs::read_to_string(&js).unwrap());
        let x = out["x"].as_array().unwrap();
        assert_eq!(x.len(), 101, "{}", m.display());
        assert!(
            x.iter()
                .flat_map(|row| row.as_array().unwrap())
                .all(|v| v.as_f64().is_some_and(f64::is_finite)),
            "{}: non-finite state",
            m.display()
        );
        let bytes = std::fs::read(&gif).unwrap();
        assert!(bytes.starts_with(b"GIF89a"), "{}", m.display());
        assert!(std::fs::read_to_string(&html).unwrap().contains("<canvas"));
    }
}

#[test]
fn lqr_where_the_model_has_inputs() {
    for m in models() {
        let text = std::fs::read_to_string(&m).unwrap();
        let r = common::run(&["lqr", m.to_str().unwrap()], "");
        let inputs = text.contains("[inputs]");
        // No stabilizing gain over all independent states: the bicycle's yaw and wheel speed
        // are uncontrollable zero eigenvalues (whipple_bicycle_balance designs in four), the
        // cart's undamped modes are not reached by its inputs, and the collar's torque does
        // not reach its undamped vertical spring mode (A's z rows are independent of B).
        if m.ends_with("whipple_bicycle.toml")
            || m.ends_with("two_wheeled_cart_incline.toml")
            || m.ends_with("joints_cylindrical_collar.toml")
        {
            assert_eq!(r.code, 1, "{}: {} {}", m.display(), r.stdout, r.stderr);
            assert!(r.stderr.lines().count() == 1, "{}", r.stderr);
        } else if inputs {
            assert_eq!(r.code, 0, "{}: {}", m.display(), r.stderr);
            let d = common::json(&r.stdout);
            let re = d["closed_loop_poles"]["re"].as_array().unwrap();
            assert!(
                re.iter().all(|v| v.as_f64().unwrap() < 0.0),
                "{}: closed loop not stable: {re:?}",
                m.display()
            );
        } else {
            assert_eq!(r.code, 2, "{}: {} {}", m.display(), r.stdout, r.stderr);
            assert!(r.stderr.lines().count() == 1, "{}", r.stderr);
        }
    }
}

#[test]
fn report_on_the_rolling_disc_and_the_gimbal() {
    for stem in ["rolling_disc", "gimbal_zxy"] {
        let dir = common::Scratch::new("gen-report");
        let m = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("models/{stem}.toml"));
        let out = dir.path().join("r");
        let r = common::run(
            &["report", m.to_str().unwrap(), "-o", out.to_str().unwrap()],
            "",
        );
        assert_eq!(r.code, 0, "{stem}: {}", r.stderr);
        let page = std::fs::read_to_string(out.join("index.html")).unwrap();
        assert!(page.contains(stem), "{stem}");
        assert!(page.contains("Eigenvalues of A"), "{stem}");
        assert!(out.join("open_loop.gif").is_file(), "{stem}");
    }
}

/// A model whose LQR gain does not exist (`(A, B)` not stabilizable): `lqr` fails with exit
/// 1 and the reason, while `report` writes the whole page with the reason in its control
/// section (a finding, not bad input), no `lqr.json`, and exit 0 with a note.
#[test]
fn report_states_an_lqr_design_that_fails() {
    let dir = common::Scratch::new("gen-report-lqr");
    let m = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/models/not_stabilizable.toml");
    let m = m.to_str().unwrap();
    let r = common::run(&["lqr", m], "");
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(r.stderr.contains("no stabilizing solution"), "{}", r.stderr);
    let out = dir.path().join("r");
    let r = common::run(&["report", m, "-o", out.to_str().unwrap()], "");
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stderr
            .contains("note: LQR design for not_stabilizable failed"),
        "{}",
        r.stderr
    );
    let page = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(
        page.contains("<h2>Control</h2><p class=\"bad\">LQR design for not_stabilizable failed: no stabilizing solution"),
        "{page}"
    );
    assert!(page.contains("Eigenvalues of A"));
    assert!(out.join("open_loop.gif").is_file());
    assert!(!out.join("lqr.json").exists());
}

#[test]
fn eval_reproduces_the_public_examples() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for stem in ["rolling_disc", "cart_pendulum_2_general"] {
        let reference = common::json(
            &std::fs::read_to_string(root.join(format!("tests/data/models/{stem}.reference.json")))
                .unwrap(),
        );
        let cases: Vec<Value> = reference["cases"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| serde_json::json!({"q": c["q"], "u": c["u"], "r": c["r"], "t": c["t"]}))
            .collect();
        let input = serde_json::json!({ "cases": cases }).to_string();
        let m = root.join(format!("models/{stem}.toml"));
        let r = common::run(&["eval", m.to_str().unwrap()], &input);
        assert_eq!(r.code, 0, "{stem}: {}", r.stderr);
        let out = common::json(&r.stdout);
        for (ours, theirs) in out["cases"]
            .as_array()
            .unwrap()
            .iter()
            .zip(reference["cases"].as_array().unwrap())
        {
            for key in ["mass_matrix_full", "forcing_full", "mass_matrix", "forcing"] {
                let (a, b) = (common::flat(&ours[key]), common::flat(&theirs[key]));
                let scale = b.iter().fold(1e-300f64, |m, x| m.max(x.abs()));
                let err = a
                    .iter()
                    .zip(&b)
                    .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
                    / scale;
                // The reference README's tolerance: relative 1e-12.
                assert!(err < 1e-12, "{stem}: {key} differs by {err:e}");
            }
        }
    }
}
