//! Step 0 of the CARE solver: validate `A, B, Q, R, S` and remove the cross term.
//!
//! With the Cholesky factor `R = L Lᵀ`: `Â = A − B R⁻¹ Sᵀ`, `Q̂ = Q − S R⁻¹ Sᵀ` and
//! `G = B R⁻¹ Bᵀ = (L⁻¹ Bᵀ)ᵀ (L⁻¹ Bᵀ)` (symmetric by construction), so that the equation
//! becomes `Âᵀ X + X Â − X G X + Q̂ = 0`, and `K = R⁻¹ Bᵀ X + R⁻¹ Sᵀ`.

use nalgebra::DMatrix;

use super::error::{CareError, RDefect};

fn check_dims(
    what: &'static str,
    m: &DMatrix<f64>,
    rows: usize,
    cols: usize,
) -> Result<(), CareError> {
    if m.nrows() != rows || m.ncols() != cols {
        return Err(CareError::Dimensions {
            what,
            rows: m.nrows(),
            cols: m.ncols(),
            expected_rows: rows,
            expected_cols: cols,
        });
    }
    Ok(())
}

fn check_finite(what: &'static str, m: &DMatrix<f64>) -> Result<(), CareError> {
    if m.iter().any(|v| !v.is_finite()) {
        return Err(CareError::NonFinite { what });
    }
    Ok(())
}

/// Relative asymmetry `‖M − Mᵀ‖_F / ‖M‖_F` (0 for the zero matrix).
fn asymmetry(m: &DMatrix<f64>) -> f64 {
    let nm = m.norm();
    if nm == 0.0 {
        0.0
    } else {
        (m - m.transpose()).norm() / nm
    }
}

/// Tolerance on the relative asymmetry of `Q`, `R`, `E`-free inputs: a few hundred ulps.
const SYMMETRY_TOL: f64 = 1e-13;

/// `(M + Mᵀ) / 2`.
pub(super) fn symmetrize(m: &DMatrix<f64>) -> DMatrix<f64> {
    (m + m.transpose()) * 0.5
}

/// Validated, cross-term-free data: `(Â, G, Q̂, R-Cholesky-based pieces)`.
pub(crate) struct Prepared {
    pub a_hat: DMatrix<f64>,
    pub g: DMatrix<f64>,
    pub q_hat: DMatrix<f64>,
    /// `R⁻¹ Bᵀ` (m × n) and `R⁻¹ Sᵀ` (m × n, zero if no S), to form `K`.
    pub rinv_bt: DMatrix<f64>,
    pub rinv_st: DMatrix<f64>,
}

pub(crate) fn prepare(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: Option<&DMatrix<f64>>,
) -> Result<Prepared, CareError> {
    let n = a.nrows();
    if !a.is_square() {
        return Err(CareError::Dimensions {
            what: "A",
            rows: a.nrows(),
            cols: a.ncols(),
            expected_rows: n,
            expected_cols: n,
        });
    }
    let m = b.ncols();
    check_dims("B", b, n, m)?;
    check_dims("Q", q, n, n)?;
    check_dims("R", r, m, m)?;
    if let Some(s) = s {
        check_dims("S", s, n, m)?;
    }
    check_finite("A", a)?;
    check_finite("B", b)?;
    check_finite("Q", q)?;
    check_finite("R", r)?;
    if let Some(s) = s {
        check_finite("S", s)?;
    }
    let qa = asymmetry(q);
    if qa > SYMMETRY_TOL {
        return Err(CareError::QNotSymmetric { asymmetry: qa });
    }
    let ra = asymmetry(r);
    if ra > SYMMETRY_TOL {
        return Err(CareError::RNotPositiveDefinite {
            reason: RDefect::NotSymmetric { asymmetry: ra },
        });
    }
    let r = symmetrize(r);
    let chol = r
        .clone()
        .cholesky()
        .ok_or(CareError::RNotPositiveDefinite {
            reason: RDefect::CholeskyFailed,
        })?;
    // Reject numerically singular R too: condition estimate from the Cholesky diagonal.
    let l = chol.l();
    let (dmin, dmax) = l
        .diagonal()
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), &d| {
            (lo.min(d), hi.max(d))
        });
    if m > 0 && dmin <= dmax * 1e-7 {
        // cond(R) ≈ (dmax/dmin)² > 1e14
        return Err(CareError::RNotPositiveDefinite {
            reason: RDefect::Singular {
                diagonal_ratio: dmin / dmax,
                condition: (dmax / dmin).powi(2),
            },
        });
    }
    let rinv_bt = chol.solve(&b.transpose());
    // G = B R⁻¹ Bᵀ = (L⁻¹ Bᵀ)ᵀ (L⁻¹ Bᵀ), symmetric by construction
    let w = l
        .solve_lower_triangular(&b.transpose())
        .expect("Cholesky factor is nonsingular");
    let mut g = w.transpose() * &w;
    g = symmetrize(&g);
    let mut q_hat = symmetrize(q);
    let mut a_hat = a.clone();
    let rinv_st = match s {
        Some(s) => {
            let rinv_st = chol.solve(&s.transpose());
            a_hat -= b * &rinv_st;
            q_hat -= s * &rinv_st;
            q_hat = symmetrize(&q_hat);
            rinv_st
        }
        None => DMatrix::zeros(m, n),
    };
    Ok(Prepared {
        a_hat,
        g,
        q_hat,
        rinv_bt,
        rinv_st,
    })
}
