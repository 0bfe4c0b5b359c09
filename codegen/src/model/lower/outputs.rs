//! `[outputs]`: named expressions evaluated along trajectories.
//!
//! Each entry is evaluated like any expression of the model ([`Allow::Outputs`]: also the
//! accelerations `u'`), and with two more names unless the model declares them:
//! `kinetic_energy` (`T = Σ ½ m v·v + ½ ω·I·ω`) and `potential_energy` (gravity's
//! `V = −Σ m g⃗·r`, when the model has gravity and every massive point has a position from
//! the origin). A scalar is one output; a vector is three, its components in the inertial
//! frame, `name.x`, `name.y`, `name.z` (for another frame, output `dot(v, B.x)` and so on).

use super::super::error::{ModelError, ModelErrorKind, quote};
use super::super::meaning::{Allow, Sym};
use super::super::schema::Doc;
use super::{Lowering, eval_str};
use crate::expr::Context;
use crate::expr::ExprId;
use crate::mechanics::{Body, PointId, Vector, World, kinetic_energy};

/// The names the energies go by in `[outputs]`: those of their own outputs.
use crate::outputs::ENERGY_OUTPUTS as ENERGY_NAMES;

impl Lowering<'_, '_> {
    /// `[outputs]` as named scalars (module docs).
    pub(super) fn outputs(
        &mut self,
        doc: &Doc,
        bodies: &[Body],
        gravity: Option<&Vector>,
        origin: PointId,
    ) -> Result<Vec<(String, ExprId)>, ModelError> {
        let Some(table) = &doc.outputs else {
            return Ok(Vec::new());
        };
        let n = self.tab.inertial;
        let t = kinetic_energy(self.ctx, &mut self.world, n, bodies, &[])
            .map_err(|e| self.mech(&table.span(), "outputs: kinetic_energy", e))?;
        let v = potential_energy(self.ctx, &mut self.world, gravity, bodies, origin);
        // The energies as two more "parameters" of the scope, under their names.
        let mut names = self.tab.names.clone();
        let mut params = self.tab.params.clone();
        for (name, value) in ENERGY_NAMES.iter().zip([Some(t), v]) {
            if let (Some(value), false) = (value, names.contains_key(*name)) {
                names.insert((*name).to_string(), (Sym::Param(params.len()), 0..0));
                params.push(value);
            }
        }
        let cf: Vec<&String> = doc.constraint_forces.as_ref().map_or(Vec::new(), |c| {
            c.get_ref().0.iter().map(|(k, _)| k.get_ref()).collect()
        });
        let mut out = Vec::new();
        for (name, e) in &table.get_ref().0 {
            let what = format!("outputs.{}", name.get_ref());
            if let Some(p) = crate::ident::name_problem(name.get_ref()) {
                return Err(self.err(
                    &name.span(),
                    ModelErrorKind::Identifier,
                    format!("{what}: the name {p}"),
                ));
            }
            if ENERGY_NAMES.contains(&name.get_ref().as_str()) || cf.contains(&name.get_ref()) {
                return Err(self.err(
                    &name.span(),
                    ModelErrorKind::Name,
                    format!(
                        "{what}: {} is already an output (the energies are outputs of every \
                         model that has them; constraint forces are outputs too)",
                        quote(name.get_ref())
                    ),
                ));
            }
            let mut scope = self.tab.scope(Allow::Outputs);
            scope.names = &names;
            scope.params = &params;
            let val = eval_str(self.ctx, &mut self.world, &scope, &self.src, e, &what)?;
            match val {
                super::super::meaning::Val::S(s) => out.push((name.get_ref().clone(), s)),
                super::super::meaning::Val::V(vec) => {
                    let c = self
                        .world
                        .express(self.ctx, &vec, n)
                        .map_err(|err| self.mech(&e.span(), &what, err))?;
                    for (axis, ci) in ["x", "y", "z"].iter().zip(c) {
                        out.push((format!("{}.{axis}", name.get_ref()), ci));
                    }
                }
            }
        }
        Ok(out)
    }
}

/// `V = −Σ m g⃗·r(P from origin)` over the particles and mass centres, if every one has a
/// position from `origin` (and there is gravity).
pub(crate) fn potential_energy(
    ctx: &mut Context,
    world: &mut World,
    gravity: Option<&Vector>,
    bodies: &[Body],
    origin: PointId,
) -> Option<ExprId> {
    let g = gravity?;
    let mut terms = Vec::new();
    for body in bodies {
        let (p, m) = match body {
            Body::Particle(p) => (p.point, p.mass),
            Body::Rigid(r) => (r.masscenter, r.mass),
        };
        let r = world.pos_from(ctx, p, origin).ok()?;
        let h = world.dot(ctx, g, &r).ok()?;
        let mh = ctx.mul(m, h);
        terms.push(ctx.neg(mh));
    }
    Some(ctx.sum(terms))
}
