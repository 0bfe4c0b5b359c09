//! Property/fuzz harness over `pydy-gen eval`'s JSON reader, through the real binary: arbitrary
//! bytes, byte-level mutations of a good input, and structurally valid inputs with hostile
//! numbers (zero and negative masses, huge values). Whatever stdin holds:
//!
//! * exit 0 with one JSON document on stdout whose every number is finite (no `null` standing
//!   for a NaN), or
//! * exit 2 (input error) or 1 (numerical fault: singular mass matrix, non-finite result) with
//!   exactly one line on stderr, `pydy-gen: error: …`, nothing on stdout, no panic text.
//!
//! CI runs 64 cases per property; `PROPTEST_CASES=N` raises it.

mod common;

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use std::io::Write;
use std::process::{Command, Stdio};

fn config(scale: u32) -> Config {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(64u32);
    Config {
        cases: cases.saturating_mul(scale),
        max_shrink_iters: 32,
        failure_persistence: None,
        ..Config::default()
    }
}

struct Outcome {
    code: i32,
    stdout: Vec<u8>,
    stderr: String,
}

fn eval(links: &str, stdin: &[u8]) -> Outcome {
    let mut child = Command::new(common::BIN)
        .args(["eval", "--links", links])
        .env_remove("RUST_BACKTRACE")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn pydy-gen");
    {
        let mut sin = child.stdin.take().unwrap();
        let _ = sin.write_all(stdin);
    }
    let out = child.wait_with_output().unwrap();
    Outcome {
        code: out.status.code().unwrap_or(-1),
        stdout: out.stdout,
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

fn all_numbers_finite(v: &serde_json::Value) -> bool {
    match v {
        serde_json::Value::Number(n) => n.as_f64().is_some_and(f64::is_finite),
        serde_json::Value::Array(a) => a.iter().all(all_numbers_finite),
        serde_json::Value::Object(o) => o.values().all(all_numbers_finite),
        // A NaN would have been written as null.
        serde_json::Value::Null => false,
        _ => true,
    }
}

fn check(input: &[u8], o: &Outcome) -> Result<(), TestCaseError> {
    let shown = String::from_utf8_lossy(input);
    match o.code {
        0 => {
            prop_assert!(o.stderr.is_empty(), "stderr on success: {}", o.stderr);
            let v: serde_json::Value = serde_json::from_slice(&o.stdout)
                .map_err(|e| TestCaseError::fail(format!("stdout is not JSON: {e}")))?;
            prop_assert!(v["cases"].is_array(), "{v}");
            prop_assert!(all_numbers_finite(&v), "non-finite output for {shown:?}");
        }
        1 | 2 => {
            prop_assert!(o.stdout.is_empty(), "stdout on error for {shown:?}");
            let lines: Vec<&str> = o.stderr.lines().collect();
            prop_assert_eq!(lines.len(), 1, "{:?} for {:?}", o.stderr, shown);
            let line = lines[0];
            prop_assert!(line.starts_with("pydy-gen: error: "), "{line}");
            for p in ["panicked", "internal error", "backtrace", "RUST_BACKTRACE"] {
                prop_assert!(!line.contains(p), "{line}");
            }
            prop_assert!(
                !line.chars().any(pydy::codegen::model::is_dangerous_char),
                "{line:?}"
            );
            if o.code == 2 {
                prop_assert!(
                    line.contains("stdin"),
                    "input error not naming stdin: {line}"
                );
            } else {
                prop_assert!(
                    line.contains("not finite") || line.contains("singular"),
                    "exit 1 not a numerical fault: {line}"
                );
            }
        }
        c => prop_assert!(false, "exit code {c} for {shown:?}: {}", o.stderr),
    }
    Ok(())
}

const SEED: &[u8] = br#"{"cases": [{"params": {"g": 9.81, "m0": 1, "l0": 0.5, "m1": 2}, "q": [0.0, 1.5], "u": [1e-3, -2], "r": [0.25], "t": 0.5}]}"#;

#[test]
fn arbitrary_bytes_on_stdin() {
    let mut runner = TestRunner::new(config(1));
    runner
        .run(&prop::collection::vec(any::<u8>(), 0..200), |bytes| {
            check(&bytes, &eval("1", &bytes))
        })
        .unwrap();
}

#[test]
fn mutated_json_on_stdin() {
    let alphabet: Vec<u8> =
        b"{}[]\":,.-+eE0123456789 \n\tnulltruefalse\\\xff\xc3\xa9qurtpmlg".to_vec();
    let edit = (
        0usize..SEED.len() + 1,
        0u8..3,
        prop::sample::select(alphabet),
    );
    let mut runner = TestRunner::new(config(1));
    runner
        .run(&prop::collection::vec(edit, 1..5), |edits| {
            let mut text = SEED.to_vec();
            for (pos, op, byte) in edits {
                let at = pos.min(text.len());
                match op {
                    0 if at < text.len() => {
                        text.remove(at);
                    }
                    1 if at < text.len() => text[at] = byte,
                    _ => text.insert(at, byte),
                }
            }
            check(&text, &eval("1", &text))
        })
        .unwrap();
}

fn number() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -10.0f64..10.0,
        1 => prop::sample::select(vec![0.0, -0.0, 1e-300, -1e-300, 1e300, -1e300, 1e154, f64::MAX]),
        1 => any::<f64>().prop_filter("JSON has no NaN or infinity", |x| x.is_finite()),
    ]
}

