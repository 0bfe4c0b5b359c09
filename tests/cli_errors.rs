//! Every error path of `pydy-gen`: bad flags, bad JSON on stdin, bad and hostile model
//! files. Each must give exit code 2 (usage and input errors) or 1 (runtime failures), exactly
//! one line on stderr starting `pydy-gen: error: ` and naming the problem, nothing on stdout,
//! no panic text, and no file written.

mod common;

use common::{Scratch, check_failure, fails_with, run_in};

fn usage(args: &[&str], needle: &str) {
    fails_with(args, "", &[], 2, needle);
}

#[test]
fn bad_flags() {
    usage(&[], "nothing to do");
    usage(&["--bogus"], "unexpected argument '--bogus'");
    usage(&["--links"], "--links");
    usage(&["--links", "0"], "must be at least 1");
    usage(&["--links", "abc"], "not a whole number");
    usage(&["--links", "-3"], "must be positive");
    usage(&["--links", ""], "expected a whole number");
    usage(&["--links", "1.5"], "not a whole number");
    usage(&["--links", "99999999999999999999999"], "too large");
    usage(&["--links", "5000"], "hard limit of 1000");
    usage(&["--links", "101"], "raise it with --max-links 101");
    usage(&["eom", "--links", "101"], "raise it with --max-links 101");
    usage(&["eval", "--links", "10000000"], "hard limit");
    usage(&["--max-links", "0", "--links", "1"], "--max-links");
    usage(&["--max-links", "2000", "--links", "1"], "hard limit");
    usage(&["--links", "2", "x.toml"], "cannot be used with");
    usage(&["--links", "5", "eom"], "--links");
    usage(&["eom"], "--links");
    usage(
        &["eom", "--links", "2", "--format", "xml"],
        "possible values: text, sympy, latex",
    );
    usage(
        &["eom", "--links", "2", "extra.toml"],
        "cannot be used with",
    );
    usage(&["eom", "--links", "1", "-q", "-v"], "cannot be used with");
    usage(&["frobnicate", "--links", "1"], "'frobnicate'");
    usage(&["frobnicate"], "not a subcommand (eom, eval");
    usage(&["eom", "model.json"], "must end in .toml");
    usage(
        &["simulate", "--links", "2", "--plot", "x.jpg"],
        ".svg or .png",
    );
    usage(&["simulate", "--links", "2", "--animate", "x.mp4"], ".gif");
    usage(&["simulate", "--links", "2", "--html", "x.txt"], ".html");
    usage(&["simulate", "--links", "2", "--t-end", "-1"], "positive");
    usage(
        &["simulate", "--links", "2", "--t-end", "nan"],
        "positive, finite",
    );
    usage(
        &["simulate", "--links", "2", "--t-end", "inf"],
        "positive, finite",
    );
    usage(&["simulate", "--links", "2", "--points", "1"], "at least 2");
    usage(
        &["simulate", "--links", "2", "--points", "many"],
        "not a whole number",
    );
    usage(&["report", "--links", "2"], "--output");
    usage(
        &["simulate", "--links", "2", "--json", "no/such/dir/x.json"],
        "--json no/such/dir/x.json: the directory no/such/dir does not exist",
    );
    usage(
        &["simulate", "--links", "2", "--csv", "."],
        "is a directory",
    );
    usage(&["nosuch.toml"], "nosuch.toml: cannot read");
    usage(&["eom", "nosuch.toml"], "nosuch.toml: cannot read");
    usage(&["eom", "."], "must end in .toml");
    // A value with a newline or a bidi override cannot break or reorder the line.
    usage(&["--links", "5\n6"], "--links");
    usage(&["--links", "\u{202e}5"], "--links");
}

const CASE_1: &str = r#"{"cases": [{"q": [0.0, 1.0], "u": [0.0, 0.0], "r": [0.0]}]}"#;

fn bad_json(stdin: &str, needle: &str) {
    fails_with(&["eval", "--links", "1"], stdin, &[], 2, needle);
}

