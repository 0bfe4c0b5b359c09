//! The Python package `pydy_rs` (python/) end to end: built by maturin warning-free
//! (`RUSTFLAGS=-D warnings`) into a fresh virtual environment with sympy, pydy, numpy,
//! scipy and maturin, then tests/python/bridge_check.py compares it with PyDy itself:
//!
//! * SymPy's `n_link_pendulum_on_cart(n)`, n = 1..10, through `pydy_rs.generate_ode_function`
//!   against PyDy's `lambdify` generator, 5 random states each: ≤ 1e-12 (norm-wise relative
//!   to max(1, |ẋ|∞)). Both evaluate the same expressions in binary64 and solve the same
//!   `M_full ẋ = F_full` (numpy's LU vs our LDLᵀ/LU): the difference is rounding, amplified by
//!   the condition of `M_full`, well under 1e-12 for these states.
//! * PyDy's other forms and argument conventions (p a dict, r a function or a dict,
//!   `time_first`), `generate_ode_function(generator=pydy_rs.Generator)`, and PyDy's
//!   `System(kane).generate_ode_function(generator=pydy_rs.Generator)` (≤ 1e-12), and
//!   `System.integrate` with it (≤ 1e-6: odeint's default tolerance is 1.5e-8 and its step
//!   choice may differ on rhs values one ulp apart);
//! * `pydy_rs.compile(kane)`: `M_full`, `F_full`, `∂F/∂x`, `∂F/∂r`, `∂(M v)/∂x` against
//!   lambdified SymPy Jacobians (≤ 1e-12), `rhs_batch` equal to `rhs` bit for bit;
//! * every class of bad input raises ValueError naming the problem;
//! * the rhs's fast path (numpy arrays straight to the compiled rhs) and its checked path
//!   (lists, a float `r`, an int array, `p` a dict) give the same numbers bit for bit;
//! * `backend="native"`: the cargo-built module equals the interpreter (≤ 1e-13: the same
//!   programs; the native `rhs` uses the emitted solve) and a second compile of the same model
//!   loads from the cache without running cargo (`CARGO=/bin/false`); the generator's rhs on
//!   the native backend, by both paths, equals lambdify (≤ 1e-12, as above);
//! * the Whipple bicycle as SymPy's test_kane3 builds it (unsimplified `M_full`, `F_full`
//!   from `KanesMethod`), compiled by `pydy_rs.compile`, against `models/whipple_bicycle.toml`
//!   through the project's own derivation and interpreter, at states made consistent with the
//!   model's constraints (the two formulations scale the constraint rows differently, so they
//!   agree on the constraint manifold): ≤ 1e-12 relative (both evaluate in binary64 in a
//!   different operation order and solve a 10 × 10 unsymmetric system by LU, condition ~30
//!   at these states; measured 2.3e-14).
//!
//! Without python3, venv, pip or the network this is skipped locally and fails under CI=true.

mod common;

use common::skip_or_fail_under_ci;
use pydy::InterpretedModel;
use pydy::codegen::expr::Context;
use pydy::codegen::model::Model;
use pydy::runtime::System;
use pydy::runtime::constraints::{Consistency, make_consistent};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

const TEST: &str = "pydy_bridge";

/// Run a command; `Err` with its output if it cannot start or fails.
fn sh(cmd: &mut Command) -> Result<String, String> {
    let out = cmd
        .output()
        .map_err(|e| format!("cannot run {cmd:?}: {e}"))?;
    if out.status.success() {
        Ok(String::from_utf8_lossy(&out.stdout).into_owned())
    } else {
        Err(format!(
            "{cmd:?} failed ({}):\n{}\n{}",
            out.status,
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        ))
    }
}

/// A virtual environment (system site packages visible) with sympy, pydy, numpy, scipy and
/// its own maturin, or why there is none.
fn venv(dir: &Path) -> Result<PathBuf, String> {
    sh(Command::new("python3")
        .args(["-m", "venv", "--system-site-packages"])
        .arg(dir))?;
    let py = dir.join("bin/python");
    let pip = |packages: &[&str]| {
        let head = [
            "-m",
            "pip",
            "install",
            "--quiet",
            "--disable-pip-version-check",
        ];
        sh(Command::new(&py).args(head).args(packages))
    };
    pip(&["sympy==1.14.0", "pydy", "numpy", "scipy"])?;
    pip(&["--ignore-installed", "maturin"])?;
    Ok(py)
}

