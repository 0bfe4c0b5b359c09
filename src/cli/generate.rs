//! The top-level form: `pydy-gen (--links N | MODEL.toml) [-o DIR] [--force]` writes a
//! standalone crate (Cargo.toml, src/lib.rs, README.md and the marker `.pydy-gen`) with
//! [`pydy::generate::write_crate`]; with `--python`, a Python extension crate (also
//! pyproject.toml and src/model.rs) with [`pydy::generate::write_python_crate`].

use super::args::{GenerateArgs, Global, RhsArg, Source};
use super::error::input;
use super::output;
use super::output::shown;
use super::source;
use super::ui::Ui;
use pydy::generate::{
    CodegenError, CrateOptions, FnKind, MARKER, PythonOptions, RhsChoice, compile_only_choosing,
    compile_subset_choosing, write_crate, write_python_crate,
};
use std::path::PathBuf;

pub(super) fn run(a: &GenerateArgs, g: &Global, ui: &Ui) -> anyhow::Result<()> {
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
        .unwrap_or_else(|| PathBuf::from(&model.name));
    // Refuse a foreign directory before any work (write_crate checks again).
    let refusal = format!(
        "exists and was not written by pydy-gen (no {MARKER} marker); choose another \
         directory or pass --force to replace its files"
    );
    output::check_output_dir(&dir, a.force, MARKER, &refusal)?;
    let (mut ctx, eom) = source::derive(&model, ui)?;
    // Every function of the crate (or the subset asked for), without the op-count
    // report's joint program, with the `rhs` asked for.
    let choice = match a.rhs {
        RhsArg::Auto => RhsChoice::Auto,
        RhsArg::Dense => RhsChoice::Dense,
        RhsArg::OrderN => RhsChoice::OrderN,
    };
    let compiled = match &a.functions {
        Some(list) => compile_subset_choosing(&mut ctx, &eom, &list.0, choice),
        None => compile_only_choosing(&mut ctx, &eom, &FnKind::default_set(), choice),
    }
    .map_err(|e| match (choice, e) {
        (_, e @ CodegenError::Subset(_)) => input(format!("--functions: {e}")),
        (RhsChoice::OrderN, CodegenError::Invalid(why)) => input(format!("--rhs order-n: {why}")),
        (_, e) => anyhow::anyhow!("cannot generate code for {}: {e}", model.name),
    })?;
    ui.detail("compiled to IR");
    let written = if a.python {
        let options = PythonOptions { force: a.force };
        write_python_crate(&dir, &compiled, &options)
    } else {
        let options = CrateOptions {
            force: a.force,
            no_std: a.no_std,
            ..CrateOptions::default()
        };
        write_crate(&dir, &compiled, &options)
    };
    let files = written.map_err(|e| match e {
        CodegenError::NotOurs(p) => input(format!(
            "-o {}: exists and was not written by pydy-gen; pass --force to replace its files",
            shown(&p)
        )),
        other => anyhow::anyhow!("cannot write the crate to {}: {other}", shown(&dir)),
    })?;
    if a.python {
        ui.info(&format!(
            "wrote the Python extension crate {} to {} ({} files); install the module with: \
             pip install {} (or maturin develop --release there)",
            model.name,
            shown(&dir),
            files.len(),
            shown(&dir)
        ));
    } else {
        ui.info(&format!(
            "wrote the crate {} to {} ({} files); build it with: cargo build --manifest-path {}",
            model.name,
            shown(&dir),
            files.len(),
            shown(&dir.join("Cargo.toml"))
        ));
    }
    Ok(())
}
