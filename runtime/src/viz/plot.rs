//! State plots, as the seed notebook's two matplotlib figures: the generalized coordinates
//! against time and the generalized speeds against time, here as two panels of one figure,
//! each with a caption, axis labels and a legend. SVG or PNG, chosen by the file extension.

use super::error::{VizError, write_all, write_atomically};
use super::register_fonts;
use crate::Trajectory;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::ops::Range;
use std::path::Path;

/// Matplotlib's default colour cycle ("tab10"), so the plots look like the seed's.
pub(crate) const TAB10: [RGBColor; 10] = [
    RGBColor(0x1f, 0x77, 0xb4),
    RGBColor(0xff, 0x7f, 0x0e),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0xd6, 0x27, 0x28),
    RGBColor(0x94, 0x67, 0xbd),
    RGBColor(0x8c, 0x56, 0x4b),
    RGBColor(0xe3, 0x77, 0xc2),
    RGBColor(0x7f, 0x7f, 0x7f),
    RGBColor(0xbc, 0xbd, 0x22),
    RGBColor(0x17, 0xbe, 0xcf),
];

/// Size and title of the state plot.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotOptions {
    /// Width in pixels (SVG: user units).
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Figure title, drawn above both panels; empty for none.
    pub title: String,
}

impl Default for PlotOptions {
    /// 900 × 800, titled "State trajectories".
    fn default() -> Self {
        PlotOptions {
            width: 900,
            height: 800,
            title: "State trajectories".into(),
        }
    }
}

/// Where the panels landed, so that a viewer can draw a time cursor over the picture.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotLayout {
    /// Time span of the horizontal axes.
    pub t_range: (f64, f64),
    /// Pixel rectangles `[x0, x1, y0, y1]` of the plotting areas: coordinates, then speeds.
    pub panels: Vec<[i32; 4]>,
}

/// Draws the state plot into `path`: `.svg` or `.png` (case-insensitive). Written atomically.
pub fn write_state_plot(
    path: impl AsRef<Path>,
    traj: &Trajectory,
    opts: &PlotOptions,
) -> Result<(), VizError> {
    let path = path.as_ref();
    match extension(path).as_deref() {
        Some("svg") => {
            let (svg, _) = state_plot_svg(traj, opts).map_err(|e| e.at(path))?;
            write_atomically(path, |w| write_all(w, svg.as_bytes()))
        }
        Some("png") => {
            let rgb = state_plot_rgb(traj, opts).map_err(|e| e.at(path))?;
            write_atomically(path, |w| encode_png(w, &rgb, opts.width, opts.height))
        }
        _ => Err(VizError::Format {
            path: path.to_path_buf(),
            expected: ".svg or .png",
        }),
    }
}

/// The state plot as an SVG document, with the panels' layout.
pub fn state_plot_svg(
    traj: &Trajectory,
    opts: &PlotOptions,
) -> Result<(String, PlotLayout), VizError> {
    check_size(opts.width, opts.height)?;
    let mut svg = String::new();
    let layout = {
        let root = SVGBackend::with_string(&mut svg, (opts.width, opts.height)).into_drawing_area();
        let layout = draw_state_plot(&root, traj, opts, 1)?;
        root.present().map_err(VizError::draw)?;
        layout
    };
    Ok((svg, layout))
}

/// The state plot as RGB pixels, row-major, `3 * width * height` bytes. Drawn at twice the
/// size and averaged down, so lines and circles are antialiased.
pub fn state_plot_rgb(traj: &Trajectory, opts: &PlotOptions) -> Result<Vec<u8>, VizError> {
    check_size(opts.width, opts.height)?;
    let (w, h) = (opts.width * SUPERSAMPLE, opts.height * SUPERSAMPLE);
    let mut buf = vec![255u8; 3 * w as usize * h as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        draw_state_plot(&root, traj, opts, SUPERSAMPLE)?;
        root.present().map_err(VizError::draw)?;
    }
    Ok(downsample(&buf, opts.width, opts.height, SUPERSAMPLE))
}

/// Bitmaps are drawn this many times larger in each direction and averaged down: plotters'
/// bitmap backend does not antialias lines and shapes.
pub(crate) const SUPERSAMPLE: u32 = 2;

