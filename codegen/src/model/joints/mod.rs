//! Joints, actuators and bodies that bring their own frame (SymPy 1.13+'s vocabulary:
//! `RigidBody(name)`, `PinJoint`, …, `LinearSpring`, `TorqueActuator`, `System`), expanded
//! into the second-version document they stand for. The expansion is the meaning the rest
//! of the pipeline sees (`pydy-gen expand` prints it); every generated declaration carries
//! the span of the joint, actuator or body that made it, so an error found later is
//! located there.
//!
//! * A rigid body without `frame` / `masscenter` gets `<name>_frame` and
//!   `<name>_masscenter`, a particle without `point` gets `<name>_masscenter` (SymPy's
//!   names). The ground is the inertial frame with its origin: `parent = "N"`.
//! * Each joint orients its child's frame and places its mass centre ([`kinds`]); its
//!   coordinates and speeds follow the declared ones (`System.add_joints` after
//!   `add_coordinates`), its kinematic equations `u − q̇` the declared ones.
//! * Each actuator becomes the loads of its `to_loads()` ([`actuators`]).
//! * With joints, frames and points may be written in any order: they are sorted so that
//!   each follows what it uses ([`order`]).

mod actuators;
mod decl;
mod kinds;
mod order;
mod text;

pub(crate) use decl::{ActuatorDecl, JointDecl};

use super::error::{ModelError, ModelErrorKind, quote};
use super::lower::frame_and_origin;
use super::schema::{Doc, Expr, FrameDecl, Kinematics, NameLists, PointDecl};
use super::source::Src;
use kinds::{Kind, Parts};
use std::collections::HashMap;
use std::ops::Range;
use toml::Spanned;

/// What a joint may join.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum BodyKind {
    Ground,
    Rigid,
    Particle,
}

/// A body's frame (none for a particle) and mass centre, and which joint placed it.
#[derive(Clone, Debug)]
struct BodyInfo {
    kind: BodyKind,
    frame: Option<String>,
    masscenter: String,
    /// Whether the file gave the frame / mass centre (then no joint may place it).
    declared: bool,
    span: Range<usize>,
    parent_joint: Option<usize>,
}

/// The generated declarations.
#[derive(Default)]
struct Gen {
    frames: Vec<Spanned<FrameDecl>>,
    points: Vec<Spanned<PointDecl>>,
    q: Vec<Spanned<String>>,
    u: Vec<Spanned<String>>,
    kdes: Vec<Expr>,
    /// The `PinJoint`s as `TorqueActuator.at_pin_joint` reads them.
    pins: HashMap<String, actuators::PinInfo>,
}

fn sp(span: &Range<usize>, text: impl Into<String>) -> Spanned<String> {
    Spanned::new(span.clone(), text.into())
}

fn frame_decl(span: &Range<usize>, name: &str, parent: &str, axis: String, angle: String) -> Spanned<FrameDecl> {
    Spanned::new(
        span.clone(),
        FrameDecl {
            name: sp(span, name),
            parent: Some(sp(span, parent)),
            axis: Some(sp(span, axis)),
            angle: Some(sp(span, angle)),
            body: None,
            space: None,
            angles: None,
            ang_vel: None,
            ang_vel_in: None,
        },
    )
}

fn point_decl(span: &Range<usize>, name: &str, origin: &str, pos: String) -> Spanned<PointDecl> {
    Spanned::new(
        span.clone(),
        PointDecl {
            name: sp(span, name),
            origin: Some(sp(span, origin)),
            pos: Some(sp(span, pos)),
            vel: None,
            v2pt: None,
        },
    )
}

