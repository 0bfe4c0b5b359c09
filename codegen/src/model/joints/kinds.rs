//! What each joint type of SymPy 1.14 (`sympy/physics/mechanics/joint.py`) stands for, as
//! frames and points of the second version. With `P` the parent interframe, `C` the child
//! interframe, `Pp` the parent point and `Cp` the child point (which coincide at zero
//! coordinates), `â` the normalized joint axis:
//!
//! | type | `C` relative to `P` | `Cp − Pp` | coordinates, speeds |
//! |---|---|---|---|
//! | `PinJoint` | rotation `q` about `a`, `ω = u â` | `0` | `q`, `u` |
//! | `PrismaticJoint` | none (`orient_axis(P, a, 0)`) | `q â` | `q`, `u` |
//! | `CylindricalJoint` | rotation `q0` about `a`, `ω = u0 â` | `q1 â` | `q0, q1`, `u0, u1` |
//! | `PlanarJoint` | rotation `q0` about `P.x`, `ω = u0 P.x` | `q1 P.y + q2 P.z` | 3, 3 |
//! | `SphericalJoint` | `orient(P, rot_type, amounts, rot_order)` | `0` | 3, 3 |
//! | `WeldJoint` | none | `0` | none |
//!
//! The default axis is `P.x`; the kinematic equations are `u − q̇ = 0`, one per
//! coordinate, as the joints write them. Every point velocity is the derivative of its
//! position (SymPy sets the same velocities relative to the parent's frame and derives
//! the inertial ones from positions).

use crate::model::schema::{Expr, FrameDecl};
use std::ops::Range;
use toml::Spanned;

/// The joint types, with SymPy's class names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    Pin,
    Prismatic,
    Cylindrical,
    Planar,
    Spherical,
    Weld,
}

impl Kind {
    /// Every type, in the order the documentation lists them.
    pub(crate) const ALL: [Kind; 6] = [
        Kind::Pin,
        Kind::Prismatic,
        Kind::Cylindrical,
        Kind::Planar,
        Kind::Spherical,
        Kind::Weld,
    ];

    /// SymPy's class name.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Kind::Pin => "PinJoint",
            Kind::Prismatic => "PrismaticJoint",
            Kind::Cylindrical => "CylindricalJoint",
            Kind::Planar => "PlanarJoint",
            Kind::Spherical => "SphericalJoint",
            Kind::Weld => "WeldJoint",
        }
    }

    pub(crate) fn parse(s: &str) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| k.name() == s)
    }

    /// Number of coordinates (and of speeds).
    pub(crate) fn dof(self) -> usize {
        match self {
            Kind::Pin | Kind::Prismatic => 1,
            Kind::Cylindrical => 2,
            Kind::Planar | Kind::Spherical => 3,
            Kind::Weld => 0,
        }
    }

    /// Whether the type has a `joint_axis` argument.
    pub(crate) fn has_axis(self) -> bool {
        matches!(self, Kind::Pin | Kind::Prismatic | Kind::Cylindrical)
    }

    /// SymPy's default names (`_fill_coordinate_list`): `q_J` for one coordinate, else
    /// `q0_J, q1_J, …`.
    pub(crate) fn default_names(self, label: &str, joint: &str) -> Vec<String> {
        match self.dof() {
            1 => vec![format!("{label}_{joint}")],
            n => (0..n).map(|i| format!("{label}{i}_{joint}")).collect(),
        }
    }
}

/// A joint's pieces, resolved to names and expression texts.
pub(crate) struct Parts<'a> {
    pub kind: Kind,
    /// Parent interframe `P`.
    pub pi: &'a str,
    /// Child interframe `C`, the frame the joint orients.
    pub ci: &'a str,
    /// The joint axis as written (default `P.x`).
    pub axis: String,
    pub q: &'a [String],
    pub u: &'a [String],
    /// `SphericalJoint`: `(BODY?, order, amounts)`.
    pub spherical: Option<(bool, String, Vec<Expr>)>,
    pub span: Range<usize>,
}

fn s(span: &Range<usize>, text: impl Into<String>) -> Spanned<String> {
    Spanned::new(span.clone(), text.into())
}

impl Parts<'_> {
    /// `C`'s frame declaration: its orientation relative to `P` and its angular velocity.
    pub(crate) fn child_frame(&self) -> FrameDecl {
        let sp = &self.span;
        let mut f = FrameDecl {
            name: s(sp, self.ci),
            parent: Some(s(sp, self.pi)),
            axis: None,
            angle: None,
            body: None,
            space: None,
            angles: None,
            ang_vel: None,
            ang_vel_in: None,
        };
        let (axis, angle, w) = match self.kind {
            Kind::Pin | Kind::Cylindrical => (
                self.axis.clone(),
                self.q[0].clone(),
                Some(format!("{}*normalize({})", self.u[0], self.axis)),
            ),
            Kind::Planar => (
                format!("{}.x", self.pi),
                self.q[0].clone(),
                Some(format!("{}*{}.x", self.u[0], self.pi)),
            ),
            Kind::Prismatic => (self.axis.clone(), "0".into(), None),
            Kind::Weld => (format!("{}.x", self.pi), "0".into(), None),
            Kind::Spherical => {
                let (body, order, amounts) = self.spherical.clone().unwrap_or_default();
                let seq = Some(s(sp, order));
                if body {
                    f.body = seq;
                } else {
                    f.space = seq;
                }
                f.angles = Some(Spanned::new(sp.clone(), amounts));
                return f;
            }
        };
        f.axis = Some(s(sp, axis));
        f.angle = Some(s(sp, angle));
        if let Some(w) = w {
            f.ang_vel = Some(s(sp, w));
            f.ang_vel_in = Some(s(sp, self.pi));
        }
        f
    }

    /// `Cp − Pp` as an expression text.
    pub(crate) fn translation(&self) -> String {
        match self.kind {
            Kind::Prismatic => format!("{}*normalize({})", self.q[0], self.axis),
            Kind::Cylindrical => format!("{}*normalize({})", self.q[1], self.axis),
            Kind::Planar => format!("{}*{p}.y + {}*{p}.z", self.q[1], self.q[2], p = self.pi),
            Kind::Pin | Kind::Spherical | Kind::Weld => "0".into(),
        }
    }
}
