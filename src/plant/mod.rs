//! [`Plant`]: a model made runnable, and everything the seed notebook does with it.
//!
//! A plant is a [`Model`] with one [`System`] behind it: the bundled compiled code when this
//! build has the model's structure ([`crate::bundled`]), else the IR interpreter over one
//! fresh derivation ([`InterpretedModel`]; the very programs the emitter writes, so the
//! numbers are the same). On it:
//!
//! * [`Plant::open_loop`], [`Plant::closed_loop`]: simulations from the model's
//!   `[simulation]` start (dependent entries solved from the constraints), inputs driven by
//!   `[simulation.inputs]`, the model's events located, its outputs evaluated along the run;
//! * [`Plant::linearize`], [`Plant::sweep`]: the linearization in the independent states
//!   about the operating point, and eigenvalues against a parameter ([`crate::analysis`]);
//! * [`Plant::design_lqr`]: the LQR design of `[controller]` (in the independent states of a
//!   constrained model, or in `[controller] states`);
//! * [`Plant::scene`]: what the viewer, the GIF and the report draw (`[visual]`);
//! * [`report`]: the text of the report page;
//! * [`json`]: the JSON documents the CLI prints, one shape per concept.
//!
//! Parameters are passed to the system at run time, never baked in, so a bundled structure
//! serves any parameter values.

mod design;
mod error;
pub mod json;
pub mod report;
mod run;
mod scene;

pub use design::Design;
pub use error::PlantError;
pub use run::{CLOSED_LOOP_TOL, OPEN_LOOP_TOL, RK4_STEP, Run, RunOptions, Track};

use crate::Bundled;
use crate::analysis::{self, AnalysisError, Sweep};
use crate::interpreted::InterpretedModel;
use pydy_codegen::CompiledModel;
use pydy_codegen::expr::Context;
use pydy_codegen::mechanics::EquationsOfMotion;
use pydy_codegen::model::{Model, SweepSpec};
use pydy_runtime::System;
use pydy_runtime::constraints::ReducedLinearModel;

/// Where a plant's numbers come from.
#[derive(Clone)]
enum Code {
    /// Compiled at build time ([`crate::BUNDLED`]).
    Bundled(&'static Bundled),
    /// Compiled to IR at run time, run by the interpreter.
    Interpreted(Box<CompiledModel>),
}

/// The equations of motion of a derivation, and the arena their expressions live in.
pub struct Derivation {
    /// The expression arena.
    pub context: Context,
    /// Kane's equations.
    pub equations: EquationsOfMotion,
}

/// A model and the system that runs it (module docs).
pub struct Plant {
    model: Model,
    code: Code,
    sys: Box<dyn System + Send>,
    derivation: Option<Derivation>,
    /// The arena's size after the derivation, if this plant derived the model.
    derived_nodes: Option<usize>,
}

impl Plant {
    /// `model` on the bundled compiled code of its structure, or else derived (once) and
    /// compiled for the interpreter.
    pub fn new(model: Model) -> Result<Plant, PlantError> {
        Plant::build(model, false)
    }

    /// As [`Plant::new`], and keep the equations of motion ([`Plant::derivation`]): derived
    /// once, whether the numbers then come from the bundled code or the interpreter.
    pub fn with_equations(model: Model) -> Result<Plant, PlantError> {
        Plant::build(model, true)
    }

    fn build(model: Model, keep: bool) -> Result<Plant, PlantError> {
        let mut derivation = if keep { Some(derive(&model)?) } else { None };
        let mut derived_nodes = derivation.as_ref().map(|d| d.context.len());
        let code = match crate::bundled_code(&model) {
            Some(b) => Code::Bundled(b),
            None => {
                let mut fresh = None;
                let d = match derivation.as_mut() {
                    Some(d) => d,
                    None => fresh.insert(derive(&model)?),
                };
                derived_nodes = Some(d.context.len());
                // Compiling adds nodes to the arena; the equations' nodes are unchanged.
                let compiled =
                    pydy_codegen::compile(&mut d.context, &d.equations).map_err(|source| {
                        PlantError::Compile {
                            model: model.name.clone(),
                            source,
                        }
                    })?;
                Code::Interpreted(Box::new(compiled))
            }
        };
        let sys = system_of(&code);
        Ok(Plant {
            model,
            code,
            sys,
            derivation,
            derived_nodes,
        })
    }

    /// Another plant of the same model with a system of its own (for another thread: an
    /// interpreted system's scratch is not shared), without the equations.
    pub fn twin(&self) -> Plant {
        Plant {
            model: self.model.clone(),
            code: self.code.clone(),
            sys: system_of(&self.code),
            derivation: None,
            derived_nodes: None,
        }
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The system that runs the model.
    pub fn system(&self) -> &dyn System {
        self.sys.as_ref()
    }

    /// The bundled module that runs the model (`None`: the interpreter).
    pub fn bundled(&self) -> Option<&'static str> {
        match &self.code {
            Code::Bundled(b) => Some(b.name),
            Code::Interpreted(_) => None,
        }
    }

    /// The equations of motion, if kept ([`Plant::with_equations`]).
    pub fn derivation(&self) -> Option<&Derivation> {
        self.derivation.as_ref()
    }

    /// The number of expression nodes the derivation made, if this plant derived the model
    /// (kept its equations, or has no bundled code).
    pub fn derived_nodes(&self) -> Option<usize> {
        self.derived_nodes
    }

    /// The names of the state `x = [q; u]`.
    pub fn state_names(&self) -> Vec<String> {
        let sys = self.system();
        sys.coordinate_names()
            .into_iter()
            .chain(sys.speed_names())
            .collect()
    }

    /// The operating point made consistent with the constraints: `(x0, r0)`
    /// ([`analysis::operating_point`]).
    pub fn operating_point(&self) -> Result<(Vec<f64>, Vec<f64>), AnalysisError> {
        analysis::operating_point(&self.model, self.system())
    }

    /// The linearization in the independent states `[q_ind; u_ind]` about the operating
    /// point ([`analysis::linearize_at_op`]).
    pub fn linearize(&self) -> Result<ReducedLinearModel, AnalysisError> {
        analysis::linearize_at_op(&self.model, self.system())
    }

    /// The names of a linearization's states.
    pub fn linear_state_names(&self, lin: &ReducedLinearModel) -> Vec<String> {
        let names = self.state_names();
        lin.states.iter().map(|&i| names[i].clone()).collect()
    }

    /// The eigenvalues against one parameter at `spec.count` values from `spec.start` to
    /// `spec.stop` (both ends), with the stable ranges ([`analysis::sweep`]).
    pub fn sweep(&self, spec: &SweepSpec) -> Result<Sweep, AnalysisError> {
        analysis::sweep(&self.model, self.system(), &spec.name, &sweep_values(spec))
    }
}

/// The values of a sweep: `count` evenly spaced from `start` to `stop`, both included.
pub fn sweep_values(spec: &SweepSpec) -> Vec<f64> {
    let n = spec.count;
    (0..n)
        .map(|i| spec.start + (spec.stop - spec.start) * i as f64 / (n - 1) as f64)
        .collect()
}

fn system_of(code: &Code) -> Box<dyn System + Send> {
    match code {
        Code::Bundled(b) => (b.new)(),
        Code::Interpreted(c) => Box::new(InterpretedModel::new(c.as_ref().clone())),
    }
}

fn derive(model: &Model) -> Result<Derivation, PlantError> {
    let mut context = Context::new();
    let equations = model
        .derive(&mut context)
        .map_err(|source| PlantError::Derive {
            model: model.name.clone(),
            source,
        })?;
    Ok(Derivation { context, equations })
}
