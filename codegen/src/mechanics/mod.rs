//! A SymPy-style mechanics layer: reference frames, vectors, points, particles, rigid bodies,
//! loads and Kane's method (Kane & Levinson, *Dynamics: Theory and Applications*, 1985).
//!
//! The names follow `sympy.physics.mechanics`, so that its users feel at home:
//!
//! | SymPy                                   | here                                        |
//! |-----------------------------------------|---------------------------------------------|
//! | `ReferenceFrame('N')`                   | [`World::frame`]                            |
//! | `N.orientnew('B', 'Axis', [q, N.z])`    | [`World::orient_new_axis`]                  |
//! | `N.orientnew('B', 'Body', [q1, q2, q3], 'ZXY')` | [`World::orient_new_body`]          |
//! | `N.orientnew('B', 'Space', [q1, q2, q3], 'XYZ')` | [`World::orient_new_space`]        |
//! | `B.set_ang_vel(N, u*N.z)`, `B.ang_vel_in(N)` | [`World::set_ang_vel`], [`World::ang_vel`] |
//! | `Point('O')`, `P.set_pos`, `locatenew`  | [`World::point`], [`World::set_pos`], [`World::locate_new`] |
//! | `P.set_vel`, `v2pt_theory`, `vel`, `acc`| [`World::set_vel`], [`World::v2pt_theory`], [`World::vel`], [`World::acc`] |
//! | `dot`, `cross`, `express`, `dt`         | [`World::dot`], [`World::cross`], [`World::express`], [`World::dt`] |
//! | `Particle`, `RigidBody`, `inertia`      | [`Particle`], [`RigidBody`], [`Inertia`]    |
//! | `KanesMethod(N, q, u, kd, …).kanes_equations(bodies, loads)` | [`KanesMethod::kanes_equations`] |

mod blocks;
mod body;
mod eom;
mod error;
mod ids;
mod kane;
pub(crate) mod linsolve;
pub(crate) mod mat3;
mod order_n;
mod orient;
mod points;
mod rates;
mod vector;
mod world;

pub use body::{Body, Inertia, Load, Particle, RigidBody};
pub use eom::{Constraints, EquationsOfMotion};
pub use error::MechanicsError;
pub use ids::{FrameId, PointId};
pub use kane::{
    KaneEquations, KanesMethod, central_inertia, collect_linear, constraint_forces, kinetic_energy,
};
pub use orient::rotation_sequence;
pub use vector::Vector;
pub use world::World;
