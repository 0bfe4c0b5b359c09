//! Model files: the general model language of `docs/model-format.md` (frames, points, particles,
//! rigid bodies, loads, kinematic and constraint equations, written as expressions that
//! [`parse`](self) reads with its own parser). A file with a `[system]` table is a
//! shorthand for a general document; the model layer hands it to the shorthand its `kind`
//! names ([`Origin`]), which the front end supplies (`crate::load`, [`crate::systems`]).
//!
//! Reading a file runs these stages, each with its own error kinds ([`ModelErrorKind`]),
//! every error naming the file, line and column and quoting the offending text:
//! 1. TOML syntax;
//! 2. the schema (serde with `deny_unknown_fields`: unknown keys, wrong types, missing keys);
//! 3. the model: names (identifiers, duplicates across every namespace, use before
//!    declaration), expressions (syntax, types), the system built with the mechanics layer,
//!    and the numeric rules (masses, kinematics linear in q' and solvable, constraint counts
//!    and forms), then the operating point, controller, simulation and visual sections.
//!    One validator (`lower::build` + `check::check`) serves files and models built in
//!    code ([`Model::validate`] re-reads what [`Model::to_toml_string`] writes).
//!
//! A model file is untrusted input to a compiler: names are plain ASCII identifiers
//! ([`name_problem`]; Rust keywords are fine, they never become identifiers), and the
//! model's name, which does, is also no keyword ([`identifier_problem`]); numbers are checked
//! finite; expressions are parsed, never evaluated by a shell or `eval`, and nesting is
//! bounded.
//!
//! ```
//! use pydy_codegen::model::Model;
//! let swing = "name = \"p\"\n[parameters]\nm = 1.0\nl = 2.0\n\
//!     [coordinates]\nindependent = [\"q\"]\n[speeds]\nindependent = [\"u\"]\n\
//!     [kinematics]\nequations = [\"q' - u\"]\n\
//!     [[frames]]\nname = \"A\"\nparent = \"N\"\naxis = \"N.z\"\nangle = \"q\"\n\
//!     [[points]]\nname = \"P\"\norigin = \"O\"\npos = \"l*A.x\"\nv2pt = [\"O\", \"A\"]\n\
//!     [[particles]]\nname = \"bob\"\npoint = \"P\"\nmass = \"m\"\n";
//! let m = Model::from_str(swing, "p.toml")?;
//! assert_eq!(m.parameters(), [1.0, 2.0]);
//! let err = Model::from_str(&swing.replace("\"p\"", "\"fn\""), "bad.toml").unwrap_err();
//! assert!(err.to_string().starts_with("bad.toml:1:8:"));
//! # Ok::<(), pydy_codegen::model::ModelError>(())
//! ```

mod ang_vel;
mod api;
pub mod builder;
mod check;
mod derive;
mod drive;
mod error;
mod events;
mod expressions;
mod joints;
mod limits;
mod lower;
mod meaning;
mod meaning_call;
mod nonsmooth_call;
mod param_values;
mod parse;
mod raw;
mod read;
mod report;
mod schema;
mod sections;
mod shorthand;
mod source;
#[cfg(test)]
mod tests_expressions;
#[cfg(test)]
mod tests_general;
#[cfg(test)]
mod tests_parser;
#[cfg(test)]
mod tests_values;
#[cfg(test)]
mod tests_visual;
mod validate;
mod visual;
mod visual_default;

pub use crate::ident::{
    MAX_IDENT_LEN, RUST_KEYWORDS, check_model_name, identifier_problem, is_valid_identifier,
    name_problem,
};
pub use ang_vel::ModelWarning;
pub use api::{FRAME_CHOICE_MAX_SPEEDS, Model};
pub use drive::InputLaw;
pub use error::{
    ModelError, ModelErrorKind, is_dangerous_char, line_column, one_line, quote, sanitize,
};
pub use events::{EventDirection, EventSpec, ExtraEvent};
pub use limits::{DEFAULT_MAX_BODIES, DEFAULT_MAX_COORDINATES, Limits};
pub use parse::{MAX_DEPTH, MAX_TREE_DEPTH};
pub use report::{MAX_SWEEP, SweepSpec, parse_sweep};
pub use shorthand::Origin;
pub use visual::{Shape, ShapeKind, Visual};

