//! `[visual]`: what a model draws, resolved against its names.
//!
//! * Chains and boxes through declared points, and an optional view plane (as before).
//! * Shapes (`[[visual.shapes]]`, after pydy.viz's `VisualizationFrame`s): a `sphere`,
//!   `cylinder`, `cone`, `box`, `torus` or `plane` attached to a frame at a point, with sizes
//!   that are expressions of the parameters, a colour, an offset and an orientation in the
//!   frame. Three.js conventions, as pydy.viz: a cylinder's and a cone's axis is the frame's
//!   `y`; a torus and a plane lie in the frame's `x–y` plane; a box is `width × height ×
//!   depth` along `x, y, z`.
//! * Without a `[visual]` section, the default drawing: every declared point (mass centres
//!   are declared points) that has a position from one common root (the root that reaches
//!   the most points, the origin first), joined along the tree of `origin`s.
//!
//! The drawn points and frames decide the generated `point_positions` and
//! `frame_orientations`; sizes, colours, offsets and orientations are numbers at the current
//! parameter values ([`Model::visual`](super::Model::visual)), never generated code.

use super::View;
use super::error::{ModelError, ModelErrorKind, quote};
use super::lower::{Built, Names};
use super::meaning::Sym;
use super::schema::{Doc, NumOrExpr, ShapeDecl, VisualDecl};
use super::sections::Constants;
use super::source::Src;
use super::visual_default::default_drawing;
use crate::expr::Context;
use toml::Spanned;

/// `[visual]` at the current parameter values: indices into the derived
/// [`EquationsOfMotion::points`](crate::mechanics::EquationsOfMotion::points) and
/// [`frames`](crate::mechanics::EquationsOfMotion::frames).
#[derive(Clone, Debug, PartialEq)]
pub struct Visual {
    /// Polylines through points: segments with a dot at each point.
    pub chains: Vec<Vec<usize>>,
    /// Points drawn as a box (a cart).
    pub boxes: Vec<usize>,
    /// A plane of the inertial frame, or `None` for 3D.
    pub view: Option<View>,
    /// Shapes attached to frames at points.
    pub shapes: Vec<Shape>,
    /// `true` for the default drawing of a model without `[visual]`.
    pub default: bool,
    /// `camera = [azimuth, elevation]` (degrees) of the 3D view, if given.
    pub camera: Option<[f64; 2]>,
}

/// One shape: its geometry in its own axes, placed at `offset` (components in the frame)
/// from the point, its axes rotated from the frame's by body-fixed angles `rotation`
/// (about x, then the new y, then the new z; radians).
#[derive(Clone, Debug, PartialEq)]
pub struct Shape {
    /// Geometry and sizes.
    pub kind: ShapeKind,
    /// The point it is attached to (index into the drawn points).
    pub point: usize,
    /// The frame it moves with (index into the drawn frames); `None`: the inertial frame.
    pub frame: Option<usize>,
    /// sRGB colour.
    pub color: [u8; 3],
    /// Offset from the point, components in the frame.
    pub offset: [f64; 3],
    /// Body-fixed x-y-z angles from the frame's axes to the shape's, radians.
    pub rotation: [f64; 3],
}

/// A shape's geometry (lengths in the model's unit).
#[derive(Clone, Debug, PartialEq)]
pub enum ShapeKind {
    /// A sphere about the point.
    Sphere {
        /// Radius.
        radius: f64,
    },
    /// A cylinder along y, centred at the point.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Length along y.
        length: f64,
    },
    /// A cone along y, centred at the point, apex towards +y.
    Cone {
        /// Radius of the base.
        radius: f64,
        /// Length along y, base to apex.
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
    /// A ring in the x–y plane (axis z): `radius` to the tube's centre line.
    Torus {
        /// Distance from the centre to the tube's centre line.
        radius: f64,
        /// Radius of the tube.
        tube_radius: f64,
    },
    /// A rectangle in the x–y plane, `length` along x, `width` along y.
    Plane {
        /// Size along x.
        length: f64,
        /// Size along y.
        width: f64,
    },
}

