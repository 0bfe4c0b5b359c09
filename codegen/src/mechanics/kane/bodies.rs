//! Per-body kinematics for Kane's method: partial velocities, accelerations with `u̇ = 0`,
//! and for rigid bodies the partial angular velocities and the inertia torque.
//!
//! A rigid body `B` with inertia dyadic `I` (central, matrix in a frame `F`) contributes the
//! generalized inertia force `−ωᵣ · T*` with (SymPy's `KanesMethod`, Kane & Levinson §7.x)
//!
//! ```text
//!     T* = (ᴮd/dt I)·ω + I·α + ω × (I·ω),
//! ```
//! where `ᴮd/dt I` is the dyadic's rate as seen in the body frame: with `Ω = ᴮω_F`,
//! `ᴮd/dt I = İ_F + [Ω]ₓ I − I [Ω]ₓ` in `F`'s basis (zero when the inertia is given in the
//! body frame with constant components). Everything is expressed in `F`.

use super::super::MechanicsError;
use super::super::body::{Body, RigidBody};
use super::super::ids::FrameId;
use super::super::mat3::{self, Mat3, Vec3, cross_matrix, cross3, matmul, matvec};
use super::super::vector::Vector;
use super::super::world::World;
use crate::expr::hash::FxHashMap;
use crate::expr::{Context, ExprId};

/// Velocity-level data of one body after the kinematic substitution.
pub(in crate::mechanics) struct BodyKinematics {
    pub(in crate::mechanics) mass: ExprId,
    /// Partial velocities of the mass centre, one per speed.
    pub(in crate::mechanics) partial_v: Vec<Vector>,
    /// Acceleration of the mass centre with `u̇ = 0`.
    pub(in crate::mechanics) acc0: Vector,
    /// Rigid bodies: the rotational part.
    pub(in crate::mechanics) rot: Option<Rotational>,
}

/// The rotational part of a rigid body, in the inertia's frame.
pub(in crate::mechanics) struct Rotational {
    /// The central inertia matrix.
    pub(in crate::mechanics) inertia: Mat3,
    /// Partial angular velocities, one per speed.
    pub(in crate::mechanics) partial_w: Vec<Vec3>,
    /// `(ᴮd/dt I)·ω + I·α⁰ + ω × (I·ω)`.
    pub(in crate::mechanics) torque0: Vec3,
}

/// The central inertia of `rb` as a matrix in `rb.inertia.frame`: the parallel-axis theorem
/// `I_G = I_O − m [(r·r) 1 − r rᵀ]`, `r` the mass centre's position from the point `O` the
/// inertia is given about.
pub fn central_inertia(
    ctx: &mut Context,
    world: &mut World,
    rb: &RigidBody,
) -> Result<Mat3, MechanicsError> {
    let given = rb.inertia;
    if given.about == rb.masscenter {
        return Ok(given.matrix);
    }
    let r = world.pos_from(ctx, rb.masscenter, given.about)?;
    let rc = world.express(ctx, &r, given.frame)?;
    let rr = mat3::dot3(ctx, rc, rc);
    let mut out = given.matrix;
    for i in 0..3 {
        for j in 0..3 {
            let outer = ctx.mul(rc[i], rc[j]);
            let point = if i == j {
                ctx.sub(rr, outer)
            } else {
                ctx.neg(outer)
            };
            let mp = ctx.mul(rb.mass, point);
            out[i][j] = ctx.sub(given.matrix[i][j], mp);
        }
    }
    Ok(out)
}

/// The kinematics of `body` in the inertial frame `n`.
pub(super) fn body_kinematics(
    ctx: &mut Context,
    world: &mut World,
    n: FrameId,
    body: &Body,
    u: &[ExprId],
    kd_map: &FxHashMap<ExprId, ExprId>,
    udot_zero: &FxHashMap<ExprId, ExprId>,
) -> Result<BodyKinematics, MechanicsError> {
    if ctx.depends_on_time(body.mass()) {
        return Err(MechanicsError::Unsupported(format!(
            "the mass of `{}` varies in time",
            body.name()
        )));
    }
    let v = world.vel(ctx, body.point(), n)?.subs(ctx, kd_map);
    let partial_v = u
        .iter()
        .map(|&ur| v.diff(ctx, ur))
        .collect::<Result<Vec<_>, _>>()?;
    let a = world.dt(ctx, &v, n)?.subs(ctx, kd_map);
    let acc0 = a.subs(ctx, udot_zero);
    let rot = match body {
        Body::Rigid(rb) => Some(rotational(ctx, world, n, rb, u, kd_map, udot_zero)?),
        Body::Particle(_) => None,
    };
    Ok(BodyKinematics {
        mass: body.mass(),
        partial_v,
        acc0,
        rot,
    })
}

fn rotational(
    ctx: &mut Context,
    world: &mut World,
    n: FrameId,
    rb: &RigidBody,
    u: &[ExprId],
    kd_map: &FxHashMap<ExprId, ExprId>,
    udot_zero: &FxHashMap<ExprId, ExprId>,
) -> Result<Rotational, MechanicsError> {
    let f = rb.inertia.frame;
    let inertia = central_inertia(ctx, world, rb)?;
    let w = world.ang_vel(ctx, rb.frame, n)?.subs(ctx, kd_map);
    let mut partial_w = Vec::with_capacity(u.len());
    for &ur in u {
        let pw = w.diff(ctx, ur)?;
        partial_w.push(world.express(ctx, &pw, f)?);
    }
    let alpha = world.dt(ctx, &w, n)?.subs(ctx, kd_map).subs(ctx, udot_zero);
    let alpha0 = world.express(ctx, &alpha, f)?;
    let omega = world.express(ctx, &w, f)?;
    // ᴮd/dt I in F's basis: component rates plus the transport by Ω = ᴮω_F.
    let mut di = inertia.map(|row| row.map(|e| ctx.diff_t(e)));
    for row in di.iter_mut() {
        for e in row.iter_mut() {
            *e = ctx.subs(*e, kd_map);
        }
    }
    if f != rb.frame {
        let big_omega = world.ang_vel(ctx, f, rb.frame)?.subs(ctx, kd_map);
        let om = world.express(ctx, &big_omega, f)?;
        let ox = cross_matrix(ctx, om);
        let left = matmul(ctx, &ox, &inertia);
        let right = matmul(ctx, &inertia, &ox);
        let transport = mat3::add(ctx, &left, &right, -1);
        di = mat3::add(ctx, &di, &transport, 1);
    }
    let di_w = matvec(ctx, &di, omega);
    let ia = matvec(ctx, &inertia, alpha0);
    let iw = matvec(ctx, &inertia, omega);
    let gyro = cross3(ctx, omega, iw);
    let torque0 = [0, 1, 2].map(|i| ctx.sum([di_w[i], ia[i], gyro[i]]));
    Ok(Rotational {
        inertia,
        partial_w,
        torque0,
    })
}
