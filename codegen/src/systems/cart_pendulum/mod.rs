//! The seed problem: an n-link pendulum on a sliding cart (PyDy's example), built as a
//! general model document (`document`, `docs/model-format.md`) with the SymPy script's
//! names, and derived through the model front end like any other model. This is the one
//! place that knows the cart pendulum, as SymPy's `models.py` knows its ready-made systems:
//! the document, the first-version shorthand `[system] kind = "cart_pendulum"` (its schema,
//! reading and limits, `shorthand`), and [`model`] for `--links N`.
//!
//! Inertial frame `I`, fixed point `O`. The cart `P0` (mass `m0`) slides along `I.x`:
//! position `q0 I.x`, velocity `u0 I.x`. Link `i` (i = 0..n−1) has frame `Bi`, rotated from
//! `I` by the absolute angle `q(i+1)` about `I.z` with angular velocity `u(i+1) I.z`; its bob
//! `P(i+1)` (mass `m(i+1)`) sits at `Pi + li Bi.x`, with velocity from `v2pt_theory`. Loads:
//! `f I.x` on the cart and gravity `−g I.y` on every particle; kinematic equations
//! `q̇ᵢ − uᵢ = 0`. Angles are measured from `I.x`, so upright is `qᵢ = π/2`.

mod document;
mod schema;
mod shorthand;
#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_shorthand;
#[cfg(test)]
mod tests_shorthand_values;

use crate::expr::Context;
use crate::mechanics::{EquationsOfMotion, MechanicsError};
use crate::model::{
    Controller, Limits, Model, ModelError, ModelErrorKind, Origin, QWeight, RWeight,
};
pub(crate) use document::document;
pub(crate) use shorthand::SHORTHAND;

/// The shorthand's `[system] kind`.
pub const KIND: &str = "cart_pendulum";

/// Largest `n` accepted by [`cart_pendulum`] (a hard cap; front ends set lower limits).
pub const MAX_LINKS: usize = 1000;

/// Default limit on `links` (raise it with [`Limits::shorthand_size`], `--max-links` on the
/// CLI).
pub const DEFAULT_MAX_LINKS: usize = 100;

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

/// The seed's model name at `n` links: `cart_pendulum_<n>` (the bundled module's name).
pub fn name(n: usize) -> String {
    format!("{KIND}_{n}")
}

/// The seed's values and the first-version file's optional sections, enough to build the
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
            name: name(n),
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

/// The names of the seed's coordinates and speeds at `n` links (`q0` the cart, `q1..qn`
/// the links; `u0..un` their rates).
pub fn state_names(n: usize) -> (Vec<String>, Vec<String>) {
    (
        (0..=n).map(|i| format!("q{i}")).collect(),
        (0..=n).map(|i| format!("u{i}")).collect(),
    )
}

/// The seed's `n`-link cart pendulum as a model (`cart_pendulum_<n>`,
/// [`CartPendulumSpec::seed`], the seed's controller [`controller`]), what `--links N`
/// reads. Its document is valid for every `n` (tested for 0..=6 and 100).
pub fn model(n: usize) -> Model {
    model_of(&CartPendulumSpec::seed(n), controller(), "cart_pendulum")
        .expect("the seed's cart-pendulum document is a valid model")
}

/// The model of `spec` with controller `c`, named `path` in messages, its
/// [`Model::shorthand`] set to this system.
pub(crate) fn model_of(
    spec: &CartPendulumSpec,
    c: Controller,
    path: &str,
) -> Result<Model, ModelError> {
    let mut m = Model::from_doc(document(spec), String::new(), path, &Limits::default())?;
    m.controller = c;
    m.shorthand = Some(Origin {
        kind: KIND.into(),
        size: spec.links(),
        summary: format!("{}-link {KIND}", spec.links()),
    });
    Ok(m)
}

/// The seed's LQR weights: `Q = ones`, `R = 1`.
pub fn controller() -> Controller {
    Controller {
        q: QWeight::Ones,
        r: RWeight::Scalar(1.0),
        states: None,
    }
}

/// The number of links of a model written as this shorthand (or made by [`model`]), 0 for
/// any other model.
pub fn links(model: &Model) -> usize {
    model
        .shorthand
        .as_ref()
        .filter(|o| o.kind == KIND)
        .map_or(0, |o| o.size)
}

/// The limit on `links` in force under `limits` ([`Limits::shorthand_size`], `--max-links`
/// on the CLI; default [`DEFAULT_MAX_LINKS`]), capped at [`MAX_LINKS`].
pub fn max_links(limits: &Limits) -> usize {
    limits
        .shorthand_size
        .unwrap_or(DEFAULT_MAX_LINKS)
        .min(MAX_LINKS)
}

/// Why `links` is not acceptable under `limits` (`None` if it is). The message reads after
/// the subject (`"links = 5000 "` or `"--links 5000 "`) and says how to raise the limit.
pub fn links_problem(limits: &Limits, links: i64) -> Option<(ModelErrorKind, String)> {
    let max = max_links(limits);
    if links < 1 {
        return Some((
            ModelErrorKind::Value,
            "must be at least 1 (the number of pendulum links)".into(),
        ));
    }
    if links as u64 > MAX_LINKS as u64 {
        return Some((
            ModelErrorKind::Limit,
            format!(
                "is beyond the hard limit of {MAX_LINKS} links \
                 (pydy_codegen::systems::MAX_LINKS)"
            ),
        ));
    }
    if links as u64 > max as u64 {
        return Some((
            ModelErrorKind::Limit,
            format!(
                "is above the limit of {max} links (derivation time and memory grow \
                 quickly with n); raise it with --max-links {links} (at most {MAX_LINKS})"
            ),
        ));
    }
    None
}

/// Derive the equations of motion of the `n`-link cart pendulum with Kane's method, from
/// its general model ([`model`]).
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
    model(n).derive(ctx)
}
