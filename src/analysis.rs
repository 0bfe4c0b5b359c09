//! Linear analysis of a model about its operating point: the operating point made
//! consistent with the constraints, the linearization in the independent states, and
//! parameter sweeps of its eigenvalues with the stable ranges (Meijaard et al. 2007, Fig. 3,
//! for the bicycle's speed). What `pydy-gen linearize` prints, as a library.

use nalgebra::{Complex, DMatrix};
use pydy_codegen::model::{Model, ModelError};
use pydy_runtime::System;
use pydy_runtime::constraints::{
    Consistency, ConstraintError, ReducedLinearModel, linearize_reduced, make_consistent,
};
use pydy_runtime::eig::{balanced_norm, eigenvalues, sort_eigenvalues};
use pydy_runtime::linearize::LinearizeError;
use pydy_runtime::sweep::{self, Spectrum};

/// Bisection tolerance on the ends of a stable range (in the parameter's units).
pub const END_TOL: f64 = 1e-12;

/// An eigenvalue is structurally zero (an ignorable coordinate or speed) when its modulus
/// is at most this times max(1, ‖A‖) of the balanced matrix: far above the ~1e-15 rounding
/// of such eigenvalues, far below any physical mode of a model in SI units.
pub const ZERO_REL: f64 = 1e-8;

/// Why an analysis failed.
#[derive(Debug, thiserror::Error)]
pub enum AnalysisError {
    /// A parameter value the model refuses (input).
    #[error("{0}")]
    Parameter(#[from] ModelError),
    /// The operating point cannot be made consistent with the constraints.
    #[error("the operating point of {model} is not consistent")]
    Consistency {
        /// The model's name.
        model: String,
        /// Newton's or the linear solve's failure.
        source: ConstraintError,
    },
    /// The linearization failed (a singular mass matrix, say).
    #[error("cannot linearize {model} at its operating point")]
    Linearize {
        /// The model's name.
        model: String,
        /// What failed.
        source: LinearizeError,
    },
    /// The eigenvalue iteration did not converge.
    #[error("the eigenvalue iteration did not converge")]
    Eigenvalues,
}

/// The operating point of `model`, consistent with its constraints: `x0 = [q; u]`, `r0`.
/// Dependent coordinates by Newton from the model's values as guesses, dependent speeds by
/// a linear solve.
pub fn operating_point(
    model: &Model,
    sys: &dyn System,
) -> Result<(Vec<f64>, Vec<f64>), AnalysisError> {
    let op = model.operating_point();
    let mut x: Vec<f64> = op.q.iter().chain(&op.u).copied().collect();
    if sys.n_dependent_q() + sys.n_dependent_u() > 0 {
        make_consistent(
            sys,
            &mut x,
            &op.r,
            0.0,
            &model.parameters(),
            &Consistency::default(),
        )
        .map_err(|source| AnalysisError::Consistency {
            model: model.name.clone(),
            source,
        })?;
    }
    Ok((x, op.r))
}

/// Linearize `model` at its operating point in the independent states `[q_ind; u_ind]`.
pub fn linearize_at_op(
    model: &Model,
    sys: &dyn System,
) -> Result<ReducedLinearModel, AnalysisError> {
    let (x, r) = operating_point(model, sys)?;
    linearize_reduced(sys, &x, &r, 0.0, &model.parameters()).map_err(|source| {
        AnalysisError::Linearize {
            model: model.name.clone(),
            source,
        }
    })
}

/// Eigenvalues of `a`, sorted by real then imaginary part.
pub fn sorted_eigenvalues(a: &DMatrix<f64>) -> Result<Vec<Complex<f64>>, AnalysisError> {
    let mut ev = eigenvalues(a).ok_or(AnalysisError::Eigenvalues)?;
    sort_eigenvalues(&mut ev);
    Ok(ev)
}

/// A sweep of one parameter: the spectrum at each value, how many eigenvalues are zero at
/// every value (left out of the stability test), and the stable ranges.
#[derive(Clone, Debug)]
pub struct Sweep {
    /// The parameter's values.
    pub values: Vec<f64>,
    /// The sorted eigenvalues at each value.
    pub spectra: Vec<Spectrum>,
    /// Structurally zero eigenvalues (ignorable coordinates and speeds).
    pub zeros: usize,
    /// `[from, to]` ranges where every other eigenvalue has a negative real part, their
    /// inner ends refined by bisection to [`END_TOL`].
    pub stable: Vec<(f64, f64)>,
}

/// The spectrum and the balanced norm of `A` at the model's current values, after setting
/// `name = v` in `m` (which keeps that value).
fn spectrum_at(
    m: &mut Model,
    sys: &dyn System,
    name: &str,
    v: f64,
) -> Result<(Spectrum, f64), AnalysisError> {
    m.set_parameter(name, v)?;
    let lin = linearize_at_op(m, sys)?;
    let scale = balanced_norm(&lin.a).max(1.0);
    Ok((sorted_eigenvalues(&lin.a)?, scale))
}

/// Linearize at every value of parameter `name` (the other parameters as `model` has
/// them) and find the stable ranges. `sys` must be `model`'s system; parameters are passed
/// to it at run time, so one system serves every value.
pub fn sweep(
    model: &Model,
    sys: &dyn System,
    name: &str,
    values: &[f64],
) -> Result<Sweep, AnalysisError> {
    let mut m = model.clone();
    let mut spectra = Vec::with_capacity(values.len());
    let mut scale: f64 = 1.0;
    for &v in values {
        let (ev, sc) = spectrum_at(&mut m, sys, name, v)?;
        scale = scale.max(sc);
        spectra.push(ev);
    }
    let zeros = sweep::structural_zeros(&spectra, ZERO_REL * scale);
    let rates: Vec<f64> = spectra
        .iter()
        .map(|e| sweep::growth_rate(e, zeros))
        .collect();
    let rate = |v: f64| -> Result<f64, AnalysisError> {
        let (ev, _) = spectrum_at(&mut m, sys, name, v)?;
        Ok(sweep::growth_rate(&ev, zeros))
    };
    let stable = sweep::stable_ranges(values, &rates, rate, END_TOL)?;
    Ok(Sweep {
        values: values.to_vec(),
        spectra,
        zeros,
        stable,
    })
}
