//! Is the system a kinematic tree whose speeds are joint rates? Found from the spatial
//! partial velocities alone, and proved symbolically, body by body.
//!
//! Body `b` depends on the speeds `S(b) = {r : P_bᵣ ≠ 0}`. Its parent `p` is the body,
//! earlier in the order by `|S|`, with the largest `S(p) ⊆ S(b)` (none: a root on the
//! ground); `b` owns `S(b) ∖ S(p)`, and every speed must be owned by exactly one body. The
//! tree holds when, for every speed `j` of the parent,
//!
//! ```text
//!     P_bⱼ = X_b P_pⱼ + c_bⱼ s_b          (s_b = P_bₖ for the one owned speed k)
//! ```
//! with rational constants `c` (zero when `b` owns no speed or several): then
//! `V_b = X_b V_p + s_b w_k` with the joint rate `w_k = u_k + Σⱼ c_bⱼ uⱼ`, i.e. `w = A u`
//! with `A` constant and unit lower triangular in the tree's order. Absolute angles (the
//! seed's links) have `c = 0` for particles and `c = −1` for rigid links; relative angles
//! (joints) have `c = 0`. `X_b` shifts by `r_{b/p}` when the parent is rigid; a particle
//! parent has no angular velocity, so the shift is irrelevant and omitted.
//! Every identity is checked on the canonical expressions (equal up to node identity), so a
//! model that needs a trigonometric identity to be a tree keeps the dense path.

use super::input::SpatialBody;
use super::spatial::{SVec, is_zero_vec, motion};
use crate::expr::{Context, ExprId, Node};
use crate::mechanics::ids::FrameId;
use crate::mechanics::mat3::Vec3;
use crate::mechanics::world::World;

/// The tree, in an order where parents come first.
pub(super) struct Tree {
    /// Body indices, parents first.
    pub order: Vec<usize>,
    /// Each body's parent (`None`: on the ground).
    pub parent: Vec<Option<usize>>,
    /// The speeds each body owns.
    pub own: Vec<Vec<usize>>,
    /// The shift `r_{b/p}` of `X_b` (`None`: identity).
    pub shift: Vec<Option<Vec3>>,
    /// Per speed `k`, the terms `(j, c)` of `w_k = u_k + Σ c uⱼ`.
    pub coupling: Vec<Vec<(usize, ExprId)>>,
}

/// The speeds a body's motion depends on.
fn speed_set(ctx: &Context, b: &SpatialBody) -> Vec<usize> {
    (0..b.partial.len())
        .filter(|&r| !is_zero_vec(ctx, &b.partial[r]))
        .collect()
}

fn subset(a: &[usize], b: &[usize]) -> bool {
    a.iter().all(|x| b.binary_search(x).is_ok())
}

/// The tree of `bodies` over `nu` speeds, or `None` if the system is not one (as proved by
/// the module's identities).
pub(super) fn detect(
    ctx: &mut Context,
    world: &mut World,
    n: FrameId,
    bodies: &[SpatialBody],
    nu: usize,
) -> Option<Tree> {
    let sets: Vec<Vec<usize>> = bodies.iter().map(|b| speed_set(ctx, b)).collect();
    let mut order: Vec<usize> = (0..bodies.len()).collect();
    order.sort_by_key(|&b| (sets[b].len(), b));
    let nb = bodies.len();
    let (mut parent, mut own) = (vec![None; nb], vec![Vec::new(); nb]);
    let mut shift = vec![None; nb];
    let mut owner = vec![None; nu];
    let mut coupling = vec![Vec::new(); nu];
    for (pos, &b) in order.iter().enumerate() {
        // The last body earlier in the order with the largest subset.
        let mut best: Option<usize> = None;
        for &c in &order[..pos] {
            if !subset(&sets[c], &sets[b]) {
                continue;
            }
            match best {
                Some(p) if sets[p].len() > sets[c].len() => {}
                Some(p) if sets[p].len() == sets[c].len() && sets[p] != sets[c] => return None,
                _ => best = Some(c),
            }
        }
        let parent_set: &[usize] = best.map_or(&[], |p| &sets[p]);
        let owned: Vec<usize> = sets[b]
            .iter()
            .copied()
            .filter(|r| parent_set.binary_search(r).is_err())
            .collect();
        for &k in &owned {
            if owner[k].replace(b).is_some() {
                return None;
            }
        }
        if let Some(p) = best {
            if bodies[p].rigid {
                let r = world.pos_from(ctx, bodies[b].point, bodies[p].point).ok()?;
                shift[b] = Some(world.express(ctx, &r, n).ok()?);
            }
            for &j in parent_set {
                let moved = motion(ctx, shift[b], &bodies[p].partial[j]);
                let d: SVec =
                    [0, 1, 2, 3, 4, 5].map(|i| ctx.sub(bodies[b].partial[j][i], moved[i]));
                if is_zero_vec(ctx, &d) {
                    continue;
                }
                let [k] = owned[..] else { return None };
                let c = ratio(ctx, &d, &bodies[b].partial[k])?;
                coupling[k].push((j, c));
            }
        }
        parent[b] = best;
        own[b] = owned;
    }
    if owner.iter().any(Option::is_none) {
        return None;
    }
    Some(Tree {
        order,
        parent,
        own,
        shift,
        coupling,
    })
}

/// The rational `c` with `d = c s` component by component, if there is one.
fn ratio(ctx: &mut Context, d: &SVec, s: &SVec) -> Option<ExprId> {
    let i = (0..6).find(|&i| !ctx.is_zero(s[i]))?;
    let c = ctx.div(d[i], s[i]);
    if !matches!(ctx.node(c), Node::Num(_)) {
        return None;
    }
    (0..6)
        .all(|m| {
            let cs = ctx.mul(c, s[m]);
            let e = ctx.sub(d[m], cs);
            ctx.is_zero(e)
        })
        .then_some(c)
}
