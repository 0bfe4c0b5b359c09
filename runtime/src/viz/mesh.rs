//! Triangle meshes of the [`Shape`]s: each shape tessellated in its own axes, then placed
//! in its frame (`offset + R_s v`, see [`Shape`]). Closed meshes have their triangles wound
//! counter-clockwise seen from outside (outward normals `(b − a) × (c − a)`), so renderers
//! may skip the faces turned away from the viewer; a plane is open and drawn from both
//! sides.

use super::visual::{Shape, ShapeKind};

/// How finely round shapes are cut into segments.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Tessellation {
    /// Segments around a sphere's, cylinder's or cone's axis (a full circle).
    pub around: usize,
    /// Segments along a sphere's meridian (a half circle).
    pub meridian: usize,
    /// Segments around a torus's tube (a full circle).
    pub tube: usize,
    /// Segments around a torus's ring (a full circle).
    pub ring: usize,
}

/// The fewest segments of a full circle [`Tessellation::for_scale`] uses.
const MIN_SEGMENTS: usize = 8;

/// How far, in pixels, a chord of [`Tessellation::for_scale`]'s cut may lie inside the circle.
const CHORD_TOLERANCE: f64 = 0.5;

impl Tessellation {
    /// The finest cut, and what a scene's meshes use (the HTML viewer zooms).
    pub const FINE: Tessellation = Tessellation {
        around: 32,
        meridian: 12,
        tube: 12,
        ring: 48,
    };

    /// The coarsest cut of `kind` drawn at `scale` pixels per unit whose outline stays within
    /// half a pixel of the true one, and never finer than [`Tessellation::FINE`].
    ///
    /// A circle of radius `r` cut into `n` equal chords lies at most the sagitta
    /// `s = r (1 − cos(π/n))` outside them, so `n ≥ π / acos(1 − s/r)` segments keep the
    /// error below `s`. Small shapes get at least eight (`MIN_SEGMENTS`).
    pub fn for_scale(kind: &ShapeKind, scale: f64) -> Tessellation {
        let segments = |r: f64, most: usize| {
            let r_px = r.abs() * scale;
            let n = if r_px > CHORD_TOLERANCE && r_px.is_finite() {
                (std::f64::consts::PI / (1.0 - CHORD_TOLERANCE / r_px).acos()).ceil()
            } else {
                0.0
            };
            // `as` saturates, so a huge count becomes `usize::MAX` before the clamp.
            (n as usize).clamp(MIN_SEGMENTS, most)
        };
        let fine = Tessellation::FINE;
        match *kind {
            ShapeKind::Sphere { radius } => {
                let around = segments(radius, fine.around);
                Tessellation {
                    around,
                    meridian: (around / 2).min(fine.meridian),
                    ..fine
                }
            }
            ShapeKind::Cylinder { radius, .. } | ShapeKind::Cone { radius, .. } => Tessellation {
                around: segments(radius, fine.around),
                ..fine
            },
            ShapeKind::Torus {
                radius,
                tube_radius,
            } => Tessellation {
                tube: segments(tube_radius, fine.tube),
                ring: segments(radius.abs() + tube_radius.abs(), fine.ring),
                ..fine
            },
            ShapeKind::Box { .. } | ShapeKind::Plane { .. } => fine,
        }
    }
}

/// Cells along a plane's longer side.
const PLANE_CELLS: usize = 12;

/// A triangle mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// Vertex positions.
    pub vertices: Vec<[f64; 3]>,
    /// Vertex indices, wound outward for closed meshes.
    pub triangles: Vec<[u32; 3]>,
    /// Whether the mesh encloses a volume (its back faces are hidden).
    pub closed: bool,
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `a × b`.
pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `R_x(a) R_y(b) R_z(c)` row-major.
pub fn rotation_xyz([a, b, c]: [f64; 3]) -> [[f64; 3]; 3] {
    let (sa, ca) = a.sin_cos();
    let (sb, cb) = b.sin_cos();
    let (sc, cc) = c.sin_cos();
    let rx = [[1.0, 0.0, 0.0], [0.0, ca, -sa], [0.0, sa, ca]];
    let ry = [[cb, 0.0, sb], [0.0, 1.0, 0.0], [-sb, 0.0, cb]];
    let rz = [[cc, -sc, 0.0], [sc, cc, 0.0], [0.0, 0.0, 1.0]];
    mul(&mul(&rx, &ry), &rz)
}

