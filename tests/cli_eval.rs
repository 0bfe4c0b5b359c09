//! `pydy-gen eval` against SymPy: every case of tests/data/reference_public.json (n = 1..8).
//!
//! Tolerances are the reference README's: relative 1e-12 on M_full, F_full, M, F and the
//! Jacobians of F_full (judged against the size of each reference matrix, so entries that
//! cancel to ~0 are measured on the matrix's scale), and 1e-11 on xdot scaled by
//! max(1, |xdot|_inf), since the solve amplifies rounding by cond(M_full) (up to ~1.7e3 here).

mod common;

use common::run;
use serde_json::{Value, json};
use std::collections::BTreeMap;

fn reference() -> Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/reference_public.json"
    );
    serde_json::from_str(&std::fs::read_to_string(path).expect("reference data")).unwrap()
}

fn shape(v: &Value) -> (usize, usize) {
    let rows = v.as_array().unwrap();
    match rows.first() {
        Some(Value::Array(r)) => (rows.len(), r.len()),
        _ => (rows.len(), 1),
    }
}

/// max |a - b| / max |b| (the reference's scale).
fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-300);
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

fn eval(n: usize, input: &Value) -> Value {
    let r = run(&["eval", "--links", &n.to_string()], &input.to_string());
    assert_eq!(r.code, 0, "eval --links {n} failed: {}", r.stderr);
    assert!(r.stderr.is_empty(), "{}", r.stderr);
    serde_json::from_str(&r.stdout).expect("eval output is JSON")
}

#[test]
fn eval_matches_sympy_on_every_reference_case() {
    let data = reference();
    let mut by_n: BTreeMap<usize, Vec<&Value>> = BTreeMap::new();
    for c in data["cases"].as_array().unwrap() {
        by_n.entry(c["n"].as_u64().unwrap() as usize)
            .or_default()
            .push(c);
    }
    let mut checked = 0;
    for (&n, cases) in &by_n {
        let input = json!({
            "cases": cases.iter().map(|c| json!({
                "params": c["params"],
                "q": c["q"],
                "u": c["u"],
                "r": [c["f"]],
                "t": 0.0,
            })).collect::<Vec<_>>()
        });
        let out = eval(n, &input);
        let got = out["cases"].as_array().unwrap();
        assert_eq!(got.len(), cases.len());
        let nx = 2 * (n + 1);
        for (g, c) in got.iter().zip(cases) {
            let idx = &c["index"];
            for (ours, theirs, tol) in [
                ("mass_matrix", "M", 1e-12),
                ("forcing", "F", 1e-12),
                ("mass_matrix_full", "M_full", 1e-12),
                ("forcing_full", "F_full", 1e-12),
                ("forcing_full_jacobian_x", "dF_full_dx", 1e-12),
                ("forcing_full_jacobian_r", "dF_full_df", 1e-12),
            ] {
                let e = rel_err(&common::flat(&g[ours]), &common::flat(&c[theirs]));
                assert!(e <= tol, "n={n} case {idx} {ours}: relative error {e:e}");
            }
            assert_eq!(shape(&g["mass_matrix"]), (n + 1, n + 1));
            assert_eq!(shape(&g["mass_matrix_full"]), (nx, nx));
            assert_eq!(shape(&g["forcing_full_jacobian_x"]), (nx, nx));
            assert_eq!(
                shape(&g["forcing_full_jacobian_r"]),
                (nx, 1),
                "NX rows by NR columns"
            );
            let xd = common::flat(&g["xdot"]);
            let xr = common::flat(&c["xdot"]);
            let scale = xr.iter().fold(1.0f64, |m, x| m.max(x.abs()));
            let e = xd
                .iter()
                .zip(&xr)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
                / scale;
            assert!(e <= 1e-11, "n={n} case {idx} xdot: scaled error {e:e}");
            checked += 1;
        }
    }
    assert_eq!(checked, 40, "the reference has 40 cases");
}

#[test]
fn omitted_parameters_take_the_models_defaults() {
    let q = [0.1, 1.2, 1.4];
    let u = [0.3, -0.2, 0.5];
    let seed = pydy_codegen::systems::cart_pendulum::model(2);
    let names = seed.parameter_names();
    let values = seed.parameters();
    let all: serde_json::Map<String, Value> = names
        .iter()
        .zip(&values)
        .map(|(k, v)| (k.clone(), json!(v)))
        .collect();
    let explicit = eval(
        2,
        &json!({"cases": [{"params": all, "q": q, "u": u, "r": [0.25], "t": 0.0}]}),
    );
    let implicit = eval(2, &json!({"cases": [{"q": q, "u": u, "r": [0.25]}]}));
    assert_eq!(explicit, implicit);
    // Overriding one parameter changes the result and only through that parameter.
    let heavier = eval(
        2,
        &json!({"cases": [{"params": {"m0": 1.0}, "q": q, "u": u, "r": [0.25]}]}),
    );
    assert_ne!(heavier, implicit);
    let m = &heavier["cases"][0]["mass_matrix"];
    let m_seed = &implicit["cases"][0]["mass_matrix"];
    assert_eq!(m[1], m_seed[1]);
    // `r` defaults to zeros
    let zero_r = eval(2, &json!({"cases": [{"q": q, "u": u, "r": [0.0]}]}));
    let no_r = eval(2, &json!({"cases": [{"q": q, "u": u}]}));
    assert_eq!(zero_r, no_r);
}

