//! Inputs driven by expressions during a simulation: the compiled
//! [`InputLaw`] of `[simulation.inputs]` and `--input`, run
//! through the IR interpreter behind the runtime's [`Controller`] trait (the runtime never
//! depends on codegen; this facade joins the two).
//!
//! The inputs are
//!
//! ```text
//! r_i(t, x) = e_i(t, q, u, p)                 for a driven input i,
//! r_i       = r̄_i                             otherwise,
//! ```
//!
//! with `r̄` the `[inputs]` defaults in the open loop, or the operating point's inputs when an
//! LQR feedback is added (`simulate --lqr`): then `r(t, x) + K (x_eq − x)`. The Jacobian
//! `∂r/∂x` is exact (the law's Jacobian program, minus `K`), so Radau IIA keeps its analytic
//! closed-loop Jacobian. No allocation per call once the scratch buffers have grown.

use pydy_codegen::ir::{Args, interpret_into};
use pydy_codegen::model::InputLaw;
use pydy_runtime::sim::{Controller, LinearFeedback};

/// The inputs of a run: a compiled law, the values of the inputs it does not drive, and
/// optionally a linear feedback added on top (see the module docs).
#[derive(Debug, Clone)]
pub struct DrivenInputs {
    law: InputLaw,
    base: Vec<f64>,
    p: Vec<f64>,
    nq: usize,
    feedback: Option<LinearFeedback>,
    scratch: Vec<f64>,
    driven: Vec<f64>,
    jac: Vec<f64>,
}

impl DrivenInputs {
    /// `law` over `base` (the values of every input; driven entries are overwritten) at
    /// parameters `p`, for a model with `nq` coordinates.
    pub fn new(law: InputLaw, base: Vec<f64>, p: Vec<f64>, nq: usize) -> DrivenInputs {
        let n = law.driven.len();
        DrivenInputs {
            law,
            base,
            p,
            nq,
            feedback: None,
            scratch: Vec::new(),
            driven: vec![0.0; n],
            jac: Vec::new(),
        }
    }

    /// Add the feedback `K (x_ref − x)` (its own feed-forward `r_ref` is ignored: the base
    /// values play that part).
    pub fn with_feedback(mut self, fb: LinearFeedback) -> DrivenInputs {
        self.feedback = Some(fb);
        self
    }

    /// Whether any input is driven by an expression.
    pub fn drives_any(&self) -> bool {
        !self.law.driven.is_empty()
    }

    fn args<'a>(&'a self, t: f64, x: &'a [f64]) -> Args<'a> {
        Args {
            q: &x[..self.nq],
            u: &x[self.nq..],
            t,
            p: &self.p,
            ..Args::default()
        }
    }
}

impl Controller for DrivenInputs {
    fn control(&mut self, t: f64, x: &[f64], r: &mut [f64]) {
        r.copy_from_slice(&self.base);
        if !self.law.driven.is_empty() {
            let mut out = std::mem::take(&mut self.driven);
            let mut scratch = std::mem::take(&mut self.scratch);
            interpret_into(&self.law.values, &self.args(t, x), &mut scratch, &mut out);
            for (&i, &v) in self.law.driven.iter().zip(&out) {
                r[i] = v;
            }
            self.driven = out;
            self.scratch = scratch;
        }
        if let Some(fb) = &self.feedback {
            let nx = fb.x_ref.len();
            // The same sums in the same order as `LinearFeedback`, so that a run without
            // driven inputs is bit for bit the plain LQR closed loop.
            for (i, ri) in r.iter_mut().enumerate() {
                let row = &fb.k[i * nx..(i + 1) * nx];
                let mut s = *ri;
                for j in 0..nx {
                    s += row[j] * (fb.x_ref[j] - x[j]);
                }
                *ri = s;
            }
        }
    }

    fn jacobian_x(&mut self, t: f64, x: &[f64], out: &mut [f64]) -> bool {
        let nx = x.len();
        match &self.feedback {
            Some(fb) => {
                for (o, k) in out.iter_mut().zip(&fb.k) {
                    *o = -k;
                }
            }
            None => out.fill(0.0),
        }
        if self.law.state_dependent {
            let mut jac = std::mem::take(&mut self.jac);
            let mut scratch = std::mem::take(&mut self.scratch);
            jac.resize(self.law.driven.len() * nx, 0.0);
            interpret_into(
                &self.law.jacobian_x,
                &self.args(t, x),
                &mut scratch,
                &mut jac,
            );
            for (k, &i) in self.law.driven.iter().enumerate() {
                for j in 0..nx {
                    out[i * nx + j] += jac[k * nx + j];
                }
            }
            self.jac = jac;
            self.scratch = scratch;
        }
        true
    }

    fn reference(&self) -> Option<&[f64]> {
        self.feedback.as_ref().map(|f| f.x_ref.as_slice())
    }

    fn validate(&self, nx: usize, nr: usize) -> Result<(), String> {
        if self.base.len() != nr || self.law.driven.iter().any(|&i| i >= nr) {
            return Err(format!(
                "driven inputs: {} values for a system of {nr} inputs",
                self.base.len()
            ));
        }
        match &self.feedback {
            Some(fb) if fb.x_ref.len() != nx || fb.k.len() != nr * nx => {
                Err(format!("driven inputs: the feedback is not {nr} × {nx}"))
            }
            _ => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pydy_codegen::model::Model;

    /// `∂r/∂x` of a state-dependent driven input, with and without a feedback, equals
    /// central differences of `r(t, x)` (step 1e-6 on O(1) values: truncation ~1e-12,
    /// rounding ~1e-10, so 1e-8 separates a right Jacobian from a wrong one).
    #[test]
    fn jacobian_matches_central_differences() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/models/forced_oscillator.toml");
        let model = Model::from_file(path).unwrap();
        let law = model
            .input_law(&[("F".into(), "-2*q*u + sin(t)*q**2 + F0".into())])
            .unwrap();
        assert!(law.state_dependent);
        let p = model.parameters();
        let fb = LinearFeedback::new(vec![0.7, -0.3], vec![0.1, 0.0]);
        for with_fb in [false, true] {
            let mut c = DrivenInputs::new(law.clone(), vec![0.4], p.clone(), 1);
            if with_fb {
                c = c.with_feedback(fb.clone());
            }
            let (t, x) = (0.7, [0.3, -0.8]);
            let mut r = [0.0];
            c.control(t, &x, &mut r);
            let want = -2.0 * 0.3 * -0.8 + t.sin() * 0.09 + 0.5;
            let fbv = if with_fb {
                0.7 * (0.1 - 0.3) - 0.3 * 0.8
            } else {
                0.0
            };
            assert!((r[0] - want - fbv).abs() < 1e-15, "{r:?}");
            let mut jac = [0.0; 2];
            assert!(c.jacobian_x(t, &x, &mut jac));
            for j in 0..2 {
                let h = 1e-6;
                let (mut xp, mut xm) = (x, x);
                xp[j] += h;
                xm[j] -= h;
                let (mut rp, mut rm) = ([0.0], [0.0]);
                c.control(t, &xp, &mut rp);
                c.control(t, &xm, &mut rm);
                let fd = (rp[0] - rm[0]) / (2.0 * h);
                assert!((jac[j] - fd).abs() < 1e-8, "{with_fb} {j}: {jac:?} vs {fd}");
            }
        }
    }
}
