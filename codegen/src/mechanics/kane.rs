//! Kane's method for holonomic systems with independent coordinates and speeds
//! (Kane & Levinson, *Dynamics: Theory and Applications*, 1985, ch. 5 and 6; SymPy's
//! `KanesMethod`).
//!
//! Given the kinematic differential equations `k_kq̇(q, t) q̇ + k_ku(q, t) u + f_k(q, t) = 0`
//! (linear in `q̇` and `u`; `k_kq̇` diagonal here), velocities are written in terms of `u` by
//! substituting `q̇ = −k_kq̇⁻¹(k_ku u + f_k)`. With partial velocities `vᵣ = ∂v/∂uᵣ` and
//! partial angular velocities `ωᵣ = ∂ω/∂uᵣ`, the generalized active and inertia forces are
//!
//! ```text
//!     Fᵣ  = Σ_loads vᵣ·F + ωᵣ·T
//!     Fᵣ* = −Σ_bodies [ m a·vᵣ + (I·α + ω × I·ω)·ωᵣ ],
//! ```
//! and `Fᵣ + Fᵣ* = 0`. Because `a = Σₛ vₛ u̇ₛ + a⁰` (and likewise `α = Σₛ ωₛ u̇ₛ + α⁰`),
//! `Fᵣ* = −(Σₛ Mᵣₛ u̇ₛ + nᵣ)` with
//!
//! ```text
//!     Mᵣₛ = Σ m vᵣ·vₛ + ωᵣ·I·ωₛ,     nᵣ = Σ m vᵣ·a⁰ + ωᵣ·(I·α⁰ + ω × I·ω),
//! ```
//! so `M u̇ = f` with `f = Fᵣ − nᵣ` (SymPy's `mass_matrix` and `forcing`). The full forms
//! over `x = [q; u]` are `M_full = diag(k_kq̇, M)` and `F_full = [−(k_ku u + f_k); f]`.
//!
//! Masses enter linearly. Each sum over bodies is built term by term and then collected in
//! the masses: `Σᵢ mᵢ X = (Σᵢ mᵢ) X` for equal `X` (one DAG node), so the chain's repeated
//! partial velocities give one term per pair of links with a suffix sum of masses, instead
//! of one term per particle.

use super::MechanicsError;
use super::body::{Body, Load};
use super::frame::{FrameId, World};
use super::vector::Vector;
use crate::expr::hash::{FxHashMap, FxHashSet};
use crate::expr::{Context, ExprId, Matrix, Node, Rational};

/// Kane's method over independent coordinates `q` and speeds `u` in the inertial frame.
#[derive(Clone, Debug)]
pub struct KanesMethod {
    frame: FrameId,
    q: Vec<ExprId>,
    u: Vec<ExprId>,
    kd_eqs: Vec<ExprId>,
}

/// The outputs of [`KanesMethod::kanes_equations`].
#[derive(Clone, Debug)]
pub struct KaneEquations {
    /// `Fᵣ` (column).
    pub fr: Matrix,
    /// `Fᵣ*` (column).
    pub frstar: Matrix,
    /// `M` (`nu × nu`).
    pub mass_matrix: Matrix,
    /// `f` (column).
    pub forcing: Matrix,
    /// `diag(k_kq̇, M)`.
    pub mass_matrix_full: Matrix,
    /// `[−(k_ku u + f_k); f]`.
    pub forcing_full: Matrix,
    /// `q̇ᵢ → expression in q, u` (SymPy's `kindiffdict`).
    pub kindiff: Vec<(ExprId, ExprId)>,
}

/// The time derivative node `ẋ` of a dynamic symbol `x`.
fn dot_of(ctx: &mut Context, x: ExprId) -> Result<ExprId, MechanicsError> {
    match *ctx.node(x) {
        Node::Dyn { sym, order } => Ok(ctx.dyn_derivative(sym, order + 1)),
        _ => Err(MechanicsError::Unsupported(
            "coordinates and speeds must be dynamic symbols".into(),
        )),
    }
}

