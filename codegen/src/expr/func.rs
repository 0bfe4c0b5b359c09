//! The elementary functions of one and two arguments: their names and numeric values, and
//! their nodes with the identities applied at construction (parity, values at 0 and 1).

use super::nonsmooth_f64::{heaviside, nan_max, nan_min, sign};
use super::{Context, ExprError, ExprId, Node, Rational};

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
    /// `|x|` (SymPy's `Abs`)
    Abs,
    /// `sign x`: −1, 0 or 1 (SymPy's `sign`; `sign 0 = 0`)
    Sign,
    /// The step `H(x)`: 0 for `x < 0`, ½ at 0, 1 for `x > 0` (SymPy's `Heaviside(x, 1/2)`)
    Heaviside,
}

/// Elementary functions of two arguments.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub enum Func2 {
    /// `atan2(y, x)`: the angle of the point `(x, y)`, in `(−π, π]`.
    Atan2,
    /// The smaller of two numbers (SymPy's `Min`).
    Min,
    /// The larger of two numbers (SymPy's `Max`).
    Max,
}

impl Func2 {
    /// Every function of two arguments (the IR text form reads them by name).
    pub const ALL: [Func2; 3] = [Func2::Atan2, Func2::Min, Func2::Max];

    /// The SymPy / Rust name.
    pub fn name(self) -> &'static str {
        match self {
            Func2::Atan2 => "atan2",
            Func2::Min => "min",
            Func2::Max => "max",
        }
    }

    /// The value at `(a, b)`, as the emitted code computes it (`a.atan2(b)`; `min` and
    /// `max` as the generated module's helpers, `nan_min` and `nan_max`).
    pub fn eval(self, a: f64, b: f64) -> f64 {
        match self {
            Func2::Atan2 => a.atan2(b),
            Func2::Min => nan_min(a, b),
            Func2::Max => nan_max(a, b),
        }
    }
}

impl Func {
    /// Every elementary function of one argument (the IR text form reads them by name).
    pub const ALL: [Func; 15] = [
        Func::Sin,
        Func::Cos,
        Func::Tan,
        Func::Exp,
        Func::Log,
        Func::Sqrt,
        Func::Asin,
        Func::Acos,
        Func::Atan,
        Func::Sinh,
        Func::Cosh,
        Func::Tanh,
        Func::Abs,
        Func::Sign,
        Func::Heaviside,
    ];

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
            Func::Abs => "abs",
            Func::Sign => "sign",
            Func::Heaviside => "heaviside",
        }
    }

    /// Is `f` one of the non-smooth functions (`abs`, `sign`, `heaviside`)?
    pub fn is_nonsmooth(self) -> bool {
        matches!(self, Func::Abs | Func::Sign | Func::Heaviside)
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
            Func::Abs => x.abs(),
            Func::Sign => sign(x),
            Func::Heaviside => heaviside(x),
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

impl Context {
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
        if f.is_nonsmooth() {
            return self.nonsmooth(f, a);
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
                    Func::Abs | Func::Sign | Func::Heaviside => unreachable!("handled above"),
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
        // sin and cos of a multiple of π/2 are exact, as in SymPy (a joint's π/2 axis
        // offset gives 0 and ±1, not cos(π/2) ≈ 6e-17 folded at run time).
        if let (Func::Sin | Func::Cos, Some(k)) = (f, self.half_pi_multiple(a)) {
            let k = if matches!(f, Func::Cos) { k + 1 } else { k };
            return self.int([0, 1, 0, -1][k.rem_euclid(4) as usize]);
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

    /// `f(a, b)` (`atan2`: no simplification beyond poison propagation; `min`, `max`: see
    /// [`Context::min`]).
    pub fn fun2(&mut self, f: Func2, a: ExprId, b: ExprId) -> ExprId {
        if self.is_poison(a) {
            return a;
        }
        if self.is_poison(b) {
            return b;
        }
        if matches!(f, Func2::Min | Func2::Max) {
            return self.min_max(f, a, b);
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

    /// `k` when `e` is `k·π/2` for an integer `k`.
    fn half_pi_multiple(&self, e: ExprId) -> Option<i128> {
        if self.is_pi(e) {
            return Some(2);
        }
        let Node::Mul { coeff, factors } = self.node(e) else {
            return None;
        };
        let (&[(p, 1)], d @ (1 | 2)) = (&factors[..], coeff.denom()) else {
            return None;
        };
        self.is_pi(p).then(|| coeff.numer() * (2 / d))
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
}
