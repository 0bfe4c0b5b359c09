//! Failure classes and their exit codes, and one-line rendering of every error.
//!
//! * exit 2: usage and input errors: flags, model files, JSON on stdin ([`InputError`],
//!   [`pydy::ModelError`], input faults of a [`pydy::PlantError`], clap's errors);
//! * exit 1: runtime failures: derivation, I/O while writing, numerical faults, features not
//!   yet available, internal errors (the panic hook).

use pydy::{ModelError, PlantError, one_line};
use std::fmt;
use std::io::{self, Write};

/// An error in what the user gave us (flags, files, stdin): exit code 2.
#[derive(Debug)]
pub(super) struct InputError(pub String);

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for InputError {}

/// An [`InputError`] as an `anyhow::Error`.
pub(super) fn input(msg: impl Into<String>) -> anyhow::Error {
    anyhow::Error::new(InputError(msg.into()))
}

/// The exit code for an error: 2 for input errors, 1 for everything else.
pub(super) fn exit_code(e: &anyhow::Error) -> u8 {
    let input = |c: &(dyn std::error::Error + 'static)| {
        c.is::<InputError>()
            || c.is::<ModelError>()
            || c.downcast_ref::<PlantError>()
                .is_some_and(PlantError::is_input)
    };
    if e.chain().any(input) { 2 } else { 1 }
}

/// Is this error a closed stdout (e.g. `pydy-gen eom … | head`)? Not a failure.
pub(super) fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<io::Error>()
            .is_some_and(|io| io.kind() == io::ErrorKind::BrokenPipe)
    })
}

/// Print `pydy-gen: error: MESSAGE` as exactly one line on stderr.
pub(super) fn report(msg: &str) {
    let _ = writeln!(io::stderr().lock(), "pydy-gen: error: {}", one_line(msg));
}

/// Render a clap error (other than help/version) as one line: clap's message with its
/// tips, without the usage block, followed by where to get help.
pub(super) fn clap_one_line(e: &clap::Error) -> String {
    let text = e.render().to_string();
    let mut parts = Vec::new();
    for line in text.lines() {
        let l = line.trim();
        if l.starts_with("Usage:") || l.starts_with("For more information") {
            break;
        }
        if !l.is_empty() {
            parts.push(l.strip_prefix("error: ").unwrap_or(l).to_string());
        }
    }
    let help = text
        .lines()
        .find_map(|l| {
            l.trim()
                .strip_prefix("For more information, try '")
                .and_then(|s| s.strip_suffix("'."))
                .map(str::to_string)
        })
        .unwrap_or_else(|| "--help".into());
    let mut msg = String::new();
    for p in parts {
        if !msg.is_empty() {
            msg.push_str(if p.starts_with("tip:") { "; " } else { " " });
        }
        msg.push_str(&p);
    }
    if msg.ends_with(':') {
        msg.pop();
    }
    format!("{msg} (try '{help}')")
}

/// Install the panic hook: a panic is a bug, reported as one line and exit code 1, never a
/// backtrace.
pub(super) fn install_panic_hook() {
    std::panic::set_hook(Box::new(|info| {
        let payload = info.payload();
        let what = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        let at = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        let _ = writeln!(
            io::stderr().lock(),
            "pydy-gen: internal error: {}{at}; this is a bug in pydy-gen, please report it",
            one_line(&what)
        );
        std::process::exit(1);
    }));
}
