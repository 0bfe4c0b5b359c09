//! Validation of names that become Rust identifiers (module, crate and item names).
//!
//! A model file is untrusted input to a compiler, so the rule is deliberately narrower than
//! Rust's: ASCII only (`[A-Za-z_][A-Za-z0-9_]*`), so Unicode look-alikes (Cyrillic `а`,
//! fullwidth letters), bidirectional controls and zero-width characters are all refused;
//! not `_` alone; no raw identifiers (`r#…`); no keyword of any edition (strict, reserved,
//! the 2018 and 2024 additions, and the weak keywords that are special in item position);
//! not the names of the standard crates, so that a generated crate or module cannot shadow
//! them; at most [`MAX_IDENT_LEN`] characters.

/// Longest accepted identifier, in characters.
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

/// Names refused because a crate or module of that name would shadow a standard crate.
/// (The emitter's list, `emit::ident`, also has `build`: the two must agree.)
const RESERVED_NAMES: &[&str] = &["std", "core", "alloc", "proc_macro", "test", "build"];

/// Why a name is not an acceptable identifier (`None` if it is).
pub fn identifier_problem(name: &str) -> Option<String> {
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
        let what = if super::error::is_dangerous_char(c) {
            "an invisible or control character"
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
    if RUST_KEYWORDS.contains(&name) {
        return Some("is a Rust keyword".into());
    }
    if RESERVED_NAMES.contains(&name) {
        return Some("is the name of a standard crate or reserved".into());
    }
    if name.starts_with("__") {
        // The emitter keeps `__`-prefixed names for itself (and refuses them as model names).
        return Some("starts with `__`, which is reserved for generated names".into());
    }
    None
}

/// Is `name` an acceptable identifier (see the module docs)?
pub fn is_valid_identifier(name: &str) -> bool {
    identifier_problem(name).is_none()
}
