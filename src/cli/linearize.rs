//! `pydy-gen linearize`: the linearization in the independent states about the model's
//! operating point (made consistent with the constraints first), and parameter sweeps of
//! its eigenvalues with the stable ranges (DESIGN.md, second round).

use super::args::{Global, LinearizeArgs, Sweep};
use super::output::{self, shown};
use super::source;
use super::system::runnable;
use super::ui::Ui;
use anyhow::Context as _;
use nalgebra::{Complex, DMatrix};
use pydy_codegen::model::Model;
use pydy_runtime::System;
use pydy_runtime::constraints::{
    Consistency, ReducedLinearModel, linearize_reduced, make_consistent,
};
use pydy_runtime::eig::{balanced_norm, eigenvalues, sort_eigenvalues};
use pydy_runtime::sweep;
use serde_json::{Value, json};

/// Bisection tolerance on the ends of a stable range (in the parameter's units).
const END_TOL: f64 = 1e-12;

/// An eigenvalue is structurally zero (an ignorable coordinate or speed) when its modulus
/// is at most this times max(1, ‖A‖) of the balanced matrix: far above the ~1e-15 rounding
/// of such eigenvalues, far below any physical mode of a model in SI units.
const ZERO_REL: f64 = 1e-8;

/// The operating point of `model`, consistent with its constraints: `x0 = [q; u]`, `r0`.
pub fn operating_point(model: &Model, sys: &dyn System) -> anyhow::Result<(Vec<f64>, Vec<f64>)> {
    let op = model.operating_point();
    let mut x: Vec<f64> = op.q.iter().chain(&op.u).copied().collect();
    if sys.n_dependent_q() + sys.n_dependent_u() > 0 {
        make_consistent(
            sys,
            &mut x,
            &op.r,
            0.0,
            &model.parameters(),
            &Consistency::default(),
        )
        .with_context(|| format!("the operating point of {} is not consistent", model.name))?;
    }
    Ok((x, op.r))
}

/// Linearize `model` at its operating point in the independent states.
pub fn linearize_at_op(model: &Model, sys: &dyn System) -> anyhow::Result<ReducedLinearModel> {
    let (x, r) = operating_point(model, sys)?;
    linearize_reduced(sys, &x, &r, 0.0, &model.parameters())
        .with_context(|| format!("cannot linearize {} at its operating point", model.name))
}

/// Eigenvalues of `a`, sorted by real then imaginary part.
pub fn sorted_eigenvalues(a: &DMatrix<f64>) -> anyhow::Result<Vec<Complex<f64>>> {
    let mut ev = eigenvalues(a).context("the eigenvalue iteration did not converge")?;
    sort_eigenvalues(&mut ev);
    Ok(ev)
}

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
        "eigenvalues": pairs(&sorted_eigenvalues(&lin.a)?),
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
            &linearize_at_op(&model, sys.as_ref())?,
        )?,
        Some(s) => sweep_json(&model, sys.as_ref(), s, a, ui)?,
    };
    output::print_stdout(&serde_json::to_string_pretty(&doc)?)
}

/// The spectrum at parameter value `v` (the model's other parameters as given).
fn spectrum_at(
    model: &Model,
    sys: &dyn System,
    name: &str,
    v: f64,
) -> anyhow::Result<(Vec<Complex<f64>>, f64)> {
    let mut m = model.clone();
    m.set_parameter(name, v)
        .map_err(|e| super::error::input(format!("--sweep {name}={v}: {e}")))?;
    let lin = linearize_at_op(&m, sys)?;
    let scale = balanced_norm(&lin.a).max(1.0);
    Ok((sorted_eigenvalues(&lin.a)?, scale))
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
    let mut spectra = Vec::with_capacity(n);
    let mut scale: f64 = 1.0;
    for &v in &values {
        let (ev, sc) = spectrum_at(model, sys, &s.name, v)?;
        scale = scale.max(sc);
        spectra.push(ev);
    }
    let zero_tol = ZERO_REL * scale;
    let zeros = sweep::structural_zeros(&spectra, zero_tol);
    let rates: Vec<f64> = spectra
        .iter()
        .map(|e| sweep::growth_rate(e, zeros))
        .collect();
    let rate = |v: f64| -> anyhow::Result<f64> {
        let (ev, _) = spectrum_at(model, sys, &s.name, v)?;
        Ok(sweep::growth_rate(&ev, zeros))
    };
    let stable = sweep::stable_ranges(&values, &rates, rate, END_TOL)?;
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
