//! The IR verifier: the invariants every program between two passes keeps.
//!
//! * SSA order: instruction `i` uses only values `< i`.
//! * `SinCos`/`CosOf` pairing: a `CosOf(s)` sits right after the `SinCos` at `s`, and every
//!   `SinCos` is followed by its `CosOf`.
//! * Constants are finite (the IR never holds NaN or ±∞).
//! * Outputs have `rows · cols` entries, each a defined value.
//! * Stage: after `super::binarize` (the binary stage) no n-ary `Sum`/`Prod` is left.
//! * An n-ary `Sum`/`Prod` names each operand once (`super::repeated`: `factor` and
//!   `partial_sums` rely on it).
//!
//! [`verify`] checks a program and says what is broken, where; [`verify_if`] runs it after a
//! pass when [`enabled`] (as cranelift's `verify_if` does with its `enable_verifier` flag): in
//! debug builds, and with the crate feature `verify-ir`, which the workspace's tests turn on
//! through their dev-dependencies, so the release-built test suite verifies every
//! intermediate program of every model it compiles. The checks are one linear scan, with no
//! hashing (long operand lists are sorted), so they cost little next to any pass.

use super::repeated::has_repeats;
use super::{Inst, Program};
use thiserror::Error;

/// Which stage of the pipeline a program is in: what instructions it may hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Lowered or n-ary (`Sum` and `Prod` allowed).
    Nary,
    /// After `super::binarize`: binary instructions only.
    Binary,
}

/// A broken invariant, naming the instruction or output.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum VerifyError {
    /// An operand that is not defined before its use.
    #[error("instruction {at} uses value {operand} before it is defined")]
    UseBeforeDef {
        /// The instruction.
        at: usize,
        /// The operand.
        operand: u32,
    },
    /// A `CosOf` that does not follow its `SinCos`.
    #[error("CosOf at {0} does not follow its SinCos")]
    LoneCosOf(usize),
    /// A `SinCos` not followed by its `CosOf`.
    #[error("SinCos at {0} is not followed by its CosOf")]
    LoneSinCos(usize),
    /// A constant that is NaN or infinite.
    #[error("constant {value} at {at} is not finite")]
    NotFinite {
        /// The instruction.
        at: usize,
        /// The constant.
        value: f64,
    },
    /// An n-ary instruction in a binary-stage program.
    #[error("instruction {0} is an n-ary Sum/Prod after linearize")]
    NaryAfterLinearize(usize),
    /// An n-ary instruction that names an operand twice.
    #[error("instruction {0} names an operand twice")]
    RepeatedOperand(usize),
    /// An output whose entry count is not `rows · cols`.
    #[error("output {0} has the wrong size")]
    OutputSize(String),
    /// An output entry that is not a defined value.
    #[error("output {0} refers to an undefined value")]
    OutputUndefined(String),
}

/// Is the verifier on after every pass (debug builds, or the `verify-ir` feature)?
pub const fn enabled() -> bool {
    cfg!(any(debug_assertions, feature = "verify-ir"))
}

/// Check every invariant of the module doc on `p`, a program of `stage`.
pub fn verify(p: &Program, stage: Stage) -> Result<(), VerifyError> {
    for (i, inst) in p.insts.iter().enumerate() {
        let mut late = None;
        inst.for_each_operand(|a| {
            if a as usize >= i && late.is_none() {
                late = Some(a);
            }
        });
        if let Some(operand) = late {
            return Err(VerifyError::UseBeforeDef { at: i, operand });
        }
        match inst {
            Inst::CosOf(s)
                if *s as usize + 1 != i || !matches!(p.insts[*s as usize], Inst::SinCos(_)) =>
            {
                return Err(VerifyError::LoneCosOf(i));
            }
            Inst::SinCos(_) if !matches!(p.insts.get(i + 1), Some(Inst::CosOf(s)) if *s as usize == i) =>
            {
                return Err(VerifyError::LoneSinCos(i));
            }
            Inst::Const(c) if !c.0.is_finite() => {
                return Err(VerifyError::NotFinite { at: i, value: c.0 });
            }
            Inst::Sum { .. } | Inst::Prod { .. } if stage == Stage::Binary => {
                return Err(VerifyError::NaryAfterLinearize(i));
            }
            Inst::Sum { terms, .. } if has_repeats(terms) => {
                return Err(VerifyError::RepeatedOperand(i));
            }
            Inst::Prod { factors, .. } if has_repeats(factors) => {
                return Err(VerifyError::RepeatedOperand(i));
            }
            _ => {}
        }
    }
    for o in &p.outputs {
        if o.data.len() != o.rows * o.cols {
            return Err(VerifyError::OutputSize(o.name.clone()));
        }
        if o.data.iter().any(|&v| v as usize >= p.insts.len()) {
            return Err(VerifyError::OutputUndefined(o.name.clone()));
        }
    }
    Ok(())
}

