//! Generated code from random valid small models compiles and runs: three random models
//! (random names, links 1..=3, random parameter values) are emitted as modules of ONE
//! temporary crate (its lib; a `main` in the same package calls them), which is built once with `cargo build --offline` (it has no dependencies)
//! under `RUSTFLAGS=-D warnings`. Its `main` prints `rhs` of every model at a random state;
//! the values must be bit-for-bit those of the IR interpreter.
//!
//! The models are drawn from a seed printed by the test; set `PYDY_RANDOM_SEED` to replay one.

use pydy_codegen::expr::Context;
use pydy_codegen::model::{Limits, Model};
use pydy_codegen::{CompiledModel, EmitOptions, FnKind, compile, emit};
use std::fmt::Write as _;
use std::process::Command;

/// xorshift64*: small, deterministic, good enough to draw test models.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    /// Uniform in [lo, hi).
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next() >> 11) as f64 / (1u64 << 53) as f64)
    }
    /// Log-uniform in [lo, hi) (both > 0).
    fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.uniform(lo.ln(), hi.ln()).exp()
    }
}

fn random_name(rng: &mut Rng, k: usize) -> String {
    const FIRST: &[u8] = b"abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ";
    const REST: &[u8] = b"abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_";
    loop {
        let mut s = String::new();
        s.push(FIRST[rng.below(FIRST.len() as u64) as usize] as char);
        for _ in 0..rng.below(16) {
            s.push(REST[rng.below(REST.len() as u64) as usize] as char);
        }
        // Distinct module names even if two draws collide.
        s.push_str(&format!("_{k}"));
        if pydy_codegen::model::is_valid_identifier(&s) {
            return s;
        }
    }
}

fn random_model(rng: &mut Rng, k: usize) -> Model {
    let n = 1 + rng.below(3) as usize;
    let mut m = pydy_codegen::systems::cart_pendulum::model(n);
    m.name = random_name(rng, k);
    m.set_parameter("g", rng.uniform(-20.0, 20.0)).unwrap();
    for i in 0..=n {
        m.set_parameter(&format!("m{i}"), rng.log_uniform(1e-4, 1e3))
            .unwrap();
    }
    for i in 0..n {
        m.set_parameter(&format!("l{i}"), rng.log_uniform(1e-3, 1e2))
            .unwrap();
    }
    m.validate(&Limits::default()).unwrap();
    m
}

fn compiled(m: &Model) -> CompiledModel {
    let mut ctx = Context::new();
    let eom = m.derive(&mut ctx).unwrap();
    compile(&mut ctx, &eom).unwrap()
}

#[test]
fn random_valid_models_compile_as_one_crate() {
    let seed = std::env::var("PYDY_RANDOM_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .unwrap()
                .as_nanos() as u64
                | 1
        });
    eprintln!("random_models_build: PYDY_RANDOM_SEED={seed}");
    let mut rng = Rng(seed);
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().join("random_models");
    std::fs::create_dir_all(root.join("src")).unwrap();
    std::fs::write(
        root.join("Cargo.toml"),
        "[package]\nname = \"random_models\"\nversion = \"0.0.0\"\nedition = \"2024\"\n\
         publish = false\n\n[dependencies]\n\n[profile.dev]\ndebug = \"line-tables-only\"\n\n\
         [workspace]\n",
    )
    .unwrap();
    let mut lib = String::from("#![forbid(unsafe_code)]\n");
    let mut expected = String::new();
    let mut body = String::new();
    for k in 0..3 {
        let model = random_model(&mut rng, k);
        let c = compiled(&model);
        let code = emit(&c, &EmitOptions::default()).unwrap();
        std::fs::write(root.join(format!("src/{}.rs", model.name)), code).unwrap();
        // Model names may be CamelCase identifiers; as module names rustc would lint them.
        writeln!(lib, "#[allow(non_snake_case)]\npub mod {};", model.name).unwrap();
        // A random state and input; the defaults are the model's random parameters.
        let x: Vec<f64> = (0..c.nx()).map(|_| rng.uniform(-2.0, 2.0)).collect();
        let r = [rng.uniform(-1.0, 1.0)];
        let t = rng.uniform(0.0, 10.0);
        let p = &c.default_parameters;
        let xdot = c
            .eval(FnKind::Rhs, &x, &r, t, p, &vec![0.0; c.nx()])
            .unwrap();
        assert!(
            xdot.iter().all(|v| v.is_finite()),
            "{}: {xdot:?}",
            model.name
        );
        writeln!(expected, "{} {:?}", model.name, xdot).unwrap();
        writeln!(
            body,
            "    println!(\"{name} {{:?}}\", m::{name}::rhs({t:?}, &{x:?}, &{r:?}, &m::{name}::DEFAULT_PARAMETERS));",
            name = model.name
        )
        .unwrap();
        eprintln!(
            "  model {} (links {})",
            model.name,
            pydy_codegen::systems::cart_pendulum::links(&model)
        );
    }
    std::fs::write(root.join("src/lib.rs"), lib).unwrap();
    let main = format!("use random_models as m;\n\nfn main() {{\n{body}}}\n");
    std::fs::write(root.join("src/main.rs"), main).unwrap();

    let target = tmp.path().join("target");
    let out = Command::new(env!("CARGO"))
        .args(["build", "--offline", "--quiet"])
        .current_dir(&root)
        .env("CARGO_TARGET_DIR", &target)
        .env("RUSTFLAGS", "-D warnings")
        .env_remove("CARGO_ENCODED_RUSTFLAGS")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "cargo build failed (PYDY_RANDOM_SEED={seed}):\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let run = Command::new(target.join("debug/random_models"))
        .output()
        .unwrap();
    assert!(run.status.success());
    // `{:?}` of f64 round-trips exactly: this is a bit-for-bit comparison.
    assert_eq!(
        String::from_utf8(run.stdout).unwrap(),
        expected,
        "compiled rhs differs from the interpreter (PYDY_RANDOM_SEED={seed})"
    );
}
