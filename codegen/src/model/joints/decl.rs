//! `[[joints]]` and `[[actuators]]` as written: serde structs with spans (the keys are
//! SymPy's argument names).

use crate::model::schema::Expr;
use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::{Deserialize, Serialize};
use std::fmt;
use toml::Spanned;

/// One name or a list of names (`coordinates = "q1"` or `coordinates = ["q1", "q2"]`).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(transparent)]
pub(crate) struct Names(pub Vec<Spanned<String>>);

impl<'de> Deserialize<'de> for Names {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Names;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a name or a list of names")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Names, E> {
                // The span of a single string is the key's value span, set by the caller.
                Ok(Names(vec![Spanned::new(0..0, v.to_string())]))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Names, A::Error> {
                let mut out = Vec::new();
                while let Some(x) = seq.next_element()? {
                    out.push(x);
                }
                Ok(Names(out))
            }
        }
        d.deserialize_any(V)
    }
}

/// A rotation order: `"123"`, `"XYZ"`, `"xyz"` or the integer `123` (SymPy's `rot_order`).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(transparent)]
pub(crate) struct Order(pub String);

impl<'de> Deserialize<'de> for Order {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = Order;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a rotation order such as \"123\", \"XYZ\" or 123")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Order, E> {
                Ok(Order(v.to_string()))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Order, E> {
                Ok(Order(v.to_string()))
            }
        }
        d.deserialize_any(V)
    }
}

/// One `[[joints]]` entry (SymPy's `PinJoint(name, parent, child, …)` and its kin).
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub(crate) struct JointDecl {
    /// `PinJoint`, `PrismaticJoint`, `CylindricalJoint`, `PlanarJoint`, `SphericalJoint`,
    /// `WeldJoint`.
    #[serde(rename = "type")]
    pub kind: Spanned<String>,
    pub name: Spanned<String>,
    pub parent: Spanned<String>,
    pub child: Spanned<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coordinates: Option<Spanned<Names>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speeds: Option<Spanned<Names>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joint_axis: Option<Expr>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parent_point: Option<Expr>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub child_point: Option<Expr>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parent_interframe: Option<Expr>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub child_interframe: Option<Expr>,
    /// `SphericalJoint`: `"BODY"` (default) or `"SPACE"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rot_type: Option<Spanned<String>>,
    /// `SphericalJoint`: default `123`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rot_order: Option<Spanned<Order>>,
    /// `SphericalJoint`: the three rotation angles (default: the coordinates).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amounts: Option<Spanned<Vec<Expr>>>,
}

/// One `[[actuators]]` entry (SymPy's `LinearSpring(stiffness, pathway, …)` and its kin).
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub(crate) struct ActuatorDecl {
    /// `LinearSpring`, `LinearDamper`, `ForceActuator`, `TorqueActuator`.
    #[serde(rename = "type")]
    pub kind: Spanned<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<Spanned<String>>,
    /// The attachment points of the `LinearPathway` (two or more).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pathway: Option<Spanned<Vec<Spanned<String>>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<Expr>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub equilibrium_length: Option<Expr>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<Expr>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force: Option<Expr>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque: Option<Expr>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axis: Option<Expr>,
    /// A frame, or a rigid body (its frame).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target_frame: Option<Spanned<String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reaction_frame: Option<Spanned<String>>,
    /// `TorqueActuator.at_pin_joint`: axis, target and reaction from this `PinJoint`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pin_joint: Option<Spanned<String>>,
}
