//! The model as something the runtime can run ([`pydy::Plant`]), with the CLI's messages:
//! the bundled compiled code when this build has the model's structure, else the IR
//! interpreter over a fresh derivation.

use super::ui::Ui;
use pydy::{Model, Plant};

/// The plant of `model`. Parameters are not baked in (they are passed at run time), so the
/// bundled code serves any parameter values of the same structure.
pub(super) fn plant(model: Model, ui: &Ui) -> anyhow::Result<Plant> {
    let spin = pydy::bundled_code(&model)
        .is_none()
        .then(|| ui.spinner(&format!("deriving and compiling {}", model.name)));
    let plant = Plant::new(model);
    if let Some(spin) = spin {
        spin.finish_and_clear();
    }
    Ok(announce(plant?, ui))
}

/// The plant of `model` with its equations of motion, derived once.
pub(super) fn plant_with_equations(model: Model, ui: &Ui) -> anyhow::Result<Plant> {
    let spin = ui.spinner("deriving the equations of motion");
    let plant = Plant::with_equations(model);
    spin.finish_and_clear();
    Ok(announce(plant?, ui))
}

/// The `--verbose` lines: the derivation's size, and where the numbers come from.
fn announce(plant: Plant, ui: &Ui) -> Plant {
    if let Some(n) = plant.derived_nodes() {
        ui.detail(&format!("derived: {n} DAG nodes"));
    }
    if plant.bundled().is_some() {
        ui.detail(&format!(
            "using the bundled compiled code of {} for {}",
            plant.system().name(),
            plant.model().name
        ));
    } else {
        ui.detail("compiled to IR; running it with the interpreter");
    }
    plant
}