fn mul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut m = [[0.0; 3]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    m
}

/// A grid of `rows × cols` vertices (cols wrapping around) joined by two triangles per cell.
fn grid(triangles: &mut Vec<[u32; 3]>, first: usize, rows: usize, cols: usize, wrap_rows: bool) {
    let at = |r: usize, c: usize| (first + (r % rows) * cols + c % cols) as u32;
    let last = if wrap_rows { rows } else { rows - 1 };
    for r in 0..last {
        for c in 0..cols {
            triangles.push([at(r, c), at(r + 1, c), at(r + 1, c + 1)]);
            triangles.push([at(r, c), at(r + 1, c + 1), at(r, c + 1)]);
        }
    }
}

/// Caps a ring of `n` vertices from `first` with a fan from the vertex `centre`.
fn fan(triangles: &mut Vec<[u32; 3]>, centre: usize, first: usize, n: usize) {
    for c in 0..n {
        let (a, b) = (first + c, first + (c + 1) % n);
        triangles.push([centre as u32, a as u32, b as u32]);
    }
}

/// The mesh of `kind` in its own axes, cut [`Tessellation::FINE`].
pub fn shape_mesh(kind: &ShapeKind) -> Mesh {
    shape_mesh_cut(kind, Tessellation::FINE)
}

