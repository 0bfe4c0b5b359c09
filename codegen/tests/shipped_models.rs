//! Every model file shipped in `models/` derives what SymPy derives: the vendored
//! `model_sympy.py` references (`tests/data/models/<name>.reference.json`, made by
//! `tools/make_model_refs.sh`) at random consistent states.
//!
//! * Unconstrained models: M, f, M_full and F_full equal the reference to relative 1e-12
//!   (the reference is exact to binary64 rounding; an algebraically equal arrangement
//!   differs by rounding times the condition of its sums), and ẋ_ref satisfies
//!   `M_full ẋ_ref = F_full` to 1e-11 relative to max(1, |F_full|∞) (the reference README's
//!   tolerance for ẋ, which the solve amplifies by cond(M_full)).
//! * Constrained models: M and f are unique only up to row scaling (`docs/model-format.md`), so
//!   the check is the solution: `M_full ẋ_ref = F_full` to 1e-11, which covers both the
//!   kinematic rows and `M u̇_ref = f`; and the configuration and velocity residuals (SymPy's
//!   values at the same state, ~1e-30 there) are below 1e-12 in ours.

use pydy_codegen::expr::{Context, Evaluator, ExprId, Matrix};
use pydy_codegen::model::Model;
use serde_json::Value;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn flat(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(a) => a.iter().flat_map(flat).collect(),
        Value::Number(x) => vec![x.as_f64().unwrap()],
        _ => panic!("unexpected {v}"),
    }
}

fn rel_err(a: &[f64], b: &[f64], floor: f64) -> f64 {
    assert_eq!(a.len(), b.len(), "lengths");
    let scale = b.iter().fold(floor, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0, |m, (x, y)| m.max((x - y).abs() / scale))
}

/// The shipped models that have a reference.
fn shipped() -> Vec<String> {
    let mut out: Vec<String> = std::fs::read_dir(root().join("models"))
        .unwrap()
        .filter_map(|e| {
            let p = e.ok()?.path();
            let stem = p.file_stem()?.to_str()?.to_string();
            (p.extension()? == "toml"
                && root()
                    .join(format!("tests/data/models/{stem}.reference.json"))
                    .exists())
            .then_some(stem)
        })
        .collect();
    out.sort();
    out
}

fn check(stem: &str) {
    check_at(
        &root().join(format!("models/{stem}.toml")),
        &root().join(format!("tests/data/models/{stem}.reference.json")),
        stem,
    );
}

fn check_at(toml: &std::path::Path, json: &std::path::Path, stem: &str) {
    let model = Model::from_file(toml).unwrap_or_else(|e| panic!("{e}"));
    let text = std::fs::read_to_string(json).unwrap();
    let reference: Value = serde_json::from_str(&text).unwrap();
    let mut ctx = Context::new();
    let eom = model
        .derive(&mut ctx)
        .unwrap_or_else(|e| panic!("{stem}: {e}"));
    // serde_json's map is sorted by key, so the reference's file order is not visible here:
    // compare the names as sets and look the values up by name.
    let names = model.parameter_names();
    let mut sorted = names.clone();
    sorted.sort();
    let ref_names: Vec<String> = reference["parameters"]
        .as_object()
        .unwrap()
        .keys()
        .cloned()
        .collect();
    assert_eq!(sorted, ref_names, "{stem}: parameter names");
    let constrained = !eom.constraints.is_empty();
    let cases = reference["cases"].as_array().unwrap();
    assert!(!cases.is_empty());
    for c in cases {
        let mut ev = Evaluator::new();
        for (&p, name) in eom.params.iter().zip(&names) {
            ev.set(&ctx, p, reference["parameters"][name].as_f64().unwrap());
        }
        for (syms, key) in [(&eom.q, "q"), (&eom.u, "u"), (&eom.r, "r")] {
            let vals = flat(&c[key]);
            assert_eq!(syms.len(), vals.len(), "{stem}: {key}");
            for (&s, v) in syms.iter().zip(vals) {
                ev.set(&ctx, s, v);
            }
        }
        let t = ctx.time();
        ev.set(&ctx, t, c["t"].as_f64().unwrap());
        let eval = |e: &[ExprId]| ev.eval(&ctx, e).unwrap();
        let ix = c["index"].clone();
        if !constrained {
            for (m, key) in [
                (&eom.mass_matrix, "mass_matrix"),
                (&eom.forcing, "forcing"),
                (&eom.mass_matrix_full, "mass_matrix_full"),
                (&eom.forcing_full, "forcing_full"),
            ] {
                let m: &Matrix = m;
                let err = rel_err(&eval(&m.data), &flat(&c[key]), 1e-300);
                assert!(err < 1e-12, "{stem} case {ix}: {key} rel err {err:e}");
            }
        }
        let (mf, ff) = (
            eval(&eom.mass_matrix_full.data),
            eval(&eom.forcing_full.data),
        );
        let xdot = flat(&c["xdot"]);
        let n = xdot.len();
        let residual: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| mf[i * n + j] * xdot[j]).sum::<f64>())
            .collect();
        let err = rel_err(&residual, &ff, 1.0);
        assert!(
            err < 1e-11,
            "{stem} case {ix}: M_full xdot_ref - F_full: {err:e}"
        );
        if constrained {
            for (exprs, key) in [
                (&eom.constraints.configuration, "configuration_residual"),
                (&eom.constraints.velocity, "velocity_residual"),
            ] {
                let v = eval(exprs);
                let worst = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                assert!(worst < 1e-12, "{stem} case {ix}: {key} {v:?}");
                if let Some(r) = c.get(key) {
                    assert_eq!(flat(r).len(), v.len(), "{stem}: {key} count");
                }
            }
        }
    }
}

#[test]
fn every_shipped_model_matches_sympy() {
    let models = shipped();
    assert!(models.len() >= 12, "models with references: {models:?}");
    let mut failures = Vec::new();
    for m in &models {
        if let Err(e) = std::panic::catch_unwind(|| check(m)) {
            let msg = e
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            failures.push(format!("{m}: {msg}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
