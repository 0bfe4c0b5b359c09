//! I/O faults through the CLI: an output path under a regular file (ENOTDIR), outputs into
//! `/proc` and `/sys` (which refuse even root), and a regeneration whose rename cannot happen
//! (a file of the crate replaced by a non-empty directory). Each ends with one line on stderr
//! naming the path, exit 1 (runtime failure) or 2 (a path the user gave that is wrong before any
//! work), nothing half written, no temporary files left behind, the old content intact.
//! (Foreign directories and `-o FILE` are covered in `cli_generate.rs`.)

mod common;

use common::{Run, Scratch, run_in};
use std::path::Path;

fn one_line(r: &Run, code: i32, needles: &[&str], what: &str) {
    assert_eq!(r.code, code, "{what}: {}", r.stderr);
    assert_eq!(r.stderr.lines().count(), 1, "{what}: {:?}", r.stderr);
    assert!(
        r.stderr.starts_with("pydy-gen: error: "),
        "{what}: {}",
        r.stderr
    );
    for n in needles {
        assert!(r.stderr.contains(n), "{what}: {:?} lacks {n:?}", r.stderr);
    }
    for p in ["panicked", "backtrace", "internal error"] {
        assert!(!r.stderr.contains(p), "{what}: {}", r.stderr);
    }
}

/// No `.NAME.tmp.*` (fsutil) or `.NAME.tmp-*` (write) leftovers anywhere below `dir`.
fn no_temp_files(dir: &Path) {
    for e in std::fs::read_dir(dir).unwrap() {
        let e = e.unwrap();
        let name = e.file_name().to_string_lossy().into_owned();
        assert!(
            !(name.starts_with('.') && name.contains(".tmp")),
            "temporary file left: {}",
            e.path().display()
        );
        if e.path().is_dir() {
            no_temp_files(&e.path());
        }
    }
}

const SIM: [&str; 6] = ["simulate", "--links", "1", "--points", "3", "--t-end"];

fn simulate_to(s: &Scratch, flag: &str, path: &str) -> Run {
    let mut args = SIM.to_vec();
    args.extend(["0.1", flag, path]);
    run_in(s.path(), &args, "")
}

#[test]
fn output_under_a_regular_file() {
    let s = Scratch::new("enotdir");
    std::fs::write(s.path().join("afile"), "data").unwrap();
    let r = run_in(s.path(), &["--links", "1", "-o", "afile/sub"], "");
    one_line(&r, 1, &["afile/sub", "Not a directory"], "-o afile/sub");
    for flag in ["--json", "--csv", "--plot", "--html"] {
        let ext = match flag {
            "--plot" => "svg",
            "--html" => "html",
            f => &f[2..],
        };
        let path = format!("afile/x.{ext}");
        let r = simulate_to(&s, flag, &path);
        // Refused before any work, as an input error naming the flag and the path.
        one_line(&r, 2, &[flag, &path, "afile"], flag);
    }
    let r = run_in(
        s.path(),
        &["report", "--links", "1", "--output", "afile/rep"],
        "",
    );
    one_line(&r, 1, &["afile/rep", "Not a directory"], "report");
    let r = run_in(s.path(), &["eom", "afile/m.toml"], "");
    one_line(&r, 2, &["afile/m.toml", "Not a directory"], "eom");
    assert_eq!(
        std::fs::read_to_string(s.path().join("afile")).unwrap(),
        "data"
    );
    assert_eq!(s.listing(), vec!["afile".to_string()]);
}

#[test]
fn outputs_into_proc_and_sys() {
    if !Path::new("/proc/self").is_dir() || !Path::new("/sys/kernel").is_dir() {
        common::skip_or_fail_under_ci("outputs_into_proc_and_sys", "no /proc or /sys here");
        return;
    }
    let s = Scratch::new("procfs");
    for dir in [
        "/proc/pydy-gen-test",
        "/proc/self/pydy-gen-test",
        "/sys/pydy-gen-test",
    ] {
        let r = run_in(s.path(), &["--links", "1", "-o", dir], "");
        one_line(&r, 1, &["cannot write the crate to", dir], dir);
    }
    // An existing file of /proc as an output: refused, and /proc/version is untouched.
    let before = std::fs::read_to_string("/proc/version").unwrap();
    for (flag, path) in [
        ("--json", "/proc/x.json"),
        ("--csv", "/proc/self/x.csv"),
        ("--json", "/proc/version"),
        ("--json", "/sys/x.json"),
        ("--plot", "/proc/x.svg"),
        ("--plot", "/sys/x.png"),
        ("--animate", "/proc/x.gif"),
        ("--html", "/sys/x.html"),
    ] {
        let r = simulate_to(&s, flag, path);
        one_line(&r, 1, &["cannot write", path], path);
        // The OS error is named once, not repeated by the error chain.
        let line = r.stderr.trim_end();
        let reason = line.rsplit(": ").next().unwrap();
        assert_eq!(
            line.matches(reason).count(),
            1,
            "{path}: repeated reason in {line}"
        );
    }
    assert_eq!(std::fs::read_to_string("/proc/version").unwrap(), before);
    let r = run_in(
        s.path(),
        &["report", "--links", "1", "--output", "/proc/rep"],
        "",
    );
    one_line(&r, 1, &["/proc/rep"], "report");
    assert!(s.listing().is_empty(), "{:?}", s.listing());
}

