//! The CLI side of issue 18's items 1–3:
//!
//! * a model whose set `ang_vel` is not its orientation's rate (`gimbal_rate_slip`) gets
//!   exactly one warning line on stderr, naming the file, line, column and frame, even
//!   with `--quiet`, and the command still succeeds; no other shipped model warns (a
//!   false warning on the discs or the bicycle would fail here);
//! * a singular mass matrix at a state is an `eval` error naming the rank (the massless
//!   wheel of `pendulum_rotor` with its inertia set to zero leaves the wheel's speed without
//!   inertia: rank 1 of 2), never NaN on stdout;
//! * a coordinate singularity (a kinematic coefficient that vanishes exactly, as at gimbal
//!   lock) is reported as the kinematics', without blaming the masses.

mod common;

use serde_json::json;
use std::path::Path;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn the_slip_warns_once_and_nothing_else_does() {
    for quiet in [false, true] {
        let mut args = vec![];
        if quiet {
            args.push("--quiet");
        }
        args.extend(["expand", "models/gimbal_rate_slip.toml"]);
        let r = common::run(&args, "");
        assert_eq!(r.code, 0, "{}", r.stderr);
        let lines: Vec<&str> = r.stderr.lines().filter(|l| l.contains("warning")).collect();
        assert_eq!(lines.len(), 1, "{}", r.stderr);
        assert!(
            lines[0].starts_with("pydy-gen: models/gimbal_rate_slip.toml:")
                && lines[0].contains("frames[0] \"B\"")
                && lines[0].contains("not the rate of the frame's orientation"),
            "{}",
            lines[0]
        );
    }
    let mut others = 0;
    for e in std::fs::read_dir(root().join("models")).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_str().unwrap().to_string();
        if !name.ends_with(".toml") || name == "gimbal_rate_slip.toml" {
            continue;
        }
        let file = format!("models/{name}");
        let r = common::run(&["expand", &file], "");
        assert_eq!(r.code, 0, "{name}: {}", r.stderr);
        assert!(!r.stderr.contains("warning"), "{name}: {}", r.stderr);
        others += 1;
    }
    assert!(others >= 20, "{others}");
}

fn eval(model: &str, case: serde_json::Value) -> common::Run {
    let text = serde_json::to_string(&json!({ "cases": [case] })).unwrap();
    common::run(&["eval", model], &text)
}

#[test]
fn a_singular_mass_matrix_names_its_rank() {
    let r = eval(
        "models/pendulum_rotor.toml",
        json!({"params": {"J": 0.0}, "q": [0.3, 0.1], "u": [0.2, 1.0], "r": [0.0]}),
    );
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(r.stdout.is_empty(), "{}", r.stdout);
    assert!(
        r.stderr.contains("the mass matrix is singular") && r.stderr.contains("(rank 1 of 2)"),
        "{}",
        r.stderr
    );
    assert!(r.stderr.contains("gimbal lock"), "{}", r.stderr);
    // With its inertia the massless wheel is fine.
    let ok = eval(
        "models/pendulum_rotor.toml",
        json!({"q": [0.3, 0.1], "u": [0.2, 1.0], "r": [0.0]}),
    );
    assert_eq!(ok.code, 0, "{}", ok.stderr);
}

/// A kinematic equation whose coefficient vanishes exactly at q = 0 (`sin(q) q' = u`, as a
/// gimbal's `cos q2` does at lock); regular at random states, so the file is valid.
const LOCKING: &str = r#"name = "locking"
[parameters]
m = 1.0
[coordinates]
independent = ["q"]
[speeds]
independent = ["u"]
[kinematics]
equations = ["sin(q)*q' - u"]
[[frames]]
name = "B"
parent = "N"
axis = "N.z"
angle = "q"
[[points]]
name = "P"
origin = "O"
pos = "B.x"
[[particles]]
name = "p"
point = "P"
mass = "m"
"#;

#[test]
fn a_coordinate_singularity_blames_the_kinematics_not_the_masses() {
    let dir = common::Scratch::new("locking");
    let file = dir.path().join("locking.toml");
    std::fs::write(&file, LOCKING).unwrap();
    let text = serde_json::to_string(&json!({"cases": [{"q": [0.0], "u": [0.2]}]})).unwrap();
    let r = common::run(&["eval", file.to_str().unwrap()], &text);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(r.stdout.is_empty(), "{}", r.stdout);
    assert!(
        r.stderr
            .contains("the kinematic equations cannot be solved for the coordinate rates"),
        "{}",
        r.stderr
    );
    assert!(!r.stderr.contains("masses"), "{}", r.stderr);
    let fine = json!({"cases": [{"q": [0.5], "u": [0.2]}]}).to_string();
    let ok = common::run(&["eval", file.to_str().unwrap()], &fine);
    assert_eq!(ok.code, 0, "{}", ok.stderr);
}