/// Averages `k × k` blocks of an RGB image of `k·width × k·height` pixels.
pub(crate) fn downsample(rgb: &[u8], width: u32, height: u32, k: u32) -> Vec<u8> {
    let (w, h, k) = (width as usize, height as usize, k as usize);
    let big_w = w * k;
    let mut out = vec![0u8; 3 * w * h];
    let area = (k * k) as u32;
    let mut sums = vec![0u32; 3 * w];
    for (y, out_row) in out.chunks_exact_mut(3 * w).enumerate() {
        sums.fill(0);
        for dy in 0..k {
            let row = &rgb[3 * (y * k + dy) * big_w..3 * (y * k + dy + 1) * big_w];
            for (sum, block) in sums.chunks_exact_mut(3).zip(row.chunks_exact(3 * k)) {
                for px in block.chunks_exact(3) {
                    sum[0] += px[0] as u32;
                    sum[1] += px[1] as u32;
                    sum[2] += px[2] as u32;
                }
            }
        }
        for (o, s) in out_row.iter_mut().zip(&sums) {
            *o = ((s + area / 2) / area) as u8;
        }
    }
    out
}

/// The common start of a time-series figure: `traj` validated, `root` cleared to white,
/// the area under the title (if any), and the time axis' range (a unit interval about a
/// single instant).
pub(super) fn start_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    traj: &Trajectory,
    title: &str,
    k: u32,
) -> Result<(DrawingArea<DB, Shift>, Range<f64>), VizError> {
    register_fonts();
    traj.validate()?;
    root.fill(&WHITE).map_err(VizError::draw)?;
    let body = if title.is_empty() {
        root.clone()
    } else {
        root.margin(10 * k, 0, 0, 0)
            .titled(title, ("sans-serif", 22 * k).into_font().color(&BLACK))
            .map_err(VizError::draw)?
    };
    let (t0, t1) = (traj.t[0], traj.t[traj.t.len() - 1]);
    let t_range = if t1 > t0 { t0..t1 } else { t0 - 0.5..t0 + 0.5 };
    Ok((body, t_range))
}

/// Draws both panels onto `root`, every size (fonts, margins, strokes) multiplied by `k`.
fn draw_state_plot<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    traj: &Trajectory,
    opts: &PlotOptions,
    k: u32,
) -> Result<PlotLayout, VizError> {
    let (body, t_range) = start_figure(root, traj, &opts.title, k)?;
    let nx = traj.nx();
    let panels = body.split_evenly((2, 1));
    let specs = [
        ("Generalized coordinates", "q [m, rad]", 0..traj.nq),
        ("Generalized speeds", "u [m/s, rad/s]", traj.nq..nx),
    ];
    let mut rects = Vec::new();
    for (area, (caption, y_desc, columns)) in panels.iter().zip(specs) {
        let rect = draw_panel(
            root,
            area,
            traj,
            t_range.clone(),
            (caption, y_desc),
            columns,
            k,
        )?;
        rects.push(rect.map(|v| v / k as i32));
    }
    Ok(PlotLayout {
        t_range: (t_range.start, t_range.end),
        panels: rects,
    })
}

/// One panel: the components `columns` of the state against time, legend to the right.
pub(crate) fn draw_panel<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    area: &DrawingArea<DB, Shift>,
    traj: &Trajectory,
    t_range: Range<f64>,
    (caption, y_desc): (&str, &str),
    columns: Range<usize>,
    k: u32,
) -> Result<[i32; 4], VizError> {
    let ki = k as i32;
    let y_range = value_range(traj, columns.clone());
    let legend_width = k * 34
        + k * 9
            * columns
                .clone()
                .map(|i| traj.names[i].len())
                .max()
                .unwrap_or(2) as u32;
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 18 * k))
        .margin(8 * k)
        .margin_right(16 * k + legend_width)
        .x_label_area_size(42 * k)
        .y_label_area_size(64 * k)
        .build_cartesian_2d(t_range, y_range)
        .map_err(VizError::draw)?;
    chart
        .configure_mesh()
        .x_desc("Time [s]")
        .y_desc(y_desc)
        .label_style(("sans-serif", 13 * k))
        .axis_desc_style(("sans-serif", 14 * k))
        .set_all_tick_mark_size(5 * k)
        .axis_style(BLACK.stroke_width(k))
        .bold_line_style(RGBColor(220, 220, 220).stroke_width(k))
        .light_line_style(RGBColor(245, 245, 245).stroke_width(k))
        .max_light_lines(4)
        .draw()
        .map_err(VizError::draw)?;
    for (n, i) in columns.clone().enumerate() {
        let color = TAB10[n % TAB10.len()];
        let series = plotted_samples(traj.t.len()).map(|j| (traj.t[j], traj.x[j][i]));
        chart
            .draw_series(LineSeries::new(series, color.stroke_width(2 * k)))
            .map_err(VizError::draw)?;
    }
    // Legend in the right margin, in absolute pixel coordinates.
    let (px, py) = chart.plotting_area().get_pixel_range();
    let count = columns.len().max(1) as i32;
    let step = (20 * ki)
        .min((py.end - py.start - 12 * ki) / count)
        .max(8 * ki);
    let (x, mut y) = (px.end + 12 * ki, py.start + 6 * ki);
    let font = ("sans-serif", (14 * ki).min(step + 2 * ki))
        .into_font()
        .color(&BLACK);
    root.draw(&Rectangle::new(
        [
            (x - 6 * ki, y - 4 * ki),
            (x + legend_width as i32, y + step * count),
        ],
        RGBColor(200, 200, 200).stroke_width(k),
    ))
    .map_err(VizError::draw)?;
    for (n, i) in columns.enumerate() {
        let color = TAB10[n % TAB10.len()];
        let mid = y + step / 2;
        root.draw(&PathElement::new(
            vec![(x, mid), (x + 18 * ki, mid)],
            color.stroke_width(3 * k),
        ))
        .map_err(VizError::draw)?;
        root.draw_text(
            &traj.names[i],
            &font.clone().pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Left,
                plotters::style::text_anchor::VPos::Center,
            )),
            (x + 24 * ki, mid),
        )
        .map_err(VizError::draw)?;
        y += step;
    }
    Ok([px.start, px.end, py.start, py.end])
}

