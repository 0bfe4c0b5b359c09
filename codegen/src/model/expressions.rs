//! `[expressions]`: named scalar expressions, `name = "expression"`, in file order (third
//! version of the format; `tools/model_sympy.py` is the meaning).
//!
//! Each may use parameters, inputs, coordinates, speeds, `t`, `q'` and the expressions
//! above it, never frames or points (so an expression is always a scalar), and every
//! expression below `[parameters]` may use it: a use stands for the expression's value. A
//! name is declared once in the one namespace of the file. What is checked here, before
//! anything is built, with the definition's position: unknown names, frames, points and
//! unit vectors, an expression that uses itself or one further down (a cycle is named as
//! such: `a → b → a`). What an expression uses ([`Uses`]) is recorded, so that a use where
//! less is allowed (a mass, the operating point: constants only; a configuration
//! constraint: no speeds) is refused at the use, naming what the expression depends on.

use super::error::{ModelError, ModelErrorKind, quote};
use super::lower::Names;
use super::meaning::{Allow, At, Scope, Sym, Val};
use super::parse::{Ast, AstKind, parse};
use super::schema::{Doc, Expr};
use super::source::Src;
use crate::expr::ExprId;
use std::ops::Range;
use toml::Spanned;

/// What an expression depends on, through the expressions it uses too.
#[derive(Clone, Debug, Default)]
pub(crate) struct Uses {
    /// The first thing that is not a constant (`"the coordinate `q1`"`), if any.
    pub nonconstant: Option<String>,
    /// The first speed or coordinate rate, if any.
    pub rate: Option<String>,
}

/// One definition.
#[derive(Clone, Debug)]
pub(crate) struct Def {
    pub name: Spanned<String>,
    pub text: Expr,
    pub ast: Ast,
    pub uses: Uses,
}

/// The definitions of `[expressions]`, in file order (`Sym::Expr(i)` is the `i`-th).
#[derive(Clone, Debug, Default)]
pub(crate) struct Defs(pub Vec<Def>);

/// Every name (and `q'`) an expression tree mentions, with its span.
fn mentions<'a>(ast: &'a Ast, out: &mut Vec<(&'a str, bool, &'a Range<usize>)>) {
    match &ast.kind {
        AstKind::Num(_) => {}
        AstKind::Name(n) => out.push((n, false, &ast.span)),
        AstKind::Prime(n) => out.push((n, true, &ast.span)),
        AstKind::Unit(n, _) => out.push((n, false, &ast.span)),
        AstKind::Neg(a) => mentions(a, out),
        AstKind::Bin(_, a, b) => {
            mentions(a, out);
            mentions(b, out);
        }
        AstKind::Call(_, args) => args.iter().for_each(|a| mentions(a, out)),
    }
}

/// Does definition `from` reach `target` through the expressions it uses?
fn reaches(defs: &[(Ast, Vec<usize>)], from: usize, target: usize, seen: &mut Vec<bool>) -> bool {
    if from == target {
        return true;
    }
    if std::mem::replace(&mut seen[from], true) {
        return false;
    }
    defs[from].1.iter().any(|&j| reaches(defs, j, target, seen))
}

