//! Common arguments of sums and of products, shared across instructions.
//!
//! [`super::partial_sums`] reuses a sum (product) that is already a *subset* of another one;
//! this pass also shares what two instructions have *in common* when neither contains the
//! other (the idea of SymPy's `cse`, `match_common_args`). For products
//! `A = a·b·c·x` and `B = a·b·c·y` it defines `C = a·b·c` and rewrites `A = C·x`, `B = C·y`:
//! with `k` common factors that is `k − 1` multiplications saved. For sums the terms match
//! with their coefficients **up to one common sign**: `A = p + q − s + x` and
//! `B = −p − q + s + y` share `C = p + q − s`, `A = C + x`, `B = −C + y` (Kane's method
//! writes a generalized force with opposite signs in two rows, and `u₁ − u₂` beside
//! `u₂ − u₁`).
//!
//! The greedy order: the instructions of one kind, fewest operands first (so that a whole
//! instruction that is common to a larger one is reused, not rebuilt); for each, the later
//! ones sharing at least two operands with it are taken fewest shared first, and every later
//! candidate that contains the whole common part is rewritten to use it too. The common
//! part becomes an operand like any other, so it is matched again by the instructions still
//! to come (nested sharing: `a·b`, then `(a·b)·c`). A common sum is oriented so that most of
//! its terms are positive (its users carry the sign; a sum with only negative terms would
//! cost a negation). The candidate search scans posting lists (operand → instructions),
//! rarest operands first, at most [`SCAN_BUDGET`] entries per instruction, so the pass stays
//! near-linear on large programs.
//!
//! Exact in real arithmetic (associativity and commutativity of `+` and `·`); in `f64` the
//! values differ by rounding only. Instructions are rebuilt with each operand named once
//! ([`super::repeated`]), and an instruction defined after its new user is moved before it
//! (its operands are the user's, so they are defined earlier).

mod emit;

use super::{Builder, Inst, Program, Val, remap_outputs};
use crate::expr::hash::FxHashMap;

/// Posting-list entries scanned per instruction.
const SCAN_BUDGET: usize = 256;
/// Candidates (instructions sharing two operands or more) tried per instruction.
const CANDIDATE_BUDGET: usize = 16;

/// An operand with its weight: the exponent (products) or the coefficient's magnitude
/// (sums, as bits).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
struct Key {
    op: Val,
    w: u64,
}

/// An operand of a set; `neg`: the coefficient is negative (sums only).
#[derive(Clone, Copy, Debug)]
struct Item {
    key: Key,
    neg: bool,
}

/// One instruction's operands as a set (sorted by key) while the pass runs.
struct Set {
    inst: Val,
    items: Vec<Item>,
    /// Constant part zero (sums) or coefficient one (products): the instruction equals the
    /// combination of its items, so it can itself be the common part.
    pure: bool,
    /// A sum with a positive constant part (it absorbs a negation: `c − t`).
    positive_constant: bool,
    changed: bool,
}

impl Set {
    fn find(&self, key: Key) -> Option<&Item> {
        self.items
            .binary_search_by_key(&key, |it| it.key)
            .ok()
            .map(|i| &self.items[i])
    }

    /// Remove `common` (known to be contained with the relative sign `rel`) and add `part`
    /// with the sign `sign`, merging with an item on the same operand.
    fn replace(&mut self, common: &[Item], part: Val, w: u64, sign: bool, is_prod: bool) {
        self.items
            .retain(|it| common.binary_search_by_key(&it.key, |c| c.key).is_err());
        self.changed = true;
        if let Some(pos) = self.items.iter().position(|it| it.key.op == part) {
            let old = self.items.remove(pos);
            let merged = if is_prod {
                let e = old.key.w as i64 + w as i64;
                (e != 0).then_some(Item {
                    key: Key {
                        op: part,
                        w: e as u64,
                    },
                    neg: false,
                })
            } else {
                let signed = |it: Item| f64::from_bits(it.key.w) * if it.neg { -1.0 } else { 1.0 };
                let new = Item {
                    key: Key { op: part, w },
                    neg: sign,
                };
                let c = signed(old) + signed(new);
                (c != 0.0).then_some(Item {
                    key: Key {
                        op: part,
                        w: c.abs().to_bits(),
                    },
                    neg: c < 0.0,
                })
            };
            if let Some(it) = merged {
                self.insert(it);
            }
            return;
        }
        self.insert(Item {
            key: Key { op: part, w },
            neg: sign,
        });
    }

