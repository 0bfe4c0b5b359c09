//! The interpreter's fast form of a [`Program`]: its instructions scheduled into runs of
//! one operation each, over a renumbered register file.
//!
//! [`interp`](super::interp) dispatches on every instruction, which costs a hard-to-predict
//! branch per operation. A [`Tape`] is built once per program: constants and inputs get the
//! first registers, then a list scheduler repeatedly takes *every* ready instruction of the
//! operation class (`+`, `×`, `sin_cos`, `powi`, one elementary function, …) that has the
//! most ready ones, adds each instruction of that class that becomes ready meanwhile (so a
//! chain of additions is one run), and gives them consecutive registers. Evaluation is one
//! tight loop per run (`v[base + k] = v[a[k]] ⊙ v[b[k]]`, in order).
//!
//! Only the order of independent instructions changes: every value is still computed by the
//! same IEEE operation on the same operands (`a + b`, `a.powi(k)`, `a.sin_cos()`, …) as the
//! emitted code computes it, so the results are bit for bit those of
//! [`interpret_into`] and of the generated code. Programs still holding
//! n-ary [`Inst::Sum`]/[`Inst::Prod`] (before [`binarize`](super::binarize)) are not
//! scheduled: [`Tape::run_into`] hands them to [`interpret_into`].

use super::interp::{Args, call, input, interpret_into};
use super::{Inst, Program, Var};
use crate::expr::{Func, Func2};

/// The operation of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Code {
    Add,
    Sub,
    Mul,
    Div,
    Neg,
    /// `a.powi(b as i32)`.
    Powi,
    Call(Func),
    Call2(Func2),
    /// `len` sines, then their `len` cosines.
    SinCos,
}

/// `len` consecutive instructions of one [`Code`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Run {
    code: Code,
    len: u32,
}

/// The scheduled registers of a program without n-ary instructions.
#[derive(Clone, Debug, Default, PartialEq)]
struct Schedule {
    /// Registers `0..consts.len()`.
    consts: Vec<f64>,
    /// The next registers, one per input instruction.
    inputs: Vec<Var>,
    runs: Vec<Run>,
    /// Operand registers per scheduled instruction (the second is the exponent of `powi`,
    /// unused by one-operand codes).
    ops: Vec<[u32; 2]>,
    /// Registers in all.
    slots: usize,
    /// The register of each entry of the first output.
    out: Vec<u32>,
}

/// A program prepared for fast interpretation (see the module docs).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tape {
    schedule: Option<Schedule>,
}

/// How one instruction is evaluated.
enum Role {
    Leaf,
    /// The cosine half of the `SinCos` at this index.
    Cos(usize),
    Op(Code),
}

fn role(inst: &Inst) -> Option<Role> {
    Some(match inst {
        Inst::Input(_) | Inst::Const(_) => Role::Leaf,
        Inst::CosOf(s) => Role::Cos(*s as usize),
        Inst::Add(..) => Role::Op(Code::Add),
        Inst::Sub(..) => Role::Op(Code::Sub),
        Inst::Mul(..) => Role::Op(Code::Mul),
        Inst::Div(..) => Role::Op(Code::Div),
        Inst::Neg(_) => Role::Op(Code::Neg),
        Inst::Powi(..) => Role::Op(Code::Powi),
        Inst::Call(f, _) => Role::Op(Code::Call(*f)),
        Inst::Call2(f, ..) => Role::Op(Code::Call2(*f)),
        Inst::SinCos(_) => Role::Op(Code::SinCos),
        Inst::Sum { .. } | Inst::Prod { .. } => return None,
    })
}

impl Tape {
    /// Schedule `p` (see the module docs); programs with n-ary instructions are kept for
    /// the plain interpreter.
    pub fn new(p: &Program) -> Tape {
        Tape {
            schedule: schedule(p),
        }
    }

    /// How many runs the schedule has (`None`: not scheduled). For tests and statistics.
    pub fn runs(&self) -> Option<usize> {
        self.schedule.as_ref().map(|s| s.runs.len())
    }

