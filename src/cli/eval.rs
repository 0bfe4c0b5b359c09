//! `pydy-gen eval`: JSON cases on stdin → JSON results on stdout (the CLI contract).
//!
//! Reading and checking the JSON is here; the numbers come from [`evaluate_case`], the one
//! place that knows how outputs are computed: the IR interpreter over the compiled programs,
//! so `eval` checks exactly what the emitter writes.

use super::args::{EvalArgs, Global};
use super::error::input;
use super::source;
use super::ui::Ui;
use anyhow::Context as _;
use pydy::expr::{Context, EquationsOfMotion};
use pydy::generate::{CompiledModel, FnKind, compile_only};
use pydy::quote;
use serde::de::{MapAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize};
use std::fmt;
use std::io::{self, BufWriter, Read, Write};

/// Largest accepted input on stdin.
const MAX_INPUT_BYTES: u64 = 256 << 20;

pub(super) fn run(a: &EvalArgs, g: &Global, ui: &Ui) -> anyhow::Result<()> {
    let model = source::load(&a.source, g, ui)?;
    let mut text = Vec::new();
    if io::IsTerminal::is_terminal(&io::stdin()) {
        ui.info("reading JSON cases from stdin (end with Ctrl-D); see 'pydy-gen eval --help'");
    }
    io::stdin()
        .lock()
        .take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut text)
        .context("cannot read stdin")?;
    if text.len() as u64 > MAX_INPUT_BYTES {
        return Err(input(format!(
            "stdin: the input is larger than {MAX_INPUT_BYTES} bytes"
        )));
    }
    let cases = parse_input(&text)?;
    let (ctx, eom) = source::derive(&model, ui)?;
    let ev = Evaluable::new(ctx, eom)?.with_default_inputs(model.input_defaults());
    let cases = cases
        .into_iter()
        .enumerate()
        .map(|(i, c)| {
            let case = ev.case(i, c)?;
            evaluate_case(&ev, &case).with_context(|| format!("cases[{i}]"))
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    ui.detail(&format!("evaluated {} cases", cases.len()));
    let stdout = io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    serde_json::to_writer(&mut out, &Output { cases }).map_err(io::Error::from)?;
    writeln!(out)?;
    out.flush()?;
    Ok(())
}

// ----- input ---------------------------------------------------------------------------

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Input {
    cases: Vec<CaseIn>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CaseIn {
    #[serde(default)]
    params: Params,
    q: Vec<f64>,
    u: Vec<f64>,
    #[serde(default)]
    r: Option<Vec<f64>>,
    #[serde(default)]
    t: Option<f64>,
}

/// `params` as given, in order, refusing duplicate names.
#[derive(Default)]
struct Params(Vec<(String, f64)>);

impl<'de> Deserialize<'de> for Params {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Params, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Params;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("an object of parameter names and numbers")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut m: A) -> Result<Params, A::Error> {
                let mut out: Vec<(String, f64)> = Vec::new();
                while let Some((k, v)) = m.next_entry::<String, f64>()? {
                    if out.iter().any(|(n, _)| *n == k) {
                        return Err(serde::de::Error::custom(format!(
                            "parameter {} is given twice",
                            quote(&k)
                        )));
                    }
                    out.push((k, v));
                }
                Ok(Params(out))
            }
        }
        d.deserialize_map(V)
    }
}

