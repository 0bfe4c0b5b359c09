//! `pydy-gen report -o DIR`: the seed notebook as one HTML page and its pictures.
//!
//! `DIR/index.html` shows the model, the equations of motion (readable text; folded when
//! large, the full text in `DIR/equations.txt`), the open-loop
//! fall (plot, GIF and interactive viewer), the linearization `A`, `B` about the model's
//! operating point (with `[report] sweep`, the eigenvalues against a parameter), and, for models with inputs (constrained ones designed in their independent
//! states), the controllability check, the LQR gain and closed-loop poles and the closed loop (plot, GIF, viewer). Everything is local to `DIR`: no network access
//! is needed to view it. Each file is written atomically; `DIR` gets the marker
//! `.pydy-gen-report` so that a later run may replace it without `--force`.

use super::args::{Global, ReportArgs};
use super::control;
use super::error::{self, input};
use super::output::{self, shown};
use super::report_parts::{self, num};
use super::simulate::{self, Run};
use super::source;
use super::system::runnables;
use super::ui::Ui;
use anyhow::Context as _;
use pydy_codegen::model::Model;
use pydy_runtime::viz::{html, plot};
use std::fmt::Write as _;
use std::path::Path;

/// Marks a directory written by `pydy-gen report`.
pub const REPORT_MARKER: &str = ".pydy-gen-report";

/// HTML-escape text.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn matrix_table(m: &nalgebra::DMatrix<f64>, row_names: &[String], col_names: &[String]) -> String {
    let mut s = String::from("<table class=\"m\"><tr><th></th>");
    for c in col_names {
        let _ = write!(s, "<th>{}</th>", esc(c));
    }
    s.push_str("</tr>");
    for i in 0..m.nrows() {
        let _ = write!(
            s,
            "<tr><th>{}</th>",
            esc(row_names.get(i).map_or("", |x| x))
        );
        for j in 0..m.ncols() {
            let _ = write!(s, "<td>{}</td>", num(m[(i, j)]));
        }
        s.push_str("</tr>");
    }
    s.push_str("</table>");
    s
}

fn run_section(title: &str, stem: &str, run: &Run, extra: &str) -> String {
    let s = &run.stats;
    let last = run.trajectory.x.last().cloned().unwrap_or_default();
    let final_state: Vec<String> = last.iter().map(|&v| num(v)).collect();
    format!(
        "<h2>{title}</h2>{extra}\
         <p>Integrator {method}: {steps} steps, {rej} rejected, {evals} right-hand-side \
         evaluations. Final state: [{fs}].</p>\
         <p><a href=\"{stem}.html\">Interactive viewer</a> (play, pause, time slider, speed).</p>\
         <div class=\"row\"><img src=\"{stem}.gif\" alt=\"{title} animation\">\
         <img class=\"plot\" src=\"{stem}.svg\" alt=\"{title} states\"></div>",
        method = run.method,
        steps = s.steps,
        rej = s.rejected,
        evals = s.rhs_evals,
        fs = final_state.join(", ")
    )
}

fn write_run(
    dir: &Path,
    stem: &str,
    title: &str,
    model: &Model,
    sys: &dyn pydy_runtime::System,
    run: &Run,
    ui: &Ui,
) -> anyhow::Result<()> {
    let scene = simulate::scene_of(model, sys)?;
    let svg = dir.join(format!("{stem}.svg"));
    let opts = plot::PlotOptions {
        title: format!("{}: {title}", model.name),
        ..Default::default()
    };
    plot::write_state_plot(&svg, &run.trajectory, &opts)
        .with_context(|| format!("cannot write {}", shown(&svg)))?;
    ui.progress_gif(&dir.join(format!("{stem}.gif")), &run.trajectory, &scene)?;
    let page = dir.join(format!("{stem}.html"));
    let hopts = html::HtmlOptions {
        title: format!("{}: {title}", model.name),
        ..Default::default()
    };
    html::write_html(&page, &run.trajectory, &scene, &hopts)
        .with_context(|| format!("cannot write {}", shown(&page)))?;
    let json = dir.join(format!("{stem}.json"));
    output::write_file(
        &json,
        serde_json::to_string(&simulate::run_json(run))?.as_bytes(),
    )?;
    Ok(())
}

