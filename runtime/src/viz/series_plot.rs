//! A one-panel plot of named series against time (the model's outputs along a run:
//! `simulate --plot` writes it next to the state plot), drawn as a panel of the state plot.
//! SVG or PNG, chosen by the file extension.

use super::error::{VizError, write_all, write_atomically};
use super::plot::{
    PlotOptions, SUPERSAMPLE, check_size, downsample, draw_panel, encode_png, extension,
    start_figure,
};
use crate::Trajectory;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Draws every column of `series` (its `names`, `t`, rows `x`) against time in one panel
/// captioned `(caption, y axis)`, into `path` (`.svg` or `.png`). Written atomically.
pub fn write_series_plot(
    path: impl AsRef<Path>,
    series: &Trajectory,
    opts: &PlotOptions,
    labels: (&str, &str),
) -> Result<(), VizError> {
    let path = path.as_ref();
    check_size(opts.width, opts.height)?;
    match extension(path).as_deref() {
        Some("svg") => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, (opts.width, opts.height))
                    .into_drawing_area();
                draw(&root, series, opts, labels, 1).map_err(|e| e.at(path))?;
                root.present().map_err(VizError::draw)?;
            }
            write_atomically(path, |w| write_all(w, svg.as_bytes()))
        }
        Some("png") => {
            let (w, h) = (opts.width * SUPERSAMPLE, opts.height * SUPERSAMPLE);
            let mut buf = vec![255u8; 3 * w as usize * h as usize];
            {
                let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
                draw(&root, series, opts, labels, SUPERSAMPLE).map_err(|e| e.at(path))?;
                root.present().map_err(VizError::draw)?;
            }
            let rgb = downsample(&buf, opts.width, opts.height, SUPERSAMPLE);
            write_atomically(path, |w| encode_png(w, &rgb, opts.width, opts.height))
        }
        _ => Err(VizError::Format {
            path: path.to_path_buf(),
            expected: ".svg or .png",
        }),
    }
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    series: &Trajectory,
    opts: &PlotOptions,
    labels: (&str, &str),
    k: u32,
) -> Result<(), VizError> {
    let (body, t_range) = start_figure(root, series, &opts.title, k)?;
    draw_panel(root, &body, series, t_range, labels, 0..series.nx(), k)?;
    Ok(())
}
