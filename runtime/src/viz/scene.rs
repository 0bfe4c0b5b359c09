//! A 3D scene: per frame the inertial-frame positions of a model's drawn points, plus the
//! model's [`Visual`] (chains, boxes, view). Renderers ([`animate`](super::animate),
//! [`html`](super::html)) read only [`Scene`]s, so a new system needs only a geometry.
//!
//! A [`SceneGeometry`] maps a state `x` to the points' positions `[x, y, z]`; a [`Scene`] holds
//! them at a list of times, from a [`Trajectory`] interpolated linearly at those times. A
//! [`Projection`] maps positions to the picture: the view plane if the visual names one, else a
//! fixed oblique view with `z` up.

use super::VizError;
use super::mesh::Mesh;
use super::visual::{ViewPlane, Visual};
use crate::Trajectory;

/// Maps a state to the positions of the drawn points.
pub trait SceneGeometry {
    /// What is drawn.
    fn visual(&self) -> &Visual;
    /// Writes the inertial-frame position of every point of [`Visual::points`] at state `x`
    /// into `out` (`out.len() == visual().points.len()`).
    fn positions(&self, x: &[f64], out: &mut [[f64; 3]]);
    /// Writes the orientation `ᴺR_F` (row-major) of every frame of [`Visual::frames`] at
    /// state `x` into `out` (`out.len() == visual().frames.len()`); the default writes
    /// identities (a geometry without drawn frames).
    fn orientations(&self, _x: &[f64], out: &mut [[f64; 9]]) {
        out.fill(IDENTITY);
    }
    /// Checks that the geometry fits the trajectory (e.g. the number of coordinates).
    fn check(&self, _traj: &Trajectory) -> Result<(), VizError> {
        Ok(())
    }
}

/// A geometry from a [`Visual`] and a closure `positions(x, out)`, e.g. one that calls a
/// generated `point_positions(q, p)` with the model's parameters.
pub struct PointGeometry<F> {
    /// What is drawn.
    pub visual: Visual,
    /// The positions of `visual.points` at a state.
    pub positions: F,
    /// Number of coordinates the trajectory must have (`None`: any).
    pub nq: Option<usize>,
}

impl<F: Fn(&[f64], &mut [[f64; 3]])> SceneGeometry for PointGeometry<F> {
    fn visual(&self) -> &Visual {
        &self.visual
    }
    fn positions(&self, x: &[f64], out: &mut [[f64; 3]]) {
        (self.positions)(x, out)
    }
    fn check(&self, traj: &Trajectory) -> Result<(), VizError> {
        match self.nq {
            Some(nq) if nq != traj.nq => Err(VizError::Scene(format!(
                "the geometry needs nq = {nq} coordinates, the trajectory has nq = {}",
                traj.nq
            ))),
            _ => Ok(()),
        }
    }
}

/// The identity orientation, row-major.
pub const IDENTITY: [f64; 9] = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];

/// A geometry from a [`Visual`] and a closure `state(x, positions, orientations)` that
/// writes the drawn points' positions and the drawn frames' orientations, e.g. one that
/// calls a generated `point_positions(q, p)` and `frame_orientations(q, p)`.
pub struct FrameGeometry<F> {
    /// What is drawn.
    pub visual: Visual,
    /// The positions of `visual.points` and orientations of `visual.frames` at a state.
    pub state: F,
    /// Number of coordinates the trajectory must have (`None`: any).
    pub nq: Option<usize>,
}

impl<F: Fn(&[f64], &mut [[f64; 3]], &mut [[f64; 9]])> SceneGeometry for FrameGeometry<F> {
    fn visual(&self) -> &Visual {
        &self.visual
    }
    fn positions(&self, x: &[f64], out: &mut [[f64; 3]]) {
        let mut r = vec![IDENTITY; self.visual.frames.len()];
        (self.state)(x, out, &mut r)
    }
    fn orientations(&self, x: &[f64], out: &mut [[f64; 9]]) {
        let mut p = vec![[0.0; 3]; self.visual.points.len()];
        (self.state)(x, &mut p, out)
    }
    fn check(&self, traj: &Trajectory) -> Result<(), VizError> {
        match self.nq {
            Some(nq) if nq != traj.nq => Err(VizError::Scene(format!(
                "the geometry needs nq = {nq} coordinates, the trajectory has nq = {}",
                traj.nq
            ))),
            _ => Ok(()),
        }
    }
}

