//! Numeric evaluation of expressions in `f64`, memoized over the DAG.
//!
//! This is the reference evaluator of the symbolic core (tests, finite-difference checks).
//! The production path is the IR interpreter and the generated code; both are tested
//! against this one and against SymPy.

use super::hash::FxHashMap;
use super::{Context, ExprId, Node, SymId};

/// Values for the atoms of an expression: constant symbols, dynamic symbols (and their
/// derivatives) and the time `t`.
#[derive(Clone, Debug, Default)]
pub struct Evaluator {
    symbols: FxHashMap<SymId, f64>,
    dynamics: FxHashMap<(SymId, u32), f64>,
    time: f64,
}

/// An atom had no value.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("no value given for `{0}`")]
pub struct MissingValue(pub String);

impl Evaluator {
    /// No values yet; `t = 0`.
    pub fn new() -> Evaluator {
        Evaluator::default()
    }

    /// Set the value of the atom `e` (a symbol, a dynamic symbol or derivative, or `t`).
    /// Returns `false` (and sets nothing) if `e` is not an atom.
    pub fn set(&mut self, ctx: &Context, e: ExprId, value: f64) -> bool {
        match *ctx.node(e) {
            Node::Sym(s) => {
                self.symbols.insert(s, value);
            }
            Node::Dyn { sym, order } => {
                self.dynamics.insert((sym, order), value);
            }
            Node::Time => self.time = value,
            _ => return false,
        }
        true
    }

    /// Evaluate every root, sharing the work on common subexpressions.
    pub fn eval(&self, ctx: &Context, roots: &[ExprId]) -> Result<Vec<f64>, MissingValue> {
        let mut val: FxHashMap<ExprId, f64> = FxHashMap::default();
        for e in ctx.topo_order(roots) {
            let v = match ctx.node(e) {
                Node::Num(r) => r.to_f64(),
                Node::Sym(s) => *self
                    .symbols
                    .get(s)
                    .ok_or_else(|| MissingValue(ctx.symbol_name(*s).to_string()))?,
                Node::Dyn { sym, order } => {
                    *self.dynamics.get(&(*sym, *order)).ok_or_else(|| {
                        let name = ctx.symbol_name(*sym);
                        MissingValue(if *order == 0 {
                            name.to_string()
                        } else {
                            format!("{name}{}", "'".repeat(*order as usize))
                        })
                    })?
                }
                Node::Time => self.time,
                Node::Add { constant, terms } => terms
                    .iter()
                    .fold(constant.to_f64(), |acc, (t, c)| acc + c.to_f64() * val[t]),
                Node::Mul { coeff, factors } => factors
                    .iter()
                    .fold(coeff.to_f64(), |acc, (b, k)| acc * val[b].powi(*k)),
                Node::Fun(f, a) => f.eval(val[a]),
                Node::Fun2(f, a, b) => f.eval(val[a], val[b]),
                Node::Poison => f64::NAN,
            };
            val.insert(e, v);
        }
        Ok(roots.iter().map(|r| val[r]).collect())
    }
}