/// The mesh of `kind` in its own axes, cut as `cut` says.
pub fn shape_mesh_cut(kind: &ShapeKind, cut: Tessellation) -> Mesh {
    let Tessellation {
        around,
        meridian,
        tube,
        ring,
    } = cut;
    let (mut v, mut t) = (Vec::new(), Vec::new());
    let angle = |k: usize, n: usize| 2.0 * std::f64::consts::PI * k as f64 / n as f64;
    // The point that decides which way a triangle faces: outward is away from it.
    let inside: Box<dyn Fn([f64; 3]) -> [f64; 3]>;
    let mut closed = true;
    match *kind {
        ShapeKind::Sphere { radius } => {
            v.push([0.0, radius, 0.0]);
            for i in 1..meridian {
                let (s, c) = (std::f64::consts::PI * i as f64 / meridian as f64).sin_cos();
                for k in 0..around {
                    let (sk, ck) = angle(k, around).sin_cos();
                    v.push([radius * s * ck, radius * c, radius * s * sk]);
                }
            }
            v.push([0.0, -radius, 0.0]);
            fan(&mut t, 0, 1, around);
            grid(&mut t, 1, meridian - 1, around, false);
            fan(&mut t, v.len() - 1, v.len() - 1 - around, around);
            inside = Box::new(|_| [0.0; 3]);
        }
        ShapeKind::Cylinder { radius, length } | ShapeKind::Cone { radius, length } => {
            let cone = matches!(kind, ShapeKind::Cone { .. });
            let h = 0.5 * length;
            let top = if cone { 0.0 } else { radius };
            for (y, r) in [(-h, radius), (h, top)] {
                for k in 0..around {
                    let (s, c) = angle(k, around).sin_cos();
                    v.push([r * c, y, r * s]);
                }
            }
            grid(&mut t, 0, 2, around, false);
            v.push([0.0, -h, 0.0]);
            fan(&mut t, v.len() - 1, 0, around);
            v.push([0.0, h, 0.0]);
            if !cone {
                fan(&mut t, v.len() - 1, around, around);
            }
            inside = Box::new(move |p| [0.0, p[1].clamp(-0.5 * h, 0.5 * h), 0.0]);
        }
        ShapeKind::Box {
            width,
            height,
            depth,
        } => {
            let (a, b, c) = (0.5 * width, 0.5 * height, 0.5 * depth);
            for k in 0..8 {
                let s = |bit: usize| if k & bit == 0 { -1.0 } else { 1.0 };
                v.push([a * s(1), b * s(2), c * s(4)]);
            }
            for q in [
                [0, 1, 3, 2],
                [4, 6, 7, 5],
                [0, 4, 5, 1],
                [2, 3, 7, 6],
                [0, 2, 6, 4],
                [1, 5, 7, 3],
            ] {
                t.push([q[0], q[1], q[2]]);
                t.push([q[0], q[2], q[3]]);
            }
            inside = Box::new(|_| [0.0; 3]);
        }
        ShapeKind::Torus {
            radius,
            tube_radius,
        } => {
            for i in 0..ring {
                let (su, cu) = angle(i, ring).sin_cos();
                for k in 0..tube {
                    let (sv, cv) = angle(k, tube).sin_cos();
                    let r = radius + tube_radius * cv;
                    v.push([r * cu, r * su, tube_radius * sv]);
                }
            }
            grid(&mut t, 0, ring, tube, true);
            inside = Box::new(move |p| {
                let d = p[0].hypot(p[1]).max(f64::MIN_POSITIVE);
                [radius * p[0] / d, radius * p[1] / d, 0.0]
            });
        }
        ShapeKind::Plane { length, width } => {
            // A grid of cells about as long as wide, so that painting far to near by each
            // triangle's centre stays right next to small shapes standing on it.
            let nx = PLANE_CELLS;
            let ny = ((PLANE_CELLS as f64 * width / length).round() as usize).clamp(1, PLANE_CELLS);
            for j in 0..=ny {
                for i in 0..=nx {
                    let x = length * (i as f64 / nx as f64 - 0.5);
                    let y = width * (j as f64 / ny as f64 - 0.5);
                    v.push([x, y, 0.0]);
                }
            }
            let at = |i: usize, j: usize| (j * (nx + 1) + i) as u32;
            for j in 0..ny {
                for i in 0..nx {
                    t.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
                    t.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
                }
            }
            closed = false;
            inside = Box::new(|_| [0.0, 0.0, -1.0]);
        }
    }
    // Orient every triangle outward (away from the inside reference point).
    for tri in &mut t {
        let [a, b, c] = tri.map(|i| v[i as usize]);
        let centroid = [0, 1, 2].map(|k| (a[k] + b[k] + c[k]) / 3.0);
        let n = cross(sub(b, a), sub(c, a));
        if dot(n, sub(centroid, inside(centroid))) < 0.0 {
            tri.swap(1, 2);
        }
    }
    Mesh {
        vertices: v,
        triangles: t,
        closed,
    }
}

impl Mesh {
    /// The mesh of `shape` in its frame's axes, relative to its point, cut
    /// [`Tessellation::FINE`].
    pub fn of_shape(shape: &Shape) -> Mesh {
        Mesh::of_shape_cut(shape, Tessellation::FINE)
    }

    /// [`Mesh::of_shape`], cut as `cut` says.
    pub fn of_shape_cut(shape: &Shape, cut: Tessellation) -> Mesh {
        let mut m = shape_mesh_cut(&shape.kind, cut);
        let r = rotation_xyz(shape.rotation);
        for p in &mut m.vertices {
            let q = [0, 1, 2].map(|i| dot(r[i], *p) + shape.offset[i]);
            *p = q;
        }
        m
    }

    /// The corners of the axis-aligned box around the vertices (what a picture's bounds
    /// need: the box, turned and projected, holds the mesh's picture).
    pub fn corners(&self) -> [[f64; 3]; 8] {
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for v in &self.vertices {
            for k in 0..3 {
                lo[k] = lo[k].min(v[k]);
                hi[k] = hi[k].max(v[k]);
            }
        }
        std::array::from_fn(|c| {
            std::array::from_fn(|k| if (c >> k) & 1 == 0 { lo[k] } else { hi[k] })
        })
    }

