//! From a general model document ([`Doc`]) to the mechanics layer: the names, the [`World`]
//! of frames and points, bodies, loads, kinematic and constraint equations. This is also
//! the model's validator: every name, order, type and form rule of docs/model-format.md is
//! checked here (and in `check` for the numeric ones), with located messages.

use super::error::{ModelError, ModelErrorKind, quote};
use super::expressions::{self, Defs};
use super::meaning::{Allow, At, RESERVED, Scope, Sym, Val};
use super::parse::parse;
use super::schema::{Doc, Expr, FrameDecl, PointDecl};
use super::source::Src;
use crate::expr::{Context, ExprId};
use crate::ident::name_problem;
use crate::mechanics::{Body, FrameId, Inertia, Load, Particle, PointId, RigidBody, Vector, World};
use std::collections::HashMap;
use std::ops::Range;
use toml::Spanned;

mod auxiliary;
mod bodies;
mod declare;
use bodies::symbols;
use declare::own;
pub(crate) use declare::{declare_all, frame_and_origin};
mod geometry;
mod outputs;

pub(crate) use auxiliary::AuxWorld;
pub(crate) use outputs::potential_energy;

/// The declared names: what each denotes and where it is declared.
pub(crate) type Names = HashMap<String, (Sym, Range<usize>)>;

/// Everything the model builds, ready for Kane's method.
pub(crate) struct Built {
    pub world: World,
    pub inertial: FrameId,
    pub origin: PointId,
    pub params: Vec<ExprId>,
    pub inputs: Vec<ExprId>,
    /// Independent then dependent.
    pub q: Vec<ExprId>,
    pub u: Vec<ExprId>,
    pub n_dep_q: usize,
    pub n_dep_u: usize,
    pub bodies: Vec<Body>,
    pub loads: Vec<Load>,
    pub gravity: Option<Vector>,
    pub kd: Vec<ExprId>,
    pub configuration: Vec<ExprId>,
    pub velocity: Vec<ExprId>,
    /// Every declared point, by declaration order (0 = origin), with its name.
    pub point_names: Vec<(String, PointId)>,
    /// `[constraint_forces]`: the system built again with the auxiliary speeds.
    pub aux: Option<AuxWorld>,
    /// `[outputs]` as scalars (a vector's inertial components `name.x`, `.y`, `.z`), which
    /// may contain `q̇` and `u̇`.
    pub outputs: Vec<(String, ExprId)>,
    /// Every set `ang_vel`, in file order.
    pub set_ang_vels: Vec<SetAngVel>,
    /// The `[[events]]` expressions, then those given to [`build_with`].
    pub events: Vec<ExprId>,
    /// Every frame, by declaration order (0 = the inertial frame).
    pub frames: Vec<FrameId>,
    /// The `[expressions]` values and definitions (for reading more expressions later).
    pub exprs: Vec<ExprId>,
    pub defs: Defs,
}

/// A frame's set `ang_vel` (`frames[index]`): `ᴿω_F = omega` with `R` = `reference`.
pub(crate) struct SetAngVel {
    pub index: usize,
    pub frame: FrameId,
    pub reference: FrameId,
    pub omega: Vector,
    /// The `ang_vel` string's span.
    pub span: Range<usize>,
}

/// The tables an expression is evaluated against, filled as the model is read.
struct Tables {
    names: Names,
    params: Vec<ExprId>,
    inputs: Vec<ExprId>,
    q: Vec<ExprId>,
    u: Vec<ExprId>,
    frames: Vec<FrameId>,
    points: Vec<PointId>,
    inertial: FrameId,
    exprs: Vec<ExprId>,
    defs: Defs,
}

impl Tables {
    fn scope(&self, allow: Allow) -> Scope<'_> {
        Scope {
            names: &self.names,
            params: &self.params,
            inputs: &self.inputs,
            q: &self.q,
            u: &self.u,
            frames: &self.frames,
            points: &self.points,
            inertial: self.inertial,
            frames_ready: self.frames.len(),
            points_ready: self.points.len(),
            allow,
            exprs: &self.exprs,
            defs: &self.defs,
        }
    }
}

/// Parse and evaluate the expression string `e`.
pub(crate) fn eval_str(
    ctx: &mut Context,
    world: &mut World,
    scope: &Scope<'_>,
    src: &Src<'_>,
    e: &Expr,
    what: &str,
) -> Result<Val, ModelError> {
    let at = At { src, expr: e, what };
    let ast = parse(e.get_ref())
        .map_err(|pe| at.err(&pe.span, ModelErrorKind::Expression, &pe.message))?;
    let v = scope.eval(ctx, world, &at, &ast)?;
    if let Err(err) = ctx.check() {
        return Err(at.err(
            &(0..e.get_ref().len()),
            ModelErrorKind::Value,
            &err.to_string(),
        ));
    }
    Ok(v)
}

