//! Kane's method (Kane & Levinson, *Dynamics: Theory and Applications*, 1985, ch. 4–6;
//! SymPy's `KanesMethod`), with dependent coordinates and speeds.
//!
//! Phases, one file each:
//!
//! 1. [`kinematics`]: solve `k_q̇ q̇ + k_u u + f_k = 0` for `q̇`; every velocity is then
//!    written in `q`, `u` by substituting it.
//! 2. [`bodies`]: partial velocities `vᵣ = ∂v/∂uᵣ`, partial angular velocities `ωᵣ`, and the
//!    accelerations with `u̇ = 0`.
//! 3. Here: the generalized active and inertia forces over all speeds,
//!
//!    ```text
//!        Fᵣ  = Σ_loads vᵣ·F + ωᵣ·T
//!        Fᵣ* = −Σ_bodies [ m a·vᵣ + T*·ωᵣ ] = −(Σₛ Mᵣₛ u̇ₛ + nᵣ),
//!        Mᵣₛ = Σ m vᵣ·vₛ + ωᵣ·I·ωₛ,   nᵣ = Σ m vᵣ·a⁰ + ωᵣ·T*⁰,
//!    ```
//!    so that `M u̇ = f` with `f = Fᵣ − nᵣ` (SymPy's `mass_matrix` and `forcing`).
//! 4. [`constraints`]: with dependent speeds, the reduced rows and the differentiated
//!    velocity constraints replace those rows.
//!
//! The full forms over `x = [q; u]` are those of SymPy's explicit kinematics:
//! `M_full = diag(1, M)` and `F_full = [q̇(q, u, t); f]`.
//!
//! Masses enter linearly. Each sum over bodies is built term by term and then collected in
//! the masses ([`collect`]), so the chain's repeated partial velocities give one term per
//! pair of links with a suffix sum of masses, instead of one term per particle.

mod auxiliary;
mod bodies;
mod collect;
mod constraints;
mod energy;
mod kinematics;

pub use auxiliary::constraint_forces;
pub(in crate::mechanics) use bodies::BodyKinematics;
pub use bodies::central_inertia;
pub use collect::collect_linear;
pub use energy::kinetic_energy;

use super::MechanicsError;
use super::body::{Body, Load};
use super::eom::Constraints;
use super::ids::FrameId;
use super::linsolve::contains_any;
use super::mat3::{dot3_terms, matvec};
use super::vector::Vector;
use super::world::World;
use crate::expr::hash::{FxHashMap, FxHashSet};
use crate::expr::{Context, ExprId, Matrix, Node};
use bodies::body_kinematics;
use collect::{collect_pairs, push_weighted};
use kinematics::{dot_of, solve_kinematics};

/// Kane's method in an inertial frame: coordinates, speeds, kinematic equations and
/// (optionally) constraints (SymPy's `KanesMethod(N, q_ind, u_ind, kd_eqs, q_dependent,
/// configuration_constraints, u_dependent, velocity_constraints)`).
#[derive(Clone, Debug)]
pub struct KanesMethod {
    frame: FrameId,
    q_ind: Vec<ExprId>,
    u_ind: Vec<ExprId>,
    kd_eqs: Vec<ExprId>,
    q_dep: Vec<ExprId>,
    f_c: Vec<ExprId>,
    u_dep: Vec<ExprId>,
    f_nh: Vec<ExprId>,
}

/// The outputs of [`KanesMethod::kanes_equations`].
#[derive(Clone, Debug)]
pub struct KaneEquations {
    /// `Fᵣ` of the independent speeds, reduced (column).
    pub fr: Matrix,
    /// `Fᵣ*` of the independent speeds, reduced (column).
    pub frstar: Matrix,
    /// `M` (`nu × nu`).
    pub mass_matrix: Matrix,
    /// `f` (column).
    pub forcing: Matrix,
    /// `diag(1, M)`.
    pub mass_matrix_full: Matrix,
    /// `[q̇; f]`.
    pub forcing_full: Matrix,
    /// `q̇ᵢ → expression in q, u` (SymPy's `kindiffdict`).
    pub kindiff: Vec<(ExprId, ExprId)>,
    /// The configuration and velocity-level constraints.
    pub constraints: Constraints,
    /// `u̇` by the articulated-body algorithm when the system is a tree of joint rates
    /// without constraints (`mechanics::order_n`), else `None`.
    pub order_n: Option<Vec<ExprId>>,
}

