//! Every output of the generated-code contract, as expression matrices on the DAG.
//!
//! From an [`EquationsOfMotion`] (`M`, `f`, `M_full`, `F_full` over `x = [q; u]`), derive
//!
//! * `forcing_full_jacobian_x = ∂F_full/∂x` (`nx × nx`, entry `(i, j)` = `∂F_full,i/∂x_j`),
//! * `forcing_full_jacobian_r = ∂F_full/∂r` (`nx × nr`),
//! * `mass_matrix_full_times_jacobian_x = ∂(M_full(x)·v)/∂x` (`nx × nx`) with `v` a vector of
//!   fresh constant symbols, so that linearization `A = M⁻¹(∂F/∂x − ∂(M v)/∂x|_{v = ẋ})` is
//!   exact at any operating point, not only at equilibria,
//! * `total_energy = T + V` when the mechanics layer provides the energies,
//! * for models with drawn points, their positions (`nvp × 3`),
//! * the outputs (`no`): the model's named expressions, with the accelerations `u̇` read from
//!   `v = ẋ`, and the kinetic and potential energy when known,
//! * for constrained models, `f_c(q)` (`nqd`), `∂f_c/∂q` (`nqd × nq`), `f_v(q, u, t)`
//!   (`nud`), `∂f_v/∂q` (`nud × nq`) and `∂f_v/∂u` (`nud × nu`).
//!
//! [`derive_outputs`] gives the matrices that the compiler lowers, and the Jacobians as
//! *what* they differentiate: [`compile`](crate::compile()) builds them on the optimized IR
//! ([`crate::ir::diff`]), where the structure of `F_full` and `M_full v` is shared, not on
//! the DAG, where each derivative of an n-ary product is multiplied out (`O(n⁴)` work at
//! `n` links). The symbolic Jacobians on the DAG ([`Context::diff`], memoized per node and
//! variable) are an independent route, filled in on request by
//! [`Outputs::with_symbolic_jacobians`] (the tests compare the two).

use crate::error::CodegenError;
use crate::expr::{Context, ExprId, Matrix, Node};
use crate::mechanics::EquationsOfMotion;

/// The contract outputs of one model, plus the atoms they are functions of.
#[derive(Clone, Debug)]
pub struct Outputs {
    /// Model name.
    pub name: String,
    /// Coordinates `q` (dynamic symbols).
    pub q: Vec<ExprId>,
    /// Speeds `u` (dynamic symbols).
    pub u: Vec<ExprId>,
    /// Inputs `r`.
    pub r: Vec<ExprId>,
    /// Parameters `p`.
    pub p: Vec<ExprId>,
    /// The fresh symbols `v` of `mass_matrix_full_times_jacobian_x`.
    pub v: Vec<ExprId>,
    /// Default parameter values.
    pub default_params: Vec<f64>,
    /// `M(q)`, `nu × nu`.
    pub mass_matrix: Matrix,
    /// `f(q, u, r, t)`, `nu × 1`.
    pub forcing: Matrix,
    /// `M_full(x)`, `nx × nx`.
    pub mass_matrix_full: Matrix,
    /// `F_full(x, r, t)`, `nx × 1`.
    pub forcing_full: Matrix,
    /// `∂F_full/∂x`, `nx × nx`, on the DAG (only after [`Outputs::with_symbolic_jacobians`]).
    pub forcing_full_jacobian_x: Option<Matrix>,
    /// `∂F_full/∂r`, `nx × nr`, on the DAG (as above).
    pub forcing_full_jacobian_r: Option<Matrix>,
    /// `∂(M_full(x)·v)/∂x`, `nx × nx`, on the DAG (as above).
    pub mass_matrix_full_times_jacobian_x: Option<Matrix>,
    /// `T + V`, `1 × 1`, if known.
    pub total_energy: Option<Matrix>,
    /// Names of the drawn points (empty: no `point_positions`).
    pub point_names: Vec<String>,
    /// Their positions, `nvp × 3`, functions of `q` and `p`.
    pub point_positions: Matrix,
    /// Names of the drawn frames (empty: no `frame_orientations`).
    pub frame_names: Vec<String>,
    /// Their direction cosine matrices `ᴺR_F`, `nvf × 9` (row-major per frame).
    pub frame_orientations: Matrix,
    /// The constraint outputs, if the model has constraints.
    pub constraints: Option<ConstraintOutputs>,
    /// The names of `outputs_at`'s entries (`OUTPUTS`).
    pub output_names: Vec<String>,
    /// `outputs_at(x, v, r, t, p)`, `no × 1`: the model's outputs with every acceleration
    /// `u̇ᵢ` replaced by `v[nq + i]`, then `T` and `V` when the energy is known.
    pub outputs: Matrix,
    /// `ẋ = [q̇(q, u); u̇]` with `u̇` by the articulated-body algorithm
    /// ([`EquationsOfMotion::order_n`]), `nx × 1`, when the model has it and
    /// `M_full = diag(I, M)`; the order-n `rhs` ([`crate::contract::RhsSolve::OrderN`]).
    pub order_n_rhs: Option<Matrix>,
}

