//! `pydy-gen --python` end to end: the written crate builds with maturin warning-free
//! (`RUSTFLAGS=-D warnings`) into a fresh virtual environment (`python3 -m venv`, then pip
//! installs maturin, numpy and scipy), and the imported module gives, for the seed's 2-link
//! cart pendulum and the non-minimal rolling disc (constrained):
//! * every contract function the model has (the module's `FUNCTIONS` is exactly the
//!   contract table's list for the model), equal bit for bit to the IR interpreter, which
//!   codegen/tests/generated_crate.rs proves bit-identical to compiled code, and `rhs`,
//!   `mass_matrix_full` and `forcing_full` equal bit for bit to the bundled compiled crate
//!   (`pydy::models::*`), which is what the module wraps;
//! * the constants and names of the crate;
//! * and, checked inside Python by tests/python/module_check.py: `rhs_batch` equal to `rhs`
//!   per row bit for bit, `ValueError`s naming the argument and shape for wrong shapes and
//!   dtypes, the seed reference (tests/data/reference_public.json) at 1e-12, and the seed's
//!   LQR closed loop through `scipy.integrate.solve_ivp` balancing.
//!
//! The generated crates share one cargo target directory under the test's target tmp dir, so
//! pyo3 and numpy compile once. Without python3, venv, pip or the network this is skipped
//! locally and fails under CI=true.
//!
//! Bad input (no Python needed): `--python -o` onto a foreign directory exits 2 and writes
//! nothing; `--python --no-std` is a usage error.

mod common;

use common::{Scratch, run, run_in, skip_or_fail_under_ci};
use pydy::codegen::CompiledModel;
use pydy::codegen::FnKind;
use pydy::codegen::expr::Context;
use pydy::codegen::model::Model;
use pydy::runtime::System;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::process::Command;

const TEST: &str = "python_module";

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

/// A virtual environment with maturin, numpy and scipy, or why there is none. System site
/// packages are visible, so numpy and scipy already installed are not downloaded again.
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
    pip(&["numpy", "scipy"])?;
    // maturin into the environment's own `bin/` even when the system site has one (which
    // pip would otherwise count as installed, leaving no `bin/maturin` here).
    pip(&["--ignore-installed", "maturin"])?;
    Ok(py)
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

    fn vec(&mut self, n: usize, scale: f64, offset: &[f64]) -> Vec<f64> {
        (0..n)
            .map(|i| offset.get(i).copied().unwrap_or(0.0) + scale * self.next())
            .collect()
    }
}

fn compiled(model: &Model) -> CompiledModel {
    let mut ctx = Context::new();
    let eom = model.derive(&mut ctx).unwrap();
    pydy::codegen::compile(&mut ctx, &eom).unwrap()
}

fn floats(v: &Value) -> Vec<f64> {
    serde_json::from_value(v.clone()).unwrap()
}

