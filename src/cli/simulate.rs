//! `pydy-gen simulate`: the seed's open loop, or its LQR closed loop, with every output the
//! CLI contract names (JSON, CSV, state plot, GIF animation, HTML viewer).

use super::args::{Global, MethodArg, SimulateArgs};
use super::control;
use super::error::input;
use super::events;
use super::output::{self, shown};
use super::outputs::Track;
use super::source;
use super::system::runnable;
use super::ui::Ui;
use anyhow::Context as _;
use pydy::driven::DrivenInputs;
use pydy::events::CompiledEvents;
use pydy_codegen::model::{InputLaw, Model, View};
use pydy_runtime::ode::{Method, Stats};
use pydy_runtime::scenario::{self, LqrDesign};
use pydy_runtime::sim::{EventHit, Events, Simulation, energy_drift};
use pydy_runtime::viz::{
    FrameGeometry, SceneGeometry, Shape, ShapeKind, ViewPlane, Visual, html, plot,
};
use pydy_runtime::{System, Trajectory};
use serde_json::json;
use std::path::PathBuf;

/// Tolerances of the CLI's runs. The closed loop is stiff (LQR poles near −3000 at n = 5),
/// so it runs Radau IIA with the exact closed-loop Jacobian; the open loop is not stiff and
/// conservative, so it runs Dormand–Prince 5(4) tightly enough to conserve energy to ~1e-9.
pub const CLOSED_LOOP_TOL: (f64, f64) = (1e-8, 1e-10);
/// See [`CLOSED_LOOP_TOL`].
pub const OPEN_LOOP_TOL: (f64, f64) = (1e-10, 1e-10);
/// RK4's step without `--step`.
pub const RK4_STEP: f64 = 1e-3;

/// One finished run.
pub struct Run {
    pub trajectory: Trajectory,
    pub stats: Stats,
    pub design: Option<LqrDesign>,
    pub energy_drift: Option<f64>,
    pub method: &'static str,
    /// The model's outputs at the output times.
    pub outputs: Track,
    /// The events found, in time order (a terminal one ends the trajectory); `None` when
    /// the run had no events to look for.
    pub events: Option<Vec<EventHit>>,
}

/// How to run beyond the model's defaults: the integrator and the events to locate.
#[derive(Default)]
pub struct RunOptions<'a> {
    /// The integrator (`None`: Dopri5 open loop, Radau5 closed loop).
    pub method: Option<Method>,
    /// Events located along the run.
    pub events: Option<&'a CompiledEvents>,
}

/// Simulate `model` from its initial state (open or closed loop) over `[0, t_end]`, its
/// inputs driven by `[simulation.inputs]` (see [`run_with`]).
pub fn run(
    model: &Model,
    sys: &dyn System,
    closed: bool,
    t_end: f64,
    points: usize,
    ui: &Ui,
) -> anyhow::Result<Run> {
    let law = model.input_law(&[])?;
    run_with(
        model,
        sys,
        closed,
        (t_end, points),
        ui,
        &RunOptions::default(),
        &law,
    )
}

/// [`run`] with a chosen integrator, events, and the inputs of `law` ([`pydy::driven`]):
/// driven inputs follow their expressions, the others are the `[inputs]` defaults in the
/// open loop and the operating point's under LQR, whose feedback is added to them.
pub fn run_with(
    model: &Model,
    sys: &dyn System,
    closed: bool,
    (t_end, points): (f64, usize),
    ui: &Ui,
    opts: &RunOptions<'_>,
    law: &InputLaw,
) -> anyhow::Result<Run> {
    let p = model.parameters();
    let mut x0 = model.initial_state(closed);
    let nq = sys.nq();
    if sys.n_dependent_q() + sys.n_dependent_u() > 0 {
        // Dependent entries of the start are solved from the constraints (MODEL_FORMAT).
        let r0 = model.operating_point().r;
        pydy_runtime::constraints::make_consistent(
            sys,
            &mut x0,
            &r0,
            0.0,
            &p,
            &pydy_runtime::constraints::Consistency::default(),
        )
        .with_context(|| format!("the initial state of {} is not consistent", model.name))?;
    }
    let detector = || {
        opts.events
            .map_or_else(|| Events::new(vec![]), |e| e.detector())
    };
    if closed {
        let d = control::design(model, sys, ui)?;
        let (rtol, atol) = CLOSED_LOOP_TOL;
        let method = opts
            .method
            .unwrap_or_else(scenario::recommended_closed_loop_method);
        let sim = Simulation::linspace(0.0, t_end, points)
            .method(method)
            .tolerances(rtol, atol);
        let fb = d.feedback();
        let base = fb.r_ref.clone();
        let inputs = DrivenInputs::new(law.clone(), base, p.clone(), nq).with_feedback(fb);
        let (trajectory, stats, events) = sim
            .run_with_events(sys, &p, &x0, inputs.clone(), detector())
            .with_context(|| format!("closed-loop simulation of {}", model.name))?;
        let outputs = Track::of_run(sys, &p, &trajectory, inputs);
        Ok(Run {
            trajectory,
            stats,
            design: Some(d),
            energy_drift: None,
            method: method.name(),
            outputs,
            events: opts.events.filter(|e| !e.is_empty()).map(|_| events),
        })
    } else {
        let (rtol, atol) = OPEN_LOOP_TOL;
        let method = opts.method.unwrap_or(Method::Dopri5);
        let sim = Simulation::linspace(0.0, t_end, points)
            .method(method)
            .tolerances(rtol, atol);
        let inputs = DrivenInputs::new(law.clone(), model.input_defaults(), p.clone(), nq);
        let (trajectory, stats, events) = sim
            .run_with_events(sys, &p, &x0, inputs.clone(), detector())
            .with_context(|| format!("open-loop simulation of {}", model.name))?;
        let outputs = Track::of_run(sys, &p, &trajectory, inputs);
        let energy_drift = energy_drift(sys, &p, &trajectory);
        Ok(Run {
            trajectory,
            stats,
            design: None,
            energy_drift,
            method: method.name(),
            outputs,
            events: opts.events.filter(|e| !e.is_empty()).map(|_| events),
        })
    }
}

