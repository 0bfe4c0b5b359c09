//! The command line (clap derive). The surface is the CLI documented in README.md.
// The doc comments below are clap's help text (JSON and TOML examples), not rustdoc links.
#![allow(rustdoc::broken_intra_doc_links)]

use clap::{Args, Parser, Subcommand, ValueEnum};
use pydy_codegen::model::MAX_POINTS;
use pydy_codegen::systems::cart_pendulum::{DEFAULT_MAX_LINKS, MAX_LINKS};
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
pub struct Cli {
    #[command(flatten)]
    pub global: Global,
    #[command(flatten)]
    pub generate: GenerateArgs,
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// Flags accepted everywhere.
#[derive(Args, Debug, Clone)]
pub struct Global {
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
pub struct Source {
    /// The n-link cart pendulum with the seed's parameters (g = 9.81, masses 0.01/n,
    /// lengths 1/n). Example: `--links 5`.
    #[arg(long, value_name = "N", value_parser = parse_links, allow_negative_numbers = true)]
    pub links: Option<usize>,
    /// A model file (see models/cart_pendulum_5.toml). Example: `models/cart_pendulum_5.toml`.
    #[arg(value_name = "MODEL.toml", value_parser = parse_model_path)]
    pub model: Option<PathBuf>,
}

/// The top-level form: write a standalone crate.
#[derive(Args, Debug, Clone)]
pub struct GenerateArgs {
    /// The n-link cart pendulum with the seed's parameters (g = 9.81, masses 0.01/n,
    /// lengths 1/n). Example: `pydy-gen --links 5`.
    #[arg(
        long,
        value_name = "N",
        value_parser = parse_links,
        allow_negative_numbers = true,
        conflicts_with = "model"
    )]
    pub links: Option<usize>,
    /// A model file (see models/cart_pendulum_5.toml).
    /// Example: `pydy-gen models/cart_pendulum_5.toml`.
    #[arg(value_name = "MODEL.toml", value_parser = parse_model_path)]
    pub model: Option<PathBuf>,
    /// Directory to write the crate into (default: ./NAME, e.g. ./cart_pendulum_5).
    /// Example: `pydy-gen --links 5 -o gen/cp5`.
    #[arg(short = 'o', long = "output", value_name = "DIR")]
    pub output: Option<PathBuf>,
    /// Replace an existing directory even if pydy-gen did not write it.
    /// Example: `pydy-gen --links 5 -o gen/cp5 --force`.
    #[arg(long)]
    pub force: bool,
    /// A `#![no_std]` crate: math from `libm` (its only dependency), no allocation, with
    /// `step_rk4` for a fixed-step loop on a microcontroller.
    /// Example: `pydy-gen --links 2 --no-std -o cp2`.
    #[arg(long = "no-std")]
    pub no_std: bool,
    /// A Python extension crate instead (pyo3 + numpy, pyproject.toml for maturin): the
    /// module NAME with every contract function over numpy float64 arrays, `rhs_batch` over
    /// (k, NX) arrays without the GIL, and the model's names and sizes. Build it with
    /// `pip install DIR` or `maturin develop --release`.
    /// Example: `pydy-gen --links 2 --python -o cp2py`.
    #[arg(long, conflicts_with = "no_std")]
    pub python: bool,
    /// Generate only these contract functions (comma-separated names, e.g.
    /// `rhs,forcing_full_jacobian_x`) and those they call; the crate's docs say which.
    /// Default: every function. Example: `pydy-gen --links 100 --functions rhs -o cp100`.
    #[arg(
        long,
        value_name = "LIST",
        value_parser = parse_function_list,
        conflicts_with = "python"
    )]
    pub functions: Option<FunctionList>,
    /// How `rhs` computes `ẋ`: `order-n` (the articulated-body algorithm, for kinematic
    /// trees whose speeds are joint rates), `dense` (solve `M_full ẋ = F_full`), or `auto`
    /// (order-n for trees, the default). Example: `pydy-gen --links 50 --rhs dense`.
    #[arg(long, value_enum, default_value_t = RhsArg::Auto)]
    pub rhs: RhsArg,
}

/// The functions of `--functions LIST`, in contract order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FunctionList(pub Vec<pydy_codegen::FnKind>);

/// `--functions LIST`: contract function names ([`pydy_codegen::subset::parse_functions`]).
fn parse_function_list(s: &str) -> Result<FunctionList, String> {
    pydy_codegen::subset::parse_functions(s)
        .map(FunctionList)
        .map_err(|e| e.to_string())
}

