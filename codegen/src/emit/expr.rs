//! Expression emission: one IR value as a Rust expression, parenthesized only where the
//! precedence needs it.
//!
//! Inputs are read with constant indices from the function's arguments, mapped through the
//! contract ([`FnKind::locate`]); numbers are `Literal::f64_suffixed` after a finiteness
//! check; a `let` value is its name `wN`, or `c[k]` when it was carried into the current
//! part of a chunked function. With [`Math::Libm`] the elementary functions are `libm`
//! calls (`libm::sin(a)`, `libm::sincos(a)`) and `powi` the module's own helper, for
//! `#![no_std]` code; with [`Math::Std`] they are `f64` methods (`a.sin()`, `a.powi(k)`),
//! which is what the interpreter computes bit for bit.

use super::plan::Plan;
use crate::contract::{Arg, FnKind};
use crate::error::CodegenError;
use crate::ir::{Inst, Program, Val};
use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

/// Where the math functions come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Math {
    /// `f64` methods of std.
    Std,
    /// The `libm` crate (and a `powi` helper of the module).
    Libm,
}

/// A finite `f64` literal (negative values as a negated literal).
pub(super) fn lit_f64(c: f64) -> Result<TokenStream, CodegenError> {
    if !c.is_finite() {
        return Err(CodegenError::NonFinite {
            what: "a constant of the generated code".into(),
            value: c,
        });
    }
    let l = Literal::f64_suffixed(c.abs());
    Ok(if c.is_sign_negative() && c != 0.0 {
        quote!(-#l)
    } else {
        quote!(#l)
    })
}

/// An unsuffixed index literal.
pub(super) fn lit_usize(i: usize) -> Literal {
    Literal::usize_unsuffixed(i)
}

/// Expression precedence, to parenthesize only where needed.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(super) enum Prec {
    Sum = 1,
    Product = 2,
    Unary = 3,
    Atom = 4,
}

/// Writes the expressions of one function's program.
pub(super) struct ExprWriter<'a> {
    pub kind: FnKind,
    pub nq: usize,
    pub p: &'a Program,
    pub plan: &'a Plan,
    pub math: Math,
    /// The chunk being written and its carried-in values (sorted).
    pub chunk: usize,
    pub carry_in: Vec<Val>,
    /// The arguments read so far (the others are written `_name`).
    pub used_args: Vec<Arg>,
}

