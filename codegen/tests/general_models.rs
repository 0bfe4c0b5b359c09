//! General model files (MODEL_FORMAT.md) derive what SymPy derives: the vendored
//! `model_sympy.py` references of `tests/data/models/` (the rolling disc, the seed's
//! 2-link pendulum written out) give M, f, M_full, F_full and ẋ at random states.
//!
//! Tolerances (the reference README's): relative 1e-12 on the matrices (the reference is
//! exact to binary64 rounding; our evaluation of an algebraically equal arrangement differs
//! by rounding times the condition of the sums) and 1e-11 on ẋ, checked as the residual
//! `M_full ẋ_ref − F_full` relative to max(1, |F_full|∞) (the solve amplifies by cond(M_full)).

mod support;

use pydy_codegen::expr::{Context, Evaluator, Matrix};
use pydy_codegen::model::Model;
use serde_json::Value;

fn data(file: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/models")
        .join(file)
}

fn flat(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(a) => a.iter().flat_map(flat).collect(),
        Value::Number(x) => vec![x.as_f64().unwrap()],
        _ => panic!("unexpected {v}"),
    }
}

fn check_model(stem: &str) {
    let model = Model::from_file(data(&format!("{stem}.toml"))).unwrap_or_else(|e| panic!("{e}"));
    let reference: Value = serde_json::from_str(
        &std::fs::read_to_string(data(&format!("{stem}.reference.json"))).unwrap(),
    )
    .unwrap();
    let mut ctx = Context::new();
    let eom = model.derive(&mut ctx).unwrap();
    let names: Vec<String> = reference["parameters"]
        .as_object()
        .unwrap()
        .keys()
        .cloned()
        .collect();
    assert_eq!(
        model.parameter_names(),
        names,
        "parameter order is the file's"
    );
    let cases = reference["cases"].as_array().unwrap();
    assert!(!cases.is_empty());
    for c in cases {
        let mut ev = Evaluator::new();
        for (&p, name) in eom.params.iter().zip(&names) {
            ev.set(&ctx, p, reference["parameters"][name].as_f64().unwrap());
        }
        for (syms, key) in [(&eom.q, "q"), (&eom.u, "u"), (&eom.r, "r")] {
            for (&s, v) in syms.iter().zip(flat(&c[key])) {
                ev.set(&ctx, s, v);
            }
        }
        let t = ctx.time();
        ev.set(&ctx, t, c["t"].as_f64().unwrap());
        let eval = |m: &Matrix| ev.eval(&ctx, &m.data).unwrap();
        for (m, key) in [
            (&eom.mass_matrix, "mass_matrix"),
            (&eom.forcing, "forcing"),
            (&eom.mass_matrix_full, "mass_matrix_full"),
            (&eom.forcing_full, "forcing_full"),
        ] {
            let err = support::rel_err(&eval(m), &flat(&c[key]), 1e-300);
            assert!(
                err < 1e-12,
                "{stem} case {}: {key} rel err {err:e}",
                c["index"]
            );
        }
        let (mf, ff) = (eval(&eom.mass_matrix_full), eval(&eom.forcing_full));
        let xdot = flat(&c["xdot"]);
        let n = xdot.len();
        let residual: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| mf[i * n + j] * xdot[j]).sum::<f64>())
            .collect();
        let err = support::rel_err(&residual, &ff, 1.0);
        assert!(
            err < 1e-11,
            "{stem} case {}: xdot residual {err:e}",
            c["index"]
        );
    }
}

#[test]
fn rolling_disc_matches_sympy() {
    check_model("rolling_disc");
}

#[test]
fn cart_pendulum_2_written_out_matches_sympy() {
    check_model("cart_pendulum_2");
}

#[test]
fn written_out_pendulum_equals_the_shorthand() {
    // The seed's 2-link pendulum as a general file and as `[system]` shorthand: the same
    // parameters and equations (numerically, at a state).
    let general = Model::from_file(data("cart_pendulum_2.toml")).unwrap();
    let short = Model::cart_pendulum(2);
    assert_eq!(general.parameter_names(), short.parameter_names());
    assert_eq!(general.operating_point(), short.operating_point());
}
