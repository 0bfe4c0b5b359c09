use super::*;

const GOOD: &str = r#"name = "cart_pendulum_2"
[system]
kind = "cart_pendulum"
links = 2
[parameters]
g = 9.81
m = [1.0, 0.5, 0.25]
l = 0.5
[controller]
q = "identity"
r = 2
[simulation]
t_end = 5.0
points = 11
q0 = [0.0, 1.0, 2.0]
u0 = [0, 0, 0]
"#;

const MINIMAL: &str = "name = \"p\"\n[system]\nkind = \"cart_pendulum\"\nlinks = 3\n";

/// Parse `text` expecting an error; check kind, position and that the message mentions
/// `needle`; and that the one-line `Display` carries `FILE:LINE:COL:`.
fn expect(text: &str, kind: ModelErrorKind, line: usize, col: usize, needle: &str) -> ModelError {
    let e = Model::from_str(text, "m.toml").expect_err("expected an error");
    assert_eq!(e.kind, kind, "{e}");
    assert_eq!((e.line, e.column), (line, col), "{e}");
    assert!(e.message.contains(needle), "{e:?} lacks {needle:?}");
    let shown = e.to_string();
    assert!(
        shown.starts_with(&format!("m.toml:{line}:{col}: ")),
        "{shown}"
    );
    assert!(!shown.contains('\n') && !shown.contains('\r'), "{shown}");
    e
}

fn with_system(rest: &str) -> String {
    format!("{MINIMAL}{rest}")
}

#[test]
fn good_file_parses_with_every_field() {
    let m = Model::from_str(GOOD, "good.toml").unwrap();
    assert_eq!(m.name, "cart_pendulum_2");
    assert_eq!(m.links(), 2);
    assert_eq!(m.parameters(), vec![9.81, 1.0, 0.5, 0.5, 0.5, 0.25]);
    assert_eq!(m.parameter_names(), ["g", "m0", "l0", "m1", "l1", "m2"]);
    assert_eq!(m.controller.q, QWeight::Identity);
    assert_eq!(m.r_weight(), vec![vec![2.0]]);
    assert_eq!(m.q_weight()[1], vec![0.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
    assert_eq!(m.simulation.points, 11);
    assert_eq!(m.initial_state(true), vec![0.0, 1.0, 2.0, 0.0, 0.0, 0.0]);
    m.validate(&Limits::default()).unwrap();
}

#[test]
fn minimal_file_takes_the_seed_defaults() {
    let m = Model::from_str(MINIMAL, "p.toml").unwrap();
    let seed = Model::cart_pendulum(3);
    assert_eq!(m.parameters(), seed.parameters());
    assert_eq!(m.parameters(), crate::systems::seed_parameters(3));
    assert_eq!(m.controller, seed.controller);
    assert_eq!(m.q_weight(), vec![vec![1.0; 8]; 8]);
    let x0 = m.initial_state(true);
    assert_eq!(
        x0[..4],
        [
            0.0,
            std::f64::consts::FRAC_PI_2,
            std::f64::consts::FRAC_PI_2,
            std::f64::consts::FRAC_PI_2
        ]
    );
    assert_eq!(x0[4..], [1.0; 4]);
    assert_eq!(m.initial_state(false)[4..], [1e-3; 4]);
}

#[test]
fn seed_model_is_the_seed() {
    let m = Model::cart_pendulum(5);
    assert_eq!(m.name, "cart_pendulum_5");
    assert_eq!(m.parameters(), crate::systems::seed_parameters(5));
    assert_eq!(m.parameters()[..3], [9.81, 0.002, 0.2]);
    m.validate(&Limits::default()).unwrap();
}

#[test]
fn bundled_models_parse() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../models");
    let mut seen = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let m = Model::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(
                path.file_stem().unwrap().to_str().unwrap(),
                m.name,
                "file name and model name differ"
            );
            seen += 1;
        }
    }
    assert!(seen >= 3);
    let seed = Model::from_file(format!("{dir}/cart_pendulum_5.toml")).unwrap();
    assert_eq!(seed, Model::cart_pendulum(5));
}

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
    let m = Model::from_str_with(text, "m.toml", &Limits { max_links: 200 }).unwrap();
    assert_eq!(m.links(), 101);
    // the hard cap cannot be raised
    let huge = "name = \"p\"\n[system]\nkind = \"cart_pendulum\"\nlinks = 10_000_000\n";
    let e = Model::from_str_with(
        huge,
        "m.toml",
        &Limits {
            max_links: usize::MAX,
        },
    )
    .unwrap_err();
    assert_eq!(e.kind, ModelErrorKind::Limit);
    assert!(e.message.contains("hard limit"), "{e}");
    expect(huge, ModelErrorKind::Limit, 4, 9, "hard limit");
}

