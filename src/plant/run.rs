//! Simulations of a [`Plant`]: the open loop and the LQR closed loop from the model's
//! `[simulation]` start, and the model's outputs along a run ([`Track`]).

use super::{Design, Plant, PlantError};
use crate::driven::DrivenInputs;
use crate::events::CompiledEvents;
use pydy_codegen::model::InputLaw;
use pydy_runtime::constraints::{Consistency, make_consistent};
use pydy_runtime::ode::{Method, Stats};
use pydy_runtime::scenario::recommended_closed_loop_method;
use pydy_runtime::sim::{Controller, EventHit, Events, Simulation, energy_drift};
use pydy_runtime::{System, Trajectory};

/// Tolerances `(rtol, atol)` of the closed loop. It is stiff (LQR poles near −3000 for the
/// seed at n = 5), so it runs Radau IIA with the exact closed-loop Jacobian.
pub const CLOSED_LOOP_TOL: (f64, f64) = (1e-8, 1e-10);
/// Tolerances of the open loop: not stiff and often conservative, it runs Dormand–Prince
/// 5(4) tightly enough to conserve energy to ~1e-9.
pub const OPEN_LOOP_TOL: (f64, f64) = (1e-10, 1e-10);
/// RK4's step when none is given.
pub const RK4_STEP: f64 = 1e-3;

/// How to run: the time span, the integrator, the events and the input law.
#[derive(Clone, Copy)]
pub struct RunOptions<'a> {
    /// The end time `t_end` (the run starts at 0).
    pub t_end: f64,
    /// Output times, both ends included.
    pub points: usize,
    /// The integrator (`None`: Dopri5 open loop, Radau5 closed loop).
    pub method: Option<Method>,
    /// Events located along the run (`None`: none).
    pub events: Option<&'a CompiledEvents>,
    /// The inputs (`None`: the model's `[simulation.inputs]`).
    pub law: Option<&'a InputLaw>,
}

impl RunOptions<'_> {
    /// Over `[0, t_end]` at `points` output times, the other choices the model's defaults.
    pub fn new(t_end: f64, points: usize) -> RunOptions<'static> {
        RunOptions {
            t_end,
            points,
            method: None,
            events: None,
            law: None,
        }
    }
}

/// One finished run.
#[derive(Clone, Debug)]
pub struct Run {
    /// The states at the output times.
    pub trajectory: Trajectory,
    /// The integrator's work.
    pub stats: Stats,
    /// The gain `K` over the whole state, rows per input (closed loop).
    pub gain: Option<Vec<Vec<f64>>>,
    /// `max_t |E(t) − E(0)| / |E(0)|` of the open loop, if the model has its energy.
    pub energy_drift: Option<f64>,
    /// The integrator's name.
    pub method: &'static str,
    /// The model's outputs at the output times.
    pub outputs: Track,
    /// The events found, in time order (a terminal one ends the trajectory); `None` when
    /// the run had no events to look for.
    pub events: Option<Vec<EventHit>>,
}

impl Plant {
    /// The open loop: the inputs at their `[inputs]` defaults unless the law drives them.
    pub fn open_loop(&self, opts: &RunOptions<'_>) -> Result<Run, PlantError> {
        self.run(None, opts)
    }

    /// The closed loop `r = r(t, x) + K (x_eq − x)` under `design`: the inputs the law does
    /// not drive at the operating point's, from the model's closed-loop start.
    pub fn closed_loop(&self, design: &Design, opts: &RunOptions<'_>) -> Result<Run, PlantError> {
        self.run(Some(design), opts)
    }

    /// The start `x0` of a run, its dependent entries solved from the constraints.
    fn start(&self, closed: bool, p: &[f64]) -> Result<Vec<f64>, PlantError> {
        let (model, sys) = (&self.model, self.system());
        let mut x0 = model.initial_state(closed);
        if sys.n_dependent_q() + sys.n_dependent_u() > 0 {
            let r0 = model.operating_point().r;
            make_consistent(sys, &mut x0, &r0, 0.0, p, &Consistency::default()).map_err(
                |source| PlantError::Start {
                    model: model.name.clone(),
                    source,
                },
            )?;
        }
        Ok(x0)
    }

