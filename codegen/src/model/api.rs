//! [`Model`]: a validated model file, what the CLI, `build.rs` and the runtime wiring use.

use super::ang_vel::{ModelWarning, check_rates};
use super::derive::{Extras, derive, drawn_positions};
use super::error::{ModelError, ModelErrorKind, quote};
use super::expressions::{Defs, read as read_expressions};
use super::lower::{Names, build, declare_all};
use super::raw::RawModel;
use super::schema::{Doc, Ordered};
use super::sections::{self, Constants};
use super::source::Src;
use super::value::Sym;
use super::values::{check_masses, operating_point, starts};
use super::visual::VisualParts;
use super::{
    Controller, Limits, MAX_FILE_BYTES, QWeight, RWeight, Simulation, System, Visual,
    identifier_problem,
};
use crate::expr::Context;
use crate::mechanics::{EquationsOfMotion, MechanicsError, PointId};
use crate::systems::{CartPendulumSpec, cart_pendulum_document};
use std::path::Path;
use toml::Spanned;

/// A validated model: the general document, its current parameter values and every
/// section resolved. Built by [`Model::from_file`], [`Model::from_str`] or
/// [`Model::cart_pendulum`].
#[derive(Clone, Debug)]
pub struct Model {
    /// A valid, non-keyword Rust identifier; names the module or crate.
    pub name: String,
    /// The first-version `[system]`, when the model was written as that shorthand
    /// (compatibility: the bundled code is chosen by it).
    pub system: Option<System>,
    /// `[controller]`: LQR weights.
    pub controller: Controller,
    /// `[simulation]`'s times.
    pub simulation: Simulation,
    pub(super) doc: Doc,
    pub(super) path: String,
    pub(super) text: String,
    pub(super) values: Vec<f64>,
    pub(super) names: Names,
    pub(super) defs: Defs,
    pub(super) visual: VisualParts,
    /// `[report] sweep`, checked.
    pub(super) sweep: Option<super::SweepSpec>,
    /// What the file says that is valid but probably not meant (see [`Model::warnings`]).
    pub(super) warnings: Vec<ModelWarning>,
    /// Every set `ang_vel` is its orientation's rate (the derivation may then save
    /// operations: `World::set_rates_consistent`).
    pub(super) rates_consistent: bool,
}

impl PartialEq for Model {
    /// Two models are equal when they say the same: same shorthand (if any) and the same
    /// general document.
    fn eq(&self, other: &Model) -> bool {
        self.system == other.system && self.to_toml_string() == other.to_toml_string()
    }
}

fn keys<V>(t: &Option<Spanned<Ordered<V>>>) -> Vec<String> {
    t.as_ref().map_or(vec![], |t| {
        t.get_ref()
            .0
            .iter()
            .map(|(k, _)| k.get_ref().clone())
            .collect()
    })
}

impl Model {
    /// The seed's `n`-link cart pendulum (`cart_pendulum_<n>`, [`CartPendulumSpec::seed`]).
    pub fn cart_pendulum(n: usize) -> Model {
        let spec = CartPendulumSpec::seed(n);
        Model::from_spec(&spec, Controller::seed(), "cart_pendulum")
            // The seed's document is valid for every n (tested for 0..=6 and 100).
            .expect("the seed's cart-pendulum document is a valid model")
    }

