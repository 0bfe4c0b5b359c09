//! Bodies, loads and equations of a model document on the mechanics layer: particles and
//! rigid bodies (mass, inertia dyadic about a point), the loads with gravity `m g` on every
//! body's mass centre, the kinematic and constraint equations, and the event functions.

use super::*;
use crate::model::schema::BodyDecl;

/// The symbols of the parameters (constants), inputs, coordinates and speeds (dynamic
/// symbols, functions of time), in the document's order.
#[allow(clippy::type_complexity)]
pub(super) fn symbols(
    ctx: &mut Context,
    src: &Src<'_>,
    doc: &Doc,
) -> Result<(Vec<ExprId>, Vec<ExprId>, Vec<ExprId>, Vec<ExprId>), ModelError> {
    let sym_err = |e: crate::expr::ExprError| {
        src.at(
            &doc.name.span(),
            ModelErrorKind::Value,
            format!("cannot declare the symbols: {e}"),
        )
    };
    let mut symbols =
        |keys: Vec<&Spanned<String>>, dynamic: bool| -> Result<Vec<ExprId>, ModelError> {
            keys.into_iter()
                .map(|k| {
                    if dynamic {
                        ctx.dynamic_symbol(k.get_ref())
                    } else {
                        ctx.symbol(k.get_ref())
                    }
                    .map_err(sym_err)
                })
                .collect()
        };
    let pkeys = doc
        .parameters
        .as_ref()
        .map_or(vec![], |p| p.get_ref().0.iter().map(|(k, _)| k).collect());
    let params = symbols(pkeys, false)?;
    let ikeys = doc
        .inputs
        .as_ref()
        .map_or(vec![], |p| p.get_ref().0.iter().map(|(k, _)| k).collect());
    let inputs = symbols(ikeys, true)?;
    let c = doc.coordinates.get_ref();
    let q = symbols(c.independent.iter().chain(&c.dependent).collect(), true)?;
    let s = doc.speeds.get_ref();
    let u = symbols(s.independent.iter().chain(&s.dependent).collect(), true)?;
    Ok((params, inputs, q, u))
}

impl Lowering<'_, '_> {
    /// The particles, then the rigid bodies, in file order.
    pub(super) fn bodies(&mut self, doc: &Doc) -> Result<Vec<Body>, ModelError> {
        let mut bodies = Vec::new();
        for (i, p) in doc.particles.iter().enumerate() {
            let p = p.get_ref();
            let what = format!("particles[{i}] {}", quote(p.name.get_ref()));
            let point = self.point_ref(own(&p.point, &p.name)?, &format!("{what} point"))?;
            let mass = self.scalar(&p.mass, &format!("{what} mass"), Allow::Constants)?;
            bodies.push(Body::Particle(Particle {
                name: p.name.get_ref().clone(),
                point,
                mass,
            }));
        }
        for (i, b) in doc.bodies.iter().enumerate() {
            let body = self.rigid_body(i, b.get_ref())?;
            bodies.push(Body::Rigid(body));
        }
        Ok(bodies)
    }

    /// `bodies[i]`: mass centre, frame, mass and the inertia dyadic (about `inertia_about`,
    /// default the mass centre; in `inertia.frame`, default the body's frame).
    fn rigid_body(&mut self, i: usize, b: &BodyDecl) -> Result<RigidBody, ModelError> {
        let what = format!("bodies[{i}] {}", quote(b.name.get_ref()));
        let masscenter =
            self.point_ref(own(&b.masscenter, &b.name)?, &format!("{what} masscenter"))?;
        let frame = self.frame_ref(own(&b.frame, &b.name)?, &format!("{what} frame"))?;
        let mass = self.scalar(&b.mass, &format!("{what} mass"), Allow::Constants)?;
        let ine = b.inertia.get_ref();
        let iframe = match &ine.frame {
            Some(f) => self.frame_ref(f, &format!("{what} inertia frame"))?,
            None => frame,
        };
        let mut comp = |e: &Option<Expr>, key: &str| -> Result<ExprId, ModelError> {
            match e {
                Some(e) => self.scalar(e, &format!("{what} inertia {key}"), Allow::All),
                None => Ok(self.ctx.zero()),
            }
        };
        let (xx, yy, zz) = (
            comp(&ine.xx, "xx")?,
            comp(&ine.yy, "yy")?,
            comp(&ine.zz, "zz")?,
        );
        let (xy, yz, zx) = (
            comp(&ine.xy, "xy")?,
            comp(&ine.yz, "yz")?,
            comp(&ine.zx, "zx")?,
        );
        let about = match &b.inertia_about {
            Some(p) => self.point_ref(p, &format!("{what} inertia_about"))?,
            None => masscenter,
        };
        let inertia = Inertia {
            frame: iframe,
            matrix: [[xx, xy, zx], [xy, yy, yz], [zx, yz, zz]],
            about,
        };
        Ok(RigidBody {
            name: b.name.get_ref().clone(),
            masscenter,
            frame,
            mass,
            inertia,
        })
    }

