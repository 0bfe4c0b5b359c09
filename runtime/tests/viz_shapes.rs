//! Shapes in pictures: a torus wheel rendered to PNG and GIF frames and decoded back, pixel
//! by pixel, and the HTML viewer's data.
#![cfg(feature = "viz")]

use pydy_runtime::Trajectory;
use pydy_runtime::viz::Scene;
use pydy_runtime::viz::animate::{self, AnimationOptions};
use pydy_runtime::viz::html::{self, HtmlOptions};
use std::path::PathBuf;

#[path = "viz_models/mod.rs"]
#[allow(dead_code)]
mod models;
use models::{WHEEL_COLOUR, torus_wheel};

fn out_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("viz_shapes")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The wheel turning about the vertical by a quarter turn over 2 s.
fn turning(t_end: f64, k: usize) -> Trajectory {
    let t: Vec<f64> = (0..k).map(|i| t_end * i as f64 / (k - 1) as f64).collect();
    Trajectory {
        names: vec!["psi".into(), "u".into()],
        nq: 1,
        x: t.iter()
            .map(|&s| vec![std::f64::consts::FRAC_PI_4 * s, 0.785])
            .collect(),
        t,
    }
}

/// Whether an RGB pixel has the wheel's hue (shaded: any brightness of magenta).
fn is_wheel(p: &[u8]) -> bool {
    let (r, g, b) = (p[0] as i32, p[1] as i32, p[2] as i32);
    r > 60 && b > 60 && (r - b).abs() < 40 && g * 2 < r.min(b)
}

