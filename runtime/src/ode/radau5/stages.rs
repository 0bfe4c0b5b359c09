//! The work of one Radau IIA step: the Jacobian, the two factorizations, the starting values,
//! the simplified Newton iteration in `W` coordinates, the embedded error estimate and the
//! collocation polynomial for the next step (HNW II, §IV.8).

// RADAU5's 20-digit constants are kept verbatim (the compiler rounds them to f64).
#![allow(clippy::excessive_precision)]

use nalgebra::Complex;

use super::super::{OdeError, OdeRhs, Stats, all_finite, lu, norm2};

// Transformation matrix T and its inverse (RADAU5's values, to 20 digits).
const T11: f64 = 9.123_239_487_089_294_279_2e-2;
const T12: f64 = -0.141_255_295_020_954_208_43;
const T13: f64 = -3.002_919_410_514_742_449_2e-2;
const T21: f64 = 0.241_717_932_707_107_018_96;
const T22: f64 = 0.204_129_352_293_799_931_99;
const T23: f64 = 0.382_942_112_757_261_937_79;
const T31: f64 = 0.966_048_182_615_092_936_19;
const TI11: f64 = 4.325_579_890_063_155_351_0;
const TI12: f64 = 0.339_199_251_815_809_869_54;
const TI13: f64 = 0.541_770_539_935_874_871_19;
const TI21: f64 = -4.178_718_591_551_904_727_3;
const TI22: f64 = -0.327_682_820_761_062_387_08;
const TI23: f64 = 0.476_623_554_500_550_451_96;
const TI31: f64 = -0.502_872_634_945_786_875_95;
const TI32: f64 = 2.571_926_949_855_605_429_2;
const TI33: f64 = -0.596_039_204_828_224_924_97;

/// Maximum Newton iterations per step.
pub(super) const NIT: usize = 7;
/// Bound on the contraction rate below which the Jacobian is not recomputed.
pub(super) const THET: f64 = 0.001;

/// The method's constants: the Radau points `c₁, c₂` (`c₃ = 1`), the error-estimate weights
/// `dᵢ`, and the eigenvalues `γ̂ = u1`, `α̂ ± iβ̂` of `A⁻¹` (HNW II (8.13)).
pub(super) struct Consts {
    pub(super) c1: f64,
    pub(super) c2: f64,
    pub(super) c1m1: f64,
    pub(super) c2m1: f64,
    c1mc2: f64,
    dd1: f64,
    dd2: f64,
    dd3: f64,
    u1: f64,
    alph: f64,
    beta: f64,
}

impl Consts {
    pub(super) fn new() -> Self {
        let sq6 = 6f64.sqrt();
        let c1 = (4.0 - sq6) / 10.0;
        let c2 = (4.0 + sq6) / 10.0;
        let cbrt81 = 81f64.cbrt();
        let cbrt9 = 9f64.cbrt();
        let u1 = 30.0 / (6.0 + cbrt81 - cbrt9);
        let alph = (12.0 - cbrt81 + cbrt9) / 60.0;
        let beta = (cbrt81 + cbrt9) * 3f64.sqrt() / 60.0;
        let cno = alph * alph + beta * beta;
        Self {
            c1,
            c2,
            c1m1: c1 - 1.0,
            c2m1: c2 - 1.0,
            c1mc2: c1 - c2,
            dd1: -(13.0 + 7.0 * sq6) / 3.0,
            dd2: (-13.0 + 7.0 * sq6) / 3.0,
            dd3: -1.0 / 3.0,
            u1,
            alph: alph / cno,
            beta: beta / cno,
        }
    }
}

/// How a simplified Newton iteration ended.
pub(super) enum Newton {
    /// Converged after this many iterations.
    Converged(usize),
    /// Diverged, or produced non-finite values (`nonfinite`): retry with half the step.
    Failed { nonfinite: bool },
    /// Converging too slowly for the iterations left: retry with `h · factor`.
    Slow(f64),
}

/// The Newton iteration's memory across steps: the last contraction rates and increment.
pub(super) struct Contraction {
    pub(super) faccon: f64,
    pub(super) theta: f64,
    thqold: f64,
    dynold: f64,
}

impl Contraction {
    pub(super) fn new() -> Self {
        Self {
            faccon: 1.0,
            theta: THET,
            thqold: 1.0,
            dynold: 1.0,
        }
    }
}