fn parse_input(text: &[u8]) -> anyhow::Result<Vec<CaseIn>> {
    // serde would also accept a struct written as an array; insist on an object.
    if let Some(at) = text.iter().position(|b| !b.is_ascii_whitespace()) {
        if text[at] != b'{' {
            let (line, col) = pydy::line_column(&String::from_utf8_lossy(text), at);
            return Err(input(format!(
                "stdin:{line}:{col}: invalid input: expected a JSON object \
                 {{\"cases\": [...]}}"
            )));
        }
    }
    let parsed: Input = serde_json::from_slice(text).map_err(|e| {
        let msg = e.to_string();
        let msg = msg
            .rsplit_once(" at line ")
            .map_or(msg.as_str(), |(m, _)| m)
            .to_string();
        if e.line() == 0 {
            input(format!("stdin: invalid input: {msg}"))
        } else {
            input(format!(
                "stdin:{}:{}: invalid input: {msg} (expected {{\"cases\": [{{\"q\": [...], \
                 \"u\": [...], \"r\": [...], \"params\": {{...}}, \"t\": 0.0}}]}})",
                e.line(),
                e.column()
            ))
        }
    })?;
    Ok(parsed.cases)
}

// ----- evaluation ----------------------------------------------------------------------

/// One case, checked and completed: every parameter, in the model's order.
pub(super) struct Case {
    pub params: Vec<f64>,
    pub q: Vec<f64>,
    pub u: Vec<f64>,
    pub r: Vec<f64>,
    pub t: f64,
}

/// Everything `eval` reports for one case. Matrices are lists of rows.
#[derive(Serialize)]
pub(super) struct CaseResult {
    pub mass_matrix: Vec<Vec<f64>>,
    pub forcing: Vec<f64>,
    pub mass_matrix_full: Vec<Vec<f64>>,
    pub forcing_full: Vec<f64>,
    pub xdot: Vec<f64>,
    pub forcing_full_jacobian_x: Vec<Vec<f64>>,
    pub forcing_full_jacobian_r: Vec<Vec<f64>>,
    /// `f_c(q)` of a constrained model (zero when `q` is consistent).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub configuration_residual: Option<Vec<f64>>,
    /// `f_v(q, u, t)` of a constrained model (zero when `u` is consistent).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub velocity_residual: Option<Vec<f64>>,
}

#[derive(Serialize)]
struct Output {
    cases: Vec<CaseResult>,
}

/// The functions [`evaluate_case`] runs: only these are compiled (the constraint
/// residuals only for a constrained model, which is the only kind that has them).
const EVALUATED: [FnKind; 9] = [
    FnKind::MassMatrix,
    FnKind::Forcing,
    FnKind::MassMatrixFull,
    FnKind::ForcingFull,
    FnKind::ForcingFullJacobianX,
    FnKind::ForcingFullJacobianR,
    FnKind::Rhs,
    FnKind::ConfigurationConstraints,
    FnKind::VelocityConstraints,
];

/// The compiled model: one optimized IR program per generated function, run by the IR
/// interpreter, so `eval` checks exactly the programs the emitter writes.
pub(super) struct Evaluable {
    model: CompiledModel,
    /// The `r` of a case that gives none: the model's `[inputs]` defaults.
    default_inputs: Vec<f64>,
}

impl Evaluable {
    pub(super) fn new(mut ctx: Context, eom: EquationsOfMotion) -> anyhow::Result<Evaluable> {
        let model = compile_only(&mut ctx, &eom, &EVALUATED)
            .map_err(|e| anyhow::anyhow!("cannot compile {}: {e}", eom.name))?;
        let default_inputs = vec![0.0; model.nr()];
        Ok(Evaluable {
            model,
            default_inputs,
        })
    }

    /// Use `r` (the model's `[inputs]` defaults) for cases that give no `r`.
    pub(super) fn with_default_inputs(mut self, r: Vec<f64>) -> Evaluable {
        self.default_inputs = r;
        self
    }

