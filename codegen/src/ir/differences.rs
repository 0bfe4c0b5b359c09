//! Opposite differences shared: `y − x` is `−(x − y)`.
//!
//! A binary program can hold both `d = x − y` and `e = y − x` (two sums that were equal up
//! to sign, each linearized on its own, or a negation turned around by
//! [`super::negation`]'s `−(a − b) = b − a`). When every use of `e` can take the sign
//! itself, `e` is dropped and its users rewritten to use `d`:
//!
//! ```text
//!     a + e = a − d,    e + a = a − d,    a − e = a + d
//! ```
//! (an output, a product or a call cannot absorb the sign, so `e` is then kept). Each
//! rewrite keeps its user one operation and removes `e`'s. Exact in IEEE arithmetic:
//! `y − x` and `x − y` are correctly rounded values of opposite reals, so they differ in sign
//! only, and `a + (−d) = a − d`. Of a pair, the difference defined later is the one dropped
//! when both could be; `d` may be defined after a user of `e`, and is then computed where
//! that user first needs it (its operands come before `e`).

use super::{Builder, Inst, Program, Val, remap_outputs};
use crate::expr::hash::FxHashMap;

/// Which differences to drop: `e ↦ d` with `e = −d`, every use of `e` absorbing the sign.
fn plan(p: &Program) -> FxHashMap<Val, (Val, Val)> {
    let live = super::dce::live(p);
    let mut subs: FxHashMap<(Val, Val), Val> = FxHashMap::default();
    for (i, inst) in p.insts.iter().enumerate() {
        if let (true, Inst::Sub(x, y)) = (live[i], inst) {
            subs.entry((*x, *y)).or_insert(i as Val);
        }
    }
    // A use absorbs the sign when it is `a + e`, `e + a` or `a − e` (with `a ≠ e`).
    let mut absorbs = vec![true; p.insts.len()];
    for (i, inst) in p.insts.iter().enumerate() {
        if !live[i] {
            continue;
        }
        match *inst {
            Inst::Add(a, b) if a != b => {}
            Inst::Sub(a, b) if a != b => absorbs[a as usize] = false,
            _ => inst.for_each_operand(|a| absorbs[a as usize] = false),
        }
    }
    for o in &p.outputs {
        for &v in &o.data {
            absorbs[v as usize] = false;
        }
    }
    let mut drop: FxHashMap<Val, (Val, Val)> = FxHashMap::default();
    let mut pairs: Vec<(Val, Val)> = subs
        .iter()
        .filter_map(|(&(x, y), &d)| subs.get(&(y, x)).map(|&e| (d, e)))
        .filter(|&(d, e)| d < e)
        .collect();
    pairs.sort_unstable();
    for (d, e) in pairs {
        let (keep, gone) = if absorbs[e as usize] {
            (d, e)
        } else if absorbs[d as usize] {
            (e, d)
        } else {
            continue;
        };
        let Inst::Sub(x, y) = p.insts[keep as usize] else {
            unreachable!("a difference");
        };
        drop.insert(gone, (x, y));
    }
    drop
}

/// Run the pass.
pub(crate) fn run(p: &Program) -> Program {
    let drop = plan(p);
    if drop.is_empty() {
        return p.clone();
    }
    let mut b = Builder::with_capacity(p.insts.len());
    let mut map: Vec<Val> = Vec::with_capacity(p.insts.len());
    // New value of a dropped difference → the kept one's operands (new values).
    let mut gone: FxHashMap<Val, (Val, Val)> = FxHashMap::default();
    for (i, inst) in p.insts.iter().enumerate() {
        let m = inst.map(|a| map[a as usize]);
        let kept = |v: Val| gone.get(&v).copied();
        let v = match m {
            Inst::SinCos(a) => b.sin_cos(a).0,
            Inst::CosOf(s) => s + 1,
            Inst::Add(a, e) | Inst::Add(e, a) if kept(e).is_some() && kept(a).is_none() => {
                let (x, y) = kept(e).expect("checked");
                let d = b.push(Inst::Sub(x, y));
                b.push(Inst::Sub(a, d))
            }
            Inst::Sub(a, e) if kept(e).is_some() => {
                let (x, y) = kept(e).expect("checked");
                let d = b.push(Inst::Sub(x, y));
                b.push(Inst::Add(a, d))
            }
            other => b.push(other),
        };
        if let Some(&(x, y)) = drop.get(&(i as Val)) {
            gone.insert(v, (map[x as usize], map[y as usize]));
        }
        map.push(v);
    }
    let outputs = remap_outputs(&p.outputs, &map);
    b.finish(outputs)
}
