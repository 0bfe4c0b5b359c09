//! A 2D scene description, general enough for planar chains: per frame an optional cart (a
//! rectangle centred at `(cart_x, 0)`) and a polyline of link points, each point after the first
//! drawn as a bob (a circle).
//!
//! A [`SceneGeometry`] maps a state `x` to a [`SceneFrame`]; a [`Scene`] is the frames at a
//! list of times, computed from a [`Trajectory`] interpolated linearly at those times. Renderers
//! ([`animate`](super::animate), [`html`](super::html)) read only [`Scene`]s, so a new system
//! needs only a new geometry.

use super::VizError;
use crate::Trajectory;

/// Sizes of the drawn shapes, in the scene's length unit (metres for the cart pendulum).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneStyle {
    /// Width of the cart rectangle (`0` to draw no cart).
    pub cart_width: f64,
    /// Height of the cart rectangle.
    pub cart_height: f64,
    /// Radius of each bob.
    pub bob_radius: f64,
}

/// One frame: the cart position and the chain's points.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneFrame {
    /// Simulated time of this frame.
    pub t: f64,
    /// Horizontal position of the cart's centre (the cart is centred on `y = 0`); `None`: no cart.
    pub cart_x: Option<f64>,
    /// The polyline `[x, y]` of the chain: `points[0]` is the pivot, every later point is a bob.
    pub points: Vec<[f64; 2]>,
}

/// An axis-aligned box in scene coordinates.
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

/// Maps a state to the geometry drawn for it.
pub trait SceneGeometry {
    /// Shape sizes.
    fn style(&self) -> SceneStyle;
    /// The frame for state `x` at time `t`.
    fn frame(&self, t: f64, x: &[f64]) -> SceneFrame;
    /// Checks that the geometry fits the trajectory (e.g. the number of coordinates).
    fn check(&self, _traj: &Trajectory) -> Result<(), VizError> {
        Ok(())
    }
}

/// Frames of a geometry over time, ready to render.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// Shape sizes.
    pub style: SceneStyle,
    /// Frames in increasing time.
    pub frames: Vec<SceneFrame>,
}

impl Scene {
    /// The scene at the trajectory's own sample times.
    pub fn from_trajectory(
        geometry: &impl SceneGeometry,
        traj: &Trajectory,
    ) -> Result<Scene, VizError> {
        Scene::at_times(geometry, traj, &traj.t)
    }

    /// The scene at `times`, the trajectory interpolated linearly at each (clamped to its span).
    pub fn at_times(
        geometry: &impl SceneGeometry,
        traj: &Trajectory,
        times: &[f64],
    ) -> Result<Scene, VizError> {
        traj.validate()?;
        geometry.check(traj)?;
        let style = geometry.style();
        if !(style.cart_width >= 0.0 && style.cart_height >= 0.0 && style.bob_radius >= 0.0) {
            return Err(VizError::Scene(format!(
                "negative or NaN sizes in {style:?}"
            )));
        }
        let frames = times
            .iter()
            .map(|&t| geometry.frame(t, &traj.state_at(t)))
            .collect();
        Ok(Scene { style, frames })
    }

    /// The smallest box holding every frame's cart, links and bobs. A scene with no frames
    /// gives the unit box around the origin; a degenerate box is widened to non-zero size.
    pub fn bounds(&self) -> Bounds {
        let mut b = Bounds {
            x_min: f64::INFINITY,
            x_max: f64::NEG_INFINITY,
            y_min: f64::INFINITY,
            y_max: f64::NEG_INFINITY,
        };
        let mut add = |x: f64, y: f64, rx: f64, ry: f64| {
            b.x_min = b.x_min.min(x - rx);
            b.x_max = b.x_max.max(x + rx);
            b.y_min = b.y_min.min(y - ry);
            b.y_max = b.y_max.max(y + ry);
        };
        let s = self.style;
        for f in &self.frames {
            if let Some(cx) = f.cart_x {
                add(cx, 0.0, 0.5 * s.cart_width, 0.5 * s.cart_height);
            }
            for (i, p) in f.points.iter().enumerate() {
                let r = if i == 0 { 0.0 } else { s.bob_radius };
                add(p[0], p[1], r, r);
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
        let size = (b.x_max - b.x_min).max(b.y_max - b.y_min);
        let pad = if size > 0.0 { 0.0 } else { 0.5 };
        b.padded(pad)
    }
}

/// The n-link cart pendulum: the cart at `(q0, 0)`, bob `i` at bob `i-1` plus
/// `l(i-1) (cos qi, sin qi)` for `i = 1..n` (angles from the inertial x axis, upright `π/2`).
#[derive(Debug, Clone, PartialEq)]
pub struct CartPendulumScene {
    /// Link lengths `l0..l(n-1)`.
    pub lengths: Vec<f64>,
    /// Shape sizes; [`CartPendulumScene::new`] scales them with the total length.
    pub style: SceneStyle,
}

impl CartPendulumScene {
    /// A geometry for links of the given lengths, with the cart `0.3 L` wide and `0.15 L` high
    /// and bobs of radius `0.035 L`, `L` the total length (`1` if it is not positive).
    pub fn new(lengths: &[f64]) -> Self {
        let total: f64 = lengths.iter().map(|l| l.abs()).sum();
        let l = if total > 0.0 && total.is_finite() {
            total
        } else {
            1.0
        };
        CartPendulumScene {
            lengths: lengths.to_vec(),
            style: SceneStyle {
                cart_width: 0.3 * l,
                cart_height: 0.15 * l,
                bob_radius: 0.035 * l,
            },
        }
    }

    /// The scene of `traj` at its sample times: `traj` must have `nq = lengths.len() + 1`.
    pub fn from_trajectory(traj: &Trajectory, lengths: &[f64]) -> Result<Scene, VizError> {
        Scene::from_trajectory(&CartPendulumScene::new(lengths), traj)
    }
}

impl SceneGeometry for CartPendulumScene {
    fn style(&self) -> SceneStyle {
        self.style
    }

    fn frame(&self, t: f64, x: &[f64]) -> SceneFrame {
        let mut p = [x[0], 0.0];
        let mut points = Vec::with_capacity(self.lengths.len() + 1);
        points.push(p);
        for (l, q) in self.lengths.iter().zip(&x[1..]) {
            p = [p[0] + l * q.cos(), p[1] + l * q.sin()];
            points.push(p);
        }
        SceneFrame {
            t,
            cart_x: Some(x[0]),
            points,
        }
    }

    fn check(&self, traj: &Trajectory) -> Result<(), VizError> {
        if traj.nq != self.lengths.len() + 1 {
            return Err(VizError::Scene(format!(
                "{} link lengths need nq = {} coordinates, the trajectory has nq = {}",
                self.lengths.len(),
                self.lengths.len() + 1,
                traj.nq
            )));
        }
        if let Some(l) = self.lengths.iter().find(|l| !l.is_finite()) {
            return Err(VizError::Scene(format!("link length {l} is not finite")));
        }
        Ok(())
    }
}
