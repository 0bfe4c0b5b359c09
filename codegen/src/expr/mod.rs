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
//!   `exp 0 = 1`, `log 1 = 0`.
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

mod calculus;
mod eval;
pub mod hash;
mod matrix;
mod print;
pub mod rational;

pub use eval::{Evaluator, MissingValue};
pub use matrix::Matrix;
pub use print::Style;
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

/// Elementary functions of one argument.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub enum Func {
    /// `sin x`
    Sin,
    /// `cos x`
    Cos,
    /// `tan x`
    Tan,
    /// `exp x`
    Exp,
    /// natural logarithm
    Log,
    /// principal square root
    Sqrt,
    /// `arcsin x` (principal value)
    Asin,
    /// `arccos x` (principal value)
    Acos,
    /// `arctan x` (principal value)
    Atan,
    /// `sinh x`
    Sinh,
    /// `cosh x`
    Cosh,
    /// `tanh x`
    Tanh,
}

/// Elementary functions of two arguments.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub enum Func2 {
    /// `atan2(y, x)`: the angle of the point `(x, y)`, in `(−π, π]`.
    Atan2,
}

impl Func2 {
    /// The SymPy / Rust name.
    pub fn name(self) -> &'static str {
        match self {
            Func2::Atan2 => "atan2",
        }
    }

    /// The value at `(a, b)`, as the emitted code computes it (`a.atan2(b)`).
    pub fn eval(self, a: f64, b: f64) -> f64 {
        match self {
            Func2::Atan2 => a.atan2(b),
        }
    }
}