/// The bounding box `(x0, y0, x1, y1)` and count of the wheel's pixels in an RGB image.
fn wheel_pixels(rgb: &[u8], w: usize) -> (usize, usize, usize, usize, usize) {
    let (mut x0, mut y0, mut x1, mut y1, mut n) = (usize::MAX, usize::MAX, 0, 0, 0);
    for (i, p) in rgb.chunks_exact(3).enumerate() {
        if is_wheel(p) {
            let (x, y) = (i % w, i / w);
            (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
            n += 1;
        }
    }
    (x0, y0, x1, y1, n)
}

/// A wheel drawn as a torus, seen along its axis, is a ring and not a dot: its pixels span a
/// near-square box at least 80 pixels across (the 0.6 m wheel in the fitted view), they are
/// a thin band (under a third of the box's area; a filled disc would be ~79 %), and the
/// middle of the box (the hole, radius 0.26 m) has none of them.
#[test]
fn torus_wheel_is_a_ring_not_a_dot() {
    let traj = turning(2.0, 21);
    let geometry = torus_wheel(Some("xz"));
    let scene = Scene::at_times(&geometry, &traj, &[0.0]).unwrap();
    let opts = AnimationOptions::default();
    let rgb = animate::render_frame_rgb(&scene, 0, &opts).unwrap();
    let w = opts.width as usize;
    let (x0, y0, x1, y1, n) = wheel_pixels(&rgb, w);
    let (bw, bh) = (x1 - x0 + 1, y1 - y0 + 1);
    assert!(bw >= 80 && bh >= 80, "ring box {bw} × {bh}");
    assert!(
        (bw as f64 / bh as f64 - 1.0).abs() < 0.08,
        "round: {bw} × {bh}"
    );
    assert!(n < bw * bh / 3, "a band, not a disc: {n} of {}", bw * bh);
    let (cx, cy) = ((x0 + x1) / 2, (y0 + y1) / 2);
    let hole = bw / 4;
    for y in cy - hole..=cy + hole {
        for x in cx - hole..=cx + hole {
            let i = 3 * (y * w + x);
            assert!(
                !is_wheel(&rgb[i..i + 3]),
                "wheel colour in the hole at ({x}, {y})"
            );
        }
    }
    // On the ring: the left- and rightmost columns of the box at mid height.
    let ring_at = |x: usize| (cy - 3..=cy + 3).any(|y| is_wheel(&rgb[3 * (y * w + x)..][..3]));
    assert!(ring_at(x0) && ring_at(x1));
}

/// Decodes a GIF into its composited RGB frames.
fn gif_frames(path: &std::path::Path) -> (usize, Vec<Vec<u8>>) {
    let mut d = gif::DecodeOptions::new();
    d.set_color_output(gif::ColorOutput::RGBA);
    let mut d = d.read_info(std::fs::File::open(path).unwrap()).unwrap();
    let (w, h) = (d.width() as usize, d.height() as usize);
    let mut canvas = vec![0u8; 4 * w * h];
    let mut out = Vec::new();
    while let Some(f) = d.read_next_frame().unwrap() {
        let (fl, ft, fw) = (f.left as usize, f.top as usize, f.width as usize);
        for (k, px) in f.buffer.chunks_exact(4).enumerate() {
            if px[3] == 0 {
                continue;
            }
            let (x, y) = (fl + k % fw, ft + k / fw);
            canvas[4 * (y * w + x)..][..4].copy_from_slice(px);
        }
        out.push(
            canvas
                .chunks_exact(4)
                .flat_map(|p| [p[0], p[1], p[2]])
                .collect(),
        );
    }
    (w, out)
}

/// In the GIF, the turning wheel: the first frame shows the ring (box at least 80 pixels
/// wide and tall, hole empty); as it turns a quarter turn about the vertical, the ring
/// narrows to an edge-on band (the last frame's box is less than half as wide as tall); the
/// frames differ from each other; and two runs write the same bytes.
#[test]
fn gif_of_a_turning_torus_changes_and_is_deterministic() {
    let dir = out_dir("gif");
    let traj = turning(2.0, 41);
    let opts = AnimationOptions::default();
    let (a, b) = (dir.join("a.gif"), dir.join("b.gif"));
    let n = animate::write_trajectory_gif(&a, &traj, &torus_wheel(Some("xz")), &opts).unwrap();
    animate::write_trajectory_gif(&b, &traj, &torus_wheel(Some("xz")), &opts).unwrap();
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    let (w, frames) = gif_frames(&a);
    assert_eq!(frames.len(), n);
    let (x0, y0, x1, y1, _) = wheel_pixels(&frames[0], w);
    assert!(
        x1 - x0 >= 80 && y1 - y0 >= 80,
        "first frame ring {x0}..{x1} × {y0}..{y1}"
    );
    let (cx, cy) = ((x0 + x1) / 2, (y0 + y1) / 2);
    assert!(!is_wheel(&frames[0][3 * (cy * w + cx)..][..3]), "hole");
    let (lx0, ly0, lx1, ly1, _) = wheel_pixels(frames.last().unwrap(), w);
    assert!(
        2 * (lx1 - lx0) < ly1 - ly0,
        "edge-on at the end: {} × {}",
        lx1 - lx0,
        ly1 - ly0
    );
    let distinct: std::collections::HashSet<&Vec<u8>> = frames.iter().collect();
    assert!(
        distinct.len() > frames.len() / 2,
        "{} distinct of {}",
        distinct.len(),
        frames.len()
    );
}

/// In the oblique 3D view (no view plane) the torus is drawn too (as an ellipse seen from
/// above the horizon): its pixels are there and the centre of their box is not.
#[test]
fn torus_in_the_oblique_view() {
    let traj = turning(2.0, 21);
    let scene = Scene::at_times(&torus_wheel(None), &traj, &[1.0]).unwrap();
    let opts = AnimationOptions::default();
    let rgb = animate::render_frame_rgb(&scene, 0, &opts).unwrap();
    let (x0, y0, x1, y1, n) = wheel_pixels(&rgb, opts.width as usize);
    assert!(n > 300, "{n} wheel pixels");
    let (cx, cy) = ((x0 + x1) / 2, (y0 + y1) / 2);
    let w = opts.width as usize;
    assert!(!is_wheel(&rgb[3 * (cy * w + cx)..][..3]));
}

/// The viewer page carries the shape's mesh (a closed torus of 48 × 12 cells, its colour,
/// point and frame) and the frame's orientation at every sample.
#[test]
fn html_page_has_the_shape_meshes() {
    let traj = turning(2.0, 21);
    let page = html::html_page(&traj, &torus_wheel(None), &HtmlOptions::default()).unwrap();
    let start = page
        .find("<script id=\"pydy-data\" type=\"application/json\">")
        .unwrap();
    let json = &page[start..];
    let json = &json[json.find('>').unwrap() + 1..json.find("</script>").unwrap()];
    let data: serde_json::Value = serde_json::from_str(json).unwrap();
    let shapes = data["shapes"].as_array().unwrap();
    assert_eq!(shapes.len(), 1);
    let s = &shapes[0];
    assert_eq!(s["kind"], "torus");
    assert_eq!(s["closed"], true);
    assert_eq!(s["point"], 1);
    assert_eq!(s["frame"], 0);
    assert_eq!(s["color"], serde_json::json!(WHEEL_COLOUR));
    assert_eq!(s["vertices"].as_array().unwrap().len(), 3 * 48 * 12);
    assert_eq!(s["triangles"].as_array().unwrap().len(), 3 * 2 * 48 * 12);
    let rots = data["orientations"].as_array().unwrap();
    assert_eq!(rots.len(), 21);
    assert_eq!(rots[0].as_array().unwrap().len(), 9);
}
