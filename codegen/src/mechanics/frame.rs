//! Reference frames, their orientations and angular velocities (SymPy's `ReferenceFrame`),
//! and the vector operations that need them: `dot`, `cross`, `express`, `dt`.
//!
//! Frames form a tree. A frame oriented in its parent `P` by a simple rotation of angle `θ`
//! about a unit axis `k` (components in `P`) has the direction cosine matrix (Rodrigues)
//!
//! ```text
//!     ᴾR_B = cos θ · 1 + sin θ · [k]ₓ + (1 − cos θ) k kᵀ,
//! ```
//! whose columns are `B.x, B.y, B.z` in `P`'s basis, so `[v]_P = ᴾR_B [v]_B`; chains compose,
//! `ᴺR_B = ᴺR_P ᴾR_B`. The angular velocity of `B` in `P` is `θ̇ k` unless set explicitly
//! (`set_ang_vel`, as the seed does with `u` in place of `q̇`), and angular velocities add
//! along the chain: `ᴺω_B = ᴺω_P + ᴾω_B` (Kane & Levinson, §2.4).
//!
//! The time derivative of a vector in a frame `N` is taken component-wise in each frame `F`
//! it has components in, with the transport term (Kane & Levinson, eq. 2.6.2):
//! `ᴺd/dt (c_F) = ᶠd/dt (c_F) + ᴺω_F × c_F`.

use super::MechanicsError;
use super::vector::{Vector, cross3};
use crate::expr::hash::FxHashMap;
use crate::expr::{Context, ExprId};

/// A reference frame: an index into a [`World`].
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct FrameId(pub(crate) u32);

/// A point: an index into a [`World`].
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct PointId(pub(crate) u32);

type Mat3 = [[ExprId; 3]; 3];

#[derive(Clone, Debug)]
struct FrameData {
    name: String,
    /// Parent, `ᴾR_self`, and the angular velocity of self in the parent.
    parent: Option<(FrameId, Mat3, Vector)>,
}

#[derive(Clone, Debug)]
struct PointData {
    name: String,
    /// Position relative to another point.
    pos: Option<(PointId, Vector)>,
    /// Velocities set or computed, per frame.
    vel: FxHashMap<FrameId, Vector>,
    /// Accelerations set or computed, per frame.
    acc: FxHashMap<FrameId, Vector>,
}

/// Frames and points, with memoized direction cosines and angular velocities.
#[derive(Clone, Debug, Default)]
pub struct World {
    frames: Vec<FrameData>,
    points: Vec<PointData>,
    root_dcm: FxHashMap<FrameId, Mat3>,
    pair_dcm: FxHashMap<(FrameId, FrameId), Mat3>,
    root_omega: FxHashMap<FrameId, Vector>,
}

fn identity(ctx: &Context) -> Mat3 {
    let (z, o) = (ctx.zero(), ctx.one());
    [[o, z, z], [z, o, z], [z, z, o]]
}

fn matmul(ctx: &mut Context, a: &Mat3, b: &Mat3) -> Mat3 {
    let mut out = identity(ctx);
    for i in 0..3 {
        for j in 0..3 {
            let terms: Vec<ExprId> = (0..3).map(|k| ctx.mul(a[i][k], b[k][j])).collect();
            out[i][j] = ctx.sum(terms);
        }
    }
    out
}

fn transpose(a: &Mat3) -> Mat3 {
    let mut t = *a;
    for (i, row) in a.iter().enumerate() {
        for (j, &v) in row.iter().enumerate() {
            t[j][i] = v;
        }
    }
    t
}

fn matvec(ctx: &mut Context, a: &Mat3, v: [ExprId; 3]) -> [ExprId; 3] {
    let mut out = [ctx.zero(); 3];
    for (i, row) in a.iter().enumerate() {
        let terms: Vec<ExprId> = (0..3).map(|k| ctx.mul(row[k], v[k])).collect();
        out[i] = ctx.sum(terms);
    }
    out
}

impl World {
    /// An empty world.
    pub fn new() -> World {
        World::default()
    }

    // ----- frames --------------------------------------------------------------------------

    /// A new frame with no orientation (a root, typically the inertial frame `N`).
    pub fn frame(&mut self, name: &str) -> FrameId {
        self.frames.push(FrameData {
            name: name.to_string(),
            parent: None,
        });
        FrameId(self.frames.len() as u32 - 1)
    }

    /// A frame's name.
    pub fn frame_name(&self, f: FrameId) -> &str {
        &self.frames[f.0 as usize].name
    }

