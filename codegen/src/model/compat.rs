//! TEMPORARY: the announced mechanics API on top of today's, until it lands on main.

use crate::expr::{Context, ExprId};
use crate::mechanics::{Body, FrameId, MechanicsError, PointId, RigidBody, Vector, World};

pub(crate) struct Inertia {
    pub frame: FrameId,
    pub matrix: [[ExprId; 3]; 3],
    pub about: PointId,
}

pub(crate) trait WorldExt {
    fn orient_new_axis(
        &mut self,
        ctx: &mut Context,
        name: &str,
        parent: FrameId,
        angle: ExprId,
        axis: &Vector,
    ) -> Result<FrameId, MechanicsError>;
    fn orient_new_body(
        &mut self,
        ctx: &mut Context,
        name: &str,
        parent: FrameId,
        angles: [ExprId; 3],
        seq: &str,
    ) -> Result<FrameId, MechanicsError>;
    fn orient_new_space(
        &mut self,
        ctx: &mut Context,
        name: &str,
        parent: FrameId,
        angles: [ExprId; 3],
        seq: &str,
    ) -> Result<FrameId, MechanicsError>;
    fn set_ang_vel_in(
        &mut self,
        ctx: &mut Context,
        frame: FrameId,
        reference: FrameId,
        omega: Vector,
    ) -> Result<(), MechanicsError>;
}

impl WorldExt for World {
    fn orient_new_axis(
        &mut self,
        ctx: &mut Context,
        name: &str,
        parent: FrameId,
        angle: ExprId,
        axis: &Vector,
    ) -> Result<FrameId, MechanicsError> {
        let c = self.express(ctx, axis, parent)?;
        Ok(self.orient_axis(ctx, name, parent, angle, c))
    }
    fn orient_new_body(
        &mut self,
        _: &mut Context,
        _: &str,
        _: FrameId,
        _: [ExprId; 3],
        _: &str,
    ) -> Result<FrameId, MechanicsError> {
        Err(MechanicsError::Unsupported(
            "body sequences: not yet".into(),
        ))
    }
    fn orient_new_space(
        &mut self,
        _: &mut Context,
        _: &str,
        _: FrameId,
        _: [ExprId; 3],
        _: &str,
    ) -> Result<FrameId, MechanicsError> {
        Err(MechanicsError::Unsupported(
            "space sequences: not yet".into(),
        ))
    }
    fn set_ang_vel_in(
        &mut self,
        _: &mut Context,
        frame: FrameId,
        reference: FrameId,
        omega: Vector,
    ) -> Result<(), MechanicsError> {
        self.set_ang_vel(frame, reference, omega)
    }
}

pub(crate) fn rigid(
    name: String,
    masscenter: PointId,
    frame: FrameId,
    mass: ExprId,
    inertia: Inertia,
) -> Result<Body, MechanicsError> {
    if inertia.frame != frame || inertia.about != masscenter {
        return Err(MechanicsError::Unsupported(
            "inertia in another frame/point: not yet".into(),
        ));
    }
    Ok(Body::Rigid(RigidBody {
        name,
        masscenter,
        frame,
        mass,
        inertia: inertia.matrix,
    }))
}
