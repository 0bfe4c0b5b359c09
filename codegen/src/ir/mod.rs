//! The straight-line IR: one SSA program per generated function.
//!
//! A [`Program`] is a list of instructions ([`Inst`]); instruction `i` defines value `i`
//! ([`Val`]) and refers only to earlier values. Its [`Output`]s are matrices of values. There
//! are no branches, loops or memory: inputs → temporaries → outputs.
//!
//! The pipeline ([`optimize`]) is a sequence of passes, one per (crate-private) file
//! `ir/<pass>.rs`, each documented there:
//!
//! 1. `lower`: the expression DAG (n-ary sums and products, exact coefficients) becomes
//!    n-ary [`Inst::Sum`]/[`Inst::Prod`] instructions, one per DAG node reachable from the
//!    outputs (the DAG's own sharing is kept); the `rhs` program appends an `LDLᵀ` solve.
//! 2. `radicals`: `(√a)^(2k) = a^k` inside products.
//!    `partial_sums`: common partial sums and products: a sum (product) that contains all
//!    terms (factors) of another one is rewritten to reuse it (suffix sums of masses become
//!    an incremental chain).
//!    Then `factor`: common factors pulled out of sums (greedy multivariate Horner), and
//!    `common_args`: what two sums (up to sign) or products have in common, shared.
//!    The Jacobians branch off here: `diff` differentiates the shared n-ary program
//!    (forward mode, one sweep per input over the values that depend on it) and the
//!    derivative program runs the whole pipeline again from step 2.
//! 3. `binarize`: n-ary instructions become binary ones (`+ − × ÷`, `powi`).
//! 4. `fold`: constant folding and the identities `x·1`, `x·0`, `x+0`, `x·(−1) = −x`.
//! 5. `negation`: negations pushed outward and folded into subtractions.
//! 6. `powers`: small integer powers as multiplications.
//! 7. `sin_cos`: `sin a` and `cos a` of the same `a` computed by one `sin_cos`.
//! 8. `cse`: value numbering with commutative operands (`a+b = b+a`); then
//!    `differences`: `y − x` dropped for `−(x − y)` where every use absorbs the sign.
//! 9. `dce`: instructions no output depends on are removed.
//!
//! Every pass rebuilds the program through a `Builder`, which interns instructions, so
//! structurally equal instructions are merged everywhere (CSE is also an invariant of every
//! pass). The interpreter ([`interpret`]) runs any program, before or after any pass; the emitter writes
//! exactly the optimized program, so what the tests check through the interpreter is what
//! gets compiled. A [`Tape`] is a finished program scheduled for fast interpretation (the
//! same values bit for bit), which `CompiledModel` evaluates with.

pub(crate) mod binarize;
mod builder;
pub(crate) mod common_args;
pub(crate) mod cse;
pub(crate) mod dce;
pub(crate) mod diff;
pub(crate) mod differences;
pub(crate) mod factor;
pub(crate) mod fold;
pub(crate) mod interp;
pub(crate) mod lower;
pub(crate) mod negation;
pub(crate) mod partial_sums;
#[cfg(test)]
mod pass_tests;
pub(crate) mod powers;
pub(crate) mod radicals;
pub(crate) mod repeated;
#[cfg(test)]
mod sharing_tests;
pub(crate) mod sin_cos;
mod stats;
pub(crate) mod tape;
pub(crate) mod text;
pub mod verify;

pub(crate) use builder::Builder;
pub use interp::{Args, interpret, interpret_into};
pub use lower::{Lowering, Signature};
pub use stats::{OpCounts, PassStats};
pub use tape::Tape;
pub use text::{TextError, parse};
pub use verify::{Stage, VerifyError};

use crate::expr::hash::FxHashMap;
use crate::expr::{Func, Func2};
use std::hash::{Hash, Hasher};

/// A value: the index of the instruction that defines it.
pub type Val = u32;

