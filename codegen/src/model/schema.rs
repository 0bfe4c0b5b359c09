//! The general model file as written (docs/model-format.md): serde structs with spans, before
//! validation. The same structs serialize back to TOML (`pydy-gen expand`).

pub(crate) use super::joints::{ActuatorDecl, JointDecl};
use super::raw::RawController;
use serde::de::{self, Deserializer, MapAccess, SeqAccess, Visitor};
use serde::ser::{SerializeMap, Serializer};
use serde::{Deserialize, Serialize};
use std::fmt;
use toml::Spanned;

/// A spanned expression string.
pub(crate) type Expr = Spanned<String>;

/// A table whose entries keep the file's order (`[parameters]`, `[inputs]`, …): TOML
/// tables are maps, so the order is recovered from the keys' positions.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct Ordered<V>(pub Vec<(Spanned<String>, Spanned<V>)>);

impl<'de, V: Deserialize<'de>> Deserialize<'de> for Ordered<V> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Vis<V>(std::marker::PhantomData<V>);
        impl<'de, V: Deserialize<'de>> Visitor<'de> for Vis<V> {
            type Value = Ordered<V>;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a table of name = value")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut m: A) -> Result<Ordered<V>, A::Error> {
                let mut out: Vec<(Spanned<String>, Spanned<V>)> = Vec::new();
                while let Some((k, v)) = m.next_entry()? {
                    out.push((k, v));
                }
                out.sort_by_key(|(k, _)| k.span().start);
                Ok(Ordered(out))
            }
        }
        d.deserialize_map(Vis(std::marker::PhantomData))
    }
}

impl<V: Serialize> Serialize for Ordered<V> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k.get_ref(), v.get_ref())?;
        }
        m.end()
    }
}

/// A number or an expression string (operating point and simulation entries).
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum NumOrExpr {
    Num(f64),
    Expr(String),
}

impl<'de> Deserialize<'de> for NumOrExpr {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = NumOrExpr;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a number or an expression string")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<NumOrExpr, E> {
                Ok(NumOrExpr::Num(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<NumOrExpr, E> {
                Ok(NumOrExpr::Num(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<NumOrExpr, E> {
                Ok(NumOrExpr::Num(v as f64))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<NumOrExpr, E> {
                Ok(NumOrExpr::Expr(v.to_string()))
            }
        }
        d.deserialize_any(V)
    }
}

impl Serialize for NumOrExpr {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            NumOrExpr::Num(x) => s.serialize_f64(*x),
            NumOrExpr::Expr(e) => s.serialize_str(e),
        }
    }
}

/// `q0 = [..]` (all entries in order) or `q0 = { name = value }`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum StateSpec {
    List(Vec<Spanned<NumOrExpr>>),
    Table(Ordered<NumOrExpr>),
}

impl<'de> Deserialize<'de> for StateSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = StateSpec;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a list of values or a table { name = value }")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<StateSpec, A::Error> {
                let mut out = Vec::new();
                while let Some(x) = seq.next_element()? {
                    out.push(x);
                }
                Ok(StateSpec::List(out))
            }
            fn visit_map<A: MapAccess<'de>>(self, m: A) -> Result<StateSpec, A::Error> {
                Ordered::deserialize(de::value::MapAccessDeserializer::new(m)).map(StateSpec::Table)
            }
        }
        d.deserialize_any(V)
    }
}

impl Serialize for StateSpec {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            StateSpec::List(v) => v.serialize(s),
            StateSpec::Table(t) => t.serialize(s),
        }
    }
}

/// A section left out (span `0..0`, which no table of a file can have: `name` comes first).
fn missing<T: Default>() -> Spanned<T> {
    Spanned::new(0..0, T::default())
}

fn is_empty<T>(v: &[T]) -> bool {
    v.is_empty()
}

