//! The seed's models and the shorthand's files: what they read as, and the checks shared by
//! the shorthand's error tests ([`super::tests_shorthand`], [`super::tests_shorthand_values`]).

use super::*;
use crate::model::*;

pub(super) const GOOD: &str = r#"name = "cart_pendulum_2"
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

pub(super) const MINIMAL: &str = "name = \"p\"\n[system]\nkind = \"cart_pendulum\"\nlinks = 3\n";

/// Parse `text` expecting an error; check kind, position and that the message mentions
/// `needle`; and that the one-line `Display` carries `FILE:LINE:COL:`.
pub(super) fn expect(
    text: &str,
    kind: ModelErrorKind,
    line: usize,
    col: usize,
    needle: &str,
) -> ModelError {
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

pub(super) fn with_system(rest: &str) -> String {
    format!("{MINIMAL}{rest}")
}

#[test]
fn good_file_parses_with_every_field() {
    let m = Model::from_str(GOOD, "good.toml").unwrap();
    assert_eq!(m.name, "cart_pendulum_2");
    assert_eq!(links(&m), 2);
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
    let seed = model(3);
    assert_eq!(m.parameters(), seed.parameters());
    assert_eq!(m.parameters(), seed_parameters(3));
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
    let m = model(5);
    assert_eq!(m.name, "cart_pendulum_5");
    assert_eq!(m.parameters(), seed_parameters(5));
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
    assert_eq!(seed, model(5));
}
#[test]
fn validate_checks_models_built_in_code() {
    let mut m = model(2);
    m.name = "fn".into();
    assert_eq!(
        m.validate(&Limits::default()).unwrap_err().kind,
        ModelErrorKind::Identifier
    );
    let mut m = model(2);
    assert_eq!(
        m.set_parameter("m1", f64::NAN).unwrap_err().kind,
        ModelErrorKind::Value
    );
    let e = m.set_parameter("m1", -1.0).unwrap_err();
    assert_eq!(e.kind, ModelErrorKind::Value);
    assert!(e.message.contains("mass \"m1\" = -1"), "{e}");
    assert_eq!(
        m.parameters(),
        seed_parameters(2),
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
    // the link limit is the shorthand's, the model's limits are general sizes
    assert_eq!(
        links_problem(&Limits::default(), 500).unwrap().0,
        ModelErrorKind::Limit
    );
    let raised = Limits {
        shorthand_size: Some(500),
        ..Limits::default()
    };
    assert_eq!(links_problem(&raised, 500), None);
    let small = Limits {
        max_coordinates: 2,
        ..Limits::default()
    };
    let e = model(2).validate(&small).unwrap_err();
    assert_eq!(e.kind, ModelErrorKind::Limit);
    assert!(
        e.message.contains("3 coordinates are above the limit of 2"),
        "{e}"
    );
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
            !shown.chars().any(crate::model::is_dangerous_char),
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

#[test]
fn the_shorthand_expands_to_a_general_model() {
    for n in [0, 1, 2, 6] {
        let m = model(n);
        let text = m.to_toml_string();
        assert!(!text.contains("[system]"));
        let g = Model::from_str(&text, "x.toml").unwrap();
        assert_eq!(g.parameters(), m.parameters());
        assert_eq!(g.to_toml_string(), text);
        assert_eq!(g.initial_state(false), m.initial_state(false));
    }
    let m = model(3);
    assert_eq!(m.visual().boxes, [0]);
    assert_eq!(m.visual().view, Some(View::Xy));
}

/// The document built as data is the one the seed always had: `pydy-gen expand` of the
/// seed at 2 links and of [`GOOD`] (explicit masses, lengths, controller and starts), as
/// the previous text generator printed them (files written by that release's binary).
#[test]
fn the_document_is_the_seeds() {
    assert_eq!(
        model(2).to_toml_string(),
        include_str!("testdata/links_2.expanded.toml")
    );
    assert_eq!(
        Model::from_str(GOOD, "good.toml").unwrap().to_toml_string(),
        include_str!("testdata/good.expanded.toml")
    );
}
