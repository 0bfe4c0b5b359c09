//! A mass matrix that degenerates mid-run is reported as a mass-matrix fault.

use super::*;

/// A model whose mass matrix degenerates mid-run (here: once the cart passes x = 0.05 the
/// bundled model's `M` is replaced by zeros and `rhs` by what a singular solve gives, NaN).
/// The simulator attributes the non-finite right-hand side to the mass matrix, with the time
/// and state where it happened.
struct DegeneratesPastX(Box<dyn System>);

impl DegeneratesPastX {
    fn bad(x: &[f64]) -> bool {
        x[0] > 0.05
    }
}

impl System for DegeneratesPastX {
    fn nq(&self) -> usize {
        self.0.nq()
    }
    fn nu(&self) -> usize {
        self.0.nu()
    }
    fn nr(&self) -> usize {
        self.0.nr()
    }
    fn np(&self) -> usize {
        self.0.np()
    }
    fn name(&self) -> &str {
        "degenerates_past_x"
    }
    fn parameter_names(&self) -> Vec<String> {
        self.0.parameter_names()
    }
    fn coordinate_names(&self) -> Vec<String> {
        self.0.coordinate_names()
    }
    fn speed_names(&self) -> Vec<String> {
        self.0.speed_names()
    }
    fn input_names(&self) -> Vec<String> {
        self.0.input_names()
    }
    fn default_parameters(&self) -> Vec<f64> {
        self.0.default_parameters()
    }
    fn mass_matrix_full(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        self.0.mass_matrix_full(x, p, out);
        if Self::bad(x) {
            let (nq, nx) = (self.nq(), self.nx());
            for i in nq..nx {
                for j in nq..nx {
                    out[i * nx + j] = 0.0;
                }
            }
        }
    }
    fn forcing_full(&self, x: &[f64], r: &[f64], t: f64, p: &[f64], out: &mut [f64]) {
        self.0.forcing_full(x, r, t, p, out)
    }
    fn forcing_full_jacobian_x(&self, x: &[f64], r: &[f64], t: f64, p: &[f64], out: &mut [f64]) {
        self.0.forcing_full_jacobian_x(x, r, t, p, out)
    }
    fn forcing_full_jacobian_r(&self, x: &[f64], r: &[f64], t: f64, p: &[f64], out: &mut [f64]) {
        self.0.forcing_full_jacobian_r(x, r, t, p, out)
    }
    fn mass_matrix_full_times_jacobian_x(&self, x: &[f64], v: &[f64], p: &[f64], out: &mut [f64]) {
        self.0.mass_matrix_full_times_jacobian_x(x, v, p, out)
    }
    fn rhs(&self, t: f64, x: &[f64], r: &[f64], p: &[f64], out: &mut [f64]) {
        self.0.rhs(t, x, r, p, out);
        if Self::bad(x) {
            out.fill(f64::NAN);
        }
    }
}

#[test]
fn mass_matrix_degenerating_mid_run_is_attributed() {
    let n = 2;
    let sys = DegeneratesPastX(system(n));
    let p = sys.default_parameters();
    let x0 = start(n, 0.1);
    for method in METHODS {
        let sim = Simulation::linspace(0.0, 3.0, 31).method(method);
        match sim.run_open_loop(&sys, &p, &x0, &[0.0]).unwrap_err() {
            SimError::Fault {
                t,
                state,
                fault: Fault::MassMatrix { reason },
            } => {
                assert!(t > 0.0 && t < 3.0, "{t}");
                assert!(state[0] > 0.05 && state.iter().all(|v| v.is_finite()));
                assert!(reason.contains("singular"), "{reason}");
            }
            other => panic!("{method:?}: {other}"),
        }
    }
}
