//! Common-subexpression elimination beyond the DAG's own sharing.
//!
//! Every pass already interns instructions (equal instructions are one value). This pass
//! adds commutativity: `a + b` and `b + a`, `a · b` and `b · a` get one value (operands
//! ordered by value number). The emitter then makes a temporary (`let`) of exactly the
//! values used more than once; a value used once is written inline where it is used.

use super::{Builder, Inst, Program, Val, rebuild};

/// Canonicalize one instruction (operands already mapped).
pub(crate) fn canonical(b: &mut Builder, inst: Inst) -> Val {
    match inst {
        Inst::Add(x, y) if y < x => b.push(Inst::Add(y, x)),
        Inst::Mul(x, y) if y < x => b.push(Inst::Mul(y, x)),
        other => b.push(other),
    }
}

/// Run the pass.
pub(crate) fn run(p: &Program) -> Program {
    rebuild(p, canonical)
}
