//! Planning: which values of a program become `let` temporaries, in which order the
//! statements go, and how they are cut into chunks.
//!
//! A value gets a `let` when it is used more than once, is half of a `sin_cos` pair, or its
//! inline expression would nest deeper than [`EmitOptions::max_inline_depth`]; every other
//! value is written inline at its one use. Statements are the lets in program order, with
//! each non-zero output entry placed right after the last let it refers to (so a chunk
//! writes an output as soon as it can, and carries fewer temporaries). With more than
//! [`EmitOptions::chunk_statements`] statements the list is cut into chunks of that size;
//! for each let the plan records the chunk that defines it and the last chunk that uses it,
//! which is what the chunk writer carries from part to part.

use super::EmitOptions;
use crate::ir::{Inst, Program, Val};
use std::ops::Range;

/// One statement of a function body, in order.
#[derive(Clone, Copy)]
pub(super) enum Stmt {
    /// A `let` of a value (a `SinCos` binds the pair).
    Let(Val),
    /// Output entry `k` (row-major).
    Out(usize),
}

/// The plan of one function.
pub(super) struct Plan {
    /// Uses of each value (operands and output entries).
    pub uses: Vec<u32>,
    /// Which values are `let`s.
    pub is_let: Vec<bool>,
    /// The statements, in order.
    pub stmts: Vec<Stmt>,
    /// The chunks, as ranges of `stmts` (one range when not chunked).
    pub chunks: Vec<Range<usize>>,
    /// Per let value: the chunk that defines it.
    pub def_chunk: Vec<usize>,
    /// Per let value: the last chunk that refers to it.
    pub last_use: Vec<usize>,
}

impl Plan {
    /// Is the function split into parts?
    pub(super) fn chunked(&self) -> bool {
        self.chunks.len() > 1
    }
}

/// Which values get a `let`.
fn lets(p: &Program, uses: &[u32], max_depth: usize) -> Vec<bool> {
    let n = p.insts.len();
    let mut is_let = vec![false; n];
    let mut depth = vec![0usize; n];
    for (i, inst) in p.insts.iter().enumerate() {
        if inst.is_leaf() {
            continue;
        }
        if matches!(inst, Inst::SinCos(_) | Inst::CosOf(_)) {
            is_let[i] = true;
            continue;
        }
        let d = 1 + inst
            .operands()
            .iter()
            .map(|&a| depth[a as usize])
            .max()
            .unwrap_or(0);
        if uses[i] > 1 || d > max_depth {
            is_let[i] = true;
        } else {
            depth[i] = d;
        }
    }
    is_let
}

/// The statements: lets in program order, each output entry after the let it waits for.
fn statements(p: &Program, is_let: &[bool]) -> Vec<Stmt> {
    let n = p.insts.len();
    let out = &p.outputs[0];
    // Statement index of the latest let each value's expression refers to.
    let mut ready = vec![None::<usize>; n];
    let mut stmts: Vec<Stmt> = Vec::new();
    for (i, inst) in p.insts.iter().enumerate() {
        if matches!(inst, Inst::CosOf(_)) {
            ready[i] = ready[i - 1];
            continue;
        }
        if is_let[i] {
            ready[i] = Some(stmts.len());
            stmts.push(Stmt::Let(i as Val));
        } else {
            ready[i] = inst
                .operands()
                .iter()
                .filter_map(|&a| ready[a as usize])
                .max();
        }
    }
    let mut outs: Vec<(usize, usize)> = out
        .data
        .iter()
        .enumerate()
        .filter(|(_, v)| !matches!(p.insts[**v as usize], Inst::Const(c) if c.0 == 0.0))
        .map(|(k, &v)| (ready[v as usize].map_or(0, |r| r + 1), k))
        .collect();
    outs.sort();
    let mut merged = Vec::with_capacity(stmts.len() + outs.len());
    let mut oi = 0;
    for (si, s) in stmts.iter().enumerate() {
        while oi < outs.len() && outs[oi].0 <= si {
            merged.push(Stmt::Out(outs[oi].1));
            oi += 1;
        }
        merged.push(*s);
    }
    merged.extend(outs[oi..].iter().map(|&(_, k)| Stmt::Out(k)));
    merged
}

/// The lets a statement's expression refers to (through inline expressions).
pub(super) fn refs(p: &Program, is_let: &[bool], s: Stmt) -> Vec<Val> {
    let (root, skip_root) = match s {
        Stmt::Let(v) => match p.insts[v as usize] {
            Inst::SinCos(a) => (a, false),
            _ => (v, true),
        },
        Stmt::Out(k) => (p.outputs[0].data[k], false),
    };
    let mut found = Vec::new();
    let mut stack = vec![root];
    let mut first = skip_root;
    while let Some(v) = stack.pop() {
        if is_let[v as usize] && !first {
            found.push(v);
            continue;
        }
        first = false;
        stack.extend(p.insts[v as usize].operands());
    }
    found
}

/// Plan the function of program `p` (see the module docs).
pub(super) fn plan(p: &Program, opts: &EmitOptions) -> Plan {
    let n = p.insts.len();
    let uses = p.use_counts();
    let is_let = lets(p, &uses, opts.max_inline_depth);
    let stmts = statements(p, &is_let);
    let size = opts.chunk_statements.max(1);
    let chunks: Vec<Range<usize>> = if stmts.len() > opts.chunk_statements {
        (0..stmts.len())
            .step_by(size)
            .map(|s| s..(s + size).min(stmts.len()))
            .collect()
    } else {
        std::iter::once(0..stmts.len()).collect()
    };
    let mut def_chunk = vec![0usize; n];
    let mut last_use = vec![0usize; n];
    for (ci, range) in chunks.iter().enumerate() {
        for &s in &stmts[range.clone()] {
            if let Stmt::Let(v) = s {
                def_chunk[v as usize] = ci;
                if matches!(p.insts[v as usize], Inst::SinCos(_)) {
                    def_chunk[v as usize + 1] = ci;
                }
            }
            for v in refs(p, &is_let, s) {
                last_use[v as usize] = last_use[v as usize].max(ci);
            }
        }
    }
    Plan {
        uses,
        is_let,
        stmts,
        chunks,
        def_chunk,
        last_use,
    }
}
