//! `pydy-gen eval`: JSON cases on stdin → JSON results on stdout (the CLI contract).
//!
//! Reading and checking the JSON is here; the numbers come from [`evaluate_case`], the one
//! place that knows how outputs are computed (today the symbolic core's reference
//! `Evaluator`; the IR interpreter replaces it without touching the rest).

use super::args::{EvalArgs, Global};
use super::error::input;
use super::source;
use super::ui::Ui;
use anyhow::Context as _;
use pydy_codegen::expr::{Context, Evaluator, ExprId, Matrix};
use pydy_codegen::mechanics::EquationsOfMotion;
use pydy_codegen::model::quote;
use serde::de::{MapAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize};
use std::fmt;
use std::io::{self, BufWriter, Read, Write};

/// Largest accepted input on stdin.
const MAX_INPUT_BYTES: u64 = 256 << 20;

pub fn run(a: &EvalArgs, g: &Global, ui: &Ui) -> anyhow::Result<()> {
    let model = source::load(&a.source, g, ui)?;
    let mut text = Vec::new();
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
    let ev = Evaluable::new(ctx, eom)?;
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
            let (line, col) = pydy_codegen::model::line_column(&String::from_utf8_lossy(text), at);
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
pub struct Case {
    pub params: Vec<f64>,
    pub q: Vec<f64>,
    pub u: Vec<f64>,
    pub r: Vec<f64>,
    pub t: f64,
}

/// Everything `eval` reports for one case. Matrices are lists of rows.
#[derive(Serialize)]
pub struct CaseResult {
    pub mass_matrix: Vec<Vec<f64>>,
    pub forcing: Vec<f64>,
    pub mass_matrix_full: Vec<Vec<f64>>,
    pub forcing_full: Vec<f64>,
    pub xdot: Vec<f64>,
    pub forcing_full_jacobian_x: Vec<Vec<f64>>,
    pub forcing_full_jacobian_r: Vec<Vec<f64>>,
}

#[derive(Serialize)]
struct Output {
    cases: Vec<CaseResult>,
}

/// The derived system, prepared for evaluation: the Jacobians of `forcing_full` with
/// respect to `x = q ++ u` and to `r`, and every output as one list of roots so that one
/// evaluation shares all common subexpressions.
pub struct Evaluable {
    ctx: Context,
    eom: EquationsOfMotion,
    param_names: Vec<String>,
    jac_x: Matrix,
    jac_r: Matrix,
    time: ExprId,
    roots: Vec<ExprId>,
}

impl Evaluable {
    pub fn new(mut ctx: Context, eom: EquationsOfMotion) -> anyhow::Result<Evaluable> {
        let x: Vec<ExprId> = eom.q.iter().chain(&eom.u).copied().collect();
        let jac_x = eom
            .forcing_full
            .jacobian(&mut ctx, &x)
            .context("cannot differentiate forcing_full with respect to x")?;
        let jac_r = eom
            .forcing_full
            .jacobian(&mut ctx, &eom.r)
            .context("cannot differentiate forcing_full with respect to r")?;
        let mut roots = Vec::new();
        for m in [
            &eom.mass_matrix,
            &eom.forcing,
            &eom.mass_matrix_full,
            &eom.forcing_full,
            &jac_x,
            &jac_r,
        ] {
            roots.extend_from_slice(&m.data);
        }
        let time = ctx.time();
        let param_names = eom
            .params
            .iter()
            .map(|&p| super::eom::atom_name(&ctx, p))
            .collect();
        Ok(Evaluable {
            ctx,
            eom,
            param_names,
            jac_x,
            jac_r,
            time,
            roots,
        })
    }

    /// Check a case against the model (lengths, names, finiteness) and fill in defaults.
    fn case(&self, i: usize, c: CaseIn) -> anyhow::Result<Case> {
        let e = |msg: String| input(format!("stdin: cases[{i}]: {msg}"));
        let mut params = self.eom.default_params.clone();
        for (name, v) in c.params.0 {
            let Some(k) = self.param_names.iter().position(|n| *n == name) else {
                return Err(e(format!(
                    "unknown parameter {}; this model's parameters are {}",
                    quote(&name),
                    self.param_names.join(", ")
                )));
            };
            if !v.is_finite() {
                return Err(e(format!("parameter {name} = {v} is not finite")));
            }
            params[k] = v;
        }
        let nr = self.eom.r.len();
        let r = c.r.unwrap_or_else(|| vec![0.0; nr]);
        for (key, v, want, names) in [
            ("q", &c.q, self.eom.q.len(), &self.eom.q),
            ("u", &c.u, self.eom.u.len(), &self.eom.u),
            ("r", &r, nr, &self.eom.r),
        ] {
            if v.len() != want {
                let first = names.first().map(|&x| super::eom::atom_name(&self.ctx, x));
                let last = names.last().map(|&x| super::eom::atom_name(&self.ctx, x));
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

fn rows(m: &Matrix, vals: &[f64]) -> Vec<Vec<f64>> {
    vals.chunks(m.cols.max(1))
        .take(m.rows)
        .map(<[f64]>::to_vec)
        .collect()
}

/// Evaluate every output of one case. The single entry point for numbers: swap its body for
/// the IR interpreter and `eval` follows.
pub fn evaluate_case(ev: &Evaluable, case: &Case) -> anyhow::Result<CaseResult> {
    let ctx = &ev.ctx;
    let eom = &ev.eom;
    let mut e = Evaluator::new();
    for (&p, &v) in eom.params.iter().zip(&case.params) {
        e.set(ctx, p, v);
    }
    for (&s, &v) in eom.q.iter().zip(&case.q) {
        e.set(ctx, s, v);
    }
    for (&s, &v) in eom.u.iter().zip(&case.u) {
        e.set(ctx, s, v);
    }
    for (&s, &v) in eom.r.iter().zip(&case.r) {
        e.set(ctx, s, v);
    }
    e.set(ctx, ev.time, case.t);
    let vals = e.eval(ctx, &ev.roots).map_err(|m| {
        anyhow::anyhow!("internal error: the equations depend on a value eval cannot set: {m}")
    })?;
    let mut at = 0;
    let vals = vals.as_slice();
    let mut take = |m: &Matrix| -> &[f64] {
        let n = m.data.len();
        let s = &vals[at..at + n];
        at += n;
        s
    };
    let (mm, mfm, jxm, jrm) = (
        &eom.mass_matrix,
        &eom.mass_matrix_full,
        &ev.jac_x,
        &ev.jac_r,
    );
    let mv = take(mm);
    let fv = take(&eom.forcing);
    let mfv = take(mfm);
    let ffv = take(&eom.forcing_full);
    let jxv = take(jxm);
    let jrv = take(jrm);
    for (name, v) in [
        ("mass_matrix", mv),
        ("forcing", fv),
        ("mass_matrix_full", mfv),
        ("forcing_full", ffv),
        ("forcing_full_jacobian_x", jxv),
        ("forcing_full_jacobian_r", jrv),
    ] {
        if v.iter().any(|x| !x.is_finite()) {
            anyhow::bail!("{name} is not finite at this state and these parameters");
        }
    }
    let xdot = solve(mfm.rows, mfv, ffv).ok_or_else(|| {
        anyhow::anyhow!(
            "mass_matrix_full is singular at this state and these parameters \
             (are all masses and lengths positive?)"
        )
    })?;
    Ok(CaseResult {
        mass_matrix: rows(mm, mv),
        forcing: fv.to_vec(),
        mass_matrix_full: rows(mfm, mfv),
        forcing_full: ffv.to_vec(),
        xdot,
        forcing_full_jacobian_x: rows(jxm, jxv),
        forcing_full_jacobian_r: rows(jrm, jrv),
    })
}

/// Solve `A x = b` (A is `n × n`, row-major) by Gaussian elimination with partial pivoting;
/// `None` if A is singular to working precision.
fn solve(n: usize, a: &[f64], b: &[f64]) -> Option<Vec<f64>> {
    let mut m = a.to_vec();
    let mut x = b.to_vec();
    let scale = a.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    if scale == 0.0 {
        return None;
    }
    for k in 0..n {
        let p = (k..n).max_by(|&i, &j| m[i * n + k].abs().total_cmp(&m[j * n + k].abs()))?;
        if m[p * n + k].abs() <= scale * 1e-14 {
            return None;
        }
        if p != k {
            for j in 0..n {
                m.swap(k * n + j, p * n + j);
            }
            x.swap(k, p);
        }
        let d = m[k * n + k];
        for i in k + 1..n {
            let f = m[i * n + k] / d;
            if f != 0.0 {
                for j in k..n {
                    m[i * n + j] -= f * m[k * n + j];
                }
                x[i] -= f * x[k];
            }
        }
    }
    for k in (0..n).rev() {
        let mut s = x[k];
        for j in k + 1..n {
            s -= m[k * n + j] * x[j];
        }
        x[k] = s / m[k * n + k];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}