    /// Check a case against the model (lengths, names, finiteness) and fill in defaults.
    fn case(&self, i: usize, c: CaseIn) -> anyhow::Result<Case> {
        let e = |msg: String| input(format!("stdin: cases[{i}]: {msg}"));
        let m = &self.model;
        let mut params = m.default_parameters.clone();
        for (name, v) in c.params.0 {
            let Some(k) = m.parameters.iter().position(|n| *n == name) else {
                return Err(e(format!(
                    "unknown parameter {}; this model's parameters are {}",
                    quote(&name),
                    m.parameters.join(", ")
                )));
            };
            if !v.is_finite() {
                return Err(e(format!("parameter {name} = {v} is not finite")));
            }
            params[k] = v;
        }
        let r = c.r.unwrap_or_else(|| self.default_inputs.clone());
        for (key, v, names) in [
            ("q", &c.q, &m.coordinates),
            ("u", &c.u, &m.speeds),
            ("r", &r, &m.inputs),
        ] {
            let want = names.len();
            if v.len() != want {
                let first = names.first();
                let last = names.last();
                let span = match (first, last) {
                    (Some(a), Some(b)) if want > 1 => format!(" ({a}..{b})"),
                    (Some(a), _) => format!(" ({a})"),
                    _ => String::new(),
                };
                return Err(e(format!(
                    "{key} has {} values, expected {want}{span}",
                    v.len()
                )));
            }
            if let Some(j) = v.iter().position(|x| !x.is_finite()) {
                return Err(e(format!("{key}[{j}] is not finite")));
            }
        }
        let t = c.t.unwrap_or(0.0);
        if !t.is_finite() {
            return Err(e("t is not finite".into()));
        }
        Ok(Case {
            params,
            q: c.q,
            u: c.u,
            r,
            t,
        })
    }
}

/// The kinematic rows of `F_full` (the solved `q̇`) not finite at a finite state: `k_q̇` is
/// singular there, a coordinate singularity, which the masses cannot cause.
fn singular_kinematics(m: &CompiledModel, x: &[f64], case: &Case, v: &[f64]) -> Option<String> {
    if x.iter()
        .chain(&case.params)
        .chain(&case.r)
        .any(|y| !y.is_finite())
    {
        return None;
    }
    let nq = m.nx() - m.nu();
    let f = m.eval(FnKind::ForcingFull, x, &case.r, case.t, &case.params, v)?;
    let i = f[..nq].iter().position(|y| !y.is_finite())?;
    Some(format!(
        "the kinematic equations cannot be solved for the coordinate rates at this state \
         (q'[{i}] = {}; k_q' is singular: a coordinate singularity of the chosen angles, \
         such as gimbal lock)",
        f[i]
    ))
}

/// Why `ẋ` is not finite at a finite state with solvable kinematics: the mass matrix's rank
/// (massless bodies, zero inertias, or a coordinate singularity).
fn singular_rhs(m: &CompiledModel, x: &[f64], case: &Case, v: &[f64]) -> String {
    let run = |k: FnKind| m.eval(k, x, &case.r, case.t, &case.params, v);
    let nu = m.nu();
    match run(FnKind::MassMatrix) {
        Some(mm) if mm.iter().all(|y| y.is_finite()) => {
            let rank = pydy::fault::rank(nu, |i, j| mm[i * nu + j]);
            if rank < nu {
                format!(
                    "xdot is not finite: the mass matrix is singular at this state and these \
                     parameters (rank {rank} of {nu}): zero masses or inertias (a massless body \
                     that leaves a speed without inertia), dependent constraints, or a \
                     coordinate singularity (gimbal lock) can cause this"
                )
            } else {
                format!(
                    "xdot is not finite: mass_matrix_full is singular or not positive definite \
                     at this state and these parameters (the mass matrix has full rank {nu}; \
                     negative masses, or constraints that are dependent here?)"
                )
            }
        }
        _ => "xdot is not finite: the mass matrix is not finite at this state and these \
              parameters"
            .to_string(),
    }
}

fn rows(vals: Vec<f64>, cols: usize) -> Vec<Vec<f64>> {
    vals.chunks(cols.max(1)).map(<[f64]>::to_vec).collect()
}

