//! The generated-code contract as one table: per function, its name, arguments, output
//! shape, when it exists and its doc.
//!
//! The emitter writes signatures and docs from it, the interpreter ([`crate::compile`](mod@crate::compile))
//! maps a function's inputs through it, and `InterpretedModel` and the Python target check
//! lengths against it, so the contract is written down once.
//!
//! Shapes are row-major: [`Shape::Matrix`]`(rows, cols)` is `[[f64; cols]; rows]`, entry
//! `out[i][j]` is row `i`, column `j`; flat outputs (runtime, interpreter) put it at
//! `i * cols + j`.

use crate::ir::Var;

mod docs;
mod solve;
pub(crate) mod subset;

pub use solve::{EMBED_MIN_SPEEDS, LDLT_KERNEL_MIN_SPEEDS, ORDER_N_MIN_SPEEDS, RhsSolve};

/// A function argument of the generated code.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arg {
    /// `q: &[f64; NQ]`
    Q,
    /// `u: &[f64; NU]`
    U,
    /// `x: &[f64; NX]` (`[q; u]`)
    X,
    /// `r: &[f64; NR]`
    R,
    /// `t: f64`
    T,
    /// `p: &[f64; NP]`
    P,
    /// `v: &[f64; NX]`
    V,
}

impl Arg {
    /// The argument's name in generated code.
    pub fn name(self) -> &'static str {
        match self {
            Arg::Q => "q",
            Arg::U => "u",
            Arg::X => "x",
            Arg::R => "r",
            Arg::T => "t",
            Arg::P => "p",
            Arg::V => "v",
        }
    }

    /// The array length (`None` for the scalar `t`).
    pub fn dim(self) -> Option<Dim> {
        match self {
            Arg::Q => Some(Dim::Nq),
            Arg::U => Some(Dim::Nu),
            Arg::X | Arg::V => Some(Dim::Nx),
            Arg::R => Some(Dim::Nr),
            Arg::P => Some(Dim::Np),
            Arg::T => None,
        }
    }
}

/// A dimension of the contract, named by its generated constant.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dim {
    /// `NQ`, coordinates.
    Nq,
    /// `NU`, speeds.
    Nu,
    /// `NX = NQ + NU`, the state.
    Nx,
    /// `NR`, inputs.
    Nr,
    /// `NP`, parameters.
    Np,
    /// `NVP`, drawn points.
    Nvp,
    /// `NVF`, drawn frames (frames that shapes of `[visual]` are attached to).
    Nvf,
    /// `NQD`, dependent coordinates (configuration constraints).
    Nqd,
    /// `NUD`, dependent speeds (velocity constraints).
    Nud,
    /// `NO`, outputs (`[outputs]`, `[constraint_forces]`, the energies).
    No,
    /// 3, the components of a position.
    Three,
    /// 9, the entries of a rotation matrix.
    Nine,
}

impl Dim {
    /// The generated constant (`None` for the literal 3).
    pub fn constant(self) -> Option<&'static str> {
        Some(match self {
            Dim::Nq => "NQ",
            Dim::Nu => "NU",
            Dim::Nx => "NX",
            Dim::Nr => "NR",
            Dim::Np => "NP",
            Dim::Nvp => "NVP",
            Dim::Nvf => "NVF",
            Dim::Nqd => "NQD",
            Dim::Nud => "NUD",
            Dim::No => "NO",
            Dim::Three | Dim::Nine => return None,
        })
    }

    /// Every dimension with a generated constant, in the order the constants are declared.
    pub const NAMED: [Dim; 10] = [
        Dim::Nq,
        Dim::Nu,
        Dim::Nr,
        Dim::Np,
        Dim::Nx,
        Dim::Nvp,
        Dim::Nvf,
        Dim::Nqd,
        Dim::Nud,
        Dim::No,
    ];

    /// When the constant exists (`NVP` with drawn points, `NVF` with drawn frames,
    /// `NQD`/`NUD` with constraints).
    pub fn presence(self) -> Presence {
        match self {
            Dim::Nvp => Presence::Points,
            Dim::Nvf => Presence::Frames,
            Dim::Nqd | Dim::Nud => Presence::Constraints,
            _ => Presence::Always,
        }
    }

    /// The dimension's value for a model.
    pub fn value(self, s: &Sizes) -> usize {
        match self {
            Dim::Nq => s.nq,
            Dim::Nu => s.nu,
            Dim::Nx => s.nq + s.nu,
            Dim::Nr => s.nr,
            Dim::Np => s.np,
            Dim::Nvp => s.nvp,
            Dim::Nvf => s.nvf,
            Dim::Nqd => s.nqd,
            Dim::Nud => s.nud,
            Dim::No => s.no,
            Dim::Three => 3,
            Dim::Nine => 9,
        }
    }
}

