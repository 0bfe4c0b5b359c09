//! Constrained systems (`docs/model-format.md`, constraints): consistent states, projection onto the
//! constraint manifold, and linearization in the independent states.
//!
//! The last `NQD` coordinates and `NUD` speeds are dependent. A state is consistent when the
//! configuration constraints `f_c(q) = 0` and the velocity constraints `f_v(q, u) = 0` hold.
//!
//! * **Dependent coordinates** by Newton's method on `f_c(q_ind, q_dep) = 0` in `q_dep`,
//!   with the Jacobian `∂f_c/∂q_dep` from the generated code, from the given guess (the
//!   model's values); a step that does not reduce the residual is halved.
//! * **Dependent speeds** by one linear solve: `f_v` is linear in `u`, so
//!   `B_dep u_dep = −f_v(q, [u_ind; 0])` with `B_dep = ∂f_v/∂u_dep`.
//! * **Projection** after an integration step is the same two solves from the current
//!   state, which keeps the drift at the Newton tolerance.
//! * **Linearization** of the reduced dynamics `ṡ = g(s, r)` in `s = [q_ind; u_ind]`: the
//!   dependent states are functions of `s` through the constraints, so with `x(s)`
//!   `A = S A_full T`, `B = S B_full`, where `S` selects the independent rows and
//!   `T = ∂x/∂s` has the blocks
//!
//!   ```text
//!       ∂q_dep/∂q_ind = −(∂f_c/∂q_dep)⁻¹ ∂f_c/∂q_ind,
//!       ∂u_dep/∂u_ind = −B_dep⁻¹ B_ind,
//!       ∂u_dep/∂q_ind = −B_dep⁻¹ (∂f_v/∂q) (∂q/∂q_ind),
//!   ```
//!   all from the generated Jacobians (no finite differences). This is the linearization
//!   SymPy's `Linearizer` gives.

use nalgebra::{DMatrix, DVector};

use crate::linearize::{LinearModel, LinearizeError, linearize};
use crate::system::System;

/// Newton settings for consistent states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Consistency {
    /// Stop when `max |f_c| ≤ tol` (absolute, in the constraint's units).
    pub tol: f64,
    /// Newton iterations before giving up.
    pub max_iter: usize,
}

impl Default for Consistency {
    fn default() -> Consistency {
        Consistency {
            tol: 1e-13,
            max_iter: 50,
        }
    }
}

/// Why a consistent state was not found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConstraintError {
    /// Newton did not reach the tolerance.
    #[error(
        "the configuration constraints cannot be satisfied from the given dependent coordinates: \
         residual {residual:.3e} after {iterations} Newton iterations (q = {q:?})"
    )]
    NoConvergence {
        /// `max |f_c|` at the end.
        residual: f64,
        /// Iterations done.
        iterations: usize,
        /// The last coordinates.
        q: Vec<f64>,
    },
    /// The Jacobian with respect to the dependent coordinates or speeds is singular.
    #[error(
        "the constraints' Jacobian with respect to the dependent {what} is singular at q = {q:?}"
    )]
    Singular {
        /// "coordinates" or "speeds".
        what: &'static str,
        /// Where.
        q: Vec<f64>,
    },
    /// A slice has the wrong length.
    #[error("{what} has length {got}, expected {expected}")]
    Dimensions {
        /// Which argument.
        what: &'static str,
        /// Its length.
        got: usize,
        /// The model's.
        expected: usize,
    },
    /// The constraints evaluated to NaN or infinity.
    #[error("the {what} constraints are not finite at q = {q:?}")]
    NonFinite {
        /// "configuration" or "velocity".
        what: &'static str,
        /// Where.
        q: Vec<f64>,
    },
}

/// Residuals of a consistent-state solve.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Residuals {
    /// `max |f_c|` before and after.
    pub configuration: (f64, f64),
    /// `max |f_v|` before and after.
    pub velocity: (f64, f64),
    /// Newton iterations.
    pub iterations: usize,
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// `(max |f_c(q)|, max |f_v(q, u)|)` at a state.
pub fn residuals<S: System + ?Sized>(
    sys: &S,
    x: &[f64],
    r: &[f64],
    t: f64,
    p: &[f64],
) -> (f64, f64) {
    let (nq, nqd, nud) = (sys.nq(), sys.n_dependent_q(), sys.n_dependent_u());
    let (q, u) = x.split_at(nq);
    let mut fc = vec![0.0; nqd];
    sys.configuration_constraints(q, p, &mut fc);
    let mut fv = vec![0.0; nud];
    sys.velocity_constraints(q, u, r, t, p, &mut fv);
    (max_abs(&fc), max_abs(&fv))
}

