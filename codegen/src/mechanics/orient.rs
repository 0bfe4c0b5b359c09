//! Orienting a new frame in its parent (SymPy's `orientnew` with `'Axis'`, `'Body'` and
//! `'Space'`), as methods of [`World`].
//!
//! * **Axis** `(θ, k)`: `ᴾR_B` is Rodrigues' rotation about the unit vector `k̂ = k/|k|`
//!   (components in `P`), and `ᴾω_B = θ̇ k̂`.
//! * **Body-fixed** sequence `a₁a₂a₃` with angles `(θ₁, θ₂, θ₃)`: rotate about the parent's
//!   `a₁` axis, then about the new `a₂` axis, then about the newest `a₃` axis:
//!   `ᴾR_B = R_{a₁}(θ₁) R_{a₂}(θ₂) R_{a₃}(θ₃)`, and
//!   `ᴾω_B = θ̇₁ e_{a₁} + θ̇₂ e′_{a₂} + θ̇₃ e″_{a₃}`, which in `B`'s basis is
//!   `R_{a₃}ᵀR_{a₂}ᵀ e_{a₁} θ̇₁ + R_{a₃}ᵀ e_{a₂} θ̇₂ + e_{a₃} θ̇₃`.
//! * **Space-fixed** sequence: every rotation about the parent's axes,
//!   `ᴾR_B = R_{a₃}(θ₃) R_{a₂}(θ₂) R_{a₁}(θ₁)`; from `Ṙ Rᵀ = [ω]ₓ`,
//!   `ᴾω_B = θ̇₃ e_{a₃} + θ̇₂ R_{a₃} e_{a₂} + θ̇₁ R_{a₃}R_{a₂} e_{a₁}` in `P`'s basis.
//!
//! These are the same matrices and (up to simplification) the same angular velocities as
//! SymPy's `orient_axis`, `orient_body_fixed` and `orient_space_fixed`.

use super::MechanicsError;
use super::ids::FrameId;
use super::mat3::{Vec3, matmul, matvec, rodrigues, transpose};
use super::vector::Vector;
use super::world::World;
use crate::expr::{Context, ExprId};

/// The axes (0 = x, 1 = y, 2 = z) of a rotation sequence such as `"ZXY"`, `"zxy"` or
/// `"312"`; consecutive axes must differ.
pub fn rotation_sequence(seq: &str) -> Result<[usize; 3], MechanicsError> {
    let axes: Vec<usize> = seq
        .chars()
        .map(|c| match c {
            'x' | 'X' | '1' => Some(0),
            'y' | 'Y' | '2' => Some(1),
            'z' | 'Z' | '3' => Some(2),
            _ => None,
        })
        .collect::<Option<_>>()
        .ok_or_else(|| bad_sequence(seq))?;
    match axes[..] {
        [a, b, c] if a != b && b != c => Ok([a, b, c]),
        _ => Err(bad_sequence(seq)),
    }
}

fn bad_sequence(seq: &str) -> MechanicsError {
    MechanicsError::Unsupported(format!(
        "rotation sequence `{seq}` is not three axes with no axis repeated twice in a row \
         (like \"ZXY\" or \"313\")"
    ))
}

fn unit3(ctx: &Context, axis: usize) -> Vec3 {
    let mut e = [ctx.zero(); 3];
    e[axis] = ctx.one();
    e
}

impl World {
    /// SymPy's `parent.orientnew(name, 'Axis', [angle, axis])`: a new frame rotated from
    /// `parent` by `angle` about `axis` (any non-zero vector; it is expressed in `parent` and
    /// normalized).
    pub fn orient_new_axis(
        &mut self,
        ctx: &mut Context,
        name: &str,
        parent: FrameId,
        angle: ExprId,
        axis: &Vector,
    ) -> Result<FrameId, MechanicsError> {
        let unit = self.normalize(ctx, axis)?;
        let k = self.express(ctx, &unit, parent)?;
        let r = rodrigues(ctx, angle, k);
        let rate = ctx.diff_t(angle);
        let w = k.map(|c| ctx.mul(rate, c));
        let omega = Vector::new(ctx, parent, w);
        Ok(self.orient_new_dcm(ctx, name, parent, r, omega))
    }

    /// SymPy's `parent.orientnew(name, 'Body', angles, seq)`: a body-fixed rotation sequence.
    pub fn orient_new_body(
        &mut self,
        ctx: &mut Context,
        name: &str,
        parent: FrameId,
        angles: [ExprId; 3],
        seq: &str,
    ) -> Result<FrameId, MechanicsError> {
        let axes = rotation_sequence(seq)?;
        let rs: Vec<_> = (0..3)
            .map(|i| rodrigues(ctx, angles[i], unit3(ctx, axes[i])))
            .collect();
        let r12 = matmul(ctx, &rs[0], &rs[1]);
        let r = matmul(ctx, &r12, &rs[2]);
        // ω in the new frame's basis.
        let rates = angles.map(|a| ctx.diff_t(a));
        let e1 = unit3(ctx, axes[0]);
        let e1b = matvec(ctx, &transpose(&rs[1]), e1);
        let e1c = matvec(ctx, &transpose(&rs[2]), e1b);
        let e2 = unit3(ctx, axes[1]);
        let e2c = matvec(ctx, &transpose(&rs[2]), e2);
        let e3 = unit3(ctx, axes[2]);
        let w = [0, 1, 2].map(|i| {
            let t = [
                ctx.mul(rates[0], e1c[i]),
                ctx.mul(rates[1], e2c[i]),
                ctx.mul(rates[2], e3[i]),
            ];
            ctx.sum(t)
        });
        let f = self.orient_new_dcm(ctx, name, parent, r, Vector::zero());
        let omega = Vector::new(ctx, f, w);
        self.frames[f.index()].orient_rate = Some(omega.clone());
        self.set_ang_vel(ctx, f, parent, omega)?;
        Ok(f)
    }

    /// SymPy's `parent.orientnew(name, 'Space', angles, seq)`: a space-fixed rotation
    /// sequence.
    pub fn orient_new_space(
        &mut self,
        ctx: &mut Context,
        name: &str,
        parent: FrameId,
        angles: [ExprId; 3],
        seq: &str,
    ) -> Result<FrameId, MechanicsError> {
        let axes = rotation_sequence(seq)?;
        let rs: Vec<_> = (0..3)
            .map(|i| rodrigues(ctx, angles[i], unit3(ctx, axes[i])))
            .collect();
        let r32 = matmul(ctx, &rs[2], &rs[1]);
        let r = matmul(ctx, &r32, &rs[0]);
        // ω in the parent's basis.
        let rates = angles.map(|a| ctx.diff_t(a));
        let e3 = unit3(ctx, axes[2]);
        let e2 = unit3(ctx, axes[1]);
        let e2p = matvec(ctx, &rs[2], e2);
        let e1 = unit3(ctx, axes[0]);
        let e1p = matvec(ctx, &r32, e1);
        let w = [0, 1, 2].map(|i| {
            let t = [
                ctx.mul(rates[2], e3[i]),
                ctx.mul(rates[1], e2p[i]),
                ctx.mul(rates[0], e1p[i]),
            ];
            ctx.sum(t)
        });
        let omega = Vector::new(ctx, parent, w);
        Ok(self.orient_new_dcm(ctx, name, parent, r, omega))
    }
}
