//! Animation of a [`Scene`]: an animated GIF at a fixed number of frames per second of simulated
//! time (30 by default), or one frame as a PNG (e.g. for a README picture).
//!
//! Each frame shows the cart (a rectangle on wheels, on a ground line), the links as a polyline
//! and the bobs as circles, on a light grid whose axes are fitted to the whole motion with equal
//! aspect ratio (one metre is as long horizontally as vertically), and the simulated time in the
//! top-left corner.
//!
//! GIF delays are whole hundredths of a second, so frame `k` is shown for
//! `round(100 (t[k+1] - t[0])) - round(100 (t[k] - t[0]))` hundredths: at 30 frames per second
//! the delays run 3, 4, 3, 3, 4, 3, … and the animation keeps simulated time exactly on average.
//! Colours are mapped to one fixed global palette (greys, a colour cube and the scene's colours
//! blended with white), so the output is deterministic; after the first frame only the changed
//! rectangle is stored, with unchanged pixels transparent, which keeps files small.

use super::error::{VizError, write_atomically};
use super::plot::{SUPERSAMPLE, check_size, downsample, encode_png, extension};
use super::register_fonts;
use super::scene::{Bounds, Scene, SceneGeometry};
use crate::Trajectory;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::collections::HashMap;
use std::path::Path;

/// Size and frame rate of an animation.
#[derive(Debug, Clone, PartialEq)]
pub struct AnimationOptions {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Frames per second of simulated time.
    pub fps: f64,
}

impl Default for AnimationOptions {
    /// 480 × 360 at 30 frames per second.
    fn default() -> Self {
        AnimationOptions {
            width: 480,
            height: 360,
            fps: 30.0,
        }
    }
}

const BACKGROUND: RGBColor = RGBColor(255, 255, 255);
const GROUND: RGBColor = RGBColor(120, 120, 120);
const CART_FILL: RGBColor = RGBColor(70, 130, 180);
const CART_EDGE: RGBColor = RGBColor(30, 60, 90);
const LINK: RGBColor = RGBColor(50, 50, 50);
const BOB_FILL: RGBColor = RGBColor(0xd6, 0x27, 0x28);
const BOB_EDGE: RGBColor = RGBColor(110, 20, 20);
const WHEEL: RGBColor = RGBColor(40, 40, 40);

/// Frame times from `t0` to `t1` at `fps`: `t0 + k / fps` for `k = 0, 1, …` below `t1`, then
/// `t1` itself, so there are `ceil((t1 - t0) fps) + 1` frames (one if `t1 ≤ t0`) and the last
/// frame shows the final state.
pub fn frame_times(t0: f64, t1: f64, fps: f64) -> Vec<f64> {
    let span = t1 - t0;
    if span.is_nan() || fps.is_nan() || span <= 0.0 || fps <= 0.0 {
        return vec![t0];
    }
    let n = (span * fps - 1e-9).ceil().max(1.0) as usize;
    let mut times: Vec<f64> = (0..n).map(|k| t0 + k as f64 / fps).collect();
    times.push(t1);
    times
}

/// The scene of `traj` at the animation's frame times ([`frame_times`] over the trajectory's
/// span at `fps`), the trajectory interpolated linearly at each.
pub fn animation_scene(
    traj: &Trajectory,
    geometry: &impl SceneGeometry,
    fps: f64,
) -> Result<Scene, VizError> {
    traj.validate()?;
    if !(fps > 0.0 && fps.is_finite()) {
        return Err(VizError::Scene(format!("frame rate {fps} is not positive")));
    }
    let times = frame_times(traj.t[0], traj.t[traj.t.len() - 1], fps);
    Scene::at_times(geometry, traj, &times)
}

