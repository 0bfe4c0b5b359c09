//! One self-contained HTML page that plays a [`Scene`] in 3D and shows the state plots.
//!
//! Nothing is loaded from outside the file: the viewer's JavaScript (`viewer.js`, ~200 lines)
//! and the data (scene frames, bounds, plot layout) are inline, the plots are the SVG of
//! [`plot`](super::plot), and the scene is drawn on a `<canvas>`. Stable element ids, for users
//! and browser tests: `#play` (play/pause button), `#slider` (time slider), `#speed` (playback
//! speed select), `#time` (time readout), `#scene` (the canvas), `#plots` (the SVG's container).
//! `window.pydyViewer = { play(), pause(), seek(t), currentTime() }` drives it from scripts; the
//! space bar toggles play/pause. Playback stops at the end; Play then restarts from the start.
//!
//! The scene starts in the view of the GIF ([`Projection::of`](super::scene::Projection::of): the model's view plane, with its
//! grid and ground, or the oblique 3D view); dragging on the canvas rotates the camera (about
//! the picture's vertical axis for horizontal motion, its horizontal axis for vertical motion),
//! and a double click returns to the initial view. Off the view plane the grid gives way to a
//! triad of the inertial axes. The mouse wheel zooms (`pydyViewer.zoom(factor)` from
//! scripts). Shapes are drawn as their meshes (see [`mesh`](super::mesh)), far to near with
//! the back faces of closed meshes left out and the GIF's shading;
//! `pydyViewer.trianglesDrawn()` counts the triangles of the last picture.

use super::animate::frame_times;
use super::error::{VizError, write_all, write_atomically};
use super::plot::{PlotOptions, state_plot_svg};
use super::scene::{Scene, SceneGeometry};
use crate::Trajectory;
use serde_json::json;
use std::path::Path;

/// The viewer's script, inlined into every page.
const VIEWER_JS: &str = include_str!("viewer.js");

/// Most scene frames stored in a page; longer trajectories are resampled at 100 frames/s.
const MAX_FRAMES: usize = 4000;

/// Page title and sizes.
#[derive(Debug, Clone, PartialEq)]
pub struct HtmlOptions {
    /// Page title and heading.
    pub title: String,
    /// Canvas width in pixels.
    pub scene_width: u32,
    /// Canvas height in pixels.
    pub scene_height: u32,
    /// The state plot below the scene.
    pub plot: PlotOptions,
}

impl Default for HtmlOptions {
    /// "pydy-rs simulation", a 640 × 400 canvas and the default plot.
    fn default() -> Self {
        HtmlOptions {
            title: "pydy-rs simulation".into(),
            scene_width: 640,
            scene_height: 400,
            plot: PlotOptions::default(),
        }
    }
}

/// Writes the viewer page for `traj` drawn through `geometry` to `path`, atomically.
pub fn write_html(
    path: impl AsRef<Path>,
    traj: &Trajectory,
    geometry: &impl SceneGeometry,
    opts: &HtmlOptions,
) -> Result<(), VizError> {
    let path = path.as_ref();
    let page = html_page(traj, geometry, opts).map_err(|e| e.at(path))?;
    write_atomically(path, |w| write_all(w, page.as_bytes()))
}

