//! Expression emission: one IR value as a Rust expression, parenthesized only where the
//! precedence needs it.
//!
//! Inputs are named by argument and index (`q1`, `p7`), mapped through the contract
//! ([`FnKind::locate`]); each function body begins by destructuring the array arguments it
//! reads (`let &[q0, _, q2, ..] = q;`, [`ExprWriter::input_lets`]). An index expression per
//! read is what rustc's type checker is slowest on: at 100 links, reading `p[k]` in place
//! made type checking the larger part of the crate's build. Numbers are
//! `Literal::f64_suffixed` after a finiteness check; a `let` value is its name `wN`, also in
//! a later part of a chunked function, which takes the carried values under the same names
//! (`let &[w3, w8] = c;`, [`ExprWriter::carry_let`]).
//!
//! With [`Math::Libm`] the elementary functions are `libm`
//! calls (`libm::sin(a)`, `libm::sincos(a)`) and `powi` the module's own helper, for
//! `#![no_std]` code; with [`Math::Std`] they are `f64` methods (`a.sin()`, `a.powi(k)`),
//! which is what the interpreter computes bit for bit.

use super::ast::{self, Op};
use super::plan::Plan;
use crate::contract::{Arg, FnKind};
use crate::error::CodegenError;
use crate::expr::{Func, Func2};
use crate::ir::{Inst, Program, Val};
use proc_macro2::{Ident, Literal, TokenStream};
use quote::quote;
use syn::{Expr, Stmt};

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
    let l = finite(c)?;
    Ok(if c.is_sign_negative() && c != 0.0 {
        quote!(-#l)
    } else {
        quote!(#l)
    })
}

/// The literal of `|c|` after a finiteness check.
fn finite(c: f64) -> Result<Literal, CodegenError> {
    if !c.is_finite() {
        return Err(CodegenError::NonFinite {
            what: "a constant of the generated code".into(),
            value: c,
        });
    }
    Ok(Literal::f64_suffixed(c.abs()))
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
    /// Per array argument read so far: which of its entries were read.
    pub reads: Vec<(Arg, Vec<bool>)>,
}

impl ExprWriter<'_> {
    fn input(&mut self, v: crate::ir::Var) -> Result<Expr, CodegenError> {
        let (arg, idx) = self.kind.locate(v, self.nq).ok_or_else(|| {
            CodegenError::Invalid(format!(
                "`{}` reads an input that is not among its arguments",
                self.kind.name()
            ))
        })?;
        if !self.used_args.contains(&arg) {
            self.used_args.push(arg);
        }
        if arg == Arg::T {
            return Ok(ast::path(&[&ast::ident(arg.name())]));
        }
        let read = match self.reads.iter().position(|(a, _)| *a == arg) {
            Some(i) => &mut self.reads[i].1,
            None => {
                self.reads.push((arg, Vec::new()));
                &mut self.reads.last_mut().expect("just pushed").1
            }
        };
        if read.len() <= idx {
            read.resize(idx + 1, false);
        }
        read[idx] = true;
        Ok(ast::path(&[&input_name(arg, idx)]))
    }

    /// Forget the inputs read so far (a new function or part begins).
    pub(super) fn clear_reads(&mut self) {
        self.used_args.clear();
        self.reads.clear();
    }

    /// The statements that name the inputs read so far, one per array argument in the
    /// order of `kind.args()`: `let &[q0, _, q2, ..] = q;`.
    pub(super) fn input_lets(&self) -> Vec<Stmt> {
        let mut out = Vec::new();
        for &arg in self.kind.args() {
            let Some((_, read)) = self.reads.iter().find(|(a, _)| *a == arg) else {
                continue;
            };
            let names = read
                .iter()
                .enumerate()
                .map(|(i, &r)| r.then(|| input_name(arg, i)))
                .collect();
            let source = ast::path(&[&ast::ident(arg.name())]);
            out.push(ast::let_stmt(ast::pat_ref_slice(names, true), source));
        }
        out
    }

    /// In a later part of a chunked function: the statement that takes the carried values
    /// under their own names, `let &[w3, w8] = c;` (`None` when nothing is carried in).
    pub(super) fn carry_let(&self) -> Option<Stmt> {
        if self.carry_in.is_empty() {
            return None;
        }
        let names = self.carry_in.iter().map(|&v| Some(Self::name(v))).collect();
        let source = ast::path(&[&ast::ident("c")]);
        Some(ast::let_stmt(ast::pat_ref_slice(names, false), source))
    }

    /// The name of a `let` value.
    pub(super) fn name(v: Val) -> Ident {
        ast::ident(&format!("w{v}"))
    }

    /// The expression for value `v` and its precedence.
    pub(super) fn expr(&mut self, v: Val) -> Result<(Expr, Prec), CodegenError> {
        if self.plan.is_let[v as usize] {
            debug_assert!(
                self.plan.def_chunk[v as usize] == self.chunk
                    || self.carry_in.binary_search(&v).is_ok(),
                "a value of an earlier part is carried into this one"
            );
            return Ok((ast::path(&[&Self::name(v)]), Prec::Atom));
        }
        let inst = &self.p.insts[v as usize];
        self.inline(inst)
    }

    fn operand(&mut self, v: Val, min: Prec) -> Result<Expr, CodegenError> {
        let (t, p) = self.expr(v)?;
        Ok(if p < min { ast::paren(t) } else { t })
    }

    fn inline(&mut self, inst: &Inst) -> Result<(Expr, Prec), CodegenError> {
        let libm = self.math == Math::Libm;
        Ok(match *inst {
            Inst::Input(v) => (self.input(v)?, Prec::Atom),
            Inst::Const(c) => {
                let l = ast::lit(finite(c.0)?);
                if c.0.is_sign_negative() && c.0 != 0.0 {
                    (ast::neg(l), Prec::Unary)
                } else {
                    (l, Prec::Atom)
                }
            }
            Inst::Add(a, b) | Inst::Sub(a, b) => {
                let a = self.operand(a, Prec::Sum)?;
                let b = self.operand(b, Prec::Product)?;
                let op = match inst {
                    Inst::Add(..) => Op::Add,
                    _ => Op::Sub,
                };
                (ast::binary(a, op, b), Prec::Sum)
            }
            Inst::Mul(a, b) | Inst::Div(a, b) => {
                let a = self.operand(a, Prec::Product)?;
                let b = self.operand(b, Prec::Unary)?;
                let op = match inst {
                    Inst::Mul(..) => Op::Mul,
                    _ => Op::Div,
                };
                (ast::binary(a, op, b), Prec::Product)
            }
            Inst::Neg(a) => {
                let a = self.operand(a, Prec::Atom)?;
                (ast::neg(a), Prec::Unary)
            }
            Inst::Powi(a, k) => {
                let kl = ast::lit(Literal::i32_unsuffixed(k.abs()));
                let k = if k < 0 { ast::neg(kl) } else { kl };
                if libm {
                    let a = self.operand(a, Prec::Sum)?;
                    let f = ast::path(&[&ast::ident("powi")]);
                    (ast::call(f, vec![a, k]), Prec::Atom)
                } else {
                    let a = self.operand(a, Prec::Atom)?;
                    (ast::method(a, "powi", vec![k]), Prec::Atom)
                }
            }
            // `core` has `f64::abs`; `sign`, `heaviside`, `nan_min` and `nan_max` are the
            // module's helpers (`emit::nonsmooth`), std or not.
            Inst::Call(Func::Abs, a) => {
                let a = self.operand(a, Prec::Atom)?;
                (ast::method(a, "abs", Vec::new()), Prec::Atom)
            }
            Inst::Call(f @ (Func::Sign | Func::Heaviside), a) => {
                let a = self.operand(a, Prec::Sum)?;
                let f = ast::path(&[&ast::ident(f.name())]);
                (ast::call(f, vec![a]), Prec::Atom)
            }
            Inst::Call2(f @ (Func2::Min | Func2::Max), a, b) => {
                let a = self.operand(a, Prec::Sum)?;
                let b = self.operand(b, Prec::Sum)?;
                let f = ast::path(&[&ast::ident(super::nonsmooth::helper2(f))]);
                (ast::call(f, vec![a, b]), Prec::Atom)
            }
            Inst::Call(f, a) => {
                if libm {
                    let a = self.operand(a, Prec::Sum)?;
                    (ast::call(libm_fn(f.name()), vec![a]), Prec::Atom)
                } else {
                    let a = self.operand(a, Prec::Atom)?;
                    (ast::method(a, f.rust_name(), Vec::new()), Prec::Atom)
                }
            }
            Inst::Call2(f, a, b) => {
                if libm {
                    let a = self.operand(a, Prec::Sum)?;
                    let b = self.operand(b, Prec::Sum)?;
                    (ast::call(libm_fn(f.name()), vec![a, b]), Prec::Atom)
                } else {
                    let a = self.operand(a, Prec::Atom)?;
                    let b = self.operand(b, Prec::Sum)?;
                    (ast::method(a, f.name(), vec![b]), Prec::Atom)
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
    pub(super) fn let_stmt(&mut self, v: Val) -> Result<Stmt, CodegenError> {
        let p = self.p;
        let inst = &p.insts[v as usize];
        let uses = &self.plan.uses;
        if let Inst::SinCos(a) = *inst {
            let s = (uses[v as usize] > 0).then(|| Self::name(v));
            let c = (uses[v as usize + 1] > 0).then(|| Self::name(v + 1));
            let pair = ast::pat_pair(ast::pat(s), ast::pat(c));
            let e = if self.math == Math::Libm {
                let a = self.operand(a, Prec::Sum)?;
                ast::call(libm_fn("sincos"), vec![a])
            } else {
                let a = self.operand(a, Prec::Atom)?;
                ast::method(a, "sin_cos", Vec::new())
            };
            return Ok(ast::let_stmt(pair, e));
        }
        let (e, _) = self.inline(inst)?;
        Ok(ast::let_stmt(ast::pat(Some(Self::name(v))), e))
    }
}

/// The name of entry `idx` of array argument `arg`: `q1`, `p7`.
fn input_name(arg: Arg, idx: usize) -> Ident {
    ast::ident(&format!("{}{idx}", arg.name()))
}

/// The path `libm::name`.
fn libm_fn(name: &str) -> Expr {
    ast::path(&[&ast::ident("libm"), &ast::ident(name)])
}
