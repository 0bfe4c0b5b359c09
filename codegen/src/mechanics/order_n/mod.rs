//! Order-n dynamics for kinematic trees: `u̇` by the articulated-body algorithm
//! (Featherstone, *Rigid Body Dynamics Algorithms*, 2008, ch. 7), expanded symbolically
//! per body, instead of `M u̇ = f` with the dense `M`.
//!
//! The inputs are Kane's own per-body quantities, so the meaning is SymPy's by
//! construction: with `P_b` the spatial partial velocities, `I_b` the spatial inertia and
//! `β_b` the inertia force at `u̇ = 0` of body `b` ([`input`]),
//!
//! ```text
//!     Σ_b P_bᵀ (I_b P_b u̇ + β_b) = Fᵣ        (Kane's equations, M u̇ = f).
//! ```
//! When the bodies form a tree whose speeds are constant combinations of joint rates,
//! `w = A u` ([`tree`], which proves the structure), this is solved in `O(n)` by the
//! recursion of [`aba`] with the joint forces `τ = A⁻ᵀ Fᵣ`, and `u̇ = A⁻¹ ẇ`; `A` is unit
//! lower triangular with a few constants per row, so both triangular solves are `O(n)`:
//!
//! ```text
//!     τ_j = F_j − Σ_{k: A_kj ≠ 0} A_kj τ_k   (descendants first),
//!     u̇_k = ẇ_k − Σ_j A_kj u̇_j               (ancestors first).
//! ```
//! Anything else (no tree, a structurally singular joint, constraints) gives `None`, and
//! code generation keeps the dense path.

mod aba;
mod input;
mod spatial;
mod tree;

use super::body::Body;
use super::ids::FrameId;
use super::kane::BodyKinematics;
use super::world::World;
use crate::expr::{Context, ExprId};

/// `u̇` by the articulated-body algorithm, if the system is a tree of joint rates (module
/// docs); `fr` is Kane's `Fᵣ` over all speeds. Never an error: a system the recursion does
/// not apply to gives `None`.
pub(in crate::mechanics) fn accelerations(
    ctx: &mut Context,
    world: &mut World,
    n: FrameId,
    bodies: &[Body],
    kins: &[BodyKinematics],
    fr: &[ExprId],
) -> Option<Vec<ExprId>> {
    let nu = fr.len();
    if nu == 0 || bodies.is_empty() {
        return None;
    }
    let sb = input::spatial_bodies(ctx, world, n, bodies, kins).ok()?;
    let tree = tree::detect(ctx, world, n, &sb, nu)?;
    // τ = A⁻ᵀ Fᵣ, descendants first.
    let mut coupled_by: Vec<Vec<(usize, ExprId)>> = vec![Vec::new(); nu];
    for (k, terms) in tree.coupling.iter().enumerate() {
        for &(j, c) in terms {
            coupled_by[j].push((k, c));
        }
    }
    let mut tau = fr.to_vec();
    for &b in tree.order.iter().rev() {
        for &j in &tree.own[b] {
            let mut t = vec![fr[j]];
            for &(k, c) in &coupled_by[j] {
                let p = ctx.mul(c, tau[k]);
                t.push(ctx.neg(p));
            }
            tau[j] = ctx.sum(t);
        }
    }
    let wdot = aba::joint_accelerations(ctx, &tree, &sb, &tau)?;
    // u̇ = A⁻¹ ẇ, ancestors first.
    let mut udot = wdot.clone();
    for &b in &tree.order {
        for &k in &tree.own[b] {
            let mut t = vec![wdot[k]];
            for &(j, c) in &tree.coupling[k] {
                let p = ctx.mul(c, udot[j]);
                t.push(ctx.neg(p));
            }
            udot[k] = ctx.sum(t);
        }
    }
    Some(udot)
}
