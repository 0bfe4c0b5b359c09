//! `pydy-gen linearize`: the linearization in the independent states about the model's
//! operating point (made consistent with the constraints first), and parameter sweeps of
//! its eigenvalues with the stable ranges (README.md, `linearize`).

use super::args::{Global, LinearizeArgs};
use super::error::input;
use super::output::{self, shown};
use super::source;
use super::system::plant;
use super::ui::Ui;
use anyhow::Context as _;
use pydy::analysis::AnalysisError;
use pydy::plant::json;
use pydy::viz::sweep_plot::{SweepPlot, write_sweep_plot};

/// `pydy-gen linearize`.
pub(super) fn run(a: &LinearizeArgs, g: &Global, ui: &Ui) -> anyhow::Result<()> {
    let model = source::load(&a.source, g, ui)?;
    if let Some(p) = &a.plot {
        output::check_output_path("--plot", p)?;
    }
    if let Some(s) = &a.sweep {
        if !model.parameter_names().contains(&s.name) {
            return Err(input(format!(
                "--sweep {}: not a parameter of {}; its parameters are: {}",
                s.name,
                model.name,
                model.parameter_names().join(", ")
            )));
        }
    }
    let plant = plant(model, ui)?;
    let Some(s) = &a.sweep else {
        let doc = json::linearization(&plant, &plant.linearize()?)?;
        return output::print_stdout(&serde_json::to_string_pretty(&doc)?);
    };
    let result = plant.sweep(s).map_err(|e| match e {
        AnalysisError::Parameter(e) => input(format!("--sweep {}: {e}", s.name)),
        e => anyhow::Error::new(e),
    })?;
    ui.detail(&format!(
        "sweep of {} over {} values: {} structurally zero eigenvalues left out, {} stable range(s)",
        s.name,
        s.count,
        result.zeros,
        result.stable.len()
    ));
    if let Some(p) = &a.plot {
        let title = format!("{}: eigenvalues against {}", plant.model().name, s.name);
        let plot = SweepPlot {
            parameter: &s.name,
            values: &result.values,
            eigenvalues: &result.spectra,
            stable: &result.stable,
            title: &title,
        };
        write_sweep_plot(p, &plot).with_context(|| format!("--plot {}", shown(p)))?;
        ui.info(&format!("wrote {}", shown(p)));
    }
    let doc = json::sweep(&plant, &s.name, &result);
    output::print_stdout(&serde_json::to_string_pretty(&doc)?)
}
