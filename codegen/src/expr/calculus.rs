//! Memoized symbolic differentiation on the DAG.
//!
//! * [`Context::diff`]: `∂e/∂v` for a constant symbol or a dynamic symbol (or one of its
//!   time derivatives), treated as an independent variable, as SymPy does when Kane's method
//!   takes partial velocities `∂v/∂uᵣ`.
//! * [`Context::diff_t`]: the total time derivative `de/dt`, by the chain rule through the
//!   dynamic symbols: `d/dt q⁽ᵏ⁾(t) = q⁽ᵏ⁺¹⁾(t)`, `dt/dt = 1`, constants are constant.
//!
//! Rules: `d(Σ cᵢ tᵢ) = Σ cᵢ dtᵢ`; `d(c Π bᵢ^eᵢ) = Σᵢ c eᵢ bᵢ^(eᵢ−1) dbᵢ Π_{j≠i} bⱼ^eⱼ`;
//! `d sin a = cos a da`, `d cos a = −sin a da`, `d tan a = (1 + tan² a) da`,
//! `d exp a = exp a da`, `d log a = da / a`, `d √a = da / (2√a)`; the non-smooth ones as
//! SymPy takes them away from their switch: `d|a| = sign a da`, `d sign a = d H(a) = 0`
//! (SymPy's `DiracDelta`, zero away from 0), `d min(a, b) = H(b − a) da + H(a − b) db` and
//! `d max(a, b) = H(a − b) da + H(b − a) db` (the active argument's derivative; with
//! `H(0) = ½` the mean of both at a tie, as SymPy's).
//! Each node is differentiated once per variable (memo tables live in the [`Context`]),
//! and the variable masks skip every subexpression that cannot contain the variable.

use super::{Context, ExprError, ExprId, Func, Func2, Node, Rational};

/// Which derivative is being taken.
#[derive(Clone, Copy)]
enum Wrt {
    Var(ExprId),
    Time,
}

impl Context {
    /// `∂e/∂v` where `v` is a symbol or a dynamic symbol node.
    pub fn diff(&mut self, e: ExprId, v: ExprId) -> Result<ExprId, ExprError> {
        if !matches!(self.node(v), Node::Sym(_) | Node::Dyn { .. }) {
            return Err(ExprError::NotAVariable);
        }
        Ok(self.derive(e, Wrt::Var(v)))
    }

    /// The total time derivative `de/dt`.
    pub fn diff_t(&mut self, e: ExprId) -> ExprId {
        self.derive(e, Wrt::Time)
    }

    fn memo_get(&self, e: ExprId, w: Wrt) -> Option<ExprId> {
        match w {
            Wrt::Var(v) => self.diff_memo.get(&(e, v)).copied(),
            Wrt::Time => self.dt_memo.get(&e).copied(),
        }
    }

    fn memo_put(&mut self, e: ExprId, w: Wrt, d: ExprId) {
        match w {
            Wrt::Var(v) => self.diff_memo.insert((e, v), d),
            Wrt::Time => self.dt_memo.insert(e, d),
        };
    }

    /// Cheap test that `e` is constant with respect to `w`.
    fn trivially_constant(&self, e: ExprId, w: Wrt) -> bool {
        match w {
            Wrt::Var(v) => self.mask(e) & self.mask(v) == 0,
            Wrt::Time => !self.depends_on_time(e),
        }
    }

    fn derive(&mut self, root: ExprId, w: Wrt) -> ExprId {
        if self.trivially_constant(root, w) {
            return self.zero();
        }
        if let Some(d) = self.memo_get(root, w) {
            return d;
        }
        // Children first, iteratively, so deep DAGs cannot overflow the stack; the walk
        // stops at what is constant or already differentiated (derive_node reads those), so
        // many roots over shared subexpressions cost their new nodes only.
        let todo = self.topo_order_where(&[root], |e| {
            !self.trivially_constant(e, w) && self.memo_get(e, w).is_none()
        });
        for e in todo {
            let d = self.derive_node(e, w);
            self.memo_put(e, w, d);
        }
        self.memo_get(root, w).expect("root differentiated")
    }

