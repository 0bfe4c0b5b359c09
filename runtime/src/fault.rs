//! Numerical faults of a model at a point ([`Fault`]): a mass matrix that is singular (with its
//! rank: massless bodies, zero inertias or a coordinate singularity) or not positive definite
//! (negative masses passed at run time), kinematic equations that cannot be solved for the
//! rates (gimbal lock), non-finite parameters or states.
//!
//! Kane's first-order form has `M_full = diag(K, M)`: the kinematic block `K` (`nq × nq`,
//! the identity for `q̇ = u`) and the mass matrix `M` (`nu × nu`, the lower-right block),
//! which for any physical system is symmetric positive definite. [`mass_matrix_problem`]
//! checks `M` by a Cholesky factorization of its symmetric part: a pivot `≤ 0` means
//! indefinite, a pivot below `nu · 64ε · max|Mᵢᵢ|` numerically singular. These checks
//! allocate and cost `O(nu³)`; the simulator runs them once at the start and when an
//! integration fails, never per step.

use crate::System;

/// A numerical fault of a model at a point: the kinds of [`crate::sim::SimError::Fault`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Fault {
    /// A parameter is NaN or infinite.
    #[error("parameter {name} = {value} (p[{index}]) is not finite")]
    NonFiniteParameter {
        /// Its index in `p`.
        index: usize,
        /// Its name.
        name: String,
        /// Its value.
        value: f64,
    },
    /// The state is NaN or infinite.
    #[error("the state is not finite (x[{index}] = {value})")]
    NonFiniteState {
        /// The first non-finite entry.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The controller returned NaN or infinite inputs.
    #[error("the controller output r = {r:?} is not finite")]
    NonFiniteInput {
        /// The inputs it returned.
        r: Vec<f64>,
    },
    /// `M` (the dynamic block of `M_full`) is singular or not positive definite.
    #[error("the mass matrix is {reason}")]
    MassMatrix {
        /// What the factorization found.
        reason: String,
    },
    /// The kinematic equations are singular at the state (`k_q̇` cannot be solved for
    /// `q̇`: a coordinate singularity such as gimbal lock).
    #[error("{reason}")]
    Kinematics {
        /// What was found ([`kinematics_problem`]).
        reason: String,
    },
    /// The right-hand side `ẋ` is not finite although state, inputs and mass matrix are.
    #[error("the right-hand side is not finite (inputs r = {r:?})")]
    NonFiniteRhs {
        /// The inputs at that point.
        r: Vec<f64>,
    },
}

/// Why `M` (the lower-right `nu × nu` block of `M_full(x)`) is not symmetric positive
/// definite at `x`, or `None` if it is. The message reads after "the mass matrix is".
pub fn mass_matrix_problem<S: System + ?Sized>(sys: &S, x: &[f64], p: &[f64]) -> Option<String> {
    let (nq, nu, nx) = (sys.nq(), sys.nu(), sys.nx());
    if x.len() != nx || p.len() != sys.np() {
        return Some("not evaluable: wrong state or parameter length".into());
    }
    let mut full = vec![0.0; nx * nx];
    sys.mass_matrix_full(x, p, &mut full);
    if let Some(k) = full.iter().position(|v| !v.is_finite()) {
        return Some(format!(
            "not finite (entry ({}, {}) = {})",
            k / nx,
            k % nx,
            full[k]
        ));
    }
    if sys.n_dependent_u() > 0 {
        // Reduced dynamic rows over the differentiated constraints: not symmetric, so only
        // regularity is checked (full-pivot LU, smallest pivot against the largest).
        let m = nalgebra::DMatrix::from_fn(nu, nu, |i, j| full[(nq + i) * nx + nq + j]);
        let lu = m.clone().full_piv_lu();
        let d = lu.u().diagonal().map(f64::abs);
        let (lo, hi) = (d.min(), d.max());
        return if nu > 0 && (hi == 0.0 || lo <= nu as f64 * 64.0 * f64::EPSILON * hi) {
            Some(format!(
                "singular (rank {} of {nu}, pivot ratio {:.3e}): zero masses or inertias, \
                 dependent constraints or a coordinate singularity (gimbal lock) can cause this",
                rank(nu, |i, j| m[(i, j)]),
                if hi > 0.0 { lo / hi } else { 0.0 }
            ))
        } else {
            None
        };
    }
    let m =
        |i: usize, j: usize| 0.5 * (full[(nq + i) * nx + nq + j] + full[(nq + j) * nx + nq + i]);
    cholesky_problem(nu, m)
}

