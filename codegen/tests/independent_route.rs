//! The seed's mass matrix is right by a route independent of Kane's method: with the
//! particle positions written out by hand,
//!
//! ```text
//!     x_k = q0 + Σ_{i<k} l_i cos q_{i+1},   y_k = Σ_{i<k} l_i sin q_{i+1},
//! ```
//! and `q̇ = u`, each particle's velocity is `v_k = J_k u` with the point Jacobian
//! `J_k = ∂(x_k, y_k)/∂q`, so the kinetic energy `T = ½ Σ m_k |v_k|²` gives
//! `M = Σ_k m_k J_kᵀ J_k`. We compare it with Kane's `mass_matrix` for n = 1..8 at random
//! parameters and states. Tolerance 1e-12 relative to max|M|: both sides are sums of a few
//! dozen O(max|M|) products evaluated in binary64.

use pydy_codegen::expr::{Context, Evaluator, ExprId};
use pydy_codegen::systems::cart_pendulum;

struct Lcg(u64);
impl Lcg {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

#[test]
fn mass_matrix_equals_sum_of_point_jacobian_products() {
    let mut rng = Lcg(20261212);
    for n in 1..=8usize {
        let mut c = Context::new();
        let eom = cart_pendulum(&mut c, n).unwrap();
        let (q, l, m): (Vec<ExprId>, Vec<ExprId>, Vec<ExprId>) = (
            eom.q.clone(),
            (0..n)
                .map(|i| c.symbol(&format!("l{i}")).unwrap())
                .collect(),
            (0..=n)
                .map(|i| c.symbol(&format!("m{i}")).unwrap())
                .collect(),
        );
        // Positions by hand, then J_k and Σ m_k J_kᵀ J_k.
        let nq = n + 1;
        let mut x = q[0];
        let mut y = c.zero();
        let mut terms: Vec<Vec<Vec<ExprId>>> = vec![vec![Vec::new(); nq]; nq];
        for k in 0..=n {
            if k > 0 {
                let (cq, sq) = (c.cos(q[k]), c.sin(q[k]));
                let dx = c.mul(l[k - 1], cq);
                let dy = c.mul(l[k - 1], sq);
                x = c.add(x, dx);
                y = c.add(y, dy);
            }
            let jx: Vec<ExprId> = q.iter().map(|&qi| c.diff(x, qi).unwrap()).collect();
            let jy: Vec<ExprId> = q.iter().map(|&qi| c.diff(y, qi).unwrap()).collect();
            for r in 0..nq {
                for s in 0..nq {
                    let a = c.mul(jx[r], jx[s]);
                    let b = c.mul(jy[r], jy[s]);
                    let ab = c.add(a, b);
                    terms[r][s].push(c.mul(m[k], ab));
                }
            }
        }
        let hand: Vec<ExprId> = terms.into_iter().flatten().map(|t| c.sum(t)).collect();
        for _ in 0..5 {
            let mut ev = Evaluator::new();
            ev.set(&c, eom.params[0], rng.uniform(9.0, 10.0));
            for &p in &eom.params[1..] {
                ev.set(&c, p, rng.uniform(0.1, 2.0));
            }
            for &qi in &q {
                ev.set(
                    &c,
                    qi,
                    rng.uniform(-std::f64::consts::PI, std::f64::consts::PI),
                );
            }
            let a = ev.eval(&c, &hand).unwrap();
            let b = ev.eval(&c, &eom.mass_matrix.data).unwrap();
            let scale = b.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            let err = a
                .iter()
                .zip(&b)
                .fold(0.0f64, |s, (x, y)| s.max((x - y).abs()));
            assert!(
                err <= 1e-12 * scale,
                "n = {n}: |ΣmJᵀJ − M| = {err:e} (scale {scale})"
            );
        }
    }
}

/// Energy is consistent with the mass matrix: `T(q, u) = ½ uᵀ M(q) u` for the kinetic energy
/// the derivation reports. Same tolerance reasoning as above.
#[test]
fn kinetic_energy_is_half_u_m_u() {
    let mut rng = Lcg(7);
    for n in 1..=6usize {
        let mut c = Context::new();
        let eom = cart_pendulum(&mut c, n).unwrap();
        let (t, _) = eom.energy.unwrap();
        let mut ev = Evaluator::new();
        for &p in &eom.params {
            ev.set(&c, p, rng.uniform(0.2, 2.0));
        }
        let mut u = Vec::new();
        for (&qi, &ui) in eom.q.iter().zip(&eom.u) {
            ev.set(&c, qi, rng.uniform(-3.0, 3.0));
            let v = rng.uniform(-2.0, 2.0);
            ev.set(&c, ui, v);
            u.push(v);
        }
        let tv = ev.eval(&c, &[t]).unwrap()[0];
        let mm = ev.eval(&c, &eom.mass_matrix.data).unwrap();
        let nu = u.len();
        let mut umu = 0.0;
        for r in 0..nu {
            for s in 0..nu {
                umu += u[r] * mm[r * nu + s] * u[s];
            }
        }
        assert!(
            (tv - 0.5 * umu).abs() <= 1e-12 * tv.abs().max(1.0),
            "n = {n}: T = {tv}, ½uᵀMu = {}",
            0.5 * umu
        );
    }
}
