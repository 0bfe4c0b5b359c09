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
        if self.chains.is_empty() && self.boxes.is_empty() {
            return bad("nothing to draw: no chains and no boxes".into());
        }
        Ok(())
    }
}
