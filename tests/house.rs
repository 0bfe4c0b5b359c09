//! The house rules of the source tree (issue 23), checked on the repository itself:
//!
//! * no Rust source file over [`MAX_FILE_LINES`] lines and no function over
//!   [`MAX_FN_LINES`] (generated crates under `examples/embedded/` excepted: their size is
//!   the model's);
//! * nothing references a path or document outside the repository (`../shared`, `/work/`,
//!   the design documents);
//! * the top-level modules of each crate import each other without a cycle (`crate::x`
//!   paths in the files of module `y` are the arrows `y → x`).
//!
//! Each check names every offender, so a failure says what to split or untangle.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

const MAX_FILE_LINES: usize = 500;
const MAX_FN_LINES: usize = 150;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Every file under `dir` (recursively) whose name ends in one of `exts`, skipping build
/// output, VCS data and generated crates.
fn files(dir: &Path, exts: &[&str], out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<_> = entries.flatten().map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        if p.is_dir() {
            if !matches!(
                name.as_str(),
                "target" | ".git" | "embedded" | "__pycache__"
            ) {
                files(&p, exts, out);
            }
        } else if exts.iter().any(|e| name.ends_with(e)) {
            out.push(p);
        }
    }
}

fn rust_sources() -> Vec<PathBuf> {
    let mut out = Vec::new();
    for d in [
        "src", "tests", "benches", "examples", "build.rs", "codegen", "runtime", "fsutil", "python",
    ] {
        let p = root().join(d);
        if p.is_file() {
            out.push(p);
        } else {
            files(&p, &[".rs"], &mut out);
        }
    }
    out
}

fn rel(p: &Path) -> String {
    p.strip_prefix(root()).unwrap().display().to_string()
}

/// Lengths of the functions in `text`: from a line that starts an `fn` item with a body to
/// the closing brace at the same indentation.
fn long_functions(text: &str) -> Vec<(usize, String, usize)> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    for (i, l) in lines.iter().enumerate() {
        let t = l.trim_start();
        let indent = l.len() - t.len();
        let t = t
            .trim_start_matches("pub(crate) ")
            .trim_start_matches("pub(super) ")
            .trim_start_matches("pub ")
            .trim_start_matches("const ")
            .trim_start_matches("async ")
            .trim_start_matches("unsafe ");
        let t = match t.strip_prefix("pub(in ") {
            Some(rest) => rest.split_once(") ").map_or(rest, |(_, r)| r),
            None => t,
        };
        if !t.starts_with("fn ") || l.trim_end().ends_with(';') {
            continue;
        }
        let close = " ".repeat(indent) + "}";
        if let Some(j) = (i + 1..lines.len()).find(|&j| lines[j].trim_end() == close) {
            if j - i > MAX_FN_LINES {
                let name = t[3..].split(['(', '<']).next().unwrap_or("").to_string();
                out.push((i + 1, name, j - i));
            }
        }
    }
    out
}

/// Proves no Rust file is over 500 lines and no function over 150.
#[test]
fn files_and_functions_are_small() {
    let mut big = Vec::new();
    for p in rust_sources() {
        let text = std::fs::read_to_string(&p).unwrap();
        let n = text.lines().count();
        if n > MAX_FILE_LINES {
            big.push(format!("{}: {n} lines", rel(&p)));
        }
        for (line, name, len) in long_functions(&text) {
            big.push(format!("{}:{line}: fn {name} is {len} lines", rel(&p)));
        }
    }
    assert!(
        big.is_empty(),
        "over {MAX_FILE_LINES} lines a file or {MAX_FN_LINES} a function:\n{}",
        big.join("\n")
    );
}