/// Sizes of the drawn shapes, in the scene's length unit (metres for the bundled models).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneStyle {
    /// Width of a box.
    pub box_width: f64,
    /// Height of a box.
    pub box_height: f64,
    /// Radius of each bob.
    pub bob_radius: f64,
}

impl SceneStyle {
    /// Sizes proportional to a characteristic length `l`: boxes `0.3 l × 0.15 l`, bobs of
    /// radius `0.035 l`.
    pub fn for_length(l: f64) -> SceneStyle {
        SceneStyle {
            box_width: 0.3 * l,
            box_height: 0.15 * l,
            bob_radius: 0.035 * l,
        }
    }
}

/// One frame: the positions of the visual's points.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneFrame {
    /// Simulated time of this frame.
    pub t: f64,
    /// `[x, y, z]` of every point of [`Visual::points`], inertial frame.
    pub points: Vec<[f64; 3]>,
    /// `ᴺR_F` row-major of every frame of [`Visual::frames`].
    pub orientations: Vec<[f64; 9]>,
}

/// An axis-aligned box in picture coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Smallest x.
    pub x_min: f64,
    /// Largest x.
    pub x_max: f64,
    /// Smallest y.
    pub y_min: f64,
    /// Largest y.
    pub y_max: f64,
}

impl Bounds {
    /// Grows the box by `pad` on every side.
    pub fn padded(self, pad: f64) -> Self {
        Bounds {
            x_min: self.x_min - pad,
            x_max: self.x_max + pad,
            y_min: self.y_min - pad,
            y_max: self.y_max + pad,
        }
    }

    /// Widens the shorter side (about the centre) so that `width / height == aspect`: with the
    /// result mapped onto a `aspect`-shaped viewport, one unit is as long in x as in y.
    pub fn with_aspect(self, aspect: f64) -> Self {
        let (w, h) = (self.x_max - self.x_min, self.y_max - self.y_min);
        let (cx, cy) = (
            0.5 * (self.x_min + self.x_max),
            0.5 * (self.y_min + self.y_max),
        );
        let (w, h) = if w / h < aspect {
            (h * aspect, h)
        } else {
            (w, w / aspect)
        };
        Bounds {
            x_min: cx - 0.5 * w,
            x_max: cx + 0.5 * w,
            y_min: cy - 0.5 * h,
            y_max: cy + 0.5 * h,
        }
    }
}

/// An orthographic projection: picture coordinates `(p·right, p·up)` and depth `p·toward`
/// (larger is nearer the viewer), for orthonormal `right × up = toward`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projection {
    /// Picture x direction.
    pub right: [f64; 3],
    /// Picture y direction.
    pub up: [f64; 3],
    /// Towards the viewer.
    pub toward: [f64; 3],
}

/// Azimuth and elevation of the oblique 3D view, degrees: the viewer is at
/// `(cos e cos a, cos e sin a, sin e)`, `z` up.
pub const OBLIQUE_VIEW_DEG: (f64, f64) = (30.0, 25.0);

impl Projection {
    /// The projection of a view plane, or the oblique view ([`OBLIQUE_VIEW_DEG`]) for `None`.
    pub fn of(view: Option<ViewPlane>) -> Projection {
        let p = |right, up, toward| Projection { right, up, toward };
        match view {
            Some(ViewPlane::Xy) => p([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]),
            Some(ViewPlane::Xz) => p([1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]),
            Some(ViewPlane::Yz) => p([0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]),
            None => Projection::oblique(OBLIQUE_VIEW_DEG.0, OBLIQUE_VIEW_DEG.1),
        }
    }