/// `Σ terms`, collected linearly in the symbols `syms` (see the module docs).
pub fn collect_linear(ctx: &mut Context, terms: Vec<ExprId>, syms: &FxHashSet<ExprId>) -> ExprId {
    let s = ctx.sum(terms);
    let Node::Add { constant, terms } = ctx.node(s).clone() else {
        return s;
    };
    // rest -> [(symbol, coefficient)], in order of first appearance (deterministic).
    let mut index: FxHashMap<ExprId, usize> = FxHashMap::default();
    let mut groups: Vec<(ExprId, Vec<(ExprId, Rational)>)> = Vec::new();
    let mut other: Vec<ExprId> = vec![ctx.num(constant)];
    for &(mono, c) in terms.iter() {
        let split = if syms.contains(&mono) {
            Some((mono, ctx.one()))
        } else if let Node::Mul { factors, .. } = ctx.node(mono).clone() {
            factors
                .iter()
                .position(|&(b, k)| k == 1 && syms.contains(&b))
                .map(|i| {
                    let rest: Vec<ExprId> = factors
                        .iter()
                        .enumerate()
                        .filter(|&(j, _)| j != i)
                        .map(|(_, &(b, k))| ctx.pow(b, k))
                        .collect();
                    (factors[i].0, ctx.product(rest))
                })
        } else {
            None
        };
        match split {
            Some((sym, rest)) => {
                let g = *index.entry(rest).or_insert_with(|| {
                    groups.push((rest, Vec::new()));
                    groups.len() - 1
                });
                groups[g].1.push((sym, c));
            }
            None => other.push(ctx.scale(mono, c)),
        }
    }
    for (rest, members) in groups {
        let c0 = members[0].1;
        let term = if members.iter().all(|m| m.1 == c0) {
            let ms = ctx.sum(members.iter().map(|m| m.0));
            let k = ctx.num(c0);
            ctx.product([k, rest, ms])
        } else {
            let parts: Vec<ExprId> = members.iter().map(|&(m, c)| ctx.scale(m, c)).collect();
            let ms = ctx.sum(parts);
            ctx.mul(rest, ms)
        };
        other.push(term);
    }
    ctx.sum(other)
}

/// `Σ mᵢ·tᵢ + Σ rest`, grouping the pairs `(mᵢ, tᵢ)` by the monomial of `tᵢ`:
/// `Σ_t c_t t (Σ_{i: tᵢ = c_t t} mᵢ)`. Equivalent to building every product and calling
/// [`collect_linear`], without interning the products first (which costs O(n³) nodes for
/// the chain's mass matrix).
fn collect_pairs(
    ctx: &mut Context,
    pairs: Vec<(ExprId, ExprId)>,
    rest: Vec<ExprId>,
    syms: &FxHashSet<ExprId>,
) -> ExprId {
    let mut index: FxHashMap<ExprId, usize> = FxHashMap::default();
    let mut groups: Vec<(ExprId, Vec<(ExprId, Rational)>)> = Vec::new();
    let mut out = rest;
    for (m, t) in pairs {
        let (c, mono) = match ctx.node(t) {
            Node::Num(r) => (*r, ctx.one()),
            _ => {
                // Split off the numeric coefficient: t = c·mono.
                let k = ctx.coefficient(t);
                let mono = if k.is_one() {
                    t
                } else {
                    ctx.scale(t, k.recip().unwrap_or(Rational::ONE))
                };
                (k, mono)
            }
        };
        let g = *index.entry(mono).or_insert_with(|| {
            groups.push((mono, Vec::new()));
            groups.len() - 1
        });
        groups[g].1.push((m, c));
    }
    for (mono, members) in groups {
        let c0 = members[0].1;
        let term = if members.iter().all(|m| m.1 == c0) {
            let ms = ctx.sum(members.iter().map(|m| m.0));
            let k = ctx.num(c0);
            ctx.product([k, mono, ms])
        } else {
            let parts: Vec<ExprId> = members.iter().map(|&(m, c)| ctx.scale(m, c)).collect();
            let ms = ctx.sum(parts);
            ctx.mul(mono, ms)
        };
        out.push(term);
    }
    collect_linear(ctx, out, syms)
}