    /// SymPy's `parent.orientnew(name, 'Axis', [angle, axis])`: a new frame rotated from
    /// `parent` by `angle` about the unit vector `axis` (components in `parent`).
    pub fn orient_axis(
        &mut self,
        ctx: &mut Context,
        name: &str,
        parent: FrameId,
        angle: ExprId,
        axis: [ExprId; 3],
    ) -> FrameId {
        let (c, s) = (ctx.cos(angle), ctx.sin(angle));
        let one = ctx.one();
        let omc = ctx.sub(one, c);
        let mut r = identity(ctx);
        // [k]ₓ, the cross-product matrix of k.
        let z = ctx.zero();
        let nk = axis.map(|e| ctx.neg(e));
        let kx = [
            [z, nk[2], axis[1]],
            [axis[2], z, nk[0]],
            [nk[1], axis[0], z],
        ];
        for i in 0..3 {
            for j in 0..3 {
                let id = if i == j { c } else { z };
                let skew = ctx.mul(s, kx[i][j]);
                let kk = ctx.product([omc, axis[i], axis[j]]);
                r[i][j] = ctx.sum([id, skew, kk]);
            }
        }
        let rate = ctx.diff_t(angle);
        let wc = axis.map(|k| ctx.mul(rate, k));
        let omega = Vector::new(ctx, parent, wc);
        self.frames.push(FrameData {
            name: name.to_string(),
            parent: Some((parent, r, omega)),
        });
        FrameId(self.frames.len() as u32 - 1)
    }

    /// Set the angular velocity of `frame` in its parent (SymPy's `set_ang_vel`), e.g. to
    /// `u·N.z` in place of `q̇·N.z`. Only the parent is supported as the reference.
    pub fn set_ang_vel(
        &mut self,
        frame: FrameId,
        parent: FrameId,
        omega: Vector,
    ) -> Result<(), MechanicsError> {
        let parent_name = self.frames[parent.0 as usize].name.clone();
        let data = &mut self.frames[frame.0 as usize];
        match &mut data.parent {
            Some((p, _, w)) if *p == parent => {
                *w = omega;
                self.root_omega.clear();
                Ok(())
            }
            _ => Err(MechanicsError::Unsupported(format!(
                "set_ang_vel: `{}` is not oriented relative to `{parent_name}`",
                data.name
            ))),
        }
    }

    fn root_of(&self, mut f: FrameId) -> FrameId {
        while let Some((p, _, _)) = &self.frames[f.0 as usize].parent {
            f = *p;
        }
        f
    }

    /// `ᴿR_f` with `R` the root of `f`'s tree (memoized).
    fn dcm_root(&mut self, ctx: &mut Context, f: FrameId) -> Mat3 {
        if let Some(m) = self.root_dcm.get(&f) {
            return *m;
        }
        let m = match self.frames[f.0 as usize].parent.clone() {
            None => identity(ctx),
            Some((p, r, _)) => {
                let pr = self.dcm_root(ctx, p);
                matmul(ctx, &pr, &r)
            }
        };
        self.root_dcm.insert(f, m);
        m
    }

    /// `ᵃR_b`: columns are `b`'s unit vectors in `a`'s basis, `[v]_a = ᵃR_b [v]_b`
    /// (SymPy's `a.dcm(b)`). Memoized.
    pub fn dcm(
        &mut self,
        ctx: &mut Context,
        a: FrameId,
        b: FrameId,
    ) -> Result<Mat3, MechanicsError> {
        if a == b {
            return Ok(identity(ctx));
        }
        if let Some(m) = self.pair_dcm.get(&(a, b)) {
            return Ok(*m);
        }
        if self.root_of(a) != self.root_of(b) {
            return Err(MechanicsError::Unsupported(format!(
                "frames `{}` and `{}` are not oriented relative to each other",
                self.frame_name(a),
                self.frame_name(b)
            )));
        }
        // If a is the parent of b (the common case), use the stored rotation directly.
        let m = match &self.frames[b.0 as usize].parent {
            Some((p, r, _)) if *p == a => *r,
            _ => {
                let ra = self.dcm_root(ctx, a);
                let rb = self.dcm_root(ctx, b);
                matmul(ctx, &transpose(&ra), &rb)
            }
        };
        self.pair_dcm.insert((a, b), m);
        Ok(m)
    }

