//! The Jacobians the compiler takes on optimized IR programs (`ir/diff.rs`, then the pass
//! pipeline) against central finite differences of the compiled functions they
//! differentiate, for every model file the project ships or tests with (`models/*.toml`,
//! every `tests/data/**/*.toml` that loads, and the seed at three links):
//!
//! * `forcing_full_jacobian_x` against the differences of `F_full` in `x`,
//! * `forcing_full_jacobian_r` the same way in `r`,
//! * `mass_matrix_full_times_jacobian_x` against the differences of `M_full(x) v`,
//!
//! at random states around the operating point, random inputs and a random `v`, at the
//! model's own parameter values. A reference for a Jacobian that is independent of the
//! compiler's differentiation: `joints_cylindrical_collar`'s was 1.4 % off in one entry
//! while its `F_full` matched SymPy, because a pass changed a derivative program's value.
//!
//! Tolerance: the differences are central, extrapolated once (Richardson:
//! `(4 D(h/2) − D(h)) / 3` with `D(h) = (f(x + h eⱼ) − f(x − h eⱼ)) / 2h`), with
//! `h = 10⁻⁴·max(1, |xⱼ|)`: truncation `O(h⁴ f⁽⁵⁾)` ≈ 10⁻¹⁶ times the fifth derivatives and
//! rounding ≈ 5 ε |F| / h ≈ 10⁻¹¹ |F|. The check is 10⁻⁶ relative to `max(1, |F|∞, |J|∞)`
//! of the function; measured, the worst over all models is 9·10⁻¹². (Plain central
//! differences with `h = 10⁻⁵` were 7·10⁻⁸ off, all truncation, on
//! `joints_cylindrical_collar`, whose spring length `√(z² + r²)` gets as short as its offset
//! `r = 0.05`.) A wrong derivative rule or pass is off by far more: the collar's old
//! Jacobian by 1.4·10⁻².

use pydy_codegen::expr::Context;
use pydy_codegen::model::Model;
use pydy_codegen::{CompiledModel, FnKind, compile_only};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn toml_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).expect("directory") {
        let p = e.expect("entry").path();
        if p.is_dir() {
            toml_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "toml") {
            out.push(p);
        }
    }
}

/// A small deterministic generator (xorshift64*), uniform in `[-1, 1)`.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let bits = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11;
        bits as f64 / (1u64 << 52) as f64 - 1.0
    }
}

const KINDS: [FnKind; 5] = [
    FnKind::MassMatrixFull,
    FnKind::ForcingFull,
    FnKind::ForcingFullJacobianX,
    FnKind::ForcingFullJacobianR,
    FnKind::MassMatrixFullTimesJacobianX,
];

/// The worst error of `jac` (row-major `rows × n`) against central differences of `f` in
/// the `n` variables `z`, relative to `max(1, |f|∞, |jac|∞)`.
fn worst(jac: &[f64], z: &[f64], f: &dyn Fn(&[f64]) -> Vec<f64>) -> f64 {
    let n = z.len();
    let f0 = f(z);
    let scale = f0.iter().chain(jac).fold(1.0f64, |m, x| m.max(x.abs()));
    let mut err = 0.0f64;
    let central = |j: usize, h: f64| -> Vec<f64> {
        let (mut zp, mut zm) = (z.to_vec(), z.to_vec());
        zp[j] += h;
        zm[j] -= h;
        let (fp, fm) = (f(&zp), f(&zm));
        fp.iter()
            .zip(&fm)
            .map(|(a, b)| (a - b) / (zp[j] - zm[j]))
            .collect()
    };
    for j in 0..n {
        let h = 1e-4 * z[j].abs().max(1.0);
        let (d1, d2) = (central(j, h), central(j, h / 2.0));
        for i in 0..f0.len() {
            let fd = (4.0 * d2[i] - d1[i]) / 3.0;
            err = err.max((jac[i * n + j] - fd).abs() / scale);
        }
    }
    err
}