/// Expand `doc`'s joints, actuators and self-framed bodies (a document without them is
/// returned as it is).
pub(crate) fn expand(src: &Src<'_>, mut doc: Doc) -> Result<Doc, ModelError> {
    let self_framed = doc.bodies.iter().any(|b| b.get_ref().frame.is_none() || b.get_ref().masscenter.is_none())
        || doc.particles.iter().any(|p| p.get_ref().point.is_none());
    let any = !doc.joints.is_empty() || !doc.actuators.is_empty() || self_framed;
    if doc.joints.is_empty() {
        for (key, missing) in [
            ("coordinates", doc.coordinates.span() == (0..0)),
            ("speeds", doc.speeds.span() == (0..0)),
            ("kinematics", doc.kinematics.span() == (0..0)),
        ] {
            if missing {
                return Err(src.at(&(0..0), ModelErrorKind::Schema, format!("missing field `{key}`")));
            }
        }
    }
    if !any {
        return Ok(doc);
    }
    let mut bodies = body_table(&doc);
    let mut g = Gen::default();
    let joints = std::mem::take(&mut doc.joints);
    check_tree(src, &joints, &mut bodies)?;
    for j in &joints {
        joint(src, &bodies, j, &mut g)?;
    }
    for (name, b) in &bodies {
        if b.parent_joint.is_none() && !b.declared && b.kind != BodyKind::Ground {
            return Err(src.at(
                &b.span,
                ModelErrorKind::Schema,
                format!(
                    "{} has no frame and mass centre of its own: give frame and masscenter \
                     (point for a particle), or make it the child of a [[joints]] entry",
                    quote(name)
                ),
            ));
        }
    }
    fill_bodies(&mut doc, &bodies);
    let acts = std::mem::take(&mut doc.actuators);
    let frames: HashMap<String, String> = bodies
        .iter()
        .filter(|(_, b)| b.kind == BodyKind::Rigid)
        .filter_map(|(n, b)| Some((n.clone(), b.frame.clone()?)))
        .collect();
    for a in &acts {
        let loads = actuators::loads(src, a, &frames, &g.pins)?;
        doc.loads.extend(loads);
    }
    let mut frames = std::mem::take(&mut doc.frames);
    frames.append(&mut g.frames);
    doc.frames = order::frames(frames);
    let mut points = std::mem::take(&mut doc.points);
    points.append(&mut g.points);
    doc.points = order::points(points);
    merge_coordinates(&mut doc, g, joints.first().map(|j| j.span()));
    Ok(doc)
}

/// Every body by name: the ground (the inertial frame), rigid bodies, particles.
fn body_table(doc: &Doc) -> HashMap<String, BodyInfo> {
    let (frame, origin) = frame_and_origin(doc);
    let mut t = HashMap::new();
    t.insert(
        frame.get_ref().clone(),
        BodyInfo {
            kind: BodyKind::Ground,
            frame: Some(frame.get_ref().clone()),
            masscenter: origin.get_ref().clone(),
            declared: true,
            span: frame.span(),
            parent_joint: None,
        },
    );
    for b in &doc.bodies {
        let d = b.get_ref();
        let n = d.name.get_ref();
        t.insert(
            n.clone(),
            BodyInfo {
                kind: BodyKind::Rigid,
                frame: Some(d.frame.as_ref().map_or(format!("{n}_frame"), |f| f.get_ref().clone())),
                masscenter: d.masscenter.as_ref().map_or(format!("{n}_masscenter"), |f| f.get_ref().clone()),
                declared: d.frame.is_some() || d.masscenter.is_some(),
                span: b.span(),
                parent_joint: None,
            },
        );
    }
    for p in &doc.particles {
        let d = p.get_ref();
        let n = d.name.get_ref();
        t.insert(
            n.clone(),
            BodyInfo {
                kind: BodyKind::Particle,
                frame: None,
                masscenter: d.point.as_ref().map_or(format!("{n}_masscenter"), |f| f.get_ref().clone()),
                declared: d.point.is_some(),
                span: p.span(),
                parent_joint: None,
            },
        );
    }
    t
}

