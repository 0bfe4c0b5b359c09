//! From a general model document ([`Doc`]) to the mechanics layer: the names, the [`World`]
//! of frames and points, bodies, loads, kinematic and constraint equations. This is also
//! the model's validator: every name, order, type and form rule of MODEL_FORMAT.md is
//! checked here (and in `check` for the numeric ones), with located messages.

use super::error::{ModelError, ModelErrorKind, quote};
use super::expressions::{self, Defs};
use super::parse::parse;
use super::schema::{Doc, Expr, FrameDecl, PointDecl};
use super::source::Src;
use super::value::{Allow, At, RESERVED, Scope, Sym, Val};
use crate::expr::{Context, ExprId};
use crate::ident::name_problem;
use crate::mechanics::{Body, FrameId, Inertia, Load, Particle, PointId, RigidBody, Vector, World};
use std::collections::HashMap;
use std::ops::Range;
use toml::Spanned;

mod auxiliary;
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

/// Declare `name` as `sym`, refusing bad identifiers, reserved words and duplicates.
fn declare(
    src: &Src<'_>,
    names: &mut Names,
    name: &Spanned<String>,
    sym: Sym,
) -> Result<(), ModelError> {
    let n = name.get_ref();
    let span = name.span();
    if let Some(p) = name_problem(n) {
        return Err(src.at(
            &span,
            ModelErrorKind::Identifier,
            format!("{} ({}) {p}", quote(n), sym.what()),
        ));
    }
    if RESERVED.contains(&n.as_str()) {
        return Err(src.at(
            &span,
            ModelErrorKind::Name,
            format!(
                "{} cannot be declared as {}: it is reserved (the time t, pi and the \
                 functions of expressions)",
                quote(n),
                sym.what()
            ),
        ));
    }
    if let Some((old, at)) = names.get(n) {
        let (line, col) = super::error::line_column(src.text, at.start);
        return Err(src.at(
            &span,
            ModelErrorKind::Name,
            format!(
                "{} is declared twice: as {} here and as {} at {line}:{col}",
                quote(n),
                sym.what(),
                old.what()
            ),
        ));
    }
    names.insert(n.clone(), (sym, span));
    Ok(())
}

/// The name of the inertial frame and of the origin, with the spans to blame.
pub(crate) fn frame_and_origin(doc: &Doc) -> (Spanned<String>, Spanned<String>) {
    let at = doc.name.span();
    let frame = doc
        .inertial_frame
        .clone()
        .unwrap_or_else(|| Spanned::new(at.clone(), "N".into()));
    let origin = doc
        .origin
        .clone()
        .unwrap_or_else(|| Spanned::new(at, "O".into()));
    (frame, origin)
}

/// Every declared name (the first pass: later sections may use names declared anywhere).
pub(crate) fn declare_all(src: &Src<'_>, doc: &Doc) -> Result<Names, ModelError> {
    let mut names = Names::new();
    if let Some(p) = &doc.parameters {
        for (i, (k, _)) in p.get_ref().0.iter().enumerate() {
            declare(src, &mut names, k, Sym::Param(i))?;
        }
    }
    if let Some(p) = &doc.inputs {
        for (i, (k, _)) in p.get_ref().0.iter().enumerate() {
            declare(src, &mut names, k, Sym::Input(i))?;
        }
    }
    let c = doc.coordinates.get_ref();
    for (i, k) in c.independent.iter().chain(&c.dependent).enumerate() {
        declare(src, &mut names, k, Sym::Coord(i))?;
    }
    let s = doc.speeds.get_ref();
    for (i, k) in s.independent.iter().chain(&s.dependent).enumerate() {
        declare(src, &mut names, k, Sym::Speed(i))?;
    }
    if let Some(e) = &doc.expressions {
        for (i, (k, _)) in e.get_ref().0.iter().enumerate() {
            declare(src, &mut names, k, Sym::Expr(i))?;
        }
    }
    let (frame, origin) = frame_and_origin(doc);
    declare(src, &mut names, &frame, Sym::Frame(0))?;
    for (i, f) in doc.frames.iter().enumerate() {
        declare(src, &mut names, &f.get_ref().name, Sym::Frame(i + 1))?;
    }
    declare(src, &mut names, &origin, Sym::Point(0))?;
    for (i, p) in doc.points.iter().enumerate() {
        declare(src, &mut names, &p.get_ref().name, Sym::Point(i + 1))?;
    }
    Ok(names)
}

