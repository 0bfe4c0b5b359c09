//! Even powers of square roots: `(√a)^(2k) = a^k` inside products.
//!
//! The principal square root squares back to its argument wherever it is defined
//! (`(√a)² = a` for every `a ≥ 0`; SymPy applies it when it builds `Pow(Pow(a, 1/2), 2)`).
//! Kane's method writes such powers for a spring or damper along a path of length
//! `ℓ = √(r·r)`: its unit vector `r/ℓ` projected twice gives `r²/ℓ²`, which is `r²/(r·r) = 1`.
//! For every n-ary [`Inst::Prod`] this pass replaces each factor `(√a)^(2k)` by `a^k`; when
//! `a` is itself a product `c · Π bᵢ^eᵢ`, its factors are merged into the outer product
//! (`c^k · Π bᵢ^(k·eᵢ)`), so that bases which now cancel (`x² · (x²)^(−1)`) disappear
//! ([`super::repeated`]). Odd powers keep one `√a`. Exact in real arithmetic; in `f64` the
//! results differ by rounding only.

use super::repeated::merge_factors;
use super::{Builder, F64, Inst, Program, Val, rebuild};
use crate::expr::Func;

/// `c^k` when it is a finite, non-zero `f64` (else the factor is kept as it is).
fn coeff_power(c: f64, k: i32) -> Option<f64> {
    let v = c.powi(k);
    (v.is_finite() && v != 0.0).then_some(v)
}

/// Rewrite one instruction (operands already mapped).
pub(crate) fn rewrite(b: &mut Builder, inst: Inst) -> Val {
    let Inst::Prod { coeff, factors } = inst else {
        return b.push(inst);
    };
    let mut coeff = coeff.0;
    let mut out: Vec<(Val, i32)> = Vec::with_capacity(factors.len());
    let mut changed = false;
    for (base, e) in factors {
        let arg = match b.inst(base) {
            Inst::Call(Func::Sqrt, a) if e % 2 == 0 => *a,
            _ => {
                out.push((base, e));
                continue;
            }
        };
        let k = e / 2;
        match b.inst(arg).clone() {
            Inst::Prod {
                coeff: c,
                factors: inner,
            } => match coeff_power(c.0, k) {
                Some(ck) if inner.iter().all(|f| f.1.checked_mul(k).is_some()) => {
                    coeff *= ck;
                    out.extend(inner.iter().map(|&(v, j)| (v, j * k)));
                }
                _ => {
                    out.push((base, e));
                    continue;
                }
            },
            _ => out.push((arg, k)),
        }
        changed = true;
    }
    if !changed {
        return b.push(Inst::Prod {
            coeff: F64(coeff),
            factors: out,
        });
    }
    merge_factors(&mut out);
    match out.as_slice() {
        [] => b.constant(coeff),
        [(v, 1)] if coeff == 1.0 => *v,
        _ => b.push(Inst::Prod {
            coeff: F64(coeff),
            factors: out,
        }),
    }
}

/// Run the pass (a program without a square root is returned as it is).
pub(crate) fn run(p: &Program) -> Program {
    if !p
        .insts
        .iter()
        .any(|i| matches!(i, Inst::Call(Func::Sqrt, _)))
    {
        return p.clone();
    }
    rebuild(p, rewrite)
}