fn to_scalar(src: &Src<'_>, e: &Expr, what: &str, v: Val) -> Result<ExprId, ModelError> {
    match v {
        Val::S(s) => Ok(s),
        Val::V(_) => Err(src.in_expr(
            e,
            0,
            ModelErrorKind::Type,
            format!(
                "{what}: {} is a vector where a scalar is expected",
                quote(e.get_ref())
            ),
        )),
    }
}

fn to_vector(
    ctx: &Context,
    src: &Src<'_>,
    e: &Expr,
    what: &str,
    v: Val,
) -> Result<Vector, ModelError> {
    match v {
        Val::V(v) => Ok(v),
        Val::S(s) if ctx.is_zero(s) => Ok(Vector::zero()),
        Val::S(_) => Err(src.in_expr(
            e,
            0,
            ModelErrorKind::Type,
            format!(
                "{what}: {} is a scalar where a vector is expected",
                quote(e.get_ref())
            ),
        )),
    }
}

struct Lowering<'a, 'c> {
    src: Src<'a>,
    ctx: &'c mut Context,
    world: World,
    tab: Tables,
    set_ang_vels: Vec<SetAngVel>,
}

impl Lowering<'_, '_> {
    fn scalar(&mut self, e: &Expr, what: &str, allow: Allow) -> Result<ExprId, ModelError> {
        let scope = self.tab.scope(allow);
        let v = eval_str(self.ctx, &mut self.world, &scope, &self.src, e, what)?;
        to_scalar(&self.src, e, what, v)
    }

    /// An event's expression (read against `src`): a scalar function of the state.
    fn event(&mut self, src: &Src<'_>, e: &Expr, what: &str) -> Result<ExprId, ModelError> {
        let scope = self.tab.scope(Allow::All);
        let v = eval_str(self.ctx, &mut self.world, &scope, src, e, what)?;
        let id = to_scalar(src, e, what, v)?;
        super::events::check_state_function(self.ctx, src, e, what, id)?;
        Ok(id)
    }

    fn vector(&mut self, e: &Expr, what: &str) -> Result<Vector, ModelError> {
        let scope = self.tab.scope(Allow::All);
        let v = eval_str(self.ctx, &mut self.world, &scope, &self.src, e, what)?;
        to_vector(self.ctx, &self.src, e, what, v)
    }

    fn err(&self, span: &Range<usize>, kind: ModelErrorKind, msg: String) -> ModelError {
        self.src.at(span, kind, msg)
    }

    /// A frame named by a plain string field (`parent`, `ang_vel_in`, `frame`, …).
    fn frame_ref(&self, n: &Spanned<String>, what: &str) -> Result<FrameId, ModelError> {
        match self.tab.names.get(n.get_ref()) {
            Some((Sym::Frame(i), _)) if *i < self.tab.frames.len() => Ok(self.tab.frames[*i]),
            Some((Sym::Frame(_), _)) => Err(self.err(
                &n.span(),
                ModelErrorKind::Order,
                format!(
                    "{what} {} is declared further down; a frame may use only the frames above it",
                    quote(n.get_ref())
                ),
            )),
            Some((s, _)) => Err(self.err(
                &n.span(),
                ModelErrorKind::Type,
                format!("{what} {} is {}, not a frame", quote(n.get_ref()), s.what()),
            )),
            None => Err(self.err(
                &n.span(),
                ModelErrorKind::Name,
                format!("{what} {} is not a declared frame", quote(n.get_ref())),
            )),
        }
    }

    /// A point named by a plain string field.
    fn point_ref(&self, n: &Spanned<String>, what: &str) -> Result<PointId, ModelError> {
        match self.tab.names.get(n.get_ref()) {
            Some((Sym::Point(i), _)) if *i < self.tab.points.len() => Ok(self.tab.points[*i]),
            Some((Sym::Point(_), _)) => Err(self.err(
                &n.span(),
                ModelErrorKind::Order,
                format!(
                    "{what} {} is declared further down; a point may use only the points above it",
                    quote(n.get_ref())
                ),
            )),
            Some((s, _)) => Err(self.err(
                &n.span(),
                ModelErrorKind::Type,
                format!("{what} {} is {}, not a point", quote(n.get_ref()), s.what()),
            )),
            None => Err(self.err(
                &n.span(),
                ModelErrorKind::Name,
                format!("{what} {} is not a declared point", quote(n.get_ref())),
            )),
        }
    }

    fn mech(&self, span: &Range<usize>, what: &str, e: impl std::fmt::Display) -> ModelError {
        self.err(span, ModelErrorKind::Value, format!("{what}: {e}"))
    }
}

/// Which of two equal ways the lowering writes vectors (both right; each saves operations
/// on some models, so [`super::Model::derive`] may try them).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct FrameChoice {
    /// Every set `ang_vel` is known to be its orientation's rate
    /// ([`World::set_rates_consistent`]; `false` is always right, `true` saves operations).
    pub rates_consistent: bool,
    /// Direction cosines always through the orientation tree's root
    /// ([`World::set_dcm_through_root`]; `false`: through the frames' common ancestor).
    pub through_root: bool,
}

