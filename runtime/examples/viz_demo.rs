//! Renders every viz output for a synthetic, analytically damped swing of an n-link cart
//! pendulum (no simulation needed): `cargo run -p pydy-runtime --release --example viz_demo -- DIR [LINKS] [SECONDS]`.
//!
//! Writes DIR/states.svg, DIR/states.png, DIR/swing.gif, DIR/frame.png, DIR/viewer.html,
//! DIR/trajectory.csv and DIR/trajectory.json, and prints how long each took.

use pydy_runtime::Trajectory;
use pydy_runtime::viz::animate::{self, AnimationOptions};
use pydy_runtime::viz::html::{self, HtmlOptions};
use pydy_runtime::viz::plot::{self, PlotOptions};
use pydy_runtime::viz::{PointGeometry, ViewPlane, Visual, VizError};
use std::time::Instant;

/// q0 = 0.5 e^{-0.2t} sin t, qi = π/2 + a_i e^{-0.3t} cos(w_i t + i), u = q̇, 100 samples/s.
fn swing(links: usize, t_end: f64) -> Trajectory {
    let k = (t_end * 100.0) as usize + 1;
    let mut names: Vec<String> = (0..=links).map(|i| format!("q{i}")).collect();
    names.extend((0..=links).map(|i| format!("u{i}")));
    let (mut t, mut x) = (Vec::new(), Vec::new());
    for s in (0..k).map(|j| t_end * j as f64 / (k - 1) as f64) {
        let e = (-0.2 * s).exp();
        let mut q = vec![0.5 * e * s.sin()];
        let mut u = vec![0.5 * e * (s.cos() - 0.2 * s.sin())];
        for i in 1..=links {
            let (a, w, ph, d) = (
                0.4 + 0.1 * i as f64,
                1.5 + 0.7 * i as f64,
                i as f64,
                (-0.3 * s).exp(),
            );
            q.push(std::f64::consts::FRAC_PI_2 + a * d * (w * s + ph).cos());
            u.push(a * d * (-w * (w * s + ph).sin() - 0.3 * (w * s + ph).cos()));
        }
        t.push(s);
        x.push(q.into_iter().chain(u).collect());
    }
    Trajectory {
        names,
        nq: links + 1,
        t,
        x,
    }
}

fn main() -> Result<(), VizError> {
    let mut args = std::env::args().skip(1);
    let dir = std::path::PathBuf::from(args.next().unwrap_or_else(|| "viz-demo".into()));
    let links: usize = args
        .next()
        .map_or(5, |s| s.parse().expect("LINKS is a number"));
    let t_end: f64 = args
        .next()
        .map_or(10.0, |s| s.parse().expect("SECONDS is a number"));
    std::fs::create_dir_all(&dir).map_err(|source| VizError::Io {
        path: dir.clone(),
        source,
    })?;
    let traj = swing(links, t_end);
    // Points P0 (the cart, a box) .. Pn, P(i) = P(i-1) + 0.2 (cos qi, sin qi, 0), in the xy plane.
    let geometry = PointGeometry {
        visual: Visual {
            points: (0..=links).map(|i| format!("P{i}")).collect(),
            chains: vec![(0..=links).collect()],
            boxes: vec![0],
            view: Some(ViewPlane::Xy),
            ..Visual::default()
        },
        nq: Some(links + 1),
        positions: |x: &[f64], out: &mut [[f64; 3]]| {
            out[0] = [x[0], 0.0, 0.0];
            for i in 1..out.len() {
                let p = out[i - 1];
                out[i] = [p[0] + 0.2 * x[i].cos(), p[1] + 0.2 * x[i].sin(), 0.0];
            }
        },
    };
    let timed = |what: &str, f: &mut dyn FnMut() -> Result<(), VizError>| -> Result<(), VizError> {
        let start = Instant::now();
        f()?;
        println!("{what:<16} {:>8.1} ms", start.elapsed().as_secs_f64() * 1e3);
        Ok(())
    };
    timed("states.svg", &mut || {
        plot::write_state_plot(dir.join("states.svg"), &traj, &PlotOptions::default())
    })?;
    timed("states.png", &mut || {
        plot::write_state_plot(dir.join("states.png"), &traj, &PlotOptions::default())
    })?;
    timed("swing.gif", &mut || {
        animate::write_trajectory_gif(
            dir.join("swing.gif"),
            &traj,
            &geometry,
            &AnimationOptions::default(),
        )
        .map(|_| ())
    })?;
    timed("frame.png", &mut || {
        let scene = animate::animation_scene(&traj, &geometry, 30.0)?;
        animate::write_frame_png(
            dir.join("frame.png"),
            &scene,
            scene.frames.len() - 1,
            &AnimationOptions::default(),
        )
    })?;
    timed("viewer.html", &mut || {
        html::write_html(
            dir.join("viewer.html"),
            &traj,
            &geometry,
            &HtmlOptions::default(),
        )
    })?;
    timed("trajectory.csv", &mut || {
        traj.write_csv_file(dir.join("trajectory.csv"))
    })?;
    timed("trajectory.json", &mut || {
        traj.write_json_file(dir.join("trajectory.json"))
    })?;
    Ok(())
}