/// `m·t` as a pair to collect if `m` is a mass symbol, else as a built product.
fn push_weighted(
    ctx: &mut Context,
    masses: &FxHashSet<ExprId>,
    m: ExprId,
    t: ExprId,
    pairs: &mut Vec<(ExprId, ExprId)>,
    terms: &mut Vec<ExprId>,
) {
    if masses.contains(&m) {
        pairs.push((m, t));
    } else {
        terms.push(ctx.mul(m, t));
    }
}

/// Per body: velocity-level data after the kinematic substitution.
struct BodyKinematics {
    mass: ExprId,
    /// Partial velocities of the mass centre, one per speed.
    partial_v: Vec<Vector>,
    /// Acceleration of the mass centre with `u̇ = 0`.
    acc0: Vector,
    /// For rigid bodies: frame, inertia, partial angular velocities, ω and α⁰, all in the
    /// body frame.
    rot: Option<Rotational>,
}

struct Rotational {
    inertia: [[ExprId; 3]; 3],
    partial_w: Vec<[ExprId; 3]>,
    omega: [ExprId; 3],
    alpha0: [ExprId; 3],
}

fn mat_vec3(ctx: &mut Context, m: &[[ExprId; 3]; 3], v: [ExprId; 3]) -> [ExprId; 3] {
    let mut out = [ctx.zero(); 3];
    for i in 0..3 {
        let t: Vec<ExprId> = (0..3).map(|k| ctx.mul(m[i][k], v[k])).collect();
        out[i] = ctx.sum(t);
    }
    out
}

fn dot3_terms(ctx: &mut Context, a: [ExprId; 3], b: [ExprId; 3]) -> Vec<ExprId> {
    let mut out = Vec::new();
    for i in 0..3 {
        if !ctx.is_zero(a[i]) && !ctx.is_zero(b[i]) {
            out.push(ctx.mul(a[i], b[i]));
        }
    }
    out
}

impl KanesMethod {
    /// `KanesMethod(frame, q_ind, u_ind, kd_eqs)`.
    pub fn new(frame: FrameId, q: Vec<ExprId>, u: Vec<ExprId>, kd_eqs: Vec<ExprId>) -> KanesMethod {
        KanesMethod {
            frame,
            q,
            u,
            kd_eqs,
        }
    }

