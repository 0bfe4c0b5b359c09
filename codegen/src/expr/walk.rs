//! Walks over the DAG: children, topological orders, sizes, and substitution (memoized per
//! node, so shared subexpressions are visited once).

use super::hash::{self, FxHashMap};
use super::{Context, ExprId, Node};

impl Context {
    /// The direct children of `e`.
    pub fn children(&self, e: ExprId) -> Vec<ExprId> {
        match self.node(e) {
            Node::Add { terms, .. } => terms.iter().map(|t| t.0).collect(),
            Node::Mul { factors, .. } => factors.iter().map(|f| f.0).collect(),
            Node::Fun(_, a) => vec![*a],
            Node::Fun2(_, a, b) => vec![*a, *b],
            _ => Vec::new(),
        }
    }

    /// Every node reachable from `roots`, children before parents (a topological order),
    /// each once.
    pub fn topo_order(&self, roots: &[ExprId]) -> Vec<ExprId> {
        self.topo_order_where(roots, |_| true)
    }

    /// [`Context::topo_order`] of the nodes `visit` accepts: a node it refuses is neither
    /// listed nor looked into, so the walk costs only what it lists (and the refused nodes
    /// at its border). Memoized passes refuse what they have already done.
    pub fn topo_order_where(
        &self,
        roots: &[ExprId],
        visit: impl Fn(ExprId) -> bool,
    ) -> Vec<ExprId> {
        // A hash set, not a bitmap over the arena: this is called for many small
        // subexpressions of a large arena, and must cost what it visits.
        let mut seen: hash::FxHashSet<ExprId> = hash::FxHashSet::default();
        let mut order = Vec::new();
        let mut stack: Vec<(ExprId, bool)> = roots.iter().rev().map(|&r| (r, false)).collect();
        while let Some((e, expanded)) = stack.pop() {
            if expanded {
                order.push(e);
                continue;
            }
            if !seen.insert(e) || !visit(e) {
                continue;
            }
            stack.push((e, true));
            let before = stack.len();
            match self.node(e) {
                Node::Add { terms, .. } => stack.extend(terms.iter().map(|t| (t.0, false))),
                Node::Mul { factors, .. } => stack.extend(factors.iter().map(|f| (f.0, false))),
                Node::Fun(_, a) => stack.push((*a, false)),
                Node::Fun2(_, a, b) => stack.extend([(*a, false), (*b, false)]),
                _ => {}
            }
            stack[before..].reverse();
        }
        order
    }

    /// Number of distinct nodes reachable from `roots` (the DAG size).
    pub fn dag_size(&self, roots: &[ExprId]) -> usize {
        self.topo_order(roots).len()
    }

    /// Substitute: replace every occurrence of a key of `map` by its value (simultaneously),
    /// rebuilding canonical forms. Memoized over the DAG.
    pub fn subs(&mut self, e: ExprId, map: &FxHashMap<ExprId, ExprId>) -> ExprId {
        let mut memo = FxHashMap::default();
        self.subs_memo(e, map, &mut memo)
    }

    /// [`Context::subs`] on several roots with one shared memo.
    pub fn subs_many(&mut self, es: &[ExprId], map: &FxHashMap<ExprId, ExprId>) -> Vec<ExprId> {
        let mut memo = FxHashMap::default();
        es.iter()
            .map(|&e| self.subs_memo(e, map, &mut memo))
            .collect()
    }

    fn subs_memo(
        &mut self,
        root: ExprId,
        map: &FxHashMap<ExprId, ExprId>,
        memo: &mut FxHashMap<ExprId, ExprId>,
    ) -> ExprId {
        let keys_mask = map.keys().fold(0u64, |m, k| m | self.mask(*k));
        let order = self.topo_order(&[root]);
        for e in order {
            if memo.contains_key(&e) {
                continue;
            }
            let r = if let Some(&v) = map.get(&e) {
                v
            } else if self.mask(e) & keys_mask == 0 {
                e
            } else {
                self.rebuild(e, |c| memo[&c])
            };
            memo.insert(e, r);
        }
        memo[&root]
    }

    /// Rebuild `e` with each child replaced by `f(child)`.
    pub(crate) fn rebuild(&mut self, e: ExprId, f: impl Fn(ExprId) -> ExprId) -> ExprId {
        match self.node(e).clone() {
            Node::Add { constant, terms } => {
                let mut items = Vec::with_capacity(terms.len() + 1);
                let k = self.num(constant);
                items.push(k);
                for &(t, c) in terms.iter() {
                    let nt = f(t);
                    let s = self.scale(nt, c);
                    items.push(s);
                }
                self.sum(items)
            }
            Node::Mul { coeff, factors } => {
                let mut items = Vec::with_capacity(factors.len() + 1);
                items.push(self.num(coeff));
                for &(b, k) in factors.iter() {
                    let nb = f(b);
                    let p = self.pow(nb, k);
                    items.push(p);
                }
                self.product(items)
            }
            Node::Fun(func, a) => {
                let na = f(a);
                self.fun(func, na)
            }
            Node::Fun2(func, a, b) => {
                let na = f(a);
                let nb = f(b);
                self.fun2(func, na, nb)
            }
            _ => e,
        }
    }
}
