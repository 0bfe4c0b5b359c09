//! End to end through the binary: `pydy-gen simulate --links 5 --lqr` with every output flag,
//! `lqr`, `report`, and quiet piped output. Each output file is opened the way its consumer
//! would open it (PNG and GIF decoders, an XML parser for SVG) and checked.

mod common;

use std::path::Path;
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_pydy-gen"))
}

fn run_ok(args: &[&str]) -> std::process::Output {
    let out = bin().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "pydy-gen {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn png_size(path: &Path) -> (u32, u32) {
    let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let reader = dec.read_info().unwrap();
    let info = reader.info();
    (info.width, info.height)
}

fn gif_frames(path: &Path) -> (usize, u16, u16) {
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut dec = opts.read_info(std::fs::File::open(path).unwrap()).unwrap();
    let (w, h) = (dec.width(), dec.height());
    let mut n = 0;
    while dec.read_next_frame().unwrap().is_some() {
        n += 1;
    }
    (n, w, h)
}

#[test]
fn simulate_lqr_writes_every_output() {
    let dir = tempfile::tempdir().unwrap();
    let p = |f: &str| dir.path().join(f).to_string_lossy().into_owned();
    let out = run_ok(&[
        "simulate",
        "--links",
        "5",
        "--lqr",
        "--json",
        &p("run.json"),
        "--csv",
        &p("run.csv"),
        "--plot",
        &p("states.png"),
        "--animate",
        &p("anim.gif"),
        "--html",
        &p("view.html"),
    ]);
    // Piped stdout and stderr: no progress bars or spinners (no terminal control codes).
    assert!(!String::from_utf8_lossy(&out.stderr).contains('\u{1b}'));
    assert!(!String::from_utf8_lossy(&out.stdout).contains('\u{1b}'));

    // JSON: 1000 rows of 12 finite values, the gain, the stats, and a balanced final state.
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(p("run.json")).unwrap()).unwrap();
    let x = v["x"].as_array().unwrap();
    assert_eq!(x.len(), 1000);
    assert_eq!(v["t"].as_array().unwrap().len(), 1000);
    assert_eq!(v["names"].as_array().unwrap().len(), 12);
    assert_eq!(v["gain"].as_array().unwrap().len(), 12);
    assert!(v["stats"]["rhs_evals"].as_u64().unwrap() > 0);
    for row in x {
        let row = row.as_array().unwrap();
        assert_eq!(row.len(), 12);
        assert!(row.iter().all(|z| z.as_f64().unwrap().is_finite()));
    }
    let last: Vec<f64> = x[999]
        .as_array()
        .unwrap()
        .iter()
        .map(|z| z.as_f64().unwrap())
        .collect();
    let upright = common::seed_upright(5);
    let dev = last
        .iter()
        .zip(&upright)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(dev < 1e-2, "final state not balanced: deviation {dev:e}");

    // CSV: a header and 1000 rows of 15 finite numbers (t, the state, and the outputs: the
    // kinetic and potential energy).
    let csv = std::fs::read_to_string(p("run.csv")).unwrap();
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    assert!(header.starts_with("t,q0,"), "{header}");
    assert!(
        header.ends_with(",u5,kinetic_energy,potential_energy"),
        "{header}"
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 1000);
    for r in &rows {
        let vals: Vec<f64> = r.split(',').map(|s| s.parse().unwrap()).collect();
        assert_eq!(vals.len(), 15);
        assert!(vals.iter().all(|z| z.is_finite()));
    }

    // PNG at the default plot size; GIF with 30 frames per simulated second (+ the last).
    assert_eq!(png_size(Path::new(&p("states.png"))), (900, 800));
    let (frames, w, h) = gif_frames(Path::new(&p("anim.gif")));
    assert_eq!((frames, w, h), (301, 480, 360));

    // HTML: one self-contained page with the viewer's controls and no external resources.
    let html = std::fs::read_to_string(p("view.html")).unwrap();
    for id in [
        "id=\"play\"",
        "id=\"slider\"",
        "id=\"speed\"",
        "id=\"time\"",
        "id=\"scene\"",
    ] {
        assert!(html.contains(id), "missing {id}");
    }
    assert!(!html.contains("src=\"http") && !html.contains("href=\"http"));
}

#[test]
fn simulate_writes_svg_that_parses() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("states.svg");
    run_ok(&[
        "simulate",
        "--links",
        "2",
        "--t-end",
        "2",
        "--points",
        "201",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&svg).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    assert!(text.contains("Generalized coordinates") && text.contains("Generalized speeds"));
}

#[test]
fn lqr_json_matches_python_control_gain() {
    let out = run_ok(&["lqr", "--links", "3"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let k: Vec<f64> = v["K"][0]
        .as_array()
        .unwrap()
        .iter()
        .map(|z| z.as_f64().unwrap())
        .collect();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/lqr_reference.json");
    let text = std::fs::read_to_string(path)
        .unwrap()
        .replace("NaN", "null");
    let r: serde_json::Value = serde_json::from_str(&text).unwrap();
    let want: Vec<f64> = r["cases"][2]["K_ones"]
        .as_array()
        .unwrap()
        .iter()
        .map(|z| z.as_f64().unwrap())
        .collect();
    let scale = want.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let err = k
        .iter()
        .zip(&want)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
        / scale;
    // Same tolerance as the library test for n ≤ 4 (Riccati conditioning, see seed_control.rs).
    assert!(err < 1e-8, "K differs from python-control by {err:e}");
    assert_eq!(v["controllability"]["controllable"], true);
    assert_eq!(v["closed_loop_poles"]["re"].as_array().unwrap().len(), 8);
}

#[test]
fn report_writes_a_local_page_and_refuses_foreign_dirs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("report");
    run_ok(&["report", "--links", "2", "-o", out.to_str().unwrap()]);
    let index = std::fs::read_to_string(out.join("index.html")).unwrap();
    for needle in [
        "Equations of motion",
        "Controllability",
        "Closed-loop poles",
        "open_loop.gif",
        "closed_loop.gif",
    ] {
        assert!(index.contains(needle), "index.html lacks {needle}");
    }
    for f in [
        "open_loop.gif",
        "closed_loop.gif",
        "open_loop.svg",
        "closed_loop.svg",
        "open_loop.html",
        "closed_loop.html",
        "lqr.json",
    ] {
        assert!(out.join(f).is_file(), "missing {f}");
    }
    assert!(!index.contains("http://") && !index.contains("https://"));
    // Rerun into its own directory: fine. Into a foreign one: refused, nothing written.
    run_ok(&["report", "--links", "2", "-o", out.to_str().unwrap()]);
    let foreign = dir.path().join("mine");
    std::fs::create_dir(&foreign).unwrap();
    std::fs::write(foreign.join("notes.txt"), "keep").unwrap();
    let o = bin()
        .args(["report", "--links", "2", "-o", foreign.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(std::fs::read_dir(&foreign).unwrap().count(), 1);
}

#[test]
fn seed_six_links_divergence_is_a_clear_runtime_error() {
    let o = bin()
        .args(["simulate", "--links", "6", "--lqr"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("diverged") || err.contains("diverge"), "{err}");
    assert!(!err.contains("panicked"));
}
