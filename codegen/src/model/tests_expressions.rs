//! `[expressions]` and names (issue 18): what the CLI tests cannot see from outside.

use super::{Model, ModelErrorKind};

const BELT: &str = include_str!("../../../models/belt_friction.toml");
const KW: &str = include_str!("../../../models/keyword_names.toml");

fn err(text: &str) -> super::ModelError {
    Model::from_str(text, "m.toml").expect_err("expected an error")
}

/// A constant expression is usable where constants are: the operating point (`rest`) is
/// `xs − 3/10` and follows a parameter change; a non-constant one is refused there.
#[test]
fn constant_expressions_in_constant_places() {
    let mut m = Model::from_str(BELT, "belt.toml").unwrap();
    assert_eq!(m.operating_point().q, vec![0.5 - 0.3, 0.3]);
    m.set_parameter("xs", 1.0).unwrap();
    assert_eq!(m.operating_point().q, vec![0.7, 0.3]);
    assert_eq!(m.constant("2*rest"), 1.4);
    let e = err(&BELT.replace("q = { x = \"rest\"", "q = { x = \"dx\""));
    assert_eq!(e.kind, ModelErrorKind::Type, "{e}");
    assert!(
        e.message
            .contains("\"dx\" is an expression that uses the coordinate \"th\""),
        "{e}"
    );
}

/// A configuration constraint may not use an expression with a speed; the error is at the
/// use and names the speed.
#[test]
fn configuration_constraints_and_speeds() {
    let text = BELT
        .replace(
            "independent = [\"x\", \"th\"]",
            "independent = [\"x\"]\ndependent = [\"th\"]",
        )
        .replace(
            "independent = [\"v\", \"w\"]",
            "independent = [\"v\"]\ndependent = [\"w\"]",
        )
        .replace(
            "[[frames]]",
            "[constraints]\nconfiguration = [\"th - x + 0*friction\"]\n\n[[frames]]",
        );
    let e = err(&text);
    assert!(
        e.message
            .contains("\"friction\" is an expression that uses the coordinate rate of \"x\"")
            && e.message.contains("configuration constraint"),
        "{e}"
    );
}

/// Keywords are accepted as every kind of name and reported as written; the model's name
/// may not be one.
#[test]
fn keywords_as_names() {
    let m = Model::from_str(KW, "kw.toml").unwrap();
    assert_eq!(m.parameter_names()[1..4], ["type", "self", "crate"]);
    let e = err(&KW.replace("name = \"keyword_names\"", "name = \"Self\""));
    assert_eq!(e.kind, ModelErrorKind::Identifier, "{e}");
    assert!(e.message.contains("\"Self_\" would work"), "{e}");
    // `__` stays reserved for generated names; `_` alone is no name.
    let e = err(&KW.replace("type = 0.7", "__type = 0.7"));
    assert!(e.message.contains("reserved for generated names"), "{e}");
}

/// The non-smooth names are reserved as the other functions' are.
#[test]
fn function_names_are_reserved() {
    let e = err(&BELT.replace("cd = 0.2", "cd = 0.2\nsign = 1.0"));
    assert!(e.message.contains("it is reserved"), "{e}");
}
