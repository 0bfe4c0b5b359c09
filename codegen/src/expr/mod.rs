//! The symbolic core: a hash-consed expression DAG with canonical sums and products.
//!
//! Every expression lives in a [`Context`], an arena of [`Node`]s. Building a node first
//! brings it to canonical form, then interns it: structurally equal expressions are the same
//! [`ExprId`], so equality is an integer comparison and shared subexpressions are stored once.
//! The DAG is never expanded into a tree; every pass over it (differentiation, substitution,
//! evaluation, lowering to the IR) is memoized per node.
//!
//! ## Canonical forms
//! * A **sum** is `c₀ + Σ cᵢ·tᵢ` ([`Node::Add`]): exact rational constant and coefficients,
//!   terms `tᵢ` that are neither numbers, sums nor coefficient-carrying products, sorted by id,
//!   like terms merged, zero coefficients dropped. Nested sums are flattened.
//! * A **product** is `c · Π bᵢ^eᵢ` ([`Node::Mul`]): bases sorted by id, equal bases merged by
//!   adding exponents, zero exponents dropped; integer powers are products with one factor.
//!   A number times a sum is distributed (`2(a + b) = 2a + 2b`), as SymPy does.
//! * Cheap identities at construction: `x + 0`, `x·1`, `x·0`, numeric folding,
//!   `sin(−x) = −sin x`, `cos(−x) = cos x`, `tan(−x) = −tan x`, `sin 0 = 0`, `cos 0 = 1`,
//!   `exp 0 = 1`, `log 1 = 0`; for `abs`, `sign`, `heaviside`, `min`, `max` see
//!   `nonsmooth.rs` (exact values at numbers, parity, sorted `min`/`max` arguments).
//!
//! Orders depend on ids, so a canonical form is unique within one context (two ways of
//! writing the same sum or product give the same id), and building the same expressions in
//! the same order gives the same ids: everything downstream is deterministic.
//!
//! ## Errors
//! Rational arithmetic is checked. Constructors return [`ExprId`] for ergonomics; an overflow
//! or a division by zero poisons the result ([`Node::Poison`], which absorbs every operation)
//! and records the first error in the context. Every fallible entry point downstream
//! (Kane's method, lowering, emission) calls [`Context::check`] and returns the error.

mod arith;
mod calculus;
mod eval;
mod func;
pub mod hash;
mod matrix;
mod nonsmooth;
pub(crate) mod nonsmooth_f64;
mod print;
pub(crate) mod rational;
mod walk;

pub use eval::{Evaluator, MissingValue};
pub use func::{Func, Func2};
pub use matrix::Matrix;
pub use print::{SharedPrint, Style};
pub use rational::Rational;

use hash::FxHashMap;
use std::fmt;

/// An interned expression: an index into a [`Context`].
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct ExprId(u32);