/// The sizes of one model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Sizes {
    /// Coordinates.
    pub nq: usize,
    /// Speeds.
    pub nu: usize,
    /// Inputs.
    pub nr: usize,
    /// Parameters.
    pub np: usize,
    /// Drawn points.
    pub nvp: usize,
    /// Drawn frames.
    pub nvf: usize,
    /// Dependent coordinates.
    pub nqd: usize,
    /// Dependent speeds.
    pub nud: usize,
    /// Outputs.
    pub no: usize,
}

/// The shape of a function's output.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// `f64`
    Scalar,
    /// `[f64; n]`
    Vector(Dim),
    /// `[[f64; cols]; rows]`
    Matrix(Dim, Dim),
}

impl Shape {
    /// `(rows, cols)` for a model (a vector is one column, a scalar 1 × 1).
    pub fn rows_cols(self, s: &Sizes) -> (usize, usize) {
        match self {
            Shape::Scalar => (1, 1),
            Shape::Vector(n) => (n.value(s), 1),
            Shape::Matrix(r, c) => (r.value(s), c.value(s)),
        }
    }

    /// The number of entries for a model.
    pub fn len(self, s: &Sizes) -> usize {
        let (r, c) = self.rows_cols(s);
        r * c
    }

    /// Is this shape empty for a model?
    pub fn is_empty(self, s: &Sizes) -> bool {
        self.len(s) == 0
    }
}

/// When a function is generated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Presence {
    /// For every model.
    Always,
    /// When the mechanics layer provides the energies.
    Energy,
    /// When the model names points to draw (`[visual]`).
    Points,
    /// When shapes of `[visual]` are attached to frames other than the inertial one.
    Frames,
    /// When the model has dependent coordinates or speeds.
    Constraints,
    /// When `rhs` is a straight-line program ([`RhsSolve::OrderN`] or [`RhsSolve::Ldlt`]),
    /// which its Jacobians differentiate.
    RhsProgram,
}

/// The generated functions of the contract.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum FnKind {
    /// `mass_matrix(q, p) -> [[f64; NU]; NU]`
    MassMatrix,
    /// `forcing(q, u, r, t, p) -> [f64; NU]`
    Forcing,
    /// `mass_matrix_full(x, p) -> [[f64; NX]; NX]`
    MassMatrixFull,
    /// `forcing_full(x, r, t, p) -> [f64; NX]`
    ForcingFull,
    /// `forcing_full_jacobian_x(x, r, t, p) -> [[f64; NX]; NX]`
    ForcingFullJacobianX,
    /// `forcing_full_jacobian_r(x, r, t, p) -> [[f64; NR]; NX]`
    ForcingFullJacobianR,
    /// `mass_matrix_full_times_jacobian_x(x, v, p) -> [[f64; NX]; NX]`
    MassMatrixFullTimesJacobianX,
    /// `rhs(t, x, r, p) -> [f64; NX]`
    Rhs,
    /// `rhs_jacobian_x(t, x, r, p) -> [[f64; NX]; NX]`: `∂ẋ/∂x`.
    RhsJacobianX,
    /// `rhs_jacobian_r(t, x, r, p) -> [[f64; NR]; NX]`: `∂ẋ/∂r`.
    RhsJacobianR,
    /// `total_energy(x, p) -> f64`
    TotalEnergy,
    /// `point_positions(q, p) -> [[f64; 3]; NVP]`
    PointPositions,
    /// `frame_orientations(q, p) -> [[f64; 9]; NVF]`
    FrameOrientations,
    /// `configuration_constraints(q, p) -> [f64; NQD]`
    ConfigurationConstraints,
    /// `configuration_constraints_jacobian_q(q, p) -> [[f64; NQ]; NQD]`
    ConfigurationConstraintsJacobianQ,
    /// `velocity_constraints(q, u, r, t, p) -> [f64; NUD]`
    VelocityConstraints,
    /// `velocity_constraints_jacobian_q(q, u, r, t, p) -> [[f64; NQ]; NUD]`
    VelocityConstraintsJacobianQ,
    /// `velocity_constraints_jacobian_u(q, u, r, t, p) -> [[f64; NU]; NUD]`
    VelocityConstraintsJacobianU,
    /// `outputs_at(x, v, r, t, p) -> [f64; NO]`: the outputs with `ẋ = v` given.
    OutputsAt,
    /// `outputs(x, r, t, p) -> [f64; NO]`: [`FnKind::OutputsAt`] at `v = rhs(t, x, r, p)`
    /// (no program of its own: [`FnKind::rates_from`]).
    Outputs,
}

