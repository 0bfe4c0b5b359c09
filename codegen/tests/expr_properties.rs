//! Property tests of the symbolic core:
//! * evaluation of the canonical DAG agrees with a naive evaluator of the unsimplified tree
//!   (canonicalization changes the *form*, never the value);
//! * symbolic derivatives agree with central finite differences;
//! * canonical forms are unique: sums and products built in any order or grouping intern to
//!   the same node.

use proptest::prelude::*;
use pydy_codegen::expr::{Context, Evaluator, ExprId};

/// An unsimplified expression tree over three symbols `x0, x1, x2`.
#[derive(Clone, Debug)]
enum Tree {
    Sym(usize),
    Int(i64),
    Add(Box<Tree>, Box<Tree>),
    Sub(Box<Tree>, Box<Tree>),
    Mul(Box<Tree>, Box<Tree>),
    /// `a / (2 + sin b)`: a division whose denominator stays away from zero.
    SafeDiv(Box<Tree>, Box<Tree>),
    Pow(Box<Tree>, u8),
    Neg(Box<Tree>),
    Sin(Box<Tree>),
    Cos(Box<Tree>),
}

fn tree() -> impl Strategy<Value = Tree> {
    let leaf = prop_oneof![
        (0usize..3).prop_map(Tree::Sym),
        (-3i64..4).prop_map(Tree::Int)
    ];
    leaf.prop_recursive(4, 32, 2, |inner| {
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Tree::Add(Box::new(a), Box::new(b))),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Tree::Sub(Box::new(a), Box::new(b))),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Tree::Mul(Box::new(a), Box::new(b))),
            (inner.clone(), inner.clone())
                .prop_map(|(a, b)| Tree::SafeDiv(Box::new(a), Box::new(b))),
            (inner.clone(), 0u8..4).prop_map(|(a, k)| Tree::Pow(Box::new(a), k)),
            inner.clone().prop_map(|a| Tree::Neg(Box::new(a))),
            inner.clone().prop_map(|a| Tree::Sin(Box::new(a))),
            inner.prop_map(|a| Tree::Cos(Box::new(a))),
        ]
    })
}

fn build(c: &mut Context, t: &Tree, syms: &[ExprId]) -> ExprId {
    match t {
        Tree::Sym(i) => syms[*i],
        Tree::Int(k) => c.int(*k),
        Tree::Add(a, b) => {
            let (a, b) = (build(c, a, syms), build(c, b, syms));
            c.add(a, b)
        }
        Tree::Sub(a, b) => {
            let (a, b) = (build(c, a, syms), build(c, b, syms));
            c.sub(a, b)
        }
        Tree::Mul(a, b) => {
            let (a, b) = (build(c, a, syms), build(c, b, syms));
            c.mul(a, b)
        }
        Tree::SafeDiv(a, b) => {
            let (a, b) = (build(c, a, syms), build(c, b, syms));
            let s = c.sin(b);
            let two = c.int(2);
            let d = c.add(two, s);
            c.div(a, d)
        }
        Tree::Pow(a, k) => {
            let a = build(c, a, syms);
            c.pow(a, *k as i32)
        }
        Tree::Neg(a) => {
            let a = build(c, a, syms);
            c.neg(a)
        }
        Tree::Sin(a) => {
            let a = build(c, a, syms);
            c.sin(a)
        }
        Tree::Cos(a) => {
            let a = build(c, a, syms);
            c.cos(a)
        }
    }
}

/// Naive recursive evaluation: `(value, magnitude)` where the magnitude bounds the size of
/// the intermediate quantities (|a|+|b| for sums), to scale float tolerances.
fn naive(t: &Tree, x: &[f64; 3]) -> (f64, f64) {
    match t {
        Tree::Sym(i) => (x[*i], x[*i].abs()),
        Tree::Int(k) => (*k as f64, (*k as f64).abs()),
        Tree::Add(a, b) | Tree::Sub(a, b) => {
            let (va, ma) = naive(a, x);
            let (vb, mb) = naive(b, x);
            let v = if matches!(t, Tree::Add(..)) {
                va + vb
            } else {
                va - vb
            };
            (v, ma + mb)
        }
        Tree::Mul(a, b) => {
            let (va, ma) = naive(a, x);
            let (vb, mb) = naive(b, x);
            (va * vb, ma * mb)
        }
        Tree::SafeDiv(a, b) => {
            let (va, ma) = naive(a, x);
            let (vb, _) = naive(b, x);
            (va / (2.0 + vb.sin()), ma)
        }
        Tree::Pow(a, k) => {
            let (va, ma) = naive(a, x);
            (va.powi(*k as i32), ma.powi(*k as i32).max(1.0))
        }
        Tree::Neg(a) => {
            let (v, m) = naive(a, x);
            (-v, m)
        }
        Tree::Sin(a) => (naive(a, x).0.sin(), 1.0),
        Tree::Cos(a) => (naive(a, x).0.cos(), 1.0),
    }
}

