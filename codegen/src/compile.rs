//! From equations of motion to one optimized IR program per generated function.
//!
//! [`compile`] derives every contract output ([`crate::outputs`]), lowers each generated
//! function's outputs into its own program ([`crate::ir::lower`]; `rhs` lowers `M` and
//! `F_full` together and appends the `LDLᵀ` solve of [`crate::ir::ldlt`]) and runs the pass
//! pipeline ([`crate::ir::optimize`]). The result, a [`CompiledModel`], is what the emitter
//! writes and what the interpreter runs ([`CompiledModel::eval`]).

use crate::contract::{Presence, Sizes};
use crate::emit::ident::{check_identifier, check_model_name};
use crate::error::CodegenError;
use crate::expr::{Context, ExprId, Matrix, Node};
use crate::ir::{
    self, Args, Inst, Lowering, Output, PassStats, Program, Signature, interpret_into,
};
use crate::mechanics::EquationsOfMotion;
use crate::outputs::{Outputs, derive_outputs};

pub use crate::contract::{Arg, FnKind, RhsSolve};

/// One generated function: its optimized program (one output) and the pass statistics.
#[derive(Clone, Debug)]
pub struct Function {
    /// Which function.
    pub kind: FnKind,
    /// The optimized program.
    pub program: Program,
    /// Operation counts after lowering and after each pass.
    pub stats: Vec<PassStats>,
}

/// Reusable buffers of [`CompiledModel::eval_into`].
#[derive(Clone, Debug, Default)]
pub struct Scratch {
    values: Vec<f64>,
    matrix: Vec<f64>,
}

/// Everything the emitter needs, and an interpreter for it.
#[derive(Clone, Debug)]
pub struct CompiledModel {
    /// Model name (a validated Rust identifier).
    pub name: String,
    /// Parameter names, in order.
    pub parameters: Vec<String>,
    /// Coordinate names.
    pub coordinates: Vec<String>,
    /// Speed names.
    pub speeds: Vec<String>,
    /// Input names.
    pub inputs: Vec<String>,
    /// Default parameter values (finite).
    pub default_parameters: Vec<f64>,
    /// Names of the drawn points (`VISUAL_POINTS`), empty without `point_positions`.
    pub visual_points: Vec<String>,
    /// Dependent coordinates and speeds (`NQD`, `NUD`), if the model is constrained.
    pub constraints: Option<(usize, usize)>,
    /// How `rhs` solves: by [`RhsSolve::Ldlt`] its program is in `functions`; by
    /// [`RhsSolve::Lu`] it has none (it runs `mass_matrix_full`, `forcing_full` and
    /// [`ir::lu::lu_solve`]).
    pub rhs_solve: RhsSolve,
    /// The functions with a program, in [`FnKind::ALL`] order (each present per
    /// [`FnKind::presence`]).
    pub functions: Vec<Function>,
    /// `mass_matrix_full` and `forcing_full` lowered and optimized as one program (for the
    /// op-count report: what they cost together).
    pub joint_full: Function,
}

fn atom_name(ctx: &Context, e: ExprId) -> String {
    match ctx.node(e) {
        Node::Sym(s) | Node::Dyn { sym: s, .. } => ctx.symbol_name(*s).to_string(),
        _ => String::from("?"),
    }
}

fn lower_one(
    ctx: &Context,
    sig: &Signature,
    mats: &[(&Matrix, &str)],
) -> Result<(Program, Vec<PassStats>), CodegenError> {
    let mut l = Lowering::new(ctx, sig);
    let mut outs = Vec::new();
    for (m, name) in mats {
        outs.push(l.matrix(m, name)?);
    }
    Ok(ir::optimize(l.finish(outs)))
}

/// Is `M_full` structurally symmetric (equal ids across the diagonal)?
fn symmetric(m: &Matrix) -> bool {
    (0..m.rows).all(|i| (0..i).all(|j| m.get(i, j) == m.get(j, i)))
}

