//! Inputs that change over time: `[simulation.inputs]` and `simulate --input NAME=EXPR`
//! (PyDy's "specified" functions).
//!
//! Each driven input is a scalar expression `r_k(t, q, u, p)` of the time, the coordinates,
//! the speeds and the parameters (anything an expression may use that reduces to those:
//! `dot(pos(P, O), N.x)` is fine, an input or a coordinate rate `q'` is not). They are
//! compiled here, once, into two IR programs that the caller runs through the interpreter
//! ([`crate::ir::interp::interpret_into`], no allocation per call): the values
//! `r_driven(q, u, t, p)` and their Jacobian `∂r_driven/∂x` over `x = [q; u]` (forward mode on
//! the n-ary program, [`crate::ir::diff`]), which the implicit integrator needs when an input
//! depends on the state. Parameters are program inputs, so `--param` needs no recompilation.
//! The runtime crate never sees any of this: the facade wraps the programs as a controller.

use super::api::Model;
use super::error::{ModelError, ModelErrorKind, quote};
use super::lower::{Built, build, eval_str};
use super::meaning::{Allow, Scope, Val};
use super::schema::{Doc, NumOrExpr};
use super::source::Src;
use crate::expr::{Context, ExprId, Node};
use crate::ir::{self, Lowering, Output, Program, Signature, Var};
use toml::Spanned;

/// The driven inputs of a simulation, compiled (see the module docs).
#[derive(Clone, Debug)]
pub struct InputLaw {
    /// The driven inputs' indices into `INPUTS`, ascending; the other inputs keep their
    /// value (the `[inputs]` default in the open loop, the operating point's under LQR).
    pub driven: Vec<usize>,
    /// `r_driven(q, u, t, p)`: one output of `driven.len()` rows.
    pub values: Program,
    /// `∂r_driven/∂x`: one output of `driven.len() × (nq + nu)`, row-major.
    pub jacobian_x: Program,
    /// Whether any driven input depends on the state (else `∂r/∂x = 0`).
    pub state_dependent: bool,
}

/// One input expression and where it was written.
struct Entry<'a> {
    src: Src<'a>,
    name: Spanned<String>,
    value: Spanned<NumOrExpr>,
    what: String,
}

impl Model {
    /// The model's `[simulation.inputs]`, with `overrides` (`simulate --input NAME=EXPR`, as
    /// `(NAME, EXPR)`) replacing or adding entries, compiled (see the module docs). Errors
    /// name the file, line and column, or `--input` and the column in the flag's value.
    pub fn input_law(&self, overrides: &[(String, String)]) -> Result<InputLaw, ModelError> {
        let src = Src {
            path: &self.path,
            text: &self.text,
        };
        let texts: Vec<String> = overrides.iter().map(|(n, e)| format!("{n}={e}")).collect();
        let mut entries = file_entries(src, &self.doc);
        for ((n, e), text) in overrides.iter().zip(&texts) {
            let src = Src {
                path: "--input",
                text,
            };
            let name = Spanned::new(0..n.len(), n.clone());
            let value = Spanned::new(n.len() + 1..text.len(), NumOrExpr::Expr(e.clone()));
            entries.retain(|x| x.name.get_ref() != n);
            entries.push(Entry {
                src,
                name,
                value,
                what: format!("--input {n}"),
            });
        }
        let mut ctx = Context::new();
        let b = build(&mut ctx, src, &self.doc, self.rates_consistent.into())?;
        let exprs = lower_entries(&mut ctx, &b, &self.names, &entries)?;
        compile(&ctx, &b, exprs).map_err(|e| {
            ModelError::whole_file(
                &self.path,
                ModelErrorKind::Value,
                format!("simulation inputs: {e}"),
            )
        })
    }
}

/// The entries of `[simulation.inputs]`, in file order.
fn file_entries<'a>(src: Src<'a>, doc: &Doc) -> Vec<Entry<'a>> {
    let table = doc
        .simulation
        .as_ref()
        .and_then(|s| s.get_ref().inputs.as_ref());
    table.map_or(vec![], |t| {
        t.get_ref()
            .0
            .iter()
            .map(|(k, v)| Entry {
                src,
                name: k.clone(),
                value: v.clone(),
                what: format!("simulation.inputs.{}", k.get_ref()),
            })
            .collect()
    })
}

/// Check `[simulation.inputs]` of a document being read (the model's validator).
pub(super) fn check(
    ctx: &mut Context,
    src: Src<'_>,
    doc: &Doc,
    b: &Built,
    names: &super::lower::Names,
) -> Result<(), ModelError> {
    let entries = file_entries(src, doc);
    if !entries.is_empty() {
        lower_entries(ctx, b, names, &entries)?;
    }
    Ok(())
}