/// Verify `p` after the pass `pass` when the verifier is [`enabled`].
///
/// # Panics
/// If the program breaks an invariant: a pass has a bug, and the message names the pass
/// and what it broke (no model file can cause this).
pub fn verify_if(pass: &str, p: &Program, stage: Stage) {
    if enabled()
        && let Err(e) = verify(p, stage)
    {
        panic!("IR verifier: after pass `{pass}`: {e}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::text::parse;

    fn check(text: &str, stage: Stage) -> Result<(), VerifyError> {
        verify(&parse(text).expect("test program parses"), stage)
    }

    /// Each invariant is detected, and a well-formed program passes in both stages.
    #[test]
    fn each_broken_invariant_is_named() {
        let good = "%0 = input q0\n%1 = sincos %0\n%2 = cosof %1\n%3 = mul %1 %2\nout m 1x1: %3\n";
        assert_eq!(check(good, Stage::Binary), Ok(()));
        assert_eq!(check(good, Stage::Nary), Ok(()));
        let nary = "%0 = input q0\n%1 = sum 1 2*%0\nout m 1x1: %1\n";
        assert_eq!(check(nary, Stage::Nary), Ok(()));
        assert_eq!(
            check(nary, Stage::Binary),
            Err(VerifyError::NaryAfterLinearize(1))
        );
        let mut p = parse(good).unwrap();
        p.insts.swap(1, 2);
        assert_eq!(
            verify(&p, Stage::Binary),
            Err(VerifyError::UseBeforeDef { at: 1, operand: 1 })
        );
        let mut p = parse(good).unwrap();
        p.insts[2] = Inst::Input(crate::ir::Var::T);
        assert_eq!(verify(&p, Stage::Binary), Err(VerifyError::LoneSinCos(1)));
        let mut p = parse(good).unwrap();
        p.insts[1] = Inst::Input(crate::ir::Var::T);
        assert_eq!(verify(&p, Stage::Binary), Err(VerifyError::LoneCosOf(2)));
        let mut p = parse(good).unwrap();
        p.insts[0] = Inst::Const(crate::ir::F64(f64::NAN));
        assert!(matches!(
            verify(&p, Stage::Binary),
            Err(VerifyError::NotFinite { at: 0, .. })
        ));
        let twice = "%0 = input q0\n%1 = input q1\n%2 = prod 1.0 %0^1 %1^1 %0^1\nout m 1x1: %2\n";
        assert_eq!(
            check(twice, Stage::Nary),
            Err(VerifyError::RepeatedOperand(2))
        );
        let twice = "%0 = input q0\n%1 = sum 0.0 1.0*%0 2.0*%0\nout m 1x1: %1\n";
        assert_eq!(
            check(twice, Stage::Nary),
            Err(VerifyError::RepeatedOperand(1))
        );
        let mut p = parse(good).unwrap();
        p.outputs[0].cols = 2;
        assert_eq!(
            verify(&p, Stage::Binary),
            Err(VerifyError::OutputSize("m".into()))
        );
        let mut p = parse(good).unwrap();
        p.outputs[0].data[0] = 9;
        assert_eq!(
            verify(&p, Stage::Binary),
            Err(VerifyError::OutputUndefined("m".into()))
        );
    }

    /// The test suite runs with the verifier on (the `verify-ir` feature, from the
    /// dev-dependencies), even in release builds.
    #[test]
    fn on_in_tests() {
        assert!(enabled());
    }
}
