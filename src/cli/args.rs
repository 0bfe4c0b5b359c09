//! The command line (clap derive). The surface is the CLI documented in README.md.
// The doc comments below are clap's help text (JSON and TOML examples), not rustdoc links.
#![allow(rustdoc::broken_intra_doc_links)]

mod eom;
mod generate;
mod linearize;
mod simulate;

pub(super) use eom::{Cse, EomArgs, Format};
pub(super) use generate::{GenerateArgs, RhsArg};
pub(super) use linearize::LinearizeArgs;
pub(super) use simulate::{MethodArg, SimulateArgs};

use clap::{Args, Parser, Subcommand};
use pydy::{DEFAULT_MAX_LINKS, MAX_LINKS};
use std::path::PathBuf;

const TOP_EXAMPLES: &str = "\
Examples:
  pydy-gen --links 5                     write the crate ./cart_pendulum_5
  pydy-gen models/cart_pendulum_5.toml -o gen/cp5
  pydy-gen --links 2 --python -o cp2py   a Python module (pip install cp2py)
  pydy-gen eom --links 2 --format latex
  echo '{\"cases\": [{\"q\": [0, 1], \"u\": [0, 0], \"r\": [0]}]}' | pydy-gen eval --links 1
  pydy-gen simulate --links 5 --lqr --plot states.svg
  pydy-gen lqr --links 3

Exit status: 0 on success, 2 for usage and input errors (flags, model files, JSON),
1 for runtime failures (derivation, I/O while writing, numerical faults).";

