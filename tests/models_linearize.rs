//! `pydy-gen linearize` on the shipped models, against independent references:
//!
//! * every model's linearization in its independent states equals `model_sympy.py`'s
//!   (40-digit central differences of the reduced dynamics, `tests/data/models`): A and B
//!   to 1e-9 relative to max(1, max|A|) (the tolerance; the exact Jacobians of the
//!   generated code leave only rounding, measured ~1e-14), and the eigenvalues likewise;
//! * the Whipple bicycle reproduces Meijaard et al. (2007), Table 2, at v = 0..10 m/s: the
//!   four lean/steer eigenvalues to 1e-9, every other eigenvalue (ignorable coordinates and
//!   speeds) zero to 1e-8;
//! * a 1001-speed sweep reports one stable range whose refined ends are the weave and
//!   capsize speeds 4.29238253634111 and 6.02426201538837 m/s to 1e-8.

mod common;

use serde_json::Value;
use std::path::Path;

fn linearize(args: &[&str]) -> Value {
    let mut all = vec!["linearize"];
    all.extend_from_slice(args);
    let r = common::run(&all, "");
    assert_eq!(r.code, 0, "pydy-gen {all:?}: {}", r.stderr);
    common::json(&r.stdout)
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

#[test]
fn every_shipped_model_linearizes_as_sympy() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut checked = Vec::new();
    for entry in std::fs::read_dir(root.join("tests/data/models")).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_str().unwrap().to_string();
        let Some(stem) = name.strip_suffix(".reference.json") else {
            continue;
        };
        // The bicycle's extra references are at other speeds: `whipple_bicycle_v3` is
        // `whipple_bicycle.toml` with `--param v=3`.
        let (model, param) = match stem.split_once("_v") {
            Some((m, v)) if m == "whipple_bicycle" => (m.to_string(), Some(format!("v={v}"))),
            _ => (stem.to_string(), None),
        };
        let reference = common::json(&std::fs::read_to_string(&path).unwrap());
        let lin = &reference["linearization"];
        let file = root.join(format!("models/{model}.toml"));
        let file = file.to_str().unwrap();
        let mut args = vec![file];
        if let Some(p) = &param {
            args.extend(["--param", p]);
        }
        let ours = linearize(&args);
        assert_eq!(ours["states"], lin["states"], "{stem}: states");
        let (a, a_ref) = (common::flat(&ours["A"]), common::flat(&lin["A"]));
        let scale = a_ref.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        let da = max_diff(&a, &a_ref) / scale;
        assert!(da < 1e-9, "{stem}: A differs by {da:e} (relative)");
        let db = max_diff(&common::flat(&ours["B"]), &common::flat(&lin["B"])) / scale;
        assert!(db < 1e-9, "{stem}: B differs by {db:e} (relative)");
        // Eigenvalues: 1e-7 relative for the simple ones. Zero eigenvalues of these models
        // are repeated and defective (the rolling discs at their critical speeds: Jordan
        // blocks up to size 4), and a Jordan block of size k moves by δ^(1/k) under a
        // perturbation δ, so with δ ~ 1e-15 (A's rounding) they can spread to ~1e-4: allow
        // 1e-3 for reference eigenvalues below 1e-3. A itself is the sharp check (above).
        for (size, d) in spectrum_distance(&ours["eigenvalues"], &lin["eigenvalues"]) {
            let tol = if size < 1e-3 * scale {
                1e-3
            } else {
                1e-7 * scale
            };
            assert!(
                d < tol,
                "{stem}: an eigenvalue of modulus {size:e} differs by {d:e}"
            );
        }
        checked.push(stem.to_string());
    }
    assert!(checked.len() >= 14, "checked {checked:?}");
}

/// Per reference eigenvalue, its modulus and its distance to ours, the spectra matched greedily (each reference
/// eigenvalue to the nearest unused one of ours): sorting by real part is not stable for
/// the pure-imaginary pairs of an undamped model, whose real parts are rounding noise.
fn spectrum_distance(ours: &Value, theirs: &Value) -> Vec<(f64, f64)> {
    // The reference (tools/model_sympy.py) lists [re, im] pairs.
    let pairs = |v: &Value| -> Vec<(f64, f64)> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|z| (z[0].as_f64().unwrap(), z[1].as_f64().unwrap()))
            .collect()
    };
    let (mut a, b) = (complex_list(ours), pairs(theirs));
    assert_eq!(a.len(), b.len(), "spectrum sizes");
    let mut out = Vec::with_capacity(b.len());
    for z in b {
        let (k, d) = a
            .iter()
            .enumerate()
            .map(|(k, w)| (k, (w.0 - z.0).hypot(w.1 - z.1)))
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap();
        out.push((z.0.hypot(z.1), d));
        a.swap_remove(k);
    }
    out
}

