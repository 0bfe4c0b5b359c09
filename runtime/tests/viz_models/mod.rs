//! Trajectories and geometries the viz tests draw: the cart pendulum as a general model
//! (a box and a chain in the xy plane) and a hand-made 3D spinning top.

use pydy_runtime::Trajectory;
use pydy_runtime::viz::{FrameGeometry, PointGeometry, SceneGeometry, Shape, ShapeKind, Visual};
use std::f64::consts::FRAC_PI_2;

/// An analytically damped swing of a two-link cart pendulum over `[0, t_end]`, `k` samples:
/// q0 = 0.3 e^{-0.2t} sin 2t, q1 = π/2 + 1.2 e^{-0.3t} cos 3t, q2 = π/2 + 1.6 e^{-0.3t} cos(4t + 0.5),
/// and u = q̇ exactly.
pub(crate) fn damped_swing(t_end: f64, k: usize) -> Trajectory {
    let mut t = Vec::new();
    let mut x = Vec::new();
    for i in 0..k {
        let s = t_end * i as f64 / (k - 1) as f64;
        let (e2, e3) = ((-0.2 * s).exp(), (-0.3 * s).exp());
        let q = [
            0.3 * e2 * (2.0 * s).sin(),
            FRAC_PI_2 + 1.2 * e3 * (3.0 * s).cos(),
            FRAC_PI_2 + 1.6 * e3 * (4.0 * s + 0.5).cos(),
        ];
        let u = [
            0.3 * e2 * (2.0 * (2.0 * s).cos() - 0.2 * (2.0 * s).sin()),
            1.2 * e3 * (-3.0 * (3.0 * s).sin() - 0.3 * (3.0 * s).cos()),
            1.6 * e3 * (-4.0 * (4.0 * s + 0.5).sin() - 0.3 * (4.0 * s + 0.5).cos()),
        ];
        t.push(s);
        x.push(q.iter().chain(&u).copied().collect());
    }
    Trajectory {
        names: ["q0", "q1", "q2", "u0", "u1", "u2"]
            .map(String::from)
            .to_vec(),
        nq: 3,
        t,
        x,
    }
}

pub(crate) const LENGTHS: [f64; 2] = [0.5, 0.4];

/// The cart pendulum drawn as a general model: points P0 (the cart, a box, at (q0, 0, 0)) and
/// P1..Pn, Pi = P(i-1) + l(i-1) (cos qi, sin qi, 0), one chain P0..Pn, seen in the xy plane.
pub(crate) fn cart(lengths: &[f64]) -> impl SceneGeometry {
    let names: Vec<String> = (0..=lengths.len()).map(|i| format!("P{i}")).collect();
    let chain = names.clone();
    let visual = Visual::from_names(&names, &[chain], &names[..1], Some("xy")).unwrap();
    let lengths = lengths.to_vec();
    PointGeometry {
        visual,
        nq: Some(lengths.len() + 1),
        positions: move |x: &[f64], out: &mut [[f64; 3]]| {
            out[0] = [x[0], 0.0, 0.0];
            for (i, l) in lengths.iter().enumerate() {
                let p = out[i];
                out[i + 1] = [p[0] + l * x[i + 1].cos(), p[1] + l * x[i + 1].sin(), 0.0];
            }
        },
    }
}

/// A hand-made 3D model: a spinning top, its tip O at the origin, the centre C of its disc at
/// height 0.4 along the symmetry axis (precessing at 1 rad/s, nutating 0.3 rad from vertical),
/// two rim points R1, R2 at radius 0.25 spinning at 6 rad/s about the axis; chains O-C, R1-C-R2,
/// no view plane (oblique 3D). State x = [t].
pub(crate) fn spinning_top() -> impl SceneGeometry {
    let visual = Visual::from_names(
        &["O", "C", "R1", "R2"],
        &[vec!["O", "C"], vec!["R1", "C", "R2"]],
        &[],
        None,
    )
    .unwrap();
    PointGeometry {
        visual,
        nq: Some(1),
        positions: |x: &[f64], out: &mut [[f64; 3]]| {
            let (phi, theta, spin) = (x[0], 0.3_f64, 6.0 * x[0]);
            let axis = [
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            ];
            // An orthonormal pair perpendicular to the axis.
            let e1 = [
                theta.cos() * phi.cos(),
                theta.cos() * phi.sin(),
                -theta.sin(),
            ];
            let e2 = [-phi.sin(), phi.cos(), 0.0];
            let c = axis.map(|a| 0.4 * a);
            let rim = |s: f64| [0, 1, 2].map(|i| c[i] + 0.25 * (s.cos() * e1[i] + s.sin() * e2[i]));
            out[0] = [0.0; 3];
            out[1] = c;
            out[2] = rim(spin);
            out[3] = rim(spin + std::f64::consts::PI);
        },
    }
}

/// The top's trajectory: x = [t] over `[0, t_end]`, `k` samples.
pub(crate) fn top_trajectory(t_end: f64, k: usize) -> Trajectory {
    let t: Vec<f64> = (0..k).map(|i| t_end * i as f64 / (k - 1) as f64).collect();
    Trajectory {
        names: vec!["phi".into(), "u".into()],
        nq: 1,
        x: t.iter().map(|&s| vec![s, 1.0]).collect(),
        t,
    }
}

/// Magenta: no other drawn element (grid, labels, triad, chains) has this hue, so the
/// tests can find the shape's pixels.
pub(crate) const WHEEL_COLOUR: [u8; 3] = [200, 40, 200];

/// A wheel drawn as a torus (radius 0.3, tube 0.04) at W = (0, 0, 0.3), in a frame F that
/// turns about the vertical by `x[0]`; the torus's axis is F's y (`rotation = [π/2, 0, 0]`),
/// so at `x[0] = 0` the wheel faces a viewer looking along y (view "xz"). A chain O–W joins
/// the ground point to the hub, and a box rides on the ground at the origin.
pub(crate) fn torus_wheel(view: Option<&str>) -> impl SceneGeometry {
    let mut visual = Visual::from_names(&["O", "W"], &[vec!["O", "W"]], &[], view).unwrap();
    visual.frames = vec!["F".into()];
    visual.shapes = vec![Shape {
        kind: ShapeKind::Torus {
            radius: 0.3,
            tube_radius: 0.04,
        },
        point: 1,
        frame: Some(0),
        color: WHEEL_COLOUR,
        offset: [0.0; 3],
        rotation: [std::f64::consts::FRAC_PI_2, 0.0, 0.0],
    }];
    FrameGeometry {
        visual,
        nq: Some(1),
        state: |x: &[f64], pos: &mut [[f64; 3]], rot: &mut [[f64; 9]]| {
            let (s, c) = x[0].sin_cos();
            pos[0] = [0.0; 3];
            pos[1] = [0.0, 0.0, 0.3];
            rot[0] = [c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0];
        },
    }
}
