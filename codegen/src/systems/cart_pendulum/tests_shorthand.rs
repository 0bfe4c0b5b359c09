//! The shorthand's file errors (syntax, schema, names, system and links): kind, file:line:column and message of each.

use super::links;
use super::tests::{MINIMAL, expect, with_system};
use crate::model::*;

#[test]
fn line_column_counts_characters() {
    let t = "ab\nçd=x\n";
    assert_eq!(line_column(t, 0), (1, 1));
    assert_eq!(line_column(t, 3), (2, 1));
    assert_eq!(line_column(t, 6), (2, 3)); // after the two-byte ç and d
    assert_eq!(line_column(t, 4), (2, 1)); // inside ç: clamped back
    assert_eq!(line_column(t, 1000), (3, 1));
}

#[test]
fn syntax_errors() {
    expect(
        "name = \"x\n",
        ModelErrorKind::Syntax,
        1,
        10,
        "invalid TOML",
    );
    expect(
        "name = \"x\"\nname = \"y\"\n",
        ModelErrorKind::Syntax,
        2,
        1,
        "invalid TOML",
    );
    expect("[system\n", ModelErrorKind::Syntax, 1, 8, "invalid TOML");
    expect(
        "name = \"x\"\n= 3\n",
        ModelErrorKind::Syntax,
        2,
        1,
        "invalid TOML",
    );
}

#[test]
fn unknown_keys() {
    expect(
        &format!("{MINIMAL}colour = 1\n"),
        ModelErrorKind::Schema,
        5,
        1,
        "unknown field `colour`, expected `kind` or `links`",
    );
    expect(
        "name = \"p\"\nbogus = 1\n[system]\nkind = \"cart_pendulum\"\nlinks = 3\n",
        ModelErrorKind::Schema,
        2,
        1,
        "unknown field `bogus`",
    );
    expect(
        &with_system("[parameters]\nmass = 1.0\n"),
        ModelErrorKind::Schema,
        6,
        1,
        "unknown field `mass`",
    );
    expect(
        &with_system("[controller]\nQ = \"ones\"\n"),
        ModelErrorKind::Schema,
        6,
        1,
        "unknown field `Q`",
    );
    expect(
        &with_system("[simulation]\ntend = 3\n"),
        ModelErrorKind::Schema,
        6,
        1,
        "unknown field `tend`",
    );
    expect(
        &with_system("[extra]\n"),
        ModelErrorKind::Schema,
        5,
        2,
        "unknown field `extra`",
    );
}

#[test]
fn wrong_types() {
    expect(
        "name = \"p\"\n[system]\nkind = \"cart_pendulum\"\nlinks = \"five\"\n",
        ModelErrorKind::Schema,
        4,
        9,
        "invalid type",
    );
    expect(
        "name = \"p\"\n[system]\nkind = \"cart_pendulum\"\nlinks = 2.5\n",
        ModelErrorKind::Schema,
        4,
        9,
        "invalid type",
    );
    expect(
        "name = 5\n[system]\nkind = \"cart_pendulum\"\nlinks = 2\n",
        ModelErrorKind::Schema,
        1,
        8,
        "invalid type",
    );
    expect(
        &with_system("[parameters]\ng = \"earth\"\n"),
        ModelErrorKind::Schema,
        6,
        5,
        "invalid type",
    );
    expect(
        &with_system("[parameters]\nm = true\n"),
        ModelErrorKind::Schema,
        6,
        5,
        "a number or a list",
    );
    expect(
        &with_system("[parameters]\nm = [1.0, \"x\", 1, 1]\n"),
        ModelErrorKind::Schema,
        6,
        11,
        "invalid type",
    );
    expect(
        &with_system("[controller]\nq = 3\n"),
        ModelErrorKind::Schema,
        6,
        5,
        "\"ones\", \"identity\" or a matrix",
    );
    expect(
        &with_system("[controller]\nr = \"one\"\n"),
        ModelErrorKind::Schema,
        6,
        5,
        "a number or a matrix",
    );
    expect(
        &with_system("[simulation]\npoints = 1.5\n"),
        ModelErrorKind::Schema,
        6,
        10,
        "invalid type",
    );
    expect(
        &with_system("[simulation]\nq0 = 0.0\n"),
        ModelErrorKind::Schema,
        6,
        6,
        "invalid type",
    );
    expect(
        "name = \"p\"\nsystem = 3\n",
        ModelErrorKind::Schema,
        2,
        10,
        "invalid type",
    );
}

