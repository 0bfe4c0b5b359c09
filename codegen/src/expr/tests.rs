//! Canonical forms, trigonometric parity and poisoning.

use super::*;

#[test]
fn sums_are_canonical() {
    let mut c = Context::new();
    let x = c.symbol("x").unwrap();
    let y = c.symbol("y").unwrap();
    let z = c.symbol("z").unwrap();
    let xy = c.add(x, y);
    let a = c.add(xy, z);
    let yz = c.add(y, z);
    let b = c.add(x, yz);
    let zx = c.add(z, x);
    let d = c.add(zx, y);
    assert_eq!(a, b);
    assert_eq!(a, d);
    // x + x = 2x, x - x = 0
    let xx = c.add(x, x);
    let two = c.int(2);
    let tx = c.mul(two, x);
    assert_eq!(xx, tx);
    let z0 = c.sub(x, x);
    assert!(c.is_zero(z0));
}

#[test]
fn products_are_canonical_and_distribute_numbers() {
    let mut c = Context::new();
    let x = c.symbol("x").unwrap();
    let y = c.symbol("y").unwrap();
    let xy = c.mul(x, y);
    let yx = c.mul(y, x);
    assert_eq!(xy, yx);
    let x2 = c.mul(x, x);
    let p2 = c.pow(x, 2);
    assert_eq!(x2, p2);
    let inv = c.pow(x, -1);
    let xi = c.mul(x, inv);
    assert_eq!(xi, c.one());
    let s = c.add(x, y);
    let three = c.int(3);
    let t = c.mul(three, s);
    let t3x = c.mul(three, x);
    let t3y = c.mul(three, y);
    let t3 = c.add(t3x, t3y);
    assert_eq!(t, t3);
    let zero = c.zero();
    let zs = c.mul(zero, s);
    assert!(c.is_zero(zs));
}

#[test]
fn trig_parity() {
    let mut c = Context::new();
    let x = c.symbol("x").unwrap();
    let nx = c.neg(x);
    let s = c.sin(nx);
    let sx = c.sin(x);
    let nsx = c.neg(sx);
    assert_eq!(s, nsx);
    let (cn, cx) = (c.cos(nx), c.cos(x));
    assert_eq!(cn, cx);
    let z = c.zero();
    let sz = c.sin(z);
    assert!(c.is_zero(sz));
    let cz = c.cos(z);
    assert_eq!(cz, c.one());
}

#[test]
fn overflow_poisons_and_is_reported() {
    let mut c = Context::new();
    let big = c.num(Rational::int(i128::MAX / 2 + 1));
    let x = c.symbol("x").unwrap();
    let a = c.mul(big, x);
    let b = c.add(a, a);
    assert!(matches!(c.node(b), Node::Poison));
    assert!(c.check().is_err());
}

#[test]
fn symbol_kinds_do_not_clash_silently() {
    let mut c = Context::new();
    c.symbol("q").unwrap();
    assert!(c.dynamic_symbol("q").is_err());
}
