//! What a model draws: named points, the chains (polylines) and boxes through them, and an
//! optional view plane. This is the runtime form of a model file's `[visual]` section:
//!
//! ```toml
//! [visual]
//! chains = [["O", "P1", "P2"]]   # polylines through named points: segments, a dot at each point
//! boxes = ["P0"]                 # optional: points drawn as a box (e.g. a cart)
//! view = "xy"                    # optional: "xy" | "xz" | "yz"; default: an oblique 3D view
//! ```
//!
//! Shapes (`[[visual.shapes]]`, see [`Shape`]) are attached to frames at points; the
//! geometry also reports the drawn frames' orientations.
//!
//! The positions themselves come from a geometry (see [`SceneGeometry`](super::SceneGeometry)):
//! per state, the inertial-frame components `[x, y, z]` of every point of [`Visual::points`].

use super::VizError;

/// A coordinate plane of the inertial frame to look at, perpendicular to the third axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ViewPlane {
    /// x to the right, y up (looking along −z).
    Xy,
    /// x to the right, z up (looking along +y).
    Xz,
    /// y to the right, z up (looking along −x).
    Yz,
}

impl ViewPlane {
    /// Parses `"xy"`, `"xz"` or `"yz"`.
    pub fn parse(s: &str) -> Result<ViewPlane, VizError> {
        match s {
            "xy" => Ok(ViewPlane::Xy),
            "xz" => Ok(ViewPlane::Xz),
            "yz" => Ok(ViewPlane::Yz),
            other => Err(VizError::Scene(format!(
                "view {other:?} is not one of \"xy\", \"xz\", \"yz\""
            ))),
        }
    }

    /// The name as written in a model file.
    pub fn name(self) -> &'static str {
        match self {
            ViewPlane::Xy => "xy",
            ViewPlane::Xz => "xz",
            ViewPlane::Yz => "yz",
        }
    }
}

/// A shape's geometry in its own axes (three.js conventions, as pydy.viz).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ShapeKind {
    /// A sphere about the centre.
    Sphere {
        /// Radius.
        radius: f64,
    },
    /// A cylinder along y, centred.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Length along y.
        length: f64,
    },
    /// A cone along y, centred, apex towards +y.
    Cone {
        /// Radius of the base.
        radius: f64,
        /// Length along y.
        length: f64,
    },
    /// A box, `width × height × depth` along x, y, z.
    Box {
        /// Size along x.
        width: f64,
        /// Size along y.
        height: f64,
        /// Size along z.
        depth: f64,
    },
    /// A ring in the x–y plane about z, `radius` to the tube's centre line.
    Torus {
        /// Radius to the tube's centre line.
        radius: f64,
        /// Radius of the tube.
        tube_radius: f64,
    },
    /// A rectangle in the x–y plane, `length` along x and `width` along y.
    Plane {
        /// Size along x.
        length: f64,
        /// Size along y.
        width: f64,
    },
}

/// A shape attached to a drawn frame at a drawn point (pydy.viz's `VisualizationFrame`).
///
/// A vertex `v` of the shape (its own axes) is drawn at `P + ᴺR_F (offset + R_s v)` with `P`
/// the point, `ᴺR_F` the frame's orientation and `R_s = R_x(a) R_y(b) R_z(c)` from
/// `rotation = [a, b, c]` (body-fixed x, y, z angles).
#[derive(Debug, Clone, PartialEq)]
pub struct Shape {
    /// Geometry and sizes.
    pub kind: ShapeKind,
    /// Index into [`Visual::points`].
    pub point: usize,
    /// Index into [`Visual::frames`]; `None`: the inertial frame.
    pub frame: Option<usize>,
    /// sRGB colour.
    pub color: [u8; 3],
    /// Offset from the point, components in the frame.
    pub offset: [f64; 3],
    /// Body-fixed x, y, z angles from the frame's axes to the shape's, radians.
    pub rotation: [f64; 3],
}

/// The drawing metadata of a model: point names, chains and boxes by index into `points`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Visual {
    /// Names of the drawn points, in the order the geometry reports their positions.
    pub points: Vec<String>,
    /// Polylines through points: a segment between consecutive entries; the first point of a
    /// chain is drawn as a small pivot dot, every later one as a bob (unless it is a box).
    pub chains: Vec<Vec<usize>>,
    /// Points drawn as a box (a rectangle facing the viewer; on wheels in a plane view).
    pub boxes: Vec<usize>,
    /// The plane to look at; `None`: an oblique 3D view.
    pub view: Option<ViewPlane>,
    /// Names of the frames shapes are attached to, in the order the geometry reports their
    /// orientations.
    pub frames: Vec<String>,
    /// Shapes attached to frames at points.
    pub shapes: Vec<Shape>,
    /// Azimuth and elevation (degrees) of the 3D view when there is no view plane; `None`:
    /// [`OBLIQUE_VIEW_DEG`](super::scene::OBLIQUE_VIEW_DEG).
    pub camera: Option<[f64; 2]>,
}

