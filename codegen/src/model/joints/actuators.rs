//! SymPy's actuators (`sympy/physics/mechanics/{actuator.py, pathway.py}`) as the loads of
//! their `to_loads()`. Along a pathway through points `P₀ … P_k` with segments
//! `rᵢ = pos(Pᵢ₊₁, Pᵢ)`, length `L = Σ |rᵢ|` and extension velocity `L̇ = Σ rᵢ·(vᵢ₊₁ − vᵢ)/|rᵢ|`
//! (two points: `LinearPathway`; more: `ObstacleSetPathway`), a force actuator of tension
//! `F` pulls each segment's ends together: `−F rᵢ/|rᵢ|` at `Pᵢ`, `+F rᵢ/|rᵢ|` at `Pᵢ₊₁`.
//! * `LinearSpring`: `F = −k (L − L₀)` (`equilibrium_length` L₀, default 0);
//! * `LinearDamper`: `F = −c L̇`;
//! * `ForceActuator`: `F` as given.
//!
//! `TorqueActuator`: `T a` on the target frame and `−T a` on the reaction frame, if any
//! (`pin_joint = "J"`: SymPy's `at_pin_joint`, the joint's axis, child and parent
//! interframes).

use super::ActuatorDecl;
use crate::model::error::{ModelError, ModelErrorKind, quote};
use crate::model::schema::{Expr, LoadDecl};
use crate::model::source::Src;
use std::collections::HashMap;
use std::ops::Range;
use toml::Spanned;

/// A `PinJoint` as `at_pin_joint` sees it: `(axis, child interframe, parent interframe)`.
pub(crate) type PinInfo = (String, String, String);

fn sp(span: &Range<usize>, t: impl Into<String>) -> Spanned<String> {
    Spanned::new(span.clone(), t.into())
}

fn force_at(span: &Range<usize>, point: &str, force: String) -> Spanned<LoadDecl> {
    Spanned::new(
        span.clone(),
        LoadDecl {
            point: Some(sp(span, point)),
            force: Some(sp(span, force)),
            frame: None,
            torque: None,
        },
    )
}

fn torque_on(span: &Range<usize>, frame: &str, torque: String) -> Spanned<LoadDecl> {
    Spanned::new(
        span.clone(),
        LoadDecl {
            point: None,
            force: None,
            frame: Some(sp(span, frame)),
            torque: Some(sp(span, torque)),
        },
    )
}

/// The checks of one actuator entry, for located messages.
struct Checks<'a> {
    src: &'a Src<'a>,
    span: Range<usize>,
    what: &'a str,
    kind: &'a str,
}

impl Checks<'_> {
    /// The expression at `key`, parenthesized, which this kind needs.
    fn need(&self, e: &Option<Expr>, key: &str) -> Result<String, ModelError> {
        e.as_ref()
            .map(|e| format!("({})", e.get_ref()))
            .ok_or_else(|| {
                self.src.at(
                    &self.span,
                    ModelErrorKind::Schema,
                    format!("{}: a {} needs {key}", self.what, self.kind),
                )
            })
    }

    /// An error for the first key that is present but that this kind has not.
    fn refuse(&self, present: &[(&str, bool)]) -> Result<(), ModelError> {
        match present.iter().find(|(_, p)| *p) {
            Some((key, _)) => Err(self.src.at(
                &self.span,
                ModelErrorKind::Schema,
                format!("{}: a {} has no {key}", self.what, self.kind),
            )),
            None => Ok(()),
        }
    }
}

/// The loads of a force actuator along its pathway: each segment's ends pulled together by
/// the tension `F` of its kind (see the module docs).
fn pathway_loads(c: &Checks<'_>, d: &ActuatorDecl) -> Result<Vec<Spanned<LoadDecl>>, ModelError> {
    let (src, span, what, kind) = (c.src, &c.span, c.what, c.kind);
    let Some(path) = &d.pathway else {
        return Err(src.at(
            span,
            ModelErrorKind::Schema,
            format!("{what}: a {kind} needs pathway = [\"P\", \"Q\"]"),
        ));
    };
    let pts: Vec<&str> = path
        .get_ref()
        .iter()
        .map(|p| p.get_ref().as_str())
        .collect();
    if pts.len() < 2 {
        return Err(src.at(
            &path.span(),
            ModelErrorKind::Shape,
            format!(
                "{what}: a pathway needs at least two points, not {}",
                pts.len()
            ),
        ));
    }
    let segs: Vec<(&str, &str)> = pts.windows(2).map(|w| (w[0], w[1])).collect();
    let r = |p: &str, q: &str| format!("pos({q}, {p})");
    let len = |p: &str, q: &str| format!("magnitude({})", r(p, q));
    let length: Vec<String> = segs.iter().map(|(p, q)| len(p, q)).collect();
    let length = length.join(" + ");
    let rate: Vec<String> = segs
        .iter()
        .map(|(p, q)| format!("dot(vel({q}) - vel({p}), {})/{}", r(p, q), len(p, q)))
        .collect();
    let rate = rate.join(" + ");
    let (f, extra) = match kind {
        "LinearSpring" => {
            let l0 = d
                .equilibrium_length
                .as_ref()
                .map_or("0".to_string(), |e| format!("({})", e.get_ref()));
            (
                format!("-{}*({length} - {l0})", c.need(&d.stiffness, "stiffness")?),
                [
                    ("damping", d.damping.is_some()),
                    ("force", d.force.is_some()),
                ],
            )
        }
        "LinearDamper" => (
            format!("-{}*({rate})", c.need(&d.damping, "damping")?),
            [
                ("stiffness", d.stiffness.is_some()),
                ("force", d.force.is_some()),
            ],
        ),
        "ForceActuator" => (
            c.need(&d.force, "force")?,
            [
                ("stiffness", d.stiffness.is_some()),
                ("damping", d.damping.is_some()),
            ],
        ),
        other => {
            return Err(src.at(
                &d.kind.span(),
                ModelErrorKind::Value,
                format!(
                    "{what}: unknown type {}; SymPy's actuators: LinearSpring, LinearDamper, \
                     ForceActuator, TorqueActuator",
                    quote(other)
                ),
            ));
        }
    };
    c.refuse(&extra)?;
    if kind != "LinearSpring" && d.equilibrium_length.is_some() {
        c.refuse(&[("equilibrium_length", true)])?;
    }
    let mut out = Vec::new();
    for (p, q) in segs {
        out.push(force_at(span, p, format!("-{f}*{}/{}", r(p, q), len(p, q))));
        out.push(force_at(span, q, format!("{f}*{}/{}", r(p, q), len(p, q))));
    }
    Ok(out)
}

