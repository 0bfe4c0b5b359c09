//! `pydy-gen expand`: print the general model file a model stands for.

use super::args::{ExpandArgs, Global};
use super::source;
use super::ui::Ui;

/// Print [`pydy::Model::to_toml_string`] of the model.
pub(super) fn run(a: &ExpandArgs, g: &Global, ui: &Ui) -> anyhow::Result<()> {
    use std::io::Write as _;
    let model = source::load(&a.source, g, ui)?;
    let mut out = std::io::stdout().lock();
    out.write_all(model.to_toml_string().as_bytes())?;
    out.flush()?;
    Ok(())
}