/// pydy-gen: derive, generate, evaluate and simulate multibody models (Kane's method).
///
/// Without a subcommand, pydy-gen writes a standalone Rust crate with the generated
/// equations of motion (mass matrix, forcing, Jacobians, rhs) for the n-link cart pendulum
/// (`--links N`) or for a model file (`MODEL.toml`).
#[derive(Parser, Debug)]
#[command(
    name = "pydy-gen",
    version,
    after_long_help = TOP_EXAMPLES,
    after_help = "Examples: pydy-gen --links 5 | pydy-gen eom --links 2 | pydy-gen MODEL.toml -o DIR \
                  (see --help for more)"
)]
pub(super) struct Cli {
    #[command(flatten)]
    pub global: Global,
    #[command(flatten)]
    pub generate: GenerateArgs,
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// Flags accepted everywhere.
#[derive(Args, Debug, Clone)]
pub(super) struct Global {
    /// Raise the limit on the number of links (default 100, at most 1000). Example:
    /// `pydy-gen eom --links 150 --max-links 150`.
    ///
    /// Derivation time and memory grow quickly with n, so larger models are refused unless
    /// you ask for them.
    #[arg(long, value_name = "N", global = true, value_parser = parse_max_links)]
    pub max_links: Option<usize>,
    /// Print nothing but results and errors. Example: `pydy-gen -q --links 5`.
    #[arg(short, long, global = true, conflicts_with = "verbose")]
    pub quiet: bool,
    /// Also print what is being done and how long it took, on stderr.
    /// Example: `pydy-gen eval --links 5 -v < cases.json`.
    #[arg(short, long, global = true)]
    pub verbose: bool,
    /// Override a parameter's default (repeatable). Example: `--param v=5 --param g=9.8`.
    #[arg(long = "param", value_name = "NAME=VALUE", global = true, value_parser = parse_param)]
    pub params: Vec<(String, f64)>,
}

/// `NAME=VALUE` with a finite number.
fn parse_param(s: &str) -> Result<(String, f64), String> {
    let (name, value) = s
        .split_once('=')
        .ok_or_else(|| format!("`{s}` is not NAME=VALUE"))?;
    let v: f64 = value
        .trim()
        .parse()
        .map_err(|_| format!("`{value}` in `{s}` is not a number"))?;
    if !v.is_finite() {
        return Err(format!("`{s}`: the value must be finite"));
    }
    Ok((name.trim().to_string(), v))
}

/// Which model to work on: the seed pendulum with N links, or a model file.
#[derive(Args, Debug, Clone)]
#[group(required = true, multiple = false)]
pub(super) struct Source {
    /// The n-link cart pendulum with the seed's parameters (g = 9.81, masses 0.01/n,
    /// lengths 1/n). Example: `--links 5`.
    #[arg(long, value_name = "N", value_parser = parse_links, allow_negative_numbers = true)]
    pub links: Option<usize>,
    /// A model file (see models/cart_pendulum_5.toml). Example: `models/cart_pendulum_5.toml`.
    #[arg(value_name = "MODEL.toml", value_parser = parse_model_path)]
    pub model: Option<PathBuf>,
}

#[derive(Subcommand, Debug, Clone)]
pub(super) enum Command {
    /// Print the equations of motion: Fr, Fr*, the mass matrix M and the forcing f.
    ///
    /// Examples:
    ///   pydy-gen eom --links 1
    ///   pydy-gen eom --links 2 --format sympy > eom.py
    ///   pydy-gen eom models/cart_pendulum_5.toml --format latex
    #[command(verbatim_doc_comment)]
    Eom(EomArgs),
    /// Evaluate M, f, the full forms, xdot and the Jacobians at JSON cases read from stdin.
    ///
    /// Input:  {"cases": [{"params": {"g": 9.81, "m0": 1.0}, "q": [...], "u": [...],
    ///                     "r": [...], "t": 0.0}]}
    /// `params` may leave names out (they take the model's defaults); `r` to the model's `[inputs]` defaults
    /// and `t` to 0. Output (stdout): {"cases": [{"mass_matrix", "forcing",
    /// "mass_matrix_full", "forcing_full", "xdot", "forcing_full_jacobian_x",
    /// "forcing_full_jacobian_r"}]}, matrices as lists of rows.
    ///
    /// Example:
    ///   echo '{"cases": [{"q": [0, 1.5], "u": [0, 0], "r": [0]}]}' | pydy-gen eval --links 1
    #[command(verbatim_doc_comment)]
    Eval(EvalArgs),
    /// Simulate the model: open loop, or closed loop with the LQR controller (--lqr).
    ///
    /// Examples:
    ///   pydy-gen simulate --links 5 --lqr --plot states.svg --animate balance.gif
    ///   pydy-gen simulate models/cart_pendulum_2.toml --t-end 5 --points 501 --csv x.csv
    #[command(verbatim_doc_comment)]
    Simulate(SimulateArgs),
    /// Linearize about the model's operating point and design the LQR gain; prints JSON with
    /// A, B, the controllability check, K, the Riccati solution X and the closed-loop poles.
    ///
    /// Example:
    ///   pydy-gen lqr --links 3
    #[command(verbatim_doc_comment)]
    Lqr(LqrArgs),
    /// Linearize about the model's operating point in the independent states: A, B, the
    /// eigenvalues and the state names as JSON; with --sweep, the eigenvalues against one
    /// parameter and the ranges where every non-zero eigenvalue has a negative real part
    /// (their ends refined by bisection).
    ///
    /// Output: {"model", "states", "inputs", "operating_point": {"q", "u", "r"}, "A", "B",
    /// "eigenvalues": {"re": [...], "im": [...]}}; with --sweep: {"parameter", "values",
    /// "eigenvalues": [{"re", "im"} per value], "stable": [[from, to], ...]}.
    ///
    /// Examples:
    ///   pydy-gen linearize models/rolling_disc.toml
    ///   pydy-gen linearize models/whipple_bicycle.toml --param v=5
    ///   pydy-gen linearize models/whipple_bicycle.toml --sweep v=0:10:1001 --plot eig.svg
    #[command(verbatim_doc_comment)]
    Linearize(LinearizeArgs),
    /// Write the seed notebook as one HTML page: equations, plots, animations, LQR.
    ///
    /// Example:
    ///   pydy-gen report --links 5 -o report
    #[command(verbatim_doc_comment)]
    Report(ReportArgs),
    /// Print operation counts (adds, muls, calls) per generated function, before and after
    /// each IR pass, and the number of temporaries.
    ///
    /// Example:
    ///   pydy-gen stats --links 5
    #[command(verbatim_doc_comment)]
    Stats(StatsArgs),
    /// Print the general model file (MODEL_FORMAT) that a model stands for: a first-version
    /// `[system] kind = "cart_pendulum"` file written out as frames, points and particles.
    ///
    /// Examples:
    ///   pydy-gen expand models/cart_pendulum_2.toml
    ///   pydy-gen expand --links 3 > cart_pendulum_3_general.toml
    #[command(verbatim_doc_comment)]
    Expand(ExpandArgs),
}

impl Command {
    /// The subcommand's name on the command line.
    pub(super) fn name(&self) -> &'static str {
        match self {
            Command::Eom(_) => "eom",
            Command::Eval(_) => "eval",
            Command::Simulate(_) => "simulate",
            Command::Lqr(_) => "lqr",
            Command::Report(_) => "report",
            Command::Stats(_) => "stats",
            Command::Expand(_) => "expand",
            Command::Linearize(_) => "linearize",
        }
    }
}