/// Animates `traj` through `geometry` into the GIF `path` at `opts.fps` frames per second of
/// simulated time. Returns the number of frames written.
pub fn write_trajectory_gif(
    path: impl AsRef<Path>,
    traj: &Trajectory,
    geometry: &impl SceneGeometry,
    opts: &AnimationOptions,
) -> Result<usize, VizError> {
    let path = path.as_ref();
    let scene = animation_scene(traj, geometry, opts.fps)?;
    write_gif(path, &scene, opts)?;
    Ok(scene.frames.len())
}

/// Writes every frame of `scene` as one animated, looping GIF (timing from the frames' times;
/// build the scene with [`animation_scene`] for a fixed frame rate). Written atomically.
pub fn write_gif(
    path: impl AsRef<Path>,
    scene: &Scene,
    opts: &AnimationOptions,
) -> Result<(), VizError> {
    write_gif_with_progress(path, scene, opts, |_, _| {})
}

/// [`write_gif`], calling `progress(frames_done, frames_total)` after each frame.
pub fn write_gif_with_progress(
    path: impl AsRef<Path>,
    scene: &Scene,
    opts: &AnimationOptions,
    mut progress: impl FnMut(usize, usize),
) -> Result<(), VizError> {
    let path = path.as_ref();
    if extension(path).as_deref() != Some("gif") {
        return Err(VizError::Format {
            path: path.to_path_buf(),
            expected: ".gif",
        });
    }
    if scene.frames.is_empty() {
        return Err(VizError::Scene("no frames to animate".into()));
    }
    let renderer = Renderer::new(scene, opts).map_err(|e| e.at(path))?;
    let (w, h) = (opts.width as u16, opts.height as u16);
    let palette = Palette::new();
    write_atomically(path, |file| {
        let mut enc = gif::Encoder::new(file, w, h, &palette.rgb).map_err(gif_err)?;
        enc.set_repeat(gif::Repeat::Infinite).map_err(gif_err)?;
        let mut quant = palette.quantizer();
        let t0 = scene.frames[0].t;
        let cs = |t: f64| (100.0 * (t - t0)).round() as i64;
        let n = scene.frames.len();
        let default_delay = (100.0 / opts.fps.max(1e-3)).round().max(1.0) as i64;
        let mut previous: Option<Vec<u8>> = None;
        for k in 0..n {
            let indices = quant.indices(&renderer.render(k)?);
            let delay = if k + 1 < n {
                cs(scene.frames[k + 1].t) - cs(scene.frames[k].t)
            } else {
                default_delay
            };
            let mut frame = match &previous {
                None => gif::Frame {
                    width: w,
                    height: h,
                    buffer: indices.as_slice().into(),
                    ..gif::Frame::default()
                },
                Some(prev) => delta_frame(prev, &indices, w, h),
            };
            frame.delay = delay.clamp(1, u16::MAX as i64) as u16;
            frame.dispose = gif::DisposalMethod::Keep;
            enc.write_frame(&frame).map_err(gif_err)?;
            previous = Some(indices);
            progress(k + 1, n);
        }
        Ok(())
    })
}

/// Renders frame `index` of `scene` as RGB pixels (`3 * width * height` bytes, row-major), with
/// the axes fitted to the whole scene.
pub fn render_frame_rgb(
    scene: &Scene,
    index: usize,
    opts: &AnimationOptions,
) -> Result<Vec<u8>, VizError> {
    if index >= scene.frames.len() {
        return Err(VizError::Scene(format!(
            "frame {index} requested, the scene has {}",
            scene.frames.len()
        )));
    }
    Renderer::new(scene, opts)?.render(index)
}

/// Writes frame `index` of `scene` to the PNG `path` (axes fitted to the whole scene).
pub fn write_frame_png(
    path: impl AsRef<Path>,
    scene: &Scene,
    index: usize,
    opts: &AnimationOptions,
) -> Result<(), VizError> {
    let path = path.as_ref();
    if extension(path).as_deref() != Some("png") {
        return Err(VizError::Format {
            path: path.to_path_buf(),
            expected: ".png",
        });
    }
    let rgb = render_frame_rgb(scene, index, opts).map_err(|e| e.at(path))?;
    write_atomically(path, |w| encode_png(w, &rgb, opts.width, opts.height))
}