#[test]
fn eval_input_errors() {
    // sanity: the good case passes
    let dir = Scratch::new("ok");
    let r = run_in(dir.path(), &["eval", "--links", "1"], CASE_1);
    assert_eq!(r.code, 0, "{}", r.stderr);
    bad_json("", "stdin:1:0: invalid input: EOF while parsing");
    bad_json("{", "stdin:1:1: invalid input: EOF while parsing");
    bad_json("{\"cases\": [}", "stdin:1:12: invalid input");
    bad_json("[]", "stdin:1:1: invalid input: expected a JSON object");
    bad_json("\n  3", "stdin:2:3: invalid input: expected a JSON object");
    bad_json("{\"cases\": 3}", "invalid type: integer `3`");
    bad_json("{}", "missing field `cases`");
    bad_json("{\"cases\": [], \"extra\": 1}", "unknown field `extra`");
    bad_json(r#"{"cases": [{"q": [0, 1]}]}"#, "missing field `u`");
    bad_json(
        r#"{"cases": [{"q": [0, 1], "u": [0, 0], "f": 1}]}"#,
        "unknown field `f`",
    );
    bad_json(
        r#"{"cases": [{"q": [0, 1, 2], "u": [0, 0]}]}"#,
        "cases[0]: q has 3 values, expected 2 (q0..q1)",
    );
    bad_json(
        r#"{"cases": [{"q": [0, 1], "u": [0]}]}"#,
        "u has 1 values, expected 2",
    );
    bad_json(
        r#"{"cases": [{"q": [0, 1], "u": [0, 0], "r": [1, 2]}]}"#,
        "r has 2 values, expected 1 (f)",
    );
    bad_json(
        r#"{"cases": [{"q": [0, 1], "u": [0, 0], "r": []}]}"#,
        "r has 0 values",
    );
    bad_json(
        r#"{"cases": [{"q": [0, 1], "u": [0, 0]}, {"params": {"mass": 1}, "q": [0, 1], "u": [0, 0]}]}"#,
        "cases[1]: unknown parameter \"mass\"; this model's parameters are g, m0, l0, m1",
    );
    bad_json(
        r#"{"cases": [{"params": {"m2": 1}, "q": [0, 1], "u": [0, 0]}]}"#,
        "unknown parameter \"m2\"",
    );
    bad_json(
        r#"{"cases": [{"params": {"g": 1, "g": 2}, "q": [0, 1], "u": [0, 0]}]}"#,
        "\"g\" is given twice",
    );
    bad_json(
        r#"{"cases": [{"params": {"g": "x"}, "q": [0, 1], "u": [0, 0]}]}"#,
        "invalid type: string",
    );
    bad_json(
        r#"{"cases": [{"params": {"g": null}, "q": [0, 1], "u": [0, 0]}]}"#,
        "invalid type: null",
    );
    bad_json(
        r#"{"cases": [{"q": [0, 1e999], "u": [0, 0]}]}"#,
        "number out of range",
    );
    bad_json(
        r#"{"cases": [{"q": [0, NaN], "u": [0, 0]}]}"#,
        "invalid input",
    );
    bad_json(
        r#"{"cases": [{"q": [0, 1], "u": [0, 0], "t": "now"}]}"#,
        "invalid type: string",
    );
    bad_json(
        "{\"cases\": [{\"params\": {\"\u{202e}g\": 1}, \"q\": [0, 1], \"u\": [0, 0]}]}",
        "unknown parameter \"\\u{202e}g\"",
    );
    bad_json("\u{feff}{\"cases\": []}", "expected a JSON object");
}

#[test]
fn eval_numerical_faults_are_runtime_errors() {
    // Zero masses make the mass matrix singular: exit 1, no NaN written.
    fails_with(
        &["eval", "--links", "1"],
        r#"{"cases": [{"params": {"m0": 0, "m1": 0}, "q": [0, 1], "u": [0, 0]}]}"#,
        &[],
        1,
        "the mass matrix is singular at this state and these parameters (rank 0 of 2)",
    );
    fails_with(
        &["eval", "--links", "1"],
        r#"{"cases": [{"params": {"g": 1e308, "l0": 1e308}, "q": [0, 1], "u": [0, 0]}]}"#,
        &[],
        1,
        "not finite",
    );
}

const HEAD: &str = "[system]\nkind = \"cart_pendulum\"\nlinks = 2\n";

/// A model file's error through `eom FILE`, `eval FILE` and the generate route
/// `FILE -o out`: each exits 2 naming `m.toml:LINE:COL` and writes nothing.
fn bad_model(body: &str, needle: &str) {
    bad_model_bytes(body.as_bytes(), needle);
}

fn bad_model_bytes(body: &[u8], needle: &str) {
    let files: &[(&str, &[u8])] = &[("m.toml", body)];
    fails_with(&["eom", "m.toml"], "", files, 2, needle);
    fails_with(&["eval", "m.toml"], CASE_1, files, 2, needle);
    fails_with(&["m.toml", "-o", "out"], "", files, 2, needle);
    fails_with(&["m.toml"], "", files, 2, needle);
}

#[test]
fn model_file_errors() {
    bad_model("name = \"p\n", "m.toml:1:10: invalid TOML");
    bad_model("name = \"p\"\nname = \"q\"\n", "m.toml:2:1: invalid TOML");
    bad_model("[system\n", "m.toml:1:8: invalid TOML");
    bad_model_bytes(
        b"name = \"a\xffb\"\n",
        "m.toml:1:10: the file is not valid UTF-8",
    );
    bad_model(
        &format!("name = \"p\"\ncolour = 1\n{HEAD}"),
        "m.toml:2:1: unknown field `colour`",
    );
    bad_model(
        &format!("name = \"p\"\n{HEAD}mass = 1\n"),
        "m.toml:5:1: unknown field `mass`",
    );
    bad_model(
        &format!("name = \"p\"\n{HEAD}[parameters]\nmass = 1\n"),
        "m.toml:6:1: unknown field `mass`",
    );
    bad_model("name = \"p\"\n", "missing field `coordinates`");
    bad_model(
        &format!("name = 5\n{HEAD}"),
        "m.toml:1:8: invalid type: integer `5`",
    );
    bad_model(
        "name = \"p\"\n[system]\nkind = \"cart_pendulum\"\nlinks = \"two\"\n",
        "m.toml:4:9: invalid type",
    );
    bad_model(
        "name = \"p\"\n[system]\nkind = \"cart_pendulum\"\nlinks = 0\n",
        "m.toml:4:9: links = 0 must be at least 1",
    );
    bad_model(
        "name = \"p\"\n[system]\nkind = \"cart_pendulum\"\nlinks = 10_000_000\n",
        "m.toml:4:9: links = 10000000 is beyond the hard limit",
    );
    bad_model(
        "name = \"p\"\n[system]\nkind = \"cart_pendulum\"\nlinks = 150\n",
        "raise it with --max-links 150",
    );
    bad_model(
        "name = \"p\"\n[system]\nkind = \"rocket\"\nlinks = 1\n",
        "m.toml:3:8: unknown system kind \"rocket\"",
    );
    bad_model(
        &format!("name = \"p\"\n{HEAD}[parameters]\nm = nan\n"),
        "m.toml:6:5: m = NaN must be positive and finite",
    );
    bad_model(
        &format!("name = \"p\"\n{HEAD}[parameters]\nm = -0.1\n"),
        "m = -0.1 must be positive",
    );
    bad_model(
        &format!("name = \"p\"\n{HEAD}[parameters]\nl = [0.5, -1]\n"),
        "m.toml:6:11: l1 = -1 must be positive",
    );
    bad_model(
        &format!("name = \"p\"\n{HEAD}[parameters]\ng = inf\n"),
        "g = inf must be finite",
    );
    bad_model(
        &format!("name = \"p\"\n{HEAD}[parameters]\nm = [1, 1]\n"),
        "m has 2 values but this model needs 3",
    );
    bad_model(
        &format!("name = \"p\"\n{HEAD}[controller]\nq = \"twos\"\n"),
        "not a known weight",
    );
    bad_model(
        &format!("name = \"p\"\n{HEAD}[controller]\nq = [[1]]\n"),
        "must be 6 × 6",
    );
    bad_model(
        &format!("name = \"p\"\n{HEAD}[controller]\nr = -1\n"),
        "controller.r = -1 must be positive",
    );
    bad_model(
        &format!("name = \"p\"\n{HEAD}[simulation]\nt_end = 0\n"),
        "t_end = 0 must be positive",
    );
    bad_model(
        &format!("name = \"p\"\n{HEAD}[simulation]\npoints = 1\n"),
        "points = 1 must be at least 2",
    );
    bad_model(
        &format!("name = \"p\"\n{HEAD}[simulation]\nq0 = [0]\n"),
        "q0 has 1 values but this model needs 3",
    );
}

#[test]
fn hostile_model_names_are_refused_and_nothing_is_written() {
    let hostile = [
        (
            "closing a string",
            "x\"; pub fn evil() {} const Y: &str = \"",
        ),
        ("opening a comment", "x /* "),
        ("a line comment", "x // "),
        ("a doc comment", "x\n//! evil"),
        ("an attribute", "#[no_mangle] x"),
        ("an inner attribute", "#![allow(unsafe_code)]"),
        ("a use", "x; use std::process; fn y"),
        ("std::process", "std::process::exit"),
        ("a macro call", "include!(\"/etc/passwd\")"),
        ("a path", "../../etc/x"),
        ("a keyword", "fn"),
        ("a 2024 keyword", "gen"),
        ("a reserved keyword", "abstract"),
        ("a raw identifier", "r#fn"),
        ("a leading digit", "5links"),
        ("underscore alone", "_"),
        ("empty", ""),
        ("a standard crate", "std"),
        ("Cyrillic a", "c\u{0430}rt_pendulum"),
        ("Greek omicron", "p\u{03bf}le"),
        ("fullwidth letters", "\u{ff43}\u{ff41}\u{ff52}\u{ff54}"),
        ("an accented letter", "caf\u{e9}"),
        ("right-to-left override", "cart\u{202e}_pendulum"),
        ("left-to-right isolate", "cart\u{2066}x\u{2069}"),
        ("zero-width space", "cart\u{200b}pendulum"),
        ("zero-width joiner", "cart\u{200d}pendulum"),
        ("byte order mark", "\u{feff}cart"),
        ("a NUL", "cart\u{0}"),
        ("an escape sequence", "cart\u{1b}[31m"),
        ("too long", &"a".repeat(65)),
    ];
    for (what, name) in hostile {
        let body = format!("name = {}\n{HEAD}", toml::Value::from(name));
        let files: &[(&str, &[u8])] = &[("m.toml", body.as_bytes())];
        for args in [
            &["m.toml", "-o", "out"][..],
            &["m.toml"],
            &["eom", "m.toml"],
            &["eval", "m.toml"],
        ] {
            let dir = Scratch::new("hostile");
            for (n, b) in files {
                std::fs::write(dir.path().join(n), b).unwrap();
            }
            let r = run_in(dir.path(), args, CASE_1);
            check_failure(&r, 2, "m.toml:1:8: name ", &format!("{what}: {args:?}"));
            assert_eq!(
                dir.listing(),
                vec!["m.toml".to_string()],
                "{what}: files were written"
            );
        }
    }
}

#[test]
fn a_panic_is_one_line_and_exit_code_1() {
    let dir = Scratch::new("panic");
    let out = std::process::Command::new(common::BIN)
        .args(["eom", "--links", "1"])
        .current_dir(dir.path())
        .env("PYDY_GEN_TEST_PANIC", "1")
        .env("RUST_BACKTRACE", "full")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty());
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.starts_with("pydy-gen: internal error: deliberate panic"),
        "{err}"
    );
    assert!(err.contains("this is a bug"), "{err}");
    assert!(
        !err.contains("panicked") && !err.contains("stack backtrace"),
        "{err}"
    );
}

#[test]
fn closed_stdout_is_not_an_error() {
    use std::process::{Command, Stdio};
    let mut child = Command::new(common::BIN)
        .args(["eom", "--links", "3"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the reader goes away at once, as with `| head -0`
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !err.contains("panicked") && !err.contains("internal error"),
        "{err}"
    );
    assert!(out.status.code() == Some(0), "{err}");
}
