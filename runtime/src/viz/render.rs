//! Drawing one frame of a [`Scene`]: the static picture once (with plotters, at
//! [`SUPERSAMPLE`] times the size and averaged down), then per frame only the moving shapes,
//! straight at output size with the antialiased [`raster`](super::raster) primitives. Shapes
//! are cut as finely as the picture's scale needs ([`Tessellation::for_scale`]: chords within
//! half a pixel of the outline), not as finely as the HTML viewer's zoom does.
//!
//! Picture coordinates (the projection's `(right, up)`) map to pixels with one scale for both
//! axes; shapes are painted far to near by depth (a segment at its farther end's depth), ties in
//! the order boxes, segments, pivot dots, bobs.

use super::VizError;
use super::animate::AnimationOptions;
use super::mesh::{Mesh, Tessellation};
use super::plot::{SUPERSAMPLE, check_size, downsample};
use super::raster::{Canvas, Rgb};
use super::register_fonts;
use super::scene::{Bounds, Projection, Scene};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

const BACKGROUND: RGBColor = RGBColor(255, 255, 255);
const GROUND: Rgb = [120, 120, 120];
const BOX_FILL: Rgb = [70, 130, 180];
const BOX_EDGE: Rgb = [30, 60, 90];
const LINK: Rgb = [50, 50, 50];
const BOB_FILL: Rgb = [0xd6, 0x27, 0x28];
const BOB_EDGE: Rgb = [110, 20, 20];
const WHEEL: Rgb = [40, 40, 40];
const TEXT: Rgb = [0, 0, 0];
/// Colours of the inertial x, y, z axes in the 3D view's triad (entries of the palette's cube).
const AXES: [Rgb; 3] = [[191, 63, 63], [63, 127, 63], [63, 63, 191]];

/// The drawing colours the GIF palette holds with their blends (the rest are greys).
pub(crate) const COLOURS: [Rgb; 5] = [BOX_FILL, BOX_EDGE, BOB_FILL, BOB_EDGE, GROUND];

const MARGIN_TOP: u32 = 12;
const MARGIN_RIGHT: u32 = 16;
const X_LABELS: u32 = 26;
const Y_LABELS: u32 = 44;
/// Size of the time label's mask, output pixels.
const LABEL: (usize, usize) = (150, 26);
/// Where in the mask the text's requested top-left corner is (ascenders reach above it).
const LABEL_TOP: u32 = 6;

/// Renders frames of one scene.
pub(crate) struct Renderer<'a> {
    scene: &'a Scene,
    width: usize,
    height: usize,
    background: Vec<u8>,
    proj: Projection,
    view: Bounds,
    /// Output pixel of picture point `(view.x_min, view.y_min)`, and pixels per unit.
    origin: [f64; 2],
    scale: f64,
    label_at: (usize, usize),
    /// Every shape's mesh cut for this picture's scale ([`Tessellation::for_scale`]): at
    /// output size a finer cut only adds triangles too small to change a pixel's colour.
    meshes: Vec<Mesh>,
}

/// Something painted in a frame, by point index (a triangle by its index in the frame's
/// list of shaded triangles).
enum Item {
    Tri(usize),
    Box(usize),
    Segment(usize, usize),
    Pivot(usize),
    Bob(usize),
}

/// Share of a shape's colour lit by ambient light; the rest follows `n·L` (Lambert).
const AMBIENT: f64 = 0.4;

/// The direction towards the light in camera axes (right, up, toward): above, a little to the
/// left, in front.
const LIGHT: [f64; 3] = [-0.3, 0.5, 0.81];

/// Levels of `n·L` a shape is shaded with (the GIF palette holds each shape colour at these).
pub(crate) const SHADE_STEPS: usize = 12;

/// A shape's colour at lighting `n·L` (`n` the unit normal towards the viewer), `n·L`
/// rounded to one of [`SHADE_STEPS`] levels so that the GIF palette has the colour exactly.
pub(crate) fn shade(c: Rgb, n_dot_l: f64) -> Rgb {
    let steps = (SHADE_STEPS - 1) as f64;
    let level = (n_dot_l.clamp(0.0, 1.0) * steps).round() / steps;
    let k = AMBIENT + (1.0 - AMBIENT) * level;
    c.map(|v| (v as f64 * k).round().clamp(0.0, 255.0) as u8)
}

