//! Subcommands whose runtime is not wired yet: they validate their input (so bad flags and
//! model files get the same errors as everywhere) and then say so.

use super::args::{Global, LqrArgs, ReportArgs, SimulateArgs, StatsArgs};
use super::output;
use super::source;
use super::ui::Ui;

fn not_yet(what: &str) -> anyhow::Error {
    anyhow::anyhow!("`pydy-gen {what}` is not yet available in this build")
}

pub fn simulate(a: &SimulateArgs, g: &Global, ui: &Ui) -> anyhow::Result<()> {
    source::load(&a.source, g, ui)?;
    for (flag, path) in [
        ("--json", &a.json),
        ("--csv", &a.csv),
        ("--plot", &a.plot),
        ("--animate", &a.animate),
        ("--html", &a.html),
    ] {
        if let Some(p) = path {
            output::check_output_path(flag, p)?;
        }
    }
    Err(not_yet("simulate"))
}

pub fn lqr(a: &LqrArgs, g: &Global, ui: &Ui) -> anyhow::Result<()> {
    source::load(&a.source, g, ui)?;
    Err(not_yet("lqr"))
}

pub fn report(a: &ReportArgs, g: &Global, ui: &Ui) -> anyhow::Result<()> {
    source::load(&a.source, g, ui)?;
    Err(not_yet("report"))
}

pub fn stats(a: &StatsArgs, g: &Global, ui: &Ui) -> anyhow::Result<()> {
    source::load(&a.source, g, ui)?;
    Err(not_yet("stats"))
}
