//! Tests of the general model language: the expression parser, every class of malformed
//! model (with its located message), and the Model API.

use super::*;
use crate::expr::{Context, Evaluator};

/// A swinging bob (one coordinate) with a torque input and every section the error tests
/// edit (also the base of `tests/cli_model_errors.rs`; their messages name its line
/// numbers).
pub(super) const PEND: &str = include_str!("testdata/swing_torque.toml");

/// `PEND` with `from` replaced by `to` must fail with `kind` at the first occurrence of
/// `at` (in the edited text, after `after` if given), and the message must contain `needle`.
pub(super) fn bad(
    from: &str,
    to: &str,
    kind: ModelErrorKind,
    at: &str,
    needle: &str,
) -> ModelError {
    assert!(PEND.contains(from), "{from}");
    let text = PEND.replacen(from, to, 1);
    let e = Model::from_str(&text, "m.toml").expect_err("expected an error");
    let off = text
        .find(at)
        .unwrap_or_else(|| panic!("{at} not in the text"));
    let (line, col) = line_column(&text, off);
    assert_eq!(e.kind, kind, "{e}");
    assert_eq!((e.line, e.column), (line, col), "{e}");
    assert!(e.message.contains(needle), "{e:?} lacks {needle:?}");
    let shown = e.to_string();
    assert!(
        shown.starts_with(&format!("m.toml:{line}:{col}: ")),
        "{shown}"
    );
    assert!(!shown.contains('\n'), "{shown}");
    e
}

#[test]
fn syntax_errors_are_located_inside_the_string() {
    bad(
        "torque = \"T*N.z\"",
        "torque = \"T^2*N.z\"",
        ModelErrorKind::Expression,
        "^2",
        "use **",
    );
    bad(
        "angle = \"q\"",
        "angle = \"q +\"",
        ModelErrorKind::Expression,
        "\"\nang_vel", // at the end of the string
        "\"q +\" the expression ends too early",
    );
    bad(
        "angle = \"q\"",
        "angle = \"q $ 1\"",
        ModelErrorKind::Expression,
        "$",
        "unexpected character",
    );
    bad(
        "angle = \"q\"",
        "angle = \"(q\"",
        ModelErrorKind::Expression,
        // At the end of the expression, where the `)` is missing (the closing quote).
        "\"\nang_vel",
        "expected `)`",
    );
    bad(
        "angle = \"q\"",
        "angle = \"q)\"",
        ModelErrorKind::Expression,
        ")\"",
        "unmatched",
    );
    bad(
        "pos = \"l*A.x\"",
        "pos = \"l*A.w\"",
        ModelErrorKind::Expression,
        "w\"",
        "x, y or z",
    );
    // A literal string maps exactly too.
    bad(
        "torque = \"T*N.z\"",
        "torque = 'T^2*N.z'",
        ModelErrorKind::Expression,
        "^2",
        "use **",
    );
}

#[test]
fn unknown_names() {
    bad(
        "mass = \"m\"",
        "mass = \"mass\"",
        ModelErrorKind::Name,
        "mass\"",
        "\"mass\" is not a declared name",
    );
    bad(
        "angle = \"q\"",
        "angle = \"frob(q)\"",
        ModelErrorKind::Name,
        "frob",
        "unknown function",
    );
    bad(
        "point = \"P\"",
        "point = \"Q\"",
        ModelErrorKind::Name,
        "\"Q\"",
        "not a declared point",
    );
    bad(
        "parent = \"N\"",
        "parent = \"M\"",
        ModelErrorKind::Name,
        "\"M\"",
        "not a declared frame",
    );
}

#[test]
fn types_are_checked() {
    bad(
        "angle = \"q\"",
        "angle = \"q*N.x\"",
        ModelErrorKind::Type,
        "q*N.x",
        "vector where a scalar",
    );
    bad(
        "torque = \"T*N.z\"",
        "torque = \"T\"",
        ModelErrorKind::Type,
        "T\"",
        "scalar where a vector",
    );
    bad(
        "pos = \"l*A.x\"",
        "pos = \"A.x*A.y\"",
        ModelErrorKind::Type,
        "A.x*A.y",
        "multiplies two vectors",
    );
    bad(
        "pos = \"l*A.x\"",
        "pos = \"l + A.x\"",
        ModelErrorKind::Type,
        "l + A.x",
        "adds a scalar and a vector",
    );
    bad(
        "angle = \"q\"",
        "angle = \"sin(N.x)\"",
        ModelErrorKind::Type,
        "N.x)",
        "vector where a scalar",
    );
    bad(
        "angle = \"q\"",
        "angle = \"A\"",
        ModelErrorKind::Type,
        "A\"\nang",
        "is a frame",
    );
    bad(
        "angle = \"q\"",
        "angle = \"u'\"",
        ModelErrorKind::Type,
        "u'",
        "only coordinates",
    );
    bad(
        "mass = \"m\"",
        "mass = \"m*q\"",
        ModelErrorKind::Type,
        "q\"\n[[loads",
        "only parameters",
    );
    bad(
        "angle = \"q\"",
        "angle = \"dot(N.x)\"",
        ModelErrorKind::Type,
        "dot(N.x)",
        "takes 2",
    );
}

