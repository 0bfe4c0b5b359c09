//! Admissibility errors, the cross term, and a non-stabilizable pair: every failure is a
//! typed error, and the cross-term solution satisfies the generalized Riccati equation.

use nalgebra::DMatrix;
use pydy_runtime::care::{CareError, CareMethod, RDefect, care};
use pydy_runtime::lqr::{LqrError, lqr, lqr_with_cross};

fn m(r: usize, c: usize, v: &[f64]) -> DMatrix<f64> {
    DMatrix::from_row_slice(r, c, v)
}

/// Double integrator: the textbook LQR. With Q = I, R = 1 the solution is known in closed
/// form, X = [[√3, 1], [1, √3]], K = [1, √3]; we get it to rounding (1e-14).
fn double_integrator() -> (DMatrix<f64>, DMatrix<f64>) {
    (m(2, 2, &[0.0, 1.0, 0.0, 0.0]), m(2, 1, &[0.0, 1.0]))
}

#[test]
fn double_integrator_closed_form() {
    let (a, b) = double_integrator();
    let l = lqr(&a, &b, &DMatrix::identity(2, 2), &m(1, 1, &[1.0])).unwrap();
    let s3 = 3f64.sqrt();
    let x = m(2, 2, &[s3, 1.0, 1.0, s3]);
    assert!((&l.x - &x).amax() < 1e-14, "{}", l.x);
    assert!((&l.k - m(1, 2, &[1.0, s3])).amax() < 1e-14);
    // closed-loop poles: s² + √3 s + 1 = 0
    for e in &l.closed_loop_eigs {
        assert!((e.re + s3 / 2.0).abs() < 1e-14 && (e.im.abs() - 0.5).abs() < 1e-14);
    }
}

/// Shapes, finiteness, symmetry and definiteness are checked before any computation.
#[test]
fn admissibility_errors() {
    let (a, b) = double_integrator();
    let q = DMatrix::identity(2, 2);
    let r = m(1, 1, &[1.0]);
    let e = lqr(&m(2, 3, &[0.0; 6]), &b, &q, &r).unwrap_err();
    assert!(
        matches!(e, LqrError::Care(CareError::Dimensions { what: "A", .. })),
        "{e}"
    );
    let e = lqr(&a, &m(3, 1, &[0.0; 3]), &q, &r).unwrap_err();
    assert!(
        matches!(e, LqrError::Care(CareError::Dimensions { what: "B", .. })),
        "{e}"
    );
    let e = lqr(&a, &b, &DMatrix::identity(3, 3), &r).unwrap_err();
    assert!(
        matches!(e, LqrError::Care(CareError::Dimensions { what: "Q", .. })),
        "{e}"
    );
    let e = lqr(&a, &b, &q, &DMatrix::identity(2, 2)).unwrap_err();
    assert!(
        matches!(e, LqrError::Care(CareError::Dimensions { what: "R", .. })),
        "{e}"
    );
    let mut an = a.clone();
    an[(0, 0)] = f64::NAN;
    let e = lqr(&an, &b, &q, &r).unwrap_err();
    assert!(
        matches!(e, LqrError::Care(CareError::NonFinite { what: "A" })),
        "{e}"
    );
    let e = lqr(&a, &b, &q, &m(1, 1, &[f64::INFINITY])).unwrap_err();
    assert!(
        matches!(e, LqrError::Care(CareError::NonFinite { what: "R" })),
        "{e}"
    );
    let e = lqr(&a, &b, &q, &m(1, 1, &[-1.0])).unwrap_err();
    assert!(
        matches!(
            e,
            LqrError::Care(CareError::RNotPositiveDefinite {
                reason: RDefect::CholeskyFailed
            })
        ),
        "{e}"
    );
    let e = lqr(&a, &b, &q, &m(1, 1, &[0.0])).unwrap_err();
    assert!(
        matches!(
            e,
            LqrError::Care(CareError::RNotPositiveDefinite {
                reason: RDefect::CholeskyFailed
            })
        ),
        "{e}"
    );
    let b2 = DMatrix::identity(2, 2);
    let e = lqr(&a, &b2, &q, &m(2, 2, &[1.0, 2.0, 0.0, 1.0])).unwrap_err();
    assert!(
        matches!(
            e,
            LqrError::Care(CareError::RNotPositiveDefinite {
                reason: RDefect::NotSymmetric { .. }
            })
        ),
        "{e}"
    );
    // cond(R) = 1e16: positive definite in exact arithmetic, numerically singular
    let e = lqr(&a, &b2, &q, &m(2, 2, &[1.0, 0.0, 0.0, 1e-16])).unwrap_err();
    assert!(
        matches!(
            e,
            LqrError::Care(CareError::RNotPositiveDefinite {
                reason: RDefect::Singular { .. }
            })
        ),
        "{e}"
    );
    let e = lqr(&a, &b, &m(2, 2, &[1.0, 0.5, 0.0, 1.0]), &r).unwrap_err();
    assert!(
        matches!(e, LqrError::Care(CareError::QNotSymmetric { .. })),
        "{e}"
    );
    let e = lqr(&a, &b, &m(2, 2, &[1.0, 0.0, 0.0, -1.0]), &r).unwrap_err();
    assert!(
        matches!(e, LqrError::QNotPositiveSemidefinite { .. }),
        "{e}"
    );
    println!("example message: {e}");
}

