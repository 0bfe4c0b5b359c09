//! Kane's method on a built model, with the energy and the drawn points.
//!
//! * `T` is [`kinetic_energy`]; `V = −Σ mᵢ g⃗·r(Pᵢ from origin)` over every particle and mass
//!   centre, when the model has gravity and every massive point has a position from the
//!   origin (otherwise the energy is unknown).
//! * Drawn points: the components in the inertial frame of each point's position from the
//!   origin, or, when some point has none, from one common root point (the first declared
//!   point from which every drawn point has a position).

use super::lower::Built;
use crate::expr::{Context, ExprId, Matrix};
use crate::mechanics::{
    EquationsOfMotion, FrameId, KanesMethod, MechanicsError, PointId, World, constraint_forces,
    kinetic_energy,
};

/// Positions of `drawn` in `frame` from the origin or a common root (see the module docs);
/// `None` when no point is a common root.
pub(crate) fn drawn_positions(
    ctx: &mut Context,
    world: &mut World,
    frame: FrameId,
    candidates: &[PointId],
    drawn: &[PointId],
) -> Option<Vec<[ExprId; 3]>> {
    'root: for &root in candidates {
        let mut out = Vec::with_capacity(drawn.len());
        for &p in drawn {
            let Ok(r) = world.pos_from(ctx, p, root) else {
                continue 'root;
            };
            let Ok(c) = world.express(ctx, &r, frame) else {
                continue 'root;
            };
            out.push(c);
        }
        return Some(out);
    }
    None
}

/// `V = −Σ m g⃗·r`, if known.
fn potential(ctx: &mut Context, b: &mut Built) -> Option<ExprId> {
    super::lower::potential_energy(ctx, &mut b.world, b.gravity.as_ref(), &b.bodies, b.origin)
}

/// What the model adds to the mechanics: its name, defaults and drawn points.
pub(crate) struct Extras {
    pub name: String,
    pub defaults: Vec<f64>,
    pub drawn: Vec<(String, PointId)>,
    /// Drawn frames (shapes of `[visual]`), each oriented from the inertial frame.
    pub frames: Vec<(String, FrameId)>,
}

/// Run Kane's method on `b`.
pub(crate) fn derive(
    ctx: &mut Context,
    mut b: Built,
    extras: Extras,
) -> Result<EquationsOfMotion, MechanicsError> {
    let nqi = b.q.len() - b.n_dep_q;
    let nui = b.u.len() - b.n_dep_u;
    let mut kane = KanesMethod::new(
        b.inertial,
        b.q[..nqi].to_vec(),
        b.u[..nui].to_vec(),
        b.kd.clone(),
    );
    if b.n_dep_q > 0 {
        kane = kane.with_dependent_coordinates(b.q[nqi..].to_vec(), b.configuration.clone());
    }
    if b.n_dep_u > 0 {
        kane = kane.with_dependent_speeds(b.u[nui..].to_vec(), b.velocity.clone());
    }
    let eq = kane.kanes_equations(ctx, &mut b.world, &b.bodies, &b.loads)?;
    let energy = match potential(ctx, &mut b) {
        Some(v) => {
            let t = kinetic_energy(ctx, &mut b.world, b.inertial, &b.bodies, &eq.kindiff)?;
            Some((t, v))
        }
        None => None,
    };
    let outputs = outputs_of(ctx, &mut b, &eq.kindiff)?;
    let mut candidates = vec![b.origin];
    candidates.extend(b.point_names.iter().map(|p| p.1));
    let ids: Vec<PointId> = extras.drawn.iter().map(|d| d.1).collect();
    let pos = drawn_positions(ctx, &mut b.world, b.inertial, &candidates, &ids).unwrap_or_default();
    let points = extras
        .drawn
        .into_iter()
        .zip(pos)
        .map(|((n, _), c)| (n, c))
        .collect();
    let mut frames = Vec::with_capacity(extras.frames.len());
    for (n, f) in extras.frames {
        let r = b.world.dcm(ctx, b.inertial, f)?;
        let [a, b, c] = r;
        frames.push((n, [a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2]]));
    }
    ctx.check()?;
    Ok(EquationsOfMotion {
        name: extras.name,
        q: b.q,
        u: b.u,
        r: b.inputs,
        params: b.params,
        default_params: extras.defaults,
        fr: eq.fr,
        frstar: eq.frstar,
        mass_matrix: eq.mass_matrix,
        forcing: eq.forcing,
        mass_matrix_full: eq.mass_matrix_full,
        forcing_full: eq.forcing_full,
        energy,
        constraints: eq.constraints,
        points,
        frames,
        outputs,
        order_n: eq.order_n.map(Matrix::column),
    })
}

/// The model's outputs: `[outputs]` with `q̇ → q̇(q, u)`, then each `[constraint_forces]`
/// entry's components `name[k]` ([`constraint_forces`]).
fn outputs_of(
    ctx: &mut Context,
    b: &mut Built,
    kindiff: &[(ExprId, ExprId)],
) -> Result<Vec<(String, ExprId)>, MechanicsError> {
    let kd = kindiff.iter().copied().collect();
    let mut out: Vec<(String, ExprId)> = b
        .outputs
        .iter()
        .map(|(n, e)| (n.clone(), ctx.subs(*e, &kd)))
        .collect();
    if let Some(aux) = &mut b.aux {
        for f in &aux.forces {
            let r = constraint_forces(
                ctx,
                &mut b.world,
                &mut aux.world,
                b.inertial,
                &b.bodies,
                &b.loads,
                &f.speeds,
                kindiff,
            )?;
            out.extend(
                r.into_iter()
                    .enumerate()
                    .map(|(k, e)| (format!("{}[{k}]", f.name), e)),
            );
        }
    }
    Ok(out)
}
