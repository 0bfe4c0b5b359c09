//! Tests of the general model language: the expression parser, every class of malformed
//! model (with its located message), and the Model API.

use super::parse::{AstKind, BinOp, parse};
use super::*;
use crate::expr::{Context, Evaluator, Rational};

/// A pendulum with a torque input and every section the error tests edit (also the base of
/// `tests/cli_model_errors.rs`; their messages name its line numbers).
pub(super) const PEND: &str = include_str!("testdata/pendulum_torque.toml");

/// `PEND` with `from` replaced by `to` must fail with `kind` at the first occurrence of
/// `at` (in the edited text, after `after` if given), and the message must contain `needle`.
fn bad(from: &str, to: &str, kind: ModelErrorKind, at: &str, needle: &str) -> ModelError {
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

/// The value of the constant expression `text` with parameters `a`, `b`, `c`.
fn value_of(text: &str, vars: &[(&str, f64)]) -> f64 {
    let doc = format!(
        "name = \"x\"\n[parameters]\na = {}\nb = {}\nc = {}\n[coordinates]\nindependent = []\n\
         [speeds]\nindependent = []\n[kinematics]\nequations = []\n",
        vars[0].1, vars[1].1, vars[2].1
    );
    Model::from_str(&doc, "x.toml").unwrap().constant(text)
}

#[test]
fn precedence_and_associativity() {
    let v = |s: &str| value_of(s, &[("a", 2.0), ("b", 3.0), ("c", 5.0)]);
    assert_eq!(v("a + b * c"), 17.0);
    assert_eq!(v("(a + b) * c"), 25.0);
    assert_eq!(v("a - b - c"), -6.0); // left-associative
    assert_eq!(v("c / a / a"), 1.25);
    // Right-associative: 2^(3^2); a symbolic exponent is exp(b log a), so not exact.
    assert!((v("a ** b ** a") - 512.0).abs() < 1e-12);
    assert_eq!(v("-a ** 2"), -4.0); // -(a^2), as Python
    assert_eq!(v("a ** -1"), 0.5);
    assert_eq!(v("+a - -b"), 5.0);
    assert!((v("c ** 0.5") - 5f64.sqrt()).abs() < 1e-15);
    assert!((v("c ** (1/3)") - 5f64.powf(1.0 / 3.0)).abs() < 1e-14);
    assert!((v("2*pi") - std::f64::consts::TAU).abs() < 1e-15);
}

#[test]
fn numbers_are_exact_decimals() {
    let n = |s: &str| match parse(s).unwrap().kind {
        AstKind::Num(r) => r,
        other => panic!("{other:?}"),
    };
    assert_eq!(n("0.1"), Rational::new(1, 10).unwrap());
    assert_eq!(n("1e-3"), Rational::new(1, 1000).unwrap());
    assert_eq!(n("2.50E2"), Rational::int(250));
    assert_eq!(n(".5"), Rational::new(1, 2).unwrap());
    assert_eq!(n("0.000"), Rational::ZERO);
    assert!(parse("1e999999").is_err());
    assert!(parse("123456789012345678901234567890123456789012").is_err());
}

#[test]
fn every_function_evaluates() {
    let v = |s: &str| value_of(s, &[("a", 0.3), ("b", 0.7), ("c", 2.0)]);
    let (a, b, c) = (0.3f64, 0.7f64, 2.0f64);
    let cases: [(&str, f64); 13] = [
        ("sin(a)", a.sin()),
        ("cos(a)", a.cos()),
        ("tan(a)", a.tan()),
        ("asin(a)", a.asin()),
        ("acos(a)", a.acos()),
        ("atan(a)", a.atan()),
        ("atan2(a, b)", a.atan2(b)),
        ("sinh(a)", a.sinh()),
        ("cosh(a)", a.cosh()),
        ("tanh(a)", a.tanh()),
        ("exp(a)", a.exp()),
        ("log(c)", c.ln()),
        ("sqrt(c)", c.sqrt()),
    ];
    for (s, want) in cases {
        // 1 ulp-level agreement: the evaluator calls the same std functions.
        assert!(
            (v(s) - want).abs() <= 4.0 * f64::EPSILON * want.abs(),
            "{s}"
        );
    }
}

#[test]
fn the_parser_keeps_spans() {
    let a = parse("a + sin(b)").unwrap();
    let AstKind::Bin(BinOp::Add, l, r) = a.kind else {
        panic!()
    };
    assert_eq!(l.span, 0..1);
    assert_eq!(r.span, 4..10);
    assert_eq!(parse("q'").unwrap().kind, AstKind::Prime("q".into()));
    assert_eq!(parse("A.y").unwrap().kind, AstKind::Unit("A".into(), 1));
}

#[test]
fn nesting_is_bounded() {
    let deep = format!("{}1{}", "(".repeat(5000), ")".repeat(5000));
    let e = parse(&deep).unwrap_err();
    assert!(e.message.contains("nested"), "{e:?}");
    let long = vec!["a"; 5000].join(" + ");
    let e = parse(&long).unwrap_err();
    assert!(e.message.contains("nested"), "{e:?}");
    let minus = format!("{}a", "-".repeat(100_000));
    assert!(parse(&minus).is_err());
    bad(
        "pos = \"l*A.x\"",
        &format!("pos = \"{}l{}*A.x\"", "(".repeat(300), ")".repeat(300)),
        ModelErrorKind::Expression,
        &format!("{}l", "(".repeat(200)), // the 101st parenthesis: depth 201
        "nested more than",
    );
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

#[test]
fn the_shorthand_expands_to_a_general_model() {
    for n in [0, 1, 2, 6] {
        let m = Model::cart_pendulum(n);
        let text = m.to_toml_string();
        assert!(!text.contains("[system]"));
        let g = Model::from_str(&text, "x.toml").unwrap();
        assert_eq!(g.parameters(), m.parameters());
        assert_eq!(g.to_toml_string(), text);
        assert_eq!(g.initial_state(false), m.initial_state(false));
    }
    let m = Model::cart_pendulum(3);
    assert_eq!(m.visual().boxes, [0]);
    assert_eq!(m.visual().view, Some(View::Xy));
}
