//! The non-smooth functions of the expression language: `abs(x)`, `sign(x)`,
//! `heaviside(x)` (`heaviside(0) = 1/2`), `min(a, b, …)` and `max(a, b, …)` (two or more
//! scalar arguments, folded left: `min(a, b, c) = min(min(a, b), c)`, which is SymPy's
//! n-ary `Min`). The meaning is `tools/model_sympy.py`'s `SCALAR_FUNCS`.

use super::error::{ModelError, ModelErrorKind};
use super::meaning::{At, Scope, Val};
use super::parse::Ast;
use crate::expr::{Context, ExprId};
use crate::mechanics::World;

impl Scope<'_> {
    /// `name(args…)` if `name` is a non-smooth function (`None` otherwise).
    pub(crate) fn nonsmooth_call(
        &self,
        ctx: &mut Context,
        world: &mut World,
        at: &At<'_>,
        call: &Ast,
        name: &str,
        args: &[Ast],
    ) -> Result<Option<ExprId>, ModelError> {
        let one = match name {
            "abs" | "sign" | "heaviside" => true,
            "min" | "max" => false,
            _ => return Ok(None),
        };
        let n = args.len();
        if (one && n != 1) || (!one && n < 2) {
            let takes = if one { "1" } else { "2 or more" };
            let plural = if n == 1 { "" } else { "s" };
            return Err(at.err(
                &call.span,
                ModelErrorKind::Type,
                &format!("calls {name} with {n} argument{plural}; it takes {takes}"),
            ));
        }
        let mut vals = Vec::with_capacity(n);
        for a in args {
            match self.eval(ctx, world, at, a)? {
                Val::S(s) => vals.push(s),
                Val::V(_) => {
                    return Err(at.err(
                        &a.span,
                        ModelErrorKind::Type,
                        "is a vector where a scalar is expected",
                    ));
                }
            }
        }
        let first = vals[0];
        Ok(Some(match name {
            "abs" => ctx.abs(first),
            "sign" => ctx.sign(first),
            "heaviside" => ctx.heaviside(first),
            "min" => vals[1..].iter().fold(first, |m, &v| ctx.min(m, v)),
            _ => vals[1..].iter().fold(first, |m, &v| ctx.max(m, v)),
        }))
    }
}