/// The three Jacobians of `c` at `cases` random points; the worst error of each.
fn check(c: &CompiledModel, x0: &[f64], p: &[f64], seed: u64) -> [f64; 3] {
    let (nx, nr) = (c.nx(), c.nr());
    let mut rng = Rng(seed | 1);
    let mut errs = [0.0f64; 3];
    for _ in 0..3 {
        let x: Vec<f64> = x0.iter().map(|&a| a + 0.5 * rng.next()).collect();
        let r: Vec<f64> = (0..nr).map(|_| rng.next()).collect();
        let v: Vec<f64> = (0..nx).map(|_| rng.next()).collect();
        let t = 0.37;
        let ev = |k: FnKind, x: &[f64], r: &[f64]| c.eval(k, x, r, t, p, &v).expect("compiled");
        let ff = |x: &[f64]| ev(FnKind::ForcingFull, x, &r);
        let jx = ev(FnKind::ForcingFullJacobianX, &x, &r);
        errs[0] = errs[0].max(worst(&jx, &x, &ff));
        if nr > 0 {
            let fr = |r: &[f64]| ev(FnKind::ForcingFull, &x, r);
            let jr = ev(FnKind::ForcingFullJacobianR, &x, &r);
            errs[1] = errs[1].max(worst(&jr, &r, &fr));
        }
        let mv = |x: &[f64]| {
            let m = ev(FnKind::MassMatrixFull, x, &r);
            (0..nx)
                .map(|i| (0..nx).map(|j| m[i * nx + j] * v[j]).sum())
                .collect()
        };
        let jm = ev(FnKind::MassMatrixFullTimesJacobianX, &x, &r);
        errs[2] = errs[2].max(worst(&jm, &x, &mv));
    }
    errs
}

/// Every model's compiled Jacobians equal central differences of its compiled functions
/// (module docs: tolerance 10⁻⁶ against differences good to about 10⁻⁹).
#[test]
fn every_models_jacobians_match_central_differences() {
    let mut files = Vec::new();
    toml_files(&root().join("models"), &mut files);
    let shipped = files.len();
    toml_files(&root().join("tests/data"), &mut files);
    files.sort();
    let mut models: Vec<(String, Model)> = vec![(
        "seed, 3 links".into(),
        pydy_codegen::systems::cart_pendulum::model(3),
    )];
    for f in &files {
        match Model::from_file(f) {
            Ok(m) => models.push((f.display().to_string(), m)),
            Err(e) if f.starts_with(root().join("models")) => panic!("{}: {e}", f.display()),
            // Test data may hold files refused on purpose (their own tests check that).
            Err(_) => {}
        }
    }
    assert!(models.len() > shipped, "only {} models", models.len());
    let mut failures = Vec::new();
    let mut worst_seen = 0.0f64;
    for (k, (name, model)) in models.iter().enumerate() {
        let mut ctx = Context::new();
        let eom = model
            .derive(&mut ctx)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let c = compile_only(&mut ctx, &eom, &KINDS).unwrap_or_else(|e| panic!("{name}: {e}"));
        let op = model.operating_point();
        let x0: Vec<f64> = op.q.iter().chain(&op.u).copied().collect();
        let errs = check(&c, &x0, &model.parameters(), 0x9e37_79b9 + k as u64);
        for (e, what) in errs.iter().zip([
            "forcing_full_jacobian_x",
            "forcing_full_jacobian_r",
            "mass_matrix_full_times_jacobian_x",
        ]) {
            worst_seen = worst_seen.max(*e);
            if *e > 1e-10 {
                println!("{name}: {what} {e:e}");
            }
            if e.is_nan() || *e >= 1e-6 {
                failures.push(format!("{name}: {what} off by {e:e}"));
            }
        }
    }
    println!(
        "{} models, worst relative error {worst_seen:e}",
        models.len()
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
