//! `[report]`: options of `pydy-gen report`. `sweep = "NAME=START:STOP:COUNT"` draws the
//! eigenvalues of the linearization against the parameter NAME at COUNT evenly spaced
//! values from START to STOP, with the stable ranges marked (the grammar of `linearize
//! --sweep`, which reads it through [`parse_sweep`]).

use super::error::{ModelError, ModelErrorKind};
use super::schema::Doc;
use super::source::Src;

/// Most values a sweep takes.
pub const MAX_SWEEP: usize = 1_000_000;

/// A parameter sweep: `COUNT` evenly spaced values of `name` from `start` to `stop`.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    /// The parameter.
    pub name: String,
    /// First value.
    pub start: f64,
    /// Last value (greater than `start`).
    pub stop: f64,
    /// Number of values, 2 to [`MAX_SWEEP`].
    pub count: usize,
}

/// Parses `NAME=START:STOP:COUNT`; the error is one sentence quoting `s`.
pub fn parse_sweep(s: &str) -> Result<SweepSpec, String> {
    let bad = || format!("`{s}` is not NAME=START:STOP:COUNT (e.g. v=0:10:1001)");
    let (name, range) = s.split_once('=').ok_or_else(bad)?;
    let parts: Vec<&str> = range.split(':').collect();
    let [a, b, c] = parts[..] else {
        return Err(bad());
    };
    let num = |x: &str| -> Result<f64, String> {
        x.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("`{x}` in `{s}` is not a finite number"))
    };
    let count: usize = c
        .trim()
        .parse()
        .map_err(|_| format!("COUNT `{c}` in `{s}` is not a whole number"))?;
    if !(2..=MAX_SWEEP).contains(&count) {
        return Err(format!("COUNT in `{s}` must be 2 to {MAX_SWEEP}"));
    }
    let (start, stop) = (num(a)?, num(b)?);
    if stop.partial_cmp(&start) != Some(std::cmp::Ordering::Greater) {
        return Err(format!("`{s}`: STOP must be greater than START"));
    }
    Ok(SweepSpec {
        name: name.trim().to_string(),
        start,
        stop,
        count,
    })
}

/// `[report] sweep`, checked: its grammar, and NAME one of `parameters`.
pub(crate) fn sweep(
    src: &Src<'_>,
    doc: &Doc,
    parameters: &[String],
) -> Result<Option<SweepSpec>, ModelError> {
    let Some(s) = doc.report.as_ref().and_then(|r| r.get_ref().sweep.as_ref()) else {
        return Ok(None);
    };
    let spec = parse_sweep(s.get_ref()).map_err(|e| {
        src.at(
            &s.span(),
            ModelErrorKind::Value,
            format!("report.sweep: {e}"),
        )
    })?;
    if !parameters.contains(&spec.name) {
        return Err(src.at(
            &s.span(),
            ModelErrorKind::Name,
            format!(
                "report.sweep: {} is not a parameter; the parameters are: {}",
                super::error::quote(&spec.name),
                parameters.join(", ")
            ),
        ));
    }
    Ok(Some(spec))
}
