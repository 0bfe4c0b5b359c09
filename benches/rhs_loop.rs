//! The same timing method as the C baseline of `benches/compare/cbench.sh`: one `rhs` per
//! iteration, 2 000 000 iterations, best of 5 runs, `x[0]` nudged every iteration and every
//! input made opaque with `std::hint::black_box`. Prints `n = N: rhs_ns X` per model, so the
//! two can be compared line by line in one session (`benches/compare/compare.sh`).

use std::hint::black_box;
use std::time::Instant;

macro_rules! time_rhs {
    ($m:ident, $n:expr) => {{
        use pydy::models::$m as m;
        let p = m::DEFAULT_PARAMETERS;
        let mut x = [0.0; m::NX];
        for (i, xi) in x.iter_mut().enumerate() {
            *xi = if i == 0 {
                0.1
            } else if i < m::NQ {
                1.5 + 0.01 * i as f64
            } else {
                1.0
            };
        }
        let r = [0.25];
        let reps = 2_000_000u32 / ($n as u32).max(1).min(8);
        let mut best = f64::INFINITY;
        let mut sink = 0.0;
        for _ in 0..5 {
            let t0 = Instant::now();
            for _ in 0..reps {
                x[0] += 1e-300;
                let xd = m::rhs(black_box(0.0), black_box(&x), black_box(&r), black_box(&p));
                sink += xd[m::NX - 1];
            }
            best = best.min(t0.elapsed().as_secs_f64() * 1e9 / f64::from(reps));
        }
        black_box(sink);
        println!("n = {}: rhs_ns {:.1}", $n, best);
    }};
}

fn main() {
    if std::env::args().any(|a| a == "--list") {
        return;
    }
    time_rhs!(cart_pendulum_1, 1);
    time_rhs!(cart_pendulum_2, 2);
    time_rhs!(cart_pendulum_5, 5);
    time_rhs!(cart_pendulum_10, 10);
    time_rhs!(cart_pendulum_20, 20);
}
