//! Frames and points of a model document, lowered into the [`World`](crate::mechanics::World):
//! orientations, angular velocities, positions and velocities, each checked where it is
//! declared.

use super::*;
use crate::mechanics::rotation_sequence;

impl Lowering<'_, '_> {
    pub(super) fn frame(&mut self, i: usize, f: &Spanned<FrameDecl>) -> Result<(), ModelError> {
        let span = f.span();
        let f = f.get_ref();
        let name = f.name.get_ref().as_str();
        let what = format!("frames[{i}] {}", quote(name));
        let missing = |key: &str| {
            self.src.at(
                &span,
                ModelErrorKind::Schema,
                format!("{what}: {key} is missing"),
            )
        };
        let how = [
            f.axis.is_some() || f.angle.is_some(),
            f.body.is_some(),
            f.space.is_some(),
        ];
        if how.iter().filter(|x| **x).count() > 1 {
            return Err(self.err(
                &span,
                ModelErrorKind::Schema,
                format!("{what}: give one of axis + angle, body + angles, space + angles"),
            ));
        }
        let id = match &f.parent {
            None => {
                if how.iter().any(|x| *x) || f.angles.is_some() {
                    return Err(self.err(
                        &span,
                        ModelErrorKind::Schema,
                        format!("{what}: an orientation needs a parent frame"),
                    ));
                }
                if f.ang_vel.is_none() {
                    return Err(self.err(
                        &span,
                        ModelErrorKind::Schema,
                        format!("{what}: a frame without a parent must set ang_vel"),
                    ));
                }
                self.world.frame(name)
            }
            Some(p) => {
                let parent = self.frame_ref(p, &format!("{what} parent"))?;
                if let Some(seq) = f.body.as_ref().or(f.space.as_ref()) {
                    let Some(angles) = &f.angles else {
                        return Err(missing("angles"));
                    };
                    // SymPy's spellings: "ZXY", "zxy", "312" (also mixed).
                    if rotation_sequence(seq.get_ref()).is_err() {
                        return Err(self.err(
                            &seq.span(),
                            ModelErrorKind::Value,
                            format!(
                                "{what}: {} is not a rotation sequence: write three axes, no \
                                 axis twice in a row, as letters or digits (\"ZXY\", \"zxy\" \
                                 or \"312\"; \"ZXZ\" or \"313\")",
                                quote(seq.get_ref())
                            ),
                        ));
                    }
                    if angles.get_ref().len() != 3 {
                        return Err(self.err(
                            &angles.span(),
                            ModelErrorKind::Value,
                            format!(
                                "{what}: the rotation sequence {} needs three angles, not {}",
                                quote(seq.get_ref()),
                                angles.get_ref().len()
                            ),
                        ));
                    }
                    let mut a = [self.ctx.zero(); 3];
                    for (k, e) in angles.get_ref().iter().enumerate() {
                        a[k] = self.scalar(e, &format!("{what} angles[{k}]"), Allow::All)?;
                    }
                    let r = if f.body.is_some() {
                        self.world
                            .orient_new_body(self.ctx, name, parent, a, seq.get_ref())
                    } else {
                        self.world
                            .orient_new_space(self.ctx, name, parent, a, seq.get_ref())
                    };
                    r.map_err(|e| self.mech(&span, &what, e))?
                } else {
                    let (Some(axis), Some(angle)) = (&f.axis, &f.angle) else {
                        return Err(missing(if f.axis.is_none() { "axis" } else { "angle" }));
                    };
                    let ax = self.vector(axis, &format!("{what} axis"))?;
                    if ax.is_zero() {
                        return Err(self.src.in_expr(
                            axis,
                            0,
                            ModelErrorKind::Value,
                            format!("{what} axis: {} is the zero vector", quote(axis.get_ref())),
                        ));
                    }
                    let an = self.scalar(angle, &format!("{what} angle"), Allow::All)?;
                    self.world
                        .orient_new_axis(self.ctx, name, parent, an, &ax)
                        .map_err(|e| self.mech(&span, &what, e))?
                }
            }
        };
        if f.angles.is_some() && f.body.is_none() && f.space.is_none() {
            return Err(self.err(
                &span,
                ModelErrorKind::Schema,
                format!("{what}: angles need body = \"…\" or space = \"…\""),
            ));
        }
        self.tab.frames.push(id);
        if let Some(w) = &f.ang_vel {
            let reference = match (&f.ang_vel_in, &f.parent) {
                (Some(r), _) | (None, Some(r)) => {
                    self.frame_ref(r, &format!("{what} ang_vel_in"))?
                }
                (None, None) => self.tab.inertial,
            };
            let omega = self.vector(w, &format!("{what} ang_vel"))?;
            self.world
                .set_ang_vel(self.ctx, id, reference, omega.clone())
                .map_err(|e| self.mech(&span, &what, e))?;
            self.set_ang_vels.push(SetAngVel {
                index: i,
                frame: id,
                reference,
                omega,
                span: w.span(),
            });
        } else if let Some(r) = &f.ang_vel_in {
            return Err(self.err(
                &r.span(),
                ModelErrorKind::Schema,
                format!("{what}: ang_vel_in without ang_vel"),
            ));
        }
        Ok(())
    }

    pub(super) fn point(&mut self, i: usize, p: &Spanned<PointDecl>) -> Result<(), ModelError> {
        let span = p.span();
        let p = p.get_ref();
        let name = p.name.get_ref().as_str();
        let what = format!("points[{i}] {}", quote(name));
        let id = match (&p.origin, &p.pos) {
            (Some(o), Some(pos)) => {
                let origin = self.point_ref(o, &format!("{what} origin"))?;
                let r = self.vector(pos, &format!("{what} pos"))?;
                self.world.locate_new(name, origin, r)
            }
            (None, None) => self.world.point(name),
            _ => {
                return Err(self.err(
                    &span,
                    ModelErrorKind::Schema,
                    format!("{what}: origin and pos go together"),
                ));
            }
        };
        // The point's own velocity may use the point (its position from another point),
        // as SymPy's `P.set_vel(N, …P.pos_from(Q)…)` can.
        self.tab.points.push(id);
        match (&p.vel, &p.v2pt) {
            (Some(_), Some(_)) => {
                return Err(self.err(
                    &span,
                    ModelErrorKind::Schema,
                    format!("{what}: give vel or v2pt, not both"),
                ));
            }
            (Some(v), None) => {
                let v = self.vector(v, &format!("{what} vel"))?;
                self.world.set_vel(id, self.tab.inertial, v);
            }
            (None, Some(pair)) => {
                let pr = pair.get_ref();
                if pr.len() != 2 || p.origin.is_none() {
                    return Err(self.err(
                        &pair.span(),
                        ModelErrorKind::Schema,
                        format!(
                            "{what}: v2pt = [\"OTHER\", \"FRAME\"] needs two names and the \
                             point's origin + pos"
                        ),
                    ));
                }
                let other = self.point_ref(&pr[0], &format!("{what} v2pt"))?;
                let frame = self.frame_ref(&pr[1], &format!("{what} v2pt"))?;
                self.world
                    .v2pt_theory(self.ctx, id, other, self.tab.inertial, frame)
                    .map_err(|e| self.mech(&pair.span(), &what, e))?;
            }
            (None, None) if p.origin.is_none() => {
                return Err(self.err(
                    &span,
                    ModelErrorKind::Schema,
                    format!("{what}: a point without origin + pos must give vel"),
                ));
            }
            (None, None) => {}
        }
        Ok(())
    }
}
