//! Operation counts, for the `stats` report and the op-count targets.
//!
//! Counted like SymPy's `count_ops` on the emitted arithmetic: every `+`/`−` is an add,
//! every `×` a mul, every `÷` a div, every unary `−` a neg, every elementary function
//! (`sin`, `cos`, `powi`, …) a call; a `sin_cos` pair counts as **two** calls (the sine and
//! the cosine), so that pairing never looks cheaper than it is in these counts. Inputs and
//! constants are free. Before [`super::binarize`], n-ary sums and products are counted as the
//! binary operations a naive expansion would need.
//!
//! The SymPy figure beside ours (`tests/data/sympy_cse_ops.json`, `pydy-gen stats`) is
//! counted by the same rule on SymPy's joint `cse` output (`emitted_ops` in
//! `tools/sympy_cse_ops.py`), not by SymPy's `count_ops`, which also counts each `q1(t)` as a
//! call, a rational number as a division, `sqrt` as a division and a power, and `x³` as one
//! power where the emitted code multiplies twice (`count_ops` is kept there as
//! `count_ops`).

use super::{Inst, Program};
use std::fmt;

/// Operation counts of a program (reachable instructions only).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpCounts {
    /// Additions and subtractions.
    pub adds: usize,
    /// Multiplications.
    pub muls: usize,
    /// Divisions.
    pub divs: usize,
    /// Negations.
    pub negs: usize,
    /// Function calls (`sin_cos` counts 2).
    pub calls: usize,
    /// Temporaries: non-leaf values used more than once (the `let`s of the emitted code).
    pub temporaries: usize,
    /// Instructions reachable from the outputs.
    pub instructions: usize,
}

impl OpCounts {
    /// Total arithmetic operations and calls.
    pub fn total(&self) -> usize {
        self.adds + self.muls + self.divs + self.negs + self.calls
    }

    /// Count the reachable part of `p`.
    pub fn of(p: &Program) -> OpCounts {
        let live = super::dce::live(p);
        let uses = p.use_counts();
        let mut c = OpCounts::default();
        for (i, inst) in p.insts.iter().enumerate() {
            if !live[i] {
                continue;
            }
            c.instructions += 1;
            if !inst.is_leaf() && uses[i] > 1 {
                c.temporaries += 1;
            }
            match inst {
                Inst::Input(_) | Inst::Const(_) | Inst::CosOf(_) => {}
                Inst::Sum { constant, terms } => {
                    c.adds += terms.len().saturating_sub(1) + usize::from(constant.0 != 0.0);
                    for (_, k) in terms {
                        if k.0 == -1.0 {
                            c.negs += 1;
                        } else if k.0 != 1.0 {
                            c.muls += 1;
                        }
                    }
                }
                Inst::Prod { coeff, factors } => {
                    c.muls += factors.len().saturating_sub(1);
                    if coeff.0 == -1.0 {
                        c.negs += 1;
                    } else if coeff.0 != 1.0 {
                        c.muls += 1;
                    }
                    for &(_, k) in factors {
                        if k != 1 && k != -1 {
                            c.calls += 1;
                        }
                        if k < 0 {
                            c.divs += 1;
                        }
                    }
                }
                Inst::Add(..) | Inst::Sub(..) => c.adds += 1,
                Inst::Mul(..) => c.muls += 1,
                Inst::Div(..) => c.divs += 1,
                Inst::Neg(_) => c.negs += 1,
                Inst::Powi(..) | Inst::Call(..) | Inst::Call2(..) => c.calls += 1,
                Inst::SinCos(_) => c.calls += 2,
            }
        }
        c
    }
}

impl fmt::Display for OpCounts {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{:>6} ops ({} add, {} mul, {} div, {} neg, {} call), {} temporaries",
            self.total(),
            self.adds,
            self.muls,
            self.divs,
            self.negs,
            self.calls,
            self.temporaries
        )
    }
}

/// The counts after one pass.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PassStats {
    /// The pass's name.
    pub pass: &'static str,
    /// The counts after it.
    pub counts: OpCounts,
}

impl PassStats {
    /// Count `p` after `pass`.
    pub fn new(pass: &'static str, p: &Program) -> PassStats {
        PassStats {
            pass,
            counts: p.op_counts(),
        }
    }
}