impl Func {
    /// The SymPy / Rust name (`sin`, `cos`, …; `log` is the natural logarithm).
    pub fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Exp => "exp",
            Func::Log => "log",
            Func::Sqrt => "sqrt",
            Func::Asin => "asin",
            Func::Acos => "acos",
            Func::Atan => "atan",
            Func::Sinh => "sinh",
            Func::Cosh => "cosh",
            Func::Tanh => "tanh",
        }
    }

    /// The value at `x`, computed as the emitted code computes it (`f64` methods of std).
    pub fn eval(self, x: f64) -> f64 {
        match self {
            Func::Sin => x.sin(),
            Func::Cos => x.cos(),
            Func::Tan => x.tan(),
            Func::Exp => x.exp(),
            Func::Log => x.ln(),
            Func::Sqrt => x.sqrt(),
            Func::Asin => x.asin(),
            Func::Acos => x.acos(),
            Func::Atan => x.atan(),
            Func::Sinh => x.sinh(),
            Func::Cosh => x.cosh(),
            Func::Tanh => x.tanh(),
        }
    }

    /// The name of the `f64` method (and of the `libm` function) that computes it.
    pub fn rust_name(self) -> &'static str {
        match self {
            Func::Log => "ln",
            other => other.name(),
        }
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

    // ----- sums ----------------------------------------------------------------------------

    /// `a + b`.
    pub fn add(&mut self, a: ExprId, b: ExprId) -> ExprId {
        if self.is_zero(a) {
            return b;
        }
        if self.is_zero(b) {
            return a;
        }
        self.sum([a, b])
    }

    /// `a − b`.
    pub fn sub(&mut self, a: ExprId, b: ExprId) -> ExprId {
        let nb = self.neg(b);
        self.add(a, nb)
    }

    /// `−a`.
    pub fn neg(&mut self, a: ExprId) -> ExprId {
        self.scale(a, Rational::MINUS_ONE)
    }

    /// `c · a` for a rational `c`.
    pub fn scale(&mut self, a: ExprId, c: Rational) -> ExprId {
        if c.is_one() {
            return a;
        }
        let k = self.num(c);
        self.mul(k, a)
    }

    /// `Σ items`, canonical.
    pub fn sum<I: IntoIterator<Item = ExprId>>(&mut self, items: I) -> ExprId {
        let mut constant = Rational::ZERO;
        let mut terms: Vec<(ExprId, Rational)> = Vec::new();
        for e in items {
            match self.node(e) {
                Node::Poison => return e,
                Node::Num(r) => match constant.checked_add(*r) {
                    Ok(c) => constant = c,
                    Err(_) => return self.poison(ExprError::Overflow("a sum")),
                },
                Node::Add {
                    constant: c,
                    terms: ts,
                } => {
                    match constant.checked_add(*c) {
                        Ok(c) => constant = c,
                        Err(_) => return self.poison(ExprError::Overflow("a sum")),
                    }
                    terms.extend_from_slice(ts);
                }
                _ => {
                    let (c, m) = split_coeff(self, e);
                    terms.push((m, c));
                }
            }
        }
        self.sum_from_terms(constant, terms)
    }

    /// Canonical sum from `constant + Σ cᵢ·tᵢ` where the `tᵢ` are monomials (coefficient 1,
    /// not numbers, not sums). Sorts, merges like terms and drops zeros.
    fn sum_from_terms(&mut self, constant: Rational, mut terms: Vec<(ExprId, Rational)>) -> ExprId {
        terms.sort_unstable_by_key(|t| t.0);
        let mut merged: Vec<(ExprId, Rational)> = Vec::with_capacity(terms.len());
        for (t, c) in terms {
            match merged.last_mut() {
                Some(last) if last.0 == t => match last.1.checked_add(c) {
                    Ok(s) => last.1 = s,
                    Err(_) => return self.poison(ExprError::Overflow("a sum")),
                },
                _ => merged.push((t, c)),
            }
        }
        merged.retain(|(_, c)| !c.is_zero());
        match (merged.len(), constant.is_zero()) {
            (0, _) => self.num(constant),
            (1, true) => {
                let (t, c) = merged[0];
                self.mul_monomial(t, c)
            }
            _ => self.intern_node(Node::Add {
                constant,
                terms: merged.into_boxed_slice(),
            }),
        }
    }

    /// `c · m` for a monomial `m` (coefficient 1): a product node carrying `c`.
    fn mul_monomial(&mut self, m: ExprId, c: Rational) -> ExprId {
        if c.is_one() {
            return m;
        }
        let factors: Box<[(ExprId, i32)]> = match self.node(m) {
            Node::Mul { factors, .. } => factors.clone(),
            _ => Box::new([(m, 1)]),
        };
        self.intern_node(Node::Mul { coeff: c, factors })
    }

    // ----- products ------------------------------------------------------------------------

    /// `a · b`.
    pub fn mul(&mut self, a: ExprId, b: ExprId) -> ExprId {
        if a == self.one() {
            return b;
        }
        if b == self.one() {
            return a;
        }
        self.product([a, b])
    }

    /// `a / b`.
    pub fn div(&mut self, a: ExprId, b: ExprId) -> ExprId {
        let ib = self.pow(b, -1);
        self.mul(a, ib)
    }

    /// `Π items`, canonical.
    pub fn product<I: IntoIterator<Item = ExprId>>(&mut self, items: I) -> ExprId {
        let mut coeff = Rational::ONE;
        let mut factors: Vec<(ExprId, i32)> = Vec::new();
        for e in items {
            match self.node(e) {
                Node::Poison => return e,
                Node::Num(r) => match coeff.checked_mul(*r) {
                    Ok(c) => coeff = c,
                    Err(_) => return self.poison(ExprError::Overflow("a product")),
                },
                Node::Mul {
                    coeff: c,
                    factors: fs,
                } => {
                    match coeff.checked_mul(*c) {
                        Ok(k) => coeff = k,
                        Err(_) => return self.poison(ExprError::Overflow("a product")),
                    }
                    factors.extend_from_slice(fs);
                }
                _ => factors.push((e, 1)),
            }
        }
        self.product_from_factors(coeff, factors)
    }

    fn product_from_factors(&mut self, coeff: Rational, mut factors: Vec<(ExprId, i32)>) -> ExprId {
        if coeff.is_zero() {
            return self.zero();
        }
        // Sum factors are made primitive (first term's coefficient 1) with their content
        // moved into the coefficient, so that (−x − y)·z and −1·(x + y)·z, or (2x + 2y)·z and
        // 2·(x + y)·z, are one node whatever the grouping.
        let mut coeff = coeff;
        for f in factors.iter_mut() {
            let Node::Add { constant, terms } = self.node(f.0) else {
                continue;
            };
            let content = terms[0].1;
            if content.is_one() {
                continue;
            }
            let (constant, terms) = (*constant, terms.clone());
            let Ok(inv) = content.recip() else {
                return self.poison(ExprError::DivisionByZero("a product"));
            };
            let Ok(k) = constant.checked_mul(inv) else {
                return self.poison(ExprError::Overflow("a product"));
            };
            let mut scaled = Vec::with_capacity(terms.len());
            for &(t, c) in terms.iter() {
                match c.checked_mul(inv) {
                    Ok(x) => scaled.push((t, x)),
                    Err(_) => return self.poison(ExprError::Overflow("a product")),
                }
            }
            let prim = self.sum_from_terms(k, scaled);
            match content.pow(f.1).and_then(|p| coeff.checked_mul(p)) {
                Ok(c) => coeff = c,
                Err(_) => return self.poison(ExprError::Overflow("a product")),
            }
            *f = (prim, f.1);
        }
        factors.sort_unstable_by_key(|f| f.0);
        let mut merged: Vec<(ExprId, i32)> = Vec::with_capacity(factors.len());
        for (b, e) in factors {
            match merged.last_mut() {
                Some(last) if last.0 == b => match last.1.checked_add(e) {
                    Some(s) => last.1 = s,
                    None => return self.poison(ExprError::ExponentOverflow),
                },
                _ => merged.push((b, e)),
            }
        }
        merged.retain(|&(_, e)| e != 0);
        if merged.is_empty() {
            return self.num(coeff);
        }
        if merged.len() == 1 && merged[0].1 == 1 {
            let b = merged[0].0;
            if coeff.is_one() {
                return b;
            }
            // A number times a sum is distributed.
            if let Node::Add { constant, terms } = self.node(b) {
                let (constant, terms) = (*constant, terms.clone());
                let Ok(k) = constant.checked_mul(coeff) else {
                    return self.poison(ExprError::Overflow("a product"));
                };
                let mut scaled = Vec::with_capacity(terms.len());
                for &(t, c) in terms.iter() {
                    match c.checked_mul(coeff) {
                        Ok(s) => scaled.push((t, s)),
                        Err(_) => return self.poison(ExprError::Overflow("a product")),
                    }
                }
                return self.sum_from_terms(k, scaled);
            }
        }
        let factors = merged.into_boxed_slice();
        if !(coeff.is_one() || factors.len() == 1 && factors[0].1 == 1) {
            // Make sure the coefficient-free monomial exists, so sums can split terms.
            self.intern_node(Node::Mul {
                coeff: Rational::ONE,
                factors: factors.clone(),
            });
        }
        self.intern_node(Node::Mul { coeff, factors })
    }

    /// `a^e` for an integer exponent.
    pub fn pow(&mut self, a: ExprId, e: i32) -> ExprId {
        if e == 1 {
            return a;
        }
        match self.node(a).clone() {
            Node::Poison => a,
            Node::Num(r) => {
                if r.is_zero() && e < 0 {
                    return self.poison(ExprError::DivisionByZero("a power"));
                }
                match r.pow(e) {
                    Ok(v) => self.num(v),
                    Err(_) => self.poison(ExprError::Overflow("a power")),
                }
            }
            Node::Mul { coeff, factors } => {
                let Ok(c) = coeff.pow(e) else {
                    return self.poison(ExprError::Overflow("a power"));
                };
                let mut fs = Vec::with_capacity(factors.len());
                for &(b, k) in factors.iter() {
                    match k.checked_mul(e) {
                        Some(p) => fs.push((b, p)),
                        None => return self.poison(ExprError::ExponentOverflow),
                    }
                }
                self.product_from_factors(c, fs)
            }
            _ => self.product_from_factors(Rational::ONE, vec![(a, e)]),
        }
    }

    // ----- functions -----------------------------------------------------------------------

    /// Is `e` in "negative form"? Exactly one of `e` and `−e` is, for any `e ≠ 0`: a number
    /// or product with a negative coefficient; a sum with more negative than positive
    /// coefficients (the constant included), ties broken by its first term.
    pub fn is_negative_form(&self, e: ExprId) -> bool {
        match self.node(e) {
            Node::Num(r) => r.is_negative(),
            Node::Mul { coeff, .. } => coeff.is_negative(),
            Node::Add { constant, terms } => {
                let mut balance: i64 = 0;
                for c in terms.iter().map(|t| t.1).chain(Some(*constant)) {
                    if c.is_negative() {
                        balance += 1;
                    } else if !c.is_zero() {
                        balance -= 1;
                    }
                }
                balance > 0 || (balance == 0 && terms[0].1.is_negative())
            }
            _ => false,
        }
    }

    /// `f(a)` with the identities of the module docs applied.
    pub fn fun(&mut self, f: Func, a: ExprId) -> ExprId {
        if self.is_poison(a) {
            return a;
        }
        if let Some(r) = self.as_num(a) {
            if r.is_zero() {
                return match f {
                    Func::Sin
                    | Func::Tan
                    | Func::Sqrt
                    | Func::Asin
                    | Func::Atan
                    | Func::Sinh
                    | Func::Tanh => self.zero(),
                    Func::Cos | Func::Exp | Func::Cosh => self.one(),
                    Func::Log => self.poison(ExprError::DivisionByZero("log(0)")),
                    Func::Acos => {
                        let pi = self.pi();
                        let half = self.rational(1, 2);
                        self.mul(half, pi)
                    }
                };
            }
            if r.is_one() && matches!(f, Func::Log) {
                return self.zero();
            }
            if r.is_one() && matches!(f, Func::Sqrt) {
                return self.one();
            }
        }
        // Odd functions pull the sign out, even ones drop it.
        let odd = matches!(
            f,
            Func::Sin | Func::Tan | Func::Asin | Func::Atan | Func::Sinh | Func::Tanh
        );
        let even = matches!(f, Func::Cos | Func::Cosh);
        if (odd || even) && self.is_negative_form(a) {
            let na = self.neg(a);
            let v = self.intern_node(Node::Fun(f, na));
            return if even { v } else { self.neg(v) };
        }
        self.intern_node(Node::Fun(f, a))
    }

    /// `f(a, b)` (no simplification beyond poison propagation).
    pub fn fun2(&mut self, f: Func2, a: ExprId, b: ExprId) -> ExprId {
        if self.is_poison(a) {
            return a;
        }
        if self.is_poison(b) {
            return b;
        }
        self.intern_node(Node::Fun2(f, a, b))
    }

    /// `atan2(y, x)`.
    pub fn atan2(&mut self, y: ExprId, x: ExprId) -> ExprId {
        self.fun2(Func2::Atan2, y, x)
    }

    /// `π`, as the node `acos(−1)` (numbers are exact rationals, so π is a function value;
    /// the printers write it as `pi`, and the IR folds it to the nearest `f64`).
    pub fn pi(&mut self) -> ExprId {
        let m1 = self.int(-1);
        self.intern_node(Node::Fun(Func::Acos, m1))
    }

    /// Is `e` the node [`Context::pi`] builds?
    pub fn is_pi(&self, e: ExprId) -> bool {
        matches!(self.node(e), Node::Fun(Func::Acos, a) if self.as_num(*a).is_some_and(|r| r == Rational::int(-1)))
    }

    /// `sin a`.
    pub fn sin(&mut self, a: ExprId) -> ExprId {
        self.fun(Func::Sin, a)
    }
    /// `cos a`.
    pub fn cos(&mut self, a: ExprId) -> ExprId {
        self.fun(Func::Cos, a)
    }
    /// `tan a`.
    pub fn tan(&mut self, a: ExprId) -> ExprId {
        self.fun(Func::Tan, a)
    }
    /// `exp a`.
    pub fn exp(&mut self, a: ExprId) -> ExprId {
        self.fun(Func::Exp, a)
    }
    /// `log a` (natural).
    pub fn log(&mut self, a: ExprId) -> ExprId {
        self.fun(Func::Log, a)
    }
    /// `sqrt a`.
    pub fn sqrt(&mut self, a: ExprId) -> ExprId {
        self.fun(Func::Sqrt, a)
    }

    // ----- structure -----------------------------------------------------------------------

    /// The direct children of `e`.
    pub fn children(&self, e: ExprId) -> Vec<ExprId> {
        match self.node(e) {
            Node::Add { terms, .. } => terms.iter().map(|t| t.0).collect(),
            Node::Mul { factors, .. } => factors.iter().map(|f| f.0).collect(),
            Node::Fun(_, a) => vec![*a],
            Node::Fun2(_, a, b) => vec![*a, *b],
            _ => Vec::new(),
        }
    }

    /// Every node reachable from `roots`, children before parents (a topological order),
    /// each once.
    pub fn topo_order(&self, roots: &[ExprId]) -> Vec<ExprId> {
        self.topo_order_where(roots, |_| true)
    }

    /// [`Context::topo_order`] of the nodes `visit` accepts: a node it refuses is neither
    /// listed nor looked into, so the walk costs only what it lists (and the refused nodes
    /// at its border). Memoized passes refuse what they have already done.
    pub fn topo_order_where(
        &self,
        roots: &[ExprId],
        visit: impl Fn(ExprId) -> bool,
    ) -> Vec<ExprId> {
        // A hash set, not a bitmap over the arena: this is called for many small
        // subexpressions of a large arena, and must cost what it visits.
        let mut seen: hash::FxHashSet<ExprId> = hash::FxHashSet::default();
        let mut order = Vec::new();
        let mut stack: Vec<(ExprId, bool)> = roots.iter().rev().map(|&r| (r, false)).collect();
        while let Some((e, expanded)) = stack.pop() {
            if expanded {
                order.push(e);
                continue;
            }
            if !seen.insert(e) || !visit(e) {
                continue;
            }
            stack.push((e, true));
            let before = stack.len();
            match self.node(e) {
                Node::Add { terms, .. } => stack.extend(terms.iter().map(|t| (t.0, false))),
                Node::Mul { factors, .. } => stack.extend(factors.iter().map(|f| (f.0, false))),
                Node::Fun(_, a) => stack.push((*a, false)),
                Node::Fun2(_, a, b) => stack.extend([(*a, false), (*b, false)]),
                _ => {}
            }
            stack[before..].reverse();
        }
        order
    }

    /// Number of distinct nodes reachable from `roots` (the DAG size).
    pub fn dag_size(&self, roots: &[ExprId]) -> usize {
        self.topo_order(roots).len()
    }

    /// Substitute: replace every occurrence of a key of `map` by its value (simultaneously),
    /// rebuilding canonical forms. Memoized over the DAG.
    pub fn subs(&mut self, e: ExprId, map: &FxHashMap<ExprId, ExprId>) -> ExprId {
        let mut memo = FxHashMap::default();
        self.subs_memo(e, map, &mut memo)
    }

    /// [`Context::subs`] on several roots with one shared memo.
    pub fn subs_many(&mut self, es: &[ExprId], map: &FxHashMap<ExprId, ExprId>) -> Vec<ExprId> {
        let mut memo = FxHashMap::default();
        es.iter()
            .map(|&e| self.subs_memo(e, map, &mut memo))
            .collect()
    }

    fn subs_memo(
        &mut self,
        root: ExprId,
        map: &FxHashMap<ExprId, ExprId>,
        memo: &mut FxHashMap<ExprId, ExprId>,
    ) -> ExprId {
        let keys_mask = map.keys().fold(0u64, |m, k| m | self.mask(*k));
        let order = self.topo_order(&[root]);
        for e in order {
            if memo.contains_key(&e) {
                continue;
            }
            let r = if let Some(&v) = map.get(&e) {
                v
            } else if self.mask(e) & keys_mask == 0 {
                e
            } else {
                self.rebuild(e, |c| memo[&c])
            };
            memo.insert(e, r);
        }
        memo[&root]
    }

    /// Rebuild `e` with each child replaced by `f(child)`.
    pub(crate) fn rebuild(&mut self, e: ExprId, f: impl Fn(ExprId) -> ExprId) -> ExprId {
        match self.node(e).clone() {
            Node::Add { constant, terms } => {
                let mut items = Vec::with_capacity(terms.len() + 1);
                let k = self.num(constant);
                items.push(k);
                for &(t, c) in terms.iter() {
                    let nt = f(t);
                    let s = self.scale(nt, c);
                    items.push(s);
                }
                self.sum(items)
            }
            Node::Mul { coeff, factors } => {
                let mut items = Vec::with_capacity(factors.len() + 1);
                items.push(self.num(coeff));
                for &(b, k) in factors.iter() {
                    let nb = f(b);
                    let p = self.pow(nb, k);
                    items.push(p);
                }
                self.product(items)
            }
            Node::Fun(func, a) => {
                let na = f(a);
                self.fun(func, na)
            }
            Node::Fun2(func, a, b) => {
                let na = f(a);
                let nb = f(b);
                self.fun2(func, na, nb)
            }
            _ => e,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sums_are_canonical() {
        let mut c = Context::new();
        let x = c.symbol("x").unwrap();
        let y = c.symbol("y").unwrap();
        let z = c.symbol("z").unwrap();
        let xy = c.add(x, y);
        let a = c.add(xy, z);
        let yz = c.add(y, z);
        let b = c.add(x, yz);
        let zx = c.add(z, x);
        let d = c.add(zx, y);
        assert_eq!(a, b);
        assert_eq!(a, d);
        // x + x = 2x, x - x = 0
        let xx = c.add(x, x);
        let two = c.int(2);
        let tx = c.mul(two, x);
        assert_eq!(xx, tx);
        let z0 = c.sub(x, x);
        assert!(c.is_zero(z0));
    }

    #[test]
    fn products_are_canonical_and_distribute_numbers() {
        let mut c = Context::new();
        let x = c.symbol("x").unwrap();
        let y = c.symbol("y").unwrap();
        let xy = c.mul(x, y);
        let yx = c.mul(y, x);
        assert_eq!(xy, yx);
        let x2 = c.mul(x, x);
        let p2 = c.pow(x, 2);
        assert_eq!(x2, p2);
        let inv = c.pow(x, -1);
        let xi = c.mul(x, inv);
        assert_eq!(xi, c.one());
        let s = c.add(x, y);
        let three = c.int(3);
        let t = c.mul(three, s);
        let t3x = c.mul(three, x);
        let t3y = c.mul(three, y);
        let t3 = c.add(t3x, t3y);
        assert_eq!(t, t3);
        let zero = c.zero();
        let zs = c.mul(zero, s);
        assert!(c.is_zero(zs));
    }

    #[test]
    fn trig_parity() {
        let mut c = Context::new();
        let x = c.symbol("x").unwrap();
        let nx = c.neg(x);
        let s = c.sin(nx);
        let sx = c.sin(x);
        let nsx = c.neg(sx);
        assert_eq!(s, nsx);
        let (cn, cx) = (c.cos(nx), c.cos(x));
        assert_eq!(cn, cx);
        let z = c.zero();
        let sz = c.sin(z);
        assert!(c.is_zero(sz));
        let cz = c.cos(z);
        assert_eq!(cz, c.one());
    }

    #[test]
    fn overflow_poisons_and_is_reported() {
        let mut c = Context::new();
        let big = c.num(Rational::int(i128::MAX / 2 + 1));
        let x = c.symbol("x").unwrap();
        let a = c.mul(big, x);
        let b = c.add(a, a);
        assert!(matches!(c.node(b), Node::Poison));
        assert!(c.check().is_err());
    }

    #[test]
    fn symbol_kinds_do_not_clash_silently() {
        let mut c = Context::new();
        c.symbol("q").unwrap();
        assert!(c.dynamic_symbol("q").is_err());
    }
}
