//! Pictures of any model (issue 20), through the binary:
//!
//! * `report` on every shipped model (general and shorthand) and on the test models without
//!   `[visual]`: exit 0, the page and its pictures written, numbers printed as a person
//!   writes them (no `-0.000000`, no `0.000000e0`), the equations folded when large (the
//!   page stays small, the full text in `equations.txt`);
//! * the bicycle's report has its eigenvalue sweep against `v` with the benchmark's stable
//!   range (Meijaard et al. 2007: weave speed 4.29 m/s, capsize speed 6.02 m/s);
//! * models without `[visual]` animate (frames that change over time) and write the viewer
//!   with every declared point.

mod common;

use std::path::{Path, PathBuf};

fn shipped() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    out.sort();
    out
}

fn without_visual() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/models");
    [
        "no_visual_double_pendulum_3d.toml",
        "no_visual_free_flyer.toml",
    ]
    .iter()
    .map(|f| dir.join(f))
    .collect()
}

/// Runs `report` on `m` into a fresh directory and checks the page; returns the page.
fn report(m: &Path) -> (common::Scratch, String) {
    let dir = common::Scratch::new("pictures-report");
    let out = dir.path().join("r");
    let r = common::run(
        &["report", m.to_str().unwrap(), "-o", out.to_str().unwrap()],
        "",
    );
    assert_eq!(r.code, 0, "{}: {}", m.display(), r.stderr);
    let page = std::fs::read_to_string(out.join("index.html")).unwrap();
    for bad in ["-0.000000", "0.000000e0", "e0<", "NaN"] {
        assert!(!page.contains(bad), "{}: the page shows {bad}", m.display());
    }
    assert!(
        page.len() < 400_000,
        "{}: page of {} bytes (equations not folded?)",
        m.display(),
        page.len()
    );
    assert!(out.join("open_loop.gif").is_file(), "{}", m.display());
    assert!(out.join("open_loop.html").is_file(), "{}", m.display());
    let eqs = std::fs::read_to_string(out.join("equations.txt")).unwrap();
    assert!(eqs.starts_with("M[0,0] = "), "{}", m.display());
    (dir, page)
}

#[test]
fn report_on_every_shipped_model_and_without_visual() {
    let mut all = shipped();
    assert!(all.len() >= 20, "{all:?}");
    all.extend(without_visual());
    for m in &all {
        report(m);
    }
}

/// The bicycle's page: the equations (370 kB in full since the direction cosines go through
/// the frames' common ancestor; 1.5 MB before) folded, with the counts and the link;
/// the sweep drawn (`sweep.svg`, an SVG with the shaded stable range) and the stable range
/// listed with the benchmark's ends (Meijaard et al. 2007, Table 2: weave speed 4.292 m/s,
/// capsize speed 6.024 m/s; the sweep's ends are refined by bisection, and the page prints
/// six significant digits).
#[test]
fn bicycle_report_folds_the_equations_and_sweeps_the_speed() {
    let m = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/whipple_bicycle.toml");
    let (dir, page) = report(&m);
    let out = dir.path().join("r");
    assert!(page.contains("The equations are large"), "not folded");
    assert!(page.contains("distinct operations"));
    // The full text is beside the page, not in it: many times the page's size (7 kB).
    let full = std::fs::metadata(out.join("equations.txt")).unwrap().len();
    assert!(
        full > 100_000 && full > 20 * page.len() as u64,
        "{full} bytes"
    );
    let svg = std::fs::read_to_string(out.join("sweep.svg")).unwrap();
    assert!(svg.contains("<svg"));
    assert!(page.contains("Eigenvalues against v"), "no sweep section");
    let start = page.find("stable for ").expect("a stable range") + "stable for ".len();
    let text = &page[start..start + 60];
    let nums: Vec<f64> = text
        .split(|c: char| !(c.is_ascii_digit() || c == '.'))
        .filter_map(|s| s.parse().ok())
        .collect();
    assert!(nums.len() >= 2, "{text}");
    assert!((nums[0] - 4.292).abs() < 2e-3, "weave speed {text}");
    assert!((nums[1] - 6.024).abs() < 2e-3, "capsize speed {text}");
}

/// Decodes a GIF's frames (composited RGBA).
fn gif_frames(path: &Path) -> Vec<Vec<u8>> {
    let mut d = gif::DecodeOptions::new();
    d.set_color_output(gif::ColorOutput::RGBA);
    let mut d = d.read_info(std::fs::File::open(path).unwrap()).unwrap();
    let w = d.width() as usize;
    let mut canvas = vec![0u8; 4 * w * d.height() as usize];
    let mut out = Vec::new();
    while let Some(f) = d.read_next_frame().unwrap() {
        let (fl, ft, fw) = (f.left as usize, f.top as usize, f.width as usize);
        for (k, px) in f.buffer.chunks_exact(4).enumerate() {
            if px[3] != 0 {
                let (x, y) = (fl + k % fw, ft + k / fw);
                canvas[4 * (y * w + x)..][..4].copy_from_slice(px);
            }
        }
        out.push(canvas.clone());
    }
    out
}

/// A model without `[visual]` animates (the default drawing moves: most frames differ) and
/// its viewer names every declared point.
#[test]
fn models_without_visual_animate_and_view() {
    for m in without_visual() {
        let dir = common::Scratch::new("pictures-sim");
        let gif = dir.path().join("a.gif");
        let html = dir.path().join("a.html");
        let r = common::run(
            &[
                "simulate",
                m.to_str().unwrap(),
                "--animate",
                gif.to_str().unwrap(),
                "--html",
                html.to_str().unwrap(),
            ],
            "",
        );
        assert_eq!(r.code, 0, "{}: {}", m.display(), r.stderr);
        let frames = gif_frames(&gif);
        assert_eq!(frames.len(), 91, "3 s at 30 frames/s, plus the last");
        let distinct: std::collections::HashSet<&Vec<u8>> = frames.iter().collect();
        assert!(
            distinct.len() > 80,
            "{}: {} distinct frames",
            m.display(),
            distinct.len()
        );
        let page = std::fs::read_to_string(&html).unwrap();
        let text = std::fs::read_to_string(&m).unwrap();
        // The declared points: the `name` line of each `[[points]]` table.
        let lines: Vec<&str> = text.lines().collect();
        let points: Vec<&str> = lines
            .windows(2)
            .filter(|w| w[0].trim() == "[[points]]" && w[1].starts_with("name = \""))
            .map(|w| &w[1][8..w[1].len() - 1])
            .collect();
        assert!(points.len() >= 2, "{}: {points:?}", m.display());
        for name in points {
            assert!(
                page.contains(&format!("\"{name}\"")),
                "{}: {name} not drawn",
                m.display()
            );
        }
    }
}

/// The bicycle's animation (shapes): 301 frames for 10 s, frames differ as it falls, and
/// two runs write the same bytes.
#[test]
fn bicycle_animation_is_deterministic() {
    let m = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/whipple_bicycle.toml");
    let dir = common::Scratch::new("pictures-bike");
    let (a, b) = (dir.path().join("a.gif"), dir.path().join("b.gif"));
    for p in [&a, &b] {
        let r = common::run(
            &[
                "simulate",
                m.to_str().unwrap(),
                "--t-end",
                "10",
                "--animate",
                p.to_str().unwrap(),
            ],
            "",
        );
        assert_eq!(r.code, 0, "{}", r.stderr);
    }
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    let frames = gif_frames(&a);
    assert_eq!(frames.len(), 301);
    assert_ne!(frames[0], frames[300]);
}
