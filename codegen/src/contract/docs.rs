//! The doc comment of each generated function, written from the contract table.

use super::*;

impl FnKind {
    /// The doc of the generated function (markdown, one paragraph per `\n\n`), for the
    /// model `name`. `rhs` says how it solves in [`RhsSolve::doc`].
    pub fn doc(self, name: &str) -> String {
        let qp = "Arguments: `q` (coordinates, order of [`COORDINATES`]), `p` (parameters, order of [`PARAMETERS`]).";
        let qurtp = "Arguments: `q` ([`COORDINATES`]), `u` ([`SPEEDS`]), `r` ([`INPUTS`]), time `t`, `p` ([`PARAMETERS`]).";
        let xrtp = "Arguments: `x` (`[q; u]`), `r` ([`INPUTS`]), time `t`, `p` ([`PARAMETERS`]).";
        match self {
            FnKind::MassMatrix => format!(
                "The mass matrix `M(q)` of `{name}` (`NU × NU`, row-major: `out[i][j]` is row i, column j), from `M(q, t) u̇ = f(q, u, r, t)`.\n\n{qp}"
            ),
            FnKind::Forcing => format!(
                "The forcing vector `f(q, u, r, t)` of `{name}` (length `NU`), from `M u̇ = f`.\n\n{qurtp}"
            ),
            FnKind::MassMatrixFull => format!(
                "The full mass matrix `M_full(x)` of `{name}` (`NX × NX`, row-major) over the state `x = [q; u]`, from `M_full ẋ = F_full`.\n\nArguments: `x` (`[q; u]`), `p` ([`PARAMETERS`])."
            ),
            FnKind::ForcingFull => format!(
                "The full forcing vector `F_full(x, r, t)` of `{name}` (length `NX`), from `M_full ẋ = F_full`.\n\n{xrtp}"
            ),
            FnKind::ForcingFullJacobianX => format!(
                "The Jacobian `∂F_full/∂x` of `{name}` (`NX × NX`, row-major: `out[i][j] = ∂F_full[i]/∂x[j]`), by symbolic differentiation.\n\n{xrtp}"
            ),
            FnKind::ForcingFullJacobianR => format!(
                "The Jacobian `∂F_full/∂r` of `{name}` (`NX × NR`, row-major: `out[i][j] = ∂F_full[i]/∂r[j]`), by symbolic differentiation.\n\n{xrtp}"
            ),
            FnKind::MassMatrixFullTimesJacobianX => format!(
                "`∂(M_full(x) · v)/∂x` of `{name}` (`NX × NX`, row-major: `out[i][j] = ∂(Σ_k M_full[i][k] v[k])/∂x[j]`), so that linearization is exact at any operating point (use `v = ẋ`).\n\nArguments: `x` (`[q; u]`), `v` (any vector of length `NX`), `p` ([`PARAMETERS`])."
            ),
            FnKind::Rhs => format!(
                "The state derivative `ẋ` of `{name}` (length `NX`): solves `M_full(x) ẋ = F_full(x, r, t)`.\n\nArguments: time `t`, `x` (`[q; u]`), `r` ([`INPUTS`]), `p` ([`PARAMETERS`])."
            ),
            FnKind::RhsJacobianX => format!(
                "The Jacobian `∂ẋ/∂x` of `{name}`'s `rhs` (`NX × NX`, row-major: `out[i][j] = ∂rhs[i]/∂x[j]`), by forward-mode differentiation of the `rhs` program (exact, no finite differences); equal to `M_full⁻¹ (∂F_full/∂x − ∂(M_full v)/∂x)` at `v = ẋ`.\n\nArguments: time `t`, `x` (`[q; u]`), `r` ([`INPUTS`]), `p` ([`PARAMETERS`])."
            ),
            FnKind::RhsJacobianR => format!(
                "The Jacobian `∂ẋ/∂r` of `{name}`'s `rhs` (`NX × NR`, row-major: `out[i][j] = ∂rhs[i]/∂r[j]`), by forward-mode differentiation of the `rhs` program; equal to `M_full⁻¹ ∂F_full/∂r`.\n\nArguments: time `t`, `x` (`[q; u]`), `r` ([`INPUTS`]), `p` ([`PARAMETERS`])."
            ),
            FnKind::TotalEnergy => format!(
                "The total mechanical energy `T + V` of `{name}` at `x = [q; u]`.\n\nArguments: `x` (`[q; u]`), `p` ([`PARAMETERS`])."
            ),
            FnKind::PointPositions => format!(
                "The positions of the drawn points of `{name}` (`NVP × 3`: row k is point [`VISUAL_POINTS`]`[k]`, its x, y, z in the inertial frame).\n\n{qp}"
            ),
            FnKind::FrameOrientations => format!(
                "The orientations of the drawn frames of `{name}` (`NVF × 9`: row k is the direction cosine matrix `ᴺR_F` of frame [`VISUAL_FRAMES`]`[k]` row-major, so `[v]_N = ᴺR_F [v]_F`; its columns are F's unit vectors in the inertial frame N).\n\n{qp}"
            ),
            FnKind::ConfigurationConstraints => format!(
                "The configuration constraints `f_c(q)` of `{name}` (length `NQD`; zero on consistent configurations; the last `NQD` coordinates are dependent).\n\n{qp}"
            ),
            FnKind::ConfigurationConstraintsJacobianQ => format!(
                "The Jacobian `∂f_c/∂q` of `{name}` (`NQD × NQ`, row-major: `out[i][j] = ∂f_c[i]/∂q[j]`), by symbolic differentiation.\n\n{qp}"
            ),
            FnKind::VelocityConstraints => format!(
                "The velocity constraints `f_v(q, u, t)` of `{name}` (length `NUD`; zero on consistent states; the time derivatives of the configuration constraints, then the nonholonomic ones; the last `NUD` speeds are dependent).\n\n{qurtp}"
            ),
            FnKind::VelocityConstraintsJacobianQ => format!(
                "The Jacobian `∂f_v/∂q` of `{name}` (`NUD × NQ`, row-major: `out[i][j] = ∂f_v[i]/∂q[j]`), by symbolic differentiation.\n\n{qurtp}"
            ),
            FnKind::VelocityConstraintsJacobianU => format!(
                "The Jacobian `∂f_v/∂u` of `{name}` (`NUD × NU`, row-major: `out[i][j] = ∂f_v[i]/∂u[j]`), by symbolic differentiation.\n\n{qurtp}"
            ),
            FnKind::OutputsAt => format!(
                "The outputs of `{name}` (length `NO`, order of [`OUTPUTS`]: the model's `[outputs]`, its `[constraint_forces]`, then `kinetic_energy` and `potential_energy` when the energy is known) at the state `x` whose rate is `v`: accelerations `u'` are read from `v`, so `v` must be `ẋ` (as [`outputs`] passes) for them to be the model's.\n\nArguments: `x` (`[q; u]`), `v` (`ẋ`, length `NX`), `r` ([`INPUTS`]), time `t`, `p` ([`PARAMETERS`])."
            ),
            FnKind::Outputs => format!(
                "The outputs of `{name}` (length `NO`, order of [`OUTPUTS`]) along the motion: [`outputs_at`] at `v = rhs(t, x, r, p)`, so that accelerations and constraint forces are those of the solved dynamics.\n\n{xrtp}"
            ),
        }
    }
}