/// The work storage of [`super::solve`], allocated once: the state `y` and its derivative
/// `y0`, the stage increments `zᵢ` (and their transforms `fᵢ`), the collocation polynomial's
/// Newton coefficients `qᵢ`, the error scale, and the Jacobian with the two factored matrices
/// `E₁ = γ̂/h·I − J` (real) and `E₂ = (α̂ + iβ̂)/h·I − J` (complex).
pub(super) struct Work {
    n: usize,
    pub(super) y: Vec<f64>,
    pub(super) y0: Vec<f64>,
    z: [Vec<f64>; 3],
    fz: [Vec<f64>; 3],
    pub(super) q: [Vec<f64>; 3],
    cont: Vec<f64>,
    pub(super) scal: Vec<f64>,
    pub(super) tmp: Vec<f64>,
    pub(super) tmp2: Vec<f64>,
    fjac: Vec<f64>,
    e1: Vec<f64>,
    e2: Vec<Complex<f64>>,
    cz: Vec<Complex<f64>>,
    ip1: Vec<usize>,
    ip2: Vec<usize>,
}

impl Work {
    pub(super) fn new(x0: &[f64]) -> Self {
        let n = x0.len();
        let v = || vec![0.0; n];
        Self {
            n,
            y: x0.to_vec(),
            y0: v(),
            z: [v(), v(), v()],
            fz: [v(), v(), v()],
            q: [v(), v(), v()],
            cont: v(),
            scal: v(),
            tmp: v(),
            tmp2: v(),
            fjac: vec![0.0; n * n],
            e1: vec![0.0; n * n],
            e2: vec![Complex::new(0.0, 0.0); n * n],
            cz: vec![Complex::new(0.0, 0.0); n],
            ip1: vec![0usize; n],
            ip2: vec![0usize; n],
        }
    }

    /// `scalᵢ = atol + rtol·|yᵢ|`, the weights of the error norm.
    pub(super) fn rescale(&mut self, atol: f64, rtol: f64) {
        for (s, y) in self.scal.iter_mut().zip(&self.y) {
            *s = atol + rtol * y.abs();
        }
    }

    /// `y0 = f(x, y)`, which must be finite.
    pub(super) fn derivative<F: OdeRhs + ?Sized>(
        &mut self,
        f: &mut F,
        x: f64,
        stats: &mut Stats,
    ) -> Result<(), OdeError> {
        f.rhs(x, &self.y, &mut self.y0);
        stats.rhs_evals += 1;
        if all_finite(&self.y0) {
            Ok(())
        } else {
            Err(OdeError::NonFinite {
                t: x,
                state_norm: norm2(&self.y),
            })
        }
    }

    /// `J = ∂f/∂x` at `(x, y)`: [`OdeRhs::jacobian`], or forward differences column by column
    /// with `δⱼ = √(ε·max(10⁻⁵, |yⱼ|))` against `y0 = f(x, y)`.
    pub(super) fn jacobian<F: OdeRhs + ?Sized>(
        &mut self,
        f: &mut F,
        x: f64,
        stats: &mut Stats,
    ) -> Result<(), OdeError> {
        let n = self.n;
        stats.jacobian_evals += 1;
        if !f.jacobian(x, &self.y, &mut self.fjac) {
            for j in 0..n {
                let ysafe = self.y[j];
                let delt = (f64::EPSILON * 1e-5f64.max(ysafe.abs())).sqrt();
                self.y[j] = ysafe + delt;
                f.rhs(x, &self.y, &mut self.tmp);
                for i in 0..n {
                    self.fjac[i * n + j] = (self.tmp[i] - self.y0[i]) / delt;
                }
                self.y[j] = ysafe;
            }
            stats.rhs_evals += n;
        }
        if all_finite(&self.fjac) {
            Ok(())
        } else {
            Err(OdeError::NonFinite {
                t: x,
                state_norm: norm2(&self.y),
            })
        }
    }

    /// Forms and LU-factors `E₁` and `E₂` for the step `h`; `false` if either is singular.
    pub(super) fn factor(&mut self, k: &Consts, h: f64, stats: &mut Stats) -> bool {
        let n = self.n;
        let fac1 = k.u1 / h;
        let (alphn, betan) = (k.alph / h, k.beta / h);
        for i in 0..n {
            for j in 0..n {
                let a = -self.fjac[i * n + j];
                self.e1[i * n + j] = a;
                self.e2[i * n + j] = Complex::new(a, 0.0);
            }
            self.e1[i * n + i] += fac1;
            self.e2[i * n + i] += Complex::new(alphn, betan);
        }
        stats.lu_decompositions += 1;
        lu::factor(&mut self.e1, n, &mut self.ip1) && lu::factor(&mut self.e2, n, &mut self.ip2)
    }

