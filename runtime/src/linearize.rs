//! Linearization of a [`System`] at an arbitrary operating point.
//!
//! The model is `M(x) ẋ = F(x, r, t)` (`M = M_full`, `F = F_full`). At an operating point
//! `(x₀, r₀, t₀)` with `ẋ₀ = M(x₀)⁻¹ F(x₀, r₀, t₀)` (not necessarily zero: the operating
//! point need not be an equilibrium), differentiate `M(x) ẋ − F(x, r, t) = 0` along
//! `x = x₀ + δx`, `r = r₀ + δr`, `ẋ = ẋ₀ + δẋ`:
//!
//! ```text
//!     M(x₀) δẋ + ∂(M(x) v)/∂x |_{v = ẋ₀} δx = ∂F/∂x δx + ∂F/∂r δr
//! ```
//!
//! so `δẋ = A δx + B δr` with
//!
//! ```text
//!     A = M⁻¹ (∂F/∂x − ∂(M v)/∂x |_{v=ẋ₀}),    B = M⁻¹ ∂F/∂r.
//! ```
//!
//! At an equilibrium (`ẋ₀ = 0`) the middle term vanishes and this is SymPy's
//! `KanesMethod.linearize(A_and_B=True)` (and the seed's `M⁻¹ ∂F/∂x`). The Jacobians come
//! from the generated code (exact symbolic derivatives), so no finite differences are
//! involved. `M` is factorized once by LU with partial pivoting (`M_full` need not be
//! symmetric: its kinematic block is not in general); a pivot ratio below `n ε` is
//! reported as a singular mass matrix.

use nalgebra::{DMatrix, DVector};

use crate::system::System;

/// `δẋ = A δx + B δr` about `(x0, r0, t0)`.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearModel {
    /// `nx × nx` state matrix.
    pub a: DMatrix<f64>,
    /// `nx × nr` input matrix.
    pub b: DMatrix<f64>,
    /// Operating-point state.
    pub x0: DVector<f64>,
    /// Operating-point input.
    pub r0: DVector<f64>,
    /// Operating-point time.
    pub t0: f64,
    /// `ẋ₀ = M⁻¹ F` at the operating point (zero at an equilibrium).
    pub xdot0: DVector<f64>,
}

/// Why a linearization failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LinearizeError {
    /// A slice or matrix has the wrong size.
    #[error("linearize: {what} has size {got}, expected {expected}")]
    Dimensions {
        /// Which argument.
        what: &'static str,
        /// Its size.
        got: String,
        /// The size it should have.
        expected: String,
    },
    /// `M_full` is singular at the operating point.
    #[error(
        "linearize: the mass matrix is singular at the operating point (pivot ratio {pivot_ratio:.3e})"
    )]
    SingularMassMatrix {
        /// Smallest over largest pivot of the LU factorization.
        pivot_ratio: f64,
    },
    /// The model produced NaN or infinite values (or the operating point has them).
    #[error("linearize: {what} has non-finite entries at the operating point")]
    NonFinite {
        /// Which quantity.
        what: &'static str,
    },
    /// `M` (the dynamic block of `M_full`) is singular or not positive definite at the
    /// operating point, e.g. zero or negative masses passed at run time.
    #[error("linearize: at t = {t}, x = {state:?} the mass matrix is {reason}")]
    MassMatrix {
        /// The operating point's time.
        t: f64,
        /// The operating point's state.
        state: Vec<f64>,
        /// What the Cholesky factorization found ([`crate::fault::mass_matrix_problem`]).
        reason: String,
    },
}

fn dims(m: &DMatrix<f64>) -> String {
    format!("{}×{}", m.nrows(), m.ncols())
}

fn check(
    what: &'static str,
    m: &DMatrix<f64>,
    rows: usize,
    cols: usize,
) -> Result<(), LinearizeError> {
    if m.nrows() != rows || m.ncols() != cols {
        return Err(LinearizeError::Dimensions {
            what,
            got: dims(m),
            expected: format!("{rows}×{cols}"),
        });
    }
    if m.iter().any(|v| !v.is_finite()) {
        return Err(LinearizeError::NonFinite { what });
    }
    Ok(())
}

/// LU of `M` with a singularity check.
fn factor_mass(
    m: &DMatrix<f64>,
) -> Result<nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>, LinearizeError> {
    let n = m.nrows();
    let lu = m.clone().lu();
    let u = lu.u();
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for i in 0..n {
        let d = u[(i, i)].abs();
        lo = lo.min(d);
        hi = hi.max(d);
    }
    if n > 0 && (hi == 0.0 || lo <= hi * n as f64 * f64::EPSILON) {
        return Err(LinearizeError::SingularMassMatrix {
            pivot_ratio: if hi == 0.0 { 0.0 } else { lo / hi },
        });
    }
    Ok(lu)
}

