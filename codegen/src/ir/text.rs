//! The IR's text form: one instruction a line, for tests and for reading a program.
//!
//! ```text
//! # a comment
//! %0 = input q0            inputs: q<i> u<i> r<i> t p<i> v<i>
//! %1 = const 0.5           f64, printed shortest-round-trip (so text → program is exact)
//! %2 = sum 1 2*%0 -3*%1    constant, then coefficient*term …
//! %3 = prod 2 %0^2 %1^-1   coefficient, then base^exponent …
//! %4 = add %0 %1           also sub, mul, div
//! %5 = neg %0
//! %6 = powi %0 3
//! %7 = sin %0              any elementary function by its name; atan2 %0 %1
//! %8 = sincos %0           the sine; the next line must be its cosine:
//! %9 = cosof %8
//! out name 2x1: %2 %3      an output: name, rows x cols, entries row-major
//! ```
//!
//! Instruction `i` must be written `%i`, in order. [`parse`] reads exactly what
//! `Display for Program` writes, and checks nothing else: run
//! [`super::verify::verify`] on the result to check the invariants.

use super::{F64, Inst, Output, Program, Val, Var};
use crate::expr::{Func, Func2};
use std::fmt;
use thiserror::Error;

/// A line of IR text that does not parse.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("IR text line {line}: {message}")]
pub struct TextError {
    /// 1-based line number.
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

fn var_text(v: Var) -> String {
    match v {
        Var::Q(i) => format!("q{i}"),
        Var::U(i) => format!("u{i}"),
        Var::R(i) => format!("r{i}"),
        Var::T => "t".into(),
        Var::P(i) => format!("p{i}"),
        Var::V(i) => format!("v{i}"),
    }
}

impl fmt::Display for Inst {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Inst::Input(v) => write!(f, "input {}", var_text(*v)),
            Inst::Const(c) => write!(f, "const {:?}", c.0),
            Inst::Sum { constant, terms } => {
                write!(f, "sum {:?}", constant.0)?;
                terms
                    .iter()
                    .try_for_each(|(t, k)| write!(f, " {:?}*%{t}", k.0))
            }
            Inst::Prod { coeff, factors } => {
                write!(f, "prod {:?}", coeff.0)?;
                factors.iter().try_for_each(|(b, k)| write!(f, " %{b}^{k}"))
            }
            Inst::Add(a, b) => write!(f, "add %{a} %{b}"),
            Inst::Sub(a, b) => write!(f, "sub %{a} %{b}"),
            Inst::Mul(a, b) => write!(f, "mul %{a} %{b}"),
            Inst::Div(a, b) => write!(f, "div %{a} %{b}"),
            Inst::Neg(a) => write!(f, "neg %{a}"),
            Inst::Powi(a, k) => write!(f, "powi %{a} {k}"),
            Inst::Call(g, a) => write!(f, "{} %{a}", g.name()),
            Inst::Call2(g, a, b) => write!(f, "{} %{a} %{b}", g.name()),
            Inst::SinCos(a) => write!(f, "sincos %{a}"),
            Inst::CosOf(s) => write!(f, "cosof %{s}"),
        }
    }
}

impl fmt::Display for Program {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, inst) in self.insts.iter().enumerate() {
            writeln!(f, "%{i} = {inst}")?;
        }
        for o in &self.outputs {
            write!(f, "out {} {}x{}:", o.name, o.rows, o.cols)?;
            o.data.iter().try_for_each(|v| write!(f, " %{v}"))?;
            writeln!(f)?;
        }
        Ok(())
    }
}

/// Read a program from its text form (the module doc's grammar).
pub fn parse(text: &str) -> Result<Program, TextError> {
    let mut p = Program::default();
    for (n, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let err = |message: String| TextError {
            line: n + 1,
            message,
        };
        if let Some(rest) = line.strip_prefix("out ") {
            p.outputs.push(output(rest).map_err(err)?);
            continue;
        }
        let (lhs, rhs) = line
            .split_once('=')
            .ok_or_else(|| err(format!("expected `%N = …` or `out …`, found `{line}`")))?;
        let want = p.insts.len();
        if value(lhs.trim()).map_err(err)? as usize != want {
            return Err(err(format!("instruction {want} must be written `%{want}`")));
        }
        p.insts.push(inst(rhs.trim()).map_err(err)?);
    }
    Ok(p)
}

fn value(s: &str) -> Result<Val, String> {
    s.strip_prefix('%')
        .and_then(|d| d.parse().ok())
        .ok_or_else(|| format!("expected a value `%N`, found `{s}`"))
}

fn number<T: std::str::FromStr>(s: &str) -> Result<T, String> {
    s.parse()
        .map_err(|_| format!("expected a number, found `{s}`"))
}

fn input(s: &str) -> Result<Var, String> {
    if s == "t" {
        return Ok(Var::T);
    }
    let bad = || format!("expected an input (q0, u0, r0, t, p0, v0), found `{s}`");
    let (kind, index) = s.split_at_checked(1).ok_or_else(bad)?;
    let i: usize = index.parse().map_err(|_| bad())?;
    Ok(match kind {
        "q" => Var::Q(i),
        "u" => Var::U(i),
        "r" => Var::R(i),
        "p" => Var::P(i),
        "v" => Var::V(i),
        _ => return Err(bad()),
    })
}

