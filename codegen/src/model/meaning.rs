//! The meaning of an expression ([`super::parse::Ast`]): a scalar [`ExprId`] or a
//! [`Vector`], built in a [`Context`] against the model's names and the [`World`] built so far.
//!
//! Types are checked as the tree is walked: `+ −` need two scalars or two vectors, `*` at
//! most one vector, `/` and `**` a scalar on the right, functions scalars (see [`super::meaning_call`]).
//! `a ** b`: an integer constant `b` is `pow`, `1/2` is `sqrt`, `−1/2` is `1/sqrt`, anything
//! else `exp(b log a)`. `q'` is `d/dt q` (a coordinate only); in `[outputs]` a speed's `u'`
//! is its acceleration (from the solved dynamics).

use super::error::{ModelError, ModelErrorKind, quote};
use super::expressions::Defs;
use super::parse::{Ast, AstKind, BinOp};
use super::source::Src;
use crate::expr::{Context, ExprId, Rational};
use crate::mechanics::{FrameId, PointId, Vector, World};
use std::collections::HashMap;
use std::ops::Range;
use toml::Spanned;

/// What a declared name denotes. Frames and points count from 0 (the inertial frame and
/// the origin), then `[[frames]]` / `[[points]]` in file order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Sym {
    Param(usize),
    Input(usize),
    Coord(usize),
    Speed(usize),
    Time,
    Frame(usize),
    Point(usize),
    /// The `i`-th entry of `[expressions]`.
    Expr(usize),
}

impl Sym {
    pub(crate) fn what(self) -> &'static str {
        match self {
            Sym::Param(_) => "a parameter",
            Sym::Input(_) => "an input",
            Sym::Coord(_) => "a coordinate",
            Sym::Speed(_) => "a speed",
            Sym::Time => "the time",
            Sym::Frame(_) => "a frame",
            Sym::Point(_) => "a point",
            Sym::Expr(_) => "an expression",
        }
    }
}

/// A value: scalar or vector.
#[derive(Clone, Debug)]
pub(crate) enum Val {
    S(ExprId),
    V(Vector),
}

/// What an expression may use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Allow {
    /// Everything declared (so far, for frames and points).
    All,
    /// No speeds and no `q'` (configuration constraints).
    Configuration,
    /// Parameters and numbers only (operating point, simulation, masses).
    Constants,
    /// Everything, and the accelerations `u'` (`[outputs]`).
    Outputs,
}

/// The names functions may not be declared as (and `pi`, `t`).
pub(crate) const RESERVED: &[&str] = &[
    "t",
    "pi",
    "sin",
    "cos",
    "tan",
    "asin",
    "acos",
    "atan",
    "atan2",
    "sinh",
    "cosh",
    "tanh",
    "exp",
    "log",
    "sqrt",
    "abs",
    "sign",
    "heaviside",
    "min",
    "max",
    "dot",
    "cross",
    "normalize",
    "magnitude",
    "pos",
    "vel",
    "ang_vel",
];

/// Everything an expression is evaluated against.
pub(crate) struct Scope<'a> {
    pub names: &'a HashMap<String, (Sym, Range<usize>)>,
    /// Symbols: parameters, inputs, coordinates, speeds.
    pub params: &'a [ExprId],
    pub inputs: &'a [ExprId],
    pub q: &'a [ExprId],
    pub u: &'a [ExprId],
    pub frames: &'a [FrameId],
    pub points: &'a [PointId],
    pub inertial: FrameId,
    /// Frame and point declaration order: the first `frames_ready` frames and the first
    /// `points_ready` points may be used.
    pub frames_ready: usize,
    pub points_ready: usize,
    pub allow: Allow,
    /// The values of `[expressions]` in this scope's context, and their definitions.
    pub exprs: &'a [ExprId],
    pub defs: &'a Defs,
}

/// One expression string being evaluated: for located messages.
pub(crate) struct At<'s> {
    pub src: &'s Src<'s>,
    pub expr: &'s Spanned<String>,
    pub what: &'s str,
}

