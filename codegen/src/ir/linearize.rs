//! Linearization: n-ary sums and products become binary instructions.
//!
//! `c₀ + Σ cᵢtᵢ` becomes a left-to-right chain of additions of `cᵢ·tᵢ` (a term with
//! coefficient 1 is added as it is), positive coefficients first so the chain starts with a
//! positive term, and the constant last. `c · Π bᵢ^eᵢ` becomes `c · (Π_{e>0} bᵢ^eᵢ) /
//! (Π_{e<0} bᵢ^−eᵢ)`: one division at most, powers as [`Inst::Powi`]. The result is naive on
//! purpose (`1·x`, `(−1)·x`, `x^2`); [`super::fold`], [`super::negation`] and
//! [`super::powers`] clean it up.

use super::{Builder, Inst, Program, Val, rebuild};

fn power(b: &mut Builder, base: Val, k: i32) -> Val {
    if k == 1 {
        base
    } else {
        b.push(Inst::Powi(base, k))
    }
}

fn chain_mul(b: &mut Builder, vals: &[Val]) -> Option<Val> {
    let mut it = vals.iter().copied();
    let first = it.next()?;
    Some(it.fold(first, |acc, v| b.push(Inst::Mul(acc, v))))
}

/// Expand one instruction (operands already mapped).
pub fn expand(b: &mut Builder, inst: Inst) -> Val {
    match inst {
        Inst::Sum { constant, terms } => {
            let mut ordered: Vec<_> = terms.iter().filter(|t| t.1.0 > 0.0).collect();
            ordered.extend(terms.iter().filter(|t| t.1.0 <= 0.0));
            let mut acc: Option<Val> = None;
            for &&(t, c) in &ordered {
                let term = if c.0 == 1.0 {
                    t
                } else {
                    let k = b.constant(c.0);
                    b.push(Inst::Mul(k, t))
                };
                acc = Some(match acc {
                    None => term,
                    Some(a) => b.push(Inst::Add(a, term)),
                });
            }
            let k = b.constant(constant.0);
            match acc {
                None => k,
                Some(a) if constant.0 == 0.0 => a,
                Some(a) => b.push(Inst::Add(a, k)),
            }
        }
        Inst::Prod { coeff, factors } => {
            let num: Vec<Val> = factors
                .iter()
                .filter(|f| f.1 > 0)
                .map(|&(v, k)| power(b, v, k))
                .collect();
            let den: Vec<Val> = factors
                .iter()
                .filter(|f| f.1 < 0)
                .map(|&(v, k)| power(b, v, -k))
                .collect();
            let num = chain_mul(b, &num);
            let den = chain_mul(b, &den);
            let c = b.constant(coeff.0);
            match (num, den) {
                (None, None) => c,
                (Some(n), None) => b.push(Inst::Mul(c, n)),
                (None, Some(d)) => b.push(Inst::Div(c, d)),
                (Some(n), Some(d)) => {
                    let q = b.push(Inst::Div(n, d));
                    b.push(Inst::Mul(c, q))
                }
            }
        }
        other => b.push(other),
    }
}

/// Run the pass.
pub fn run(p: &Program) -> Program {
    rebuild(p, expand)
}
