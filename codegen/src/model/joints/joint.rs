//! One joint's frames, points, coordinates, speeds and kinematic equations (what each
//! type stands for is in [`super::kinds`]).

use super::kinds::{Kind, Parts};
use super::{BodyInfo, BodyKind, Gen, JointDecl, decl, frame_decl, point_decl, sp, text};
use crate::model::error::{ModelError, ModelErrorKind, quote};
use crate::model::schema::{Expr, FrameDecl};
use crate::model::source::Src;
use std::collections::HashMap;
use toml::Spanned;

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
                .map(|s| {
                    if s.span() == (0..0) {
                        sp(&g.span(), s.get_ref())
                    } else {
                        s.clone()
                    }
                })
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
fn aligned(
    src: &Src<'_>,
    e: &Expr,
    frame: &str,
    what: &str,
) -> Result<Option<(String, String)>, ModelError> {
    let v = text::const_vector(e.get_ref(), frame).map_err(|m| {
        src.at(
            &e.span(),
            ModelErrorKind::Value,
            format!("{what}: {} {m}", quote(e.get_ref())),
        )
    })?;
    if v == [0.0; 3] {
        return Err(src.at(
            &e.span(),
            ModelErrorKind::Value,
            format!("{what}: {} is the zero vector", quote(e.get_ref())),
        ));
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
pub(super) fn joint(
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
            format!(
                "{what}: unknown type {}; SymPy's joints: {}",
                quote(d.kind.get_ref()),
                all.join(", ")
            ),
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
        for (k, v) in [
            ("rot_type", d.rot_type.is_some()),
            ("rot_order", d.rot_order.is_some()),
            ("amounts", d.amounts.is_some()),
        ] {
            if v {
                return Err(src.at(
                    &span,
                    ModelErrorKind::Schema,
                    format!("{what}: a {} has no {k}", kind.name()),
                ));
            }
        }
    }
    let q = joint_names(src, d, &d.coordinates, "q", kind, "coordinates")?;
    let u = joint_names(src, d, &d.speeds, "u", kind, "speeds")?;
    let parent = &bodies[d.parent.get_ref()];
    let child = &bodies[d.child.get_ref()];
    let (pi, ci, cf_decl) = interframes(src, bodies, d, &what, g)?;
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
    let parts = Parts {
        kind,
        pi: &pi,
        ci: &ci,
        axis,
        q: &qn,
        u: &un,
        spherical,
        span: span.clone(),
    };
    g.frames
        .push(Spanned::new(span.clone(), parts.child_frame()));
    g.frames.extend(cf_decl);
    joint_points(src, d, parent, child, parts.translation(), &what, g)?;
    if kind == Kind::Pin {
        g.pins
            .insert(jn.clone(), (parts.axis.clone(), ci.clone(), pi.clone()));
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
                    format!(
                        "{what}: rot_type {} must be \"BODY\" or \"SPACE\"",
                        quote(t.get_ref())
                    ),
                ));
            }
        },
    };
    let order = d
        .rot_order
        .as_ref()
        .map_or("123".to_string(), |o| o.get_ref().0.to_ascii_uppercase());
    let amounts = match &d.amounts {
        None => q.to_vec(),
        Some(a) => {
            if a.get_ref().len() != 3 {
                return Err(src.at(
                    &a.span(),
                    ModelErrorKind::Shape,
                    format!(
                        "{what}: amounts has {} angles, a SphericalJoint needs 3",
                        a.get_ref().len()
                    ),
                ));
            }
            a.get_ref().clone()
        }
    };
    Ok((body, order, amounts))
}

/// The joint's parent and child interframes (`P`, `C`), and the declaration of the
/// child's frame from an aligned child interframe, if any.
fn interframes(
    src: &Src<'_>,
    bodies: &HashMap<String, BodyInfo>,
    d: &JointDecl,
    what: &str,
    g: &mut Gen,
) -> Result<(String, String, Option<Spanned<FrameDecl>>), ModelError> {
    let jn = d.name.get_ref();
    let parent = &bodies[d.parent.get_ref()];
    let child = &bodies[d.child.get_ref()];
    let (pname, cname) = (d.parent.get_ref(), d.child.get_ref());
    // The parent's frame and interframe. SymPy fixes a body's mass centre in its named
    // interframe (`Joint._locate_joint_frame` sets its velocity there to 0): the inertial
    // frame would stop a moving body, so it is refused.
    let named_pi = d
        .parent_interframe
        .as_ref()
        .and_then(|e| text::bare_name(e.get_ref()));
    let named_ci = d
        .child_interframe
        .as_ref()
        .and_then(|e| text::bare_name(e.get_ref()));
    let inertial = bodies
        .values()
        .find(|b| b.kind == BodyKind::Ground)
        .and_then(|b| b.frame.clone());
    for (named, e, moving) in [
        (
            &named_pi,
            &d.parent_interframe,
            parent.kind != BodyKind::Ground,
        ),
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
    Ok((pi, ci, cf_decl))
}

/// The joint's points: the parent's joint point (a named point, or one at a vector from
/// the parent's mass centre), the child's (`translation` from it) and the child's mass
/// centre (at minus `child_point` from the child's joint point).
fn joint_points(
    src: &Src<'_>,
    d: &JointDecl,
    parent: &BodyInfo,
    child: &BodyInfo,
    translation: String,
    what: &str,
    g: &mut Gen,
) -> Result<(), ModelError> {
    let jn = d.name.get_ref();
    let (pname, cname) = (d.parent.get_ref(), d.child.get_ref());
    let span = d.name.span();
    // Points: the parent's joint point, the child's, the child's mass centre.
    let pp = match &d.parent_point {
        None => parent.masscenter.clone(),
        Some(e) => match text::bare_name(e.get_ref()) {
            Some(n) => n,
            None => {
                let n = format!("{jn}_{pname}_joint");
                g.points.push(point_decl(
                    &e.span(),
                    &n,
                    &parent.masscenter,
                    e.get_ref().clone(),
                ));
                n
            }
        },
    };
    match &d.child_point {
        None => g
            .points
            .push(point_decl(&span, &child.masscenter, &pp, translation)),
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
            g.points.push(point_decl(
                &e.span(),
                &child.masscenter,
                &n,
                format!("-({})", e.get_ref()),
            ));
        }
    }
    Ok(())
}
