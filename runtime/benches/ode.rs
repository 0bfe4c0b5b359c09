//! Integrator benchmarks: Dopri5 on the Arenstorf orbit (one period, non-stiff) and Radau5 on
//! Van der Pol with μ = 1000 (t ∈ [0, 2000], stiff), plus RK4 on the Arenstorf orbit at a
//! fixed step for comparison.

// Published constants are kept to all quoted digits.
#![allow(clippy::excessive_precision)]

use criterion::{Criterion, criterion_group, criterion_main};
use pydy_runtime::ode::{OdeRhs, Options, dopri5, radau5, rk4};
use std::hint::black_box;

struct Arenstorf;
const MU: f64 = 0.012277471;
const T_AREN: f64 = 17.065_216_560_157_962_558_891_720_624_9;
const Y0_AREN: [f64; 4] = [0.994, 0.0, 0.0, -2.001_585_106_379_082_522_405_378_622_24];
impl OdeRhs for Arenstorf {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        let mup = 1.0 - MU;
        let d1 = ((y[0] + MU).powi(2) + y[1] * y[1]).powf(1.5);
        let d2 = ((y[0] - mup).powi(2) + y[1] * y[1]).powf(1.5);
        dy[0] = y[2];
        dy[1] = y[3];
        dy[2] = y[0] + 2.0 * y[3] - mup * (y[0] + MU) / d1 - MU * (y[0] - mup) / d2;
        dy[3] = y[1] - 2.0 * y[2] - mup * y[1] / d1 - MU * y[1] / d2;
    }
}

struct VanDerPol;
impl OdeRhs for VanDerPol {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[1];
        dy[1] = 1000.0 * (1.0 - y[0] * y[0]) * y[1] - y[0];
    }
    fn jacobian(&mut self, _t: f64, y: &[f64], j: &mut [f64]) -> bool {
        j.copy_from_slice(&[
            0.0,
            1.0,
            -2000.0 * y[0] * y[1] - 1.0,
            1000.0 * (1.0 - y[0] * y[0]),
        ]);
        true
    }
}

fn bench(c: &mut Criterion) {
    let t_eval: Vec<f64> = (0..=100).map(|k| T_AREN * k as f64 / 100.0).collect();
    for tol in [1e-6, 1e-10] {
        let opts = Options::with_tol(tol, tol);
        let s = dopri5::solve(&mut Arenstorf, 0.0, &Y0_AREN, &t_eval, &opts).unwrap();
        eprintln!("dopri5 arenstorf tol {tol:e}: {:?}", s.stats);
        c.bench_function(&format!("dopri5_arenstorf_tol{tol:e}"), |b| {
            b.iter(|| {
                dopri5::solve(&mut Arenstorf, 0.0, black_box(&Y0_AREN), &t_eval, &opts).unwrap()
            })
        });
    }
    c.bench_function("rk4_arenstorf_h1e-4", |b| {
        b.iter(|| {
            rk4::solve(
                &mut Arenstorf,
                0.0,
                black_box(&Y0_AREN),
                &t_eval,
                1e-4,
                1_000_000,
            )
            .unwrap()
        })
    });
    let t_vdp: Vec<f64> = (0..=100).map(|k| 20.0 * k as f64).collect();
    for tol in [1e-6, 1e-10] {
        let opts = Options::with_tol(tol, tol);
        let s = radau5::solve(&mut VanDerPol, 0.0, &[2.0, 0.0], &t_vdp, &opts).unwrap();
        eprintln!("radau5 vdpol tol {tol:e}: {:?}", s.stats);
        c.bench_function(&format!("radau5_vanderpol_mu1e3_tol{tol:e}"), |b| {
            b.iter(|| {
                radau5::solve(&mut VanDerPol, 0.0, black_box(&[2.0, 0.0]), &t_vdp, &opts).unwrap()
            })
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(3));
    targets = bench
}
criterion_main!(benches);
