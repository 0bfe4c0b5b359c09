//! The seed problem: an n-link pendulum on a sliding cart (PyDy's example), written as a
//! general model file ([`document`], `docs/model-format.md`) with the SymPy script's names, and
//! derived through the model front end like any other model. This is the one place that
//! knows the cart pendulum (the first-version `[system] kind = "cart_pendulum"` files are
//! shorthand for [`document`]).
//!
//! Inertial frame `I`, fixed point `O`. The cart `P0` (mass `m0`) slides along `I.x`:
//! position `q0 I.x`, velocity `u0 I.x`. Link `i` (i = 0..n−1) has frame `Bi`, rotated from
//! `I` by the absolute angle `q(i+1)` about `I.z` with angular velocity `u(i+1) I.z`; its bob
//! `P(i+1)` (mass `m(i+1)`) sits at `Pi + li Bi.x`, with velocity from `v2pt_theory`. Loads:
//! `f I.x` on the cart and gravity `−g I.y` on every particle; kinematic equations
//! `q̇ᵢ − uᵢ = 0`. Angles are measured from `I.x`, so upright is `qᵢ = π/2`.

use crate::expr::Context;
use crate::mechanics::{EquationsOfMotion, MechanicsError};
use crate::model::Model;

/// Largest `n` accepted by [`cart_pendulum`] (a hard cap; front ends set lower limits).
pub const MAX_LINKS: usize = 1000;

/// The seed's parameter values in the seed's order `[g, m0, l0, m1, l1, …, l(n-1), mn]`:
/// `g = 9.81`, every mass `0.01/n`, every length `1/n`.
pub fn seed_parameters(n: usize) -> Vec<f64> {
    let mut p = vec![9.81, 0.01 / n as f64];
    for _ in 0..n {
        p.push(1.0 / n as f64);
        p.push(0.01 / n as f64);
    }
    p
}

/// The seed's values and the first-version file's optional sections, enough to write the
/// general model that a `[system] kind = "cart_pendulum"` file stands for.
#[derive(Clone, Debug, PartialEq)]
pub struct CartPendulumSpec {
    /// The model name.
    pub name: String,
    /// Gravity `g`.
    pub g: f64,
    /// Masses `m0..mn` (`m0` is the cart).
    pub m: Vec<f64>,
    /// Lengths `l0..l(n-1)`.
    pub l: Vec<f64>,
    /// `t_end`, `points`.
    pub t_end: f64,
    /// Output times.
    pub points: usize,
    /// The start's coordinates, if given (else the seed's: cart at 0, links upright).
    pub q0: Option<Vec<f64>>,
    /// The start's speeds, if given for both loops (else the seed's: 1e-3 open loop, 1 closed).
    pub u0: Option<Vec<f64>>,
}

impl CartPendulumSpec {
    /// The seed's `n`-link problem (see [`seed_parameters`]), 10 s at 1000 output times.
    pub fn seed(n: usize) -> CartPendulumSpec {
        let nf = n.max(1) as f64;
        CartPendulumSpec {
            name: format!("cart_pendulum_{n}"),
            g: 9.81,
            m: vec![0.01 / nf; n + 1],
            l: vec![1.0 / nf; n],
            t_end: 10.0,
            points: 1000,
            q0: None,
            u0: None,
        }
    }

    /// The number of links.
    pub fn links(&self) -> usize {
        self.l.len()
    }
}

/// A number as TOML writes it (shortest round-trip form, always a float).
fn num(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains(['.', 'e', 'E']) || !x.is_finite() {
        s
    } else {
        format!("{s}.0")
    }
}

fn list(items: impl IntoIterator<Item = String>) -> String {
    format!("[{}]", items.into_iter().collect::<Vec<_>>().join(", "))
}

fn quoted(items: impl IntoIterator<Item = String>) -> String {
    list(items.into_iter().map(|s| format!("\"{s}\"")))
}

fn table(items: impl IntoIterator<Item = (String, String)>) -> String {
    let body: Vec<String> = items
        .into_iter()
        .map(|(k, v)| format!("{k} = {v}"))
        .collect();
    format!("{{ {} }}", body.join(", "))
}

/// The names of the seed's coordinates and speeds at `n` links (`q0` the cart, `q1..qn`
/// the links; `u0..un` their rates).
pub fn state_names(n: usize) -> (Vec<String>, Vec<String>) {
    (
        (0..=n).map(|i| format!("q{i}")).collect(),
        (0..=n).map(|i| format!("u{i}")).collect(),
    )
}

