//! The model file as written: serde structs with spans, before validation.

use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::ser::Serializer;
use serde::{Deserialize, Serialize};
use std::fmt;
use toml::Spanned;

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawModel {
    pub name: Spanned<String>,
    pub system: Spanned<RawSystem>,
    #[serde(default)]
    pub parameters: Option<Spanned<RawParameters>>,
    #[serde(default)]
    pub controller: Option<Spanned<RawController>>,
    #[serde(default)]
    pub simulation: Option<Spanned<RawSimulation>>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSystem {
    pub kind: Spanned<String>,
    pub links: Spanned<i64>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawParameters {
    #[serde(default)]
    pub g: Option<Spanned<f64>>,
    #[serde(default)]
    pub m: Option<Spanned<NumOrList>>,
    #[serde(default)]
    pub l: Option<Spanned<NumOrList>>,
}

#[derive(Deserialize, Serialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawController {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q: Option<Spanned<RawQ>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub r: Option<Spanned<RawR>>,
    /// The states the gain feeds back (names of independent coordinates and speeds).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub states: Option<Spanned<Vec<Spanned<String>>>>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSimulation {
    #[serde(default)]
    pub t_end: Option<Spanned<f64>>,
    #[serde(default)]
    pub points: Option<Spanned<i64>>,
    #[serde(default)]
    pub q0: Option<Spanned<Vec<Spanned<f64>>>>,
    #[serde(default)]
    pub u0: Option<Spanned<Vec<Spanned<f64>>>>,
}

pub(crate) type RawMatrix = Vec<Spanned<Vec<Spanned<f64>>>>;

/// A number, or a list of numbers.
#[derive(Debug)]
pub(crate) enum NumOrList {
    Num(f64),
    List(Vec<Spanned<f64>>),
}

/// `"ones"`, `"identity"` or a matrix.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum RawQ {
    Named(String),
    Matrix(RawMatrix),
}

/// A number or a matrix.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum RawR {
    Num(f64),
    Matrix(RawMatrix),
}

fn collect<'de, A: SeqAccess<'de>, T: Deserialize<'de>>(mut seq: A) -> Result<Vec<T>, A::Error> {
    let mut out = Vec::new();
    while let Some(x) = seq.next_element()? {
        out.push(x);
    }
    Ok(out)
}

impl<'de> Deserialize<'de> for NumOrList {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = NumOrList;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a number or a list of numbers")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<NumOrList, E> {
                Ok(NumOrList::Num(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<NumOrList, E> {
                Ok(NumOrList::Num(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<NumOrList, E> {
                Ok(NumOrList::Num(v as f64))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<NumOrList, A::Error> {
                Ok(NumOrList::List(collect(seq)?))
            }
        }
        d.deserialize_any(V)
    }
}

impl<'de> Deserialize<'de> for RawQ {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = RawQ;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("\"ones\", \"identity\" or a matrix [[…], …]")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<RawQ, E> {
                Ok(RawQ::Named(v.to_string()))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<RawQ, A::Error> {
                Ok(RawQ::Matrix(collect(seq)?))
            }
        }
        d.deserialize_any(V)
    }
}

impl<'de> Deserialize<'de> for RawR {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = RawR;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a number or a matrix [[…], …]")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<RawR, E> {
                Ok(RawR::Num(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<RawR, E> {
                Ok(RawR::Num(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<RawR, E> {
                Ok(RawR::Num(v as f64))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<RawR, A::Error> {
                Ok(RawR::Matrix(collect(seq)?))
            }
        }
        d.deserialize_any(V)
    }
}

impl Serialize for RawQ {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            RawQ::Named(n) => s.serialize_str(n),
            RawQ::Matrix(m) => m.serialize(s),
        }
    }
}

impl Serialize for RawR {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            RawR::Num(x) => s.serialize_f64(*x),
            RawR::Matrix(m) => m.serialize(s),
        }
    }
}