/// A regeneration that cannot rename `src/lib.rs` into place (a non-empty directory stands
/// there): exit 1 naming the file, the directory and its content intact, no temporary file
/// left, and the crate still recognized as pydy-gen's (its old marker), so a retry after
/// fixing the obstacle works.
#[test]
fn failed_rename_leaves_the_old_content() {
    let s = Scratch::new("rename");
    let r = run_in(s.path(), &["--links", "1", "-o", "out"], "");
    assert_eq!(r.code, 0, "{}", r.stderr);
    let out = s.path().join("out");
    let marker = std::fs::read(out.join(".pydy-gen")).unwrap();
    let cargo = std::fs::read(out.join("Cargo.toml")).unwrap();
    std::fs::remove_file(out.join("src/lib.rs")).unwrap();
    std::fs::create_dir_all(out.join("src/lib.rs/keep")).unwrap();
    std::fs::write(out.join("src/lib.rs/keep/me.txt"), "precious").unwrap();
    let r = run_in(s.path(), &["--links", "1", "-o", "out"], "");
    one_line(&r, 1, &["out", "lib.rs"], "rename over a directory");
    assert_eq!(
        std::fs::read_to_string(out.join("src/lib.rs/keep/me.txt")).unwrap(),
        "precious"
    );
    assert_eq!(std::fs::read(out.join(".pydy-gen")).unwrap(), marker);
    assert_eq!(std::fs::read(out.join("Cargo.toml")).unwrap(), cargo);
    no_temp_files(s.path());
    // Remove the obstacle: the same command now succeeds.
    std::fs::remove_dir_all(out.join("src/lib.rs")).unwrap();
    let r = run_in(s.path(), &["--links", "1", "-o", "out"], "");
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        std::fs::read_to_string(out.join("src/lib.rs"))
            .unwrap()
            .contains("pub fn rhs")
    );
    no_temp_files(s.path());
}

/// `simulate --json` over an existing non-empty directory: refused up front (exit 2); a file
/// replaced by a directory between runs cannot be clobbered.
#[test]
fn simulate_output_onto_a_directory() {
    let s = Scratch::new("ontodir");
    std::fs::create_dir_all(s.path().join("res.json/inner")).unwrap();
    std::fs::write(s.path().join("res.json/inner/x"), "keep").unwrap();
    let r = simulate_to(&s, "--json", "res.json");
    one_line(
        &r,
        2,
        &["--json res.json", "is a directory"],
        "--json onto a dir",
    );
    assert_eq!(
        std::fs::read_to_string(s.path().join("res.json/inner/x")).unwrap(),
        "keep"
    );
    no_temp_files(s.path());
}

/// Outputs through symlinks and onto devices: a link to a regular file keeps being a link
/// (its target is replaced); a link to `/dev/null` or to `/dev/stdout` is written in place —
/// renaming over it would replace the node (as root, running `--json /dev/null` used to
/// replace `/dev/null` itself with a regular file). The links live in a scratch directory, so
/// a regression cannot damage the machine's `/dev`.
#[test]
fn symlinked_and_device_outputs() {
    use std::os::unix::fs::symlink;
    let s = Scratch::new("links");
    let p = s.path();
    std::fs::write(p.join("real.json"), "old").unwrap();
    symlink(p.join("real.json"), p.join("link.json")).unwrap();
    let r = simulate_to(&s, "--json", "link.json");
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        std::fs::symlink_metadata(p.join("link.json"))
            .unwrap()
            .file_type()
            .is_symlink()
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(p.join("real.json")).unwrap()).unwrap();
    assert!(v["t"].is_array());

    for (flag, name) in [
        ("--json", "n.json"),
        ("--csv", "n.csv"),
        ("--plot", "n.svg"),
        ("--html", "n.html"),
    ] {
        symlink("/dev/null", p.join(name)).unwrap();
        let r = simulate_to(&s, flag, name);
        assert_eq!(r.code, 0, "{flag}: {}", r.stderr);
        assert!(
            std::fs::symlink_metadata(p.join(name))
                .unwrap()
                .file_type()
                .is_symlink(),
            "{flag}: the link to /dev/null was replaced"
        );
    }
    assert!(!std::fs::metadata("/dev/null").unwrap().is_file());

    symlink("/dev/stdout", p.join("out.json")).unwrap();
    let r = simulate_to(&s, "--json", "out.json");
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        std::fs::symlink_metadata(p.join("out.json"))
            .unwrap()
            .file_type()
            .is_symlink()
    );
    let v: serde_json::Value = serde_json::from_str(r.stdout.trim()).unwrap();
    assert!(v["x"].is_array(), "{}", r.stdout);
    no_temp_files(p);
}
