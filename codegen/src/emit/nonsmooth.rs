//! The helpers of the non-smooth functions in a generated module: `sign`, `heaviside`,
//! `nan_min` and `nan_max`, copied item for item from [`crate::expr::nonsmooth_f64`] (the
//! functions the interpreter runs), and only those the module's programs call, so that
//! generated code stays warning-free. They use `core` only, so `no_std` code has them too.

use super::module::kernel;
use crate::compile::CompiledModel;
use crate::error::CodegenError;
use crate::expr::{Func, Func2, nonsmooth_f64};
use crate::ir::Inst;
use proc_macro2::TokenStream;
use quote::quote;

/// The helper that computes `f` (`min` → `nan_min`, `max` → `nan_max`).
pub(super) fn helper2(f: Func2) -> &'static str {
    match f {
        Func2::Min => "nan_min",
        Func2::Max => "nan_max",
        Func2::Atan2 => unreachable!("atan2 is a method"),
    }
}

/// The helper items `model` needs, in a fixed order.
pub(super) fn helpers(model: &CompiledModel) -> Result<TokenStream, CodegenError> {
    let mut need = [false; 4];
    for inst in model.functions.iter().flat_map(|f| &f.program.insts) {
        match inst {
            // heaviside calls sign
            Inst::Call(Func::Heaviside, _) => (need[0], need[1]) = (true, true),
            Inst::Call(Func::Sign, _) => need[0] = true,
            Inst::Call2(Func2::Min, ..) => need[2] = true,
            Inst::Call2(Func2::Max, ..) => need[3] = true,
            _ => {}
        }
    }
    let names = ["sign", "heaviside", "nan_min", "nan_max"];
    let mut items = Vec::new();
    for (name, _) in names.iter().zip(need).filter(|(_, n)| *n) {
        let item = kernel(nonsmooth_f64::SOURCE, name)?;
        items.push(quote!(#[inline] #item));
    }
    Ok(quote!(#(#items)*))
}
