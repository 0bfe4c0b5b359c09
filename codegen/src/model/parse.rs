//! The expression language of model files (`docs/model-format.md`): a tokenizer and a
//! recursive-descent parser to an [`Ast`] with byte spans into the expression string.
//! No evaluation happens here (see `model::lower` for the meaning).
//!
//! ```text
//! expr    := term (('+' | '-') term)*
//! term    := unary (('*' | '/') unary)*
//! unary   := ('-' | '+') unary | power
//! power   := primary ('**' unary)?          right-associative, binds tighter than unary minus
//! primary := NUMBER | NAME | NAME "'" | NAME '.' ('x'|'y'|'z') | NAME '(' args ')' | '(' expr ')'
//! ```
//! Numbers are exact decimals (`0.1` is 1/10, `1e-3` is 1/1000). `-x**2` is `-(x**2)` as in
//! Python. `^` is refused with a hint to use `**`. Nesting deeper than [`MAX_DEPTH`] is an
//! error, never a stack overflow.

use crate::expr::Rational;
use std::ops::Range;

/// Deepest nesting of parentheses, unary operators, powers and calls accepted.
pub const MAX_DEPTH: usize = 200;

/// Highest expression tree accepted (a long chain `a + a + …` is a tall tree).
pub const MAX_TREE_DEPTH: usize = 1000;

/// A syntax error: the message and the byte span in the expression string.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) struct ParseError {
    pub span: Range<usize>,
    pub message: String,
}

/// Binary operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
}

/// An expression tree node with its span (byte offsets into the expression string).
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Ast {
    pub kind: AstKind,
    pub span: Range<usize>,
    /// Height of the tree below and including this node (1 for a leaf).
    pub depth: usize,
}

/// What an [`Ast`] node is.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum AstKind {
    /// An exact number.
    Num(Rational),
    /// A name (parameter, input, coordinate, speed, `t`, `pi`, frame or point).
    Name(String),
    /// `q'`: the time derivative of the coordinate `q`.
    Prime(String),
    /// `A.x` (axis 0), `A.y` (1), `A.z` (2).
    Unit(String, usize),
    /// `-a`.
    Neg(Box<Ast>),
    /// `a op b`.
    Bin(BinOp, Box<Ast>, Box<Ast>),
    /// `f(args…)`; the name's span is the node's start.
    Call(String, Vec<Ast>),
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(Rational),
    Ident(String),
    Prime,
    Dot,
    LParen,
    RParen,
    Comma,
    Plus,
    Minus,
    Star,
    Slash,
    StarStar,
}

fn err<T>(span: Range<usize>, message: impl Into<String>) -> Result<T, ParseError> {
    Err(ParseError {
        span,
        message: message.into(),
    })
}

/// `digits[.digits][e[+-]digits]` as an exact rational.
fn decimal(text: &str, span: Range<usize>) -> Result<Rational, ParseError> {
    let too_big = || {
        err(
            span.clone(),
            format!("the number {text} is too large to be exact"),
        )
    };
    let (mantissa, exp) = match text.find(['e', 'E']) {
        Some(i) => (&text[..i], &text[i + 1..]),
        None => (text, ""),
    };
    let (int_part, frac) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    let digits = format!("{int_part}{frac}");
    let mut e10: i64 = -(frac.len() as i64);
    if !exp.is_empty() {
        match exp.parse::<i64>() {
            Ok(e) if e.abs() < 1000 => e10 += e,
            _ => return too_big(),
        }
    }
    let digits = digits.trim_start_matches('0');
    let Ok(mut n) = (if digits.is_empty() {
        Ok(0)
    } else {
        digits.parse::<i128>()
    }) else {
        return too_big();
    };
    let mut d: i128 = 1;
    // Strip trailing zeros of the mantissa against negative exponents to keep it small.
    while e10 < 0 && n != 0 && n % 10 == 0 {
        n /= 10;
        e10 += 1;
    }
    let pow10 = |k: i64| 10i128.checked_pow(u32::try_from(k).ok()?);
    if n == 0 {
        return Ok(Rational::ZERO);
    }
    if e10 > 0 {
        match pow10(e10).and_then(|p| n.checked_mul(p)) {
            Some(v) => n = v,
            None => return too_big(),
        }
    } else if e10 < 0 {
        match pow10(-e10) {
            Some(p) => d = p,
            None => return too_big(),
        }
    }
    Rational::new(n, d).or_else(|_| too_big())
}

