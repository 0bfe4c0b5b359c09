//! Models written with joints and actuators (issue 19), beyond the SymPy references every
//! shipped model is checked against (`shipped_models.rs`):
//! * the seed written with a PrismaticJoint and PinJoints has the seed's equations;
//! * the expansion (`pydy-gen expand`) re-reads to the same document and equations;
//! * the closed forms SymPy's own tests state for its System cart pendulum and its double
//!   pendulum on joints hold.

use pydy_codegen::expr::{Context, Evaluator};
use pydy_codegen::mechanics::EquationsOfMotion;
use pydy_codegen::model::Model;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn load(stem: &str) -> Model {
    Model::from_file(root().join(format!("models/{stem}.toml"))).unwrap_or_else(|e| panic!("{e}"))
}

/// A deterministic stream of numbers in [-1, 1).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// M, f, M_full, F_full of `eom` at parameters `p` and the state (q, u, r), flattened.
fn values(
    ctx: &Context,
    eom: &EquationsOfMotion,
    p: &[f64],
    q: &[f64],
    u: &[f64],
    r: &[f64],
) -> Vec<Vec<f64>> {
    let mut ev = Evaluator::new();
    for (syms, vals) in [(&eom.params, p), (&eom.q, q), (&eom.u, u), (&eom.r, r)] {
        assert_eq!(syms.len(), vals.len());
        for (&s, &v) in syms.iter().zip(vals) {
            ev.set(ctx, s, v);
        }
    }
    [
        &eom.mass_matrix,
        &eom.forcing,
        &eom.mass_matrix_full,
        &eom.forcing_full,
    ]
    .iter()
    .map(|m| ev.eval(ctx, &m.data).unwrap())
    .collect()
}

fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(1e-300f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0, |m, (x, y)| m.max((x - y).abs() / scale))
}

fn derive(m: &Model) -> (Context, EquationsOfMotion) {
    let mut ctx = Context::new();
    let eom = m
        .derive(&mut ctx)
        .unwrap_or_else(|e| panic!("{}: {e}", m.name));
    (ctx, eom)
}

fn random_state(rng: &mut Lcg, m: &Model) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let q = (0..m.nq()).map(|_| 2.0 * rng.next()).collect();
    let u = (0..m.nu()).map(|_| rng.next()).collect();
    let r = (0..m.nr()).map(|_| rng.next()).collect();
    (q, u, r)
}

/// The seed with joints (`models/cart_pendulum_joints.toml`) has the seed's equations
/// (`models/cart_pendulum_2_general.toml`, the file `[system] links = 2` stands for, with
/// the same parameter values): M, f, M_full and F_full agree to 1e-12 relative at random
/// states and parameters (the two derivations arrange the same sums differently, so they
/// differ by rounding; the joints' kinematic equations u − q̇ = 0 and the seed's q̇ − u = 0
/// give the same explicit kinematic rows).
#[test]
fn seed_with_joints_equals_the_seed() {
    let joints = load("cart_pendulum_joints");
    let seed = load("cart_pendulum_2_general");
    assert_eq!(joints.parameter_names(), seed.parameter_names());
    assert_eq!(joints.coordinate_names(), seed.coordinate_names());
    assert_eq!(joints.speed_names(), seed.speed_names());
    let (cj, ej) = derive(&joints);
    let (cs, es) = derive(&seed);
    let mut rng = Lcg(7);
    for _ in 0..20 {
        let p: Vec<f64> = (0..6).map(|_| 1.5 + rng.next()).collect();
        let (q, u, r) = random_state(&mut rng, &seed);
        let a = values(&cj, &ej, &p, &q, &u, &r);
        let b = values(&cs, &es, &p, &q, &u, &r);
        for (k, (x, y)) in a.iter().zip(&b).enumerate() {
            let e = rel_err(x, y);
            assert!(e < 1e-12, "matrix {k}: rel err {e:e}");
        }
    }
}

fn joint_models() -> Vec<String> {
    let mut out: Vec<String> = std::fs::read_dir(root().join("models"))
        .unwrap()
        .filter_map(|e| {
            let p = e.ok()?.path();
            let text = std::fs::read_to_string(&p).ok()?;
            (p.extension()? == "toml"
                && (text.contains("[[joints]]") || text.contains("[[actuators]]")))
            .then(|| p.file_stem().unwrap().to_str().unwrap().to_string())
        })
        .collect();
    out.sort();
    out
}

/// `expand`'s output of every shipped joint model is a second-version file without joints
/// or actuators that re-reads to itself and derives the same equations: the expansion is
/// the meaning (bit-identical values, since the re-read document is the same).
#[test]
fn expansion_rereads_to_the_same_equations() {
    let stems = joint_models();
    // Ten shipped joint models, one per joint type at least.
    assert!(stems.len() >= 10, "{stems:?}");
    for stem in stems {
        let m = load(&stem);
        let text = m.to_toml_string();
        assert!(
            !text.contains("[[joints]]") && !text.contains("[[actuators]]"),
            "{stem}"
        );
        let again =
            Model::from_str(&text, "expanded.toml").unwrap_or_else(|e| panic!("{stem}: {e}"));
        assert_eq!(
            again.to_toml_string(),
            text,
            "{stem}: expand is not a fixed point"
        );
        assert_eq!(again.structure_key(), m.structure_key(), "{stem}");
        let (c1, e1) = derive(&m);
        let (c2, e2) = derive(&again);
        let p: Vec<f64> = m
            .parameter_names()
            .iter()
            .enumerate()
            .map(|(i, _)| 0.5 + 0.1 * i as f64)
            .collect();
        let mut rng = Lcg(11);
        let (q, u, r) = random_state(&mut rng, &m);
        assert_eq!(
            values(&c1, &e1, &p, &q, &u, &r),
            values(&c2, &e2, &p, &q, &u, &r),
            "{stem}"
        );
    }
}

