//! The one rule for names (issue 23): what a model may call things, and which of those
//! names may also become Rust identifiers. Model files, the builder API, `compile`, the
//! emitter and the Python wrappers all ask this module.
//!
//! A model file is untrusted input to a compiler, so names are deliberately narrower than
//! Rust's identifiers: ASCII only (`[A-Za-z_][A-Za-z0-9_]*`), so Unicode look-alikes
//! (Cyrillic `а`, fullwidth letters), bidirectional controls and zero-width characters are
//! all refused; not `_` alone; no raw identifiers (`r#…`); not starting with `__` (kept for
//! generated names); at most [`MAX_IDENT_LEN`] characters ([`name_problem`]).
//!
//! Such a name may be a Rust keyword (`do`, `fn`, `type`, `self`): SymPy takes any name,
//! and the names of parameters, coordinates, speeds, inputs, frames, points, bodies and
//! expressions never become identifiers in generated code, which reads its inputs by
//! position (`q0`, `p7`) and keeps the names as string constants (`PARAMETERS`, …) that
//! say exactly what the user wrote. Only the model's own name becomes an identifier (the
//! module, crate, type and Python module): [`identifier_problem`] also refuses every keyword
//! of any edition (strict, reserved, the 2018 and 2024 additions, and the weak keywords that
//! are special in item position) and the names of the standard crates, which a generated
//! crate or module would shadow.
//!
//! [`check_name`] and [`check_model_name`] are the same checks as
//! [`CodegenError`]s for the compiler and the emitter (rejected values reported escaped).

use crate::error::CodegenError;

/// Longest accepted name, in characters.
pub const MAX_IDENT_LEN: usize = 64;

/// Every keyword of Rust up to edition 2024: strict, reserved and weak.
pub const RUST_KEYWORDS: &[&str] = &[
    // strict (2015)
    "as",
    "break",
    "const",
    "continue",
    "crate",
    "else",
    "enum",
    "extern",
    "false",
    "fn",
    "for",
    "if",
    "impl",
    "in",
    "let",
    "loop",
    "match",
    "mod",
    "move",
    "mut",
    "pub",
    "ref",
    "return",
    "self",
    "Self",
    "static",
    "struct",
    "super",
    "trait",
    "true",
    "type",
    "unsafe",
    "use",
    "where",
    "while", // strict since 2018
    "async",
    "await",
    "dyn", // reserved
    "abstract",
    "become",
    "box",
    "do",
    "final",
    "macro",
    "override",
    "priv",
    "typeof",
    "unsized",
    "virtual",
    "yield",
    "try", // reserved since 2024
    "gen", // weak
    "union",
    "macro_rules",
    "raw",
    "safe",
];

/// Names a generated crate or module must not take: a crate or module of that name would
/// shadow a standard crate (or `build`, the build script's name).
pub(crate) const RESERVED_CRATES: &[&str] =
    &["std", "core", "alloc", "proc_macro", "test", "build"];

/// Why `name` is not an acceptable name of a model's parameter, coordinate, speed, input,
/// frame, point, body or expression (`None` if it is). Keywords are accepted.
pub fn name_problem(name: &str) -> Option<String> {
    if name.is_empty() {
        return Some("is empty".into());
    }
    if name.starts_with("r#") {
        return Some("is a raw identifier; raw identifiers are not accepted".into());
    }
    if let Some((i, c)) = name
        .chars()
        .enumerate()
        .find(|&(_, c)| !(c.is_ascii_alphanumeric() || c == '_'))
    {
        let what = if c.is_control() {
            "a control character"
        } else if c.is_ascii() {
            "a character that is not a letter, digit or `_`"
        } else {
            "a non-ASCII character (only ASCII letters, digits and `_` are accepted)"
        };
        return Some(format!(
            "contains {what}, U+{:04X} at character {}",
            c as u32,
            i + 1
        ));
    }
    if name.chars().count() > MAX_IDENT_LEN {
        return Some(format!("is longer than {MAX_IDENT_LEN} characters"));
    }
    if name.as_bytes()[0].is_ascii_digit() {
        return Some("starts with a digit".into());
    }
    if name == "_" {
        return Some("is `_` alone, which is not an identifier".into());
    }
    if name.starts_with("__") {
        // The emitter keeps `__`-prefixed names for itself.
        return Some("starts with `__`, which is reserved for generated names".into());
    }
    None
}

/// Why `name` cannot be a model's name, which becomes a Rust identifier (`None` if it can):
/// [`name_problem`], and no keyword or standard crate name (the message suggests a
/// spelling that works).
pub fn identifier_problem(name: &str) -> Option<String> {
    if let Some(p) = name_problem(name) {
        return Some(p);
    }
    if RUST_KEYWORDS.contains(&name) {
        return Some(format!(
            "is a Rust keyword (a model's name becomes a module name; \"{name}_\" would work)"
        ));
    }
    if RESERVED_CRATES.contains(&name) {
        return Some(format!(
            "is the name of a standard crate or reserved (\"{name}_model\" would work)"
        ));
    }
    None
}

/// Is `name` an acceptable model name (see [`identifier_problem`])?
pub fn is_valid_identifier(name: &str) -> bool {
    identifier_problem(name).is_none()
}

/// Is `s` a plain, non-keyword ASCII Rust identifier (any length, standard crate names
/// included: the emitter's test for the identifiers it makes, such as type names)?
pub(crate) fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    let Some(first) = chars.next() else {
        return false;
    };
    (first.is_ascii_alphabetic() || first == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && s != "_"
        && !RUST_KEYWORDS.contains(&s)
}

/// Check the name of a parameter, coordinate, speed or input (a string in generated code;
/// a Rust keyword is fine).
pub(crate) fn check_name(what: &'static str, s: &str) -> Result<(), CodegenError> {
    match name_problem(s) {
        None => Ok(()),
        Some(_) => Err(CodegenError::InvalidIdentifier {
            what,
            value: s.escape_default().to_string(),
        }),
    }
}

/// Check a model name: an identifier that also works as a crate and module name.
pub fn check_model_name(s: &str) -> Result<(), CodegenError> {
    match identifier_problem(s) {
        None => Ok(()),
        Some(p) if name_problem(s).is_none() => Err(CodegenError::InvalidIdentifier {
            what: if p.contains("keyword") {
                "model name (a Rust keyword)"
            } else {
                "model name (reserved)"
            },
            value: s.to_string(),
        }),
        Some(_) => Err(CodegenError::InvalidIdentifier {
            what: "model name",
            value: s.escape_default().to_string(),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Keywords are names but not identifiers; the rest of the rule is shared.
    #[test]
    fn names_and_identifiers() {
        for kw in ["do", "fn", "type", "self", "Self", "crate", "gen", "async"] {
            assert_eq!(name_problem(kw), None, "{kw}");
            assert!(identifier_problem(kw).unwrap().contains("keyword"), "{kw}");
            assert!(!is_identifier(kw), "{kw}");
        }
        for bad in ["", "_", "0a", "r#fn", "a-b", "m\u{430}", "a\u{202e}", "__x"] {
            assert!(name_problem(bad).is_some(), "{bad:?}");
            assert!(identifier_problem(bad).is_some(), "{bad:?}");
        }
        assert_eq!(name_problem("std"), None);
        assert!(identifier_problem("std").unwrap().contains("std_model"));
        assert!(is_valid_identifier("cart_pendulum_5"));
    }
}
