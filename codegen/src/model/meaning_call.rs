//! Calls of named functions in an expression: the elementary functions, `atan2`, the
//! non-smooth ones ([`super::nonsmooth_call`]), and the vector ones: `dot`, `cross`,
//! `magnitude`, `normalize`, `pos(P, Q)` (P − Q), `vel(P)` and `ang_vel(A)` in the inertial
//! frame.

use super::error::{ModelError, ModelErrorKind};
use super::meaning::{At, Scope, Val, mech};
use super::parse::{Ast, AstKind};
use crate::expr::{Context, Func};
use crate::mechanics::World;

impl Scope<'_> {
    /// `name(args)`.
    pub(super) fn call(
        &self,
        ctx: &mut Context,
        world: &mut World,
        at: &At<'_>,
        ast: &Ast,
        name: &str,
        args: &[Ast],
    ) -> Result<Val, ModelError> {
        let sp = &ast.span;
        let scalar = |v: Val, a: &Ast| match v {
            Val::S(s) => Ok(s),
            Val::V(_) => Err(at.err(
                &a.span,
                ModelErrorKind::Type,
                "is a vector where a scalar is expected",
            )),
        };
        let want = |n: usize| {
            if args.len() == n {
                Ok(())
            } else {
                Err(at.err(
                    sp,
                    ModelErrorKind::Type,
                    &format!("calls {name} with {} argument(s); it takes {n}", args.len()),
                ))
            }
        };
        if let Some(v) = self.nonsmooth_call(ctx, world, at, ast, name, args)? {
            return Ok(Val::S(v));
        }
        if let Some(f) = func(name) {
            want(1)?;
            let x = self.eval(ctx, world, at, &args[0])?;
            let x = scalar(x, &args[0])?;
            return Ok(Val::S(ctx.fun(f, x)));
        }
        Ok(match name {
            "atan2" => {
                want(2)?;
                let y = self.eval(ctx, world, at, &args[0])?;
                let y = scalar(y, &args[0])?;
                let x = self.eval(ctx, world, at, &args[1])?;
                let x = scalar(x, &args[1])?;
                Val::S(ctx.atan2(y, x))
            }
            "dot" | "cross" => {
                want(2)?;
                let a = self.vector(ctx, world, at, &args[0])?;
                let b = self.vector(ctx, world, at, &args[1])?;
                if name == "dot" {
                    Val::S(world.dot(ctx, &a, &b).map_err(|e| mech(at, sp, e))?)
                } else {
                    Val::V(
                        world
                            .cross_in(ctx, &a, &b, true)
                            .map_err(|e| mech(at, sp, e))?,
                    )
                }
            }
            "magnitude" | "normalize" => {
                want(1)?;
                let a = self.vector(ctx, world, at, &args[0])?;
                let aa = world.dot(ctx, &a, &a).map_err(|e| mech(at, sp, e))?;
                let m = ctx.sqrt(aa);
                if name == "magnitude" {
                    Val::S(m)
                } else {
                    let one = ctx.one();
                    let r = ctx.div(one, m);
                    Val::V(a.scale(ctx, r))
                }
            }
            "pos" => {
                want(2)?;
                let p = self.point_arg(at, &args[0])?;
                let q = self.point_arg(at, &args[1])?;
                Val::V(world.pos_from(ctx, p, q).map_err(|e| mech(at, sp, e))?)
            }
            "vel" => {
                want(1)?;
                self.no_rates(at, sp)?;
                let p = self.point_arg(at, &args[0])?;
                Val::V(
                    world
                        .vel(ctx, p, self.inertial)
                        .map_err(|e| mech(at, sp, e))?,
                )
            }
            "ang_vel" => {
                want(1)?;
                self.no_rates(at, sp)?;
                let f = match &args[0].kind {
                    AstKind::Name(n) => self.frame(at, &args[0].span, n)?,
                    _ => {
                        return Err(at.err(
                            &args[0].span,
                            ModelErrorKind::Type,
                            "is not a frame's name",
                        ));
                    }
                };
                Val::V(
                    world
                        .ang_vel(ctx, f, self.inertial)
                        .map_err(|e| mech(at, sp, e))?,
                )
            }
            _ => {
                return Err(at.err(
                    sp,
                    ModelErrorKind::Name,
                    "calls an unknown function (known: sin cos tan asin acos atan \
                     atan2 sinh cosh tanh exp log sqrt abs sign heaviside min max dot \
                     cross normalize magnitude pos vel ang_vel)",
                ));
            }
        })
    }
}

/// The elementary function `name`, if it is one.
fn func(name: &str) -> Option<Func> {
    Some(match name {
        "sin" => Func::Sin,
        "cos" => Func::Cos,
        "tan" => Func::Tan,
        "asin" => Func::Asin,
        "acos" => Func::Acos,
        "atan" => Func::Atan,
        "sinh" => Func::Sinh,
        "cosh" => Func::Cosh,
        "tanh" => Func::Tanh,
        "exp" => Func::Exp,
        "log" => Func::Log,
        "sqrt" => Func::Sqrt,
        _ => return None,
    })
}
