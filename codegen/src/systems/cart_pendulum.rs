//! The seed problem: an n-link pendulum on a sliding cart (PyDy's example), built exactly as
//! the SymPy script does it, with SymPy's names.
//!
//! Inertial frame `I`, fixed point `O`. The cart `P0` (mass `m0`) slides along `I.x`:
//! position `q0 I.x`, velocity `u0 I.x`. Link `i` (i = 0..n−1) has frame `Bi`, rotated from
//! `I` by the absolute angle `q(i+1)` about `I.z` with angular velocity `u(i+1) I.z`; its bob
//! `P(i+1)` (mass `m(i+1)`) sits at `Pi + li Bi.x`, with velocity from `v2pt_theory`. Loads:
//! `f I.x − m0 g I.y` on the cart and `−m(i+1) g I.y` on each bob; kinematic equations
//! `q̇ᵢ − uᵢ = 0`. Angles are measured from `I.x`, so upright is `qᵢ = π/2`.

use crate::expr::Context;
use crate::mechanics::{
    Body, EquationsOfMotion, KanesMethod, Load, MechanicsError, Particle, Vector, World,
    kinetic_energy,
};

/// Largest `n` accepted by [`cart_pendulum`] (a hard cap; front ends set lower limits).
pub const MAX_LINKS: usize = 1000;

/// The seed's parameter values in the seed's order `[g, m0, l0, m1, l1, …, l(n-1), mn]`:
/// `g = 9.81`, every mass `0.01/n`, every length `1/n`.
pub fn seed_parameters(n: usize) -> Vec<f64> {
    let mut p = vec![9.81, 0.01 / n as f64];
    for _ in 0..n {
        p.push(1.0 / n as f64);
        p.push(0.01 / n as f64);
    }
    p
}

/// Derive the equations of motion of the `n`-link cart pendulum with Kane's method.
///
/// The result is named `cart_pendulum_{n}`, has parameters `[g, m0, l0, m1, l1, …, mn]`
/// with the seed's values as defaults, coordinates `q0..qn`, speeds `u0..un`, input `f`,
/// and the kinetic and potential energy (`V = Σ mᵢ g (Pᵢ − O)·I.y`).
pub fn cart_pendulum(ctx: &mut Context, n: usize) -> Result<EquationsOfMotion, MechanicsError> {
    if n == 0 || n > MAX_LINKS {
        return Err(MechanicsError::Unsupported(format!(
            "the cart pendulum needs 1 to {MAX_LINKS} links, got {n}"
        )));
    }
    let q = (0..=n)
        .map(|i| ctx.dynamic_symbol(&format!("q{i}")))
        .collect::<Result<Vec<_>, _>>()?;
    let u = (0..=n)
        .map(|i| ctx.dynamic_symbol(&format!("u{i}")))
        .collect::<Result<Vec<_>, _>>()?;
    let f = ctx.dynamic_symbol("f")?;
    let m = (0..=n)
        .map(|i| ctx.symbol(&format!("m{i}")))
        .collect::<Result<Vec<_>, _>>()?;
    let l = (0..n)
        .map(|i| ctx.symbol(&format!("l{i}")))
        .collect::<Result<Vec<_>, _>>()?;
    let g = ctx.symbol("g")?;

    let mut w = World::new();
    let frame_i = w.frame("I");
    let o = w.point("O");
    w.set_vel(o, frame_i, Vector::zero());

    let ix = Vector::unit(ctx, frame_i, 0);
    let iy = Vector::unit(ctx, frame_i, 1);
    let iz = Vector::unit(ctx, frame_i, 2);

    let p0 = w.locate_new("P0", o, ix.scale(ctx, q[0]));
    w.set_vel(p0, frame_i, ix.scale(ctx, u[0]));
    let mut bodies = vec![Body::Particle(Particle {
        name: "Pa0".into(),
        point: p0,
        mass: m[0],
    })];
    let fx = ix.scale(ctx, f);
    let m0g = ctx.mul(m[0], g);
    let w0 = iy.scale(ctx, m0g).neg(ctx);
    let mut loads = vec![Load::Force {
        point: p0,
        force: fx.add(ctx, &w0),
    }];
    let mut kd = Vec::with_capacity(n + 1);
    let qd0 = ctx.diff_t(q[0]);
    kd.push(ctx.sub(qd0, u[0]));
    let mut points = vec![p0];
    for i in 0..n {
        let b = w.orient_new_axis(ctx, &format!("B{i}"), frame_i, q[i + 1], &iz)?;
        let wz = iz.scale(ctx, u[i + 1]);
        w.set_ang_vel(ctx, b, frame_i, wz)?;
        let bx = Vector::unit(ctx, b, 0);
        let r = bx.scale(ctx, l[i]);
        let prev = points[i];
        let p = w.locate_new(&format!("P{}", i + 1), prev, r);
        w.v2pt_theory(ctx, p, prev, frame_i, b)?;
        points.push(p);
        bodies.push(Body::Particle(Particle {
            name: format!("Pa{}", i + 1),
            point: p,
            mass: m[i + 1],
        }));
        let mg = ctx.mul(m[i + 1], g);
        loads.push(Load::Force {
            point: p,
            force: iy.scale(ctx, mg).neg(ctx),
        });
        let qd = ctx.diff_t(q[i + 1]);
        kd.push(ctx.sub(qd, u[i + 1]));
    }

    let kane = KanesMethod::new(frame_i, q.clone(), u.clone(), kd);
    let eq = kane.kanes_equations(ctx, &mut w, &bodies, &loads)?;

    let t = kinetic_energy(ctx, &mut w, frame_i, &bodies, &eq.kindiff)?;
    let mut v_terms = Vec::with_capacity(n + 1);
    for (k, &p) in points.iter().enumerate() {
        let r = w.pos_from(ctx, p, o)?;
        let h = w.dot(ctx, &r, &iy)?;
        v_terms.push(ctx.product([m[k], g, h]));
    }
    let v = ctx.sum(v_terms);

    let mut params = vec![g, m[0]];
    for i in 0..n {
        params.push(l[i]);
        params.push(m[i + 1]);
    }
    ctx.check()?;
    Ok(EquationsOfMotion {
        name: format!("cart_pendulum_{n}"),
        q,
        u,
        r: vec![f],
        params,
        default_params: seed_parameters(n),
        fr: eq.fr,
        frstar: eq.frstar,
        mass_matrix: eq.mass_matrix,
        forcing: eq.forcing,
        mass_matrix_full: eq.mass_matrix_full,
        forcing_full: eq.forcing_full,
        energy: Some((t, v)),
        constraints: eq.constraints,
        points: Vec::new(),
    })
}
