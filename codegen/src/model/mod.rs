//! Model files: the TOML schema of DESIGN.md, parsed with serde and validated, with every
//! error naming the file, line and column.
//!
//! ```toml
//! name = "cart_pendulum_5"       # a Rust identifier; names the module / crate
//! [system]
//! kind = "cart_pendulum"         # the seed system
//! links = 5                      # 1 ..= Limits::max_links (default 100)
//! [parameters]                   # defaults; a scalar fills every m_i or l_i, a list sets each
//! g = 9.81                       # any finite number
//! m = 0.002                      # n + 1 masses m0..mn, finite and > 0
//! l = 0.2                        # n lengths l0..l(n-1), finite and > 0
//! [controller]                   # optional LQR weights; the seed's by default
//! q = "ones"                     # "ones" | "identity" | [[…]] (NX × NX)
//! r = 1.0                        # a number > 0 or [[…]] (NR × NR)
//! [simulation]                   # optional defaults for `pydy-gen simulate`
//! t_end = 10.0                   # > 0
//! points = 1000                  # 2 ..= MAX_POINTS output times
//! q0 = [0.0, 1.5707963267948966] # n + 1 values; default: the seed's start
//! u0 = [1.0, 1.0]                # n + 1 values; default: the seed's start
//! ```
//!
//! Parsing runs in three stages, each with its own error kind ([`ModelErrorKind`]): TOML
//! syntax, the schema (serde with `deny_unknown_fields`: unknown keys, wrong types, missing
//! keys) and the values (identifiers, domains, lengths, limits). A model file is untrusted
//! input to a compiler: its `name` becomes a Rust identifier, so only plain ASCII,
//! non-keyword identifiers pass ([`identifier_problem`]), and numbers are checked finite
//! before anything is emitted from them.
//!
//! ```
//! use pydy_codegen::model::Model;
//! let m = Model::from_str("name = \"p\"\n[system]\nkind = \"cart_pendulum\"\nlinks = 2\n", "p.toml")?;
//! assert_eq!(m.parameters().len(), 6); // [g, m0, l0, m1, l1, m2]
//! let err = Model::from_str("name = \"fn\"\n", "bad.toml").unwrap_err();
//! assert!(err.to_string().starts_with("bad.toml:"));
//! # Ok::<(), pydy_codegen::model::ModelError>(())
//! ```

mod error;
mod ident;
mod raw;
#[cfg(test)]
mod tests;

pub use error::{
    ModelError, ModelErrorKind, is_dangerous_char, line_column, one_line, quote, sanitize,
};
pub use ident::{MAX_IDENT_LEN, RUST_KEYWORDS, identifier_problem, is_valid_identifier};

use crate::expr::Context;
use crate::mechanics::{EquationsOfMotion, MechanicsError};
use crate::systems::{self, MAX_LINKS};
use raw::{NumOrList, RawMatrix, RawModel, RawQ, RawR};
use std::ops::Range;
use std::path::Path;
use toml::Spanned;

/// Default limit on `links` (raise it with [`Limits::max_links`], `--max-links` on the CLI).
pub const DEFAULT_MAX_LINKS: usize = 100;

/// Largest `[simulation] points` accepted.
pub const MAX_POINTS: usize = 10_000_000;

/// Largest model file read, in bytes (a model file is a few hundred bytes).
pub const MAX_FILE_BYTES: u64 = 16 << 20;

/// Resource limits applied while reading a model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// Largest accepted `links`; values above [`systems::MAX_LINKS`] act as that hard cap.
    pub max_links: usize,
}

impl Default for Limits {
    fn default() -> Limits {
        Limits {
            max_links: DEFAULT_MAX_LINKS,
        }
    }
}

impl Limits {
    /// The limit in force: `max_links`, capped at [`systems::MAX_LINKS`].
    pub fn effective_max_links(&self) -> usize {
        self.max_links.min(MAX_LINKS)
    }

    /// Why `links` is not acceptable under these limits (`None` if it is). The message reads
    /// after the subject (`"links = 5000 "` or `"--links 5000 "`) and says how to raise the
    /// limit.
    pub fn links_problem(&self, links: i64) -> Option<(ModelErrorKind, String)> {
        let max = self.effective_max_links();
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
}

/// The kind of system a model describes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum SystemKind {
    /// The seed: an n-link pendulum on a sliding cart.
    CartPendulum,
}

