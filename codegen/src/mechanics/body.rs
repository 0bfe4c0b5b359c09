//! Bodies and loads (SymPy's `Particle`, `RigidBody`, and `(point, force)` /
//! `(frame, torque)` load tuples).

use super::frame::{FrameId, PointId};
use super::vector::Vector;
use crate::expr::ExprId;

/// A point mass.
#[derive(Clone, Debug)]
pub struct Particle {
    /// Name (for messages).
    pub name: String,
    /// Where the mass is.
    pub point: PointId,
    /// The mass.
    pub mass: ExprId,
}

/// A rigid body: mass, mass centre, body-fixed frame and the central inertia dyadic given by
/// its matrix in the body frame, `I = Σᵢⱼ Iᵢⱼ bᵢ bⱼ` (symmetric).
#[derive(Clone, Debug)]
pub struct RigidBody {
    /// Name (for messages).
    pub name: String,
    /// The mass centre.
    pub masscenter: PointId,
    /// The body-fixed frame.
    pub frame: FrameId,
    /// The mass.
    pub mass: ExprId,
    /// Central inertia matrix in `frame`.
    pub inertia: [[ExprId; 3]; 3],
}

/// Anything with inertia.
#[derive(Clone, Debug)]
pub enum Body {
    /// A particle.
    Particle(Particle),
    /// A rigid body.
    Rigid(RigidBody),
}

impl Body {
    /// The body's mass.
    pub fn mass(&self) -> ExprId {
        match self {
            Body::Particle(p) => p.mass,
            Body::Rigid(b) => b.mass,
        }
    }
}

/// An applied load.
#[derive(Clone, Debug)]
pub enum Load {
    /// A force through a point.
    Force {
        /// Point of application.
        point: PointId,
        /// The force.
        force: Vector,
    },
    /// A torque on a frame (a couple, so no point).
    Torque {
        /// The frame the torque acts on.
        frame: FrameId,
        /// The torque.
        torque: Vector,
    },
}
