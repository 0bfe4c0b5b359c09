//! Shared by the integration tests: a hand-written n-link cart pendulum [`System`] (see
//! `linearize.rs` for what it is and how it is validated against SymPy).
// index loops mirror the formulas (bob i, links j ≤ i)
#![allow(dead_code, clippy::needless_range_loop)]

use nalgebra::{Complex, ComplexField, DMatrix};
use pydy_runtime::System;

/// The n-link cart pendulum (parameter order `[g, m0, l0, m1, l1, …, l(n−1), mn]`).
pub(crate) struct CartPendulum {
    pub n: usize,
}

impl CartPendulum {
    fn unpack(&self, p: &[f64]) -> (f64, Vec<f64>, Vec<f64>) {
        let g = p[0];
        let mut m = vec![p[1]];
        let mut l = Vec::new();
        for i in 0..self.n {
            l.push(p[2 + 2 * i]);
            m.push(p[3 + 2 * i]);
        }
        (g, m, l)
    }

    /// `M(q)` (nq × nq) and `F(q, u, f)` (nq) over any complex-field scalar.
    fn eval<T: ComplexField<RealField = f64> + Copy>(
        &self,
        q: &[T],
        u: &[T],
        f: T,
        p: &[f64],
    ) -> (DMatrix<T>, Vec<T>) {
        let n = self.n;
        let nq = n + 1;
        let (g, m, l) = self.unpack(p);
        let re = |v: f64| T::from_real(v);
        let mut mm = DMatrix::<T>::from_element(nq, nq, re(0.0));
        let mut ff = vec![re(0.0); nq];
        mm[(0, 0)] = re(m[0]);
        ff[0] = f;
        for i in 1..=n {
            // J_i: 2 × nq; column 0 = (1, 0), column j ≤ i = l_{j-1} (−sin q_j, cos q_j)
            let mut jx = vec![re(0.0); nq];
            let mut jy = vec![re(0.0); nq];
            jx[0] = re(1.0);
            // J̇_i u = Σ_{j≤i} l_{j−1} (−cos q_j, −sin q_j) u_j²
            let (mut ax, mut ay) = (re(0.0), re(0.0));
            for j in 1..=i {
                let (s, c) = (q[j].sin(), q[j].cos());
                jx[j] = -s * re(l[j - 1]);
                jy[j] = c * re(l[j - 1]);
                ax -= c * re(l[j - 1]) * u[j] * u[j];
                ay -= s * re(l[j - 1]) * u[j] * u[j];
            }
            let mi = re(m[i]);
            let (fx, fy) = (-mi * ax, -re(m[i] * g) - mi * ay);
            for r in 0..nq {
                for c in 0..nq {
                    mm[(r, c)] += mi * (jx[r] * jx[c] + jy[r] * jy[c]);
                }
                ff[r] += jx[r] * fx + jy[r] * fy;
            }
        }
        (mm, ff)
    }

    fn full<T: ComplexField<RealField = f64> + Copy>(
        &self,
        x: &[T],
        f: T,
        p: &[f64],
    ) -> (DMatrix<T>, Vec<T>) {
        let nq = self.n + 1;
        let (m, fu) = self.eval(&x[..nq], &x[nq..], f, p);
        let nx = 2 * nq;
        let mut mf = DMatrix::<T>::from_element(nx, nx, T::from_real(0.0));
        for i in 0..nq {
            mf[(i, i)] = T::from_real(1.0);
        }
        mf.view_mut((nq, nq), (nq, nq)).copy_from(&m);
        let mut ffull: Vec<T> = x[nq..].to_vec();
        ffull.extend(fu);
        (mf, ffull)
    }
}

const H: f64 = 1e-30;

fn cplx(x: &[f64]) -> Vec<Complex<f64>> {
    x.iter().map(|&v| Complex::new(v, 0.0)).collect()
}

