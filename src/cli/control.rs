//! `pydy-gen lqr` and the LQR design shared with `simulate --lqr` and `report`.

use super::args::{Global, LqrArgs};
use super::system::runnable;
use super::ui::Ui;
use super::{error::input, source};
use anyhow::Context as _;
use nalgebra::DMatrix;
use pydy_codegen::model::{Model, QWeight, RWeight};
use pydy_runtime::System;
use pydy_runtime::reduced_lqr::{ReducedDesign, design_lqr_reduced};
use pydy_runtime::scenario::{LqrDesign, StateWeight, design_lqr};
use serde_json::{Value, json};

/// The model's LQR weights as matrices for `sys`.
pub fn weights(model: &Model, sys: &dyn System) -> anyhow::Result<(StateWeight, DMatrix<f64>)> {
    let q = match &model.controller.q {
        QWeight::Ones => StateWeight::Ones,
        QWeight::Identity => StateWeight::Identity,
        QWeight::Matrix(rows) => StateWeight::Matrix(rows.clone()),
    };
    let nr = sys.nr();
    let r = match &model.controller.r {
        RWeight::Scalar(s) => DMatrix::from_diagonal_element(nr, nr, *s),
        RWeight::Matrix(rows) => {
            if rows.len() != nr || rows.iter().any(|row| row.len() != nr) {
                return Err(input(format!(
                    "{}: controller r must be {nr} × {nr}",
                    model.name
                )));
            }
            DMatrix::from_fn(nr, nr, |i, j| rows[i][j])
        }
    };
    Ok((q, r))
}

/// Linearize about the model's operating point and design the LQR gain.
pub fn design(model: &Model, sys: &dyn System, ui: &Ui) -> anyhow::Result<LqrDesign> {
    Ok(design_reduced(model, sys, ui)?.0)
}

/// Does `model` design in a part of its state (constraints, or `[controller] states`)?
fn reduced(model: &Model, sys: &dyn System) -> bool {
    sys.n_dependent_q() + sys.n_dependent_u() > 0 || model.controller.states.is_some()
}

/// The design, and for a design in the independent states ([`reduced`]) what the reduced
/// model says about it (`pydy_runtime::reduced_lqr`).
pub fn design_reduced(
    model: &Model,
    sys: &dyn System,
    ui: &Ui,
) -> anyhow::Result<(LqrDesign, Option<ReducedDesign>)> {
    if sys.nr() == 0 {
        return Err(input(format!(
            "{} has no inputs, so there is no controller to design (add an [inputs] section)",
            model.name
        )));
    }
    let p = model.parameters();
    let (q, r) = weights(model, sys)?;
    if reduced(model, sys) {
        let (x_eq, r_eq) = pydy::analysis::operating_point(model, sys)?;
        let states = model.design_states();
        let rd = design_lqr_reduced(sys, &p, &x_eq, &r_eq, Some(&states), &q, &r)
            .with_context(|| format!("LQR design for {} failed", model.name))?;
        ui.detail(&format!(
            "LQR in {} of the independent states: relative Riccati residual {:.2e}, \
             controllable: {}, coupling to the states left out {:.1e}",
            states.len(),
            rd.design.lqr.residual,
            rd.design.controllability.controllable,
            rd.coupling
        ));
        return Ok((rd.design.clone(), Some(rd)));
    }
    let op = model.operating_point();
    let x_eq: Vec<f64> = op.q.iter().chain(&op.u).copied().collect();
    let r_eq = op.r;
    let d = design_lqr(sys, &p, &x_eq, &r_eq, &q, &r)
        .with_context(|| format!("LQR design for {} failed", model.name))?;
    ui.detail(&format!(
        "LQR: relative Riccati residual {:.2e}, controllable: {}",
        d.lqr.residual, d.controllability.controllable
    ));
    Ok((d, None))
}

fn rows(m: &DMatrix<f64>) -> Value {
    Value::Array(
        (0..m.nrows())
            .map(|i| Value::Array((0..m.ncols()).map(|j| json!(m[(i, j)])).collect()))
            .collect(),
    )
}

fn complex_list(v: &[nalgebra::Complex<f64>]) -> Value {
    json!({
        "re": v.iter().map(|z| z.re).collect::<Vec<_>>(),
        "im": v.iter().map(|z| z.im).collect::<Vec<_>>(),
    })
}

/// The design as the JSON `pydy-gen lqr` prints. `A`, `B`, `Q`'s states and the open- and
/// closed-loop eigenvalues are over the design states (`design_state_names`); `K` and
/// `x_eq` over the whole state (`state_names`; zero gain at states not fed back).
pub fn design_json(
    model: &Model,
    sys: &dyn System,
    d: &LqrDesign,
    rd: Option<&ReducedDesign>,
) -> Value {
    let c = &d.controllability;
    let mut open = pydy_runtime::eig::eigenvalues(&d.linear.a).unwrap_or_default();
    pydy_runtime::eig::sort_eigenvalues(&mut open);
    let names: Vec<String> = sys
        .coordinate_names()
        .into_iter()
        .chain(sys.speed_names())
        .collect();
    let k = d.gain_rows();
    let mut v = json!({
        "model": model.name,
        "state_names": names,
        "input_names": sys.input_names(),
        "x_eq": d.x_eq,
        "A": rows(&d.linear.a),
        "B": rows(&d.linear.b),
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
        "K": k,
        "X": rows(&d.lqr.x),
        "closed_loop_poles": complex_list(&d.lqr.closed_loop_eigs),
        "riccati_relative_residual": d.lqr.residual,
    });
    if let Some(rd) = rd {
        v["design_state_names"] = json!(
            d.states
                .iter()
                .map(|&i| names[i].clone())
                .collect::<Vec<_>>()
        );
        v["K_design"] = rows(&d.lqr.k);
        v["independent_state_names"] = json!(
            rd.reduced
                .states
                .iter()
                .map(|&i| names[i].clone())
                .collect::<Vec<_>>()
        );
        v["closed_loop_poles_independent"] = complex_list(&rd.closed_loop_eigs);
        v["coupling_to_states_left_out"] = json!(rd.coupling);
    }
    v
}

/// `lqr --rust F.rs`: the law `r = r_eq + K (x_eq − x)` as `const` data and code.
fn write_gain_rust(name: &str, d: &LqrDesign, path: &std::path::Path) -> anyhow::Result<()> {
    let k = d.gain_rows();
    let r0: Vec<f64> = d.linear.r0.iter().copied().collect();
    let code = pydy_codegen::emit::gain_module(name, &k, &d.x_eq, &r0)
        .with_context(|| format!("cannot write the gain of {name} as Rust"))?;
    super::output::write_file(path, code.as_bytes())
}

/// `pydy-gen lqr`: the design as JSON on stdout.
pub fn lqr(a: &LqrArgs, g: &Global, ui: &Ui) -> anyhow::Result<()> {
    if let Some(path) = &a.rust {
        super::output::check_output_path("--rust", path)?;
    }
    let model = source::load(&a.source, g, ui)?;
    let sys = runnable(&model, ui)?;
    let (d, rd) = design_reduced(&model, sys.as_ref(), ui)?;
    if let Some(path) = &a.rust {
        write_gain_rust(&model.name, &d, path)?;
        ui.info(&format!(
            "wrote the gain as Rust to {}",
            super::output::shown(path)
        ));
    }
    let text = serde_json::to_string_pretty(&design_json(&model, sys.as_ref(), &d, rd.as_ref()))?;
    super::output::print_stdout(&text)
}
