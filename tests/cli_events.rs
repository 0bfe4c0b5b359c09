//! Events through the binary: `[[events]]` in a model file and `simulate --stop-when`, with
//! the crossings in the JSON and CSV outputs, and the bad-input paths (one located line,
//! exit 2).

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

fn json_of(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

/// The complete elliptic integral of the first kind by the arithmetic–geometric mean,
/// `K(k) = π / (2 AGM(1, √(1 − k²)))` (Abramowitz & Stegun 17.6), independent of the
/// integrator.
fn elliptic_k(k: f64) -> f64 {
    let (mut a, mut b) = (1.0f64, (1.0 - k * k).sqrt());
    // Quadratic convergence: 2 ulp after about 5 steps; 40 is a bound, not a tolerance.
    for _ in 0..40 {
        if (a - b).abs() <= 4.0 * f64::EPSILON * a {
            break;
        }
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
    }
    std::f64::consts::PI / (2.0 * a)
}

/// The pendulum (g = 9.81, l = 1) released from rest at 1 rad first passes q = 0 after a
/// quarter period `K(sin(1/2)) / √(g/l)`. The terminal event `bottom` finds it to 1e-9 s
/// with every adaptive explicit method and RK4: at rtol = atol = 1e-10 the position error
/// is ≈ 1e-10 and the pendulum moves at ≈ 3 rad/s there, so the time error is ≈ 1e-10 / 3;
/// RK4's h = 1e-3 gives ≈ (1e-3)⁴ = 1e-12 (method and Hermite output); the root bracket is
/// 1e-12 wide. The trajectory ends at the event (q there within 1e-9 of 0), and the
/// recorded event `half` (q falling through 0.5) comes first, at a state with q = 0.5.
#[test]
fn pendulum_quarter_period() {
    let quarter = elliptic_k(0.5f64.sin()) / 9.81f64.sqrt();
    let dir = tempfile::tempdir().unwrap();
    for method in ["dopri5", "dop853", "rk4"] {
        let out = dir.path().join(format!("{method}.json"));
        run_ok(&[
            "simulate",
            "tests/data/events/pendulum_quarter.toml",
            "--method",
            method,
            "--json",
            out.to_str().unwrap(),
        ]);
        let v = json_of(&out);
        let events = v["events"].as_array().unwrap();
        assert_eq!(events.len(), 2, "{method}: {events:?}");
        assert_eq!(events[0]["name"], "half");
        assert_eq!(events[0]["terminal"], false);
        let q_half = events[0]["state"][0].as_f64().unwrap();
        assert!((q_half - 0.5).abs() < 1e-9, "{method}: {q_half}");
        assert_eq!(events[1]["name"], "bottom");
        assert_eq!(events[1]["terminal"], true);
        let t = events[1]["t"].as_f64().unwrap();
        eprintln!(
            "{method}: t = {t:.15}, quarter period {quarter:.15}, diff {:e}",
            t - quarter
        );
        assert!((t - quarter).abs() < 1e-9, "{method}: {t} vs {quarter}");
        let ts = v["t"].as_array().unwrap();
        assert_eq!(ts.last().unwrap().as_f64().unwrap(), t);
        let q_end = v["x"].as_array().unwrap().last().unwrap()[0]
            .as_f64()
            .unwrap();
        assert!(q_end.abs() < 1e-9, "{method}: {q_end}");
        assert_eq!(v["stats"]["method"], method);
    }
}

/// `--stop-when "q < 0"` on the shipped pendulum stops at the same quarter period (1e-9, as
/// above); the CSV lists the event as its last row, named in the `event` column, and the
/// GIF stops there too (30 frames per simulated second: about 16 frames, not 300).
#[test]
fn stop_when_flag_json_csv_and_animation() {
    let quarter = elliptic_k(0.5f64.sin()) / 9.81f64.sqrt();
    let dir = tempfile::tempdir().unwrap();
    let p = |f: &str| dir.path().join(f).to_string_lossy().into_owned();
    run_ok(&[
        "simulate",
        "models/pendulum.toml",
        "--stop-when",
        "q < 0",
        "--json",
        &p("run.json"),
        "--csv",
        &p("run.csv"),
        "--animate",
        &p("run.gif"),
    ]);
    let v = json_of(std::path::Path::new(&p("run.json")));
    let events = v["events"].as_array().unwrap();
    assert_eq!(events.len(), 1, "{events:?}");
    assert_eq!(events[0]["name"], "stop_when");
    let t = events[0]["t"].as_f64().unwrap();
    assert!((t - quarter).abs() < 1e-9, "{t} vs {quarter}");
    let csv = std::fs::read_to_string(p("run.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("t,q,u,event"));
    let rows: Vec<&str> = lines.collect();
    let last = rows.last().unwrap();
    assert!(last.ends_with(",stop_when"), "{last}");
    let t_csv: f64 = last.split(',').next().unwrap().parse().unwrap();
    assert_eq!(t_csv, t);
    assert!(rows[..rows.len() - 1].iter().all(|r| r.ends_with(',')));
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut dec = opts
        .read_info(std::fs::File::open(p("run.gif")).unwrap())
        .unwrap();
    let mut frames = 0;
    while dec.read_next_frame().unwrap().is_some() {
        frames += 1;
    }
    assert!((10..=20).contains(&frames), "{frames} frames");
}

/// The rolling disc without spin falls from its 0.1 rad lean; the terminal event
/// `cos(q2)` falling stops it where it lies flat: the lean there is ±π/2 to 1e-9 (the
/// root bracket is 1e-12 s, the lean rate a few rad/s), every earlier output has
/// |lean| < π/2, and the run ends before `t_end`.
#[test]
fn rolling_disc_fall_stops_flat() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("disc.json");
    run_ok(&[
        "simulate",
        "tests/data/events/rolling_disc_fall.toml",
        "--json",
        out.to_str().unwrap(),
    ]);
    let v = json_of(&out);
    let events = v["events"].as_array().unwrap();
    assert_eq!(events.len(), 1, "{events:?}");
    let lean = events[0]["state"][1].as_f64().unwrap();
    let t = events[0]["t"].as_f64().unwrap();
    eprintln!("disc flat at t = {t}, lean = {lean}");
    assert!(
        (lean.abs() - std::f64::consts::FRAC_PI_2).abs() < 1e-9,
        "{lean}"
    );
    let x = v["x"].as_array().unwrap();
    for row in &x[..x.len() - 1] {
        assert!(row[1].as_f64().unwrap().abs() < std::f64::consts::FRAC_PI_2);
    }
    assert!(t < 10.0);
}

/// Bad events: one line naming the file, line and column (or `--stop-when:1:COLUMN`), exit 2.
#[test]
fn bad_events_are_located() {
    let base = std::fs::read_to_string("models/pendulum.toml").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &str); 6] = [
        (
            "expression = \"N.x\"",
            "is a vector where a scalar is expected",
        ),
        ("expression = \"q + zz\"", "zz"),
        (
            "expression = \"q\"\ndirection = \"up\"",
            "must be \"rising\", \"falling\" or \"both\"",
        ),
        ("expression = \"q'\"", "coordinate rate"),
        ("expression = \"q\"\nwhen = 1", "unknown field"),
        ("expression = \"dot(vel(P), N.x)\"", ""),
    ];
    for (k, (body, want)) in cases.iter().enumerate() {
        let text = format!("{base}\n[[events]]\nname = \"e\"\n{body}\n");
        let path = dir.path().join(format!("bad{k}.toml"));
        std::fs::write(&path, &text).unwrap();
        let out = bin()
            .args(["simulate", path.to_str().unwrap()])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        if want.is_empty() {
            // `vel(P)` is given through u here: a function of the state, accepted.
            assert!(out.status.success(), "{err}");
            continue;
        }
        assert_eq!(out.status.code(), Some(2), "{body}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        let shown = path.to_str().unwrap();
        assert!(err.contains(&format!("{shown}:")), "{err}");
        assert!(err.contains(want), "{body}: {err}");
    }
    let text = format!(
        "{base}\n[[events]]\nname = \"e\"\nexpression = \"q\"\n[[events]]\nname = \"e\"\nexpression = \"u\"\n"
    );
    let path = dir.path().join("twice.toml");
    std::fs::write(&path, &text).unwrap();
    let out = bin()
        .args(["simulate", path.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("declared twice"));

    for (flag, want) in [
        ("N.x", "--stop-when:1:1:"),
        ("q < zz", "--stop-when:1:4:"), // the right-hand side " zz" starts at column 4
        ("q +", "--stop-when:1:"),
    ] {
        let out = bin()
            .args(["simulate", "models/pendulum.toml", "--stop-when", flag])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{flag}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains(want), "{flag}: {err}");
    }
    let out = bin()
        .args(["simulate", "models/pendulum.toml", "--step", "0.01"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}
