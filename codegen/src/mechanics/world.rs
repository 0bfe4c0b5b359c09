//! Reference frames, their orientations and angular velocities (SymPy's `ReferenceFrame`),
//! and the vector operations that need them: `dot`, `cross`, `express`, `dt`.
//!
//! **Orientation.** Frames oriented relative to a parent form trees; each stores the
//! direction cosine matrix `ᴾR_B` whose columns are `B.x, B.y, B.z` in `P`'s basis, so
//! `[v]_P = ᴾR_B [v]_B`, and chains compose, `ᴺR_B = ᴺR_P ᴾR_B`. A frame without a parent
//! (the inertial frame, or a wheel known only by its angular velocity) is a root.
//!
//! **Angular velocity** is a separate graph, as in SymPy: orienting `B` in `P` adds the edge
//! `ᴾω_B` (and `ᴮω_P = −ᴾω_B`), and `set_ang_vel(B, R, ω)` adds or replaces the edge between
//! `B` and any frame `R`. `ᴺω_F` is the sum of the edges along the shortest path from `F` to
//! `N` (breadth first, neighbours in insertion order: SymPy's choice), which is the addition
//! theorem `ᴺω_F = ᴺω_A + ᴬω_F` (Kane & Levinson, §2.4).
//!
//! **Time derivatives** of a vector in a frame `N` are taken component-wise in each frame `F`
//! it has components in, with the transport term (Kane & Levinson, eq. 2.6.2):
//! `ᴺd/dt (c_F) = ᶠd/dt (c_F) + ᴺω_F × c_F`.

mod path;

use std::collections::VecDeque;

use super::MechanicsError;
use super::ids::{FrameId, PointId};
use super::mat3::{Mat3, cross3, identity, matmul, matvec, transpose};
use super::vector::Vector;
use crate::expr::hash::FxHashMap;
use crate::expr::{Context, ExprId};

#[derive(Clone, Debug)]
pub(super) struct FrameData {
    name: String,
    /// Orientation parent and `ᴾR_self`.
    pub(super) orient: Option<(FrameId, Mat3)>,
    /// The orientation's own rate `ᴾω_self` (what orienting put on the edge to the parent,
    /// before any `set_ang_vel`).
    pub(super) orient_rate: Option<Vector>,
    /// Angular-velocity edges in insertion order: `(other, ᵒᵗʰᵉʳω_self)`.
    ang_vel: Vec<(FrameId, Vector)>,
}

#[derive(Clone, Debug)]
pub(super) struct PointData {
    pub(super) name: String,
    /// Position relative to another point.
    pub(super) pos: Option<(PointId, Vector)>,
    /// Velocities set or computed, per frame.
    pub(super) vel: FxHashMap<FrameId, Vector>,
    /// Accelerations set or computed, per frame.
    pub(super) acc: FxHashMap<FrameId, Vector>,
}

/// Frames and points, with memoized direction cosines and angular velocities.
#[derive(Clone, Debug, Default)]
pub struct World {
    pub(super) frames: Vec<FrameData>,
    pub(super) points: Vec<PointData>,
    root_dcm: FxHashMap<FrameId, Mat3>,
    pair_dcm: FxHashMap<(FrameId, FrameId), Mat3>,
    omega: FxHashMap<(FrameId, FrameId), Vector>,
    /// `v2pt_theory` may put `ω × r` in `ω`'s frames (see [`World::set_rates_consistent`]).
    pub(super) rates_consistent: bool,
    /// Direction cosines through the root even below a common ancestor
    /// ([`World::set_dcm_through_root`]).
    dcm_through_root: bool,
}

impl World {
    /// An empty world.
    pub fn new() -> World {
        World::default()
    }

    // ----- frames --------------------------------------------------------------------------

    /// A new frame with no orientation (SymPy's `ReferenceFrame(name)`): the inertial
    /// frame, or a frame given by its angular velocity alone.
    pub fn frame(&mut self, name: &str) -> FrameId {
        self.frames.push(FrameData {
            name: name.to_string(),
            orient: None,
            orient_rate: None,
            ang_vel: Vec::new(),
        });
        FrameId(self.frames.len() as u32 - 1)
    }

    /// A frame's name.
    pub fn frame_name(&self, f: FrameId) -> &str {
        &self.frames[f.index()].name
    }

    /// Number of frames.
    pub fn frame_count(&self) -> usize {
        self.frames.len()
    }

