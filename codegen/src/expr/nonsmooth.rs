//! The non-smooth functions `|x|`, `sign x`, `H(x)`, `min(a, b)` and `max(a, b)` (SymPy's
//! `Abs`, `sign`, `Heaviside(x, 1/2)`, `Min`, `Max`) and the identities applied when they
//! are built:
//!
//! * numbers are evaluated exactly: `|−3/2| = 3/2`, `sign(−2) = −1`, `sign 0 = 0`,
//!   `H(0) = 1/2`, `min(1, 2) = 1`;
//! * parity: `|−x| = |x|`, `sign(−x) = −sign x`, `H(−x) = 1 − H(x)` (exact also at 0, where
//!   both sides are ½), so of `x` and `−x` only the one not in negative form is a node;
//! * idempotence: `||x|| = |x|`, `sign(sign x) = sign x`;
//! * `min(a, a) = max(a, a) = a`, and the arguments of `min`/`max` sorted (they commute).
//!
//! Their values in `f64` ([`super::nonsmooth_f64`]) are what the generated code computes.

use super::{Context, ExprId, Func, Func2, Node};

impl Context {
    /// `|a|`, `sign a` or `H(a)` with the identities of the module docs.
    pub(super) fn nonsmooth(&mut self, f: Func, a: ExprId) -> ExprId {
        if let Some(r) = self.as_num(a) {
            let sign = if r.is_zero() {
                0
            } else if r.is_negative() {
                -1
            } else {
                1
            };
            return match f {
                Func::Abs => self.num(r.abs()),
                Func::Sign => self.int(sign),
                _ => self.rational(sign + 1, 2),
            };
        }
        if self.is_negative_form(a) {
            let na = self.neg(a);
            let v = self.nonsmooth(f, na);
            return match f {
                Func::Abs => v,
                Func::Sign => self.neg(v),
                _ => {
                    let one = self.one();
                    self.sub(one, v)
                }
            };
        }
        if matches!(f, Func::Abs | Func::Sign) && matches!(self.node(a), Node::Fun(g, _) if *g == f)
        {
            return a;
        }
        self.intern_node(Node::Fun(f, a))
    }

    /// `min(a, b)` or `max(a, b)` with the identities of the module docs.
    pub(super) fn min_max(&mut self, f: Func2, a: ExprId, b: ExprId) -> ExprId {
        if a == b {
            return a;
        }
        if let (Some(x), Some(y)) = (self.as_num(a), self.as_num(b)) {
            let pick_a = if f == Func2::Min { x <= y } else { x >= y };
            return if pick_a { a } else { b };
        }
        let (a, b) = if b < a { (b, a) } else { (a, b) };
        self.intern_node(Node::Fun2(f, a, b))
    }

    /// `|a|`.
    pub fn abs(&mut self, a: ExprId) -> ExprId {
        self.fun(Func::Abs, a)
    }

    /// `sign a` (`sign 0 = 0`).
    pub fn sign(&mut self, a: ExprId) -> ExprId {
        self.fun(Func::Sign, a)
    }

    /// The Heaviside step `H(a)` with `H(0) = 1/2`.
    pub fn heaviside(&mut self, a: ExprId) -> ExprId {
        self.fun(Func::Heaviside, a)
    }

    /// `min(a, b)`.
    pub fn min(&mut self, a: ExprId, b: ExprId) -> ExprId {
        self.fun2(Func2::Min, a, b)
    }

    /// `max(a, b)`.
    pub fn max(&mut self, a: ExprId, b: ExprId) -> ExprId {
        self.fun2(Func2::Max, a, b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::Evaluator;

    /// Special values and parity are exact, and every identity agrees with the `f64`
    /// evaluation of the unsimplified form (including at the switch, 0).
    #[test]
    fn identities_and_values() {
        let mut c = Context::new();
        let x = c.symbol("x").unwrap();
        let y = c.symbol("y").unwrap();
        let m32 = c.rational(-3, 2);
        assert_eq!(c.abs(m32), c.rational(3, 2));
        assert_eq!(c.sign(m32), c.int(-1));
        let z = c.zero();
        assert_eq!(c.sign(z), z);
        assert_eq!(c.heaviside(z), c.rational(1, 2));
        assert_eq!(c.heaviside(m32), z);
        let nx = c.neg(x);
        assert_eq!(c.abs(nx), c.abs(x));
        let (snx, sx) = (c.sign(nx), c.sign(x));
        assert_eq!(snx, c.neg(sx));
        let hx = c.heaviside(x);
        let one = c.one();
        assert_eq!(c.heaviside(nx), c.sub(one, hx));
        let ax = c.abs(x);
        assert_eq!(c.abs(ax), ax);
        assert_eq!(c.sign(sx), sx);
        assert_eq!(c.min(x, y), c.min(y, x));
        assert_eq!(c.max(x, x), x);
        let two = c.int(2);
        assert_eq!(c.min(one, two), one);
        assert_eq!(c.max(one, two), two);
        let hnx = c.heaviside(nx);
        for v in [-2.5, -0.0, 0.0, 1.5] {
            let mut ev = Evaluator::new();
            ev.set(&c, x, v);
            let [h, hn] = ev.eval(&c, &[hx, hnx]).unwrap()[..] else {
                unreachable!()
            };
            assert_eq!(h, super::super::nonsmooth_f64::heaviside(v));
            assert_eq!(hn, super::super::nonsmooth_f64::heaviside(-v));
        }
    }

    /// The `f64` values: `sign(0) = 0` (not `signum`'s 1), `H(0) = 1/2`, NaN kept by all.
    #[test]
    fn float_values() {
        use super::super::nonsmooth_f64::{heaviside, nan_max, nan_min, sign};
        assert_eq!(sign(0.0), 0.0);
        assert_eq!(sign(-0.0), 0.0);
        assert_eq!(sign(-3.0), -1.0);
        assert_eq!(sign(f64::INFINITY), 1.0);
        assert_eq!(heaviside(0.0), 0.5);
        assert_eq!(heaviside(-1e-300), 0.0);
        assert_eq!(heaviside(2.0), 1.0);
        assert!(sign(f64::NAN).is_nan() && heaviside(f64::NAN).is_nan());
        assert!(nan_min(f64::NAN, 1.0).is_nan() && nan_min(1.0, f64::NAN).is_nan());
        assert!(nan_max(f64::NAN, 1.0).is_nan() && nan_max(1.0, f64::NAN).is_nan());
        assert_eq!(nan_min(1.0, 2.0), 1.0);
        assert_eq!(nan_max(1.0, 2.0), 2.0);
        assert_eq!(nan_min(f64::NEG_INFINITY, 2.0), f64::NEG_INFINITY);
    }
}