/// SymPy's test_cart_pendulum_kanes (test_system_class.py) states
/// M = [[mp + mc, mp l cos qp], [mp l cos qp, mp l²]],
/// f = [mp l up² sin qp + F, −mp g l sin qp + k qp]; ours agrees to 1e-13 relative.
#[test]
fn system_cart_pendulum_matches_sympys_closed_form() {
    let m = load("system_cart_pendulum");
    let (ctx, eom) = derive(&m);
    let mut rng = Lcg(3);
    for _ in 0..10 {
        // [g, l, mc, mp, k]
        let p: Vec<f64> = (0..5).map(|_| 1.5 + rng.next()).collect();
        let (g, l, mc, mp, k) = (p[0], p[1], p[2], p[3], p[4]);
        let (q, u, r) = random_state(&mut rng, &m);
        let (qp, up, f) = (q[1], u[1], r[0]);
        let v = values(&ctx, &eom, &p, &q, &u, &r);
        let mm = [mp + mc, mp * l * qp.cos(), mp * l * qp.cos(), mp * l * l];
        let ff = [
            mp * l * up * up * qp.sin() + f,
            -mp * g * l * qp.sin() + k * qp,
        ];
        assert!(rel_err(&v[0], &mm) < 1e-13, "{:?}", v[0]);
        assert!(rel_err(&v[1], &ff) < 1e-13, "{:?}", v[1]);
    }
}

/// SymPy's test_complete_simple_double_pendulum (test_jointsmethod.py) states M and f of
/// the double pendulum on two PinJoints; ours agrees to 1e-13 relative.
#[test]
fn double_pendulum_matches_sympys_closed_form() {
    let m = load("joints_double_pendulum");
    let (ctx, eom) = derive(&m);
    let mut rng = Lcg(5);
    for _ in 0..10 {
        // [m, l, g]
        let p: Vec<f64> = (0..3).map(|_| 1.5 + rng.next()).collect();
        let (ms, l, g) = (p[0], p[1], p[2]);
        let (q, u, r) = random_state(&mut rng, &m);
        let (q1, q2, u1, u2) = (q[0], q[1], u[0], u[1]);
        let v = values(&ctx, &eom, &p, &q, &u, &r);
        let l2m = l * l * ms;
        let mm = [
            2.0 * l2m * q2.cos() + 3.0 * l2m,
            l2m * q2.cos() + l2m,
            l2m * q2.cos() + l2m,
            l2m,
        ];
        let ff = [
            -g * l * ms * ((q1 + q2).sin() + q1.sin()) - g * l * ms * q1.sin()
                + l2m * (2.0 * u1 + u2) * u2 * q2.sin(),
            -g * l * ms * (q1 + q2).sin() - l2m * u1 * u1 * q2.sin(),
        ];
        assert!(rel_err(&v[0], &mm) < 1e-13, "{:?}", v[0]);
        assert!(rel_err(&v[1], &ff) < 1e-13, "{:?}", v[1]);
    }
}

/// The Rust builder (`model::builder`, SymPy's `System` shape) writes the same model as the
/// shipped file of SymPy's System example: the same names in the same order and the same
/// equations (bit-identical values: the same document, up to its `[visual]`).
#[test]
fn builder_writes_the_shipped_system_example() {
    use pydy_codegen::model::builder::{Actuator, Joint, SystemBuilder};
    let mut s =
        SystemBuilder::from_newtonian("system_cart_pendulum", "rail_frame", "rail_masscenter");
    s.parameter("g", 9.81)
        .parameter("l", 0.5)
        .parameter("mc", 1.0)
        .parameter("mp", 0.3)
        .parameter("k", 0.2);
    s.input("F", 0.0);
    s.apply_uniform_gravity("-g*rail_frame.y");
    s.rigid_body("cart", "mc", &[]);
    s.particle("bob", "mp");
    s.add_joints([
        Joint::prismatic("slider", "rail_frame", "cart")
            .coordinates(&["qc"])
            .speeds(&["uc"])
            .joint_axis("rail_frame.x"),
        Joint::pin("pin", "cart", "bob")
            .coordinates(&["qp"])
            .speeds(&["up"])
            .joint_axis("cart_frame.z")
            .child_interframe("bob_frame")
            .child_point("l*bob_frame.y"),
    ]);
    s.add_force("cart_masscenter", "F*rail_frame.x");
    s.add_actuators([Actuator::torque("k*qp", "cart_frame.z", "bob_frame").reaction_frame("cart")]);
    let built = s
        .build()
        .unwrap_or_else(|e| panic!("{e}\n{}", s.to_toml_string()));
    let shipped = load("system_cart_pendulum");
    assert_eq!(built.parameter_names(), shipped.parameter_names());
    assert_eq!(built.coordinate_names(), shipped.coordinate_names());
    assert_eq!(built.input_names(), shipped.input_names());
    let (c1, e1) = derive(&built);
    let (c2, e2) = derive(&shipped);
    let mut rng = Lcg(13);
    let p: Vec<f64> = (0..5).map(|_| 1.5 + rng.next()).collect();
    let (q, u, r) = random_state(&mut rng, &shipped);
    assert_eq!(
        values(&c1, &e1, &p, &q, &u, &r),
        values(&c2, &e2, &p, &q, &u, &r)
    );
}