impl At<'_> {
    pub(crate) fn err(&self, span: &Range<usize>, kind: ModelErrorKind, msg: &str) -> ModelError {
        let text = self.expr.get_ref();
        let shown = text
            .get(span.clone())
            .filter(|s| !s.is_empty())
            .unwrap_or(text);
        self.src.in_expr(
            self.expr,
            span.start,
            kind,
            format!("{}: {} {msg}", self.what, quote(shown)),
        )
    }
}

pub(super) fn mech(at: &At<'_>, span: &Range<usize>, e: impl std::fmt::Display) -> ModelError {
    at.err(
        span,
        ModelErrorKind::Value,
        &format!("cannot be evaluated: {e}"),
    )
}

impl Scope<'_> {
    /// Evaluate `ast`.
    pub(crate) fn eval(
        &self,
        ctx: &mut Context,
        world: &mut World,
        at: &At<'_>,
        ast: &Ast,
    ) -> Result<Val, ModelError> {
        let sp = &ast.span;
        Ok(match &ast.kind {
            AstKind::Num(r) => Val::S(ctx.num(*r)),
            AstKind::Name(n) if n == "pi" && !self.names.contains_key(n) => Val::S(ctx.pi()),
            AstKind::Name(n) => self.name(ctx, at, sp, n)?,
            AstKind::Prime(n) => self.prime(ctx, at, sp, n)?,
            AstKind::Unit(f, axis) => {
                self.no_rates(at, sp)?;
                let fr = self.frame(at, sp, f)?;
                Val::V(Vector::unit(ctx, fr, *axis))
            }
            AstKind::Neg(a) => match self.eval(ctx, world, at, a)? {
                Val::S(s) => Val::S(ctx.neg(s)),
                Val::V(v) => Val::V(v.neg(ctx)),
            },
            AstKind::Bin(op, a, b) => self.binary(ctx, world, at, sp, *op, a, b)?,
            AstKind::Call(name, args) => self.call(ctx, world, at, ast, name, args)?,
        })
    }

    /// A name's value: a symbol, time, or an `[expressions]` value; frames and points are
    /// no values.
    fn name(
        &self,
        ctx: &mut Context,
        at: &At<'_>,
        sp: &Range<usize>,
        n: &str,
    ) -> Result<Val, ModelError> {
        Ok(match self.lookup(at, sp, n)? {
            Sym::Param(i) => Val::S(self.params[i]),
            Sym::Input(i) => {
                self.input(at, sp)?;
                Val::S(self.inputs[i])
            }
            Sym::Coord(i) => {
                self.state(at, sp, false)?;
                Val::S(self.q[i])
            }
            Sym::Speed(i) => {
                self.state(at, sp, true)?;
                Val::S(self.u[i])
            }
            Sym::Time => Val::S(self.time(ctx, at, sp)?),
            Sym::Expr(i) => self.expression(at, sp, i)?,
            Sym::Frame(_) => {
                return Err(at.err(
                    sp,
                    ModelErrorKind::Type,
                    "is a frame, not a value (use its unit vectors, e.g. A.x, or ang_vel(A))",
                ));
            }
            Sym::Point(_) => {
                return Err(at.err(
                    sp,
                    ModelErrorKind::Type,
                    "is a point, not a value (use pos(P, Q) or vel(P))",
                ));
            }
        })
    }

    /// `n'`: a coordinate's rate `d/dt q` (not in configuration constraints), or in
    /// `[outputs]` a speed's acceleration.
    fn prime(
        &self,
        ctx: &mut Context,
        at: &At<'_>,
        sp: &Range<usize>,
        n: &str,
    ) -> Result<Val, ModelError> {
        Ok(match self.lookup(at, sp, n)? {
            Sym::Coord(i) => {
                if matches!(self.allow, Allow::Configuration) {
                    return Err(at.err(
                        sp,
                        ModelErrorKind::Type,
                        "is a coordinate rate, not allowed here",
                    ));
                }
                self.state(at, sp, false)?;
                Val::S(ctx.diff_t(self.q[i]))
            }
            Sym::Speed(i) if self.allow == Allow::Outputs => Val::S(ctx.diff_t(self.u[i])),
            Sym::Speed(_) => {
                return Err(at.err(
                    sp,
                    ModelErrorKind::Type,
                    "is an acceleration, available in [outputs] only (elsewhere only \
                     coordinates have a time derivative, q')",
                ));
            }
            other => {
                return Err(at.err(
                    sp,
                    ModelErrorKind::Type,
                    &format!(
                        "takes the time derivative of {}; only coordinates have one (q')",
                        other.what()
                    ),
                ));
            }
        })
    }

    /// `a op b`, with the types checked (see the module docs).
    #[allow(clippy::too_many_arguments)]
    fn binary(
        &self,
        ctx: &mut Context,
        world: &mut World,
        at: &At<'_>,
        sp: &Range<usize>,
        op: BinOp,
        a: &Ast,
        b: &Ast,
    ) -> Result<Val, ModelError> {
        let x = self.eval(ctx, world, at, a)?;
        let y = self.eval(ctx, world, at, b)?;
        let mismatch = |msg: &str| Err(at.err(sp, ModelErrorKind::Type, msg));
        Ok(match (op, x, y) {
            (BinOp::Add, Val::S(x), Val::S(y)) => Val::S(ctx.add(x, y)),
            (BinOp::Sub, Val::S(x), Val::S(y)) => Val::S(ctx.sub(x, y)),
            (BinOp::Add, Val::V(x), Val::V(y)) => Val::V(x.add(ctx, &y)),
            (BinOp::Sub, Val::V(x), Val::V(y)) => Val::V(x.sub(ctx, &y)),
            (BinOp::Add | BinOp::Sub, _, _) => {
                return mismatch("adds a scalar and a vector");
            }
            (BinOp::Mul, Val::S(x), Val::S(y)) => Val::S(ctx.mul(x, y)),
            (BinOp::Mul, Val::S(s), Val::V(v)) | (BinOp::Mul, Val::V(v), Val::S(s)) => {
                Val::V(v.scale(ctx, s))
            }
            (BinOp::Mul, Val::V(_), Val::V(_)) => {
                return mismatch("multiplies two vectors; use dot(a, b) or cross(a, b)");
            }
            (BinOp::Div | BinOp::Pow, _, Val::V(_)) => {
                return Err(at.err(
                    &b.span,
                    ModelErrorKind::Type,
                    "is a vector where a scalar is expected",
                ));
            }
            (BinOp::Div, Val::S(x), Val::S(y)) => Val::S(ctx.div(x, y)),
            (BinOp::Div, Val::V(v), Val::S(y)) => {
                let one = ctx.one();
                let r = ctx.div(one, y);
                Val::V(v.scale(ctx, r))
            }
            (BinOp::Pow, Val::V(_), _) => {
                return Err(at.err(
                    &a.span,
                    ModelErrorKind::Type,
                    "is a vector where a scalar is expected",
                ));
            }
            (BinOp::Pow, Val::S(x), Val::S(y)) => Val::S(power(ctx, x, y)),
        })
    }

    /// Evaluate `ast` as a vector (the number 0 is the zero vector).
    pub(crate) fn vector(
        &self,
        ctx: &mut Context,
        world: &mut World,
        at: &At<'_>,
        ast: &Ast,
    ) -> Result<Vector, ModelError> {
        match self.eval(ctx, world, at, ast)? {
            Val::V(v) => Ok(v),
            Val::S(s) if ctx.is_zero(s) => Ok(Vector::zero()),
            Val::S(_) => Err(at.err(
                &ast.span,
                ModelErrorKind::Type,
                "is a scalar where a vector is expected",
            )),
        }
    }

    fn lookup(&self, at: &At<'_>, sp: &Range<usize>, n: &str) -> Result<Sym, ModelError> {
        if n == "t" {
            return Ok(Sym::Time);
        }
        match self.names.get(n) {
            Some((s, _)) => Ok(*s),
            None => Err(at.err(sp, ModelErrorKind::Name, "is not a declared name")),
        }
    }

    pub(super) fn no_rates(&self, at: &At<'_>, sp: &Range<usize>) -> Result<(), ModelError> {
        match self.allow {
            Allow::Constants => Err(at.err(
                sp,
                ModelErrorKind::Type,
                "is not a constant; only parameters and numbers are allowed here",
            )),
            _ => Ok(()),
        }
    }

    fn input(&self, at: &At<'_>, sp: &Range<usize>) -> Result<(), ModelError> {
        match self.allow {
            Allow::Constants => Err(at.err(
                sp,
                ModelErrorKind::Type,
                "is an input; only parameters and numbers are allowed here",
            )),
            _ => Ok(()),
        }
    }

    fn state(&self, at: &At<'_>, sp: &Range<usize>, speed: bool) -> Result<(), ModelError> {
        match self.allow {
            Allow::Constants => Err(at.err(
                sp,
                ModelErrorKind::Type,
                "is a state variable; only parameters and numbers are allowed here",
            )),
            Allow::Configuration if speed => Err(at.err(
                sp,
                ModelErrorKind::Type,
                "is a speed; a configuration constraint may depend on coordinates only",
            )),
            _ => Ok(()),
        }
    }

    fn time(
        &self,
        ctx: &mut Context,
        at: &At<'_>,
        sp: &Range<usize>,
    ) -> Result<ExprId, ModelError> {
        match self.allow {
            Allow::Constants => Err(at.err(
                sp,
                ModelErrorKind::Type,
                "is the time; only parameters and numbers are allowed here",
            )),
            _ => Ok(ctx.time()),
        }
    }

    pub(super) fn frame(
        &self,
        at: &At<'_>,
        sp: &Range<usize>,
        n: &str,
    ) -> Result<FrameId, ModelError> {
        match self.lookup(at, sp, n)? {
            Sym::Frame(i) if i < self.frames_ready => Ok(self.frames[i]),
            Sym::Frame(_) => Err(at.err(
                sp,
                ModelErrorKind::Order,
                "uses a frame declared further down; a frame or point may use only the \
                 frames and points above it",
            )),
            other => Err(at.err(
                sp,
                ModelErrorKind::Type,
                &format!("is {}, not a frame", other.what()),
            )),
        }
    }

    pub(super) fn point_arg(&self, at: &At<'_>, a: &Ast) -> Result<PointId, ModelError> {
        let AstKind::Name(n) = &a.kind else {
            return Err(at.err(&a.span, ModelErrorKind::Type, "is not a point's name"));
        };
        self.no_rates(at, &a.span)?;
        match self.lookup(at, &a.span, n)? {
            Sym::Point(i) if i < self.points_ready => Ok(self.points[i]),
            Sym::Point(_) => Err(at.err(
                &a.span,
                ModelErrorKind::Order,
                "uses a point declared further down; a frame or point may use only the \
                 frames and points above it",
            )),
            other => Err(at.err(
                &a.span,
                ModelErrorKind::Type,
                &format!("is {}, not a point", other.what()),
            )),
        }
    }
}

/// `a ** b`: see the module docs.
fn power(ctx: &mut Context, a: ExprId, b: ExprId) -> ExprId {
    if let Some(r) = ctx.as_num(b) {
        if r.is_integer() {
            if let Ok(e) = i32::try_from(r.numer()) {
                return ctx.pow(a, e);
            }
        }
        if r == Rational::new(1, 2).unwrap_or(Rational::ONE) {
            return ctx.sqrt(a);
        }
        if r == Rational::new(-1, 2).unwrap_or(Rational::ONE) {
            let s = ctx.sqrt(a);
            return ctx.pow(s, -1);
        }
    }
    let l = ctx.log(a);
    let bl = ctx.mul(b, l);
    ctx.exp(bl)
}
