//! The top-level form: `pydy-gen (--links N | MODEL.toml) [-o DIR] [--force]` writes a
//! standalone crate.

use super::args::{GenerateArgs, Global, Source};
use super::error::input;
use super::source;
use super::ui::Ui;

pub fn run(a: &GenerateArgs, g: &Global, ui: &Ui) -> anyhow::Result<()> {
    if a.links.is_none() && a.model.is_none() {
        return Err(input(
            "nothing to do: give --links N or MODEL.toml to write a crate, or a subcommand \
             (eom, eval, simulate, lqr, report, stats); see 'pydy-gen --help'",
        ));
    }
    let src = Source {
        links: a.links,
        model: a.model.clone(),
    };
    let model = source::load(&src, g, ui)?;
    let dir = a
        .output
        .clone()
        .unwrap_or_else(|| std::path::PathBuf::from(&model.name));
    ui.detail(&format!(
        "would write the crate {} to {}",
        model.name,
        dir.display()
    ));
    // Waits for pydy_codegen::write_crate (the IR/emitter work).
    Err(anyhow::anyhow!(
        "writing a standalone crate is not yet available in this build \
         (pydy_codegen::write_crate has not landed); nothing was written"
    ))
}
