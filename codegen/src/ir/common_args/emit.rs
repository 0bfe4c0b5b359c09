//! The rewrite of [`super`]: every instruction in order, the changed ones from their new
//! operand sets, each common part where its first user needs it.

use super::Item;
use crate::expr::hash::FxHashMap;
use crate::ir::repeated::{merge_factors, merge_terms};
use crate::ir::{Builder, F64, Inst, Program, Val};

pub(super) struct Emitter<'a> {
    pub(super) p: &'a Program,
    pub(super) b: Builder,
    pub(super) map: Vec<Option<Val>>,
    /// The new item sets of the changed instructions.
    pub(super) rewritten: FxHashMap<Val, Vec<Item>>,
    pub(super) parts: Vec<(Vec<Item>, bool)>,
    pub(super) part_map: Vec<Option<Val>>,
}

impl Emitter<'_> {
    fn value(&mut self, v: Val) -> Val {
        let n = self.p.insts.len() as Val;
        if v < n {
            return self.emit(v);
        }
        let k = (v - n) as usize;
        if let Some(x) = self.part_map[k] {
            return x;
        }
        let (items, is_prod) = self.parts[k].clone();
        let x = self.assemble(&items, is_prod, 0.0, 1.0);
        self.part_map[k] = Some(x);
        x
    }

    /// `constant + Σ ±w·op` or `coeff · Π op^w` from `items`.
    fn assemble(&mut self, items: &[Item], is_prod: bool, constant: f64, coeff: f64) -> Val {
        if is_prod {
            let mut factors: Vec<(Val, i32)> = items
                .iter()
                .map(|it| (self.value(it.key.op), it.key.w as i64 as i32))
                .collect();
            merge_factors(&mut factors);
            return match factors.as_slice() {
                [] => self.b.constant(coeff),
                [(v, 1)] if coeff == 1.0 => *v,
                _ => self.b.push(Inst::Prod {
                    coeff: F64(coeff),
                    factors,
                }),
            };
        }
        let mut terms: Vec<(Val, F64)> = items
            .iter()
            .map(|it| {
                let c = f64::from_bits(it.key.w);
                (self.value(it.key.op), F64(if it.neg { -c } else { c }))
            })
            .collect();
        merge_terms(&mut terms);
        match terms.as_slice() {
            [] => self.b.constant(constant),
            [(v, c)] if c.0 == 1.0 && constant == 0.0 => *v,
            _ => self.b.push(Inst::Sum {
                constant: F64(constant),
                terms,
            }),
        }
    }

    /// Push `inst`, merging operands that became one value (two instructions rewritten to
    /// the same one), so that it names each operand once.
    fn push_merged(&mut self, inst: Inst) -> Val {
        match inst {
            Inst::Sum {
                constant,
                mut terms,
            } => {
                merge_terms(&mut terms);
                if terms.is_empty() {
                    return self.b.constant(constant.0);
                }
                self.b.push(Inst::Sum { constant, terms })
            }
            Inst::Prod { coeff, mut factors } => {
                merge_factors(&mut factors);
                if factors.is_empty() {
                    return self.b.constant(coeff.0);
                }
                self.b.push(Inst::Prod { coeff, factors })
            }
            other => self.b.push(other),
        }
    }

    pub(super) fn emit(&mut self, old: Val) -> Val {
        if let Some(v) = self.map[old as usize] {
            return v;
        }
        let p = self.p;
        let new = match &p.insts[old as usize] {
            Inst::SinCos(a) => {
                let a = self.emit(*a);
                let (s, c) = self.b.sin_cos(a);
                self.map[old as usize + 1] = Some(c);
                s
            }
            Inst::CosOf(s) => self.emit(*s) + 1,
            inst => match self.rewritten.remove(&old) {
                Some(items) => match inst {
                    Inst::Sum { constant, .. } => self.assemble(&items, false, constant.0, 1.0),
                    Inst::Prod { coeff, .. } => self.assemble(&items, true, 0.0, coeff.0),
                    _ => unreachable!("only n-ary instructions are rewritten"),
                },
                None => {
                    // An instruction emitted early for a user defined before it: its
                    // operands may not be emitted yet.
                    inst.for_each_operand(|a| {
                        self.emit(a);
                    });
                    let m = inst.map(|a| self.map[a as usize].expect("operand emitted"));
                    self.push_merged(m)
                }
            },
        };
        self.map[old as usize] = Some(new);
        new
    }
}