/// Well-formed cases for the 2-link model with hostile values: zero and negative masses and
/// lengths, huge gravity. The result is finite numbers or a one-line numerical error.
#[test]
fn well_formed_cases_with_hostile_values() {
    let names = ["g", "m0", "l0", "m1", "l1", "m2"];
    let case = (
        prop::collection::vec(prop::option::of(number()), 6),
        prop::collection::vec(number(), 3),
        prop::collection::vec(number(), 3),
        number(),
        number(),
    );
    let mut runner = TestRunner::new(config(1));
    runner
        .run(&prop::collection::vec(case, 1..3), |cases| {
            let cases: Vec<serde_json::Value> = cases
                .into_iter()
                .map(|(params, q, u, r, t)| {
                    let params: serde_json::Map<String, serde_json::Value> = names
                        .iter()
                        .zip(params)
                        .filter_map(|(n, v)| v.map(|v| (n.to_string(), v.into())))
                        .collect();
                    serde_json::json!({"params": params, "q": q, "u": u, "r": [r], "t": t})
                })
                .collect();
            let text = serde_json::to_vec(&serde_json::json!({ "cases": cases })).unwrap();
            let o = eval("2", &text);
            prop_assert!(o.code != 2, "well-formed input refused: {}", o.stderr);
            check(&text, &o)
        })
        .unwrap();
}

/// All masses zero (the mass matrix is singular): never NaN on stdout, a clear error naming
/// the rank.
#[test]
fn zero_masses_are_a_clear_error() {
    for links in ["1", "2", "3"] {
        let n: usize = links.parse().unwrap();
        let mut params = serde_json::Map::new();
        for i in 0..=n {
            params.insert(format!("m{i}"), 0.0.into());
        }
        let text = serde_json::to_vec(&serde_json::json!({"cases": [
            {"params": params, "q": vec![0.3; n + 1], "u": vec![0.1; n + 1]}
        ]}))
        .unwrap();
        let o = eval(links, &text);
        assert_eq!(o.code, 1, "{}", o.stderr);
        assert!(o.stdout.is_empty());
        assert!(
            o.stderr.contains("the mass matrix is singular")
                && o.stderr.contains(&format!("(rank 0 of {})", n + 1)),
            "{}",
            o.stderr
        );
        assert!(o.stderr.contains("cases[0]"), "{}", o.stderr);
    }
}

/// Hand-picked hostile inputs: deep nesting, a two-million-entry array, trailing documents,
/// NUL bytes, underflowing and huge numbers. Each is a one-line error or finite output.
#[test]
fn hostile_json_inputs() {
    let deep = format!(
        "{{\"cases\": {}{}}}",
        "[".repeat(100_000),
        "]".repeat(100_000)
    );
    let long = format!(
        "{{\"cases\": [{{\"q\": [{}], \"u\": [0, 0]}}]}}",
        vec!["0"; 2_000_000].join(",")
    );
    let deep_obj = format!(
        "{{\"cases\": [{{\"params\": {}1{}, \"q\": [0, 1], \"u\": [0, 0]}}]}}",
        "{\"g\": ".repeat(10_000),
        "}".repeat(10_000)
    );
    let cases: Vec<(&[u8], i32, &str)> = vec![
        (deep.as_bytes(), 2, "stdin:1:12"),
        (long.as_bytes(), 2, "q has 2000000 values, expected 2"),
        (deep_obj.as_bytes(), 2, "stdin:1:"),
        (b"\x00\x00", 2, "expected a JSON object"),
        (
            br#"{"cases": [{"q": [0, 1], "u": [0, 0]}]}garbage"#,
            2,
            "trailing characters",
        ),
        (
            br#"{"cases": [{"q": [0, 1], "u": [0, 0]}]}{"cases": []}"#,
            2,
            "trailing characters",
        ),
        (
            br#"{"cases": [{"q": [0, 1], "u": [0, 0], "params": {"g": 1e308, "m1": 1e308}}]}"#,
            1,
            "not finite",
        ),
        (
            br#"{"cases": [{"q": [-0, 1E-400], "u": [0.0e0, 1e0]}]}"#,
            0,
            "",
        ),
        (
            br#"{"cases": [{"q": [0, 1], "u": [0, 0], "t": -1e308}]}"#,
            0,
            "",
        ),
        (
            b"{\"cases\": [{\"q\": [0, 1], \"u\": [0, 0], \"\xff\": 1}]}",
            2,
            "stdin",
        ),
    ];
    for (input, code, needle) in cases {
        let o = eval("1", input);
        let shown = String::from_utf8_lossy(&input[..input.len().min(60)]).into_owned();
        assert_eq!(o.code, code, "{shown}: {}", o.stderr);
        assert!(o.stderr.contains(needle), "{shown}: {}", o.stderr);
        check(input, &o).unwrap();
    }
}