/// Build the package's wheel with maturin and install it into the environment.
fn install_package(py: &Path, work: &Path) -> Result<(), String> {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("python");
    let target = Path::new(env!("CARGO_TARGET_TMPDIR")).join("pydy-bridge");
    let wheels = work.join("wheels");
    sh(Command::new(py.with_file_name("maturin"))
        .args(["build", "--release", "--quiet", "-i"])
        .arg(py)
        .arg("-o")
        .arg(&wheels)
        .current_dir(&crate_dir)
        .env("CARGO_TARGET_DIR", &target)
        .env("RUSTFLAGS", "-D warnings")
        .env_remove("CARGO_ENCODED_RUSTFLAGS"))?;
    let wheel = std::fs::read_dir(&wheels)
        .map_err(|e| e.to_string())?
        .map(|e| e.unwrap().path())
        .find(|p| p.extension().is_some_and(|e| e == "whl"))
        .ok_or("maturin wrote no wheel")?;
    sh(Command::new(py)
        .args([
            "-m",
            "pip",
            "install",
            "--quiet",
            "--disable-pip-version-check",
        ])
        .args(["--no-deps", "--force-reinstall"])
        .arg(&wheel))?;
    Ok(())
}

/// Deterministic pseudo-random numbers in [-1, 1) (a 64-bit LCG).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// The shipped bicycle through our derivation and interpreter, and consistent states near
/// its operating point: `(model, system, states)`.
fn bicycle_states() -> (Model, InterpretedModel, Vec<Vec<f64>>) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/whipple_bicycle.toml");
    let model = Model::from_file(&path).unwrap();
    let mut ctx = Context::new();
    let eom = model.derive(&mut ctx).unwrap();
    let sys = InterpretedModel::new(pydy::codegen::compile(&mut ctx, &eom).unwrap());
    let p = model.parameters();
    let op = model.operating_point();
    let mut rng = Lcg(0xb1c7c1e);
    let r = vec![0.0; sys.nr()];
    let states = (0..4)
        .map(|_| {
            let mut x: Vec<f64> =
                op.q.iter()
                    .chain(&op.u)
                    .map(|v| v + 0.3 * rng.next())
                    .collect();
            make_consistent(&sys, &mut x, &r, 0.0, &p, &Consistency::default()).unwrap();
            x
        })
        .collect();
    (model, sys, states)
}

fn floats(v: &Value) -> Vec<f64> {
    serde_json::from_value(v.clone()).unwrap()
}

fn strip_t(v: &Value) -> Vec<String> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap().trim_end_matches("(t)").to_string())
        .collect()
}

fn assert_small(what: &str, v: &Value, tol: f64) {
    let v = v.as_f64().unwrap_or_else(|| panic!("{what}: {v}"));
    assert!(v <= tol, "{what}: {v:e} > {tol:e}");
}