// What a shorthand (`crate::systems`) builds its document and reads its file with.
pub(crate) use error::schema_error;
pub(crate) use raw::{RawController, collect as collect_seq};
pub(crate) use schema::{
    Doc, FrameDecl, Kinematics, LoadDecl, NameLists, NumOrExpr, OpPointDecl, Ordered, ParticleDecl,
    PointDecl, SimulationDecl, StartDecl, StateSpec, VisualDecl,
};
pub(crate) use sections::{controller as read_controller, simulation_times};
pub(crate) use shorthand::{Shorthand, ShorthandFile};
pub(crate) use source::Src;

/// Largest `[simulation] points` accepted.
pub const MAX_POINTS: usize = 10_000_000;

/// Largest model file read, in bytes (a model file is a few hundred bytes).
pub const MAX_FILE_BYTES: u64 = 16 << 20;

/// The LQR state weight `Q`.
#[derive(Clone, Debug, PartialEq)]
pub enum QWeight {
    /// Every entry 1 (`Q = ones`).
    Ones,
    /// The identity.
    Identity,
    /// An explicit NX × NX matrix (rows).
    Matrix(Vec<Vec<f64>>),
}

/// The LQR input weight `R`.
#[derive(Clone, Debug, PartialEq)]
pub enum RWeight {
    /// `r · I`.
    Scalar(f64),
    /// An explicit NR × NR matrix (rows).
    Matrix(Vec<Vec<f64>>),
}

/// `[controller]`: LQR weights, and the states the design is in.
#[derive(Clone, Debug, PartialEq)]
pub struct Controller {
    /// `q`, over the design states.
    pub q: QWeight,
    /// `r`.
    pub r: RWeight,
    /// `states`: the design states as indices into `x = [q; u]`, all independent; `None`
    /// designs in every independent state (all of `x` for an unconstrained model).
    pub states: Option<Vec<usize>>,
}

/// `[simulation]`'s times: defaults for `pydy-gen simulate` (flags override them).
#[derive(Clone, Debug, PartialEq)]
pub struct Simulation {
    /// End time in seconds (start is 0).
    pub t_end: f64,
    /// Number of output times, including both ends.
    pub points: usize,
}

/// The operating point (`[operating_point]`): every `q`, `u` and `r` in order, missing
/// entries 0, expressions evaluated at the current parameter values. Dependent entries are
/// guesses (the start of the solve from the constraints).
#[derive(Clone, Debug, PartialEq)]
pub struct OperatingPoint {
    /// Coordinates.
    pub q: Vec<f64>,
    /// Speeds.
    pub u: Vec<f64>,
    /// Inputs.
    pub r: Vec<f64>,
}

/// A simulation's set-up: `[simulation]` with every default filled in.
#[derive(Clone, Debug, PartialEq)]
pub struct SimulationSetup {
    /// End time in seconds.
    pub t_end: f64,
    /// Number of output times.
    pub points: usize,
    /// Initial coordinates, all of them (default: the operating point).
    pub q0: Vec<f64>,
    /// Initial speeds, all of them (default: the operating point).
    pub u0: Vec<f64>,
    /// The closed loop's (`simulate --lqr`) initial coordinates (`[simulation.lqr]`,
    /// default `q0`).
    pub lqr_q0: Vec<f64>,
    /// The closed loop's initial speeds (default `u0`).
    pub lqr_u0: Vec<f64>,
}

/// A plane of the inertial frame to draw in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    /// The x–y plane.
    Xy,
    /// The x–z plane.
    Xz,
    /// The y–z plane.
    Yz,
}