/// An unstable mode the input cannot reach: `ẋ₂ = x₂` with `B = [1; 0]`. No stabilizing
/// solution exists; the solver must say so (whichever check catches it first), never
/// return an X.
#[test]
fn not_stabilizable_is_an_error() {
    let a = m(2, 2, &[-1.0, 0.0, 0.0, 1.0]);
    let b = m(2, 1, &[1.0, 0.0]);
    let e = lqr(&a, &b, &DMatrix::identity(2, 2), &m(1, 1, &[1.0])).unwrap_err();
    println!("not stabilizable: {e}");
    assert!(matches!(
        e,
        LqrError::Care(CareError::SignNotConverged { .. })
            | LqrError::Care(CareError::NoStabilizingSolution { .. })
            | LqrError::Care(CareError::NotStabilizing { .. })
            | LqrError::Care(CareError::Inaccurate { .. })
    ));
    // an uncontrollable but *stable* mode is fine (stabilizable)
    let a = m(2, 2, &[1.0, 0.0, 0.0, -1.0]);
    let l = lqr(&a, &b, &DMatrix::identity(2, 2), &m(1, 1, &[1.0])).unwrap();
    assert!(l.closed_loop_eigs.iter().all(|e| e.re < 0.0));
}

/// Hamiltonian eigenvalues exactly on the imaginary axis: the undamped oscillator with
/// `Q = 0` (its modes are unobservable in the cost). `X = 0` solves the equation but leaves
/// the closed-loop poles at ±i, so there is no *stabilizing* solution; the sign iteration
/// cannot converge and the Bass/Newton fallback ends at `X ≈ 0` with poles at
/// `Re λ ≈ −3e-15`, which the margin check rejects.
#[test]
fn imaginary_axis_is_an_error() {
    let a = m(2, 2, &[0.0, 1.0, -1.0, 0.0]);
    let b = m(2, 1, &[0.0, 1.0]);
    let e = care(&a, &b, &DMatrix::zeros(2, 2), &m(1, 1, &[1.0])).unwrap_err();
    println!("imaginary axis: {e}");
    assert!(matches!(
        e,
        CareError::SignNotConverged { .. } | CareError::NotStabilizing { .. }
    ));
}

/// Cross term: the returned X satisfies `AᵀX + XA − (XB + S)R⁻¹(BᵀX + Sᵀ) + Q = 0` to
/// rounding and stabilizes; K = R⁻¹(BᵀX + Sᵀ). A and B are SciPy's generalized-CARE test
/// matrices (test_solvers.py; E = I and our own S, Q). The columns of B are nearly parallel
/// and ‖X‖ ≈ 480, so the absolute residual is ~1e-11: SciPy 1.17.1 reaches 4.3e-12 on the
/// same data; we require relative residual ≤ 1e-14 and max-abs ≤ 5e-11.
#[test]
fn cross_term() {
    let a = m(
        3,
        3,
        &[
            2.769230e-01,
            8.234578e-01,
            9.502220e-01,
            4.617139e-02,
            6.948286e-01,
            3.444608e-02,
            9.713178e-02,
            3.170995e-01,
            4.387444e-01,
        ],
    );
    let b = m(
        3,
        2,
        &[
            3.815585e-01,
            1.868726e-01,
            7.655168e-01,
            4.897644e-01,
            7.951999e-01,
            4.455862e-01,
        ],
    );
    let q = DMatrix::identity(3, 3) * 2.0;
    let r = DMatrix::identity(2, 2);
    let s = m(3, 2, &[0.3, 0.1, 0.2, -0.1, 0.1, 0.2]);
    let l = lqr_with_cross(&a, &b, &q, &r, Some(&s)).unwrap();
    let xb_s = &l.x * &b + &s;
    let res = a.transpose() * &l.x + &l.x * &a - &xb_s * xb_s.transpose() + &q;
    println!(
        "cross term: max|res| {:.2e}, relative {:.2e}",
        res.amax(),
        l.residual
    );
    assert!(
        res.amax() < 5e-11 && l.residual < 1e-14,
        "residual {}",
        res.amax()
    );
    assert!((&l.k - (b.transpose() * &l.x + s.transpose())).amax() < 1e-12);
    assert!(l.closed_loop_eigs.iter().all(|e| e.re < 0.0));
    let acl = &a - &b * &l.k;
    let ev = acl.complex_eigenvalues();
    assert!(ev.iter().all(|e| e.re < 0.0));
}

/// The Bass/Newton–Kleinman fallback is reported as such (CAREX #11, see carex.rs).
#[test]
fn fallback_is_labelled() {
    let a = m(2, 2, &[3.0, 1.0, 4.0, 2.0]);
    let b = m(2, 1, &[1.0, 1.0]);
    let q = m(2, 2, &[-11.0, -5.0, -5.0, -2.0]);
    let sol = care(&a, &b, &q, &m(1, 1, &[1.0])).unwrap();
    assert_eq!(sol.method, CareMethod::BassNewtonKleinman);
    // and lqr() refuses the indefinite Q (not an LQR cost)
    assert!(matches!(
        lqr(&a, &b, &q, &m(1, 1, &[1.0])),
        Err(LqrError::QNotPositiveSemidefinite { .. })
    ));
}