#[test]
fn missing_keys() {
    // Without [system] a file is a general model, which needs coordinates (and more).
    let e = Model::from_str("name = \"p\"\n", "m.toml").unwrap_err();
    assert_eq!(e.kind, ModelErrorKind::Schema);
    assert!(e.message.contains("missing field `coordinates`"), "{e}");
    assert!(e.line >= 1 && e.column >= 1);
    let e = Model::from_str(
        "name = \"p\"\n[system]\nkind = \"cart_pendulum\"\n",
        "m.toml",
    )
    .unwrap_err();
    assert!(e.message.contains("missing field `links`"), "{e}");
    assert!(e.line >= 1, "{e}");
}

fn named(name: &str) -> String {
    format!(
        "name = {}\n[system]\nkind = \"cart_pendulum\"\nlinks = 1\n",
        toml_string(name)
    )
}

/// A TOML basic string for `s` (escaping what TOML requires).
fn toml_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => out.push_str(&format!("\\u{:04X}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

#[test]
fn names_must_be_plain_identifiers() {
    let bad = [
        "",
        "_",
        "1pendulum",
        "9",
        "fn",
        "Self",
        "self",
        "crate",
        "async",
        "dyn",
        "try",
        "gen",
        "yield",
        "abstract",
        "union",
        "macro_rules",
        "std",
        "core",
        "build",
        "__x",
        "__",
        "r#type",
        "cart-pendulum",
        "cart pendulum",
        "a\"b",
        "x\"; fn evil() {} //",
        "x /* comment",
        "x // comment",
        "#[no_mangle] x",
        "x; use std::process",
        "std::process::exit",
        "x\u{202e}y",      // right-to-left override
        "x\u{2066}y",      // left-to-right isolate
        "x\u{200b}y",      // zero width space
        "\u{feff}x",       // byte order mark
        "p\u{0430}ndulum", // Cyrillic a
        "\u{ff50}endulum", // fullwidth p
        "caf\u{e9}",       // é: a valid Rust identifier, but not ASCII
        "x\ny",
        "x\u{0}y",
        &"a".repeat(MAX_IDENT_LEN + 1),
    ];
    for name in bad {
        let e = expect(&named(name), ModelErrorKind::Identifier, 1, 8, "name");
        // The offending value is shown quoted and escaped: only printable ASCII remains.
        assert!(
            e.to_string().chars().all(|c| (' '..='~').contains(&c)),
            "{e}"
        );
        assert!(!is_valid_identifier(name), "{name:?}");
    }
    for good in [
        "p",
        "_p",
        "cart_pendulum_5",
        "CartPendulum",
        "x1",
        "a_",
        &"a".repeat(MAX_IDENT_LEN),
    ] {
        Model::from_str(&named(good), "m.toml").unwrap();
    }
}

#[test]
fn keywords_list_is_complete_for_2024() {
    for kw in [
        "as", "await", "gen", "try", "macro", "box", "priv", "unsized", "virtual", "typeof",
        "become", "do", "final", "override",
    ] {
        assert!(RUST_KEYWORDS.contains(&kw), "{kw}");
        assert!(identifier_problem(kw).unwrap().contains("keyword"));
    }
}

#[test]
fn system_values() {
    expect(
        "name = \"p\"\n[system]\nkind = \"double_pendulum\"\nlinks = 3\n",
        ModelErrorKind::Value,
        3,
        8,
        "unknown system kind",
    );
    expect(
        "name = \"p\"\n[system]\nkind = \"cart_pendulum\"\nlinks = 0\n",
        ModelErrorKind::Value,
        4,
        9,
        "at least 1",
    );
    expect(
        "name = \"p\"\n[system]\nkind = \"cart_pendulum\"\nlinks = -3\n",
        ModelErrorKind::Value,
        4,
        9,
        "at least 1",
    );
}

#[test]
fn links_limits_name_the_flag() {
    let text = "name = \"p\"\n[system]\nkind = \"cart_pendulum\"\nlinks = 101\n";
    let e = expect(text, ModelErrorKind::Limit, 4, 9, "--max-links 101");
    assert!(e.message.contains("limit of 100"), "{e}");
    // raising the limit admits it
    let m = Model::from_str_with(
        text,
        "m.toml",
        &Limits {
            shorthand_size: Some(200),
            ..Limits::default()
        },
    )
    .unwrap();
    assert_eq!(links(&m), 101);
    // the hard cap cannot be raised
    let huge = "name = \"p\"\n[system]\nkind = \"cart_pendulum\"\nlinks = 10_000_000\n";
    let e = Model::from_str_with(
        huge,
        "m.toml",
        &Limits {
            shorthand_size: Some(usize::MAX),
            ..Limits::default()
        },
    )
    .unwrap_err();
    assert_eq!(e.kind, ModelErrorKind::Limit);
    assert!(e.message.contains("hard limit"), "{e}");
    expect(huge, ModelErrorKind::Limit, 4, 9, "hard limit");
}