#[derive(Args, Debug, Clone)]
pub(super) struct EvalArgs {
    #[command(flatten)]
    pub source: Source,
}

#[derive(Args, Debug, Clone)]
pub(super) struct LqrArgs {
    #[command(flatten)]
    pub source: Source,
    /// Also write the gain `K: [[f64; NX]; NR]`, the operating point and
    /// `fn control(x) -> [f64; NR]` as Rust (`core` only) to this file.
    /// Example: `pydy-gen lqr --links 2 --rust gain.rs`.
    #[arg(long, value_name = "F.rs")]
    pub rust: Option<PathBuf>,
}

#[derive(Args, Debug, Clone)]
pub(super) struct ReportArgs {
    #[command(flatten)]
    pub source: Source,
    /// Directory for the report (index.html and its pictures). Example: `-o report`.
    #[arg(short = 'o', long = "output", value_name = "DIR", required = true)]
    pub output: PathBuf,
    /// Replace an existing directory even if pydy-gen did not write it.
    #[arg(long)]
    pub force: bool,
}

#[derive(Args, Debug, Clone)]
pub(super) struct StatsArgs {
    #[command(flatten)]
    pub source: Source,
}

#[derive(Args, Debug, Clone)]
pub(super) struct ExpandArgs {
    #[command(flatten)]
    pub source: Source,
}

// ----- value parsers: one-line messages that say what is expected --------------------------

fn parse_count(s: &str, what: &str, example: &str) -> Result<u64, String> {
    let t = s.trim();
    if t.is_empty() {
        return Err(format!("expected {what}, e.g. {example}"));
    }
    if t.starts_with('-') && t[1..].bytes().all(|b| b.is_ascii_digit()) && t.len() > 1 {
        return Err(format!("must be positive; expected {what}, e.g. {example}"));
    }
    if !t.bytes().all(|b| b.is_ascii_digit() || b == b'_') {
        return Err(format!(
            "not a whole number; expected {what}, e.g. {example}"
        ));
    }
    t.replace('_', "")
        .parse::<u64>()
        .map_err(|_| format!("too large; expected {what}, e.g. {example}"))
}

/// `--links N`: a whole number ≥ 1 (the upper limit is checked against `--max-links` later,
/// so that the message can say how to raise it).
pub(super) fn parse_links(s: &str) -> Result<usize, String> {
    let n = parse_count(s, "a whole number of links ≥ 1", "--links 5")?;
    if n == 0 {
        return Err("must be at least 1 (the number of pendulum links), e.g. --links 5".into());
    }
    Ok(usize::try_from(n).unwrap_or(usize::MAX))
}

fn parse_max_links(s: &str) -> Result<usize, String> {
    let n = parse_count(s, "a whole number of links", "--max-links 200")?;
    if n == 0 {
        return Err(format!(
            "must be at least 1 (the default is {DEFAULT_MAX_LINKS})"
        ));
    }
    if n > MAX_LINKS as u64 {
        return Err(format!(
            "is beyond the hard limit of {MAX_LINKS} links (pydy_codegen::systems::MAX_LINKS)"
        ));
    }
    Ok(n as usize)
}

fn with_extension(s: &str, exts: &[&str], example: &str) -> Result<PathBuf, String> {
    let p = PathBuf::from(s);
    let ext = p
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase());
    match ext {
        Some(e) if exts.contains(&e.as_str()) => Ok(p),
        _ => Err(format!(
            "the file name must end in {}, e.g. {example}",
            exts.iter()
                .map(|e| format!(".{e}"))
                .collect::<Vec<_>>()
                .join(" or ")
        )),
    }
}

/// A model file name: it must end in `.toml`, so that a mistyped subcommand is not taken for
/// a file.
fn parse_model_path(s: &str) -> Result<PathBuf, String> {
    let p = PathBuf::from(s);
    if p.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"))
    {
        return Ok(p);
    }
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
    {
        return Err(format!(
            "not a subcommand ({}) nor a model file (model files end in .toml)",
            SUBCOMMANDS.join(", ")
        ));
    }
    Err("a model file name must end in .toml, e.g. models/cart_pendulum_5.toml".into())
}

const SUBCOMMANDS: [&str; 6] = ["eom", "eval", "simulate", "lqr", "report", "stats"];

fn parse_plot_path(s: &str) -> Result<PathBuf, String> {
    with_extension(s, &["svg", "png"], "--plot states.svg")
}
