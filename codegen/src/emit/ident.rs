//! Validation of names that become Rust identifiers.
//!
//! Only plain ASCII identifiers are accepted (`[A-Za-z_][A-Za-z0-9_]*`, not `_` alone, not a
//! keyword of any edition, reserved or not): no raw identifiers, no Unicode (so no
//! look-alikes or bidirectional controls), nothing that could close a string, open a
//! comment or start an attribute. Rejected values are reported escaped. The keyword list
//! is the model layer's ([`crate::model::RUST_KEYWORDS`]): the front end reports a bad name
//! with its file position, and the emitter checks the same rule again as a last line.

use crate::error::CodegenError;
use crate::model::{MAX_IDENT_LEN, RUST_KEYWORDS};

/// Crate names a generated crate must not take.
const RESERVED_CRATES: &[&str] = &["std", "core", "alloc", "proc_macro", "test", "build"];

/// Is `s` a plain, non-keyword ASCII Rust identifier?
pub fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    let Some(first) = chars.next() else {
        return false;
    };
    (first.is_ascii_alphabetic() || first == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && s != "_"
        && !RUST_KEYWORDS.contains(&s)
}

/// Check a name that becomes an identifier.
pub fn check_identifier(what: &'static str, s: &str) -> Result<(), CodegenError> {
    if is_identifier(s) && s.len() <= MAX_IDENT_LEN {
        Ok(())
    } else {
        Err(CodegenError::InvalidIdentifier {
            what,
            value: s.escape_default().to_string(),
        })
    }
}

/// Check a model name: an identifier that also works as a crate and module name.
pub fn check_model_name(s: &str) -> Result<(), CodegenError> {
    check_identifier("model name", s)?;
    if RESERVED_CRATES.contains(&s) || s.starts_with("__") {
        return Err(CodegenError::InvalidIdentifier {
            what: "model name (reserved)",
            value: s.to_string(),
        });
    }
    Ok(())
}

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
pub fn type_name(model_name: &str) -> String {
    match camel_case(model_name) {
        Some(t) if !TAKEN_TYPE_NAMES.contains(&t.as_str()) => t,
        _ => "Model".to_string(),
    }
}

/// `cart_pendulum_5` → `CartPendulum5`, if that is an identifier.
pub fn camel_case(s: &str) -> Option<String> {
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
        for ok in ["g", "m0", "cart_pendulum_5", "_x", "Q1"] {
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
            camel_case("cart_pendulum_5").as_deref(),
            Some("CartPendulum5")
        );
        assert_eq!(camel_case("self_").as_deref(), None);
        assert_eq!(type_name("cart_pendulum_5"), "CartPendulum5");
        for clash in ["NQ", "NAME", "Option", "some", "try_into", "model", "self_"] {
            assert_eq!(type_name(clash), "Model", "{clash}");
        }
    }
}