    /// Run `p` (the program this tape was built from) and write its first output into
    /// `out`, with `scratch` as the register file: the same values as
    /// [`interpret_into`], bit for bit.
    ///
    /// # Panics
    /// If an input is missing or `out` does not have the first output's size.
    pub fn run_into(&self, p: &Program, args: &Args<'_>, scratch: &mut Vec<f64>, out: &mut [f64]) {
        match &self.schedule {
            Some(s) => s.run_into(args, scratch, out),
            None => interpret_into(p, args, scratch, out),
        }
    }
}

/// The list schedule of `p` (see the module docs), `None` with n-ary instructions.
fn schedule(p: &Program) -> Option<Schedule> {
    let n = p.insts.len();
    let roles = p.insts.iter().map(role).collect::<Option<Vec<_>>>()?;
    // The instruction that computes a value: a cosine is computed by its `SinCos`.
    let leader = |v: u32| match roles[v as usize] {
        Role::Cos(s) => s,
        _ => v as usize,
    };
    let mut slot = vec![u32::MAX; n];
    let mut s = Schedule::default();
    for (i, inst) in p.insts.iter().enumerate() {
        if let Inst::Const(c) = inst {
            slot[i] = s.consts.len() as u32;
            s.consts.push(c.0);
        }
    }
    for (i, inst) in p.insts.iter().enumerate() {
        if let Inst::Input(v) = inst {
            slot[i] = (s.consts.len() + s.inputs.len()) as u32;
            s.inputs.push(*v);
        }
    }
    // Pending operands per instruction, and the users of each computing instruction (CSR).
    let mut pending = vec![0u32; n];
    let mut first_user = vec![0u32; n + 1];
    for (i, inst) in p.insts.iter().enumerate() {
        if matches!(roles[i], Role::Op(_)) {
            inst.for_each_operand(|a| {
                if matches!(roles[leader(a)], Role::Op(_)) {
                    pending[i] += 1;
                    first_user[leader(a) + 1] += 1;
                }
            });
        }
    }
    for i in 0..n {
        first_user[i + 1] += first_user[i];
    }
    let mut fill = first_user.clone();
    let mut users = vec![0u32; first_user[n] as usize];
    for (i, inst) in p.insts.iter().enumerate() {
        if matches!(roles[i], Role::Op(_)) {
            inst.for_each_operand(|a| {
                let l = leader(a);
                if matches!(roles[l], Role::Op(_)) {
                    users[fill[l] as usize] = i as u32;
                    fill[l] += 1;
                }
            });
        }
    }
    // Ready instructions per code, in order of the codes' first appearance.
    let mut ready: Vec<(Code, Vec<u32>)> = Vec::new();
    let push = |ready: &mut Vec<(Code, Vec<u32>)>, code: Code, i: u32| match ready
        .iter_mut()
        .find(|(c, _)| *c == code)
    {
        Some((_, list)) => list.push(i),
        None => ready.push((code, vec![i])),
    };
    for (i, r) in roles.iter().enumerate() {
        if let Role::Op(code) = r
            && pending[i] == 0
        {
            push(&mut ready, *code, i as u32);
        }
    }
    let mut next = s.consts.len() + s.inputs.len();
    while let Some(k) = (0..ready.len())
        .filter(|&k| !ready[k].1.is_empty())
        .max_by_key(|&k| (ready[k].1.len(), std::cmp::Reverse(k)))
    {
        let code = ready[k].0;
        let mut batch = std::mem::take(&mut ready[k].1);
        batch.sort_unstable();
        // The run grows by every instruction of its code that becomes ready inside it (a
        // chain `((a + b) + c) + d` is one run): run order is dependency order. Not for
        // `sin_cos`, whose cosines follow all sines of the run.
        let chains = code != Code::SinCos;
        let mut m = 0;
        while m < batch.len() {
            let i = batch[m] as usize;
            slot[i] = (next + m) as u32;
            s.ops.push(operands(&p.insts[i], &slot));
            for &u in &users[first_user[i] as usize..first_user[i + 1] as usize] {
                pending[u as usize] -= 1;
                if pending[u as usize] == 0
                    && let Role::Op(c) = roles[u as usize]
                {
                    if chains && c == code {
                        batch.push(u);
                    } else {
                        push(&mut ready, c, u);
                    }
                }
            }
            m += 1;
        }
        let len = batch.len();
        if code == Code::SinCos {
            for (m, &i) in batch.iter().enumerate() {
                let i = i as usize;
                if matches!(roles.get(i + 1), Some(Role::Cos(c)) if *c == i) {
                    slot[i + 1] = (next + len + m) as u32;
                }
            }
        }
        next += if code == Code::SinCos { 2 * len } else { len };
        s.runs.push(Run {
            code,
            len: len as u32,
        });
    }
    s.slots = next;
    s.out = p
        .outputs
        .first()
        .map(|o| o.data.iter().map(|&v| slot[v as usize]).collect())
        .unwrap_or_default();
    debug_assert!(
        s.out.iter().all(|&r| (r as usize) < s.slots),
        "every output register is scheduled"
    );
    Some(s)
}

