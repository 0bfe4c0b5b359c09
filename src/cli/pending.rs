//! Subcommands whose runtime is not wired yet: they validate their input (so bad flags and
//! model files get the same errors as everywhere) and then say so.

use super::args::{Global, ReportArgs};
use super::source;
use super::ui::Ui;

fn not_yet(what: &str) -> anyhow::Error {
    anyhow::anyhow!("`pydy-gen {what}` is not yet available in this build")
}

pub fn report(a: &ReportArgs, g: &Global, ui: &Ui) -> anyhow::Result<()> {
    source::load(&a.source, g, ui)?;
    Err(not_yet("report"))
}