/// The sizes each shape takes, in the order of [`ShapeKind`]'s fields.
const SHAPES: [(&str, &[&str]); 6] = [
    ("sphere", &["radius"]),
    ("cylinder", &["radius", "length"]),
    ("cone", &["radius", "length"]),
    ("box", &["width", "height", "depth"]),
    ("torus", &["radius", "tube_radius"]),
    ("plane", &["length", "width"]),
];

/// Default shape colour (steel blue).
const DEFAULT_COLOR: [u8; 3] = [70, 130, 180];

/// Named colours a model file may use (else `#rrggbb`).
const NAMED_COLORS: [(&str, [u8; 3]); 14] = [
    ("black", [30, 30, 30]),
    ("white", [245, 245, 245]),
    ("grey", [128, 128, 128]),
    ("gray", [128, 128, 128]),
    ("silver", [190, 190, 190]),
    ("red", [214, 39, 40]),
    ("green", [44, 160, 44]),
    ("blue", [31, 119, 180]),
    ("orange", [255, 127, 14]),
    ("yellow", [230, 200, 40]),
    ("purple", [148, 103, 189]),
    ("brown", [140, 86, 75]),
    ("steelblue", DEFAULT_COLOR),
    ("tan", [210, 180, 140]),
];

/// `[visual]` resolved: drawn point and frame names, chains and boxes into the points, the
/// view, and the shapes (sizes still expressions: see [`shapes_at`]).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct VisualParts {
    pub points: Vec<String>,
    pub frames: Vec<String>,
    pub chains: Vec<Vec<usize>>,
    pub boxes: Vec<usize>,
    pub view: Option<View>,
    /// Per `[[visual.shapes]]` entry: kind index into `SHAPES`, point, frame, colour.
    pub shapes: Vec<(usize, usize, Option<usize>, [u8; 3])>,
    pub default: bool,
    pub camera: Option<[f64; 2]>,
}

fn index_of(list: &mut Vec<String>, name: &str) -> usize {
    match list.iter().position(|d| d == name) {
        Some(i) => i,
        None => {
            list.push(name.to_string());
            list.len() - 1
        }
    }
}

/// Resolve `[visual]` (or make the default drawing) for the built model `b`.
pub(crate) fn resolve(
    src: &Src<'_>,
    doc: &Doc,
    names: &Names,
    ctx: &mut Context,
    b: &mut Built,
) -> Result<VisualParts, ModelError> {
    let Some(v) = &doc.visual else {
        return Ok(default_drawing(ctx, doc, b));
    };
    let v = v.get_ref();
    let mut parts = VisualParts {
        points: Vec::new(),
        frames: Vec::new(),
        chains: Vec::new(),
        boxes: Vec::new(),
        view: view(src, v)?,
        shapes: Vec::new(),
        default: false,
        camera: camera(src, v)?,
    };
    let point = |n: &Spanned<String>, what: &str| -> Result<(), ModelError> {
        match names.get(n.get_ref()) {
            Some((Sym::Point(_), _)) => Ok(()),
            _ => Err(src.at(
                &n.span(),
                ModelErrorKind::Name,
                format!(
                    "visual{what}: {} is not a declared point",
                    quote(n.get_ref())
                ),
            )),
        }
    };
    for c in &v.chains {
        let mut chain = Vec::new();
        for n in c.get_ref() {
            point(n, "")?;
            chain.push(index_of(&mut parts.points, n.get_ref()));
        }
        parts.chains.push(chain);
    }
    for n in &v.boxes {
        point(n, "")?;
        parts.boxes.push(index_of(&mut parts.points, n.get_ref()));
    }
    let origin = b.point_names[0].0.clone();
    for s in &v.shapes {
        let d = s.get_ref();
        let kind = shape_kind(src, d)?;
        let p = match &d.point {
            Some(n) => {
                point(n, ".shapes.point")?;
                n.get_ref().clone()
            }
            None => origin.clone(),
        };
        let p = index_of(&mut parts.points, &p);
        let frame = match &d.frame {
            None => None,
            Some(f) => frame_index(src, names, ctx, b, f, &mut parts.frames)?,
        };
        let color = match &d.color {
            None => DEFAULT_COLOR,
            Some(c) => color(src, c)?,
        };
        parts.shapes.push((kind, p, frame, color));
    }
    Ok(parts)
}