/// The region drawn for `scene`: its bounds, the wheels and the ground line below the cart,
/// and a 6 % margin (before fitting to a viewport's aspect ratio).
pub(crate) fn view_extent(scene: &Scene) -> Bounds {
    let mut b = scene.bounds();
    if scene.frames.iter().any(|f| f.cart_x.is_some()) {
        b.y_min = b.y_min.min(ground_y(scene));
    }
    let size = (b.x_max - b.x_min).max(b.y_max - b.y_min);
    b.padded(0.06 * size)
}

/// Height of the ground line: under the cart's wheels.
pub(crate) fn ground_y(scene: &Scene) -> f64 {
    -0.8 * scene.style.cart_height
}

/// Draws frames of one scene: the static background (grid, axes, ground) is drawn once. Frames
/// are drawn `SUPERSAMPLE` times larger and averaged down, for antialiased shapes.
struct Renderer<'a> {
    scene: &'a Scene,
    /// Output size.
    width: u32,
    height: u32,
    view: Bounds,
    background: Vec<u8>,
}

const MARGIN_TOP: u32 = 12;
const MARGIN_RIGHT: u32 = 16;
const X_LABELS: u32 = 26;
const Y_LABELS: u32 = 44;

impl<'a> Renderer<'a> {
    fn new(scene: &'a Scene, opts: &AnimationOptions) -> Result<Self, VizError> {
        register_fonts();
        check_size(opts.width, opts.height)?;
        let (width, height) = (opts.width, opts.height);
        let k = SUPERSAMPLE;
        let (big_w, big_h) = (width * k, height * k);
        let pw = big_w.saturating_sub(k * (MARGIN_RIGHT + Y_LABELS)).max(1) as f64;
        let ph = big_h.saturating_sub(k * (MARGIN_TOP + X_LABELS)).max(1) as f64;
        let view = view_extent(scene).with_aspect(pw / ph);
        let mut r = Renderer {
            scene,
            width,
            height,
            view,
            background: vec![255; 3 * big_w as usize * big_h as usize],
        };
        let mut bg = std::mem::take(&mut r.background);
        {
            let root = BitMapBackend::with_buffer(&mut bg, (big_w, big_h)).into_drawing_area();
            root.fill(&BACKGROUND).map_err(VizError::draw)?;
            let mut chart = r.chart(&root)?;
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
            if scene.frames.iter().any(|f| f.cart_x.is_some()) {
                let y = ground_y(scene);
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(view.x_min, y), (view.x_max, y)],
                        GROUND.stroke_width(2 * k),
                    )))
                    .map_err(VizError::draw)?;
            }
            root.present().map_err(VizError::draw)?;
        }
        r.background = bg;
        Ok(r)
    }

    /// The chart whose coordinates are `self.view` (same layout for background and frames).
    fn chart<'b, DB: DrawingBackend>(
        &self,
        root: &'b DrawingArea<DB, Shift>,
    ) -> Result<ChartContext<'b, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>, VizError> {
        let k = SUPERSAMPLE;
        ChartBuilder::on(root)
            .margin_top(k * MARGIN_TOP)
            .margin_right(k * MARGIN_RIGHT)
            .x_label_area_size(k * X_LABELS)
            .y_label_area_size(k * Y_LABELS)
            .build_cartesian_2d(
                self.view.x_min..self.view.x_max,
                self.view.y_min..self.view.y_max,
            )
            .map_err(VizError::draw)
    }

    /// RGB pixels of frame `k`.
    fn render(&self, k: usize) -> Result<Vec<u8>, VizError> {
        let frame = &self.scene.frames[k];
        let s = self.scene.style;
        let k = SUPERSAMPLE;
        let ki = k as i32;
        let mut buf = self.background.clone();
        {
            let size = (self.width * k, self.height * k);
            let root = BitMapBackend::with_buffer(&mut buf, size).into_drawing_area();
            let mut chart = self.chart(&root)?;
            let (px, py) = chart.plotting_area().get_pixel_range();
            let scale = (px.end - px.start) as f64 / (self.view.x_max - self.view.x_min);
            let pixels = |len: f64| (len * scale).round().max(1.0) as i32;
            let err = VizError::draw;
            if let Some(cx) = frame.cart_x {
                let (hw, hh) = (0.5 * s.cart_width, 0.5 * s.cart_height);
                let wheel_r = 0.3 * s.cart_height;
                for wx in [cx - 0.6 * hw, cx + 0.6 * hw] {
                    chart
                        .draw_series(std::iter::once(Circle::new(
                            (wx, -hh),
                            pixels(wheel_r),
                            WHEEL.filled(),
                        )))
                        .map_err(err)?;
                }
                let corners = [(cx - hw, -hh), (cx + hw, hh)];
                chart
                    .draw_series([
                        Rectangle::new(corners, CART_FILL.filled()),
                        Rectangle::new(corners, CART_EDGE.stroke_width(2 * k)),
                    ])
                    .map_err(err)?;
            }
            let pts: Vec<(f64, f64)> = frame.points.iter().map(|p| (p[0], p[1])).collect();
            if pts.len() > 1 {
                let width = pixels(0.012 * s.cart_width.max(s.bob_radius * 8.0))
                    .clamp(3 * ki, 6 * ki) as u32;
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        pts.clone(),
                        LINK.stroke_width(width),
                    )))
                    .map_err(err)?;
            }
            if let Some(&p0) = pts.first() {
                chart
                    .draw_series(std::iter::once(Circle::new(p0, 3 * ki, LINK.filled())))
                    .map_err(err)?;
            }
            let r = pixels(s.bob_radius).max(3 * ki);
            for &p in pts.iter().skip(1) {
                chart
                    .draw_series([
                        Circle::new(p, r, BOB_FILL.filled()),
                        Circle::new(p, r, BOB_EDGE.stroke_width(k)),
                    ])
                    .map_err(err)?;
            }
            let font = ("sans-serif", 15 * k).into_font().color(&BLACK);
            let corner = (px.start + 8 * ki, py.start + 6 * ki);
            root.draw_text(&format!("t = {:.2} s", frame.t), &font, corner)
                .map_err(err)?;
            root.present().map_err(err)?;
        }
        Ok(downsample(&buf, self.width, self.height, k))
    }
}

