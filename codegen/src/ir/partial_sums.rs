//! Common partial sums and products.
//!
//! The DAG shares equal subexpressions, but not a sum that is *part of* another sum: in the
//! cart pendulum every mass-matrix entry carries a suffix sum of masses
//! `S_k = m_k + m_{k+1} + … + m_n`, and each `S_k` is a separate node. This pass rewrites
//! every n-ary [`Inst::Sum`] `A` as `A = B₁ + B₂ + … + rest`, where the `Bᵢ` are existing sums
//! (constant part zero, at least two terms) whose terms, with the same coefficients, are
//! pairwise disjoint subsets of `A`'s terms, chosen greedily largest first. Then
//! `S_k = S_{k+1} + m_k` costs one addition: the suffix sums are computed incrementally.
//! Products are treated the same way (`A = c · B₁ · … · rest` for existing coefficient-free
//! products `Bᵢ` whose factors, with the same exponents, are in `A`).
//!
//! Candidates are found with an index that files every sum under its rarest
//! `(term, coefficient)`: a subset of `A` has its rarest term in `A`, so the lists of `A`'s
//! terms hold every candidate, and each is checked against `A`'s term set. The scan is capped
//! per instruction so the pass stays near-linear.
//! A `B` defined after `A` is moved before it (its terms are `A`'s, so they are defined
//! earlier), which keeps the program a valid schedule. A reused part can equal one of the
//! operands left over; they are merged ([`super::repeated`]), so every instruction still
//! names each operand once.

use super::repeated::{merge_factors, merge_terms};
use super::{Builder, F64, Inst, Program, Val, remap_outputs};
use crate::expr::hash::{FxHashMap, FxHashSet};

/// Upper bound on posting-list entries scanned per search.
const SCAN_BUDGET: usize = 4_000;

/// A set-like view of an n-ary instruction: `(operand, coefficient-or-exponent bits)`.
fn items(inst: &Inst) -> Option<Vec<(Val, u64)>> {
    match inst {
        Inst::Sum { terms, .. } => Some(terms.iter().map(|&(t, c)| (t, c.0.to_bits())).collect()),
        Inst::Prod { factors, .. } => {
            Some(factors.iter().map(|&(b, k)| (b, k as i64 as u64)).collect())
        }
        _ => None,
    }
}

/// Can `inst` be reused inside a larger instruction of its kind?
fn reusable(inst: &Inst) -> bool {
    match inst {
        Inst::Sum { constant, terms } => constant.0 == 0.0 && terms.len() >= 2,
        Inst::Prod { coeff, factors } => coeff.0 == 1.0 && factors.len() >= 2,
        _ => false,
    }
}

struct Index {
    /// Each reusable instruction, filed under its rarest `(kind, operand, exponent)` key:
    /// a subset of `A` must have its rarest key in `A`, so scanning the lists of `A`'s keys
    /// finds every candidate, each list entry at most once.
    by_rarest: FxHashMap<(bool, Val, u64), Vec<Val>>,
    /// Number of items of each instruction (0 for those not indexed).
    size: Vec<u32>,
}

impl Index {
    fn build(p: &Program) -> Index {
        let mut freq: FxHashMap<(bool, Val, u64), usize> = FxHashMap::default();
        for inst in &p.insts {
            if reusable(inst) {
                let is_prod = matches!(inst, Inst::Prod { .. });
                for (v, k) in items(inst).expect("n-ary") {
                    *freq.entry((is_prod, v, k)).or_default() += 1;
                }
            }
        }
        let mut by_rarest: FxHashMap<(bool, Val, u64), Vec<Val>> = FxHashMap::default();
        let mut size = vec![0u32; p.insts.len()];
        for (i, inst) in p.insts.iter().enumerate() {
            if !reusable(inst) {
                continue;
            }
            let is_prod = matches!(inst, Inst::Prod { .. });
            let it = items(inst).expect("n-ary");
            size[i] = it.len() as u32;
            let rarest = it
                .iter()
                .map(|&(v, k)| (freq[&(is_prod, v, k)], v, k))
                .min()
                .expect("at least two items");
            by_rarest
                .entry((is_prod, rarest.1, rarest.2))
                .or_default()
                .push(i as Val);
        }
        Index { by_rarest, size }
    }
}

struct Rewriter<'a> {
    p: &'a Program,
    index: Index,
    b: Builder,
    map: Vec<Option<Val>>,
}