/// `camera = [azimuth, elevation]`: degrees, finite, elevation within ±90.
fn camera(src: &Src<'_>, v: &VisualDecl) -> Result<Option<[f64; 2]>, ModelError> {
    let Some(c) = &v.camera else { return Ok(None) };
    match c.get_ref()[..] {
        [a, e] if a.is_finite() && (-90.0..=90.0).contains(&e) => Ok(Some([a, e])),
        _ => Err(src.at(
            &c.span(),
            ModelErrorKind::Value,
            "visual.camera must be [azimuth, elevation] in degrees, the elevation from -90 \
             to 90",
        )),
    }
}

fn view(src: &Src<'_>, v: &VisualDecl) -> Result<Option<View>, ModelError> {
    let Some(s) = &v.view else { return Ok(None) };
    Ok(Some(match s.get_ref().as_str() {
        "xy" => View::Xy,
        "xz" => View::Xz,
        "yz" => View::Yz,
        other => {
            return Err(src.at(
                &s.span(),
                ModelErrorKind::Value,
                format!(
                    "visual.view = {} is not a plane; use \"xy\", \"xz\" or \"yz\" \
                     (or leave it out for 3D)",
                    quote(other)
                ),
            ));
        }
    }))
}

/// The shape's kind (index into `SHAPES`), with its sizes checked present and no others.
fn shape_kind(src: &Src<'_>, d: &ShapeDecl) -> Result<usize, ModelError> {
    let name = d.shape.get_ref().as_str();
    let Some(k) = SHAPES.iter().position(|s| s.0 == name) else {
        return Err(src.at(
            &d.shape.span(),
            ModelErrorKind::Value,
            format!(
                "visual.shapes: {} is not a shape; use \"sphere\", \"cylinder\", \"cone\", \
                 \"box\", \"torus\" or \"plane\"",
                quote(name)
            ),
        ));
    };
    let takes = SHAPES[k].1;
    for (size, value) in sizes(d) {
        match (takes.contains(&size), value) {
            (false, Some(v)) => {
                return Err(src.at(
                    &v.span(),
                    ModelErrorKind::Schema,
                    format!(
                        "visual.shapes: a {name} has no {size}; it takes {}",
                        takes.join(", ")
                    ),
                ));
            }
            (true, None) => {
                return Err(src.at(
                    &d.shape.span(),
                    ModelErrorKind::Schema,
                    format!(
                        "visual.shapes: a {name} needs {size} (it takes {})",
                        takes.join(", ")
                    ),
                ));
            }
            _ => {}
        }
    }
    for (what, list) in [("offset", &d.offset), ("rotation", &d.rotation)] {
        if let Some(l) = list
            && l.get_ref().len() != 3
        {
            return Err(src.at(
                &l.span(),
                ModelErrorKind::Shape,
                format!(
                    "visual.shapes.{what} has {} entries; it takes three (x, y, z)",
                    l.get_ref().len()
                ),
            ));
        }
    }
    Ok(k)
}

