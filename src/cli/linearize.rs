//! `pydy-gen linearize`: the linearization in the independent states about the model's
//! operating point (made consistent with the constraints first), and parameter sweeps of
//! its eigenvalues with the stable ranges (README.md, `linearize`).

use super::args::{Global, LinearizeArgs, Sweep};
use super::output::{self, shown};
use super::source;
use super::system::runnable;
use super::ui::Ui;
use anyhow::Context as _;
use nalgebra::{Complex, DMatrix};
use pydy::analysis::{self, AnalysisError};
use pydy_codegen::model::Model;
use pydy_runtime::System;
use pydy_runtime::constraints::ReducedLinearModel;
use serde_json::{Value, json};

fn rows(m: &DMatrix<f64>) -> Value {
    Value::Array(
        (0..m.nrows())
            .map(|i| Value::Array((0..m.ncols()).map(|j| json!(m[(i, j)])).collect()))
            .collect(),
    )
}

fn pairs(ev: &[Complex<f64>]) -> Value {
    Value::Array(ev.iter().map(|z| json!([z.re, z.im])).collect())
}

/// The names of the independent states `[q_ind; u_ind]`.
pub fn state_names(sys: &dyn System, lin: &ReducedLinearModel) -> Vec<String> {
    let names: Vec<String> = sys
        .coordinate_names()
        .into_iter()
        .chain(sys.speed_names())
        .collect();
    lin.states.iter().map(|&i| names[i].clone()).collect()
}

/// The `linearize` document of one linearization.
pub fn linearization_json(
    model: &Model,
    sys: &dyn System,
    lin: &ReducedLinearModel,
) -> anyhow::Result<Value> {
    let nq = sys.nq();
    let x0 = &lin.full.x0;
    Ok(json!({
        "model": model.name,
        "states": state_names(sys, lin),
        "inputs": sys.input_names(),
        "operating_point": {
            "q": x0.rows(0, nq).iter().copied().collect::<Vec<_>>(),
            "u": x0.rows(nq, sys.nu()).iter().copied().collect::<Vec<_>>(),
            "r": lin.full.r0.iter().copied().collect::<Vec<_>>(),
        },
        "A": rows(&lin.a),
        "B": rows(&lin.b),
        "eigenvalues": pairs(&analysis::sorted_eigenvalues(&lin.a)?),
    }))
}

/// `pydy-gen linearize`.
pub fn run(a: &LinearizeArgs, g: &Global, ui: &Ui) -> anyhow::Result<()> {
    let model = source::load(&a.source, g, ui)?;
    if let Some(p) = &a.plot {
        output::check_output_path("--plot", p)?;
    }
    if let Some(s) = &a.sweep {
        if !model.parameter_names().contains(&s.name) {
            return Err(super::error::input(format!(
                "--sweep {}: not a parameter of {}; its parameters are: {}",
                s.name,
                model.name,
                model.parameter_names().join(", ")
            )));
        }
    }
    let sys = runnable(&model, ui)?;
    let doc = match &a.sweep {
        None => linearization_json(
            &model,
            sys.as_ref(),
            &analysis::linearize_at_op(&model, sys.as_ref())?,
        )?,
        Some(s) => sweep_json(&model, sys.as_ref(), s, a, ui)?,
    };
    output::print_stdout(&serde_json::to_string_pretty(&doc)?)
}

fn sweep_json(
    model: &Model,
    sys: &dyn System,
    s: &Sweep,
    a: &LinearizeArgs,
    ui: &Ui,
) -> anyhow::Result<Value> {
    let n = s.count;
    let values: Vec<f64> = (0..n)
        .map(|i| s.start + (s.stop - s.start) * i as f64 / (n - 1) as f64)
        .collect();
    let result = analysis::sweep(model, sys, &s.name, &values).map_err(|e| match e {
        AnalysisError::Parameter(e) => super::error::input(format!("--sweep {}: {e}", s.name)),
        e => anyhow::Error::new(e),
    })?;
    let analysis::Sweep {
        values,
        spectra,
        zeros,
        stable,
    } = result;
    ui.detail(&format!(
        "sweep of {} over {} values: {zeros} structurally zero eigenvalues left out, {} stable range(s)",
        s.name,
        n,
        stable.len()
    ));
    if let Some(p) = &a.plot {
        let title = format!("{}: eigenvalues against {}", model.name, s.name);
        let plot = pydy_runtime::viz::sweep_plot::SweepPlot {
            parameter: &s.name,
            values: &values,
            eigenvalues: &spectra,
            stable: &stable,
            title: &title,
        };
        pydy_runtime::viz::sweep_plot::write_sweep_plot(p, &plot)
            .with_context(|| format!("--plot {}", shown(p)))?;
        ui.info(&format!("wrote {}", shown(p)));
    }
    Ok(json!({
        "model": model.name,
        "parameter": s.name,
        "values": values,
        "eigenvalues": spectra.iter().map(|e| pairs(e)).collect::<Vec<_>>(),
        "structural_zeros": zeros,
        "stable": stable.iter().map(|&(a, b)| json!([a, b])).collect::<Vec<_>>(),
    }))
}