/// Read and check `[expressions]` against the declared `names` (see the module docs).
pub(crate) fn read(src: &Src<'_>, doc: &Doc, names: &Names) -> Result<Defs, ModelError> {
    let Some(table) = &doc.expressions else {
        return Ok(Defs::default());
    };
    let entries = &table.get_ref().0;
    let mut parsed: Vec<(Ast, Vec<usize>)> = Vec::with_capacity(entries.len());
    for (k, v) in entries {
        let what = format!("expressions.{}", k.get_ref());
        let at = At {
            src,
            expr: v,
            what: &what,
        };
        let ast = parse(v.get_ref())
            .map_err(|pe| at.err(&pe.span, ModelErrorKind::Expression, &pe.message))?;
        let mut m = Vec::new();
        mentions(&ast, &mut m);
        let used = m
            .iter()
            .filter_map(|(n, _, _)| match names.get(*n) {
                Some((Sym::Expr(j), _)) => Some(*j),
                _ => None,
            })
            .collect();
        parsed.push((ast, used));
    }
    let mut defs: Vec<Def> = Vec::with_capacity(entries.len());
    for (i, (k, v)) in entries.iter().enumerate() {
        let what = format!("expressions.{}", k.get_ref());
        let at = At {
            src,
            expr: v,
            what: &what,
        };
        let ast = parsed[i].0.clone();
        let mut m = Vec::new();
        mentions(&ast, &mut m);
        let mut uses = Uses::default();
        for (n, prime, span) in m {
            let sym = match names.get(n) {
                Some((s, _)) => *s,
                None if n == "t" => Sym::Time,
                None if n == "pi" && !prime => continue,
                None => {
                    return Err(at.err(span, ModelErrorKind::Name, "is not a declared name"));
                }
            };
            let thing = |what: &str| Some(format!("{what} {}", quote(n)));
            match sym {
                Sym::Param(_) => {}
                Sym::Input(_) => uses.nonconstant = uses.nonconstant.or(thing("the input")),
                Sym::Coord(_) if prime => {
                    uses.rate = uses.rate.or(thing("the coordinate rate of"));
                    uses.nonconstant = uses.nonconstant.or(thing("the coordinate rate of"));
                }
                Sym::Coord(_) => uses.nonconstant = uses.nonconstant.or(thing("the coordinate")),
                Sym::Speed(_) => {
                    uses.rate = uses.rate.or(thing("the speed"));
                    uses.nonconstant = uses.nonconstant.or(thing("the speed"));
                }
                Sym::Time => uses.nonconstant = uses.nonconstant.or(Some("the time t".into())),
                Sym::Frame(_) | Sym::Point(_) => {
                    return Err(at.err(
                        span,
                        ModelErrorKind::Type,
                        &format!(
                            "is {}; an expression is a scalar of parameters, inputs, \
                             coordinates, speeds, t, q' and the expressions above it",
                            sym.what()
                        ),
                    ));
                }
                Sym::Expr(j) if j < i => {
                    let u = &defs[j].uses;
                    uses.nonconstant = uses.nonconstant.or(u.nonconstant.clone());
                    uses.rate = uses.rate.or(u.rate.clone());
                }
                Sym::Expr(j) => {
                    let msg = if j == i {
                        "refers to itself (a cycle)".to_string()
                    } else if reaches(&parsed, j, i, &mut vec![false; parsed.len()]) {
                        format!(
                            "is part of a cycle: {me} uses {n}, which uses {me}",
                            me = quote(k.get_ref()),
                            n = quote(n)
                        )
                    } else {
                        let (line, _) =
                            super::error::line_column(src.text, entries[j].0.span().start);
                        format!(
                            "is defined further down (line {line}); an expression may use only \
                             the expressions above it"
                        )
                    };
                    return Err(at.err(span, ModelErrorKind::Order, &msg));
                }
            }
        }
        defs.push(Def {
            name: k.clone(),
            text: v.clone(),
            ast,
            uses,
        });
    }
    Ok(Defs(defs))
}

impl Scope<'_> {
    /// The value of the expression `i` used at `sp`, if this scope allows what it uses.
    pub(crate) fn expression(
        &self,
        at: &At<'_>,
        sp: &Range<usize>,
        i: usize,
    ) -> Result<Val, ModelError> {
        let def = &self.defs.0[i];
        let refuse = |what: &String, rule: &str| {
            Err(at.err(
                sp,
                ModelErrorKind::Type,
                &format!("is an expression that uses {what}; {rule}"),
            ))
        };
        match (self.allow, &def.uses) {
            (
                Allow::Constants,
                Uses {
                    nonconstant: Some(w),
                    ..
                },
            ) => {
                return refuse(w, "only parameters and numbers are allowed here");
            }
            (Allow::Configuration, Uses { rate: Some(w), .. }) => {
                return refuse(
                    w,
                    "a configuration constraint may depend on coordinates only",
                );
            }
            _ => {}
        }
        match self.exprs.get(i) {
            Some(&e) => Ok(Val::S(e)),
            None => Err(at.err(
                sp,
                ModelErrorKind::Order,
                "is an expression defined further down",
            )),
        }
    }
}

/// Evaluate the definitions in order in `scope`'s context (each sees those above it):
/// `only` picks the ones to build (others are 0, never read: see `Constants::value`).
pub(crate) fn values(
    ctx: &mut crate::expr::Context,
    world: &mut crate::mechanics::World,
    scope: &Scope<'_>,
    src: &Src<'_>,
    only: &dyn Fn(usize, &Def) -> bool,
) -> Result<Vec<ExprId>, ModelError> {
    let mut out: Vec<ExprId> = Vec::with_capacity(scope.defs.0.len());
    for (i, def) in scope.defs.0.iter().enumerate() {
        if !only(i, def) {
            out.push(ctx.zero());
            continue;
        }
        let inner = Scope {
            exprs: &out,
            frames_ready: 0,
            points_ready: 0,
            ..*scope
        };
        let what = format!("expressions.{}", def.name.get_ref());
        let at = At {
            src,
            expr: &def.text,
            what: &what,
        };
        let v = inner.eval(ctx, world, &at, &def.ast)?;
        if let Err(err) = ctx.check() {
            return Err(at.err(
                &(0..def.text.get_ref().len()),
                ModelErrorKind::Value,
                &err.to_string(),
            ));
        }
        match v {
            Val::S(s) => out.push(s),
            Val::V(_) => {
                return Err(at.err(
                    &def.ast.span,
                    ModelErrorKind::Type,
                    "is a vector; an expression is a scalar",
                ));
            }
        }
    }
    Ok(out)
}
