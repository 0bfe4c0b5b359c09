//! Common factors pulled out of sums (greedy multivariate Horner).
//!
//! Kane's method produces sums of products that share factors, e.g.
//! `m₂l₀l₁ sin q₁ sin q₂ + m₂l₀l₁ cos q₁ cos q₂`. For every n-ary [`Inst::Sum`] whose terms are
//! products (or atoms), this pass picks the base that occurs in the most terms (at least
//! two; ties to the lowest value number, so the result is deterministic), divides it out of
//! those terms with its smallest exponent there, and recurses on the quotient sum and on the
//! remaining terms:
//!
//! ```text
//!     Σ cᵢ tᵢ  =  b^e · (Σ_{b | tᵢ} cᵢ tᵢ / b^e)  +  Σ_{b ∤ tᵢ} cᵢ tᵢ
//! ```
//! The example becomes `m₂ · (l₀ · (l₁ · (sin q₁ sin q₂ + cos q₁ cos q₂)))`: 5 operations
//! instead of 9. The rewrite is exact in real arithmetic; in `f64` it changes only rounding.
//! Only positive exponents are factored; a quotient that is 1 becomes the constant of the
//! inner sum. At every level, pairs `c·sin²a + c·cos²a` (same `a`, same `c`) are replaced by
//! the constant `c` (the diagonal of the cart pendulum's mass matrix is `lᵢ² Sᵢ (sin² + cos²)`);
//! in `f64` that differs from the unsimplified value by rounding only.

use super::repeated::{merge_factors, merge_terms};
use super::{Builder, F64, Inst, Program, Val, rebuild};
use crate::expr::Func;

/// A term: `coeff · Π base^exp` with positive and negative exponents.
#[derive(Clone)]
struct Term {
    coeff: f64,
    factors: Vec<(Val, i32)>,
}

/// `t` as a term; a base named twice in a product is merged first (the invariant of
/// [`super::repeated`]: dividing `b` out of `b·x·b` must leave `b·x`).
fn term_of(b: &Builder, t: Val, c: f64) -> Term {
    match b.inst(t) {
        Inst::Prod { coeff, factors } => Term {
            coeff: c * coeff.0,
            factors: {
                let mut fs = factors.clone();
                merge_factors(&mut fs);
                fs
            },
        },
        _ => Term {
            coeff: c,
            factors: vec![(t, 1)],
        },
    }
}

/// The value of one term, with coefficient 1 (the coefficient stays in the sum).
fn monomial(b: &mut Builder, factors: Vec<(Val, i32)>) -> Option<Val> {
    match factors.as_slice() {
        [] => None,
        [(v, 1)] => Some(*v),
        _ => Some(b.push(Inst::Prod {
            coeff: F64(1.0),
            factors,
        })),
    }
}

fn sum_of(b: &mut Builder, constant: f64, terms: Vec<Term>) -> Val {
    if constant == 0.0 && terms.len() == 1 && terms[0].coeff == 1.0 {
        if let Some(v) = monomial(b, terms[0].factors.clone()) {
            return v;
        }
    }
    let mut constant = constant;
    let mut ts: Vec<(Val, F64)> = Vec::with_capacity(terms.len());
    for t in terms {
        match monomial(b, t.factors) {
            None => constant += t.coeff,
            Some(v) => ts.push((v, F64(t.coeff))),
        }
    }
    // Terms that differed only in their coefficient (`x` and `3·x`, or two products left
    // equal by dividing out a base) are one operand now: merged, so that the sum names each
    // operand once (the invariant of [`super::repeated`]).
    merge_terms(&mut ts);
    if ts.is_empty() {
        return b.constant(constant);
    }
    b.push(Inst::Sum {
        constant: F64(constant),
        terms: ts,
    })
}

