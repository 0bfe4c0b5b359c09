//! SymPy expressions read as a DAG into the hash-consed core ([`Context`]).
//!
//! The Python package `pydy_rs` exports SymPy matrices as a list of nodes, children before
//! parents, one node per distinct object in memory (so the sharing SymPy has is kept: the
//! Whipple bicycle's 1.6 M-operation tree is a DAG of a few thousand objects). A node is a
//! kind, a text and child indices ([`Dag`]). [`read`] builds each node with the core's
//! constructors, which bring it to canonical form and intern it, so structurally equal
//! objects that are distinct in memory become one [`ExprId`].
//!
//! The kinds and what they mean (SymPy's meaning, the one `lambdify` evaluates):
//! * numbers: `Integer` (text `n`), `Rational` and `Float` (text `p/q`: a Float is exported as
//!   the exact fraction of its binary value), `Pi`, `Exp1`;
//! * `Add`, `Mul` (any number of children), `Pow` (base, exponent): an integer exponent is a
//!   power, a half-integer `k/2` is `sqrt(b)^k`, any other exponent `e` is `exp(e·log b)`
//!   (the same real value where `b^e` is real, NaN where `b < 0` as numpy gives);
//! * the elementary functions `sin cos tan exp log asin acos atan sinh cosh tanh`, `atan2`,
//!   and `sec csc cot` (as `1/cos`, `1/sin`, `1/tan`);
//! * leaves `Symbol`, `AppliedUndef` (`q1(t)`), `Derivative` (text: their SymPy spelling):
//!   each must be bound to an atom of the model (a coordinate, speed, specified, constant, or
//!   `t`) by the caller; an unbound leaf is [`DagError::Unbound`].
//!
//! Any other kind is [`DagError::UnknownNode`], naming it: never a wrong number.

mod ode;

pub use ode::{Atoms, Forms, equations};

use crate::expr::hash::FxHashMap;
use crate::expr::{Context, ExprError, ExprId, Func, Func2, Rational};

/// The exported nodes: node `i` has kind `kinds[i]`, text `texts[i]` and `arity[i]` children,
/// the next `arity[i]` entries of `children` (indices of earlier nodes).
#[derive(Clone, Copy, Debug)]
pub struct Dag<'a> {
    /// The SymPy kind of each node (see the module docs).
    pub kinds: &'a [String],
    /// A number's digits or a leaf's name.
    pub texts: &'a [String],
    /// Number of children of each node.
    pub arity: &'a [u32],
    /// The children of all nodes, concatenated.
    pub children: &'a [u32],
}

/// Why a DAG cannot be read.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum DagError {
    /// A SymPy node type the reader does not know.
    #[error(
        "SymPy node type `{kind}` is not supported (supported: Add, Mul, Pow, Integer, Rational, Float, pi, E, Symbol, functions of t, Derivative, sin, cos, tan, sec, csc, cot, exp, log, asin, acos, atan, atan2, sinh, cosh, tanh)"
    )]
    UnknownNode {
        /// The SymPy class name.
        kind: String,
    },
    /// A leaf that is none of the model's atoms.
    #[error("`{name}` is not among the coordinates, speeds, constants or specifieds")]
    Unbound {
        /// Its SymPy spelling.
        name: String,
    },
    /// A number whose text does not parse or does not fit 128-bit fractions.
    #[error("{kind} `{text}` is not representable as an exact 128-bit fraction")]
    Number {
        /// `Integer`, `Rational` or `Float`.
        kind: String,
        /// The text received.
        text: String,
    },
    /// A node with the wrong number of children for its kind.
    #[error("`{kind}` node with {got} arguments (expected {want})")]
    Arity {
        /// The kind.
        kind: String,
        /// Children received.
        got: usize,
        /// What the kind takes.
        want: &'static str,
    },
    /// A malformed DAG (lengths, a child that is not an earlier node, a bad index).
    #[error("malformed expression DAG: {0}")]
    Malformed(String),
    /// Inconsistent shapes or lengths of the equations (see `ode`).
    #[error("{0}")]
    Shape(String),
    /// An error of the symbolic core (overflow, division by zero).
    #[error(transparent)]
    Expr(#[from] ExprError),
}

fn number(kind: &str, text: &str) -> Result<Rational, DagError> {
    let bad = || DagError::Number {
        kind: kind.to_string(),
        text: text.to_string(),
    };
    let (p, q) = match text.split_once('/') {
        Some((p, q)) => (p, q),
        None => (text, "1"),
    };
    let p: i128 = p.parse().map_err(|_| bad())?;
    let q: i128 = q.parse().map_err(|_| bad())?;
    Rational::new(p, q).map_err(|_| bad())
}