/// The whole general model file.
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub(crate) struct Doc {
    pub name: Spanned<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<Spanned<String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertial_frame: Option<Spanned<String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub origin: Option<Spanned<String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gravity: Option<Expr>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parameters: Option<Spanned<Ordered<f64>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inputs: Option<Spanned<Ordered<f64>>>,
    /// `[expressions]`: `name = "scalar expression"`, in file order.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub expressions: Option<Spanned<Ordered<String>>>,
    /// Optional only in a document with joints (which declare their own coordinates);
    /// [`super::joints::expand`] refuses a document without it otherwise.
    #[serde(default = "missing")]
    pub coordinates: Spanned<NameLists>,
    #[serde(default = "missing")]
    pub speeds: Spanned<NameLists>,
    #[serde(default = "missing")]
    pub kinematics: Spanned<Kinematics>,
    #[serde(default, skip_serializing_if = "is_empty")]
    pub frames: Vec<Spanned<FrameDecl>>,
    #[serde(default, skip_serializing_if = "is_empty")]
    pub points: Vec<Spanned<PointDecl>>,
    #[serde(default, skip_serializing_if = "is_empty")]
    pub particles: Vec<Spanned<ParticleDecl>>,
    #[serde(default, skip_serializing_if = "is_empty")]
    pub bodies: Vec<Spanned<BodyDecl>>,
    #[serde(default, skip_serializing_if = "is_empty")]
    pub loads: Vec<Spanned<LoadDecl>>,
    /// `[[joints]]` (SymPy's joints): expanded into frames, points and kinematics before
    /// anything else reads the document ([`super::joints::expand`]).
    #[serde(default, skip_serializing_if = "is_empty")]
    pub joints: Vec<Spanned<JointDecl>>,
    /// `[[actuators]]` (SymPy's actuators): expanded into loads.
    #[serde(default, skip_serializing_if = "is_empty")]
    pub actuators: Vec<Spanned<ActuatorDecl>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub constraints: Option<Spanned<ConstraintsDecl>>,
    /// `[outputs]`: `name = "expression"` (scalar or vector), in file order.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outputs: Option<Spanned<Ordered<String>>>,
    /// `[constraint_forces]`: `name = { point, directions }`, in file order.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub constraint_forces: Option<Spanned<Ordered<ConstraintForceDecl>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub operating_point: Option<Spanned<OpPointDecl>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller: Option<Spanned<RawController>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub simulation: Option<Spanned<SimulationDecl>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub visual: Option<Spanned<VisualDecl>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub report: Option<Spanned<ReportDecl>>,
    #[serde(default, skip_serializing_if = "is_empty")]
    pub events: Vec<Spanned<super::events::EventDecl>>,
}

/// `[coordinates]` / `[speeds]`.
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct NameLists {
    pub independent: Vec<Spanned<String>>,
    #[serde(default, skip_serializing_if = "is_empty")]
    pub dependent: Vec<Spanned<String>>,
}

/// `[kinematics]`.
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct Kinematics {
    pub equations: Vec<Expr>,
}

/// One `[[frames]]` entry.
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub(crate) struct FrameDecl {
    pub name: Spanned<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parent: Option<Spanned<String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axis: Option<Expr>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle: Option<Expr>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub body: Option<Spanned<String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub space: Option<Spanned<String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angles: Option<Spanned<Vec<Expr>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ang_vel: Option<Expr>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ang_vel_in: Option<Spanned<String>>,
}

/// One `[[points]]` entry.
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub(crate) struct PointDecl {
    pub name: Spanned<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub origin: Option<Spanned<String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pos: Option<Expr>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vel: Option<Expr>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub v2pt: Option<Spanned<Vec<Spanned<String>>>>,
}

/// One `[[particles]]` entry.
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub(crate) struct ParticleDecl {
    pub name: Spanned<String>,
    /// Default (as SymPy's `Particle(name)`): a point `<name>_masscenter` of its own.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub point: Option<Spanned<String>>,
    pub mass: Expr,
}

