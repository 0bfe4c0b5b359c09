//! Writing a planned function: whole, or chunked into private parts.
//!
//! A function within [`super::EmitOptions::chunk_statements`] statements is one `pub fn`
//! whose body is its lets followed by the output literal. A longer one becomes parts
//! `name_part_K`, each in a module of its own (its own codegen unit, see [`part_module`]),
//! each writing its finished output entries into `out` and returning the temporaries still
//! needed later in a `[f64; k]` array that the next part takes as `c`, under the same names;
//! the public function zero-initializes `out` and calls the parts in order. A part writes a
//! matrix through its row-major flattening, `o[i * cols + j]`.

use super::EmitOptions;
use super::ast;
use super::expr::{ExprWriter, Math, lit_usize};
use super::format::{Formatter, function, syntax};
use super::module::doc_lines;
use super::plan::{Plan, Stmt, plan};
use crate::compile::{CompiledModel, Function};
use crate::contract::{Arg, Dim, FnKind, Shape};
use crate::error::CodegenError;
use crate::ir::{Inst, Val};
use proc_macro2::TokenStream;
use quote::{format_ident, quote};

/// A dimension as a type-level length (`NX`, or a literal such as `3`).
fn dim_tokens(d: Dim) -> TokenStream {
    match d.constant() {
        Some(c) => {
            let c = format_ident!("{}", c);
            quote!(#c)
        }
        None => {
            // A literal dimension does not depend on the model's sizes.
            let n = lit_usize(d.value(&crate::contract::Sizes::default()));
            quote!(#n)
        }
    }
}

/// The output's Rust type.
pub(super) fn shape_type(s: Shape) -> TokenStream {
    match s {
        Shape::Scalar => quote!(f64),
        Shape::Vector(n) => {
            let n = dim_tokens(n);
            quote!([f64; #n])
        }
        Shape::Matrix(r, c) => {
            let (r, c) = (dim_tokens(r), dim_tokens(c));
            quote!([[f64; #c]; #r])
        }
    }
}

fn shape_zero(s: Shape) -> TokenStream {
    match s {
        Shape::Scalar => quote!(0.0),
        Shape::Vector(n) => {
            let n = dim_tokens(n);
            quote!([0.0; #n])
        }
        Shape::Matrix(r, c) => {
            let (r, c) = (dim_tokens(r), dim_tokens(c));
            quote!([[0.0; #c]; #r])
        }
    }
}

fn arg_type(a: Arg) -> TokenStream {
    match a.dim() {
        Some(d) => {
            let n = dim_tokens(d);
            quote!(&[f64; #n])
        }
        None => quote!(f64),
    }
}

/// The parameter list, with unused arguments prefixed by `_`.
fn params(kind: FnKind, used: &[Arg]) -> Vec<TokenStream> {
    kind.args()
        .iter()
        .map(|&a| {
            let name = if used.contains(&a) {
                format_ident!("{}", a.name())
            } else {
                format_ident!("_{}", a.name())
            };
            let ty = arg_type(a);
            quote!(#name: #ty)
        })
        .collect()
}

/// The lints generated bodies may trip (long, numeric, short names).
fn allow() -> TokenStream {
    quote!(#[allow(
        clippy::too_many_lines,
        clippy::excessive_precision,
        clippy::approx_constant,
        clippy::unreadable_literal,
        clippy::many_single_char_names,
        clippy::similar_names
    )])
}

/// The doc of a generated function (`rhs` says how it solves).
pub(super) fn doc_of(model: &CompiledModel, kind: FnKind) -> TokenStream {
    let mut text = kind.doc(&model.name);
    if kind == FnKind::Rhs {
        text.push_str("\n\n");
        text.push_str(model.rhs_solve.doc());
    }
    doc_lines(&text)
}

/// Emit one public function (and its parts) into `fmt`, part by part.
pub(super) fn emit_function(
    model: &CompiledModel,
    f: &Function,
    opts: &EmitOptions,
    math: Math,
    fmt: &mut Formatter,
) -> Result<(), CodegenError> {
    let p = &f.program;
    let pl = plan(p, opts);
    let mut w = ExprWriter {
        kind: f.kind,
        nq: model.nq(),
        p,
        plan: &pl,
        math,
        chunk: 0,
        carry_in: Vec::new(),
        used_args: Vec::new(),
        reads: Vec::new(),
    };
    let fname = format_ident!("{}", f.kind.name());
    let sh = f.kind.shape();
    let ret = shape_type(sh);
    let doc = doc_of(model, f.kind);
    let allow = allow();
    if !pl.chunked() {
        let mut body = Vec::with_capacity(pl.stmts.len() + 1);
        for s in &pl.stmts {
            if let Stmt::Let(v) = *s {
                body.push(w.let_stmt(v)?);
            }
        }
        let ps = if f.embeds {
            body.extend(entries_then_block(f, &mut w)?);
            params(f.kind, f.kind.args())
        } else {
            body.push(ast::tail(literal(f, &mut w)?));
            params(f.kind, &w.used_args)
        };
        body.splice(0..0, w.input_lets());
        let head = quote! {
            #doc
            #allow
            pub fn #fname(#(#ps),*) -> #ret
        };
        fmt.item(function(head, body)?);
        return Ok(());
    }
    let calls = parts(f, &pl, &mut w, opts, fmt)?;
    // Constant outputs wait for no statement: they are written by the first part.
    let zero = shape_zero(sh);
    let ps = params(f.kind, f.kind.args());
    let place = embed(f);
    fmt.tokens(quote! {
        #doc
        #allow
        pub fn #fname(#(#ps),*) -> #ret {
            let mut out = #zero;
            #(#calls)*
            #place
            out
        }
    })
}

/// Where output entry `k` (row-major) is written. A matrix is written through its row-major
/// flattening `o` ([`flatten`]): one index per entry, where `out[i][j]` is two, and rustc's
/// type checker spends most of its time on indexing.
fn target(sh: Shape, k: usize) -> syn::Expr {
    match sh {
        Shape::Scalar => ast::deref(ast::path(&[&ast::ident("out")])),
        Shape::Vector(_) => ast::index(ast::path(&[&ast::ident("out")]), k),
        Shape::Matrix(..) => ast::index(ast::path(&[&ast::ident("o")]), k),
    }
}

/// `let o = out.as_flattened_mut();`, for [`target`].
fn flatten() -> syn::Stmt {
    syn::parse_quote!(let o = out.as_flattened_mut();)
}

/// The whole output of an unchunked function as one literal.
fn literal(f: &Function, w: &mut ExprWriter<'_>) -> Result<syn::Expr, CodegenError> {
    let out = &f.program.outputs[0];
    let mut entries = Vec::with_capacity(out.data.len());
    for &v in &out.data {
        entries.push(w.expr(v)?.0);
    }
    Ok(match f.kind.shape() {
        Shape::Scalar => entries.pop().expect("one entry"),
        Shape::Vector(_) => ast::array(entries),
        Shape::Matrix(..) => {
            if out.cols == 0 {
                ast::array((0..out.rows).map(|_| ast::array(Vec::new())).collect())
            } else {
                let mut rows = Vec::with_capacity(out.rows);
                let mut it = entries.into_iter();
                for _ in 0..out.rows {
                    rows.push(ast::array(it.by_ref().take(out.cols).collect()));
                }
                ast::array(rows)
            }
        }
    })
}

/// The end of an unchunked function that calls another for a block ([`embed`]): zeros,
/// the entries of its own program that are not zero, the block, and `out`.
fn entries_then_block(
    f: &Function,
    w: &mut ExprWriter<'_>,
) -> Result<Vec<syn::Stmt>, CodegenError> {
    let (p, sh) = (&f.program, f.kind.shape());
    let zero = shape_zero(sh);
    let mut writes = Vec::new();
    for (k, &v) in p.outputs[0].data.iter().enumerate() {
        if !matches!(p.insts[v as usize], Inst::Const(c) if c.0 == 0.0) {
            writes.push(ast::assign(target(sh, k), w.expr(v)?.0));
        }
    }
    let mut body = statements(quote!(let mut out = #zero;))?;
    if !writes.is_empty() && matches!(sh, Shape::Matrix(..)) {
        body.push(flatten());
    }
    body.extend(writes);
    body.extend(statements(embed(f).expect("an embedding function"))?);
    body.push(ast::tail(ast::path(&[&ast::ident("out")])));
    Ok(body)
}

/// For a function that calls another for a block of its output ([`Function::embeds`]):
/// the statements that call it and copy its output into `out`.
fn embed(f: &Function) -> Option<TokenStream> {
    if !f.embeds {
        return None;
    }
    let (inner, r0, c0) = f.kind.embeddable()?;
    let host = f.kind.args();
    let mut lets = Vec::new();
    let mut args = Vec::new();
    for &a in inner.args() {
        let name = format_ident!("{}", a.name());
        let from_x = !host.contains(&a) && host.contains(&Arg::X);
        match a {
            Arg::Q if from_x => {
                lets.push(quote!(let q: [f64; NQ] = ::core::array::from_fn(|i| x[i]);));
                args.push(quote!(&q));
            }
            Arg::U if from_x => {
                lets.push(quote!(let u: [f64; NU] = ::core::array::from_fn(|i| x[NQ + i]);));
                args.push(quote!(&u));
            }
            _ => args.push(quote!(#name)),
        }
    }
    let call = format_ident!("{}", inner.name());
    let r0 = dim_tokens(r0);
    let copy = match c0 {
        Some(c0) => {
            let c0 = dim_tokens(c0);
            quote! {
                for (row, b) in out[#r0..].iter_mut().zip(&block) {
                    row[#c0..].copy_from_slice(b);
                }
            }
        }
        None => quote!(out[#r0..].copy_from_slice(&block);),
    };
    Some(quote! {
        #(#lets)*
        let block = #call(#(#args),*);
        #copy
    })
}

/// Tokens as statements.
fn statements(tokens: TokenStream) -> Result<Vec<syn::Stmt>, CodegenError> {
    let block: syn::Block = syn::parse2(quote!({ #tokens })).map_err(syntax)?;
    Ok(block.stmts)
}

/// Write the parts of a chunked function into `fmt`; returns the calls of them.
fn parts(
    f: &Function,
    pl: &Plan,
    w: &mut ExprWriter<'_>,
    opts: &EmitOptions,
    fmt: &mut Formatter,
) -> Result<Vec<TokenStream>, CodegenError> {
    let p = &f.program;
    let out = &p.outputs[0];
    let sh = f.kind.shape();
    let ret = shape_type(sh);
    let allow = allow();
    let target = |k: usize| target(sh, k);
    let nchunks = pl.chunks.len();
    let carries = carries(pl);
    let mut calls = Vec::new();
    let mut carry_prev: &[Val] = &[];
    for (ci, range) in pl.chunks.iter().enumerate() {
        let ch = &pl.stmts[range.clone()];
        w.chunk = ci;
        w.carry_in = carry_prev.to_vec();
        w.clear_reads();
        let mut body = Vec::with_capacity(ch.len() + 1);
        for s in ch {
            match *s {
                Stmt::Let(v) => body.push(w.let_stmt(v)?),
                Stmt::Out(k) => {
                    let e = w.expr(out.data[k])?.0;
                    body.push(ast::assign(target(k), e));
                }
            }
        }
        // Values defined so far and needed after this chunk.
        let carry_out: &[Val] = &carries[ci];
        if ci + 1 < nchunks {
            let mut ret_vals = Vec::with_capacity(carry_out.len());
            for &v in carry_out {
                ret_vals.push(w.expr(v)?.0);
            }
            body.push(ast::tail(ast::array(ret_vals)));
        }
        let writes = ch.iter().any(|s| matches!(s, Stmt::Out(_)));
        let mut head_lets = w.input_lets();
        head_lets.extend(w.carry_let());
        if writes && matches!(sh, Shape::Matrix(..)) {
            head_lets.push(flatten());
        }
        body.splice(0..0, head_lets);
        let part = format_ident!("{}_part_{}", f.kind.name(), ci);
        let mut ps = params(f.kind, &w.used_args);
        let mut call_args: Vec<TokenStream> = f
            .kind
            .args()
            .iter()
            .map(|&a| {
                let n = format_ident!("{}", a.name());
                quote!(#n)
            })
            .collect();
        if ci > 0 {
            let k = lit_usize(carry_prev.len());
            if carry_prev.is_empty() {
                ps.push(quote!(_c: &[f64; 0]));
            } else {
                ps.push(quote!(c: &[f64; #k]));
            }
            let prev = format_ident!("c{}", ci);
            call_args.push(quote!(&#prev));
        }
        if writes {
            ps.push(quote!(out: &mut #ret));
            call_args.push(quote!(&mut out));
        }
        let kout = lit_usize(carry_out.len());
        let ret_ty = if ci + 1 < nchunks {
            quote!(-> [f64; #kout])
        } else {
            quote!()
        };
        let part_doc = format!(
            "Part {} of {} of [`{}`]: statements {}..{} of its straight-line program.",
            ci + 1,
            nchunks,
            f.kind.name(),
            ci * opts.chunk_statements,
            ci * opts.chunk_statements + ch.len()
        );
        let head = quote! {
            #[doc = #part_doc]
            #allow
            pub(super) fn #part(#(#ps),*) #ret_ty
        };
        fmt.item(part_module(&part, function(head, body)?)?);
        fmt.tokens(quote!(use #part::#part;))?;
        if ci + 1 < nchunks {
            let next = format_ident!("c{}", ci + 1);
            calls.push(quote!(let #next = #part(#(#call_args),*);));
        } else {
            calls.push(quote!(#part(#(#call_args),*);));
        }
        carry_prev = carry_out;
    }
    Ok(calls)
}

/// A part in a module of its own, `mod name { use super::*; pub(super) fn name(…) }`.
///
/// rustc gives each module its own codegen unit (before merging them down to
/// `codegen-units`): with every part in the crate root, a large model was one unit that
/// LLVM optimized on one core, and that optimization was most of the crate's build.
fn part_module(name: &proc_macro2::Ident, f: syn::Item) -> Result<syn::Item, CodegenError> {
    let mut m: syn::ItemMod = syn::parse2(quote! {
        mod #name {
            use super::*;
        }
    })
    .map_err(syntax)?;
    m.content.as_mut().expect("an inline module").1.push(f);
    Ok(syn::Item::Mod(m))
}

/// Per chunk: the lets defined in it or before and used after it, in value order (empty
/// for the last chunk). One sweep over the lets, not one per chunk.
fn carries(pl: &Plan) -> Vec<Vec<Val>> {
    let nchunks = pl.chunks.len();
    let mut out = vec![Vec::new(); nchunks];
    for (v, &is_let) in pl.is_let.iter().enumerate() {
        if !is_let {
            continue;
        }
        let (def, last) = (pl.def_chunk[v], pl.last_use[v]);
        for c in out.iter_mut().take(last.min(nchunks)).skip(def) {
            c.push(v as Val);
        }
    }
    out
}
