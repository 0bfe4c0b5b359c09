//! The seed notebook's experiments, one library call each.
//!
//! * [`open_loop`]: release the system from a state with no input and watch it fall; the
//!   total energy `T + V` is conserved (the system is undamped), so its drift measures the
//!   integration error.
//! * [`design_lqr`]: linearize about an equilibrium `(x_eq, r_eq)`,
//!   `δẋ = A δx + B δr` (see [`crate::linearize`]), check controllability (staircase and
//!   PBH, see [`crate::ctrb`]) and solve the LQR problem `min ∫ δxᵀQδx + δrᵀRδr dt` for
//!   `δr = −K δx` (see [`crate::lqr`]).
//! * [`closed_loop`]: simulate the nonlinear system under `r = r_eq + K (x_eq − x)`.
//!
//! The equilibrium and the initial states are the model's (its `[operating_point]` and
//! `[simulation]` sections): nothing here knows a particular system.

use nalgebra::DMatrix;

use crate::ctrb::{Controllability, CtrbError, controllability};
use crate::linearize::{LinearModel, LinearizeError, linearize};
use crate::lqr::{Lqr, LqrError, lqr};
use crate::ode::{Method, Stats};
use crate::sim::{LinearFeedback, SimError, Simulation, energy_drift};
use crate::system::System;
use crate::trajectory::Trajectory;

/// Why a scenario failed.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// Linearization failed.
    #[error(transparent)]
    Linearize(#[from] LinearizeError),
    /// The controllability analysis failed.
    #[error(transparent)]
    Controllability(#[from] CtrbError),
    /// The LQR design failed.
    #[error(transparent)]
    Lqr(#[from] LqrError),
    /// The simulation failed (diverged, or the integrator gave up).
    #[error(transparent)]
    Simulation(#[from] SimError),
    /// A weight matrix or state has the wrong size.
    #[error("{0}")]
    Invalid(String),
}

/// The LQR state weight.
#[derive(Debug, Clone, PartialEq)]
pub enum StateWeight {
    /// The all-ones matrix (the seed's `Q`).
    Ones,
    /// The identity.
    Identity,
    /// A full `nx × nx` matrix, row-major.
    Matrix(Vec<Vec<f64>>),
}

impl StateWeight {
    /// The `nx × nx` matrix.
    pub fn matrix(&self, nx: usize) -> Result<DMatrix<f64>, ScenarioError> {
        Ok(match self {
            StateWeight::Ones => DMatrix::from_element(nx, nx, 1.0),
            StateWeight::Identity => DMatrix::identity(nx, nx),
            StateWeight::Matrix(rows) => {
                if rows.len() != nx || rows.iter().any(|r| r.len() != nx) {
                    return Err(ScenarioError::Invalid(format!(
                        "controller q must be {nx} × {nx} for this model"
                    )));
                }
                DMatrix::from_fn(nx, nx, |i, j| rows[i][j])
            }
        })
    }
}

/// An open-loop run and its energy diagnostic.
#[derive(Debug, Clone)]
pub struct OpenLoop {
    /// The trajectory.
    pub trajectory: Trajectory,
    /// Integrator work.
    pub stats: Stats,
    /// `T + V` at the start, if the model provides its energy.
    pub energy_initial: Option<f64>,
    /// `max_t |E(t) − E(0)| / |E(0)|` over the output times, if the model provides energy.
    pub energy_drift: Option<f64>,
}

/// Simulate with all inputs zero (see the module docs).
pub fn open_loop<S: System + ?Sized>(
    sys: &S,
    p: &[f64],
    x0: &[f64],
    sim: &Simulation,
) -> Result<OpenLoop, ScenarioError> {
    let r = vec![0.0; sys.nr()];
    let (trajectory, stats) = sim.run_open_loop(sys, p, x0, &r)?;
    let energy_initial = sys.total_energy(x0, p);
    let energy_drift = energy_drift(sys, p, &trajectory);
    Ok(OpenLoop {
        trajectory,
        stats,
        energy_initial,
        energy_drift,
    })
}

/// An LQR design about an equilibrium.
#[derive(Debug, Clone)]
pub struct LqrDesign {
    /// `A`, `B` and the operating point, over the design states (all of `x` for
    /// [`design_lqr`]; a subset of the independent states for
    /// [`crate::reduced_lqr::design_lqr_reduced`]).
    pub linear: LinearModel,
    /// The design states: indices into `x`, in the order of `linear`'s rows.
    pub states: Vec<usize>,
    /// The full equilibrium state `x_eq` (consistent with the constraints).
    pub x_eq: Vec<f64>,
    /// The controllability analysis of `(A, B)`.
    pub controllability: Controllability,
    /// Gain, Riccati solution, closed-loop poles and residual.
    pub lqr: Lqr,
}

impl LqrDesign {
    /// The feedback `r = r_eq + K (x_eq − x)` for simulation, `K` over the whole state
    /// ([`LqrDesign::gain_rows`]).
    pub fn feedback(&self) -> LinearFeedback {
        let k: Vec<f64> = self.gain_rows().concat();
        let mut fb = LinearFeedback::new(k, self.x_eq.clone());
        fb.r_ref = self.linear.r0.iter().copied().collect();
        fb
    }

    /// `K` as rows over the whole state `x` (`nr × nx`): the designed gain's columns at
    /// the design states, zero elsewhere (states the law does not feed back, such as
    /// dependent ones, which follow from the constraints).
    pub fn gain_rows(&self) -> Vec<Vec<f64>> {
        let k = &self.lqr.k;
        (0..k.nrows())
            .map(|i| {
                let mut row = vec![0.0; self.x_eq.len()];
                for (j, &s) in self.states.iter().enumerate() {
                    row[s] = k[(i, j)];
                }
                row
            })
            .collect()
    }
}

/// Linearize at `(x_eq, r_eq)`, check controllability and design the LQR gain (see the
/// module docs). Fails if `(A, B)` is not stabilizable or the weights are not admissible.
pub fn design_lqr<S: System + ?Sized>(
    sys: &S,
    p: &[f64],
    x_eq: &[f64],
    r_eq: &[f64],
    q: &StateWeight,
    r: &DMatrix<f64>,
) -> Result<LqrDesign, ScenarioError> {
    let linear = linearize(sys, x_eq, r_eq, 0.0, p)?;
    let controllability = controllability(&linear.a, &linear.b)?;
    let qm = q.matrix(sys.nx())?;
    let lqr = lqr(&linear.a, &linear.b, &qm, r)?;
    Ok(LqrDesign {
        states: (0..sys.nx()).collect(),
        x_eq: x_eq.to_vec(),
        linear,
        controllability,
        lqr,
    })
}

/// Simulate the closed loop `r = r_eq + K (x_eq − x)` from `x0`.
pub fn closed_loop<S: System + ?Sized>(
    sys: &S,
    p: &[f64],
    design: &LqrDesign,
    x0: &[f64],
    sim: &Simulation,
) -> Result<(Trajectory, Stats), ScenarioError> {
    Ok(sim.run(sys, p, x0, design.feedback())?)
}

/// The integrator this crate recommends for the seed's closed loop: Radau IIA with the
/// exact closed-loop Jacobian. The LQR closed loop is stiff (fast poles near −3000 at
/// n = 5), so an explicit method's step is bounded by stability, not accuracy.
pub fn recommended_closed_loop_method() -> Method {
    Method::Radau5
}