    /// The 3D view from azimuth `a` and elevation `e` (degrees): the viewer is at
    /// `(cos e cos a, cos e sin a, sin e)`, `z` up.
    pub fn oblique(azimuth_deg: f64, elevation_deg: f64) -> Projection {
        let (a, e) = (azimuth_deg.to_radians(), elevation_deg.to_radians());
        Projection {
            right: [-a.sin(), a.cos(), 0.0],
            up: [-e.sin() * a.cos(), -e.sin() * a.sin(), e.cos()],
            toward: [e.cos() * a.cos(), e.cos() * a.sin(), e.sin()],
        }
    }

    /// Picture coordinates of `p`.
    pub fn project(&self, p: [f64; 3]) -> [f64; 2] {
        [dot(self.right, p), dot(self.up, p)]
    }

    /// Depth of `p`: larger is nearer the viewer.
    pub fn depth(&self, p: [f64; 3]) -> f64 {
        dot(self.toward, p)
    }
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Frames of a geometry over time, ready to render.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// What is drawn.
    pub visual: Visual,
    /// Shape sizes.
    pub style: SceneStyle,
    /// Frames in increasing time.
    pub frames: Vec<SceneFrame>,
    /// The mesh of every shape of [`Visual::shapes`], in its frame's axes relative to its
    /// point.
    pub meshes: Vec<Mesh>,
}

impl Scene {
    /// The scene at the trajectory's own sample times.
    pub fn from_trajectory(
        geometry: &impl SceneGeometry,
        traj: &Trajectory,
    ) -> Result<Scene, VizError> {
        Scene::at_times(geometry, traj, &traj.t)
    }

    /// The scene at `times`, the trajectory interpolated linearly at each (clamped to its
    /// span). Shape sizes follow [`Scene::characteristic_length`].
    pub fn at_times(
        geometry: &impl SceneGeometry,
        traj: &Trajectory,
        times: &[f64],
    ) -> Result<Scene, VizError> {
        traj.validate()?;
        geometry.check(traj)?;
        let visual = geometry.visual().clone();
        visual.validate()?;
        let n = visual.points.len();
        let mut frames = Vec::with_capacity(times.len());
        for &t in times {
            let mut points = vec![[0.0; 3]; n];
            let x = traj.state_at(t);
            geometry.positions(&x, &mut points);
            if let Some(i) = points.iter().position(|p| p.iter().any(|v| !v.is_finite())) {
                return Err(VizError::Scene(format!(
                    "point {} is not finite at t = {t}",
                    visual.points[i]
                )));
            }
            let mut orientations = vec![IDENTITY; visual.frames.len()];
            if !orientations.is_empty() {
                geometry.orientations(&x, &mut orientations);
            }
            if let Some(i) = orientations
                .iter()
                .position(|r| r.iter().any(|v| !v.is_finite()))
            {
                return Err(VizError::Scene(format!(
                    "frame {} is not finite at t = {t}",
                    visual.frames[i]
                )));
            }
            frames.push(SceneFrame {
                t,
                points,
                orientations,
            });
        }
        let meshes = visual.shapes.iter().map(Mesh::of_shape).collect();
        let mut scene = Scene {
            visual,
            style: SceneStyle::for_length(1.0),
            frames,
            meshes,
        };
        scene.style = SceneStyle::for_length(scene.characteristic_length());
        Ok(scene)
    }

    /// The length shapes are sized by: the longest chain (sum of its segments) in the first
    /// frame; if that is zero, the largest extent of all points over all frames; else `1`.
    pub fn characteristic_length(&self) -> f64 {
        let Some(first) = self.frames.first() else {
            return 1.0;
        };
        let dist = |a: [f64; 3], b: [f64; 3]| {
            ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
        };
        let longest = self
            .visual
            .chains
            .iter()
            .map(|c| {
                c.windows(2)
                    .map(|w| dist(first.points[w[0]], first.points[w[1]]))
                    .sum::<f64>()
            })
            .fold(0.0, f64::max);
        if longest > 0.0 {
            return longest;
        }
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for p in self.frames.iter().flat_map(|f| &f.points) {
            for c in 0..3 {
                lo[c] = lo[c].min(p[c]);
                hi[c] = hi[c].max(p[c]);
            }
        }
        let extent = (0..3).map(|c| hi[c] - lo[c]).fold(0.0, f64::max);
        let shapes = self
            .meshes
            .iter()
            .map(|m| 2.0 * m.radius())
            .fold(0.0, f64::max);
        let extent = extent.max(shapes);
        if extent > 0.0 && extent.is_finite() {
            extent
        } else {
            1.0
        }
    }

