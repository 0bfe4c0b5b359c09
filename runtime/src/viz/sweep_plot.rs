//! Eigenvalues against a parameter, as in Meijaard et al. (2007), Fig. 3 (the bicycle's
//! eigenvalues against forward speed): the real parts as dots and the imaginary parts as
//! smaller dots, in one panel, with the stable ranges shaded. SVG or PNG by extension.

use super::error::{VizError, write_all, write_atomically};
use super::plot::{SUPERSAMPLE, TAB10, check_size, downsample, encode_png, extension};
use super::register_fonts;
use nalgebra::Complex;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// A parameter sweep to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPlot<'a> {
    /// The parameter's name (the x label).
    pub parameter: &'a str,
    /// Parameter values.
    pub values: &'a [f64],
    /// Eigenvalues at each value.
    pub eigenvalues: &'a [Vec<Complex<f64>>],
    /// Stable ranges `[from, to]`, shaded.
    pub stable: &'a [(f64, f64)],
    /// Title.
    pub title: &'a str,
}

/// Writes the plot to `path` (`.svg` or `.png`, 900 × 600), atomically.
pub fn write_sweep_plot(path: impl AsRef<Path>, plot: &SweepPlot<'_>) -> Result<(), VizError> {
    let path = path.as_ref();
    let (w, h) = (900u32, 600u32);
    check_size(w, h)?;
    match extension(path).as_deref() {
        Some("svg") => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
                draw(&root, plot, 1).map_err(|e| e.at(path))?;
                root.present()
                    .map_err(VizError::draw)
                    .map_err(|e| e.at(path))?;
            }
            write_atomically(path, |f| write_all(f, svg.as_bytes()))
        }
        Some("png") => {
            let (sw, sh) = (w * SUPERSAMPLE, h * SUPERSAMPLE);
            let mut buf = vec![255u8; 3 * sw as usize * sh as usize];
            {
                let root = BitMapBackend::with_buffer(&mut buf, (sw, sh)).into_drawing_area();
                draw(&root, plot, SUPERSAMPLE).map_err(|e| e.at(path))?;
                root.present()
                    .map_err(VizError::draw)
                    .map_err(|e| e.at(path))?;
            }
            let rgb = downsample(&buf, w, h, SUPERSAMPLE);
            write_atomically(path, |f| encode_png(f, &rgb, w, h))
        }
        _ => Err(VizError::Format {
            path: path.to_path_buf(),
            expected: ".svg or .png",
        }),
    }
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    plot: &SweepPlot<'_>,
    k: u32,
) -> Result<(), VizError> {
    register_fonts();
    root.fill(&WHITE).map_err(VizError::draw)?;
    let (x_lo, x_hi) = match (plot.values.first(), plot.values.last()) {
        (Some(&a), Some(&b)) if b > a => (a, b),
        (Some(&a), _) => (a - 1.0, a + 1.0),
        _ => (0.0, 1.0),
    };
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for z in plot.eigenvalues.iter().flatten() {
        for v in [z.re, z.im] {
            if v.is_finite() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
    }
    if lo.partial_cmp(&hi) != Some(std::cmp::Ordering::Less) {
        (lo, hi) = (-1.0, 1.0);
    }
    // Clip very fast modes so that the slow ones stay readable (Meijaard's −10..10).
    let (lo, hi) = (lo.max(-10.0), hi.min(10.0));
    let pad = 0.05 * (hi - lo);
    let ks = k as i32;
    let mut chart = ChartBuilder::on(root)
        .caption(plot.title, ("sans-serif", 20 * ks))
        .margin(10 * ks)
        .x_label_area_size(40 * ks)
        .y_label_area_size(60 * ks)
        .build_cartesian_2d(x_lo..x_hi, (lo - pad)..(hi + pad))
        .map_err(VizError::draw)?;
    for &(a, b) in plot.stable {
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(a, lo - pad), (b, hi + pad)],
                RGBColor(0xe8, 0xf4, 0xe8).filled(),
            )))
            .map_err(VizError::draw)?;
    }
    chart
        .configure_mesh()
        .x_desc(plot.parameter)
        .y_desc("eigenvalue (1/s)")
        .label_style(("sans-serif", 14 * ks))
        .draw()
        .map_err(VizError::draw)?;
    let re = TAB10[0];
    let im = TAB10[1];
    let pts = |f: fn(&Complex<f64>) -> f64| {
        plot.values
            .iter()
            .zip(plot.eigenvalues)
            .flat_map(move |(&v, zs)| zs.iter().map(move |z| (v, f(z))))
            .filter(move |&(_, y)| y.is_finite() && y >= lo - pad && y <= hi + pad)
    };
    chart
        .draw_series(pts(|z| z.re).map(|p| Circle::new(p, 2 * ks, re.filled())))
        .map_err(VizError::draw)?
        .label("real part")
        .legend(move |(x, y)| Circle::new((x, y), 3 * ks, re.filled()));
    chart
        .draw_series(
            pts(|z| z.im)
                .filter(|&(_, y)| y != 0.0)
                .map(|p| Circle::new(p, ks, im.filled())),
        )
        .map_err(VizError::draw)?
        .label("imaginary part")
        .legend(move |(x, y)| Circle::new((x, y), 3 * ks, im.filled()));
    chart
        .configure_series_labels()
        .label_font(("sans-serif", 14 * ks))
        .border_style(BLACK)
        .background_style(WHITE.mix(0.8))
        .draw()
        .map_err(VizError::draw)?;
    Ok(())
}
