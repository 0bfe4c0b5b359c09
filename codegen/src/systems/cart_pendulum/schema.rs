//! The shorthand's schema: the first-version file as written (serde structs with spans,
//! unknown keys refused), before [`super::shorthand`] checks it.

use crate::model::{RawController, collect_seq as collect};
use serde::Deserialize;
use serde::de::{self, Deserializer, SeqAccess, Visitor};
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

/// A number, or a list of numbers.
#[derive(Debug)]
pub(crate) enum NumOrList {
    Num(f64),
    List(Vec<Spanned<f64>>),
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
