//! Dead-code removal: keep only the instructions some output depends on, renumbered in
//! their original order (which stays a valid schedule). A `SinCos` whose sine is dead but
//! whose cosine is live is kept with its `CosOf` (the pair is one instruction); a pair of
//! which only one half is used is split back into a single call by [`super::sin_cos`]'s
//! rule that only pairs with both halves live are formed.

use super::{Builder, Inst, Program, Val, remap_outputs};

/// Which instructions the outputs depend on.
pub(crate) fn live(p: &Program) -> Vec<bool> {
    let mut live = vec![false; p.insts.len()];
    for o in &p.outputs {
        for &v in &o.data {
            live[v as usize] = true;
        }
    }
    for i in (0..p.insts.len()).rev() {
        if !live[i] {
            continue;
        }
        p.insts[i].for_each_operand(|a| live[a as usize] = true);
    }
    // A live sine keeps its cosine: the pair is emitted as one statement.
    for i in 0..p.insts.len() {
        if live[i] && matches!(p.insts[i], Inst::SinCos(_)) {
            live[i + 1] = true;
        }
    }
    live
}

/// Remove dead instructions.
pub(crate) fn run(p: &Program) -> Program {
    let live = live(p);
    let mut b = Builder::with_capacity(p.insts.len());
    let mut map: Vec<Val> = vec![Val::MAX; p.insts.len()];
    for (i, inst) in p.insts.iter().enumerate() {
        if !live[i] {
            continue;
        }
        let m = inst.map(|a| map[a as usize]);
        // The program is interned and the renumbering injective, so nothing merges.
        map[i] = match m {
            Inst::SinCos(a) => b.sin_cos(a).0,
            Inst::CosOf(s) => s + 1,
            other => b.push_new(other),
        };
    }
    let outputs = remap_outputs(&p.outputs, &map);
    b.finish(outputs)
}