/// The constraint outputs of a constrained model (the last `nqd` coordinates and `nud`
/// speeds are dependent).
#[derive(Clone, Debug)]
pub struct ConstraintOutputs {
    /// Number of dependent coordinates.
    pub nqd: usize,
    /// Number of dependent speeds.
    pub nud: usize,
    /// `f_c(q)`, `nqd × 1`.
    pub configuration: Matrix,
    /// `∂f_c/∂q`, `nqd × nq`.
    pub configuration_jacobian_q: Matrix,
    /// `f_v(q, u, t)`, `nud × 1`.
    pub velocity: Matrix,
    /// `∂f_v/∂q`, `nud × nq`.
    pub velocity_jacobian_q: Matrix,
    /// `∂f_v/∂u`, `nud × nu`.
    pub velocity_jacobian_u: Matrix,
}

fn constraint_outputs(
    ctx: &mut Context,
    eom: &EquationsOfMotion,
) -> Result<Option<ConstraintOutputs>, CodegenError> {
    let c = &eom.constraints;
    if c.is_empty() {
        return Ok(None);
    }
    if c.configuration.len() != c.n_dependent_q
        || c.velocity.len() != c.n_dependent_u
        || c.n_dependent_q > eom.q.len()
        || c.n_dependent_u > eom.u.len()
    {
        return Err(CodegenError::Invalid(format!(
            "{} configuration constraints for {} dependent coordinates (of {}), {} velocity constraints for {} dependent speeds (of {})",
            c.configuration.len(),
            c.n_dependent_q,
            eom.q.len(),
            c.velocity.len(),
            c.n_dependent_u,
            eom.u.len()
        )));
    }
    let configuration = Matrix::column(c.configuration.clone());
    let velocity = Matrix::column(c.velocity.clone());
    Ok(Some(ConstraintOutputs {
        nqd: c.n_dependent_q,
        nud: c.n_dependent_u,
        configuration_jacobian_q: configuration.jacobian(ctx, &eom.q)?,
        velocity_jacobian_q: velocity.jacobian(ctx, &eom.q)?,
        velocity_jacobian_u: velocity.jacobian(ctx, &eom.u)?,
        configuration,
        velocity,
    }))
}

impl Outputs {
    /// `[q; u]`, the state atoms.
    pub fn x(&self) -> Vec<ExprId> {
        self.q.iter().chain(&self.u).copied().collect()
    }

