//! Printing expressions as plain text, as SymPy source and as LaTeX.
//!
//! * [`Style::Text`]: readable, mechanics-style: dynamic symbols without `(t)`, time
//!   derivatives with primes (`q1'`), powers as `**`.
//! * [`Style::Sympy`]: text that `sympy.sympify` parses back to the same expression, given
//!   the symbols: dynamic symbols as `q1(t)`, derivatives as `Derivative(q1(t), (t, k))`,
//!   rationals as `Rational(1, 2)` (the printed matrices are Python source: `1/2` would
//!   be the float `0.5` there), so the text is exact under `exec` and `sympify` alike.
//! * [`Style::Latex`]: `\sin{\left(q_{1} \right)}`, `\dot{q}_{1}`, `\frac{…}{…}`.
//!
//! Printing is a tree walk, so its output grows with the *tree* size of an expression; it is
//! meant for equations a person reads, not for code (the IR and the emitter handle that).
//! [`Context::print_shared`] prints the DAG instead (the CSE'd form): every subexpression
//! used more than once is named once (`x0`, `x1`, …, children before parents) and printed as
//! its name wherever it is used, so the output is linear in the DAG's size;
//! [`Context::tree_size`] says how large the plain form would be.

use super::hash::FxHashMap;
use super::{Context, ExprId, Func, Func2, Node, Rational};
use nonsmooth::Nonsmooth;

mod nonsmooth;

/// The names of the shared subexpressions being printed ([`Context::print_shared`]).
type Shared = FxHashMap<ExprId, String>;

/// The CSE'd form of some expressions: definitions `(name, text)` in dependency order, then
/// the expressions themselves, in the order given.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SharedPrint {
    /// `name = text` lines, each using only earlier names.
    pub definitions: Vec<(String, String)>,
    /// The printed roots.
    pub roots: Vec<String>,
}

/// Output syntax.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Style {
    /// Readable text.
    Text,
    /// SymPy source (`sympify`-able).
    Sympy,
    /// LaTeX math.
    Latex,
}

/// Binding strength, for parentheses.
#[derive(Clone, Copy, PartialEq, PartialOrd)]
enum Prec {
    Add = 1,
    Mul = 2,
    Pow = 3,
    Atom = 4,
}

impl Context {
    /// Print `e` in the given style.
    pub fn print(&self, e: ExprId, style: Style) -> String {
        let mut s = String::new();
        self.write(e, style, &Shared::default(), &mut s);
        s
    }

    /// The number of nodes of the trees of `roots` (what [`Context::print`] walks), counted
    /// up to `cap` (a DAG of depth d can stand for a tree of 2^d nodes).
    pub fn tree_size(&self, roots: &[ExprId], cap: u64) -> u64 {
        let mut size: FxHashMap<ExprId, u64> = FxHashMap::default();
        for e in self.topo_order(roots) {
            let n = self
                .children(e)
                .iter()
                .fold(1u64, |acc, c| acc.saturating_add(size[c]))
                .min(cap);
            size.insert(e, n);
        }
        roots
            .iter()
            .fold(0u64, |acc, r| acc.saturating_add(size[r]))
            .min(cap)
    }

    /// `roots` in the CSE'd form (see the module docs). Names are `x0`, `x1`, … unless the
    /// context has a symbol of such a name; then a longer prefix (`xx0`, …) is used.
    pub fn print_shared(&self, roots: &[ExprId], style: Style) -> SharedPrint {
        let order = self.topo_order(roots);
        let mut uses: FxHashMap<ExprId, u32> = FxHashMap::default();
        for &r in roots {
            *uses.entry(r).or_default() += 1;
        }
        for &e in &order {
            for c in self.children(e) {
                *uses.entry(c).or_default() += 1;
            }
        }
        let shared: Vec<ExprId> = order
            .into_iter()
            .filter(|&e| uses[&e] > 1 && !self.prints_as_atom(e))
            .collect();
        let mut prefix = String::from("x");
        while (0..shared.len()).any(|k| self.lookup_symbol(&format!("{prefix}{k}")).is_some()) {
            prefix.push('x');
        }
        let mut names = Shared::default();
        let mut definitions = Vec::with_capacity(shared.len());
        for (k, &e) in shared.iter().enumerate() {
            let mut text = String::new();
            self.write_node(e, style, &names, &mut text);
            let name = format!("{prefix}{k}");
            names.insert(e, name.clone());
            definitions.push((name, text));
        }
        let roots = roots
            .iter()
            .map(|&r| {
                let mut text = String::new();
                self.write(r, style, &names, &mut text);
                text
            })
            .collect();
        SharedPrint { definitions, roots }
    }

    /// Numbers, symbols, `t` and `pi`: never worth a name.
    fn prints_as_atom(&self, e: ExprId) -> bool {
        matches!(
            self.node(e),
            Node::Num(_) | Node::Sym(_) | Node::Dyn { .. } | Node::Time
        ) || self.is_pi(e)
    }