/// `inertia = { frame, xx, yy, zz, xy, yz, zx }`; missing components are 0.
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub(crate) struct InertiaDecl {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frame: Option<Spanned<String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub xx: Option<Expr>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yy: Option<Expr>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub zz: Option<Expr>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub xy: Option<Expr>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yz: Option<Expr>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub zx: Option<Expr>,
}

/// One `[[bodies]]` entry.
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub(crate) struct BodyDecl {
    pub name: Spanned<String>,
    /// Default (as SymPy's `RigidBody(name)`): a point `<name>_masscenter` of its own.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub masscenter: Option<Spanned<String>>,
    /// Default: a frame `<name>_frame` of its own.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frame: Option<Spanned<String>>,
    pub mass: Expr,
    pub inertia: Spanned<InertiaDecl>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia_about: Option<Spanned<String>>,
}

/// One `[[loads]]` entry: `point` + `force`, or `frame` + `torque`.
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub(crate) struct LoadDecl {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub point: Option<Spanned<String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force: Option<Expr>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frame: Option<Spanned<String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque: Option<Expr>,
}

/// `[constraints]`.
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct ConstraintsDecl {
    #[serde(default, skip_serializing_if = "is_empty")]
    pub configuration: Vec<Expr>,
    #[serde(default, skip_serializing_if = "is_empty")]
    pub velocity: Vec<Expr>,
}

/// One `[constraint_forces]` entry: the force on the bodies whose velocities derive from
/// `point`'s, measured along each of `directions` (by auxiliary speeds).
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub(crate) struct ConstraintForceDecl {
    pub point: Spanned<String>,
    pub directions: Spanned<Vec<Expr>>,
}

/// `[operating_point]`.
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct OpPointDecl {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q: Option<Spanned<Ordered<NumOrExpr>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub u: Option<Spanned<Ordered<NumOrExpr>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub r: Option<Spanned<Ordered<NumOrExpr>>>,
}

/// `[simulation]`.
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct SimulationDecl {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub t_end: Option<Spanned<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub points: Option<Spanned<i64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q0: Option<Spanned<StateSpec>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub u0: Option<Spanned<StateSpec>>,
    /// `[simulation.inputs]`: inputs as expressions of `t`, `q`, `u` and parameters (PyDy's
    /// "specified" functions) for `simulate`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inputs: Option<Spanned<Ordered<NumOrExpr>>>,
    /// `[simulation.lqr]`: the start of the closed loop (`simulate --lqr`), if different.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lqr: Option<Spanned<StartDecl>>,
}

/// `[simulation.lqr]`: `q0`, `u0` (defaults: those of `[simulation]`).
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct StartDecl {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q0: Option<Spanned<StateSpec>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub u0: Option<Spanned<StateSpec>>,
}

/// `[visual]`.
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct VisualDecl {
    #[serde(default, skip_serializing_if = "is_empty")]
    pub chains: Vec<Spanned<Vec<Spanned<String>>>>,
    #[serde(default, skip_serializing_if = "is_empty")]
    pub boxes: Vec<Spanned<String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub view: Option<Spanned<String>>,
    #[serde(default, skip_serializing_if = "is_empty")]
    pub shapes: Vec<Spanned<ShapeDecl>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub camera: Option<Spanned<Vec<f64>>>,
}

/// One `[[visual.shapes]]` entry: a pydy.viz shape attached to a frame at a point.
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub(crate) struct ShapeDecl {
    pub shape: Spanned<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frame: Option<Spanned<String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub point: Option<Spanned<String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub color: Option<Spanned<String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<Spanned<NumOrExpr>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tube_radius: Option<Spanned<NumOrExpr>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length: Option<Spanned<NumOrExpr>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width: Option<Spanned<NumOrExpr>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height: Option<Spanned<NumOrExpr>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth: Option<Spanned<NumOrExpr>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub offset: Option<Spanned<Vec<Spanned<NumOrExpr>>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation: Option<Spanned<Vec<Spanned<NumOrExpr>>>>,
}

/// `[report]`.
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct ReportDecl {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<Spanned<String>>,
}
