//! The JSON documents of a [`Plant`]'s results, as `pydy-gen` prints and writes them. One
//! shape per concept:
//!
//! * a matrix is a list of rows: `[[a00, a01, …], [a10, …], …]`;
//! * a list of complex numbers (eigenvalues, poles) is `{"re": [re…], "im": [im…]}`, sorted
//!   by real then imaginary part where the document says "sorted";
//! * a state or input vector is a list of numbers in the order of the names beside it;
//! * an event crossing is `{"name", "t", "state", "terminal"}`.
//!
//! The documents: [`run`] (`simulate --json`), [`run_summary`] (`simulate` without
//! outputs), [`design`] (`lqr`, the report's `lqr.json`), [`linearization`] (`linearize`),
//! [`sweep`] (`linearize --sweep`).

use super::{Design, Plant, Run};
use crate::analysis::{self, AnalysisError, Sweep};
use nalgebra::{Complex, DMatrix};
use pydy_runtime::constraints::ReducedLinearModel;
use pydy_runtime::sim::EventHit;
use serde_json::{Value, json};

/// A matrix as a list of rows.
pub fn matrix(m: &DMatrix<f64>) -> Value {
    Value::Array(
        (0..m.nrows())
            .map(|i| Value::Array((0..m.ncols()).map(|j| json!(m[(i, j)])).collect()))
            .collect(),
    )
}

/// Complex numbers as `{"re": [...], "im": [...]}`.
pub fn complex_list(v: &[Complex<f64>]) -> Value {
    json!({
        "re": v.iter().map(|z| z.re).collect::<Vec<_>>(),
        "im": v.iter().map(|z| z.im).collect::<Vec<_>>(),
    })
}

/// Event crossings: `[{"name", "t", "state", "terminal"}, …]`.
pub fn events(hits: &[EventHit]) -> Value {
    hits.iter()
        .map(|h| json!({"name": h.name, "t": h.t, "state": h.state, "terminal": h.terminal}))
        .collect()
}

/// The integrator's work: `{"rhs_evals", "steps", "rejected", "jacobian_evals",
/// "lu_decompositions", "method"}`, and `"projection"` for a constrained run.
pub fn stats(run: &Run) -> Value {
    let s = &run.stats;
    let mut v = json!({
        "rhs_evals": s.rhs_evals,
        "steps": s.steps,
        "rejected": s.rejected,
        "jacobian_evals": s.jacobian_evals,
        "lu_decompositions": s.lu_decompositions,
        "method": run.method,
    });
    if let Some(pr) = &s.projection {
        v["projection"] = json!({
            "count": pr.count,
            "max_residual_before": {"configuration": pr.max_before[0], "velocity": pr.max_before[1]},
            "max_residual_after": {"configuration": pr.max_after[0], "velocity": pr.max_after[1]},
            "failures": pr.failures,
        });
    }
    v
}

/// A run: `{"names", "t", "x" (rows per time), "stats"}`, with `"gain"` (closed loop: one
/// row, or rows per input), `"energy_relative_drift"`, `"outputs": {"names", "values"}` and
/// `"events"` when the run has them.
pub fn run(run: &Run) -> Value {
    let mut v = json!({
        "names": run.trajectory.names,
        "t": run.trajectory.t,
        "x": run.trajectory.x,
        "stats": stats(run),
    });
    if let Some(k) = &run.gain {
        v["gain"] = if k.len() == 1 { json!(k[0]) } else { json!(k) };
    }
    if let Some(e) = run.energy_drift {
        v["energy_relative_drift"] = json!(e);
    }
    if !run.outputs.names.is_empty() {
        v["outputs"] = json!({"names": run.outputs.names, "values": run.outputs.values});
    }
    if let Some(hits) = &run.events {
        v["events"] = events(hits);
    }
    v
}

/// A run in short: `{"model", "closed_loop", "t_end", "final_state", "stats",
/// "energy_relative_drift"}` and `"events"`.
pub fn run_summary(plant: &Plant, run: &Run, closed_loop: bool) -> Value {
    let traj = &run.trajectory;
    let last = traj.x.last().cloned().unwrap_or_default();
    let mut summary = json!({
        "model": plant.model().name,
        "closed_loop": closed_loop,
        "t_end": traj.t.last(),
        "final_state": last,
        "stats": stats(run),
        "energy_relative_drift": run.energy_drift,
    });
    if let Some(hits) = &run.events {
        summary["events"] = events(hits);
    }
    summary
}

