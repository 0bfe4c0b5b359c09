//! Names in the emitter, by the one rule of [`crate::ident`]: its checks as
//! [`CodegenError`](crate::error::CodegenError)s (re-exported; the emitter checks the rule
//! again as a last line), and the identifiers the emitter makes from the model's name (its
//! type).

pub(crate) use crate::ident::{check_model_name, is_identifier};

/// Names a generated module defines in its own namespace (its constants) or relies on from
/// the prelude (the runtime impl uses `Option`, `Some`, `Ok`, `Err`, `TryInto`, …): a model
/// type of that name would clash (`pub struct NQ;` is also a constant `NQ`) or shadow them.
/// Found by building generated crates for such model names (`NQ`, `NAME`, `Option`, …).
const TAKEN_TYPE_NAMES: &[&str] = &[
    // the module's own items
    "NAME",
    "NQ",
    "NU",
    "NR",
    "NP",
    "NX",
    "PARAMETERS",
    "COORDINATES",
    "SPEEDS",
    "INPUTS",
    "DEFAULT_PARAMETERS",
    "Model",
    // the Rust 2024 prelude
    "Copy",
    "Send",
    "Sized",
    "Sync",
    "Unpin",
    "Drop",
    "Fn",
    "FnMut",
    "FnOnce",
    "AsyncFn",
    "AsyncFnMut",
    "AsyncFnOnce",
    "Box",
    "ToOwned",
    "Clone",
    "PartialEq",
    "PartialOrd",
    "Eq",
    "Ord",
    "AsRef",
    "AsMut",
    "Into",
    "From",
    "Default",
    "Iterator",
    "Extend",
    "IntoIterator",
    "DoubleEndedIterator",
    "ExactSizeIterator",
    "Option",
    "Some",
    "None",
    "Result",
    "Ok",
    "Err",
    "String",
    "ToString",
    "Vec",
    "TryFrom",
    "TryInto",
    "FromIterator",
    "Future",
    "IntoFuture",
    "Debug",
    "Hash",
];

/// The name of the model's type: [`camel_case`] of the model name, or `Model` when that is
/// not an identifier or would clash with a name the module defines or uses
/// (`TAKEN_TYPE_NAMES`).
pub(crate) fn type_name(model_name: &str) -> String {
    match camel_case(model_name) {
        Some(t) if !TAKEN_TYPE_NAMES.contains(&t.as_str()) => t,
        _ => "Model".to_string(),
    }
}

/// `cart_pendulum_5` → `CartPendulum5`, if that is an identifier.
pub(crate) fn camel_case(s: &str) -> Option<String> {
    let mut out = String::new();
    for part in s.split('_').filter(|p| !p.is_empty()) {
        let mut cs = part.chars();
        if let Some(c) = cs.next() {
            out.push(c.to_ascii_uppercase());
            out.extend(cs);
        }
    }
    if out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert(0, 'M');
    }
    is_identifier(&out).then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identifiers() {
        for ok in ["g", "m0", "rolling_disc_5", "_x", "Q1"] {
            assert!(is_identifier(ok), "{ok}");
        }
        for bad in [
            "",
            "_",
            "0a",
            "fn",
            "self",
            "Self",
            "a-b",
            "a b",
            "a\"",
            "a/*",
            "#[x]",
            "mа",
            "a\u{202e}",
            "r#fn",
            "x;use",
            "gen",
            "async",
        ] {
            assert!(!is_identifier(bad), "{bad:?}");
        }
        assert_eq!(
            camel_case("rolling_disc_5").as_deref(),
            Some("RollingDisc5")
        );
        assert_eq!(camel_case("self_").as_deref(), None);
        assert_eq!(type_name("rolling_disc_5"), "RollingDisc5");
        for clash in ["NQ", "NAME", "Option", "some", "try_into", "model", "self_"] {
            assert_eq!(type_name(clash), "Model", "{clash}");
        }
    }
}
