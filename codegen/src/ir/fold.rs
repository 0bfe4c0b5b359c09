//! Constant folding and algebraic identities on binary instructions.
//!
//! Operations on constants are evaluated (in `f64`, exactly as the interpreter and the
//! compiled code would; a non-finite result is left unfolded), and
//! `x + 0 = 0 + x = x − 0 = x`, `0 − x = −x`, `1·x = x·1 = x`, `0·x = x·0 = 0`,
//! `(−1)·x = −x`, `x/1 = x`, `0/x = 0`, `x − x = 0`, `x/x = 1`, `x^0 = 1`, `x^1 = x`, `−(c) = (−c)`.
//! The identities with 0 are the symbolic ones (they hold for every finite `x`; the DAG
//! already applies them, so they only fire on structure created by the IR's own passes,
//! such as the zero entries of a mass matrix inside the `LDLᵀ` solve).

use super::interp::{call, eval_binary};
use super::{Builder, Inst, Program, Val, rebuild};

/// Simplify one instruction (operands already mapped).
pub(crate) fn simplify(b: &mut Builder, inst: Inst) -> Val {
    let c = |b: &Builder, v: Val| b.as_const(v);
    match inst {
        Inst::Add(x, y) | Inst::Sub(x, y) | Inst::Mul(x, y) | Inst::Div(x, y)
            if c(b, x).is_some() && c(b, y).is_some() =>
        {
            let r = eval_binary(&inst, c(b, x).unwrap(), c(b, y).unwrap());
            if r.is_finite() {
                b.constant(r)
            } else {
                b.push(inst)
            }
        }
        Inst::Sub(x, y) if x == y => b.constant(0.0),
        Inst::Div(x, y) if x == y => b.constant(1.0),
        Inst::Add(x, y) if c(b, y) == Some(0.0) => x,
        Inst::Add(x, y) if c(b, x) == Some(0.0) => y,
        Inst::Sub(x, y) if c(b, y) == Some(0.0) => x,
        Inst::Sub(x, y) if c(b, x) == Some(0.0) => simplify(b, Inst::Neg(y)),
        Inst::Mul(x, y) if c(b, x) == Some(1.0) => y,
        Inst::Mul(x, y) if c(b, y) == Some(1.0) => x,
        Inst::Mul(x, y) if c(b, x) == Some(0.0) || c(b, y) == Some(0.0) => b.constant(0.0),
        Inst::Mul(x, y) if c(b, x) == Some(-1.0) => simplify(b, Inst::Neg(y)),
        Inst::Mul(x, y) if c(b, y) == Some(-1.0) => simplify(b, Inst::Neg(x)),
        Inst::Div(x, y) if c(b, y) == Some(1.0) => x,
        Inst::Div(x, _) if c(b, x) == Some(0.0) => b.constant(0.0),
        Inst::Neg(x) if c(b, x).is_some() => b.constant(-c(b, x).unwrap()),
        Inst::Neg(x) if matches!(b.inst(x), Inst::Neg(_)) => b.inst(x).operands()[0],
        Inst::Powi(_, 0) => b.constant(1.0),
        Inst::Powi(x, 1) => x,
        Inst::Powi(x, k) if c(b, x).is_some() => {
            let r = c(b, x).unwrap().powi(k);
            if r.is_finite() {
                b.constant(r)
            } else {
                b.push(inst)
            }
        }
        Inst::Call(f, x) if c(b, x).is_some() => {
            let r = call(f, c(b, x).unwrap());
            if r.is_finite() {
                b.constant(r)
            } else {
                b.push(inst)
            }
        }
        Inst::Call2(f, x, y) if c(b, x).is_some() && c(b, y).is_some() => {
            let r = f.eval(c(b, x).unwrap(), c(b, y).unwrap());
            if r.is_finite() {
                b.constant(r)
            } else {
                b.push(inst)
            }
        }
        other => b.push(other),
    }
}

/// Run the pass.
pub(crate) fn run(p: &Program) -> Program {
    rebuild(p, simplify)
}