    /// One differentiation rule; the derivatives of the children are already memoized.
    fn derive_node(&mut self, e: ExprId, w: Wrt) -> ExprId {
        let d = |ctx: &Context, c: ExprId| -> ExprId {
            if ctx.trivially_constant(c, w) {
                ctx.zero()
            } else {
                ctx.memo_get(c, w).expect("child differentiated first")
            }
        };
        match self.node(e).clone() {
            Node::Num(_) | Node::Poison => self.zero(),
            Node::Sym(_) => match w {
                Wrt::Var(v) if v == e => self.one(),
                _ => self.zero(),
            },
            Node::Dyn { sym, order } => match w {
                Wrt::Var(v) => {
                    if v == e {
                        self.one()
                    } else {
                        self.zero()
                    }
                }
                Wrt::Time => self.dyn_derivative(sym, order + 1),
            },
            Node::Time => match w {
                Wrt::Time => self.one(),
                Wrt::Var(_) => self.zero(),
            },
            Node::Add { terms, .. } => {
                let mut items = Vec::with_capacity(terms.len());
                for &(t, c) in terms.iter() {
                    let dt = d(self, t);
                    if !self.is_zero(dt) {
                        items.push(self.scale(dt, c));
                    }
                }
                self.sum(items)
            }
            Node::Mul { coeff, factors } => {
                let mut items = Vec::with_capacity(factors.len());
                for (i, &(b, k)) in factors.iter().enumerate() {
                    let db = d(self, b);
                    if self.is_zero(db) {
                        continue;
                    }
                    // c k b^(k−1) db Π_{j≠i} b_j^e_j
                    let Ok(ck) = coeff.checked_mul(Rational::int(k as i128)) else {
                        return self.poison(ExprError::Overflow("a derivative"));
                    };
                    let mut parts = Vec::with_capacity(factors.len() + 1);
                    parts.push(self.num(ck));
                    parts.push(db);
                    for (j, &(bj, kj)) in factors.iter().enumerate() {
                        let kk = if i == j { kj - 1 } else { kj };
                        if kk != 0 {
                            parts.push(self.pow(bj, kk));
                        }
                    }
                    items.push(self.product(parts));
                }
                self.sum(items)
            }
            Node::Fun(f, a) => {
                let da = d(self, a);
                let outer = match f {
                    Func::Sin => self.cos(a),
                    Func::Cos => {
                        let s = self.sin(a);
                        self.neg(s)
                    }
                    Func::Tan => {
                        let t = self.tan(a);
                        let t2 = self.pow(t, 2);
                        let one = self.one();
                        self.add(one, t2)
                    }
                    Func::Exp => e,
                    Func::Log => self.pow(a, -1),
                    Func::Sqrt => {
                        let half = self.rational(1, 2);
                        let inv = self.pow(e, -1);
                        self.mul(half, inv)
                    }
                    // d asin = 1/sqrt(1 − a²), d acos = −1/sqrt(1 − a²), d atan = 1/(1 + a²)
                    Func::Asin | Func::Acos => {
                        let a2 = self.pow(a, 2);
                        let one = self.one();
                        let r = self.sub(one, a2);
                        let s = self.sqrt(r);
                        let inv = self.pow(s, -1);
                        if f == Func::Acos { self.neg(inv) } else { inv }
                    }
                    Func::Atan => {
                        let a2 = self.pow(a, 2);
                        let one = self.one();
                        let r = self.add(one, a2);
                        self.pow(r, -1)
                    }
                    Func::Sinh => self.fun(Func::Cosh, a),
                    Func::Cosh => self.fun(Func::Sinh, a),
                    // d tanh = 1 − tanh²
                    Func::Tanh => {
                        let t2 = self.pow(e, 2);
                        let one = self.one();
                        self.sub(one, t2)
                    }
                    Func::Abs => self.sign(a),
                    Func::Sign | Func::Heaviside => self.zero(),
                };
                self.mul(outer, da)
            }
            Node::Fun2(f @ (Func2::Min | Func2::Max), a, b) => {
                // The derivative of the active argument: H(b − a) selects a for min.
                let (da, db) = (d(self, a), d(self, b));
                let ab = self.sub(a, b);
                let ba = self.sub(b, a);
                let (wa, wb) = if f == Func2::Min { (ba, ab) } else { (ab, ba) };
                let ha = self.heaviside(wa);
                let hb = self.heaviside(wb);
                let ta = self.mul(ha, da);
                let tb = self.mul(hb, db);
                self.add(ta, tb)
            }
            Node::Fun2(Func2::Atan2, y, x) => {
                // d atan2(y, x) = (x dy − y dx) / (x² + y²)
                let dy = d(self, y);
                let dx = d(self, x);
                let a = self.mul(x, dy);
                let b = self.mul(y, dx);
                let num = self.sub(a, b);
                let x2 = self.pow(x, 2);
                let y2 = self.pow(y, 2);
                let den = self.add(x2, y2);
                let inv = self.pow(den, -1);
                self.mul(num, inv)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn product_rule_and_chain_rule() {
        let mut c = Context::new();
        let x = c.symbol("x").unwrap();
        let y = c.symbol("y").unwrap();
        // d/dx (x^3 y sin x) = 3x^2 y sin x + x^3 y cos x
        let x3 = c.pow(x, 3);
        let sx = c.sin(x);
        let e = c.product([x3, y, sx]);
        let d = c.diff(e, x).unwrap();
        let x2 = c.pow(x, 2);
        let three = c.int(3);
        let t1 = c.product([three, x2, y, sx]);
        let cx = c.cos(x);
        let t2 = c.product([x3, y, cx]);
        let expect = c.add(t1, t2);
        assert_eq!(d, expect);
        let z = c.symbol("z").unwrap();
        let dz = c.diff(e, z).unwrap();
        assert!(c.is_zero(dz));
    }

    #[test]
    fn time_derivative_goes_through_dynamic_symbols() {
        let mut c = Context::new();
        let q = c.dynamic_symbol("q").unwrap();
        let l = c.symbol("l").unwrap();
        // d/dt (l sin q) = l cos(q) q'
        let s = c.sin(q);
        let e = c.mul(l, s);
        let d = c.diff_t(e);
        let Node::Dyn { sym, .. } = *c.node(q) else {
            unreachable!()
        };
        let qd = c.dyn_derivative(sym, 1);
        let cq = c.cos(q);
        let expect = c.product([l, cq, qd]);
        assert_eq!(d, expect);
        // Partial derivative with respect to q' treats q as independent.
        let dd = c.diff(d, qd).unwrap();
        let lc = c.mul(l, cq);
        assert_eq!(dd, lc);
    }

    /// SymPy's derivatives of the non-smooth functions: `|x|' = sign x`, `sign' = H' = 0`,
    /// and `min`/`max` follow the active argument (`H(b − a)` is 1 where `a < b`).
    #[test]
    fn nonsmooth_derivatives() {
        let mut c = Context::new();
        let x = c.symbol("x").unwrap();
        let y = c.symbol("y").unwrap();
        let x2 = c.pow(x, 2);
        let ax = c.abs(x2);
        let d = c.diff(ax, x).unwrap();
        let sx2 = c.sign(x2);
        let two = c.int(2);
        assert_eq!(d, c.product([two, x, sx2]));
        for e in [c.sign(x), c.heaviside(x)] {
            let d = c.diff(e, x).unwrap();
            assert!(c.is_zero(d));
        }
        let m = c.min(x2, y);
        let d = c.diff(m, y).unwrap();
        let x2y = c.sub(x2, y);
        assert_eq!(d, c.heaviside(x2y));
        let mx = c.max(x2, y);
        let d = c.diff(mx, x).unwrap();
        let h = c.heaviside(x2y);
        assert_eq!(d, c.product([two, x, h]));
    }
}
