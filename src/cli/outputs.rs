//! The model's outputs along a run (`[outputs]`, `[constraint_forces]`, the energies):
//! `outputs(x, r, t, p)` of the generated code (or the interpreter) at every output time,
//! with the inputs the integration used (the same controller: driven inputs, `[inputs]`
//! defaults, the LQR feedback added in the closed loop), so that accelerations and
//! constraint forces are those of the simulated motion.

use pydy_runtime::sim::Controller;
use pydy_runtime::{System, Trajectory};

/// Outputs at the output times of a run.
#[derive(Clone, Debug, Default)]
pub struct Track {
    /// `OUTPUTS`.
    pub names: Vec<String>,
    /// One row per output time, in the order of `names`.
    pub values: Vec<Vec<f64>>,
}

/// The inputs at a time and state: `control(t, x, r)` writes `r`.
pub type InputsAt<'a> = &'a mut dyn FnMut(f64, &[f64], &mut [f64]);

impl Track {
    /// The outputs of `sys` along `traj` under the inputs `control` gives.
    pub fn along(sys: &dyn System, p: &[f64], traj: &Trajectory, control: InputsAt<'_>) -> Track {
        let names = sys.output_names();
        let mut r = vec![0.0; sys.nr()];
        let mut out = vec![0.0; names.len()];
        let values = traj
            .t
            .iter()
            .zip(&traj.x)
            .map(|(&t, x)| {
                control(t, x, &mut r);
                sys.outputs(x, &r, t, p, &mut out);
                out.clone()
            })
            .collect();
        Track { names, values }
    }

    /// The outputs of a run under its controller (a copy of the one the integration ran).
    pub fn of_run(
        sys: &dyn System,
        p: &[f64],
        traj: &Trajectory,
        mut controller: impl Controller,
    ) -> Track {
        Track::along(sys, p, traj, &mut |t, x, r| controller.control(t, x, r))
    }

    /// `traj` with the outputs as more columns after the state (for CSV).
    pub fn appended_to(&self, traj: &Trajectory) -> Trajectory {
        let mut t = traj.clone();
        t.names.extend(self.names.iter().cloned());
        for (row, o) in t.x.iter_mut().zip(&self.values) {
            row.extend_from_slice(o);
        }
        t
    }
}