/// The `simulate --json` document: names, t, x, gain (closed loop), stats.
pub fn run_json(run: &Run) -> serde_json::Value {
    let mut v = json!({
        "names": run.trajectory.names,
        "t": run.trajectory.t,
        "x": run.trajectory.x,
        "stats": {
            "rhs_evals": run.stats.rhs_evals,
            "steps": run.stats.steps,
            "rejected": run.stats.rejected,
            "jacobian_evals": run.stats.jacobian_evals,
            "lu_decompositions": run.stats.lu_decompositions,
            "method": run.method,
        },
    });
    if let Some(pr) = &run.stats.projection {
        v["stats"]["projection"] = json!({
            "count": pr.count,
            "max_residual_before": {"configuration": pr.max_before[0], "velocity": pr.max_before[1]},
            "max_residual_after": {"configuration": pr.max_after[0], "velocity": pr.max_after[1]},
            "failures": pr.failures,
        });
    }
    if let Some(d) = &run.design {
        let k = d.gain_rows();
        v["gain"] = if k.len() == 1 { json!(k[0]) } else { json!(k) };
    }
    if let Some(e) = run.energy_drift {
        v["energy_relative_drift"] = json!(e);
    }
    if !run.outputs.names.is_empty() {
        v["outputs"] = json!({"names": run.outputs.names, "values": run.outputs.values});
    }
    if let Some(events) = &run.events {
        v["events"] = super::events::hits_json(events);
    }
    v
}

/// The drawing of `model` from its `[visual]` section (or the default drawing of a model
/// without one): the drawn points' positions and frames' orientations come from the
/// model's `point_positions` and `frame_orientations` (generated code or the interpreter)
/// at the current parameters.
pub fn scene_of<'a>(model: &Model, sys: &'a dyn System) -> anyhow::Result<impl SceneGeometry + 'a> {
    let v = model.visual();
    let view = v.view.map(|w| match w {
        View::Xy => ViewPlane::Xy,
        View::Xz => ViewPlane::Xz,
        View::Yz => ViewPlane::Yz,
    });
    let visual = Visual {
        points: sys.visual_points(),
        chains: v.chains,
        boxes: v.boxes,
        view,
        frames: sys.visual_frames(),
        shapes: v.shapes.iter().map(shape).collect(),
        camera: v.camera,
    };
    let (nq, p) = (sys.nq(), model.parameters());
    let (np, nf) = (visual.points.len(), visual.frames.len());
    Ok(FrameGeometry {
        visual,
        nq: Some(nq),
        state: move |x: &[f64], pos: &mut [[f64; 3]], rot: &mut [[f64; 9]]| {
            // Once per drawn frame, not per integration step: a small allocation is fine.
            let mut buf = vec![0.0; 3 * np];
            sys.point_positions(&x[..nq], &p, &mut buf);
            for (k, o) in pos.iter_mut().enumerate() {
                *o = [buf[3 * k], buf[3 * k + 1], buf[3 * k + 2]];
            }
            if nf > 0 {
                let mut buf = vec![0.0; 9 * nf];
                sys.frame_orientations(&x[..nq], &p, &mut buf);
                for (k, o) in rot.iter_mut().enumerate() {
                    o.copy_from_slice(&buf[9 * k..9 * k + 9]);
                }
            }
        },
    })
}

