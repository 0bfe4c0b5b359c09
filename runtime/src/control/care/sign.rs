//! Steps 1–3 of the CARE solver: the matrix sign function of the (balanced, scaled)
//! Hamiltonian `H = [[Â, −G], [−Q̂, −Âᵀ]]` and the stable invariant subspace `[I; X]` read
//! off `sign(H)` (see the parent module's documentation for the method and its references).

use nalgebra::DMatrix;

use super::error::{CareError, NoSolution, SignFailure};
use super::newton::newton_kleinman_refine;
use super::options::CareOptions;
use super::prepare::symmetrize;

/// Largest power of two not above `v` (for exact scaling); `v > 0`.
fn pow2_near(v: f64) -> f64 {
    2f64.powi(v.log2().round() as i32)
}

/// Symplectic diagonal balancing, then steps 1–3 and a first refinement in the balanced
/// coordinates.
///
/// The Hamiltonian is balanced by Parlett–Reinsch (`H_b = Δ⁻¹ H Δ`, `Δ = diag(d)`); the
/// nearest *symplectic* diagonal scaling `diag(D, D⁻¹)` has `D_i = 2^round(log₂(d_i /
/// d_{n+i}) / 2)` (the same idea as SciPy's balancing of the Hamiltonian pencil). It maps
/// the problem to `Ã = D⁻¹ A D`, `G̃ = D⁻¹ G D⁻¹`, `Q̃ = D Q D` with solution `X̃ = D X D`,
/// exactly (powers of two). For the n-link pendulum, whose states span many orders of
/// magnitude in `X`, this is what keeps the sign function accurate beyond n ≈ 8.
pub(super) fn balanced_sign_solution(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    opts: &CareOptions,
    double_double: bool,
) -> Result<(DMatrix<f64>, usize), CareError> {
    let n = a.nrows();
    if !opts.balance {
        return sign_function_solution(a, g, q, opts, double_double);
    }
    let mut h = DMatrix::<f64>::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(a);
    h.view_mut((0, n), (n, n)).copy_from(&(-g));
    h.view_mut((n, 0), (n, n)).copy_from(&(-q));
    h.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    let dd = if h.iter().any(|v| *v != 0.0) {
        nalgebra::linalg::balancing::balance_parlett_reinsch(&mut h)
    } else {
        nalgebra::DVector::from_element(2 * n, 1.0)
    };
    let dvec: Vec<f64> = (0..n)
        .map(|i| 2f64.powi(((dd[i].log2() - dd[n + i].log2()) / 2.0).round() as i32))
        .collect();
    let at = DMatrix::from_fn(n, n, |i, j| a[(i, j)] * dvec[j] / dvec[i]);
    let gt = DMatrix::from_fn(n, n, |i, j| g[(i, j)] / (dvec[i] * dvec[j]));
    let qt = DMatrix::from_fn(n, n, |i, j| q[(i, j)] * dvec[i] * dvec[j]);
    let (xt, its) = sign_function_solution(&at, &gt, &qt, opts, double_double)?;
    // (the double-double result is already accurate; a balanced-coordinates f64 step could
    // only trade accuracy between entries)
    let xt = if double_double || !opts.refine_balanced {
        xt
    } else {
        newton_kleinman_refine(&at, &gt, &qt, xt, opts).0
    };
    let x = DMatrix::from_fn(n, n, |i, j| xt[(i, j)] / (dvec[i] * dvec[j]));
    Ok((x, its))
}