#[test]
fn parameter_values() {
    expect(
        &with_system("[parameters]\ng = nan\n"),
        ModelErrorKind::Value,
        6,
        5,
        "g = NaN must be finite",
    );
    expect(
        &with_system("[parameters]\ng = inf\n"),
        ModelErrorKind::Value,
        6,
        5,
        "must be finite",
    );
    // g may be zero or negative
    Model::from_str(&with_system("[parameters]\ng = -1.62\n"), "m.toml").unwrap();
    Model::from_str(&with_system("[parameters]\ng = 0\n"), "m.toml").unwrap();
    expect(
        &with_system("[parameters]\nm = -1.0\n"),
        ModelErrorKind::Value,
        6,
        5,
        "positive",
    );
    expect(
        &with_system("[parameters]\nm = 0\n"),
        ModelErrorKind::Value,
        6,
        5,
        "positive",
    );
    expect(
        &with_system("[parameters]\nl = nan\n"),
        ModelErrorKind::Value,
        6,
        5,
        "positive and finite",
    );
    expect(
        &with_system("[parameters]\nl = -inf\n"),
        ModelErrorKind::Value,
        6,
        5,
        "positive and finite",
    );
    expect(
        &with_system("[parameters]\nm = [1.0, 1.0, -2.0, 1.0]\n"),
        ModelErrorKind::Value,
        6,
        16,
        "m2 = -2",
    );
    expect(
        &with_system("[parameters]\nl = [1.0, nan, 1.0]\n"),
        ModelErrorKind::Value,
        6,
        11,
        "l1 = NaN",
    );
}

#[test]
fn parameter_lengths() {
    let e = expect(
        &with_system("[parameters]\nm = [1.0, 1.0, 1.0]\n"),
        ModelErrorKind::Shape,
        6,
        5,
        "needs 4",
    );
    assert!(e.message.contains("has 3 values"), "{e}");
    expect(
        &with_system("[parameters]\nl = [1.0, 1.0, 1.0, 1.0]\n"),
        ModelErrorKind::Shape,
        6,
        5,
        "needs 3",
    );
    expect(
        &with_system("[parameters]\nl = []\n"),
        ModelErrorKind::Shape,
        6,
        5,
        "has 0 values",
    );
    let m = Model::from_str(
        &with_system("[parameters]\nm = [1, 2, 3, 4]\nl = [5, 6, 7]\n"),
        "m.toml",
    )
    .unwrap();
    assert_eq!(
        m.parameters(),
        vec![9.81, 1.0, 5.0, 2.0, 6.0, 3.0, 7.0, 4.0]
    );
}

