//! A model at other parameter values ([`Model::set_parameter`]) and its structure key.

use super::tests_general::PEND;
use super::{Model, ModelErrorKind};

/// `tests_general`'s swinging bob with a fourth parameter `w`, a mass of `2*m`, and an
/// operating point and start that depend on the parameters: u = w/l, q0 = π/l.
fn pend() -> String {
    let edits = [
        ("g = 9.81\n", "g = 9.81\nw = 0.5\n"),
        ("mass = \"m\"", "mass = \"2*m\""),
        (
            "[operating_point]\nq = { q = \"pi/2\" }",
            "[operating_point]\nu = { u = \"w/l\" }\n[simulation]\nq0 = { q = \"pi/l\" }",
        ),
    ];
    edits.iter().fold(PEND.to_string(), |text, (from, to)| {
        assert!(text.contains(from), "{from:?}");
        text.replacen(from, to, 1)
    })
}

/// The operating point and the starts are evaluated at the new values: u = w/l, q0 = π/l.
#[test]
fn values_follow_the_parameters() {
    let mut m = Model::from_str(&pend(), "p.toml").unwrap();
    assert_eq!(m.operating_point().u, [0.25]);
    m.set_parameter("l", 4.0).unwrap();
    assert_eq!(m.operating_point().u, [0.125]);
    assert_eq!(m.simulation().q0, [std::f64::consts::PI / 4.0]);
    m.set_parameter("w", -1.0).unwrap();
    assert_eq!(m.operating_point().u, [-0.25]);
}

/// A value that makes a mass non-positive, or the operating point or a start infinite,
/// is refused with the offending expression named, and the model keeps its old values.
#[test]
fn values_are_checked_again() {
    let mut m = Model::from_str(&pend(), "p.toml").unwrap();
    let e = m.set_parameter("m", -0.5).unwrap_err();
    assert_eq!(e.kind, ModelErrorKind::Value);
    assert!(e.message.contains("with m = -0.5"), "{e}");
    assert!(e.message.contains("mass \"2*m\" = -1"), "{e}");
    let e = m.set_parameter("l", 0.0).unwrap_err();
    assert_eq!(e.kind, ModelErrorKind::Value);
    assert!(e.message.contains("operating_point.u.u"), "{e}");
    assert_eq!(m.parameters(), [1.0, 2.0, 9.81, 0.5]);
    let start_only = pend().replace("u = { u = \"w/l\" }", "u = { u = \"w\" }");
    let mut m = Model::from_str(&start_only, "p.toml").unwrap();
    let e = m.set_parameter("l", 0.0).unwrap_err();
    assert!(e.message.contains("simulation.q0.q"), "{e}");
}

/// The structure key ignores what the generated code takes at run time (parameter values,
/// operating point, starts, name, description) and sees everything else.
#[test]
fn structure_keys() {
    let m = Model::from_str(&pend(), "p.toml").unwrap();
    let key = m.structure_key();
    let mut other = m.clone();
    other.set_parameter("l", 3.0).unwrap();
    assert_eq!(other.structure_key(), key);
    let renamed = pend()
        .replace("name = \"pend\"", "name = \"other\"\ndescription = \"d\"")
        .replace("u = { u = \"w/l\" }", "u = { u = \"1\" }")
        .replace("q0 = { q = \"pi/l\" }", "q0 = { q = \"1\" }");
    assert_eq!(
        Model::from_str(&renamed, "p.toml").unwrap().structure_key(),
        key
    );
    for (from, to) in [
        ("mass = \"2*m\"", "mass = \"3*m\""),
        ("pos = \"l*A.x\"", "pos = \"l*A.y\""),
        ("w = 0.5\n", "w = 0.5\nk = 1.0\n"),
    ] {
        let text = pend().replace(from, to);
        let changed = Model::from_str(&text, "p.toml").unwrap();
        assert_ne!(changed.structure_key(), key, "{from} → {to}");
    }
}
