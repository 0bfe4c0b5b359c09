//! `pydy-gen eom --format sympy` is read back by SymPy exactly: every printed expression is
//! `sympify`'d (tests/python/check_eom_sympy.py) and its `mass_matrix` and `forcing` agree
//! with `pydy-gen eval` at random states to 1e-12 relative (the printed expressions are exact;
//! evaluated at 30 digits, only our f64 evaluation rounds, as in the reference tests).
//! Models: the seed (plain and CSE'd, which must be the same matrices exactly, with no Float
//! under Python's `exec`), the forced oscillator, the rolling disc, and the Whipple bicycle,
//! whose plain form is 139 MB and whose CSE'd form (chosen by `--cse auto`) must be small.
//!
//! Needs python3 with SymPy: a failure under `CI=true` without it, locally a skip.

mod common;

use common::{Scratch, json, run};
use pydy::codegen::model::Model;
use serde_json::json;
use std::path::Path;

fn have_sympy() -> bool {
    let ok = std::process::Command::new("python3")
        .args(["-c", "import sympy"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        common::skip_or_fail_under_ci(
            "cli_eom_sympy",
            "python3 with sympy is not installed (pip install sympy==1.14.0)",
        );
    }
    ok
}

/// A small deterministic generator in [-1, 1).
fn uniform(state: &mut u64) -> f64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    (*state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// Print `model` (given to the CLI as `source`) with `eom --format sympy extra…` into
/// `dir/name.py`, evaluate it with `eval` at three random states, and run the checker with
/// `flags`. Returns the script's size in bytes.
fn check(
    dir: &Path,
    model: &Model,
    source: &[&str],
    extra: &[&str],
    flags: &[&str],
    name: &str,
) -> usize {
    let mut args = vec!["eom"];
    args.extend_from_slice(source);
    args.extend_from_slice(&["--format", "sympy"]);
    args.extend_from_slice(extra);
    let r = run(&args, "");
    assert_eq!(r.code, 0, "{args:?}: {}", r.stderr);
    let script = dir.join(format!("{name}.py"));
    std::fs::write(&script, &r.stdout).unwrap();
    let (nq, nu, nr) = (model.nq(), model.nu(), model.nr());
    let mut state = 0x2545_F491_4F6C_DD1Du64 ^ name.len() as u64;
    let mut cases = Vec::new();
    for _ in 0..3 {
        let mut v = |n: usize| (0..n).map(|_| uniform(&mut state)).collect::<Vec<_>>();
        cases.push(json!({"q": v(nq), "u": v(nu), "r": v(nr), "t": 0.25}));
    }
    let mut ev = vec!["eval"];
    ev.extend_from_slice(source);
    let out = run(&ev, &json!({ "cases": cases }).to_string());
    assert_eq!(out.code, 0, "{}", out.stderr);
    let results = json(&out.stdout);
    let mut all = Vec::new();
    for (c, res) in cases.iter().zip(results["cases"].as_array().unwrap()) {
        let mut c = c.clone();
        c["params"] = json!(model.parameters());
        c["mass_matrix"] = res["mass_matrix"].clone();
        c["forcing"] = res["forcing"].clone();
        all.push(c);
    }
    let data = json!({
        "names": {
            "params": model.parameter_names(),
            "q": model.coordinate_names(),
            "u": model.speed_names(),
            "r": model.input_names(),
        },
        "cases": all,
    });
    let cases_path = dir.join(format!("{name}.json"));
    std::fs::write(&cases_path, data.to_string()).unwrap();
    let checker = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/python/check_eom_sympy.py"
    );
    let out = std::process::Command::new("python3")
        .arg(checker)
        .arg(&script)
        .arg(&cases_path)
        .args(flags)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{name}: {}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    r.stdout.len()
}

/// The seed at n = 2, plain and CSE'd: both read back to `eval`'s numbers, both run under
/// `exec` without a Float, and the CSE'd matrices are the plain ones exactly.
#[test]
fn seed_round_trips_plain_and_cse() {
    if !have_sympy() {
        return;
    }
    let dir = Scratch::new("eom-sympy-seed");
    let (m, src) = (
        pydy::codegen::systems::cart_pendulum::model(2),
        ["--links", "2"],
    );
    check(
        dir.path(),
        &m,
        &src,
        &["--cse", "never"],
        &["--exec"],
        "plain",
    );
    let plain = dir.path().join("plain.py");
    let plain = plain.to_str().unwrap();
    let flags = ["--same-as", plain];
    check(dir.path(), &m, &src, &["--cse", "always"], &flags, "cse");
}

/// Shipped models with rationals (`m*r**2/4`, `1/10`), inputs and constraints.
#[test]
fn shipped_models_round_trip() {
    if !have_sympy() {
        return;
    }
    let dir = Scratch::new("eom-sympy-models");
    for m in ["forced_oscillator", "rolling_disc", "parallel_axis"] {
        let path = format!("{}/models/{m}.toml", env!("CARGO_MANIFEST_DIR"));
        let model = Model::from_file(&path).unwrap();
        check(dir.path(), &model, &[&path], &[], &["--exec"], m);
    }
}

/// The Whipple bicycle: `--cse auto` picks the CSE'd form, which is small (the plain form
/// is 139 MB) and reads back to `eval`'s numbers.
#[test]
fn whipple_bicycle_round_trips_in_cse_form() {
    if !have_sympy() {
        return;
    }
    let dir = Scratch::new("eom-sympy-bicycle");
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/models/whipple_bicycle.toml");
    let model = Model::from_file(path).unwrap();
    let size = check(dir.path(), &model, &[path], &[], &[], "bicycle");
    let text = std::fs::read_to_string(dir.path().join("bicycle.py")).unwrap();
    assert!(text.contains("\nx0 = "), "not the CSE'd form");
    assert!(size < 4 << 20, "the CSE'd bicycle is {size} bytes");
}