    fn prec(&self, e: ExprId, shared: &Shared) -> Prec {
        if shared.contains_key(&e) {
            return Prec::Atom;
        }
        match self.node(e) {
            Node::Add { .. } => Prec::Add,
            Node::Mul { coeff, factors } => {
                if coeff.is_one() && factors.len() == 1 && factors[0].1 > 0 {
                    Prec::Pow
                } else {
                    Prec::Mul
                }
            }
            Node::Num(r) => {
                if r.is_negative() {
                    Prec::Add
                } else if r.is_integer() {
                    Prec::Atom
                } else {
                    Prec::Mul
                }
            }
            _ => Prec::Atom,
        }
    }

    fn write_paren(&self, e: ExprId, min: Prec, style: Style, sh: &Shared, out: &mut String) {
        if self.prec(e, sh) < min {
            out.push_str(if style == Style::Latex {
                "\\left("
            } else {
                "("
            });
            self.write(e, style, sh, out);
            out.push_str(if style == Style::Latex {
                "\\right)"
            } else {
                ")"
            });
        } else {
            self.write(e, style, sh, out);
        }
    }

    fn write_symbol(&self, name: &str, style: Style, out: &mut String) {
        if style != Style::Latex {
            out.push_str(name);
            return;
        }
        let split = name.trim_end_matches(|c: char| c.is_ascii_digit()).len();
        let (stem, digits) = name.split_at(split);
        const GREEK: [&str; 24] = [
            "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa",
            "lambda", "mu", "nu", "xi", "omicron", "pi", "rho", "sigma", "tau", "upsilon", "phi",
            "chi", "psi", "omega",
        ];
        if GREEK.contains(&stem) {
            out.push('\\');
        }
        out.push_str(&stem.replace('_', "\\_"));
        if !digits.is_empty() {
            out.push_str("_{");
            out.push_str(digits);
            out.push('}');
        }
    }

    fn write_rational(&self, r: Rational, style: Style, out: &mut String) {
        if r.is_integer() {
            out.push_str(&r.numer().to_string());
        } else if style == Style::Latex {
            if r.is_negative() {
                out.push('-');
            }
            out.push_str(&format!("\\frac{{{}}}{{{}}}", r.numer().abs(), r.denom()));
        } else if style == Style::Sympy {
            out.push_str(&format!("Rational({}, {})", r.numer(), r.denom()));
        } else {
            out.push_str(&format!("{}/{}", r.numer(), r.denom()));
        }
    }

    /// `e`, or its name if it is shared.
    fn write(&self, e: ExprId, style: Style, sh: &Shared, out: &mut String) {
        match sh.get(&e) {
            Some(name) => out.push_str(name),
            None => self.write_node(e, style, sh, out),
        }
    }

    /// `e` itself (its children by name where shared).
    fn write_node(&self, e: ExprId, style: Style, sh: &Shared, out: &mut String) {
        match self.node(e) {
            Node::Num(r) => self.write_rational(*r, style, out),
            Node::Sym(s) => self.write_symbol(self.symbol_name(*s), style, out),
            Node::Time => out.push('t'),
            Node::Dyn { sym, order } => {
                let name = self.symbol_name(*sym);
                match style {
                    Style::Text => {
                        out.push_str(name);
                        out.push_str(&"'".repeat(*order as usize));
                    }
                    Style::Sympy => match order {
                        0 => out.push_str(&format!("{name}(t)")),
                        1 => out.push_str(&format!("Derivative({name}(t), t)")),
                        k => out.push_str(&format!("Derivative({name}(t), (t, {k}))")),
                    },
                    Style::Latex => {
                        let acc = match order {
                            0 => None,
                            1 => Some("\\dot"),
                            2 => Some("\\ddot"),
                            3 => Some("\\dddot"),
                            _ => None,
                        };
                        let mut sym = String::new();
                        self.write_symbol(name, style, &mut sym);
                        match (acc, order) {
                            (None, 0) => out.push_str(&sym),
                            (Some(a), _) => {
                                // Accent the stem, keep the subscript outside: \dot{q}_{1}.
                                let (stem, sub) = match sym.find("_{") {
                                    Some(i) => sym.split_at(i),
                                    None => (sym.as_str(), ""),
                                };
                                out.push_str(&format!("{a}{{{stem}}}{sub}"));
                            }
                            (None, k) => out.push_str(&format!("{sym}^{{({k})}}")),
                        }
                    }
                }
            }
            Node::Add { constant, terms } => {
                let mut first = true;
                for &(t, c) in terms.iter() {
                    let neg = c.is_negative();
                    if first {
                        if neg {
                            out.push('-');
                        }
                    } else {
                        out.push_str(if neg { " - " } else { " + " });
                    }
                    first = false;
                    self.write_term(c.abs(), t, style, sh, out);
                }
                if !constant.is_zero() {
                    out.push_str(if constant.is_negative() { " - " } else { " + " });
                    self.write_rational(constant.abs(), style, out);
                }
            }
            Node::Mul { coeff, factors } => {
                if coeff.is_negative() {
                    out.push('-');
                }
                self.write_product(coeff.abs(), factors, style, sh, out);
            }
            Node::Fun(..) if self.is_pi(e) => out.push_str(match style {
                Style::Latex => "\\pi",
                _ => "pi",
            }),
            Node::Fun(f, a) if f.is_nonsmooth() => {
                self.write_nonsmooth(Nonsmooth::One(*f), &[*a], style, sh, out)
            }
            Node::Fun2(f @ (Func2::Min | Func2::Max), a, b) => {
                self.write_nonsmooth(Nonsmooth::Two(*f), &[*a, *b], style, sh, out)
            }
            Node::Fun2(f, a, b) => {
                match style {
                    Style::Latex => out.push_str("\\operatorname{atan_2}{\\left("),
                    _ => {
                        out.push_str(f.name());
                        out.push('(');
                    }
                }
                self.write(*a, style, sh, out);
                out.push_str(", ");
                self.write(*b, style, sh, out);
                out.push_str(if style == Style::Latex {
                    " \\right)}"
                } else {
                    ")"
                });
            }
            Node::Fun(f, a) => {
                let name = match (style, f) {
                    (Style::Latex, Func::Asin) => "arcsin",
                    (Style::Latex, Func::Acos) => "arccos",
                    (Style::Latex, Func::Atan) => "arctan",
                    _ => f.name(),
                };
                match style {
                    Style::Latex => {
                        if *f == Func::Sqrt {
                            out.push_str("\\sqrt{");
                            self.write(*a, style, sh, out);
                            out.push('}');
                        } else {
                            out.push_str(&format!("\\{name}{{\\left("));
                            self.write(*a, style, sh, out);
                            out.push_str(" \\right)}");
                        }
                    }
                    _ => {
                        out.push_str(name);
                        out.push('(');
                        self.write(*a, style, sh, out);
                        out.push(')');
                    }
                }
            }
            Node::Poison => out.push_str("nan"),
        }
    }