    /// Starting values: zero at the first step, else the previous collocation polynomial
    /// extrapolated to the new stages (step `h`, previous step `hold`).
    pub(super) fn predict(&mut self, k: &Consts, first: bool, h: f64, hold: f64) {
        let [z1, z2, z3] = &mut self.z;
        let [f1, f2, f3] = &mut self.fz;
        if first {
            for v in [z1, z2, z3, f1, f2, f3] {
                v.fill(0.0);
            }
            return;
        }
        let [q1, q2, q3] = &self.q;
        let c3q = h / hold;
        let c1q = k.c1 * c3q;
        let c2q = k.c2 * c3q;
        for i in 0..self.n {
            let (ak1, ak2, ak3) = (q1[i], q2[i], q3[i]);
            let z1i = c1q * (ak1 + (c1q - k.c2m1) * (ak2 + (c1q - k.c1m1) * ak3));
            let z2i = c2q * (ak1 + (c2q - k.c2m1) * (ak2 + (c2q - k.c1m1) * ak3));
            let z3i = c3q * (ak1 + (c3q - k.c2m1) * (ak2 + (c3q - k.c1m1) * ak3));
            z1[i] = z1i;
            z2[i] = z2i;
            z3[i] = z3i;
            f1[i] = TI11 * z1i + TI12 * z2i + TI13 * z3i;
            f2[i] = TI21 * z1i + TI22 * z2i + TI23 * z3i;
            f3[i] = TI31 * z1i + TI32 * z2i + TI33 * z3i;
        }
    }

    /// The simplified Newton iteration (HNW II (8.4)–(8.18)) at `(x, h)` with stopping bound
    /// `fnewt`: each iteration evaluates `f` at the three stages, transforms to `W`, solves
    /// with `E₁` and `E₂`, and stops when `θ/(1−θ)·‖ΔW‖ ≤ fnewt`.
    pub(super) fn newton<F: OdeRhs + ?Sized>(
        &mut self,
        f: &mut F,
        k: &Consts,
        (x, h, fnewt): (f64, f64, f64),
        c: &mut Contraction,
        stats: &mut Stats,
    ) -> Newton {
        let n = self.n;
        let fac1 = k.u1 / h;
        let (alphn, betan) = (k.alph / h, k.beta / h);
        let mut newt = 0usize;
        c.faccon = c.faccon.max(f64::EPSILON).powf(0.8);
        c.theta = THET;
        loop {
            if newt >= NIT {
                return Newton::Failed { nonfinite: false };
            }
            let [z1, z2, z3] = &mut self.z;
            let [f1, f2, f3] = &mut self.fz;
            for (zi, t) in [
                (&mut *z1, x + k.c1 * h),
                (&mut *z2, x + k.c2 * h),
                (&mut *z3, x + h),
            ] {
                for ((c, y), z) in self.cont.iter_mut().zip(&self.y).zip(zi.iter()) {
                    *c = y + z;
                }
                f.rhs(t, &self.cont, zi);
            }
            stats.rhs_evals += 3;
            // Transform to W coordinates and solve the two linear systems.
            for i in 0..n {
                let (a1, a2, a3) = (z1[i], z2[i], z3[i]);
                z1[i] = TI11 * a1 + TI12 * a2 + TI13 * a3 - f1[i] * fac1;
                let w2 = TI21 * a1 + TI22 * a2 + TI23 * a3;
                let w3 = TI31 * a1 + TI32 * a2 + TI33 * a3;
                let (s2, s3) = (-f2[i], -f3[i]);
                self.cz[i] =
                    Complex::new(w2 + s2 * alphn - s3 * betan, w3 + s3 * alphn + s2 * betan);
            }
            lu::solve(&self.e1, n, &self.ip1, z1);
            lu::solve(&self.e2, n, &self.ip2, &mut self.cz);
            for i in 0..n {
                z2[i] = self.cz[i].re;
                z3[i] = self.cz[i].im;
            }
            newt += 1;
            let mut dyno = 0.0;
            for i in 0..n {
                let d = self.scal[i];
                dyno += (z1[i] / d).powi(2) + (z2[i] / d).powi(2) + (z3[i] / d).powi(2);
            }
            let dyno = (dyno / (3 * n) as f64).sqrt();
            if !dyno.is_finite() {
                return Newton::Failed { nonfinite: true };
            }
            if newt > 1 && newt < NIT {
                let thq = dyno / c.dynold;
                c.theta = if newt == 2 {
                    thq
                } else {
                    (thq * c.thqold).sqrt()
                };
                c.thqold = thq;
                if c.theta >= 0.99 {
                    return Newton::Failed { nonfinite: false };
                }
                c.faccon = c.theta / (1.0 - c.theta);
                let dyth = c.faccon * dyno * c.theta.powi((NIT - 1 - newt) as i32) / fnewt;
                if dyth >= 1.0 {
                    // Convergence too slow for the iterations left: smaller step.
                    let qnewt = dyth.clamp(1e-4, 20.0);
                    return Newton::Slow(0.8 * qnewt.powf(-1.0 / (4.0 + (NIT - 1 - newt) as f64)));
                }
            }
            c.dynold = dyno.max(f64::EPSILON);
            for i in 0..n {
                let f1i = f1[i] + z1[i];
                let f2i = f2[i] + z2[i];
                let f3i = f3[i] + z3[i];
                f1[i] = f1i;
                f2[i] = f2i;
                f3[i] = f3i;
                z1[i] = T11 * f1i + T12 * f2i + T13 * f3i;
                z2[i] = T21 * f1i + T22 * f2i + T23 * f3i;
                z3[i] = T31 * f1i + f2i;
            }
            if c.faccon * dyno <= fnewt {
                return Newton::Converged(newt);
            }
        }
    }