impl From<bool> for FrameChoice {
    /// `rates_consistent`, with SymPy's direction cosines (along the path between frames).
    fn from(rates_consistent: bool) -> FrameChoice {
        FrameChoice {
            rates_consistent,
            through_root: false,
        }
    }
}

/// Build the whole system of `doc` in `ctx`, and with `[constraint_forces]` the same system
/// again with their auxiliary speeds ([`auxiliary`]), writing vectors as `frames` says.
pub(crate) fn build(
    ctx: &mut Context,
    src: Src<'_>,
    doc: &Doc,
    frames: FrameChoice,
) -> Result<Built, ModelError> {
    build_with(ctx, src, doc, frames, &[])
}

/// [`build`], with more event expressions (each read against its own text, `what` naming
/// it in messages) after the model's `[[events]]`.
pub(crate) fn build_with(
    ctx: &mut Context,
    src: Src<'_>,
    doc: &Doc,
    frames: FrameChoice,
    extra_events: &[(Src<'_>, Expr, String)],
) -> Result<Built, ModelError> {
    let mut b = build_pass(ctx, src, doc, frames, None, extra_events)?;
    b.aux = auxiliary::build_aux(ctx, src, doc, frames)?;
    Ok(b)
}

/// Auxiliary speeds to add to point velocities: per point index (0 = origin, `i + 1` =
/// `points[i]`), the speeds and the direction expressions, and where the directions' vectors
/// go.
pub(crate) type AuxPlan<'d> = Vec<(usize, Vec<(ExprId, &'d Expr)>)>;

/// One lowering of `doc`; with `aux`, each named point's velocity gets `Σ uaₖ dₖ` right after
/// it is set (so every velocity derived from it has them), and the directions' vectors are
/// returned in plan order. `extra_events` are read after the model's `[[events]]`.
fn build_pass(
    ctx: &mut Context,
    src: Src<'_>,
    doc: &Doc,
    frames: FrameChoice,
    aux: Option<(&AuxPlan<'_>, &mut Vec<Vector>)>,
    extra_events: &[(Src<'_>, Expr, String)],
) -> Result<Built, ModelError> {
    let names = declare_all(&src, doc)?;
    let defs = expressions::read(&src, doc, &names)?;
    let (params, inputs, q, u) = symbols(ctx, &src, doc)?;
    let (c, s) = (doc.coordinates.get_ref(), doc.speeds.get_ref());
    let (frame_name, origin_name) = frame_and_origin(doc);
    let mut world = World::new();
    world.set_rates_consistent(frames.rates_consistent);
    world.set_dcm_through_root(frames.through_root);
    let inertial = world.frame(frame_name.get_ref());
    let origin = world.point(origin_name.get_ref());
    world.set_vel(origin, inertial, Vector::zero());
    let mut l = Lowering {
        src,
        ctx,
        world,
        tab: Tables {
            names,
            params,
            inputs,
            q,
            u,
            frames: vec![inertial],
            points: vec![origin],
            inertial,
            exprs: Vec::new(),
            defs,
        },
        set_ang_vels: Vec::new(),
    };
    let scope = l.tab.scope(Allow::All);
    let exprs = expressions::values(l.ctx, &mut l.world, &scope, &l.src, &|_, _| true)?;
    l.tab.exprs = exprs;
    for (i, f) in doc.frames.iter().enumerate() {
        l.frame(i, f)?;
    }
    let plain = aux.is_none();
    let (plan, dirs) = match aux {
        Some((plan, dirs)) => (&plan[..], Some(dirs)),
        None => (&[][..], None),
    };
    let mut dirs = dirs;
    l.add_aux(plan, 0, &mut dirs)?;
    for (i, p) in doc.points.iter().enumerate() {
        l.point(i, p)?;
        l.add_aux(plan, i + 1, &mut dirs)?;
    }
    let bodies = l.bodies(doc)?;
    let (loads, gravity) = l.loads(doc, &bodies)?;
    let (kd, configuration, velocity) = l.equations(doc)?;
    let outputs = match plain {
        true => l.outputs(doc, &bodies, gravity.as_ref(), origin)?,
        false => Vec::new(),
    };
    let events = l.events(doc, extra_events)?;
    let mut point_names = vec![(origin_name.get_ref().clone(), origin)];
    for (p, id) in doc.points.iter().zip(&l.tab.points[1..]) {
        point_names.push((p.get_ref().name.get_ref().clone(), *id));
    }
    let Tables {
        params,
        inputs,
        q,
        u,
        frames,
        exprs,
        defs,
        ..
    } = l.tab;
    Ok(Built {
        world: l.world,
        inertial,
        origin,
        params,
        inputs,
        q,
        u,
        n_dep_q: c.dependent.len(),
        n_dep_u: s.dependent.len(),
        bodies,
        loads,
        gravity,
        kd,
        configuration,
        velocity,
        point_names,
        aux: None,
        outputs,
        set_ang_vels: l.set_ang_vels,
        events,
        frames,
        exprs,
        defs,
    })
}