#[test]
fn pydy_rs_package_agrees_with_pydy_and_the_shipped_bicycle() {
    let started = Instant::now();
    let tmp = tempfile::tempdir().unwrap();
    let py = match venv(&tmp.path().join("venv")) {
        Ok(py) => py,
        Err(why) => return skip_or_fail_under_ci(TEST, &format!("no Python environment: {why}")),
    };
    if let Err(e) = install_package(&py, tmp.path()) {
        panic!("building and installing the pydy_rs package failed (warnings are errors):\n{e}");
    }
    let built = started.elapsed();
    let (model, sys, states) = bicycle_states();
    let names = sys.model().parameters.clone();
    let p = model.parameters();
    let params: serde_json::Map<String, Value> = names
        .iter()
        .zip(&p)
        .map(|(n, v)| (n.clone(), json!(v)))
        .collect();
    let spec = json!({
        "native_cache": tmp.path().join("native-cache"),
        "bicycle_states": states,
        "bicycle_parameters": params,
    });
    let input = tmp.path().join("spec.json");
    std::fs::write(&input, spec.to_string()).unwrap();
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/python/bridge_check.py");
    // The native model crate is built fresh (a new cache), its dependencies (pyo3, numpy)
    // once per target directory.
    let native_target = Path::new(env!("CARGO_TARGET_TMPDIR")).join("pydy-bridge-native");
    let text = sh(Command::new(&py)
        .arg(&script)
        .arg(&input)
        .current_dir(tmp.path())
        .env("PYDY_RS_CARGO_TARGET_DIR", &native_target))
    .unwrap_or_else(|e| panic!("the Python checks failed:\n{e}"));
    let got: Value = serde_json::from_str(&text).unwrap();
    eprintln!(
        "pydy_bridge: build {:.0} s, checks {:.0} s; timings {}",
        built.as_secs_f64(),
        (started.elapsed() - built).as_secs_f64(),
        got["timings"]
    );
    eprintln!("n-link worst {}", got["nlink_worst"]);
    for n in 1..=10 {
        assert_small(
            &format!("n = {n} vs lambdify"),
            &got["nlink_worst"][n.to_string()],
            1e-12,
        );
    }
    for (k, v) in got["forms_worst"].as_object().unwrap() {
        let tol = if k == "system_integrate" { 1e-6 } else { 1e-12 };
        assert_small(k, v, tol);
    }
    for (k, v) in got["compile_worst"].as_object().unwrap() {
        assert_small(k, v, 1e-12);
    }
    assert_eq!(got["batch_bitwise"], json!(true));
    // The rhs's fast path (numpy float64 arrays) and its checked path (lists, a float r, an
    // int array, p a dict) compute the same numbers, bit for bit.
    for (k, v) in got["paths_bitwise"].as_object().unwrap() {
        assert_eq!(v, &json!(true), "fast and checked paths differ for {k}");
    }
    let errors = &got["errors"];
    for (k, want) in [
        (
            "unknown_symbol",
            "`kk` is not among the coordinates, speeds, constants or specifieds",
        ),
        ("non_square", "must be square, got shape (6, 5)"),
        (
            "mismatched_lengths",
            "the right-hand side (full form) has shape (5, 1), expected (6, 1)",
        ),
        ("unknown_node", "SymPy node type `Abs` is not supported"),
        (
            "specified_not_a_function",
            "the specified kk is not a function of time",
        ),
        ("bad_p_length", "p: expected 6 values, got 5"),
        (
            "compile_not_kane",
            "compile takes a KanesMethod or a pydy System, got int",
        ),
    ] {
        let e = errors[k].as_str().unwrap();
        assert!(e.contains(want), "{k}: {e:?} does not say {want:?}");
    }
    assert_eq!(got["native_backend"], json!("native"));
    assert_small("native vs interpreter", &got["native_worst"], 1e-13);
    assert_small("cached native", &got["native_cached_worst"], 1e-13);
    // The generator's rhs on the native backend, both paths, against lambdify (as n-link).
    assert_small(
        "native generator vs lambdify",
        &got["native_generator_worst"],
        1e-12,
    );

    // The bicycle: the same names, then rhs at each consistent state.
    let b = &got["bicycle"];
    assert_eq!(strip_t(&b["coordinates"]), sys.model().coordinates);
    assert_eq!(strip_t(&b["speeds"]), sys.model().speeds);
    assert_eq!(b["specifieds"], json!([]));
    let r = vec![0.0; sys.nr()];
    let mut worst = 0.0f64;
    for (x, rhs) in states.iter().zip(b["rhs"].as_array().unwrap()) {
        let mut want = vec![0.0; x.len()];
        sys.rhs(0.0, x, &r, &p, &mut want);
        let got = floats(rhs);
        let scale = want.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        let d = got
            .iter()
            .zip(&want)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        worst = worst.max(d / scale);
    }
    eprintln!("bicycle: worst relative difference {worst:e}");
    assert!(
        worst <= 1e-12,
        "bicycle rhs vs whipple_bicycle.toml: {worst:e}"
    );
}
