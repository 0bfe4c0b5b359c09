//! Inputs through the binary: `[inputs]` defaults where no value is given (`eval`,
//! `linearize`, `simulate`), `[simulation.inputs]` and `simulate --input` driving open-loop
//! runs, the LQR feedback added to them, and their errors.
//!
//! The reference is the closed-form solution of the linear oscillator
//! `m q'' + c q' + k q = b + F0 sin(w t + phi)` (transient plus steady state; under LQR the
//! feedback `K (x_eq - x)` only changes `c`, `k` and `b`), independent of the tool.

mod common;

use common::{Scratch, fails_with, json, rows, run};
use serde_json::Value;

const MODEL: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/models/forced_oscillator.toml");

/// `m q'' + c q' + k q = b + f0 sin(w t + phi)`, `q(0) = q0`, `q'(0) = v0`.
#[derive(Clone, Copy)]
struct Oscillator {
    m: f64,
    c: f64,
    k: f64,
    b: f64,
    f0: f64,
    w: f64,
    phi: f64,
}

impl Oscillator {
    /// The model's defaults, driven by `F0 sin(w t)`.
    fn model() -> Oscillator {
        Oscillator {
            m: 1.0,
            c: 0.4,
            k: 4.0,
            b: 0.0,
            f0: 0.5,
            w: 1.5,
            phi: 0.0,
        }
    }

    /// `(q, q')` at `t`: particular solution `b/k + Im(X e^{i(wt+phi)})` with
    /// `X = f0 / (k − m w² + i c w)`, plus the homogeneous solution fitted to the start.
    fn at(&self, q0: f64, v0: f64, t: f64) -> (f64, f64) {
        let (re, im) = (self.k - self.m * self.w * self.w, self.c * self.w);
        let d = re * re + im * im;
        let (xr, xi) = (self.f0 * re / d, -self.f0 * im / d);
        // Im(X e^{iθ}) and its rate w Re(X e^{iθ}).
        let part = |t: f64| {
            let th = self.w * t + self.phi;
            let (s, c) = th.sin_cos();
            (
                self.b / self.k + xr * s + xi * c,
                self.w * (xr * c - xi * s),
            )
        };
        let (p0, pv0) = part(0.0);
        let (a0, av0) = (q0 - p0, v0 - pv0);
        let (p, pv) = part(t);
        let disc = self.c * self.c - 4.0 * self.m * self.k;
        let sigma = -self.c / (2.0 * self.m);
        let (h, hv) = if disc < 0.0 {
            let wd = (-disc).sqrt() / (2.0 * self.m);
            let c2 = (av0 - sigma * a0) / wd;
            let (s, c) = (wd * t).sin_cos();
            let e = (sigma * t).exp();
            (
                e * (a0 * c + c2 * s),
                e * (sigma * (a0 * c + c2 * s) + wd * (-a0 * s + c2 * c)),
            )
        } else {
            let r = disc.sqrt() / (2.0 * self.m);
            let (l1, l2) = (sigma + r, sigma - r);
            let c1 = (av0 - l2 * a0) / (l1 - l2);
            let c2 = a0 - c1;
            let (e1, e2) = ((l1 * t).exp(), (l2 * t).exp());
            (c1 * e1 + c2 * e2, c1 * l1 * e1 + c2 * l2 * e2)
        };
        (p + h, pv + hv)
    }
}

