//! The Rust emitter: a [`CompiledModel`] becomes a dependency-free Rust module or crate root.
//!
//! Code is built as tokens with `quote`/`proc-macro2` (never by pasting strings of code):
//! identifiers through [`quote::format_ident!`] after [`ident`] validation, numbers through
//! `Literal::f64_suffixed` after a finiteness check, names as string literals. The tokens
//! are parsed with `syn` and formatted with `prettyplease`, and a header comment says what
//! the file is. The output is a pure function of the model: byte-for-byte deterministic.
//!
//! Each generated function is written from its IR program ([`crate::ir`]): values used more
//! than once become `let` temporaries (`wN`, N the value number), values used once are
//! written inline where they are used, inputs are read with constant indices from
//! fixed-size arrays (no bounds checks, no allocation). A function with more than
//! [`EmitOptions::chunk_statements`] statements is split into private helper functions
//! (`name_part_K`) of at most that many statements each, which pass the temporaries still
//! needed to the next part in a fixed-size array and write finished outputs into `out`:
//! rustc compiles many medium functions fast in debug and release, while one huge function
//! overflows its stack with debug info or takes minutes at `-O3`.

pub mod ident;

use crate::compile::{Arg, CompiledModel, FnKind, Function};
use crate::error::CodegenError;
use crate::ir::{Inst, Program, Val, Var};
use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

/// Whether to emit an `impl pydy_runtime::System`.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub enum RuntimeImpl {
    /// No runtime impl (dependency-free code).
    #[default]
    None,
    /// Behind `#[cfg(feature = "<name>")]` (a generated crate with an optional dependency).
    Feature(String),
    /// Unconditionally (code compiled where `pydy_runtime` is a dependency).
    Always,
}

/// What the emitted file is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Target {
    /// Items for `include!` inside a `mod` (no inner attributes).
    #[default]
    Module,
    /// The `lib.rs` of a standalone crate (with `#![forbid(unsafe_code)]` and crate docs).
    CrateRoot,
}

/// Emission options.
#[derive(Clone, Debug)]
pub struct EmitOptions {
    /// Module or crate root.
    pub target: Target,
    /// The runtime `System` impl.
    pub runtime: RuntimeImpl,
    /// Maximum statements per emitted function before chunking.
    pub chunk_statements: usize,
    /// Maximum nesting of an inline expression before it gets a temporary.
    pub max_inline_depth: usize,
}

impl Default for EmitOptions {
    fn default() -> Self {
        EmitOptions {
            target: Target::Module,
            runtime: RuntimeImpl::None,
            chunk_statements: 1000,
            max_inline_depth: 48,
        }
    }
}

fn lit_f64(c: f64) -> Result<TokenStream, CodegenError> {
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

fn lit_usize(i: usize) -> Literal {
    Literal::usize_unsuffixed(i)
}

/// Expression precedence, to parenthesize only where needed.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Prec {
    Sum = 1,
    Product = 2,
    Unary = 3,
    Atom = 4,
}