pub fn report(a: &ReportArgs, g: &Global, ui: &Ui) -> anyhow::Result<()> {
    let model = source::load(&a.source, g, ui)?;
    let dir = &a.output;
    if dir.exists() && !dir.is_dir() {
        return Err(input(format!(
            "-o {}: is a file, not a directory",
            shown(dir)
        )));
    }
    if dir.exists() && !a.force {
        let foreign = std::fs::read_dir(dir).is_ok_and(|mut d| d.next().is_some())
            && !dir.join(REPORT_MARKER).is_file();
        if foreign {
            return Err(input(format!(
                "-o {}: exists and was not written by pydy-gen report (no {REPORT_MARKER}); \
                 choose another directory or pass --force",
                shown(dir)
            )));
        }
    }
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", shown(dir)))?;
    output::write_file(&dir.join(REPORT_MARKER), b"written by pydy-gen report\n")?;

    let spin = ui.spinner("deriving the equations of motion");
    let (ctx, eom) = source::derive(&model, ui)?;
    spin.finish_and_clear();
    let [sys, control_sys] = runnables::<2>(&model, ui)?;
    let (t_end, points) = (model.simulation.t_end, model.simulation.points);

    // The open loop (with its pictures) and the control part (design, closed loop, its
    // pictures) are independent and write different files, so the control part runs on a
    // second thread, with a system of its own and without progress bars (the terminal line
    // is the open loop's).
    let (open, control) = std::thread::scope(|s| {
        let model = &model;
        let control = s.spawn(move || {
            let bg = ui.without_progress();
            control_part(model, control_sys.as_ref(), dir, t_end, points, &bg)
        });
        let open = (|| {
            let spin = ui.spinner("simulating the open loop");
            let open = simulate::run(model, sys.as_ref(), false, t_end, points, ui);
            spin.finish_and_clear();
            let open = open?;
            write_run(
                dir,
                "open_loop",
                "open loop",
                model,
                sys.as_ref(),
                &open,
                ui,
            )?;
            anyhow::Ok(open)
        })();
        let control = control
            .join()
            .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        (open, control)
    });
    let open = open?;
    let (control_section, closed) = control?;

    let names: Vec<String> = sys
        .coordinate_names()
        .into_iter()
        .chain(sys.speed_names())
        .collect();
    let inputs = sys.input_names();
    let params: Vec<String> = model
        .parameter_names()
        .iter()
        .zip(model.parameters())
        .map(|(n, v)| format!("{n} = {v}"))
        .collect();
    let eqs = report_parts::equations_section(dir, &ctx, &eom.mass_matrix, &eom.forcing, esc)?;
    let sweep = report_parts::sweep_section(dir, &model, sys.as_ref(), ui, esc)?;
    let energy = match open.energy_drift {
        Some(d) => format!(
            "<p>Relative drift of the total energy T + V over the run (conserved when the \
             loads are gravity alone): {}.</p>",
            num(d)
        ),
        None => String::new(),
    };
    let lin = pydy::analysis::linearize_at_op(&model, sys.as_ref())?;
    let states = super::linearize::state_names(sys.as_ref(), &lin);
    let eig = pydy::analysis::sorted_eigenvalues(&lin.a)?;
    let x0 = &lin.full.x0;
    let op_text: Vec<String> = names
        .iter()
        .zip(x0.iter())
        .map(|(n, &v)| format!("{n} = {}", num(v)))
        .chain(
            inputs
                .iter()
                .zip(lin.full.r0.iter())
                .map(|(n, &v)| format!("{n} = {}", num(v))),
        )
        .collect();
    let nqd = sys.n_dependent_q();
    let nud = sys.n_dependent_u();
    let intro = model.description().map(str::to_string).unwrap_or_else(|| {
        format!(
            "The model {}, derived with Kane's method, simulated and linearized by pydy-rs.",
            model.name
        )
    });
    let page = format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<style>
body {{ font-family: sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; color: #222; }}
pre {{ background: #f6f6f6; padding: 1em; overflow-x: auto; font-size: 12px; }}
table.m {{ border-collapse: collapse; font-size: 11px; }} table.m td, table.m th {{ border: 1px solid #ccc; padding: 2px 4px; text-align: right; }}
.row {{ display: flex; flex-wrap: wrap; gap: 1em; align-items: flex-start; }} img.plot {{ max-width: 600px; }}
.bad {{ color: #a00; }} .scroll {{ overflow-x: auto; }}
</style></head><body>
<h1>{title}</h1>
<p>{intro} Generated by pydy-gen {version}.</p>
<h2>Model</h2>
<p>Coordinates: {coords} ({nqd} dependent). Speeds: {speeds} ({nud} dependent). Inputs:
{inputs}. Parameters: {params}.</p>
<h2>Equations of motion</h2>
<p>Kane's method gives M u̇ = f, with the kinematic equations solved for q̇ (the full form
M_full ẋ = F_full over x = [q; u]). The nonzero entries:</p>
{eqs}
{open_section}
{energy}
<h2>Linearization about the operating point</h2>
<p>δṡ = A δs + B δr in the independent states s = [{states}], at {op}.</p>
<div class="scroll"><h3>A</h3>{a}<h3>B</h3>{b}</div>
<p>Eigenvalues of A: {eig}.</p>
{sweep}
{control_section}
</body></html>
"#,
        title = esc(&format!("pydy-rs report: {}", model.name)),
        intro = esc(&intro),
        version = env!("CARGO_PKG_VERSION"),
        coords = esc(&sys.coordinate_names().join(", ")),
        speeds = esc(&sys.speed_names().join(", ")),
        inputs = if inputs.is_empty() {
            "none".to_string()
        } else {
            esc(&inputs.join(", "))
        },
        params = esc(&params.join(", ")),
        open_section = run_section(
            "Open loop",
            "open_loop",
            &open,
            "<p>No input (r = 0), from the model's initial state ([simulation]).</p>"
        ),
        states = esc(&states.join(", ")),
        op = esc(&op_text.join(", ")),
        a = matrix_table(&lin.a, &states, &states),
        b = matrix_table(&lin.b, &states, &inputs),
        eig = esc(&complex_text(&eig).join(", ")),
    );
    let index = dir.join("index.html");
    output::write_file(&index, page.as_bytes())?;
    ui.info(&format!("wrote the report {}", shown(&index)));
    if let Some(Err(e)) = closed {
        ui.info(&format!("note: {e:#}"));
    }
    Ok(())
}

fn complex_text(v: &[nalgebra::Complex<f64>]) -> Vec<String> {
    v.iter().map(|&z| report_parts::complex(z)).collect()
}

/// What a design in the independent states adds: the design states, the coupling to the
/// states left out, and the poles of every independent state under the law.
fn reduced_text(
    model: &Model,
    sys: &dyn pydy_runtime::System,
    d: &pydy_runtime::scenario::LqrDesign,
    rd: Option<&pydy_runtime::reduced_lqr::ReducedDesign>,
) -> String {
    let Some(rd) = rd else {
        return String::new();
    };
    let names: Vec<String> = sys
        .coordinate_names()
        .into_iter()
        .chain(sys.speed_names())
        .collect();
    let pick = |s: &[usize]| s.iter().map(|&i| names[i].clone()).collect::<Vec<_>>();
    format!(
        "<p>Designed in the independent states{constrained}: the design states are {d} \
         (the gain is designed on their rows and columns of the reduced A and B above; \
         every other state has zero gain). Their dynamics depend on the states left out by {c:.1e} \
         (relative). Poles of all independent states ({all}) under the law: {poles}. The \
         closed loop below runs the full nonlinear model, its constraints kept by \
         projection.</p>\n",
        constrained = if model.n_dependent_q() + model.n_dependent_u() > 0 {
            " of the constrained model"
        } else {
            ""
        },
        d = esc(&pick(&d.states).join(", ")),
        c = rd.coupling,
        all = esc(&pick(&rd.reduced.states).join(", ")),
        poles = esc(&complex_text(&rd.closed_loop_eigs).join(", ")),
    )
}

/// Controllability, LQR and the closed loop, for models with inputs (designed in the
/// independent states of a constrained model); else a note. Also writes `lqr.json` and the closed loop's pictures.
fn control_part(
    model: &Model,
    sys: &dyn pydy_runtime::System,
    dir: &Path,
    t_end: f64,
    points: usize,
    ui: &Ui,
) -> anyhow::Result<(String, Option<anyhow::Result<()>>)> {
    if sys.nr() == 0 {
        return Ok((
            "<h2>Control</h2><p>The model has no inputs, so there is no controller.</p>".into(),
            None,
        ));
    }
    let (design, reduced) = match control::design_reduced(model, sys, ui) {
        Ok(d) => d,
        // A design that binary64 cannot compute (the seed from about 20 links with
        // Q = ones) is a finding of the analysis, as a closed loop that fails is below; bad
        // weights in the model file stay an input error.
        Err(e) if error::exit_code(&e) == 1 => {
            let section = format!(
                "<h2>Control</h2><p class=\"bad\">{}</p>",
                esc(&format!("{e:#}"))
            );
            return Ok((section, Some(Err(e))));
        }
        Err(e) => return Err(e),
    };
    let spin = ui.spinner("simulating the LQR closed loop");
    let closed = simulate::run(model, sys, true, t_end, points, ui);
    spin.finish_and_clear();
    // A closed loop that leaves the region of attraction is a result worth reporting, not a
    // reason to write no report.
    let closed_section = match &closed {
        Ok(run) => {
            write_run(dir, "closed_loop", "LQR closed loop", model, sys, run, ui)?;
            run_section(
                "Closed loop: LQR",
                "closed_loop",
                run,
                "<p>r = r<sub>eq</sub> + K (x<sub>eq</sub> − x), from the model's closed-loop \
                 initial state.</p>",
            )
        }
        Err(e) => format!(
            "<h2>Closed loop: LQR</h2><p class=\"bad\">The nonlinear closed loop \
             failed: {}</p>",
            esc(&format!("{e:#}"))
        ),
    };
    let c = &design.controllability;
    let k: Vec<String> = design
        .gain_rows()
        .iter()
        .map(|row| {
            let r: Vec<String> = row.iter().map(|&v| num(v)).collect();
            format!("[{}]", r.join(", "))
        })
        .collect();
    let section = format!(
        r#"<h2>Controllability</h2>
<p>Staircase rank {rank} of {dim}: <b>{ctrb}</b> (smallest kept singular value relative to the
data: {margin:.2e}). PBH test: min over eigenvalues λ of σ<sub>min</sub>([A − λI, B]) =
{pbh:.3e} ({pbh_rel:.3e} relative). The rank of the raw Kalman matrix [B, AB, …] is {naive}
of {dim}.</p>
<h2>LQR</h2>
<p>Q = {qdesc}, R = {rdesc}. Gain K (r = r<sub>eq</sub> + K (x<sub>eq</sub> − x)): {k}.</p>
<p>Closed-loop poles: {poles}.</p>
<p>Relative residual of the Riccati equation: {res:.2e}.</p>
{constrained}{closed_section}"#,
        constrained = reduced_text(model, sys, &design, reduced.as_ref()),
        rank = c.rank,
        dim = c.n,
        ctrb = if c.controllable {
            "controllable"
        } else {
            "not controllable"
        },
        margin = c.staircase_margin,
        pbh = c.pbh_min_singular_value,
        pbh_rel = c.pbh_min_singular_value_rel,
        naive = c.ctrb_rank_naive,
        qdesc = esc(&format!("{:?}", model.controller.q)),
        rdesc = esc(&format!("{:?}", model.controller.r)),
        k = k.join(", "),
        poles = esc(&complex_text(&design.lqr.closed_loop_eigs).join(", ")),
        res = design.lqr.residual,
    );
    let lqr_json = control::design_json(model, sys, &design, reduced.as_ref());
    output::write_file(
        &dir.join("lqr.json"),
        serde_json::to_string_pretty(&lqr_json)?.as_bytes(),
    )?;
    Ok((
        section,
        Some(closed.map(|_| ()).context("the LQR closed loop failed")),
    ))
}
