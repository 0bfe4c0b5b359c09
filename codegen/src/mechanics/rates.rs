//! The orientation's own angular velocity, next to the one a model sets.
//!
//! SymPy keeps two independent relations between frames: orientation (direction cosines)
//! and angular velocity. Orienting `B` in `P` puts the orientation's rate `ᴾω_B` (the `ω`
//! with `ᴾṘ_B = [ᴾω_B]ₓ ᴾR_B`) on the angular-velocity edge; `set_ang_vel` may replace it with
//! anything. SymPy then uses the *set* angular velocity everywhere (the transport term of
//! every time derivative, `v2pt_theory`, partial angular velocities) and the orientation only
//! for the direction cosines. When the two agree (the usual case), the frame a vector's
//! parts are written in does not matter for its derivative; when they do not, it does, and
//! [`World::v2pt_theory`] keeps SymPy's frames.
//!
//! This file gives the orientation's rate between two frames of one orientation tree, so a
//! caller can compare it with the set one (the model front end does, at random states, and
//! warns), and the switch that says they agree.

use super::ids::FrameId;
use super::vector::Vector;
use super::world::World;
use crate::expr::Context;

impl World {
    /// `ᴿω_F` from the orientations alone: the sum of the orientation rates along the
    /// orientation tree from `f` up to the common root, minus the same for `r` (the addition
    /// theorem). `None` when the frames are in different orientation trees.
    pub fn orientation_rate(&self, ctx: &mut Context, f: FrameId, r: FrameId) -> Option<Vector> {
        if self.root_of(f) != self.root_of(r) {
            return None;
        }
        let up = |ctx: &mut Context, mut g: FrameId| {
            let mut w = Vector::zero();
            while let Some((p, _)) = &self.frames[g.index()].orient {
                if let Some(rate) = &self.frames[g.index()].orient_rate {
                    w = w.add(ctx, rate);
                }
                g = *p;
            }
            w
        };
        let wf = up(ctx, f);
        let wr = up(ctx, r);
        Some(wf.sub(ctx, &wr))
    }

    /// Does `f` have an orientation (a parent)?
    pub fn is_oriented(&self, f: FrameId) -> bool {
        self.frames[f.index()].orient.is_some()
    }

    /// The caller's promise that every angular velocity equals the rate of its frame's
    /// orientation (wherever both exist), so that [`World::v2pt_theory`] may write `ω × r`
    /// in `ω`'s frames: the same vector, and then the same time derivative. The model front
    /// end makes it after checking each set `ang_vel`; without it (the default) the frames
    /// are SymPy's, which is right in every case.
    pub fn set_rates_consistent(&mut self, yes: bool) {
        self.rates_consistent = yes;
    }
}