impl ExprId {
    /// The arena index.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A named symbol: a constant parameter or a function of time.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct SymId(u32);

impl SymId {
    /// The symbol-table index.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// One node of the DAG, always in canonical form (see the module docs).
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub enum Node {
    /// An exact rational number.
    Num(Rational),
    /// A constant symbol (a parameter such as `g` or `m0`).
    Sym(SymId),
    /// The `order`-th time derivative of a dynamic symbol (`q0(t)`, `q0'(t)`, …).
    Dyn {
        /// The dynamic symbol.
        sym: SymId,
        /// Derivative order, 0 for the symbol itself.
        order: u32,
    },
    /// The independent variable `t`.
    Time,
    /// `constant + Σ coeff·term`, terms sorted by id.
    Add {
        /// The numeric part.
        constant: Rational,
        /// `(term, coefficient)` pairs.
        terms: Box<[(ExprId, Rational)]>,
    },
    /// `coeff · Π base^exp`, bases sorted by id.
    Mul {
        /// The numeric part.
        coeff: Rational,
        /// `(base, exponent)` pairs.
        factors: Box<[(ExprId, i32)]>,
    },
    /// An elementary function of one argument.
    Fun(Func, ExprId),
    /// An elementary function of two arguments.
    Fun2(Func2, ExprId, ExprId),
    /// The result of a failed operation (see [`Context::check`]).
    Poison,
}

/// Errors of the symbolic core.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ExprError {
    /// Exact rational arithmetic overflowed 128 bits.
    #[error("rational arithmetic overflowed 128 bits while building {0}")]
    Overflow(&'static str),
    /// An exact division by zero.
    #[error("division by zero while building {0}")]
    DivisionByZero(&'static str),
    /// A symbol name was reused with a different kind.
    #[error("symbol `{0}` is already defined as a {1} symbol")]
    SymbolKind(String, &'static str),
    /// An exponent overflowed `i32`.
    #[error("exponent overflow while building a power")]
    ExponentOverflow,
    /// Differentiation variable is not a symbol.
    #[error("can only differentiate with respect to a symbol or a dynamic symbol")]
    NotAVariable,
}

/// What kind of symbol a name denotes.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum SymbolKind {
    /// A constant (parameter).
    Constant,
    /// A function of time.
    Dynamic,
}

#[derive(Clone, Debug)]
struct SymbolInfo {
    name: String,
    kind: SymbolKind,
}

/// The arena that owns every node, the symbol table and the memo tables of the passes.
#[derive(Default)]
pub struct Context {
    nodes: Vec<Node>,
    /// Per node: a 64-bit Bloom filter of the variables it contains (see [`Context::mask`]).
    masks: Vec<u64>,
    intern: FxHashMap<Node, ExprId>,
    symbols: Vec<SymbolInfo>,
    symbol_names: FxHashMap<String, SymId>,
    error: Option<ExprError>,
    pub(crate) diff_memo: FxHashMap<(ExprId, ExprId), ExprId>,
    pub(crate) dt_memo: FxHashMap<ExprId, ExprId>,
}

/// Bit of a mask that says "depends on time" (contains `t` or a dynamic symbol).
const TIME_BIT: u64 = 1 << 63;

impl fmt::Debug for Context {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Context")
            .field("nodes", &self.nodes.len())
            .field("symbols", &self.symbols.len())
            .finish()
    }
}

/// The pieces of a term in a sum: `coefficient · monomial`.
fn split_coeff(ctx: &Context, e: ExprId) -> (Rational, ExprId) {
    if let Node::Mul { coeff, factors } = ctx.node(e) {
        if !coeff.is_one() {
            // The monomial without its coefficient was interned when `e` was built.
            let key = Node::Mul {
                coeff: Rational::ONE,
                factors: factors.clone(),
            };
            let mono = if factors.len() == 1 && factors[0].1 == 1 {
                factors[0].0
            } else {
                *ctx.intern
                    .get(&key)
                    .expect("monomial interned with its product")
            };
            return (*coeff, mono);
        }
    }
    (Rational::ONE, e)
}

impl Context {
    /// An empty context with the constants 0, 1 and −1 interned first.
    pub fn new() -> Context {
        let mut c = Context::default();
        c.intern_node(Node::Num(Rational::ZERO));
        c.intern_node(Node::Num(Rational::ONE));
        c.intern_node(Node::Num(Rational::MINUS_ONE));
        c
    }

    /// The node behind an id.
    #[inline]
    pub fn node(&self, e: ExprId) -> &Node {
        &self.nodes[e.index()]
    }

    /// Number of interned nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the context holds no nodes (never true after [`Context::new`]).
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The first error recorded by a constructor, if any (see the module docs).
    pub fn check(&self) -> Result<(), ExprError> {
        match &self.error {
            Some(e) => Err(e.clone()),
            None => Ok(()),
        }
    }

    /// Bloom filter of the variables in `e`: bit `h(v) mod 63` for every symbol `v` it
    /// contains, and bit 63 when it depends on time. `mask(e) & mask(v) == 0` proves that
    /// `e` does not contain `v`.
    #[inline]
    pub fn mask(&self, e: ExprId) -> u64 {
        self.masks[e.index()]
    }

    /// Does `e` depend on time (contain `t` or a dynamic symbol)?
    pub fn depends_on_time(&self, e: ExprId) -> bool {
        self.mask(e) & TIME_BIT != 0
    }

    fn intern_node(&mut self, n: Node) -> ExprId {
        if let Some(&id) = self.intern.get(&n) {
            return id;
        }
        let mask = match &n {
            Node::Num(_) | Node::Poison => 0,
            Node::Sym(s) => 1u64 << (s.0 as u64 * 0x9E37 % 63),
            Node::Dyn { sym, order } => {
                (1u64 << ((sym.0 as u64 * 0x9E37 + *order as u64 * 7919) % 63)) | TIME_BIT
            }
            Node::Time => TIME_BIT,
            Node::Add { terms, .. } => terms.iter().fold(0, |m, (t, _)| m | self.mask(*t)),
            Node::Mul { factors, .. } => factors.iter().fold(0, |m, (b, _)| m | self.mask(*b)),
            Node::Fun(_, a) => self.mask(*a),
            Node::Fun2(_, a, b) => self.mask(*a) | self.mask(*b),
        };
        let id = ExprId(u32::try_from(self.nodes.len()).expect("more than 2^32 nodes"));
        self.nodes.push(n.clone());
        self.masks.push(mask);
        self.intern.insert(n, id);
        id
    }