    /// `kanes_equations(bodies, loads)`.
    pub fn kanes_equations(
        &self,
        ctx: &mut Context,
        world: &mut World,
        bodies: &[Body],
        loads: &[Load],
    ) -> Result<KaneEquations, MechanicsError> {
        let (nq, nu) = (self.q.len(), self.u.len());
        if self.kd_eqs.len() != nq {
            return Err(MechanicsError::Unsupported(format!(
                "{} kinematic differential equations for {nq} coordinates",
                self.kd_eqs.len()
            )));
        }
        if nq != nu {
            return Err(MechanicsError::Unsupported(
                "only as many speeds as coordinates (no constraints) are supported".into(),
            ));
        }
        let n = self.frame;

        // ---- kinematic differential equations: k_kq̇ q̇ + k_ku u + f_k = 0 ----
        let qdot: Vec<ExprId> = self
            .q
            .iter()
            .map(|&q| dot_of(ctx, q))
            .collect::<Result<_, _>>()?;
        let kd = Matrix::column(self.kd_eqs.clone());
        let k_kqdot = kd.jacobian(ctx, &qdot)?;
        let k_ku = kd.jacobian(ctx, &self.u)?;
        let zero_map: FxHashMap<ExprId, ExprId> = qdot
            .iter()
            .chain(&self.u)
            .map(|&v| (v, ctx.zero()))
            .collect();
        let f_k: Vec<ExprId> = ctx.subs_many(&self.kd_eqs, &zero_map);
        let mut kindiff = Vec::with_capacity(nq);
        let mut kin_rhs = Vec::with_capacity(nq);
        for i in 0..nq {
            for j in 0..nq {
                if i != j && !ctx.is_zero(k_kqdot.get(i, j)) {
                    return Err(MechanicsError::Unsupported(
                        "kinematic equations must each contain one q̇ (a diagonal k_kqdot)".into(),
                    ));
                }
            }
            let d = k_kqdot.get(i, i);
            if ctx.is_zero(d) {
                return Err(MechanicsError::Unsupported(format!(
                    "kinematic equation {i} does not contain {}'",
                    ctx.print(self.q[i], crate::expr::Style::Text)
                )));
            }
            let mut t = vec![f_k[i]];
            for j in 0..nu {
                t.push(ctx.mul(k_ku.get(i, j), self.u[j]));
            }
            let s = ctx.sum(t);
            let rhs = ctx.neg(s); // k_kq̇ q̇ = −(k_ku u + f_k)
            kin_rhs.push(rhs);
            let qd = ctx.div(rhs, d);
            kindiff.push((qdot[i], qd));
        }
        ctx.check()?;
        let kd_map: FxHashMap<ExprId, ExprId> = kindiff.iter().copied().collect();
        let udot: Vec<ExprId> = self
            .u
            .iter()
            .map(|&u| dot_of(ctx, u))
            .collect::<Result<_, _>>()?;
        let udot_zero: FxHashMap<ExprId, ExprId> = udot.iter().map(|&v| (v, ctx.zero())).collect();

        // ---- per body kinematics ----
        let mut kin = Vec::with_capacity(bodies.len());
        for b in bodies {
            let (point, frame) = match b {
                Body::Particle(p) => (p.point, None),
                Body::Rigid(r) => (r.masscenter, Some(r.frame)),
            };
            let v = world.vel(ctx, point, n)?.subs(ctx, &kd_map);
            let partial_v = self
                .u
                .iter()
                .map(|&u| v.diff(ctx, u))
                .collect::<Result<Vec<_>, _>>()?;
            let a = world.dt(ctx, &v, n)?.subs(ctx, &kd_map);
            let acc0 = a.subs(ctx, &udot_zero);
            let rot = match (b, frame) {
                (Body::Rigid(r), Some(f)) => {
                    let w = world.ang_vel(ctx, f, n)?.subs(ctx, &kd_map);
                    let pw = self
                        .u
                        .iter()
                        .map(|&u| w.diff(ctx, u))
                        .collect::<Result<Vec<_>, _>>()?;
                    let alpha = world
                        .dt(ctx, &w, n)?
                        .subs(ctx, &kd_map)
                        .subs(ctx, &udot_zero);
                    let partial_w = pw
                        .iter()
                        .map(|x| world.express(ctx, x, f))
                        .collect::<Result<Vec<_>, _>>()?;
                    Some(Rotational {
                        inertia: r.inertia,
                        partial_w,
                        omega: world.express(ctx, &w, f)?,
                        alpha0: world.express(ctx, &alpha, f)?,
                    })
                }
                _ => None,
            };
            kin.push(BodyKinematics {
                mass: b.mass(),
                partial_v,
                acc0,
                rot,
            });
        }
        let masses: FxHashSet<ExprId> = bodies
            .iter()
            .map(|b| b.mass())
            .filter(|&m| matches!(ctx.node(m), Node::Sym(_)))
            .collect();

        // ---- generalized active forces ----
        // The velocity (or angular velocity) each load does work through, and the load.
        let mut load_kin: Vec<(Vector, &Vector)> = Vec::with_capacity(loads.len());
        for load in loads {
            load_kin.push(match load {
                Load::Force { point, force } => {
                    (world.vel(ctx, *point, n)?.subs(ctx, &kd_map), force)
                }
                Load::Torque { frame, torque } => {
                    (world.ang_vel(ctx, *frame, n)?.subs(ctx, &kd_map), torque)
                }
            });
        }
        let mut fr = Vec::with_capacity(nu);
        for r in 0..nu {
            let mut terms = Vec::new();
            for (v, load) in &load_kin {
                let vr = v.diff(ctx, self.u[r])?;
                terms.extend(world.dot_terms(ctx, &vr, load)?);
            }
            fr.push(collect_linear(ctx, terms, &masses));
        }

        // ---- generalized inertia forces: M and n ----
        let mut mm = Matrix::zeros(ctx, nu, nu);
        let mut nonmm = Vec::with_capacity(nu);
        for r in 0..nu {
            for s in r..nu {
                let mut pairs = Vec::new();
                let mut terms = Vec::new();
                for k in &kin {
                    for t in world.dot_terms(ctx, &k.partial_v[r], &k.partial_v[s])? {
                        push_weighted(ctx, &masses, k.mass, t, &mut pairs, &mut terms);
                    }
                    if let Some(rot) = &k.rot {
                        let iws = mat_vec3(ctx, &rot.inertia, rot.partial_w[s]);
                        terms.extend(dot3_terms(ctx, rot.partial_w[r], iws));
                    }
                }
                let e = collect_pairs(ctx, pairs, terms, &masses);
                mm.set(r, s, e);
                mm.set(s, r, e);
            }
            let mut pairs = Vec::new();
            let mut terms = Vec::new();
            for k in &kin {
                for t in world.dot_terms(ctx, &k.partial_v[r], &k.acc0)? {
                    push_weighted(ctx, &masses, k.mass, t, &mut pairs, &mut terms);
                }
                if let Some(rot) = &k.rot {
                    // I·α⁰ + ω × (I·ω)
                    let ia = mat_vec3(ctx, &rot.inertia, rot.alpha0);
                    let iw = mat_vec3(ctx, &rot.inertia, rot.omega);
                    let gyro = super::vector::cross3(ctx, rot.omega, iw);
                    let tot = [0, 1, 2].map(|i| ctx.add(ia[i], gyro[i]));
                    terms.extend(dot3_terms(ctx, rot.partial_w[r], tot));
                }
            }
            nonmm.push(collect_pairs(ctx, pairs, terms, &masses));
        }

        // ---- assemble ----
        let mut forcing = Vec::with_capacity(nu);
        let mut frstar = Vec::with_capacity(nu);
        for r in 0..nu {
            let f = ctx.sub(fr[r], nonmm[r]);
            forcing.push(collect_linear(ctx, vec![f], &masses));
            let mut t: Vec<ExprId> = (0..nu).map(|s| ctx.mul(mm.get(r, s), udot[s])).collect();
            t.push(nonmm[r]);
            let s = ctx.sum(t);
            frstar.push(ctx.neg(s));
        }
        let nx = nq + nu;
        let mut mfull = Matrix::zeros(ctx, nx, nx);
        for i in 0..nq {
            for j in 0..nq {
                mfull.set(i, j, k_kqdot.get(i, j));
            }
        }
        for i in 0..nu {
            for j in 0..nu {
                mfull.set(nq + i, nq + j, mm.get(i, j));
            }
        }
        let mut ffull = kin_rhs;
        ffull.extend(forcing.iter().copied());
        ctx.check()?;
        Ok(KaneEquations {
            fr: Matrix::column(fr),
            frstar: Matrix::column(frstar),
            mass_matrix: mm,
            forcing: Matrix::column(forcing),
            mass_matrix_full: mfull,
            forcing_full: Matrix::column(ffull),
            kindiff,
        })
    }
}

