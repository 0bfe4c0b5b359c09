//! Bodies and loads (SymPy's `Particle`, `RigidBody`, and `(point, force)` /
//! `(frame, torque)` load tuples).

use super::ids::{FrameId, PointId};
use super::mat3::Mat3;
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

/// An inertia dyadic `I = Σᵢⱼ Iᵢⱼ fᵢ fⱼ` given by its (symmetric) matrix in a frame `f`,
/// about a point (SymPy's `(inertia(frame, ixx, …), point)`).
#[derive(Clone, Copy, Debug)]
pub struct Inertia {
    /// The frame whose basis the matrix is in.
    pub frame: FrameId,
    /// `[[xx, xy, zx], [xy, yy, yz], [zx, yz, zz]]`.
    pub matrix: Mat3,
    /// The point the inertia is about (the mass centre for a central inertia). About
    /// another point `O`, the central inertia follows from the parallel-axis theorem,
    /// `I_G = I_O − m [(r·r) 1 − r rᵀ]` with `r` the position of the mass centre from `O`.
    pub about: PointId,
}

/// A rigid body: mass, mass centre, body-fixed frame and inertia.
#[derive(Clone, Debug)]
pub struct RigidBody {
    /// Name (for messages).
    pub name: String,
    /// The mass centre.
    pub masscenter: PointId,
    /// The body-fixed frame (its angular velocity is the body's).
    pub frame: FrameId,
    /// The mass.
    pub mass: ExprId,
    /// The inertia, in any frame and about any point.
    pub inertia: Inertia,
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

    /// The point whose motion carries the mass: the particle's point or the mass centre.
    pub fn point(&self) -> PointId {
        match self {
            Body::Particle(p) => p.point,
            Body::Rigid(b) => b.masscenter,
        }
    }

    /// The body's name.
    pub fn name(&self) -> &str {
        match self {
            Body::Particle(p) => &p.name,
            Body::Rigid(b) => &b.name,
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