    /// Forget the first error (after a speculative construction whose result is dropped,
    /// e.g. the order-n recursion of a model it does not apply to).
    pub(crate) fn clear_error(&mut self) {
        self.error = None;
    }

    fn poison(&mut self, err: ExprError) -> ExprId {
        if self.error.is_none() {
            self.error = Some(err);
        }
        self.intern_node(Node::Poison)
    }

    fn is_poison(&self, e: ExprId) -> bool {
        matches!(self.node(e), Node::Poison)
    }

    // ----- atoms ---------------------------------------------------------------------------

    /// The exact rational `r`.
    pub fn num(&mut self, r: Rational) -> ExprId {
        self.intern_node(Node::Num(r))
    }

    /// The integer `n`.
    pub fn int(&mut self, n: i64) -> ExprId {
        self.num(Rational::int(n as i128))
    }

    /// `num / den`.
    pub fn rational(&mut self, num: i64, den: i64) -> ExprId {
        match Rational::new(num as i128, den as i128) {
            Ok(r) => self.num(r),
            Err(_) => self.poison(ExprError::DivisionByZero("a rational")),
        }
    }

    /// 0.
    pub fn zero(&self) -> ExprId {
        ExprId(0)
    }

    /// 1.
    pub fn one(&self) -> ExprId {
        ExprId(1)
    }

    /// The independent variable `t`.
    pub fn time(&mut self) -> ExprId {
        self.intern_node(Node::Time)
    }

    fn symbol_of_kind(&mut self, name: &str, kind: SymbolKind) -> Result<SymId, ExprError> {
        if let Some(&s) = self.symbol_names.get(name) {
            let info = &self.symbols[s.index()];
            if info.kind != kind {
                let k = match info.kind {
                    SymbolKind::Constant => "constant",
                    SymbolKind::Dynamic => "dynamic",
                };
                return Err(ExprError::SymbolKind(name.to_string(), k));
            }
            return Ok(s);
        }
        let s = SymId(self.symbols.len() as u32);
        self.symbols.push(SymbolInfo {
            name: name.to_string(),
            kind,
        });
        self.symbol_names.insert(name.to_string(), s);
        Ok(s)
    }

    /// The constant symbol `name` (the same id every time it is asked for).
    pub fn symbol(&mut self, name: &str) -> Result<ExprId, ExprError> {
        let s = self.symbol_of_kind(name, SymbolKind::Constant)?;
        Ok(self.intern_node(Node::Sym(s)))
    }

    /// The dynamic symbol `name(t)` (SymPy's `dynamicsymbols`).
    pub fn dynamic_symbol(&mut self, name: &str) -> Result<ExprId, ExprError> {
        let s = self.symbol_of_kind(name, SymbolKind::Dynamic)?;
        Ok(self.intern_node(Node::Dyn { sym: s, order: 0 }))
    }

    /// The `order`-th time derivative of the dynamic symbol `sym`.
    pub fn dyn_derivative(&mut self, sym: SymId, order: u32) -> ExprId {
        self.intern_node(Node::Dyn { sym, order })
    }

    /// A symbol's name.
    pub fn symbol_name(&self, s: SymId) -> &str {
        &self.symbols[s.index()].name
    }

    /// A symbol's kind.
    pub fn symbol_kind(&self, s: SymId) -> SymbolKind {
        self.symbols[s.index()].kind
    }

    /// Look up a symbol by name.
    pub fn lookup_symbol(&self, name: &str) -> Option<SymId> {
        self.symbol_names.get(name).copied()
    }

    /// The number `r` if `e` is a number.
    pub fn as_num(&self, e: ExprId) -> Option<Rational> {
        match self.node(e) {
            Node::Num(r) => Some(*r),
            _ => None,
        }
    }

    /// The numeric coefficient of `e`: `c` for a number or a product `c·Π…`, else 1.
    pub fn coefficient(&self, e: ExprId) -> Rational {
        match self.node(e) {
            Node::Num(r) => *r,
            Node::Mul { coeff, .. } => *coeff,
            _ => Rational::ONE,
        }
    }

    /// Is `e` the number zero?
    pub fn is_zero(&self, e: ExprId) -> bool {
        e == self.zero()
    }
}

#[cfg(test)]
mod tests;