impl ExprWriter<'_> {
    fn input(&mut self, v: crate::ir::Var) -> Result<TokenStream, CodegenError> {
        let (arg, idx) = self.kind.locate(v, self.nq).ok_or_else(|| {
            CodegenError::Invalid(format!(
                "`{}` reads an input that is not among its arguments",
                self.kind.name()
            ))
        })?;
        if !self.used_args.contains(&arg) {
            self.used_args.push(arg);
        }
        let name = format_ident!("{}", arg.name());
        if arg == Arg::T {
            return Ok(quote!(#name));
        }
        let i = lit_usize(idx);
        Ok(quote!(#name[#i]))
    }

    /// The name of a `let` value.
    pub fn name(v: Val) -> Ident {
        format_ident!("w{}", v)
    }

    /// The expression for value `v` and its precedence.
    pub fn expr(&mut self, v: Val) -> Result<(TokenStream, Prec), CodegenError> {
        if self.plan.is_let[v as usize] {
            if self.plan.def_chunk[v as usize] < self.chunk {
                let k = self
                    .carry_in
                    .binary_search(&v)
                    .expect("value carried into the chunk");
                let k = lit_usize(k);
                return Ok((quote!(c[#k]), Prec::Atom));
            }
            let n = Self::name(v);
            return Ok((quote!(#n), Prec::Atom));
        }
        let inst = &self.p.insts[v as usize];
        self.inline(inst)
    }

    fn operand(&mut self, v: Val, min: Prec) -> Result<TokenStream, CodegenError> {
        let (t, p) = self.expr(v)?;
        Ok(if p < min { quote!((#t)) } else { t })
    }

    fn inline(&mut self, inst: &Inst) -> Result<(TokenStream, Prec), CodegenError> {
        let libm = self.math == Math::Libm;
        Ok(match *inst {
            Inst::Input(v) => (self.input(v)?, Prec::Atom),
            Inst::Const(c) => {
                let t = lit_f64(c.0)?;
                let p = if c.0 < 0.0 { Prec::Unary } else { Prec::Atom };
                (t, p)
            }
            Inst::Add(a, b) | Inst::Sub(a, b) => {
                let a = self.operand(a, Prec::Sum)?;
                let b = self.operand(b, Prec::Product)?;
                let t = if matches!(inst, Inst::Add(..)) {
                    quote!(#a + #b)
                } else {
                    quote!(#a - #b)
                };
                (t, Prec::Sum)
            }
            Inst::Mul(a, b) | Inst::Div(a, b) => {
                let a = self.operand(a, Prec::Product)?;
                let b = self.operand(b, Prec::Unary)?;
                let t = if matches!(inst, Inst::Mul(..)) {
                    quote!(#a * #b)
                } else {
                    quote!(#a / #b)
                };
                (t, Prec::Product)
            }
            Inst::Neg(a) => {
                let a = self.operand(a, Prec::Atom)?;
                (quote!(-#a), Prec::Unary)
            }
            Inst::Powi(a, k) => {
                let kl = Literal::i32_unsuffixed(k.abs());
                let k = if k < 0 { quote!(-#kl) } else { quote!(#kl) };
                if libm {
                    let a = self.operand(a, Prec::Sum)?;
                    (quote!(powi(#a, #k)), Prec::Atom)
                } else {
                    let a = self.operand(a, Prec::Atom)?;
                    (quote!(#a.powi(#k)), Prec::Atom)
                }
            }
            Inst::Call(f, a) => {
                if libm {
                    let a = self.operand(a, Prec::Sum)?;
                    let m = format_ident!("{}", f.name());
                    (quote!(libm::#m(#a)), Prec::Atom)
                } else {
                    let a = self.operand(a, Prec::Atom)?;
                    let m = format_ident!("{}", f.rust_name());
                    (quote!(#a.#m()), Prec::Atom)
                }
            }
            Inst::Call2(f, a, b) => {
                let m = format_ident!("{}", f.name());
                if libm {
                    let a = self.operand(a, Prec::Sum)?;
                    let b = self.operand(b, Prec::Sum)?;
                    (quote!(libm::#m(#a, #b)), Prec::Atom)
                } else {
                    let a = self.operand(a, Prec::Atom)?;
                    let b = self.operand(b, Prec::Sum)?;
                    (quote!(#a.#m(#b)), Prec::Atom)
                }
            }
            Inst::SinCos(_) | Inst::CosOf(_) => unreachable!("a sin_cos pair is always a let"),
            Inst::Sum { .. } | Inst::Prod { .. } => {
                return Err(CodegenError::Invalid(
                    "n-ary instruction left after linearization".into(),
                ));
            }
        })
    }

    /// The `let` statement of value `v`.
    pub fn let_stmt(&mut self, v: Val) -> Result<TokenStream, CodegenError> {
        let inst = self.p.insts[v as usize].clone();
        let uses = &self.plan.uses;
        if let Inst::SinCos(a) = inst {
            let s = if uses[v as usize] > 0 {
                Self::name(v)
            } else {
                format_ident!("_")
            };
            let c = if uses[v as usize + 1] > 0 {
                Self::name(v + 1)
            } else {
                format_ident!("_")
            };
            return Ok(if self.math == Math::Libm {
                let a = self.operand(a, Prec::Sum)?;
                quote!(let (#s, #c) = libm::sincos(#a);)
            } else {
                let a = self.operand(a, Prec::Atom)?;
                quote!(let (#s, #c) = #a.sin_cos();)
            });
        }
        let (e, _) = self.inline(&inst)?;
        let n = Self::name(v);
        Ok(quote!(let #n = #e;))
    }
}