/// Cholesky of the symmetric `n × n` matrix `a(i, j)`: why it is not positive definite, or
/// `None`.
pub fn cholesky_problem(n: usize, a: impl Fn(usize, usize) -> f64) -> Option<String> {
    let scale = (0..n).map(|i| a(i, i).abs()).fold(0.0f64, f64::max);
    if n > 0 && scale == 0.0 {
        return Some(format!(
            "singular (rank {} of {n}; all diagonal entries are zero: are all masses and \
             inertias zero?)",
            rank(n, &a)
        ));
    }
    let tol = n as f64 * 64.0 * f64::EPSILON * scale;
    let mut l = vec![0.0; n * n];
    for j in 0..n {
        let mut d = a(j, j);
        for k in 0..j {
            d -= l[j * n + k] * l[j * n + k];
        }
        if d <= 0.0 && d < -tol {
            return Some(format!(
                "not positive definite (pivot {j} = {d:.3e}): are all masses positive?"
            ));
        }
        if d <= tol {
            return Some(format!(
                "singular (rank {} of {n}; pivot {j} = {d:.3e}, relative {:.3e}): zero masses \
                 or inertias (massless bodies that leave a speed without inertia), or a \
                 coordinate singularity (gimbal lock), can cause this",
                rank(n, &a),
                d / scale
            ));
        }
        let djj = d.sqrt();
        l[j * n + j] = djj;
        for i in j + 1..n {
            let mut s = a(i, j);
            for k in 0..j {
                s -= l[i * n + k] * l[j * n + k];
            }
            l[i * n + j] = s / djj;
        }
    }
    None
}

/// The numerical rank of the `n × n` matrix `a(i, j)`: singular values above
/// `n · 64ε · σ_max` (the tolerance of the pivots above).
pub fn rank(n: usize, a: impl Fn(usize, usize) -> f64) -> usize {
    let m = nalgebra::DMatrix::from_fn(n, n, a);
    let sv = m.singular_values();
    let top = sv.iter().copied().fold(0.0f64, f64::max);
    if top == 0.0 || !top.is_finite() {
        return 0;
    }
    let tol = n as f64 * 64.0 * f64::EPSILON * top;
    sv.iter().filter(|&&s| s > tol).count()
}

/// Why the kinematic rows of `F_full` (the solved `q̇`, the first `nq` entries) are not
/// finite at `x` although the state is, or `None`: `k_q̇` is singular there, a coordinate
/// singularity of the chosen angles (gimbal lock), not a matter of masses.
pub fn kinematics_problem<S: System + ?Sized>(
    sys: &S,
    x: &[f64],
    r: &[f64],
    t: f64,
    p: &[f64],
) -> Option<String> {
    let (nq, nx) = (sys.nq(), sys.nx());
    if x.len() != nx || p.len() != sys.np() || r.len() != sys.nr() {
        return None;
    }
    let mut f = vec![0.0; nx];
    sys.forcing_full(x, r, t, p, &mut f);
    let (i, v) = first_non_finite(&f[..nq])?;
    Some(format!(
        "the kinematic equations cannot be solved for the coordinate rates here (q'[{i}] = \
         {v}): k_q' is singular, a coordinate singularity of the chosen angles (gimbal lock)"
    ))
}

/// The first non-finite entry of `v`, as `(index, value)`.
pub fn first_non_finite(v: &[f64]) -> Option<(usize, f64)> {
    v.iter().copied().enumerate().find(|(_, x)| !x.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cholesky_classifies() {
        let spd = [4.0, 2.0, 2.0, 3.0];
        assert!(cholesky_problem(2, |i, j| spd[i * 2 + j]).is_none());
        let sing = [1.0, 1.0, 1.0, 1.0];
        assert!(
            cholesky_problem(2, |i, j| sing[i * 2 + j])
                .unwrap()
                .starts_with("singular")
        );
        let indef = [1.0, 2.0, 2.0, 1.0];
        assert!(
            cholesky_problem(2, |i, j| indef[i * 2 + j])
                .unwrap()
                .starts_with("not positive definite")
        );
        assert!(
            cholesky_problem(2, |_, _| 0.0)
                .unwrap()
                .contains("all diagonal entries are zero")
        );
        let neg = [-1.0, 0.0, 0.0, -1.0];
        assert!(
            cholesky_problem(2, |i, j| neg[i * 2 + j])
                .unwrap()
                .starts_with("not positive definite")
        );
        assert!(cholesky_problem(0, |_, _| 0.0).is_none());
    }
}
