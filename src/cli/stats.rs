//! `pydy-gen stats`: operation counts per generated function after each IR pass.

use super::args::{Global, StatsArgs};
use super::source;
use super::ui::Ui;

/// Compile the model and print [`pydy::generate::CompiledModel::stats_report`].
pub(super) fn run(a: &StatsArgs, g: &Global, ui: &Ui) -> anyhow::Result<()> {
    use std::io::Write as _;
    let model = source::load(&a.source, g, ui)?;
    let (mut ctx, eom) = source::derive(&model, ui)?;
    let compiled = pydy::generate::compile(&mut ctx, &eom)
        .map_err(|e| anyhow::anyhow!("cannot generate code for {}: {e}", model.name))?;
    let mut report = compiled.stats_report();
    let ours = compiled
        .joint_full
        .stats
        .last()
        .map_or(0, |s| s.counts.total());
    report.push_str(&format!(
        "mass_matrix_full + forcing_full after every pass: {ours} ops (joint)\n"
    ));
    if let Some(line) = sympy_comparison(&model, ours) {
        report.push_str(&line);
    }
    let mut out = std::io::stdout().lock();
    out.write_all(report.as_bytes())?;
    out.flush()?;
    Ok(())
}

/// SymPy's operation count of M_full and F_full after one joint `cse`, per shipped model
/// (`tools/sympy_cse_ops.py`; the op-count test reads the same file).
const SYMPY_OPS: &str = include_str!("../../tests/data/sympy_cse_ops.json");

/// The comparison line for a model with the structure of a shipped one that has a SymPy
/// count (other parameter values give the same expressions).
fn sympy_comparison(model: &pydy::Model, ours: usize) -> Option<String> {
    let key = model.structure_key();
    let shipped = pydy::BUNDLED.iter().find(|b| b.structure == key)?;
    let table: serde_json::Value = serde_json::from_str(SYMPY_OPS).ok()?;
    let entry = table.get(shipped.name)?;
    let theirs = entry.get("ops")?.as_u64()?;
    let version = entry.get("sympy")?.as_str()?;
    // "ops" counts SymPy's cse output by our rule (tools/sympy_cse_ops.py); "count_ops" is
    // SymPy's own figure, which also counts q(t) as a call and a Rational as a division.
    let own = entry
        .get("count_ops")
        .and_then(|v| v.as_u64())
        .map_or(String::new(), |c| format!(" (SymPy's count_ops: {c})"));
    Some(format!(
        "SymPy {version}, joint cse of the same M_full and F_full ({}): {theirs} ops{own}; ours / SymPy = {:.2}\n",
        shipped.name,
        ours as f64 / theirs.max(1) as f64
    ))
}
