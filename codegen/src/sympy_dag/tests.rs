//! The reader on small hand-written DAGs: values against direct `f64` formulas (the
//! reference evaluator on the read nodes), sharing (a repeated subtree is one id), every
//! error kind, and PyDy's forms with their shape errors.

use super::ode::{Atoms, Forms, equations};
use super::{Dag, DagError, read};
use crate::expr::hash::FxHashMap;
use crate::expr::{Context, Evaluator, ExprId, Matrix};

/// Nodes as `(kind, text, children)`.
fn dag_of(nodes: &[(&str, &str, &[u32])]) -> (Vec<String>, Vec<String>, Vec<u32>, Vec<u32>) {
    let kinds = nodes.iter().map(|n| n.0.to_string()).collect();
    let texts = nodes.iter().map(|n| n.1.to_string()).collect();
    let arity = nodes.iter().map(|n| n.2.len() as u32).collect();
    let children = nodes.iter().flat_map(|n| n.2.iter().copied()).collect();
    (kinds, texts, arity, children)
}

fn read_nodes(
    ctx: &mut Context,
    nodes: &[(&str, &str, &[u32])],
    bind: &[(u32, ExprId)],
) -> Result<Vec<ExprId>, DagError> {
    let (kinds, texts, arity, children) = dag_of(nodes);
    let dag = Dag {
        kinds: &kinds,
        texts: &texts,
        arity: &arity,
        children: &children,
    };
    let bindings: FxHashMap<u32, ExprId> = bind.iter().copied().collect();
    read(ctx, &dag, &bindings)
}

fn value(ctx: &Context, e: ExprId, x: ExprId, xv: f64) -> f64 {
    let mut ev = Evaluator::new();
    ev.set(ctx, x, xv);
    ev.eval(ctx, &[e]).unwrap()[0]
}

/// `x*(x + 1)**2 + sin(x)**(3/2) + 0.1*x**(1/3) + sec(x) + atan2(x, pi) + E` with `x + 1`
/// shared; the Float is 0.1's exact binary fraction, so it is 0.1 exactly.
#[test]
fn values_and_sharing() {
    let mut ctx = Context::new();
    let x = ctx.symbol("x").unwrap();
    let nodes: &[(&str, &str, &[u32])] = &[
        ("Symbol", "x", &[]),                                 // 0
        ("Integer", "1", &[]),                                // 1
        ("Add", "", &[0, 1]),                                 // 2: x + 1
        ("Integer", "2", &[]),                                // 3
        ("Pow", "", &[2, 3]),                                 // 4
        ("Mul", "", &[0, 4]),                                 // 5
        ("sin", "", &[0]),                                    // 6
        ("Rational", "3/2", &[]),                             // 7
        ("Pow", "", &[6, 7]),                                 // 8
        ("Float", "3602879701896397/36028797018963968", &[]), // 9: 0.1
        ("Rational", "1/3", &[]),                             // 10
        ("Pow", "", &[0, 10]),                                // 11
        ("Mul", "", &[9, 11]),                                // 12
        ("sec", "", &[0]),                                    // 13
        ("Pi", "", &[]),                                      // 14
        ("atan2", "", &[0, 14]),                              // 15
        ("Exp1", "", &[]),                                    // 16
        ("Add", "", &[5, 8, 12, 13, 15, 16]),                 // 17
        ("Add", "", &[1, 0]),                                 // 18: x + 1 again
    ];
    let ids = read_nodes(&mut ctx, nodes, &[(0, x)]).unwrap();
    assert_eq!(ids[2], ids[18], "structurally equal nodes are one id");
    let xv = 0.7f64;
    let want = xv * (xv + 1.0).powi(2)
        + xv.sin().powf(1.5)
        + 0.1 * xv.powf(1.0 / 3.0)
        + 1.0 / xv.cos()
        + xv.atan2(std::f64::consts::PI)
        + std::f64::consts::E;
    let got = value(&ctx, ids[17], x, xv);
    // A few roundings apart (powf vs sqrt·cube, exp(log/3) vs cbrt): 1e-14 relative.
    assert!((got - want).abs() <= 1e-14 * want.abs(), "{got} vs {want}");
    assert_eq!(ctx.as_num(ids[9]).unwrap().to_f64(), 0.1);
}

#[test]
fn errors_name_the_problem() {
    let mut ctx = Context::new();
    let e = read_nodes(
        &mut ctx,
        &[("Integer", "1", &[]), ("Piecewise", "", &[0])],
        &[],
    );
    assert_eq!(
        e.unwrap_err(),
        DagError::UnknownNode {
            kind: "Piecewise".into()
        }
    );
    let e = read_nodes(&mut ctx, &[("Symbol", "k", &[])], &[]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "`k` is not among the coordinates, speeds, constants or specifieds"
    );
    let e = read_nodes(
        &mut ctx,
        &[("Derivative", "Derivative(q1(t), t)", &[])],
        &[],
    );
    assert!(matches!(e, Err(DagError::Unbound { .. })));
    let big = "1".repeat(50);
    let e = read_nodes(&mut ctx, &[("Integer", &big, &[])], &[]).unwrap_err();
    assert!(matches!(e, DagError::Number { .. }), "{e}");
    let e = read_nodes(&mut ctx, &[("Integer", "1", &[]), ("Pow", "", &[0])], &[]);
    assert!(matches!(e, Err(DagError::Arity { .. })));
    let e = read_nodes(&mut ctx, &[("Add", "", &[3])], &[]);
    assert!(matches!(e, Err(DagError::Malformed(_))));
    let e = read_nodes(
        &mut ctx,
        &[("Integer", "1", &[]), ("Rational", "1/0", &[])],
        &[],
    );
    assert!(matches!(e, Err(DagError::Number { .. })));
}

/// Form [3] is `diag(I, M)`, `[G; F]`; bad shapes are errors naming the matrix.
#[test]
fn pydy_forms() {
    let mut ctx = Context::new();
    let a = Atoms::new(&mut ctx, 1, 1, 0, 1).unwrap();
    let (q, u, p) = (a.q[0], a.u[0], a.p[0]);
    let f = ctx.mul(p, q);
    let forms = Forms {
        rhs: Matrix::column(vec![f]),
        mass: Some(Matrix::column(vec![p])),
        qdot: Some(Matrix::column(vec![u])),
    };
    let eom = equations(&mut ctx, "m", &a, &forms).unwrap();
    assert_eq!(
        eom.mass_matrix_full.data,
        vec![ctx.one(), ctx.zero(), ctx.zero(), p]
    );
    assert_eq!(eom.forcing_full.data, vec![u, f]);
    assert_eq!(eom.mass_matrix.data, vec![p]);
    let bad = Forms {
        rhs: Matrix::column(vec![f, f]),
        mass: Some(Matrix {
            rows: 2,
            cols: 1,
            data: vec![p, p],
        }),
        qdot: None,
    };
    let e = equations(&mut ctx, "m", &a, &bad).unwrap_err();
    assert_eq!(
        e.to_string(),
        "the mass matrix must be square, got shape (2, 1)"
    );
    let bad = Forms {
        rhs: Matrix::column(vec![f]),
        mass: None,
        qdot: None,
    };
    let e = equations(&mut ctx, "m", &a, &bad).unwrap_err();
    assert_eq!(
        e.to_string(),
        "the right-hand side has shape (1, 1), expected (2, 1)"
    );
}