/// The output's Rust type and shape.
#[derive(Clone, Copy)]
enum Shape {
    Scalar,
    Vector(&'static str),
    Matrix(&'static str, &'static str),
}

fn shape(kind: FnKind) -> Shape {
    match kind {
        FnKind::MassMatrix => Shape::Matrix("NU", "NU"),
        FnKind::Forcing => Shape::Vector("NU"),
        FnKind::MassMatrixFull
        | FnKind::ForcingFullJacobianX
        | FnKind::MassMatrixFullTimesJacobianX => Shape::Matrix("NX", "NX"),
        FnKind::ForcingFull | FnKind::Rhs => Shape::Vector("NX"),
        FnKind::ForcingFullJacobianR => Shape::Matrix("NX", "NR"),
        FnKind::TotalEnergy => Shape::Scalar,
    }
}

fn shape_type(s: Shape) -> TokenStream {
    match s {
        Shape::Scalar => quote!(f64),
        Shape::Vector(n) => {
            let n = format_ident!("{}", n);
            quote!([f64; #n])
        }
        Shape::Matrix(r, c) => {
            let (r, c) = (format_ident!("{}", r), format_ident!("{}", c));
            quote!([[f64; #c]; #r])
        }
    }
}

fn shape_zero(s: Shape) -> TokenStream {
    match s {
        Shape::Scalar => quote!(0.0),
        Shape::Vector(n) => {
            let n = format_ident!("{}", n);
            quote!([0.0; #n])
        }
        Shape::Matrix(r, c) => {
            let (r, c) = (format_ident!("{}", r), format_ident!("{}", c));
            quote!([[0.0; #c]; #r])
        }
    }
}

fn arg_name(a: Arg) -> &'static str {
    match a {
        Arg::Q => "q",
        Arg::U => "u",
        Arg::X => "x",
        Arg::R => "r",
        Arg::T => "t",
        Arg::P => "p",
        Arg::V => "v",
    }
}

fn arg_type(a: Arg) -> TokenStream {
    let n = match a {
        Arg::Q => "NQ",
        Arg::U => "NU",
        Arg::X | Arg::V => "NX",
        Arg::R => "NR",
        Arg::P => "NP",
        Arg::T => return quote!(f64),
    };
    let n = format_ident!("{}", n);
    quote!(&[f64; #n])
}

/// The parameter list, with unused arguments prefixed by `_`.
fn params(kind: FnKind, used: &[Arg]) -> Vec<TokenStream> {
    kind.args()
        .iter()
        .map(|&a| {
            let name = if used.contains(&a) {
                format_ident!("{}", arg_name(a))
            } else {
                format_ident!("_{}", arg_name(a))
            };
            let ty = arg_type(a);
            quote!(#name: #ty)
        })
        .collect()
}

/// One statement of a function body, in order.
#[derive(Clone, Copy)]
enum Stmt {
    /// A `let` of a value (a `SinCos` binds the pair).
    Let(Val),
    /// Output entry `k` (row-major).
    Out(usize),
}

struct FnEmitter<'a> {
    model: &'a CompiledModel,
    kind: FnKind,
    p: &'a Program,
    uses: Vec<u32>,
    is_let: Vec<bool>,
    /// Per let value: chunk where it is defined.
    def_chunk: Vec<usize>,
    /// The chunk being written and its carried-in values (value → index).
    chunk: usize,
    carry_in: Vec<Val>,
    used_args: Vec<Arg>,
}

impl FnEmitter<'_> {
    fn input(&mut self, v: Var) -> TokenStream {
        let takes_x = self.kind.takes_x();
        let nq = self.model.nq();
        let (arg, idx) = match v {
            Var::Q(i) if takes_x => (Arg::X, i),
            Var::U(i) if takes_x => (Arg::X, nq + i),
            Var::Q(i) => (Arg::Q, i),
            Var::U(i) => (Arg::U, i),
            Var::R(i) => (Arg::R, i),
            Var::P(i) => (Arg::P, i),
            Var::V(i) => (Arg::V, i),
            Var::T => {
                if !self.used_args.contains(&Arg::T) {
                    self.used_args.push(Arg::T);
                }
                return quote!(t);
            }
        };
        if !self.used_args.contains(&arg) {
            self.used_args.push(arg);
        }
        let name = format_ident!("{}", arg_name(arg));
        let i = lit_usize(idx);
        quote!(#name[#i])
    }

    fn name(v: Val) -> Ident {
        format_ident!("w{}", v)
    }

    /// The expression for value `v` and its precedence.
    fn expr(&mut self, v: Val) -> Result<(TokenStream, Prec), CodegenError> {
        let inst = &self.p.insts[v as usize];
        if self.is_let[v as usize] {
            if self.def_chunk[v as usize] < self.chunk {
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
        self.inline(inst)
    }

    fn operand(&mut self, v: Val, min: Prec) -> Result<TokenStream, CodegenError> {
        let (t, p) = self.expr(v)?;
        Ok(if p < min { quote!((#t)) } else { t })
    }

    fn inline(&mut self, inst: &Inst) -> Result<(TokenStream, Prec), CodegenError> {
        Ok(match *inst {
            Inst::Input(v) => (self.input(v), Prec::Atom),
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
                let a = self.operand(a, Prec::Atom)?;
                let kl = Literal::i32_unsuffixed(k.abs());
                let k = if k < 0 { quote!(-#kl) } else { quote!(#kl) };
                (quote!(#a.powi(#k)), Prec::Atom)
            }
            Inst::Call(f, a) => {
                let a = self.operand(a, Prec::Atom)?;
                let m = format_ident!("{}", f.rust_name());
                (quote!(#a.#m()), Prec::Atom)
            }
            Inst::Call2(f, a, b) => {
                let a = self.operand(a, Prec::Atom)?;
                let b = self.operand(b, Prec::Sum)?;
                let m = format_ident!("{}", f.name());
                (quote!(#a.#m(#b)), Prec::Atom)
            }
            Inst::SinCos(_) | Inst::CosOf(_) => unreachable!("a sin_cos pair is always a let"),
            Inst::Sum { .. } | Inst::Prod { .. } => {
                return Err(CodegenError::Invalid(
                    "n-ary instruction left after linearization".into(),
                ));
            }
        })
    }

    fn let_stmt(&mut self, v: Val) -> Result<TokenStream, CodegenError> {
        let inst = self.p.insts[v as usize].clone();
        if let Inst::SinCos(a) = inst {
            let a = self.operand(a, Prec::Atom)?;
            let s = if self.uses[v as usize] > 0 {
                Self::name(v)
            } else {
                format_ident!("_")
            };
            let c = if self.uses[v as usize + 1] > 0 {
                Self::name(v + 1)
            } else {
                format_ident!("_")
            };
            return Ok(quote!(let (#s, #c) = #a.sin_cos();));
        }
        let (e, _) = self.inline(&inst)?;
        let n = Self::name(v);
        Ok(quote!(let #n = #e;))
    }
}

/// Emit one public function (and its parts).
fn emit_function(
    model: &CompiledModel,
    f: &Function,
    opts: &EmitOptions,
) -> Result<TokenStream, CodegenError> {
    let p = &f.program;
    let n = p.insts.len();
    let uses = p.use_counts();
    let out = &p.outputs[0];
    // Which values get a `let`: used more than once, a sin_cos pair, or too deeply nested.
    let mut is_let = vec![false; n];
    let mut depth = vec![0usize; n];
    for (i, inst) in p.insts.iter().enumerate() {
        if inst.is_leaf() {
            continue;
        }
        if matches!(inst, Inst::SinCos(_) | Inst::CosOf(_)) {
            is_let[i] = true;
            continue;
        }
        let d = 1 + inst
            .operands()
            .iter()
            .map(|&a| depth[a as usize])
            .max()
            .unwrap_or(0);
        if uses[i] > 1 || d > opts.max_inline_depth {
            is_let[i] = true;
        } else {
            depth[i] = d;
        }
    }
    // The lets each value's expression refers to, latest first: where it can be placed.
    let mut ready = vec![None::<usize>; n]; // statement index of the latest let referenced
    let mut stmts: Vec<Stmt> = Vec::new();
    let mut let_pos = vec![usize::MAX; n];
    for (i, inst) in p.insts.iter().enumerate() {
        let from_ops = inst
            .operands()
            .iter()
            .filter_map(|&a| ready[a as usize])
            .max();
        if matches!(inst, Inst::CosOf(_)) {
            ready[i] = ready[i - 1];
            let_pos[i] = let_pos[i - 1];
            continue;
        }
        if is_let[i] {
            let_pos[i] = stmts.len();
            ready[i] = Some(stmts.len());
            stmts.push(Stmt::Let(i as Val));
        } else {
            ready[i] = from_ops;
        }
    }
    // Place each non-constant output entry right after the statement it waits for.
    let mut outs: Vec<(usize, usize)> = out
        .data
        .iter()
        .enumerate()
        .filter(|(_, v)| !matches!(p.insts[**v as usize], Inst::Const(c) if c.0 == 0.0))
        .map(|(k, &v)| (ready[v as usize].map_or(0, |r| r + 1), k))
        .collect();
    outs.sort();
    let mut merged = Vec::with_capacity(stmts.len() + outs.len());
    let mut oi = 0;
    for (si, s) in stmts.iter().enumerate() {
        while oi < outs.len() && outs[oi].0 <= si {
            merged.push(Stmt::Out(outs[oi].1));
            oi += 1;
        }
        merged.push(*s);
    }
    merged.extend(outs[oi..].iter().map(|&(_, k)| Stmt::Out(k)));
    let sh = shape(f.kind);
    let chunked = merged.len() > opts.chunk_statements;
    let chunks: Vec<&[Stmt]> = if chunked {
        merged.chunks(opts.chunk_statements.max(1)).collect()
    } else {
        vec![&merged[..]]
    };
    // Chunk of each let, and the last chunk each let is used in.
    let mut def_chunk = vec![0usize; n];
    let mut last_use = vec![0usize; n];
    for (ci, ch) in chunks.iter().enumerate() {
        for s in ch.iter() {
            if let Stmt::Let(v) = *s {
                def_chunk[v as usize] = ci;
                if matches!(p.insts[v as usize], Inst::SinCos(_)) {
                    def_chunk[v as usize + 1] = ci;
                }
            }
        }
    }
    // Lets referenced by a statement (through inline expressions).
    let refs_of = |root: Val, skip_root: bool| -> Vec<Val> {
        let mut found = Vec::new();
        let mut stack = vec![root];
        let mut first = skip_root;
        while let Some(v) = stack.pop() {
            if is_let[v as usize] && !first {
                found.push(v);
                continue;
            }
            first = false;
            stack.extend(p.insts[v as usize].operands());
        }
        found
    };
    let mut stmt_refs: Vec<Vec<Val>> = Vec::with_capacity(merged.len());
    for (ci, ch) in chunks.iter().enumerate() {
        for s in ch.iter() {
            let r = match *s {
                Stmt::Let(v) => {
                    if matches!(p.insts[v as usize], Inst::SinCos(_)) {
                        refs_of(p.insts[v as usize].operands()[0], false)
                    } else {
                        refs_of(v, true)
                    }
                }
                Stmt::Out(k) => refs_of(out.data[k], false),
            };
            for &v in &r {
                last_use[v as usize] = last_use[v as usize].max(ci);
            }
            stmt_refs.push(r);
        }
    }
    let mut fe = FnEmitter {
        model,
        kind: f.kind,
        p,
        uses: uses.clone(),
        is_let,
        def_chunk,
        chunk: 0,
        carry_in: Vec::new(),
        used_args: Vec::new(),
    };
    let fname = format_ident!("{}", f.kind.name());
    let ret = shape_type(sh);
    let doc = doc_of(model, f.kind);
    let allow = quote!(#[allow(
        clippy::too_many_lines,
        clippy::excessive_precision,
        clippy::approx_constant,
        clippy::unreadable_literal,
        clippy::many_single_char_names,
        clippy::similar_names
    )]);
    let target = |k: usize| -> TokenStream {
        match sh {
            Shape::Scalar => quote!(*out),
            Shape::Vector(_) => {
                let i = lit_usize(k);
                quote!(out[#i])
            }
            Shape::Matrix(..) => {
                let (i, j) = (lit_usize(k / out.cols), lit_usize(k % out.cols));
                quote!(out[#i][#j])
            }
        }
    };
    if !chunked {
        let mut body = Vec::new();
        for s in chunks[0] {
            if let Stmt::Let(v) = *s {
                body.push(fe.let_stmt(v)?);
            }
        }
        let mut entries = Vec::with_capacity(out.data.len());
        for &v in &out.data {
            entries.push(fe.expr(v)?.0);
        }
        let value = match sh {
            Shape::Scalar => entries.pop().expect("one entry"),
            Shape::Vector(_) => quote!([#(#entries),*]),
            Shape::Matrix(..) => {
                let rows = entries.chunks(out.cols.max(1)).map(|r| quote!([#(#r),*]));
                if out.cols == 0 {
                    let rows = (0..out.rows).map(|_| quote!([]));
                    quote!([#(#rows),*])
                } else {
                    quote!([#(#rows),*])
                }
            }
        };
        let ps = params(f.kind, &fe.used_args);
        return Ok(quote! {
            #doc
            #allow
            pub fn #fname(#(#ps),*) -> #ret {
                #(#body)*
                #value
            }
        });
    }
    // Chunked.
    let nchunks = chunks.len();
    let mut items = Vec::new();
    let mut calls = Vec::new();
    let mut carry_prev: Vec<Val> = Vec::new();
    for (ci, ch) in chunks.iter().enumerate() {
        fe.chunk = ci;
        fe.carry_in = carry_prev.clone();
        fe.used_args.clear();
        let mut body = Vec::new();
        for s in ch.iter() {
            match *s {
                Stmt::Let(v) => body.push(fe.let_stmt(v)?),
                Stmt::Out(k) => {
                    let e = fe.expr(out.data[k])?.0;
                    let t = target(k);
                    body.push(quote!(#t = #e;));
                }
            }
        }
        // Values defined so far and needed after this chunk.
        let carry_out: Vec<Val> = if ci + 1 < nchunks {
            (0..n as Val)
                .filter(|&v| {
                    fe.is_let[v as usize]
                        && fe.def_chunk[v as usize] <= ci
                        && last_use[v as usize] > ci
                })
                .collect()
        } else {
            Vec::new()
        };
        let mut ret_vals = Vec::with_capacity(carry_out.len());
        for &v in &carry_out {
            ret_vals.push(fe.expr(v)?.0);
        }
        let part = format_ident!("{}_part_{}", f.kind.name(), ci);
        let mut ps = params(f.kind, &fe.used_args);
        let mut call_args: Vec<TokenStream> = f
            .kind
            .args()
            .iter()
            .map(|&a| {
                let n = format_ident!("{}", arg_name(a));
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
        if ch.iter().any(|s| matches!(s, Stmt::Out(_))) {
            ps.push(quote!(out: &mut #ret));
            call_args.push(quote!(&mut out));
        }
        let kout = lit_usize(carry_out.len());
        let (ret_ty, ret_expr) = if ci + 1 < nchunks {
            (quote!(-> [f64; #kout]), quote!([#(#ret_vals),*]))
        } else {
            (quote!(), quote!())
        };
        let part_doc = format!(
            "Part {} of {} of [`{}`]: statements {}..{} of its straight-line program.",
            ci + 1,
            nchunks,
            f.kind.name(),
            ci * opts.chunk_statements,
            ci * opts.chunk_statements + ch.len()
        );
        items.push(quote! {
            #[doc = #part_doc]
            #allow
            fn #part(#(#ps),*) #ret_ty {
                #(#body)*
                #ret_expr
            }
        });
        if ci + 1 < nchunks {
            let next = format_ident!("c{}", ci + 1);
            calls.push(quote!(let #next = #part(#(#call_args),*);));
        } else {
            calls.push(quote!(#part(#(#call_args),*);));
        }
        carry_prev = carry_out;
    }
    // Constant outputs wait for no statement: they are written by the first part.
    let zero = shape_zero(sh);
    let all_args: Vec<Arg> = f.kind.args().to_vec();
    let ps = params(f.kind, &all_args);
    Ok(quote! {
        #(#items)*
        #doc
        #allow
        pub fn #fname(#(#ps),*) -> #ret {
            let mut out = #zero;
            #(#calls)*
            out
        }
    })
}

fn doc_of(model: &CompiledModel, kind: FnKind) -> TokenStream {
    let name = &model.name;
    let text = match kind {
        FnKind::MassMatrix => format!(
            " The mass matrix `M(q)` of `{name}` (`NU × NU`, row-major: `out[i][j]` is row i, column j), \
             from `M(q, t) u̇ = f(q, u, r, t)`.\n\n Arguments: `q` (coordinates, order of [`COORDINATES`]), \
             `p` (parameters, order of [`PARAMETERS`])."
        ),
        FnKind::Forcing => format!(
            " The forcing vector `f(q, u, r, t)` of `{name}` (length `NU`), from `M u̇ = f`.\n\n \
             Arguments: `q` ([`COORDINATES`]), `u` ([`SPEEDS`]), `r` ([`INPUTS`]), time `t`, `p` ([`PARAMETERS`])."
        ),
        FnKind::MassMatrixFull => format!(
            " The full mass matrix `M_full(x)` of `{name}` (`NX × NX`, row-major) over the state \
             `x = [q; u]`, from `M_full ẋ = F_full`.\n\n Arguments: `x` (`[q; u]`), `p` ([`PARAMETERS`])."
        ),
        FnKind::ForcingFull => format!(
            " The full forcing vector `F_full(x, r, t)` of `{name}` (length `NX`), from `M_full ẋ = F_full`.\n\n \
             Arguments: `x` (`[q; u]`), `r` ([`INPUTS`]), time `t`, `p` ([`PARAMETERS`])."
        ),
        FnKind::ForcingFullJacobianX => format!(
            " The Jacobian `∂F_full/∂x` of `{name}` (`NX × NX`, row-major: `out[i][j] = ∂F_full[i]/∂x[j]`), \
             by symbolic differentiation.\n\n Arguments: `x` (`[q; u]`), `r` ([`INPUTS`]), time `t`, `p` ([`PARAMETERS`])."
        ),
        FnKind::ForcingFullJacobianR => format!(
            " The Jacobian `∂F_full/∂r` of `{name}` (`NX × NR`, row-major: `out[i][j] = ∂F_full[i]/∂r[j]`), \
             by symbolic differentiation.\n\n Arguments: `x` (`[q; u]`), `r` ([`INPUTS`]), time `t`, `p` ([`PARAMETERS`])."
        ),
        FnKind::MassMatrixFullTimesJacobianX => format!(
            " `∂(M_full(x) · v)/∂x` of `{name}` (`NX × NX`, row-major: `out[i][j] = ∂(Σ_k M_full[i][k] v[k])/∂x[j]`), \
             so that linearization is exact at any operating point (use `v = ẋ`).\n\n \
             Arguments: `x` (`[q; u]`), `v` (any vector of length `NX`), `p` ([`PARAMETERS`])."
        ),
        FnKind::Rhs => format!(
            " The state derivative `ẋ` of `{name}` (length `NX`): solves `M_full(x) ẋ = F_full(x, r, t)` with \
             a square-root-free Cholesky (`L D Lᵀ`) factorization written out in the code \
             (no allocation, no loops). `M_full` must be positive definite (positive masses and lengths).\n\n \
             Arguments: time `t`, `x` (`[q; u]`), `r` ([`INPUTS`]), `p` ([`PARAMETERS`])."
        ),
        FnKind::TotalEnergy => format!(
            " The total mechanical energy `T + V` of `{name}` at `x = [q; u]`.\n\n \
             Arguments: `x` (`[q; u]`), `p` ([`PARAMETERS`])."
        ),
    };
    doc_lines(&text)
}

/// One `#[doc]` attribute per line, so that the formatter prints `///` comments.
fn doc_lines(text: &str) -> TokenStream {
    let lines = text.split('\n').map(|l| {
        let l = l.trim_end();
        let l = if l.is_empty() {
            String::new()
        } else if l.starts_with(' ') {
            l.to_string()
        } else {
            format!(" {l}")
        };
        quote!(#[doc = #l])
    });
    quote!(#(#lines)*)
}

fn str_array(names: &[String]) -> TokenStream {
    let lits = names.iter().map(|s| Literal::string(s));
    quote!([#(#lits),*])
}

/// The runtime `System` impl for the model struct.
fn runtime_impl(model: &CompiledModel, ty: &Ident, cfg: &TokenStream) -> TokenStream {
    let has_energy = model.function(FnKind::TotalEnergy).is_some();
    let energy = if has_energy {
        quote! {
            fn total_energy(&self, x: &[f64], p: &[f64]) -> Option<f64> {
                Some(total_energy(arr(x), arr(p)))
            }
        }
    } else {
        quote!()
    };
    quote! {
        /// A slice as a fixed-size array reference.
        ///
        /// # Panics
        /// If the slice does not have exactly `N` elements.
        #cfg
        fn arr<const N: usize>(s: &[f64]) -> &[f64; N] {
            match s.try_into() {
                Ok(a) => a,
                Err(_) => panic!("slice of length {} where {} values are expected", s.len(), N),
            }
        }

        /// The runtime view of this model: row-major flat slices, no allocation.
        ///
        /// Every method panics if a slice does not have the length the model needs.
        #cfg
        impl ::pydy_runtime::System for #ty {
            fn nq(&self) -> usize { NQ }
            fn nu(&self) -> usize { NU }
            fn nr(&self) -> usize { NR }
            fn np(&self) -> usize { NP }
            fn name(&self) -> &str { NAME }
            fn parameter_names(&self) -> Vec<String> { PARAMETERS.iter().map(|s| (*s).to_string()).collect() }
            fn coordinate_names(&self) -> Vec<String> { COORDINATES.iter().map(|s| (*s).to_string()).collect() }
            fn speed_names(&self) -> Vec<String> { SPEEDS.iter().map(|s| (*s).to_string()).collect() }
            fn input_names(&self) -> Vec<String> { INPUTS.iter().map(|s| (*s).to_string()).collect() }
            fn default_parameters(&self) -> Vec<f64> { DEFAULT_PARAMETERS.to_vec() }
            fn mass_matrix_full(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
                out.copy_from_slice(mass_matrix_full(arr(x), arr(p)).as_flattened());
            }
            fn forcing_full(&self, x: &[f64], r: &[f64], t: f64, p: &[f64], out: &mut [f64]) {
                out.copy_from_slice(&forcing_full(arr(x), arr(r), t, arr(p)));
            }
            fn forcing_full_jacobian_x(&self, x: &[f64], r: &[f64], t: f64, p: &[f64], out: &mut [f64]) {
                out.copy_from_slice(forcing_full_jacobian_x(arr(x), arr(r), t, arr(p)).as_flattened());
            }
            fn forcing_full_jacobian_r(&self, x: &[f64], r: &[f64], t: f64, p: &[f64], out: &mut [f64]) {
                out.copy_from_slice(forcing_full_jacobian_r(arr(x), arr(r), t, arr(p)).as_flattened());
            }
            fn mass_matrix_full_times_jacobian_x(&self, x: &[f64], v: &[f64], p: &[f64], out: &mut [f64]) {
                out.copy_from_slice(mass_matrix_full_times_jacobian_x(arr(x), arr(v), arr(p)).as_flattened());
            }
            fn rhs(&self, t: f64, x: &[f64], r: &[f64], p: &[f64], out: &mut [f64]) {
                out.copy_from_slice(&rhs(t, arr(x), arr(r), arr(p)));
            }
            #energy
        }
    }
}

/// Emit the model as formatted Rust source (see the module docs).
pub fn emit(model: &CompiledModel, opts: &EmitOptions) -> Result<String, CodegenError> {
    ident::check_model_name(&model.name)?;
    for v in &model.default_parameters {
        if !v.is_finite() {
            return Err(CodegenError::NonFinite {
                what: "a default parameter".into(),
                value: *v,
            });
        }
    }
    let (nq, nu, nr, np) = (
        lit_usize(model.nq()),
        lit_usize(model.nu()),
        lit_usize(model.nr()),
        lit_usize(model.np()),
    );
    let name_lit = Literal::string(&model.name);
    let params = str_array(&model.parameters);
    let coords = str_array(&model.coordinates);
    let speeds = str_array(&model.speeds);
    let inputs = str_array(&model.inputs);
    let defaults = model
        .default_parameters
        .iter()
        .map(|&v| lit_f64(v))
        .collect::<Result<Vec<_>, _>>()?;
    let ty_name = ident::type_name(&model.name);
    let ty = format_ident!("{}", ty_name);
    let alias = if ty_name == "Model" {
        quote!()
    } else {
        quote! {
            /// The model type under a generic name.
            pub type Model = #ty;
        }
    };
    let mut fns = Vec::new();
    for f in &model.functions {
        fns.push(emit_function(model, f, opts)?);
    }
    let runtime = match &opts.runtime {
        RuntimeImpl::None => quote!(),
        RuntimeImpl::Always => runtime_impl(model, &ty, &quote!()),
        RuntimeImpl::Feature(feat) => {
            let f = Literal::string(feat);
            runtime_impl(model, &ty, &quote!(#[cfg(feature = #f)]))
        }
    };
    let model_doc = format!(
        " The model `{}` as a type (zero-sized), for generic code such as `pydy_runtime::System`.",
        model.name
    );
    let inner = match opts.target {
        Target::Module => quote!(),
        Target::CrateRoot => {
            let d = format!(
                " Equations of motion of `{}`, generated by pydy-codegen {}: `M_full(x) ẋ = F_full(x, r, t)` \
                 over `x = [q; u]`, its Jacobians and an `rhs` with an inline Cholesky solve.\n\n \
                 Generated code: do not edit; regenerate with `pydy-gen`.",
                model.name,
                env!("CARGO_PKG_VERSION")
            );
            let lines = d.split('\n').map(|l| {
                let l = l.trim_end();
                let l = if l.is_empty() || l.starts_with(' ') {
                    l.to_string()
                } else {
                    format!(" {l}")
                };
                quote!(#![doc = #l])
            });
            quote! {
                #(#lines)*
                #![forbid(unsafe_code)]
            }
        }
    };
    let tokens = quote! {
        #inner
        /// The model's name.
        pub const NAME: &str = #name_lit;
        /// Number of generalized coordinates `q`.
        pub const NQ: usize = #nq;
        /// Number of generalized speeds `u`.
        pub const NU: usize = #nu;
        /// Number of inputs `r`.
        pub const NR: usize = #nr;
        /// Number of parameters `p`.
        pub const NP: usize = #np;
        /// Length of the state `x = [q; u]`.
        pub const NX: usize = NQ + NU;
        /// Parameter names, in the order of `p`.
        pub const PARAMETERS: [&str; NP] = #params;
        /// Coordinate names, in the order of `q`.
        pub const COORDINATES: [&str; NQ] = #coords;
        /// Speed names, in the order of `u`.
        pub const SPEEDS: [&str; NU] = #speeds;
        /// Input names, in the order of `r`.
        pub const INPUTS: [&str; NR] = #inputs;
        /// Default parameter values, in the order of [`PARAMETERS`].
        #[allow(clippy::approx_constant, clippy::excessive_precision, clippy::unreadable_literal)]
        pub const DEFAULT_PARAMETERS: [f64; NP] = [#(#defaults),*];

        #[doc = #model_doc]
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
        pub struct #ty;

        #alias

        #(#fns)*

        #runtime
    };
    let file: syn::File = syn::parse2(tokens).map_err(|e| CodegenError::Syntax(e.to_string()))?;
    let body = prettyplease::unparse(&file);
    let header = format!(
        "// @generated by pydy-codegen {} from the model `{}`: generated, do not edit.\n\
         // NQ = {}, NU = {}, NR = {}, NP = {}. Regenerate with `pydy-gen` or the build script.\n\n",
        env!("CARGO_PKG_VERSION"),
        model.name,
        model.nq(),
        model.nu(),
        model.nr(),
        model.np()
    );
    Ok(header + &body)
}

/// An index module: `pub mod <name> { include!(concat!(env!("OUT_DIR"), "/<name>.rs")); }`
/// for each `(name, doc)`, formatted, with the generated-file header.
pub fn index(models: &[(String, String)]) -> Result<String, CodegenError> {
    let mut items = Vec::new();
    for (name, doc) in models {
        ident::check_model_name(name)?;
        let m = format_ident!("{}", name);
        let file = Literal::string(&format!("/{name}.rs"));
        items.push(quote! {
            #[doc = #doc]
            pub mod #m {
                include!(concat!(env!("OUT_DIR"), #file));
            }
        });
    }
    let file: syn::File =
        syn::parse2(quote!(#(#items)*)).map_err(|e| CodegenError::Syntax(e.to_string()))?;
    Ok(format!(
        "// @generated by pydy-codegen {}: the index of the generated models; do not edit.\n\n{}",
        env!("CARGO_PKG_VERSION"),
        prettyplease::unparse(&file)
    ))
}
