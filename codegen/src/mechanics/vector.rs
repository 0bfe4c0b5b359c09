//! Vectors as sums of components in reference frames (SymPy's `Vector`).
//!
//! A [`Vector`] is `Σ_F (c_F,x F.x + c_F,y F.y + c_F,z F.z)`: a list of per-frame component
//! triples, sorted by frame and with at most one entry per frame. Components in different
//! frames are *not* merged until an operation needs it (`dot`, `cross`, `express` in
//! [`World`](super::World)), exactly as SymPy keeps them; this keeps the partial velocities of
//! a chain short and lets like terms of different particles coincide as DAG nodes.

use super::ids::FrameId;
use crate::expr::{Context, ExprId};

/// A vector: per-frame components, sorted by frame, none all-zero.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Vector {
    pub(crate) parts: Vec<(FrameId, [ExprId; 3])>,
}

impl Vector {
    /// The zero vector.
    pub fn zero() -> Vector {
        Vector { parts: Vec::new() }
    }

    /// `c[0] F.x + c[1] F.y + c[2] F.z`.
    pub fn new(ctx: &Context, frame: FrameId, c: [ExprId; 3]) -> Vector {
        if c.iter().all(|&e| ctx.is_zero(e)) {
            return Vector::zero();
        }
        Vector {
            parts: vec![(frame, c)],
        }
    }

    /// The unit vector along axis `axis` (0 = x, 1 = y, 2 = z) of `frame`.
    pub fn unit(ctx: &Context, frame: FrameId, axis: usize) -> Vector {
        let mut c = [ctx.zero(); 3];
        c[axis] = ctx.one();
        Vector::new(ctx, frame, c)
    }

    /// Is this the zero vector (structurally)?
    pub fn is_zero(&self) -> bool {
        self.parts.is_empty()
    }

    /// The per-frame components.
    pub fn parts(&self) -> &[(FrameId, [ExprId; 3])] {
        &self.parts
    }

    /// Map every scalar component through `f`, dropping components that become zero.
    pub fn map(
        &self,
        ctx: &mut Context,
        mut f: impl FnMut(&mut Context, ExprId) -> ExprId,
    ) -> Vector {
        let mut parts = Vec::with_capacity(self.parts.len());
        for &(fr, c) in &self.parts {
            let n = [f(ctx, c[0]), f(ctx, c[1]), f(ctx, c[2])];
            if !n.iter().all(|&e| ctx.is_zero(e)) {
                parts.push((fr, n));
            }
        }
        Vector { parts }
    }

    /// `self + other` (components in the same frame add).
    pub fn add(&self, ctx: &mut Context, other: &Vector) -> Vector {
        let mut parts: Vec<(FrameId, [ExprId; 3])> =
            Vec::with_capacity(self.parts.len() + other.parts.len());
        let (mut i, mut j) = (0, 0);
        while i < self.parts.len() || j < other.parts.len() {
            let take_left = j >= other.parts.len()
                || (i < self.parts.len() && self.parts[i].0 < other.parts[j].0);
            let take_right = i >= self.parts.len()
                || (j < other.parts.len() && other.parts[j].0 < self.parts[i].0);
            if take_left {
                parts.push(self.parts[i]);
                i += 1;
            } else if take_right {
                parts.push(other.parts[j]);
                j += 1;
            } else {
                let (f, a) = self.parts[i];
                let b = other.parts[j].1;
                let c = [
                    ctx.add(a[0], b[0]),
                    ctx.add(a[1], b[1]),
                    ctx.add(a[2], b[2]),
                ];
                if !c.iter().all(|&e| ctx.is_zero(e)) {
                    parts.push((f, c));
                }
                i += 1;
                j += 1;
            }
        }
        Vector { parts }
    }

    /// `self − other`.
    pub fn sub(&self, ctx: &mut Context, other: &Vector) -> Vector {
        let n = other.neg(ctx);
        self.add(ctx, &n)
    }

    /// `−self`.
    pub fn neg(&self, ctx: &mut Context) -> Vector {
        self.map(ctx, |c, e| c.neg(e))
    }

    /// `s · self` for a scalar expression `s`.
    pub fn scale(&self, ctx: &mut Context, s: ExprId) -> Vector {
        if ctx.is_zero(s) {
            return Vector::zero();
        }
        self.map(ctx, |c, e| c.mul(s, e))
    }

    /// `∂self/∂v` component-wise (frames are held fixed: a *partial* derivative, as in
    /// partial velocities `∂v/∂uᵣ`).
    pub fn diff(&self, ctx: &mut Context, v: ExprId) -> Result<Vector, crate::expr::ExprError> {
        let mut err = None;
        let out = self.map(ctx, |c, e| match c.diff(e, v) {
            Ok(d) => d,
            Err(x) => {
                err = Some(x);
                c.zero()
            }
        });
        match err {
            Some(e) => Err(e),
            None => Ok(out),
        }
    }

    /// Substitute in every component.
    pub fn subs(
        &self,
        ctx: &mut Context,
        map: &crate::expr::hash::FxHashMap<ExprId, ExprId>,
    ) -> Vector {
        self.map(ctx, |c, e| c.subs(e, map))
    }
}
