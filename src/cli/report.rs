//! `pydy-gen report -o DIR`: the seed notebook as one HTML page and its pictures.
//!
//! `DIR/index.html` shows the model, the equations of motion (readable text), the open-loop
//! fall (plot, GIF and interactive viewer), the linearization `A`, `B` about the upright
//! equilibrium, the controllability check, the LQR gain and closed-loop poles, and the
//! balanced closed loop (plot, GIF, viewer). Everything is local to `DIR`: no network access
//! is needed to view it. Each file is written atomically; `DIR` gets the marker
//! `.pydy-gen-report` so that a later run may replace it without `--force`.

use super::args::{Global, ReportArgs};
use super::control;
use super::error::input;
use super::output::{self, shown};
use super::simulate::{self, Run};
use super::source;
use super::system::runnable;
use super::ui::Ui;
use anyhow::Context as _;
use pydy_codegen::expr::{Context, Matrix, Style};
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
            let _ = write!(s, "<td>{:.6e}</td>", m[(i, j)]);
        }
        s.push_str("</tr>");
    }
    s.push_str("</table>");
    s
}

fn equations_text(ctx: &Context, name: &str, m: &Matrix) -> String {
    let mut s = String::new();
    for i in 0..m.rows {
        for j in 0..m.cols {
            let e = m.get(i, j);
            if ctx.is_zero(e) {
                continue;
            }
            let idx = if m.cols == 1 {
                format!("[{i}]")
            } else {
                format!("[{i},{j}]")
            };
            let _ = writeln!(s, "{name}{idx} = {}", ctx.print(e, Style::Text));
        }
    }
    s
}

fn run_section(title: &str, stem: &str, run: &Run, extra: &str) -> String {
    let s = &run.stats;
    let last = run.trajectory.x.last().cloned().unwrap_or_default();
    let final_state: Vec<String> = last.iter().map(|v| format!("{v:.6}")).collect();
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
    let sys = runnable(&model, ui)?;
    let (t_end, points) = (model.simulation.t_end, model.simulation.points);

    let spin = ui.spinner("simulating the open loop");
    let open = simulate::run(&model, sys.as_ref(), false, t_end, points, ui);
    spin.finish_and_clear();
    let open = open?;
    write_run(dir, "open_loop", "open loop", &model, sys.as_ref(), &open, ui)?;

    let design = control::design(&model, sys.as_ref(), ui)?;
    let spin = ui.spinner("simulating the LQR closed loop");
    let closed = simulate::run(&model, sys.as_ref(), true, t_end, points, ui);
    spin.finish_and_clear();
    // A closed loop that leaves the region of attraction is a result worth reporting, not a
    // reason to write no report.
    let closed_section = match &closed {
        Ok(run) => {
            write_run(dir, "closed_loop", "LQR closed loop", &model, sys.as_ref(), run, ui)?;
            run_section(
                "Closed loop: LQR balancing",
                "closed_loop",
                run,
                "<p>f = K (x<sub>eq</sub> − x), from the initial state of the model.</p>",
            )
        }
        Err(e) => format!(
            "<h2>Closed loop: LQR balancing</h2><p class=\"bad\">The nonlinear closed loop \
             failed: {}</p>",
            esc(&format!("{e:#}"))
        ),
    };

    let names: Vec<String> = sys
        .coordinate_names()
        .into_iter()
        .chain(sys.speed_names())
        .collect();
    let inputs = sys.input_names();
    let c = &design.controllability;
    let poles: Vec<String> = design
        .lqr
        .closed_loop_eigs
        .iter()
        .map(|z| {
            if z.im == 0.0 {
                format!("{:.6}", z.re)
            } else {
                format!(
                    "{:.6} {} {:.6}i",
                    z.re,
                    if z.im < 0.0 { "−" } else { "+" },
                    z.im.abs()
                )
            }
        })
        .collect();
    let k = design.gain_rows();
    let k_text: Vec<String> = k[0].iter().map(|v| format!("{v:.6}")).collect();
    let params: Vec<String> = model
        .parameter_names()
        .iter()
        .zip(model.parameters())
        .map(|(n, v)| format!("{n} = {v}"))
        .collect();
    let mut eqs = String::new();
    eqs.push_str(&equations_text(&ctx, "M", &eom.mass_matrix));
    eqs.push('\n');
    eqs.push_str(&equations_text(&ctx, "f", &eom.forcing));
    let energy = open
        .energy_drift
        .map_or("n/a".to_string(), |d| format!("{d:.2e}"));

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
<p>The seed notebook of PyDy, reproduced by pydy-rs: an {n}-link pendulum on a sliding cart,
derived with Kane's method, simulated, linearized about the upright equilibrium and balanced
with LQR. Generated by pydy-gen {version}.</p>
<h2>Model</h2>
<p>Coordinates q0 (cart position) and q1..q{n} (absolute link angles from the inertial x axis,
upright = π/2), speeds u = q̇, input f (horizontal force on the cart). Parameters: {params}.</p>
<h2>Equations of motion</h2>
<p>Kane's method gives M(q) u̇ = f(q, u, r) with the kinematic equations q̇ = u.
The nonzero entries:</p>
<pre>{eqs}</pre>
{open_section}
<p>Relative drift of the total energy over the run (an undamped system conserves it): {energy}.</p>
<h2>Linearization about the upright equilibrium</h2>
<p>δẋ = A δx + B δf at q0 = 0, q<sub>i</sub> = π/2, u = 0, f = 0.</p>
<div class="scroll"><h3>A</h3>{a}<h3>B</h3>{b}</div>
<h2>Controllability</h2>
<p>Staircase rank {rank} of {dim}: <b>{ctrb}</b> (smallest kept singular value relative to the
data: {margin:.2e}). PBH test: min over eigenvalues λ of σ<sub>min</sub>([A − λI, B]) =
{pbh:.3e} ({pbh_rel:.3e} relative). The rank of the raw Kalman matrix [B, AB, …], which
misleads NumPy's matrix_rank for this system, is {naive} of {dim}.</p>
<h2>LQR</h2>
<p>Q = {qdesc}, R = {rdesc}. Gain K (f = K (x<sub>eq</sub> − x)): [{k}].</p>
<p>Closed-loop poles: {poles}.</p>
<p>Relative residual of the Riccati equation: {res:.2e}.</p>
{closed_section}
</body></html>
"#,
        title = esc(&format!("pydy-rs report: {}", model.name)),
        n = model.links(),
        version = env!("CARGO_PKG_VERSION"),
        params = esc(&params.join(", ")),
        eqs = esc(&eqs),
        open_section = run_section(
            "Open loop: the fall",
            "open_loop",
            &open,
            "<p>f = 0, from the initial state of the model (the seed: q<sub>i</sub> = π/2, u = 1e-3).</p>"
        ),
        a = matrix_table(&design.linear.a, &names, &names),
        b = matrix_table(&design.linear.b, &names, &inputs),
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
        k = k_text.join(", "),
        poles = poles.join(", "),
        res = design.lqr.residual,
    );
    let index = dir.join("index.html");
    output::write_file(&index, page.as_bytes())?;
    let lqr_json = control::design_json(&model, sys.as_ref(), &design);
    output::write_file(
        &dir.join("lqr.json"),
        serde_json::to_string_pretty(&lqr_json)?.as_bytes(),
    )?;
    ui.info(&format!("wrote the report {}", shown(&index)));
    if let Err(e) = closed {
        ui.info(&format!("note: the closed loop failed: {e:#}"));
    }
    Ok(())
}
