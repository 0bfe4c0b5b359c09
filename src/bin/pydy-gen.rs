//! `pydy-gen`: derive, generate, evaluate and simulate multibody models from the command line.
//! See `pydy-gen --help` and the CLI section of README.md.
#![forbid(unsafe_code)]

#[path = "../cli/mod.rs"]
mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
