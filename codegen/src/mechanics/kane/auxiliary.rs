//! Noncontributing forces by auxiliary speeds (Kane & Levinson 1985, §4.9; SymPy's
//! `KanesMethod(u_auxiliary=…)` and its `auxiliary_eqs`).
//!
//! An auxiliary speed `ua` along `d` at a point `P` is a motion the constraint at `P`
//! forbids: the system with `ua` added to `P`'s velocity (and so to every velocity derived
//! from it) has, for `ua`, the generalized active and inertia forces
//!
//! ```text
//!     F_ua  = R·d + Σ_loads F·∂v/∂ua,      F*_ua = −Σ_bodies m a·∂v/∂ua
//! ```
//! evaluated at `ua = u̇a = 0`, where `R` is the force the constraint exerts at `P` on the
//! bodies beyond it. Kane's auxiliary equation `F_ua + F*_ua = 0` gives
//!
//! ```text
//!     R·d = Σ_bodies m a·∂v/∂ua − Σ_loads F·∂v/∂ua,
//! ```
//! with `a` the bodies' accelerations in the real motion (the speeds' `u̇` kept as symbols,
//! to be taken from the solved dynamics). The auxiliary speeds only translate points, so
//! partial angular velocities and torques do not enter. This is SymPy's `auxiliary_eqs`
//! (without `R`) with the opposite sign.

use super::super::MechanicsError;
use super::super::body::{Body, Load};
use super::super::ids::FrameId;
use super::super::world::World;
use crate::expr::hash::FxHashMap;
use crate::expr::{Context, ExprId};

/// `R·dₖ` for each auxiliary speed of `speeds` (module docs). `world` is the system,
/// `aux` the same system built with the auxiliary speeds (same ids); `kindiff` maps `q̇`
/// to `q̇(q, u)`. The results depend on `q`, `u`, `u̇`, `r`, `t` and the parameters.
#[allow(clippy::too_many_arguments)]
pub fn constraint_forces(
    ctx: &mut Context,
    world: &mut World,
    aux: &mut World,
    n: FrameId,
    bodies: &[Body],
    loads: &[Load],
    speeds: &[ExprId],
    kindiff: &[(ExprId, ExprId)],
) -> Result<Vec<ExprId>, MechanicsError> {
    let kd: FxHashMap<ExprId, ExprId> = kindiff.iter().copied().collect();
    let mut zero: FxHashMap<ExprId, ExprId> = FxHashMap::default();
    for &ua in speeds {
        zero.insert(ua, ctx.zero());
        let d = ctx.diff_t(ua);
        zero.insert(d, ctx.zero());
    }
    let mut accs = Vec::with_capacity(bodies.len());
    for b in bodies {
        let v = world.vel(ctx, b.point(), n)?.subs(ctx, &kd);
        let a = world.dt(ctx, &v, n)?.subs(ctx, &kd);
        accs.push(a);
    }
    let mut out = Vec::with_capacity(speeds.len());
    for &ua in speeds {
        let mut terms = Vec::new();
        for (b, a) in bodies.iter().zip(&accs) {
            let pv = aux.vel(ctx, b.point(), n)?.diff(ctx, ua)?.subs(ctx, &zero);
            if pv.is_zero() {
                continue;
            }
            let ma = a.scale(ctx, b.mass());
            terms.extend(world.dot_terms(ctx, &ma, &pv)?);
        }
        for load in loads {
            let Load::Force { point, force } = load else {
                continue;
            };
            let pv = aux.vel(ctx, *point, n)?.diff(ctx, ua)?.subs(ctx, &zero);
            if pv.is_zero() {
                continue;
            }
            let f = force.subs(ctx, &kd);
            for t in world.dot_terms(ctx, &f, &pv)? {
                terms.push(ctx.neg(t));
            }
        }
        out.push(ctx.sum(terms));
    }
    ctx.check()?;
    Ok(out)
}
