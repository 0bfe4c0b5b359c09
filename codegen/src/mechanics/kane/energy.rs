//! The kinetic energy of a system of bodies.

use super::super::MechanicsError;
use super::super::body::Body;
use super::super::ids::FrameId;
use super::super::mat3::{dot3_terms, matvec};
use super::super::world::World;
use super::bodies::central_inertia;
use crate::expr::hash::FxHashMap;
use crate::expr::{Context, ExprId};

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
        let v = world.vel(ctx, b.point(), frame)?.subs(ctx, &kd_map);
        let vv = world.dot(ctx, &v, &v)?;
        terms.push(ctx.product([half, b.mass(), vv]));
        if let Body::Rigid(r) = b {
            let inertia = central_inertia(ctx, world, r)?;
            let w = world.ang_vel(ctx, r.frame, frame)?.subs(ctx, &kd_map);
            let wf = world.express(ctx, &w, r.inertia.frame)?;
            let iw = matvec(ctx, &inertia, wf);
            let t = dot3_terms(ctx, wf, iw);
            let s = ctx.sum(t);
            terms.push(ctx.mul(half, s));
        }
    }
    let t = ctx.sum(terms);
    ctx.check()?;
    Ok(t)
}
