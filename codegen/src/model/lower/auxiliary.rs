//! `[constraint_forces]`: the system built a second time with auxiliary speeds (Kane &
//! Levinson 1985, §4.9 "noncontributing forces"; SymPy's `KanesMethod(u_auxiliary=…)`).
//!
//! For a force at point `P` measured along `d₁ … d_m`, the second lowering adds
//! `Σₖ uaₖ dₖ` to `P`'s velocity the moment it is set, so every velocity derived from `P`'s
//! (`v2pt` from it, or a position from it without a velocity of its own) has it too, as
//! SymPy's `P.set_vel(N, v + ua₁ d₁ + …)` followed by the same script gives. The bodies moved
//! by the auxiliary speeds are those "beyond" `P`; the force is the one the rest of the
//! system exerts on them at `P`. Kane's auxiliary equations then give it
//! ([`crate::mechanics::constraint_forces`]). The speeds are fresh dynamic symbols `·uaK`,
//! which no model can name.

use super::super::error::{ModelError, ModelErrorKind, quote};
use super::super::meaning::Sym;
use super::super::schema::{Doc, Expr};
use super::super::source::Src;
use super::{AuxPlan, Lowering, build_pass, declare_all};
use crate::expr::{Context, ExprId};
use crate::mechanics::{Body, PointId, Vector, World};
use std::ops::Range;

/// One `[constraint_forces]` entry, lowered.
#[derive(Clone, Debug)]
pub(crate) struct AuxForce {
    /// The entry's name (outputs `name[k]`).
    pub name: String,
    /// The point, its name and its declaration index (0 = origin).
    pub point: Option<PointId>,
    pub point_name: String,
    index: usize,
    /// Per direction: its auxiliary speed and its vector.
    pub speeds: Vec<ExprId>,
    pub directions: Vec<Vector>,
    /// Where the entry is (for messages).
    pub span: Range<usize>,
}

/// The system with the auxiliary speeds: its world (same frame, point and body ids as the
/// plain one) and the forces.
#[derive(Clone, Debug)]
pub(crate) struct AuxWorld {
    pub world: World,
    pub forces: Vec<AuxForce>,
}

impl Lowering<'_, '_> {
    /// Add the planned auxiliary velocities of point `index` (0 = origin), pushing the
    /// directions' vectors onto `dirs`.
    pub(super) fn add_aux(
        &mut self,
        plan: &[(usize, Vec<(ExprId, &Expr)>)],
        index: usize,
        dirs: &mut Option<&mut Vec<Vector>>,
    ) -> Result<(), ModelError> {
        for (i, entries) in plan {
            if *i != index {
                continue;
            }
            let id = self.tab.points[index];
            let n = self.tab.inertial;
            let mut v = self
                .world
                .vel(self.ctx, id, n)
                .map_err(|e| self.mech(&(0..0), "constraint_forces", e))?;
            for (k, (ua, e)) in entries.iter().enumerate() {
                let d = self.vector(e, &format!("constraint_forces directions[{k}]"))?;
                if d.is_zero() {
                    return Err(self.err(
                        &e.span(),
                        ModelErrorKind::Value,
                        format!(
                            "constraint_forces directions[{k}] {} is the zero vector",
                            quote(e.get_ref())
                        ),
                    ));
                }
                let t = d.scale(self.ctx, *ua);
                v = v.add(self.ctx, &t);
                if let Some(dirs) = dirs.as_deref_mut() {
                    dirs.push(d);
                }
            }
            self.world.set_vel(id, n, v);
        }
        Ok(())
    }
}

