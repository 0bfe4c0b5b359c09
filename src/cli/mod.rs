//! The `pydy-gen` command line: argument parsing, dispatch, and the error edge.
//!
//! Every subcommand returns `anyhow::Result<()>`; [`main`] turns an error into one line on
//! stderr and an exit code (2 for usage and input errors, 1 for runtime failures, see
//! [`error`]). A panic hook turns a bug into the same one-line form with exit code 1.

mod args;
mod control;
mod eom;
mod error;
mod eval;
mod events;
mod expand;
mod generate;
mod linearize;
mod output;
mod report;
mod simulate;
mod source;
mod stats;
mod system;
mod ui;

use args::{Cli, Command};
use clap::Parser;
use std::process::ExitCode;

/// Stack for the worker thread: deep expression trees are printed recursively.
const STACK_BYTES: usize = 256 << 20;

/// Parse the command line, run it, and map the outcome to an exit code.
pub(crate) fn main() -> ExitCode {
    error::install_panic_hook();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            return match e.kind() {
                ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
                    let _ = e.print();
                    ExitCode::SUCCESS
                }
                _ => {
                    error::report(&error::clap_one_line(&e));
                    ExitCode::from(2)
                }
            };
        }
    };
    let worker = std::thread::Builder::new()
        .name("pydy-gen".into())
        .stack_size(STACK_BYTES)
        .spawn(move || run(cli));
    let outcome = match worker {
        Ok(handle) => match handle.join() {
            Ok(r) => r,
            // The panic hook has already reported and exited; this is a net behind the net.
            Err(_) => Err(anyhow::anyhow!(
                "internal error: the worker thread panicked"
            )),
        },
        Err(e) => Err(anyhow::Error::new(e).context("cannot start the worker thread")),
    };
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if error::is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            error::report(&format!("{e:#}"));
            ExitCode::from(error::exit_code(&e))
        }
    }
}

/// Set to make `pydy-gen` panic on purpose (tests of the panic hook only).
const TEST_PANIC_VAR: &str = "PYDY_GEN_TEST_PANIC";

fn run(cli: Cli) -> anyhow::Result<()> {
    if std::env::var_os(TEST_PANIC_VAR).is_some() {
        panic!("deliberate panic requested by {TEST_PANIC_VAR}");
    }
    let ui = ui::Ui::new(&cli.global);
    if let Some(cmd) = &cli.command {
        let g = &cli.generate;
        if g.links.is_some() || g.model.is_some() || g.output.is_some() || g.force {
            return Err(error::input(format!(
                "--links, MODEL.toml, -o and --force go after the subcommand: \
                 pydy-gen {} --links N ...",
                cmd.name()
            )));
        }
        if g.python || g.no_std {
            return Err(error::input(format!(
                "--python and --no-std choose the kind of crate that pydy-gen writes without a \
                 subcommand; they do not apply to pydy-gen {}",
                cmd.name()
            )));
        }
    }
    match &cli.command {
        Some(Command::Eom(a)) => eom::run(a, &cli.global, &ui),
        Some(Command::Eval(a)) => eval::run(a, &cli.global, &ui),
        Some(Command::Simulate(a)) => simulate::simulate(a, &cli.global, &ui),
        Some(Command::Lqr(a)) => control::lqr(a, &cli.global, &ui),
        Some(Command::Linearize(a)) => linearize::run(a, &cli.global, &ui),
        Some(Command::Report(a)) => report::report(a, &cli.global, &ui),
        Some(Command::Stats(a)) => stats::run(a, &cli.global, &ui),
        Some(Command::Expand(a)) => expand::run(a, &cli.global, &ui),
        None => generate::run(&cli.generate, &cli.global, &ui),
    }
}