/// Make `x = [q; u]` consistent in place: the dependent coordinates by Newton from their
/// current values, then the dependent speeds by a linear solve. Independent entries are
/// not changed.
pub fn make_consistent<S: System + ?Sized>(
    sys: &S,
    x: &mut [f64],
    r: &[f64],
    t: f64,
    p: &[f64],
    opts: &Consistency,
) -> Result<Residuals, ConstraintError> {
    let (nq, nu, nqd, nud) = (sys.nq(), sys.nu(), sys.n_dependent_q(), sys.n_dependent_u());
    for (what, got, expected) in [
        ("x", x.len(), nq + nu),
        ("r", r.len(), sys.nr()),
        ("p", p.len(), sys.np()),
    ] {
        if got != expected {
            return Err(ConstraintError::Dimensions {
                what,
                got,
                expected,
            });
        }
    }
    let before = residuals(sys, x, r, t, p);
    let mut out = Residuals {
        configuration: (before.0, before.0),
        velocity: (before.1, before.1),
        iterations: 0,
    };
    if nqd > 0 {
        let (res, it) = newton_q(sys, &mut x[..nq], p, opts)?;
        out.configuration.1 = res;
        out.iterations = it;
    }
    if nud > 0 {
        let (q, u) = x.split_at_mut(nq);
        let mut fv = vec![0.0; nud];
        for e in &mut u[nu - nud..] {
            *e = 0.0;
        }
        sys.velocity_constraints(q, u, r, t, p, &mut fv);
        let mut ju = vec![0.0; nud * nu];
        sys.velocity_constraints_jacobian_u(q, u, r, t, p, &mut ju);
        if fv.iter().chain(&ju).any(|v| !v.is_finite()) {
            return Err(ConstraintError::NonFinite {
                what: "velocity",
                q: q.to_vec(),
            });
        }
        let b_dep = DMatrix::from_fn(nud, nud, |i, j| ju[i * nu + nu - nud + j]);
        let rhs = -DVector::from_column_slice(&fv);
        let sol = b_dep
            .lu()
            .solve(&rhs)
            .filter(|s| s.iter().all(|v| v.is_finite()))
            .ok_or_else(|| ConstraintError::Singular {
                what: "speeds",
                q: q.to_vec(),
            })?;
        u[nu - nud..].copy_from_slice(sol.as_slice());
        sys.velocity_constraints(q, u, r, t, p, &mut fv);
        out.velocity.1 = max_abs(&fv);
    }
    Ok(out)
}

/// Newton on `f_c(q) = 0` in the dependent coordinates; returns the final residual and the
/// iterations.
fn newton_q<S: System + ?Sized>(
    sys: &S,
    q: &mut [f64],
    p: &[f64],
    opts: &Consistency,
) -> Result<(f64, usize), ConstraintError> {
    let (nq, nqd) = (sys.nq(), sys.n_dependent_q());
    let mut fc = vec![0.0; nqd];
    let mut jac = vec![0.0; nqd * nq];
    sys.configuration_constraints(q, p, &mut fc);
    let mut res = max_abs(&fc);
    if !res.is_finite() {
        return Err(ConstraintError::NonFinite {
            what: "configuration",
            q: q.to_vec(),
        });
    }
    let mut it = 0;
    while res > opts.tol {
        if it == opts.max_iter {
            return Err(ConstraintError::NoConvergence {
                residual: res,
                iterations: it,
                q: q.to_vec(),
            });
        }
        it += 1;
        sys.configuration_constraints_jacobian_q(q, p, &mut jac);
        let j_dep = DMatrix::from_fn(nqd, nqd, |i, k| jac[i * nq + nq - nqd + k]);
        let step = j_dep
            .lu()
            .solve(&-DVector::from_column_slice(&fc))
            .filter(|s| s.iter().all(|v| v.is_finite()))
            .ok_or_else(|| ConstraintError::Singular {
                what: "coordinates",
                q: q.to_vec(),
            })?;
        // Damped: halve the step until the residual decreases (at most 30 halvings).
        let start: Vec<f64> = q[nq - nqd..].to_vec();
        let mut lambda = 1.0;
        loop {
            for k in 0..nqd {
                q[nq - nqd + k] = start[k] + lambda * step[k];
            }
            sys.configuration_constraints(q, p, &mut fc);
            let new = max_abs(&fc);
            if new.is_finite() && (new < res || lambda < 1e-9) {
                res = new;
                break;
            }
            lambda *= 0.5;
        }
        if step.amax() * lambda <= 1e-16 * (1.0 + max_abs(q)) && res > opts.tol {
            // Stalled at rounding level: accept if it is tiny in relative terms.
            if res <= opts.tol * 1e3 {
                break;
            }
            return Err(ConstraintError::NoConvergence {
                residual: res,
                iterations: it,
                q: q.to_vec(),
            });
        }
    }
    Ok((res, it))
}

