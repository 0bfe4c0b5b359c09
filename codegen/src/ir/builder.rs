//! The program builder: instructions interned by hash, so that equal instructions get
//! one value.

use super::*;

/// Builds a program, interning instructions so that equal instructions get one value.
///
/// The intern table maps an instruction's hash to the last value with that hash; values
/// with equal hashes are chained through `next`, so each instruction is stored once.
#[derive(Default)]
pub struct Builder {
    pub(super) insts: Vec<Inst>,
    pub(super) heads: FxHashMap<u64, Val>,
    pub(super) next: Vec<Val>,
}

const NONE: Val = Val::MAX;

fn hash_of(inst: &Inst) -> u64 {
    let mut h = crate::expr::hash::FxHasher::default();
    inst.hash(&mut h);
    h.finish()
}

impl Builder {
    /// An empty builder.
    pub fn new() -> Builder {
        Builder::default()
    }

    /// An empty builder with room for `n` instructions (a pass rebuilding an `n`-instruction
    /// program grows no table).
    pub fn with_capacity(n: usize) -> Builder {
        Builder {
            insts: Vec::with_capacity(n),
            heads: FxHashMap::with_capacity_and_hasher(n, Default::default()),
            next: Vec::with_capacity(n),
        }
    }

    /// The instruction defining `v`.
    pub fn inst(&self, v: Val) -> &Inst {
        &self.insts[v as usize]
    }

    /// The constant value of `v`, if it is a constant.
    pub fn as_const(&self, v: Val) -> Option<f64> {
        match self.inst(v) {
            Inst::Const(c) => Some(c.0),
            _ => None,
        }
    }

    fn find(&self, h: u64, inst: &Inst) -> Option<Val> {
        let mut v = *self.heads.get(&h)?;
        while v != NONE {
            if self.insts[v as usize] == *inst {
                return Some(v);
            }
            v = self.next[v as usize];
        }
        None
    }

    fn append(&mut self, h: u64, inst: Inst) -> Val {
        let v = self.insts.len() as Val;
        self.insts.push(inst);
        let prev = self.heads.insert(h, v).unwrap_or(NONE);
        self.next.push(prev);
        v
    }

    /// Intern `inst` (a `SinCos` must be pushed with [`Builder::sin_cos`]).
    pub fn push(&mut self, inst: Inst) -> Val {
        debug_assert!(!matches!(inst, Inst::SinCos(_) | Inst::CosOf(_)));
        let h = hash_of(&inst);
        if let Some(v) = self.find(h, &inst) {
            return v;
        }
        self.append(h, inst)
    }

    /// Append `inst` without looking it up: the caller knows it is new (a program that is
    /// already interned, copied in order with an injective renumbering).
    pub(crate) fn push_new(&mut self, inst: Inst) -> Val {
        let h = hash_of(&inst);
        self.append(h, inst)
    }

    /// The constant `c` (must be finite).
    pub fn constant(&mut self, c: f64) -> Val {
        // −0.0 and 0.0 are one constant.
        let c = if c == 0.0 { 0.0 } else { c };
        self.push(Inst::Const(F64(c)))
    }

    /// `(sin a, cos a)` by one `sin_cos`.
    pub fn sin_cos(&mut self, a: Val) -> (Val, Val) {
        let inst = Inst::SinCos(a);
        let h = hash_of(&inst);
        if let Some(s) = self.find(h, &inst) {
            return (s, s + 1);
        }
        let s = self.append(h, inst);
        // The cosine half is never looked up: it is always `s + 1`.
        self.insts.push(Inst::CosOf(s));
        self.next.push(NONE);
        (s, s + 1)
    }

    /// Finish with the given outputs.
    pub fn finish(self, outputs: Vec<Output>) -> Program {
        Program {
            insts: self.insts,
            outputs,
        }
    }

    /// Number of instructions so far.
    pub fn len(&self) -> usize {
        self.insts.len()
    }

    /// Whether no instruction was pushed yet.
    pub fn is_empty(&self) -> bool {
        self.insts.is_empty()
    }
}
