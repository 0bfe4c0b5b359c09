//! A model at other parameter values ([`Model::set_parameter`]) and its structure key.

use super::{Model, ModelErrorKind};

/// A pendulum whose operating point and start depend on its parameters.
const PEND: &str = r#"name = "pend"
gravity = "-g*N.y"
[parameters]
m = 1.0
l = 2.0
g = 9.81
w = 0.5
[coordinates]
independent = ["q"]
[speeds]
independent = ["u"]
[kinematics]
equations = ["q' - u"]
[[frames]]
name = "A"
parent = "N"
axis = "N.z"
angle = "q"
ang_vel = "u*N.z"
[[points]]
name = "P"
origin = "O"
pos = "l*A.x"
v2pt = ["O", "A"]
[[particles]]
name = "bob"
point = "P"
mass = "2*m"
[operating_point]
u = { u = "w/l" }
[simulation]
q0 = { q = "pi/l" }
"#;

/// The operating point and the starts are evaluated at the new values: u = w/l, q0 = π/l.
#[test]
fn values_follow_the_parameters() {
    let mut m = Model::from_str(PEND, "p.toml").unwrap();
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
    let mut m = Model::from_str(PEND, "p.toml").unwrap();
    let e = m.set_parameter("m", -0.5).unwrap_err();
    assert_eq!(e.kind, ModelErrorKind::Value);
    assert!(e.message.contains("with m = -0.5"), "{e}");
    assert!(e.message.contains("mass \"2*m\" = -1"), "{e}");
    let e = m.set_parameter("l", 0.0).unwrap_err();
    assert_eq!(e.kind, ModelErrorKind::Value);
    assert!(e.message.contains("operating_point.u.u"), "{e}");
    assert_eq!(m.parameters(), [1.0, 2.0, 9.81, 0.5]);
    let start_only = PEND.replace("u = { u = \"w/l\" }", "u = { u = \"w\" }");
    let mut m = Model::from_str(&start_only, "p.toml").unwrap();
    let e = m.set_parameter("l", 0.0).unwrap_err();
    assert!(e.message.contains("simulation.q0.q"), "{e}");
}

/// The structure key ignores what the generated code takes at run time (parameter values,
/// operating point, starts, name, description) and sees everything else.
#[test]
fn structure_keys() {
    let m = Model::from_str(PEND, "p.toml").unwrap();
    let key = m.structure_key();
    let mut other = m.clone();
    other.set_parameter("l", 3.0).unwrap();
    assert_eq!(other.structure_key(), key);
    let renamed = PEND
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
        let text = PEND.replace(from, to);
        let changed = Model::from_str(&text, "p.toml").unwrap();
        assert_ne!(changed.structure_key(), key, "{from} → {to}");
    }
}