    /// The largest distance of a vertex from the origin of the mesh's axes.
    pub fn radius(&self) -> f64 {
        self.vertices
            .iter()
            .map(|p| dot(*p, *p).sqrt())
            .fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every closed mesh is wound outward: the signed volume `Σ a·(b × c) / 6` is positive and
    /// equals the shape's volume to within the tessellation's error (a few per cent).
    #[test]
    fn closed_meshes_are_wound_outward_with_the_right_volume() {
        use std::f64::consts::PI;
        let cases = [
            (ShapeKind::Sphere { radius: 1.0 }, 4.0 / 3.0 * PI),
            (
                ShapeKind::Cylinder {
                    radius: 1.0,
                    length: 2.0,
                },
                2.0 * PI,
            ),
            (
                ShapeKind::Cone {
                    radius: 1.0,
                    length: 3.0,
                },
                PI,
            ),
            (
                ShapeKind::Box {
                    width: 1.0,
                    height: 2.0,
                    depth: 3.0,
                },
                6.0,
            ),
            (
                ShapeKind::Torus {
                    radius: 2.0,
                    tube_radius: 0.5,
                },
                2.0 * PI * PI * 2.0 * 0.25,
            ),
        ];
        for (kind, volume) in cases {
            let m = shape_mesh(&kind);
            assert!(m.closed);
            let vol: f64 = m
                .triangles
                .iter()
                .map(|t| {
                    let [a, b, c] = t.map(|i| m.vertices[i as usize]);
                    dot(a, cross(b, c)) / 6.0
                })
                .sum();
            assert!(
                (vol / volume - 1.0).abs() < 0.05,
                "{kind:?}: {vol} vs {volume}"
            );
        }
    }

    /// `rotation_xyz` is a rotation (orthonormal, det 1) and `[π/2, 0, 0]` turns y into z.
    #[test]
    fn rotation_about_x_turns_y_into_z() {
        let r = rotation_xyz([std::f64::consts::FRAC_PI_2, 0.0, 0.0]);
        let y = [0.0, 1.0, 0.0];
        let ry = [0, 1, 2].map(|i| dot(r[i], y));
        assert!((ry[2] - 1.0).abs() < 1e-15 && ry[0].abs() < 1e-15 && ry[1].abs() < 1e-15);
    }

    /// The cut for a scale keeps every chord within half a pixel of its circle (sagitta
    /// `r (1 − cos(π/n))`), uses no more segments than needed for that (one fewer would
    /// break it) unless held at the floor of 8, and is never finer than `FINE`.
    #[test]
    fn cut_for_scale_keeps_chords_within_half_a_pixel() {
        let sagitta = |r_px: f64, n: usize| r_px * (1.0 - (std::f64::consts::PI / n as f64).cos());
        for scale in [1.0, 50.0, 250.0, 1000.0, 1e5] {
            for r in [0.001, 0.02, 0.3, 1.0] {
                let cut = Tessellation::for_scale(
                    &ShapeKind::Cylinder {
                        radius: r,
                        length: 1.0,
                    },
                    scale,
                );
                let n = cut.around;
                assert!((MIN_SEGMENTS..=Tessellation::FINE.around).contains(&n));
                if n < Tessellation::FINE.around {
                    assert!(
                        sagitta(r * scale, n) <= CHORD_TOLERANCE,
                        "r {r} scale {scale}: {n}"
                    );
                }
                if n > MIN_SEGMENTS {
                    assert!(
                        sagitta(r * scale, n - 1) > CHORD_TOLERANCE,
                        "r {r} scale {scale}: {n}"
                    );
                }
                let torus = ShapeKind::Torus {
                    radius: r,
                    tube_radius: 0.1 * r,
                };
                let t = Tessellation::for_scale(&torus, scale);
                assert!(t.ring <= Tessellation::FINE.ring && t.tube <= Tessellation::FINE.tube);
                assert!(t.ring >= MIN_SEGMENTS && t.tube >= MIN_SEGMENTS);
            }
        }
        // A wheel 0.3 m across drawn at 170 px/m (the bicycle's GIF) needs far fewer than 48.
        let wheel = ShapeKind::Torus {
            radius: 0.28,
            tube_radius: 0.02,
        };
        let t = Tessellation::for_scale(&wheel, 170.0);
        assert!(t.ring < 32 && t.tube == MIN_SEGMENTS, "{t:?}");
    }
}