#[test]
fn use_before_declaration() {
    // A frame may not use a point or frame declared below it.
    bad(
        "axis = \"N.z\"",
        "axis = \"A.z\"",
        ModelErrorKind::Order,
        "A.z",
        "declared further down",
    );
    bad(
        "pos = \"l*A.x\"",
        "pos = \"l*A.x + pos(P, O)\"",
        ModelErrorKind::Order,
        "P, O",
        "declared further down",
    );
    // Later sections may use everything.
    let text = PEND.replace(
        "torque = \"T*N.z\"",
        "torque = \"T*A.z + dot(vel(P), A.y)*N.z\"",
    );
    Model::from_str(&text, "m.toml").unwrap();
}

#[test]
fn duplicates_across_namespaces() {
    bad(
        "l = 2.0",
        "A = 2.0",
        ModelErrorKind::Name,
        "\"A\"",
        "\"A\" is declared twice: as a frame here and as a parameter at 5:1",
    );
    bad(
        "independent = [\"q\"]",
        "independent = [\"t\"]",
        ModelErrorKind::Name,
        "\"t\"",
        "reserved",
    );
    bad(
        "name = \"P\"",
        "name = \"A\"",
        ModelErrorKind::Name,
        // At the duplicate name itself.
        "\"A\"\norigin",
        "declared twice",
    );
    bad(
        "independent = [\"u\"]",
        "independent = [\"q\"]",
        ModelErrorKind::Name,
        "\"q\"]\n[kin",
        "declared twice",
    );
    bad(
        "l = 2.0",
        "sin = 2.0",
        ModelErrorKind::Name,
        "sin = ",
        "reserved",
    );
    // A Rust keyword is a name like any other (issue 18); `__` stays the emitter's.
    bad(
        "l = 2.0",
        "__l = 2.0",
        ModelErrorKind::Identifier,
        "__l = ",
        "reserved for generated names",
    );
}

/// A mass may be zero (a massless body or particle, third version) but not negative or
/// non-finite.
#[test]
fn masses_must_not_be_negative() {
    bad(
        "m = 1.0",
        "m = -1.0",
        ModelErrorKind::Value,
        "m\"\n[[loads",
        "finite and not negative",
    );
    bad(
        "mass = \"m\"",
        "mass = \"m - 2\"",
        ModelErrorKind::Value,
        "m - 2",
        "= -1 at",
    );
    for zero in ["mass = \"m - 1\"", "mass = \"0\""] {
        let text = PEND.replacen("mass = \"m\"", zero, 1);
        Model::from_str(&text, "m.toml").unwrap_or_else(|e| panic!("{zero}: {e}"));
    }
    bad(
        "mass = \"m\"",
        "mass = \"log(0)\"",
        ModelErrorKind::Value,
        "log(0)",
        "division by zero",
    );
}

#[test]
fn kinematics_must_be_linear_and_solvable() {
    bad(
        "\"q' - u\"",
        "\"sin(q') - u\"",
        ModelErrorKind::Equations,
        "sin(q')",
        "not linear in the rate q'",
    );
    bad(
        "\"q' - u\"",
        "\"q'*q' - u\"",
        ModelErrorKind::Equations,
        "q'*q'",
        "not linear",
    );
    bad(
        "\"q' - u\"",
        "\"q - u\"",
        ModelErrorKind::Equations,
        "[kinematics]",
        "cannot be solved",
    );
    bad(
        "\"q' - u\"",
        "\"q' - u\", \"q\"",
        ModelErrorKind::Equations,
        "[kinematics]",
        "2 kinematic equations for 1",
    );
    // q' times a state is linear.
    let ok = PEND.replace("\"q' - u\"", "\"(2 + cos(q))*q' - u\"");
    Model::from_str(&ok, "m.toml").unwrap();
}

