//! Sums and products, brought to canonical form as they are built (see the module docs of
//! [`super`]): flattening, merging like terms and equal bases, exact rational coefficients,
//! numbers distributed over sums.

use super::{Context, ExprError, ExprId, Node, Rational, split_coeff};

impl Context {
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
}