/// Each entry as `(input index, scalar of t, q, u, p)`, sorted by input index.
fn lower_entries(
    ctx: &mut Context,
    b: &Built,
    names: &super::lower::Names,
    entries: &[Entry<'_>],
) -> Result<Vec<(usize, ExprId)>, ModelError> {
    let points: Vec<_> = b.point_names.iter().map(|p| p.1).collect();
    let mut world = b.world.clone();
    let scope = Scope {
        names,
        params: &b.params,
        inputs: &b.inputs,
        q: &b.q,
        u: &b.u,
        frames: &b.frames,
        points: &points,
        inertial: b.inertial,
        frames_ready: b.frames.len(),
        points_ready: points.len(),
        allow: Allow::All,
        exprs: &b.exprs,
        defs: &b.defs,
    };
    let mut out: Vec<(usize, ExprId)> = Vec::new();
    for e in entries {
        let n = e.name.get_ref();
        let Some(slot) = input_index(names, n) else {
            let known = input_list(names);
            return Err(e.src.at(
                &e.name.span(),
                ModelErrorKind::Name,
                format!(
                    "{}: {} is not an input of this model; {known}",
                    e.what,
                    quote(n)
                ),
            ));
        };
        let text = match e.value.get_ref() {
            // A number is read as the exact decimal it prints as (as in expressions).
            NumOrExpr::Num(x) if x.is_finite() => Spanned::new(e.value.span(), format!("{x:?}")),
            NumOrExpr::Num(x) => {
                return Err(e.src.at(
                    &e.value.span(),
                    ModelErrorKind::Value,
                    format!("{}: {x} must be finite", e.what),
                ));
            }
            NumOrExpr::Expr(s) => Spanned::new(e.value.span(), s.clone()),
        };
        let v = eval_str(ctx, &mut world, &scope, &e.src, &text, &e.what)?;
        let x = match v {
            Val::S(x) => x,
            Val::V(_) => {
                return Err(e.src.in_expr(
                    &text,
                    0,
                    ModelErrorKind::Type,
                    format!(
                        "{}: {} is a vector; an input is a scalar",
                        e.what,
                        quote(text.get_ref())
                    ),
                ));
            }
        };
        if let Some(why) = foreign_atom(ctx, b, x) {
            return Err(e.src.in_expr(
                &text,
                0,
                ModelErrorKind::Type,
                format!(
                    "{}: {} {why}; an input may be an expression of t, the coordinates, \
                     the speeds and the parameters",
                    e.what,
                    quote(text.get_ref())
                ),
            ));
        }
        out.push((slot, x));
    }
    out.sort_by_key(|p| p.0);
    Ok(out)
}

fn input_index(names: &super::lower::Names, n: &str) -> Option<usize> {
    match names.get(n) {
        Some((super::meaning::Sym::Input(i), _)) => Some(*i),
        _ => None,
    }
}

fn input_list(names: &super::lower::Names) -> String {
    let mut ins: Vec<(usize, &String)> = names
        .iter()
        .filter_map(|(k, (s, _))| match s {
            super::meaning::Sym::Input(i) => Some((*i, k)),
            _ => None,
        })
        .collect();
    ins.sort();
    if ins.is_empty() {
        "it has no [inputs]".into()
    } else {
        let v: Vec<&str> = ins.iter().map(|p| p.1.as_str()).collect();
        format!("its inputs are: {}", v.join(", "))
    }
}

/// Why `e` is not a function of `t, q, u, p` alone: it uses an input or a rate `q'`.
fn foreign_atom(ctx: &Context, b: &Built, e: ExprId) -> Option<String> {
    for n in ctx.topo_order(&[e]) {
        if let Node::Dyn { sym, order } = ctx.node(n) {
            let name = ctx.symbol_name(*sym);
            if b.inputs.contains(&n) {
                return Some(format!("uses the input {}", quote(name)));
            }
            if *order > 0 {
                return Some(format!(
                    "uses the rate {}' (velocities of points that are not set from speeds \
                     do too); write it with speeds",
                    name
                ));
            }
        }
    }
    None
}

/// The values and Jacobian programs of `exprs`.
fn compile(
    ctx: &Context,
    b: &Built,
    exprs: Vec<(usize, ExprId)>,
) -> Result<InputLaw, crate::error::CodegenError> {
    let sig = Signature::new(&b.q, &b.u, &[], &b.params, &[]);
    let mut l = Lowering::new(ctx, &sig);
    let mut data = Vec::with_capacity(exprs.len());
    for &(_, e) in &exprs {
        data.push(l.expr(e, "inputs")?);
    }
    let out = Output {
        name: "inputs".into(),
        rows: exprs.len(),
        cols: 1,
        data,
    };
    let (nary, stats) = ir::optimize_nary(l.finish(vec![out]), "lower", &mut |_, _| {});
    let wrt: Vec<Var> = (0..b.q.len())
        .map(Var::Q)
        .chain((0..b.u.len()).map(Var::U))
        .collect();
    let jac = ir::diff::jacobian(&nary, &wrt, "inputs_jacobian_x");
    let (jac, jstats) = ir::optimize_nary(jac, "diff", &mut |_, _| {});
    let (jacobian_x, _) = ir::optimize_binary(jac, jstats, &mut |_, _| {});
    let (values, _) = ir::optimize_binary(nary, stats, &mut |_, _| {});
    let state_dependent = exprs.iter().any(|&(_, e)| {
        ctx.topo_order(&[e])
            .into_iter()
            .any(|n| b.q.contains(&n) || b.u.contains(&n))
    });
    Ok(InputLaw {
        driven: exprs.iter().map(|p| p.0).collect(),
        values,
        jacobian_x,
        state_dependent,
    })
}
