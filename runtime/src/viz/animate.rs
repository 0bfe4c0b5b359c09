//! Animation of a [`Scene`]: an animated GIF at a fixed number of frames per second of simulated
//! time (30 by default), or one frame as a PNG (e.g. for a README picture).
//!
//! Each frame shows the model's chains (segments, a pivot dot at each chain's first point, bobs
//! at the others) and boxes, projected onto the model's view plane (a light grid with axes
//! fitted to the whole motion at equal aspect ratio, boxes on wheels on a ground line) or, with
//! no view plane, onto a fixed oblique 3D view with a small triad of the inertial axes; and the
//! simulated time in the top-left corner.
//!
//! GIF delays are whole hundredths of a second, so frame `k` is shown for
//! `round(100 (t[k+1] - t[0])) - round(100 (t[k] - t[0]))` hundredths: at 30 frames per second
//! the delays run 3, 4, 3, 3, 4, 3, … and the animation keeps simulated time exactly on average.
//!
//! Speed: the static picture (grid, axes, ground) is drawn once; each frame draws only the
//! moving shapes over it (see `raster.rs`) and is quantized and compared only
//! where it was drawn; compression runs on up to two threads (see `encode.rs`).

use super::encode::{self, Frames};
use super::error::{VizError, write_atomically};
use super::plot::{encode_png, extension};
use super::raster::Canvas;
use super::render::Renderer;
use super::scene::{Scene, SceneGeometry};
use crate::Trajectory;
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
    progress: impl FnMut(usize, usize),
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
    let t0 = scene.frames[0].t;
    let cs = |t: f64| (100.0 * (t - t0)).round() as i64;
    let n = scene.frames.len();
    let default_delay = (100.0 / opts.fps.max(1e-3)).round().max(1.0) as i64;
    let delays = (0..n)
        .map(|k| {
            let d = if k + 1 < n {
                cs(scene.frames[k + 1].t) - cs(scene.frames[k].t)
            } else {
                default_delay
            };
            d.clamp(1, u16::MAX as i64) as u16
        })
        .collect();
    let draw = |k: usize, canvas: &mut Canvas| renderer.draw(k, canvas);
    let frames = Frames {
        width: opts.width as u16,
        height: opts.height as u16,
        background: renderer.background(),
        delays,
        colours: &super::render::COLOURS,
        shades: &renderer.shape_colours(),
        draw: &draw,
    };
    write_atomically(path, |file| encode::write_frames(file, &frames, progress))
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
