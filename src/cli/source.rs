//! Resolving `--links N | MODEL.toml` into a validated model, and deriving it.

use super::args::{Global, Source};
use super::error::input;
use super::ui::Ui;
use anyhow::Context as _;
use pydy::expr::{Context, EquationsOfMotion};
use pydy::{Limits, Model, cart_pendulum};

/// The limits in force (`--max-links`: the seed shorthand's size).
pub(super) fn limits(g: &Global) -> Limits {
    Limits {
        shorthand_size: g.max_links,
        ..Limits::default()
    }
}

/// The model named on the command line, validated against the limits. Every failure is an
/// input error (exit 2) naming the flag or the file, line and column.
pub(super) fn load(src: &Source, g: &Global, ui: &Ui) -> anyhow::Result<Model> {
    let limits = limits(g);
    let model = match (src.links, &src.model) {
        (Some(n), None) => {
            let links = i64::try_from(n).unwrap_or(i64::MAX);
            if let Some((_, why)) = cart_pendulum::links_problem(&limits, links) {
                return Err(input(format!("--links {n} {why}")));
            }
            cart_pendulum::model(n)
        }
        (None, Some(path)) => Model::from_file_with(path, &limits)?,
        _ => return Err(input("give either --links N or a MODEL.toml file")),
    };
    for w in model.warnings() {
        ui.warning(&w.to_string());
    }
    let mut model = model;
    for (name, value) in &g.params {
        model
            .set_parameter(name, *value)
            .map_err(|e| input(format!("--param {name}={value}: {e}")))?;
    }
    match &model.shorthand {
        Some(s) => ui.detail(&format!("model {}: {}", model.name, s.summary)),
        None => ui.detail(&format!(
            "model {}: {} coordinates, {} speeds, {} inputs",
            model.name,
            model.nq(),
            model.nu(),
            model.nr()
        )),
    }
    Ok(model)
}

/// Derive the equations of motion (a runtime failure, exit 1, if it fails).
pub(super) fn derive(model: &Model, ui: &Ui) -> anyhow::Result<(Context, EquationsOfMotion)> {
    let mut ctx = Context::new();
    let eom = model
        .derive(&mut ctx)
        .with_context(|| format!("cannot derive the equations of motion of {}", model.name))?;
    ui.detail(&format!("derived: {} DAG nodes", ctx.len()));
    Ok((ctx, eom))
}