    fn from_spec(spec: &CartPendulumSpec, c: Controller, path: &str) -> Result<Model, ModelError> {
        let text = cart_pendulum_document(spec);
        let mut m = Model::general(text, path)?;
        m.controller = c;
        m.system = Some(System {
            kind: super::SystemKind::CartPendulum,
            links: spec.links(),
        });
        Ok(m)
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

    /// Parse and validate model text (general or shorthand); `path` names the file in
    /// messages.
    pub fn from_str_with(text: &str, path: &str, limits: &Limits) -> Result<Model, ModelError> {
        let src = Src { path, text };
        let table = toml::from_str::<toml::Table>(text).map_err(|e| {
            let at = e.span().map_or(0, |s| s.start);
            ModelError::at(
                path,
                text,
                at,
                ModelErrorKind::Syntax,
                format!("invalid TOML: {}", e.message()),
            )
        })?;
        if table.contains_key("system") {
            let raw: RawModel = toml::from_str(text).map_err(|e| schema_error(&src, &e))?;
            let s = super::shorthand::read(&src, raw, limits)?;
            let mut m = Model::from_spec(&s.spec, s.controller, path)?;
            m.system = Some(System {
                kind: s.kind,
                links: s.spec.links(),
            });
            return Ok(m);
        }
        Model::general(text.to_string(), path)
    }

    /// Read a general document.
    fn general(text: String, path: &str) -> Result<Model, ModelError> {
        let src = Src { path, text: &text };
        let doc: Doc = toml::from_str(&text).map_err(|e| schema_error(&src, &e))?;
        let doc = super::joints::expand(&src, doc)?;
        let values: Vec<f64> = doc.parameters.as_ref().map_or(vec![], |p| {
            p.get_ref().0.iter().map(|(_, v)| *v.get_ref()).collect()
        });
        let v = validate_doc(&src, &doc, &values)?;
        let (names, defs, controller, simulation, visual) =
            (v.names, v.defs, v.controller, v.simulation, v.visual);
        let sweep = super::report::sweep(&src, &doc, &keys(&doc.parameters))?;
        Ok(Model {
            warnings: v.warnings,
            rates_consistent: v.rates_consistent,
            name: doc.name.get_ref().clone(),
            system: None,
            controller,
            simulation,
            doc,
            path: path.to_string(),
            text: text.clone(),
            values,
            names,
            defs,
            visual,
            sweep,
        })
    }

    /// Check the model (as [`Model::to_toml_string`] writes it, so edits of the public
    /// fields count) with the same validator as a file; and `links` against `limits`.
    pub fn validate(&self, limits: &Limits) -> Result<(), ModelError> {
        if let Some(s) = &self.system {
            if let Some((kind, p)) = limits.links_problem(s.links.min(i64::MAX as usize) as i64) {
                return Err(ModelError::whole_file(
                    &self.name,
                    kind,
                    format!("links = {} {p}", s.links),
                ));
            }
        }
        Model::from_str(&self.to_toml_string(), &self.name).map(|_| ())
    }

    /// The general model file this model is (`pydy-gen expand`).
    pub fn to_toml_string(&self) -> String {
        let mut doc = self.doc.clone();
        doc.name = Spanned::new(0..0, self.name.clone());
        if let Some(p) = &mut doc.parameters {
            for ((_, v), x) in p.get_mut().0.iter_mut().zip(&self.values) {
                *v = Spanned::new(0..0, *x);
            }
        }
        doc.controller = Some(Spanned::new(
            0..0,
            sections::raw_controller(
                &self.controller,
                &[self.coordinate_names(), self.speed_names()].concat(),
            ),
        ));
        let mut sim = doc.simulation.map(|s| s.into_inner()).unwrap_or_default();
        sim.t_end = Some(Spanned::new(0..0, self.simulation.t_end));
        sim.points = Some(Spanned::new(0..0, self.simulation.points as i64));
        doc.simulation = Some(Spanned::new(0..0, sim));
        toml::to_string(&doc).unwrap_or_else(|e| format!("# cannot write the model: {e}\n"))
    }

    /// What the generated code of this model depends on, as text: the general document
    /// without its name, description, parameter and input values, operating point,
    /// controller, simulation, report and the look of `[visual]` (all passed to the code at
    /// run time, or not used by it).
    /// Two models with the same key have the same generated functions up to their names
    /// and defaults, so compiled code of one serves the other (the CLI's bundled models).
    pub fn structure_key(&self) -> String {
        let mut doc = self.doc.clone();
        doc.name = Spanned::new(0..0, String::new());
        doc.description = None;
        for table in [&mut doc.parameters, &mut doc.inputs].into_iter().flatten() {
            for (_, v) in &mut table.get_mut().0 {
                *v = Spanned::new(0..0, 0.0);
            }
        }
        doc.operating_point = None;
        doc.controller = None;
        doc.simulation = None;
        doc.report = None;
        // What is drawn decides the generated code (the drawn points and frames), how it
        // looks does not: shape sizes, colours, offsets, angles, the view and the camera
        // are read at run time.
        if let Some(v) = &mut doc.visual {
            let v = v.get_mut();
            v.view = None;
            v.camera = None;
            for s in &mut v.shapes {
                let s = s.get_mut();
                s.shape = Spanned::new(0..0, String::new());
                s.color = None;
                s.offset = None;
                s.rotation = None;
                for v in [
                    &mut s.radius,
                    &mut s.tube_radius,
                    &mut s.length,
                    &mut s.width,
                    &mut s.height,
                    &mut s.depth,
                ] {
                    *v = None;
                }
            }
        }
        doc.events.clear();
        toml::to_string(&doc).unwrap_or_else(|e| format!("# cannot write the model: {e}\n"))
    }

    /// Derive the equations of motion (Kane's method) with the current parameter values as
    /// defaults.
    ///
    /// When every set rate is its orientation's, the two-point theorem may write `ω × r` in
    /// `ω`'s frames or in `r`'s (SymPy's): the same vectors, so the same equations. Both are
    /// derived and the one whose `M_full` and `F_full` cost fewer operations
    /// (optimized as one program, what `pydy-gen stats` reports as "joint") is kept: inertial-frame sums suit absolute angles (the seed),
    /// link frames relative ones (the double pendulum).
    pub fn derive(&self, ctx: &mut Context) -> Result<EquationsOfMotion, MechanicsError> {
        if !self.rates_consistent {
            return self.derive_in(ctx, false);
        }
        let in_w = self.derive_in(ctx, true)?;
        let in_r = self.derive_in(ctx, false)?;
        Ok(if joint_ops(ctx, &in_r) < joint_ops(ctx, &in_w) {
            in_r
        } else {
            in_w
        })
    }

    /// [`Model::derive`] with `ω × r` of the two-point theorem in `ω`'s frames (`in_w`, only
    /// when every set rate is its orientation's) or in `r`'s.
    fn derive_in(
        &self,
        ctx: &mut Context,
        in_w: bool,
    ) -> Result<EquationsOfMotion, MechanicsError> {
        let src = Src {
            path: &self.path,
            text: &self.text,
        };
        let b = build(ctx, src, &self.doc, in_w)
            .map_err(|e| MechanicsError::Unsupported(e.to_string()))?;
        let v = &self.visual;
        let drawn = v
            .points
            .iter()
            .map(|n| {
                let id = b.point_names.iter().find(|p| p.0 == *n).map(|p| p.1);
                (n.clone(), id.unwrap_or(b.origin))
            })
            .collect();
        let frames = v
            .frames
            .iter()
            .filter_map(|n| match self.names.get(n) {
                Some((Sym::Frame(i), _)) => Some((n.clone(), b.frames[*i])),
                _ => None,
            })
            .collect();
        derive(
            ctx,
            b,
            Extras {
                name: self.name.clone(),
                defaults: self.values.clone(),
                drawn,
                frames,
            },
        )
    }

    /// What the file says that is valid but probably not meant, one line each (the CLI
    /// prints them on stderr): a set `ang_vel` that is not the rate of its frame's
    /// orientation ([`ModelWarning::AngVelNotOrientationRate`]).
    pub fn warnings(&self) -> &[ModelWarning] {
        &self.warnings
    }

    /// Parameter names in the model's order (the `PARAMETERS` order).
    pub fn parameter_names(&self) -> Vec<String> {
        keys(&self.doc.parameters)
    }

    /// Coordinate names: independent, then dependent.
    pub fn coordinate_names(&self) -> Vec<String> {
        let c = self.doc.coordinates.get_ref();
        c.independent
            .iter()
            .chain(&c.dependent)
            .map(|s| s.get_ref().clone())
            .collect()
    }

    /// Speed names: independent, then dependent.
    pub fn speed_names(&self) -> Vec<String> {
        let c = self.doc.speeds.get_ref();
        c.independent
            .iter()
            .chain(&c.dependent)
            .map(|s| s.get_ref().clone())
            .collect()
    }

    /// Input names in the model's order.
    pub fn input_names(&self) -> Vec<String> {
        keys(&self.doc.inputs)
    }

    /// Number of dependent coordinates (the last ones).
    pub fn n_dependent_q(&self) -> usize {
        self.doc.coordinates.get_ref().dependent.len()
    }

    /// Number of dependent speeds (the last ones).
    pub fn n_dependent_u(&self) -> usize {
        self.doc.speeds.get_ref().dependent.len()
    }

    /// `description`, if given.
    pub fn description(&self) -> Option<&str> {
        self.doc.description.as_ref().map(|d| d.get_ref().as_str())
    }

    /// Number of links of a cart-pendulum shorthand model, 0 for a general model
    /// (compatibility).
    pub fn links(&self) -> usize {
        self.system.as_ref().map_or(0, |s| s.links)
    }

    /// Number of coordinates.
    pub fn nq(&self) -> usize {
        self.coordinate_names().len()
    }

    /// Number of speeds.
    pub fn nu(&self) -> usize {
        self.speed_names().len()
    }

    /// Number of inputs.
    pub fn nr(&self) -> usize {
        self.input_names().len()
    }

    /// State size NQ + NU.
    pub fn nx(&self) -> usize {
        self.nq() + self.nu()
    }

    /// `[report] sweep`: the parameter sweep the report draws, if any.
    pub fn report_sweep(&self) -> Option<&super::SweepSpec> {
        self.sweep.as_ref()
    }

    /// `[visual]` at the current parameter values (the default drawing without one), as
    /// indices into the derived [`EquationsOfMotion::points`] and `frames`. Shape sizes are
    /// checked when the model is read and by [`Model::set_parameter`].
    pub fn visual(&self) -> Visual {
        let (src, names, values) = self.constants();
        let defs = &self.defs;
        let c = Constants {
            src,
            names,
            values,
            defs,
        };
        let v = &self.visual;
        Visual {
            chains: v.chains.clone(),
            boxes: v.boxes.clone(),
            view: v.view,
            shapes: super::visual::shapes_at(&c, &self.doc, v).unwrap_or_default(),
            default: v.default,
            camera: v.camera,
        }
    }

    /// The LQR design states as indices into `x = [q; u]`: `[controller] states`, or every
    /// independent state (`[q_ind; u_ind]`; all of `x` without constraints).
    pub fn design_states(&self) -> Vec<usize> {
        match &self.controller.states {
            Some(s) => s.clone(),
            None => {
                let (nq, nu) = (self.nq(), self.nu());
                (0..nq - self.n_dependent_q())
                    .chain(nq..nq + nu - self.n_dependent_u())
                    .collect()
            }
        }
    }

    /// The LQR state weight as a matrix (rows) over [`Model::design_states`].
    pub fn q_weight(&self) -> Vec<Vec<f64>> {
        let nx = self.design_states().len();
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
}

impl Controller {
    /// The seed's weights: `Q = ones`, `R = 1`.
    pub fn seed() -> Controller {
        Controller {
            q: QWeight::Ones,
            r: RWeight::Scalar(1.0),
            states: None,
        }
    }
}

fn schema_error(src: &Src<'_>, e: &toml::de::Error) -> ModelError {
    let at = e.span().map_or(0, |s| s.start);
    ModelError::at(src.path, src.text, at, ModelErrorKind::Schema, e.message())
}

/// What [`validate_doc`] finds in a valid document.
struct Validated {
    names: Names,
    defs: Defs,
    controller: Controller,
    simulation: Simulation,
    visual: VisualParts,
    warnings: Vec<ModelWarning>,
    rates_consistent: bool,
}

/// Everything checked about a general document at parameter values `values`: the
/// validator of files and of models built in code alike.
fn validate_doc(src: &Src<'_>, doc: &Doc, values: &[f64]) -> Result<Validated, ModelError> {
    let name = doc.name.get_ref();
    if let Some(p) = identifier_problem(name) {
        return Err(src.at(
            &doc.name.span(),
            ModelErrorKind::Identifier,
            format!(
                "name {} {p}; the name must be a plain Rust identifier such as \"rolling_disc\"",
                quote(name)
            ),
        ));
    }
    for table in [&doc.parameters, &doc.inputs].into_iter().flatten() {
        for (k, v) in &table.get_ref().0 {
            if !v.get_ref().is_finite() {
                return Err(src.at(
                    &v.span(),
                    ModelErrorKind::Value,
                    format!("{} = {} must be finite", k.get_ref(), v.get_ref()),
                ));
            }
        }
    }
    let names = declare_all(src, doc)?;
    super::events::check(src, doc)?;
    let defs = read_expressions(src, doc, &names)?;
    let c = Constants {
        src: *src,
        names: &names,
        values,
        defs: &defs,
    };
    check_masses(&c, doc)?;
    let mut ctx = Context::new();
    let mut b = build(&mut ctx, *src, doc, false)?;
    super::check::check(&mut ctx, src, doc, &b, values)?;
    let frame_names: Vec<String> = doc
        .frames
        .iter()
        .map(|f| f.get_ref().name.get_ref().clone())
        .collect();
    let (warnings, rates_consistent) = check_rates(&mut ctx, src, &mut b, &frame_names, values);
    super::drive::check(&mut ctx, *src, doc, &b, &names)?;
    let nx = b.q.len() + b.u.len();
    let state_names: Vec<(String, bool)> = {
        let (c, s) = (doc.coordinates.get_ref(), doc.speeds.get_ref());
        let ind = |l: &Vec<Spanned<String>>, yes: bool| {
            l.iter()
                .map(move |n| (n.get_ref().clone(), yes))
                .collect::<Vec<_>>()
        };
        [
            ind(&c.independent, true),
            ind(&c.dependent, false),
            ind(&s.independent, true),
            ind(&s.dependent, false),
        ]
        .concat()
    };
    debug_assert_eq!(state_names.len(), nx);
    let controller =
        sections::controller(src, doc.controller.as_ref(), &state_names, b.inputs.len())?;
    let sim = doc.simulation.as_ref().map(|s| s.get_ref());
    let (t_end, points) = sections::simulation_times(
        src,
        sim.and_then(|s| s.t_end.as_ref()),
        sim.and_then(|s| s.points.as_ref()),
    )?;
    let simulation = Simulation { t_end, points };
    let op = operating_point(&c, doc)?;
    starts(&c, doc, &op, &simulation)?;
    let visual = super::visual::resolve(src, doc, &names, &mut ctx, &mut b)?;
    if !visual.default {
        let ids: Vec<PointId> = visual
            .points
            .iter()
            .filter_map(|n| b.point_names.iter().find(|p| p.0 == *n).map(|p| p.1))
            .collect();
        let candidates: Vec<PointId> = b.point_names.iter().map(|p| p.1).collect();
        if drawn_positions(&mut ctx, &mut b.world, b.inertial, &candidates, &ids).is_none() {
            let span = doc.visual.as_ref().map_or(doc.name.span(), |v| v.span());
            return Err(src.at(
                &span,
                ModelErrorKind::Value,
                "visual: the drawn points have no positions from the origin (nor from one \
                 common point); give them origin + pos",
            ));
        }
        super::visual::shapes_at(&c, doc, &visual)?;
    }
    Ok(Validated {
        names,
        defs,
        controller,
        simulation,
        visual,
        warnings,
        rates_consistent,
    })
}

/// Operations of `M_full` and `F_full` optimized as one IR program (the joint count of
/// `pydy-gen stats`); `usize::MAX` when they cannot be lowered.
fn joint_ops(ctx: &Context, e: &EquationsOfMotion) -> usize {
    use crate::ir::{Lowering, Signature};
    let sig = Signature::new(&e.q, &e.u, &e.r, &e.params, &[]);
    let mut l = Lowering::new(ctx, &sig);
    let (Ok(m), Ok(f)) = (
        l.matrix(&e.mass_matrix_full, "mass_matrix_full"),
        l.matrix(&e.forcing_full, "forcing_full"),
    ) else {
        return usize::MAX;
    };
    let (p, _) = crate::ir::optimize(l.finish(vec![m, f]));
    p.op_counts().total()
}
