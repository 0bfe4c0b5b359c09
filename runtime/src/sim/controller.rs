//! Controllers: what writes the inputs `r = c(t, x)` of the closed loop, and optionally
//! `∂r/∂x` for the implicit integrator's Jacobian.

/// Computes the inputs `r` from the time and state.
pub trait Controller {
    /// Writes `r = c(t, x)` (length `nr`).
    fn control(&mut self, t: f64, x: &[f64], r: &mut [f64]);
    /// Writes `∂r/∂x` (`nr × nx`, row-major) and returns `true`, or returns `false` if unknown
    /// (implicit integration then uses finite differences).
    fn jacobian_x(&mut self, _t: f64, _x: &[f64], _out: &mut [f64]) -> bool {
        false
    }
    /// The state the controller regulates to, if any; the divergence check measures the
    /// deviation from it when [`crate::sim::Simulation::x_ref`] is not set.
    fn reference(&self) -> Option<&[f64]> {
        None
    }
    /// Checks the controller against the system's sizes.
    fn validate(&self, _nx: usize, _nr: usize) -> Result<(), String> {
        Ok(())
    }
}

impl<F: FnMut(f64, &[f64], &mut [f64])> Controller for F {
    fn control(&mut self, t: f64, x: &[f64], r: &mut [f64]) {
        self(t, x, r)
    }
}

/// Constant inputs (open loop): `r = r₀`, `∂r/∂x = 0`.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstantInput(pub Vec<f64>);

impl Controller for ConstantInput {
    fn control(&mut self, _t: f64, _x: &[f64], r: &mut [f64]) {
        r.copy_from_slice(&self.0);
    }
    fn jacobian_x(&mut self, _t: f64, _x: &[f64], out: &mut [f64]) -> bool {
        out.fill(0.0);
        true
    }
    fn validate(&self, _nx: usize, nr: usize) -> Result<(), String> {
        if self.0.len() == nr {
            Ok(())
        } else {
            Err(format!(
                "constant input has length {}, the system has {nr} inputs",
                self.0.len()
            ))
        }
    }
}

/// Linear state feedback `r = r_ref + K (x_ref − x)`, `∂r/∂x = −K`.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearFeedback {
    /// Gain `K`, `nr × nx`, row-major.
    pub k: Vec<f64>,
    /// Reference state (e.g. the upright equilibrium).
    pub x_ref: Vec<f64>,
    /// Feed-forward input at the reference (zeros by default).
    pub r_ref: Vec<f64>,
}

impl LinearFeedback {
    /// `r = K (x_ref − x)` with `K` row-major `nr × nx`, `nx = x_ref.len()`.
    pub fn new(k: Vec<f64>, x_ref: Vec<f64>) -> Self {
        let nr = k.len().checked_div(x_ref.len()).unwrap_or(0);
        Self {
            k,
            x_ref,
            r_ref: vec![0.0; nr],
        }
    }
}

impl Controller for LinearFeedback {
    fn control(&mut self, _t: f64, x: &[f64], r: &mut [f64]) {
        let nx = self.x_ref.len();
        for (i, ri) in r.iter_mut().enumerate() {
            let row = &self.k[i * nx..(i + 1) * nx];
            let mut s = self.r_ref[i];
            for j in 0..nx {
                s += row[j] * (self.x_ref[j] - x[j]);
            }
            *ri = s;
        }
    }
    fn jacobian_x(&mut self, _t: f64, _x: &[f64], out: &mut [f64]) -> bool {
        for (o, k) in out.iter_mut().zip(&self.k) {
            *o = -k;
        }
        true
    }
    fn reference(&self) -> Option<&[f64]> {
        Some(&self.x_ref)
    }
    fn validate(&self, nx: usize, nr: usize) -> Result<(), String> {
        if self.x_ref.len() != nx || self.k.len() != nr * nx || self.r_ref.len() != nr {
            return Err(format!(
                "linear feedback sizes: K has {} entries, x_ref {}, r_ref {}; the system needs \
                 K {nr}×{nx}, x_ref {nx}, r_ref {nr}",
                self.k.len(),
                self.x_ref.len(),
                self.r_ref.len()
            ));
        }
        Ok(())
    }
}