    /// `[[loads]]` (point + force, or frame + torque), then gravity on every body.
    pub(super) fn loads(
        &mut self,
        doc: &Doc,
        bodies: &[Body],
    ) -> Result<(Vec<Load>, Option<Vector>), ModelError> {
        let mut loads = Vec::new();
        for (i, ld) in doc.loads.iter().enumerate() {
            let span = ld.span();
            let ld = ld.get_ref();
            let what = format!("loads[{i}]");
            match (&ld.point, &ld.force, &ld.frame, &ld.torque) {
                (Some(p), Some(f), None, None) => {
                    let point = self.point_ref(p, &format!("{what} point"))?;
                    let force = self.vector(f, &format!("{what} force"))?;
                    loads.push(Load::Force { point, force });
                }
                (None, None, Some(fr), Some(t)) => {
                    let frame = self.frame_ref(fr, &format!("{what} frame"))?;
                    let torque = self.vector(t, &format!("{what} torque"))?;
                    loads.push(Load::Torque { frame, torque });
                }
                _ => {
                    return Err(self.err(
                        &span,
                        ModelErrorKind::Schema,
                        format!("{what}: give point + force, or frame + torque"),
                    ));
                }
            }
        }
        let gravity = match &doc.gravity {
            Some(g) => Some(self.vector(g, "gravity")?),
            None => None,
        };
        if let Some(g) = &gravity {
            for b in bodies {
                let (point, mass) = match b {
                    Body::Particle(p) => (p.point, p.mass),
                    Body::Rigid(r) => (r.masscenter, r.mass),
                };
                let force = g.scale(self.ctx, mass);
                loads.push(Load::Force { point, force });
            }
        }
        Ok((loads, gravity))
    }

    /// The kinematic equations, the configuration and the velocity constraints.
    #[allow(clippy::type_complexity)]
    pub(super) fn equations(
        &mut self,
        doc: &Doc,
    ) -> Result<(Vec<ExprId>, Vec<ExprId>, Vec<ExprId>), ModelError> {
        let mut kd = Vec::new();
        for (i, e) in doc.kinematics.get_ref().equations.iter().enumerate() {
            kd.push(self.scalar(e, &format!("kinematics.equations[{i}]"), Allow::All)?);
        }
        let (mut configuration, mut velocity) = (Vec::new(), Vec::new());
        if let Some(c) = &doc.constraints {
            for (i, e) in c.get_ref().configuration.iter().enumerate() {
                let what = format!("constraints.configuration[{i}]");
                configuration.push(self.scalar(e, &what, Allow::Configuration)?);
            }
            for (i, e) in c.get_ref().velocity.iter().enumerate() {
                velocity.push(self.scalar(e, &format!("constraints.velocity[{i}]"), Allow::All)?);
            }
        }
        Ok((kd, configuration, velocity))
    }

    /// The `[[events]]` functions, then `extra`'s.
    pub(super) fn events(
        &mut self,
        doc: &Doc,
        extra: &[(Src<'_>, Expr, String)],
    ) -> Result<Vec<ExprId>, ModelError> {
        let mut events = Vec::new();
        for (i, ev) in doc.events.iter().enumerate() {
            let ev = ev.get_ref();
            let what = format!("events[{i}] {}", quote(ev.name.get_ref()));
            let src = self.src;
            events.push(self.event(&src, &ev.expression, &what)?);
        }
        for (src, e, what) in extra {
            events.push(self.event(src, e, what)?);
        }
        Ok(events)
    }
}
