//! [`Model`]: a validated model file, what the CLI, `build.rs` and the runtime wiring use.

use super::ang_vel::ModelWarning;
use super::derive::{Extras, derive};
use super::expressions::Defs;
use super::lower::{FrameChoice, Names, build};
use super::meaning::Sym;
use super::schema::{Doc, Ordered};
use super::sections::{self, Constants};
use super::source::Src;
use super::visual::VisualParts;
use super::{Controller, Origin, QWeight, RWeight, Simulation, Visual};
use crate::expr::Context;
use crate::mechanics::{EquationsOfMotion, MechanicsError};
use toml::Spanned;

/// A validated model: the general document, its current parameter values and every
/// section resolved. Built by [`Model::from_file`], [`Model::from_str`], a shorthand
/// ([`crate::systems`]) or [`builder::SystemBuilder`](super::builder::SystemBuilder).
#[derive(Clone, Debug)]
pub struct Model {
    /// A valid, non-keyword Rust identifier; names the module or crate.
    pub name: String,
    /// The `[system]` shorthand the model was written as, if any.
    pub shorthand: Option<Origin>,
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
        self.shorthand == other.shorthand && self.to_toml_string() == other.to_toml_string()
    }
}

pub(super) fn keys<V>(t: &Option<Spanned<Ordered<V>>>) -> Vec<String> {
    t.as_ref().map_or(vec![], |t| {
        t.get_ref()
            .0
            .iter()
            .map(|(k, _)| k.get_ref().clone())
            .collect()
    })
}

impl Model {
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
    /// The lowering can write the same vectors in different frames, which gives the same
    /// equations at different costs: when every set rate is its orientation's, the
    /// two-point theorem may write `ω × r` in `ω`'s frames or in `r`'s (SymPy's), and
    /// direction cosines between frames may go through their common ancestor (SymPy's) or
    /// through the root. Each choice is derived and the one whose `M_full` and `F_full`
    /// cost fewest operations (optimized as one program, what `pydy-gen stats` reports as
    /// "joint") is kept, ties to the first: inertial-frame sums suit absolute angles (the
    /// seed), link frames relative ones (the double pendulum), the common ancestor a frame
    /// two rotations below another (the rolling disc), the root a chain whose points are
    /// written in the inertial frame anyway (the joints four-bar). Above
    /// [`FRAME_CHOICE_MAX_SPEEDS`] speeds only the first choice is derived: the other
    /// derivations and optimizations would cost more than the choice saves (at 61 speeds
    /// a second one made the seed's derivation 2.8× slower).
    pub fn derive(&self, ctx: &mut Context) -> Result<EquationsOfMotion, MechanicsError> {
        let rates = if self.rates_consistent {
            &[true, false][..]
        } else {
            &[false][..]
        };
        let mut choices = Vec::new();
        for through_root in [true, false] {
            for &rates_consistent in rates {
                choices.push(FrameChoice {
                    rates_consistent,
                    through_root,
                });
            }
        }
        if self.nu() > FRAME_CHOICE_MAX_SPEEDS {
            return self.derive_in(ctx, choices[0]);
        }
        let mut best: Option<(usize, EquationsOfMotion)> = None;
        for c in choices {
            let eom = self.derive_in(ctx, c)?;
            let ops = joint_ops(ctx, &eom);
            if best.as_ref().is_none_or(|b| ops < b.0) {
                best = Some((ops, eom));
            }
        }
        Ok(best.expect("at least one choice").1)
    }

    /// [`Model::derive`] with the vectors written as `frames` says.
    fn derive_in(
        &self,
        ctx: &mut Context,
        frames: FrameChoice,
    ) -> Result<EquationsOfMotion, MechanicsError> {
        let src = Src {
            path: &self.path,
            text: &self.text,
        };
        let b = build(ctx, src, &self.doc, frames)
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
/// Most speeds for which [`Model::derive`] derives both frame choices of the two-point
/// theorem and keeps the cheaper (every shipped model with a choice but the seeds above
/// 15 links, whose choice, `ω`'s frames, is known from the smaller ones).
pub const FRAME_CHOICE_MAX_SPEEDS: usize = 16;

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