/// Most samples drawn per line: longer trajectories are drawn at every `ceil(len / MAX)`-th
/// sample (and the last), which keeps SVG files small and is invisible at plot resolution.
const MAX_PLOTTED_SAMPLES: usize = 4000;

/// Indices of the samples drawn for a trajectory of `len` samples.
fn plotted_samples(len: usize) -> impl Iterator<Item = usize> {
    let stride = len.div_ceil(MAX_PLOTTED_SAMPLES).max(1);
    let last = len.saturating_sub(1);
    (0..len)
        .step_by(stride)
        .chain((last % stride != 0).then_some(last))
}

/// The range of the given state components over the trajectory, padded by 5 % (or by 1 if
/// they are constant).
fn value_range(traj: &Trajectory, columns: Range<usize>) -> Range<f64> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for row in &traj.x {
        for v in &row[columns.clone()] {
            lo = lo.min(*v);
            hi = hi.max(*v);
        }
    }
    if !lo.is_finite() {
        return -1.0..1.0;
    }
    let pad = if hi > lo { 0.05 * (hi - lo) } else { 1.0 };
    lo - pad..hi + pad
}

/// The lower-cased extension of `path`.
pub(crate) fn extension(path: &Path) -> Option<String> {
    path.extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
}

/// Rejects empty images and images too large for the encoders (GIF is limited to 65535).
pub(crate) fn check_size(width: u32, height: u32) -> Result<(), VizError> {
    if width == 0 || height == 0 || width > 16384 || height > 16384 {
        return Err(VizError::Scene(format!(
            "image size {width} × {height} is out of range (1 to 16384 pixels per side)"
        )));
    }
    Ok(())
}

/// Encodes RGB pixels as a PNG into `w`.
pub(crate) fn encode_png(
    w: &mut impl std::io::Write,
    rgb: &[u8],
    width: u32,
    height: u32,
) -> Result<(), VizError> {
    let mut enc = png::Encoder::new(w, width, height);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let mut writer = enc.write_header().map_err(png_err)?;
    writer.write_image_data(rgb).map_err(png_err)?;
    writer.finish().map_err(png_err)
}

fn png_err(e: png::EncodingError) -> VizError {
    match e {
        png::EncodingError::IoError(source) => super::error::io_err(source),
        other => VizError::draw(other),
    }
}

#[cfg(test)]
mod tests {
    use super::plotted_samples;

    /// Proves decimation keeps short trajectories whole and always keeps the first and last
    /// sample of long ones, with at most `MAX_PLOTTED_SAMPLES + 1` points.
    #[test]
    fn decimation_keeps_the_ends() {
        assert_eq!(plotted_samples(5).collect::<Vec<_>>(), vec![0, 1, 2, 3, 4]);
        assert_eq!(plotted_samples(0).count(), 0);
        let long: Vec<usize> = plotted_samples(10_001).collect();
        assert_eq!((long[0], *long.last().unwrap()), (0, 10_000));
        assert!(long.len() <= super::MAX_PLOTTED_SAMPLES + 1);
        assert!(long.windows(2).all(|w| w[1] > w[0]));
    }
}
