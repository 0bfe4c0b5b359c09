//! Lowering: expression DAG → n-ary IR.
//!
//! Each DAG node reachable from the outputs becomes one instruction, once (the DAG's
//! sharing is kept, memoized across all outputs of the program): a number becomes
//! [`Inst::Const`] (the exact rational rounded to the nearest `f64`), an atom becomes
//! [`Inst::Input`] through the function's [`Signature`], `c₀ + Σ cᵢtᵢ` becomes
//! [`Inst::Sum`], `c Π bᵢ^eᵢ` becomes [`Inst::Prod`] and `f(a)` becomes [`Inst::Call`].
//! An atom the signature does not know is an error naming the output and the symbol.

use super::{Builder, F64, Inst, Output, Program, Val, Var};
use crate::error::CodegenError;
use crate::expr::hash::FxHashMap;
use crate::expr::{Context, ExprId, Matrix, Node};
use crate::outputs::Outputs;

/// Which DAG atom is which function input.
#[derive(Clone, Debug, Default)]
pub struct Signature {
    atoms: FxHashMap<ExprId, Var>,
    time: bool,
}

impl Signature {
    /// A signature from explicit atom lists (each atom's position is its index).
    pub fn new(q: &[ExprId], u: &[ExprId], r: &[ExprId], p: &[ExprId], v: &[ExprId]) -> Signature {
        let mut atoms = FxHashMap::default();
        let lists = [q, u, r, p, v];
        let kinds: [fn(usize) -> Var; 5] = [Var::Q, Var::U, Var::R, Var::P, Var::V];
        for (list, var) in lists.into_iter().zip(kinds) {
            for (i, &e) in list.iter().enumerate() {
                atoms.insert(e, var(i));
            }
        }
        Signature { atoms, time: true }
    }

    /// Every atom of a model: `q`, `u`, `r`, `t`, `p` and `v`.
    pub fn of(outputs: &Outputs) -> Signature {
        let mut atoms = FxHashMap::default();
        for (i, &e) in outputs.q.iter().enumerate() {
            atoms.insert(e, Var::Q(i));
        }
        for (i, &e) in outputs.u.iter().enumerate() {
            atoms.insert(e, Var::U(i));
        }
        for (i, &e) in outputs.r.iter().enumerate() {
            atoms.insert(e, Var::R(i));
        }
        for (i, &e) in outputs.p.iter().enumerate() {
            atoms.insert(e, Var::P(i));
        }
        for (i, &e) in outputs.v.iter().enumerate() {
            atoms.insert(e, Var::V(i));
        }
        Signature { atoms, time: true }
    }
}

/// A program being lowered from one context.
pub struct Lowering<'a> {
    ctx: &'a Context,
    sig: &'a Signature,
    b: Builder,
    memo: FxHashMap<ExprId, Val>,
}

impl<'a> Lowering<'a> {
    /// Start an empty program.
    pub fn new(ctx: &'a Context, sig: &'a Signature) -> Lowering<'a> {
        Lowering {
            ctx,
            sig,
            b: Builder::new(),
            memo: FxHashMap::default(),
        }
    }

    /// The builder, to append instructions of one's own (e.g. a linear solve).
    pub fn builder(&mut self) -> &mut Builder {
        &mut self.b
    }

    /// Lower one expression (memoized); `output` names it in errors.
    pub fn expr(&mut self, root: ExprId, output: &str) -> Result<Val, CodegenError> {
        if let Some(&v) = self.memo.get(&root) {
            return Ok(v);
        }
        for e in self.unlowered(root) {
            let inst = match self.ctx.node(e) {
                Node::Num(r) => Inst::Const(F64(r.to_f64())),
                Node::Sym(_) | Node::Dyn { .. } | Node::Time => {
                    let var = match (self.ctx.node(e), self.sig.atoms.get(&e)) {
                        (_, Some(v)) => *v,
                        (Node::Time, None) if self.sig.time => Var::T,
                        (n, None) => {
                            let symbol = match n {
                                Node::Sym(s) => self.ctx.symbol_name(*s).to_string(),
                                Node::Dyn { sym, order } => format!(
                                    "{}{}",
                                    self.ctx.symbol_name(*sym),
                                    "'".repeat(*order as usize)
                                ),
                                _ => "t".to_string(),
                            };
                            return Err(CodegenError::UnboundSymbol {
                                output: output.to_string(),
                                symbol,
                            });
                        }
                    };
                    Inst::Input(var)
                }
                Node::Add { constant, terms } => Inst::Sum {
                    constant: F64(constant.to_f64()),
                    terms: terms
                        .iter()
                        .map(|(t, c)| (self.memo[t], F64(c.to_f64())))
                        .collect(),
                },
                Node::Mul { coeff, factors } => Inst::Prod {
                    coeff: F64(coeff.to_f64()),
                    factors: factors.iter().map(|(b, k)| (self.memo[b], *k)).collect(),
                },
                Node::Fun(f, a) => Inst::Call(*f, self.memo[a]),
                Node::Fun2(f, a, b) => Inst::Call2(*f, self.memo[a], self.memo[b]),
                Node::Poison => {
                    self.ctx.check()?;
                    return Err(CodegenError::Invalid(format!("{output} is poisoned")));
                }
            };
            if let Inst::Const(c) = &inst {
                if !c.0.is_finite() {
                    return Err(CodegenError::NonFinite {
                        what: format!("a constant in {output}"),
                        value: c.0,
                    });
                }
            }
            let v = self.b.push(inst);
            self.memo.insert(e, v);
        }
        Ok(self.memo[&root])
    }

    /// The nodes under `root` not lowered yet, children before parents: the DAG's
    /// topological order with every lowered subgraph left out (its nodes are all lowered),
    /// so lowering many outputs costs what is new in each, not the size of its subgraph.
    fn unlowered(&self, root: ExprId) -> Vec<ExprId> {
        let mut seen: crate::expr::hash::FxHashSet<ExprId> = Default::default();
        let mut order = Vec::new();
        let mut stack = vec![(root, false)];
        while let Some((e, expanded)) = stack.pop() {
            if expanded {
                order.push(e);
                continue;
            }
            if self.memo.contains_key(&e) || !seen.insert(e) {
                continue;
            }
            stack.push((e, true));
            let before = stack.len();
            stack.extend(self.ctx.children(e).into_iter().map(|c| (c, false)));
            stack[before..].reverse();
        }
        order
    }

    /// Lower a matrix into an [`Output`] named `name`.
    pub fn matrix(&mut self, m: &Matrix, name: &str) -> Result<Output, CodegenError> {
        let mut data = Vec::with_capacity(m.data.len());
        for &e in &m.data {
            data.push(self.expr(e, name)?);
        }
        Ok(Output {
            name: name.to_string(),
            rows: m.rows,
            cols: m.cols,
            data,
        })
    }

    /// Finish with the given outputs.
    pub fn finish(self, outputs: Vec<Output>) -> Program {
        self.b.finish(outputs)
    }
}
