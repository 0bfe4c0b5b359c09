//! Trajectory helpers that every writer needs: validation, linear interpolation, CSV and JSON.
//!
//! These are methods on [`Trajectory`] and need no plotting library (no `viz` feature).

use super::error::{VizError, io_err, write_atomically};
use crate::Trajectory;
use std::io::Write;
use std::path::Path;

impl Trajectory {
    /// Number of state components, `names.len()`.
    pub fn nx(&self) -> usize {
        self.names.len()
    }

    /// Checks what drawing and writing rely on: at least one sample, one row of `nx` values per
    /// time, `nq ≤ nx`, finite values and non-decreasing times.
    pub fn validate(&self) -> Result<(), VizError> {
        let bad = |m: String| Err(VizError::Trajectory(m));
        if self.t.is_empty() {
            return bad("no samples".into());
        }
        if self.t.len() != self.x.len() {
            return bad(format!(
                "{} times but {} states",
                self.t.len(),
                self.x.len()
            ));
        }
        if self.nq > self.nx() {
            return bad(format!("nq = {} exceeds nx = {}", self.nq, self.nx()));
        }
        for (k, (t, row)) in self.t.iter().zip(&self.x).enumerate() {
            if row.len() != self.nx() {
                return bad(format!(
                    "state {k} has {} values, expected {}",
                    row.len(),
                    self.nx()
                ));
            }
            if !t.is_finite() {
                return bad(format!("time {k} is not finite"));
            }
            if let Some(i) = row.iter().position(|v| !v.is_finite()) {
                return bad(format!("{} is not finite at t = {t}", self.names[i]));
            }
        }
        if let Some(k) = self.t.windows(2).position(|w| w[1] < w[0]) {
            return bad(format!("times decrease at sample {}", k + 1));
        }
        Ok(())
    }

    /// The state at time `t`, interpolated linearly between samples and clamped to the first and
    /// last sample outside `[t[0], t[last]]`. Panics if the trajectory has no samples.
    pub fn state_at(&self, t: f64) -> Vec<f64> {
        let n = self.t.len();
        assert!(n > 0, "state_at on an empty trajectory");
        if t <= self.t[0] {
            return self.x[0].clone();
        }
        if t >= self.t[n - 1] {
            return self.x[n - 1].clone();
        }
        // First index with self.t[k] > t; 1 ≤ k ≤ n - 1 here.
        let k = self.t.partition_point(|&s| s <= t);
        let (t0, t1) = (self.t[k - 1], self.t[k]);
        let s = if t1 > t0 { (t - t0) / (t1 - t0) } else { 1.0 };
        self.x[k - 1]
            .iter()
            .zip(&self.x[k])
            .map(|(a, b)| a + s * (b - a))
            .collect()
    }

    /// Writes the trajectory as CSV: a header `t,<names...>`, then one row per sample. Numbers
    /// use Rust's shortest round-trip formatting, so reading them back gives the same `f64`s.
    pub fn to_csv(&self, mut w: impl Write) -> std::io::Result<()> {
        write!(w, "t")?;
        for name in &self.names {
            write!(w, ",{name}")?;
        }
        writeln!(w)?;
        for (t, row) in self.t.iter().zip(&self.x) {
            write!(w, "{t}")?;
            for v in row {
                write!(w, ",{v}")?;
            }
            writeln!(w)?;
        }
        Ok(())
    }

    /// The trajectory as JSON, `{"names": [...], "nq": nq, "t": [...], "x": [[...], ...]}` (the
    /// CLI's `simulate --json` adds `gain` and `stats` to this object). Non-finite values become
    /// `null`.
    pub fn to_json_value(&self) -> serde_json::Value {
        serde_json::json!({
            "names": self.names,
            "nq": self.nq,
            "t": self.t,
            "x": self.x,
        })
    }

    /// Writes [`to_json_value`](Self::to_json_value) to `w` (compact, one line).
    pub fn to_json(&self, mut w: impl Write) -> std::io::Result<()> {
        serde_json::to_writer(&mut w, &self.to_json_value())?;
        writeln!(w)
    }

    /// Writes [`to_csv`](Self::to_csv) to `path` atomically.
    pub fn write_csv_file(&self, path: impl AsRef<Path>) -> Result<(), VizError> {
        write_atomically(path.as_ref(), |w| self.to_csv(w).map_err(io_err))
    }

    /// Writes [`to_json`](Self::to_json) to `path` atomically.
    pub fn write_json_file(&self, path: impl AsRef<Path>) -> Result<(), VizError> {
        write_atomically(path.as_ref(), |w| self.to_json(w).map_err(io_err))
    }
}