    fn run(&self, design: Option<&Design>, opts: &RunOptions<'_>) -> Result<Run, PlantError> {
        let (model, sys) = (&self.model, self.system());
        let own_law;
        let law = match opts.law {
            Some(l) => l,
            None => {
                own_law = model.input_law(&[])?;
                &own_law
            }
        };
        let p = model.parameters();
        let x0 = self.start(design.is_some(), &p)?;
        let nq = sys.nq();
        let (method, (rtol, atol), inputs) = match design {
            Some(d) => {
                let fb = d.lqr.feedback();
                let base = fb.r_ref.clone();
                let inputs = DrivenInputs::new(law.clone(), base, p.clone(), nq).with_feedback(fb);
                let method = opts.method.unwrap_or_else(recommended_closed_loop_method);
                (method, CLOSED_LOOP_TOL, inputs)
            }
            None => {
                let inputs = DrivenInputs::new(law.clone(), model.input_defaults(), p.clone(), nq);
                (opts.method.unwrap_or(Method::Dopri5), OPEN_LOOP_TOL, inputs)
            }
        };
        let sim = Simulation::linspace(0.0, opts.t_end, opts.points)
            .method(method)
            .tolerances(rtol, atol);
        let detector = opts
            .events
            .map_or_else(|| Events::new(vec![]), |e| e.detector());
        let (trajectory, stats, events) = sim
            .run_with_events(sys, &p, &x0, inputs.clone(), detector)
            .map_err(|source| {
                let model = model.name.clone();
                match design {
                    Some(_) => PlantError::ClosedLoop { model, source },
                    None => PlantError::OpenLoop { model, source },
                }
            })?;
        let outputs = Track::of_run(sys, &p, &trajectory, inputs);
        let energy_drift = match design {
            Some(_) => None,
            None => energy_drift(sys, &p, &trajectory),
        };
        Ok(Run {
            trajectory,
            stats,
            gain: design.map(|d| d.lqr.gain_rows()),
            energy_drift,
            method: method.name(),
            outputs,
            events: opts.events.filter(|e| !e.is_empty()).map(|_| events),
        })
    }
}

/// The model's outputs (`[outputs]`, `[constraint_forces]`, the energies) at the output
/// times of a run: `outputs(x, r, t, p)` with the inputs the integration used (the same
/// controller), so that accelerations and constraint forces are those of the simulated
/// motion.
#[derive(Clone, Debug, Default)]
pub struct Track {
    /// The outputs' names.
    pub names: Vec<String>,
    /// One row per output time, in the order of `names`.
    pub values: Vec<Vec<f64>>,
}

impl Track {
    /// The outputs of `sys` along `traj` under a copy of the run's controller.
    pub fn of_run(
        sys: &dyn System,
        p: &[f64],
        traj: &Trajectory,
        mut controller: impl Controller,
    ) -> Track {
        let names = sys.output_names();
        let mut r = vec![0.0; sys.nr()];
        let mut out = vec![0.0; names.len()];
        let values = traj
            .t
            .iter()
            .zip(&traj.x)
            .map(|(&t, x)| {
                controller.control(t, x, &mut r);
                sys.outputs(x, &r, t, p, &mut out);
                out.clone()
            })
            .collect();
        Track { names, values }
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

    /// The outputs as a trajectory over `t` (for the outputs' plot).
    pub fn as_trajectory(&self, t: &[f64]) -> Trajectory {
        Trajectory {
            names: self.names.clone(),
            nq: self.names.len(),
            t: t.to_vec(),
            x: self.values.clone(),
        }
    }
}