impl KanesMethod {
    /// `KanesMethod(frame, q_ind, u_ind, kd_eqs)`: one kinematic equation per coordinate.
    pub fn new(frame: FrameId, q: Vec<ExprId>, u: Vec<ExprId>, kd_eqs: Vec<ExprId>) -> KanesMethod {
        KanesMethod {
            frame,
            q_ind: q,
            u_ind: u,
            kd_eqs,
            q_dep: Vec::new(),
            f_c: Vec::new(),
            u_dep: Vec::new(),
            f_nh: Vec::new(),
        }
    }

    /// Dependent coordinates (placed after the independent ones) and their configuration
    /// constraints `f_c(q, t) = 0`, one each. The kinematic equations cover every
    /// coordinate, independent ones first.
    pub fn with_dependent_coordinates(mut self, q_dep: Vec<ExprId>, f_c: Vec<ExprId>) -> Self {
        self.q_dep = q_dep;
        self.f_c = f_c;
        self
    }

    /// Dependent speeds (placed after the independent ones) and the nonholonomic
    /// constraints `f_nh(q, u, t) = 0`, linear in `u`. The velocity-level constraints are
    /// the time derivatives of the configuration constraints, then these; together one per
    /// dependent speed.
    pub fn with_dependent_speeds(mut self, u_dep: Vec<ExprId>, f_nh: Vec<ExprId>) -> Self {
        self.u_dep = u_dep;
        self.f_nh = f_nh;
        self
    }

    fn q(&self) -> Vec<ExprId> {
        self.q_ind.iter().chain(&self.q_dep).copied().collect()
    }

    fn u(&self) -> Vec<ExprId> {
        self.u_ind.iter().chain(&self.u_dep).copied().collect()
    }