/// Bit patterns the Python side printed (exact integers: serde_json's default float parser
/// may be an ulp off).
fn py_bits(v: &Value) -> Vec<u64> {
    serde_json::from_value(v.clone()).unwrap()
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// One model: generate, build, install, run the Python checks, compare with Rust.
fn check_model(
    py: &Path,
    work: &Path,
    source: &[&str],
    model: &Model,
    crate_sys: &dyn System,
    extra: Value,
) -> Value {
    let m = compiled(model);
    let dir = work.join(&m.name);
    let mut args = source.to_vec();
    let dir_s = dir.to_str().unwrap();
    args.extend(["--python", "-q", "-o", dir_s]);
    let r = run(&args, "");
    assert_eq!(r.code, 0, "{}", r.stderr);
    // One target directory for every generated crate and run: pyo3 builds once.
    let target = Path::new(env!("CARGO_TARGET_TMPDIR")).join("python-module");
    let wheels = work.join(format!("wheels-{}", m.name));
    let built = sh(Command::new(py.with_file_name("maturin"))
        .args(["build", "--release", "--quiet", "-i"])
        .arg(py)
        .arg("-o")
        .arg(&wheels)
        .current_dir(&dir)
        .env("CARGO_TARGET_DIR", &target)
        .env("RUSTFLAGS", "-D warnings")
        .env_remove("CARGO_ENCODED_RUSTFLAGS"));
    if let Err(e) = built {
        panic!(
            "maturin build of {} failed (warnings are errors):\n{e}",
            m.name
        );
    }
    let wheel = std::fs::read_dir(&wheels)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.extension().is_some_and(|e| e == "whl"))
        .expect("maturin wrote a wheel");
    sh(Command::new(py)
        .args([
            "-m",
            "pip",
            "install",
            "--quiet",
            "--disable-pip-version-check",
        ])
        .args(["--no-deps", "--force-reinstall"])
        .arg(&wheel))
    .unwrap();

    // Cases at random states (any state: these compare functions, not physics).
    let s = m.sizes();
    let (nq, nu, nr, np) = (s.nq, s.nu, s.nr, s.np);
    let p0 = model.parameters();
    let mut rng = Lcg(0x5eed ^ nq as u64);
    let op = model.operating_point();
    let cases: Vec<Value> = (0..4)
        .map(|_| {
            json!({
                "q": rng.vec(nq, 0.5, &op.q),
                "u": rng.vec(nu, 1.0, &[]),
                "r": rng.vec(nr, 1.0, &[]),
                "t": 0.5 + 0.5 * rng.next(),
                "p": p0.iter().map(|v| v * (1.0 + 0.1 * rng.next())).collect::<Vec<_>>(),
                "v": rng.vec(nq + nu, 1.0, &[]),
            })
        })
        .collect();
    let mut spec = json!({"module": m.name, "cases": cases});
    if let (Value::Object(o), Value::Object(e)) = (&mut spec, extra) {
        o.extend(e);
    }
    let input = work.join(format!("{}.json", m.name));
    std::fs::write(&input, spec.to_string()).unwrap();
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/python/module_check.py");
    let text = sh(Command::new(py).arg(&script).arg(&input).current_dir(work))
        .unwrap_or_else(|e| panic!("the Python checks of {} failed:\n{e}", m.name));
    let got: Value = serde_json::from_str(&text).unwrap();

    // The module has exactly the contract functions of the model (those written on request
    // only, the `rhs` Jacobians, are not asked for).
    let kinds: Vec<FnKind> = FnKind::default_set()
        .into_iter()
        .filter(|&k| m.has(k))
        .collect();
    let names: Vec<&str> = kinds.iter().map(|k| k.name()).collect();
    assert_eq!(got["functions"], json!(names));
    assert_eq!(
        got["constants"],
        json!({"NQ": nq, "NU": nu, "NR": nr, "NP": np, "NX": nq + nu})
    );
    assert_eq!(got["names"]["PARAMETERS"], json!(m.parameters));
    assert_eq!(got["names"]["COORDINATES"], json!(m.coordinates));
    assert_eq!(py_bits(&got["defaults"]), bits(&m.default_parameters));
    for (c, out) in cases.iter().zip(got["cases"].as_array().unwrap()) {
        let x: Vec<f64> = [floats(&c["q"]), floats(&c["u"])].concat();
        let (r, t, p, v) = (
            floats(&c["r"]),
            c["t"].as_f64().unwrap(),
            floats(&c["p"]),
            floats(&c["v"]),
        );
        for &k in &kinds {
            let want = m.eval(k, &x, &r, t, &p, &v).unwrap();
            assert_eq!(
                py_bits(&out[k.name()]),
                bits(&want),
                "{} {}: Python vs interpreter",
                m.name,
                k.name()
            );
        }
        // The compiled crate the module wraps.
        let nx = nq + nu;
        let mut buf = vec![0.0; nx];
        crate_sys.rhs(t, &x, &r, &p, &mut buf);
        assert_eq!(
            py_bits(&out["rhs"]),
            bits(&buf),
            "{} rhs vs the crate",
            m.name
        );
        crate_sys.forcing_full(&x, &r, t, &p, &mut buf);
        assert_eq!(py_bits(&out["forcing_full"]), bits(&buf), "forcing_full");
        let mut mm = vec![0.0; nx * nx];
        crate_sys.mass_matrix_full(&x, &p, &mut mm);
        assert_eq!(
            py_bits(&out["mass_matrix_full"]),
            bits(&mm),
            "mass_matrix_full"
        );
    }
    got
}