fn setup() -> (Context, Vec<ExprId>) {
    let mut c = Context::new();
    let syms = (0..3)
        .map(|i| c.symbol(&format!("x{i}")).unwrap())
        .collect();
    (c, syms)
}

fn eval_at(c: &Context, syms: &[ExprId], e: ExprId, x: &[f64; 3]) -> f64 {
    let mut ev = Evaluator::new();
    for (s, v) in syms.iter().zip(x) {
        ev.set(c, *s, *v);
    }
    ev.eval(c, &[e]).unwrap()[0]
}

fn point() -> impl Strategy<Value = [f64; 3]> {
    [-1.5f64..1.5, -1.5f64..1.5, -1.5f64..1.5]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// Canonicalization preserves the value. Tolerance: the DAG sums terms in a different
    /// order than the tree, so rounding differs by a few ulps of the largest intermediate
    /// (bounded by `magnitude`); 1e-12 of it leaves room for ~1e3 ulps of accumulation.
    #[test]
    fn canonical_dag_evaluates_like_the_tree(t in tree(), x in point()) {
        let (mut c, syms) = setup();
        let e = build(&mut c, &t, &syms);
        prop_assert!(c.check().is_ok());
        let (v, mag) = naive(&t, &x);
        let got = eval_at(&c, &syms, e, &x);
        prop_assert!((got - v).abs() <= 1e-12 * (1.0 + mag), "got {got}, tree {v}, magnitude {mag}");
    }

    /// d/dx_k agrees with the central difference (f(x+h) − f(x−h)) / 2h. Its error is
    /// O(h² f''') + O(ε f / h); with h = 1e-5 both are below ~1e-6 of the expression's
    /// magnitude for these small expressions, so 1e-5 (1 + magnitude) is a safe bound that
    /// still catches any wrong rule (which errs by O(1)).
    #[test]
    fn derivatives_match_finite_differences(t in tree(), x in point(), k in 0usize..3) {
        let (mut c, syms) = setup();
        let e = build(&mut c, &t, &syms);
        let d = c.diff(e, syms[k]).unwrap();
        let h = 1e-5;
        let (mut xp, mut xm) = (x, x);
        xp[k] += h;
        xm[k] -= h;
        let fd = (naive(&t, &xp).0 - naive(&t, &xm).0) / (2.0 * h);
        let got = eval_at(&c, &syms, d, &x);
        let mag = naive(&t, &xp).1.max(naive(&t, &xm).1);
        prop_assert!((got - fd).abs() <= 1e-5 * (1.0 + mag + got.abs()), "d = {got}, fd = {fd}");
    }

    /// Commuted and regrouped sums and products intern to one node.
    #[test]
    fn canonical_forms_are_unique(ts in prop::collection::vec(tree(), 2..6), seed in any::<u64>()) {
        let (mut c, syms) = setup();
        let items: Vec<ExprId> = ts.iter().map(|t| build(&mut c, t, &syms)).collect();
        let mut shuffled = items.clone();
        // A deterministic shuffle from the seed.
        let mut s = seed | 1;
        for i in (1..shuffled.len()).rev() {
            s ^= s << 13; s ^= s >> 7; s ^= s << 17;
            shuffled.swap(i, (s % (i as u64 + 1)) as usize);
        }
        let flat = c.sum(items.iter().copied());
        let folded_left = items.iter().skip(1).fold(items[0], |a, &b| c.add(a, b));
        let folded_right = shuffled.iter().rev().skip(1).fold(*shuffled.last().unwrap(), |a, &b| c.add(b, a));
        prop_assert_eq!(flat, folded_left);
        prop_assert_eq!(flat, folded_right);
        let pflat = c.product(items.iter().copied());
        let pleft = items.iter().skip(1).fold(items[0], |a, &b| c.mul(a, b));
        let pright = shuffled.iter().rev().skip(1).fold(*shuffled.last().unwrap(), |a, &b| c.mul(b, a));
        prop_assert_eq!(pflat, pleft);
        prop_assert_eq!(pflat, pright);
    }
}
