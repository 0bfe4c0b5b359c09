//! `pydy-gen report -o DIR`: the seed notebook as one HTML page and its pictures.
//!
//! `DIR/index.html` ([`pydy::Plant::report`]) shows the model, the equations of motion
//! (readable text; folded when large, the full text in `DIR/equations.txt`), the open-loop
//! fall (plot, GIF and interactive viewer), the linearization `A`, `B` about the model's
//! operating point (with `[report] sweep`, the eigenvalues against a parameter), and, for
//! models with inputs (constrained ones designed in their independent states), the
//! controllability check, the LQR gain and closed-loop poles and the closed loop (plot, GIF,
//! viewer). Everything is local to `DIR`: no network access is needed to view it. Each file
//! is written atomically; `DIR` gets the marker `.pydy-gen-report` so that a later run may
//! replace it without `--force`.

use super::args::{Global, ReportArgs};
use super::control;
use super::output::{self, shown};
use super::source;
use super::system::plant_with_equations;
use super::ui::Ui;
use anyhow::Context as _;
use pydy::Plant;
use pydy::plant::report::{self, EQUATIONS_FILE, ReportParts, SWEEP_PLOT};
use pydy::plant::{Run, RunOptions, json};
use pydy::viz::sweep_plot::{SweepPlot, write_sweep_plot};
use pydy::viz::{html, plot};
use std::path::Path;

/// Marks a directory written by `pydy-gen report`.
pub(super) const REPORT_MARKER: &str = ".pydy-gen-report";

/// A run's pictures and data: `{stem}.svg`, `.gif`, `.html` and `.json`.
fn write_run(
    dir: &Path,
    stem: &str,
    title: &str,
    plant: &Plant,
    run: &Run,
    ui: &Ui,
) -> anyhow::Result<()> {
    let scene = plant.scene();
    let svg = dir.join(format!("{stem}.svg"));
    let title = format!("{}: {title}", plant.model().name);
    let opts = plot::PlotOptions {
        title: title.clone(),
        ..Default::default()
    };
    plot::write_state_plot(&svg, &run.trajectory, &opts)
        .with_context(|| format!("cannot write {}", shown(&svg)))?;
    ui.progress_gif(&dir.join(format!("{stem}.gif")), &run.trajectory, &scene)?;
    let page = dir.join(format!("{stem}.html"));
    let hopts = html::HtmlOptions {
        title,
        ..Default::default()
    };
    html::write_html(&page, &run.trajectory, &scene, &hopts)
        .with_context(|| format!("cannot write {}", shown(&page)))?;
    let json = dir.join(format!("{stem}.json"));
    output::write_file(&json, serde_json::to_string(&json::run(run))?.as_bytes())
}

pub(super) fn report(a: &ReportArgs, g: &Global, ui: &Ui) -> anyhow::Result<()> {
    let model = source::load(&a.source, g, ui)?;
    let dir = &a.output;
    let refusal = format!(
        "exists and was not written by pydy-gen report (no {REPORT_MARKER}); choose another \
         directory or pass --force"
    );
    output::check_output_dir(dir, a.force, REPORT_MARKER, &refusal)?;
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", shown(dir)))?;
    output::write_file(&dir.join(REPORT_MARKER), b"written by pydy-gen report\n")?;

    let plant = plant_with_equations(model, ui)?;
    let control_plant = plant.twin();
    let opts = RunOptions::new(
        plant.model().simulation.t_end,
        plant.model().simulation.points,
    );

    // The open loop (with its pictures) and the control part (design, closed loop, its
    // pictures) are independent and write different files, so the control part runs on a
    // second thread, with a plant of its own and without progress bars (the terminal line
    // is the open loop's).
    let (open, control) = std::thread::scope(|s| {
        let control = s.spawn(move || {
            let bg = ui.without_progress();
            control_part(&control_plant, dir, &opts, &bg)
        });
        let open = (|| {
            let spin = ui.spinner("simulating the open loop");
            let open = plant.open_loop(&opts);
            spin.finish_and_clear();
            let open = open?;
            write_run(dir, "open_loop", "open loop", &plant, &open, ui)?;
            anyhow::Ok(open)
        })();
        let control = control
            .join()
            .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        (open, control)
    });
    let open = open?;
    let (control, note) = control?;

    let equations = match plant.derivation() {
        Some(d) => report::equations(&d.context, &d.equations.mass_matrix, &d.equations.forcing),
        None => anyhow::bail!("internal error: the report's plant has no equations"),
    };
    output::write_file(&dir.join(EQUATIONS_FILE), equations.full.as_bytes())?;
    let sweep = sweep_part(&plant, dir, ui)?;
    let page = plant.report(&ReportParts {
        equations: &equations.html,
        open: &open,
        sweep: &sweep,
        control: &control,
    })?;
    let index = dir.join("index.html");
    output::write_file(&index, page.as_bytes())?;
    ui.info(&format!("wrote the report {}", shown(&index)));
    if let Some(note) = note {
        ui.info(&format!("note: {note}"));
    }
    Ok(())
}