/// `A = M⁻¹ (∂F/∂x − ∂(Mv)/∂x)`, `B = M⁻¹ ∂F/∂r` from evaluated matrices.
///
/// `dmv_dx` is `∂(M_full(x) v)/∂x` evaluated at `v = ẋ₀`; pass `None` at an equilibrium
/// (`ẋ₀ = 0`), where it vanishes. Returns `(A, B)`.
pub fn linearize_from_parts(
    m_full: &DMatrix<f64>,
    df_dx: &DMatrix<f64>,
    dmv_dx: Option<&DMatrix<f64>>,
    df_dr: &DMatrix<f64>,
) -> Result<(DMatrix<f64>, DMatrix<f64>), LinearizeError> {
    let n = m_full.nrows();
    check("M_full", m_full, n, n)?;
    check("dF_full/dx", df_dx, n, n)?;
    check("dF_full/dr", df_dr, n, df_dr.ncols())?;
    if let Some(d) = dmv_dx {
        check("d(M_full v)/dx", d, n, n)?;
    }
    let lu = factor_mass(m_full)?;
    let mut rhs_a = df_dx.clone();
    if let Some(d) = dmv_dx {
        rhs_a -= d;
    }
    let a = lu
        .solve(&rhs_a)
        .ok_or(LinearizeError::SingularMassMatrix { pivot_ratio: 0.0 })?;
    let b = lu
        .solve(df_dr)
        .ok_or(LinearizeError::SingularMassMatrix { pivot_ratio: 0.0 })?;
    if a.iter().chain(b.iter()).any(|v| !v.is_finite()) {
        return Err(LinearizeError::NonFinite { what: "A or B" });
    }
    Ok((a, b))
}

/// Linearize `sys` about `(x0, r0, t0)` with parameters `p` (see the module docs).
pub fn linearize<S: System + ?Sized>(
    sys: &S,
    x0: &[f64],
    r0: &[f64],
    t0: f64,
    p: &[f64],
) -> Result<LinearModel, LinearizeError> {
    let (nx, nr, np) = (sys.nx(), sys.nr(), sys.np());
    for (what, got, expected) in [
        ("x0", x0.len(), nx),
        ("r0", r0.len(), nr),
        ("p", p.len(), np),
    ] {
        if got != expected {
            return Err(LinearizeError::Dimensions {
                what,
                got: got.to_string(),
                expected: expected.to_string(),
            });
        }
    }
    for (what, v) in [("x0", x0), ("r0", r0), ("p", p), ("t0", &[t0][..])] {
        if v.iter().any(|x| !x.is_finite()) {
            return Err(LinearizeError::NonFinite { what });
        }
    }
    if let Some(reason) = crate::fault::mass_matrix_problem(sys, x0, p) {
        return Err(LinearizeError::MassMatrix {
            t: t0,
            state: x0.to_vec(),
            reason,
        });
    }
    let mut m = vec![0.0; nx * nx];
    sys.mass_matrix_full(x0, p, &mut m);
    let mut f = vec![0.0; nx];
    sys.forcing_full(x0, r0, t0, p, &mut f);
    let mut fx = vec![0.0; nx * nx];
    sys.forcing_full_jacobian_x(x0, r0, t0, p, &mut fx);
    let mut fr = vec![0.0; nx * nr];
    sys.forcing_full_jacobian_r(x0, r0, t0, p, &mut fr);
    let m = DMatrix::from_row_slice(nx, nx, &m);
    let f = DVector::from_vec(f);
    if f.iter().any(|v| !v.is_finite()) {
        return Err(LinearizeError::NonFinite { what: "F_full" });
    }
    check("M_full", &m, nx, nx)?;
    let lu = factor_mass(&m)?;
    let xdot0 = lu
        .solve(&f)
        .ok_or(LinearizeError::SingularMassMatrix { pivot_ratio: 0.0 })?;
    let mut mv = vec![0.0; nx * nx];
    sys.mass_matrix_full_times_jacobian_x(x0, xdot0.as_slice(), p, &mut mv);
    let mv = DMatrix::from_row_slice(nx, nx, &mv);
    let fx = DMatrix::from_row_slice(nx, nx, &fx);
    let fr = DMatrix::from_row_slice(nx, nr, &fr);
    let (a, b) = linearize_from_parts(&m, &fx, Some(&mv), &fr)?;
    Ok(LinearModel {
        a,
        b,
        x0: DVector::from_column_slice(x0),
        r0: DVector::from_column_slice(r0),
        t0,
        xdot0,
    })
}
