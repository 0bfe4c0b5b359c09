//! The sections around the mechanics: `[controller]`, `[simulation]`, `[operating_point]`
//! and `[visual]`, checked against the model's sizes and names.

use super::error::{ModelError, ModelErrorKind, quote};
use super::expressions::{Def, Defs, values};
use super::lower::{Names, eval_str};
use super::meaning::{Allow, Scope, Sym};
use super::raw::{RawController, RawMatrix, RawQ, RawR};
use super::schema::{NumOrExpr, Ordered, StateSpec};
use super::source::Src;
use super::{Controller, MAX_POINTS, QWeight, RWeight};
use crate::expr::{Context, Evaluator};
use crate::mechanics::World;
use std::ops::Range;
use toml::Spanned;

fn positive_finite(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

/// `[controller]` for a state `x = [q; u]` whose entries are `states` (name, independent?)
/// and `nr` inputs. `states` (the design states) must name distinct independent entries;
/// `q` is square over the design states (every independent state by default).
pub(crate) fn controller(
    src: &Src<'_>,
    raw: Option<&Spanned<RawController>>,
    states: &[(String, bool)],
    nr: usize,
) -> Result<Controller, ModelError> {
    let mut c = Controller {
        q: QWeight::Ones,
        r: RWeight::Scalar(1.0),
        states: None,
    };
    let Some(raw) = raw else {
        return Ok(c);
    };
    let raw = raw.get_ref();
    let mut nx = states.iter().filter(|s| s.1).count();
    if let Some(list) = &raw.states {
        let mut idx = Vec::with_capacity(list.get_ref().len());
        for n in list.get_ref() {
            let at = &n.span();
            let Some(i) = states.iter().position(|s| s.0 == *n.get_ref()) else {
                return Err(src.at(
                    at,
                    ModelErrorKind::Name,
                    format!(
                        "controller.states: {} is not a coordinate or speed of this model",
                        quote(n.get_ref())
                    ),
                ));
            };
            if !states[i].1 {
                return Err(src.at(
                    at,
                    ModelErrorKind::Value,
                    format!(
                        "controller.states: {} is dependent; the design is in independent \
                         states (the dependent ones follow from the constraints)",
                        quote(n.get_ref())
                    ),
                ));
            }
            if idx.contains(&i) {
                return Err(src.at(
                    at,
                    ModelErrorKind::Value,
                    format!("controller.states: {} is named twice", quote(n.get_ref())),
                ));
            }
            idx.push(i);
        }
        if idx.is_empty() {
            return Err(src.at(
                &list.span(),
                ModelErrorKind::Value,
                "controller.states is empty; name the states to feed back, or leave it out",
            ));
        }
        nx = idx.len();
        c.states = Some(idx);
    }
    if let Some(q) = &raw.q {
        let span = q.span();
        c.q = match q.get_ref() {
            RawQ::Named(s) if s == "ones" => QWeight::Ones,
            RawQ::Named(s) if s == "identity" => QWeight::Identity,
            RawQ::Named(s) => {
                return Err(src.at(
                    &span,
                    ModelErrorKind::Value,
                    format!(
                        "controller.q = {} is not a known weight; use \"ones\", \
                         \"identity\" or a {nx} × {nx} matrix [[…], …]",
                        quote(s)
                    ),
                ));
            }
            RawQ::Matrix(rows) => QWeight::Matrix(matrix(src, "controller.q", &span, rows, nx)?),
        };
    }
    if let Some(r) = &raw.r {
        let span = r.span();
        c.r = match r.get_ref() {
            RawR::Num(x) if positive_finite(*x) => RWeight::Scalar(*x),
            RawR::Num(x) => {
                return Err(src.at(
                    &span,
                    ModelErrorKind::Value,
                    format!("controller.r = {x} must be positive and finite"),
                ));
            }
            RawR::Matrix(rows) => RWeight::Matrix(matrix(src, "controller.r", &span, rows, nr)?),
        };
    }
    Ok(c)
}

/// The typed controller back as the file's section (`names`: the entries of `x`).
pub(crate) fn raw_controller(c: &Controller, names: &[String]) -> RawController {
    let mat = |m: &[Vec<f64>]| -> RawMatrix {
        m.iter()
            .map(|r| Spanned::new(0..0, r.iter().map(|x| Spanned::new(0..0, *x)).collect()))
            .collect()
    };
    RawController {
        q: Some(Spanned::new(
            0..0,
            match &c.q {
                QWeight::Ones => RawQ::Named("ones".into()),
                QWeight::Identity => RawQ::Named("identity".into()),
                QWeight::Matrix(m) => RawQ::Matrix(mat(m)),
            },
        )),
        r: Some(Spanned::new(
            0..0,
            match &c.r {
                RWeight::Scalar(x) => RawR::Num(*x),
                RWeight::Matrix(m) => RawR::Matrix(mat(m)),
            },
        )),
        states: c.states.as_ref().map(|s| {
            Spanned::new(
                0..0,
                s.iter()
                    .map(|&i| Spanned::new(0..0, names[i].clone()))
                    .collect(),
            )
        }),
    }
}

fn matrix(
    src: &Src<'_>,
    key: &str,
    span: &Range<usize>,
    rows: &RawMatrix,
    dim: usize,
) -> Result<Vec<Vec<f64>>, ModelError> {
    if rows.len() != dim {
        return Err(src.at(
            span,
            ModelErrorKind::Shape,
            format!(
                "{key} has {} rows but must be {dim} × {dim} for this model",
                rows.len()
            ),
        ));
    }
    let mut out = Vec::with_capacity(dim);
    for (i, row) in rows.iter().enumerate() {
        if row.get_ref().len() != dim {
            return Err(src.at(
                &row.span(),
                ModelErrorKind::Shape,
                format!(
                    "{key} row {i} has {} entries but must have {dim} ({dim} × {dim})",
                    row.get_ref().len()
                ),
            ));
        }
        let mut r = Vec::with_capacity(dim);
        for (j, x) in row.get_ref().iter().enumerate() {
            let v = *x.get_ref();
            if !v.is_finite() {
                return Err(src.at(
                    &x.span(),
                    ModelErrorKind::Value,
                    format!("{key}[{i}][{j}] = {v} must be finite"),
                ));
            }
            r.push(v);
        }
        out.push(r);
    }
    Ok(out)
}

/// `t_end` and `points` of `[simulation]` (defaults 10 s, 1000 points).
pub(crate) fn simulation_times(
    src: &Src<'_>,
    t_end: Option<&Spanned<f64>>,
    points: Option<&Spanned<i64>>,
) -> Result<(f64, usize), ModelError> {
    let mut out = (10.0, 1000);
    if let Some(t) = t_end {
        if !positive_finite(*t.get_ref()) {
            return Err(src.at(
                &t.span(),
                ModelErrorKind::Value,
                format!(
                    "simulation.t_end = {} must be positive and finite",
                    t.get_ref()
                ),
            ));
        }
        out.0 = *t.get_ref();
    }
    if let Some(p) = points {
        let v = *p.get_ref();
        if v < 2 {
            return Err(src.at(
                &p.span(),
                ModelErrorKind::Value,
                format!("simulation.points = {v} must be at least 2"),
            ));
        }
        if v as u64 > MAX_POINTS as u64 {
            return Err(src.at(
                &p.span(),
                ModelErrorKind::Limit,
                format!("simulation.points = {v} is above the limit of {MAX_POINTS}"),
            ));
        }
        out.1 = v as usize;
    }
    Ok(out)
}

/// Evaluates constant expressions (numbers, `pi`, parameters and the constant
/// `[expressions]`) at given parameter values.
pub(crate) struct Constants<'a> {
    pub src: Src<'a>,
    pub names: &'a Names,
    pub values: &'a [f64],
    pub defs: &'a Defs,
}