#[test]
fn eval_through_a_model_file_uses_its_parameters() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/models/cart_pendulum_5.toml");
    let input = json!({"cases": [{"q": [0.0, 1.0, 1.1, 1.2, 1.3, 1.4], "u": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "r": [0.0]}]});
    let r = run(&["eval", path], &input.to_string());
    assert_eq!(r.code, 0, "{}", r.stderr);
    let from_file: Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(
        from_file,
        eval(5, &input),
        "the seed model file is the seed"
    );
}

#[test]
fn empty_case_list_gives_an_empty_result() {
    assert_eq!(eval(1, &json!({"cases": []})), json!({"cases": []}));
}

#[test]
fn eom_prints_every_format() {
    for (fmt, needles) in [
        (
            "text",
            &[
                "fr[0] = f",
                "frstar[1] =",
                "mass_matrix[1][1] =",
                "forcing[1] =",
            ][..],
        ),
        (
            "sympy",
            &[
                "from sympy import *",
                "symbols('q0 q1 u0 u1 f', cls=Function)",
                "fr = Matrix([",
            ][..],
        ),
        (
            "latex",
            &[
                "\\begin{bmatrix}",
                "\\cos{\\left(q_{1} \\right)}",
                "F_r^* =",
            ][..],
        ),
    ] {
        let r = run(&["eom", "--links", "1", "--format", fmt], "");
        assert_eq!(r.code, 0, "{}", r.stderr);
        for n in needles {
            assert!(
                r.stdout.contains(n),
                "--format {fmt}: missing {n:?} in\n{}",
                r.stdout
            );
        }
    }
    let r = run(
        &[
            "eom",
            concat!(env!("CARGO_MANIFEST_DIR"), "/models/cart_pendulum_2.toml"),
        ],
        "",
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("mass_matrix[2][2] ="));
}

#[test]
fn help_explains_every_subcommand() {
    for sub in [
        &[][..],
        &["eom"],
        &["eval"],
        &["simulate"],
        &["lqr"],
        &["report"],
        &["stats"],
    ] {
        let mut args: Vec<&str> = sub.to_vec();
        args.push("--help");
        let r = run(&args, "");
        assert_eq!(r.code, 0, "{args:?}: {}", r.stderr);
        assert!(
            r.stdout.contains("Example"),
            "{args:?} --help has no example:\n{}",
            r.stdout
        );
        assert!(r.stdout.contains("--links"), "{args:?}");
    }
    let r = run(&["--version"], "");
    assert_eq!(r.code, 0);
    assert!(r.stdout.starts_with("pydy-gen "));
}

/// `eom --format sympy` is a script SymPy runs; its matrices have the right shapes and its
/// mass matrix is symmetric. Needs python3 with SymPy: a failure under `CI=true` without it,
/// locally a skip with a message.
#[test]
fn eom_sympy_format_runs_in_sympy() {
    let have = std::process::Command::new("python3")
        .args(["-c", "import sympy"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !have {
        common::skip_or_fail_under_ci(
            "eom_sympy_format_runs_in_sympy",
            "python3 with sympy is not installed (pip install sympy==1.14.0)",
        );
        return;
    }
    let r = run(&["eom", "--links", "2", "--format", "sympy"], "");
    assert_eq!(r.code, 0, "{}", r.stderr);
    let dir = common::Scratch::new("sympy");
    let script = dir.path().join("eom.py");
    std::fs::write(
        &script,
        format!(
            "{}\nassert mass_matrix.shape == (3, 3) and forcing.shape == (3, 1)\n\
             assert fr.shape == (3, 1) and frstar.shape == (3, 1)\n\
             assert simplify(mass_matrix - mass_matrix.T) == zeros(3, 3)\nprint('ok')\n",
            r.stdout
        ),
    )
    .unwrap();
    let out = std::process::Command::new("python3")
        .arg(&script)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(String::from_utf8_lossy(&out.stdout).trim(), "ok");
}

/// A model file's `[parameters]` are the defaults `eval` uses.
#[test]
fn model_file_parameters_are_the_defaults() {
    let dir = common::Scratch::new("params");
    let path = dir.path().join("heavy.toml");
    std::fs::write(
        &path,
        "name = \"heavy\"\n[system]\nkind = \"cart_pendulum\"\nlinks = 2\n\
         [parameters]\ng = 3.5\nm = [1.0, 2.0, 3.0]\nl = [0.5, 0.25]\n",
    )
    .unwrap();
    let q = json!([0.1, 0.7, -0.4]);
    let u = json!([0.2, 0.3, -0.1]);
    let r = run(
        &["eval", path.to_str().unwrap()],
        &json!({"cases": [{"q": q, "u": u}]}).to_string(),
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let from_file: Value = serde_json::from_str(&r.stdout).unwrap();
    let params = json!({"g": 3.5, "m0": 1.0, "m1": 2.0, "m2": 3.0, "l0": 0.5, "l1": 0.25});
    let explicit = eval(2, &json!({"cases": [{"params": params, "q": q, "u": u}]}));
    assert_eq!(from_file, explicit);
}