impl SystemKind {
    /// The name used in model files.
    pub fn name(self) -> &'static str {
        match self {
            SystemKind::CartPendulum => "cart_pendulum",
        }
    }
}

/// `[system]`.
#[derive(Clone, Debug, PartialEq)]
pub struct System {
    /// `kind`.
    pub kind: SystemKind,
    /// `links`: the number of pendulum links n.
    pub links: usize,
}

/// `[parameters]`, expanded: one value per mass and length.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameters {
    /// Gravity.
    pub g: f64,
    /// Masses `m0..mn` (`m0` is the cart), n + 1 values.
    pub m: Vec<f64>,
    /// Lengths `l0..l(n-1)`, n values.
    pub l: Vec<f64>,
}

/// The LQR state weight `Q`.
#[derive(Clone, Debug, PartialEq)]
pub enum QWeight {
    /// Every entry 1 (the seed's `Q = ones`).
    Ones,
    /// The identity.
    Identity,
    /// An explicit NX × NX matrix (rows).
    Matrix(Vec<Vec<f64>>),
}

/// The LQR input weight `R`.
#[derive(Clone, Debug, PartialEq)]
pub enum RWeight {
    /// `r · I`.
    Scalar(f64),
    /// An explicit NR × NR matrix (rows).
    Matrix(Vec<Vec<f64>>),
}

/// `[controller]`: LQR weights.
#[derive(Clone, Debug, PartialEq)]
pub struct Controller {
    /// `q`.
    pub q: QWeight,
    /// `r`.
    pub r: RWeight,
}

/// `[simulation]`: defaults for `pydy-gen simulate` (flags override them).
#[derive(Clone, Debug, PartialEq)]
pub struct Simulation {
    /// End time in seconds (start is 0).
    pub t_end: f64,
    /// Number of output times, including both ends.
    pub points: usize,
    /// Initial coordinates, n + 1 values; `None` for the seed's start (see
    /// [`Model::initial_state`]).
    pub q0: Option<Vec<f64>>,
    /// Initial speeds, n + 1 values; `None` for the seed's start.
    pub u0: Option<Vec<f64>>,
}

/// A validated model: what a model file says, with every default filled in.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// A valid, non-keyword Rust identifier; names the module or crate.
    pub name: String,
    /// `[system]`.
    pub system: System,
    /// `[parameters]`.
    pub parameters: Parameters,
    /// `[controller]`.
    pub controller: Controller,
    /// `[simulation]`.
    pub simulation: Simulation,
}

fn err_at(
    path: &str,
    text: &str,
    span: &Range<usize>,
    kind: ModelErrorKind,
    msg: impl Into<String>,
) -> ModelError {
    ModelError::at(path, text, span.start, kind, msg)
}