    /// A new frame oriented in `parent` by the direction cosines `ᴾR_new` (columns: the new
    /// frame's unit vectors in the parent's basis) and with angular velocity `omega` in the
    /// parent. The `orient_new_*` constructors call this.
    pub fn orient_new_dcm(
        &mut self,
        ctx: &mut Context,
        name: &str,
        parent: FrameId,
        dcm: Mat3,
        omega: Vector,
    ) -> FrameId {
        let f = self.frame(name);
        self.frames[f.index()].orient = Some((parent, dcm));
        self.frames[f.index()].orient_rate = Some(omega.clone());
        self.insert_edge(ctx, f, parent, omega);
        f
    }

    /// SymPy's `frame.set_ang_vel(reference, omega)`: the angular velocity of `frame` in
    /// `reference` is `omega` (and that of `reference` in `frame` is `−omega`), replacing
    /// what orientation or an earlier call said about this pair.
    pub fn set_ang_vel(
        &mut self,
        ctx: &mut Context,
        frame: FrameId,
        reference: FrameId,
        omega: Vector,
    ) -> Result<(), MechanicsError> {
        if frame == reference {
            return Err(MechanicsError::Unsupported(format!(
                "set_ang_vel: frame `{}` relative to itself",
                self.frame_name(frame)
            )));
        }
        self.insert_edge(ctx, frame, reference, omega);
        Ok(())
    }

    fn insert_edge(&mut self, ctx: &mut Context, f: FrameId, other: FrameId, omega: Vector) {
        let back = omega.neg(ctx);
        for (a, b, w) in [(f, other, omega), (other, f, back)] {
            let edges = &mut self.frames[a.index()].ang_vel;
            match edges.iter_mut().find(|(o, _)| *o == b) {
                Some(e) => e.1 = w,
                None => edges.push((b, w)),
            }
        }
        self.omega.clear();
    }

    pub(super) fn root_of(&self, mut f: FrameId) -> FrameId {
        while let Some((p, _)) = &self.frames[f.index()].orient {
            f = *p;
        }
        f
    }

