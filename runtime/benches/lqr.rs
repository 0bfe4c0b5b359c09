//! LQR design benchmarks: the seed's n = 5 cart pendulum (A, B from the reference data, 12
//! states) and a synthetic 42-state system the size of a 20-link pendulum (a chain of 21
//! coupled unstable oscillators, lightly damped, driven at one end: controllable, unstable).

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::DMatrix;
use pydy_runtime::lqr::lqr;
use std::hint::black_box;

fn reference_n5() -> (DMatrix<f64>, DMatrix<f64>) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/data/lqr_reference.json"
    );
    let text = std::fs::read_to_string(path)
        .unwrap()
        .replace("NaN", "null")
        .replace("-Infinity", "null")
        .replace("Infinity", "null");
    let d: serde_json::Value = serde_json::from_str(&text).unwrap();
    let case = d["cases"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["n"] == 5)
        .unwrap();
    let mat = |v: &serde_json::Value| {
        let rows: Vec<Vec<f64>> = v
            .as_array()
            .unwrap()
            .iter()
            .map(|r| {
                r.as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect()
            })
            .collect();
        DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
    };
    (mat(&case["A"]), mat(&case["B"]))
}

/// 21 masses on a line, each with a destabilizing spring to ground (`+k0 x_i`, like a
/// pendulum's gravity torque), coupled to its neighbours by springs `k` and dampers `c`;
/// force input on the last mass. State `[x; v]`, 42 states.
fn chain(nm: usize) -> (DMatrix<f64>, DMatrix<f64>) {
    let (k0, k, c) = (2.0, 10.0, 0.05);
    let mut stiff = DMatrix::zeros(nm, nm);
    let mut damp = DMatrix::zeros(nm, nm);
    for i in 0..nm {
        stiff[(i, i)] += k0;
        if i + 1 < nm {
            for (a, b, s) in [
                (i, i, -1.0),
                (i + 1, i + 1, -1.0),
                (i, i + 1, 1.0),
                (i + 1, i, 1.0),
            ] {
                stiff[(a, b)] += s * k;
                damp[(a, b)] += s * c;
            }
        }
    }
    let n = 2 * nm;
    let mut a = DMatrix::zeros(n, n);
    for i in 0..nm {
        a[(i, nm + i)] = 1.0;
    }
    a.view_mut((nm, 0), (nm, nm)).copy_from(&stiff);
    a.view_mut((nm, nm), (nm, nm)).copy_from(&damp);
    let mut b = DMatrix::zeros(n, 1);
    b[(n - 1, 0)] = 1.0;
    (a, b)
}

fn bench(cr: &mut Criterion) {
    let (a5, b5) = reference_n5();
    let q5 = DMatrix::from_element(12, 12, 1.0);
    let r = DMatrix::from_element(1, 1, 1.0);
    let sol = lqr(&a5, &b5, &q5, &r).unwrap();
    eprintln!(
        "n = 5 pendulum: residual {:.2e}, {} sign iterations, {} Newton steps",
        sol.residual, sol.sign_iterations, sol.newton_steps
    );
    cr.bench_function("lqr_cart_pendulum_n5_12x12", |bch| {
        bch.iter(|| {
            lqr(
                black_box(&a5),
                black_box(&b5),
                black_box(&q5),
                black_box(&r),
            )
            .unwrap()
        })
    });

    let (a42, b42) = chain(21);
    let q42 = DMatrix::identity(42, 42);
    let sol = lqr(&a42, &b42, &q42, &r).unwrap();
    eprintln!(
        "42-state chain: residual {:.2e}, {} sign iterations, {} Newton steps",
        sol.residual, sol.sign_iterations, sol.newton_steps
    );
    let mut group = cr.benchmark_group("lqr_42");
    group.sample_size(20);
    group.bench_function("lqr_chain_42x42", |bch| {
        bch.iter(|| {
            lqr(
                black_box(&a42),
                black_box(&b42),
                black_box(&q42),
                black_box(&r),
            )
            .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