/// A model file's shape as the runtime draws it.
fn shape(s: &pydy_codegen::model::Shape) -> Shape {
    use pydy_codegen::model::ShapeKind as K;
    let kind = match s.kind {
        K::Sphere { radius } => ShapeKind::Sphere { radius },
        K::Cylinder { radius, length } => ShapeKind::Cylinder { radius, length },
        K::Cone { radius, length } => ShapeKind::Cone { radius, length },
        K::Box {
            width,
            height,
            depth,
        } => ShapeKind::Box {
            width,
            height,
            depth,
        },
        K::Torus {
            radius,
            tube_radius,
        } => ShapeKind::Torus {
            radius,
            tube_radius,
        },
        K::Plane { length, width } => ShapeKind::Plane { length, width },
    };
    Shape {
        kind,
        point: s.point,
        frame: s.frame,
        color: s.color,
        offset: s.offset,
        rotation: s.rotation,
    }
}

/// Where `--plot FILE.ext` puts the outputs' plot: `FILE_outputs.ext`.
pub fn outputs_plot_path(p: &std::path::Path) -> Option<PathBuf> {
    let stem = p.file_stem()?.to_string_lossy();
    let ext = p.extension()?.to_string_lossy();
    Some(p.with_file_name(format!("{stem}_outputs.{ext}")))
}

pub fn simulate(a: &SimulateArgs, g: &Global, ui: &Ui) -> anyhow::Result<()> {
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
    let sys = runnable(&model, ui)?;
    // The drawing is set up before the run (a model without [visual] gets the default).
    let scene = if a.animate.is_some() || a.html.is_some() {
        Some(scene_of(&model, sys.as_ref())?)
    } else {
        None
    };
    let stop_when: Option<events::StopWhen> = a.stop_when.as_deref().map(events::StopWhen::new);
    let extra: Vec<_> = stop_when.iter().map(|s| s.event.clone()).collect();
    let compiled = CompiledEvents::new(&model, &extra).map_err(|e| match &stop_when {
        Some(s) => s.relocate(e),
        None => e,
    })?;
    let method = match (a.method, a.step) {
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
    };
    let opts = RunOptions {
        method,
        events: Some(&compiled),
    };
    let t0 = std::time::Instant::now();
    let run = run_with(
        &model,
        sys.as_ref(),
        a.lqr,
        (t_end, points),
        ui,
        &opts,
        &law,
    )?;
    ui.detail(&format!(
        "simulated {t_end} s in {:.1} ms: {} steps, {} rejected, {} rhs evaluations",
        t0.elapsed().as_secs_f64() * 1e3,
        run.stats.steps,
        run.stats.rejected,
        run.stats.rhs_evals
    ));
    let traj = &run.trajectory;
    if let Some(p) = &a.json {
        let text = serde_json::to_string(&run_json(&run))?;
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
            title: format!(
                "{}: {}",
                model.name,
                if a.lqr {
                    "LQR closed loop"
                } else {
                    "open loop"
                }
            ),
            ..Default::default()
        };
        plot::write_state_plot(p, traj, &opts).with_context(|| format!("--plot {}", shown(p)))?;
        ui.info(&format!("wrote {}", shown(p)));
        if let Some(q) = outputs_plot_path(p) {
            let track = Trajectory {
                names: run.outputs.names.clone(),
                nq: run.outputs.names.len(),
                t: traj.t.clone(),
                x: run.outputs.values.clone(),
            };
            if !track.names.is_empty() {
                let opts = plot::PlotOptions {
                    title: format!("{}: outputs", opts.title),
                    ..Default::default()
                };
                pydy_runtime::viz::series_plot::write_series_plot(
                    &q,
                    &track,
                    &opts,
                    ("Outputs", "value"),
                )
                .with_context(|| format!("--plot {}", shown(&q)))?;
                ui.info(&format!("wrote {}", shown(&q)));
            }
        }
    }
    if let (Some(p), Some(scene)) = (&a.animate, &scene) {
        let frames = ui.progress_gif(p, traj, scene)?;
        ui.info(&format!("wrote {} ({frames} frames)", shown(p)));
    }
    if let (Some(p), Some(scene)) = (&a.html, &scene) {
        let opts = html::HtmlOptions {
            title: format!(
                "{}: {}",
                model.name,
                if a.lqr {
                    "LQR closed loop"
                } else {
                    "open loop"
                }
            ),
            ..Default::default()
        };
        html::write_html(p, traj, scene, &opts).with_context(|| format!("--html {}", shown(p)))?;
        ui.info(&format!("wrote {}", shown(p)));
    }
    let none = outputs.iter().all(|(_, p)| p.is_none());
    if none {
        // Nothing asked for: print a short summary on stdout.
        let last = traj.x.last().cloned().unwrap_or_default();
        let summary = json!({
            "model": model.name,
            "closed_loop": a.lqr,
            "t_end": traj.t.last(),
            "final_state": last,
            "stats": run_json(&run)["stats"],
            "energy_relative_drift": run.energy_drift,
        });
        let mut summary = summary;
        if let Some(hits) = &run.events {
            summary["events"] = events::hits_json(hits);
        }
        output::print_stdout(&serde_json::to_string_pretty(&summary)?)?;
    }
    Ok(())
}
