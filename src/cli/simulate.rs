//! `pydy-gen simulate`: the seed's open loop, or its LQR closed loop, with every output the
//! CLI contract names (JSON, CSV, state plot, GIF animation, HTML viewer).

use super::args::{Global, SimulateArgs};
use super::control;
use super::output::{self, shown};
use super::source;
use super::system::runnable;
use super::ui::Ui;
use anyhow::Context as _;
use pydy_codegen::model::{Model, View};
use pydy_runtime::ode::{Method, Stats};
use pydy_runtime::scenario::{self, LqrDesign};
use pydy_runtime::sim::Simulation;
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

/// One finished run.
pub struct Run {
    pub trajectory: Trajectory,
    pub stats: Stats,
    pub design: Option<LqrDesign>,
    pub energy_drift: Option<f64>,
    pub method: &'static str,
}

/// Simulate `model` from its initial state (open or closed loop) over `[0, t_end]`.
pub fn run(
    model: &Model,
    sys: &dyn System,
    closed: bool,
    t_end: f64,
    points: usize,
    ui: &Ui,
) -> anyhow::Result<Run> {
    let p = model.parameters();
    let mut x0 = model.initial_state(closed);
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
    if closed {
        let d = control::design(model, sys, ui)?;
        let (rtol, atol) = CLOSED_LOOP_TOL;
        let sim = Simulation::linspace(0.0, t_end, points)
            .method(scenario::recommended_closed_loop_method())
            .tolerances(rtol, atol);
        let (trajectory, stats) = scenario::closed_loop(sys, &p, &d, &x0, &sim)
            .with_context(|| format!("closed-loop simulation of {}", model.name))?;
        Ok(Run {
            trajectory,
            stats,
            design: Some(d),
            energy_drift: None,
            method: "radau5",
        })
    } else {
        let (rtol, atol) = OPEN_LOOP_TOL;
        let sim = Simulation::linspace(0.0, t_end, points)
            .method(Method::Dopri5)
            .tolerances(rtol, atol);
        let ol = scenario::open_loop(sys, &p, &x0, &sim)
            .with_context(|| format!("open-loop simulation of {}", model.name))?;
        Ok(Run {
            trajectory: ol.trajectory,
            stats: ol.stats,
            design: None,
            energy_drift: ol.energy_drift,
            method: "dopri5",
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

pub fn simulate(a: &SimulateArgs, g: &Global, ui: &Ui) -> anyhow::Result<()> {
    let model = source::load(&a.source, g, ui)?;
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
    let t0 = std::time::Instant::now();
    let run = run(&model, sys.as_ref(), a.lqr, t_end, points, ui)?;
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
        traj.to_csv(&mut buf)?;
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
        output::print_stdout(&serde_json::to_string_pretty(&summary)?)?;
    }
    Ok(())
}
