//! Double-double arithmetic and the matrix sign function in it, for ill-conditioned CAREs.
//!
//! A double-double number is an unevaluated sum `hi + lo` of two `f64` with
//! `|lo| ≤ ulp(hi)/2`, about 106 bits (≈ 32 decimal digits) of precision (Dekker 1971,
//! "A floating-point technique for extending the available precision", Numer. Math. 18;
//! Knuth's TwoSum; the product error term by a fused multiply-add; the algorithms of
//! Bailey, Hida & Li's QD library). Only what the sign iteration needs is provided: `+`, `−`,
//! `×`, `÷`, and a Gauss–Jordan inverse with partial pivoting.
//!
//! [`sign_solution_dd`] is the CARE solver's precision escalation: when the `f64` sign
//! function plus Newton–Kleinman refinement leaves a relative residual above the target
//! (the 9- and 10-link cart pendulum, where `‖X‖` reaches 10¹³ and the stable invariant
//! subspace of the Hamiltonian is very ill-conditioned), the same scaled Newton iteration
//! for `sign(H)` (Byers 1987) is rerun in double-double for small problems, and the
//! invariant-subspace equations are solved by Householder QR in double-double (the normal
//! equations were tried first: squaring the condition number lost the 10-link case). The result is rounded to `f64` and refined by
//! Newton–Kleinman as usual. Cost: roughly 20× the `f64` iteration, so it is used only for
//! `n ≤ 64` and only when needed.

use nalgebra::DMatrix;

/// `hi + lo`, a double-double number.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Dd {
    hi: f64,
    lo: f64,
}

#[inline]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    let e = (a - (s - bb)) + (b - bb);
    (s, e)
}

#[inline]
fn quick_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

impl Dd {
    pub(crate) const ZERO: Dd = Dd { hi: 0.0, lo: 0.0 };
    pub(crate) fn from_f64(v: f64) -> Dd {
        Dd { hi: v, lo: 0.0 }
    }
    pub(crate) fn to_f64(self) -> f64 {
        self.hi + self.lo
    }
    /// Square root (one Newton correction of the `f64` root); `self ≥ 0`.
    pub(crate) fn sqrt(self) -> Dd {
        if self.hi <= 0.0 {
            return Dd::ZERO;
        }
        let s = self.hi.sqrt();
        let sd = Dd::from_f64(s);
        let r = self - sd * sd;
        sd + Dd::from_f64(r.hi / (2.0 * s))
    }
    pub(crate) fn is_finite(self) -> bool {
        self.hi.is_finite() && self.lo.is_finite()
    }
    /// Multiply by an `f64`.
    pub(crate) fn mul_f64(self, b: f64) -> Dd {
        let p = self.hi * b;
        let e = self.hi.mul_add(b, -p);
        let (s, e) = quick_two_sum(p, e + self.lo * b);
        Dd { hi: s, lo: e }
    }
}

impl std::ops::Neg for Dd {
    type Output = Dd;
    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}

impl std::ops::Add for Dd {
    type Output = Dd;
    fn add(self, b: Dd) -> Dd {
        let (s1, s2) = two_sum(self.hi, b.hi);
        let (t1, t2) = two_sum(self.lo, b.lo);
        let (s1, s2) = quick_two_sum(s1, s2 + t1);
        let (hi, lo) = quick_two_sum(s1, s2 + t2);
        Dd { hi, lo }
    }
}

impl std::ops::Sub for Dd {
    type Output = Dd;
    fn sub(self, b: Dd) -> Dd {
        self + (-b)
    }
}

impl std::ops::Mul for Dd {
    type Output = Dd;
    fn mul(self, b: Dd) -> Dd {
        let p = self.hi * b.hi;
        let e = self.hi.mul_add(b.hi, -p);
        let e = e + (self.hi * b.lo + self.lo * b.hi);
        let (hi, lo) = quick_two_sum(p, e);
        Dd { hi, lo }
    }
}

impl std::ops::Div for Dd {
    type Output = Dd;
    fn div(self, b: Dd) -> Dd {
        // long division: q1 = a/b, r = a − q1 b, q2 = r/b, r −= q2 b, q3 = r/b
        let q1 = self.hi / b.hi;
        let r = self - b.mul_f64(q1);
        let q2 = r.hi / b.hi;
        let r = r - b.mul_f64(q2);
        let q3 = r.hi / b.hi;
        let (hi, lo) = quick_two_sum(q1, q2);
        Dd { hi, lo } + Dd::from_f64(q3)
    }
}

/// Square row-major double-double matrix.
#[derive(Clone, Debug)]
pub(crate) struct DdMat {
    n: usize,
    v: Vec<Dd>,
}

