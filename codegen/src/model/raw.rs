//! The `[controller]` section as written: serde structs with spans, before validation.

use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::ser::Serializer;
use serde::{Deserialize, Serialize};
use std::fmt;
use toml::Spanned;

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

pub(crate) type RawMatrix = Vec<Spanned<Vec<Spanned<f64>>>>;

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

pub(crate) fn collect<'de, A: SeqAccess<'de>, T: Deserialize<'de>>(
    mut seq: A,
) -> Result<Vec<T>, A::Error> {
    let mut out = Vec::new();
    while let Some(x) = seq.next_element()? {
        out.push(x);
    }
    Ok(out)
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
