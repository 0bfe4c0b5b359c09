//! The module: constants, the model type, every function, the solver helpers and the
//! runtime impl, parsed and formatted with a header.
//!
//! Besides the contract functions the module has `step_rk4` (one allocation-free classical
//! Runge–Kutta step) and `outputs` (`outputs_at` at the rate `rhs` gives); `rhs` by LU ([`RhsSolve::Lu`]) calls `mass_matrix_full`,
//! `forcing_full` and a private `lu_solve`, the very item of [`crate::solve::lu`] (taken from
//! its source, so the interpreter runs the same code). With [`EmitOptions::no_std`] a crate
//! root is `#![no_std]`, math is `libm`, and a private `powi` (binary powering) replaces
//! `f64::powi`, which `core` lacks.

use super::chunk::{doc_of, emit_function};
use super::expr::{Math, lit_f64, lit_usize};
use super::format::{Formatter, syntax};
use super::runtime::runtime_impl;
use super::{EmitOptions, RuntimeImpl, Target, ident};
use crate::compile::{CompiledModel, RhsSolve};
use crate::contract::FnKind;
use crate::error::CodegenError;
use crate::ir::Inst;
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

/// One `#[doc]` attribute per line, so that the formatter prints `///` comments.
pub(super) fn doc_lines(text: &str) -> TokenStream {
    let lines = text.split('\n').map(|l| {
        let l = doc_line(l);
        quote!(#[doc = #l])
    });
    quote!(#(#lines)*)
}

fn doc_line(l: &str) -> String {
    let l = l.trim_end();
    if l.is_empty() || l.starts_with(' ') {
        l.to_string()
    } else {
        format!(" {l}")
    }
}

fn str_array(names: &[String]) -> TokenStream {
    let lits = names.iter().map(|s| Literal::string(s));
    quote!([#(#lits),*])
}

/// The function `name` of the source file `source` (one of the numeric solves of
/// [`crate::ir`]), as a private item.
pub(super) fn kernel(source: &str, name: &str) -> Result<TokenStream, CodegenError> {
    let file = syn::parse_file(source).map_err(syntax)?;
    let mut f = file
        .items
        .into_iter()
        .find_map(|it| match it {
            syn::Item::Fn(f) if f.sig.ident == name => Some(f),
            _ => None,
        })
        .ok_or_else(|| CodegenError::Syntax(format!("the solver source has no fn {name}")))?;
    f.vis = syn::Visibility::Inherited;
    Ok(quote!(#f))
}

/// `rhs` by a numeric solve, `step_rk4` and the private helpers the functions need.
fn solvers(model: &CompiledModel, math: Math) -> Result<TokenStream, CodegenError> {
    let mut items = Vec::new();
    let doc = doc_of(model, FnKind::Rhs);
    let has_rhs = model.has(FnKind::Rhs);
    match model.rhs_solve {
        _ if !has_rhs => {}
        RhsSolve::Ldlt | RhsSolve::OrderN => {}
        RhsSolve::Lu => {
            let kernel = kernel(crate::solve::lu::SOURCE, "lu_solve")?;
            items.push(quote! {
                #doc
                pub fn rhs(t: f64, x: &[f64; NX], r: &[f64; NR], p: &[f64; NP]) -> [f64; NX] {
                    let mut a = mass_matrix_full(x, p);
                    let mut b = forcing_full(x, r, t, p);
                    lu_solve(NX, a.as_flattened_mut(), &mut b);
                    b
                }

                #kernel
            });
        }
        RhsSolve::LdltKernel => {
            let kernel = kernel(crate::solve::ldlt_kernel::SOURCE, "ldlt_solve")?;
            items.push(quote! {
                #doc
                pub fn rhs(t: f64, x: &[f64; NX], r: &[f64; NR], p: &[f64; NP]) -> [f64; NX] {
                    let mut b = forcing_full(x, r, t, p);
                    let q: [f64; NQ] = ::core::array::from_fn(|i| x[i]);
                    let mut a = mass_matrix(&q, p);
                    ldlt_solve(NU, a.as_flattened_mut(), &mut b[NQ..]);
                    b
                }

                #kernel
            });
        }
    }
    if let Some(inner) = FnKind::Outputs
        .rates_from()
        .filter(|_| model.has(FnKind::Outputs))
    {
        let doc = doc_of(model, FnKind::Outputs);
        let at = format_ident!("{}", inner.name());
        items.push(quote! {
            #doc
            pub fn outputs(x: &[f64; NX], r: &[f64; NR], t: f64, p: &[f64; NP]) -> [f64; NO] {
                #at(x, &rhs(t, x, r, p), r, t, p)
            }
        });
    }
    let rk4_doc = doc_lines(
        "One classical Runge–Kutta (RK4) step of `ẋ = rhs(t, x, r, p)` from `t` to `t + dt`, with the input `r` held over the step; `x` is updated in place (no allocation):\n\n`x ← x + dt/6 · (k1 + 2 k2 + 2 k3 + k4)`, `k1 = rhs(t, x)`, `k2 = rhs(t + dt/2, x + dt/2 · k1)`, `k3 = rhs(t + dt/2, x + dt/2 · k2)`, `k4 = rhs(t + dt, x + dt · k3)`.",
    );
    items.push(if has_rhs {
        quote! {
            #rk4_doc
            pub fn step_rk4(t: f64, x: &mut [f64; NX], r: &[f64; NR], dt: f64, p: &[f64; NP]) {
                let h = 0.5 * dt;
                let k1 = rhs(t, x, r, p);
                let x2: [f64; NX] = ::core::array::from_fn(|i| x[i] + h * k1[i]);
                let k2 = rhs(t + h, &x2, r, p);
                let x3: [f64; NX] = ::core::array::from_fn(|i| x[i] + h * k2[i]);
                let k3 = rhs(t + h, &x3, r, p);
                let x4: [f64; NX] = ::core::array::from_fn(|i| x[i] + dt * k3[i]);
                let k4 = rhs(t + dt, &x4, r, p);
                for (i, xi) in x.iter_mut().enumerate() {
                    *xi += dt / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
                }
            }
        }
    } else {
        quote!()
    });
    let uses_powi = model
        .functions
        .iter()
        .any(|f| f.program.insts.iter().any(|i| matches!(i, Inst::Powi(..))));
    items.push(super::nonsmooth::helpers(model)?);
    if math == Math::Libm && uses_powi {
        items.push(quote! {
            /// `x^k` by binary powering (`core` has no `f64::powi`).
            fn powi(x: f64, k: i32) -> f64 {
                let mut base = if k < 0 { 1.0 / x } else { x };
                let mut e = k.unsigned_abs();
                let mut acc = 1.0;
                while e > 0 {
                    if e & 1 == 1 {
                        acc *= base;
                    }
                    base *= base;
                    e >>= 1;
                }
                acc
            }
        });
    }
    Ok(quote!(#(#items)*))
}

/// Inner attributes and crate docs of a crate root.
fn crate_root(model: &CompiledModel, no_std: bool) -> TokenStream {
    let no_std_note = if no_std {
        " (`#![no_std]`: math from `libm`, no allocation)"
    } else {
        ""
    };
    let d = format!(
        "Equations of motion of `{}`, generated by pydy-codegen {}: `M_full(x) ẋ = F_full(x, r, t)` over `x = [q; u]`, its Jacobians and an `rhs` that solves for `ẋ`{}.\n\nGenerated code: do not edit; regenerate with `pydy-gen`.",
        model.name,
        env!("CARGO_PKG_VERSION"),
        no_std_note
    );
    // A subset has only the functions its docs name, not necessarily the Jacobians or rhs.
    let d = match &model.subset {
        Some(s) => format!(
            "Functions of the equations of motion `M_full(x) ẋ = F_full(x, r, t)` of `{}` over `x = [q; u]`, generated by pydy-codegen {}{no_std_note}.\n\n{}\n\nGenerated code: do not edit; regenerate with `pydy-gen`.",
            model.name,
            env!("CARGO_PKG_VERSION"),
            crate::contract::subset::describe(&s.asked, &s.closed)
        ),
        None => d,
    };
    let lines = d.split('\n').map(|l| {
        let l = doc_line(l);
        quote!(#![doc = #l])
    });
    let no_std = if no_std { quote!(#![no_std]) } else { quote!() };
    quote! {
        #(#lines)*
        #no_std
        #![forbid(unsafe_code)]
    }
}

/// Constants of constrained models and models with drawn points.
fn optional_constants(model: &CompiledModel) -> TokenStream {
    let mut items = Vec::new();
    if model.has(FnKind::PointPositions) {
        let nvp = lit_usize(model.visual_points.len());
        let names = str_array(&model.visual_points);
        items.push(quote! {
            /// Number of drawn points.
            pub const NVP: usize = #nvp;
            /// Names of the drawn points, the rows of [`point_positions`].
            pub const VISUAL_POINTS: [&str; NVP] = #names;
        });
    }
    if model.has(FnKind::FrameOrientations) {
        let nvf = lit_usize(model.visual_frames.len());
        let names = str_array(&model.visual_frames);
        items.push(quote! {
            /// Number of drawn frames.
            pub const NVF: usize = #nvf;
            /// Names of the drawn frames, the rows of [`frame_orientations`].
            pub const VISUAL_FRAMES: [&str; NVF] = #names;
        });
    }
    if let Some((nqd, nud)) = model.constraints {
        let (nqd, nud) = (lit_usize(nqd), lit_usize(nud));
        items.push(quote! {
            /// Number of dependent coordinates (the last entries of `q`).
            pub const NQD: usize = #nqd;
            /// Number of dependent speeds (the last entries of `u`).
            pub const NUD: usize = #nud;
        });
    }
    quote!(#(#items)*)
}

/// Emit the model as formatted Rust source (see [`super`]).
pub(super) fn emit(model: &CompiledModel, opts: &EmitOptions) -> Result<String, CodegenError> {
    ident::check_model_name(&model.name)?;
    if opts.no_std && opts.runtime != RuntimeImpl::None {
        return Err(CodegenError::Invalid(
            "no_std code cannot implement pydy_runtime::System (the runtime needs std): drop the runtime impl or no_std".into(),
        ));
    }
    if opts.runtime != RuntimeImpl::None {
        super::runtime::check_subset(model)?;
    }
    let math = if opts.no_std { Math::Libm } else { Math::Std };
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
    let no = lit_usize(model.output_names.len());
    let outputs = str_array(&model.output_names);
    let defaults = model
        .default_parameters
        .iter()
        .map(|&v| {
            lit_f64(v).map_err(|_| CodegenError::NonFinite {
                what: "a default parameter".into(),
                value: v,
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let optional = optional_constants(model);
    let outputs_doc = if model.has(FnKind::Outputs) {
        " Output names, in the order of [`outputs`]."
    } else {
        " Output names, in the order of `outputs`."
    };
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
    let model_doc = format!(
        " The model `{}` as a type (zero-sized), for generic code such as `pydy_runtime::System`.",
        model.name
    );
    let inner = match opts.target {
        Target::Module => quote!(),
        Target::CrateRoot => crate_root(model, opts.no_std),
    };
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
    let header = match &model.subset {
        Some(s) => format!(
            "{}\n// {}\n\n",
            header.trim_end(),
            crate::contract::subset::describe(&s.asked, &s.closed)
        ),
        None => header,
    };
    let mut fmt = Formatter::new(header);
    fmt.tokens(quote! {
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
        /// Number of outputs (`[outputs]`, `[constraint_forces]`, the energies).
        pub const NO: usize = #no;
        #optional
        /// Parameter names, in the order of `p`.
        pub const PARAMETERS: [&str; NP] = #params;
        /// Coordinate names, in the order of `q`.
        pub const COORDINATES: [&str; NQ] = #coords;
        /// Speed names, in the order of `u`.
        pub const SPEEDS: [&str; NU] = #speeds;
        /// Input names, in the order of `r`.
        pub const INPUTS: [&str; NR] = #inputs;
        #[doc = #outputs_doc]
        pub const OUTPUTS: [&str; NO] = #outputs;
        /// Default parameter values, in the order of [`PARAMETERS`].
        #[allow(clippy::approx_constant, clippy::excessive_precision, clippy::unreadable_literal)]
        pub const DEFAULT_PARAMETERS: [f64; NP] = [#(#defaults),*];

        #[doc = #model_doc]
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
        pub struct #ty;

        #alias
    })?;
    // Each function's text on its own (in parallel), the largest first; joined in order.
    let fns = &model.functions;
    let texts = crate::par::map_ranked(
        fns.len(),
        |i| std::cmp::Reverse(fns[i].program.insts.len()),
        |i| {
            let mut part = Formatter::default();
            emit_function(model, &fns[i], opts, math, &mut part).map(|()| part.finish())
        },
    );
    for t in texts {
        fmt.text(&t?);
    }
    let solvers = solvers(model, math)?;
    let runtime = match &opts.runtime {
        RuntimeImpl::None => quote!(),
        RuntimeImpl::Always => runtime_impl(model, &ty, &quote!()),
        RuntimeImpl::Feature(feat) => {
            let f = Literal::string(feat);
            runtime_impl(model, &ty, &quote!(#[cfg(feature = #f)]))
        }
    };
    fmt.tokens(quote! {
        #solvers

        #runtime
    })?;
    Ok(fmt.finish())
}