/// An `f64` compared and hashed by its bits (the IR never holds NaN).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct F64(pub f64);

impl Eq for F64 {}
impl Hash for F64 {
    fn hash<H: Hasher>(&self, h: &mut H) {
        self.0.to_bits().hash(h);
    }
}

/// A function input.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Var {
    /// Coordinate `q[i]` (`x[i]` in the full forms).
    Q(usize),
    /// Speed `u[i]` (`x[nq + i]` in the full forms).
    U(usize),
    /// Input `r[i]`.
    R(usize),
    /// Time `t`.
    T,
    /// Parameter `p[i]`.
    P(usize),
    /// The vector `v[i]` of `mass_matrix_full_times_jacobian_x`.
    V(usize),
}

/// One instruction; it defines the value with its own index.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Inst {
    /// A function input.
    Input(Var),
    /// A finite constant.
    Const(F64),
    /// `constant + Σ coeff·term` (before `binarize`).
    Sum {
        /// The constant part.
        constant: F64,
        /// `(term, coefficient)` pairs.
        terms: Vec<(Val, F64)>,
    },
    /// `coeff · Π base^exp` (before `binarize`).
    Prod {
        /// The numeric factor.
        coeff: F64,
        /// `(base, exponent)` pairs.
        factors: Vec<(Val, i32)>,
    },
    /// `a + b`
    Add(Val, Val),
    /// `a − b`
    Sub(Val, Val),
    /// `a · b`
    Mul(Val, Val),
    /// `a / b`
    Div(Val, Val),
    /// `−a`
    Neg(Val),
    /// `a^k` for an integer `k` (`powi`).
    Powi(Val, i32),
    /// An elementary function.
    Call(Func, Val),
    /// An elementary function of two arguments.
    Call2(Func2, Val, Val),
    /// `sin a`, computed together with `cos a` by the [`Inst::CosOf`] that must follow it.
    SinCos(Val),
    /// The cosine half of the [`Inst::SinCos`] defining the given value, which is the
    /// instruction right before this one.
    CosOf(Val),
}

impl Inst {
    /// The operands, in order.
    pub fn operands(&self) -> Vec<Val> {
        match self {
            Inst::Input(_) | Inst::Const(_) => Vec::new(),
            Inst::Sum { terms, .. } => terms.iter().map(|t| t.0).collect(),
            Inst::Prod { factors, .. } => factors.iter().map(|f| f.0).collect(),
            Inst::Add(a, b)
            | Inst::Sub(a, b)
            | Inst::Mul(a, b)
            | Inst::Div(a, b)
            | Inst::Call2(_, a, b) => vec![*a, *b],
            Inst::Neg(a) | Inst::Powi(a, _) | Inst::Call(_, a) | Inst::SinCos(a) => vec![*a],
            // The cosine is computed by the SinCos; it depends on it, not on its argument.
            Inst::CosOf(s) => vec![*s],
        }
    }

    /// Call `f` on every operand, in order (what [`Inst::operands`] lists, without
    /// allocating).
    pub fn for_each_operand(&self, mut f: impl FnMut(Val)) {
        match self {
            Inst::Input(_) | Inst::Const(_) => {}
            Inst::Sum { terms, .. } => terms.iter().for_each(|t| f(t.0)),
            Inst::Prod { factors, .. } => factors.iter().for_each(|x| f(x.0)),
            Inst::Add(a, b)
            | Inst::Sub(a, b)
            | Inst::Mul(a, b)
            | Inst::Div(a, b)
            | Inst::Call2(_, a, b) => {
                f(*a);
                f(*b);
            }
            Inst::Neg(a)
            | Inst::Powi(a, _)
            | Inst::Call(_, a)
            | Inst::SinCos(a)
            | Inst::CosOf(a) => f(*a),
        }
    }