    fn insert(&mut self, it: Item) {
        let at = self.items.partition_point(|x| x.key < it.key);
        self.items.insert(at, it);
    }
}

/// The items `a` and `b` share, with `a`'s signs, and whether `b` has them negated: the
/// larger of the groups of equal and of opposite relative sign.
fn common(a: &[Item], b: &[Item]) -> (Vec<Item>, bool) {
    let (mut same, mut opposite) = (Vec::new(), Vec::new());
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        match a[i].key.cmp(&b[j].key) {
            std::cmp::Ordering::Less => i += 1,
            std::cmp::Ordering::Greater => j += 1,
            std::cmp::Ordering::Equal => {
                if a[i].neg == b[j].neg {
                    same.push(a[i]);
                } else {
                    opposite.push(a[i]);
                }
                i += 1;
                j += 1;
            }
        }
    }
    if opposite.len() > same.len() {
        (opposite, true)
    } else {
        (same, false)
    }
}

/// Does `s` contain all of `common`, each with the same relative sign? Returns that sign.
fn contains(s: &Set, common: &[Item]) -> Option<bool> {
    let mut rel = None;
    for c in common {
        let it = s.find(c.key)?;
        let r = it.neg != c.neg;
        if *rel.get_or_insert(r) != r {
            return None;
        }
    }
    rel
}

/// Should a new common sum be `−common` (its users then carry the opposite sign)? A sum
/// whose terms are all negative costs a negation once it is binary: choose the orientation
/// that leaves fewer such sums among the part and its users (`(set, relative sign)`), then
/// the one with fewer negative terms in the part.
fn orient(sets: &[Set], common: &[Item], users: &[(u32, bool)]) -> bool {
    let in_common = |it: &Item| common.binary_search_by_key(&it.key, |c| c.key).is_ok();
    let negative_rest: Vec<bool> = users
        .iter()
        .map(|&(u, _)| {
            let s = &sets[u as usize];
            !s.positive_constant && s.items.iter().filter(|it| !in_common(it)).all(|it| it.neg)
        })
        .collect();
    let cost = |flip: bool| {
        let negs = common.iter().filter(|c| c.neg != flip).count();
        let users = users
            .iter()
            .zip(&negative_rest)
            .filter(|&(&(_, r), &rest)| rest && (r != flip))
            .count();
        (usize::from(negs == common.len()) + users, negs)
    };
    cost(true) < cost(false)
}

/// The sets of one kind, fewest items first.
fn sets_of(p: &Program, live: &[bool], is_prod: bool) -> Vec<Set> {
    let mut sets: Vec<Set> = Vec::new();
    for (i, inst) in p.insts.iter().enumerate() {
        if !live[i] {
            continue;
        }
        let positive_constant = matches!(inst, Inst::Sum { constant, .. } if constant.0 > 0.0);
        let (items, pure): (Vec<Item>, bool) = match (inst, is_prod) {
            (Inst::Sum { constant, terms }, false) if terms.len() >= 2 => (
                terms
                    .iter()
                    .map(|&(t, c)| Item {
                        key: Key {
                            op: t,
                            w: c.0.abs().to_bits(),
                        },
                        neg: c.0 < 0.0,
                    })
                    .collect(),
                constant.0 == 0.0,
            ),
            (Inst::Prod { coeff, factors }, true) if factors.len() >= 2 => (
                factors
                    .iter()
                    .map(|&(b, k)| Item {
                        key: Key {
                            op: b,
                            w: k as i64 as u64,
                        },
                        neg: false,
                    })
                    .collect(),
                coeff.0 == 1.0,
            ),
            _ => continue,
        };
        let mut items = items;
        items.sort_by_key(|it| it.key);
        sets.push(Set {
            inst: i as Val,
            items,
            pure,
            positive_constant,
            changed: false,
        });
    }
    sets.sort_by_key(|s| (s.items.len(), s.inst));
    sets
}

/// The common parts found for one kind: each is `(items, is_prod)`, numbered from
/// `first_part` on (values past the program's instructions).
struct Shared {
    sets: Vec<Set>,
    parts: Vec<(Vec<Item>, bool)>,
}

