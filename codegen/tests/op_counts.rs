//! Operation counts of `mass_matrix_full` + `forcing_full`, optimized as one program (what
//! `pydy-gen stats` prints as "joint"), for every shipped model: pinned as upper bounds
//! (a pass that gets worse fails here), and set against SymPy 1.14's joint `cse` of the
//! same matrices from `model_sympy.py` (`tests/data/sympy_cse_ops.json`, written by
//! `tools/sympy_cse_ops.py`; the same file `stats` reads).
//!
//! Both counts follow one rule: each emitted `+ − × ÷`, negation and call is one operation,
//! inputs and constants are free (`ir::OpCounts`; `emitted_ops` in the script counts SymPy's
//! `cse` output the same way, not by SymPy's `count_ops`, which also counts `q1(t)` as a call
//! and a Rational as a division).
//!
//! Where we stand: at most SymPy's count on every pinned model ([`ABOVE_SYMPY`] is empty);
//! the bicycle also stays below PyDy's published 2367.

use pydy_codegen::expr::Context;
use pydy_codegen::model::Model;

/// Our joint count per model, as measured when pinned (upper bounds).
const PINNED: [(&str, usize); 36] = [
    ("belt_friction", 36),
    ("cart_pendulum_1", 14),
    ("cart_pendulum_10", 505),
    ("cart_pendulum_10_balanced", 505),
    ("cart_pendulum_2", 44),
    ("cart_pendulum_2_general", 44),
    ("cart_pendulum_5", 175),
    ("cart_pendulum_6_balanced", 229),
    ("cart_pendulum_8_balanced", 355),
    ("cart_pendulum_joints", 44),
    ("double_pendulum_spring_damper", 18),
    ("forced_oscillator", 4),
    ("four_bar", 237),
    ("gimbal_rate_slip", 349),
    ("gimbal_zxy", 55),
    ("joints_chaos_pendulum", 37),
    ("joints_cylindrical_collar", 12),
    ("joints_double_pendulum", 32),
    ("joints_four_bar", 233),
    ("joints_planar_puck", 73),
    ("joints_spherical_pendulum", 131),
    ("joints_spring_damper", 23),
    ("joints_welded_pendulum", 22),
    ("keyword_names", 185),
    ("multi_mass_spring_damper", 22),
    ("one_dof", 4),
    ("parallel_axis", 13),
    ("pendulum", 7),
    ("pendulum_rotor", 8),
    ("rolling_disc", 31),
    ("rolling_disc_dependent", 85),
    ("rolling_disc_nonminimal", 149),
    ("system_cart_pendulum", 14),
    ("two_dof", 9),
    ("two_wheeled_cart_incline", 39),
    ("whipple_bicycle", 1532),
];

/// The pinned models where we still take more operations than SymPy (the target
/// is none, and none is left). A ratchet: any other model above SymPy's count fails, and so
/// does a model listed here that is no longer above it (remove it from the list).
const ABOVE_SYMPY: [&str; 0] = [];

/// Shipped models without a pin, and why.
const NOT_PINNED: [(&str, &str); 3] = [
    (
        "cart_pendulum_20",
        "SymPy's joint cse took more than 5 minutes",
    ),
    ("four_gimbals", "SymPy's joint cse took more than 4 minutes"),
    (
        "whipple_bicycle_balance",
        "SymPy's joint cse took more than 20 minutes under load",
    ),
];

/// Moore's PyDy Whipple bicycle: 2 367 operations after CSE (the figure).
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
        let listed = ABOVE_SYMPY.contains(&name);
        if ours > theirs && !listed {
            worse.push(format!("{name}: {ours} ops > SymPy's {theirs}"));
        }
        if ours <= theirs && listed {
            worse.push(format!(
                "{name}: {ours} ops ≤ SymPy's {theirs}: remove it from ABOVE_SYMPY"
            ));
        }
    }
    assert!(worse.is_empty(), "op counts too high: {worse:?}");
}

/// Every shipped model is pinned, or named in [`NOT_PINNED`] with the reason: a model
/// added without a SymPy count fails here.
#[test]
fn every_shipped_model_is_pinned() {
    let mut missing = Vec::new();
    for entry in std::fs::read_dir("../models").unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let name = path.file_stem().unwrap().to_str().unwrap().to_string();
        let known = PINNED.iter().any(|p| p.0 == name) || NOT_PINNED.iter().any(|p| p.0 == name);
        if !known {
            missing.push(name);
        }
    }
    assert!(
        missing.is_empty(),
        "models without an op-count pin: {missing:?}"
    );
}

#[test]
fn fewer_operations_than_pydy_on_the_bicycle() {
    let bike = joint_ops("whipple_bicycle");
    assert!(
        bike < PYDY_BICYCLE,
        "bicycle: {bike} ≥ PyDy's {PYDY_BICYCLE}"
    );
}