/// An LQR design. `A`, `B`, `Q`'s states and the open- and closed-loop eigenvalues (sorted)
/// are over the design states (`design_state_names`); `K` and `x_eq` over the whole state
/// (`state_names`; zero gain at states not fed back). A design in the independent states
/// adds `design_state_names`, `K_design`, `independent_state_names`,
/// `closed_loop_poles_independent` and `coupling_to_states_left_out`.
pub fn design(plant: &Plant, design: &Design) -> Value {
    let (d, sys) = (&design.lqr, plant.system());
    let c = &d.controllability;
    let mut open = pydy_runtime::eig::eigenvalues(&d.linear.a).unwrap_or_default();
    pydy_runtime::eig::sort_eigenvalues(&mut open);
    let names = plant.state_names();
    let mut v = json!({
        "model": plant.model().name,
        "state_names": names,
        "input_names": sys.input_names(),
        "x_eq": d.x_eq,
        "A": matrix(&d.linear.a),
        "B": matrix(&d.linear.b),
        "open_loop_eigenvalues": complex_list(&open),
        "controllability": {
            "controllable": c.controllable,
            "rank": c.rank,
            "dimension": c.n,
            "staircase_margin": c.staircase_margin,
            "pbh_min_singular_value": c.pbh_min_singular_value,
            "pbh_min_singular_value_rel": c.pbh_min_singular_value_rel,
            "kalman_singular_values": c.ctrb_singular_values,
            "kalman_rank_naive": c.ctrb_rank_naive,
        },
        "K": d.gain_rows(),
        "X": matrix(&d.lqr.x),
        "closed_loop_poles": complex_list(&d.lqr.closed_loop_eigs),
        "riccati_relative_residual": d.lqr.residual,
    });
    if let Some(rd) = &design.reduced {
        let pick = |s: &[usize]| s.iter().map(|&i| names[i].clone()).collect::<Vec<_>>();
        v["design_state_names"] = json!(pick(&d.states));
        v["K_design"] = matrix(&d.lqr.k);
        v["independent_state_names"] = json!(pick(&rd.reduced.states));
        v["closed_loop_poles_independent"] = complex_list(&rd.closed_loop_eigs);
        v["coupling_to_states_left_out"] = json!(rd.coupling);
    }
    v
}

/// A linearization in the independent states: `{"model", "states", "inputs",
/// "operating_point": {"q", "u", "r"}, "A", "B", "eigenvalues"}` (sorted).
pub fn linearization(plant: &Plant, lin: &ReducedLinearModel) -> Result<Value, AnalysisError> {
    let sys = plant.system();
    let nq = sys.nq();
    let x0 = &lin.full.x0;
    Ok(json!({
        "model": plant.model().name,
        "states": plant.linear_state_names(lin),
        "inputs": sys.input_names(),
        "operating_point": {
            "q": x0.rows(0, nq).iter().copied().collect::<Vec<_>>(),
            "u": x0.rows(nq, sys.nu()).iter().copied().collect::<Vec<_>>(),
            "r": lin.full.r0.iter().copied().collect::<Vec<_>>(),
        },
        "A": matrix(&lin.a),
        "B": matrix(&lin.b),
        "eigenvalues": complex_list(&analysis::sorted_eigenvalues(&lin.a)?),
    }))
}

/// A sweep of `parameter`: `{"model", "parameter", "values", "eigenvalues" (one sorted
/// list per value), "structural_zeros", "stable": [[from, to], …]}`.
pub fn sweep(plant: &Plant, parameter: &str, s: &Sweep) -> Value {
    json!({
        "model": plant.model().name,
        "parameter": parameter,
        "values": s.values,
        "eigenvalues": s.spectra.iter().map(|e| complex_list(e)).collect::<Vec<_>>(),
        "structural_zeros": s.zeros,
        "stable": s.stable.iter().map(|&(a, b)| json!([a, b])).collect::<Vec<_>>(),
    })
}
