//! The [`System`] trait: what the runtime needs from a model.
//!
//! A model is the first-order form of Kane's equations over the state `x = [q; u]`,
//!
//! ```text
//!     M_full(x) ẋ = F_full(x, r, t),
//! ```
//!
//! with `r` the inputs (for the cart pendulum `r = [f]`) and `p` the parameters. Generated
//! modules implement this trait (behind the `runtime` feature of a generated crate), and so
//! does an adapter over the IR interpreter of pydy-codegen.
//!
//! Matrices are passed as **row-major flat slices**: entry `(i, j)` of an `rows × cols`
//! matrix is `out[i * cols + j]`. Implementations must not allocate.

/// A model the runtime can integrate, linearize and control.
pub trait System {
    /// Number of generalized coordinates `q`.
    fn nq(&self) -> usize;
    /// Number of generalized speeds `u`.
    fn nu(&self) -> usize;
    /// Number of inputs `r`.
    fn nr(&self) -> usize;
    /// Number of parameters `p`.
    fn np(&self) -> usize;
    /// Length of the state `x = [q; u]`.
    fn nx(&self) -> usize {
        self.nq() + self.nu()
    }
    /// The model's name (a Rust identifier, e.g. `cart_pendulum_5`).
    fn name(&self) -> &str;
    /// Parameter names, in the order of `p`.
    fn parameter_names(&self) -> Vec<String>;
    /// Coordinate names, in the order of `q`.
    fn coordinate_names(&self) -> Vec<String>;
    /// Speed names, in the order of `u`.
    fn speed_names(&self) -> Vec<String>;
    /// Input names, in the order of `r`.
    fn input_names(&self) -> Vec<String>;
    /// Default parameter values from the model file.
    fn default_parameters(&self) -> Vec<f64>;

    /// `M_full(x)`, `nx × nx`, row-major into `out`.
    fn mass_matrix_full(&self, x: &[f64], p: &[f64], out: &mut [f64]);
    /// `F_full(x, r, t)`, length `nx`.
    fn forcing_full(&self, x: &[f64], r: &[f64], t: f64, p: &[f64], out: &mut [f64]);
    /// `∂F_full/∂x`, `nx × nx`, row-major.
    fn forcing_full_jacobian_x(&self, x: &[f64], r: &[f64], t: f64, p: &[f64], out: &mut [f64]);
    /// `∂F_full/∂r`, `nx × nr`, row-major.
    fn forcing_full_jacobian_r(&self, x: &[f64], r: &[f64], t: f64, p: &[f64], out: &mut [f64]);
    /// `∂(M_full(x) v)/∂x`, `nx × nx`, row-major.
    fn mass_matrix_full_times_jacobian_x(&self, x: &[f64], v: &[f64], p: &[f64], out: &mut [f64]);
    /// `ẋ = M_full(x)⁻¹ F_full(x, r, t)`, length `nx`.
    fn rhs(&self, t: f64, x: &[f64], r: &[f64], p: &[f64], out: &mut [f64]);

    /// Total mechanical energy `T + V` at `x`, if the model provides it (a diagnostic for
    /// conservative open-loop runs).
    fn total_energy(&self, _x: &[f64], _p: &[f64]) -> Option<f64> {
        None
    }

    /// Number of dependent coordinates: the last `n_dependent_q()` entries of `q` (0 for
    /// unconstrained models).
    fn n_dependent_q(&self) -> usize {
        0
    }
    /// Number of dependent speeds: the last `n_dependent_u()` entries of `u`.
    fn n_dependent_u(&self) -> usize {
        0
    }
    /// The configuration constraints `f_c(q)`, length `n_dependent_q()` (zero when `q` is
    /// consistent). The default writes nothing: no constraints.
    fn configuration_constraints(&self, _q: &[f64], _p: &[f64], _out: &mut [f64]) {}
    /// `∂f_c/∂q`, `n_dependent_q() × nq`, row-major.
    fn configuration_constraints_jacobian_q(&self, _q: &[f64], _p: &[f64], _out: &mut [f64]) {}
    /// The velocity constraints `f_v(q, u, t)`, length `n_dependent_u()` (zero when `u` is
    /// consistent).
    fn velocity_constraints(
        &self,
        _q: &[f64],
        _u: &[f64],
        _r: &[f64],
        _t: f64,
        _p: &[f64],
        _out: &mut [f64],
    ) {
    }
    /// `∂f_v/∂q`, `n_dependent_u() × nq`, row-major.
    fn velocity_constraints_jacobian_q(
        &self,
        _q: &[f64],
        _u: &[f64],
        _r: &[f64],
        _t: f64,
        _p: &[f64],
        _out: &mut [f64],
    ) {
    }
    /// `∂f_v/∂u`, `n_dependent_u() × nu`, row-major.
    fn velocity_constraints_jacobian_u(
        &self,
        _q: &[f64],
        _u: &[f64],
        _r: &[f64],
        _t: f64,
        _p: &[f64],
        _out: &mut [f64],
    ) {
    }
    /// Names of the points the model draws (its `[visual]` section); empty by default.
    fn visual_points(&self) -> Vec<String> {
        Vec::new()
    }
    /// Positions of the drawn points in the inertial frame, `visual_points().len() × 3`
    /// row-major (x, y, z per point).
    fn point_positions(&self, _q: &[f64], _p: &[f64], _out: &mut [f64]) {}
    /// Names of the frames the model's shapes are attached to (its `[visual]` section);
    /// empty by default.
    fn visual_frames(&self) -> Vec<String> {
        Vec::new()
    }
    /// Orientations of the drawn frames, `visual_frames().len() × 9` row-major: per frame
    /// `ᴺR_F` row-major, `[v]_N = ᴺR_F [v]_F`.
    fn frame_orientations(&self, _q: &[f64], _p: &[f64], _out: &mut [f64]) {}
    /// Names of the model's outputs (`[outputs]`, `[constraint_forces]`, the energies);
    /// empty by default.
    fn output_names(&self) -> Vec<String> {
        Vec::new()
    }
    /// The outputs at `x` whose rate is `v` (`output_names().len()` values): accelerations
    /// and constraint forces read `u̇` from `v`.
    fn outputs_at(
        &self,
        _x: &[f64],
        _v: &[f64],
        _r: &[f64],
        _t: f64,
        _p: &[f64],
        _out: &mut [f64],
    ) {
    }
    /// The outputs along the motion: [`System::outputs_at`] at `v = rhs(t, x, r, p)`.
    fn outputs(&self, _x: &[f64], _r: &[f64], _t: f64, _p: &[f64], _out: &mut [f64]) {}
}