fn sizes(d: &ShapeDecl) -> [(&'static str, Option<&Spanned<NumOrExpr>>); 6] {
    [
        ("radius", d.radius.as_ref()),
        ("tube_radius", d.tube_radius.as_ref()),
        ("length", d.length.as_ref()),
        ("width", d.width.as_ref()),
        ("height", d.height.as_ref()),
        ("depth", d.depth.as_ref()),
    ]
}

/// The drawn-frame index of `f` (`None` for the inertial frame), checking that its
/// orientation from the inertial frame is known.
fn frame_index(
    src: &Src<'_>,
    names: &Names,
    ctx: &mut Context,
    b: &mut Built,
    f: &Spanned<String>,
    frames: &mut Vec<String>,
) -> Result<Option<usize>, ModelError> {
    let Some((Sym::Frame(i), _)) = names.get(f.get_ref()) else {
        return Err(src.at(
            &f.span(),
            ModelErrorKind::Name,
            format!(
                "visual.shapes.frame: {} is not a declared frame",
                quote(f.get_ref())
            ),
        ));
    };
    let id = b.frames[*i];
    if id == b.inertial {
        return Ok(None);
    }
    if b.world.dcm(ctx, b.inertial, id).is_err() {
        return Err(src.at(
            &f.span(),
            ModelErrorKind::Value,
            format!(
                "visual.shapes.frame: {} has no orientation from the inertial frame (only an \
                 angular velocity); attach the shape to an oriented frame",
                quote(f.get_ref())
            ),
        ));
    }
    Ok(Some(index_of(frames, f.get_ref())))
}

fn color(src: &Src<'_>, c: &Spanned<String>) -> Result<[u8; 3], ModelError> {
    let s = c.get_ref().trim();
    if let Some((_, rgb)) = NAMED_COLORS.iter().find(|n| n.0.eq_ignore_ascii_case(s)) {
        return Ok(*rgb);
    }
    let hex = s.strip_prefix('#').filter(|h| h.len() == 6 && h.is_ascii());
    if let Some(h) = hex {
        let byte = |i: usize| u8::from_str_radix(&h[i..i + 2], 16).ok();
        if let (Some(r), Some(g), Some(b)) = (byte(0), byte(2), byte(4)) {
            return Ok([r, g, b]);
        }
    }
    let known: Vec<&str> = NAMED_COLORS.iter().map(|n| n.0).collect();
    Err(src.at(
        &c.span(),
        ModelErrorKind::Value,
        format!(
            "visual.shapes.color = {} is not a colour; use \"#rrggbb\" or one of {}",
            quote(s),
            known.join(", ")
        ),
    ))
}

/// The shapes of `parts` at the parameter values of `c`: sizes finite and positive,
/// offsets and angles finite.
pub(crate) fn shapes_at(
    c: &Constants<'_>,
    doc: &Doc,
    parts: &VisualParts,
) -> Result<Vec<Shape>, ModelError> {
    let decls = doc
        .visual
        .as_ref()
        .map_or(&[][..], |v| &v.get_ref().shapes[..]);
    let mut out = Vec::with_capacity(parts.shapes.len());
    for (d, &(k, point, frame, color)) in decls.iter().zip(&parts.shapes) {
        let d = d.get_ref();
        let size = |name: &str| -> Result<f64, ModelError> {
            let Some(v) = sizes(d).into_iter().find(|s| s.0 == name).and_then(|s| s.1) else {
                return Ok(0.0);
            };
            let x = c.value(v, &format!("visual.shapes.{name}"))?;
            if x > 0.0 {
                Ok(x)
            } else {
                Err(c.src.at(
                    &v.span(),
                    ModelErrorKind::Value,
                    format!("visual.shapes.{name} = {x}; a size must be positive"),
                ))
            }
        };
        let kind = match k {
            0 => ShapeKind::Sphere {
                radius: size("radius")?,
            },
            1 => ShapeKind::Cylinder {
                radius: size("radius")?,
                length: size("length")?,
            },
            2 => ShapeKind::Cone {
                radius: size("radius")?,
                length: size("length")?,
            },
            3 => ShapeKind::Box {
                width: size("width")?,
                height: size("height")?,
                depth: size("depth")?,
            },
            4 => ShapeKind::Torus {
                radius: size("radius")?,
                tube_radius: size("tube_radius")?,
            },
            _ => ShapeKind::Plane {
                length: size("length")?,
                width: size("width")?,
            },
        };
        let triple = |l: &Option<Spanned<Vec<Spanned<NumOrExpr>>>>, what: &str| {
            let mut v = [0.0; 3];
            if let Some(l) = l {
                for (i, e) in l.get_ref().iter().enumerate().take(3) {
                    v[i] = c.value(e, &format!("visual.shapes.{what}[{i}]"))?;
                }
            }
            Ok::<_, ModelError>(v)
        };
        out.push(Shape {
            kind,
            point,
            frame,
            color,
            offset: triple(&d.offset, "offset")?,
            rotation: triple(&d.rotation, "rotation")?,
        });
    }
    Ok(out)
}