/// Palette index of pixels that a delta frame leaves as they were.
const TRANSPARENT: u8 = 255;

/// The part of `next` that differs from `prev` (both `w × h` palette indices): the bounding
/// box of the changed pixels, unchanged pixels inside it transparent (they compress to almost
/// nothing). An unchanged frame becomes one transparent pixel, so every frame keeps its delay.
fn delta_frame(prev: &[u8], next: &[u8], w: u16, h: u16) -> gif::Frame<'static> {
    let (wu, hu) = (w as usize, h as usize);
    let (mut x0, mut x1, mut y0, mut y1) = (wu, 0, hu, 0);
    for y in 0..hu {
        let row = y * wu..(y + 1) * wu;
        let (a, b) = (&prev[row.clone()], &next[row]);
        if a == b {
            continue;
        }
        let first = a.iter().zip(b).position(|(p, q)| p != q).unwrap_or(0);
        let last = wu
            - 1
            - a.iter()
                .rev()
                .zip(b.iter().rev())
                .position(|(p, q)| p != q)
                .unwrap_or(0);
        x0 = x0.min(first);
        x1 = x1.max(last);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if x0 > x1 {
        return gif::Frame {
            width: 1,
            height: 1,
            transparent: Some(TRANSPARENT),
            buffer: vec![TRANSPARENT].into(),
            ..gif::Frame::default()
        };
    }
    let mut buffer = Vec::with_capacity((x1 - x0 + 1) * (y1 - y0 + 1));
    for y in y0..=y1 {
        for x in x0..=x1 {
            let i = y * wu + x;
            buffer.push(if prev[i] == next[i] {
                TRANSPARENT
            } else {
                next[i]
            });
        }
    }
    gif::Frame {
        left: x0 as u16,
        top: y0 as u16,
        width: (x1 - x0 + 1) as u16,
        height: (y1 - y0 + 1) as u16,
        transparent: Some(TRANSPARENT),
        buffer: buffer.into(),
        ..gif::Frame::default()
    }
}