/// The `rhs` program: `M_full ẋ = F_full` solved by blocks when `M_full` is block diagonal
/// (an identity block is a copy), otherwise by one `LDLᵀ` of the whole `M_full`.
fn lower_rhs(
    ctx: &Context,
    sig: &Signature,
    o: &Outputs,
) -> Result<(Program, Vec<PassStats>), CodegenError> {
    let nq = o.q.len();
    let nx = nq + o.u.len();
    let m = &o.mass_matrix_full;
    let off_zero = (0..nq).all(|i| (nq..nx).all(|j| ctx.is_zero(m.get(i, j))));
    let blocks: Vec<(usize, usize)> = if off_zero {
        vec![(0, nq), (nq, nx)]
    } else {
        vec![(0, nx)]
    };
    let mut l = Lowering::new(ctx, sig);
    let mut f = Vec::with_capacity(nx);
    for i in 0..nx {
        f.push(l.expr(o.forcing_full.get(i, 0), "forcing_full")?);
    }
    let mut xdot = Vec::with_capacity(nx);
    for (lo, hi) in blocks {
        let identity = (lo..hi)
            .all(|i| (lo..hi).all(|j| m.get(i, j) == if i == j { ctx.one() } else { ctx.zero() }));
        if identity {
            xdot.extend_from_slice(&f[lo..hi]);
            continue;
        }
        let mut lower = Vec::with_capacity(hi - lo);
        for i in lo..hi {
            let mut row = Vec::with_capacity(i - lo + 1);
            for j in lo..=i {
                row.push(l.expr(m.get(i, j), "mass_matrix_full")?);
            }
            lower.push(row);
        }
        let y = ir::ldlt::solve(l.builder(), &lower, &f[lo..hi]);
        xdot.extend(y);
    }
    let out = Output {
        name: "rhs".into(),
        rows: nx,
        cols: 1,
        data: xdot,
    };
    Ok(ir::optimize(l.finish(vec![out])))
}

fn check_names(what: &'static str, names: &[String]) -> Result<(), CodegenError> {
    for n in names {
        check_identifier(what, n)?;
    }
    Ok(())
}

/// The model's input names, for errors.
struct InputNames<'a> {
    q: &'a [String],
    u: &'a [String],
    r: &'a [String],
    p: &'a [String],
}

/// Every input a function's program reads must be one of its contract arguments (a point
/// position that depends on a speed, or a configuration constraint on time, is an error).
fn check_inputs(kind: FnKind, p: &Program, names: &InputNames<'_>) -> Result<(), CodegenError> {
    let nq = names.q.len();
    for inst in &p.insts {
        let Inst::Input(v) = *inst else { continue };
        if kind.locate(v, nq).is_none() {
            let what = match v {
                ir::Var::Q(i) => format!("the coordinate `{}`", names.q[i]),
                ir::Var::U(i) => format!("the speed `{}`", names.u[i]),
                ir::Var::R(i) => format!("the input `{}`", names.r[i]),
                ir::Var::P(i) => format!("the parameter `{}`", names.p[i]),
                ir::Var::T => "time `t`".to_string(),
                ir::Var::V(i) => format!("`v[{i}]`"),
            };
            let args: Vec<&str> = kind.args().iter().map(|a| a.name()).collect();
            return Err(CodegenError::Invalid(format!(
                "`{}` depends on {what}, but its arguments are ({})",
                kind.name(),
                args.join(", ")
            )));
        }
    }
    Ok(())
}

