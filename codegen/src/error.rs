//! Errors of lowering, emission and writing generated code.

use crate::expr::ExprError;
use crate::mechanics::MechanicsError;
use std::path::PathBuf;

/// What can go wrong between the equations of motion and a file on disk.
#[derive(Debug, thiserror::Error)]
pub enum CodegenError {
    /// An error of the symbolic core (overflow, division by zero, …).
    #[error(transparent)]
    Expr(#[from] ExprError),
    /// An error of the mechanics layer.
    #[error(transparent)]
    Mechanics(#[from] MechanicsError),
    /// An output contains a symbol that is not an input of the generated function.
    #[error(
        "output `{output}` depends on `{symbol}`, which is not a coordinate, speed, input, parameter or `t`"
    )]
    UnboundSymbol {
        /// The output being lowered.
        output: String,
        /// The offending symbol.
        symbol: String,
    },
    /// A name that must become a Rust identifier is not a valid one.
    #[error(
        "{what} `{value}` is not a valid Rust identifier (ASCII letters, digits and `_`, not starting with a digit, not a keyword)"
    )]
    InvalidIdentifier {
        /// What the name is (model name, parameter, …).
        what: &'static str,
        /// The offending value, escaped for display.
        value: String,
    },
    /// A number that must become a literal is NaN or infinite.
    #[error("{what} is not finite ({value})")]
    NonFinite {
        /// Where the number comes from.
        what: String,
        /// Its value.
        value: f64,
    },
    /// Inconsistent equations of motion (wrong shapes, duplicate names, …).
    #[error("invalid equations of motion: {0}")]
    Invalid(String),
    /// The generated tokens did not parse (a bug in the emitter).
    #[error("internal error: generated code does not parse: {0}")]
    Syntax(String),
    /// A model file could not be read or understood.
    #[error("{0}")]
    Model(String),
    /// A function subset (`--functions`, [`crate::Build::functions`]) names a function the
    /// contract does not have.
    #[error(
        "unknown function `{name}` in the function list; the contract's functions are: {valid}"
    )]
    UnknownFunction {
        /// The name as given.
        name: String,
        /// Every function of the contract, comma-separated.
        valid: String,
    },
    /// A function subset that cannot be generated as asked (a function the model does not
    /// have, an empty list, a runtime impl without the methods it needs).
    #[error("{0}")]
    Subset(String),
    /// An output directory exists and was not written by pydy-codegen.
    #[error("refusing to overwrite `{0}`: it exists and was not written by pydy-gen (use --force)")]
    NotOurs(PathBuf),
    /// An I/O error on a path.
    #[error("{path}: {source}")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
}

impl CodegenError {
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> CodegenError {
        CodegenError::Io {
            path: path.into(),
            source,
        }
    }
}
