//! The generate route: `pydy-gen --links N [-o DIR] [--force]` and `pydy-gen MODEL.toml`.
//! A written crate builds from a separate client crate (offline, path dependency) and its
//! compiled functions agree with `pydy-gen eval` (the IR interpreter over the same programs).

mod common;

use common::{Scratch, run_in};
use std::path::Path;
use std::process::Command;

const FILES: [&str; 4] = [".pydy-gen", "Cargo.toml", "README.md", "src/lib.rs"];

fn assert_crate(dir: &Path, name: &str) {
    for f in FILES {
        assert!(dir.join(f).is_file(), "{} lacks {f}", dir.display());
    }
    let cargo = std::fs::read_to_string(dir.join("Cargo.toml")).unwrap();
    assert!(cargo.contains(&format!("name = \"{name}\"")), "{cargo}");
}

#[test]
fn links_writes_a_crate_named_after_the_model() {
    let s = Scratch::new("gen");
    let r = run_in(s.path(), &["--links", "2"], "");
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.is_empty(), "{}", r.stdout);
    assert!(
        r.stderr
            .starts_with("pydy-gen: wrote the crate cart_pendulum_2"),
        "{}",
        r.stderr
    );
    assert_crate(&s.path().join("cart_pendulum_2"), "cart_pendulum_2");

    // -o, a model file, --quiet
    let model = concat!(env!("CARGO_MANIFEST_DIR"), "/models/cart_pendulum_1.toml");
    let r = run_in(s.path(), &["-q", model, "-o", "out/m1"], "");
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stderr.is_empty(), "--quiet printed {}", r.stderr);
    assert_crate(&s.path().join("out/m1"), "cart_pendulum_1");
}

#[test]
fn rewriting_is_allowed_and_leaves_unchanged_files_alone() {
    let s = Scratch::new("regen");
    assert_eq!(run_in(s.path(), &["--links", "1", "-o", "c"], "").code, 0);
    let lib = s.path().join("c/src/lib.rs");
    let before = common::backdate(&lib);
    let r = run_in(s.path(), &["--links", "1", "-o", "c"], "");
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(std::fs::metadata(&lib).unwrap().modified().unwrap(), before);
    // A different model into the same (pydy-gen written) directory is fine too.
    let r = run_in(s.path(), &["--links", "2", "-o", "c"], "");
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_crate(&s.path().join("c"), "cart_pendulum_2");
    // No temporary files are left behind.
    let names: Vec<String> = std::fs::read_dir(s.path().join("c"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| !n.contains(".tmp")), "{names:?}");
}

#[test]
fn foreign_directories_are_refused_unless_forced() {
    let s = Scratch::new("foreign");
    std::fs::create_dir(s.path().join("mine")).unwrap();
    std::fs::write(s.path().join("mine/notes.txt"), "keep me").unwrap();
    let r = run_in(s.path(), &["--links", "1", "-o", "mine"], "");
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert_eq!(r.stderr.lines().count(), 1, "{}", r.stderr);
    assert!(
        r.stderr
            .contains("-o mine: exists and was not written by pydy-gen"),
        "{}",
        r.stderr
    );
    assert!(r.stderr.contains("--force"), "{}", r.stderr);
    assert_eq!(
        std::fs::read_dir(s.path().join("mine")).unwrap().count(),
        1,
        "files were written"
    );

    let r = run_in(s.path(), &["--links", "1", "-o", "mine", "--force"], "");
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_crate(&s.path().join("mine"), "cart_pendulum_1");
    assert_eq!(
        std::fs::read_to_string(s.path().join("mine/notes.txt")).unwrap(),
        "keep me"
    );

    // The default directory is checked the same way.
    std::fs::create_dir(s.path().join("cart_pendulum_3")).unwrap();
    std::fs::write(s.path().join("cart_pendulum_3/x"), "").unwrap();
    let r = run_in(s.path(), &["--links", "3"], "");
    assert_eq!(r.code, 2, "{}", r.stderr);

    // A file in the way is refused even with --force.
    std::fs::write(s.path().join("afile"), "data").unwrap();
    for extra in [&[][..], &["--force"]] {
        let mut args = vec!["--links", "1", "-o", "afile"];
        args.extend_from_slice(extra);
        let r = run_in(s.path(), &args, "");
        assert_eq!(r.code, 2, "{}", r.stderr);
        assert!(
            r.stderr.contains("is a file, not a directory"),
            "{}",
            r.stderr
        );
        assert_eq!(
            std::fs::read_to_string(s.path().join("afile")).unwrap(),
            "data"
        );
    }
}