/// The `[report] sweep` section, its picture written to [`SWEEP_PLOT`]; empty without a
/// sweep.
fn sweep_part(plant: &Plant, dir: &Path, ui: &Ui) -> anyhow::Result<String> {
    let Some(spec) = plant.model().report_sweep() else {
        return Ok(String::new());
    };
    let spin = ui.spinner(&format!("sweeping {}", spec.name));
    let result = plant.sweep(spec);
    spin.finish_and_clear();
    if let Ok(r) = &result {
        let title = format!("{}: eigenvalues against {}", plant.model().name, spec.name);
        let plot = SweepPlot {
            parameter: &spec.name,
            values: &r.values,
            eigenvalues: &r.spectra,
            stable: &r.stable,
            title: &title,
        };
        let path = dir.join(SWEEP_PLOT);
        write_sweep_plot(&path, &plot).with_context(|| format!("cannot write {}", shown(&path)))?;
    }
    Ok(report::sweep_section(spec, &result))
}

/// Controllability, LQR and the closed loop, for models with inputs (designed in the
/// independent states of a constrained model); else a note. Also writes `lqr.json` and the
/// closed loop's pictures. Returns the section and, when the design or the closed loop
/// failed, what to note.
fn control_part(
    plant: &Plant,
    dir: &Path,
    opts: &RunOptions<'_>,
    ui: &Ui,
) -> anyhow::Result<(String, Option<String>)> {
    if plant.system().nr() == 0 {
        return Ok((report::NO_INPUTS.into(), None));
    }
    let design = match control::design(plant, ui) {
        Ok(d) => d,
        // A design that binary64 cannot compute (the seed from about 20 links with
        // Q = ones) is a finding of the analysis, as a closed loop that fails is below; bad
        // weights in the model file stay an input error.
        Err(e) => match e.downcast::<pydy::PlantError>() {
            Ok(e) if !e.is_input() => {
                return Ok((report::design_failed(&e), Some(report::error_text(&e))));
            }
            Ok(e) => return Err(e.into()),
            Err(e) => return Err(e),
        },
    };
    let spin = ui.spinner("simulating the LQR closed loop");
    let closed = plant.closed_loop(&design, opts);
    spin.finish_and_clear();
    if let Ok(run) = &closed {
        write_run(dir, "closed_loop", "LQR closed loop", plant, run, ui)?;
    }
    let section = plant.control_section(&design, &report::closed_section(&closed));
    output::write_file(
        &dir.join("lqr.json"),
        serde_json::to_string_pretty(&json::design(plant, &design))?.as_bytes(),
    )?;
    let note = closed
        .err()
        .map(|e| format!("the LQR closed loop failed: {}", report::error_text(&e)));
    Ok((section, note))
}
