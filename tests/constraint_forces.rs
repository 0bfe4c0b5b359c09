//! `[outputs]` and `[constraint_forces]` through the interpreter (`InterpretedModel`) and the
//! bundled compiled code (`pydy::models::rolling_disc`):
//!
//! * constraint forces equal SymPy's `KanesMethod(u_auxiliary=…)` results written by
//!   `tools/aux_sympy.py` (`tests/data/aux/*.aux.json`) at random consistent states: the pin
//!   reaction and rod tension of a pendulum, the contact force of the rolling disc. With
//!   SymPy's accelerations fed in (`outputs_at`), the forces agree to 1e-12 relative to
//!   `max(1, max |R|)` (both sides evaluate the same Newton–Euler balance in binary64 from
//!   30-digit references, a few roundings apart); through our own `rhs` (`outputs`) to
//!   1e-11, the tolerance of `ẋ` against SymPy.
//! * `u'` outputs are the entries of `rhs` (exactly: the same numbers are copied).
//! * the energies: `kinetic_energy + potential_energy` equals `total_energy` and is conserved
//!   along a conservative run to the integrator's tolerance.

use pydy::InterpretedModel;
use pydy::codegen::expr::Context;
use pydy::codegen::model::Model;
use pydy::runtime::System;
use pydy::runtime::sim::Simulation;
use serde_json::Value;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

fn system(rel: &str) -> (Model, InterpretedModel) {
    let model = Model::from_file(root().join(rel)).unwrap();
    let mut ctx = Context::new();
    let eom = model.derive(&mut ctx).unwrap();
    let compiled = pydy::codegen::compile(&mut ctx, &eom).unwrap();
    (model, InterpretedModel::new(compiled))
}