    /// `ᴿR_f` with `R` the root of `f`'s orientation tree (memoized).
    fn dcm_root(&mut self, ctx: &mut Context, f: FrameId) -> Mat3 {
        if let Some(m) = self.root_dcm.get(&f) {
            return *m;
        }
        let m = match self.frames[f.index()].orient {
            None => identity(ctx),
            Some((p, r)) => {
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
            return Err(MechanicsError::UnrelatedFrames(
                self.frame_name(a).into(),
                self.frame_name(b).into(),
                "oriented",
            ));
        }
        // Parent and child (the common cases) use the stored rotation directly.
        let m = match (
            &self.frames[b.index()].orient,
            &self.frames[a.index()].orient,
        ) {
            (Some((p, r)), _) if *p == a => *r,
            (_, Some((p, r))) if *p == b => transpose(r),
            _ => {
                if let Some(m) = self.dcm_below_root(ctx, a, b)? {
                    m
                } else {
                    let ra = self.dcm_root(ctx, a);
                    let rb = self.dcm_root(ctx, b);
                    matmul(ctx, &transpose(&ra), &rb)
                }
            }
        };
        self.pair_dcm.insert((a, b), m);
        Ok(m)
    }

    /// `ᴺω_F`, the angular velocity of `f` in `n` (SymPy's `f.ang_vel_in(n)`): the sum of
    /// the edges along the shortest path of the angular-velocity graph. Memoized.
    pub fn ang_vel(
        &mut self,
        ctx: &mut Context,
        f: FrameId,
        n: FrameId,
    ) -> Result<Vector, MechanicsError> {
        if f == n {
            return Ok(Vector::zero());
        }
        if let Some(w) = self.omega.get(&(f, n)) {
            return Ok(w.clone());
        }
        // Breadth-first search from f; `prev[g]` is the frame g was reached from.
        let mut prev: Vec<Option<FrameId>> = vec![None; self.frames.len()];
        let mut queue = VecDeque::from([f]);
        prev[f.index()] = Some(f);
        while let Some(g) = queue.pop_front() {
            if g == n {
                break;
            }
            for (o, _) in &self.frames[g.index()].ang_vel {
                if prev[o.index()].is_none() {
                    prev[o.index()] = Some(g);
                    queue.push_back(*o);
                }
            }
        }
        if prev[n.index()].is_none() {
            return Err(MechanicsError::UnrelatedFrames(
                self.frame_name(f).into(),
                self.frame_name(n).into(),
                "given an angular velocity",
            ));
        }
        let mut path = vec![n];
        while *path.last().expect("non-empty") != f {
            let g = *path.last().expect("non-empty");
            path.push(prev[g.index()].expect("on the path"));
        }
        path.reverse();
        let mut w = Vector::zero();
        for pair in path.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            let edge = self.frames[a.index()]
                .ang_vel
                .iter()
                .find(|(o, _)| *o == b)
                .map(|(_, v)| v.clone())
                .expect("edge on the path");
            w = w.add(ctx, &edge);
        }
        self.omega.insert((f, n), w.clone());
        Ok(w)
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

    /// `|a| = sqrt(a · a)`.
    pub fn magnitude(&mut self, ctx: &mut Context, a: &Vector) -> Result<ExprId, MechanicsError> {
        let aa = self.dot(ctx, a, a)?;
        Ok(ctx.sqrt(aa))
    }

    /// `a / |a|`, with no square root when `a · a` is 1 exactly.
    pub fn normalize(&mut self, ctx: &mut Context, a: &Vector) -> Result<Vector, MechanicsError> {
        let aa = self.dot(ctx, a, a)?;
        if ctx.is_zero(aa) {
            return Err(MechanicsError::Unsupported(
                "normalize: the zero vector has no direction".into(),
            ));
        }
        if aa == ctx.one() {
            return Ok(a.clone());
        }
        let s = ctx.sqrt(aa);
        let inv = ctx.pow(s, -1);
        Ok(a.scale(ctx, inv))
    }

    /// `a × b` as SymPy's `Vector.cross` writes it: each result component in the frame of
    /// `b`'s component (`cross_in(.., true)`).
    pub fn cross(
        &mut self,
        ctx: &mut Context,
        a: &Vector,
        b: &Vector,
    ) -> Result<Vector, MechanicsError> {
        self.cross_in(ctx, a, b, true)
    }

    /// `a × b` with each result component in the frame of `a`'s component
    /// (`cross_in(.., false)`; not SymPy's choice, see [`World::cross`]): the two-point
    /// acceleration theorem's `α × r` and `ω × (ω × r)` ([`World::a2pt_theory`]).
    pub fn cross_in_frames_of_a(
        &mut self,
        ctx: &mut Context,
        a: &Vector,
        b: &Vector,
    ) -> Result<Vector, MechanicsError> {
        self.cross_in(ctx, a, b, false)
    }

    /// `a × b`, each result component in the frame of `a`'s component, or with `in_b` in
    /// the frame of `b`'s (SymPy's `Vector.cross` convention, which model files' `cross`
    /// follows: it keeps a constraint's `ω × r` in the body frame, and the dependent
    /// rolling disc's M_full + F_full at 98 operations instead of 230). `v2pt_theory` uses
    /// `b`'s frames too, or `a`'s when every rate is its orientation's
    /// ([`World::set_rates_consistent`]).
    pub fn cross_in(
        &mut self,
        ctx: &mut Context,
        a: &Vector,
        b: &Vector,
        in_b: bool,
    ) -> Result<Vector, MechanicsError> {
        let mut out = Vector::zero();
        for &(fa, ca) in a.parts() {
            for &(fb, cb) in b.parts() {
                let v = if in_b {
                    let r = self.dcm(ctx, fb, fa)?;
                    let ca_in_b = matvec(ctx, &r, ca);
                    let c = cross3(ctx, ca_in_b, cb);
                    Vector::new(ctx, fb, c)
                } else {
                    let r = self.dcm(ctx, fa, fb)?;
                    let cb_in_a = matvec(ctx, &r, cb);
                    let c = cross3(ctx, ca, cb_in_a);
                    Vector::new(ctx, fa, c)
                };
                out = out.add(ctx, &v);
            }
        }
        Ok(out)
    }

    /// `ᴺd/dt v`, the time derivative of `v` in frame `n`, part by part with the transport
    /// theorem: `ᴺd/dt (c·F) = (d/dt c)·F + ᴺω_F × (c·F)`, both terms in `F`.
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
                // The transport term stays in `f`, where `v`'s part is given: in `n` its
                // components would carry the outer rotations (a yaw angle) into terms where
                // they cancel only by sin² + cos² = 1 (the rolling disc: 82 → 36 ops).
                let tr = self.cross_in(ctx, &w, &cv, true)?;
                out = out.add(ctx, &tr);
            }
        }
        Ok(out)
    }

    /// Unit vector `frame.x` (`axis` 0), `.y` (1) or `.z` (2).
    pub fn unit(&self, ctx: &Context, frame: FrameId, axis: usize) -> Vector {
        Vector::unit(ctx, frame, axis)
    }
}