/// The operand registers of a scheduled instruction.
fn operands(inst: &Inst, slot: &[u32]) -> [u32; 2] {
    let r = |v: &u32| slot[*v as usize];
    match inst {
        Inst::Add(a, b)
        | Inst::Sub(a, b)
        | Inst::Mul(a, b)
        | Inst::Div(a, b)
        | Inst::Call2(_, a, b) => [r(a), r(b)],
        Inst::Powi(a, k) => [r(a), *k as u32],
        Inst::Neg(a) | Inst::Call(_, a) | Inst::SinCos(a) => [r(a), 0],
        _ => unreachable!("only computing instructions are scheduled"),
    }
}

/// `val[base + k] = f(val[a[k]], val[b[k]])`, in order (an operand may be an earlier
/// result of the same run).
#[inline(always)]
fn map2(val: &mut [f64], base: usize, ops: &[[u32; 2]], f: impl Fn(f64, f64) -> f64) {
    for (k, &[a, b]) in ops.iter().enumerate() {
        val[base + k] = f(val[a as usize], val[b as usize]);
    }
}

/// `val[base + k] = f(val[a[k]], b[k])`, in order.
#[inline(always)]
fn map1(val: &mut [f64], base: usize, ops: &[[u32; 2]], f: impl Fn(f64, u32) -> f64) {
    for (k, &[a, b]) in ops.iter().enumerate() {
        val[base + k] = f(val[a as usize], b);
    }
}

impl Schedule {
    fn run_into(&self, args: &Args<'_>, val: &mut Vec<f64>, out: &mut [f64]) {
        assert_eq!(out.len(), self.out.len(), "output size");
        val.resize(self.slots, 0.0);
        let nc = self.consts.len();
        val[..nc].copy_from_slice(&self.consts);
        for (d, &v) in val[nc..nc + self.inputs.len()].iter_mut().zip(&self.inputs) {
            *d = input(args, v);
        }
        let mut base = nc + self.inputs.len();
        let mut ops = &self.ops[..];
        for run in &self.runs {
            let n = run.len as usize;
            let (these, rest) = ops.split_at(n);
            ops = rest;
            match run.code {
                Code::Add => map2(val, base, these, |a, b| a + b),
                Code::Sub => map2(val, base, these, |a, b| a - b),
                Code::Mul => map2(val, base, these, |a, b| a * b),
                Code::Div => map2(val, base, these, |a, b| a / b),
                Code::Call2(f) => map2(val, base, these, |a, b| f.eval(a, b)),
                Code::Neg => map1(val, base, these, |a, _| -a),
                Code::Powi => map1(val, base, these, |a, k| a.powi(k as i32)),
                Code::Call(f) => map1(val, base, these, |a, _| call(f, a)),
                Code::SinCos => {
                    // The operands lie in earlier runs (a run of sines does not chain).
                    let (src, dst) = val.split_at_mut(base);
                    let (sin, cos) = dst[..2 * n].split_at_mut(n);
                    for ((s, c), &[a, _]) in sin.iter_mut().zip(cos.iter_mut()).zip(these) {
                        (*s, *c) = src[a as usize].sin_cos();
                    }
                    base += n;
                }
            }
            base += n;
        }
        for (o, &r) in out.iter_mut().zip(&self.out) {
            *o = val[r as usize];
        }
    }
}