/// `simulate` with `args`, its `--json` document.
fn simulate(args: &[&str]) -> Value {
    let dir = Scratch::new("inputs");
    let out = dir.path().join("run.json");
    let mut all = vec!["simulate"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--json", out.to_str().unwrap()]);
    let r = run(&all, "");
    assert_eq!(r.code, 0, "{all:?}: {}", r.stderr);
    json(&std::fs::read_to_string(&out).unwrap())
}

/// The largest deviation of a run from `osc` started at `(q0, v0)`.
fn deviation(run: &Value, osc: &Oscillator, q0: f64, v0: f64) -> f64 {
    let t = common::flat(&run["t"]);
    let x = rows(&run["x"]);
    assert!(t.len() > 100);
    t.iter()
        .zip(&x)
        .map(|(&t, x)| {
            let (q, v) = osc.at(q0, v0, t);
            (x[0] - q).abs().max((x[1] - v).abs())
        })
        .fold(0.0, f64::max)
}

/// The open loop, as the file drives it (`F = F0 sin(w t)` from rest at `q = 0.1`), follows
/// the analytic transient and steady state over 20 s (several periods). Dopri5 runs at
/// rtol = atol = 1e-10 (the CLI's open-loop tolerances) on amplitudes ~0.1–0.3: its global
/// error is ~1e-9, so 1e-7 catches any wrong forcing (a missing or constant F is off by 1e-1).
#[test]
fn file_driven_input_follows_the_analytic_solution() {
    let run = simulate(&[MODEL]);
    let err = deviation(&run, &Oscillator::model(), 0.1, 0.0);
    assert!(err < 1e-7, "deviation {err:e}");
}

/// `--input` replaces the file's expression (a phase-shifted force of another frequency), and
/// an input may depend on the state (`F = -2 q` is a stiffer spring). Tolerance as above.
#[test]
fn input_flag_overrides_the_file_and_may_use_the_state() {
    let run = simulate(&[MODEL, "--input", "F=0.3*cos(2*t)"]);
    let osc = Oscillator {
        f0: 0.3,
        w: 2.0,
        phi: std::f64::consts::FRAC_PI_2,
        ..Oscillator::model()
    };
    let err = deviation(&run, &osc, 0.1, 0.0);
    assert!(err < 1e-7, "cos forcing: deviation {err:e}");
    let run = simulate(&[MODEL, "--input", "F = -2*q + 0*u"]);
    let osc = Oscillator {
        k: 6.0,
        f0: 0.0,
        ..Oscillator::model()
    };
    let err = deviation(&run, &osc, 0.1, 0.0);
    assert!(err < 1e-7, "state feedback: deviation {err:e}");
}

/// Without `[simulation.inputs]`, `simulate` holds F at its `[inputs]` default 0.4 (not 0):
/// from `q = 0` the mass settles at `F/k = 0.1` as the step response says.
#[test]
fn undriven_inputs_take_their_defaults_in_simulate() {
    let dir = Scratch::new("inputs-default");
    let text = std::fs::read_to_string(MODEL).unwrap();
    let text = text
        .replace("[simulation.inputs]\nF = \"F0*sin(w*t)\"\n", "")
        .replace("q0 = { q = 0.1 }", "q0 = { q = 0.0 }");
    assert!(!text.contains("F0*sin"), "the drive is still in the file");
    let path = dir.path().join("held.toml");
    std::fs::write(&path, text).unwrap();
    let run = simulate(&[path.to_str().unwrap()]);
    let osc = Oscillator {
        b: 0.4,
        f0: 0.0,
        ..Oscillator::model()
    };
    let err = deviation(&run, &osc, 0.0, 0.0);
    assert!(err < 1e-7, "deviation {err:e}");
}

/// Under `--lqr` the feedback `K (x_eq − x)` is added to the driven input: the closed loop is
/// the oscillator with `c + K₁`, `k + K₀` and the offset `K₀ q_eq`. Radau IIA runs at
/// rtol 1e-8, atol 1e-10 (the CLI's closed-loop tolerances), so its global error is ~1e-8 on
/// this well-damped loop; 1e-6 still rejects a loop without the drive (off by ~1e-2).
#[test]
fn lqr_feedback_is_added_to_the_driven_input() {
    let run = simulate(&[MODEL, "--lqr"]);
    let k = common::flat(&run["gain"]);
    assert_eq!(k.len(), 2);
    let osc = Oscillator {
        c: 0.4 + k[1],
        k: 4.0 + k[0],
        b: k[0] * 0.1,
        ..Oscillator::model()
    };
    let err = deviation(&run, &osc, 0.1, 0.0);
    assert!(err < 1e-6, "deviation {err:e}");
}

/// `eval` cases without `r` use the `[inputs]` default: the same numbers as `r = [0.4]`, and
/// not those of `r = [0]`. `linearize` reports the default as the operating point's input.
#[test]
fn eval_and_linearize_use_the_input_defaults() {
    let case = |r: Option<f64>| {
        let mut c = serde_json::json!({"q": [0.3], "u": [-0.2]});
        if let Some(r) = r {
            c["r"] = serde_json::json!([r]);
        }
        let r = run(
            &["eval", MODEL],
            &serde_json::json!({ "cases": [c] }).to_string(),
        );
        assert_eq!(r.code, 0, "{}", r.stderr);
        json(&r.stdout)
    };
    assert_eq!(case(None), case(Some(0.4)));
    assert_ne!(case(None), case(Some(0.0)));
    // u' = (F - k q - c u) / m at the default F.
    let f = common::flat(&case(None)["cases"][0]["forcing"]);
    assert!(
        (f[0] - (0.4 - 4.0 * 0.3 + 0.4 * 0.2)).abs() < 1e-15,
        "{f:?}"
    );
    let r = run(&["linearize", MODEL], "");
    assert_eq!(r.code, 0, "{}", r.stderr);
    let lin = json(&r.stdout);
    assert_eq!(common::flat(&lin["operating_point"]["r"]), vec![0.4]);
}

fn with_input(expr: &str) -> Vec<u8> {
    let text = std::fs::read_to_string(MODEL).unwrap();
    text.replace("F = \"F0*sin(w*t)\"", &format!("F = {expr}"))
        .into_bytes()
}

/// Bad input expressions and flags: one located line, exit 2, no output file. In the file
/// (line 56 is `[simulation.inputs]`'s entry): an unknown name, a vector, an input used by an
/// input, a rate `q'`, an entry that is not an input; on the command line: an unknown input,
/// a malformed flag, an unknown name in the flag's expression.
#[test]
fn bad_input_expressions_are_located_errors() {
    let out = ["simulate", "m.toml", "--json", "run.json"];
    for (expr, needle) in [
        (
            "\"0.1*sin(2*s)\"",
            "m.toml:56:16: simulation.inputs.F: \"s\" is not a declared name",
        ),
        (
            "\"F0*N.x\"",
            "m.toml:56:6: simulation.inputs.F: \"F0*N.x\" is a vector",
        ),
        ("\"2*F\"", "uses the input \"F\""),
        ("\"q'\"", "uses the rate q'"),
    ] {
        fails_with(&out, "", &[("m.toml", &with_input(expr))], 2, needle);
    }
    let text = String::from_utf8(with_input("\"0\"\nG = \"1\"")).unwrap();
    fails_with(
        &out,
        "",
        &[("m.toml", text.as_bytes())],
        2,
        "m.toml:57:1: simulation.inputs.G: \"G\" is not an input of this model; its inputs are: F",
    );
    let ok = with_input("\"0\"");
    for (flag, needle) in [
        (
            "G=1",
            "--input:1:1: --input G: \"G\" is not an input of this model",
        ),
        ("F", "is not NAME=EXPR"),
        ("=1", "is not NAME=EXPR"),
        (
            "F=sin(x)",
            "--input:1:3: --input F: \"x\" is not a declared name",
        ),
    ] {
        let mut args = out.to_vec();
        args.extend(["--input", flag]);
        fails_with(&args, "", &[("m.toml", &ok)], 2, needle);
    }
}

/// The forced oscillator with outputs that read the input: the force itself, the
/// acceleration `u'` and the spring force.
fn with_outputs(text: &str) -> String {
    format!("{text}\n[outputs]\nforce = \"F\"\nacc = \"u'\"\nspring = \"-k*q\"\n")
}

/// `simulate`'s outputs see the inputs the integration used: the driven force
/// `F0 sin(w t)` (not the feedback's zero), the `--input` replacement, the `[inputs]`
/// default 0.4 when nothing drives F, and under `--lqr` the drive plus `K (x_eq − x)`.
/// `force` equals that closed form at every output time and `acc` equals
/// `(F − k q − c u)/m` at the run's own states: the same `f64` operations up to
/// reassociation, so 1e-12 (an output with `F = 0` would be off by up to 0.5).
#[test]
fn outputs_see_the_inputs_the_run_used() {
    let dir = Scratch::new("inputs-outputs");
    let text = std::fs::read_to_string(MODEL).unwrap();
    let driven = dir.path().join("driven.toml");
    std::fs::write(&driven, with_outputs(&text)).unwrap();
    let held = dir.path().join("held.toml");
    let undriven = text.replace("[simulation.inputs]\nF = \"F0*sin(w*t)\"\n", "");
    assert_ne!(undriven, text, "the drive is still in the file");
    std::fs::write(&held, with_outputs(&undriven)).unwrap();
    let (m, c, k) = (1.0, 0.4, 4.0);
    let drive = |t: f64| 0.5 * (1.5 * t).sin();
    type Law<'a> = &'a dyn Fn(f64, &[f64], &[f64]) -> f64;
    let check = |args: &[&str], law: Law<'_>| {
        let run = simulate(args);
        let t = common::flat(&run["t"]);
        let x = rows(&run["x"]);
        let names: Vec<String> = run["outputs"]["names"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| n.as_str().unwrap().to_string())
            .collect();
        assert_eq!(&names[..3], ["force", "acc", "spring"], "{args:?}");
        let gain = run.get("gain").map(common::flat).unwrap_or_default();
        let out = rows(&run["outputs"]["values"]);
        assert_eq!(out.len(), t.len());
        for ((&t, x), o) in t.iter().zip(&x).zip(&out) {
            let f = law(t, x, &gain);
            let acc = (f - k * x[0] - c * x[1]) / m;
            assert!(
                (o[0] - f).abs() < 1e-12,
                "{args:?} t = {t}: F {} vs {f}",
                o[0]
            );
            assert!(
                (o[1] - acc).abs() < 1e-12,
                "{args:?} t = {t}: u' {} vs {acc}",
                o[1]
            );
            assert!((o[2] + k * x[0]).abs() < 1e-12, "{args:?} t = {t}: spring");
        }
    };
    let (driven, held) = (driven.to_str().unwrap(), held.to_str().unwrap());
    check(&[driven], &|t, _, _| drive(t));
    check(&[driven, "--input", "F=0.3*cos(2*t)"], &|t, _, _| {
        0.3 * (2.0 * t).cos()
    });
    check(&[held], &|_, _, _| 0.4);
    // The operating point is q = 0.1, u = 0.
    check(&[driven, "--lqr"], &|t, x, g| {
        drive(t) + g[0] * (0.1 - x[0]) + g[1] * (0.0 - x[1])
    });
}