impl Visual {
    /// Builds a visual from names, as a `[visual]` section gives them: every chain and box
    /// entry must name one of `points`.
    pub fn from_names<S: AsRef<str>>(
        points: &[S],
        chains: &[Vec<S>],
        boxes: &[S],
        view: Option<&str>,
    ) -> Result<Visual, VizError> {
        let points: Vec<String> = points.iter().map(|s| s.as_ref().to_string()).collect();
        let index = |name: &S| {
            let name = name.as_ref();
            points.iter().position(|p| p == name).ok_or_else(|| {
                VizError::Scene(format!(
                    "[visual] names {name:?}, which is not a drawn point"
                ))
            })
        };
        let chains = chains
            .iter()
            .map(|c| c.iter().map(index).collect::<Result<Vec<_>, _>>())
            .collect::<Result<Vec<_>, _>>()?;
        let boxes = boxes.iter().map(index).collect::<Result<Vec<_>, _>>()?;
        let view = view.map(ViewPlane::parse).transpose()?;
        let v = Visual {
            points,
            chains,
            boxes,
            view,
            ..Visual::default()
        };
        v.validate()?;
        Ok(v)
    }

    /// Checks that every index is in range, names are unique and something is drawn.
    pub fn validate(&self) -> Result<(), VizError> {
        let n = self.points.len();
        let bad = |m: String| Err(VizError::Scene(m));
        for (i, name) in self.points.iter().enumerate() {
            if self.points[..i].contains(name) {
                return bad(format!("point {name:?} is listed twice"));
            }
        }
        for (c, chain) in self.chains.iter().enumerate() {
            if chain.is_empty() {
                return bad(format!("chain {c} is empty"));
            }
            if let Some(i) = chain.iter().find(|&&i| i >= n) {
                return bad(format!("chain {c} refers to point {i} of {n}"));
            }
        }
        if let Some(i) = self.boxes.iter().find(|&&i| i >= n) {
            return bad(format!("box refers to point {i} of {n}"));
        }
        for (k, sh) in self.shapes.iter().enumerate() {
            if sh.point >= n {
                return bad(format!("shape {k} refers to point {} of {n}", sh.point));
            }
            if let Some(f) = sh.frame.filter(|&f| f >= self.frames.len()) {
                return bad(format!(
                    "shape {k} refers to frame {f} of {}",
                    self.frames.len()
                ));
            }
            let finite = sh.offset.iter().chain(&sh.rotation).all(|v| v.is_finite());
            if !finite || !sh.kind.sizes().iter().all(|&v| v.is_finite() && v > 0.0) {
                return bad(format!(
                    "shape {k} has a size that is not positive and finite"
                ));
            }
        }
        if let Some([a, e]) = self.camera
            && !(a.is_finite() && (-90.0..=90.0).contains(&e))
        {
            return bad(format!(
                "camera azimuth {a}, elevation {e}: not a direction"
            ));
        }
        if self.chains.is_empty() && self.boxes.is_empty() && self.shapes.is_empty() {
            return bad("nothing to draw: no chains, no boxes and no shapes".into());
        }
        Ok(())
    }
}

impl ShapeKind {
    /// The sizes, in the order of the variant's fields.
    pub fn sizes(&self) -> Vec<f64> {
        match *self {
            ShapeKind::Sphere { radius } => vec![radius],
            ShapeKind::Cylinder { radius, length } | ShapeKind::Cone { radius, length } => {
                vec![radius, length]
            }
            ShapeKind::Box {
                width,
                height,
                depth,
            } => vec![width, height, depth],
            ShapeKind::Torus {
                radius,
                tube_radius,
            } => vec![radius, tube_radius],
            ShapeKind::Plane { length, width } => vec![length, width],
        }
    }

    /// The name as written in a model file.
    pub fn name(&self) -> &'static str {
        match self {
            ShapeKind::Sphere { .. } => "sphere",
            ShapeKind::Cylinder { .. } => "cylinder",
            ShapeKind::Cone { .. } => "cone",
            ShapeKind::Box { .. } => "box",
            ShapeKind::Torus { .. } => "torus",
            ShapeKind::Plane { .. } => "plane",
        }
    }
}
