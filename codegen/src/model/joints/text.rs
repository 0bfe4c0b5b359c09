//! What the expansion needs to know about an expression string before the model is built:
//! the names it uses (to order the generated declarations), whether it is a bare name (a
//! point or a frame rather than a vector), and the components of a constant vector (to
//! decide SymPy's special cases of an aligned interframe).

use crate::model::parse::{Ast, AstKind, BinOp, parse};

/// The frame, point and other names `text` uses (empty if it does not parse: the
/// validator reports that, located, when it reads the expanded document).
pub(crate) fn refs(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    if let Ok(a) = parse(text) {
        walk(&a, &mut out);
    }
    out
}

fn walk(a: &Ast, out: &mut Vec<String>) {
    match &a.kind {
        AstKind::Name(n) | AstKind::Unit(n, _) => out.push(n.clone()),
        AstKind::Num(_) | AstKind::Prime(_) => {}
        AstKind::Neg(x) => walk(x, out),
        AstKind::Bin(_, x, y) => {
            walk(x, out);
            walk(y, out);
        }
        AstKind::Call(_, args) => args.iter().for_each(|x| walk(x, out)),
    }
}

/// `Some(name)` when `text` is one bare name (`"P"`), which names a point or a frame.
pub(crate) fn bare_name(text: &str) -> Option<String> {
    match parse(text).ok()?.kind {
        AstKind::Name(n) => Some(n),
        _ => None,
    }
}

/// `text` with every unit vector of frame `from` written as one of `to` (`from.x` →
/// `to.x`): the same components in another basis.
pub(crate) fn rename_frame(text: &str, from: &str, to: &str) -> String {
    let b = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if c.is_ascii_alphabetic() || c == b'_' {
            let start = i;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            let word = &text[start..i];
            let unit = text[i..].trim_start().starts_with('.');
            out.push_str(if word == from && unit { to } else { word });
        } else {
            let ch = text[i..].chars().next().unwrap_or(' ');
            out.push(ch);
            i += ch.len_utf8();
        }
    }
    out
}

#[derive(Clone, Copy)]
enum Num {
    S(f64),
    V([f64; 3]),
}

/// The components in `frame` of a constant vector written with numbers and `frame`'s unit
/// vectors (`"frame.y + frame.z"`, `"-frame.x"`), or why it is not one.
pub(crate) fn const_vector(text: &str, frame: &str) -> Result<[f64; 3], String> {
    let a = parse(text).map_err(|e| e.message)?;
    match eval(&a, frame)? {
        Num::V(v) => Ok(v),
        Num::S(_) => Err("is a scalar, not a vector".into()),
    }
}

fn eval(a: &Ast, frame: &str) -> Result<Num, String> {
    use Num::{S, V};
    let not_const = || {
        format!(
            "must be a constant vector written with numbers and the unit vectors of {frame} \
             (as SymPy decides its special cases there)"
        )
    };
    Ok(match &a.kind {
        AstKind::Num(r) => S(r.to_f64()),
        AstKind::Name(n) if n == "pi" => S(std::f64::consts::PI),
        AstKind::Unit(f, k) if f == frame => {
            let mut v = [0.0; 3];
            v[*k] = 1.0;
            V(v)
        }
        AstKind::Neg(x) => match eval(x, frame)? {
            S(s) => S(-s),
            V(v) => V(v.map(|c| -c)),
        },
        AstKind::Bin(op, x, y) => match (op, eval(x, frame)?, eval(y, frame)?) {
            (BinOp::Add, S(p), S(q)) => S(p + q),
            (BinOp::Sub, S(p), S(q)) => S(p - q),
            (BinOp::Mul, S(p), S(q)) => S(p * q),
            (BinOp::Div, S(p), S(q)) => S(p / q),
            (BinOp::Pow, S(p), S(q)) => S(p.powf(q)),
            (BinOp::Add, V(p), V(q)) => V([p[0] + q[0], p[1] + q[1], p[2] + q[2]]),
            (BinOp::Sub, V(p), V(q)) => V([p[0] - q[0], p[1] - q[1], p[2] - q[2]]),
            (BinOp::Mul, S(s), V(v)) | (BinOp::Mul, V(v), S(s)) => V(v.map(|c| s * c)),
            (BinOp::Div, V(v), S(s)) => V(v.map(|c| c / s)),
            _ => return Err(not_const()),
        },
        AstKind::Call(f, args) if f == "sqrt" && args.len() == 1 => match eval(&args[0], frame)? {
            S(s) => S(s.sqrt()),
            V(_) => return Err(not_const()),
        },
        _ => return Err(not_const()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The helpers read names, bare names and constant vectors as the expansion needs.
    #[test]
    fn helpers() {
        assert_eq!(refs("l*B.x + pos(P, O)"), ["l", "B", "P", "O"]);
        assert_eq!(bare_name("P"), Some("P".into()));
        assert_eq!(bare_name("l*B.x"), None);
        assert_eq!(
            rename_frame("B.y + 2*B .z + Bx", "B", "C"),
            "C.y + 2*C .z + Bx"
        );
        assert_eq!(const_vector("B.y + B.z", "B"), Ok([0.0, 1.0, 1.0]));
        assert_eq!(
            const_vector("-sqrt(2)*B.x/2", "B"),
            Ok([-(2f64.sqrt()) / 2.0, 0.0, 0.0])
        );
        assert!(const_vector("l*B.x", "B").is_err());
        assert!(const_vector("N.x", "B").is_err());
    }
}
