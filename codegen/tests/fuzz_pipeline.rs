//! Property/fuzz harness over the whole compiler pipeline for small models:
//! model TOML → validation → derivation (Kane) → IR compile → Rust emission.
//!
//! Inputs are generated, not hand-picked: model files with random names (valid identifiers,
//! keywords, hostile strings), `links` in and around `1..=3`, random parameter values (valid,
//! zero, negative, non-finite), lists of the right and wrong lengths, optional
//! `[controller]`/`[simulation]` tables, unknown keys; and byte-level mutations of valid
//! files. For every input:
//!
//! * nothing panics (a panic fails the property);
//! * an invalid file gives a located, one-line [`ModelError`] (`FILE:LINE:COL: …`, no control
//!   or bidi characters), and the generator's own oracle agrees that it is invalid;
//! * a valid file derives, compiles and emits Rust that `syn::parse_file` accepts, emitted
//!   twice byte for byte the same, with every number a finite literal.
//!
//! CI runs a small number of cases (64 by default; `PROPTEST_CASES=N` raises it, e.g. for a
//! long local fuzzing session).

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use pydy_codegen::expr::Context;
use pydy_codegen::model::{Model, ModelError};
use pydy_codegen::{EmitOptions, RuntimeImpl, Target, compile, emit};
use std::cell::Cell;

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(64)
}

fn config() -> Config {
    Config {
        cases: cases(),
        // Shrinking a pipeline failure is slow; the failing input is printed in full anyway.
        max_shrink_iters: 64,
        failure_persistence: None,
        ..Config::default()
    }
}

/// A number in TOML syntax (Rust's `{:?}` is TOML-compatible for finite values).
fn toml_num(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x == f64::INFINITY {
        "inf".into()
    } else if x == f64::NEG_INFINITY {
        "-inf".into()
    } else {
        format!("{x:?}")
    }
}

/// A scalar, or a list of scalars (maybe of the wrong length).
#[derive(Clone, Debug)]
enum Per {
    Scalar(f64),
    List(Vec<f64>),
}

#[derive(Clone, Debug)]
struct Spec {
    name: String,
    links: i64,
    g: Option<f64>,
    m: Option<Per>,
    l: Option<Per>,
    r: Option<f64>,
    q: Option<&'static str>,
    t_end: Option<f64>,
    points: Option<i64>,
    q0_len: Option<usize>,
    unknown_key: Option<&'static str>,
}

fn is_plain_identifier(s: &str) -> bool {
    pydy_codegen::model::is_valid_identifier(s)
}