/// Evaluate every output of one case. The single entry point for numbers (today the IR
/// interpreter over the compiled programs).
pub(super) fn evaluate_case(ev: &Evaluable, case: &Case) -> anyhow::Result<CaseResult> {
    let m = &ev.model;
    let x: Vec<f64> = case.q.iter().chain(&case.u).copied().collect();
    let v = vec![0.0; m.nx()];
    let run = |kind: FnKind| -> anyhow::Result<Vec<f64>> {
        let out = m
            .eval(kind, &x, &case.r, case.t, &case.params, &v)
            .ok_or_else(|| anyhow::anyhow!("internal error: {} was not generated", kind.name()))?;
        if out.iter().any(|y| !y.is_finite()) {
            if let Some(why) = singular_kinematics(m, &x, case, &v) {
                anyhow::bail!("{} is not finite: {why}", kind.name());
            }
            if kind == FnKind::Rhs {
                anyhow::bail!("{}", singular_rhs(m, &x, case, &v));
            }
            anyhow::bail!(
                "{} is not finite at this state and these parameters",
                kind.name()
            );
        }
        Ok(out)
    };
    let (nu, nx, nr) = (m.nu(), m.nx(), m.nr());
    Ok(CaseResult {
        mass_matrix: rows(run(FnKind::MassMatrix)?, nu),
        forcing: run(FnKind::Forcing)?,
        mass_matrix_full: rows(run(FnKind::MassMatrixFull)?, nx),
        forcing_full: run(FnKind::ForcingFull)?,
        forcing_full_jacobian_x: rows(run(FnKind::ForcingFullJacobianX)?, nx),
        forcing_full_jacobian_r: rows(run(FnKind::ForcingFullJacobianR)?, nr),
        xdot: run(FnKind::Rhs)?,
        configuration_residual: m
            .has(FnKind::ConfigurationConstraints)
            .then(|| run(FnKind::ConfigurationConstraints))
            .transpose()?,
        velocity_residual: m
            .has(FnKind::VelocityConstraints)
            .then(|| run(FnKind::VelocityConstraints))
            .transpose()?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic mutation fuzzer over the JSON reader, the case checks and the
    /// evaluation: whatever the input, the result is a value or an error, never a panic, and
    /// every error is one line.
    #[test]
    fn mutated_inputs_never_panic() {
        let model = pydy::cart_pendulum::model(1);
        let mut ctx = Context::new();
        let eom = model.derive(&mut ctx).unwrap();
        let ev = Evaluable::new(ctx, eom).unwrap();
        let seed = br#"{"cases": [{"params": {"g": 9.81, "m0": 1, "l0": 0.5, "m1": 2}, "q": [0.0, 1.5], "u": [1e-3, -2], "r": [0.25], "t": 0.5}]}"#;
        let alphabet = b"{}[]\":,.-+eE0123456789 \n\tnulltruefalse\\\xff\xc3\xa9";
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let (mut ok, mut err) = (0, 0);
        for _ in 0..20_000 {
            let mut text = seed.to_vec();
            for _ in 0..(next() % 4 + 1) {
                let at = (next() as usize) % (text.len() + 1);
                match next() % 3 {
                    0 if at < text.len() => {
                        text.remove(at);
                    }
                    1 if at < text.len() => {
                        text[at] = alphabet[(next() as usize) % alphabet.len()];
                    }
                    _ => text.insert(at, alphabet[(next() as usize) % alphabet.len()]),
                }
            }
            let outcome = parse_input(&text).and_then(|cases| {
                cases
                    .into_iter()
                    .enumerate()
                    .map(|(i, c)| evaluate_case(&ev, &ev.case(i, c)?))
                    .collect::<anyhow::Result<Vec<_>>>()
            });
            match outcome {
                Ok(results) => {
                    for r in results {
                        assert!(r.xdot.iter().all(|x| x.is_finite()));
                    }
                    ok += 1;
                }
                Err(e) => {
                    let msg = pydy::one_line(&format!("{e:#}"));
                    assert!(!msg.is_empty());
                    err += 1;
                }
            }
        }
        assert!(ok > 100 && err > 100, "ok {ok}, err {err}");
    }
}
