//! Syntax-tree constructors for the bodies of generated functions.
//!
//! The bodies are built as `syn` trees directly, not as tokens to be parsed: parsing the
//! tokens of a large model cost far more than everything else in emission (at n = 100, 12 s
//! of syn parsing for 15 MB of code). Each constructor builds exactly the tree that `syn`
//! parses from the corresponding source text (left-associative binary operators, a negative
//! literal as a negation of a positive one), so that the formatted output is the same
//! whichever way a tree was made. Identifiers are validated by [`proc_macro2::Ident::new`],
//! numbers are the literals of [`super::expr::lit_f64`].

use proc_macro2::{Ident, Literal, Span};
use syn::punctuated::Punctuated;
use syn::{BinOp, Expr, Lit, Pat, Stmt, Token, UnOp};

/// An identifier at the call site.
pub(super) fn ident(name: &str) -> Ident {
    Ident::new(name, Span::call_site())
}

/// A path expression of one or more segments (`w12`, `libm::sin`).
pub(super) fn path(segments: &[&Ident]) -> Expr {
    let mut p = syn::Path {
        leading_colon: None,
        segments: Punctuated::new(),
    };
    for s in segments {
        p.segments.push(syn::PathSegment::from((*s).clone()));
    }
    Expr::Path(syn::ExprPath {
        attrs: Vec::new(),
        qself: None,
        path: p,
    })
}

/// A literal expression.
pub(super) fn lit(l: Literal) -> Expr {
    Expr::Lit(syn::ExprLit {
        attrs: Vec::new(),
        lit: Lit::new(l),
    })
}

/// `e[i]` with an unsuffixed index.
pub(super) fn index(e: Expr, i: usize) -> Expr {
    Expr::Index(syn::ExprIndex {
        attrs: Vec::new(),
        expr: Box::new(e),
        bracket_token: Default::default(),
        index: Box::new(lit(Literal::usize_unsuffixed(i))),
    })
}

/// The binary operators of generated code.
#[derive(Clone, Copy)]
pub(super) enum Op {
    Add,
    Sub,
    Mul,
    Div,
}

/// `a op b` (the caller parenthesizes the operands).
pub(super) fn binary(a: Expr, op: Op, b: Expr) -> Expr {
    let op = match op {
        Op::Add => BinOp::Add(Default::default()),
        Op::Sub => BinOp::Sub(Default::default()),
        Op::Mul => BinOp::Mul(Default::default()),
        Op::Div => BinOp::Div(Default::default()),
    };
    Expr::Binary(syn::ExprBinary {
        attrs: Vec::new(),
        left: Box::new(a),
        op,
        right: Box::new(b),
    })
}

/// `-e`.
pub(super) fn neg(e: Expr) -> Expr {
    Expr::Unary(syn::ExprUnary {
        attrs: Vec::new(),
        op: UnOp::Neg(Default::default()),
        expr: Box::new(e),
    })
}

/// `*e`.
pub(super) fn deref(e: Expr) -> Expr {
    Expr::Unary(syn::ExprUnary {
        attrs: Vec::new(),
        op: UnOp::Deref(Default::default()),
        expr: Box::new(e),
    })
}

/// `(e)`.
pub(super) fn paren(e: Expr) -> Expr {
    Expr::Paren(syn::ExprParen {
        attrs: Vec::new(),
        paren_token: Default::default(),
        expr: Box::new(e),
    })
}

fn args(list: Vec<Expr>) -> Punctuated<Expr, Token![,]> {
    let mut p = Punctuated::new();
    for a in list {
        p.push(a);
    }
    p
}

/// `receiver.method(args…)`.
pub(super) fn method(receiver: Expr, method: &str, list: Vec<Expr>) -> Expr {
    Expr::MethodCall(syn::ExprMethodCall {
        attrs: Vec::new(),
        receiver: Box::new(receiver),
        dot_token: Default::default(),
        method: ident(method),
        turbofish: None,
        paren_token: Default::default(),
        args: args(list),
    })
}

/// `func(args…)`.
pub(super) fn call(func: Expr, list: Vec<Expr>) -> Expr {
    Expr::Call(syn::ExprCall {
        attrs: Vec::new(),
        func: Box::new(func),
        paren_token: Default::default(),
        args: args(list),
    })
}

/// `[elems…]`.
pub(super) fn array(elems: Vec<Expr>) -> Expr {
    Expr::Array(syn::ExprArray {
        attrs: Vec::new(),
        bracket_token: Default::default(),
        elems: args(elems),
    })
}

/// The pattern `name`, or `_` for `None`.
pub(super) fn pat(name: Option<Ident>) -> Pat {
    match name {
        Some(ident) => Pat::Ident(syn::PatIdent {
            attrs: Vec::new(),
            by_ref: None,
            mutability: None,
            ident,
            subpat: None,
        }),
        None => Pat::Wild(syn::PatWild {
            attrs: Vec::new(),
            underscore_token: Default::default(),
        }),
    }
}

/// The pattern `&[a, _, b, ..]` (a `None` is `_`; `rest` adds the trailing `..`).
pub(super) fn pat_ref_slice(names: Vec<Option<Ident>>, rest: bool) -> Pat {
    let mut elems: Punctuated<Pat, Token![,]> = names.into_iter().map(pat).collect();
    if rest {
        elems.push(Pat::Rest(syn::PatRest {
            attrs: Vec::new(),
            dot2_token: Default::default(),
        }));
    }
    Pat::Reference(syn::PatReference {
        attrs: Vec::new(),
        and_token: Default::default(),
        mutability: None,
        pat: Box::new(Pat::Slice(syn::PatSlice {
            attrs: Vec::new(),
            bracket_token: Default::default(),
            elems,
        })),
    })
}

/// The pattern `(a, b)`.
pub(super) fn pat_pair(a: Pat, b: Pat) -> Pat {
    let mut elems = Punctuated::new();
    elems.push(a);
    elems.push(b);
    Pat::Tuple(syn::PatTuple {
        attrs: Vec::new(),
        paren_token: Default::default(),
        elems,
    })
}

/// `let pat = e;`.
pub(super) fn let_stmt(pat: Pat, e: Expr) -> Stmt {
    Stmt::Local(syn::Local {
        attrs: Vec::new(),
        let_token: Default::default(),
        modifiers: Default::default(),
        pat,
        init: Some(syn::LocalInit {
            eq_token: Default::default(),
            expr: Box::new(e),
            diverge: None,
        }),
        semi_token: Default::default(),
    })
}

/// `target = e;`.
pub(super) fn assign(target: Expr, e: Expr) -> Stmt {
    Stmt::Expr(
        Expr::Assign(syn::ExprAssign {
            attrs: Vec::new(),
            left: Box::new(target),
            eq_token: Default::default(),
            right: Box::new(e),
        }),
        Some(Default::default()),
    )
}

/// A tail expression (the value of a block).
pub(super) fn tail(e: Expr) -> Stmt {
    Stmt::Expr(e, None)
}