impl Rewriter<'_> {
    fn emit(&mut self, old: Val) -> Val {
        if let Some(v) = self.map[old as usize] {
            return v;
        }
        let inst = &self.p.insts[old as usize];
        let new = match inst {
            Inst::Sum { .. } | Inst::Prod { .. } => self.emit_nary(old),
            Inst::SinCos(a) => {
                let a = self.emit(*a);
                let (s, c) = self.b.sin_cos(a);
                self.map[old as usize + 1] = Some(c);
                s
            }
            Inst::CosOf(s) => self.emit(*s) + 1,
            other => {
                let m = other.map(|a| self.map[a as usize].expect("operand emitted"));
                self.b.push(m)
            }
        };
        self.map[old as usize] = Some(new);
        new
    }

    fn emit_nary(&mut self, old: Val) -> Val {
        let inst = self.p.insts[old as usize].clone();
        let (chosen, rest) = decompose(&self.index, self.p, old, &inst);
        let parts: Vec<Val> = chosen.iter().map(|&c| self.emit(c)).collect();
        match inst {
            Inst::Sum { constant, .. } => {
                let mut terms: Vec<(Val, F64)> = parts.iter().map(|&v| (v, F64(1.0))).collect();
                for (t, bits) in rest {
                    terms.push((self.emit(t), F64(f64::from_bits(bits))));
                }
                // A reused sum can be one of the terms left over (`x + y + B` with
                // `B = x + y` is `B + B`): merged, so the sum names each term once.
                merge_terms(&mut terms);
                if terms.is_empty() {
                    return self.b.constant(constant.0);
                }
                self.b.push(Inst::Sum { constant, terms })
            }
            Inst::Prod { coeff, .. } => {
                let mut factors: Vec<(Val, i32)> = parts.iter().map(|&v| (v, 1)).collect();
                for (f, bits) in rest {
                    factors.push((self.emit(f), bits as i64 as i32));
                }
                // A reused product can be one of the factors left over (`a·b·P` with
                // `P = a·b` is `P·P`): merged to `P²`, so the product names each base once.
                merge_factors(&mut factors);
                if factors.is_empty() {
                    return self.b.constant(coeff.0);
                }
                self.b.push(Inst::Prod { coeff, factors })
            }
            _ => unreachable!(),
        }
    }
}

/// Are all items of the n-ary `inst` in `set`? (No allocation: this is the inner loop.)
fn all_in(inst: &Inst, set: &FxHashSet<(Val, u64)>) -> bool {
    match inst {
        Inst::Sum { terms, .. } => terms
            .iter()
            .all(|&(t, c)| set.contains(&(t, c.0.to_bits()))),
        Inst::Prod { factors, .. } => factors
            .iter()
            .all(|&(b, k)| set.contains(&(b, k as i64 as u64))),
        _ => false,
    }
}

/// Disjoint existing subsets covering part of instruction `a`, largest first (ties to the
/// lowest value), and the items left over.
fn decompose(index: &Index, p: &Program, a: Val, inst: &Inst) -> (Vec<Val>, Vec<(Val, u64)>) {
    let is_prod = matches!(inst, Inst::Prod { .. });
    let all = items(inst).expect("n-ary");
    let n = all.len();
    let mut remaining: FxHashSet<(Val, u64)> = all.iter().copied().collect();
    let mut chosen = Vec::new();
    while remaining.len() >= 2 {
        let mut best: Option<(usize, std::cmp::Reverse<Val>)> = None;
        let mut scanned = 0;
        'keys: for key in &all {
            if !remaining.contains(key) {
                continue;
            }
            let Some(list) = index.by_rarest.get(&(is_prod, key.0, key.1)) else {
                continue;
            };
            for &c in list {
                scanned += 1;
                if scanned > SCAN_BUDGET {
                    break 'keys;
                }
                let s = index.size[c as usize] as usize;
                if c == a || s >= n || s > remaining.len() {
                    continue;
                }
                let cand = (s, std::cmp::Reverse(c));
                if best.is_some_and(|b| b >= cand) {
                    continue;
                }
                let fits = all_in(&p.insts[c as usize], &remaining);
                if fits {
                    best = Some(cand);
                }
            }
        }
        let Some((_, std::cmp::Reverse(c))) = best else {
            break;
        };
        chosen.push(c);
        for key in items(&p.insts[c as usize]).expect("n-ary") {
            remaining.remove(&key);
        }
    }
    let rest = all.into_iter().filter(|x| remaining.contains(x)).collect();
    (chosen, rest)
}

/// Run the pass.
pub(crate) fn run(p: &Program) -> Program {
    let index = Index::build(p);
    let mut r = Rewriter {
        p,
        index,
        b: Builder::with_capacity(p.insts.len()),
        map: vec![None; p.insts.len()],
    };
    for i in 0..p.insts.len() {
        r.emit(i as Val);
    }
    let map: Vec<Val> = r
        .map
        .iter()
        .map(|v| v.expect("every value emitted"))
        .collect();
    let outputs = remap_outputs(&p.outputs, &map);
    r.b.finish(outputs)
}