/// An eigenvalue as (re, im).
type Z = (f64, f64);

/// The CLI's complex numbers, `{"re": [...], "im": [...]}` (README, "JSON"), as pairs.
fn complex_list(v: &Value) -> Vec<Z> {
    let re = common::flat(&v["re"]);
    let im = common::flat(&v["im"]);
    assert_eq!(re.len(), im.len(), "re and im of {v}");
    re.into_iter().zip(im).collect()
}

fn meijaard() -> Value {
    common::json(include_str!("data/bicycle_meijaard.json"))
}

/// The four lean/steer eigenvalues of the bicycle at speed `v` (m/s) from the table, as
/// (re, im) sorted like ours.
fn table(v: usize) -> Vec<(f64, f64)> {
    let t = meijaard();
    let mut out: Vec<(f64, f64)> = if v == 0 {
        common::flat(&t["v0"])
            .into_iter()
            .map(|r| (r, 0.0))
            .collect()
    } else {
        let s = &t["by_speed"][v.to_string()];
        let w = common::flat(&s["weave"]);
        let mut e = vec![
            (s["capsize"].as_f64().unwrap(), 0.0),
            (s["castor"].as_f64().unwrap(), 0.0),
        ];
        if w[1] == 0.0 {
            e.push((w[0], 0.0));
        } else {
            e.push((w[0], w[1]));
            e.push((w[0], -w[1]));
        }
        if e.len() < 4 {
            // Below the weave's onset the table gives two real weave roots.
            e.push((w[1], 0.0));
        }
        e
    };
    out.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    out
}

#[test]
fn bicycle_matches_meijaard_table_2() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/whipple_bicycle.toml");
    for v in 0..=10usize {
        let p = format!("v={v}");
        let ours = linearize(&[file.to_str().unwrap(), "--param", &p]);
        let ev: Vec<(f64, f64)> = complex_list(&ours["eigenvalues"]);
        let (zero, mut modes): (Vec<&Z>, Vec<&Z>) = ev.iter().partition(|z| z.0.hypot(z.1) < 1e-8);
        modes.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        let want = table(v);
        assert_eq!(
            modes.len(),
            4,
            "v = {v}: non-zero eigenvalues {modes:?} (zeros {zero:?})"
        );
        for (a, b) in modes.iter().zip(&want) {
            let d = (a.0 - b.0).abs().max((a.1 - b.1).abs());
            assert!(d < 1e-9, "v = {v}: {a:?} vs Meijaard {b:?} ({d:e})");
        }
        assert_eq!(zero.len() + 4, ev.len());
    }
}

#[test]
fn bicycle_stable_speed_range() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/whipple_bicycle.toml");
    let out = linearize(&[file.to_str().unwrap(), "--sweep", "v=0:10:1001"]);
    let stable = out["stable"].as_array().unwrap();
    assert_eq!(stable.len(), 1, "{stable:?}");
    let t = meijaard();
    let (from, to) = (
        stable[0][0].as_f64().unwrap(),
        stable[0][1].as_f64().unwrap(),
    );
    let weave = t["weave_speed"].as_f64().unwrap();
    let capsize = t["capsize_speed"].as_f64().unwrap();
    assert!((from - weave).abs() < 1e-8, "weave speed {from} vs {weave}");
    assert!(
        (to - capsize).abs() < 1e-8,
        "capsize speed {to} vs {capsize}"
    );
    assert_eq!(out["values"].as_array().unwrap().len(), 1001);
    // One spectrum per value, each in the shape of every complex list (README, "JSON").
    let spectra = out["eigenvalues"].as_array().unwrap();
    assert_eq!(spectra.len(), 1001);
    assert!(spectra.iter().all(|e| complex_list(e).len() == 6));
}
