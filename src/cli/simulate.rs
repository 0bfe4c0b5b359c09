//! `pydy-gen simulate`: the open loop, or the LQR closed loop, of [`pydy::Plant`] with every
//! output the CLI contract names (JSON, CSV, state plot, GIF animation, HTML viewer).

use super::args::{Global, MethodArg, SimulateArgs};
use super::control;
use super::error::input;
use super::events;
use super::output::{self, shown};
use super::source;
use super::system::plant;
use super::ui::Ui;
use anyhow::Context as _;
use pydy::events::CompiledEvents;
use pydy::ode::Method;
use pydy::plant::{RK4_STEP, Run, RunOptions, json};
use pydy::viz::{html, plot, series_plot};
use std::path::{Path, PathBuf};

/// Where `--plot FILE.ext` puts the outputs' plot: `FILE_outputs.ext`.
pub(super) fn outputs_plot_path(p: &Path) -> Option<PathBuf> {
    let stem = p.file_stem()?.to_string_lossy();
    let ext = p.extension()?.to_string_lossy();
    Some(p.with_file_name(format!("{stem}_outputs.{ext}")))
}

/// `--method` and `--step` as the integrator (`None`: the plant's choice).
fn method(a: &SimulateArgs) -> anyhow::Result<Option<Method>> {
    Ok(match (a.method, a.step) {
        (Some(MethodArg::Rk4), h) => Some(Method::Rk4 {
            h: h.unwrap_or(RK4_STEP),
        }),
        (_, Some(_)) => {
            return Err(input(
                "--step is RK4's fixed step: use it with --method rk4",
            ));
        }
        (Some(MethodArg::Dopri5), None) => Some(Method::Dopri5),
        (Some(MethodArg::Dop853), None) => Some(Method::Dop853),
        (Some(MethodArg::Radau5), None) => Some(Method::Radau5),
        (None, None) => None,
    })
}

pub(super) fn simulate(a: &SimulateArgs, g: &Global, ui: &Ui) -> anyhow::Result<()> {
    let model = source::load(&a.source, g, ui)?;
    // Checked before anything runs or is written: a bad input expression is an input error.
    let law = model.input_law(&a.inputs)?;
    let outputs: [(&str, &Option<PathBuf>); 5] = [
        ("--json", &a.json),
        ("--csv", &a.csv),
        ("--plot", &a.plot),
        ("--animate", &a.animate),
        ("--html", &a.html),
    ];
    for (flag, path) in outputs {
        if let Some(p) = path {
            output::check_output_path(flag, p)?;
        }
    }
    let t_end = a.t_end.unwrap_or(model.simulation.t_end);
    let points = a.points.unwrap_or(model.simulation.points);
    let plant = plant(model, ui)?;
    let model = plant.model();
    let stop_when: Option<events::StopWhen> = a.stop_when.as_deref().map(events::StopWhen::new);
    let extra: Vec<_> = stop_when.iter().map(|s| s.event.clone()).collect();
    let compiled = CompiledEvents::new(model, &extra).map_err(|e| match &stop_when {
        Some(s) => s.relocate(e),
        None => e,
    })?;
    let opts = RunOptions {
        method: method(a)?,
        events: Some(&compiled),
        law: Some(&law),
        ..RunOptions::new(t_end, points)
    };
    let t0 = std::time::Instant::now();
    let run = if a.lqr {
        plant.closed_loop(&control::design(&plant, ui)?, &opts)?
    } else {
        plant.open_loop(&opts)?
    };
    ui.detail(&format!(
        "simulated {t_end} s in {:.1} ms: {} steps, {} rejected, {} rhs evaluations",
        t0.elapsed().as_secs_f64() * 1e3,
        run.stats.steps,
        run.stats.rejected,
        run.stats.rhs_evals
    ));
    let title = format!(
        "{}: {}",
        model.name,
        if a.lqr {
            "LQR closed loop"
        } else {
            "open loop"
        }
    );
    write_outputs(a, &plant, &run, &title, ui)?;
    if outputs.iter().all(|(_, p)| p.is_none()) {
        // Nothing asked for: print a short summary on stdout.
        let summary = json::run_summary(&plant, &run, a.lqr);
        output::print_stdout(&serde_json::to_string_pretty(&summary)?)?;
    }
    Ok(())
}

/// The files asked for: `--json`, `--csv`, `--plot` (and the outputs' plot), `--animate`,
/// `--html`.
fn write_outputs(
    a: &SimulateArgs,
    plant: &pydy::Plant,
    run: &Run,
    title: &str,
    ui: &Ui,
) -> anyhow::Result<()> {
    let traj = &run.trajectory;
    if let Some(p) = &a.json {
        let text = serde_json::to_string(&json::run(run))?;
        output::write_file(p, text.as_bytes())?;
        ui.info(&format!("wrote {}", shown(p)));
    }
    if let Some(p) = &a.csv {
        let mut buf = Vec::new();
        let traj = run.outputs.appended_to(traj);
        match &run.events {
            Some(hits) => events::csv_with_events(&traj, hits, &mut buf)?,
            None => traj.to_csv(&mut buf)?,
        }
        output::write_file(p, &buf)?;
        ui.info(&format!("wrote {}", shown(p)));
    }
    if let Some(p) = &a.plot {
        let opts = plot::PlotOptions {
            title: title.to_string(),
            ..Default::default()
        };
        plot::write_state_plot(p, traj, &opts).with_context(|| format!("--plot {}", shown(p)))?;
        ui.info(&format!("wrote {}", shown(p)));
        if let Some(q) = outputs_plot_path(p) {
            let track = run.outputs.as_trajectory(&traj.t);
            if !track.names.is_empty() {
                let opts = plot::PlotOptions {
                    title: format!("{title}: outputs"),
                    ..Default::default()
                };
                series_plot::write_series_plot(&q, &track, &opts, ("Outputs", "value"))
                    .with_context(|| format!("--plot {}", shown(&q)))?;
                ui.info(&format!("wrote {}", shown(&q)));
            }
        }
    }
    if a.animate.is_none() && a.html.is_none() {
        return Ok(());
    }
    let scene = plant.scene();
    if let Some(p) = &a.animate {
        let frames = ui.progress_gif(p, traj, &scene)?;
        ui.info(&format!("wrote {} ({frames} frames)", shown(p)));
    }
    if let Some(p) = &a.html {
        let opts = html::HtmlOptions {
            title: title.to_string(),
            ..Default::default()
        };
        html::write_html(p, traj, &scene, &opts).with_context(|| format!("--html {}", shown(p)))?;
        ui.info(&format!("wrote {}", shown(p)));
    }
    Ok(())
}
