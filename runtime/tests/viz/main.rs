//! Tests of `pydy_runtime::viz`: every output format is rendered from a synthetic trajectory
//! and decoded or parsed back; the HTML viewer is exercised in headless Chromium when present.
#![cfg(feature = "viz")]

use pydy_runtime::Trajectory;
use pydy_runtime::viz::animate::{self, AnimationOptions};
use pydy_runtime::viz::html::{self, HtmlOptions};
use pydy_runtime::viz::plot::{self, PlotOptions};
use pydy_runtime::viz::{Projection, Scene, ViewPlane, Visual, VizError};
use std::f64::consts::FRAC_PI_2;
use std::path::PathBuf;

#[path = "../viz_models/mod.rs"]
mod models;
use models::{LENGTHS, cart, damped_swing, spinning_top, top_trajectory};

/// A fresh output directory under cargo's target tmp dir (kept for inspection).
fn out_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("viz")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Decodes a PNG file into (width, height, RGB(A) bytes).
fn decode_png(path: &std::path::Path) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

/// Proves the state plot writes a valid PNG of the requested size with more than a couple of
/// colours (lines and text drawn, not a blank canvas), and an SVG that parses as XML and has
/// both panel captions and every legend entry as text.
#[test]
fn state_plot_png_and_svg() {
    let traj = damped_swing(4.0, 401);
    let dir = out_dir("plot");
    let opts = PlotOptions::default();
    let png_path = dir.join("states.png");
    plot::write_state_plot(&png_path, &traj, &opts).unwrap();
    let (w, h, rgb) = decode_png(&png_path);
    assert_eq!((w, h), (opts.width, opts.height));
    let colours: std::collections::HashSet<&[u8]> = rgb.chunks(3).collect();
    assert!(
        colours.len() > 20,
        "only {} colours: nothing drawn?",
        colours.len()
    );

    let svg_path = dir.join("states.svg");
    plot::write_state_plot(&svg_path, &traj, &opts).unwrap();
    let text = std::fs::read_to_string(&svg_path).unwrap();
    let doc = roxmltree::Document::parse(&text).expect("SVG parses as XML");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    let texts: Vec<&str> = doc.descendants().filter_map(|n| n.text()).collect();
    for needle in [
        "Generalized coordinates",
        "Generalized speeds",
        "Time [s]",
        "q0",
        "q2",
        "u0",
        "u2",
    ] {
        assert!(
            texts.iter().any(|t| t.contains(needle)),
            "SVG lacks text {needle:?}"
        );
    }
}

/// Proves the GIF has ceil(T · 30) + 1 frames of the requested size and that its delays add up
/// to the simulated time (30 frames per second of simulated time, exactly on average), and that
/// the pendulum moves (frames differ).
#[test]
fn gif_frame_count_size_and_timing() {
    let t_end = 2.5;
    let traj = damped_swing(t_end, 251);
    let dir = out_dir("gif");
    let path = dir.join("swing.gif");
    let opts = AnimationOptions::default();
    let frames = animate::write_trajectory_gif(&path, &traj, &cart(&LENGTHS), &opts).unwrap();
    let expected = (t_end * 30.0_f64).ceil() as usize + 1;
    assert_eq!(frames, expected);

    // Decode and composite: frames after the first are changed rectangles over the previous.
    let mut decoder = gif::DecodeOptions::new();
    decoder.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = decoder
        .read_info(std::fs::File::open(&path).unwrap())
        .unwrap();
    let (w, h) = (decoder.width() as usize, decoder.height() as usize);
    assert_eq!((w as u32, h as u32), (opts.width, opts.height));
    let mut canvas = vec![0u8; 4 * w * h];
    let (mut count, mut delays, mut distinct) =
        (0usize, Vec::new(), std::collections::HashSet::new());
    while let Some(frame) = decoder.read_next_frame().unwrap() {
        if count == 0 {
            assert_eq!(
                (frame.width as usize, frame.height as usize),
                (w, h),
                "first frame is whole"
            );
        }
        for y in 0..frame.height as usize {
            for x in 0..frame.width as usize {
                let s = 4 * (y * frame.width as usize + x);
                if frame.buffer[s + 3] != 0 {
                    let d = 4 * ((y + frame.top as usize) * w + x + frame.left as usize);
                    canvas[d..d + 4].copy_from_slice(&frame.buffer[s..s + 4]);
                }
            }
        }
        count += 1;
        delays.push(frame.delay as u32);
        distinct.insert(canvas.clone());
    }
    assert_eq!(count, expected);
    // All but the last frame's delay span the simulated time, in hundredths of a second.
    let shown: u32 = delays[..count - 1].iter().sum();
    assert_eq!(shown, (t_end * 100.0).round() as u32);
    assert!(delays.iter().all(|&d| d == 3 || d == 4), "{delays:?}");
    assert!(
        distinct.len() > count / 2,
        "frames should differ as the pendulum swings"
    );
    // The composited last frame is the rendered last frame, up to palette rounding.
    let scene = animate::animation_scene(&traj, &cart(&LENGTHS), 30.0).unwrap();
    let rgb = animate::render_frame_rgb(&scene, count - 1, &opts).unwrap();
    let diff: u64 = rgb
        .chunks(3)
        .zip(canvas.chunks(4))
        .map(|(a, b)| {
            (0..3)
                .map(|c| (a[c] as i64 - b[c] as i64).unsigned_abs())
                .sum::<u64>()
        })
        .sum();
    let mean = diff as f64 / (3 * w * h) as f64;
    assert!(
        mean < 2.0,
        "GIF differs from the rendering by {mean} per channel on average"
    );
}

