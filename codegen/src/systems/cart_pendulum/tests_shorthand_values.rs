//! The shorthand's file errors (parameters, controller, simulation, files, hostile text): kind, file:line:column and message of each.

use super::tests::{expect, with_system};
use crate::model::*;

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