    /// Angular velocity of `f` in its tree's root (memoized).
    fn omega_root(&mut self, ctx: &mut Context, f: FrameId) -> Vector {
        if let Some(w) = self.root_omega.get(&f) {
            return w.clone();
        }
        let w = match self.frames[f.0 as usize].parent.clone() {
            None => Vector::zero(),
            Some((p, _, w)) => {
                let wp = self.omega_root(ctx, p);
                wp.add(ctx, &w)
            }
        };
        self.root_omega.insert(f, w.clone());
        w
    }

    /// `ᴺω_F`, the angular velocity of `f` in `n` (SymPy's `f.ang_vel_in(n)`).
    pub fn ang_vel(
        &mut self,
        ctx: &mut Context,
        f: FrameId,
        n: FrameId,
    ) -> Result<Vector, MechanicsError> {
        if f == n {
            return Ok(Vector::zero());
        }
        if let Some((p, _, w)) = &self.frames[f.0 as usize].parent {
            if *p == n {
                return Ok(w.clone());
            }
        }
        if self.root_of(f) != self.root_of(n) {
            return Err(MechanicsError::Unsupported(format!(
                "frames `{}` and `{}` are not oriented relative to each other",
                self.frame_name(f),
                self.frame_name(n)
            )));
        }
        let wf = self.omega_root(ctx, f);
        let wn = self.omega_root(ctx, n);
        Ok(wf.sub(ctx, &wn))
    }

    /// `ᴺα_F = ᴺd/dt ᴺω_F`, the angular acceleration.
    pub fn ang_acc(
        &mut self,
        ctx: &mut Context,
        f: FrameId,
        n: FrameId,
    ) -> Result<Vector, MechanicsError> {
        let w = self.ang_vel(ctx, f, n)?;
        self.dt(ctx, &w, n)
    }

    // ----- vector operations ---------------------------------------------------------------

    /// `v` expressed in `frame` alone (SymPy's `express`).
    pub fn express(
        &mut self,
        ctx: &mut Context,
        v: &Vector,
        frame: FrameId,
    ) -> Result<[ExprId; 3], MechanicsError> {
        let mut acc: [Vec<ExprId>; 3] = Default::default();
        for &(f, c) in v.parts() {
            let r = self.dcm(ctx, frame, f)?;
            let cf = matvec(ctx, &r, c);
            for k in 0..3 {
                acc[k].push(cf[k]);
            }
        }
        Ok(acc.map(|terms| ctx.sum(terms)))
    }

    /// The terms of `a · b`, each a product `a_F,i · ᶠR_G[i][j] · b_G,j` of one pair of
    /// components, with zeros skipped. Their sum is the dot product; keeping them apart lets
    /// Kane's method collect equal terms of different particles.
    pub fn dot_terms(
        &mut self,
        ctx: &mut Context,
        a: &Vector,
        b: &Vector,
    ) -> Result<Vec<ExprId>, MechanicsError> {
        let mut terms = Vec::new();
        for &(fa, ca) in a.parts() {
            for &(fb, cb) in b.parts() {
                let r = self.dcm(ctx, fa, fb)?;
                for i in 0..3 {
                    if ctx.is_zero(ca[i]) {
                        continue;
                    }
                    for j in 0..3 {
                        if ctx.is_zero(cb[j]) || ctx.is_zero(r[i][j]) {
                            continue;
                        }
                        terms.push(ctx.product([ca[i], r[i][j], cb[j]]));
                    }
                }
            }
        }
        Ok(terms)
    }

    /// `a · b`.
    pub fn dot(
        &mut self,
        ctx: &mut Context,
        a: &Vector,
        b: &Vector,
    ) -> Result<ExprId, MechanicsError> {
        let t = self.dot_terms(ctx, a, b)?;
        Ok(ctx.sum(t))
    }

    /// `a × b`, with each result component in the frame of the component of `a`.
    pub fn cross(
        &mut self,
        ctx: &mut Context,
        a: &Vector,
        b: &Vector,
    ) -> Result<Vector, MechanicsError> {
        let mut out = Vector::zero();
        for &(fa, ca) in a.parts() {
            for &(fb, cb) in b.parts() {
                let r = self.dcm(ctx, fa, fb)?;
                let cb_in_a = matvec(ctx, &r, cb);
                let c = cross3(ctx, ca, cb_in_a);
                let v = Vector::new(ctx, fa, c);
                out = out.add(ctx, &v);
            }
        }
        Ok(out)
    }

