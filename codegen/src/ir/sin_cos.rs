//! `sin a` and `cos a` of the same argument computed once, by `f64::sin_cos`.
//!
//! When both `Call(Sin, a)` and `Call(Cos, a)` are in the program, both are replaced by one
//! [`Inst::SinCos`] `(sin a, cos a)` pair placed at the first of the two. A lone `sin` or
//! `cos` stays a single call.

use super::{Builder, Inst, Program, Val, remap_outputs};
use crate::expr::Func;
use crate::expr::hash::FxHashSet;

/// Run the pass.
pub(crate) fn run(p: &Program) -> Program {
    let mut sins = FxHashSet::default();
    let mut coss = FxHashSet::default();
    for inst in &p.insts {
        match inst {
            Inst::Call(Func::Sin, a) => {
                sins.insert(*a);
            }
            Inst::Call(Func::Cos, a) => {
                coss.insert(*a);
            }
            _ => {}
        }
    }
    let both: FxHashSet<Val> = sins.intersection(&coss).copied().collect();
    let mut b = Builder::with_capacity(p.insts.len());
    let mut map: Vec<Val> = Vec::with_capacity(p.insts.len());
    for inst in &p.insts {
        let v = match inst {
            Inst::Call(f @ (Func::Sin | Func::Cos), a) if both.contains(a) => {
                let (s, c) = b.sin_cos(map[*a as usize]);
                if *f == Func::Sin { s } else { c }
            }
            Inst::SinCos(a) => b.sin_cos(map[*a as usize]).0,
            Inst::CosOf(s) => map[*s as usize] + 1,
            other => {
                let m = other.map(|a| map[a as usize]);
                b.push(m)
            }
        };
        map.push(v);
    }
    let outputs = remap_outputs(&p.outputs, &map);
    b.finish(outputs)
}
