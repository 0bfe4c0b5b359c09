//! The top-level form's flags: writing a crate.

use super::{parse_links, parse_model_path};
use clap::Args;
use std::path::PathBuf;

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
    /// (order-n for trees large enough for it to be faster, which `pydy-gen stats` shows; the
    /// default). Example: `pydy-gen --links 50 --rhs dense`.
    #[arg(long, value_enum, default_value_t = RhsArg::Auto)]
    pub rhs: RhsArg,
}

/// The functions of `--functions LIST`, in contract order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FunctionList(pub Vec<pydy::generate::FnKind>);

/// `--functions LIST`: contract function names ([`pydy::generate::parse_functions`]).
fn parse_function_list(s: &str) -> Result<FunctionList, String> {
    pydy::generate::parse_functions(s)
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
