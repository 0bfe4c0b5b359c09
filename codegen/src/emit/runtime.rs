//! The runtime impl: `impl pydy_runtime::System` for the model type, written from the
//! contract table.
//!
//! Every contract function that is also a `System` method (all but `mass_matrix`,
//! `forcing` and `total_energy`, which returns an `Option`) becomes a method of the same
//! name whose array arguments are slices (checked to their lengths) and whose output is
//! written row-major into `out`. Methods with defaults in the trait (constraints, points)
//! are overridden only when the model has them.

use crate::compile::CompiledModel;
use crate::contract::{Arg, FnKind, Shape};
use crate::error::CodegenError;
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

/// The contract functions that are required `System` methods (no default in the trait):
/// a model compiled for a subset of the contract implements `System` only if it has them.
const REQUIRED: [FnKind; 6] = [
    FnKind::MassMatrixFull,
    FnKind::ForcingFull,
    FnKind::ForcingFullJacobianX,
    FnKind::ForcingFullJacobianR,
    FnKind::MassMatrixFullTimesJacobianX,
    FnKind::Rhs,
];

/// Refuse a runtime impl for a subset without every required `System` method.
pub(super) fn check_subset(model: &CompiledModel) -> Result<(), CodegenError> {
    let missing: Vec<&str> = REQUIRED
        .into_iter()
        .filter(|&k| !model.has(k))
        .map(FnKind::name)
        .collect();
    if missing.is_empty() {
        return Ok(());
    }
    Err(CodegenError::Subset(format!(
        "the runtime's System impl needs {}, which the function list leaves out: add them or drop the runtime impl",
        missing.join(", ")
    )))
}

/// Is the contract function a `System` method of the same name and arguments?
fn is_system_method(kind: FnKind) -> bool {
    !matches!(
        kind,
        FnKind::MassMatrix
            | FnKind::Forcing
            | FnKind::TotalEnergy
            | FnKind::RhsJacobianX
            | FnKind::RhsJacobianR
    )
}

/// One `System` method forwarding to the generated function.
fn method(kind: FnKind) -> TokenStream {
    let name = format_ident!("{}", kind.name());
    let params = kind.args().iter().map(|&a| {
        let n = format_ident!("{}", a.name());
        if a == Arg::T {
            quote!(#n: f64)
        } else {
            quote!(#n: &[f64])
        }
    });
    let call_args = kind.args().iter().map(|&a| {
        let n = format_ident!("{}", a.name());
        if a == Arg::T {
            quote!(#n)
        } else {
            quote!(arr(#n))
        }
    });
    let copy = match kind.shape() {
        Shape::Matrix(..) => quote!(out.copy_from_slice(#name(#(#call_args),*).as_flattened());),
        _ => quote!(out.copy_from_slice(&#name(#(#call_args),*));),
    };
    quote! {
        fn #name(&self, #(#params,)* out: &mut [f64]) {
            #copy
        }
    }
}

/// The runtime `System` impl for the model struct `ty`, under the attribute `cfg`.
pub(super) fn runtime_impl(model: &CompiledModel, ty: &Ident, cfg: &TokenStream) -> TokenStream {
    let methods = FnKind::ALL
        .into_iter()
        .filter(|&k| is_system_method(k) && model.has(k))
        .map(method);
    let energy = if model.has(FnKind::TotalEnergy) {
        quote! {
            fn total_energy(&self, x: &[f64], p: &[f64]) -> Option<f64> {
                Some(total_energy(arr(x), arr(p)))
            }
        }
    } else {
        quote!()
    };
    let points = if model.has(FnKind::PointPositions) {
        quote! {
            fn visual_points(&self) -> Vec<String> { VISUAL_POINTS.iter().map(|s| (*s).to_string()).collect() }
        }
    } else {
        quote!()
    };
    let frames = if model.has(FnKind::FrameOrientations) {
        quote! {
            fn visual_frames(&self) -> Vec<String> { VISUAL_FRAMES.iter().map(|s| (*s).to_string()).collect() }
        }
    } else {
        quote!()
    };
    let outputs = quote! {
        fn output_names(&self) -> Vec<String> { OUTPUTS.iter().map(|s| (*s).to_string()).collect() }
    };
    let dependent = if model.constraints.is_some() {
        quote! {
            fn n_dependent_q(&self) -> usize { NQD }
            fn n_dependent_u(&self) -> usize { NUD }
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
            #dependent
            #points
            #frames
            #outputs
            #(#methods)*
            #energy
        }
    }
}
