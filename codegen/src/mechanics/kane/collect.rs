//! Collecting sums linearly in the masses, so that the sums over bodies of Kane's method
//! group equal terms: `Σᵢ mᵢ X = (Σᵢ mᵢ) X` is one DAG node, and the n-link chain's `M` and
//! `f` have O(n²) terms rather than O(n³).

use crate::expr::hash::{FxHashMap, FxHashSet};
use crate::expr::{Context, ExprId, Node, Rational};

/// `Σ terms`, collected linearly in the symbols `syms` (see the module docs).
pub fn collect_linear(ctx: &mut Context, terms: Vec<ExprId>, syms: &FxHashSet<ExprId>) -> ExprId {
    let s = ctx.sum(terms);
    let Node::Add { constant, terms } = ctx.node(s).clone() else {
        return s;
    };
    // rest -> [(symbol, coefficient)], in order of first appearance (deterministic).
    let mut index: FxHashMap<ExprId, usize> = FxHashMap::default();
    let mut groups: Vec<(ExprId, Vec<(ExprId, Rational)>)> = Vec::new();
    let mut other: Vec<ExprId> = vec![ctx.num(constant)];
    for &(mono, c) in terms.iter() {
        let split = if syms.contains(&mono) {
            Some((mono, ctx.one()))
        } else if let Node::Mul { factors, .. } = ctx.node(mono).clone() {
            factors
                .iter()
                .position(|&(b, k)| k == 1 && syms.contains(&b))
                .map(|i| {
                    let rest: Vec<ExprId> = factors
                        .iter()
                        .enumerate()
                        .filter(|&(j, _)| j != i)
                        .map(|(_, &(b, k))| ctx.pow(b, k))
                        .collect();
                    (factors[i].0, ctx.product(rest))
                })
        } else {
            None
        };
        match split {
            Some((sym, rest)) => {
                let g = *index.entry(rest).or_insert_with(|| {
                    groups.push((rest, Vec::new()));
                    groups.len() - 1
                });
                groups[g].1.push((sym, c));
            }
            None => other.push(ctx.scale(mono, c)),
        }
    }
    for (rest, members) in groups {
        let c0 = members[0].1;
        let term = if members.iter().all(|m| m.1 == c0) {
            let ms = ctx.sum(members.iter().map(|m| m.0));
            let k = ctx.num(c0);
            ctx.product([k, rest, ms])
        } else {
            let parts: Vec<ExprId> = members.iter().map(|&(m, c)| ctx.scale(m, c)).collect();
            let ms = ctx.sum(parts);
            ctx.mul(rest, ms)
        };
        other.push(term);
    }
    ctx.sum(other)
}

/// `Σ mᵢ·tᵢ + Σ rest`, grouping the pairs `(mᵢ, tᵢ)` by the monomial of `tᵢ`:
/// `Σ_t c_t t (Σ_{i: tᵢ = c_t t} mᵢ)`. Equivalent to building every product and calling
/// [`collect_linear`], without interning the products first (which costs O(n³) nodes for
/// the chain's mass matrix).
pub(super) fn collect_pairs(
    ctx: &mut Context,
    pairs: Vec<(ExprId, ExprId)>,
    rest: Vec<ExprId>,
    syms: &FxHashSet<ExprId>,
) -> ExprId {
    let mut index: FxHashMap<ExprId, usize> = FxHashMap::default();
    let mut groups: Vec<(ExprId, Vec<(ExprId, Rational)>)> = Vec::new();
    let mut out = rest;
    for (m, t) in pairs {
        let (c, mono) = match ctx.node(t) {
            Node::Num(r) => (*r, ctx.one()),
            _ => {
                // Split off the numeric coefficient: t = c·mono.
                let k = ctx.coefficient(t);
                let mono = if k.is_one() {
                    t
                } else {
                    ctx.scale(t, k.recip().unwrap_or(Rational::ONE))
                };
                (k, mono)
            }
        };
        let g = *index.entry(mono).or_insert_with(|| {
            groups.push((mono, Vec::new()));
            groups.len() - 1
        });
        groups[g].1.push((m, c));
    }
    for (mono, members) in groups {
        let c0 = members[0].1;
        let term = if members.iter().all(|m| m.1 == c0) {
            let ms = ctx.sum(members.iter().map(|m| m.0));
            let k = ctx.num(c0);
            ctx.product([k, mono, ms])
        } else {
            let parts: Vec<ExprId> = members.iter().map(|&(m, c)| ctx.scale(m, c)).collect();
            let ms = ctx.sum(parts);
            ctx.mul(mono, ms)
        };
        out.push(term);
    }
    collect_linear(ctx, out, syms)
}

/// `m·t` as a pair to collect if `m` is a mass symbol, else as a built product.
pub(super) fn push_weighted(
    ctx: &mut Context,
    masses: &FxHashSet<ExprId>,
    m: ExprId,
    t: ExprId,
    pairs: &mut Vec<(ExprId, ExprId)>,
    terms: &mut Vec<ExprId>,
) {
    if masses.contains(&m) {
        pairs.push((m, t));
    } else {
        terms.push(ctx.mul(m, t));
    }
}