impl Constants<'_> {
    /// The value of `v`.
    pub(crate) fn value(&self, v: &Spanned<NumOrExpr>, what: &str) -> Result<f64, ModelError> {
        let e = match v.get_ref() {
            NumOrExpr::Num(x) if x.is_finite() => return Ok(*x),
            NumOrExpr::Num(x) => {
                return Err(self.src.at(
                    &v.span(),
                    ModelErrorKind::Value,
                    format!("{what} = {x} must be finite"),
                ));
            }
            NumOrExpr::Expr(s) => Spanned::new(v.span(), s.clone()),
        };
        let mut ctx = Context::new();
        let mut world = World::new();
        let mut params = Vec::new();
        let mut ev = Evaluator::new();
        // The texts that can matter: this one and, transitively, the definitions of the
        // expressions they may mention (a superset: by substring, as for parameters).
        let defs = &self.defs.0;
        let mut needed = vec![false; defs.len()];
        for i in (0..defs.len()).rev() {
            let n = defs[i].name.get_ref().as_str();
            needed[i] = e.get_ref().contains(n)
                || (i + 1..defs.len()).any(|j| needed[j] && defs[j].text.get_ref().contains(n));
        }
        let mentioned = |k: &str| {
            e.get_ref().contains(k)
                || defs
                    .iter()
                    .zip(&needed)
                    .any(|(d, &n)| n && d.text.get_ref().contains(k))
        };
        let mut keys: Vec<(&String, usize)> = self
            .names
            .iter()
            .filter_map(|(k, (s, _))| match s {
                Sym::Param(i) => Some((k, *i)),
                _ => None,
            })
            .collect();
        keys.sort_by_key(|k| k.1);
        for (k, i) in keys {
            // A parameter whose name is not in the text cannot be referred to: it needs no
            // symbol (the slot is never read). This keeps one value at O(its own size)
            // rather than O(number of parameters), for sweeps.
            if !mentioned(k.as_str()) {
                params.push(ctx.zero());
                continue;
            }
            let s = ctx.symbol(k).map_err(|err| {
                self.src
                    .at(&v.span(), ModelErrorKind::Value, format!("{what}: {err}"))
            })?;
            ev.set(&ctx, s, self.values[i]);
            params.push(s);
        }
        let mut scope = Scope {
            names: self.names,
            params: &params,
            inputs: &[],
            q: &[],
            u: &[],
            frames: &[],
            points: &[],
            inertial: world.frame("_"),
            frames_ready: 0,
            points_ready: 0,
            allow: Allow::Constants,
            exprs: &[],
            defs: self.defs,
        };
        // Only the constant ones are built; a use of another is refused before it is read.
        let only = |i: usize, d: &Def| needed[i] && d.uses.nonconstant.is_none();
        let exprs = values(&mut ctx, &mut world, &scope, &self.src, &only)?;
        scope.exprs = &exprs;
        let val = eval_str(&mut ctx, &mut world, &scope, &self.src, &e, what)?;
        let x = match val {
            super::meaning::Val::S(x) => ev.eval(&ctx, &[x]).map_or(f64::NAN, |v| v[0]),
            super::meaning::Val::V(_) => f64::NAN,
        };
        if !x.is_finite() {
            return Err(self.src.in_expr(
                &e,
                0,
                ModelErrorKind::Value,
                format!(
                    "{what}: {} = {x} must be a finite scalar",
                    quote(e.get_ref())
                ),
            ));
        }
        Ok(x)
    }

    /// A full vector over `slots` (names in order) from a table by name, with `default`
    /// for missing entries. `kind` names the accepted symbols (coordinates, speeds, inputs).
    pub(crate) fn table(
        &self,
        t: &Ordered<NumOrExpr>,
        section: &str,
        want: fn(Sym) -> Option<usize>,
        kind: &str,
        default: &[f64],
    ) -> Result<Vec<f64>, ModelError> {
        let mut out = default.to_vec();
        for (k, v) in &t.0 {
            let slot = self.names.get(k.get_ref()).and_then(|(s, _)| want(*s));
            let Some(i) = slot else {
                return Err(self.src.at(
                    &k.span(),
                    ModelErrorKind::Name,
                    format!("{section}: {} is not one of the {kind}", quote(k.get_ref())),
                ));
            };
            out[i] = self.value(v, &format!("{section}.{}", k.get_ref()))?;
        }
        Ok(out)
    }

    /// A start vector (`q0`, `u0`): a list (all entries, or the independent ones), or a
    /// table by name.
    pub(crate) fn state(
        &self,
        spec: &Spanned<StateSpec>,
        section: &str,
        want: fn(Sym) -> Option<usize>,
        kind: &str,
        default: &[f64],
        n_ind: usize,
    ) -> Result<Vec<f64>, ModelError> {
        match spec.get_ref() {
            StateSpec::Table(t) => self.table(t, section, want, kind, default),
            StateSpec::List(xs) => {
                if xs.len() != default.len() && xs.len() != n_ind {
                    let also = if n_ind != default.len() {
                        format!(" (or {n_ind}, the independent ones)")
                    } else {
                        String::new()
                    };
                    return Err(self.src.at(
                        &spec.span(),
                        ModelErrorKind::Shape,
                        format!(
                            "{section} has {} values but this model needs {}{also}, one per \
                             entry of the {kind}",
                            xs.len(),
                            default.len()
                        ),
                    ));
                }
                let mut out = default.to_vec();
                for (i, x) in xs.iter().enumerate() {
                    out[i] = self.value(x, &format!("{section}[{i}]"))?;
                }
                Ok(out)
            }
        }
    }
}