fn positive_finite(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

impl Model {
    /// The seed's n-link cart pendulum: name `cart_pendulum_<n>`, `g = 9.81`, every mass
    /// `0.01/n`, every length `1/n`, `Q = ones`, `R = 1`, 10 s at 1000 output times.
    pub fn cart_pendulum(n: usize) -> Model {
        let nf = n.max(1) as f64;
        Model {
            name: format!("cart_pendulum_{n}"),
            system: System {
                kind: SystemKind::CartPendulum,
                links: n,
            },
            parameters: Parameters {
                g: 9.81,
                m: vec![0.01 / nf; n + 1],
                l: vec![1.0 / nf; n],
            },
            controller: Controller {
                q: QWeight::Ones,
                r: RWeight::Scalar(1.0),
            },
            simulation: Simulation {
                t_end: 10.0,
                points: 1000,
                q0: None,
                u0: None,
            },
        }
    }

    /// Read and validate a model file with the default [`Limits`].
    pub fn from_file(path: impl AsRef<Path>) -> Result<Model, ModelError> {
        Model::from_file_with(path, &Limits::default())
    }

    /// Read and validate a model file.
    pub fn from_file_with(path: impl AsRef<Path>, limits: &Limits) -> Result<Model, ModelError> {
        let path = path.as_ref();
        let shown = path.display().to_string();
        let io = |what: &str, e: std::io::Error| {
            ModelError::whole_file(&shown, ModelErrorKind::Io, format!("cannot {what}: {e}"))
        };
        let meta = std::fs::metadata(path).map_err(|e| io("read the model file", e))?;
        if meta.is_dir() {
            return Err(ModelError::whole_file(
                &shown,
                ModelErrorKind::Io,
                "is a directory, not a model file",
            ));
        }
        if meta.len() > MAX_FILE_BYTES {
            return Err(ModelError::whole_file(
                &shown,
                ModelErrorKind::Limit,
                format!(
                    "is {} bytes; model files are limited to {MAX_FILE_BYTES} bytes",
                    meta.len()
                ),
            ));
        }
        let bytes = std::fs::read(path).map_err(|e| io("read the model file", e))?;
        let text = match String::from_utf8(bytes) {
            Ok(t) => t,
            Err(e) => {
                let at = e.utf8_error().valid_up_to();
                let text = String::from_utf8_lossy(e.as_bytes()).into_owned();
                return Err(ModelError::at(
                    &shown,
                    &text,
                    at,
                    ModelErrorKind::Syntax,
                    "the file is not valid UTF-8",
                ));
            }
        };
        Model::from_str_with(&text, &shown, limits)
    }

    /// Parse and validate model text with the default [`Limits`]; `path` names the file in
    /// messages.
    pub fn from_str(text: &str, path: &str) -> Result<Model, ModelError> {
        Model::from_str_with(text, path, &Limits::default())
    }

    /// Parse and validate model text; `path` names the file in messages.
    pub fn from_str_with(text: &str, path: &str, limits: &Limits) -> Result<Model, ModelError> {
        // Stage 1: TOML syntax.
        if let Err(e) = toml::from_str::<toml::Table>(text) {
            let at = e.span().map_or(0, |s| s.start);
            return Err(ModelError::at(
                path,
                text,
                at,
                ModelErrorKind::Syntax,
                format!("invalid TOML: {}", e.message()),
            ));
        }
        // Stage 2: the schema.
        let raw: RawModel = toml::from_str(text).map_err(|e| {
            let at = e.span().map_or(0, |s| s.start);
            ModelError::at(path, text, at, ModelErrorKind::Schema, e.message())
        })?;
        // Stage 3: the values.
        Validator { path, text }.model(raw, limits)
    }

    /// Check a model built in code (e.g. with [`Model::cart_pendulum`] and edits) against
    /// the same rules as a model file; errors carry no position.
    pub fn validate(&self, limits: &Limits) -> Result<(), ModelError> {
        let e = |kind, msg: String| Err(ModelError::whole_file(&self.name, kind, msg));
        if let Some(p) = identifier_problem(&self.name) {
            return e(
                ModelErrorKind::Identifier,
                format!("name {} {p}", quote(&self.name)),
            );
        }
        let n = self.system.links;
        if let Some((kind, p)) = limits.links_problem(n.min(i64::MAX as usize) as i64) {
            return e(kind, format!("links = {n} {p}"));
        }
        let p = &self.parameters;
        if !p.g.is_finite() {
            return e(ModelErrorKind::Value, format!("g = {} must be finite", p.g));
        }
        for (key, v, len) in [("m", &p.m, n + 1), ("l", &p.l, n)] {
            if v.len() != len {
                return e(
                    ModelErrorKind::Shape,
                    format!("{key} has {} values, expected {len}", v.len()),
                );
            }
            if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| !positive_finite(**x)) {
                return e(
                    ModelErrorKind::Value,
                    format!("{key}{i} = {x} must be positive and finite"),
                );
            }
        }
        let nx = self.nx();
        let nr = self.nr();
        let check_matrix = |what: &str, m: &[Vec<f64>], dim: usize| {
            if m.len() != dim || m.iter().any(|r| r.len() != dim) {
                return Err(ModelError::whole_file(
                    &self.name,
                    ModelErrorKind::Shape,
                    format!("{what} must be {dim} × {dim}"),
                ));
            }
            if m.iter().flatten().any(|x| !x.is_finite()) {
                return Err(ModelError::whole_file(
                    &self.name,
                    ModelErrorKind::Value,
                    format!("{what} has a non-finite entry"),
                ));
            }
            Ok(())
        };
        if let QWeight::Matrix(m) = &self.controller.q {
            check_matrix("controller.q", m, nx)?;
        }
        match &self.controller.r {
            RWeight::Matrix(m) => check_matrix("controller.r", m, nr)?,
            RWeight::Scalar(r) if !positive_finite(*r) => {
                return e(
                    ModelErrorKind::Value,
                    format!("controller.r = {r} must be positive and finite"),
                );
            }
            RWeight::Scalar(_) => {}
        }
        let s = &self.simulation;
        if !positive_finite(s.t_end) {
            return e(
                ModelErrorKind::Value,
                format!("simulation.t_end = {} must be positive and finite", s.t_end),
            );
        }
        if !(2..=MAX_POINTS).contains(&s.points) {
            return e(
                ModelErrorKind::Value,
                format!(
                    "simulation.points = {} must be in 2..={MAX_POINTS}",
                    s.points
                ),
            );
        }
        for (key, v) in [("q0", &s.q0), ("u0", &s.u0)] {
            if let Some(v) = v {
                if v.len() != n + 1 {
                    return e(
                        ModelErrorKind::Shape,
                        format!(
                            "simulation.{key} has {} values, expected {}",
                            v.len(),
                            n + 1
                        ),
                    );
                }
                if v.iter().any(|x| !x.is_finite()) {
                    return e(
                        ModelErrorKind::Value,
                        format!("simulation.{key} has a non-finite value"),
                    );
                }
            }
        }
        Ok(())
    }

    /// Number of links n.
    pub fn links(&self) -> usize {
        self.system.links
    }

    /// Number of coordinates (n + 1).
    pub fn nq(&self) -> usize {
        self.system.links + 1
    }

    /// Number of speeds (n + 1).
    pub fn nu(&self) -> usize {
        self.system.links + 1
    }

    /// Number of inputs (1: the cart force `f`).
    pub fn nr(&self) -> usize {
        1
    }

    /// State size NQ + NU.
    pub fn nx(&self) -> usize {
        self.nq() + self.nu()
    }

    /// Parameter values in the seed's order `[g, m0, l0, m1, l1, …, l(n-1), mn]`.
    pub fn parameters(&self) -> Vec<f64> {
        let p = &self.parameters;
        let mut out = Vec::with_capacity(2 * p.l.len() + 2);
        out.push(p.g);
        out.push(p.m[0]);
        for (l, m) in p.l.iter().zip(&p.m[1..]) {
            out.push(*l);
            out.push(*m);
        }
        out
    }

    /// Parameter names in the same order as [`Model::parameters`].
    pub fn parameter_names(&self) -> Vec<String> {
        let mut out = vec!["g".to_string(), "m0".to_string()];
        for i in 0..self.system.links {
            out.push(format!("l{i}"));
            out.push(format!("m{}", i + 1));
        }
        out
    }

    /// The LQR state weight as an NX × NX matrix (rows).
    pub fn q_weight(&self) -> Vec<Vec<f64>> {
        let nx = self.nx();
        match &self.controller.q {
            QWeight::Ones => vec![vec![1.0; nx]; nx],
            QWeight::Identity => (0..nx)
                .map(|i| (0..nx).map(|j| if i == j { 1.0 } else { 0.0 }).collect())
                .collect(),
            QWeight::Matrix(m) => m.clone(),
        }
    }

    /// The LQR input weight as an NR × NR matrix (rows).
    pub fn r_weight(&self) -> Vec<Vec<f64>> {
        let nr = self.nr();
        match &self.controller.r {
            RWeight::Scalar(r) => (0..nr)
                .map(|i| (0..nr).map(|j| if i == j { *r } else { 0.0 }).collect())
                .collect(),
            RWeight::Matrix(m) => m.clone(),
        }
    }

    /// The initial state `x0 = [q0; u0]` for a simulation: the model's `q0`/`u0` where
    /// given, otherwise the seed's start: the cart at 0, every link upright (`π/2`), and
    /// every speed `1` for the closed loop or `1e-3` for the open loop.
    pub fn initial_state(&self, closed_loop: bool) -> Vec<f64> {
        let n1 = self.nq();
        let q = self.simulation.q0.clone().unwrap_or_else(|| {
            let mut q = vec![std::f64::consts::FRAC_PI_2; n1];
            q[0] = 0.0;
            q
        });
        let u = self
            .simulation
            .u0
            .clone()
            .unwrap_or_else(|| vec![if closed_loop { 1.0 } else { 1e-3 }; n1]);
        q.into_iter().chain(u).collect()
    }

    /// Derive the equations of motion (Kane's method), named after the model and with its
    /// parameters as defaults.
    pub fn derive(&self, ctx: &mut Context) -> Result<EquationsOfMotion, MechanicsError> {
        let mut eom = match self.system.kind {
            SystemKind::CartPendulum => systems::cart_pendulum(ctx, self.system.links)?,
        };
        let defaults = self.parameters();
        if eom.params.len() != defaults.len() {
            return Err(MechanicsError::Unsupported(format!(
                "the derived system has {} parameters, the model {}",
                eom.params.len(),
                defaults.len()
            )));
        }
        eom.name = self.name.clone();
        eom.default_params = defaults;
        Ok(eom)
    }
}