impl DdMat {
    fn zeros(n: usize) -> DdMat {
        DdMat {
            n,
            v: vec![Dd::ZERO; n * n],
        }
    }
    fn at(&self, i: usize, j: usize) -> Dd {
        self.v[i * self.n + j]
    }
    fn set(&mut self, i: usize, j: usize, x: Dd) {
        self.v[i * self.n + j] = x;
    }
    fn norm_f64(&self) -> f64 {
        self.v.iter().map(|x| x.hi * x.hi).sum::<f64>().sqrt()
    }

    /// Gauss–Jordan inverse with partial pivoting; also `log|det|` (in f64). `None` if a
    /// pivot is zero or the result is not finite.
    fn inverse_logdet(&self) -> Option<(DdMat, f64)> {
        let n = self.n;
        let mut a = self.clone();
        let mut inv = DdMat::zeros(n);
        for i in 0..n {
            inv.set(i, i, Dd::from_f64(1.0));
        }
        let mut logdet = 0.0;
        for k in 0..n {
            let (mut p, mut best) = (k, 0.0f64);
            for i in k..n {
                let v = a.at(i, k).hi.abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            if best == 0.0 || !best.is_finite() {
                return None;
            }
            if p != k {
                for j in 0..n {
                    a.v.swap(k * n + j, p * n + j);
                    inv.v.swap(k * n + j, p * n + j);
                }
            }
            let piv = a.at(k, k);
            logdet += piv.hi.abs().ln();
            for j in 0..n {
                a.set(k, j, a.at(k, j) / piv);
                inv.set(k, j, inv.at(k, j) / piv);
            }
            for i in 0..n {
                if i == k {
                    continue;
                }
                let f = a.at(i, k);
                if f.hi == 0.0 {
                    continue;
                }
                for j in 0..n {
                    let akj = a.at(k, j);
                    if akj.hi != 0.0 {
                        a.set(i, j, a.at(i, j) - f * akj);
                    }
                    let ikj = inv.at(k, j);
                    if ikj.hi != 0.0 {
                        inv.set(i, j, inv.at(i, j) - f * ikj);
                    }
                }
            }
        }
        if inv.v.iter().any(|x| !x.is_finite()) {
            return None;
        }
        Some((inv, logdet))
    }
}

/// Least-squares solution of `M X = N` (`M` is `rows × cols`, full column rank; `N` is
/// `rows × m`; both row-major, overwritten) by Householder QR in double-double.
fn householder_lstsq(
    mm: &mut [Dd],
    nn: &mut [Dd],
    rows: usize,
    cols: usize,
    m: usize,
) -> Option<Vec<Dd>> {
    for k in 0..cols {
        let mut s = Dd::ZERO;
        for i in k..rows {
            let v = mm[i * cols + k];
            s = s + v * v;
        }
        let norm = s.sqrt();
        if norm.hi == 0.0 {
            return None;
        }
        let akk = mm[k * cols + k];
        let alpha = if akk.hi > 0.0 { -norm } else { norm };
        let mut v: Vec<Dd> = (k..rows).map(|i| mm[i * cols + k]).collect();
        v[0] = v[0] - alpha;
        let vn2 = v.iter().fold(Dd::ZERO, |acc, &x| acc + x * x);
        if vn2.hi == 0.0 {
            continue;
        }
        for j in k..cols {
            let mut d = Dd::ZERO;
            for (t, i) in (k..rows).enumerate() {
                d = d + v[t] * mm[i * cols + j];
            }
            let f = (d + d) / vn2;
            for (t, i) in (k..rows).enumerate() {
                mm[i * cols + j] = mm[i * cols + j] - f * v[t];
            }
        }
        for j in 0..m {
            let mut d = Dd::ZERO;
            for (t, i) in (k..rows).enumerate() {
                d = d + v[t] * nn[i * m + j];
            }
            let f = (d + d) / vn2;
            for (t, i) in (k..rows).enumerate() {
                nn[i * m + j] = nn[i * m + j] - f * v[t];
            }
        }
    }
    // back substitution with the upper-triangular R = M[0..cols, 0..cols]
    let mut x = vec![Dd::ZERO; cols * m];
    for j in 0..m {
        for i in (0..cols).rev() {
            let mut s = nn[i * m + j];
            for k in i + 1..cols {
                s = s - mm[i * cols + k] * x[k * m + j];
            }
            let d = mm[i * cols + i];
            if d.hi == 0.0 {
                return None;
            }
            x[i * m + j] = s / d;
        }
    }
    if x.iter().any(|v| !v.is_finite()) {
        return None;
    }
    Some(x)
}

/// The stabilizing CARE solution `X` of `Aᵀ X + X A − X G X + Q = 0` from the matrix sign
/// function of the Hamiltonian computed in double-double (see the module documentation).
/// `None` if the iteration does not converge in `max_iter` steps or a solve is singular.
pub(crate) fn sign_solution_dd(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    max_iter: usize,
) -> Option<(DMatrix<f64>, usize)> {
    let n = a.nrows();
    let n2 = 2 * n;
    // W = J H = [[-Q, -Aᵀ], [-A, G]]
    let mut w = DdMat::zeros(n2);
    for i in 0..n {
        for j in 0..n {
            w.set(i, j, Dd::from_f64(-q[(i, j)]));
            w.set(i, n + j, Dd::from_f64(-a[(j, i)]));
            w.set(n + i, j, Dd::from_f64(-a[(i, j)]));
            w.set(n + i, n + j, Dd::from_f64(g[(i, j)]));
        }
    }
    let mut scaling = true;
    let mut prev = f64::INFINITY;
    let mut extra = false;
    let mut converged = false;
    let mut iterations = 0;
    for it in 0..max_iter {
        iterations = it + 1;
        let (v, logdet) = w.inverse_logdet()?;
        let c = if scaling {
            (logdet / n2 as f64).exp()
        } else {
            1.0
        };
        let (cinv, half) = (1.0 / c, 0.5);
        // J V J = [[-V22, V21], [V12, -V11]]
        let mut wn = DdMat::zeros(n2);
        for i in 0..n2 {
            for j in 0..n2 {
                let jvj = match (i < n, j < n) {
                    (true, true) => -v.at(n + i, n + j),
                    (true, false) => v.at(n + i, j - n),
                    (false, true) => v.at(i - n, n + j),
                    (false, false) => -v.at(i - n, j - n),
                };
                wn.set(
                    i,
                    j,
                    (w.at(i, j).mul_f64(cinv) + jvj.mul_f64(c)).mul_f64(half),
                );
            }
        }
        // symmetrize
        for i in 0..n2 {
            for j in i + 1..n2 {
                let s = (wn.at(i, j) + wn.at(j, i)).mul_f64(0.5);
                wn.set(i, j, s);
                wn.set(j, i, s);
            }
        }
        let mut diff = DdMat::zeros(n2);
        for k in 0..n2 * n2 {
            diff.v[k] = wn.v[k] - w.v[k];
        }
        let change = diff.norm_f64() / wn.norm_f64();
        w = wn;
        if !change.is_finite() {
            return None;
        }
        if extra {
            converged = true;
            break;
        }
        if change < 1e-2 {
            scaling = false;
        }
        if change <= 1e-24 || (change <= 1e-12 && change >= prev) {
            extra = true;
        }
        prev = change;
    }
    if !converged {
        return None;
    }
    // M = [-W22; W12 + I] (2n × n), N = -[I - W21; W11] (2n × n); M X = N.
    let mm = |r: usize, c: usize| -> Dd {
        if r < n {
            -w.at(n + r, n + c)
        } else {
            let v = w.at(r - n, n + c);
            if r - n == c { v + Dd::from_f64(1.0) } else { v }
        }
    };
    let nn = |r: usize, c: usize| -> Dd {
        if r < n {
            let v = -w.at(n + r, c);
            let v = if r == c { v + Dd::from_f64(1.0) } else { v };
            -v
        } else {
            -w.at(r - n, c)
        }
    };
    // Householder QR least squares (the normal equations would square the condition
    // number, which at n = 10 links exceeds even double-double's 32 digits)
    let mut mmat: Vec<Dd> = (0..n2 * n).map(|k| mm(k / n, k % n)).collect();
    let mut nmat: Vec<Dd> = (0..n2 * n).map(|k| nn(k / n, k % n)).collect();
    let x = householder_lstsq(&mut mmat, &mut nmat, n2, n, n)?;
    let xm = DMatrix::from_fn(n, n, |i, j| {
        0.5 * (x[i * n + j].to_f64() + x[j * n + i].to_f64())
    });
    Some((xm, iterations))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Double-double really carries ~32 digits: (1 + 2⁻⁶⁰) − 1 and 1/3·3.
    #[test]
    fn arithmetic() {
        let one = Dd::from_f64(1.0);
        let tiny = Dd::from_f64(2f64.powi(-60));
        assert_eq!(((one + tiny) - one).to_f64(), 2f64.powi(-60));
        let third = one / Dd::from_f64(3.0);
        let back = third * Dd::from_f64(3.0) - one;
        assert!(back.to_f64().abs() < 1e-31);
    }

    /// Scalar CARE 2x − x² + 1 = 0 (A = 1, G = 1, Q = 1): X = 1 + √2.
    #[test]
    fn scalar_care() {
        let one = DMatrix::from_element(1, 1, 1.0);
        let (x, _) = sign_solution_dd(&one, &one, &one, 100).unwrap();
        assert!((x[(0, 0)] - (1.0 + 2f64.sqrt())).abs() < 4e-16);
    }
}
