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
    if let Some(sys) = pydy::bundled(model) {
        ui.detail(&format!(
            "using the bundled compiled code of {} for {}",
            sys.name(),
            model.name
        ));
        return Ok(sys);
    }
    let spin = ui.spinner(&format!("deriving and compiling {}", model.name));
    let (mut ctx, eom) = source::derive(model, ui)?;
    let compiled = pydy_codegen::compile(&mut ctx, &eom)
        .with_context(|| format!("cannot compile the equations of motion of {}", model.name));
    spin.finish_and_clear();
    let compiled = compiled?;
    ui.detail("compiled to IR; running it with the interpreter");
    Ok(Box::new(InterpretedModel::new(compiled)))
}