const QP: &[Arg] = &[Arg::Q, Arg::P];
const QURTP: &[Arg] = &[Arg::Q, Arg::U, Arg::R, Arg::T, Arg::P];
const XRTP: &[Arg] = &[Arg::X, Arg::R, Arg::T, Arg::P];

impl FnKind {
    /// Every kind, in emission order.
    pub const ALL: [FnKind; 20] = [
        FnKind::MassMatrix,
        FnKind::Forcing,
        FnKind::MassMatrixFull,
        FnKind::ForcingFull,
        FnKind::ForcingFullJacobianX,
        FnKind::ForcingFullJacobianR,
        FnKind::MassMatrixFullTimesJacobianX,
        FnKind::Rhs,
        FnKind::RhsJacobianX,
        FnKind::RhsJacobianR,
        FnKind::TotalEnergy,
        FnKind::PointPositions,
        FnKind::FrameOrientations,
        FnKind::ConfigurationConstraints,
        FnKind::ConfigurationConstraintsJacobianQ,
        FnKind::VelocityConstraints,
        FnKind::VelocityConstraintsJacobianQ,
        FnKind::VelocityConstraintsJacobianU,
        FnKind::OutputsAt,
        FnKind::Outputs,
    ];

    /// The generated function's name.
    pub fn name(self) -> &'static str {
        match self {
            FnKind::MassMatrix => "mass_matrix",
            FnKind::Forcing => "forcing",
            FnKind::MassMatrixFull => "mass_matrix_full",
            FnKind::ForcingFull => "forcing_full",
            FnKind::ForcingFullJacobianX => "forcing_full_jacobian_x",
            FnKind::ForcingFullJacobianR => "forcing_full_jacobian_r",
            FnKind::MassMatrixFullTimesJacobianX => "mass_matrix_full_times_jacobian_x",
            FnKind::Rhs => "rhs",
            FnKind::RhsJacobianX => "rhs_jacobian_x",
            FnKind::RhsJacobianR => "rhs_jacobian_r",
            FnKind::TotalEnergy => "total_energy",
            FnKind::PointPositions => "point_positions",
            FnKind::FrameOrientations => "frame_orientations",
            FnKind::ConfigurationConstraints => "configuration_constraints",
            FnKind::ConfigurationConstraintsJacobianQ => "configuration_constraints_jacobian_q",
            FnKind::VelocityConstraints => "velocity_constraints",
            FnKind::VelocityConstraintsJacobianQ => "velocity_constraints_jacobian_q",
            FnKind::VelocityConstraintsJacobianU => "velocity_constraints_jacobian_u",
            FnKind::OutputsAt => "outputs_at",
            FnKind::Outputs => "outputs",
        }
    }

    /// The arguments, in order.
    pub fn args(self) -> &'static [Arg] {
        match self {
            FnKind::MassMatrix
            | FnKind::PointPositions
            | FnKind::FrameOrientations
            | FnKind::ConfigurationConstraints
            | FnKind::ConfigurationConstraintsJacobianQ => QP,
            FnKind::Forcing
            | FnKind::VelocityConstraints
            | FnKind::VelocityConstraintsJacobianQ
            | FnKind::VelocityConstraintsJacobianU => QURTP,
            FnKind::MassMatrixFull | FnKind::TotalEnergy => &[Arg::X, Arg::P],
            FnKind::ForcingFull
            | FnKind::ForcingFullJacobianX
            | FnKind::ForcingFullJacobianR
            | FnKind::Outputs => XRTP,
            FnKind::OutputsAt => &[Arg::X, Arg::V, Arg::R, Arg::T, Arg::P],
            FnKind::MassMatrixFullTimesJacobianX => &[Arg::X, Arg::V, Arg::P],
            FnKind::Rhs | FnKind::RhsJacobianX | FnKind::RhsJacobianR => {
                &[Arg::T, Arg::X, Arg::R, Arg::P]
            }
        }
    }

    /// The output's shape.
    pub fn shape(self) -> Shape {
        use Dim::*;
        match self {
            FnKind::MassMatrix => Shape::Matrix(Nu, Nu),
            FnKind::Forcing => Shape::Vector(Nu),
            FnKind::MassMatrixFull
            | FnKind::ForcingFullJacobianX
            | FnKind::MassMatrixFullTimesJacobianX
            | FnKind::RhsJacobianX => Shape::Matrix(Nx, Nx),
            FnKind::ForcingFull | FnKind::Rhs => Shape::Vector(Nx),
            FnKind::ForcingFullJacobianR | FnKind::RhsJacobianR => Shape::Matrix(Nx, Nr),
            FnKind::TotalEnergy => Shape::Scalar,
            FnKind::PointPositions => Shape::Matrix(Nvp, Three),
            FnKind::FrameOrientations => Shape::Matrix(Nvf, Nine),
            FnKind::ConfigurationConstraints => Shape::Vector(Nqd),
            FnKind::ConfigurationConstraintsJacobianQ => Shape::Matrix(Nqd, Nq),
            FnKind::VelocityConstraints => Shape::Vector(Nud),
            FnKind::VelocityConstraintsJacobianQ => Shape::Matrix(Nud, Nq),
            FnKind::VelocityConstraintsJacobianU => Shape::Matrix(Nud, Nu),
            FnKind::OutputsAt | FnKind::Outputs => Shape::Vector(No),
        }
    }

    /// Whether the function is written only when asked for by name (`--functions`,
    /// `Build::functions`, [`crate::compile_subset`]): the `rhs` Jacobians. Their
    /// forward-mode code is `O(n²)` operations against `rhs`'s `O(n)` (at n = 100 links
    /// most of a crate's source), so a crate or module of the whole contract stays as it
    /// was without them.
    pub fn on_request(self) -> bool {
        matches!(self, FnKind::RhsJacobianX | FnKind::RhsJacobianR)
    }

    /// The functions of a crate or module when no subset is asked for: [`FnKind::ALL`]
    /// but those [`FnKind::on_request`].
    pub fn default_set() -> Vec<FnKind> {
        FnKind::ALL
            .into_iter()
            .filter(|k| !k.on_request())
            .collect()
    }

    /// When the function exists.
    pub fn presence(self) -> Presence {
        match self {
            FnKind::TotalEnergy => Presence::Energy,
            FnKind::PointPositions => Presence::Points,
            FnKind::FrameOrientations => Presence::Frames,
            FnKind::ConfigurationConstraints
            | FnKind::ConfigurationConstraintsJacobianQ
            | FnKind::VelocityConstraints
            | FnKind::VelocityConstraintsJacobianQ
            | FnKind::VelocityConstraintsJacobianU => Presence::Constraints,
            FnKind::RhsJacobianX | FnKind::RhsJacobianR => Presence::RhsProgram,
            _ => Presence::Always,
        }
    }

    /// For a function without a program of its own that evaluates another at the state's
    /// rate: that function (`outputs` is `outputs_at(x, rhs(t, x, r, p), r, t, p)`). The
    /// interpreter ([`crate::compile::CompiledModel::eval_into`]) and the emitter both
    /// compute `rhs` and then run the other function.
    pub fn rates_from(self) -> Option<FnKind> {
        match self {
            FnKind::Outputs => Some(FnKind::OutputsAt),
            _ => None,
        }
    }

    /// The function whose whole output can be a block of this one's, and where the block
    /// starts (row, column): `mass_matrix` at `(NQ, NQ)` of `mass_matrix_full`, `forcing`
    /// from row `NQ` of `forcing_full`. Whether a model's block *is* that output, node for
    /// node, the compiler decides ([`EMBED_MIN_SPEEDS`]); then the function calls the other
    /// instead of repeating its program.
    pub fn embeddable(self) -> Option<(FnKind, Dim, Option<Dim>)> {
        match self {
            FnKind::MassMatrixFull => Some((FnKind::MassMatrix, Dim::Nq, Some(Dim::Nq))),
            FnKind::ForcingFull => Some((FnKind::Forcing, Dim::Nq, None)),
            _ => None,
        }
    }

    /// [`Self::embeddable`] for a model's sizes: the function, and the row and column where
    /// its block starts.
    pub fn embeddable_at(self, s: &Sizes) -> Option<(FnKind, usize, usize)> {
        self.embeddable()
            .map(|(k, r, c)| (k, r.value(s), c.map_or(0, |c| c.value(s))))
    }

    /// Does the function take the full state `x` (rather than `q` and `u`)?
    pub fn takes_x(self) -> bool {
        self.args().contains(&Arg::X)
    }

    /// Where a program input is read from: the argument and the index in it, or `None` if
    /// the function does not take that input (a model error: e.g. a point position that
    /// depends on a speed).
    pub fn locate(self, v: Var, nq: usize) -> Option<(Arg, usize)> {
        let args = self.args();
        let (arg, i) = match v {
            Var::Q(i) if self.takes_x() => (Arg::X, i),
            Var::U(i) if self.takes_x() => (Arg::X, nq + i),
            Var::Q(i) => (Arg::Q, i),
            Var::U(i) => (Arg::U, i),
            Var::R(i) => (Arg::R, i),
            Var::P(i) => (Arg::P, i),
            Var::V(i) => (Arg::V, i),
            Var::T => (Arg::T, 0),
        };
        args.contains(&arg).then_some((arg, i))
    }
}
