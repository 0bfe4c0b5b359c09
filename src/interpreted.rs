//! A [`System`] that runs the IR interpreter instead of compiled code: any model, right
//! after derivation, without a build step (`pydy-gen simulate` / `eval` on a model file).
//! It runs the very programs the emitter writes, so its results equal the generated
//! code's up to nothing (same operations in the same order).

use pydy_codegen::compile::{CompiledModel, FnKind};
use pydy_codegen::ir::{Args, interpret_into};
use pydy_runtime::System;
use std::cell::RefCell;

/// A compiled (not emitted) model behind the runtime's [`System`] trait.
#[derive(Debug)]
pub struct InterpretedModel {
    model: CompiledModel,
    scratch: RefCell<Vec<f64>>,
}

impl InterpretedModel {
    /// Wrap a compiled model.
    pub fn new(model: CompiledModel) -> InterpretedModel {
        InterpretedModel {
            model,
            scratch: RefCell::new(Vec::new()),
        }
    }

    /// The compiled model.
    pub fn model(&self) -> &CompiledModel {
        &self.model
    }

    fn run(
        &self,
        kind: FnKind,
        x: &[f64],
        inputs: (&[f64], f64, &[f64]),
        p: &[f64],
        out: &mut [f64],
    ) {
        let (r, t, v) = inputs;
        let f = self
            .model
            .function(kind)
            .unwrap_or_else(|| panic!("{} is not generated for this model", kind.name()));
        let nq = self.model.nq();
        assert_eq!(x.len(), self.model.nx(), "state length");
        assert_eq!(p.len(), self.model.np(), "parameter count");
        let args = Args {
            q: &x[..nq],
            u: &x[nq..],
            r,
            t,
            p,
            v,
        };
        interpret_into(&f.program, &args, &mut self.scratch.borrow_mut(), out);
    }
}

impl System for InterpretedModel {
    fn nq(&self) -> usize {
        self.model.nq()
    }
    fn nu(&self) -> usize {
        self.model.nu()
    }
    fn nr(&self) -> usize {
        self.model.nr()
    }
    fn np(&self) -> usize {
        self.model.np()
    }
    fn name(&self) -> &str {
        &self.model.name
    }
    fn parameter_names(&self) -> Vec<String> {
        self.model.parameters.clone()
    }
    fn coordinate_names(&self) -> Vec<String> {
        self.model.coordinates.clone()
    }
    fn speed_names(&self) -> Vec<String> {
        self.model.speeds.clone()
    }
    fn input_names(&self) -> Vec<String> {
        self.model.inputs.clone()
    }
    fn default_parameters(&self) -> Vec<f64> {
        self.model.default_parameters.clone()
    }
    fn mass_matrix_full(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        self.run(FnKind::MassMatrixFull, x, (&[], 0.0, &[]), p, out);
    }
    fn forcing_full(&self, x: &[f64], r: &[f64], t: f64, p: &[f64], out: &mut [f64]) {
        self.run(FnKind::ForcingFull, x, (r, t, &[]), p, out);
    }
    fn forcing_full_jacobian_x(&self, x: &[f64], r: &[f64], t: f64, p: &[f64], out: &mut [f64]) {
        self.run(FnKind::ForcingFullJacobianX, x, (r, t, &[]), p, out);
    }
    fn forcing_full_jacobian_r(&self, x: &[f64], r: &[f64], t: f64, p: &[f64], out: &mut [f64]) {
        self.run(FnKind::ForcingFullJacobianR, x, (r, t, &[]), p, out);
    }
    fn mass_matrix_full_times_jacobian_x(&self, x: &[f64], v: &[f64], p: &[f64], out: &mut [f64]) {
        self.run(
            FnKind::MassMatrixFullTimesJacobianX,
            x,
            (&[], 0.0, v),
            p,
            out,
        );
    }
    fn rhs(&self, t: f64, x: &[f64], r: &[f64], p: &[f64], out: &mut [f64]) {
        self.run(FnKind::Rhs, x, (r, t, &[]), p, out);
    }
    fn total_energy(&self, x: &[f64], p: &[f64]) -> Option<f64> {
        self.model.function(FnKind::TotalEnergy)?;
        let mut e = [0.0];
        self.run(FnKind::TotalEnergy, x, (&[], 0.0, &[]), p, &mut e);
        Some(e[0])
    }
}