#[test]
fn controller_values_and_shapes() {
    expect(
        &with_system("[controller]\nq = \"diagonal\"\n"),
        ModelErrorKind::Value,
        6,
        5,
        "not a known weight",
    );
    expect(
        &with_system("[controller]\nq = [[1.0]]\n"),
        ModelErrorKind::Shape,
        6,
        5,
        "must be 8 × 8",
    );
    let rows: Vec<String> = (0..8)
        .map(|i| {
            if i == 3 {
                "[1,2]".into()
            } else {
                format!("[{}]", ["0"; 8].join(","))
            }
        })
        .collect();
    let text = with_system(&format!("[controller]\nq = [\n{}\n]\n", rows.join(",\n")));
    expect(&text, ModelErrorKind::Shape, 10, 1, "row 3 has 2 entries");
    let mut rows: Vec<String> = (0..8)
        .map(|_| format!("[{}]", ["0"; 8].join(",")))
        .collect();
    rows[2] = "[0,0,nan,0,0,0,0,0]".into();
    let text = with_system(&format!("[controller]\nq = [\n{}\n]\n", rows.join(",\n")));
    expect(
        &text,
        ModelErrorKind::Value,
        9,
        6,
        "controller.q[2][2] = NaN",
    );
    rows[2] = format!("[{}]", ["0"; 8].join(","));
    let ok = Model::from_str(
        &with_system(&format!(
            "[controller]\nq = [{}]\nr = [[0.5]]\n",
            rows.join(",")
        )),
        "m.toml",
    )
    .unwrap();
    assert_eq!(ok.q_weight(), vec![vec![0.0; 8]; 8]);
    assert_eq!(ok.r_weight(), vec![vec![0.5]]);
    expect(
        &with_system("[controller]\nr = 0\n"),
        ModelErrorKind::Value,
        6,
        5,
        "positive",
    );
    expect(
        &with_system("[controller]\nr = -1.0\n"),
        ModelErrorKind::Value,
        6,
        5,
        "positive",
    );
    expect(
        &with_system("[controller]\nr = nan\n"),
        ModelErrorKind::Value,
        6,
        5,
        "positive and finite",
    );
    expect(
        &with_system("[controller]\nr = [[1.0, 0.0]]\n"),
        ModelErrorKind::Shape,
        6,
        6,
        "row 0 has 2 entries",
    );
    expect(
        &with_system("[controller]\nr = [[1.0], [1.0]]\n"),
        ModelErrorKind::Shape,
        6,
        5,
        "has 2 rows",
    );
    expect(
        &with_system("[controller]\nr = [[inf]]\n"),
        ModelErrorKind::Value,
        6,
        7,
        "must be finite",
    );
}

#[test]
fn simulation_values_and_lengths() {
    expect(
        &with_system("[simulation]\nt_end = 0\n"),
        ModelErrorKind::Value,
        6,
        9,
        "t_end = 0 must be positive",
    );
    expect(
        &with_system("[simulation]\nt_end = -1\n"),
        ModelErrorKind::Value,
        6,
        9,
        "positive",
    );
    expect(
        &with_system("[simulation]\nt_end = inf\n"),
        ModelErrorKind::Value,
        6,
        9,
        "finite",
    );
    expect(
        &with_system("[simulation]\npoints = 1\n"),
        ModelErrorKind::Value,
        6,
        10,
        "at least 2",
    );
    expect(
        &with_system("[simulation]\npoints = 100_000_000_000\n"),
        ModelErrorKind::Limit,
        6,
        10,
        "limit",
    );
    expect(
        &with_system("[simulation]\nq0 = [0.0, 1.0]\n"),
        ModelErrorKind::Shape,
        6,
        6,
        "needs 4",
    );
    expect(
        &with_system("[simulation]\nu0 = [0.0, 1.0, 2.0, 3.0, 4.0]\n"),
        ModelErrorKind::Shape,
        6,
        6,
        "has 5 values",
    );
    expect(
        &with_system("[simulation]\nu0 = [0.0, 1.0, nan, 3.0]\n"),
        ModelErrorKind::Value,
        6,
        17,
        "u0[2] = NaN",
    );
}