    /// The same instruction with every operand mapped by `f`.
    pub fn map(&self, f: impl Fn(Val) -> Val) -> Inst {
        match self {
            Inst::Input(v) => Inst::Input(*v),
            Inst::Const(c) => Inst::Const(*c),
            Inst::Sum { constant, terms } => Inst::Sum {
                constant: *constant,
                terms: terms.iter().map(|&(t, c)| (f(t), c)).collect(),
            },
            Inst::Prod { coeff, factors } => Inst::Prod {
                coeff: *coeff,
                factors: factors.iter().map(|&(b, k)| (f(b), k)).collect(),
            },
            Inst::Add(a, b) => Inst::Add(f(*a), f(*b)),
            Inst::Sub(a, b) => Inst::Sub(f(*a), f(*b)),
            Inst::Mul(a, b) => Inst::Mul(f(*a), f(*b)),
            Inst::Div(a, b) => Inst::Div(f(*a), f(*b)),
            Inst::Neg(a) => Inst::Neg(f(*a)),
            Inst::Powi(a, k) => Inst::Powi(f(*a), *k),
            Inst::Call(g, a) => Inst::Call(*g, f(*a)),
            Inst::Call2(g, a, b) => Inst::Call2(*g, f(*a), f(*b)),
            Inst::SinCos(a) => Inst::SinCos(f(*a)),
            Inst::CosOf(s) => Inst::CosOf(f(*s)),
        }
    }

    /// Is this a leaf the emitter writes in place (an input or a constant)?
    pub fn is_leaf(&self) -> bool {
        matches!(self, Inst::Input(_) | Inst::Const(_))
    }
}

/// A named output matrix, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct Output {
    /// The output's name (for stats and errors).
    pub name: String,
    /// Number of rows.
    pub rows: usize,
    /// Number of columns.
    pub cols: usize,
    /// `rows · cols` values, row-major.
    pub data: Vec<Val>,
}

/// A straight-line SSA program.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Program {
    /// Instructions; instruction `i` defines value `i`.
    pub insts: Vec<Inst>,
    /// The outputs.
    pub outputs: Vec<Output>,
}

impl Program {
    /// How many times each value is used as an operand or an output entry.
    pub fn use_counts(&self) -> Vec<u32> {
        let mut uses = vec![0u32; self.insts.len()];
        for inst in &self.insts {
            inst.for_each_operand(|a| uses[a as usize] += 1);
        }
        for o in &self.outputs {
            for &v in &o.data {
                uses[v as usize] += 1;
            }
        }
        uses
    }

    /// Operation counts of the instructions reachable from the outputs.
    pub fn op_counts(&self) -> OpCounts {
        OpCounts::of(self)
    }

    /// Check the invariants of [`verify`] for an n-ary (any-stage) program.
    pub fn validate(&self) -> Result<(), VerifyError> {
        verify::verify(self, Stage::Nary)
    }
}

/// Rebuild `p` instruction by instruction: `rewrite(builder, inst_with_mapped_operands)`
/// returns the new value of each old one. `SinCos`/`CosOf` pairs are copied as pairs.
pub(crate) fn rebuild(p: &Program, mut rewrite: impl FnMut(&mut Builder, Inst) -> Val) -> Program {
    let mut b = Builder::with_capacity(p.insts.len());
    let mut map: Vec<Val> = Vec::with_capacity(p.insts.len());
    for inst in &p.insts {
        let m = inst.map(|a| map[a as usize]);
        // Two old operands can map to one new value: merged, so that every n-ary
        // instruction a pass sees names each operand once ([`repeated`]).
        let v = match m {
            Inst::SinCos(a) => b.sin_cos(a).0,
            Inst::CosOf(s) => s + 1,
            Inst::Sum {
                constant,
                mut terms,
            } if repeated::has_repeats(&terms) => {
                repeated::merge_terms(&mut terms);
                if terms.is_empty() {
                    b.constant(constant.0)
                } else {
                    rewrite(&mut b, Inst::Sum { constant, terms })
                }
            }
            Inst::Prod { coeff, mut factors } if repeated::has_repeats(&factors) => {
                repeated::merge_factors(&mut factors);
                if factors.is_empty() {
                    b.constant(coeff.0)
                } else {
                    rewrite(&mut b, Inst::Prod { coeff, factors })
                }
            }
            other => rewrite(&mut b, other),
        };
        map.push(v);
    }
    let outputs = remap_outputs(&p.outputs, &map);
    b.finish(outputs)
}