/// The viewer page as a string.
pub fn html_page(
    traj: &Trajectory,
    geometry: &impl SceneGeometry,
    opts: &HtmlOptions,
) -> Result<String, VizError> {
    traj.validate()?;
    let scene = if traj.t.len() <= MAX_FRAMES {
        Scene::from_trajectory(geometry, traj)?
    } else {
        let times = frame_times(traj.t[0], traj.t[traj.t.len() - 1], 100.0);
        Scene::at_times(geometry, traj, &times)?
    };
    let (svg, layout) = state_plot_svg(traj, &opts.plot)?;
    let svg = match svg.find("<svg") {
        Some(i) => &svg[i..],
        None => svg.as_str(),
    };
    // Six significant-enough decimals keep the page small (micrometres, microseconds).
    let round = |v: f64| (v * 1e6).round() / 1e6;
    let b = scene.view_extent();
    let camera = scene.projection();
    let (vis, st) = (&scene.visual, scene.style);
    let data = json!({
        "t": scene.frames.iter().map(|f| round(f.t)).collect::<Vec<_>>(),
        "points": scene.frames.iter().map(|f| f.points.iter().flat_map(|p| p.map(round)).collect::<Vec<_>>()).collect::<Vec<_>>(),
        "orientations": scene.frames.iter().map(|f| f.orientations.iter().flat_map(|r| r.map(round)).collect::<Vec<_>>()).collect::<Vec<_>>(),
        "shapes": shapes_json(&scene),
        "names": vis.points,
        "chains": vis.chains,
        "boxes": vis.boxes,
        "view": vis.view.map(|v| v.name()),
        "camera": { "right": camera.right, "up": camera.up, "toward": camera.toward },
        "style": {
            "box_width": st.box_width,
            "box_height": st.box_height,
            "bob_radius": st.bob_radius,
        },
        "bounds": { "x_min": b.x_min, "x_max": b.x_max, "y_min": b.y_min, "y_max": b.y_max },
        "ground_y": scene.has_ground().then(|| scene.ground_y()),
        "plot": { "t_range": [layout.t_range.0, layout.t_range.1], "panels": layout.panels },
    });
    // Inside <script>, "</" could end the element early; JSON allows "<\/" for it.
    let data = data.to_string().replace("</", "<\\/");
    let title = escape_html(&opts.title);
    let (w, h) = (opts.scene_width, opts.scene_height);
    let t_end = traj.t[traj.t.len() - 1] - traj.t[0];
    Ok(format!(
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{title}</title>
<style>
body {{ font-family: system-ui, sans-serif; margin: 1.5em auto; max-width: 960px; padding: 0 1em; color: #222; }}
h1 {{ font-size: 1.4em; }}
#scene {{ border: 1px solid #ccc; display: block; max-width: 100%; height: auto; }}
.controls {{ display: flex; align-items: center; gap: 0.8em; margin: 0.6em 0 1.4em; flex-wrap: wrap; }}
#slider {{ flex: 1; min-width: 200px; }}
#play {{ min-width: 5em; }}
#time {{ font-variant-numeric: tabular-nums; min-width: 7em; }}
#plots svg {{ max-width: 100%; height: auto; }}
</style>
</head>
<body>
<h1>{title}</h1>
<canvas id="scene" width="{w}" height="{h}"></canvas>
<div class="controls">
<button id="play" type="button">Play</button>
<input id="slider" type="range" min="0" max="1000" step="1" value="0" aria-label="time">
<span id="time">t = 0.00 s</span>
<label>Speed <select id="speed">
<option value="0.1">0.1×</option><option value="0.25">0.25×</option><option value="0.5">0.5×</option>
<option value="1" selected>1×</option><option value="2">2×</option><option value="4">4×</option>
</select></label>
</div>
<p>Simulated {t_end:.2} s, {frames} frames. Times in seconds, lengths in metres.</p>
<div id="plots">
{svg}
</div>
<script id="pydy-data" type="application/json">{data}</script>
<script>
{VIEWER_JS}</script>
</body>
</html>
"#,
        frames = scene.frames.len(),
    ))
}

/// The shapes as meshes for the viewer: point and frame indices, colour, whether closed,
/// vertices (frame axes, relative to the point) and triangles, flat.
fn shapes_json(scene: &Scene) -> serde_json::Value {
    let round = |v: f64| (v * 1e6).round() / 1e6;
    let shapes: Vec<serde_json::Value> = scene
        .visual
        .shapes
        .iter()
        .zip(&scene.meshes)
        .map(|(s, m)| {
            let [r, g, b] = s.color;
            json!({
                "kind": s.kind.name(),
                "point": s.point,
                "frame": s.frame,
                "color": [r, g, b],
                "closed": m.closed,
                "radius": m.radius(),
                "vertices": m.vertices.iter().flat_map(|v| v.map(round)).collect::<Vec<_>>(),
                "triangles": m.triangles.iter().flatten().collect::<Vec<_>>(),
            })
        })
        .collect();
    serde_json::Value::Array(shapes)
}

/// Escapes text for HTML element content and attribute values.
fn escape_html(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
