//! The test problems (with their exact or published solutions) and small helpers.

use pydy_runtime::ode::OdeRhs;

/// `x'' = −ω² x`, `x(0) = 1, x'(0) = 0`: `x = cos ωt`, `x' = −ω sin ωt`.
pub(crate) struct Oscillator {
    pub w: f64,
}
impl Oscillator {
    pub(crate) fn exact(&self, t: f64) -> [f64; 2] {
        [(self.w * t).cos(), -self.w * (self.w * t).sin()]
    }
}
impl OdeRhs for Oscillator {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -self.w * self.w * x[0];
    }
    fn jacobian(&mut self, _t: f64, _x: &[f64], j: &mut [f64]) -> bool {
        j.copy_from_slice(&[0.0, 1.0, -self.w * self.w, 0.0]);
        true
    }
}

/// Restricted three-body problem, Arenstorf orbit (HNW I, §II.0, (0.1)–(0.2)).
pub(crate) struct Arenstorf;
pub(crate) const AREN_MU: f64 = 0.012277471;
pub(crate) const AREN_T: f64 = 17.065_216_560_157_962_558_891_720_624_9;
pub(crate) const AREN_Y0: [f64; 4] = [0.994, 0.0, 0.0, -2.001_585_106_379_082_522_405_378_622_24];
impl OdeRhs for Arenstorf {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        // y = [y1, y2, y1', y2']
        let mu = AREN_MU;
        let mup = 1.0 - mu;
        let d1 = ((y[0] + mu).powi(2) + y[1] * y[1]).powf(1.5);
        let d2 = ((y[0] - mup).powi(2) + y[1] * y[1]).powf(1.5);
        dy[0] = y[2];
        dy[1] = y[3];
        dy[2] = y[0] + 2.0 * y[3] - mup * (y[0] + mu) / d1 - mu * (y[0] - mup) / d2;
        dy[3] = y[1] - 2.0 * y[2] - mup * y[1] / d1 - mu * y[1] / d2;
    }
}

/// Brusselator (HNW I, §II.10, (16.12)): `y₁' = 1 + y₁²y₂ − 4y₁`, `y₂' = 3y₁ − y₁²y₂`,
/// `y(0) = (1.5, 3)`, reference at t = 20 computed in 32-digit arithmetic (Mathematica's
/// `NDSolve` "BrusselatorODE", as quoted by the russell_ode test suite).
pub(crate) struct Brusselator;
pub(crate) const BRUSS_REF_20: [f64; 2] = [0.498_637_071_268_347_83, 4.596_780_349_452_011];
impl OdeRhs for Brusselator {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        let y1sq_y2 = y[0] * y[0] * y[1];
        dy[0] = 1.0 + y1sq_y2 - 4.0 * y[0];
        dy[1] = 3.0 * y[0] - y1sq_y2;
    }
}

/// Van der Pol with μ = 1000 in the form of the Test Set for IVP Solvers (problem VDPOL,
/// Mazzia & Magherini): `y₁' = y₂`, `y₂' = μ(1 − y₁²)y₂ − y₁`, `y(0) = (2, 0)`, t ∈ [0, 2000].
/// It is HNW II's scaled form with ε = 1/μ² = 1e-6, t ∈ [0, 2], after `t → μt`, `y₂ → y₂/μ`.
pub(crate) struct VanDerPol {
    pub mu: f64,
    pub analytic_jac: bool,
}
pub(crate) const VDP_REF_2000: [f64; 2] = [1.706_167_732_170_469, -0.892_809_701_024_812_5e-3];
impl OdeRhs for VanDerPol {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[1];
        dy[1] = self.mu * (1.0 - y[0] * y[0]) * y[1] - y[0];
    }
    fn jacobian(&mut self, _t: f64, y: &[f64], j: &mut [f64]) -> bool {
        if self.analytic_jac {
            j[0] = 0.0;
            j[1] = 1.0;
            j[2] = -2.0 * self.mu * y[0] * y[1] - 1.0;
            j[3] = self.mu * (1.0 - y[0] * y[0]);
        }
        self.analytic_jac
    }
}

/// Robertson's chemical kinetics (HNW II, §IV.1, (1.3)); reference values from the Test Set
/// for IVP Solvers (problem ROBER) at t = 1e11.
pub(crate) struct Robertson;
pub(crate) const ROBER_REF_1E11: [f64; 3] = [
    0.208_334_014_970_125_5e-7,
    0.833_336_077_033_471_3e-13,
    0.999_999_979_166_505_0,
];
impl OdeRhs for Robertson {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
        dy[2] = 3e7 * y[1] * y[1];
        dy[1] = -dy[0] - dy[2];
    }
    fn jacobian(&mut self, _t: f64, y: &[f64], j: &mut [f64]) -> bool {
        j[0] = -0.04;
        j[1] = 1e4 * y[2];
        j[2] = 1e4 * y[1];
        j[6] = 0.0;
        j[7] = 6e7 * y[1];
        j[8] = 0.0;
        j[3] = 0.04;
        j[4] = -1e4 * y[2] - 6e7 * y[1];
        j[5] = -1e4 * y[1];
        true
    }
}

/// Stiff linear system with known solution: `u' = 998u + 1998v`, `v' = −999u − 1999v`,
/// `u(0) = 1, v(0) = 0`; `u = 2e⁻ᵗ − e⁻¹⁰⁰⁰ᵗ`, `v = −e⁻ᵗ + e⁻¹⁰⁰⁰ᵗ` (eigenvalues −1, −1000).
pub(crate) struct StiffLinear;
impl OdeRhs for StiffLinear {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = 998.0 * x[0] + 1998.0 * x[1];
        dx[1] = -999.0 * x[0] - 1999.0 * x[1];
    }
}

pub(crate) fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Least-squares slope of `y` against `x`.
pub(crate) fn slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}

pub(crate) fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| a + (b - a) * k as f64 / (n - 1) as f64)
        .collect()
}
