//! The seed's derivation (Kane's method on the n-link cart pendulum) agrees with SymPy 1.14
//! on every case of `tests/data/reference_public.json` (n = 1..8, random parameters and
//! states), evaluated through the symbolic core's reference evaluator.
//!
//! Tolerances are the reference README's: relative 1e-12 on M_full, F_full, M, F and the
//! Jacobians (the reference is exact to binary64 rounding; our float evaluation of a
//! differently arranged but algebraically equal expression differs by a few ulps times the
//! condition of the sums), and 1e-11 on xdot scaled by max(1, |xdot|_inf), since the solve
//! amplifies by cond(M_full) (up to ~1.7e3 in these cases).

use pydy_codegen::expr::{Context, Evaluator, Matrix, Style};
use pydy_codegen::systems::cart_pendulum;
use serde_json::Value;

fn reference() -> Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/data/reference_public.json"
    );
    serde_json::from_str(&std::fs::read_to_string(path).expect("reference data")).unwrap()
}

fn vecf(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn matf(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap().iter().map(vecf).collect()
}

/// max_ij |a - b| / max(1e-300, max |b|): relative to the size of the reference matrix, so
/// entries that cancel to ~0 are judged against the matrix's scale, as the README intends.
fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-300);
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))
            .unwrap();
        a.swap(k, p);
        b.swap(k, p);
        for i in k + 1..n {
            let f = a[i][k] / a[k][k];
            let (top, bottom) = a.split_at_mut(i);
            for (x, y) in bottom[0][k..].iter_mut().zip(&top[k][k..]) {
                *x -= f * y;
            }
            b[i] -= f * b[k];
        }
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|j| a[i][j] * x[j]).sum();
        x[i] = (b[i] - s) / a[i][i];
    }
    x
}

#[test]
fn kane_matches_sympy_on_all_reference_cases() {
    let data = reference();
    let cases = data["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 40);
    let mut worst = [0.0f64; 7];
    for n in 1..=8usize {
        let mut ctx = Context::new();
        let eom = cart_pendulum(&mut ctx, n).unwrap();
        let x: Vec<_> = eom.q.iter().chain(&eom.u).copied().collect();
        let jx = eom.forcing_full.jacobian(&mut ctx, &x).unwrap();
        let jr = eom.forcing_full.jacobian(&mut ctx, &eom.r).unwrap();
        let outputs: [&Matrix; 6] = [
            &eom.mass_matrix_full,
            &eom.forcing_full,
            &eom.mass_matrix,
            &eom.forcing,
            &jx,
            &jr,
        ];
        for case in cases.iter().filter(|c| c["n"].as_u64() == Some(n as u64)) {
            let mut ev = Evaluator::new();
            for &p in &eom.params {
                let name = ctx.print(p, Style::Text);
                ev.set(&ctx, p, case["params"][&name].as_f64().unwrap());
            }
            for (i, v) in vecf(&case["q"]).into_iter().enumerate() {
                ev.set(&ctx, eom.q[i], v);
            }
            for (i, v) in vecf(&case["u"]).into_iter().enumerate() {
                ev.set(&ctx, eom.u[i], v);
            }
            ev.set(&ctx, eom.r[0], case["f"].as_f64().unwrap());
            let vals: Vec<Vec<f64>> = outputs
                .iter()
                .map(|m| ev.eval(&ctx, &m.data).unwrap())
                .collect();
            let flat = |v: &Value| matf(v).concat();
            let refs = [
                flat(&case["M_full"]),
                vecf(&case["F_full"]),
                flat(&case["M"]),
                vecf(&case["F"]),
                flat(&case["dF_full_dx"]),
                vecf(&case["dF_full_df"]),
            ];
            for k in 0..6 {
                let e = rel_err(&vals[k], &refs[k]);
                worst[k] = worst[k].max(e);
                assert!(e < 1e-12, "n={n} output {k}: rel err {e:e}");
            }
            let nx = 2 * (n + 1);
            let m: Vec<Vec<f64>> = vals[0].chunks(nx).map(|r| r.to_vec()).collect();
            let xdot = solve(m, vals[1].clone());
            let xref = vecf(&case["xdot"]);
            let scale = xref.iter().fold(1.0f64, |m, v| m.max(v.abs()));
            let e = xdot
                .iter()
                .zip(&xref)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
                / scale;
            worst[6] = worst[6].max(e);
            assert!(e < 1e-11, "n={n} xdot: err {e:e}");
        }
    }
    eprintln!("worst relative errors [M_full, F_full, M, F, dF/dx, dF/df, xdot]: {worst:?}");
}
