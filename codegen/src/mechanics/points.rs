//! Points: positions, velocities and accelerations (SymPy's `Point`), as methods of
//! [`World`].
//!
//! A point may be located relative to another (`set_pos`, `locate_new`), which makes the
//! points a forest; `pos_from` walks it. A velocity is either set (`set_vel`,
//! `v2pt_theory`) or derived on demand as `ᴺv_P = ᴺv_O + ᴺd/dt r_{O→P}` from the point it is
//! located relative to, as SymPy does.

use super::MechanicsError;
use super::ids::{FrameId, PointId};
use super::vector::Vector;
use super::world::{PointData, World};
use crate::expr::Context;
use crate::expr::hash::FxHashMap;

impl World {
    /// A new point (SymPy's `Point(name)`).
    pub fn point(&mut self, name: &str) -> PointId {
        self.points.push(PointData {
            name: name.to_string(),
            pos: None,
            vel: FxHashMap::default(),
            acc: FxHashMap::default(),
        });
        PointId(self.points.len() as u32 - 1)
    }

    /// A point's name.
    pub fn point_name(&self, p: PointId) -> &str {
        &self.points[p.index()].name
    }

    /// `p.set_pos(other, r)`: the position of `p` relative to `other` is `r`.
    pub fn set_pos(&mut self, p: PointId, other: PointId, r: Vector) {
        self.points[p.index()].pos = Some((other, r));
    }

    /// `other.locatenew(name, r)`.
    pub fn locate_new(&mut self, name: &str, other: PointId, r: Vector) -> PointId {
        let p = self.point(name);
        self.set_pos(p, other, r);
        p
    }

    /// Position of `p` relative to the root of its position tree, and that root.
    pub fn pos_root(&self, ctx: &mut Context, mut p: PointId) -> (PointId, Vector) {
        let mut r = Vector::zero();
        while let Some((o, v)) = self.points[p.index()].pos.clone() {
            r = r.add(ctx, &v);
            p = o;
        }
        (p, r)
    }

    /// `p.pos_from(other)`: the vector from `other` to `p`.
    pub fn pos_from(
        &self,
        ctx: &mut Context,
        p: PointId,
        other: PointId,
    ) -> Result<Vector, MechanicsError> {
        let (rp, a) = self.pos_root(ctx, p);
        let (ro, b) = self.pos_root(ctx, other);
        if rp != ro {
            return Err(MechanicsError::UnrelatedPoints(
                self.point_name(p).into(),
                self.point_name(other).into(),
            ));
        }
        Ok(a.sub(ctx, &b))
    }

    /// `p.set_vel(frame, v)`.
    pub fn set_vel(&mut self, p: PointId, frame: FrameId, v: Vector) {
        let d = &mut self.points[p.index()];
        d.vel.insert(frame, v);
        d.acc.remove(&frame);
    }

    /// `p.set_acc(frame, a)`.
    pub fn set_acc(&mut self, p: PointId, frame: FrameId, a: Vector) {
        self.points[p.index()].acc.insert(frame, a);
    }

    /// `p.vel(frame)`: as set, or else `v_o + ᴺd/dt r` from the point `o` it is located
    /// relative to (recursively), as SymPy does.
    pub fn vel(
        &mut self,
        ctx: &mut Context,
        p: PointId,
        frame: FrameId,
    ) -> Result<Vector, MechanicsError> {
        if let Some(v) = self.points[p.index()].vel.get(&frame) {
            return Ok(v.clone());
        }
        match self.points[p.index()].pos.clone() {
            Some((o, r)) => {
                let vo = self.vel(ctx, o, frame)?;
                let dr = self.dt(ctx, &r, frame)?;
                let v = vo.add(ctx, &dr);
                self.points[p.index()].vel.insert(frame, v.clone());
                Ok(v)
            }
            None => Err(MechanicsError::UndefinedVelocity {
                point: self.point_name(p).into(),
                frame: self.frame_name(frame).into(),
            }),
        }
    }

    /// `p.acc(frame)`: as set, or else `ᴺd/dt v`.
    pub fn acc(
        &mut self,
        ctx: &mut Context,
        p: PointId,
        frame: FrameId,
    ) -> Result<Vector, MechanicsError> {
        if let Some(a) = self.points[p.index()].acc.get(&frame) {
            return Ok(a.clone());
        }
        let v = self.vel(ctx, p, frame)?;
        let a = self.dt(ctx, &v, frame)?;
        self.points[p.index()].acc.insert(frame, a.clone());
        Ok(a)
    }

    /// `p.v2pt_theory(other, outframe, fixedframe)`: two points fixed in `fixed`,
    /// `ᴺv_p = ᴺv_o + ᴺω_B × r_{o→p}`. Sets and returns the velocity.
    ///
    /// `ω × r` has its components in the frames of `r`'s, as SymPy's `Vector.cross` gives
    /// them: when a set angular velocity is not the rate of its frame's orientation, the
    /// frames a vector's parts are in decide its time derivative (each part's transport term
    /// uses its own frame's set angular velocity), so the acceleration derived from this
    /// velocity is SymPy's only in SymPy's frames. After
    /// [`World::set_rates_consistent`] the components are in `ω`'s frames instead (the same
    /// vector and, every rate being its orientation's, the same derivative; the seed's link
    /// velocities then sum in the inertial frame: n = 10, 569 operations against 753).
    pub fn v2pt_theory(
        &mut self,
        ctx: &mut Context,
        p: PointId,
        other: PointId,
        out: FrameId,
        fixed: FrameId,
    ) -> Result<Vector, MechanicsError> {
        let vo = self.vel(ctx, other, out)?;
        let w = self.ang_vel(ctx, fixed, out)?;
        let r = self.pos_from(ctx, p, other)?;
        let in_r = !self.rates_consistent;
        let wr = self.cross_in(ctx, &w, &r, in_r)?;
        let v = vo.add(ctx, &wr);
        self.set_vel(p, out, v.clone());
        Ok(v)
    }

    /// `p.a2pt_theory(other, outframe, fixedframe)`:
    /// `ᴺa_p = ᴺa_o + ᴺα_B × r + ᴺω_B × (ᴺω_B × r)`. Sets and returns the acceleration.
    pub fn a2pt_theory(
        &mut self,
        ctx: &mut Context,
        p: PointId,
        other: PointId,
        out: FrameId,
        fixed: FrameId,
    ) -> Result<Vector, MechanicsError> {
        let ao = self.acc(ctx, other, out)?;
        let w = self.ang_vel(ctx, fixed, out)?;
        let al = self.ang_acc(ctx, fixed, out)?;
        let r = self.pos_from(ctx, p, other)?;
        let t1 = self.cross_in_frames_of_a(ctx, &al, &r)?;
        let wr = self.cross_in_frames_of_a(ctx, &w, &r)?;
        let t2 = self.cross_in_frames_of_a(ctx, &w, &wr)?;
        let a = ao.add(ctx, &t1).add(ctx, &t2);
        self.set_acc(p, out, a.clone());
        Ok(a)
    }
}