/// Proves a single frame renders to a PNG of the configured (non-default) size, and that the
/// equal-aspect fitting keeps every bob inside the picture: the bob colour appears in the frame.
#[test]
fn single_frame_png() {
    let traj = damped_swing(3.0, 301);
    let dir = out_dir("frame");
    let scene = Scene::from_trajectory(&cart(&LENGTHS), &traj).unwrap();
    let opts = AnimationOptions {
        width: 640,
        height: 400,
        ..AnimationOptions::default()
    };
    let path = dir.join("frame.png");
    animate::write_frame_png(&path, &scene, 0, &opts).unwrap();
    let (w, h, rgb) = decode_png(&path);
    assert_eq!((w, h), (640, 400));
    let bob = rgb.chunks(3).filter(|p| p == &[0xd6, 0x27, 0x28]).count();
    assert!(bob > 100, "bobs not drawn ({bob} pixels)");
    // Asking for a frame beyond the scene is an error, not a panic.
    assert!(animate::render_frame_rgb(&scene, scene.frames.len(), &opts).is_err());
}

/// Proves a scene stores the geometry's positions per frame (the cart pendulum's points:
/// upright links stack vertically above the cart), sizes its shapes by the chain's length,
/// rejects a trajectory with the wrong number of coordinates and a visual naming an unknown
/// point, and that every projection is orthonormal and right-handed (right × up = toward).
#[test]
fn scene_positions_sizes_and_projections() {
    let traj = Trajectory {
        names: ["q0", "q1", "q2", "u0", "u1", "u2"]
            .map(String::from)
            .to_vec(),
        nq: 3,
        t: vec![0.0],
        x: vec![vec![0.5, FRAC_PI_2, 0.0, 0.0, 0.0, 0.0]],
    };
    let scene = Scene::from_trajectory(&cart(&[1.0, 2.0]), &traj).unwrap();
    let expect = [[0.5, 0.0, 0.0], [0.5, 1.0, 0.0], [2.5, 1.0, 0.0]];
    for (p, e) in scene.frames[0].points.iter().zip(expect) {
        assert!(
            (0..3).all(|c| (p[c] - e[c]).abs() < 1e-12),
            "{p:?} vs {e:?}"
        );
    }
    // Characteristic length 1 + 2 = 3: box 0.9 wide, bobs of radius 0.105.
    assert!((scene.style.box_width - 0.9).abs() < 1e-12);
    assert!((scene.style.bob_radius - 0.105).abs() < 1e-12);
    assert!(scene.has_ground());
    // Wrong number of coordinates for the geometry is a typed error.
    let err = Scene::from_trajectory(&cart(&[1.0]), &damped_swing(1.0, 11)).unwrap_err();
    assert!(matches!(err, VizError::Scene(_)), "{err}");
    let err = Visual::from_names(&["A"], &[vec!["A", "B"]], &[], None).unwrap_err();
    assert!(err.to_string().contains("\"B\""), "{err}");
    assert!(ViewPlane::parse("zx").is_err());
    for view in [
        None,
        Some(ViewPlane::Xy),
        Some(ViewPlane::Xz),
        Some(ViewPlane::Yz),
    ] {
        let p = Projection::of(view);
        let dot = |a: [f64; 3], b: [f64; 3]| (0..3).map(|i| a[i] * b[i]).sum::<f64>();
        let cross = |a: [f64; 3], b: [f64; 3]| {
            [
                a[1] * b[2] - a[2] * b[1],
                a[2] * b[0] - a[0] * b[2],
                a[0] * b[1] - a[1] * b[0],
            ]
        };
        // Tolerance: a few roundings of sines and cosines.
        assert!((dot(p.right, p.right) - 1.0).abs() < 1e-12, "{view:?}");
        assert!((dot(p.up, p.up) - 1.0).abs() < 1e-12, "{view:?}");
        assert!(dot(p.right, p.up).abs() < 1e-12, "{view:?}");
        let c = cross(p.right, p.up);
        assert!(
            (0..3).all(|i| (c[i] - p.toward[i]).abs() < 1e-12),
            "{view:?}"
        );
    }
}

