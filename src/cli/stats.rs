//! `pydy-gen stats`: operation counts per generated function, after lowering and after each
//! IR pass, and the temporaries (the `let`s) of the emitted code.

use super::args::{Global, StatsArgs};
use super::output;
use super::source;
use super::ui::Ui;
use anyhow::Context as _;
use pydy_codegen::compile::Function;
use std::fmt::Write as _;

fn table(out: &mut String, name: &str, f: &Function) {
    let _ = writeln!(out, "{name}");
    let _ = writeln!(
        out,
        "  {:<16} {:>8} {:>8} {:>6} {:>6} {:>7} {:>8} {:>7}",
        "after", "adds", "muls", "divs", "negs", "calls", "total", "temps"
    );
    for s in &f.stats {
        let c = &s.counts;
        let _ = writeln!(
            out,
            "  {:<16} {:>8} {:>8} {:>6} {:>6} {:>7} {:>8} {:>7}",
            s.pass,
            c.adds,
            c.muls,
            c.divs,
            c.negs,
            c.calls,
            c.total(),
            c.temporaries
        );
    }
}

pub fn stats(a: &StatsArgs, g: &Global, ui: &Ui) -> anyhow::Result<()> {
    let model = source::load(&a.source, g, ui)?;
    let (mut ctx, eom) = source::derive(&model, ui)?;
    let compiled = pydy_codegen::compile(&mut ctx, &eom)
        .with_context(|| format!("cannot compile the equations of motion of {}", model.name))?;
    let mut out = String::new();
    let _ = writeln!(out, "model {} ({} DAG nodes)", model.name, ctx.len());
    for f in &compiled.functions {
        table(&mut out, f.kind.name(), f);
    }
    table(
        &mut out,
        "mass_matrix_full + forcing_full (one program)",
        &compiled.joint_full,
    );
    output::print_stdout(out.trim_end())
}