/// The general model file (`docs/model-format.md`) of the cart pendulum `spec`: frames `Bi`
/// (angle `q(i+1)` about `I.z`, angular velocity `u(i+1) I.z`), points `P0` (at `q0 I.x`,
/// velocity `u0 I.x`) and `P(i+1) = Pi + li Bi.x` (two-point theorem in `Bi`), particles
/// `Pai` of mass `mi` at `Pi`, the input force `f I.x` on the cart and gravity `−g I.y`.
pub fn document(spec: &CartPendulumSpec) -> String {
    let n = spec.links();
    let mut s = String::new();
    let w = |s: &mut String, line: String| {
        s.push_str(&line);
        s.push('\n');
    };
    w(&mut s, format!("name = \"{}\"", spec.name));
    w(
        &mut s,
        format!(
            "description = \"the seed: a {n}-link pendulum on a sliding cart, angles from I.x \
             (upright = pi/2)\""
        ),
    );
    w(
        &mut s,
        "inertial_frame = \"I\"\norigin = \"O\"\ngravity = \"-g*I.y\"\n".into(),
    );
    w(&mut s, "[parameters]".into());
    w(&mut s, format!("g = {}", num(spec.g)));
    w(&mut s, format!("m0 = {}", num(spec.m[0])));
    for i in 0..n {
        w(&mut s, format!("l{i} = {}", num(spec.l[i])));
        w(&mut s, format!("m{} = {}", i + 1, num(spec.m[i + 1])));
    }
    w(&mut s, "\n[inputs]\nf = 0.0\n".into());
    let (q, u) = state_names(n);
    w(
        &mut s,
        format!("[coordinates]\nindependent = {}\n", quoted(q.clone())),
    );
    w(
        &mut s,
        format!("[speeds]\nindependent = {}\n", quoted(u.clone())),
    );
    let kd = (0..=n).map(|i| format!("q{i}' - u{i}"));
    w(
        &mut s,
        format!("[kinematics]\nequations = {}\n", quoted(kd)),
    );
    for i in 0..n {
        w(
            &mut s,
            format!(
                "[[frames]]\nname = \"B{i}\"\nparent = \"I\"\naxis = \"I.z\"\nangle = \"q{k}\"\n\
                 ang_vel = \"u{k}*I.z\"\n",
                k = i + 1
            ),
        );
    }
    w(
        &mut s,
        "[[points]]\nname = \"P0\"\norigin = \"O\"\npos = \"q0*I.x\"\nvel = \"u0*I.x\"\n".into(),
    );
    for i in 0..n {
        w(
            &mut s,
            format!(
                "[[points]]\nname = \"P{k}\"\norigin = \"P{i}\"\npos = \"l{i}*B{i}.x\"\n\
                 v2pt = [\"P{i}\", \"B{i}\"]\n",
                k = i + 1
            ),
        );
    }
    for i in 0..=n {
        w(
            &mut s,
            format!("[[particles]]\nname = \"Pa{i}\"\npoint = \"P{i}\"\nmass = \"m{i}\"\n"),
        );
    }
    w(
        &mut s,
        "[[loads]]\npoint = \"P0\"\nforce = \"f*I.x\"\n".into(),
    );
    let upright = (1..=n).map(|i| (format!("q{i}"), "\"pi/2\"".to_string()));
    w(
        &mut s,
        format!("[operating_point]\nq = {}\n", table(upright)),
    );
    w(
        &mut s,
        format!(
            "[simulation]\nt_end = {}\npoints = {}",
            num(spec.t_end),
            spec.points
        ),
    );
    if let Some(q0) = &spec.q0 {
        w(&mut s, format!("q0 = {}", list(q0.iter().map(|x| num(*x)))));
    }
    match &spec.u0 {
        Some(u0) => w(
            &mut s,
            format!("u0 = {}\n", list(u0.iter().map(|x| num(*x)))),
        ),
        None => {
            // The seed's starts: every speed 1e-3 open loop, 1 under LQR.
            let each = |v: &str| table(u.iter().map(|k| (k.clone(), v.to_string())));
            w(&mut s, format!("u0 = {}\n", each("1e-3")));
            w(&mut s, format!("[simulation.lqr]\nu0 = {}\n", each("1.0")));
        }
    }
    let chain = quoted((0..=n).map(|i| format!("P{i}")));
    w(
        &mut s,
        format!("[visual]\nchains = [{chain}]\nboxes = [\"P0\"]\nview = \"xy\""),
    );
    s
}

/// Derive the equations of motion of the `n`-link cart pendulum with Kane's method, from
/// its general model ([`document`] of [`CartPendulumSpec::seed`]).
///
/// The result is named `cart_pendulum_{n}`, has parameters `[g, m0, l0, m1, l1, …, mn]`
/// with the seed's values as defaults, coordinates `q0..qn`, speeds `u0..un`, input `f`,
/// the kinetic and potential energy (`V = Σ mᵢ g (Pᵢ − O)·I.y`) and the drawn points
/// `P0..Pn`.
pub fn cart_pendulum(ctx: &mut Context, n: usize) -> Result<EquationsOfMotion, MechanicsError> {
    if n == 0 || n > MAX_LINKS {
        return Err(MechanicsError::Unsupported(format!(
            "the cart pendulum needs 1 to {MAX_LINKS} links, got {n}"
        )));
    }
    Model::cart_pendulum(n).derive(ctx)
}