/// Proves the repository stands alone: no file names a path outside it.
#[test]
fn nothing_references_a_path_outside_the_repository() {
    let mut all = Vec::new();
    let exts = [
        ".rs", ".md", ".toml", ".py", ".sh", ".json", ".js", ".yml", ".txt", ".cpp", ".c", ".h",
    ];
    files(&root(), &exts, &mut all);
    files(&root().join(".ci"), &[""], &mut all);
    let this = root().join("tests/house.rs");
    // the design documents live outside the repository: users have docs/model-format.md
    let needles = ["../shared", "/work/", "DESIGN.md", "MODEL_FORMAT.md"];
    let mut found = Vec::new();
    for p in all.iter().filter(|p| **p != this) {
        let Ok(text) = std::fs::read_to_string(p) else {
            continue;
        };
        for (i, l) in text.lines().enumerate() {
            if needles.iter().any(|n| l.contains(n)) {
                found.push(format!("{}:{}: {}", rel(p), i + 1, l.trim()));
            }
        }
    }
    assert!(
        found.is_empty(),
        "paths outside the repository:\n{}",
        found.join("\n")
    );
}

/// The arrows between the top-level modules of the crate rooted at `src`.
fn module_graph(src: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let mut rs = Vec::new();
    files(src, &[".rs"], &mut rs);
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for p in rs {
        let r = p.strip_prefix(src).unwrap().to_string_lossy().to_string();
        let top = r
            .split('/')
            .next()
            .unwrap()
            .trim_end_matches(".rs")
            .to_string();
        if top == "lib" || top == "main" || top == "bin" {
            continue;
        }
        let text = std::fs::read_to_string(&p).unwrap();
        let deps = graph.entry(top.clone()).or_default();
        for line in text.lines() {
            let code = line.split("//").next().unwrap();
            for (k, _) in code.match_indices("crate::") {
                let before = code[..k].chars().last();
                if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
                    continue; // `pydy_codegen::…`, not `crate::`
                }
                let m: String = code[k + 7..]
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                if !m.is_empty() && m != top {
                    deps.insert(m);
                }
            }
        }
    }
    graph
}

/// A cycle in `graph`, if there is one (depth-first search).
fn cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        g: &BTreeMap<String, BTreeSet<String>>,
        v: &str,
        state: &mut BTreeMap<String, u8>,
        path: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(v.to_string(), 1);
        path.push(v.to_string());
        for w in g.get(v).into_iter().flatten() {
            match state.get(w.as_str()) {
                Some(1) => {
                    let at = path.iter().position(|p| p == w).unwrap();
                    let mut c = path[at..].to_vec();
                    c.push(w.clone());
                    return Some(c);
                }
                Some(_) => {}
                None => {
                    if let Some(c) = visit(g, w, state, path) {
                        return Some(c);
                    }
                }
            }
        }
        path.pop();
        state.insert(v.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for v in graph.keys() {
        if !state.contains_key(v) {
            if let Some(c) = visit(graph, v, &mut state, &mut Vec::new()) {
                return Some(c);
            }
        }
    }
    None
}

/// Proves the top-level modules of each crate form a DAG (the pipeline reads one way).
#[test]
fn top_level_modules_import_without_cycles() {
    let mut cycles = Vec::new();
    for src in ["codegen/src", "runtime/src", "src", "fsutil/src"] {
        let g = module_graph(&root().join(src));
        if let Some(c) = cycle(&g) {
            cycles.push(format!("{src}: {}", c.join(" -> ")));
        }
    }
    assert!(cycles.is_empty(), "import cycles:\n{}", cycles.join("\n"));
}

/// Proves the checks themselves can fail: a cycle is found, a long function is measured.
#[test]
fn the_checks_find_what_they_look_for() {
    let mut g = BTreeMap::new();
    g.insert("a".to_string(), BTreeSet::from(["b".to_string()]));
    g.insert("b".to_string(), BTreeSet::from(["a".to_string()]));
    assert_eq!(cycle(&g).unwrap(), ["a", "b", "a"]);
    g.insert("b".to_string(), BTreeSet::new());
    assert!(cycle(&g).is_none());
    let body = "    x += 1;\n".repeat(MAX_FN_LINES);
    let text = format!("pub(crate) fn long() {{\n{body}}}\nfn short() {{\n}}\n");
    assert_eq!(
        long_functions(&text),
        [(1, "long".to_string(), MAX_FN_LINES + 1)]
    );
}
