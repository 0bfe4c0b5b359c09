//! Messages to the user on stderr, filtered by `--quiet` / `--verbose`.

use super::args::Global;
use std::io::Write;
use std::time::Instant;

/// Where informational output goes.
pub struct Ui {
    quiet: bool,
    verbose: bool,
    start: Instant,
}

impl Ui {
    pub fn new(g: &Global) -> Ui {
        Ui {
            quiet: g.quiet,
            verbose: g.verbose,
            start: Instant::now(),
        }
    }

    /// A status line (e.g. "wrote ./cart_pendulum_5"), unless `--quiet`.
    #[allow(dead_code)]
    pub fn info(&self, msg: &str) {
        if !self.quiet {
            let _ = writeln!(std::io::stderr().lock(), "pydy-gen: {msg}");
        }
    }

    /// A detail with the elapsed time, only with `--verbose`.
    pub fn detail(&self, msg: &str) {
        if self.verbose {
            let ms = self.start.elapsed().as_secs_f64() * 1e3;
            let _ = writeln!(std::io::stderr().lock(), "pydy-gen: [{ms:9.1} ms] {msg}");
        }
    }
}