#[test]
fn python_module_matches_the_crate_and_balances_the_seed() {
    let tmp = tempfile::tempdir().unwrap();
    let py = match venv(&tmp.path().join("venv")) {
        Ok(py) => py,
        Err(why) => return skip_or_fail_under_ci(TEST, &format!("no Python environment: {why}")),
    };
    // The seed, n = 2: its reference cases and the closed loop with `pydy-gen lqr`'s gain.
    let lqr = run(&["lqr", "--links", "2"], "");
    assert_eq!(lqr.code, 0, "{}", lqr.stderr);
    let design: Value = serde_json::from_str(&lqr.stdout).unwrap();
    let reference: Value = serde_json::from_str(
        &std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/data/reference_public.json"
        ))
        .unwrap(),
    )
    .unwrap();
    let ref_cases: Vec<&Value> = reference["cases"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["n"] == 2)
        .collect();
    assert_eq!(ref_cases.len(), 5);
    let lqr_ref = common::lqr_reference_cases()
        .into_iter()
        .find(|c| c["n"] == 2)
        .unwrap();
    let final_state = &lqr_ref["simulations"]["closed_loop_tol1e-10"]["final_state"];
    let seed = pydy::codegen::systems::cart_pendulum::model(2);
    let got = check_model(
        &py,
        tmp.path(),
        &["--links", "2"],
        &seed,
        &pydy::models::cart_pendulum_2::Model::default(),
        json!({
            "reference": ref_cases,
            "closed_loop": {"K": design["K"], "x_eq": design["x_eq"],
                            "x0": common::seed_start(2, true), "final_state": final_state},
        }),
    );
    eprintln!(
        "seed: reference worst {}, closed loop {}",
        got["reference_worst"], got["closed_loop"]
    );
    // A constrained general model: the constraint functions and the LU rhs.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/rolling_disc_nonminimal.toml");
    let disc = Model::from_file(&path).unwrap();
    let got = check_model(
        &py,
        tmp.path(),
        &[path.to_str().unwrap()],
        &disc,
        &pydy::models::rolling_disc_nonminimal::Model::default(),
        json!({}),
    );
    assert!(
        got["functions"]
            .as_array()
            .unwrap()
            .contains(&json!("velocity_constraints_jacobian_u")),
        "{}",
        got["functions"]
    );
}

#[test]
fn python_onto_a_foreign_directory_is_refused_and_no_std_conflicts() {
    let s = Scratch::new("python-bad");
    let foreign = s.path().join("mine");
    std::fs::create_dir_all(&foreign).unwrap();
    std::fs::write(foreign.join("notes.txt"), "keep").unwrap();
    let r = run_in(s.path(), &["--links", "2", "--python", "-o", "mine"], "");
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(
        r.stderr
            .contains("-o mine: exists and was not written by pydy-gen"),
        "{}",
        r.stderr
    );
    assert_eq!(s.listing(), ["mine", "mine/notes.txt"], "nothing written");
    let r = run_in(
        s.path(),
        &["--links", "2", "--python", "--no-std", "-o", "x"],
        "",
    );
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(
        r.stderr.contains("--no-std") && r.stderr.contains("--python"),
        "{}",
        r.stderr
    );
    let r = run_in(s.path(), &["--python", "eom", "--links", "2"], "");
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert_eq!(s.listing(), ["mine", "mine/notes.txt"], "nothing written");
    // A previous pydy-gen output (here a plain crate) may be replaced.
    let r = run_in(s.path(), &["--links", "1", "-o", "ours"], "");
    assert_eq!(r.code, 0, "{}", r.stderr);
    let r = run_in(s.path(), &["--links", "1", "--python", "-o", "ours"], "");
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(s.path().join("ours/pyproject.toml").is_file());
    assert!(s.path().join("ours/src/model.rs").is_file());
}

/// Two processes write byte-identical Python crates (every file, the marker included), whose
/// docs are `///` lines.
#[test]
fn python_crate_is_deterministic() {
    let s = Scratch::new("python-det");
    for dir in ["a", "b"] {
        let r = run_in(s.path(), &["--links", "3", "--python", "-o", dir], "");
        assert_eq!(r.code, 0, "{}", r.stderr);
    }
    let files = [
        "Cargo.toml",
        "pyproject.toml",
        "README.md",
        "src/lib.rs",
        "src/model.rs",
        ".pydy-gen",
    ];
    for f in files {
        let a = std::fs::read(s.path().join("a").join(f)).unwrap();
        let b = std::fs::read(s.path().join("b").join(f)).unwrap();
        assert!(!a.is_empty() && a == b, "{f} differs between two runs");
    }
    let lib = std::fs::read_to_string(s.path().join("a/src/lib.rs")).unwrap();
    assert!(lib.contains("#[pymodule]") && lib.contains("fn cart_pendulum_3("));
    // Docs are `///` lines, as in the rest of the generated code, not `/** */` blocks.
    assert!(!lib.contains("/**"), "a block doc comment in the wrapper");
    assert!(lib.contains("/// `rhs` of `cart_pendulum_3` over a batch"));
}