/// `c·sin²a + c·cos²a = c`: remove such pairs, returning the constant they add up to.
fn pythagoras(b: &Builder, terms: &mut Vec<Term>) -> f64 {
    let square_of = |t: &Term, f: Func| -> Option<Val> {
        match t.factors.as_slice() {
            [(v, 2)] => match b.inst(*v) {
                Inst::Call(g, a) if *g == f => Some(*a),
                _ => None,
            },
            _ => None,
        }
    };
    let mut add = 0.0;
    let mut i = 0;
    while i < terms.len() {
        if let Some(a) = square_of(&terms[i], Func::Sin) {
            let c = terms[i].coeff;
            if let Some(j) = terms
                .iter()
                .position(|t| t.coeff == c && square_of(t, Func::Cos) == Some(a))
            {
                add += c;
                let (hi, lo) = (i.max(j), i.min(j));
                terms.remove(hi);
                terms.remove(lo);
                continue;
            }
        }
        i += 1;
    }
    add
}

fn factor(b: &mut Builder, constant: f64, mut terms: Vec<Term>, depth: usize) -> Val {
    let constant = constant + pythagoras(b, &mut terms);
    if terms.len() < 2 || depth > 64 {
        return sum_of(b, constant, terms);
    }
    // The base in the most terms (positive exponent).
    let mut counts: Vec<(Val, usize)> = Vec::new();
    for t in &terms {
        for &(v, k) in &t.factors {
            if k > 0 {
                match counts.binary_search_by_key(&v, |c| c.0) {
                    Ok(i) => counts[i].1 += 1,
                    Err(i) => counts.insert(i, (v, 1)),
                }
            }
        }
    }
    let Some(&(base, count)) = counts.iter().max_by_key(|c| (c.1, std::cmp::Reverse(c.0))) else {
        return sum_of(b, constant, terms);
    };
    if count < 2 {
        return sum_of(b, constant, terms);
    }
    let (with, without): (Vec<Term>, Vec<Term>) = terms
        .into_iter()
        .partition(|t| t.factors.iter().any(|&(v, k)| v == base && k > 0));
    let e = with
        .iter()
        .map(|t| t.factors.iter().find(|f| f.0 == base).unwrap().1)
        .min()
        .unwrap();
    let quotients: Vec<Term> = with
        .into_iter()
        .map(|mut t| {
            // A rebuilt product can hold one base twice (two old operands mapped to one
            // value): `e` was read from the first copy, so only that copy is divided.
            if let Some(f) = t.factors.iter_mut().find(|f| f.0 == base) {
                f.1 -= e;
            }
            t.factors.retain(|f| f.1 != 0);
            t
        })
        .collect();
    let inner = factor(b, 0.0, quotients, depth + 1);
    let grouped = b.push(Inst::Prod {
        coeff: F64(1.0),
        factors: {
            let mut fs = vec![(base, e), (inner, 1)];
            fs.sort_unstable();
            if fs[0].0 == fs[1].0 {
                fs = vec![(base, e + 1)];
            }
            fs
        },
    });
    if without.is_empty() {
        return if constant == 0.0 {
            grouped
        } else {
            let k = F64(constant);
            b.push(Inst::Sum {
                constant: k,
                terms: vec![(grouped, F64(1.0))],
            })
        };
    }
    let rest = factor(b, constant, without, depth + 1);
    let mut terms = vec![(grouped, F64(1.0)), (rest, F64(1.0))];
    merge_terms(&mut terms);
    b.push(Inst::Sum {
        constant: F64(0.0),
        terms,
    })
}

/// Rewrite one instruction (operands already mapped).
pub(crate) fn rewrite(b: &mut Builder, inst: Inst) -> Val {
    match inst {
        Inst::Sum { constant, terms } if terms.len() >= 2 => {
            let ts: Vec<Term> = terms.iter().map(|&(t, c)| term_of(b, t, c.0)).collect();
            factor(b, constant.0, ts, 0)
        }
        other => b.push(other),
    }
}

/// Run the pass.
pub(crate) fn run(p: &Program) -> Program {
    rebuild(p, rewrite)
}