/// Proves the GIF's bytes are identical across two runs of the same animation.
#[test]
fn gif_bytes_are_deterministic() {
    let traj = damped_swing(2.0, 201);
    let dir = out_dir("gif-determinism");
    let opts = AnimationOptions::default();
    let (a, b) = (dir.join("a.gif"), dir.join("b.gif"));
    animate::write_trajectory_gif(&a, &traj, &cart(&LENGTHS), &opts).unwrap();
    animate::write_trajectory_gif(&b, &traj, &cart(&LENGTHS), &opts).unwrap();
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
}

/// Proves a 3D model (the spinning top, no view plane) animates: the GIF decodes with
/// ceil(T · 30) + 1 frames, its first frame shows the bobs' colour and the links' colour, and a
/// later frame differs (the top spins); the viewer page stores three coordinates per point.
#[test]
fn three_d_model_renders_in_gif_and_html() {
    let traj = top_trajectory(2.0, 101);
    let dir = out_dir("top");
    let path = dir.join("top.gif");
    let opts = AnimationOptions::default();
    let frames = animate::write_trajectory_gif(&path, &traj, &spinning_top(), &opts).unwrap();
    assert_eq!(frames, 61);
    let mut decoder = gif::DecodeOptions::new();
    decoder.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = decoder
        .read_info(std::fs::File::open(&path).unwrap())
        .unwrap();
    let first = decoder.read_next_frame().unwrap().unwrap().buffer.to_vec();
    let count = |px: [u8; 3]| first.chunks(4).filter(|p| p[..3] == px).count();
    assert!(count([0xd6, 0x27, 0x28]) > 50, "no bobs drawn");
    let dark = first
        .chunks(4)
        .filter(|p| p[..3].iter().all(|&c| c < 70))
        .count();
    assert!(dark > 30, "no links drawn");
    let mut n = 1;
    let mut changed = false;
    while let Some(f) = decoder.read_next_frame().unwrap() {
        n += 1;
        changed |= f.width > 1;
    }
    assert_eq!(n, 61);
    assert!(changed, "every frame after the first is empty");
    let scene = animate::animation_scene(&traj, &spinning_top(), 30.0).unwrap();
    animate::write_frame_png(dir.join("top.png"), &scene, 20, &opts).unwrap();

    let page = html::html_page(&traj, &spinning_top(), &HtmlOptions::default()).unwrap();
    let data = page_data(&page);
    assert_eq!(data["points"][0].as_array().unwrap().len(), 3 * 4);
    assert!(data["view"].is_null());
    std::fs::write(dir.join("top.html"), page).unwrap();
}