/// `--rhs`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum RhsArg {
    /// Order-n for trees above the measured crossover, else dense.
    Auto,
    /// Always solve `M_full ẋ = F_full`.
    Dense,
    /// The articulated-body algorithm (an error if the model is not a tree).
    #[value(name = "order-n")]
    OrderN,
}

#[derive(Subcommand, Debug, Clone)]
pub enum Command {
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
    /// "eigenvalues": [[re, im], ...]}; with --sweep: {"parameter", "values",
    /// "eigenvalues": [[[re, im], ...] per value], "stable": [[from, to], ...]}.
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
    pub fn name(&self) -> &'static str {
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

/// How `eom` prints expressions.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Readable text: q1' for derivatives, ** for powers.
    Text,
    /// A Python script that SymPy runs (`sympify`-able expressions).
    Sympy,
    /// LaTeX math (bmatrix environments).
    Latex,
}

/// When `eom` prints the CSE'd form (`x0 = …` lines for the shared subexpressions, then the
/// matrices).
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cse {
    /// When the plain form would have more than `eom::CSE_TREE_NODES` nodes (text and sympy).
    Auto,
    /// Always (text and sympy).
    Always,
    /// Never: every entry written out in full.
    Never,
}

#[derive(Args, Debug, Clone)]
pub struct EomArgs {
    #[command(flatten)]
    pub source: Source,
    /// Output syntax. Example: `--format sympy`.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Name the shared subexpressions (`x0 = …` lines, then the matrices): `auto` does so
    /// when the written-out form would exceed 100 000 expression nodes (a large model such as
    /// the Whipple bicycle); LaTeX is never CSE'd. Example: `--cse always`.
    #[arg(long, value_enum, default_value_t = Cse::Auto)]
    pub cse: Cse,
}

#[derive(Args, Debug, Clone)]
pub struct EvalArgs {
    #[command(flatten)]
    pub source: Source,
}

#[derive(Args, Debug, Clone)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub source: Source,
    /// Close the loop with the LQR gain about the model's operating point (Q, R from the model,
    /// the seed's Q = ones, R = 1 by default). Example: `--lqr`.
    #[arg(long)]
    pub lqr: bool,
    /// End time in seconds (default: the model's, 10). Example: `--t-end 5`.
    #[arg(
        long,
        value_name = "S",
        value_parser = parse_positive_seconds,
        allow_negative_numbers = true
    )]
    pub t_end: Option<f64>,
    /// Number of output times including both ends (default: the model's, 1000).
    /// Example: `--points 501`.
    #[arg(long, value_name = "K", value_parser = parse_points, allow_negative_numbers = true)]
    pub points: Option<usize>,
    /// Write the trajectory as JSON ({"names", "t", "x", "gain", "stats"}).
    /// Example: `--json run.json`.
    #[arg(long, value_name = "F")]
    pub json: Option<PathBuf>,
    /// Write the trajectory as CSV (a header, then t and the state per row).
    /// Example: `--csv run.csv`.
    #[arg(long, value_name = "F")]
    pub csv: Option<PathBuf>,
    /// Plot coordinates and speeds against time; SVG or PNG by extension.
    /// Example: `--plot states.svg`.
    #[arg(long, value_name = "F.svg|F.png", value_parser = parse_plot_path)]
    pub plot: Option<PathBuf>,
    /// Animate the cart and links as a GIF (30 frames per simulated second).
    /// Example: `--animate pendulum.gif`.
    #[arg(long, value_name = "F.gif", value_parser = parse_gif_path)]
    pub animate: Option<PathBuf>,
    /// Write one self-contained HTML page with an interactive viewer and the plots.
    /// Example: `--html viewer.html`.
    #[arg(long, value_name = "F.html", value_parser = parse_html_path)]
    pub html: Option<PathBuf>,
    /// Stop the run when EXPR (of t, the coordinates, speeds, inputs and parameters) crosses
    /// zero; `A < B` stops when A falls below B, `A > B` when it rises above. Located on the
    /// integrator's dense output (a terminal event named stop_when, besides the model's
    /// [[events]]). Example: `--stop-when "q < 0"`.
    #[arg(long, value_name = "EXPR")]
    pub stop_when: Option<String>,
    /// Integrator (default: dopri5 open loop, radau5 closed loop). dop853 (order 8) needs far
    /// fewer steps at tight tolerances; rk4 uses the fixed step --step.
    /// Example: `--method dop853`.
    #[arg(long, value_enum, value_name = "METHOD")]
    pub method: Option<MethodArg>,
    /// RK4's fixed step in seconds (default 1e-3; only with --method rk4).
    /// Example: `--method rk4 --step 0.01`.
    #[arg(
        long,
        value_name = "S",
        value_parser = parse_positive_step,
        allow_negative_numbers = true
    )]
    pub step: Option<f64>,
    /// Drive input NAME by an expression of t, the coordinates, the speeds and the
    /// parameters (replaces its `[simulation.inputs]` entry; repeatable). Under `--lqr` the
    /// feedback is added to it. Example: `--input F='0.1*sin(2*t)'`.
    #[arg(long = "input", value_name = "NAME=EXPR", value_parser = parse_input)]
    pub inputs: Vec<(String, String)>,
}

