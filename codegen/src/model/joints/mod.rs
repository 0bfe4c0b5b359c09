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
mod joint;
mod kinds;
mod order;
mod text;

pub(crate) use decl::{ActuatorDecl, JointDecl};

use super::error::{ModelError, ModelErrorKind, quote};
use super::lower::frame_and_origin;
use super::schema::{Doc, Expr, FrameDecl, Kinematics, NameLists, PointDecl};
use super::source::Src;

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

fn frame_decl(
    span: &Range<usize>,
    name: &str,
    parent: &str,
    axis: String,
    angle: String,
) -> Spanned<FrameDecl> {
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
    let self_framed = doc
        .bodies
        .iter()
        .any(|b| b.get_ref().frame.is_none() || b.get_ref().masscenter.is_none())
        || doc.particles.iter().any(|p| p.get_ref().point.is_none());
    let any = !doc.joints.is_empty() || !doc.actuators.is_empty() || self_framed;
    if doc.joints.is_empty() {
        for (key, missing) in [
            ("coordinates", doc.coordinates.span() == (0..0)),
            ("speeds", doc.speeds.span() == (0..0)),
            ("kinematics", doc.kinematics.span() == (0..0)),
        ] {
            if missing {
                return Err(src.at(
                    &(0..0),
                    ModelErrorKind::Schema,
                    format!("missing field `{key}`"),
                ));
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
        joint::joint(src, &bodies, j, &mut g)?;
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
                frame: Some(
                    d.frame
                        .as_ref()
                        .map_or(format!("{n}_frame"), |f| f.get_ref().clone()),
                ),
                masscenter: d
                    .masscenter
                    .as_ref()
                    .map_or(format!("{n}_masscenter"), |f| f.get_ref().clone()),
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
                masscenter: d
                    .point
                    .as_ref()
                    .map_or(format!("{n}_masscenter"), |f| f.get_ref().clone()),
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
            format!(
                "{what} {} is not a body (bodies: {})",
                quote(n.get_ref()),
                list.join(", ")
            ),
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
                format!(
                    "joint {}: the ground {} cannot be a child",
                    quote(jn),
                    quote(d.child.get_ref())
                ),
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
            let known = l
                .independent
                .iter()
                .chain(&l.dependent)
                .any(|k| k.get_ref() == n.get_ref());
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