    /// `ᴺd/dt v`, the time derivative of `v` in frame `n`.
    pub fn dt(
        &mut self,
        ctx: &mut Context,
        v: &Vector,
        n: FrameId,
    ) -> Result<Vector, MechanicsError> {
        let mut out = Vector::zero();
        for &(f, c) in v.parts() {
            let dc = c.map(|e| ctx.diff_t(e));
            let local = Vector::new(ctx, f, dc);
            out = out.add(ctx, &local);
            let w = self.ang_vel(ctx, f, n)?;
            if !w.is_zero() {
                let cv = Vector::new(ctx, f, c);
                let tr = self.cross(ctx, &w, &cv)?;
                out = out.add(ctx, &tr);
            }
        }
        Ok(out)
    }

    // ----- points --------------------------------------------------------------------------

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
        &self.points[p.0 as usize].name
    }

    /// `p.set_pos(other, r)`: the position of `p` relative to `other` is `r`.
    pub fn set_pos(&mut self, p: PointId, other: PointId, r: Vector) {
        self.points[p.0 as usize].pos = Some((other, r));
    }

    /// `other.locatenew(name, r)`.
    pub fn locate_new(&mut self, name: &str, other: PointId, r: Vector) -> PointId {
        let p = self.point(name);
        self.set_pos(p, other, r);
        p
    }

    /// Position of `p` relative to the root of its position tree, and that root.
    fn pos_root(&self, ctx: &mut Context, mut p: PointId) -> (PointId, Vector) {
        let mut r = Vector::zero();
        while let Some((o, v)) = self.points[p.0 as usize].pos.clone() {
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
            return Err(MechanicsError::Unsupported(format!(
                "points `{}` and `{}` are not located relative to each other",
                self.point_name(p),
                self.point_name(other)
            )));
        }
        Ok(a.sub(ctx, &b))
    }

    /// `p.set_vel(frame, v)`.
    pub fn set_vel(&mut self, p: PointId, frame: FrameId, v: Vector) {
        let d = &mut self.points[p.0 as usize];
        d.vel.insert(frame, v);
        d.acc.remove(&frame);
    }

    /// `p.set_acc(frame, a)`.
    pub fn set_acc(&mut self, p: PointId, frame: FrameId, a: Vector) {
        self.points[p.0 as usize].acc.insert(frame, a);
    }

    /// `p.vel(frame)`: as set, or else `v_o + ᴺd/dt r` from the point `o` it is located
    /// relative to (recursively), as SymPy does.
    pub fn vel(
        &mut self,
        ctx: &mut Context,
        p: PointId,
        frame: FrameId,
    ) -> Result<Vector, MechanicsError> {
        if let Some(v) = self.points[p.0 as usize].vel.get(&frame) {
            return Ok(v.clone());
        }
        match self.points[p.0 as usize].pos.clone() {
            Some((o, r)) => {
                let vo = self.vel(ctx, o, frame)?;
                let dr = self.dt(ctx, &r, frame)?;
                let v = vo.add(ctx, &dr);
                self.points[p.0 as usize].vel.insert(frame, v.clone());
                Ok(v)
            }
            None => Err(MechanicsError::Unsupported(format!(
                "velocity of point `{}` in frame `{}` is not defined",
                self.point_name(p),
                self.frame_name(frame)
            ))),
        }
    }

    /// `p.acc(frame)`: as set, or else `ᴺd/dt v`.
    pub fn acc(
        &mut self,
        ctx: &mut Context,
        p: PointId,
        frame: FrameId,
    ) -> Result<Vector, MechanicsError> {
        if let Some(a) = self.points[p.0 as usize].acc.get(&frame) {
            return Ok(a.clone());
        }
        let v = self.vel(ctx, p, frame)?;
        let a = self.dt(ctx, &v, frame)?;
        self.points[p.0 as usize].acc.insert(frame, a.clone());
        Ok(a)
    }

    /// `p.v2pt_theory(other, outframe, fixedframe)`: two points fixed in `fixed`,
    /// `ᴺv_p = ᴺv_o + ᴺω_B × r_{o→p}`. Sets and returns the velocity.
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
        let wr = self.cross(ctx, &w, &r)?;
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
        let t1 = self.cross(ctx, &al, &r)?;
        let wr = self.cross(ctx, &w, &r)?;
        let t2 = self.cross(ctx, &w, &wr)?;
        let a = ao.add(ctx, &t1).add(ctx, &t2);
        self.set_acc(p, out, a.clone());
        Ok(a)
    }

    /// Unit vector `frame.x` (`axis` 0), `.y` (1) or `.z` (2).
    pub fn unit(&self, ctx: &Context, frame: FrameId, axis: usize) -> Vector {
        Vector::unit(ctx, frame, axis)
    }
}