    /// `c · t` for `c > 0`, `t` a monomial.
    fn write_term(&self, c: Rational, t: ExprId, style: Style, sh: &Shared, out: &mut String) {
        match self.node(t) {
            Node::Mul { coeff, factors } if coeff.is_one() && !sh.contains_key(&t) => {
                self.write_product(c, factors, style, sh, out)
            }
            _ => self.write_product(c, &[(t, 1)], style, sh, out),
        }
    }

    /// `c · Π bᵢ^eᵢ` for `c > 0`: numerator factors, then the denominator.
    fn write_product(
        &self,
        c: Rational,
        factors: &[(ExprId, i32)],
        style: Style,
        sh: &Shared,
        out: &mut String,
    ) {
        let num: Vec<(ExprId, i32)> = factors.iter().copied().filter(|f| f.1 > 0).collect();
        let den: Vec<(ExprId, i32)> = factors
            .iter()
            .copied()
            .filter(|f| f.1 < 0)
            .map(|(b, k)| (b, -k))
            .collect();
        let cn = Rational::int(c.numer());
        let cd = Rational::int(c.denom());
        if style == Style::Latex && (!den.is_empty() || !cd.is_one()) {
            out.push_str("\\frac{");
            self.write_factors(cn, &num, style, sh, out);
            out.push_str("}{");
            self.write_factors(cd, &den, style, sh, out);
            out.push('}');
            return;
        }
        if style != Style::Latex && !cd.is_one() {
            // Write the rational coefficient as one literal, e.g. 3/2*x.
            let mut f = String::new();
            self.write_factors(Rational::ONE, &num, style, sh, &mut f);
            if style == Style::Sympy {
                out.push_str(&format!("Rational({}, {})", cn.numer(), cd.numer()));
            } else {
                out.push_str(&format!("{}/{}", cn.numer(), cd.numer()));
            }
            if !num.is_empty() {
                out.push('*');
                out.push_str(&f);
            }
        } else {
            self.write_factors(cn, &num, style, sh, out);
        }
        if !den.is_empty() {
            out.push('/');
            if den.len() == 1 && den[0].1 == 1 {
                self.write_paren(den[0].0, Prec::Atom, style, sh, out);
            } else {
                out.push('(');
                self.write_factors(Rational::ONE, &den, style, sh, out);
                out.push(')');
            }
        }
    }

    fn write_factors(
        &self,
        c: Rational,
        fs: &[(ExprId, i32)],
        style: Style,
        sh: &Shared,
        out: &mut String,
    ) {
        let sep = if style == Style::Latex { " " } else { "*" };
        let mut first = true;
        if !c.is_one() || fs.is_empty() {
            self.write_rational(c, style, out);
            first = false;
        }
        for &(b, k) in fs {
            if !first {
                out.push_str(sep);
            }
            first = false;
            if k == 1 {
                self.write_paren(b, Prec::Mul, style, sh, out);
            } else {
                self.write_paren(b, Prec::Atom, style, sh, out);
                if style == Style::Latex {
                    out.push_str(&format!("^{{{k}}}"));
                } else {
                    out.push_str(&format!("**{k}"));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests;
