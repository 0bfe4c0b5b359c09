//! The first-version file (`[system] kind = "cart_pendulum"`, `docs/model-format.md`): checked against
//! its own schema ([`super::schema`]), then expanded into the general model it stands for
//! ([`super::document`]).
//!
//! Keys keep their first-version meaning: `links` (limited by [`super::max_links`]), `g`, `m` and `l`
//! (one number for every body, or one per body), `[controller]`, `[simulation]` (`q0`, `u0`
//! lists of n + 1 values start both the open and the closed loop; by default the seed's
//! start: links upright, every speed 1e-3 open loop and 1 under LQR).

use super::schema::{NumOrList, RawModel};
use super::{CartPendulumSpec, KIND, links_problem, model_of, state_names};
use crate::model::{
    Controller, Limits, Model, ModelError, ModelErrorKind, Shorthand, ShorthandFile, Src,
    identifier_problem, quote, read_controller, schema_error, simulation_times,
};
use toml::Spanned;

/// The cart pendulum's shorthand, as the front end offers it ([`crate::systems`]).
pub(crate) struct CartPendulumShorthand;

/// The one instance.
pub(crate) const SHORTHAND: CartPendulumShorthand = CartPendulumShorthand;

impl Shorthand for CartPendulumShorthand {
    fn kind(&self) -> &'static str {
        KIND
    }

    /// Check the file against its schema and the values, then build the general document
    /// it stands for, with the file's controller.
    fn read(&self, file: &ShorthandFile<'_>, limits: &Limits) -> Result<Model, ModelError> {
        let src = Src {
            path: file.path,
            text: file.text,
        };
        let raw: RawModel = toml::from_str(file.text).map_err(|e| schema_error(&src, &e))?;
        let s = read(&src, raw, limits, &file.supported())?;
        model_of(&s.spec, s.controller, file.path)
    }
}

fn positive_finite(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

/// A checked first-version file: the spec to expand, and its controller.
struct Checked {
    spec: CartPendulumSpec,
    controller: Controller,
}

/// Check `raw` (read from `src`); `supported` lists the kinds on offer (for the message
/// about an unknown one).
fn read(
    src: &Src<'_>,
    raw: RawModel,
    limits: &Limits,
    supported: &str,
) -> Result<Checked, ModelError> {
    let name_span = raw.name.span();
    let name = raw.name.into_inner();
    if let Some(p) = identifier_problem(&name) {
        return Err(src.at(
            &name_span,
            ModelErrorKind::Identifier,
            format!(
                "name {} {p}; the name must be a plain Rust identifier such as \
                 \"cart_pendulum_5\"",
                quote(&name)
            ),
        ));
    }
    let system = raw.system.into_inner();
    let kind = system.kind.get_ref().as_str();
    if kind != KIND {
        return Err(src.at(
            &system.kind.span(),
            ModelErrorKind::Value,
            format!(
                "unknown system kind {}; supported: {supported} (or write the \
                 general model: frames, points, bodies, see MODEL_FORMAT)",
                quote(kind)
            ),
        ));
    }
    let links = *system.links.get_ref();
    if let Some((kind, p)) = links_problem(limits, links) {
        return Err(src.at(&system.links.span(), kind, format!("links = {links} {p}")));
    }
    let n = links as usize;
    let mut spec = CartPendulumSpec::seed(n);
    spec.name = name;
    if let Some(params) = raw.parameters {
        let params = params.into_inner();
        if let Some(g) = params.g {
            if !g.get_ref().is_finite() {
                return Err(src.at(
                    &g.span(),
                    ModelErrorKind::Value,
                    format!("g = {} must be finite", g.get_ref()),
                ));
            }
            spec.g = *g.get_ref();
        }
        if let Some(m) = params.m {
            spec.m = per_body(src, "m", m, n + 1, "m0..mn, the cart first")?;
        }
        if let Some(l) = params.l {
            spec.l = per_body(src, "l", l, n, "l0..l(n-1)")?;
        }
    }
    let (qn, un) = state_names(n);
    let names: Vec<(String, bool)> = qn.into_iter().chain(un).map(|s| (s, true)).collect();
    let controller = read_controller(src, raw.controller.as_ref(), &names, 1)?;
    if let Some(s) = raw.simulation {
        let s = s.into_inner();
        let (t_end, points) = simulation_times(src, s.t_end.as_ref(), s.points.as_ref())?;
        spec.t_end = t_end;
        spec.points = points;
        if let Some(q0) = s.q0 {
            spec.q0 = Some(state_part(src, "q0", q0, n + 1)?);
        }
        if let Some(u0) = s.u0 {
            spec.u0 = Some(state_part(src, "u0", u0, n + 1)?);
        }
    }
    Ok(Checked { spec, controller })
}

/// `m` or `l`: a positive scalar for every body, or one positive value per body.
fn per_body(
    src: &Src<'_>,
    key: &str,
    v: Spanned<NumOrList>,
    len: usize,
    names: &str,
) -> Result<Vec<f64>, ModelError> {
    let span = v.span();
    match v.into_inner() {
        NumOrList::Num(x) => {
            if !positive_finite(x) {
                return Err(src.at(
                    &span,
                    ModelErrorKind::Value,
                    format!("{key} = {x} must be positive and finite"),
                ));
            }
            Ok(vec![x; len])
        }
        NumOrList::List(xs) => {
            if xs.len() != len {
                return Err(src.at(
                    &span,
                    ModelErrorKind::Shape,
                    format!(
                        "{key} has {} values but this model needs {len} ({names}); \
                         or give one number for all",
                        xs.len()
                    ),
                ));
            }
            xs.into_iter()
                .enumerate()
                .map(|(i, x)| {
                    let v = *x.get_ref();
                    if positive_finite(v) {
                        Ok(v)
                    } else {
                        Err(src.at(
                            &x.span(),
                            ModelErrorKind::Value,
                            format!("{key}{i} = {v} must be positive and finite"),
                        ))
                    }
                })
                .collect()
        }
    }
}

fn state_part(
    src: &Src<'_>,
    key: &str,
    v: Spanned<Vec<Spanned<f64>>>,
    len: usize,
) -> Result<Vec<f64>, ModelError> {
    let span = v.span();
    let xs = v.into_inner();
    if xs.len() != len {
        return Err(src.at(
            &span,
            ModelErrorKind::Shape,
            format!(
                "simulation.{key} has {} values but this model needs {len} (one per \
                 coordinate)",
                xs.len()
            ),
        ));
    }
    xs.into_iter()
        .enumerate()
        .map(|(i, x)| {
            let v = *x.get_ref();
            if v.is_finite() {
                Ok(v)
            } else {
                Err(src.at(
                    &x.span(),
                    ModelErrorKind::Value,
                    format!("simulation.{key}[{i}] = {v} must be finite"),
                ))
            }
        })
        .collect()
}
