//! Every joint and actuator error through the CLI (issue 19): an unknown body, a child
//! that already has a parent, a cycle of joints, a wrong number of coordinates for the
//! joint type, a pathway with one point (and the other located refusals of the
//! expansion). Each gives exit code 2 and one line naming `m.toml:LINE:COL` of the joint or
//! actuator that caused it, under `eom`, `expand` and generation (`m.toml -o out`), and
//! writes nothing.

mod common;

use common::fails_with;

/// A valid joint model: a cart on a rail and a pendulum (SymPy's System example).
const BASE: &str = include_str!("../models/system_cart_pendulum.toml");

/// `m.toml:LINE:COL` of `pat` in the first line of `text` that contains `line_pat`.
fn at(text: &str, line_pat: &str, pat: &str) -> String {
    let (i, line) = text
        .lines()
        .enumerate()
        .find(|(_, l)| l.contains(line_pat))
        .unwrap_or_else(|| panic!("{line_pat:?} is in no line"));
    format!("m.toml:{}:{}:", i + 1, line.find(pat).unwrap() + 1)
}

const COMMANDS: &[&[&str]] = &[
    &["eom", "m.toml"],
    &["expand", "m.toml"],
    &["m.toml", "-o", "out"],
];

/// `BASE` with `from` replaced by `to` fails with exit 2 at `line_pat`/`pat` of the edited
/// text, saying `needle`, and writes nothing.
fn bad(from: &str, to: &str, line_pat: &str, pat: &str, needle: &str) {
    assert!(BASE.contains(from), "{from:?} is not in the model");
    let text = BASE.replacen(from, to, 1);
    let place = at(&text, line_pat, pat);
    let files: &[(&str, &[u8])] = &[("m.toml", text.as_bytes())];
    for args in COMMANDS {
        fails_with(args, "", files, 2, &place);
        fails_with(args, "", files, 2, needle);
    }
}

/// The base model is valid through every command (so each failure below is the edit's).
#[test]
fn the_valid_base_passes() {
    let dir = common::Scratch::new("ok");
    std::fs::write(dir.path().join("m.toml"), BASE).unwrap();
    for args in COMMANDS {
        let r = common::run_in(dir.path(), args, "");
        assert_eq!(r.code, 0, "{args:?}: {}", r.stderr);
    }
}

#[test]
fn unknown_body() {
    bad(
        "child = \"cart\"",
        "child = \"wagon\"",
        "child = \"wagon\"",
        "\"wagon\"",
        "child \"wagon\" is not a body",
    );
}

/// The pin's child made the cart, which the slider already places: reported at the pin's
/// `child` (the line after its `parent = "cart"`).
#[test]
fn child_with_a_parent_already() {
    let text = BASE.replacen(
        "parent = \"cart\"\nchild = \"bob\"",
        "parent = \"cart\"\nchild = \"cart\"",
        1,
    );
    let line = at(&text, "parent = \"cart\"", "p");
    let n: usize = line.split(':').nth(1).unwrap().parse().unwrap();
    let place = format!("m.toml:{}:9:", n + 1);
    let files: &[(&str, &[u8])] = &[("m.toml", text.as_bytes())];
    for args in COMMANDS {
        fails_with(args, "", files, 2, &place);
        fails_with(
            args,
            "",
            files,
            2,
            "already has a parent (joint \"slider\")",
        );
    }
}

/// Two bodies joined to each other and not to the ground.
#[test]
fn cycle_of_joints() {
    let text = BASE.replacen("parent = \"rail_frame\"", "parent = \"bob\"", 1);
    // Reported at the parent of the joint that closes the cycle.
    let place = at(&text, "parent = \"cart\"", "\"cart\"");
    let files: &[(&str, &[u8])] = &[("m.toml", text.as_bytes())];
    for args in COMMANDS {
        fails_with(args, "", files, 2, &place);
        fails_with(
            args,
            "",
            files,
            2,
            "the joints form a cycle (bob -> cart -> bob)",
        );
    }
}

#[test]
fn wrong_number_of_coordinates() {
    bad(
        "coordinates = \"qp\"",
        "coordinates = [\"qp\", \"qx\"]",
        "coordinates = [\"qp\"",
        "[",
        "a PinJoint has 1 coordinates, not 2",
    );
}

#[test]
fn pathway_with_one_point() {
    let text = BASE.to_string()
        + "\n[[actuators]]\ntype = \"LinearSpring\"\nstiffness = \"k\"\npathway = [\"bob_masscenter\"]\n";
    let place = at(&text, "pathway = [\"bob_masscenter\"]", "[");
    let files: &[(&str, &[u8])] = &[("m.toml", text.as_bytes())];
    for args in COMMANDS {
        fails_with(args, "", files, 2, &place);
        fails_with(
            args,
            "",
            files,
            2,
            "a pathway needs at least two points, not 1",
        );
    }
}

#[test]
fn other_refusals() {
    bad(
        "type = \"PinJoint\"",
        "type = \"HingeJoint\"",
        "type = \"HingeJoint\"",
        "\"HingeJoint\"",
        "unknown type \"HingeJoint\"",
    );
    bad(
        "type = \"TorqueActuator\"",
        "type = \"Motor\"",
        "type = \"Motor\"",
        "\"Motor\"",
        "unknown type \"Motor\"",
    );
    // A child that declares its own frame is placed by the joint: refused.
    bad(
        "name = \"cart\"\nmass = \"mc\"",
        "name = \"cart\"\nframe = \"rail_frame\"\nmasscenter = \"rail_masscenter\"\nmass = \"mc\"",
        "child = \"cart\"",
        "\"cart\"",
        "declares its frame or mass centre",
    );
    // The inertial frame as a moving body's interframe would fix the body (SymPy sets its
    // velocity there to 0).
    bad(
        "child_interframe = \"bob_frame\"",
        "child_interframe = \"rail_frame\"",
        "child_interframe = \"rail_frame\"",
        "\"rail_frame\"",
        "is the inertial frame",
    );
    // An expression error inside a joint is located at the joint's key.
    bad(
        "child_point = \"l*bob_frame.y\"",
        "child_point = \"l*bob_frame.w\"",
        "child_point = \"l*bob_frame.w\"",
        "\"l*",
        "expected x, y or z after `bob_frame.`",
    );
}
