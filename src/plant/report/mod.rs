//! The report page of a [`Plant`] (`pydy-gen report -o DIR`): the model, the equations of
//! motion, the open-loop run, the linearization about the operating point, the
//! `[report] sweep`, and for models with inputs the controllability check, the LQR design
//! and the closed loop. This module writes the text; the caller runs the simulations and
//! writes the page and its pictures (`{stem}.svg`, `.gif`, `.html`, `.json`,
//! `sweep.svg`, [`EQUATIONS_FILE`]) into one directory, to which the page links.

mod equations;
mod page;
pub mod text;

pub use equations::{EQUATIONS_FILE, Equations, equations};
pub use page::ReportParts;

use super::{Design, Plant, PlantError, Run};
use crate::analysis::{AnalysisError, Sweep};
use pydy_codegen::model::SweepSpec;
use text::{complex_text, esc, num};

/// Where the sweep's picture goes, beside the page.
pub const SWEEP_PLOT: &str = "sweep.svg";

/// The control section of a model without inputs.
pub const NO_INPUTS: &str =
    "<h2>Control</h2><p>The model has no inputs, so there is no controller.</p>";

/// An error and its causes, `a: b: c` (as the CLI prints errors).
pub fn error_text(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        s.push_str(": ");
        s.push_str(&c.to_string());
        cause = c.source();
    }
    s
}

/// A run's section: its integrator's work, its final state, and the pictures `{stem}.gif`,
/// `{stem}.svg` and the viewer `{stem}.html`.
pub fn run_section(title: &str, stem: &str, run: &Run, extra: &str) -> String {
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

/// The `[report] sweep` section: the stable ranges and the picture [`SWEEP_PLOT`]; a sweep
/// that failed is a finding on the page.
pub fn sweep_section(spec: &SweepSpec, result: &Result<Sweep, AnalysisError>) -> String {
    let head = format!("<h2>Eigenvalues against {}</h2>", esc(&spec.name));
    let r = match result {
        Ok(r) => r,
        Err(e) => {
            return format!(
                "{head}<p class=\"bad\">The sweep failed: {}</p>",
                esc(&e.to_string())
            );
        }
    };
    let ranges: Vec<String> = r
        .stable
        .iter()
        .map(|&(a, b)| format!("{} ≤ {} ≤ {}", num(a), esc(&spec.name), num(b)))
        .collect();
    let stable = if ranges.is_empty() {
        "no stable range in the sweep".to_string()
    } else {
        format!("stable for {}", ranges.join(" and "))
    };
    format!(
        "{head}<p>The linearization at {n} values of {name} from {a} to {b} (the other \
         parameters as above; {zeros} eigenvalues that are zero at every value left out of \
         the test): {stable} (shaded).</p><img class=\"plot\" src=\"{SWEEP_PLOT}\" \
         alt=\"eigenvalues against {name}\">",
        n = spec.count,
        name = esc(&spec.name),
        a = num(spec.start),
        b = num(spec.stop),
        zeros = r.zeros,
    )
}

/// The control section when the design failed (a finding of the analysis, such as the seed
/// from about 20 links with `Q = ones`, which binary64 cannot design).
pub fn design_failed(e: &PlantError) -> String {
    format!(
        "<h2>Control</h2><p class=\"bad\">{}</p>",
        esc(&error_text(e))
    )
}

/// The closed loop's section (`closed_loop.*`), or the failure of the nonlinear closed
/// loop (a result worth reporting: it left the region of attraction).
pub fn closed_section(closed: &Result<Run, PlantError>) -> String {
    match closed {
        Ok(run) => run_section(
            "Closed loop: LQR",
            "closed_loop",
            run,
            "<p>r = r<sub>eq</sub> + K (x<sub>eq</sub> − x), from the model's closed-loop \
             initial state.</p>",
        ),
        Err(e) => format!(
            "<h2>Closed loop: LQR</h2><p class=\"bad\">The nonlinear closed loop \
             failed: {}</p>",
            esc(&error_text(e))
        ),
    }
}

impl Plant {
    /// What a design in the independent states adds: the design states, the coupling to the
    /// states left out, and the poles of every independent state under the law.
    fn reduced_text(&self, design: &Design) -> String {
        let Some(rd) = &design.reduced else {
            return String::new();
        };
        let names = self.state_names();
        let pick = |s: &[usize]| s.iter().map(|&i| names[i].clone()).collect::<Vec<_>>();
        let model = self.model();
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
            d = esc(&pick(&design.lqr.states).join(", ")),
            c = rd.coupling,
            all = esc(&pick(&rd.reduced.states).join(", ")),
            poles = esc(&complex_text(&rd.closed_loop_eigs)),
        )
    }

    /// The controllability and LQR sections of `design`, followed by `closed` (from
    /// [`closed_section`]).
    pub fn control_section(&self, design: &Design, closed: &str) -> String {
        let model = self.model();
        let c = &design.lqr.controllability;
        let k: Vec<String> = design
            .lqr
            .gain_rows()
            .iter()
            .map(|row| {
                let r: Vec<String> = row.iter().map(|&v| num(v)).collect();
                format!("[{}]", r.join(", "))
            })
            .collect();
        format!(
            r#"<h2>Controllability</h2>
<p>Staircase rank {rank} of {dim}: <b>{ctrb}</b> (smallest kept singular value relative to the
data: {margin:.2e}). PBH test: min over eigenvalues λ of σ<sub>min</sub>([A − λI, B]) =
{pbh:.3e} ({pbh_rel:.3e} relative). The rank of the raw Kalman matrix [B, AB, …] is {naive}
of {dim}.</p>
<h2>LQR</h2>
<p>Q = {qdesc}, R = {rdesc}. Gain K (r = r<sub>eq</sub> + K (x<sub>eq</sub> − x)): {k}.</p>
<p>Closed-loop poles: {poles}.</p>
<p>Relative residual of the Riccati equation: {res:.2e}.</p>
{constrained}{closed}"#,
            constrained = self.reduced_text(design),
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
            poles = esc(&complex_text(&design.lqr.lqr.closed_loop_eigs)),
            res = design.lqr.lqr.residual,
        )
    }
}
