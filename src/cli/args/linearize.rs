//! `pydy-gen linearize`'s flags.

use super::{Source, parse_plot_path};
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug, Clone)]
pub(crate) struct LinearizeArgs {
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
pub(super) type Sweep = pydy::SweepSpec;

fn parse_sweep(s: &str) -> Result<Sweep, String> {
    pydy::parse_sweep(s)
}
