//! `pydy-gen simulate`'s flags.

use super::{Source, parse_count, parse_plot_path, with_extension};
use clap::{Args, ValueEnum};
use pydy::MAX_POINTS;
use std::path::PathBuf;

#[derive(Args, Debug, Clone)]
pub(crate) struct SimulateArgs {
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
pub(crate) enum MethodArg {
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

fn parse_input(s: &str) -> Result<(String, String), String> {
    let bad = || format!("`{s}` is not NAME=EXPR (e.g. F='0.1*sin(2*t)')");
    let (name, expr) = s.split_once('=').ok_or_else(bad)?;
    let (name, expr) = (name.trim(), expr.trim());
    if name.is_empty() || expr.is_empty() {
        return Err(bad());
    }
    Ok((name.to_string(), expr.to_string()))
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

fn parse_gif_path(s: &str) -> Result<PathBuf, String> {
    with_extension(s, &["gif"], "--animate pendulum.gif")
}

fn parse_html_path(s: &str) -> Result<PathBuf, String> {
    with_extension(s, &["html", "htm"], "--html viewer.html")
}