impl System for CartPendulum {
    fn nq(&self) -> usize {
        self.n + 1
    }
    fn nu(&self) -> usize {
        self.n + 1
    }
    fn nr(&self) -> usize {
        1
    }
    fn np(&self) -> usize {
        2 * self.n + 2
    }
    fn name(&self) -> &str {
        "hand_cart_pendulum"
    }
    fn parameter_names(&self) -> Vec<String> {
        let mut v = vec!["g".to_string(), "m0".to_string()];
        for i in 0..self.n {
            v.push(format!("l{i}"));
            v.push(format!("m{}", i + 1));
        }
        v
    }
    fn coordinate_names(&self) -> Vec<String> {
        (0..=self.n).map(|i| format!("q{i}")).collect()
    }
    fn speed_names(&self) -> Vec<String> {
        (0..=self.n).map(|i| format!("u{i}")).collect()
    }
    fn input_names(&self) -> Vec<String> {
        vec!["f".into()]
    }
    fn default_parameters(&self) -> Vec<f64> {
        seed_params(self.n)
    }
    fn mass_matrix_full(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        let (m, _) = self.full(x, 0.0, p);
        let nx = x.len();
        for i in 0..nx {
            for j in 0..nx {
                out[i * nx + j] = m[(i, j)];
            }
        }
    }
    fn forcing_full(&self, x: &[f64], r: &[f64], _t: f64, p: &[f64], out: &mut [f64]) {
        let (_, f) = self.full(x, r[0], p);
        out.copy_from_slice(&f);
    }
    fn forcing_full_jacobian_x(&self, x: &[f64], r: &[f64], _t: f64, p: &[f64], out: &mut [f64]) {
        let nx = x.len();
        for j in 0..nx {
            let mut xc = cplx(x);
            xc[j].im = H;
            let (_, f) = self.full(&xc, Complex::new(r[0], 0.0), p);
            for i in 0..nx {
                out[i * nx + j] = f[i].im / H;
            }
        }
    }
    fn forcing_full_jacobian_r(&self, x: &[f64], r: &[f64], _t: f64, p: &[f64], out: &mut [f64]) {
        let (_, f) = self.full(&cplx(x), Complex::new(r[0], H), p);
        for (o, fi) in out.iter_mut().zip(&f) {
            *o = fi.im / H;
        }
    }
    fn mass_matrix_full_times_jacobian_x(&self, x: &[f64], v: &[f64], p: &[f64], out: &mut [f64]) {
        let nx = x.len();
        for j in 0..nx {
            let mut xc = cplx(x);
            xc[j].im = H;
            let (m, _) = self.full(&xc, Complex::new(0.0, 0.0), p);
            for i in 0..nx {
                let mut s = 0.0;
                for k in 0..nx {
                    s += m[(i, k)].im * v[k];
                }
                out[i * nx + j] = s / H;
            }
        }
    }
    fn rhs(&self, t: f64, x: &[f64], r: &[f64], p: &[f64], out: &mut [f64]) {
        let nx = x.len();
        let mut m = vec![0.0; nx * nx];
        let mut f = vec![0.0; nx];
        self.mass_matrix_full(x, p, &mut m);
        self.forcing_full(x, r, t, p, &mut f);
        let m = DMatrix::from_row_slice(nx, nx, &m);
        let sol = m.lu().solve(&nalgebra::DVector::from_vec(f)).unwrap();
        out.copy_from_slice(sol.as_slice());
    }
}

pub(crate) fn seed_params(n: usize) -> Vec<f64> {
    let mut p = vec![9.81, 0.01 / n as f64];
    for _ in 0..n {
        p.push(1.0 / n as f64);
        p.push(0.01 / n as f64);
    }
    p
}

/// Read a JSON file written by Python: its `json` module writes bare `NaN` / `Infinity` in
/// diagnostics no test reads; JSON has neither, so they become `null` first.
pub(crate) fn read_json(path: &str) -> serde_json::Value {
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{path}: {e}"))
        .replace("NaN", "null")
        .replace("-Infinity", "null")
        .replace("Infinity", "null");
    serde_json::from_str(&text).unwrap()
}

/// A JSON list of rows as a matrix.
pub(crate) fn mat(v: &serde_json::Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect();
    let (nr, nc) = (rows.len(), rows[0].len());
    DMatrix::from_fn(nr, nc, |i, j| rows[i][j])
}

/// A JSON list of numbers.
pub(crate) fn vec_f(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}