/// Stage 3 of parsing: values, with the spans serde kept.
struct Validator<'a> {
    path: &'a str,
    text: &'a str,
}

impl Validator<'_> {
    fn err(&self, span: &Range<usize>, kind: ModelErrorKind, msg: impl Into<String>) -> ModelError {
        err_at(self.path, self.text, span, kind, msg)
    }

    fn model(&self, raw: RawModel, limits: &Limits) -> Result<Model, ModelError> {
        let name_span = raw.name.span();
        let name = raw.name.into_inner();
        if let Some(p) = identifier_problem(&name) {
            return Err(self.err(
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
        let kind_span = system.kind.span();
        let kind = match system.kind.get_ref().as_str() {
            "cart_pendulum" => SystemKind::CartPendulum,
            other => {
                return Err(self.err(
                    &kind_span,
                    ModelErrorKind::Value,
                    format!(
                        "unknown system kind {}; supported: \"cart_pendulum\"",
                        quote(other)
                    ),
                ));
            }
        };
        let links_span = system.links.span();
        let links = *system.links.get_ref();
        if let Some((kind, p)) = limits.links_problem(links) {
            return Err(self.err(&links_span, kind, format!("links = {links} {p}")));
        }
        let n = links as usize;
        let mut model = Model::cart_pendulum(n);
        model.name = name;
        model.system.kind = kind;

        if let Some(params) = raw.parameters {
            let params = params.into_inner();
            if let Some(g) = params.g {
                if !g.get_ref().is_finite() {
                    return Err(self.err(
                        &g.span(),
                        ModelErrorKind::Value,
                        format!("g = {} must be finite", g.get_ref()),
                    ));
                }
                model.parameters.g = *g.get_ref();
            }
            if let Some(m) = params.m {
                model.parameters.m = self.per_body("m", m, n + 1, "m0..mn, the cart first")?;
            }
            if let Some(l) = params.l {
                model.parameters.l = self.per_body("l", l, n, "l0..l(n-1)")?;
            }
        }

        if let Some(c) = raw.controller {
            let c = c.into_inner();
            let nx = model.nx();
            let nr = model.nr();
            if let Some(q) = c.q {
                let span = q.span();
                model.controller.q = match q.into_inner() {
                    RawQ::Named(s) if s == "ones" => QWeight::Ones,
                    RawQ::Named(s) if s == "identity" => QWeight::Identity,
                    RawQ::Named(s) => {
                        return Err(self.err(
                            &span,
                            ModelErrorKind::Value,
                            format!(
                                "controller.q = {} is not a known weight; use \"ones\", \
                                 \"identity\" or a {nx} × {nx} matrix [[…], …]",
                                quote(&s)
                            ),
                        ));
                    }
                    RawQ::Matrix(rows) => {
                        QWeight::Matrix(self.matrix("controller.q", &span, rows, nx)?)
                    }
                };
            }
            if let Some(r) = c.r {
                let span = r.span();
                model.controller.r = match r.into_inner() {
                    RawR::Num(x) if positive_finite(x) => RWeight::Scalar(x),
                    RawR::Num(x) => {
                        return Err(self.err(
                            &span,
                            ModelErrorKind::Value,
                            format!("controller.r = {x} must be positive and finite"),
                        ));
                    }
                    RawR::Matrix(rows) => {
                        RWeight::Matrix(self.matrix("controller.r", &span, rows, nr)?)
                    }
                };
            }
        }

        if let Some(s) = raw.simulation {
            let s = s.into_inner();
            if let Some(t) = s.t_end {
                if !positive_finite(*t.get_ref()) {
                    return Err(self.err(
                        &t.span(),
                        ModelErrorKind::Value,
                        format!(
                            "simulation.t_end = {} must be positive and finite",
                            t.get_ref()
                        ),
                    ));
                }
                model.simulation.t_end = *t.get_ref();
            }
            if let Some(p) = s.points {
                let v = *p.get_ref();
                if v < 2 {
                    return Err(self.err(
                        &p.span(),
                        ModelErrorKind::Value,
                        format!("simulation.points = {v} must be at least 2"),
                    ));
                }
                if v as u64 > MAX_POINTS as u64 {
                    return Err(self.err(
                        &p.span(),
                        ModelErrorKind::Limit,
                        format!("simulation.points = {v} is above the limit of {MAX_POINTS}"),
                    ));
                }
                model.simulation.points = v as usize;
            }
            if let Some(q0) = s.q0 {
                model.simulation.q0 = Some(self.state_part("q0", q0, n + 1)?);
            }
            if let Some(u0) = s.u0 {
                model.simulation.u0 = Some(self.state_part("u0", u0, n + 1)?);
            }
        }
        Ok(model)
    }

    /// `m` or `l`: a positive scalar for every body, or one positive value per body.
    fn per_body(
        &self,
        key: &str,
        v: Spanned<NumOrList>,
        len: usize,
        names: &str,
    ) -> Result<Vec<f64>, ModelError> {
        let span = v.span();
        match v.into_inner() {
            NumOrList::Num(x) => {
                if !positive_finite(x) {
                    return Err(self.err(
                        &span,
                        ModelErrorKind::Value,
                        format!("{key} = {x} must be positive and finite"),
                    ));
                }
                Ok(vec![x; len])
            }
            NumOrList::List(xs) => {
                if xs.len() != len {
                    return Err(self.err(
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
                            Err(self.err(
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
        &self,
        key: &str,
        v: Spanned<Vec<Spanned<f64>>>,
        len: usize,
    ) -> Result<Vec<f64>, ModelError> {
        let span = v.span();
        let xs = v.into_inner();
        if xs.len() != len {
            return Err(self.err(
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
                    Err(self.err(
                        &x.span(),
                        ModelErrorKind::Value,
                        format!("simulation.{key}[{i}] = {v} must be finite"),
                    ))
                }
            })
            .collect()
    }

    fn matrix(
        &self,
        key: &str,
        span: &Range<usize>,
        rows: RawMatrix,
        dim: usize,
    ) -> Result<Vec<Vec<f64>>, ModelError> {
        if rows.len() != dim {
            return Err(self.err(
                span,
                ModelErrorKind::Shape,
                format!(
                    "{key} has {} rows but must be {dim} × {dim} for this model",
                    rows.len()
                ),
            ));
        }
        let mut out = Vec::with_capacity(dim);
        for (i, row) in rows.into_iter().enumerate() {
            let rspan = row.span();
            let row = row.into_inner();
            if row.len() != dim {
                return Err(self.err(
                    &rspan,
                    ModelErrorKind::Shape,
                    format!(
                        "{key} row {i} has {} entries but must have {dim} ({dim} × {dim})",
                        row.len()
                    ),
                ));
            }
            let mut r = Vec::with_capacity(dim);
            for (j, x) in row.into_iter().enumerate() {
                let v = *x.get_ref();
                if !v.is_finite() {
                    return Err(self.err(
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
}
