//! `pydy-gen stats`: operation counts per generated function after each IR pass.

use super::args::{Global, StatsArgs};
use super::source;
use super::ui::Ui;

/// Compile the model and print [`pydy_codegen::CompiledModel::stats_report`].
pub fn run(a: &StatsArgs, g: &Global, ui: &Ui) -> anyhow::Result<()> {
    use std::io::Write as _;
    let model = source::load(&a.source, g, ui)?;
    let (mut ctx, eom) = source::derive(&model, ui)?;
    let compiled = pydy_codegen::compile(&mut ctx, &eom)
        .map_err(|e| anyhow::anyhow!("cannot generate code for {}: {e}", model.name))?;
    let mut out = std::io::stdout().lock();
    out.write_all(compiled.stats_report().as_bytes())?;
    out.flush()?;
    Ok(())
}