    /// The embedded error estimate `E₁⁻¹ (f(x, y) + (d·z)/h)` in the scaled RMS norm (HNW II
    /// (8.20)), improved once by `E₁⁻¹ (f(x, y + err) + (d·z)/h)` when it is `≥ 1` at the
    /// first step or after a rejection (`retry`, HNW II (8.21)). Uses `f₁`, `f₂` and `cont`
    /// as scratch.
    pub(super) fn error<F: OdeRhs + ?Sized>(
        &mut self,
        f: &mut F,
        k: &Consts,
        (x, h, retry): (f64, f64, bool),
        stats: &mut Stats,
    ) -> f64 {
        let n = self.n;
        let [z1, z2, z3] = &self.z;
        let [f1, f2, _] = &mut self.fz;
        let cont = &mut self.cont;
        let (hee1, hee2, hee3) = (k.dd1 / h, k.dd2 / h, k.dd3 / h);
        for i in 0..n {
            f2[i] = hee1 * z1[i] + hee2 * z2[i] + hee3 * z3[i];
            cont[i] = f2[i] + self.y0[i];
        }
        lu::solve(&self.e1, n, &self.ip1, cont);
        let mut err = scaled_rms(cont, &self.scal).max(1e-10);
        if err >= 1.0 && retry && err.is_finite() {
            for (c, y) in cont.iter_mut().zip(&self.y) {
                *c += y;
            }
            f.rhs(x, cont, f1);
            stats.rhs_evals += 1;
            for i in 0..n {
                cont[i] = f1[i] + f2[i];
            }
            lu::solve(&self.e1, n, &self.ip1, cont);
            err = scaled_rms(cont, &self.scal).max(1e-10);
        }
        err
    }

    /// Accepts the step: `y += z₃` (stiffly accurate), and the collocation polynomial's
    /// Newton coefficients `q` for the dense output and the next step's starting values.
    pub(super) fn advance(&mut self, k: &Consts) {
        let [z1, z2, z3] = &self.z;
        let [q1, q2, q3] = &mut self.q;
        for i in 0..self.n {
            self.y[i] += z3[i];
            let (z1i, z2i) = (z1[i], z2[i]);
            q1[i] = (z2i - z3[i]) / k.c2m1;
            let ak = (z1i - z2i) / k.c1mc2;
            let acont3 = (ak - z1i / k.c1) / k.c2;
            q2[i] = (ak - q1[i]) / k.c1m1;
            q3[i] = q2[i] - acont3;
        }
    }
}

fn scaled_rms(v: &[f64], scal: &[f64]) -> f64 {
    let n = v.len();
    let s: f64 = v.iter().zip(scal).map(|(a, s)| (a / s).powi(2)).sum();
    (s / n.max(1) as f64).sqrt()
}