/// The linearization of a (possibly constrained) system in its independent states.
#[derive(Debug, Clone, PartialEq)]
pub struct ReducedLinearModel {
    /// `A` over `s = [q_ind; u_ind]`.
    pub a: DMatrix<f64>,
    /// `B` over `s`.
    pub b: DMatrix<f64>,
    /// Indices into `x` of the independent states, in the order of `s`.
    pub states: Vec<usize>,
    /// The full linearization over `x` (at the same consistent point).
    pub full: LinearModel,
}

/// Indices into `x = [q; u]` of the independent states `[q_ind; u_ind]`.
pub fn independent_states<S: System + ?Sized>(sys: &S) -> Vec<usize> {
    let (nq, nu, nqd, nud) = (sys.nq(), sys.nu(), sys.n_dependent_q(), sys.n_dependent_u());
    (0..nq - nqd).chain(nq..nq + nu - nud).collect()
}

/// Linearize about a consistent `(x0, r0, t0)` in the independent states (module docs).
/// For an unconstrained system this is [`linearize`] itself.
pub fn linearize_reduced<S: System + ?Sized>(
    sys: &S,
    x0: &[f64],
    r0: &[f64],
    t0: f64,
    p: &[f64],
) -> Result<ReducedLinearModel, LinearizeError> {
    let full = linearize(sys, x0, r0, t0, p)?;
    let (nq, nu, nqd, nud) = (sys.nq(), sys.nu(), sys.n_dependent_q(), sys.n_dependent_u());
    let states = independent_states(sys);
    if nqd == 0 && nud == 0 {
        return Ok(ReducedLinearModel {
            a: full.a.clone(),
            b: full.b.clone(),
            states,
            full,
        });
    }
    let (nqi, nui) = (nq - nqd, nu - nud);
    let ns = nqi + nui;
    let (q, u) = x0.split_at(nq);
    let singular = |what| LinearizeError::NonFinite { what };
    // ∂q/∂q_ind (nq × nqi).
    let mut dq = DMatrix::<f64>::zeros(nq, nqi);
    for i in 0..nqi {
        dq[(i, i)] = 1.0;
    }
    if nqd > 0 {
        let mut jc = vec![0.0; nqd * nq];
        sys.configuration_constraints_jacobian_q(q, p, &mut jc);
        let jc = DMatrix::from_row_slice(nqd, nq, &jc);
        let dep = jc.columns(nqi, nqd).into_owned();
        let ind = jc.columns(0, nqi).into_owned();
        let d = dep.lu().solve(&(-ind)).ok_or(singular(
            "d q_dep / d q_ind (singular configuration Jacobian)",
        ))?;
        dq.rows_mut(nqi, nqd).copy_from(&d);
    }
    let mut t = DMatrix::<f64>::zeros(nq + nu, ns);
    t.rows_mut(0, nq).columns_mut(0, nqi).copy_from(&dq);
    for j in 0..nui {
        t[(nq + j, nqi + j)] = 1.0;
    }
    if nud > 0 {
        let mut jq = vec![0.0; nud * nq];
        sys.velocity_constraints_jacobian_q(q, u, r0, t0, p, &mut jq);
        let mut ju = vec![0.0; nud * nu];
        sys.velocity_constraints_jacobian_u(q, u, r0, t0, p, &mut ju);
        let jq = DMatrix::from_row_slice(nud, nq, &jq);
        let ju = DMatrix::from_row_slice(nud, nu, &ju);
        let lu = ju.columns(nui, nud).into_owned().lu();
        let du_du = lu
            .solve(&(-ju.columns(0, nui).into_owned()))
            .ok_or(singular("d u_dep / d u_ind (singular velocity Jacobian)"))?;
        let du_dq = lu
            .solve(&(-(jq * &dq)))
            .ok_or(singular("d u_dep / d q_ind (singular velocity Jacobian)"))?;
        t.view_mut((nq + nui, 0), (nud, nqi)).copy_from(&du_dq);
        t.view_mut((nq + nui, nqi), (nud, nui)).copy_from(&du_du);
    }
    let sel = |m: &DMatrix<f64>| DMatrix::from_fn(ns, m.ncols(), |i, j| m[(states[i], j)]);
    let a = sel(&full.a) * t;
    let b = sel(&full.b);
    Ok(ReducedLinearModel { a, b, states, full })
}
