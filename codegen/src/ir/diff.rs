//! Jacobians by forward-mode differentiation of an optimized n-ary program.
//!
//! The Jacobian `∂F/∂w` of a program's outputs `F` with respect to inputs `w₁ … w_m` is
//! built on the program itself, after [`super::partial_sums`] and [`super::factor`] have
//! shared its structure, not on the expression DAG where the products are multiplied out.
//! For each `w_k`, one forward sweep visits, in order, exactly the values that depend on
//! `w_k` (a bit set per value) and defines their derivative `ẏ` from the operands':
//!
//! ```text
//!     y = c₀ + Σ cᵢ tᵢ        ẏ = Σ cᵢ ṫᵢ
//!     y = c Π bᵢ^eᵢ           ẏ = Σᵢ c eᵢ bᵢ^(eᵢ−1) Π_{j≠i} bⱼ^eⱼ · ḃᵢ
//!     y = f(a)                ẏ = f′(a) · ȧ
//!     y = atan2(a, b)         ẏ = (b ȧ − a ḃ) / (a² + b²)
//!     y = |a|                 ẏ = sign(a) ȧ;   y = sign a, H(a):  ẏ = 0
//!     y = min(a, b)           ẏ = H(b − a) ȧ + H(a − b) ḃ   (max: a and b swapped in H)
//! ```
//! (the non-smooth ones as SymPy differentiates them away from the switch, as
//! `expr::calculus` does)
//! (and the binary forms `a ± b`, `a·b`, `a/b`, `−a`, `a^k`, `sin_cos`, so any program can
//! be differentiated). A derivative that is zero is not materialized, and a sum with one
//! unit term is its term, so a chain `s = s′ + t` whose `t` is free of `w_k` costs nothing.
//! The cost is the number of (value, input) pairs with a dependence, instead of the size of
//! the multiplied-out derivative expressions. The result is one more n-ary program that the
//! rest of the pipeline optimizes like any other; in exact arithmetic it equals the DAG's
//! symbolic derivative.

use super::{Builder, F64, Inst, Output, Program, Val, Var};
use crate::expr::{Func, Func2};

/// A scaled value `c · s` written as the product `Prod{c, [s]}` (how a negated sum is
/// returned), seen through: `(s, c)`.
fn scaled(b: &Builder, v: Val) -> (Val, f64) {
    match b.inst(v) {
        Inst::Prod { coeff, factors } if factors.len() == 1 && factors[0].1 == 1 => {
            (factors[0].0, coeff.0)
        }
        _ => (v, 1.0),
    }
}

/// `Σ cᵢ vᵢ` over the given terms (`None` is zero), in a canonical form, so that sums that
/// are equal up to sign are one value: constants folded, terms sorted by value and merged,
/// and a sum whose first term is negative written as `−(−sum)`.
fn sum(b: &mut Builder, terms: Vec<(Val, f64)>) -> Option<Val> {
    let mut constant = 0.0;
    let mut ts: Vec<(Val, f64)> = Vec::with_capacity(terms.len());
    for (v, c) in terms {
        let (v, k) = scaled(b, v);
        // A product's coefficient moves into the sum: `c·(k·Π) = (ck)·Π`.
        let (v, k) = match b.inst(v) {
            Inst::Prod { coeff, factors } if coeff.0 != 1.0 => {
                let (kk, fs) = (coeff.0, factors.clone());
                let v = b.push(Inst::Prod {
                    coeff: F64(1.0),
                    factors: fs,
                });
                (v, k * kk)
            }
            _ => (v, k),
        };
        match b.as_const(v) {
            Some(x) => constant += c * k * x,
            None => ts.push((v, c * k)),
        }
    }
    ts.sort_unstable_by_key(|t| t.0);
    let mut merged: Vec<(Val, f64)> = Vec::with_capacity(ts.len());
    for (v, c) in ts {
        match merged.last_mut() {
            Some(last) if last.0 == v => last.1 += c,
            _ => merged.push((v, c)),
        }
    }
    merged.retain(|t| t.1 != 0.0);
    match merged.as_slice() {
        [] if constant == 0.0 => return None,
        [] => return Some(b.constant(constant)),
        [(v, c)] if constant == 0.0 => {
            return Some(match *c {
                1.0 => *v,
                c => b.push(Inst::Prod {
                    coeff: F64(c),
                    factors: vec![(*v, 1)],
                }),
            });
        }
        _ => {}
    }
    let sign = if merged[0].1 < 0.0 { -1.0 } else { 1.0 };
    let s = b.push(Inst::Sum {
        constant: F64(sign * constant),
        terms: merged
            .into_iter()
            .map(|(v, c)| (v, F64(sign * c)))
            .collect(),
    });
    Some(if sign < 0.0 {
        b.push(Inst::Prod {
            coeff: F64(-1.0),
            factors: vec![(s, 1)],
        })
    } else {
        s
    })
}

