//! `pydy-gen eom`'s flags.

use super::Source;
use clap::{Args, ValueEnum};

/// How `eom` prints expressions.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Format {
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
pub(crate) enum Cse {
    /// When the plain form would have more than `eom::CSE_TREE_NODES` nodes (text and sympy).
    Auto,
    /// Always (text and sympy).
    Always,
    /// Never: every entry written out in full.
    Never,
}

#[derive(Args, Debug, Clone)]
pub(crate) struct EomArgs {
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
