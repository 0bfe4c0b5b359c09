//! Printing `abs`, `sign`, `heaviside`, `min` and `max` in the three styles:
//! text as the model language writes them (`abs(x)`, `heaviside(x)`, `min(a, b)`), SymPy as
//! `Abs(x)`, `sign(x)`, `Heaviside(x, 1/2)` (the value at 0 that the model language means),
//! `Min(a, b)`, `Max(a, b)`, and LaTeX as SymPy's `latex` writes them (`\left|x\right|`,
//! `\operatorname{sign}{\left(x \right)}`, `\theta\left(x\right)`, `\min\left(a, b\right)`).

use super::Style;
use crate::expr::{Context, ExprId, Func, Func2};

/// A non-smooth function: one of `Func::{Abs, Sign, Heaviside}` or `Func2::{Min, Max}`.
#[derive(Clone, Copy)]
pub(super) enum Nonsmooth {
    One(Func),
    Two(Func2),
}

impl Context {
    /// `f(args…)` for a non-smooth `f`.
    pub(super) fn write_nonsmooth(
        &self,
        f: Nonsmooth,
        args: &[ExprId],
        style: Style,
        sh: &super::Shared,
        out: &mut String,
    ) {
        let (open, close) = match (style, f) {
            (Style::Latex, Nonsmooth::One(Func::Abs)) => ("\\left|", "\\right|"),
            (Style::Latex, Nonsmooth::One(Func::Sign)) => {
                ("\\operatorname{sign}{\\left(", " \\right)}")
            }
            (Style::Latex, Nonsmooth::One(_)) => ("\\theta\\left(", "\\right)"),
            (Style::Latex, Nonsmooth::Two(Func2::Min)) => ("\\min\\left(", "\\right)"),
            (Style::Latex, Nonsmooth::Two(_)) => ("\\max\\left(", "\\right)"),
            (Style::Sympy, Nonsmooth::One(Func::Abs)) => ("Abs(", ")"),
            (Style::Sympy, Nonsmooth::One(Func::Heaviside)) => ("Heaviside(", ", 1/2)"),
            (Style::Sympy, Nonsmooth::Two(Func2::Min)) => ("Min(", ")"),
            (Style::Sympy, Nonsmooth::Two(Func2::Max)) => ("Max(", ")"),
            (_, Nonsmooth::One(g)) => {
                out.push_str(g.name());
                ("(", ")")
            }
            (_, Nonsmooth::Two(g)) => {
                out.push_str(g.name());
                ("(", ")")
            }
        };
        out.push_str(open);
        for (i, &a) in args.iter().enumerate() {
            if i > 0 {
                out.push_str(", ");
            }
            self.write(a, style, sh, out);
        }
        out.push_str(close);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each function in each style, as the module docs say.
    #[test]
    fn prints_nonsmooth_functions() {
        let mut c = Context::new();
        let x = c.symbol("x").unwrap();
        let y = c.symbol("y").unwrap();
        let (a, s, h) = (c.abs(x), c.sign(x), c.heaviside(x));
        let (m, mx) = (c.min(x, y), c.max(x, y));
        let all = [a, s, h, m, mx];
        let text: Vec<String> = all.iter().map(|&e| c.print(e, Style::Text)).collect();
        assert_eq!(
            text,
            [
                "abs(x)",
                "sign(x)",
                "heaviside(x)",
                "min(x, y)",
                "max(x, y)"
            ]
        );
        let sp: Vec<String> = all.iter().map(|&e| c.print(e, Style::Sympy)).collect();
        assert_eq!(
            sp,
            [
                "Abs(x)",
                "sign(x)",
                "Heaviside(x, 1/2)",
                "Min(x, y)",
                "Max(x, y)"
            ]
        );
        let tex: Vec<String> = all.iter().map(|&e| c.print(e, Style::Latex)).collect();
        assert_eq!(
            tex,
            [
                "\\left|x\\right|",
                "\\operatorname{sign}{\\left(x \\right)}",
                "\\theta\\left(x\\right)",
                "\\min\\left(x, y\\right)",
                "\\max\\left(x, y\\right)"
            ]
        );
    }
}