fn tokenize(s: &str) -> Result<Vec<(Tok, Range<usize>)>, ParseError> {
    let b = s.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        let start = i;
        let single = |t: Tok| (t, start..start + 1);
        match c {
            b' ' | b'\t' | b'\n' | b'\r' => {
                i += 1;
                continue;
            }
            b'0'..=b'9' | b'.' if c != b'.' || b.get(i + 1).is_some_and(u8::is_ascii_digit) => {
                while i < b.len() && b[i].is_ascii_digit() {
                    i += 1;
                }
                if i < b.len() && b[i] == b'.' {
                    i += 1;
                    while i < b.len() && b[i].is_ascii_digit() {
                        i += 1;
                    }
                }
                if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
                    let mut j = i + 1;
                    if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
                        j += 1;
                    }
                    if j < b.len() && b[j].is_ascii_digit() {
                        while j < b.len() && b[j].is_ascii_digit() {
                            j += 1;
                        }
                        i = j;
                    }
                }
                let text = &s[start..i];
                out.push((Tok::Num(decimal(text, start..i)?), start..i));
                continue;
            }
            b'a'..=b'z' | b'A'..=b'Z' | b'_' => {
                while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                    i += 1;
                }
                out.push((Tok::Ident(s[start..i].to_string()), start..i));
                continue;
            }
            b'\'' => out.push(single(Tok::Prime)),
            b'.' => out.push(single(Tok::Dot)),
            b'(' => out.push(single(Tok::LParen)),
            b')' => out.push(single(Tok::RParen)),
            b',' => out.push(single(Tok::Comma)),
            b'+' => out.push(single(Tok::Plus)),
            b'-' => out.push(single(Tok::Minus)),
            b'/' => out.push(single(Tok::Slash)),
            b'*' if b.get(i + 1) == Some(&b'*') => {
                out.push((Tok::StarStar, start..start + 2));
                i += 2;
                continue;
            }
            b'*' => out.push(single(Tok::Star)),
            b'^' => {
                return err(
                    start..start + 1,
                    "`^` is not an operator here; use ** for powers",
                );
            }
            _ => {
                let ch = s[start..].chars().next().unwrap_or('?');
                return err(
                    start..start + ch.len_utf8(),
                    format!("unexpected character {}", super::quote(&ch.to_string())),
                );
            }
        }
        i += 1;
    }
    Ok(out)
}

struct Parser {
    toks: Vec<(Tok, Range<usize>)>,
    pos: usize,
    end: usize,
    depth: usize,
}