/// The loads of one actuator. `frames` maps rigid-body names to their frames; `pins` the
/// `PinJoint`s by name.
pub(crate) fn loads(
    src: &Src<'_>,
    a: &Spanned<ActuatorDecl>,
    frames: &HashMap<String, String>,
    pins: &HashMap<String, PinInfo>,
) -> Result<Vec<Spanned<LoadDecl>>, ModelError> {
    let d = a.get_ref();
    let span = a.span();
    let kind = d.kind.get_ref().as_str();
    let what = match &d.name {
        Some(n) => format!("actuator {}", quote(n.get_ref())),
        None => format!("actuator {}", quote(kind)),
    };
    let c = Checks {
        src,
        span: span.clone(),
        what: &what,
        kind,
    };
    const KINDS: [&str; 4] = [
        "LinearSpring",
        "LinearDamper",
        "ForceActuator",
        "TorqueActuator",
    ];
    if !KINDS.contains(&kind) {
        return Err(src.at(
            &d.kind.span(),
            ModelErrorKind::Value,
            format!(
                "{what}: unknown type {}; SymPy's actuators: {}",
                quote(kind),
                KINDS.join(", ")
            ),
        ));
    }
    if kind == "TorqueActuator" {
        c.refuse(&[
            ("pathway", d.pathway.is_some()),
            ("stiffness", d.stiffness.is_some()),
            ("equilibrium_length", d.equilibrium_length.is_some()),
            ("damping", d.damping.is_some()),
            ("force", d.force.is_some()),
        ])?;
        return torque(
            src,
            d,
            &span,
            &what,
            frames,
            pins,
            c.need(&d.torque, "torque")?,
        );
    }
    c.refuse(&[
        ("torque", d.torque.is_some()),
        ("axis", d.axis.is_some()),
        ("target_frame", d.target_frame.is_some()),
        ("reaction_frame", d.reaction_frame.is_some()),
        ("pin_joint", d.pin_joint.is_some()),
    ])?;
    pathway_loads(&c, d)
}

fn torque(
    src: &Src<'_>,
    d: &ActuatorDecl,
    span: &Range<usize>,
    what: &str,
    frames: &HashMap<String, String>,
    pins: &HashMap<String, PinInfo>,
    t: String,
) -> Result<Vec<Spanned<LoadDecl>>, ModelError> {
    let frame_of = |n: &Spanned<String>| {
        frames
            .get(n.get_ref())
            .cloned()
            .unwrap_or_else(|| n.get_ref().clone())
    };
    let (axis, target, reaction) = match &d.pin_joint {
        Some(j) => {
            if d.axis.is_some() || d.target_frame.is_some() || d.reaction_frame.is_some() {
                return Err(src.at(
                    &j.span(),
                    ModelErrorKind::Schema,
                    format!("{what}: pin_joint gives the axis and both frames; leave out axis, target_frame and reaction_frame"),
                ));
            }
            let Some((axis, child, parent)) = pins.get(j.get_ref()) else {
                return Err(src.at(
                    &j.span(),
                    ModelErrorKind::Name,
                    format!("{what}: {} is not a PinJoint", quote(j.get_ref())),
                ));
            };
            (format!("({axis})"), child.clone(), Some(parent.clone()))
        }
        None => {
            let axis = d.axis.as_ref().map(|e| format!("({})", e.get_ref()));
            let Some(axis) = axis else {
                return Err(src.at(
                    span,
                    ModelErrorKind::Schema,
                    format!("{what}: a TorqueActuator needs axis (or pin_joint)"),
                ));
            };
            let Some(target) = &d.target_frame else {
                return Err(src.at(
                    span,
                    ModelErrorKind::Schema,
                    format!("{what}: a TorqueActuator needs target_frame"),
                ));
            };
            (
                axis,
                frame_of(target),
                d.reaction_frame.as_ref().map(frame_of),
            )
        }
    };
    let mut out = vec![torque_on(span, &target, format!("{t}*{axis}"))];
    if let Some(r) = reaction {
        out.push(torque_on(span, &r, format!("-{t}*{axis}")));
    }
    Ok(out)
}