fn inst(s: &str) -> Result<Inst, String> {
    let words: Vec<&str> = s.split_whitespace().collect();
    let (&op, args) = words.split_first().ok_or("empty instruction")?;
    let arity = |n: usize| {
        if args.len() == n {
            Ok(())
        } else {
            Err(format!("`{op}` takes {n} operand(s), found {}", args.len()))
        }
    };
    let two = || -> Result<(Val, Val), String> {
        arity(2)?;
        Ok((value(args[0])?, value(args[1])?))
    };
    Ok(match op {
        "input" => {
            arity(1)?;
            Inst::Input(input(args[0])?)
        }
        "const" => {
            arity(1)?;
            Inst::Const(F64(number(args[0])?))
        }
        "sum" => {
            let (c, terms) = args.split_first().ok_or("`sum` needs its constant")?;
            let terms = terms.iter().map(|t| {
                let (k, v) = t
                    .split_once('*')
                    .ok_or(format!("expected `k*%N`, found `{t}`"))?;
                Ok((value(v)?, F64(number(k)?)))
            });
            Inst::Sum {
                constant: F64(number(c)?),
                terms: terms.collect::<Result<_, String>>()?,
            }
        }
        "prod" => {
            let (c, factors) = args.split_first().ok_or("`prod` needs its coefficient")?;
            let factors = factors.iter().map(|t| {
                let (b, k) = t
                    .split_once('^')
                    .ok_or(format!("expected `%N^k`, found `{t}`"))?;
                Ok((value(b)?, number(k)?))
            });
            Inst::Prod {
                coeff: F64(number(c)?),
                factors: factors.collect::<Result<_, String>>()?,
            }
        }
        "add" => two().map(|(a, b)| Inst::Add(a, b))?,
        "sub" => two().map(|(a, b)| Inst::Sub(a, b))?,
        "mul" => two().map(|(a, b)| Inst::Mul(a, b))?,
        "div" => two().map(|(a, b)| Inst::Div(a, b))?,
        "neg" | "sincos" | "cosof" => {
            arity(1)?;
            let a = value(args[0])?;
            match op {
                "neg" => Inst::Neg(a),
                "sincos" => Inst::SinCos(a),
                _ => Inst::CosOf(a),
            }
        }
        "powi" => {
            arity(2)?;
            Inst::Powi(value(args[0])?, number(args[1])?)
        }
        name => {
            if let Some(g) = Func2::ALL.into_iter().find(|g| g.name() == name) {
                two().map(|(a, b)| Inst::Call2(g, a, b))?
            } else if let Some(g) = Func::ALL.into_iter().find(|g| g.name() == name) {
                arity(1)?;
                Inst::Call(g, value(args[0])?)
            } else {
                return Err(format!("unknown instruction `{name}`"));
            }
        }
    })
}

fn output(s: &str) -> Result<Output, String> {
    let (head, entries) = s
        .split_once(':')
        .ok_or("expected `out NAME RxC: %a %b …`")?;
    let (name, shape) = head
        .trim()
        .split_once(' ')
        .ok_or("expected `out NAME RxC:`")?;
    let (rows, cols) = shape
        .trim()
        .split_once('x')
        .ok_or(format!("expected a shape `RxC`, found `{shape}`"))?;
    Ok(Output {
        name: name.to_string(),
        rows: number(rows)?,
        cols: number(cols)?,
        data: entries
            .split_whitespace()
            .map(value)
            .collect::<Result<_, _>>()?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every instruction kind survives print → parse unchanged, constants bit for bit.
    #[test]
    fn round_trip() {
        let text = "\
%0 = input q0
%1 = input t
%2 = const 0.1
%3 = sum -1.5 2.0*%0 0.1*%1
%4 = prod 3.0 %0^2 %1^-1
%5 = add %3 %4
%6 = sub %5 %2
%7 = mul %6 %6
%8 = div %7 %0
%9 = neg %8
%10 = powi %9 -3
%11 = sqrt %10
%12 = atan2 %11 %0
%13 = sincos %12
%14 = cosof %13
%15 = input p7
out a 1x2: %14 %15
out b 1x1: %0
";
        let p = parse(text).unwrap();
        assert_eq!(p.to_string(), text);
        assert_eq!(parse(&p.to_string()).unwrap(), p);
        let c = parse("%0 = const 0.30000000000000004\n").unwrap();
        assert_eq!(c.insts[0], Inst::Const(F64(0.1 + 0.2)));
    }

    /// Malformed lines are refused with their line number.
    #[test]
    fn errors_name_the_line() {
        let e = parse("%0 = input q0\n%2 = neg %0\n").unwrap_err();
        assert_eq!(e.line, 2);
        assert!(e.message.contains("%1"), "{e}");
        assert_eq!(parse("%0 = frob %0\n").unwrap_err().line, 1);
        assert!(parse("%0 = input w3\n").is_err());
        assert!(parse("%0 = add %0\n").is_err());
        assert!(parse("out m 2: %0\n").is_err());
    }
}
