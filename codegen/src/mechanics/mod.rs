//! A SymPy-style mechanics layer: reference frames, vectors, points, particles, rigid bodies,
//! loads and Kane's method (Kane & Levinson, *Dynamics: Theory and Applications*, 1985).
//!
//! The names follow `sympy.physics.mechanics`, so that its users feel at home:
//!
//! | SymPy                                   | here                                        |
//! |-----------------------------------------|---------------------------------------------|
//! | `ReferenceFrame('N')`                   | [`World::frame`]                            |
//! | `N.orientnew('B', 'Axis', [q, N.z])`    | [`World::orient_axis`]                      |
//! | `B.set_ang_vel(N, u*N.z)`               | [`World::set_ang_vel`]                      |
//! | `Point('O')`, `P.set_pos`, `locatenew`  | [`World::point`], [`World::set_pos`], [`World::locate_new`] |
//! | `P.set_vel`, `v2pt_theory`, `vel`, `acc`| [`World::set_vel`], [`World::v2pt_theory`], [`World::vel`], [`World::acc`] |
//! | `dot`, `cross`, `express`, `dt`         | [`World::dot`], [`World::cross`], [`World::express`], [`World::dt`] |
//! | `Particle`, `RigidBody`                 | [`Particle`], [`RigidBody`]                 |
//! | `KanesMethod(N, q, u, kd).kanes_equations(bodies, loads)` | [`KanesMethod::kanes_equations`] |

mod body;
mod eom;
mod error;
mod frame;
mod kane;
mod vector;

pub use body::{Body, Load, Particle, RigidBody};
pub use eom::{Constraints, EquationsOfMotion};
pub use error::MechanicsError;
pub use frame::{FrameId, PointId, World};
pub use kane::{KaneEquations, KanesMethod, collect_linear, kinetic_energy};
pub use vector::Vector;