impl<'a> Renderer<'a> {
    pub(super) fn new(scene: &'a Scene, opts: &AnimationOptions) -> Result<Self, VizError> {
        register_fonts();
        check_size(opts.width, opts.height)?;
        let k = SUPERSAMPLE;
        let (big_w, big_h) = (opts.width * k, opts.height * k);
        let plane = scene.visual.view.is_some();
        let (right, top, bottom, left) = if plane {
            (MARGIN_RIGHT, MARGIN_TOP, X_LABELS, Y_LABELS)
        } else {
            (MARGIN_TOP, MARGIN_TOP, MARGIN_TOP, MARGIN_TOP)
        };
        let pw = big_w.saturating_sub(k * (right + left)).max(1) as f64;
        let ph = big_h.saturating_sub(k * (top + bottom)).max(1) as f64;
        let view = scene.view_extent().with_aspect(pw / ph);
        let mut big = vec![255u8; 3 * big_w as usize * big_h as usize];
        let (origin, corner, scale);
        {
            let root = BitMapBackend::with_buffer(&mut big, (big_w, big_h)).into_drawing_area();
            root.fill(&BACKGROUND).map_err(VizError::draw)?;
            let mut chart = ChartBuilder::on(&root)
                .margin_top(k * top)
                .margin_right(k * right)
                .x_label_area_size(k * bottom * plane as u32)
                .y_label_area_size(k * left * plane as u32)
                .margin_bottom(k * bottom * !plane as u32)
                .margin_left(k * left * !plane as u32)
                .build_cartesian_2d(view.x_min..view.x_max, view.y_min..view.y_max)
                .map_err(VizError::draw)?;
            let (b0, b1) = (
                chart.backend_coord(&(view.x_min, view.y_min)),
                chart.backend_coord(&(view.x_max, view.y_max)),
            );
            let s = k as f64;
            origin = [b0.0 as f64 / s, b0.1 as f64 / s];
            scale = (b1.0 - b0.0) as f64 / s / (view.x_max - view.x_min);
            let (px, py) = chart.plotting_area().get_pixel_range();
            corner = (
                (px.start as u32 / k) as usize,
                (py.start as u32 / k) as usize,
            );
            if plane {
                draw_mesh(&mut chart, scene, view)?;
            } else {
                draw_triad(&root, scene.projection(), (px.start, py.end))?;
            }
            root.present().map_err(VizError::draw)?;
        }
        let meshes = scene
            .visual
            .shapes
            .iter()
            .map(|sh| Mesh::of_shape_cut(sh, Tessellation::for_scale(&sh.kind, scale)))
            .collect();
        Ok(Renderer {
            meshes,
            scene,
            width: opts.width as usize,
            height: opts.height as usize,
            background: downsample(&big, opts.width, opts.height, k),
            proj: scene.projection(),
            view,
            origin,
            scale,
            label_at: (corner.0 + 8, corner.1 + 6),
        })
    }

    /// The static picture, RGB.
    pub(super) fn background(&self) -> &[u8] {
        &self.background
    }

    /// RGB pixels of frame `k`.
    pub(super) fn render(&self, k: usize) -> Result<Vec<u8>, VizError> {
        let mut canvas = Canvas::new(&self.background, self.width, self.height);
        self.draw(k, &mut canvas)?;
        Ok(canvas.rgb)
    }

    /// Output pixel of picture point `p`.
    fn pixel(&self, p: [f64; 2]) -> [f64; 2] {
        [
            self.origin[0] + self.scale * (p[0] - self.view.x_min),
            self.origin[1] - self.scale * (p[1] - self.view.y_min),
        ]
    }

