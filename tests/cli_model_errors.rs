//! Every class of malformed general model file (issue 9) and of bad constraints (issue 10),
//! through the CLI: each gives exit code 2 and one line naming `m.toml:LINE:COL` and the
//! offending text, through `eom`, `linearize` and generation (`m.toml -o out`), and writes
//! nothing. Constraints that Newton cannot satisfy at run time (an operating point or a
//! start off the mechanism) give exit code 1 with the residual.

mod common;

use common::fails_with;

/// A valid general model (a pendulum with a torque input), shared with the model front
/// end's unit tests: each case edits one place.
const PEND: &str = include_str!("../codegen/src/model/testdata/swing_torque.toml");

/// `m.toml:LINE:COL` of `pat` in the first line of `text` that contains `line_pat`.
fn at(text: &str, line_pat: &str, pat: &str) -> String {
    let (i, line) = text
        .lines()
        .enumerate()
        .find(|(_, l)| l.contains(line_pat))
        .unwrap_or_else(|| panic!("{line_pat:?} is in no line"));
    format!("m.toml:{}:{}:", i + 1, line.find(pat).unwrap() + 1)
}

fn shipped(name: &str) -> String {
    std::fs::read_to_string(format!("models/{name}.toml")).unwrap()
}

/// `base` with `from` replaced by `to` (which must change it) fails with exit `code`
/// under each of `commands`, naming `needle`; nothing is written.
fn edited(base: &str, from: &str, to: &str, commands: &[&[&str]], code: i32, needle: &str) {
    assert!(base.contains(from), "{from:?} is not in the model");
    let text = base.replacen(from, to, 1);
    let files: &[(&str, &[u8])] = &[("m.toml", text.as_bytes())];
    for args in commands {
        fails_with(args, "", files, code, needle);
    }
}

const STATIC: &[&[&str]] = &[
    &["eom", "m.toml"],
    &["linearize", "m.toml"],
    &["m.toml", "-o", "out"],
];

fn bad(from: &str, to: &str, needle: &str) {
    edited(PEND, from, to, STATIC, 2, needle);
}

#[test]
fn the_valid_base_passes() {
    let dir = common::Scratch::new("ok");
    std::fs::write(dir.path().join("m.toml"), PEND).unwrap();
    let r = common::run_in(dir.path(), &["linearize", "m.toml"], "");
    assert_eq!(r.code, 0, "{}", r.stderr);
}

#[test]
fn malformed_models() {
    bad(
        "pos = \"l*A.x\"",
        "pos = \"k*A.x\"",
        "m.toml:24:8: points[0] \"P\" pos: \"k\" is not a declared name",
    );
    bad(
        "angle = \"q\"",
        "angle = \"q*N.x\"",
        "m.toml:19:10: frames[0] \"A\" angle: \"q*N.x\" is a vector where a scalar is expected",
    );
    bad(
        "pos = \"l*A.x\"",
        "pos = \"l^2*A.x\"",
        "m.toml:24:9: points[0] \"P\" pos: \"^\" `^` is not an operator here; use ** for powers",
    );
    bad(
        "mass = \"m\"",
        "mass = \"m*(1\"",
        "m.toml:29:13: mass \"m*(1\": \"m*(1\" expected `)`",
    );
    bad(
        "mass = \"m\"",
        "mass = \"m*N.x\"",
        "m.toml:29:11: mass \"m*N.x\": \"N.x\" is not a constant",
    );
    bad(
        "[[particles]]",
        "[[frames]]\nname = \"A\"\nparent = \"N\"\naxis = \"N.z\"\nangle = \"q\"\n[[particles]]",
        "m.toml:27:8: \"A\" is declared twice: as a frame here and as a frame at 16:8",
    );
    bad(
        "equations = [\"q' - u\"]",
        "equations = [\"q'*q' - u\"]",
        "m.toml:14:15: kinematics.equations[0]: \"q'*q' - u\" is not linear in the rate q'",
    );
    bad(
        "equations = [\"q' - u\"]",
        "equations = [\"q - u\"]",
        "m.toml:13:1: the kinematic equations cannot be solved for the coordinate rates (q'): their matrix k_q' is singular",
    );
    bad(
        "equations = [\"q' - u\"]",
        "equations = [\"q' - u\", \"u - 1\"]",
        "m.toml:13:1: 2 kinematic equations for 1 coordinates",
    );
    bad(
        "v2pt = [\"O\", \"A\"]",
        "v2pt = [\"O\", \"B\"]",
        "m.toml:25:14: points[0] \"P\" v2pt \"B\" is not a declared frame",
    );
}