    /// `kanes_equations(bodies, loads)`.
    pub fn kanes_equations(
        &self,
        ctx: &mut Context,
        world: &mut World,
        bodies: &[Body],
        loads: &[Load],
    ) -> Result<KaneEquations, MechanicsError> {
        let (q, u) = (self.q(), self.u());
        let (nq, nu) = (q.len(), u.len());
        if self.f_c.len() != self.q_dep.len() {
            return Err(MechanicsError::Count(format!(
                "{} configuration constraints for {} dependent coordinates",
                self.f_c.len(),
                self.q_dep.len()
            )));
        }
        let n_vel = self.f_c.len() + self.f_nh.len();
        if n_vel != self.u_dep.len() {
            return Err(MechanicsError::Count(format!(
                "{n_vel} velocity constraints ({} derivatives of the configuration constraints \
                 and {} nonholonomic ones) for {} dependent speeds",
                self.f_c.len(),
                self.f_nh.len(),
                self.u_dep.len()
            )));
        }
        let n = self.frame;
        let kin = solve_kinematics(ctx, &q, &self.kd_eqs)?;
        let kd_map = &kin.map;
        let moving: FxHashSet<ExprId> = u.iter().chain(kd_map.keys()).copied().collect();
        for &c in &self.f_c {
            if contains_any(ctx, c, &moving) {
                return Err(MechanicsError::Unsupported(
                    "a configuration constraint involves speeds or coordinate rates".into(),
                ));
            }
        }
        let udot: Vec<ExprId> = u
            .iter()
            .map(|&x| dot_of(ctx, x))
            .collect::<Result<_, _>>()?;
        let udot_zero: FxHashMap<ExprId, ExprId> = udot.iter().map(|&v| (v, ctx.zero())).collect();

        let mut kins = Vec::with_capacity(bodies.len());
        for b in bodies {
            kins.push(body_kinematics(ctx, world, n, b, &u, kd_map, &udot_zero)?);
        }
        let masses: FxHashSet<ExprId> = bodies
            .iter()
            .map(|b| b.mass())
            .filter(|&m| matches!(ctx.node(m), Node::Sym(_)))
            .collect();
        let fr = active_forces(ctx, world, n, loads, &u, kd_map, &masses)?;
        let (mm, nonmm) = inertia_forces(ctx, world, &kins, nu, &masses)?;
        let order_n = match self.u_dep.is_empty() && self.q_dep.is_empty() {
            true => order_n_guarded(ctx, world, n, bodies, &kins, &fr),
            false => None,
        };

        // ---- assemble M u̇ = f ----
        let p = self.u_ind.len();
        let f_v = constraints::velocity_constraints(ctx, &self.f_c, &self.f_nh, kd_map);
        let full_f: Vec<ExprId> = (0..nu)
            .map(|r| {
                let f = ctx.sub(fr[r], nonmm[r]);
                collect_linear(ctx, vec![f], &masses)
            })
            .collect();
        let (mass_matrix, forcing, fr_out, nonmm_red, inv_scale) = if self.u_dep.is_empty() {
            let one = ctx.one();
            (mm.clone(), full_f, fr.clone(), nonmm.clone(), one)
        } else {
            let red = constraints::reduce(ctx, &f_v, &u, p, &udot, kd_map)?;
            let m = self.u_dep.len();
            // Reduced row i: scale·Xᵢ + Σₖ coeff[i][k]·X_{p+k}, for X = M rows, f, Fr, n.
            let reduce_col = |ctx: &mut Context, col: &dyn Fn(usize) -> ExprId, i: usize| {
                let mut t = vec![ctx.mul(red.scale, col(i))];
                for k in 0..m {
                    t.push(ctx.mul(red.coeff.get(i, k), col(p + k)));
                }
                ctx.sum(t)
            };
            let inv = ctx.pow(red.scale, -1);
            let mut mass = Matrix::zeros(ctx, nu, nu);
            let mut forcing = Vec::with_capacity(nu);
            let (mut fr_red, mut n_red) = (Vec::with_capacity(p), Vec::with_capacity(p));
            for i in 0..p {
                for s in 0..nu {
                    let e = reduce_col(ctx, &|r| mm.get(r, s), i);
                    mass.set(i, s, e);
                }
                forcing.push(reduce_col(ctx, &|r| full_f[r], i));
                // Fr and the rest of Fr*, for display: without the scale.
                let a = reduce_col(ctx, &|r| fr[r], i);
                fr_red.push(ctx.mul(a, inv));
                let b = reduce_col(ctx, &|r| nonmm[r], i);
                n_red.push(ctx.mul(b, inv));
            }
            for k in 0..m {
                for s in 0..nu {
                    mass.set(p + k, s, red.k_dnh.get(k, s));
                }
                forcing.push(ctx.neg(red.f_dnh[k]));
            }
            (mass, forcing, fr_red, n_red, inv)
        };
        // Fr* of the (reduced) dynamic rows: −(M u̇ / scale + n).
        let rows_out = if self.u_dep.is_empty() { nu } else { p };
        let mut frstar = Vec::with_capacity(rows_out);
        for (r, &n_r) in nonmm_red.iter().enumerate().take(rows_out) {
            let t: Vec<ExprId> = (0..nu)
                .map(|s| ctx.mul(mass_matrix.get(r, s), udot[s]))
                .collect();
            let mu = ctx.sum(t);
            let mu = ctx.mul(mu, inv_scale);
            let s = ctx.add(mu, n_r);
            frstar.push(ctx.neg(s));
        }

        // ---- full forms over x = [q; u] ----
        let nx = nq + nu;
        let mut mfull = Matrix::zeros(ctx, nx, nx);
        for i in 0..nq {
            mfull.set(i, i, ctx.one());
        }
        for i in 0..nu {
            for j in 0..nu {
                mfull.set(nq + i, nq + j, mass_matrix.get(i, j));
            }
        }
        let mut ffull: Vec<ExprId> = kin.kindiff.iter().map(|&(_, e)| e).collect();
        ffull.extend(forcing.iter().copied());
        ctx.check()?;
        Ok(KaneEquations {
            fr: Matrix::column(fr_out),
            frstar: Matrix::column(frstar),
            mass_matrix,
            forcing: Matrix::column(forcing),
            mass_matrix_full: mfull,
            forcing_full: Matrix::column(ffull),
            kindiff: kin.kindiff,
            constraints: Constraints {
                n_dependent_q: self.q_dep.len(),
                n_dependent_u: self.u_dep.len(),
                configuration: self.f_c.clone(),
                velocity: f_v,
            },
            order_n,
        })
    }
}

