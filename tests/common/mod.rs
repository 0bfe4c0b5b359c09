//! Helpers shared by the CLI tests: run the built `pydy-gen`, scratch directories, read its
//! JSON.
#![allow(dead_code)]

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The binary under test.
pub(crate) const BIN: &str = env!("CARGO_BIN_EXE_pydy-gen");

/// The outcome of one run.
#[derive(Debug)]
pub(crate) struct Run {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

/// Run `pydy-gen args…` in `cwd` with `stdin` piped in.
pub(crate) fn run_in(cwd: &Path, args: &[&str], stdin: &str) -> Run {
    let mut child = Command::new(BIN)
        .args(args)
        .current_dir(cwd)
        .env_remove("RUST_BACKTRACE")
        .env_remove("RUST_LIB_BACKTRACE")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn pydy-gen");
    {
        let mut sin = child.stdin.take().unwrap();
        // The child may exit before reading stdin (e.g. on a flag error): ignore EPIPE.
        let _ = sin.write_all(stdin.as_bytes());
    }
    let out = child.wait_with_output().expect("wait for pydy-gen");
    Run {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// Run in the repository root.
pub(crate) fn run(args: &[&str], stdin: &str) -> Run {
    run_in(Path::new(env!("CARGO_MANIFEST_DIR")), args, stdin)
}

static COUNTER: AtomicUsize = AtomicUsize::new(0);

/// A fresh, empty scratch directory (removed on drop).
pub(crate) struct Scratch(pub PathBuf);

impl Scratch {
    pub(crate) fn new(tag: &str) -> Scratch {
        let d = std::env::temp_dir().join(format!(
            "pydy-cli-{tag}-{}-{}",
            std::process::id(),
            COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        Scratch(d)
    }

    pub(crate) fn path(&self) -> &Path {
        &self.0
    }

    /// Every entry below the directory, recursively, as sorted relative paths.
    pub(crate) fn listing(&self) -> Vec<String> {
        fn walk(base: &Path, d: &Path, out: &mut Vec<String>) {
            for e in std::fs::read_dir(d).unwrap() {
                let p = e.unwrap().path();
                out.push(p.strip_prefix(base).unwrap().display().to_string());
                if p.is_dir() {
                    walk(base, &p, out);
                }
            }
        }
        let mut out = Vec::new();
        walk(&self.0, &self.0, &mut out);
        out.sort();
        out
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The cases of `tests/data/lqr_reference.json`. Python's `json` wrote one bare `NaN` (the
/// `tcur_max` diagnostic of the failed n = 6 run, which no test reads); JSON has no NaN, so
/// it becomes `null` first.
pub(crate) fn lqr_reference_cases() -> Vec<serde_json::Value> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/lqr_reference.json");
    let text = std::fs::read_to_string(path)
        .unwrap()
        .replace("NaN", "null");
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["cases"].as_array().unwrap().clone()
}

/// Sets `path`'s modification time to 2001-09-09 and returns it: a later rewrite of the file
/// changes it even on a file system with coarse timestamps, so "the mtime is unchanged" proves
/// the file was not rewritten (no sleeping, no race with the clock's granularity).
pub(crate) fn backdate(path: &std::path::Path) -> std::time::SystemTime {
    let old = std::time::UNIX_EPOCH + std::time::Duration::from_secs(1_000_000_000);
    std::fs::File::options()
        .write(true)
        .open(path)
        .and_then(|f| f.set_modified(old))
        .unwrap_or_else(|e| panic!("cannot set the mtime of {}: {e}", path.display()));
    old
}

/// A test that cannot run on this machine because `why` (a tool or file system is missing).
/// Under `CI=true` that is a failure: this panics with the reason. Locally it prints why the
/// test is skipped; the caller then returns.
pub(crate) fn skip_or_fail_under_ci(test: &str, why: &str) {
    if std::env::var("CI").as_deref() == Ok("true") {
        panic!("{test}: {why}; under CI=true a missing tool fails the run instead of skipping");
    }
    eprintln!("SKIPPED {test}: {why} (this would fail under CI=true)");
}

/// The seed's upright equilibrium `[q; u]` for `n` links, from its model's
/// `[operating_point]` (the model file is the one place that knows it).
#[allow(dead_code)]
pub(crate) fn seed_upright(n: usize) -> Vec<f64> {
    let op = pydy::codegen::systems::cart_pendulum::model(n).operating_point();
    op.q.into_iter().chain(op.u).collect()
}

/// The seed's initial state for `n` links from its model's `[simulation]`: the open loop's
/// (u = 1e-3) or the closed loop's (u = 1).
#[allow(dead_code)]
pub(crate) fn seed_start(n: usize, closed_loop: bool) -> Vec<f64> {
    pydy::codegen::systems::cart_pendulum::model(n).initial_state(closed_loop)
}

/// Words that only a panic or backtrace would print.
pub(crate) const PANIC_TEXT: [&str; 5] = [
    "panicked",
    "backtrace",
    "RUST_BACKTRACE",
    "thread '",
    "unwrap",
];

/// One failed run: exit `code`, nothing on stdout, one `pydy-gen: error: ` line on stderr
/// that contains `needle`, no panic text and no control characters.
pub(crate) fn check_failure(r: &Run, code: i32, needle: &str, what: &str) {
    assert_eq!(r.code, code, "{what}: exit code (stderr: {})", r.stderr);
    assert!(r.stdout.is_empty(), "{what}: wrote to stdout: {}", r.stdout);
    let lines: Vec<&str> = r.stderr.lines().collect();
    assert_eq!(
        lines.len(),
        1,
        "{what}: stderr is not one line: {:?}",
        r.stderr
    );
    assert!(r.stderr.ends_with('\n'), "{what}: {:?}", r.stderr);
    let line = lines[0];
    assert!(line.starts_with("pydy-gen: error: "), "{what}: {line}");
    assert!(
        line.contains(needle),
        "{what}: {line:?} does not mention {needle:?}"
    );
    for p in PANIC_TEXT {
        assert!(!line.contains(p), "{what}: panic text {p:?} in {line}");
    }
    // Nothing a terminal would interpret: printable ASCII and ordinary Unicode only.
    assert!(
        !line.chars().any(|c| c.is_control()
            || ('\u{202a}'..='\u{202e}').contains(&c)
            || ('\u{2066}'..='\u{2069}').contains(&c)
            || c == '\u{200b}'
            || c == '\u{feff}'),
        "{what}: control characters in {line:?}"
    );
}

/// Run in a scratch directory holding only `files`; check the failure and that nothing new
/// appeared there.
pub(crate) fn fails_with(
    args: &[&str],
    stdin: &str,
    files: &[(&str, &[u8])],
    code: i32,
    needle: &str,
) {
    let dir = Scratch::new("err");
    for (name, body) in files {
        std::fs::write(dir.path().join(name), body).unwrap();
    }
    let before = dir.listing();
    let r = run_in(dir.path(), args, stdin);
    check_failure(&r, code, needle, &format!("{args:?} <<< {stdin:?}"));
    assert_eq!(dir.listing(), before, "{args:?}: files were written");
}

/// `text` as JSON (a panic names the text).
pub(crate) fn json(text: &str) -> serde_json::Value {
    serde_json::from_str(text).unwrap_or_else(|e| panic!("{e}: {text}"))
}

/// Every number of a JSON number or (nested) array, in order.
pub(crate) fn flat(v: &serde_json::Value) -> Vec<f64> {
    match v {
        serde_json::Value::Array(a) => a.iter().flat_map(flat).collect(),
        serde_json::Value::Number(x) => vec![x.as_f64().unwrap()],
        _ => panic!("not a number or an array of numbers: {v}"),
    }
}

/// A JSON list of rows of numbers.
pub(crate) fn rows(v: &serde_json::Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap().iter().map(flat).collect()
}