impl Parser {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos).map(|t| &t.0)
    }

    fn span_here(&self) -> Range<usize> {
        self.toks
            .get(self.pos)
            .map_or(self.end..self.end, |t| t.1.clone())
    }

    fn bump(&mut self) -> (Tok, Range<usize>) {
        let t = self.toks[self.pos].clone();
        self.pos += 1;
        t
    }

    fn enter(&mut self) -> Result<(), ParseError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return err(
                self.span_here(),
                format!("the expression is nested more than {MAX_DEPTH} levels deep"),
            );
        }
        Ok(())
    }

    fn expect(&mut self, t: Tok, what: &str) -> Result<Range<usize>, ParseError> {
        if self.peek() == Some(&t) {
            Ok(self.bump().1)
        } else {
            err(self.span_here(), format!("expected {what}"))
        }
    }

    fn expr(&mut self) -> Result<Ast, ParseError> {
        let mut a = self.term()?;
        while let Some(op) = match self.peek() {
            Some(Tok::Plus) => Some(BinOp::Add),
            Some(Tok::Minus) => Some(BinOp::Sub),
            _ => None,
        } {
            self.bump();
            let b = self.term()?;
            a = bin(op, a, b)?;
        }
        Ok(a)
    }

    fn term(&mut self) -> Result<Ast, ParseError> {
        let mut a = self.unary()?;
        while let Some(op) = match self.peek() {
            Some(Tok::Star) => Some(BinOp::Mul),
            Some(Tok::Slash) => Some(BinOp::Div),
            _ => None,
        } {
            self.bump();
            let b = self.unary()?;
            a = bin(op, a, b)?;
        }
        Ok(a)
    }

    fn unary(&mut self) -> Result<Ast, ParseError> {
        self.enter()?;
        let r = match self.peek() {
            Some(Tok::Minus) => {
                let s = self.bump().1;
                let a = self.unary()?;
                let span = s.start..a.span.end;
                let depth = a.depth + 1;
                Ok(Ast {
                    kind: AstKind::Neg(Box::new(a)),
                    span,
                    depth,
                })
            }
            Some(Tok::Plus) => {
                self.bump();
                self.unary()
            }
            _ => self.power(),
        };
        self.depth -= 1;
        r
    }

    fn power(&mut self) -> Result<Ast, ParseError> {
        let a = self.primary()?;
        if self.peek() == Some(&Tok::StarStar) {
            self.bump();
            let b = self.unary()?;
            return bin(BinOp::Pow, a, b);
        }
        Ok(a)
    }

    fn primary(&mut self) -> Result<Ast, ParseError> {
        let here = self.span_here();
        match self.peek().cloned() {
            Some(Tok::Num(r)) => {
                self.bump();
                Ok(leaf(AstKind::Num(r), here))
            }
            Some(Tok::LParen) => {
                self.bump();
                self.enter()?;
                let mut a = self.expr()?;
                self.depth -= 1;
                let close = self.expect(Tok::RParen, "`)`")?;
                a.span = here.start..close.end;
                Ok(a)
            }
            Some(Tok::Ident(name)) => {
                self.bump();
                match self.peek() {
                    Some(Tok::Prime) => {
                        let p = self.bump().1;
                        Ok(leaf(AstKind::Prime(name), here.start..p.end))
                    }
                    Some(Tok::Dot) => {
                        self.bump();
                        let at = self.span_here();
                        let axis = match self.peek() {
                            Some(Tok::Ident(a)) if a == "x" => 0,
                            Some(Tok::Ident(a)) if a == "y" => 1,
                            Some(Tok::Ident(a)) if a == "z" => 2,
                            _ => {
                                return err(
                                    at,
                                    format!("expected x, y or z after `{name}.` (a unit vector)"),
                                );
                            }
                        };
                        self.bump();
                        Ok(leaf(AstKind::Unit(name, axis), here.start..at.end))
                    }
                    Some(Tok::LParen) => {
                        self.bump();
                        self.enter()?;
                        let mut args = Vec::new();
                        if self.peek() != Some(&Tok::RParen) {
                            loop {
                                args.push(self.expr()?);
                                if self.peek() == Some(&Tok::Comma) {
                                    self.bump();
                                } else {
                                    break;
                                }
                            }
                        }
                        self.depth -= 1;
                        let close = self.expect(Tok::RParen, "`,` or `)`")?;
                        let depth = 1 + args.iter().map(|a| a.depth).max().unwrap_or(0);
                        Ok(Ast {
                            kind: AstKind::Call(name, args),
                            span: here.start..close.end,
                            depth,
                        })
                    }
                    _ => Ok(leaf(AstKind::Name(name), here)),
                }
            }
            Some(_) => err(here, "expected a number, a name or `(`"),
            None => err(here, "the expression ends too early"),
        }
    }
}

fn leaf(kind: AstKind, span: Range<usize>) -> Ast {
    Ast {
        kind,
        span,
        depth: 1,
    }
}

fn bin(op: BinOp, a: Ast, b: Ast) -> Result<Ast, ParseError> {
    let span = a.span.start..b.span.end;
    let depth = 1 + a.depth.max(b.depth);
    if depth > MAX_TREE_DEPTH {
        return err(
            span,
            format!("the expression is nested more than {MAX_TREE_DEPTH} levels deep"),
        );
    }
    Ok(Ast {
        kind: AstKind::Bin(op, Box::new(a), Box::new(b)),
        span,
        depth,
    })
}

/// Parse one expression string.
pub(super) fn parse(s: &str) -> Result<Ast, ParseError> {
    let toks = tokenize(s)?;
    if toks.is_empty() {
        return err(0..s.len(), "the expression is empty");
    }
    let mut p = Parser {
        toks,
        pos: 0,
        end: s.len(),
        depth: 0,
    };
    let a = p.expr()?;
    if p.pos < p.toks.len() {
        let here = p.span_here();
        let msg = match p.peek() {
            Some(Tok::RParen) => "unmatched `)`",
            Some(Tok::Prime) => "`'` (a time derivative) must follow a coordinate's name",
            _ => "expected an operator (+ - * / **) or the end of the expression",
        };
        return err(here, msg);
    }
    Ok(a)
}