/// [`super::order_n::accelerations`], which never fails the derivation: an expression
/// error inside it (a division by a structural zero) gives `None` and is forgotten.
fn order_n_guarded(
    ctx: &mut Context,
    world: &mut World,
    n: FrameId,
    bodies: &[Body],
    kins: &[BodyKinematics],
    fr: &[ExprId],
) -> Option<Vec<ExprId>> {
    if ctx.check().is_err() {
        return None;
    }
    let out = super::order_n::accelerations(ctx, world, n, bodies, kins, fr);
    if ctx.check().is_err() {
        ctx.clear_error();
        return None;
    }
    out
}

/// `Fᵣ = Σ_loads vᵣ·F + ωᵣ·T` for every speed, collected in the masses.
fn active_forces(
    ctx: &mut Context,
    world: &mut World,
    n: FrameId,
    loads: &[Load],
    u: &[ExprId],
    kd_map: &FxHashMap<ExprId, ExprId>,
    masses: &FxHashSet<ExprId>,
) -> Result<Vec<ExprId>, MechanicsError> {
    // The velocity (or angular velocity) each load does work through, and the load, both
    // with the solved rates substituted (a damper may be written with q').
    let mut load_kin: Vec<(Vector, Vector)> = Vec::with_capacity(loads.len());
    for load in loads {
        load_kin.push(match load {
            Load::Force { point, force } => (
                world.vel(ctx, *point, n)?.subs(ctx, kd_map),
                force.subs(ctx, kd_map),
            ),
            Load::Torque { frame, torque } => (
                world.ang_vel(ctx, *frame, n)?.subs(ctx, kd_map),
                torque.subs(ctx, kd_map),
            ),
        });
    }
    let mut fr = Vec::with_capacity(u.len());
    for &ur in u {
        let mut terms = Vec::new();
        for (v, load) in &load_kin {
            let vr = v.diff(ctx, ur)?;
            terms.extend(world.dot_terms(ctx, &vr, load)?);
        }
        fr.push(collect_linear(ctx, terms, masses));
    }
    Ok(fr)
}

/// `M` (symmetric, `nu × nu`) and `n` of `Fᵣ* = −(M u̇ + n)`, collected in the masses.
fn inertia_forces(
    ctx: &mut Context,
    world: &mut World,
    kins: &[BodyKinematics],
    nu: usize,
    masses: &FxHashSet<ExprId>,
) -> Result<(Matrix, Vec<ExprId>), MechanicsError> {
    let mut mm = Matrix::zeros(ctx, nu, nu);
    let mut nonmm = Vec::with_capacity(nu);
    for r in 0..nu {
        for s in r..nu {
            let mut pairs = Vec::new();
            let mut terms = Vec::new();
            for k in kins {
                for t in world.dot_terms(ctx, &k.partial_v[r], &k.partial_v[s])? {
                    push_weighted(ctx, masses, k.mass, t, &mut pairs, &mut terms);
                }
                if let Some(rot) = &k.rot {
                    let iws = matvec(ctx, &rot.inertia, rot.partial_w[s]);
                    terms.extend(dot3_terms(ctx, rot.partial_w[r], iws));
                }
            }
            let e = collect_pairs(ctx, pairs, terms, masses);
            mm.set(r, s, e);
            mm.set(s, r, e);
        }
        let mut pairs = Vec::new();
        let mut terms = Vec::new();
        for k in kins {
            for t in world.dot_terms(ctx, &k.partial_v[r], &k.acc0)? {
                push_weighted(ctx, masses, k.mass, t, &mut pairs, &mut terms);
            }
            if let Some(rot) = &k.rot {
                terms.extend(dot3_terms(ctx, rot.partial_w[r], rot.torque0));
            }
        }
        nonmm.push(collect_pairs(ctx, pairs, terms, masses));
    }
    Ok((mm, nonmm))
}
