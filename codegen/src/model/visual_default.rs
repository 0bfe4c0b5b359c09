//! The drawing of a model without `[visual]`: every declared point that has a position
//! from one common root (the root that reaches the most points, the origin first), joined
//! along the tree of `origin`s.

use super::derive::drawn_positions;
use super::lower::Built;
use super::schema::Doc;
use super::visual::VisualParts;
use crate::expr::Context;
use crate::mechanics::PointId;

/// The default drawing: the largest tree of `origin`s (the origin's on a tie), every point
/// of it drawn, joined along the tree.
pub(super) fn default_drawing(ctx: &mut Context, doc: &Doc, b: &mut Built) -> VisualParts {
    let all: Vec<(String, PointId)> = b.point_names.clone();
    let origin_of = |i: usize| -> Option<usize> {
        let o = doc
            .points
            .get(i.checked_sub(1)?)?
            .get_ref()
            .origin
            .as_ref()?;
        all.iter().position(|p| p.0 == *o.get_ref())
    };
    // The top of each point's tree (origins are declared before use, so chains end).
    let top = |mut i: usize| {
        for _ in 0..all.len() {
            match origin_of(i) {
                Some(o) => i = o,
                None => break,
            }
        }
        i
    };
    let tops: Vec<usize> = (0..all.len()).map(top).collect();
    let mut root = 0;
    for r in 0..all.len() {
        let count = |r: usize| tops.iter().filter(|&&t| t == r).count();
        if count(r) > count(root) {
            root = r;
        }
    }
    let mut best: Vec<usize> = (0..all.len()).filter(|&i| tops[i] == root).collect();
    let ids: Vec<PointId> = best.iter().map(|&i| all[i].1).collect();
    if drawn_positions(ctx, &mut b.world, b.inertial, &[all[root].1], &ids).is_none() {
        best = vec![root];
    }
    let pos_in = |i: usize| best.iter().position(|&j| j == i);
    let parent: Vec<Option<usize>> = best
        .iter()
        .map(|&i| origin_of(i).and_then(pos_in))
        .collect();
    let mut chains: Vec<Vec<usize>> = Vec::new();
    let children =
        |p: usize| -> Vec<usize> { (0..best.len()).filter(|&c| parent[c] == Some(p)).collect() };
    // Depth first: a chain follows the first child; every other child starts a chain at
    // its parent. Roots (points with no drawn parent) start chains of their own.
    let mut stack: Vec<(usize, usize)> = Vec::new();
    for r in (0..best.len()).filter(|&j| parent[j].is_none()) {
        let kids = children(r);
        if kids.is_empty() {
            chains.push(vec![r]);
        }
        stack.extend(kids.into_iter().rev().map(|c| (r, c)));
        while let Some((from, c)) = stack.pop() {
            let mut chain = vec![from, c];
            let mut at = c;
            loop {
                let kids = children(at);
                let Some((&first, rest)) = kids.split_first() else {
                    break;
                };
                stack.extend(rest.iter().rev().map(|&k| (at, k)));
                chain.push(first);
                at = first;
            }
            chains.push(chain);
        }
    }
    VisualParts {
        points: best.iter().map(|&i| all[i].0.clone()).collect(),
        frames: Vec::new(),
        chains,
        boxes: Vec::new(),
        view: None,
        shapes: Vec::new(),
        default: true,
        camera: None,
    }
}