    /// The same outputs with the three Jacobians computed symbolically on the DAG.
    pub fn with_symbolic_jacobians(mut self, ctx: &mut Context) -> Result<Outputs, CodegenError> {
        let x = self.x();
        let nx = x.len();
        let jx = self.forcing_full.jacobian(ctx, &x)?;
        let jr = self.forcing_full.jacobian(ctx, &self.r)?;
        let mut mv = Vec::with_capacity(nx);
        for i in 0..nx {
            let mut terms = Vec::with_capacity(nx);
            for (j, &vj) in self.v.iter().enumerate() {
                let m = self.mass_matrix_full.get(i, j);
                if !ctx.is_zero(m) {
                    terms.push(ctx.mul(m, vj));
                }
            }
            mv.push(ctx.sum(terms));
        }
        let mvj = Matrix::column(mv).jacobian(ctx, &x)?;
        ctx.check()?;
        self.forcing_full_jacobian_x = Some(jx);
        self.forcing_full_jacobian_r = Some(jr);
        self.mass_matrix_full_times_jacobian_x = Some(mvj);
        Ok(self)
    }
}

fn check_shape(what: &str, m: &Matrix, rows: usize, cols: usize) -> Result<(), CodegenError> {
    if m.rows != rows || m.cols != cols || m.data.len() != rows * cols {
        return Err(CodegenError::Invalid(format!(
            "{what} is {}×{} ({} entries), expected {rows}×{cols}",
            m.rows,
            m.cols,
            m.data.len()
        )));
    }
    Ok(())
}

/// A fresh constant symbol that no model can name (`·` is not an identifier character).
fn fresh_symbol(ctx: &mut Context, base: &str) -> Result<ExprId, CodegenError> {
    for k in 0.. {
        let name = if k == 0 {
            format!("·{base}")
        } else {
            format!("·{base}·{k}")
        };
        if ctx.lookup_symbol(&name).is_none() {
            return Ok(ctx.symbol(&name)?);
        }
    }
    unreachable!()
}

/// Derive every contract output of `eom` (see the module docs).
pub fn derive_outputs(ctx: &mut Context, eom: &EquationsOfMotion) -> Result<Outputs, CodegenError> {
    ctx.check()?;
    let (nq, nu) = (eom.q.len(), eom.u.len());
    let nx = nq + nu;
    check_shape("mass_matrix", &eom.mass_matrix, nu, nu)?;
    check_shape("forcing", &eom.forcing, nu, 1)?;
    check_shape("mass_matrix_full", &eom.mass_matrix_full, nx, nx)?;
    check_shape("forcing_full", &eom.forcing_full, nx, 1)?;
    if eom.default_params.len() != eom.params.len() {
        return Err(CodegenError::Invalid(format!(
            "{} parameters but {} default values",
            eom.params.len(),
            eom.default_params.len()
        )));
    }
    for (what, atoms) in [("coordinate", &eom.q), ("speed", &eom.u), ("input", &eom.r)] {
        for &a in atoms.iter() {
            if !matches!(ctx.node(a), Node::Dyn { order: 0, .. }) {
                return Err(CodegenError::Invalid(format!(
                    "a {what} is not a dynamic symbol"
                )));
            }
        }
    }
    for &a in &eom.params {
        if !matches!(ctx.node(a), Node::Sym(_)) {
            return Err(CodegenError::Invalid(
                "a parameter is not a constant symbol".into(),
            ));
        }
    }
    let mut v = Vec::with_capacity(nx);
    for i in 0..nx {
        v.push(fresh_symbol(ctx, &format!("v{i}"))?);
    }
    let total_energy = eom.energy.map(|(t, v)| {
        let e = ctx.add(t, v);
        Matrix::column(vec![e])
    });
    let constraints = constraint_outputs(ctx, eom)?;
    let (output_names, outputs) = model_outputs(ctx, eom, &v)?;
    let point_positions = Matrix {
        rows: eom.points.len(),
        cols: 3,
        data: eom.points.iter().flat_map(|(_, p)| *p).collect(),
    };
    let order_n_rhs = order_n_rhs(ctx, eom);
    ctx.check()?;
    Ok(Outputs {
        name: eom.name.clone(),
        q: eom.q.clone(),
        u: eom.u.clone(),
        r: eom.r.clone(),
        p: eom.params.clone(),
        v,
        default_params: eom.default_params.clone(),
        mass_matrix: eom.mass_matrix.clone(),
        forcing: eom.forcing.clone(),
        mass_matrix_full: eom.mass_matrix_full.clone(),
        forcing_full: eom.forcing_full.clone(),
        forcing_full_jacobian_x: None,
        forcing_full_jacobian_r: None,
        mass_matrix_full_times_jacobian_x: None,
        total_energy,
        point_names: eom.points.iter().map(|(n, _)| n.clone()).collect(),
        point_positions,
        frame_names: eom.frames.iter().map(|(n, _)| n.clone()).collect(),
        frame_orientations: Matrix {
            rows: eom.frames.len(),
            cols: 9,
            data: eom.frames.iter().flat_map(|(_, r)| *r).collect(),
        },
        constraints,
        output_names,
        outputs,
        order_n_rhs,
    })
}

