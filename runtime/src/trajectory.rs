//! A sampled trajectory: what simulations return and what plots, animations and writers read.

/// States sampled at output times.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trajectory {
    /// State component names, `x = [q; u]` (length `nx`).
    pub names: Vec<String>,
    /// Number of coordinates: `x[..nq]` are `q`, `x[nq..]` are `u`.
    pub nq: usize,
    /// Output times, increasing.
    pub t: Vec<f64>,
    /// `x[k]` is the state at `t[k]`.
    pub x: Vec<Vec<f64>>,
}