/// `b^e` for a node `e` (see the module docs).
fn power(ctx: &mut Context, b: ExprId, e: ExprId) -> ExprId {
    if let Some(r) = ctx.as_num(e) {
        if let (true, Ok(k)) = (r.is_integer(), i32::try_from(r.numer())) {
            return ctx.pow(b, k);
        }
        if let (2, Ok(k)) = (r.denom(), i32::try_from(r.numer())) {
            let s = ctx.sqrt(b);
            return ctx.pow(s, k);
        }
    }
    let l = ctx.log(b);
    let el = ctx.mul(e, l);
    ctx.exp(el)
}

/// One elementary function of SymPy's name, if it is one.
fn unary(kind: &str) -> Option<Func> {
    Some(match kind {
        "sin" => Func::Sin,
        "cos" => Func::Cos,
        "tan" => Func::Tan,
        "exp" => Func::Exp,
        "log" => Func::Log,
        "asin" => Func::Asin,
        "acos" => Func::Acos,
        "atan" => Func::Atan,
        "sinh" => Func::Sinh,
        "cosh" => Func::Cosh,
        "tanh" => Func::Tanh,
        _ => return None,
    })
}

fn arity(kind: &str, got: usize, want: &'static str, ok: bool) -> Result<(), DagError> {
    match ok {
        true => Ok(()),
        false => Err(DagError::Arity {
            kind: kind.to_string(),
            got,
            want,
        }),
    }
}

/// One node from its already-read children.
fn node(ctx: &mut Context, kind: &str, text: &str, args: &[ExprId]) -> Result<ExprId, DagError> {
    let n = args.len();
    Ok(match kind {
        "Integer" | "Rational" | "Float" => {
            arity(kind, n, "0", n == 0)?;
            let r = number(kind, text)?;
            ctx.num(r)
        }
        "Pi" => ctx.pi(),
        "Exp1" => {
            let one = ctx.one();
            ctx.exp(one)
        }
        "Symbol" | "AppliedUndef" | "Derivative" => {
            return Err(DagError::Unbound {
                name: text.to_string(),
            });
        }
        "Add" => ctx.sum(args.iter().copied()),
        "Mul" => ctx.product(args.iter().copied()),
        "Pow" => {
            arity(kind, n, "2", n == 2)?;
            power(ctx, args[0], args[1])
        }
        "atan2" => {
            arity(kind, n, "2", n == 2)?;
            ctx.fun2(Func2::Atan2, args[0], args[1])
        }
        "sec" | "csc" | "cot" => {
            arity(kind, n, "1", n == 1)?;
            let f = match kind {
                "sec" => Func::Cos,
                "csc" => Func::Sin,
                _ => Func::Tan,
            };
            let v = ctx.fun(f, args[0]);
            ctx.pow(v, -1)
        }
        _ => match unary(kind) {
            Some(f) => {
                arity(kind, n, "1", n == 1)?;
                ctx.fun(f, args[0])
            }
            None => {
                return Err(DagError::UnknownNode {
                    kind: kind.to_string(),
                });
            }
        },
    })
}

/// Read every node of `dag` into `ctx`; `bindings` maps a leaf's node index to the atom it
/// stands for. Returns the id of each node. Errors name the first node that cannot be read.
pub fn read(
    ctx: &mut Context,
    dag: &Dag<'_>,
    bindings: &FxHashMap<u32, ExprId>,
) -> Result<Vec<ExprId>, DagError> {
    let n = dag.kinds.len();
    if dag.texts.len() != n || dag.arity.len() != n {
        return Err(DagError::Malformed(format!(
            "{n} kinds, {} texts, {} arities",
            dag.texts.len(),
            dag.arity.len()
        )));
    }
    let mut ids: Vec<ExprId> = Vec::with_capacity(n);
    let mut at = 0usize;
    let mut args = Vec::new();
    for i in 0..n {
        let k = dag.arity[i] as usize;
        let Some(kids) = dag.children.get(at..at + k) else {
            return Err(DagError::Malformed(format!(
                "node {i} has {k} children past the end of the list"
            )));
        };
        at += k;
        if let Some(&b) = bindings.get(&(i as u32)) {
            ids.push(b);
            continue;
        }
        args.clear();
        for &c in kids {
            match ids.get(c as usize) {
                Some(&id) => args.push(id),
                None => {
                    return Err(DagError::Malformed(format!(
                        "node {i} has child {c}, which is not an earlier node"
                    )));
                }
            }
        }
        ids.push(node(ctx, &dag.kinds[i], &dag.texts[i], &args)?);
    }
    if at != dag.children.len() {
        return Err(DagError::Malformed(format!(
            "{} children listed, {at} used",
            dag.children.len()
        )));
    }
    ctx.check()?;
    Ok(ids)
}

#[cfg(test)]
mod tests;