    /// Draws frame `k`'s moving shapes and time label onto `canvas` (showing the background).
    pub(super) fn draw(&self, k: usize, canvas: &mut Canvas) -> Result<(), VizError> {
        let frame = &self.scene.frames[k];
        let (vis, s) = (&self.scene.visual, self.scene.style);
        let depth = |i: usize| self.proj.depth(frame.points[i]);
        let tris = self.shaded_triangles(k);
        let mut items: Vec<(f64, Item)> = tris
            .iter()
            .enumerate()
            .map(|(i, t)| (t.0, Item::Tri(i)))
            .collect();
        items.extend(vis.boxes.iter().map(|&i| (depth(i), Item::Box(i))));
        for chain in &vis.chains {
            for w in chain.windows(2) {
                items.push((depth(w[0]).min(depth(w[1])), Item::Segment(w[0], w[1])));
            }
        }
        for chain in &vis.chains {
            items.push((depth(chain[0]), Item::Pivot(chain[0])));
        }
        for chain in &vis.chains {
            for &i in chain.iter().skip(1).filter(|i| !vis.boxes.contains(i)) {
                items.push((depth(i), Item::Bob(i)));
            }
        }
        items.sort_by(|a, b| a.0.total_cmp(&b.0));
        let at = |i: usize| self.pixel(self.proj.project(frame.points[i]));
        let px = |len: f64| len * self.scale;
        let link_w = px(0.012 * s.box_width.max(8.0 * s.bob_radius)).clamp(3.0, 6.0);
        let bob_r = px(s.bob_radius).max(3.0);
        for (_, item) in &items {
            match *item {
                Item::Tri(i) => canvas.triangle(tris[i].1, tris[i].2),
                Item::Box(i) => self.draw_box(canvas, at(i)),
                Item::Segment(a, b) => canvas.segment(at(a), at(b), link_w, LINK),
                Item::Pivot(i) => {
                    let [x, y] = at(i);
                    canvas.disc(x, y, 3.0, LINK);
                }
                Item::Bob(i) => {
                    let [x, y] = at(i);
                    canvas.disc(x, y, bob_r, BOB_FILL);
                    canvas.ring(x, y, bob_r, 1.0, BOB_EDGE);
                }
            }
        }
        let mask = label_mask(&format!("t = {:.2} s", frame.t))?;
        let top = self.label_at.1.saturating_sub(LABEL_TOP as usize);
        canvas.mask(self.label_at.0, top, &mask, LABEL.0, TEXT);
        Ok(())
    }

    /// Frame `k`'s visible shape triangles: depth (of the centroid; a plane's first of all),
    /// pixels, shaded colour. Closed meshes lose the faces turned away from the viewer; a
    /// plane shows both sides.
    fn shaded_triangles(&self, k: usize) -> Vec<(f64, [[f64; 2]; 3], Rgb)> {
        let frame = &self.scene.frames[k];
        let p = self.proj;
        let light =
            [0, 1, 2].map(|i| LIGHT[0] * p.right[i] + LIGHT[1] * p.up[i] + LIGHT[2] * p.toward[i]);
        let ln = (light.iter().map(|v| v * v).sum::<f64>()).sqrt();
        let light = light.map(|v| v / ln);
        let mut out = Vec::new();
        let mut world: Vec<[f64; 3]> = Vec::new();
        for (shape, mesh) in self.scene.visual.shapes.iter().zip(&self.meshes) {
            let o = frame.points[shape.point];
            let r = shape
                .frame
                .map_or(super::scene::IDENTITY, |f| frame.orientations[f]);
            world.clear();
            world.extend(mesh.vertices.iter().map(|v| {
                [0, 1, 2]
                    .map(|i| o[i] + r[3 * i] * v[0] + r[3 * i + 1] * v[1] + r[3 * i + 2] * v[2])
            }));
            for t in &mesh.triangles {
                let [a, b, c] = t.map(|i| world[i as usize]);
                let n = super::mesh::cross(
                    [b[0] - a[0], b[1] - a[1], b[2] - a[2]],
                    [c[0] - a[0], c[1] - a[1], c[2] - a[2]],
                );
                let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
                if len == 0.0 {
                    continue;
                }
                let mut n = n.map(|v| v / len);
                let facing = p.depth(n);
                if facing < 0.0 {
                    if mesh.closed {
                        continue;
                    }
                    n = n.map(|v| -v);
                }
                let nl = n[0] * light[0] + n[1] * light[1] + n[2] * light[2];
                let centroid = [0, 1, 2].map(|i| (a[i] + b[i] + c[i]) / 3.0);
                let px = [a, b, c].map(|v| self.pixel(p.project(v)));
                // A plane (an open mesh: a ground, a wall) is painted before everything
                // else, so that what stands on it is never cut by its large triangles.
                let depth = if mesh.closed {
                    p.depth(centroid)
                } else {
                    f64::NEG_INFINITY
                };
                out.push((depth, px, shade(shape.color, nl)));
            }
        }
        out
    }

    /// The colours shapes are drawn in (for the palette).
    pub(super) fn shape_colours(&self) -> Vec<Rgb> {
        let mut out: Vec<Rgb> = Vec::new();
        for s in &self.scene.visual.shapes {
            let grey = s.color[0] == s.color[1] && s.color[1] == s.color[2];
            if !grey && !out.contains(&s.color) {
                out.push(s.color);
            }
        }
        out
    }