/// The instructions (set positions) sharing at least two items with set `i`, later in the
/// order, fewest shared first.
fn candidates(sets: &[Set], index: &FxHashMap<Key, Vec<u32>>, i: usize) -> Vec<u32> {
    let mut keys: Vec<(usize, Key)> = sets[i]
        .items
        .iter()
        .filter_map(|it| index.get(&it.key).map(|l| (l.len(), it.key)))
        .collect();
    keys.sort_unstable();
    let mut counts: FxHashMap<u32, u32> = FxHashMap::default();
    let mut scanned = 0;
    'keys: for (_, key) in keys {
        let list = &index[&key];
        let start = list.partition_point(|&j| j as usize <= i);
        for &j in &list[start..] {
            scanned += 1;
            if scanned > SCAN_BUDGET {
                break 'keys;
            }
            if sets[j as usize].find(key).is_some() {
                *counts.entry(j).or_default() += 1;
            }
        }
    }
    let mut cands: Vec<(u32, u32)> = counts
        .into_iter()
        .filter(|&(_, c)| c >= 2)
        .map(|(j, c)| (c, j))
        .collect();
    cands.sort_unstable();
    cands.truncate(CANDIDATE_BUDGET);
    cands.into_iter().map(|(_, j)| j).collect()
}

/// Find the common parts of one kind (`is_prod`); new parts are numbered from `next`.
fn share(p: &Program, live: &[bool], is_prod: bool, next: Val) -> Shared {
    let mut sets = sets_of(p, live, is_prod);
    let mut index: FxHashMap<Key, Vec<u32>> = FxHashMap::default();
    for (pos, s) in sets.iter().enumerate() {
        for it in &s.items {
            index.entry(it.key).or_default().push(pos as u32);
        }
    }
    let mut parts: Vec<(Vec<Item>, bool)> = Vec::new();
    let unit = if is_prod { 1u64 } else { 1.0f64.to_bits() };
    for i in 0..sets.len() {
        let cands = candidates(&sets, &index, i);
        for (n, &j) in cands.iter().enumerate() {
            let (com, rel) = common(&sets[i].items, &sets[j as usize].items);
            if com.len() < 2 {
                continue;
            }
            let whole = com.len() == sets[i].items.len() && sets[i].pure;
            let mut users = if whole {
                vec![]
            } else {
                vec![(i as u32, false)]
            };
            users.push((j, rel));
            for &k in &cands[n + 1..] {
                if let Some(r) = contains(&sets[k as usize], &com) {
                    users.push((k, r));
                }
            }
            let flip = !whole && !is_prod && orient(&sets, &com, &users);
            let part = if whole {
                sets[i].inst
            } else {
                let items = com
                    .iter()
                    .map(|c| Item {
                        neg: c.neg != flip,
                        ..*c
                    })
                    .collect();
                parts.push((items, is_prod));
                next + parts.len() as Val - 1
            };
            let list = index.entry(Key { op: part, w: unit }).or_default();
            for (k, r) in users {
                sets[k as usize].replace(&com, part, unit, r != flip, is_prod);
                list.push(k);
            }
            list.sort_unstable();
            list.dedup();
        }
    }
    Shared { sets, parts }
}

/// Programs with more instructions are left as they are: on the seed's large Jacobians at
/// 100 links the search made the whole derivation about 1.6× slower, for programs whose
/// cost is dominated by their size, not by shared factors.
const MAX_INSTRUCTIONS: usize = 20_000;

/// Run the pass.
pub(crate) fn run(p: &Program) -> Program {
    if p.insts.len() > MAX_INSTRUCTIONS {
        return p.clone();
    }
    let live = super::dce::live(p);
    let n = p.insts.len() as Val;
    let prods = share(p, &live, true, n);
    let sums = share(p, &live, false, n + prods.parts.len() as Val);
    let mut rewritten = FxHashMap::default();
    for s in prods.sets.into_iter().chain(sums.sets) {
        if s.changed {
            rewritten.insert(s.inst, s.items);
        }
    }
    let parts: Vec<(Vec<Item>, bool)> = prods.parts.into_iter().chain(sums.parts).collect();
    let mut e = emit::Emitter {
        p,
        b: Builder::with_capacity(p.insts.len()),
        map: vec![None; p.insts.len()],
        rewritten,
        part_map: vec![None; parts.len()],
        parts,
    };
    for i in 0..p.insts.len() {
        e.emit(i as Val);
    }
    let map: Vec<Val> = e
        .map
        .iter()
        .map(|v| v.expect("every value emitted"))
        .collect();
    let outputs = remap_outputs(&p.outputs, &map);
    e.b.finish(outputs)
}
