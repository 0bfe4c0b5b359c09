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
        let deps = s.deps;
        for &w in &deps[v] {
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

    /// `K x = b` with `K` made of trigonometric entries of random coordinates, solved
    /// symbolically; the residual at a random point is rounding only.
    fn residual_of(n: usize, nonzero: impl Fn(usize, usize) -> bool) -> f64 {
        use crate::expr::{Evaluator, ExprId};
        let mut ctx = Context::new();
        let q: Vec<ExprId> = (0..n)
            .map(|i| ctx.dynamic_symbol(&format!("q{i}")).unwrap())
            .collect();
        let mut data = Vec::with_capacity(n * n);
        for i in 0..n {
            for j in 0..n {
                data.push(if !nonzero(i, j) {
                    ctx.zero()
                } else if i == j {
                    let c = ctx.cos(q[(i + 1) % n]);
                    let two = ctx.int(2);
                    ctx.add(two, c)
                } else {
                    let a = ctx.add(q[i], q[j]);
                    ctx.sin(a)
                });
            }
        }
        let k = Matrix {
            rows: n,
            cols: n,
            data: data.clone(),
        };
        let b: Vec<ExprId> = q.iter().map(|&x| ctx.cos(x)).collect();
        let x = crate::mechanics::linsolve::solve(&mut ctx, &k, &Matrix::column(b.clone()))
            .expect("solvable");
        let mut ev = Evaluator::new();
        for (i, &s) in q.iter().enumerate() {
            ev.set(&ctx, s, 0.1 + 0.37 * i as f64);
        }
        let kv = ev.eval(&ctx, &data).unwrap();
        let xv = ev.eval(&ctx, &x.data).unwrap();
        let bv = ev.eval(&ctx, &b).unwrap();
        (0..n)
            .map(|i| ((0..n).map(|j| kv[i * n + j] * xv[j]).sum::<f64>() - bv[i]).abs())
            .fold(0.0, f64::max)
    }

    /// Twelve coupled rates in four dense 3 × 3 blocks, the later blocks also using the
    /// earlier blocks' unknowns (block lower triangular): more than one block of the old
    /// 8-rate core, solved exactly (residual at rounding).
    #[test]
    fn twelve_rates_in_triangular_blocks_solve() {
        let r = residual_of(12, |i, j| {
            i / 3 == j / 3 || (j / 3 + 1 == i / 3 && j % 3 == 0)
        });
        assert!(r < 1e-12, "{r:e}");
    }

    /// A dense 6 × 6 block, solved whole by Cramer's rule.
    #[test]
    fn a_dense_six_by_six_block_solves() {
        let r = residual_of(6, |_, _| true);
        assert!(r < 1e-12, "{r:e}");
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
