//! Direction cosines between two frames along the orientation tree's path.

use super::World;
use crate::expr::Context;
use crate::mechanics::MechanicsError;
use crate::mechanics::ids::FrameId;
use crate::mechanics::mat3::{Mat3, matmul, transpose};

impl World {
    /// Take `ᵃR_b` through the orientation tree's root, `(ᴺR_a)ᵀ ᴺR_b`, even when the frames
    /// have a common ancestor below it. The same matrix; it can cost fewer operations when
    /// the root's direction cosines are needed anyway (relative angles of a chain whose
    /// points are written in the inertial frame). Default: through the ancestor (SymPy's).
    pub fn set_dcm_through_root(&mut self, yes: bool) {
        self.dcm_through_root = yes;
    }

    /// The lowest common ancestor of `a` and `b` in the orientation tree (each frame is its
    /// own ancestor); `None` when they are in different trees.
    fn common_ancestor(&self, a: FrameId, b: FrameId) -> Option<FrameId> {
        let mut up = vec![a];
        while let Some((p, _)) = &self.frames[up.last().expect("non-empty").index()].orient {
            up.push(*p);
        }
        let mut f = b;
        loop {
            if up.contains(&f) {
                return Some(f);
            }
            f = self.frames[f.index()].orient.as_ref()?.0;
        }
    }

    /// `ᵃR_b` through the frames' lowest common ancestor `L` when that is not a root:
    /// `ᵃR_b = (ᴸR_a)ᵀ ᴸR_b`, with `ᴸR_f = ᴸR_p ᵖR_f` down each chain (memoized by
    /// [`World::dcm`]). That is SymPy's `dcm`, which multiplies the stored rotations along
    /// the path between the frames: for `C` oriented in `B` in `A`, `A.dcm(C)` is
    /// `ᴬR_B ᴮR_C`, and the root `N` above `A` never enters (through it, `(ᴺR_A)ᵀ ᴺR_C`
    /// carries `A`'s own rotation twice, `sin²q + cos²q` unsimplified). `None`: the
    /// ancestor is a root, and the caller goes through it as before.
    pub(super) fn dcm_below_root(
        &mut self,
        ctx: &mut Context,
        a: FrameId,
        b: FrameId,
    ) -> Result<Option<Mat3>, MechanicsError> {
        if self.dcm_through_root {
            return Ok(None);
        }
        let Some(l) = self.common_ancestor(a, b) else {
            return Ok(None);
        };
        if self.frames[l.index()].orient.is_none() {
            return Ok(None);
        }
        if l == b {
            let m = self.dcm(ctx, b, a)?;
            return Ok(Some(transpose(&m)));
        }
        if l == a {
            let (p, r) = self.frames[b.index()].orient.expect("b is below a");
            let up = self.dcm(ctx, a, p)?;
            return Ok(Some(matmul(ctx, &up, &r)));
        }
        let la = self.dcm(ctx, l, a)?;
        let lb = self.dcm(ctx, l, b)?;
        Ok(Some(matmul(ctx, &transpose(&la), &lb)))
    }
}
