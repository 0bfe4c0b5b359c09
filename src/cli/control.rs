//! `pydy-gen lqr`, and the LQR design shared with `simulate --lqr` and `report`.

use super::args::{Global, LqrArgs};
use super::output::{check_output_path, print_stdout, shown, write_file};
use super::source;
use super::system::plant;
use super::ui::Ui;
use anyhow::Context as _;
use pydy::Plant;
use pydy::plant::{Design, json};

/// Design the plant's LQR gain ([`Plant::design_lqr`]), saying how it went with `--verbose`.
pub(super) fn design(plant: &Plant, ui: &Ui) -> anyhow::Result<Design> {
    let d = plant.design_lqr()?;
    match &d.reduced {
        Some(rd) => ui.detail(&format!(
            "LQR in {} of the independent states: relative Riccati residual {:.2e}, \
             controllable: {}, coupling to the states left out {:.1e}",
            d.lqr.states.len(),
            d.lqr.lqr.residual,
            d.lqr.controllability.controllable,
            rd.coupling
        )),
        None => ui.detail(&format!(
            "LQR: relative Riccati residual {:.2e}, controllable: {}",
            d.lqr.lqr.residual, d.lqr.controllability.controllable
        )),
    }
    Ok(d)
}

/// `pydy-gen lqr`: the design as JSON on stdout ([`json::design`]).
pub(super) fn lqr(a: &LqrArgs, g: &Global, ui: &Ui) -> anyhow::Result<()> {
    if let Some(path) = &a.rust {
        check_output_path("--rust", path)?;
    }
    let model = source::load(&a.source, g, ui)?;
    let plant = plant(model, ui)?;
    let d = design(&plant, ui)?;
    if let Some(path) = &a.rust {
        let name = &plant.model().name;
        let code = d
            .to_rust(name)
            .with_context(|| format!("cannot write the gain of {name} as Rust"))?;
        write_file(path, code.as_bytes())?;
        ui.info(&format!("wrote the gain as Rust to {}", shown(path)));
    }
    print_stdout(&serde_json::to_string_pretty(&json::design(&plant, &d))?)
}
