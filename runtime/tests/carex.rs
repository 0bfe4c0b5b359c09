//! The CAREX benchmark collection (Benner, Laub & Mehrmann 1995) as used by SciPy's own test
//! of `solve_continuous_are` (`scipy/linalg/tests/test_solvers.py`), exported as data by
//! `tests/data/export_carex.py` into `tests/data/carex.json`.
//!
//! SciPy's acceptance criterion, reproduced exactly: with
//! `res = X A + Aᵀ X + Q − (X B) R⁻¹ (X B)ᵀ`, `max |res_ij| < 1.5 · 10^(−min_decimal)`
//! (`numpy.testing.assert_array_almost_equal(res, 0, decimal=min_decimal)`).
//!
//! * Every case SciPy passes must pass here with the same `min_decimal` (i.e. at least
//!   SciPy's required accuracy); we also print the decimals each side actually reaches.
//! * SciPy's known failures (`min_decimal = None`: CAREX #7, #12, #17, #19, #20) must either
//!   be solved — with a relative residual ≤ 1e-8 and a stable closed loop, which the solver
//!   checks itself — or fail with an error; never a silently wrong `X`. Which one happens is
//!   printed (run with `--nocapture`).
//!
//! CAREX #20 (n = 421, m = 211) takes tens of seconds in this unblocked nalgebra code, so it
//! runs only in the `#[ignore]`d test `carex_20_large`.

use nalgebra::DMatrix;
use pydy_runtime::care::care;
use serde_json::Value;

mod common;
use common::mat;

fn load() -> Value {
    common::read_json(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/carex.json"
    ))
}

/// SciPy's residual `X A + Aᵀ X + Q − (X B) R⁻¹ (X B)ᵀ`.
fn scipy_residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    x: &DMatrix<f64>,
) -> DMatrix<f64> {
    let xb = x * b;
    let sol = r.clone().lu().solve(&xb.transpose()).unwrap();
    x * a + a.transpose() * x + q - &xb * sol
}

/// Decimals `d` for which `max|res| < 1.5 · 10^(−d)` holds (the largest such integer).
fn decimals(max_abs: f64) -> i32 {
    if max_abs == 0.0 {
        return 99;
    }
    (-(max_abs / 1.5).log10()).ceil() as i32 - 1
}

fn run_case(c: &Value) -> Result<(), String> {
    let j = c["index"].as_u64().unwrap();
    let (a, b, q, r) = (mat(&c["A"]), mat(&c["B"]), mat(&c["Q"]), mat(&c["R"]));
    let need = c["min_decimal"].as_i64();
    let scipy_max = c["scipy"]["residual_max_abs"].as_f64();
    let scipy_dec = scipy_max.map(decimals);
    let t = std::time::Instant::now();
    let out = care(&a, &b, &q, &r);
    let ms = t.elapsed().as_secs_f64() * 1e3;
    let head = format!(
        "case {j:2} (CAREX #{:2}, n = {:3}, m = {:3}): required {:>4}, SciPy reaches {:>3}",
        c["carex"],
        a.nrows(),
        b.ncols(),
        need.map(|d| d.to_string()).unwrap_or("xfail".into()),
        scipy_dec.map(|d| d.to_string()).unwrap_or("-".into()),
    );
    match out {
        Ok(sol) => {
            let res = scipy_residual(&a, &b, &q, &r, &sol.x);
            let max_abs = res.amax();
            let ours = decimals(max_abs);
            let verdict = match (need, scipy_dec) {
                (Some(_), Some(s)) if ours > s => "better than SciPy",
                (Some(_), Some(s)) if ours == s => "same as SciPy",
                (Some(_), _) => "below SciPy but passes",
                (None, _) => "SOLVED (SciPy known failure)",
            };
            println!(
                "{head}, ours {ours:>3} (max|res| {max_abs:.2e}, rel {:.2e}, {:?}, sign its {}, newton {}, {ms:.1} ms): {verdict}",
                sol.residual, sol.method, sol.sign_iterations, sol.newton_steps
            );
            if let Some(d) = need {
                if max_abs.is_nan() || max_abs >= 1.5 * 10f64.powi(-(d as i32)) {
                    return Err(format!(
                        "case {j}: max|res| {max_abs:.3e} fails decimal={d}"
                    ));
                }
            }
            Ok(())
        }
        Err(e) => {
            println!("{head}, ours: error ({ms:.1} ms): {e}");
            if need.is_some() {
                Err(format!("case {j}: SciPy passes it but we failed: {e}"))
            } else {
                Ok(())
            }
        }
    }
}

/// All CAREX cases of SciPy's test except #20 (see module docs for the criterion).
#[test]
fn carex_cases() {
    let d = load();
    let mut failures = Vec::new();
    for c in d["cases"].as_array().unwrap() {
        if c["n"].as_u64().unwrap() > 200 {
            continue;
        }
        if let Err(e) = run_case(c) {
            failures.push(e);
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// CAREX #20 (n = 421): a SciPy known failure; slow here (unblocked dense LU of 842×842 per
/// sign step). Must solve it or fail with an error.
#[test]
#[ignore]
fn carex_20_large() {
    let d = load();
    for c in d["cases"].as_array().unwrap() {
        if c["n"].as_u64().unwrap() > 200 {
            run_case(c).unwrap();
        }
    }
}
