//! The IR interpreter: runs a [`Program`] on `f64` inputs.
//!
//! It evaluates instructions in order with exactly the operations the emitter writes
//! (`a + b`, `a.powi(k)`, `a.sin_cos()`, …), so a program checked here computes what the
//! compiled code computes.

use super::{Inst, Program, Var};
use crate::expr::Func;

/// The inputs of one evaluation; slices may be empty for inputs a program does not use.
#[derive(Clone, Copy, Debug, Default)]
pub struct Args<'a> {
    /// Coordinates.
    pub q: &'a [f64],
    /// Speeds.
    pub u: &'a [f64],
    /// Inputs.
    pub r: &'a [f64],
    /// Time.
    pub t: f64,
    /// Parameters.
    pub p: &'a [f64],
    /// The vector of `mass_matrix_full_times_jacobian_x`.
    pub v: &'a [f64],
}

/// An elementary function, as the emitted code calls it.
pub(crate) fn call(f: Func, x: f64) -> f64 {
    f.eval(x)
}

/// A binary instruction on two values.
pub(crate) fn eval_binary(inst: &Inst, a: f64, b: f64) -> f64 {
    match inst {
        Inst::Add(..) => a + b,
        Inst::Sub(..) => a - b,
        Inst::Mul(..) => a * b,
        Inst::Div(..) => a / b,
        _ => unreachable!("not a binary instruction"),
    }
}

/// The value of input `v` (panics naming it if `args` lacks it).
pub(super) fn input(args: &Args<'_>, v: Var) -> f64 {
    let get = |s: &[f64], i: usize, what: &str| -> f64 {
        *s.get(i)
            .unwrap_or_else(|| panic!("interpreter: missing input {what}[{i}]"))
    };
    match v {
        Var::Q(i) => get(args.q, i, "q"),
        Var::U(i) => get(args.u, i, "u"),
        Var::R(i) => get(args.r, i, "r"),
        Var::T => args.t,
        Var::P(i) => get(args.p, i, "p"),
        Var::V(i) => get(args.v, i, "v"),
    }
}

/// Run `p`; returns each output's entries, row-major.
///
/// # Panics
/// If an input the program reads is missing from `args`.
pub fn interpret(p: &Program, args: &Args<'_>) -> Vec<Vec<f64>> {
    let mut val = Vec::new();
    run(p, args, &mut val);
    p.outputs
        .iter()
        .map(|o| o.data.iter().map(|&v| val[v as usize]).collect())
        .collect()
}

/// Run `p` and write its first output into `out` (row-major), using `scratch` for the
/// values: no allocation once `scratch` has grown to the program's size.
///
/// # Panics
/// If an input is missing or `out` does not have the first output's size.
pub fn interpret_into(p: &Program, args: &Args<'_>, scratch: &mut Vec<f64>, out: &mut [f64]) {
    run(p, args, scratch);
    let o = &p.outputs[0];
    assert_eq!(out.len(), o.data.len(), "output size of {}", o.name);
    for (dst, &v) in out.iter_mut().zip(&o.data) {
        *dst = scratch[v as usize];
    }
}

fn run(p: &Program, args: &Args<'_>, val: &mut Vec<f64>) {
    val.clear();
    val.resize(p.insts.len(), 0.0);
    let mut cos_half = 0.0;
    for (i, inst) in p.insts.iter().enumerate() {
        let x = |j: &u32| val[*j as usize];
        val[i] = match inst {
            Inst::Input(v) => input(args, *v),
            Inst::Const(c) => c.0,
            Inst::Sum { constant, terms } => terms
                .iter()
                .fold(constant.0, |acc, (t, c)| acc + c.0 * x(t)),
            Inst::Prod { coeff, factors } => factors
                .iter()
                .fold(coeff.0, |acc, (b, k)| acc * x(b).powi(*k)),
            Inst::Add(a, b) | Inst::Sub(a, b) | Inst::Mul(a, b) | Inst::Div(a, b) => {
                eval_binary(inst, x(a), x(b))
            }
            Inst::Neg(a) => -x(a),
            Inst::Powi(a, k) => x(a).powi(*k),
            Inst::Call(f, a) => call(*f, x(a)),
            Inst::Call2(f, a, b) => f.eval(x(a), x(b)),
            Inst::SinCos(a) => {
                let (s, c) = x(a).sin_cos();
                cos_half = c;
                s
            }
            Inst::CosOf(_) => cos_half,
        };
    }
}
