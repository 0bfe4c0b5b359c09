//! The shipped `models/cart_pendulum_{6,8,10}_balanced.toml` balance: beyond the seed (whose
//! closed loop diverges for n ≥ 6), their LQR weights and initial states (docs/balancing.md)
//! bring all links upright, through the CLI exactly as a user runs them.
//!
//! Bound: max |x(10) − x_eq| below 0.1, and the deviation at t = 10 smaller than at t = 9 (still
//! converging). The independent Python search (tools/balance_search.py) found 6.6e-4, 5.1e-2
//! and 5.5e-4 for n = 6, 8, 10: the n = 8 loop has a slow pole at −0.55, so it is still
//! settling at t = 10.

use std::process::Command;

fn deviation(x: &[f64]) -> f64 {
    let nq = x.len() / 2;
    x.iter()
        .enumerate()
        .map(|(i, v)| {
            let eq = if i >= 1 && i < nq {
                std::f64::consts::FRAC_PI_2
            } else {
                0.0
            };
            (v - eq).abs()
        })
        .fold(0.0, f64::max)
}

#[test]
fn balanced_models_balance() {
    let dir = tempfile::tempdir().unwrap();
    // The Python value for n = 10 is not a usable reference at 1 %: SciPy's CARE solution there
    // has relative residual 1.3e-8 (ours 2.9e-13) and its cart-position gain is 1.0021 where
    // the exact value for Q = ones, R = 1 is 1 (every reference case n = 1..5 has |K0| = 1 to
    // 1e-12; ours is 1 − 1.5e-9). The cart position settles on the slow poles that this gain
    // sets, so the final deviations differ by 4 % (5.71e-4 here, 5.50e-4 there). We check
    // balance for n = 10 and agreement for n = 6, 8, where both gains are accurate.
    for (n, expect) in [(6, Some(6.6e-4)), (8, Some(5.1e-2)), (10, None)] {
        let model = format!(
            "{}/models/cart_pendulum_{n}_balanced.toml",
            env!("CARGO_MANIFEST_DIR")
        );
        let json = dir.path().join(format!("b{n}.json"));
        let out = Command::new(env!("CARGO_BIN_EXE_pydy-gen"))
            .args([
                "simulate",
                &model,
                "--lqr",
                "--json",
                json.to_str().unwrap(),
            ])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "n = {n}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        let xs: Vec<Vec<f64>> = v["x"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| {
                r.as_array()
                    .unwrap()
                    .iter()
                    .map(|z| z.as_f64().unwrap())
                    .collect()
            })
            .collect();
        let t: Vec<f64> = v["t"]
            .as_array()
            .unwrap()
            .iter()
            .map(|z| z.as_f64().unwrap())
            .collect();
        let last = deviation(xs.last().unwrap());
        let k9 = t.iter().position(|&s| s >= 9.0).unwrap();
        let at9 = deviation(&xs[k9]);
        assert!(
            last < 0.1 && last < at9,
            "n = {n}: deviation {last:e} at t = 10, {at9:e} at t = 9"
        );
        // Agrees with the independent Python search to 1 % (both integrate the same stiff
        // closed loop at ≤ 1e-8; the final deviation is O(1e-3 … 1e-1), so 1 % is far above
        // either integration error and far below any difference in the model or gain).
        if let Some(expect) = expect {
            assert!(
                (last - expect).abs() < 0.01 * expect + 1e-5,
                "n = {n}: {last:e} vs {expect:e}"
            );
        }
    }
}
