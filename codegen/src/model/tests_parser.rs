//! Tests of the expression language's parser and values: precedence, exact decimals, every
//! function against `f64`, spans, and bounded nesting.

use super::parse::{AstKind, BinOp, parse};
use super::tests_general::bad;
use super::*;
use crate::expr::Rational;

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