#[test]
fn written_crate_builds_from_a_client_and_agrees_with_eval() {
    let s = Scratch::new("client");
    let r = run_in(
        s.path(),
        &["-q", "--links", "3", "-o", "cart_pendulum_3"],
        "",
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let client = s.path().join("client");
    std::fs::create_dir_all(client.join("src")).unwrap();
    std::fs::write(
        client.join("Cargo.toml"),
        "[package]\nname = \"client\"\nversion = \"0.1.0\"\nedition = \"2024\"\n\n\
         [dependencies]\ncart_pendulum_3 = { path = \"../cart_pendulum_3\" }\n\n[workspace]\n",
    )
    .unwrap();
    std::fs::write(
        client.join("src/main.rs"),
        r#"use cart_pendulum_3 as cp;
fn main() {
    let x = [0.1, 1.2, 1.4, 1.7, 0.3, -0.2, 0.5, 0.1];
    let p = cp::DEFAULT_PARAMETERS;
    let m = cp::mass_matrix_full(&x, &p);
    let xdot = cp::rhs(0.0, &x, &[0.25], &p);
    let jx = cp::forcing_full_jacobian_x(&x, &[0.25], 0.0, &p);
    let rows: Vec<String> = m.iter().map(|r| format!("{r:?}")).collect();
    let jrows: Vec<String> = jx.iter().map(|r| format!("{r:?}")).collect();
    println!("{{\"mass_matrix_full\": [{}], \"xdot\": {:?}, \"forcing_full_jacobian_x\": [{}]}}",
        rows.join(", "), xdot, jrows.join(", "));
}
"#,
    )
    .unwrap();
    let out = Command::new(env!("CARGO"))
        .args(["run", "--offline", "-q"])
        .current_dir(&client)
        .env("CARGO_TARGET_DIR", s.path().join("target"))
        .env_remove("RUSTFLAGS")
        .env_remove("CARGO_ENCODED_RUSTFLAGS")
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "client build failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let compiled: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();

    let input =
        r#"{"cases": [{"q": [0.1, 1.2, 1.4, 1.7], "u": [0.3, -0.2, 0.5, 0.1], "r": [0.25]}]}"#;
    let r = run_in(s.path(), &["eval", "--links", "3"], input);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let interpreted: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let case = &interpreted["cases"][0];
    for key in ["mass_matrix_full", "xdot", "forcing_full_jacobian_x"] {
        let a: Vec<f64> = common::flat(&compiled[key]);
        let b: Vec<f64> = common::flat(&case[key]);
        assert_eq!(a.len(), b.len(), "{key}");
        let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        for (x, y) in a.iter().zip(&b) {
            assert!(
                (x - y).abs() <= 1e-14 * scale,
                "{key}: compiled {x} vs interpreted {y}"
            );
        }
    }
}

/// An output directory that cannot be created (here under /sys, which refuses even root):
/// a runtime failure, exit 1, one line naming the directory.
#[test]
fn unwritable_output_is_a_one_line_runtime_error() {
    if !Path::new("/sys/kernel").is_dir() {
        common::skip_or_fail_under_ci(
            "unwritable_output_is_a_one_line_runtime_error",
            "no /sys here",
        );
        return;
    }
    let s = Scratch::new("unwritable");
    let r = run_in(s.path(), &["--links", "1", "-o", "/sys/pydy-gen-test"], "");
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert_eq!(r.stderr.lines().count(), 1, "{}", r.stderr);
    assert!(
        r.stderr
            .starts_with("pydy-gen: error: cannot write the crate to /sys/pydy-gen-test"),
        "{}",
        r.stderr
    );
    assert!(!r.stderr.contains("panicked"));
}

#[test]
fn stats_prints_counts_per_function_and_pass() {
    let s = Scratch::new("stats");
    let r = run_in(s.path(), &["stats", "--links", "2"], "");
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.starts_with("model cart_pendulum_2\n"),
        "{}",
        r.stdout
    );
    for f in [
        "mass_matrix:",
        "forcing_full:",
        "forcing_full_jacobian_x:",
        "rhs:",
        "cse",
    ] {
        assert!(r.stdout.contains(f), "stats lacks {f}:\n{}", r.stdout);
    }
    assert!(s.listing().is_empty(), "stats wrote files");
}