    /// A box centred at pixel `c`: on wheels in a plane view.
    fn draw_box(&self, canvas: &mut Canvas, [cx, cy]: [f64; 2]) {
        let s = self.scene.style;
        let (hw, hh) = (
            0.5 * s.box_width * self.scale,
            0.5 * s.box_height * self.scale,
        );
        if self.scene.has_ground() {
            let r = 0.3 * s.box_height * self.scale;
            for wx in [cx - 0.6 * hw, cx + 0.6 * hw] {
                canvas.disc(wx, cy + hh, r, WHEEL);
            }
        }
        canvas.rect(cx - hw, cy - hh, cx + hw, cy + hh, BOX_FILL);
        canvas.rect_outline(cx - hw, cy - hh, cx + hw, cy + hh, 2.0, BOX_EDGE);
    }
}

type Chart<'b, DB> = ChartContext<'b, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The plane view's grid, axes and tick labels, and the ground line under the boxes.
fn draw_mesh<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    scene: &Scene,
    view: Bounds,
) -> Result<(), VizError> {
    let k = SUPERSAMPLE;
    chart
        .configure_mesh()
        .label_style(
            ("sans-serif", 11 * k)
                .into_font()
                .color(&RGBColor(90, 90, 90)),
        )
        .set_all_tick_mark_size(4 * k)
        .bold_line_style(RGBColor(225, 225, 225).stroke_width(k))
        .light_line_style(RGBColor(245, 245, 245).stroke_width(k))
        .max_light_lines(4)
        .axis_style(RGBColor(160, 160, 160).stroke_width(k))
        .x_labels(7)
        .y_labels(6)
        .draw()
        .map_err(VizError::draw)?;
    if scene.has_ground() {
        let y = scene.ground_y();
        let [r, g, b] = GROUND;
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(view.x_min, y), (view.x_max, y)],
                RGBColor(r, g, b).stroke_width(2 * k),
            )))
            .map_err(VizError::draw)?;
    }
    Ok(())
}

/// The inertial axes as a small labelled triad near the bottom-left `corner` (big pixels).
fn draw_triad<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    proj: Projection,
    corner: (i32, i32),
) -> Result<(), VizError> {
    let k = SUPERSAMPLE as i32;
    let o = (corner.0 + 34 * k, corner.1 - 34 * k);
    let len = 26.0 * k as f64;
    for (axis, (name, [r, g, b])) in ["x", "y", "z"].iter().zip(AXES).enumerate() {
        let mut e = [0.0; 3];
        e[axis] = 1.0;
        let [u, v] = proj.project(e);
        let end = (
            o.0 + (len * u).round() as i32,
            o.1 - (len * v).round() as i32,
        );
        let colour = RGBColor(r, g, b);
        root.draw(&PathElement::new(
            vec![o, end],
            colour.stroke_width(2 * k as u32),
        ))
        .map_err(VizError::draw)?;
        let at = (
            o.0 + (1.35 * len * u).round() as i32 - 4 * k,
            o.1 - (1.35 * len * v).round() as i32 - 7 * k,
        );
        root.draw_text(name, &("sans-serif", 13 * k).into_font().color(&colour), at)
            .map_err(VizError::draw)?;
    }
    Ok(())
}

/// Coverage mask (`LABEL.0 × LABEL.1`, 255 = ink) of `text` in the label font, its corner at
/// `(0, LABEL_TOP)`: drawn black on white at [`SUPERSAMPLE`] times the size and averaged down.
fn label_mask(text: &str) -> Result<Vec<u8>, VizError> {
    let k = SUPERSAMPLE;
    let (w, h) = (LABEL.0 as u32, LABEL.1 as u32);
    let mut big = vec![255u8; 3 * (w * k * h * k) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut big, (w * k, h * k)).into_drawing_area();
        let font = ("sans-serif", 15 * k).into_font().color(&BLACK);
        let top = (LABEL_TOP * k) as i32;
        root.draw_text(text, &font, (0, top))
            .map_err(VizError::draw)?;
        root.present().map_err(VizError::draw)?;
    }
    Ok(downsample(&big, w, h, k)
        .chunks_exact(3)
        .map(|p| 255 - p[0])
        .collect())
}