/// The joints' graph: known bodies, one parent per child, no cycle, children that the
/// joint may place.
fn check_tree(
    src: &Src<'_>,
    joints: &[Spanned<JointDecl>],
    bodies: &mut HashMap<String, BodyInfo>,
) -> Result<(), ModelError> {
    let known = |n: &Spanned<String>, bodies: &HashMap<String, BodyInfo>, what: &str| {
        if bodies.contains_key(n.get_ref()) {
            return Ok(());
        }
        let mut names: Vec<&String> = bodies.keys().collect();
        names.sort();
        let list: Vec<String> = names.iter().map(|s| quote(s)).collect();
        Err(src.at(
            &n.span(),
            ModelErrorKind::Name,
            format!("{what} {} is not a body (bodies: {})", quote(n.get_ref()), list.join(", ")),
        ))
    };
    for (i, j) in joints.iter().enumerate() {
        let d = j.get_ref();
        let jn = d.name.get_ref();
        known(&d.parent, bodies, &format!("joint {}: parent", quote(jn)))?;
        known(&d.child, bodies, &format!("joint {}: child", quote(jn)))?;
        let child = bodies.get(d.child.get_ref()).cloned();
        let Some(child) = child else { continue };
        if child.kind == BodyKind::Ground {
            return Err(src.at(
                &d.child.span(),
                ModelErrorKind::Value,
                format!("joint {}: the ground {} cannot be a child", quote(jn), quote(d.child.get_ref())),
            ));
        }
        if let Some(k) = child.parent_joint {
            let other = joints[k].get_ref().name.get_ref();
            return Err(src.at(
                &d.child.span(),
                ModelErrorKind::Value,
                format!(
                    "joint {}: child {} already has a parent (joint {}); close a loop with a \
                     configuration constraint instead",
                    quote(jn),
                    quote(d.child.get_ref()),
                    quote(other)
                ),
            ));
        }
        if child.declared {
            return Err(src.at(
                &d.child.span(),
                ModelErrorKind::Value,
                format!(
                    "joint {}: child {} declares its frame or mass centre, but the joint places \
                     it: declare the body without frame, masscenter or point",
                    quote(jn),
                    quote(d.child.get_ref())
                ),
            ));
        }
        if let Some(b) = bodies.get_mut(d.child.get_ref()) {
            b.parent_joint = Some(i);
        }
        // A cycle: walking up from the parent reaches the child again.
        let mut at = d.parent.get_ref().clone();
        let mut path = vec![d.child.get_ref().clone(), at.clone()];
        while let Some(k) = bodies.get(&at).and_then(|b| b.parent_joint) {
            at = joints[k].get_ref().parent.get_ref().clone();
            path.push(at.clone());
            if at == *d.child.get_ref() || path.len() > joints.len() + 2 {
                path.reverse();
                return Err(src.at(
                    &d.parent.span(),
                    ModelErrorKind::Value,
                    format!(
                        "joint {}: the joints form a cycle ({}) that no body connects to the \
                         ground; close a loop with a configuration constraint instead",
                        quote(jn),
                        path.join(" -> ")
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Give every self-framed body its frame and mass centre.
fn fill_bodies(doc: &mut Doc, bodies: &HashMap<String, BodyInfo>) {
    for b in &mut doc.bodies {
        let span = b.span();
        let d = b.get_mut();
        let info = &bodies[d.name.get_ref()];
        if d.frame.is_none() {
            d.frame = info.frame.as_ref().map(|f| sp(&span, f));
        }
        if d.masscenter.is_none() {
            d.masscenter = Some(sp(&span, &info.masscenter));
        }
    }
    for p in &mut doc.particles {
        let span = p.span();
        let d = p.get_mut();
        if d.point.is_none() {
            d.point = Some(sp(&span, &bodies[d.name.get_ref()].masscenter));
        }
    }
}

/// The joint's coordinates or speeds: as given (their count checked), else SymPy's names.
fn joint_names(
    src: &Src<'_>,
    d: &JointDecl,
    given: &Option<Spanned<decl::Names>>,
    label: &str,
    kind: Kind,
    key: &str,
) -> Result<Vec<Spanned<String>>, ModelError> {
    let n = kind.dof();
    match given {
        None => Ok(kind
            .default_names(label, d.name.get_ref())
            .into_iter()
            .map(|s| sp(&d.name.span(), s))
            .collect()),
        Some(g) => {
            let names: Vec<Spanned<String>> = g
                .get_ref()
                .0
                .iter()
                .map(|s| if s.span() == (0..0) { sp(&g.span(), s.get_ref()) } else { s.clone() })
                .collect();
            if names.len() != n && !(names.is_empty() && n == 0) {
                return Err(src.at(
                    &g.span(),
                    ModelErrorKind::Shape,
                    format!(
                        "joint {}: a {} has {n} {key}, not {}",
                        quote(d.name.get_ref()),
                        kind.name(),
                        names.len()
                    ),
                ));
            }
            Ok(names)
        }
    }
}

/// An interframe given as a vector: the frame whose x axis is aligned with it
/// (`Joint._create_aligned_interframe`): rotated from `frame` about `frame.x × v` by the
/// angle between them; `None` when `v` is along `+frame.x`; about `frame.z` by π when along
/// `−frame.x`. Returns `(axis, angle)` texts in `frame`'s unit vectors.
fn aligned(src: &Src<'_>, e: &Expr, frame: &str, what: &str) -> Result<Option<(String, String)>, ModelError> {
    let v = text::const_vector(e.get_ref(), frame)
        .map_err(|m| src.at(&e.span(), ModelErrorKind::Value, format!("{what}: {} {m}", quote(e.get_ref()))))?;
    if v == [0.0; 3] {
        return Err(src.at(&e.span(), ModelErrorKind::Value, format!("{what}: {} is the zero vector", quote(e.get_ref()))));
    }
    let t = e.get_ref();
    if v[1] == 0.0 && v[2] == 0.0 {
        return Ok((v[0] < 0.0).then(|| (format!("{frame}.z"), "pi".to_string())));
    }
    Ok(Some((
        format!("cross({frame}.x, {t})"),
        format!("acos(dot({frame}.x, {t})/magnitude({t}))"),
    )))
}

/// One joint's frames, points, coordinates, speeds and kinematic equations.
fn joint(
    src: &Src<'_>,
    bodies: &HashMap<String, BodyInfo>,
    j: &Spanned<JointDecl>,
    g: &mut Gen,
) -> Result<(), ModelError> {
    let d = j.get_ref();
    let span = j.span();
    let jn = d.name.get_ref();
    let what = format!("joint {}", quote(jn));
    let Some(kind) = Kind::parse(d.kind.get_ref()) else {
        let all: Vec<&str> = Kind::ALL.iter().map(|k| k.name()).collect();
        return Err(src.at(
            &d.kind.span(),
            ModelErrorKind::Value,
            format!("{what}: unknown type {}; SymPy's joints: {}", quote(d.kind.get_ref()), all.join(", ")),
        ));
    };
    let unsupported = |e: &Option<Expr>, key: &str| match e {
        Some(e) => Err(src.at(
            &e.span(),
            ModelErrorKind::Schema,
            format!("{what}: a {} has no {key}", kind.name()),
        )),
        None => Ok(()),
    };
    if !kind.has_axis() {
        unsupported(&d.joint_axis, "joint_axis")?;
    }
    if kind != Kind::Spherical {
        for (k, v) in [("rot_type", d.rot_type.is_some()), ("rot_order", d.rot_order.is_some()), ("amounts", d.amounts.is_some())] {
            if v {
                return Err(src.at(&span, ModelErrorKind::Schema, format!("{what}: a {} has no {k}", kind.name())));
            }
        }
    }
    let q = joint_names(src, d, &d.coordinates, "q", kind, "coordinates")?;
    let u = joint_names(src, d, &d.speeds, "u", kind, "speeds")?;
    let parent = &bodies[d.parent.get_ref()];
    let child = &bodies[d.child.get_ref()];
    let (pname, cname) = (d.parent.get_ref(), d.child.get_ref());
    // The parent's frame and interframe. SymPy fixes a body's mass centre in its named
    // interframe (`Joint._locate_joint_frame` sets its velocity there to 0): the inertial
    // frame would stop a moving body, so it is refused.
    let named_pi = d.parent_interframe.as_ref().and_then(|e| text::bare_name(e.get_ref()));
    let named_ci = d.child_interframe.as_ref().and_then(|e| text::bare_name(e.get_ref()));
    let inertial = bodies.values().find(|b| b.kind == BodyKind::Ground).and_then(|b| b.frame.clone());
    for (named, e, moving) in [
        (&named_pi, &d.parent_interframe, parent.kind != BodyKind::Ground),
        (&named_ci, &d.child_interframe, true),
    ] {
        if let (Some(n), Some(e)) = (named, e) {
            if moving && Some(n) == inertial.as_ref() {
                return Err(src.at(
                    &e.span(),
                    ModelErrorKind::Value,
                    format!(
                        "{what}: the interframe {} is the inertial frame: SymPy fixes the body's \
                         mass centre in its interframe (its velocity there is set to 0); use a \
                         frame of the body",
                        quote(n)
                    ),
                ));
            }
        }
    }
    let pf = match (&parent.frame, &named_pi) {
        (Some(f), _) => f.clone(),
        (None, Some(n)) => n.clone(),
        (None, None) => {
            return Err(src.at(
                &d.parent.span(),
                ModelErrorKind::Value,
                format!(
                    "{what}: parent {} is a particle, which has no frame: give parent_interframe \
                     = \"FRAME\" (a frame it moves with, e.g. the inertial frame)",
                    quote(pname)
                ),
            ));
        }
    };
    let pi = match (&d.parent_interframe, &named_pi) {
        (None, _) => pf.clone(),
        (Some(_), Some(n)) => n.clone(),
        (Some(e), None) => match aligned(src, e, &pf, &format!("{what} parent_interframe"))? {
            None => pf.clone(),
            Some((axis, angle)) => {
                let n = format!("{jn}_{pname}_int_frame");
                g.frames.push(frame_decl(&e.span(), &n, &pf, axis, angle));
                n
            }
        },
    };
    // The child's frame and interframe.
    let cf = match (child.kind, &named_ci) {
        (BodyKind::Particle, Some(n)) => n.clone(),
        (BodyKind::Particle, None) => format!("{jn}_{cname}_frame"),
        _ => {
            if let (Some(n), Some(e)) = (&named_ci, &d.child_interframe) {
                return Err(src.at(
                    &e.span(),
                    ModelErrorKind::Value,
                    format!(
                        "{what}: child_interframe {} names a frame, but the child's frames are \
                         placed by the joint: give a vector of {} (the interframe's x axis)",
                        quote(n),
                        child.frame.clone().unwrap_or_default()
                    ),
                ));
            }
            child.frame.clone().unwrap_or_default()
        }
    };
    let mut ci = cf.clone();
    let mut cf_decl = None;
    if let (Some(e), None) = (&d.child_interframe, &named_ci) {
        if let Some((axis, angle)) = aligned(src, e, &cf, &format!("{what} child_interframe"))? {
            ci = format!("{jn}_{cname}_int_frame");
            // The child's frame from the interframe: the inverse rotation, about the same axis
            // (whose components are the same in both frames).
            cf_decl = Some(frame_decl(
                &e.span(),
                &cf,
                &ci,
                text::rename_frame(&axis, &cf, &ci),
                format!("-({})", text::rename_frame(&angle, &cf, &ci)),
            ));
        }
    }
    let axis = match &d.joint_axis {
        Some(a) => a.get_ref().clone(),
        None => format!("{pi}.x"),
    };
    let spherical = if kind == Kind::Spherical {
        Some(spherical(src, d, &q, &what)?)
    } else {
        None
    };
    let qn: Vec<String> = q.iter().map(|s| s.get_ref().clone()).collect();
    let un: Vec<String> = u.iter().map(|s| s.get_ref().clone()).collect();
    let parts = Parts { kind, pi: &pi, ci: &ci, axis, q: &qn, u: &un, spherical, span: span.clone() };
    g.frames.push(Spanned::new(span.clone(), parts.child_frame()));
    g.frames.extend(cf_decl);
    // Points: the parent's joint point, the child's, the child's mass centre.
    let pp = match &d.parent_point {
        None => parent.masscenter.clone(),
        Some(e) => match text::bare_name(e.get_ref()) {
            Some(n) => n,
            None => {
                let n = format!("{jn}_{pname}_joint");
                g.points.push(point_decl(&e.span(), &n, &parent.masscenter, e.get_ref().clone()));
                n
            }
        },
    };
    let translation = parts.translation();
    match &d.child_point {
        None => g.points.push(point_decl(&span, &child.masscenter, &pp, translation)),
        Some(e) => {
            if let Some(n) = text::bare_name(e.get_ref()) {
                return Err(src.at(
                    &e.span(),
                    ModelErrorKind::Value,
                    format!(
                        "{what}: child_point {} names a point, but the child's points are placed \
                         by the joint: give the vector from the child's mass centre",
                        quote(&n)
                    ),
                ));
            }
            let n = format!("{jn}_{cname}_joint");
            g.points.push(point_decl(&e.span(), &n, &pp, translation));
            g.points.push(point_decl(&e.span(), &child.masscenter, &n, format!("-({})", e.get_ref())));
        }
    }
    if kind == Kind::Pin {
        g.pins.insert(jn.clone(), (parts.axis.clone(), ci.clone(), pi.clone()));
    }
    for (qi, ui) in q.iter().zip(&u) {
        let kde = format!("{} - {}'", ui.get_ref(), qi.get_ref());
        if !g.kdes.iter().any(|k| *k.get_ref() == kde) {
            g.kdes.push(sp(&qi.span(), kde));
        }
    }
    g.q.extend(q);
    g.u.extend(u);
    Ok(())
}

/// `SphericalJoint`'s `rot_type` (BODY or SPACE, any case), `rot_order` (default `123`)
/// and `amounts` (default the coordinates).
fn spherical(
    src: &Src<'_>,
    d: &JointDecl,
    q: &[Spanned<String>],
    what: &str,
) -> Result<(bool, String, Vec<Expr>), ModelError> {
    let body = match &d.rot_type {
        None => true,
        Some(t) => match t.get_ref().to_ascii_uppercase().as_str() {
            "BODY" => true,
            "SPACE" => false,
            _ => {
                return Err(src.at(
                    &t.span(),
                    ModelErrorKind::Value,
                    format!("{what}: rot_type {} must be \"BODY\" or \"SPACE\"", quote(t.get_ref())),
                ));
            }
        },
    };
    let order = d.rot_order.as_ref().map_or("123".to_string(), |o| o.get_ref().0.to_ascii_uppercase());
    let amounts = match &d.amounts {
        None => q.to_vec(),
        Some(a) => {
            if a.get_ref().len() != 3 {
                return Err(src.at(
                    &a.span(),
                    ModelErrorKind::Shape,
                    format!("{what}: amounts has {} angles, a SphericalJoint needs 3", a.get_ref().len()),
                ));
            }
            a.get_ref().clone()
        }
    };
    Ok((body, order, amounts))
}

/// Declared coordinates and speeds first, then the joints' (`System.add_joints` skips
/// those already there); declared kinematic equations first, then the joints'.
fn merge_coordinates(doc: &mut Doc, g: Gen, first: Option<Range<usize>>) {
    let at = first.unwrap_or(0..0);
    let fill = |lists: &mut Spanned<NameLists>, new: Vec<Spanned<String>>| {
        if lists.span() == (0..0) {
            *lists = Spanned::new(at.clone(), NameLists::default());
        }
        let l = lists.get_mut();
        for n in new {
            let known = l.independent.iter().chain(&l.dependent).any(|k| k.get_ref() == n.get_ref());
            if !known {
                l.independent.push(n);
            }
        }
    };
    fill(&mut doc.coordinates, g.q);
    fill(&mut doc.speeds, g.u);
    if doc.kinematics.span() == (0..0) {
        doc.kinematics = Spanned::new(at.clone(), Kinematics::default());
    }
    doc.kinematics.get_mut().equations.extend(g.kdes);
}