/// The fixed global GIF palette.
struct Palette {
    rgb: Vec<u8>,
}

impl Palette {
    fn new() -> Self {
        let mut colors: Vec<[u8; 3]> = Vec::with_capacity(256);
        // 33 greys.
        for i in 0..=32u32 {
            let v = (i * 255 / 32) as u8;
            colors.push([v, v, v]);
        }
        // The scene's colours, blended with white and with black (antialiased edges).
        for c in [CART_FILL, CART_EDGE, BOB_FILL, BOB_EDGE, GROUND] {
            for i in 1..=9u32 {
                let mix = |a: u8| (255 - (255 - a as u32) * i / 9) as u8;
                colors.push([mix(c.0), mix(c.1), mix(c.2)]);
            }
            for i in 1..=3u32 {
                let mix = |a: u8| (a as u32 * (4 - i) / 4) as u8;
                colors.push([mix(c.0), mix(c.1), mix(c.2)]);
            }
        }
        // A 5 × 5 × 5 colour cube for anything else.
        for r in 0..5u32 {
            for g in 0..5u32 {
                for b in 0..5u32 {
                    colors.push([
                        (r * 255 / 4) as u8,
                        (g * 255 / 4) as u8,
                        (b * 255 / 4) as u8,
                    ]);
                }
            }
        }
        // The last entry is reserved for "unchanged" (transparent) pixels of delta frames.
        colors.truncate(TRANSPARENT as usize);
        while colors.len() < 256 {
            colors.push([255, 255, 255]);
        }
        Palette {
            rgb: colors.concat(),
        }
    }

    fn quantizer(&self) -> Quantizer<'_> {
        Quantizer {
            palette: &self.rgb,
            cache: HashMap::new(),
        }
    }
}

/// Maps RGB pixels to palette indices (nearest colour), caching every colour seen.
struct Quantizer<'a> {
    palette: &'a [u8],
    cache: HashMap<[u8; 3], u8>,
}

impl Quantizer<'_> {
    fn nearest(palette: &[u8], c: [u8; 3]) -> u8 {
        let mut best = (u32::MAX, 0u8);
        for (i, p) in palette.chunks_exact(3).enumerate() {
            let d = |a: u8, b: u8| (a as i32 - b as i32).pow(2) as u32;
            // Weighted like human sensitivity: green counts most.
            let dist = 3 * d(p[0], c[0]) + 4 * d(p[1], c[1]) + 2 * d(p[2], c[2]);
            if dist < best.0 {
                best = (dist, i as u8);
            }
        }
        best.1
    }

    fn indices(&mut self, rgb: &[u8]) -> Vec<u8> {
        let mut out = Vec::with_capacity(rgb.len() / 3);
        let mut last: Option<([u8; 3], u8)> = None;
        for px in rgb.chunks_exact(3) {
            let c = [px[0], px[1], px[2]];
            let idx = match last {
                Some((lc, li)) if lc == c => li,
                _ => {
                    let palette = self.palette;
                    let i = *self
                        .cache
                        .entry(c)
                        .or_insert_with(|| Self::nearest(palette, c));
                    last = Some((c, i));
                    i
                }
            };
            out.push(idx);
        }
        out
    }
}

fn gif_err(e: gif::EncodingError) -> VizError {
    match e {
        gif::EncodingError::Io(source) => super::error::io_err(source),
        other => VizError::draw(other),
    }
}
