//! LQR for constrained models: the design in the independent states, the law on the
//! whole state.
//!
//! A model with dependent coordinates `q_dep(q_ind)` and speeds `u_dep(q, u_ind)` moves on
//! the constraint manifold, whose tangent is spanned by the independent states
//! `s = [q_ind; u_ind]`. Its linearization there ([`linearize_reduced`]) is
//! `δṡ = A_s δs + B_s δr`, the reduced model `linearize` prints. The design takes the rows
//! and columns of the chosen design states `d ⊆ s` (all of `s` by default),
//! `δḋ = A_d δd + B_d δr` with `A_d = A_s[d, d]`, `B_d = B_s[d, :]`, and solves the LQR
//! problem `min ∫ δdᵀ Q δd + δrᵀ R δr dt` for `δr = −K_d δd`. A subset is needed when
//! some independent states are uncontrollable marginal modes, which no gain can
//! stabilize: the Whipple bicycle's yaw angle and rear-wheel speed are zero eigenvalues
//! that steer torque does not move at first order (Meijaard et al. 2007, §4). The design
//! is exact when the other states do not enter the design states' rows (`A_s[d, s∖d] = 0`,
//! as for the bicycle's lean and steer at straight running); [`ReducedDesign::coupling`]
//! says how far that holds.
//!
//! The law is `r = r_eq + K (x_eq − x)` over the whole state, `K` being `K_d` at the
//! design states and zero elsewhere ([`LqrDesign::gain_rows`]), and it is simulated on the
//! full nonlinear model, whose constraints the integrator keeps by projection
//! ([`crate::sim::Simulation::project`]). Because `δd` is a set of coordinates of the
//! manifold, the closed loop linearized there has the poles of `A_s − B_s K_d E_d`
//! ([`ReducedDesign::closed_loop_eigs`], `E_d` selecting `d` from `s`).

use nalgebra::{Complex, DMatrix, DVector};

use crate::constraints::{ReducedLinearModel, linearize_reduced};
use crate::ctrb::controllability;
use crate::linearize::LinearModel;
use crate::lqr::lqr;
use crate::scenario::{LqrDesign, ScenarioError, StateWeight};
use crate::system::System;

/// A design in the independent states, with what the reduced model says about it.
#[derive(Debug, Clone)]
pub struct ReducedDesign {
    /// The design (over the design states; its law over the whole state).
    pub design: LqrDesign,
    /// The reduced linearization over all independent states.
    pub reduced: ReducedLinearModel,
    /// `max |A_s[d, s∖d]| / max(1, max |A_s|)`: zero when the design states' dynamics do not
    /// depend on the states left out.
    pub coupling: f64,
    /// The eigenvalues of `A_s − B_s K_d E_d`, every independent state under the law.
    pub closed_loop_eigs: Vec<Complex<f64>>,
}

/// Design the LQR gain of a (possibly constrained) system in the independent states
/// `states` (indices into `x`; `None`: every independent state) about the consistent
/// equilibrium `(x_eq, r_eq)` (module docs). `q` is over the design states.
pub fn design_lqr_reduced<S: System + ?Sized>(
    sys: &S,
    p: &[f64],
    x_eq: &[f64],
    r_eq: &[f64],
    states: Option<&[usize]>,
    q: &StateWeight,
    r: &DMatrix<f64>,
) -> Result<ReducedDesign, ScenarioError> {
    let reduced = linearize_reduced(sys, x_eq, r_eq, 0.0, p)?;
    let all = reduced.states.clone();
    let chosen: Vec<usize> = states.map_or_else(|| all.clone(), <[usize]>::to_vec);
    let mut pos = Vec::with_capacity(chosen.len());
    for &s in &chosen {
        match all.iter().position(|&a| a == s) {
            Some(i) if !pos.contains(&i) => pos.push(i),
            Some(_) => {
                return Err(ScenarioError::Invalid(format!(
                    "design state {s} is named twice"
                )));
            }
            None => {
                return Err(ScenarioError::Invalid(format!(
                    "design state {s} is not an independent state of {}",
                    sys.name()
                )));
            }
        }
    }
    let (a_s, b_s) = (&reduced.a, &reduced.b);
    let nd = pos.len();
    let a = DMatrix::from_fn(nd, nd, |i, j| a_s[(pos[i], pos[j])]);
    let b = DMatrix::from_fn(nd, b_s.ncols(), |i, j| b_s[(pos[i], j)]);
    let scale = a_s.amax().max(1.0);
    let mut coupling = 0.0_f64;
    for &i in &pos {
        for j in (0..all.len()).filter(|j| !pos.contains(j)) {
            coupling = coupling.max(a_s[(i, j)].abs() / scale);
        }
    }
    let ctrb = controllability(&a, &b)?;
    let qm = q.matrix(nd)?;
    let gain = lqr(&a, &b, &qm, r)?;
    // A_s − B_s K_d E_d over every independent state.
    let mut k_s = DMatrix::<f64>::zeros(b_s.ncols(), all.len());
    for (j, &pj) in pos.iter().enumerate() {
        k_s.set_column(pj, &gain.k.column(j));
    }
    let acl = a_s - b_s * &k_s;
    let mut closed_loop_eigs = crate::eig::eigenvalues(&acl).unwrap_or_default();
    crate::eig::sort_eigenvalues(&mut closed_loop_eigs);
    let full = &reduced.full;
    let linear = LinearModel {
        a,
        b,
        x0: DVector::from_iterator(nd, chosen.iter().map(|&s| x_eq[s])),
        r0: full.r0.clone(),
        t0: full.t0,
        xdot0: DVector::from_iterator(nd, chosen.iter().map(|&s| full.xdot0[s])),
    };
    Ok(ReducedDesign {
        design: LqrDesign {
            linear,
            states: chosen,
            x_eq: x_eq.to_vec(),
            controllability: ctrb,
            lqr: gain,
        },
        reduced,
        coupling,
        closed_loop_eigs,
    })
}