    /// The projection this scene is drawn with.
    pub fn projection(&self) -> Projection {
        match (self.visual.view, self.visual.camera) {
            (None, Some([a, e])) => Projection::oblique(a, e),
            (view, _) => Projection::of(view),
        }
    }

    /// Whether boxes stand on a ground line (wheels and ground): boxes in a plane view.
    pub fn has_ground(&self) -> bool {
        self.visual.view.is_some() && !self.visual.boxes.is_empty()
    }

    /// Height of the ground line in picture coordinates: under the lowest box's wheels.
    pub fn ground_y(&self) -> f64 {
        let proj = self.projection();
        let lowest = self
            .frames
            .iter()
            .flat_map(|f| {
                self.visual
                    .boxes
                    .iter()
                    .map(|&i| proj.project(f.points[i])[1])
            })
            .fold(f64::INFINITY, f64::min);
        let lowest = if lowest.is_finite() { lowest } else { 0.0 };
        lowest - 0.8 * self.style.box_height
    }

    /// The smallest picture box holding every frame's boxes, links and bobs (and the ground
    /// line, if any). No frames: the unit box around the origin; a degenerate box is widened.
    pub fn bounds(&self) -> Bounds {
        let mut b = Bounds {
            x_min: f64::INFINITY,
            x_max: f64::NEG_INFINITY,
            y_min: f64::INFINITY,
            y_max: f64::NEG_INFINITY,
        };
        let mut add = |[x, y]: [f64; 2], rx: f64, ry: f64| {
            b.x_min = b.x_min.min(x - rx);
            b.x_max = b.x_max.max(x + rx);
            b.y_min = b.y_min.min(y - ry);
            b.y_max = b.y_max.max(y + ry);
        };
        let (s, proj) = (self.style, self.projection());
        let corners: Vec<[[f64; 3]; 8]> = self.meshes.iter().map(Mesh::corners).collect();
        for f in &self.frames {
            for &i in &self.visual.boxes {
                add(
                    proj.project(f.points[i]),
                    0.5 * s.box_width,
                    0.5 * s.box_height,
                );
            }
            for chain in &self.visual.chains {
                for (k, &i) in chain.iter().enumerate() {
                    let r = if k == 0 { 0.0 } else { s.bob_radius };
                    add(proj.project(f.points[i]), r, r);
                }
            }
            for (shape, corners) in self.visual.shapes.iter().zip(&corners) {
                let o = f.points[shape.point];
                let r = shape.frame.map_or(IDENTITY, |k| f.orientations[k]);
                for v in corners {
                    let w = [0, 1, 2].map(|i| {
                        o[i] + r[3 * i] * v[0] + r[3 * i + 1] * v[1] + r[3 * i + 2] * v[2]
                    });
                    add(proj.project(w), 0.0, 0.0);
                }
            }
        }
        if !b.x_min.is_finite() {
            return Bounds {
                x_min: -1.0,
                x_max: 1.0,
                y_min: -1.0,
                y_max: 1.0,
            };
        }
        if self.has_ground() {
            b.y_min = b.y_min.min(self.ground_y());
        }
        let size = (b.x_max - b.x_min).max(b.y_max - b.y_min);
        let pad = if size > 0.0 { 0.0 } else { 0.5 };
        b.padded(pad)
    }

    /// The region drawn: [`bounds`](Self::bounds) with a 6 % margin (before fitting to a
    /// viewport's aspect ratio).
    pub fn view_extent(&self) -> Bounds {
        let b = self.bounds();
        let size = (b.x_max - b.x_min).max(b.y_max - b.y_min);
        b.padded(0.06 * size)
    }
}
