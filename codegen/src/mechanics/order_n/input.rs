//! Each body's data for the recursion, from Kane's per-body kinematics, in the inertial
//! frame `N` at the body's mass centre (Kane & Levinson, ch. 5–6):
//!
//! ```text
//!     Pᵣ = (ωᵣ; vᵣ)                       spatial partial velocity of speed r
//!     I  = [[J, 0], [0, m 1]]             J = ᴺR_F J_F ᴺR_Fᵀ, the central inertia in N
//!     β  = (T*⁰; m a⁰)                    the inertia force at u̇ = 0
//! ```
//! so that Kane's equations read `Σ_b P_bᵀ (I_b P_b u̇ + β_b) = Fᵣ`, i.e. `M = Σ P_bᵀ I_b P_b`
//! and `f = Fᵣ − Σ P_bᵀ β_b`. A particle has `J = 0`, `ω = 0` and no rotational bias.

use super::spatial::{SMat, SVec, zero_mat};
use crate::expr::{Context, ExprId};
use crate::mechanics::MechanicsError;
use crate::mechanics::body::Body;
use crate::mechanics::ids::{FrameId, PointId};
use crate::mechanics::kane::BodyKinematics;
use crate::mechanics::mat3::{matmul, matvec, transpose};
use crate::mechanics::world::World;

/// One body in spatial form.
pub(super) struct SpatialBody {
    /// The mass centre (the body's reference point).
    pub point: PointId,
    /// A rigid body (a particle's angular velocity is not defined: it is taken as zero).
    pub rigid: bool,
    /// The spatial inertia at the mass centre, in `N`.
    pub inertia: SMat,
    /// `Pᵣ` for every speed.
    pub partial: Vec<SVec>,
    /// `β`.
    pub bias: SVec,
}

/// The bodies of Kane's method in spatial form.
pub(super) fn spatial_bodies(
    ctx: &mut Context,
    world: &mut World,
    n: FrameId,
    bodies: &[Body],
    kins: &[BodyKinematics],
) -> Result<Vec<SpatialBody>, MechanicsError> {
    let mut out = Vec::with_capacity(bodies.len());
    for (b, k) in bodies.iter().zip(kins) {
        let mut inertia = zero_mat(ctx);
        for (i, row) in inertia.iter_mut().enumerate().skip(3) {
            row[i] = k.mass;
        }
        let acc = world.express(ctx, &k.acc0, n)?;
        let mut bias: SVec = [ctx.zero(); 6];
        for i in 0..3 {
            bias[3 + i] = ctx.mul(k.mass, acc[i]);
        }
        let mut partial = Vec::with_capacity(k.partial_v.len());
        for pv in &k.partial_v {
            let v = world.express(ctx, pv, n)?;
            partial.push([ctx.zero(), ctx.zero(), ctx.zero(), v[0], v[1], v[2]]);
        }
        let rigid = match (b, &k.rot) {
            (Body::Rigid(rb), Some(rot)) => {
                let r = world.dcm(ctx, n, rb.inertia.frame)?;
                let j = matmul(ctx, &r, &rot.inertia);
                let j = matmul(ctx, &j, &transpose(&r));
                for i in 0..3 {
                    inertia[i][..3].copy_from_slice(&j[i]);
                }
                let t = matvec(ctx, &r, rot.torque0);
                bias[..3].copy_from_slice(&t);
                for (p, &w) in partial.iter_mut().zip(&rot.partial_w) {
                    let w: [ExprId; 3] = matvec(ctx, &r, w);
                    p[..3].copy_from_slice(&w);
                }
                true
            }
            _ => false,
        };
        out.push(SpatialBody {
            point: b.point(),
            rigid,
            inertia,
            partial,
            bias,
        });
    }
    Ok(out)
}
