//! Negations pushed outward and folded into subtractions.
//!
//! After [`super::fold`] a term `−tᵢ` of a sum is `Neg(tᵢ)`. This pass applies, bottom-up,
//! `a + (−b) = a − b`, `(−a) + b = b − a`, `(−a) + (−b) = −(a + b)`, `a − (−b) = a + b`,
//! `(−a) − b = −(a + b)`, `−(−a) = a`, `−(a − b) = b − a`, `(−a)·b = a·(−b) = −(a·b)`,
//! `(−a)·(−b) = a·b`, the same for `/`, and with negative constants `(−c)·b = −(c·b)`,
//! `a + (−c) = a − c`, `a − (−c) = a + c`. Every rule is exact in IEEE arithmetic (negation
//! only flips a sign bit), so the interpreter's results do not change. A negation survives
//! only where nothing above it can absorb it (e.g. an output that is itself negative).

use super::{Builder, Inst, Program, Val, rebuild};

fn neg_of(b: &Builder, v: Val) -> Option<Val> {
    match b.inst(v) {
        Inst::Neg(a) => Some(*a),
        _ => None,
    }
}

fn neg_const(b: &Builder, v: Val) -> Option<f64> {
    b.as_const(v).filter(|c| *c < 0.0)
}

/// Rewrite one instruction (operands already mapped).
pub(crate) fn rewrite(b: &mut Builder, inst: Inst) -> Val {
    match inst {
        Inst::Neg(a) => {
            if let Some(x) = neg_of(b, a) {
                return x;
            }
            if let Some(c) = b.as_const(a) {
                return b.constant(-c);
            }
            if let Inst::Sub(x, y) = *b.inst(a) {
                return b.push(Inst::Sub(y, x));
            }
            b.push(Inst::Neg(a))
        }
        Inst::Add(x, y) => match (neg_of(b, x), neg_of(b, y)) {
            (Some(nx), Some(ny)) => {
                let s = b.push(Inst::Add(nx, ny));
                rewrite(b, Inst::Neg(s))
            }
            (None, Some(ny)) => b.push(Inst::Sub(x, ny)),
            (Some(nx), None) => b.push(Inst::Sub(y, nx)),
            (None, None) => {
                if let Some(c) = neg_const(b, y) {
                    let k = b.constant(-c);
                    b.push(Inst::Sub(x, k))
                } else if let Some(c) = neg_const(b, x) {
                    let k = b.constant(-c);
                    b.push(Inst::Sub(y, k))
                } else {
                    b.push(Inst::Add(x, y))
                }
            }
        },
        Inst::Sub(x, y) => match (neg_of(b, x), neg_of(b, y)) {
            (Some(nx), Some(ny)) => b.push(Inst::Sub(ny, nx)),
            (None, Some(ny)) => b.push(Inst::Add(x, ny)),
            (Some(nx), None) => {
                let s = b.push(Inst::Add(nx, y));
                rewrite(b, Inst::Neg(s))
            }
            (None, None) => {
                if let Some(c) = neg_const(b, y) {
                    let k = b.constant(-c);
                    b.push(Inst::Add(x, k))
                } else {
                    b.push(Inst::Sub(x, y))
                }
            }
        },
        Inst::Mul(x, y) | Inst::Div(x, y) => {
            let is_mul = matches!(inst, Inst::Mul(..));
            let mut flips = false;
            let mut unneg = |b: &mut Builder, v: Val| -> Val {
                if let Some(a) = neg_of(b, v) {
                    flips = !flips;
                    a
                } else if let Some(c) = neg_const(b, v) {
                    flips = !flips;
                    b.constant(-c)
                } else {
                    v
                }
            };
            let (x2, y2) = (unneg(b, x), unneg(b, y));
            let m = if is_mul {
                b.push(Inst::Mul(x2, y2))
            } else {
                b.push(Inst::Div(x2, y2))
            };
            if flips { b.push(Inst::Neg(m)) } else { m }
        }
        other => b.push(other),
    }
}

/// Run the pass.
pub(crate) fn run(p: &Program) -> Program {
    rebuild(p, rewrite)
}