fn reference(rel: &str) -> Value {
    let text = std::fs::read_to_string(root().join(rel)).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn nums(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// Check every case of `reference` against `sys`'s outputs named `names`.
fn check_forces(sys: &InterpretedModel, p: &[f64], refs: &Value) {
    let names: Vec<String> = refs["names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap().to_string())
        .collect();
    let all = sys.output_names();
    let idx: Vec<usize> = names
        .iter()
        .map(|n| {
            all.iter()
                .position(|a| a == n)
                .unwrap_or_else(|| panic!("no output {n}"))
        })
        .collect();
    let cases = refs["cases"].as_array().unwrap();
    assert!(cases.len() >= 5);
    for c in cases {
        let x: Vec<f64> = nums(&c["q"]).into_iter().chain(nums(&c["u"])).collect();
        let (r, t) = (nums(&c["r"]), c["t"].as_f64().unwrap());
        let want = nums(&c["forces"]);
        let scale = want.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
        // SymPy's accelerations in, the forces alone compared.
        let mut v = vec![0.0; sys.nx()];
        sys.rhs(t, &x, &r, p, &mut v);
        v[sys.nq()..].copy_from_slice(&nums(&c["udot"]));
        let mut out = vec![0.0; all.len()];
        sys.outputs_at(&x, &v, &r, t, p, &mut out);
        for (k, &i) in idx.iter().enumerate() {
            let e = (out[i] - want[k]).abs() / scale;
            assert!(
                e < 1e-12,
                "{} at t = {t}: {} vs {} ({e:.2e})",
                names[k],
                out[i],
                want[k]
            );
        }
        // Through our own rhs.
        sys.outputs(&x, &r, t, p, &mut out);
        for (k, &i) in idx.iter().enumerate() {
            let e = (out[i] - want[k]).abs() / scale;
            assert!(
                e < 1e-11,
                "{} via rhs: {} vs {} ({e:.2e})",
                names[k],
                out[i],
                want[k]
            );
        }
    }
}

/// The pin reaction (along N.x, N.y) and the rod tension (along B.x) of a pendulum equal
/// SymPy's auxiliary-speed results.
#[test]
fn pendulum_pin_reaction_equals_sympy() {
    let (model, sys) = system("tests/data/aux/pendulum_pin.toml");
    check_forces(
        &sys,
        &model.parameters(),
        &reference("tests/data/aux/pendulum_pin.aux.json"),
    );
}

/// The rolling disc's contact force (heading, sideways, normal) equals SymPy's
/// auxiliary-speed results, through the interpreter and through the bundled compiled code.
#[test]
fn rolling_disc_contact_force_equals_sympy() {
    let (model, sys) = system("models/rolling_disc.toml");
    let p = model.parameters();
    let refs = reference("tests/data/aux/rolling_disc.aux.json");
    check_forces(&sys, &p, &refs);
    use pydy::models::rolling_disc as m;
    assert_eq!(m::OUTPUTS.to_vec(), sys.output_names());
    for c in refs["cases"].as_array().unwrap() {
        let x: Vec<f64> = nums(&c["q"]).into_iter().chain(nums(&c["u"])).collect();
        let x: [f64; m::NX] = x.try_into().unwrap();
        let t = c["t"].as_f64().unwrap();
        let pa: [f64; m::NP] = p.clone().try_into().unwrap();
        let compiled = m::outputs(&x, &[], t, &pa);
        let mut interp = vec![0.0; m::NO];
        sys.outputs(&x, &[], t, &p, &mut interp);
        assert_eq!(
            compiled.to_vec(),
            interp,
            "compiled and interpreted outputs differ"
        );
    }
}

/// `u'` outputs are `rhs`'s accelerations, exactly.
#[test]
fn acceleration_outputs_equal_rhs() {
    for (rel, name, speed) in [
        ("models/rolling_disc.toml", "lean_acceleration", 0),
        ("tests/data/aux/pendulum_pin.toml", "acceleration", 0),
    ] {
        let (model, sys) = system(rel);
        let p = model.parameters();
        let i = sys.output_names().iter().position(|n| n == name).unwrap();
        let mut rng = 0x9e37_79b9_u64;
        for _ in 0..20 {
            let x: Vec<f64> = (0..sys.nx())
                .map(|_| {
                    rng ^= rng << 13;
                    rng ^= rng >> 7;
                    rng ^= rng << 17;
                    (rng % 2000) as f64 / 1000.0 - 1.0
                })
                .collect();
            let r = vec![0.3; sys.nr()];
            let (mut xd, mut out) = (vec![0.0; sys.nx()], vec![0.0; sys.output_names().len()]);
            sys.rhs(0.2, &x, &r, &p, &mut xd);
            sys.outputs(&x, &r, 0.2, &p, &mut out);
            assert_eq!(out[i], xd[sys.nq() + speed], "{rel}: {name}");
        }
    }
}

/// The energy outputs: `T + V` is `total_energy` (to rounding) and, along an open-loop run of
/// the conservative pendulum at rtol = atol = 1e-10, conserved to 1e-8 relative (Dopri5's
/// global error at that tolerance over 10 s; the CLI's own energy drift check uses the same
/// bound). `T` is ½ m l² u² and `V` = −m g l cos q (gravity along N.x).
#[test]
fn energies_are_outputs_and_conserved() {
    let (model, sys) = system("tests/data/aux/pendulum_pin.toml");
    let p = model.parameters();
    let names = sys.output_names();
    let (it, iv) = (
        names.iter().position(|n| n == "kinetic_energy").unwrap(),
        names.iter().position(|n| n == "potential_energy").unwrap(),
    );
    let x0 = vec![1.0, 0.0];
    let sim = Simulation::linspace(0.0, 10.0, 201).tolerances(1e-10, 1e-10);
    let (traj, _) = sim.run_open_loop(&sys, &p, &x0, &[0.0]).unwrap();
    let (m, l, g) = (p[0], p[1], p[2]);
    let mut out = vec![0.0; names.len()];
    let mut e0 = None;
    for (&t, x) in traj.t.iter().zip(&traj.x) {
        sys.outputs(x, &[0.0], t, &p, &mut out);
        let (q, u) = (x[0], x[1]);
        let (t_want, v_want) = (0.5 * m * l * l * u * u, -m * g * l * q.cos());
        assert!((out[it] - t_want).abs() < 1e-13 * (1.0 + t_want.abs()));
        assert!((out[iv] - v_want).abs() < 1e-13 * (1.0 + v_want.abs()));
        let e = out[it] + out[iv];
        let total = sys.total_energy(x, &p).unwrap();
        assert!((e - total).abs() < 1e-13 * total.abs().max(1.0));
        let e0 = *e0.get_or_insert(e);
        assert!(
            (e - e0).abs() < 1e-8 * e0.abs(),
            "energy drift at t = {t}: {e} vs {e0}"
        );
    }
}