/// Steps 1–3: the sign-function solution `X` (before refinement) and the iteration count.
fn sign_function_solution(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    opts: &CareOptions,
    dd: bool,
) -> Result<(DMatrix<f64>, usize), CareError> {
    let n = a.nrows();
    let (gn, qn) = (g.norm(), q.norm());
    let alpha = if opts.scale && gn > 0.0 && qn > 0.0 {
        pow2_near((qn / gn).sqrt())
    } else {
        1.0
    };
    // scaled problem: G̃ = αG, Q̃ = Q/α (exact: α is a power of two)
    let gs = g * alpha;
    let qs = q / alpha;
    if dd {
        return crate::control::dd::sign_solution_dd(a, &gs, &qs, opts.max_sign_iterations)
            .map(|(x, its)| (x * alpha, its))
            .ok_or(CareError::SignNotConverged {
                iterations: opts.max_sign_iterations,
                reason: SignFailure::DoubleDouble,
            });
    }
    // W = J H = [[-Q̃, -Aᵀ], [-A, G̃]]
    let n2 = 2 * n;
    let mut w = DMatrix::<f64>::zeros(n2, n2);
    w.view_mut((0, 0), (n, n)).copy_from(&(-&qs));
    w.view_mut((0, n), (n, n)).copy_from(&(-a.transpose()));
    w.view_mut((n, 0), (n, n)).copy_from(&(-a));
    w.view_mut((n, n), (n, n)).copy_from(&gs);

    let mut scaling = true;
    let mut converged = false;
    let mut prev_change = f64::INFINITY;
    let mut iterations = 0;
    let mut extra_done = false;
    for it in 0..opts.max_sign_iterations {
        iterations = it + 1;
        let lu = w.clone().lu();
        // log|det W| from the LU diagonal (det J = 1, so det Z = det W)
        let u = lu.u();
        let mut logdet = 0.0;
        let mut singular = false;
        for i in 0..n2 {
            let d = u[(i, i)].abs();
            if d == 0.0 || !d.is_finite() {
                singular = true;
                break;
            }
            logdet += d.ln();
        }
        if singular {
            return Err(CareError::SignNotConverged {
                iterations,
                reason: SignFailure::Singular,
            });
        }
        let v = match lu.try_inverse() {
            Some(v) => v,
            None => {
                return Err(CareError::SignNotConverged {
                    iterations,
                    reason: SignFailure::Singular,
                });
            }
        };
        let c = if scaling {
            (logdet / n2 as f64).exp()
        } else {
            1.0
        };
        // J V J = [[-V22, V21], [V12, -V11]]
        let mut jvj = DMatrix::<f64>::zeros(n2, n2);
        jvj.view_mut((0, 0), (n, n))
            .copy_from(&(-v.view((n, n), (n, n))));
        jvj.view_mut((0, n), (n, n))
            .copy_from(&v.view((n, 0), (n, n)));
        jvj.view_mut((n, 0), (n, n))
            .copy_from(&v.view((0, n), (n, n)));
        jvj.view_mut((n, n), (n, n))
            .copy_from(&(-v.view((0, 0), (n, n))));
        let mut w_new = (&w / c + jvj * c) * 0.5;
        w_new = symmetrize(&w_new);
        if w_new.iter().any(|x| !x.is_finite()) {
            return Err(CareError::SignNotConverged {
                iterations,
                reason: SignFailure::Overflow,
            });
        }
        let change = (&w_new - &w).norm() / w_new.norm();
        w = w_new;
        if extra_done {
            converged = true;
            break;
        }
        if change < 1e-2 {
            scaling = false;
        }
        if change <= 1e-10 || (change <= 1e-6 && change >= prev_change) {
            // one more (unscaled) step: quadratic convergence takes it to rounding level
            extra_done = true;
        }
        prev_change = change;
    }
    if !converged {
        return Err(CareError::SignNotConverged {
            iterations,
            reason: SignFailure::NoConvergence {
                iterations: opts.max_sign_iterations,
                last_change: prev_change,
            },
        });
    }
    let xs = graph_solution(&w)?;
    let x = symmetrize(&xs) * alpha;
    Ok((x, iterations))
}

/// Step 3: with `W = J·sign(H)` converged, `X` from the graph subspace of the stable invariant
/// subspace: `Z = −J W`, and `[Z₁₂; Z₂₂ + I] X = −[Z₁₁ + I; Z₂₁]` solved in the least-squares
/// sense by QR (Byers 1987). Refuses a subspace that is not a graph (`R` numerically singular).
fn graph_solution(w: &DMatrix<f64>) -> Result<DMatrix<f64>, CareError> {
    let n2 = w.nrows();
    let n = n2 / 2;
    // Z = -J W = [[-W21, -W22], [W11, W12]];
    // [Z12; Z22 + I] X = -[Z11 + I; Z21]  ⇔  [-W22; W12 + I] X = -[I - W21; W11]
    let mut lhs = DMatrix::<f64>::zeros(n2, n);
    lhs.view_mut((0, 0), (n, n))
        .copy_from(&(-w.view((n, n), (n, n))));
    let mut lower = w.view((0, n), (n, n)).clone_owned();
    for i in 0..n {
        lower[(i, i)] += 1.0;
    }
    lhs.view_mut((n, 0), (n, n)).copy_from(&lower);
    let mut rhs = DMatrix::<f64>::zeros(n2, n);
    let mut upper = -w.view((n, 0), (n, n)).clone_owned();
    for i in 0..n {
        upper[(i, i)] += 1.0;
    }
    rhs.view_mut((0, 0), (n, n)).copy_from(&(-upper));
    rhs.view_mut((n, 0), (n, n))
        .copy_from(&(-w.view((0, 0), (n, n))));
    let qr = lhs.qr();
    let rr = qr.r();
    let dmax = rr.diagonal().amax();
    let dmin = rr
        .diagonal()
        .iter()
        .fold(f64::INFINITY, |m, d| m.min(d.abs()));
    if dmax == 0.0 || dmin <= dmax * (n2 as f64) * f64::EPSILON {
        return Err(CareError::NoStabilizingSolution {
            reason: NoSolution::NotAGraph {
                diagonal_ratio: if dmax == 0.0 { 0.0 } else { dmin / dmax },
            },
        });
    }
    let mut qtb = rhs;
    qr.q_tr_mul(&mut qtb);
    let top = qtb.rows(0, n).clone_owned();
    let xs = rr
        .solve_upper_triangular(&top)
        .ok_or(CareError::NoStabilizingSolution {
            reason: NoSolution::SingularSubspace,
        })?;
    Ok(xs)
}