/// `c Π bᵢ^eᵢ`, with repeated bases merged, constants folded and factors sorted.
fn prod(b: &mut Builder, coeff: f64, mut factors: Vec<(Val, i32)>) -> Val {
    let mut coeff = coeff;
    for f in factors.iter_mut() {
        let (v, c) = scaled(b, f.0);
        f.0 = v;
        coeff *= c.powi(f.1);
    }
    factors.sort_unstable_by_key(|f| f.0);
    let mut fs: Vec<(Val, i32)> = Vec::with_capacity(factors.len());
    for (v, k) in factors {
        if k == 0 {
            continue;
        }

        if let Some(c) = b.as_const(v) {
            let ck = c.powi(k);
            if ck.is_finite() && ck != 0.0 {
                coeff *= ck;
                continue;
            }
        }
        match fs.last_mut() {
            Some(last) if last.0 == v => last.1 += k,
            _ => fs.push((v, k)),
        }
    }
    fs.retain(|f| f.1 != 0);
    match fs.as_slice() {
        [] => b.constant(coeff),
        [(v, 1)] if coeff == 1.0 => *v,
        _ => b.push(Inst::Prod {
            coeff: F64(coeff),
            factors: fs,
        }),
    }
}

/// `outer · ȧ` (the chain rule), with a numeric factor.
fn chain(b: &mut Builder, c: f64, outer: Vec<(Val, i32)>, da: Val) -> Option<Val> {
    let mut fs = outer;
    fs.push((da, 1));
    Some(prod(b, c, fs))
}

/// `c₀ + Σ cᵢ vᵢ` as a new value (for `1 ± a²` and friends).
fn affine(b: &mut Builder, constant: f64, terms: Vec<(Val, f64)>) -> Val {
    b.push(Inst::Sum {
        constant: F64(constant),
        terms: terms.into_iter().map(|(v, c)| (v, F64(c))).collect(),
    })
}

fn square(b: &mut Builder, a: Val) -> Val {
    prod(b, 1.0, vec![(a, 2)])
}

/// The derivative of instruction `y` (its operands already mapped into the builder; `d`
/// gives their derivatives).
fn derive(b: &mut Builder, y: Val, inst: &Inst, d: &dyn Fn(Val) -> Option<Val>) -> Option<Val> {
    match *inst {
        Inst::Input(_) | Inst::Const(_) => None,
        Inst::Sum { ref terms, .. } => {
            let ts = terms
                .iter()
                .filter_map(|&(t, c)| d(t).map(|dt| (dt, c.0)))
                .collect();
            sum(b, ts)
        }
        Inst::Prod { coeff, ref factors } => {
            let mut parts: Vec<(Vec<(Val, i32)>, f64)> = Vec::new();
            for (i, &(bi, ki)) in factors.iter().enumerate() {
                let Some(dbi) = d(bi) else { continue };
                let mut fs: Vec<(Val, i32)> = factors
                    .iter()
                    .enumerate()
                    .map(|(j, &(bj, kj))| (bj, if i == j { kj - 1 } else { kj }))
                    .collect();
                fs.push((dbi, 1));
                parts.push((fs, coeff.0 * f64::from(ki)));
            }
            if parts.len() == 1 {
                let (fs, c) = parts.pop().expect("one part");
                return Some(prod(b, c, fs));
            }
            let ts = parts
                .into_iter()
                .map(|(fs, c)| (prod(b, 1.0, fs), c))
                .collect();
            sum(b, ts)
        }
        Inst::Add(x, z) | Inst::Sub(x, z) => {
            let s = if matches!(inst, Inst::Sub(..)) {
                -1.0
            } else {
                1.0
            };
            let ts = [(d(x), 1.0), (d(z), s)]
                .into_iter()
                .filter_map(|(v, c)| v.map(|v| (v, c)))
                .collect();
            sum(b, ts)
        }
        Inst::Neg(x) => d(x).map(|dx| prod(b, -1.0, vec![(dx, 1)])),
        Inst::Mul(x, z) => {
            let mut ts = Vec::new();
            if let Some(dx) = d(x) {
                ts.push((prod(b, 1.0, vec![(dx, 1), (z, 1)]), 1.0));
            }
            if let Some(dz) = d(z) {
                ts.push((prod(b, 1.0, vec![(x, 1), (dz, 1)]), 1.0));
            }
            sum(b, ts)
        }
        Inst::Div(x, z) => {
            let mut ts = Vec::new();
            if let Some(dx) = d(x) {
                ts.push((prod(b, 1.0, vec![(dx, 1), (z, -1)]), 1.0));
            }
            if let Some(dz) = d(z) {
                ts.push((prod(b, 1.0, vec![(x, 1), (dz, 1), (z, -2)]), -1.0));
            }
            sum(b, ts)
        }
        Inst::Powi(x, k) => {
            let dx = d(x)?;
            chain(b, f64::from(k), vec![(x, k - 1)], dx)
        }
        // sin: the cosine is the next value.
        Inst::SinCos(a) => {
            let da = d(a)?;
            chain(b, 1.0, vec![(y + 1, 1)], da)
        }
        Inst::CosOf(s) => {
            let Inst::SinCos(a) = *b.inst(s) else {
                unreachable!("CosOf follows its SinCos")
            };
            let da = d(a)?;
            chain(b, -1.0, vec![(s, 1)], da)
        }
        Inst::Call(f, a) => {
            let da = d(a)?;
            derive_call(b, y, f, a, da)
        }
        Inst::Call2(f, a, c) => derive_call2(b, f, a, c, d),
    }
}

