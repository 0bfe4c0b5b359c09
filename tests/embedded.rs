//! The no_std target end to end: `examples/embedded/` (the generated `#![no_std]` crate
//! `cart_pendulum_2/` and the balance loop `balance/`, whose gain is
//! `pydy-gen lqr --rust`) is what pydy-gen writes today, builds offline with only `libm`
//! outside `core`, and balances the 2-link cart pendulum; its no_std numbers agree with the
//! std bundled model to 1e-14 relative. Bad input: `--no-std` has no std-only feature to
//! combine with on the CLI, and `lqr --rust` onto a directory is refused before any work.

mod common;

use common::{Scratch, run, run_in};
use std::path::Path;
use std::process::Command;

fn example() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/embedded"))
}

/// The checked-in generated files are exactly what pydy-gen writes now.
#[test]
fn checked_in_files_are_up_to_date() {
    let s = Scratch::new("embedded");
    let r = run_in(s.path(), &["--links", "2", "--no-std", "-o", "cp2"], "");
    assert_eq!(r.code, 0, "{}", r.stderr);
    let r = run_in(s.path(), &["lqr", "--links", "2", "--rust", "gain.rs"], "");
    assert_eq!(r.code, 0, "{}", r.stderr);
    let pairs = [
        ("cp2/src/lib.rs", "cart_pendulum_2/src/lib.rs"),
        ("cp2/Cargo.toml", "cart_pendulum_2/Cargo.toml"),
        ("gain.rs", "balance/src/gain.rs"),
    ];
    for (new, old) in pairs {
        let new = std::fs::read_to_string(s.path().join(new)).unwrap();
        let old = std::fs::read_to_string(example().join(old)).unwrap();
        assert!(
            new == old,
            "examples/embedded/{old} is stale: regenerate it (see examples/embedded/balance/Cargo.toml)"
        );
    }
    let lib = std::fs::read_to_string(example().join("cart_pendulum_2/src/lib.rs")).unwrap();
    assert!(lib.contains("#![no_std]") && lib.contains("libm::sincos"));
    assert!(!lib.contains("std::") || !lib.contains("::std::"));
}

fn parse(line: &str) -> Vec<f64> {
    serde_json::from_str(line.split_once(' ').unwrap().1).unwrap()
}

fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= tol * x.abs().max(y.abs()).max(1.0))
}

/// Build and run the balance loop (release, offline, its own workspace): it settles within
/// 1e-3 of upright over the last second of a 10 s run from a 0.1 rad tilt, its only
/// dependencies are the generated crate and libm, and its rhs and RK4 step equal the std
/// bundled model's to 1e-14 relative (libm's sin/cos may differ from the platform's by an
/// ulp; rhs entries are of order 1e3 and pass through a few dozen operations).
#[test]
fn the_no_std_loop_balances_and_agrees_with_std() {
    let dir = example().join("balance");
    let target = Path::new(env!("CARGO_TARGET_TMPDIR")).join("embedded");
    let out = Command::new(env!("CARGO"))
        .args(["run", "--release", "--offline", "-q"])
        .current_dir(&dir)
        .env("CARGO_TARGET_DIR", &target)
        .env("RUSTFLAGS", "-D warnings")
        .env_remove("CARGO_ENCODED_RUSTFLAGS")
        .output()
        .expect("cargo runs");
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        out.status.success(),
        "the balance loop failed:\n{text}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let line = |key: &str| -> &str {
        text.lines()
            .find(|l| l.starts_with(&format!("{key} ")))
            .unwrap_or_else(|| panic!("no {key} in\n{text}"))
    };
    assert_eq!(line("balanced"), "balanced true");
    let dev = parse(&format!(
        "d [{}]",
        line("final_deviation").split_once(' ').unwrap().1
    ));
    assert!(dev[0] < 1e-3, "{text}");
    let lock = std::fs::read_to_string(dir.join("Cargo.lock")).unwrap();
    let mut names: Vec<&str> = lock
        .lines()
        .filter_map(|l| l.strip_prefix("name = "))
        .collect();
    names.sort();
    assert_eq!(
        names,
        ["\"cart_pendulum_2\"", "\"embedded_balance\"", "\"libm\""]
    );
    // The same start and input through the std model.
    use pydy::models::cart_pendulum_2 as m;
    let mut x0 = [
        0.0,
        std::f64::consts::FRAC_PI_2,
        std::f64::consts::FRAC_PI_2,
        0.0,
        0.0,
        0.0,
    ];
    x0[1] += 0.1;
    x0[2] -= 0.05;
    let p = m::DEFAULT_PARAMETERS;
    // The input the no_std law computed is the runtime's law with `pydy-gen lqr`'s K.
    let r: [f64; 1] = parse(line("input")).try_into().unwrap();
    let lqr = run(&["lqr", "--links", "2"], "");
    let design: serde_json::Value = serde_json::from_str(&lqr.stdout).unwrap();
    let k: Vec<f64> = serde_json::from_value(design["K"][0].clone()).unwrap();
    let x_eq: Vec<f64> = serde_json::from_value(design["x_eq"].clone()).unwrap();
    let want_r = (0..6).fold(0.0, |s, j| s + k[j] * (x_eq[j] - x0[j]));
    assert_eq!(r[0], want_r, "same law, same summation order");
    let want = m::rhs(0.0, &x0, &r, &p);
    assert!(close(&parse(line("rhs")), &want, 1e-14), "{text}\n{want:?}");
    let mut x = x0;
    m::step_rk4(0.0, &mut x, &r, 1e-3, &p);
    assert!(close(&parse(line("step")), &x, 1e-14), "{text}\n{x:?}");
}

#[test]
fn lqr_rust_onto_a_directory_is_refused_before_work() {
    let s = Scratch::new("embedded-bad");
    std::fs::create_dir_all(s.path().join("dir.rs")).unwrap();
    let r = run_in(s.path(), &["lqr", "--links", "2", "--rust", "dir.rs"], "");
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(
        r.stderr.contains("--rust dir.rs: is a directory"),
        "{}",
        r.stderr
    );
    assert!(r.stdout.is_empty());
    let r = run(
        &["lqr", "--links", "2", "--rust", "/nonexistent-dir/gain.rs"],
        "",
    );
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(r.stderr.contains("does not exist"), "{}", r.stderr);
}