#[test]
fn use_before_declaration() {
    let text = PEND
        .replacen("origin = \"O\"", "origin = \"Q\"", 1)
        .replacen(
            "[[particles]]",
            "[[points]]\nname = \"Q\"\norigin = \"O\"\npos = \"l*N.x\"\nvel = \"0\"\n[[particles]]",
            1,
        );
    edited(
        &text,
        "name = \"pend\"",
        "name = \"pend\"",
        STATIC,
        2,
        "m.toml:23:10: points[0] \"P\" origin \"Q\" is declared further down; a point may use only the points above it",
    );
}

#[test]
fn bad_constraints() {
    let four_bar = shipped("four_bar");
    let header = at(&four_bar, "[constraints]", "[");
    let loop_y = "  \"dot(pos(L4mc, O) + l1/2*N.x + l4/2*L4.x, N.y)\",\n";
    let fewer = format!(
        "{header} 1 configuration constraints for 2 dependent coordinates; give one per dependent coordinate"
    );
    edited(&four_bar, loop_y, "", STATIC, 2, &fewer);
    let more = format!("{header} 3 configuration constraints for 2 dependent coordinates");
    edited(
        &four_bar,
        loop_y,
        &format!("{loop_y}  \"q1 - q2\",\n"),
        STATIC,
        2,
        &more,
    );
    let disc = shipped("rolling_disc_nonminimal");
    let header = at(&disc, "[constraints]", "[");
    let both = "velocity = [\"dot(vel(P), A.x)\", \"dot(vel(P), A.y)\"]";
    let speeds = format!(
        "{header} 2 velocity-level constraints (1 configuration + 1 velocity) for 3 dependent speeds; give one per dependent speed"
    );
    edited(
        &disc,
        both,
        "velocity = [\"dot(vel(P), A.x)\"]",
        STATIC,
        2,
        &speeds,
    );
    let squared = "velocity = [\"dot(vel(P), A.x)**2\", \"dot(vel(P), A.y)\"]";
    let nonlinear = format!(
        "{} constraints.velocity[0]: \"dot(vel(P), A.x)**2\" is not linear in the speed u2",
        at(&disc.replacen(both, squared, 1), "velocity = [", "dot")
    );
    edited(&disc, both, squared, STATIC, 2, &nonlinear);
    let config = "configuration = [\"q6 - dot(pos(CO, P), N.z)\"]";
    let with_u = "configuration = [\"q6 - dot(pos(CO, P), N.z) + u1\"]";
    let speed_in_config = format!(
        "{} constraints.configuration[0]: \"u1\" is a speed; a configuration constraint may depend on coordinates only",
        at(&disc.replacen(config, with_u, 1), "configuration = [", "u1")
    );
    edited(&disc, config, with_u, STATIC, 2, &speed_in_config);
}

/// q1 = 3 rad is beyond the four-bar's reach (|q1| ≤ 2.747): Newton cannot close the loop.
#[test]
fn inconsistent_operating_point_and_start() {
    let four_bar = shipped("four_bar");
    edited(
        &four_bar,
        "q = { q1 = 1.6,",
        "q = { q1 = 3.0,",
        &[&["linearize", "m.toml"]],
        1,
        "the operating point of four_bar is not consistent: the configuration constraints cannot be satisfied",
    );
    edited(
        &four_bar,
        "q0 = { q1 = 1.6 }",
        "q0 = { q1 = 3.0 }",
        &[&["simulate", "m.toml", "--json", "out.json"]],
        1,
        "the initial state of four_bar is not consistent",
    );
}
