//! Operation counts of `mass_matrix_full` + `forcing_full`, optimized as one program (what
//! `pydy-gen stats` prints as "joint"), for every shipped model: pinned as upper bounds
//! (a pass that gets worse fails here), and set against SymPy 1.14's joint `cse` of the
//! same matrices from `model_sympy.py` (`tests/data/sympy_cse_ops.json`, written by
//! `tools/sympy_cse_ops.py`; the same file `stats` reads).
//!
//! Where we stand (the issue asks for at most ½ of SymPy's on the rolling disc and the
//! gimbal, which is not reached): fewer operations than SymPy on the rolling disc (34 vs
//! 39: SymPy's expressions there are already the same tree as ours, so only algebraic
//! restructuring beyond CSE could halve them), the gimbal (55 vs 87), the dependent disc
//! (98 vs 230), the bicycle (2127 vs 3626, and below PyDy's published 2367), the cart on
//! the incline and the seed; more on the double pendulum (58 vs 21: our link velocities
//! sum in the inertial frame, SymPy's in the link frames), the four-bar and the
//! non-minimal disc (the reduced rows are scaled by det B_dep rather than divided).

use pydy_codegen::expr::Context;
use pydy_codegen::model::Model;

/// Our joint count per model, as measured when pinned (upper bounds).
const PINNED: [(&str, usize); 14] = [
    ("one_dof", 4),
    ("two_dof", 9),
    ("pendulum", 7),
    ("rolling_disc", 34),
    ("parallel_axis", 19),
    ("double_pendulum_spring_damper", 58),
    ("multi_mass_spring_damper", 23),
    ("gimbal_zxy", 55),
    ("cart_pendulum_2_general", 49),
    ("rolling_disc_dependent", 98),
    ("rolling_disc_nonminimal", 240),
    ("four_bar", 421),
    ("two_wheeled_cart_incline", 40),
    ("whipple_bicycle", 2127),
];

/// Moore's PyDy Whipple bicycle: 2 367 operations after CSE (the issue's figure).
const PYDY_BICYCLE: usize = 2367;

fn joint_ops(name: &str) -> usize {
    let m = Model::from_file(format!("../models/{name}.toml")).unwrap();
    let mut ctx = Context::new();
    let eom = m.derive(&mut ctx).unwrap();
    let c = pydy_codegen::compile(&mut ctx, &eom).unwrap();
    c.joint_full.stats.last().unwrap().counts.total()
}

fn sympy_ops() -> serde_json::Value {
    let text = std::fs::read_to_string("../tests/data/sympy_cse_ops.json").unwrap();
    serde_json::from_str(&text).unwrap()
}

#[test]
fn op_counts_stay_pinned_and_are_compared_with_sympy() {
    let sympy = sympy_ops();
    let mut worse = Vec::new();
    for (name, bound) in PINNED {
        let ours = joint_ops(name);
        let theirs = sympy[name]["ops"]
            .as_u64()
            .expect("a SymPy count for every model") as usize;
        eprintln!(
            "{name:<32} ours {ours:>5}  SymPy {theirs:>5}  ratio {:.2}",
            ours as f64 / theirs as f64
        );
        if ours > bound {
            worse.push(format!("{name}: {ours} ops > pinned {bound}"));
        }
    }
    assert!(worse.is_empty(), "op counts got worse: {worse:?}");
}

#[test]
fn fewer_operations_than_sympy_where_the_issue_measures() {
    let sympy = sympy_ops();
    for name in ["rolling_disc", "gimbal_zxy", "whipple_bicycle"] {
        let ours = joint_ops(name);
        let theirs = sympy[name]["ops"].as_u64().unwrap() as usize;
        assert!(ours < theirs, "{name}: ours {ours} ≥ SymPy's {theirs}");
    }
    let bike = joint_ops("whipple_bicycle");
    assert!(
        bike < PYDY_BICYCLE,
        "bicycle: {bike} ≥ PyDy's {PYDY_BICYCLE}"
    );
}
