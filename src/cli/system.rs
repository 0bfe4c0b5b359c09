//! The model as something the runtime can run: the bundled compiled code when this build has
//! it for the model's structure ([`pydy::bundled`]), else the IR interpreter over a fresh
//! derivation.

use super::source;
use super::ui::Ui;
use anyhow::Context as _;
use pydy::InterpretedModel;
use pydy_codegen::model::Model;
use pydy_runtime::System;

/// The runnable system for `model`. Parameters are not baked in (they are passed at run
/// time), so the bundled code serves any parameter values of the same structure.
pub fn runnable(model: &Model, ui: &Ui) -> anyhow::Result<Box<dyn System>> {
    let [sys] = runnables(model, ui)?;
    Ok(sys)
}

/// `N` independent systems for `model` (one per thread: an interpreted model's scratch is
/// not shared), derived and compiled once.
pub fn runnables<const N: usize>(
    model: &Model,
    ui: &Ui,
) -> anyhow::Result<[Box<dyn System + Send>; N]> {
    let systems: Vec<Box<dyn System + Send>> = if let Some(first) = pydy::bundled(model) {
        ui.detail(&format!(
            "using the bundled compiled code of {} for {}",
            first.name(),
            model.name
        ));
        std::iter::once(first)
            .chain((1..N).filter_map(|_| pydy::bundled(model)))
            .collect()
    } else {
        let spin = ui.spinner(&format!("deriving and compiling {}", model.name));
        let (mut ctx, eom) = source::derive(model, ui)?;
        let compiled = pydy_codegen::compile(&mut ctx, &eom)
            .with_context(|| format!("cannot compile the equations of motion of {}", model.name));
        spin.finish_and_clear();
        let compiled = compiled?;
        ui.detail("compiled to IR; running it with the interpreter");
        let mut v: Vec<Box<dyn System + Send>> = (1..N)
            .map(|_| Box::new(InterpretedModel::new(compiled.clone())) as Box<dyn System + Send>)
            .collect();
        v.push(Box::new(InterpretedModel::new(compiled)));
        v
    };
    systems
        .try_into()
        .map_err(|_| anyhow::anyhow!("internal error: fewer than {N} systems for {}", model.name))
}
