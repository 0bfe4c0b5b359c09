//! The block-triangular form of a sparse square system (Duff & Reid's two steps): a
//! perfect matching of rows to columns on the structural non-zeros (augmenting paths,
//! Kuhn), then the strongly connected components of the graph "row `i` uses the unknown
//! matched to row `j`" (Tarjan), which come out dependencies first. Each component is an
//! independent block once the unknowns of the blocks before it are known; `det K` is the
//! product of the blocks' determinants, so a block's determinant vanishes only where `K`
//! is singular.

use crate::expr::{Context, Matrix};

/// The blocks of `k` restricted to `rows` × `cols` (equal counts), in solving order, each
/// as its rows and columns in the order of `rows` and `cols`; `None` when there is no
/// perfect matching (`K` is structurally singular).
pub(super) fn block_triangular(
    ctx: &Context,
    k: &Matrix,
    rows: &[usize],
    cols: &[usize],
) -> Option<Vec<(Vec<usize>, Vec<usize>)>> {
    let n = rows.len();
    // adj[i]: the local columns with a non-zero in local row i.
    let adj: Vec<Vec<usize>> = rows
        .iter()
        .map(|&r| {
            (0..n)
                .filter(|&c| !ctx.is_zero(k.get(r, cols[c])))
                .collect()
        })
        .collect();
    let mut row_of: Vec<Option<usize>> = vec![None; n];
    for i in 0..n {
        let mut seen = vec![false; n];
        if !augment(i, &adj, &mut row_of, &mut seen) {
            return None;
        }
    }
    let mut col_of = vec![0; n];
    for (c, r) in row_of.iter().enumerate() {
        col_of[r.expect("perfect matching")] = c;
    }
    // Row i depends on row j when it uses the column matched to j.
    let deps: Vec<Vec<usize>> = adj
        .iter()
        .map(|cs| cs.iter().map(|&c| row_of[c].expect("matched")).collect())
        .collect();
    let mut blocks = Vec::new();
    for comp in tarjan(&deps) {
        let mut br: Vec<usize> = comp.clone();
        br.sort_unstable();
        let mut bc: Vec<usize> = comp.iter().map(|&i| col_of[i]).collect();
        bc.sort_unstable();
        blocks.push((
            br.into_iter().map(|i| rows[i]).collect(),
            bc.into_iter().map(|c| cols[c]).collect(),
        ));
    }
    Some(blocks)
}

/// Kuhn's augmenting path from row `i`.
fn augment(i: usize, adj: &[Vec<usize>], row_of: &mut [Option<usize>], seen: &mut [bool]) -> bool {
    for &c in &adj[i] {
        if seen[c] {
            continue;
        }
        seen[c] = true;
        let free = match row_of[c] {
            None => true,
            Some(j) => augment(j, adj, row_of, seen),
        };
        if free {
            row_of[c] = Some(i);
            return true;
        }
    }
    false
}

/// Tarjan's strongly connected components of `deps` (an edge `i → j` for `j` in
/// `deps[i]`), each emitted after every component it reaches: dependencies first.
fn tarjan(deps: &[Vec<usize>]) -> Vec<Vec<usize>> {
    struct State<'a> {
        deps: &'a [Vec<usize>],
        index: Vec<Option<usize>>,
        low: Vec<usize>,
        on_stack: Vec<bool>,
        stack: Vec<usize>,
        next: usize,
        out: Vec<Vec<usize>>,
    }
    fn visit(s: &mut State<'_>, v: usize) {
        s.index[v] = Some(s.next);
        s.low[v] = s.next;
        s.next += 1;
        s.stack.push(v);
        s.on_stack[v] = true;
        for k in 0..s.deps[v].len() {
            let w = s.deps[v][k];
            match s.index[w] {
                None => {
                    visit(s, w);
                    s.low[v] = s.low[v].min(s.low[w]);
                }
                Some(iw) if s.on_stack[w] => s.low[v] = s.low[v].min(iw),
                Some(_) => {}
            }
        }
        if Some(s.low[v]) == s.index[v] {
            let mut comp = Vec::new();
            loop {
                let w = s.stack.pop().expect("on the stack");
                s.on_stack[w] = false;
                comp.push(w);
                if w == v {
                    break;
                }
            }
            s.out.push(comp);
        }
    }
    let n = deps.len();
    let mut s = State {
        deps,
        index: vec![None; n],
        low: vec![0; n],
        on_stack: vec![false; n],
        stack: Vec::new(),
        next: 0,
        out: Vec::new(),
    };
    for v in 0..n {
        if s.index[v].is_none() {
            visit(&mut s, v);
        }
    }
    s.out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Three 2 × 2 blocks, the last using the first's unknowns: block diagonal apart from
    /// that coupling, solved first-block-first, the dependent block last.
    #[test]
    fn blocks_come_dependencies_first() {
        let ctx = Context::new();
        let (z, o) = (ctx.zero(), ctx.one());
        // Unknowns 0..6; rows 0,1 on {4,5}; rows 2,3 on {0,1} and {4}; rows 4,5 on {2,3}.
        let mut data = vec![z; 36];
        for (r, c) in [
            (0, 4),
            (0, 5),
            (1, 4),
            (1, 5),
            (2, 0),
            (2, 1),
            (3, 0),
            (3, 1),
            (2, 4),
        ] {
            data[r * 6 + c] = o;
        }
        for (r, c) in [(4, 2), (4, 3), (5, 2), (5, 3)] {
            data[r * 6 + c] = o;
        }
        let k = Matrix {
            rows: 6,
            cols: 6,
            data,
        };
        let all: Vec<usize> = (0..6).collect();
        let b = block_triangular(&ctx, &k, &all, &all).unwrap();
        assert_eq!(b.len(), 3, "{b:?}");
        let pos = |r: usize| b.iter().position(|(rs, _)| rs.contains(&r)).unwrap();
        assert!(pos(0) < pos(2), "{b:?}");
        assert_eq!(b[pos(0)].1, vec![4, 5]);
        assert_eq!(b[pos(2)].1, vec![0, 1]);
        assert_eq!(b[pos(4)].1, vec![2, 3]);
    }

    #[test]
    fn structurally_singular_has_no_blocks() {
        let ctx = Context::new();
        let (z, o) = (ctx.zero(), ctx.one());
        // Two rows that only use column 0.
        let k = Matrix {
            rows: 2,
            cols: 2,
            data: vec![o, z, o, z],
        };
        assert!(block_triangular(&ctx, &k, &[0, 1], &[0, 1]).is_none());
    }
}