#[test]
fn file_errors() {
    let e = Model::from_file("/definitely/not/here.toml").unwrap_err();
    assert_eq!(e.kind, ModelErrorKind::Io);
    assert!(
        e.to_string()
            .starts_with("/definitely/not/here.toml: cannot read"),
        "{e}"
    );
    let e = Model::from_file(env!("CARGO_MANIFEST_DIR")).unwrap_err();
    assert_eq!(e.kind, ModelErrorKind::Io);
    assert!(e.message.contains("directory"), "{e}");
    let dir = std::env::temp_dir().join(format!("pydy-model-utf8-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("bad.toml");
    std::fs::write(&p, b"name = \"a\xffb\"\n").unwrap();
    let e = Model::from_file(&p).unwrap_err();
    assert_eq!(e.kind, ModelErrorKind::Syntax);
    assert_eq!((e.line, e.column), (1, 10), "{e}");
    assert!(e.message.contains("UTF-8"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn messages_escape_hostile_text() {
    assert_eq!(quote("a\u{202e}b\"\\"), "\"a\\u{202e}b\\\"\\\\\"");
    assert_eq!(sanitize("dir/\u{202e}x\nname"), "dir/\\u{202e}x\\u{a}name");
    assert_eq!(one_line("a\n  b\tc\u{2066}"), "a b c\\u{2066}");
    // the path is sanitized too
    let e = Model::from_str("name = 1", "evil\u{202e}\n.toml").unwrap_err();
    assert!(!e.to_string().contains('\n') && !e.to_string().contains('\u{202e}'));
}

#[test]
fn validate_checks_models_built_in_code() {
    let mut m = Model::cart_pendulum(2);
    m.name = "fn".into();
    assert_eq!(
        m.validate(&Limits::default()).unwrap_err().kind,
        ModelErrorKind::Identifier
    );
    let mut m = Model::cart_pendulum(2);
    assert_eq!(
        m.set_parameter("m1", f64::NAN).unwrap_err().kind,
        ModelErrorKind::Value
    );
    let e = m.set_parameter("m1", -1.0).unwrap_err();
    assert_eq!(e.kind, ModelErrorKind::Value);
    assert!(e.message.contains("mass \"m1\" = -1"), "{e}");
    assert_eq!(
        m.parameters(),
        crate::systems::seed_parameters(2),
        "a refused value is not kept"
    );
    let e = m.set_parameter("mass", 1.0).unwrap_err();
    assert_eq!(e.kind, ModelErrorKind::Name);
    assert!(e.message.contains("g, m0, l0, m1, l1, m2"), "{e}");
    m.set_parameter("l1", 2.0).unwrap();
    assert_eq!(m.parameters()[4], 2.0);
    m.controller.r = RWeight::Scalar(-1.0);
    assert_eq!(
        m.validate(&Limits::default()).unwrap_err().kind,
        ModelErrorKind::Value
    );
    let m = Model::cart_pendulum(500);
    assert_eq!(
        m.validate(&Limits::default()).unwrap_err().kind,
        ModelErrorKind::Limit
    );
    m.validate(&Limits { max_links: 500 }).unwrap();
}

mod properties {
    use super::*;
    use proptest::prelude::*;

    fn check_error(text: &str, e: &ModelError) {
        let lines = text.split('\n').count();
        assert!(
            e.line >= 1 && e.line <= lines,
            "{e} (text has {lines} lines)"
        );
        assert!(e.column >= 1, "{e}");
        let shown = e.to_string();
        assert!(!shown.contains('\n') && !shown.contains('\r'), "{shown:?}");
        assert!(
            !shown.chars().any(super::super::error::is_dangerous_char),
            "{shown:?}"
        );
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(512))]

        /// Arbitrary text never panics; every error has a position inside the text.
        #[test]
        fn arbitrary_text_never_panics(text in "\\PC{0,200}") {
            if let Err(e) = Model::from_str(&text, "fuzz.toml") {
                check_error(&text, &e);
            }
        }

        /// Small edits of a good file: either a valid model or a located one-line error.
        #[test]
        fn mutated_good_file(pos in 0usize..400, del in 0usize..4, ins in "[\\PC\\n\"\\[\\]=#.,-]{0,6}") {
            let mut chars: Vec<char> = GOOD.chars().collect();
            let at = pos.min(chars.len());
            let end = (at + del).min(chars.len());
            chars.splice(at..end, ins.chars());
            let text: String = chars.into_iter().collect();
            match Model::from_str(&text, "fuzz.toml") {
                Ok(m) => {
                    m.validate(&Limits::default()).unwrap();
                    prop_assert!(m.parameters().iter().all(|x| x.is_finite()));
                }
                Err(e) => check_error(&text, &e),
            }
        }
    }
}
