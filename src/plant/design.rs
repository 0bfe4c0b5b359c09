//! The LQR design of a [`Plant`]: the model's `[controller]` weights about its operating
//! point, in the whole state or, for a constrained model or `[controller] states`, in
//! (a subset of) the independent states (`pydy_runtime::reduced_lqr`).

use super::{Plant, PlantError};
use nalgebra::DMatrix;
use pydy_codegen::model::{QWeight, RWeight};
use pydy_runtime::reduced_lqr::{ReducedDesign, design_lqr_reduced};
use pydy_runtime::scenario::{LqrDesign, StateWeight, design_lqr};

/// An LQR design: the law `r = r_eq + K (x_eq − x)` and what it rests on.
#[derive(Clone, Debug)]
pub struct Design {
    /// The design over the design states (`A`, `B`, controllability, `K`, `X`, poles);
    /// its law over the whole state ([`LqrDesign::gain_rows`]).
    pub lqr: LqrDesign,
    /// For a design in the independent states: the reduced model over all of them, the
    /// coupling to the states left out, and the poles of every independent state.
    pub reduced: Option<ReducedDesign>,
}

impl Plant {
    /// The model's LQR weights as matrices for its system.
    fn weights(&self) -> Result<(StateWeight, DMatrix<f64>), PlantError> {
        let c = &self.model.controller;
        let q = match &c.q {
            QWeight::Ones => StateWeight::Ones,
            QWeight::Identity => StateWeight::Identity,
            QWeight::Matrix(rows) => StateWeight::Matrix(rows.clone()),
        };
        let nr = self.system().nr();
        let r = match &c.r {
            RWeight::Scalar(s) => DMatrix::from_diagonal_element(nr, nr, *s),
            RWeight::Matrix(rows) => {
                if rows.len() != nr || rows.iter().any(|row| row.len() != nr) {
                    return Err(PlantError::Weights {
                        model: self.model.name.clone(),
                        nr,
                    });
                }
                DMatrix::from_fn(nr, nr, |i, j| rows[i][j])
            }
        };
        Ok((q, r))
    }

    /// Does the design run in a part of the state (constraints, or `[controller] states`)?
    fn designs_reduced(&self) -> bool {
        let sys = self.system();
        sys.n_dependent_q() + sys.n_dependent_u() > 0 || self.model.controller.states.is_some()
    }

    /// Linearize about the operating point (made consistent with the constraints for a
    /// reduced design) and design the LQR gain of `[controller]`.
    pub fn design_lqr(&self) -> Result<Design, PlantError> {
        let (model, sys) = (&self.model, self.system());
        if sys.nr() == 0 {
            return Err(PlantError::NoInputs {
                model: model.name.clone(),
            });
        }
        let p = model.parameters();
        let (q, r) = self.weights()?;
        let failed = |source| PlantError::Design {
            model: model.name.clone(),
            source,
        };
        if self.designs_reduced() {
            let (x_eq, r_eq) = self.operating_point()?;
            let states = model.design_states();
            let rd =
                design_lqr_reduced(sys, &p, &x_eq, &r_eq, Some(&states), &q, &r).map_err(failed)?;
            return Ok(Design {
                lqr: rd.design.clone(),
                reduced: Some(rd),
            });
        }
        let op = model.operating_point();
        let x_eq: Vec<f64> = op.q.iter().chain(&op.u).copied().collect();
        let lqr = design_lqr(sys, &p, &x_eq, &op.r, &q, &r).map_err(failed)?;
        Ok(Design { lqr, reduced: None })
    }
}

impl Design {
    /// The law `r = r_eq + K (x_eq − x)` as a Rust module (`core` only) of `const` data and
    /// `fn control(x) -> [f64; NR]`, `K` over the whole state.
    pub fn to_rust(&self, name: &str) -> Result<String, pydy_codegen::CodegenError> {
        let d = &self.lqr;
        let r0: Vec<f64> = d.linear.r0.iter().copied().collect();
        pydy_codegen::gain_module(name, &d.gain_rows(), &d.x_eq, &r0)
    }
}