pub(crate) fn remap_outputs(outputs: &[Output], map: &[Val]) -> Vec<Output> {
    outputs
        .iter()
        .map(|o| Output {
            name: o.name.clone(),
            rows: o.rows,
            cols: o.cols,
            data: o.data.iter().map(|&v| map[v as usize]).collect(),
        })
        .collect()
}

/// A pass: a program in, a rewritten program out.
pub(crate) type Pass = fn(&Program) -> Program;

/// The n-ary stage: the passes that share structure before anything is made binary
/// (what [`diff::jacobian`] differentiates).
const NARY: [(&str, Pass); 5] = [
    ("radicals", radicals::run),
    ("partial_sums", partial_sums::run),
    ("factor", factor::run),
    ("common_args", common_args::run),
    ("dce", dce::run),
];

/// The binary stage, after the n-ary one.
const BINARY: [(&str, Pass); 10] = [
    ("linearize", binarize::run),
    ("fold", fold::run),
    ("negation", negation::run),
    ("powers", powers::run),
    ("fold", fold::run),
    ("sin_cos", sin_cos::run),
    ("cse", cse::run),
    ("differences", differences::run),
    // CSE can make the operands of a subtraction equal (`x − x`): fold them away again.
    ("fold", fold::run),
    ("dce", dce::run),
];

/// Sees every intermediate program of the pipeline: the stage's name and the program
/// after it (the tests interpret and validate each one).
pub type Observer<'a> = &'a mut dyn FnMut(&'static str, &Program);

fn run_passes(
    mut p: Program,
    passes: &[(&'static str, Pass)],
    stage: Stage,
    stats: &mut Vec<PassStats>,
    observe: Observer<'_>,
) -> Program {
    for &(name, pass) in passes {
        p = pass(&p);
        verify::verify_if(name, &p, stage);
        observe(name, &p);
        stats.push(PassStats::new(name, &p));
    }
    p
}

/// Run the n-ary stage on a lowered program (statistics start with `first`, the label of
/// the program as given).
pub(crate) fn optimize_nary(
    p: Program,
    first: &'static str,
    observe: Observer<'_>,
) -> (Program, Vec<PassStats>) {
    verify::verify_if(first, &p, Stage::Nary);
    observe(first, &p);
    let mut stats = vec![PassStats::new(first, &p)];
    let p = dce::run(&p);
    verify::verify_if("dce", &p, Stage::Nary);
    observe("dce", &p);
    let p = run_passes(p, &NARY, Stage::Nary, &mut stats, observe);
    (p, stats)
}

/// Run the binary stage on a program from [`optimize_nary`], appending to its statistics.
pub(crate) fn optimize_binary(
    p: Program,
    mut stats: Vec<PassStats>,
    observe: Observer<'_>,
) -> (Program, Vec<PassStats>) {
    let p = run_passes(p, &BINARY, Stage::Binary, &mut stats, observe);
    (p, stats)
}

/// Run the whole pipeline on a lowered program; returns the optimized program and the
/// operation counts after lowering and after each pass.
pub fn optimize(p: Program) -> (Program, Vec<PassStats>) {
    optimize_observed(p, &mut |_, _| {})
}

/// [`optimize`], showing every intermediate program to `observe`.
pub fn optimize_observed(p: Program, observe: Observer<'_>) -> (Program, Vec<PassStats>) {
    let (p, stats) = optimize_nary(p, "lower", observe);
    optimize_binary(p, stats, observe)
}
