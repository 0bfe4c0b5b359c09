//! The waits a user notices, as whole `pydy-gen` processes (issue 13's targets):
//! `simulate --links 5 --lqr --animate` (301 GIF frames), `report --links 5` and
//! `report --links 20`, each writing into a fresh temporary directory; and issue 20's:
//! `simulate --animate` of the Whipple bicycle drawn with shapes (10 s, 301 frames) and
//! `report` of the bicycle (with its eigenvalue sweep).
//!
//! `PYDY_GEN_BASELINE=/path/to/an/older/pydy-gen` also times that binary on the same
//! commands in the same run (criterion ids `baseline/…`), so that a before/after comparison
//! does not span two states of a noisy machine.
use criterion::{Criterion, criterion_group, criterion_main};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The commands, by name, with `{out}` standing for a path in a fresh directory.
const COMMANDS: [(&str, &[&str]); 5] = [
    (
        "simulate_links5_lqr_animate",
        &[
            "simulate",
            "--links",
            "5",
            "--lqr",
            "--animate",
            "{out}/a.gif",
        ],
    ),
    (
        "report_links5",
        &["report", "--links", "5", "-o", "{out}/report"],
    ),
    (
        "report_links20",
        &["report", "--links", "20", "-o", "{out}/report"],
    ),
    (
        "simulate_bicycle_shapes_animate_301_frames",
        &[
            "simulate",
            "{models}/whipple_bicycle.toml",
            "--t-end",
            "10",
            "--animate",
            "{out}/a.gif",
        ],
    ),
    (
        "report_bicycle",
        &[
            "report",
            "{models}/whipple_bicycle.toml",
            "-o",
            "{out}/report",
        ],
    ),
];

/// Run one command in `dir`; `Err` with its stderr if it fails.
fn run(bin: &Path, args: &[&str], dir: &Path) -> Result<(), String> {
    let out = dir.to_str().expect("a UTF-8 temporary path");
    let models = concat!(env!("CARGO_MANIFEST_DIR"), "/models");
    let args: Vec<String> = args
        .iter()
        .map(|a| a.replace("{out}", out).replace("{models}", models))
        .collect();
    let done = Command::new(bin)
        .args(&args)
        .output()
        .map_err(|e| format!("{}: {e}", bin.display()))?;
    match done.status.success() {
        true => Ok(()),
        false => Err(format!(
            "{} {args:?}: {}",
            bin.display(),
            String::from_utf8_lossy(&done.stderr)
        )),
    }
}

fn bench(c: &mut Criterion) {
    let mut bins = vec![("now", PathBuf::from(env!("CARGO_BIN_EXE_pydy-gen")))];
    if let Some(b) = std::env::var_os("PYDY_GEN_BASELINE") {
        bins.push(("baseline", PathBuf::from(b)));
    }
    let mut g = c.benchmark_group("commands");
    g.sample_size(10);
    for (name, args) in COMMANDS {
        for (which, bin) in &bins {
            // A trial run: this binary must do it; an older one may not know the command
            // (it is then left out, with the reason).
            let trial = tempfile::tempdir().expect("a temporary directory");
            if let Err(e) = run(bin, args, trial.path()) {
                assert!(*which == "baseline", "{e}");
                eprintln!("baseline left out of {name}: {e}");
                continue;
            }
            g.bench_function(format!("{which}/{name}"), |b| {
                b.iter_batched(
                    || tempfile::tempdir().expect("a temporary directory"),
                    |dir| run(bin, args, dir.path()).expect("ran in the trial"),
                    criterion::BatchSize::PerIteration,
                )
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