#[test]
fn constraint_counts_and_forms() {
    let dep = |extra: &str| {
        PEND.replace(
            "independent = [\"u\"]",
            &format!("independent = [\"u\"]\n{extra}"),
        )
    };
    let text = dep("dependent = [\"w\"]");
    let e = Model::from_str(&text, "m.toml").unwrap_err();
    assert_eq!(e.kind, ModelErrorKind::Equations, "{e}");
    assert!(e.message.contains("0 velocity-level constraints"), "{e}");
    let text = format!("{PEND}[constraints]\nconfiguration = [\"q - 1\"]\n");
    let e = Model::from_str(&text, "m.toml").unwrap_err();
    assert!(
        e.message
            .contains("1 configuration constraints for 0 dependent"),
        "{e}"
    );
    assert_eq!(
        e.line,
        text.lines().position(|l| l == "[constraints]").unwrap() + 1
    );
    // velocity constraints linear in u; configuration constraints free of u and q'.
    let base = dep("dependent = [\"w\"]");
    let text = format!("{base}[constraints]\nvelocity = [\"u*w - 1\"]\n");
    let e = Model::from_str(&text, "m.toml").unwrap_err();
    assert_eq!(e.kind, ModelErrorKind::Equations, "{e}");
    assert!(e.message.contains("not linear in the speed"), "{e}");
    assert_eq!(e.column, 14, "{e}"); // velocity = ["u*w - 1"]: the u
    let text = format!("{base}[constraints]\nconfiguration = [\"q - u\"]\n");
    let e = Model::from_str(&text, "m.toml").unwrap_err();
    assert_eq!(e.kind, ModelErrorKind::Type, "{e}");
    assert!(e.message.contains("coordinates only"), "{e}");
    let text = format!("{base}[constraints]\nconfiguration = [\"q'\"]\n");
    let e = Model::from_str(&text, "m.toml").unwrap_err();
    assert!(e.message.contains("rate"), "{e}");
}

#[test]
fn sections_are_checked() {
    bad(
        "q = { q = \"pi/2\" }",
        "q = { u = 1 }",
        ModelErrorKind::Name,
        "u = 1",
        "not one of the coordinates",
    );
    bad(
        "q = { q = \"pi/2\" }",
        "q = { q = \"q\" }",
        ModelErrorKind::Type,
        "q\" }",
        "only parameters",
    );
    bad(
        "chains = [[\"O\", \"P\"]]",
        "chains = [[\"O\", \"X\"]]",
        ModelErrorKind::Name,
        "\"X\"",
        "not a declared point",
    );
    bad(
        "chains = [[\"O\", \"P\"]]",
        "view = \"xx\"",
        ModelErrorKind::Value,
        "\"xx\"",
        "not a plane",
    );
}

#[test]
fn the_model_api() {
    let mut m = Model::from_str(PEND, "m.toml").unwrap();
    assert_eq!(m.parameter_names(), ["m", "l", "g"]);
    assert_eq!(m.parameters(), [1.0, 2.0, 9.81]);
    assert_eq!(m.coordinate_names(), ["q"]);
    assert_eq!(m.input_names(), ["T"]);
    assert_eq!(m.operating_point().q, [std::f64::consts::FRAC_PI_2]);
    assert_eq!(m.simulation().u0, [0.0]);
    assert_eq!(m.visual().chains, [vec![0, 1]]);
    m.set_parameter("l", 3.0).unwrap();
    let mut ctx = Context::new();
    let eom = m.derive(&mut ctx).unwrap();
    assert_eq!(eom.default_params, [1.0, 3.0, 9.81]);
    assert_eq!(eom.points.len(), 2);
    // P at l A.x: at q = 0.3, (3 cos 0.3, 3 sin 0.3, 0).
    let mut ev = Evaluator::new();
    for (&s, &v) in eom.params.iter().zip(&eom.default_params) {
        ev.set(&ctx, s, v);
    }
    ev.set(&ctx, eom.q[0], 0.3);
    let p = ev.eval(&ctx, &eom.points[1].1).unwrap();
    assert!((p[0] - 3.0 * 0.3f64.cos()).abs() < 1e-15 && (p[1] - 3.0 * 0.3f64.sin()).abs() < 1e-15);
    assert!(eom.energy.is_some());
    // expand: the printed document reads back as the same model.
    let again = Model::from_str(&m.to_toml_string(), "again.toml").unwrap();
    assert_eq!(again, m);
    assert_eq!(again.parameters(), [1.0, 3.0, 9.81]);
}
