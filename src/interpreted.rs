//! A [`System`] that runs the IR interpreter instead of compiled code: any model, right
//! after derivation, without a build step (`pydy-gen simulate` / `eval` on a model file).
//! It runs the very programs the emitter writes, so its results equal the generated
//! code's up to nothing (same operations in the same order). Lengths are checked against
//! the contract table ([`FnKind::args`], [`FnKind::shape`]).

use pydy_codegen::{Arg, Sizes};
use pydy_codegen::{CompiledModel, FnKind, Scratch};
use pydy_runtime::System;
use std::cell::RefCell;

/// A compiled (not emitted) model behind the runtime's [`System`] trait.
#[derive(Debug)]
pub struct InterpretedModel {
    model: CompiledModel,
    sizes: Sizes,
    scratch: RefCell<Scratch>,
    /// `[q; u]` assembled for the functions that take `q` and `u` separately.
    state: RefCell<Vec<f64>>,
}

impl InterpretedModel {
    /// Wrap a compiled model.
    pub fn new(model: CompiledModel) -> InterpretedModel {
        InterpretedModel {
            sizes: model.sizes(),
            state: RefCell::new(vec![0.0; model.nx()]),
            model,
            scratch: RefCell::new(Scratch::default()),
        }
    }

    /// The compiled model.
    pub fn model(&self) -> &CompiledModel {
        &self.model
    }

    /// Run `kind` on `x = [q; u]`, checking every length against the contract.
    ///
    /// # Panics
    /// If the function is not generated for this model or a length is wrong.
    fn run(
        &self,
        kind: FnKind,
        x: &[f64],
        inputs: (&[f64], f64, &[f64]),
        p: &[f64],
        out: &mut [f64],
    ) {
        assert!(
            self.model.has(kind),
            "{} is not generated for this model",
            kind.name()
        );
        let (r, _, v) = inputs;
        let s = &self.sizes;
        assert_eq!(x.len(), s.nq + s.nu, "state length");
        assert_eq!(p.len(), s.np, "parameter count");
        if kind.args().contains(&Arg::R) {
            assert_eq!(r.len(), s.nr, "input count");
        }
        if kind.args().contains(&Arg::V) {
            assert_eq!(v.len(), s.nq + s.nu, "length of v");
        }
        assert_eq!(
            out.len(),
            kind.shape().len(s),
            "output size of {}",
            kind.name()
        );
        self.model
            .eval_into(kind, x, inputs, p, &mut self.scratch.borrow_mut(), out);
    }

    /// Run a function of `q` (and `u`): `x = [q; u]` is assembled in a reused buffer.
    fn run_qu(
        &self,
        kind: FnKind,
        q: &[f64],
        u: Option<&[f64]>,
        inputs: (&[f64], f64),
        p: &[f64],
        out: &mut [f64],
    ) {
        let s = &self.sizes;
        assert_eq!(q.len(), s.nq, "coordinate count");
        let mut x = self.state.borrow_mut();
        x[..s.nq].copy_from_slice(q);
        if let Some(u) = u {
            assert_eq!(u.len(), s.nu, "speed count");
            x[s.nq..].copy_from_slice(u);
        }
        self.run(kind, &x, (inputs.0, inputs.1, &[]), p, out);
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
        if !self.model.has(FnKind::TotalEnergy) {
            return None;
        }
        let mut e = [0.0];
        self.run(FnKind::TotalEnergy, x, (&[], 0.0, &[]), p, &mut e);
        Some(e[0])
    }
    fn n_dependent_q(&self) -> usize {
        self.sizes.nqd
    }
    fn n_dependent_u(&self) -> usize {
        self.sizes.nud
    }
    fn configuration_constraints(&self, q: &[f64], p: &[f64], out: &mut [f64]) {
        if self.model.has(FnKind::ConfigurationConstraints) {
            self.run_qu(
                FnKind::ConfigurationConstraints,
                q,
                None,
                (&[], 0.0),
                p,
                out,
            );
        }
    }
    fn configuration_constraints_jacobian_q(&self, q: &[f64], p: &[f64], out: &mut [f64]) {
        if self.model.has(FnKind::ConfigurationConstraintsJacobianQ) {
            let k = FnKind::ConfigurationConstraintsJacobianQ;
            self.run_qu(k, q, None, (&[], 0.0), p, out);
        }
    }
    fn velocity_constraints(
        &self,
        q: &[f64],
        u: &[f64],
        r: &[f64],
        t: f64,
        p: &[f64],
        out: &mut [f64],
    ) {
        if self.model.has(FnKind::VelocityConstraints) {
            self.run_qu(FnKind::VelocityConstraints, q, Some(u), (r, t), p, out);
        }
    }
    fn velocity_constraints_jacobian_q(
        &self,
        q: &[f64],
        u: &[f64],
        r: &[f64],
        t: f64,
        p: &[f64],
        out: &mut [f64],
    ) {
        if self.model.has(FnKind::VelocityConstraintsJacobianQ) {
            let k = FnKind::VelocityConstraintsJacobianQ;
            self.run_qu(k, q, Some(u), (r, t), p, out);
        }
    }
    fn velocity_constraints_jacobian_u(
        &self,
        q: &[f64],
        u: &[f64],
        r: &[f64],
        t: f64,
        p: &[f64],
        out: &mut [f64],
    ) {
        if self.model.has(FnKind::VelocityConstraintsJacobianU) {
            let k = FnKind::VelocityConstraintsJacobianU;
            self.run_qu(k, q, Some(u), (r, t), p, out);
        }
    }
    fn visual_points(&self) -> Vec<String> {
        self.model.visual_points.clone()
    }
    fn output_names(&self) -> Vec<String> {
        self.model.output_names.clone()
    }
    fn outputs_at(&self, x: &[f64], v: &[f64], r: &[f64], t: f64, p: &[f64], out: &mut [f64]) {
        self.run(FnKind::OutputsAt, x, (r, t, v), p, out);
    }
    fn outputs(&self, x: &[f64], r: &[f64], t: f64, p: &[f64], out: &mut [f64]) {
        self.run(FnKind::Outputs, x, (r, t, &[]), p, out);
    }
    fn point_positions(&self, q: &[f64], p: &[f64], out: &mut [f64]) {
        if self.model.has(FnKind::PointPositions) {
            self.run_qu(FnKind::PointPositions, q, None, (&[], 0.0), p, out);
        }
    }
    fn visual_frames(&self) -> Vec<String> {
        self.model.visual_frames.clone()
    }
    fn frame_orientations(&self, q: &[f64], p: &[f64], out: &mut [f64]) {
        if self.model.has(FnKind::FrameOrientations) {
            self.run_qu(FnKind::FrameOrientations, q, None, (&[], 0.0), p, out);
        }
    }
}