/// The auxiliary system of `doc`'s `[constraint_forces]`, or `None` without them. A point
/// that is not declared, an empty list of directions, a repeated name, or a point whose
/// velocity no body's derives from (so no constraint acts through it on any body) is an
/// error.
pub(crate) fn build_aux(
    ctx: &mut Context,
    src: Src<'_>,
    doc: &Doc,
    frames: super::FrameChoice,
) -> Result<Option<AuxWorld>, ModelError> {
    let Some(cf) = &doc.constraint_forces else {
        return Ok(None);
    };
    let names = declare_all(&src, doc)?;
    let mut plan: AuxPlan<'_> = Vec::new();
    let mut forces = Vec::new();
    let mut k = 0;
    for (name, entry) in &cf.get_ref().0 {
        let e = entry.get_ref();
        let what = format!("constraint_forces.{}", name.get_ref());
        if let Some(p) = crate::ident::name_problem(name.get_ref()) {
            return Err(src.at(
                &name.span(),
                ModelErrorKind::Identifier,
                format!("{what}: the name {p}"),
            ));
        }
        let index = match names.get(e.point.get_ref()) {
            Some((Sym::Point(i), _)) => *i,
            Some((s, _)) => {
                return Err(src.at(
                    &e.point.span(),
                    ModelErrorKind::Type,
                    format!(
                        "{what} point {} is {}, not a point",
                        quote(e.point.get_ref()),
                        s.what()
                    ),
                ));
            }
            None => {
                return Err(src.at(
                    &e.point.span(),
                    ModelErrorKind::Name,
                    format!(
                        "{what} point {} is not a declared point",
                        quote(e.point.get_ref())
                    ),
                ));
            }
        };
        if e.directions.get_ref().is_empty() {
            return Err(src.at(
                &e.directions.span(),
                ModelErrorKind::Value,
                format!("{what}: give at least one direction, e.g. directions = [\"N.x\"]"),
            ));
        }
        let mut speeds = Vec::new();
        let mut entries = Vec::new();
        for d in e.directions.get_ref() {
            let ua = ctx.dynamic_symbol(&format!("·ua{k}")).map_err(|err| {
                src.at(&d.span(), ModelErrorKind::Value, format!("{what}: {err}"))
            })?;
            k += 1;
            speeds.push(ua);
            entries.push((ua, d));
        }
        plan.push((index, entries));
        forces.push(AuxForce {
            name: name.get_ref().clone(),
            point: None,
            point_name: e.point.get_ref().clone(),
            index,
            speeds,
            directions: Vec::new(),
            span: entry.span(),
        });
    }
    let mut dirs = Vec::new();
    let b = build_pass(ctx, src, doc, frames, Some((&plan, &mut dirs)), &[])?;
    // The directions come back in point order; hand each force its own.
    let mut order: Vec<usize> = (0..plan.len()).collect();
    order.sort_by_key(|&i| plan[i].0);
    let mut it = dirs.into_iter();
    for i in order {
        forces[i].directions = it.by_ref().take(plan[i].1.len()).collect();
    }
    let mut world = b.world;
    for f in &mut forces {
        f.point = Some(b.point_names[f.index].1);
        moves_a_body(ctx, &mut world, &b.bodies, b.inertial, f, &src)?;
    }
    Ok(Some(AuxWorld { world, forces }))
}

/// Some body must move with the auxiliary speeds of `f` (else no constraint acts through
/// its point on a body, and the force would be zero by construction).
fn moves_a_body(
    ctx: &mut Context,
    world: &mut World,
    bodies: &[Body],
    n: crate::mechanics::FrameId,
    f: &AuxForce,
    src: &Src<'_>,
) -> Result<(), ModelError> {
    for b in bodies {
        let v = world
            .vel(ctx, b.point(), n)
            .map_err(|e| src.at(&f.span, ModelErrorKind::Value, format!("{e}")))?;
        for &ua in &f.speeds {
            let pv = v
                .diff(ctx, ua)
                .map_err(|e| src.at(&f.span, ModelErrorKind::Value, format!("{e}")))?;
            if !pv.is_zero() {
                return Ok(());
            }
        }
    }
    Err(src.at(
        &f.span,
        ModelErrorKind::Value,
        format!(
            "constraint_forces.{}: no constraint acts at point {}: no body's velocity derives \
             from it (a force is measured at a point the bodies are attached through, such as \
             a pin or a contact point whose velocity the bodies' v2pt or positions start from)",
            f.name,
            quote(&f.point_name)
        ),
    ))
}
