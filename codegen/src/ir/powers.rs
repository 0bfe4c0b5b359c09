//! Small integer powers as multiplications.
//!
//! `x^k` for `2 ≤ |k| ≤ 8` becomes a multiplication chain by repeated squaring
//! (`x² = x·x`, `x³ = x²·x`, `x⁴ = x²·x²`, …), and `x^−k = 1/x^k`. The squares are ordinary
//! values, so [`super::cse`] shares `x²` between `x²`, `x³` and `x⁴`. Larger exponents stay
//! `powi` calls. Note `x·x` is exactly `powi(x, 2)` in IEEE arithmetic; for `k ≥ 3` the
//! results may differ from `powi` in the last bit, and the interpreter runs the same
//! multiplications as the compiled code.

use super::{Builder, Inst, Program, Val, rebuild};

fn pow_mul(b: &mut Builder, x: Val, k: u32) -> Val {
    match k {
        1 => x,
        _ if k % 2 == 0 => {
            let h = pow_mul(b, x, k / 2);
            b.push(Inst::Mul(h, h))
        }
        _ => {
            let h = pow_mul(b, x, k - 1);
            b.push(Inst::Mul(h, x))
        }
    }
}

/// Rewrite one instruction (operands already mapped).
pub(crate) fn rewrite(b: &mut Builder, inst: Inst) -> Val {
    match inst {
        Inst::Powi(x, k) if (2..=8).contains(&k.unsigned_abs()) => {
            let p = pow_mul(b, x, k.unsigned_abs());
            if k < 0 {
                let one = b.constant(1.0);
                b.push(Inst::Div(one, p))
            } else {
                p
            }
        }
        other => b.push(other),
    }
}

/// Run the pass.
pub(crate) fn run(p: &Program) -> Program {
    rebuild(p, rewrite)
}