/// The derivative of `y = f(a)`, with `ȧ = da`.
fn derive_call(b: &mut Builder, y: Val, f: Func, a: Val, da: Val) -> Option<Val> {
    match f {
        Func::Sin => {
            let c = b.push(Inst::Call(Func::Cos, a));
            chain(b, 1.0, vec![(c, 1)], da)
        }
        Func::Cos => {
            let s = b.push(Inst::Call(Func::Sin, a));
            chain(b, -1.0, vec![(s, 1)], da)
        }
        // d tan = 1 + tan²
        Func::Tan => {
            let t2 = square(b, y);
            let o = affine(b, 1.0, vec![(t2, 1.0)]);
            chain(b, 1.0, vec![(o, 1)], da)
        }
        Func::Exp => chain(b, 1.0, vec![(y, 1)], da),
        Func::Log => chain(b, 1.0, vec![(a, -1)], da),
        // d √a = 1 / (2 √a)
        Func::Sqrt => chain(b, 0.5, vec![(y, -1)], da),
        // d asin = 1/√(1 − a²), d acos = −1/√(1 − a²)
        Func::Asin | Func::Acos => {
            let a2 = square(b, a);
            let r = affine(b, 1.0, vec![(a2, -1.0)]);
            let s = b.push(Inst::Call(Func::Sqrt, r));
            let c = if f == Func::Acos { -1.0 } else { 1.0 };
            chain(b, c, vec![(s, -1)], da)
        }
        // d atan = 1/(1 + a²)
        Func::Atan => {
            let a2 = square(b, a);
            let r = affine(b, 1.0, vec![(a2, 1.0)]);
            chain(b, 1.0, vec![(r, -1)], da)
        }
        Func::Sinh => {
            let c = b.push(Inst::Call(Func::Cosh, a));
            chain(b, 1.0, vec![(c, 1)], da)
        }
        Func::Cosh => {
            let s = b.push(Inst::Call(Func::Sinh, a));
            chain(b, 1.0, vec![(s, 1)], da)
        }
        // d tanh = 1 − tanh²
        Func::Tanh => {
            let t2 = square(b, y);
            let o = affine(b, 1.0, vec![(t2, -1.0)]);
            chain(b, 1.0, vec![(o, 1)], da)
        }
        Func::Abs => {
            let s = b.push(Inst::Call(Func::Sign, a));
            chain(b, 1.0, vec![(s, 1)], da)
        }
        Func::Sign | Func::Heaviside => None,
    }
}