/// Compile `eom` (see the module docs).
pub fn compile(ctx: &mut Context, eom: &EquationsOfMotion) -> Result<CompiledModel, CodegenError> {
    check_model_name(&eom.name)?;
    let o = derive_outputs(ctx, eom)?;
    let parameters: Vec<String> = o.p.iter().map(|&e| atom_name(ctx, e)).collect();
    let coordinates: Vec<String> = o.q.iter().map(|&e| atom_name(ctx, e)).collect();
    let speeds: Vec<String> = o.u.iter().map(|&e| atom_name(ctx, e)).collect();
    let inputs: Vec<String> = o.r.iter().map(|&e| atom_name(ctx, e)).collect();
    check_names("parameter name", &parameters)?;
    check_names("coordinate name", &coordinates)?;
    check_names("speed name", &speeds)?;
    check_names("input name", &inputs)?;
    let mut all: Vec<&String> = parameters
        .iter()
        .chain(&coordinates)
        .chain(&speeds)
        .chain(&inputs)
        .collect();
    all.sort();
    if let Some(w) = all.windows(2).find(|w| w[0] == w[1]) {
        return Err(CodegenError::Invalid(format!(
            "the name `{}` is used twice",
            w[0]
        )));
    }
    for (name, &v) in parameters.iter().zip(&o.default_params) {
        if !v.is_finite() {
            return Err(CodegenError::NonFinite {
                what: format!("the default value of parameter `{name}`"),
                value: v,
            });
        }
    }
    let sig = Signature::of(&o);
    let ctx = &*ctx;
    let rhs_solve = if o.constraints.is_some() || !symmetric(&o.mass_matrix_full) {
        RhsSolve::Lu
    } else {
        RhsSolve::Ldlt
    };
    let names = InputNames {
        q: &coordinates,
        u: &speeds,
        r: &inputs,
        p: &parameters,
    };
    let mut functions = Vec::new();
    for kind in FnKind::ALL {
        let c = o.constraints.as_ref();
        let one = |m: &Matrix| lower_one(ctx, &sig, &[(m, kind.name())]).map(Some);
        let lowered = match kind {
            FnKind::MassMatrix => one(&o.mass_matrix)?,
            FnKind::Forcing => one(&o.forcing)?,
            FnKind::MassMatrixFull => one(&o.mass_matrix_full)?,
            FnKind::ForcingFull => one(&o.forcing_full)?,
            FnKind::ForcingFullJacobianX => one(&o.forcing_full_jacobian_x)?,
            FnKind::ForcingFullJacobianR => one(&o.forcing_full_jacobian_r)?,
            FnKind::MassMatrixFullTimesJacobianX => one(&o.mass_matrix_full_times_jacobian_x)?,
            FnKind::Rhs => match rhs_solve {
                RhsSolve::Ldlt => Some(lower_rhs(ctx, &sig, &o)?),
                RhsSolve::Lu => None,
            },
            FnKind::TotalEnergy => o.total_energy.as_ref().map(one).transpose()?.flatten(),
            FnKind::PointPositions if o.point_names.is_empty() => None,
            FnKind::PointPositions => one(&o.point_positions)?,
            FnKind::ConfigurationConstraints => {
                c.map(|c| one(&c.configuration)).transpose()?.flatten()
            }
            FnKind::ConfigurationConstraintsJacobianQ => c
                .map(|c| one(&c.configuration_jacobian_q))
                .transpose()?
                .flatten(),
            FnKind::VelocityConstraints => c.map(|c| one(&c.velocity)).transpose()?.flatten(),
            FnKind::VelocityConstraintsJacobianQ => c
                .map(|c| one(&c.velocity_jacobian_q))
                .transpose()?
                .flatten(),
            FnKind::VelocityConstraintsJacobianU => c
                .map(|c| one(&c.velocity_jacobian_u))
                .transpose()?
                .flatten(),
        };
        let Some((program, stats)) = lowered else {
            continue;
        };
        check_inputs(kind, &program, &names)?;
        functions.push(Function {
            kind,
            program,
            stats,
        });
    }
    let (program, stats) = lower_one(
        ctx,
        &sig,
        &[
            (&o.mass_matrix_full, "mass_matrix_full"),
            (&o.forcing_full, "forcing_full"),
        ],
    )?;
    let joint_full = Function {
        kind: FnKind::MassMatrixFull,
        program,
        stats,
    };
    Ok(CompiledModel {
        name: o.name.clone(),
        parameters,
        coordinates,
        speeds,
        inputs,
        default_parameters: o.default_params.clone(),
        visual_points: o.point_names.clone(),
        constraints: o.constraints.as_ref().map(|c| (c.nqd, c.nud)),
        rhs_solve,
        functions,
        joint_full,
    })
}

impl CompiledModel {
    /// Number of coordinates.
    pub fn nq(&self) -> usize {
        self.coordinates.len()
    }
    /// Number of speeds.
    pub fn nu(&self) -> usize {
        self.speeds.len()
    }
    /// Number of inputs.
    pub fn nr(&self) -> usize {
        self.inputs.len()
    }
    /// Number of parameters.
    pub fn np(&self) -> usize {
        self.parameters.len()
    }
    /// Length of the state.
    pub fn nx(&self) -> usize {
        self.nq() + self.nu()
    }