/// A body's frame or point; [`super::joints::expand`] gives every body its own before
/// lowering, so a missing one is a document that skipped the expansion.
fn own<'d>(
    v: &'d Option<Spanned<String>>,
    body: &Spanned<String>,
) -> Result<&'d Spanned<String>, ModelError> {
    v.as_ref().ok_or_else(|| {
        ModelError::whole_file(
            body.get_ref(),
            ModelErrorKind::Schema,
            "a body without its frame or point reached the lowering unexpanded",
        )
    })
}

/// Build the whole system of `doc` in `ctx`, and with `[constraint_forces]` the same system
/// again with their auxiliary speeds ([`auxiliary`]). `rates_consistent`: every set
/// `ang_vel` is known to be its orientation's rate ([`World::set_rates_consistent`]; `false`
/// is always right, `true` saves operations).
pub(crate) fn build(
    ctx: &mut Context,
    src: Src<'_>,
    doc: &Doc,
    rates_consistent: bool,
) -> Result<Built, ModelError> {
    build_with(ctx, src, doc, rates_consistent, &[])
}

/// [`build`], with more event expressions (each read against its own text, `what` naming
/// it in messages) after the model's `[[events]]`.
pub(crate) fn build_with(
    ctx: &mut Context,
    src: Src<'_>,
    doc: &Doc,
    rates_consistent: bool,
    extra_events: &[(Src<'_>, Expr, String)],
) -> Result<Built, ModelError> {
    let mut b = build_pass(ctx, src, doc, rates_consistent, None, extra_events)?;
    b.aux = auxiliary::build_aux(ctx, src, doc, rates_consistent)?;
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
    rates_consistent: bool,
    aux: Option<(&AuxPlan<'_>, &mut Vec<Vector>)>,
    extra_events: &[(Src<'_>, Expr, String)],
) -> Result<Built, ModelError> {
    let names = declare_all(&src, doc)?;
    let defs = expressions::read(&src, doc, &names)?;
    let sym_err = |e: crate::expr::ExprError| {
        src.at(
            &doc.name.span(),
            ModelErrorKind::Value,
            format!("cannot declare the symbols: {e}"),
        )
    };
    let mut symbols =
        |keys: Vec<&Spanned<String>>, dynamic: bool| -> Result<Vec<ExprId>, ModelError> {
            keys.into_iter()
                .map(|k| {
                    if dynamic {
                        ctx.dynamic_symbol(k.get_ref())
                    } else {
                        ctx.symbol(k.get_ref())
                    }
                    .map_err(sym_err)
                })
                .collect()
        };
    let pkeys = doc
        .parameters
        .as_ref()
        .map_or(vec![], |p| p.get_ref().0.iter().map(|(k, _)| k).collect());
    let params = symbols(pkeys, false)?;
    let ikeys = doc
        .inputs
        .as_ref()
        .map_or(vec![], |p| p.get_ref().0.iter().map(|(k, _)| k).collect());
    let inputs = symbols(ikeys, true)?;
    let c = doc.coordinates.get_ref();
    let q = symbols(c.independent.iter().chain(&c.dependent).collect(), true)?;
    let s = doc.speeds.get_ref();
    let u = symbols(s.independent.iter().chain(&s.dependent).collect(), true)?;
    let (frame_name, origin_name) = frame_and_origin(doc);
    let mut world = World::new();
    world.set_rates_consistent(rates_consistent);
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
    let mut bodies = Vec::new();
    for (i, p) in doc.particles.iter().enumerate() {
        let p = p.get_ref();
        let what = format!("particles[{i}] {}", quote(p.name.get_ref()));
        let point = l.point_ref(own(&p.point, &p.name)?, &format!("{what} point"))?;
        let mass = l.scalar(&p.mass, &format!("{what} mass"), Allow::Constants)?;
        bodies.push(Body::Particle(Particle {
            name: p.name.get_ref().clone(),
            point,
            mass,
        }));
    }
    for (i, b) in doc.bodies.iter().enumerate() {
        let b = b.get_ref();
        let what = format!("bodies[{i}] {}", quote(b.name.get_ref()));
        let masscenter =
            l.point_ref(own(&b.masscenter, &b.name)?, &format!("{what} masscenter"))?;
        let frame = l.frame_ref(own(&b.frame, &b.name)?, &format!("{what} frame"))?;
        let mass = l.scalar(&b.mass, &format!("{what} mass"), Allow::Constants)?;
        let ine = b.inertia.get_ref();
        let iframe = match &ine.frame {
            Some(f) => l.frame_ref(f, &format!("{what} inertia frame"))?,
            None => frame,
        };
        let mut comp = |e: &Option<Expr>, key: &str| -> Result<ExprId, ModelError> {
            match e {
                Some(e) => l.scalar(e, &format!("{what} inertia {key}"), Allow::All),
                None => Ok(l.ctx.zero()),
            }
        };
        let (xx, yy, zz) = (
            comp(&ine.xx, "xx")?,
            comp(&ine.yy, "yy")?,
            comp(&ine.zz, "zz")?,
        );
        let (xy, yz, zx) = (
            comp(&ine.xy, "xy")?,
            comp(&ine.yz, "yz")?,
            comp(&ine.zx, "zx")?,
        );
        let about = match &b.inertia_about {
            Some(p) => l.point_ref(p, &format!("{what} inertia_about"))?,
            None => masscenter,
        };
        let inertia = Inertia {
            frame: iframe,
            matrix: [[xx, xy, zx], [xy, yy, yz], [zx, yz, zz]],
            about,
        };
        bodies.push(Body::Rigid(RigidBody {
            name: b.name.get_ref().clone(),
            masscenter,
            frame,
            mass,
            inertia,
        }));
    }
    let mut loads = Vec::new();
    for (i, ld) in doc.loads.iter().enumerate() {
        let span = ld.span();
        let ld = ld.get_ref();
        let what = format!("loads[{i}]");
        match (&ld.point, &ld.force, &ld.frame, &ld.torque) {
            (Some(p), Some(f), None, None) => {
                let point = l.point_ref(p, &format!("{what} point"))?;
                let force = l.vector(f, &format!("{what} force"))?;
                loads.push(Load::Force { point, force });
            }
            (None, None, Some(fr), Some(t)) => {
                let frame = l.frame_ref(fr, &format!("{what} frame"))?;
                let torque = l.vector(t, &format!("{what} torque"))?;
                loads.push(Load::Torque { frame, torque });
            }
            _ => {
                return Err(l.err(
                    &span,
                    ModelErrorKind::Schema,
                    format!("{what}: give point + force, or frame + torque"),
                ));
            }
        }
    }
    let gravity = match &doc.gravity {
        Some(g) => Some(l.vector(g, "gravity")?),
        None => None,
    };
    if let Some(g) = &gravity {
        for b in &bodies {
            let (point, mass) = match b {
                Body::Particle(p) => (p.point, p.mass),
                Body::Rigid(r) => (r.masscenter, r.mass),
            };
            let force = g.scale(l.ctx, mass);
            loads.push(Load::Force { point, force });
        }
    }
    let mut kd = Vec::new();
    for (i, e) in doc.kinematics.get_ref().equations.iter().enumerate() {
        kd.push(l.scalar(e, &format!("kinematics.equations[{i}]"), Allow::All)?);
    }
    let (mut configuration, mut velocity) = (Vec::new(), Vec::new());
    if let Some(c) = &doc.constraints {
        for (i, e) in c.get_ref().configuration.iter().enumerate() {
            let what = format!("constraints.configuration[{i}]");
            configuration.push(l.scalar(e, &what, Allow::Configuration)?);
        }
        for (i, e) in c.get_ref().velocity.iter().enumerate() {
            velocity.push(l.scalar(e, &format!("constraints.velocity[{i}]"), Allow::All)?);
        }
    }
    let outputs = match plain {
        true => l.outputs(doc, &bodies, gravity.as_ref(), origin)?,
        false => Vec::new(),
    };
    let mut events = Vec::new();
    for (i, ev) in doc.events.iter().enumerate() {
        let ev = ev.get_ref();
        let what = format!("events[{i}] {}", quote(ev.name.get_ref()));
        let src = l.src;
        events.push(l.event(&src, &ev.expression, &what)?);
    }
    for (src, e, what) in extra_events {
        events.push(l.event(src, e, what)?);
    }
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