/// The derivative of `f(a, c)` (`min`, `max`, `atan2`); `d` gives the operands' derivatives.
fn derive_call2(
    b: &mut Builder,
    f: Func2,
    a: Val,
    c: Val,
    d: &dyn Fn(Val) -> Option<Val>,
) -> Option<Val> {
    match f {
        Func2::Min | Func2::Max => {
            let (da, dc) = (d(a), d(c));
            if da.is_none() && dc.is_none() {
                return None;
            }
            let step = |b: &mut Builder, x: Val, z: Val| {
                let diff = affine(b, 0.0, vec![(x, 1.0), (z, -1.0)]);
                b.push(Inst::Call(Func::Heaviside, diff))
            };
            let mut ts = Vec::new();
            // H(c − a) is 1 where a is the smaller: it weighs ȧ in min, ċ in max.
            let (wa, wc) = if f == Func2::Min { (c, a) } else { (a, c) };
            if let Some(da) = da {
                let h = step(b, wa, wc);
                ts.push((prod(b, 1.0, vec![(h, 1), (da, 1)]), 1.0));
            }
            if let Some(dc) = dc {
                let h = step(b, wc, wa);
                ts.push((prod(b, 1.0, vec![(h, 1), (dc, 1)]), 1.0));
            }
            sum(b, ts)
        }
        Func2::Atan2 => {
            let (da, dc) = (d(a), d(c));
            if da.is_none() && dc.is_none() {
                return None;
            }
            let a2 = square(b, a);
            let c2 = square(b, c);
            let den = affine(b, 0.0, vec![(a2, 1.0), (c2, 1.0)]);
            let mut ts = Vec::new();
            if let Some(da) = da {
                ts.push((prod(b, 1.0, vec![(c, 1), (da, 1), (den, -1)]), 1.0));
            }
            if let Some(dc) = dc {
                ts.push((prod(b, 1.0, vec![(a, 1), (dc, 1), (den, -1)]), -1.0));
            }
            sum(b, ts)
        }
    }
}

/// Which of the `m` inputs each value depends on: `words` 64-bit words per value.
struct Deps {
    words: usize,
    bits: Vec<u64>,
}

impl Deps {
    fn of(p: &Program, wrt: &[Var]) -> Deps {
        let words = wrt.len().div_ceil(64).max(1);
        let mut bits = vec![0u64; p.insts.len() * words];
        for (i, inst) in p.insts.iter().enumerate() {
            if let Inst::Input(v) = inst {
                for (k, w) in wrt.iter().enumerate() {
                    if w == v {
                        bits[i * words + k / 64] |= 1 << (k % 64);
                    }
                }
            }
            inst.for_each_operand(|a| {
                for w in 0..words {
                    bits[i * words + w] |= bits[a as usize * words + w];
                }
            });
        }
        Deps { words, bits }
    }

    fn has(&self, v: usize, k: usize) -> bool {
        self.bits[v * self.words + k / 64] & (1 << (k % 64)) != 0
    }
}

/// The Jacobian of all of `p`'s outputs (their entries in order, row-major, as the rows)
/// with respect to `wrt` (the columns), as a program with one output `name` of
/// `entries × wrt.len()`. `p` is kept as the primal part; run [`super::optimize`] on the
/// result.
pub(crate) fn jacobian(p: &Program, wrt: &[Var], name: &str) -> Program {
    // The primal program, copied. A program built through a `Builder` has no duplicate
    // instructions, so the copy keeps every value number; any other is renumbered first.
    let mut b = Builder::with_capacity(p.insts.len());
    for (i, inst) in p.insts.iter().enumerate() {
        let v = match inst {
            Inst::SinCos(a) => b.sin_cos(*a).0,
            Inst::CosOf(s) => s + 1,
            other => b.push(other.clone()),
        };
        if v as usize != i {
            return jacobian(&super::dce::run(p), wrt, name);
        }
    }
    let entries: Vec<Val> = p.outputs.iter().flat_map(|o| o.data.clone()).collect();
    let deps = Deps::of(p, wrt);
    let m = wrt.len();
    let zero = b.constant(0.0);
    let one = b.constant(1.0);
    let mut data = vec![zero; entries.len() * m];
    let mut dv: Vec<Option<Val>> = vec![None; p.insts.len()];
    let mut touched = Vec::new();
    for (k, w) in wrt.iter().enumerate() {
        for (i, inst) in p.insts.iter().enumerate() {
            if !deps.has(i, k) {
                continue;
            }
            dv[i] = match inst {
                Inst::Input(v) if v == w => Some(one),
                _ => {
                    let d = |v: Val| {
                        if deps.has(v as usize, k) {
                            dv[v as usize]
                        } else {
                            None
                        }
                    };
                    derive(&mut b, i as Val, inst, &d)
                }
            };
            touched.push(i);
        }
        for (r, &e) in entries.iter().enumerate() {
            if deps.has(e as usize, k) {
                if let Some(d) = dv[e as usize] {
                    data[r * m + k] = d;
                }
            }
        }
        for i in touched.drain(..) {
            dv[i] = None;
        }
    }
    let out = Output {
        name: name.to_string(),
        rows: entries.len(),
        cols: m,
        data,
    };
    b.finish(vec![out])
}