/// The inline JSON data of a viewer page.
fn page_data(page: &str) -> serde_json::Value {
    let start = page
        .find("<script id=\"pydy-data\" type=\"application/json\">")
        .unwrap();
    let json = &page[start..];
    let json = &json[json.find('>').unwrap() + 1..json.find("</script>").unwrap()];
    serde_json::from_str(json).unwrap()
}

/// Proves the frame times are t0 + k/30 then t_end: ceil(T·30) + 1 of them.
#[test]
fn frame_times_cover_the_span() {
    let times = animate::frame_times(0.0, 10.0, 30.0);
    assert_eq!(times.len(), 301);
    assert_eq!(*times.last().unwrap(), 10.0);
    let times = animate::frame_times(0.0, 1.01, 30.0);
    assert_eq!(times.len(), 32);
    assert!((times[30] - 1.0).abs() < 1e-12 && times[31] == 1.01);
    assert_eq!(animate::frame_times(2.0, 2.0, 30.0), vec![2.0]);
}

/// Proves linear interpolation of the state, clamped outside the span.
#[test]
fn state_at_interpolates() {
    let traj = Trajectory {
        names: vec!["q0".into(), "u0".into()],
        nq: 1,
        t: vec![0.0, 1.0, 3.0],
        x: vec![vec![0.0, 1.0], vec![1.0, 1.0], vec![5.0, 3.0]],
    };
    assert_eq!(traj.state_at(-1.0), vec![0.0, 1.0]);
    assert_eq!(traj.state_at(0.5), vec![0.5, 1.0]);
    assert_eq!(traj.state_at(2.0), vec![3.0, 2.0]);
    assert_eq!(traj.state_at(9.0), vec![5.0, 3.0]);
}

/// Proves the CSV has a header and one row per sample that reads back to the same numbers, and
/// the JSON has names, t and x of the right shapes.
#[test]
fn csv_and_json_writers() {
    let traj = damped_swing(1.0, 101);
    let dir = out_dir("io");
    traj.write_csv_file(dir.join("t.csv")).unwrap();
    let csv = std::fs::read_to_string(dir.join("t.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next().unwrap(), "t,q0,q1,q2,u0,u1,u2");
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 101);
    assert_eq!(rows[37][0], traj.t[37]);
    assert_eq!(&rows[37][1..], &traj.x[37][..]);

    traj.write_json_file(dir.join("t.json")).unwrap();
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("t.json")).unwrap()).unwrap();
    assert_eq!(v["names"].as_array().unwrap().len(), 6);
    assert_eq!(v["t"].as_array().unwrap().len(), 101);
    assert_eq!(v["x"][100].as_array().unwrap().len(), 6);
    assert_eq!(v["x"][5][2].as_f64().unwrap(), traj.x[5][2]);
}

/// Proves failures are typed errors naming the path and leave no file (or temporary) behind:
/// a bad extension, a missing directory, and an invalid (non-finite) trajectory.
#[test]
fn errors_name_the_path_and_leave_nothing() {
    let traj = damped_swing(1.0, 11);
    let dir = out_dir("errors");
    let bad = dir.join("plot.jpg");
    let err = plot::write_state_plot(&bad, &traj, &PlotOptions::default()).unwrap_err();
    assert!(
        matches!(err, VizError::Format { .. }) && err.to_string().contains("plot.jpg"),
        "{err}"
    );

    let missing = dir.join("no/such/dir/plot.svg");
    let err = plot::write_state_plot(&missing, &traj, &PlotOptions::default()).unwrap_err();
    assert!(
        matches!(err, VizError::Io { .. }) && err.to_string().contains("plot.svg"),
        "{err}"
    );

    let mut broken = traj.clone();
    broken.x[3][1] = f64::NAN;
    let err = animate::write_trajectory_gif(
        dir.join("a.gif"),
        &broken,
        &cart(&LENGTHS),
        &AnimationOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(err, VizError::Trajectory(_)), "{err}");
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "files left behind"
    );
}

mod viewer;