/// `[F_full[..nq]; u̇]` when `M_full = diag(I, M)` (the kinematic rows are then `q̇`) and
/// the model has an order-n `u̇` and no constraints.
fn order_n_rhs(ctx: &Context, eom: &EquationsOfMotion) -> Option<Matrix> {
    let udot = eom.order_n.as_ref()?;
    let (nq, nu) = (eom.q.len(), eom.u.len());
    let m = &eom.mass_matrix_full;
    let upper_identity = (0..nq)
        .all(|i| (0..nq + nu).all(|j| m.get(i, j) == if i == j { ctx.one() } else { ctx.zero() }));
    let lower_free = (nq..nq + nu).all(|i| (0..nq).all(|j| ctx.is_zero(m.get(i, j))));
    if !eom.constraints.is_empty() || !upper_identity || !lower_free || udot.rows != nu {
        return None;
    }
    let mut data: Vec<ExprId> = eom.forcing_full.data[..nq].to_vec();
    data.extend_from_slice(&udot.data);
    Some(Matrix::column(data))
}

/// The energies' output names: appended to the model's outputs when the energy is known.
pub(crate) const ENERGY_OUTPUTS: [&str; 2] = ["kinetic_energy", "potential_energy"];

/// The outputs of `outputs_at`: the model's, with `u̇ᵢ → v[nq + i]` (`v` the symbols of
/// `ẋ`), then [`ENERGY_OUTPUTS`] when the energy is known. A coordinate rate left in an
/// output, a repeated name or one of the energies' names is an error.
fn model_outputs(
    ctx: &mut Context,
    eom: &EquationsOfMotion,
    v: &[ExprId],
) -> Result<(Vec<String>, Matrix), CodegenError> {
    let nq = eom.q.len();
    let mut rates = crate::expr::hash::FxHashMap::default();
    for (i, &u) in eom.u.iter().enumerate() {
        rates.insert(ctx.diff_t(u), v[nq + i]);
    }
    let qdot: crate::expr::hash::FxHashSet<ExprId> = eom.q.iter().map(|&q| ctx.diff_t(q)).collect();
    let mut names = Vec::with_capacity(eom.outputs.len() + 2);
    let mut data = Vec::with_capacity(eom.outputs.len() + 2);
    for (name, e) in &eom.outputs {
        if names.contains(name) || (eom.energy.is_some() && ENERGY_OUTPUTS.contains(&name.as_str()))
        {
            return Err(CodegenError::Invalid(format!(
                "the output name `{name}` is used twice"
            )));
        }
        let e = ctx.subs(*e, &rates);
        if crate::mechanics::linsolve::contains_any(ctx, e, &qdot) {
            return Err(CodegenError::Invalid(format!(
                "the output `{name}` depends on a coordinate rate; substitute q̇(q, u) first"
            )));
        }
        names.push(name.clone());
        data.push(e);
    }
    if let Some((t, pot)) = eom.energy {
        names.extend(ENERGY_OUTPUTS.map(String::from));
        data.extend([t, pot]);
    }
    ctx.check()?;
    Ok((names, Matrix::column(data)))
}