/// `simulate --method`.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum MethodArg {
    /// Dormand–Prince 5(4).
    Dopri5,
    /// Dormand–Prince 8(5,3).
    Dop853,
    /// Classical Runge–Kutta, fixed step (--step).
    Rk4,
    /// Radau IIA order 5 (implicit, for stiff closed loops).
    Radau5,
}

fn parse_positive_step(s: &str) -> Result<f64, String> {
    let x: f64 = s
        .trim()
        .parse()
        .map_err(|_| "not a number; expected seconds, e.g. --step 0.001".to_string())?;
    if !(x.is_finite() && x > 0.0) {
        return Err("must be a positive, finite number of seconds, e.g. --step 0.001".into());
    }
    Ok(x)
}

#[derive(Args, Debug, Clone)]
pub struct LqrArgs {
    #[command(flatten)]
    pub source: Source,
    /// Also write the gain `K: [[f64; NX]; NR]`, the operating point and
    /// `fn control(x) -> [f64; NR]` as Rust (`core` only) to this file.
    /// Example: `pydy-gen lqr --links 2 --rust gain.rs`.
    #[arg(long, value_name = "F.rs")]
    pub rust: Option<PathBuf>,
}

#[derive(Args, Debug, Clone)]
pub struct LinearizeArgs {
    #[command(flatten)]
    pub source: Source,
    /// Linearize at COUNT values of parameter NAME from START to STOP.
    /// Example: `--sweep v=0:10:1001`.
    #[arg(long, value_name = "NAME=START:STOP:COUNT", value_parser = parse_sweep)]
    pub sweep: Option<Sweep>,
    /// With --sweep: draw the real and imaginary parts against the parameter (SVG or PNG).
    /// Example: `--plot eigenvalues.svg`.
    #[arg(long, value_name = "F.svg|F.png", value_parser = parse_plot_path, requires = "sweep")]
    pub plot: Option<PathBuf>,
}

/// `--sweep NAME=START:STOP:COUNT` (the grammar of `[report] sweep`).
pub type Sweep = pydy_codegen::model::SweepSpec;

fn parse_input(s: &str) -> Result<(String, String), String> {
    let bad = || format!("`{s}` is not NAME=EXPR (e.g. F='0.1*sin(2*t)')");
    let (name, expr) = s.split_once('=').ok_or_else(bad)?;
    let (name, expr) = (name.trim(), expr.trim());
    if name.is_empty() || expr.is_empty() {
        return Err(bad());
    }
    Ok((name.to_string(), expr.to_string()))
}

fn parse_sweep(s: &str) -> Result<Sweep, String> {
    pydy_codegen::model::parse_sweep(s)
}

#[derive(Args, Debug, Clone)]
pub struct ReportArgs {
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
pub struct StatsArgs {
    #[command(flatten)]
    pub source: Source,
}

#[derive(Args, Debug, Clone)]
pub struct ExpandArgs {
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
pub fn parse_links(s: &str) -> Result<usize, String> {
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

fn parse_points(s: &str) -> Result<usize, String> {
    let n = parse_count(s, "a whole number of output times ≥ 2", "--points 1000")?;
    if n < 2 {
        return Err("must be at least 2 (both ends of the time span), e.g. --points 1000".into());
    }
    if n > MAX_POINTS as u64 {
        return Err(format!("is above the limit of {MAX_POINTS} output times"));
    }
    Ok(n as usize)
}

fn parse_positive_seconds(s: &str) -> Result<f64, String> {
    let x: f64 = s
        .trim()
        .parse()
        .map_err(|_| "not a number; expected seconds, e.g. --t-end 10".to_string())?;
    if !(x.is_finite() && x > 0.0) {
        return Err("must be a positive, finite number of seconds, e.g. --t-end 10".into());
    }
    Ok(x)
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

fn parse_gif_path(s: &str) -> Result<PathBuf, String> {
    with_extension(s, &["gif"], "--animate pendulum.gif")
}

fn parse_html_path(s: &str) -> Result<PathBuf, String> {
    with_extension(s, &["html", "htm"], "--html viewer.html")
}
