use super::*;

#[test]
fn prints_in_three_styles() {
    let mut c = Context::new();
    let m = c.symbol("m0").unwrap();
    let q = c.dynamic_symbol("q1").unwrap();
    let Node::Dyn { sym, .. } = *c.node(q) else {
        unreachable!()
    };
    let qd = c.dyn_derivative(sym, 1);
    let s = c.sin(q);
    let half = c.rational(-1, 2);
    let a = c.product([half, m, s]);
    let e = c.add(a, qd);
    let text = c.print(e, Style::Text);
    assert!(text.contains("q1'") && text.contains("sin(q1)"), "{text}");
    let sp = c.print(e, Style::Sympy);
    assert!(
        sp.contains("Derivative(q1(t), t)") && sp.contains("sin(q1(t))"),
        "{sp}"
    );
    let tex = c.print(e, Style::Latex);
    assert!(
        tex.contains("\\dot{q}_{1}") && tex.contains("\\frac{"),
        "{tex}"
    );
}

/// SymPy's printing is exact Python: rationals are `Rational(n, d)`, never `n/d` (a
/// float under `exec`).
#[test]
fn sympy_rationals_are_rational_calls() {
    let mut c = Context::new();
    let m = c.symbol("m").unwrap();
    let q = c.dynamic_symbol("q").unwrap();
    let twelfth = c.rational(1, 12);
    let e = c.mul(twelfth, m);
    assert_eq!(c.print(e, Style::Sympy), "Rational(1, 12)*m");
    assert_eq!(c.print(e, Style::Text), "1/12*m");
    let half = c.rational(-1, 2);
    let e = c.add(q, half);
    assert_eq!(c.print(e, Style::Sympy), "q(t) - Rational(1, 2)");
    assert_eq!(c.print(half, Style::Sympy), "Rational(-1, 2)");
    let inv = c.pow(m, -1);
    let e = c.mul(twelfth, inv);
    assert_eq!(c.print(e, Style::Sympy), "Rational(1, 12)/m");
}

/// The shared form names each node used more than once, once, before its uses; the
/// names avoid the context's symbols; the plain form would repeat the node.
#[test]
fn shared_form_names_repeated_subexpressions() {
    let mut c = Context::new();
    let m = c.symbol("m").unwrap();
    let x0 = c.symbol("x0").unwrap();
    let q = c.dynamic_symbol("q").unwrap();
    let s = c.sin(q);
    let a = c.add(s, m);
    let e1 = c.mul(a, x0);
    let e2 = c.mul(a, q);
    let p = c.print_shared(&[e1, e2, a], Style::Sympy);
    assert_eq!(p.definitions.len(), 1, "{p:?}");
    let (name, def) = &p.definitions[0];
    assert_eq!(name, "xx0");
    assert!(def == "m + sin(q(t))" || def == "sin(q(t)) + m", "{def}");
    assert!(
        p.roots[0].contains("xx0") && !p.roots[0].contains("sin"),
        "{p:?}"
    );
    assert!(
        p.roots[1].contains("xx0") && !p.roots[1].contains("sin"),
        "{p:?}"
    );
    assert_eq!(p.roots[2], "xx0");
    assert_eq!(c.tree_size(&[e1, e2], u64::MAX), 2 * (1 + 1 + 4));
    assert_eq!(c.tree_size(&[e1, e2], 5), 5);
}