/// Kinetic energy `T = Σ ½ m v·v + ½ ω·I·ω` of the bodies in `frame` (SymPy's
/// `kinetic_energy`), after substituting the kinematic equations `kindiff`.
pub fn kinetic_energy(
    ctx: &mut Context,
    world: &mut World,
    frame: FrameId,
    bodies: &[Body],
    kindiff: &[(ExprId, ExprId)],
) -> Result<ExprId, MechanicsError> {
    let kd_map: FxHashMap<ExprId, ExprId> = kindiff.iter().copied().collect();
    let mut terms = Vec::new();
    let half = ctx.rational(1, 2);
    for b in bodies {
        let (point, rot) = match b {
            Body::Particle(p) => (p.point, None),
            Body::Rigid(r) => (r.masscenter, Some((r.frame, r.inertia))),
        };
        let v = world.vel(ctx, point, frame)?.subs(ctx, &kd_map);
        let vv = world.dot(ctx, &v, &v)?;
        terms.push(ctx.product([half, b.mass(), vv]));
        if let Some((f, inertia)) = rot {
            let w = world.ang_vel(ctx, f, frame)?.subs(ctx, &kd_map);
            let wb = world.express(ctx, &w, f)?;
            let iw = mat_vec3(ctx, &inertia, wb);
            let t = dot3_terms(ctx, wb, iw);
            let s = ctx.sum(t);
            terms.push(ctx.mul(half, s));
        }
    }
    let t = ctx.sum(terms);
    ctx.check()?;
    Ok(t)
}
