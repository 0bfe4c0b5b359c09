//! A set `ang_vel` that is not the rate of its frame's orientation is reported, once, naming
//! the frame and the place (`docs/model-format.md`), and nothing else is: every other
//! shipped model sets its angular velocities consistently with its orientations (the
//! rolling discs, the bicycle, the four-bar, the cart on the incline), so a warning there
//! would be false. The test fails if the check misses the slip of `gimbal_rate_slip` or
//! flags any other model.

use pydy_codegen::model::{Model, ModelWarning};
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Every model file we ship or test with.
fn model_files() -> Vec<PathBuf> {
    let mut out = Vec::new();
    for dir in ["models", "tests/data/models", "tests/data/shared_examples"] {
        let Ok(rd) = std::fs::read_dir(root().join(dir)) else {
            continue;
        };
        for e in rd {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "toml") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

#[test]
fn only_the_slipped_gimbal_warns_and_names_its_frame() {
    let files = model_files();
    assert!(files.len() >= 20, "{files:?}");
    let mut seen = Vec::new();
    for f in &files {
        let m = Model::from_file(f).unwrap_or_else(|e| panic!("{e}"));
        let stem = f.file_stem().unwrap().to_str().unwrap();
        let w = m.warnings();
        if stem == "gimbal_rate_slip" {
            assert_eq!(w.len(), 1, "{w:?}");
            let ModelWarning::AngVelNotOrientationRate {
                frame, index, line, ..
            } = &w[0]
            else {
                panic!("{w:?}");
            };
            assert_eq!((frame.as_str(), *index), ("B", 0));
            let text = std::fs::read_to_string(f).unwrap();
            let at = text.lines().nth(line - 1).unwrap();
            assert!(at.starts_with("ang_vel ="), "{at}");
            let msg = w[0].to_string();
            assert!(
                msg.contains("gimbal_rate_slip.toml:") && msg.contains("\"B\""),
                "{msg}"
            );
            assert!(!msg.contains('\n'), "{msg}");
            seen.push(stem.to_string());
        } else {
            assert!(w.is_empty(), "{stem}: {w:?}");
        }
    }
    assert_eq!(seen, ["gimbal_rate_slip"]);
}

/// The seed's shorthand (`--links`), written out with a set `ang_vel` per link, warns for
/// no link.
#[test]
fn the_seed_does_not_warn() {
    for n in [1, 5, 20] {
        assert!(
            pydy_codegen::systems::cart_pendulum::model(n)
                .warnings()
                .is_empty(),
            "n = {n}"
        );
    }
}
