//! `[outputs]`, `[constraint_forces]` and the LQR of a constrained model through the binary:
//! `simulate` lists the outputs in its JSON and CSV and plots them next to the states; the
//! Whipple bicycle at 2 m/s is balanced by steer torque alone (`whipple_bicycle_balance`:
//! from 0.05 rad of roll, under 1e-3 rad from 5 s on, constraints kept); `lqr --rust` writes
//! its law; bad outputs and constraint forces give one located line and exit 2.

mod common;

use common::{fails_with, json};
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_pydy-gen"))
}

fn run_ok(args: &[&str]) -> String {
    let out = bin().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "pydy-gen {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// The rolling disc's outputs are in `simulate --json` (one row per time, the contact
/// force), as more CSV columns, and in `--plot`'s second picture; the normal force stays
/// positive. The disc's gravity is a load, not `gravity`, so its potential energy is not
/// known and neither energy is an output (the pendulum's are: tests/constraint_forces.rs).
#[test]
fn simulate_reports_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let p = |f: &str| dir.path().join(f).to_string_lossy().into_owned();
    run_ok(&[
        "simulate",
        "models/rolling_disc.toml",
        "--t-end",
        "2",
        "--points",
        "51",
        "--json",
        &p("run.json"),
        "--csv",
        &p("run.csv"),
        "--plot",
        &p("states.svg"),
    ]);
    let v = json(&std::fs::read_to_string(p("run.json")).unwrap());
    let names: Vec<&str> = v["outputs"]["names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "lean_acceleration",
            "height",
            "contact[0]",
            "contact[1]",
            "contact[2]"
        ]
    );
    let rows = common::rows(&v["outputs"]["values"]);
    assert_eq!(rows.len(), 51);
    for row in &rows {
        assert_eq!(row.len(), 5);
        assert!(row[4] > 0.0, "the ground pushes the disc up: {row:?}");
    }
    let csv = std::fs::read_to_string(p("run.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.ends_with(",u3,lean_acceleration,height,contact[0],contact[1],contact[2]"),
        "{header}"
    );
    let svg = std::fs::read_to_string(p("states_outputs.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("contact[2]"));
}

/// The bicycle balance example: `lqr` designs in the lean/steer states of the constrained
/// model (all closed-loop poles of the independent states left of the axis, but for the yaw
/// and wheel-speed zeros), `simulate --lqr` settles the roll below 1e-3 rad by 5 s with
/// every constraint residual small, and `lqr --rust` writes the law over the full state.
#[test]
fn bicycle_is_balanced_by_steer_torque() {
    let model = "models/whipple_bicycle_balance.toml";
    // The reduced linearization the design starts from is SymPy's (model_sympy.py, 40-digit
    // central differences): 1e-9 relative, as tests/models_linearize.rs.
    let lin = json(&run_ok(&["linearize", model]));
    let sympy = json(
        &std::fs::read_to_string("tests/data/aux/whipple_bicycle_balance.sympy.json").unwrap(),
    );
    let refl = &sympy["linearization"];
    assert_eq!(lin["states"], refl["states"]);
    let (a, a_ref) = (common::flat(&lin["A"]), common::flat(&refl["A"]));
    let scale = a_ref.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    for (x, y) in a.iter().zip(&a_ref).chain(
        common::flat(&lin["B"])
            .iter()
            .zip(&common::flat(&refl["B"])),
    ) {
        assert!((x - y).abs() < 1e-9 * scale, "A or B: {x} vs {y}");
    }
    let design = json(&run_ok(&["lqr", model]));
    assert_eq!(
        design["design_state_names"],
        serde_json::json!(["q2", "q5", "u2", "u5"])
    );
    let re = common::flat(&design["closed_loop_poles"]["re"]);
    assert!(re.iter().all(|&x| x < -0.5), "design poles {re:?}");
    let open = common::flat(&design["open_loop_eigenvalues"]["re"]);
    assert!(
        open.iter().any(|&x| x > 0.0),
        "2 m/s is below the weave speed: {open:?}"
    );
    let k = common::rows(&design["K"]);
    assert_eq!(k.len(), 1);
    assert_eq!(k[0].len(), 10, "K over the whole state");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run.json").to_string_lossy().into_owned();
    run_ok(&[
        "simulate", model, "--lqr", "--t-end", "6", "--points", "601", "--json", &out,
    ]);
    let v = json(&std::fs::read_to_string(&out).unwrap());
    let names: Vec<&str> = v["names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap())
        .collect();
    let roll = names.iter().position(|&n| n == "q2").unwrap();
    let t = common::flat(&v["t"]);
    let x = common::rows(&v["x"]);
    assert!(
        (x[0][roll] - 0.05).abs() < 1e-12,
        "starts at 0.05 rad of roll"
    );
    let late = t.iter().zip(&x).filter(|(t, _)| **t >= 5.0);
    let worst = late.map(|(_, x)| x[roll].abs()).fold(0.0, f64::max);
    assert!(worst < 1e-3, "roll after 5 s: {worst:.3e} rad");
    let pr = &v["stats"]["projection"]["max_residual_after"];
    assert!(pr["configuration"].as_f64().unwrap() < 1e-9, "{pr}");
    assert!(pr["velocity"].as_f64().unwrap() < 1e-9, "{pr}");
    let rs = dir.path().join("gain.rs");
    run_ok(&["lqr", model, "--rust", &rs.to_string_lossy()]);
    let code = std::fs::read_to_string(&rs).unwrap();
    assert!(
        code.contains("whipple_bicycle_balance") || code.contains("K"),
        "{code}"
    );
}

const PEND: &str = include_str!("../models/pendulum.toml");
const PIN: &str = include_str!("data/aux/pendulum_pin.toml");
const COMMANDS: &[&[&str]] = &[&["eom", "m.toml"], &["simulate", "m.toml"]];

fn bad(base: &str, add: &str, needle: &str) {
    let text = format!("{base}\n{add}\n");
    let files: &[(&str, &[u8])] = &[("m.toml", text.as_bytes())];
    for args in COMMANDS {
        fails_with(args, "", files, 2, needle);
    }
}

/// Bad `[outputs]` and `[constraint_forces]`: one line naming `m.toml:LINE:COL`, exit 2.
#[test]
fn bad_outputs_and_constraint_forces() {
    // The shipped pendulum sets the bob's velocity itself: nothing moves with O.
    bad(
        PEND,
        "[constraint_forces]\npin = { point = \"O\", directions = [\"N.x\"] }",
        "no constraint acts at point \"O\"",
    );
    bad(
        PEND,
        "[constraint_forces]\npin = { point = \"Q\", directions = [\"N.x\"] }",
        "is not a declared point",
    );
    bad(
        PEND,
        "[constraint_forces]\npin = { point = \"P\", directions = [] }",
        "give at least one direction",
    );
    bad(PEND, "[outputs]\nbad = \"w + 1\"", "is not a declared name");
    bad(
        PEND,
        "[outputs]\nkinetic_energy = \"u\"",
        "is already an output",
    );
    let pin = PIN.replace("[outputs]\nacceleration = \"u'\"\n", "");
    bad(&pin, "[outputs]\npin = \"u\"", "is already an output");
    // Accelerations are for outputs only.
    let kin = PEND.replace("equations = [\"q' - u\"]", "equations = [\"q' - u'\"]");
    let files: &[(&str, &[u8])] = &[("m.toml", kin.as_bytes())];
    fails_with(
        &["eom", "m.toml"],
        "",
        files,
        2,
        "is an acceleration, available in [outputs] only",
    );
}