    /// The model's sizes, for [`crate::contract::Shape`]s.
    pub fn sizes(&self) -> Sizes {
        let (nqd, nud) = self.constraints.unwrap_or((0, 0));
        Sizes {
            nq: self.nq(),
            nu: self.nu(),
            nr: self.nr(),
            np: self.np(),
            nvp: self.visual_points.len(),
            nqd,
            nud,
        }
    }

    /// The program of a kind, if it has one (`rhs` by LU has none: see [`Self::has`]).
    pub fn function(&self, kind: FnKind) -> Option<&Function> {
        self.functions.iter().find(|f| f.kind == kind)
    }

    /// Is the function generated for this model (per [`FnKind::presence`])?
    pub fn has(&self, kind: FnKind) -> bool {
        match kind.presence() {
            Presence::Always => true,
            Presence::Energy => self.function(kind).is_some(),
            Presence::Points => !self.visual_points.is_empty(),
            Presence::Constraints => self.constraints.is_some(),
        }
    }

    /// Run a function through the interpreter. `x` is `[q; u]`; `v` is only read by
    /// `mass_matrix_full_times_jacobian_x`. Returns the output row-major (`None` if the
    /// function is not generated for this model).
    ///
    /// # Panics
    /// If a slice is shorter than the model needs.
    pub fn eval(
        &self,
        kind: FnKind,
        x: &[f64],
        r: &[f64],
        t: f64,
        p: &[f64],
        v: &[f64],
    ) -> Option<Vec<f64>> {
        if !self.has(kind) {
            return None;
        }
        let mut out = vec![0.0; kind.shape().len(&self.sizes())];
        self.eval_into(kind, x, (r, t, v), p, &mut Scratch::default(), &mut out);
        Some(out)
    }

    /// [`Self::eval`] into `out` (row-major, [`FnKind::shape`]'s length) with `scratch` for
    /// the program's values: no allocation once `scratch` has grown. `inputs` is
    /// `(r, t, v)`. `rhs` by LU runs `mass_matrix_full` and `forcing_full` and solves with
    /// [`ir::lu::lu_solve`], exactly as the generated `rhs` does.
    ///
    /// # Panics
    /// If the function is not generated, `x` is shorter than `NX` or `out` has the wrong
    /// length.
    pub fn eval_into(
        &self,
        kind: FnKind,
        x: &[f64],
        inputs: (&[f64], f64, &[f64]),
        p: &[f64],
        scratch: &mut Scratch,
        out: &mut [f64],
    ) {
        let (r, t, v) = inputs;
        let nq = self.nq();
        let args = Args {
            q: &x[..nq],
            u: &x[nq..],
            r,
            t,
            p,
            v,
        };
        if kind == FnKind::Rhs && self.rhs_solve == RhsSolve::Lu {
            let nx = self.nx();
            let (m, f) = (
                self.function(FnKind::MassMatrixFull)
                    .expect("mass_matrix_full"),
                self.function(FnKind::ForcingFull).expect("forcing_full"),
            );
            let a = &mut scratch.matrix;
            a.resize(nx * nx, 0.0);
            interpret_into(&m.program, &args, &mut scratch.values, a);
            interpret_into(&f.program, &args, &mut scratch.values, out);
            ir::lu::lu_solve(nx, a, out);
            return;
        }
        let f = self
            .function(kind)
            .unwrap_or_else(|| panic!("{} is not generated for this model", kind.name()));
        interpret_into(&f.program, &args, &mut scratch.values, out);
    }

    /// A human-readable report: operation counts per function before and after each pass.
    pub fn stats_report(&self) -> String {
        use std::fmt::Write as _;
        let mut s = String::new();
        let _ = writeln!(s, "model {}", self.name);
        let all = self
            .functions
            .iter()
            .map(|f| (f.kind.name(), f))
            .chain(Some((
                "mass_matrix_full + forcing_full (joint)",
                &self.joint_full,
            )));
        for (name, f) in all {
            let _ = writeln!(s, "{name}:");
            for st in &f.stats {
                let _ = writeln!(s, "  {:<13} {}", st.pass, st.counts);
            }
        }
        s
    }
}