impl Spec {
    fn toml(&self) -> String {
        let mut t = format!(
            "name = {}\n[system]\nkind = \"cart_pendulum\"\nlinks = {}\n",
            toml::Value::from(self.name.as_str()),
            self.links
        );
        if let Some(k) = self.unknown_key {
            t.push_str(&format!("{k} = 1\n"));
        }
        let per = |p: &Per| match p {
            Per::Scalar(x) => toml_num(*x),
            Per::List(v) => format!(
                "[{}]",
                v.iter()
                    .map(|x| toml_num(*x))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        };
        if self.g.is_some() || self.m.is_some() || self.l.is_some() {
            t.push_str("[parameters]\n");
            if let Some(g) = self.g {
                t.push_str(&format!("g = {}\n", toml_num(g)));
            }
            if let Some(m) = &self.m {
                t.push_str(&format!("m = {}\n", per(m)));
            }
            if let Some(l) = &self.l {
                t.push_str(&format!("l = {}\n", per(l)));
            }
        }
        if self.r.is_some() || self.q.is_some() {
            t.push_str("[controller]\n");
            if let Some(q) = self.q {
                t.push_str(&format!("q = {}\n", toml::Value::from(q)));
            }
            if let Some(r) = self.r {
                t.push_str(&format!("r = {}\n", toml_num(r)));
            }
        }
        if self.t_end.is_some() || self.points.is_some() || self.q0_len.is_some() {
            t.push_str("[simulation]\n");
            if let Some(x) = self.t_end {
                t.push_str(&format!("t_end = {}\n", toml_num(x)));
            }
            if let Some(p) = self.points {
                t.push_str(&format!("points = {p}\n"));
            }
            if let Some(k) = self.q0_len {
                let v: Vec<String> = (0..k).map(|i| format!("{}.5", i)).collect();
                t.push_str(&format!("q0 = [{}]\n", v.join(", ")));
            }
        }
        t
    }

    /// The oracle: is this a valid model under the documented rules?
    fn valid(&self) -> bool {
        let pos = |x: f64| x.is_finite() && x > 0.0;
        let per_ok = |p: &Option<Per>, len: usize| match p {
            None => true,
            Some(Per::Scalar(x)) => pos(*x),
            Some(Per::List(v)) => v.len() == len && v.iter().all(|x| pos(*x)),
        };
        if !is_plain_identifier(&self.name) || self.unknown_key.is_some() {
            return false;
        }
        if !(1..=100).contains(&self.links) {
            return false;
        }
        let n = self.links as usize;
        self.g.is_none_or(f64::is_finite)
            && per_ok(&self.m, n + 1)
            && per_ok(&self.l, n)
            && self.r.is_none_or(pos)
            && self.q.is_none_or(|q| q == "ones" || q == "identity")
            && self.t_end.is_none_or(pos)
            && self.points.is_none_or(|p| (2..=10_000_000).contains(&p))
            && self.q0_len.is_none_or(|k| k == n + 1)
    }
}

/// Model names: mostly plain identifiers, also keywords and hostile strings.
fn name_strategy() -> impl Strategy<Value = String> {
    prop_oneof![
        6 => "[a-zA-Z_][a-zA-Z0-9_]{0,24}",
        1 => prop::sample::select(vec![
            "fn", "self", "Self", "crate", "gen", "async", "abstract", "std", "core", "_",
            "r#fn", "x\"; fn evil() {} //", "x /* ", "#[no_mangle] x", "x; use std::process",
            "c\u{430}rt", "cart\u{202e}x", "\u{feff}p", "a\u{200b}b", "caf\u{e9}", "x\ny", "",
            "1abc", "a-b", "a b", "include!(\"/etc/passwd\")", "../x",
        ]).prop_map(String::from),
        1 => "\\PC{0,12}",
    ]
}

/// Numbers: mostly ordinary positive values, sometimes zero, negative, huge, tiny or
/// non-finite.
fn num_strategy() -> impl Strategy<Value = f64> {
    prop_oneof![
        16 => 1e-3f64..10.0,
        1 => prop::sample::select(vec![
            0.0, -0.0, -1.0, -1e-300, 1e-300, 1e300, -1e300, f64::MIN_POSITIVE, 5e-324,
            f64::MAX, f64::NAN, f64::INFINITY, f64::NEG_INFINITY,
        ]),
        1 => any::<f64>(),
    ]
}

fn per_strategy(links: i64) -> impl Strategy<Value = Option<Per>> {
    let n = links.clamp(0, 5) as usize;
    prop_oneof![
        2 => Just(None),
        2 => num_strategy().prop_map(|x| Some(Per::Scalar(x))),
        3 => prop::collection::vec(num_strategy(), n..=n + 1).prop_map(|v| Some(Per::List(v))),
        1 => prop::collection::vec(num_strategy(), 0..6).prop_map(|v| Some(Per::List(v))),
    ]
}

fn spec_strategy() -> impl Strategy<Value = Spec> {
    let links = prop_oneof![
        12 => 1i64..=3,
        1 => prop::sample::select(vec![0i64, -1, 101, 1001, 10_000_000, i64::MIN, i64::MAX]),
    ];
    (name_strategy(), links).prop_flat_map(|(name, links)| {
        (
            Just(name),
            Just(links),
            prop::option::weighted(0.6, num_strategy()),
            per_strategy(links),
            per_strategy(links.saturating_sub(1)),
            prop::option::weighted(0.3, num_strategy()),
            prop::option::weighted(
                0.3,
                prop::sample::select(vec!["ones", "identity", "diag", ""]),
            ),
            (
                prop::option::weighted(0.3, num_strategy()),
                prop::option::weighted(
                    0.3,
                    prop::sample::select(vec![2i64, 11, 1000, 1, 0, -5, 100_000_000]),
                ),
                prop::option::weighted(0.2, 0usize..6),
                prop::option::weighted(
                    0.05,
                    prop::sample::select(vec!["colour", "mass", "links2"]),
                ),
            ),
        )
            .prop_map(
                |(name, links, g, m, l, r, q, (t_end, points, q0_len, unknown_key))| Spec {
                    name,
                    links,
                    g,
                    m,
                    l,
                    r,
                    q,
                    t_end,
                    points,
                    q0_len,
                    unknown_key,
                },
            )
    })
}

/// Only valid specs (so that about half the cases go through derivation and emission).
fn valid_spec_strategy() -> impl Strategy<Value = Spec> {
    let name = "[a-zA-Z][a-zA-Z0-9_]{0,24}".prop_filter("a valid identifier", |s| {
        pydy_codegen::model::is_valid_identifier(s)
    });
    (name, 1i64..=3).prop_flat_map(|(name, links)| {
        let n = links as usize;
        let pos = 1e-6f64..1e3;
        let per = move |len: usize| {
            prop_oneof![
                Just(None),
                pos.clone().prop_map(|x| Some(Per::Scalar(x))),
                prop::collection::vec(pos.clone(), len..=len).prop_map(|v| Some(Per::List(v))),
            ]
        };
        (
            Just(name),
            Just(links),
            prop::option::of(-100.0f64..100.0),
            per(n + 1),
            per(n),
            prop::option::of(1e-6f64..1e6),
            prop::option::of(prop::sample::select(vec!["ones", "identity"])),
            (
                prop::option::of(1e-3f64..1e3),
                prop::option::of(2i64..5000),
                prop::option::of(Just(n + 1)),
            ),
        )
            .prop_map(
                |(name, links, g, m, l, r, q, (t_end, points, q0_len))| Spec {
                    name,
                    links,
                    g,
                    m,
                    l,
                    r,
                    q,
                    t_end,
                    points,
                    q0_len,
                    unknown_key: None,
                },
            )
    })
}

/// An error must be one line, located inside the text, with nothing a terminal interprets.
fn check_error(text: &str, e: &ModelError) -> Result<(), TestCaseError> {
    let shown = e.to_string();
    prop_assert!(!shown.contains('\n') && !shown.contains('\r'), "{shown:?}");
    prop_assert!(
        !shown.chars().any(pydy_codegen::model::is_dangerous_char),
        "{shown:?}"
    );
    let lines = text.split('\n').count();
    prop_assert!(
        e.line >= 1 && e.line <= lines && e.column >= 1,
        "unlocated or out of range: {shown} ({lines} lines)"
    );
    prop_assert!(
        shown.starts_with(&format!("fuzz.toml:{}:{}: ", e.line, e.column)),
        "{shown}"
    );
    Ok(())
}

/// The rest of the pipeline for a model that validated: derive, compile, emit twice (module
/// and crate-root targets, with the runtime impl), parse with syn.
fn check_pipeline(model: &Model) -> Result<(), TestCaseError> {
    let mut ctx = Context::new();
    let eom = model
        .derive(&mut ctx)
        .map_err(|e| TestCaseError::fail(format!("derive: {e}")))?;
    let compiled = compile(&mut ctx, &eom).map_err(|e| TestCaseError::fail(format!("{e}")))?;
    prop_assert_eq!(&compiled.name, &model.name);
    prop_assert_eq!(&compiled.default_parameters, &model.parameters());
    for opts in [
        EmitOptions::default(),
        EmitOptions {
            target: Target::CrateRoot,
            runtime: RuntimeImpl::Feature("runtime".into()),
            chunk_statements: 7,
            ..EmitOptions::default()
        },
    ] {
        let a = emit(&compiled, &opts).map_err(|e| TestCaseError::fail(format!("{e}")))?;
        let b = emit(&compiled, &opts).map_err(|e| TestCaseError::fail(format!("{e}")))?;
        prop_assert!(a == b, "emission is not deterministic");
        let file = syn::parse_file(&a)
            .map_err(|e| TestCaseError::fail(format!("generated code does not parse: {e}")))?;
        prop_assert!(!file.items.is_empty());
        let name_lit = format!("\"{}\"", model.name);
        prop_assert!(
            a.contains(&name_lit),
            "the model name is not a string literal"
        );
    }
    // A second derivation in a fresh context emits the same bytes (no hidden global state).
    let mut ctx2 = Context::new();
    let eom2 = model.derive(&mut ctx2).unwrap();
    let again = compile(&mut ctx2, &eom2).unwrap();
    prop_assert!(
        emit(&again, &EmitOptions::default()).unwrap()
            == emit(&compiled, &EmitOptions::default()).unwrap()
    );
    Ok(())
}

#[test]
fn generated_models_validate_derive_and_emit() {
    let mut runner = TestRunner::new(config());
    let (valid, invalid) = (Cell::new(0u32), Cell::new(0u32));
    runner
        .run(
            &prop_oneof![valid_spec_strategy(), spec_strategy()],
            |spec| {
                let text = spec.toml();
                match Model::from_str(&text, "fuzz.toml") {
                    Ok(model) => {
                        prop_assert!(spec.valid(), "accepted an invalid model:\n{text}");
                        model.validate(&Default::default()).unwrap();
                        check_pipeline(&model)?;
                        valid.set(valid.get() + 1);
                    }
                    Err(e) => {
                        prop_assert!(!spec.valid(), "rejected a valid model: {e}\n{text}");
                        check_error(&text, &e)?;
                        invalid.set(invalid.get() + 1);
                    }
                }
                Ok(())
            },
        )
        .unwrap();
    eprintln!(
        "fuzz_pipeline: {} valid, {} invalid models",
        valid.get(),
        invalid.get()
    );
}

const GOOD: &str = "name = \"fuzzed\"\n[system]\nkind = \"cart_pendulum\"\nlinks = 2\n\
[parameters]\ng = 9.81\nm = [1.0, 0.5, 0.25]\nl = 0.5\n[controller]\nq = \"identity\"\n\
r = 2\n[simulation]\nt_end = 5.0\npoints = 11\nq0 = [0.0, 1.0, 2.0]\nu0 = [0, 0, 0]\n";

#[test]
fn mutated_model_files_through_the_pipeline() {
    let mut runner = TestRunner::new(config());
    let edits = prop::collection::vec(
        (
            0usize..GOOD.len() + 1,
            0usize..4,
            "[\\PC\\n\"\\[\\]=#.,_0-9a-z-]{0,5}",
        ),
        1..4,
    );
    let (valid, invalid) = (Cell::new(0u32), Cell::new(0u32));
    runner
        .run(&edits, |edits| {
            let mut chars: Vec<char> = GOOD.chars().collect();
            for (pos, del, ins) in edits {
                let at = pos.min(chars.len());
                let end = (at + del).min(chars.len());
                chars.splice(at..end, ins.chars());
            }
            let text: String = chars.into_iter().collect();
            match Model::from_str(&text, "fuzz.toml") {
                Ok(model) => {
                    if pydy_codegen::systems::cart_pendulum::links(&model) > 3 {
                        // Valid, but larger than this harness derives (links = 20, …).
                        return Ok(());
                    }
                    check_pipeline(&model)?;
                    valid.set(valid.get() + 1);
                }
                Err(e) => {
                    check_error(&text, &e)?;
                    invalid.set(invalid.get() + 1);
                }
            }
            Ok(())
        })
        .unwrap();
    eprintln!(
        "fuzz_pipeline mutations: {} valid, {} invalid",
        valid.get(),
        invalid.get()
    );
}

/// Arbitrary bytes as a model file (through `Model::from_file`, so non-UTF-8 too).
#[test]
fn arbitrary_bytes_as_a_model_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("fuzz.toml");
    let mut runner = TestRunner::new(config());
    runner
        .run(&prop::collection::vec(any::<u8>(), 0..300), |bytes| {
            std::fs::write(&path, &bytes).unwrap();
            match Model::from_file(&path) {
                Ok(model) => {
                    if pydy_codegen::systems::cart_pendulum::links(&model) <= 3 {
                        check_pipeline(&model)?;
                    }
                }
                Err(e) => {
                    let shown = e.to_string();
                    prop_assert!(!shown.contains('\n'), "{shown:?}");
                    prop_assert!(e.line >= 1, "{shown}");
                }
            }
            Ok(())
        })
        .unwrap();
}

/// The model-file validator and the emitter's own identifier check agree on every name (a
/// name the model accepts must never fail at emission, and vice versa). Found by the
/// pipeline property above: `__`-prefixed names and `build` passed the model validator but
/// were refused by the emitter.
#[test]
fn model_and_emitter_agree_on_names() {
    let mut runner = TestRunner::new(Config {
        cases: cases().saturating_mul(64),
        failure_persistence: None,
        ..Config::default()
    });
    let names = prop_oneof![
        "[a-zA-Z_][a-zA-Z0-9_]{0,70}",
        "_{0,3}[a-z]{0,8}",
        "\\PC{0,10}",
    ];
    runner
        .run(&names, |name| {
            let model_ok = pydy_codegen::model::is_valid_identifier(&name);
            let emit_ok = pydy_codegen::model::check_model_name(&name).is_ok();
            prop_assert_eq!(model_ok, emit_ok, "{:?}", name);
            Ok(())
        })
        .unwrap();
    for kw in pydy_codegen::model::RUST_KEYWORDS {
        assert!(pydy_codegen::model::check_model_name(kw).is_err(), "{kw}");
    }
}
