//! The kinematics solver on large coupled blocks against SymPy: the test models of
//! `tests/data/models/kinematics/` (a dense 6 × 6 block, one irreducible 9 × 9 block, twelve
//! rates in four block-triangular 3 × 3 blocks) and their references
//! `NAME.qdot.json`, made by `tools/model_sympy.py --kinematics-only` (SymPy's
//! `KanesMethod` kinematics: `k_q̇`, `k_u`, `f_k` and the `q̇` its `LUsolve` gives, evaluated
//! at 30 digits; SymPy's full Kane equations of these models take too long to form).
//!
//! * `q̇` (the first `NQ` rows of `F_full`, whose `M_full` block there is the identity)
//!   equals SymPy's at every reference state to 1e-12 relative to `|q̇|∞` (the reference is
//!   exact to binary64 rounding; ours is a Cramer solve, an algebraically equal arrangement).
//! * Our `q̇` is finite at every state where SymPy's is (no `0/0`).
//!
//! (How `k_q̇` splits into blocks is tested on the solver itself, `mechanics/blocks.rs`.)

use pydy_codegen::expr::{Context, Evaluator};
use pydy_codegen::model::Model;
use serde_json::Value;
use std::path::{Path, PathBuf};

fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/models/kinematics")
}

fn flat(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// `q̇` of `stem` against SymPy's at every reference case.
fn check(stem: &str) {
    let model = Model::from_file(dir().join(format!("{stem}.toml"))).unwrap();
    let text = std::fs::read_to_string(dir().join(format!("{stem}.qdot.json"))).unwrap();
    let reference: Value = serde_json::from_str(&text).unwrap();
    let mut ctx = Context::new();
    let eom = model.derive(&mut ctx).unwrap();
    let nq = eom.q.len();
    let qdot: Vec<_> = eom.forcing_full.data[..nq].to_vec();
    let names = model.parameter_names();
    let cases = reference["cases"].as_array().unwrap();
    assert!(cases.len() >= 5, "{stem}: {} cases", cases.len());
    for c in cases {
        let mut ev = Evaluator::new();
        for (&p, name) in eom.params.iter().zip(&names) {
            ev.set(&ctx, p, reference["parameters"][name].as_f64().unwrap());
        }
        for (syms, key) in [(&eom.q, "q"), (&eom.u, "u"), (&eom.r, "r")] {
            let vals = flat(&c[key]);
            assert_eq!(syms.len(), vals.len(), "{stem}: {key}");
            for (&s, v) in syms.iter().zip(vals) {
                ev.set(&ctx, s, v);
            }
        }
        let t = ctx.time();
        ev.set(&ctx, t, c["t"].as_f64().unwrap());
        for i in 0..nq {
            for j in 0..nq {
                let want = if i == j { 1.0 } else { 0.0 };
                let m = ev.eval(&ctx, &[eom.mass_matrix_full.get(i, j)]).unwrap()[0];
                assert_eq!(m, want, "{stem}: M_full[{i}][{j}]");
            }
        }
        let ours = ev.eval(&ctx, &qdot).unwrap();
        let theirs = flat(&c["qdot"]);
        assert!(theirs.iter().all(|x| x.is_finite()), "{stem}: SymPy's qdot");
        assert!(
            ours.iter().all(|x| x.is_finite()),
            "{stem} case {}: our qdot {ours:?}",
            c["index"]
        );
        let scale = theirs.iter().fold(1e-300f64, |m, x| m.max(x.abs()));
        let err = ours
            .iter()
            .zip(&theirs)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs() / scale));
        assert!(
            err < 1e-12,
            "{stem} case {}: qdot rel err {err:e}",
            c["index"]
        );
    }
}

/// A dense 6 × 6 block (two bodies' rates mixed in every equation).
#[test]
fn a_dense_six_by_six_block_matches_sympy() {
    check("coupled_rates_6");
}

/// Nine rates coupled in a cycle, one irreducible block (more than the old limit of 8).
#[test]
fn nine_irreducibly_coupled_rates_match_sympy() {
    check("coupled_rates_9");
}

/// Twelve rates in four 3 × 3 blocks, each also using the block before it.
#[test]
fn twelve_rates_in_triangular_blocks_match_sympy() {
    check("coupled_rates_12");
}
