//! GIF encoding of rendered frames: a fixed palette, a cached nearest-colour lookup, delta
//! frames, and LZW compression ([`lzw`](super::lzw)) on up to two threads with deterministic
//! bytes.
//!
//! Colours are mapped to one fixed global palette (greys, the drawing colours blended with
//! white and black, a colour cube), through a lookup table over the top 6 bits of each channel,
//! filled on first use with the palette entry nearest to the cell's centre. After the first
//! frame only the changed rectangle is stored, unchanged pixels transparent.
//!
//! Determinism: a frame's bytes depend only on its own pixels and the previous frame's, both
//! rendered independently of which thread draws them, so the file is the same for any
//! number of threads. Each thread takes a contiguous run of frames and first renders the
//! frame before its run, to diff against.

use super::VizError;
use super::lzw::Lzw;
use super::raster::{Canvas, Rect, Rgb};
use std::io::Write;
use std::sync::mpsc;

/// Palette index of pixels that a delta frame leaves as they were.
const TRANSPARENT: u8 = 255;

/// Most threads used for encoding.
const MAX_THREADS: usize = 2;

/// Draws frame `k` onto a canvas that shows the background.
pub(crate) type DrawFrame<'a> = dyn Fn(usize, &mut Canvas) -> Result<(), VizError> + Sync + 'a;

/// What to encode: size, static background, per-frame delays and the drawing of each frame.
pub(crate) struct Frames<'a> {
    pub width: u16,
    pub height: u16,
    /// RGB background, `3 · width · height` bytes.
    pub background: &'a [u8],
    /// Delay of each frame, hundredths of a second.
    pub delays: Vec<u16>,
    /// The palette's colours beyond greys and the cube (shapes, edges).
    pub colours: &'a [Rgb],
    /// Shaded shape colours: each gets a ramp of its shades, as many as the palette holds.
    pub shades: &'a [Rgb],
    pub draw: &'a DrawFrame<'a>,
}

/// Writes `frames` as one looping GIF into `w`, calling `progress(done, total)` after each
/// frame is compressed.
pub(crate) fn write_frames(
    w: &mut impl Write,
    frames: &Frames<'_>,
    progress: impl FnMut(usize, usize),
) -> Result<(), VizError> {
    let threads = std::thread::available_parallelism()
        .map_or(1, |p| p.get())
        .clamp(1, MAX_THREADS);
    write_frames_on(w, frames, threads, progress)
}

/// [`write_frames`] on `threads` threads (fewer for short animations).
fn write_frames_on(
    w: &mut impl Write,
    frames: &Frames<'_>,
    threads: usize,
    mut progress: impl FnMut(usize, usize),
) -> Result<(), VizError> {
    let palette = palette(frames.colours, frames.shades);
    let n = frames.delays.len();
    let bg_idx = Quantizer::new(&palette).indices(frames.background);
    let threads = threads.clamp(1, n.div_ceil(8).max(1));
    let mut encoded: Vec<Option<gif::Frame<'static>>> = (0..n).map(|_| None).collect();
    let mut first_error = None;
    std::thread::scope(|s| {
        let (tx, rx) = mpsc::channel();
        for t in 0..threads {
            let run = (t * n / threads)..((t + 1) * n / threads);
            let (tx, palette, bg_idx) = (tx.clone(), &palette, &bg_idx);
            s.spawn(move || {
                let r = encode_run(frames, palette, bg_idx, run, &|k, f| {
                    let _ = tx.send(Ok((k, f)));
                });
                if let Err(e) = r {
                    let _ = tx.send(Err(e));
                }
            });
        }
        drop(tx);
        let mut done = 0;
        for msg in rx {
            match msg {
                Ok((k, f)) => {
                    encoded[k] = Some(f);
                    done += 1;
                    progress(done, n);
                }
                Err(e) => {
                    first_error.get_or_insert(e);
                }
            }
        }
    });
    if let Some(e) = first_error {
        return Err(e);
    }
    let mut enc =
        gif::Encoder::new(w, frames.width, frames.height, &palette.concat()).map_err(gif_err)?;
    enc.set_repeat(gif::Repeat::Infinite).map_err(gif_err)?;
    for f in encoded.into_iter().flatten() {
        enc.write_lzw_pre_encoded_frame(&f).map_err(gif_err)?;
    }
    enc.into_inner().map(drop).map_err(super::error::io_err)
}

/// Renders, quantizes, diffs and compresses the frames `run`, handing each to `emit`.
fn encode_run(
    frames: &Frames<'_>,
    palette: &[Rgb],
    bg_idx: &[u8],
    run: std::ops::Range<usize>,
    emit: &dyn Fn(usize, gif::Frame<'static>),
) -> Result<(), VizError> {
    let (w, h) = (frames.width as usize, frames.height as usize);
    let mut canvas = Canvas::new(frames.background, w, h);
    let mut quant = Quantizer::new(palette);
    let mut cur = bg_idx.to_vec();
    let mut prev = bg_idx.to_vec();
    let mut prev_rect = Rect::EMPTY;
    let mut dict = Lzw::new();
    let mut spans = RowSpans::new(w, h);
    let copy = |dst: &mut [u8], src: &[u8], r: Rect| {
        if !r.is_empty() {
            for y in r.y0..r.y1 {
                let row = y * w + r.x0..y * w + r.x1;
                dst[row.clone()].copy_from_slice(&src[row]);
            }
        }
    };
    for k in run.start.saturating_sub(1)..run.end {
        canvas.restore(frames.background);
        (frames.draw)(k, &mut canvas)?;
        let rect = canvas.dirty;
        copy(&mut cur, bg_idx, prev_rect);
        // Only the shapes' own rectangles differ from the background inside `rect`.
        spans.map(&canvas.drawn, |a, b| {
            quant.map_into(&canvas.rgb[3 * a..3 * b], &mut cur[a..b]);
        });
        let changed = prev_rect.union(rect);
        if k >= run.start {
            let mut frame = if k == 0 {
                gif::Frame {
                    width: frames.width,
                    height: frames.height,
                    buffer: cur.clone().into(),
                    ..gif::Frame::default()
                }
            } else {
                delta_frame(&prev, &cur, w, changed)
            };
            frame.delay = frames.delays[k];
            frame.dispose = gif::DisposalMethod::Keep;
            let mut lzw = Vec::with_capacity(frame.buffer.len() / 4);
            dict.encode(&frame.buffer, 8, &mut lzw);
            frame.buffer = lzw.into();
            emit(k, frame);
        }
        copy(&mut prev, &cur, changed);
        prev_rect = rect;
    }
    Ok(())
}

/// The pixels of a frame's drawn rectangles, row by row, each pixel once: a mesh is drawn
/// as many small triangles whose rectangles overlap, so mapping every rectangle would
/// quantize most pixels several times. Each row is mapped from its leftmost to its
/// rightmost drawn pixel; the undrawn pixels between are the background, whose indices
/// the quantizer gives as `bg_idx` has them, so the frame is the same.
struct RowSpans {
    w: usize,
    rows: Vec<(usize, usize)>,
}

impl RowSpans {
    const NONE: (usize, usize) = (usize::MAX, 0);

    fn new(w: usize, h: usize) -> Self {
        RowSpans {
            w,
            rows: vec![Self::NONE; h],
        }
    }

    /// Calls `f(a, b)` for each row's range `a..b` (indices into the frame) from its
    /// first to its last pixel in `rects`, rows top to bottom.
    fn map(&mut self, rects: &[Rect], mut f: impl FnMut(usize, usize)) {
        let (mut y0, mut y1) = (usize::MAX, 0);
        for r in rects.iter().filter(|r| !r.is_empty()) {
            for row in &mut self.rows[r.y0..r.y1] {
                *row = (row.0.min(r.x0), row.1.max(r.x1));
            }
            (y0, y1) = (y0.min(r.y0), y1.max(r.y1));
        }
        for y in y0..y1 {
            let (a, b) = std::mem::replace(&mut self.rows[y], Self::NONE);
            if a < b {
                f(y * self.w + a, y * self.w + b);
            }
        }
    }
}

/// The part of `next` that differs from `prev` (palette indices, rows of `w`), searched
/// within `within` (outside it the two are equal): the bounding box of the changed pixels,
/// unchanged pixels inside it transparent. An unchanged frame becomes one transparent pixel,
/// so every frame keeps its delay.
fn delta_frame(prev: &[u8], next: &[u8], w: usize, within: Rect) -> gif::Frame<'static> {
    let (mut x0, mut x1, mut y0, mut y1) = (usize::MAX, 0, usize::MAX, 0);
    if !within.is_empty() {
        for y in within.y0..within.y1 {
            let row = y * w + within.x0..y * w + within.x1;
            let (a, b) = (&prev[row.clone()], &next[row]);
            if a == b {
                continue;
            }
            let first = a.iter().zip(b).position(|(p, q)| p != q).unwrap_or(0);
            let last = a.len()
                - 1
                - a.iter()
                    .rev()
                    .zip(b.iter().rev())
                    .position(|(p, q)| p != q)
                    .unwrap_or(0);
            x0 = x0.min(within.x0 + first);
            x1 = x1.max(within.x0 + last);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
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
        let row = y * w + x0..y * w + x1 + 1;
        let (a, b) = (&prev[row.clone()], &next[row]);
        buffer.extend(
            a.iter()
                .zip(b)
                .map(|(&p, &q)| if p == q { TRANSPARENT } else { q }),
        );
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

/// The fixed global palette: 33 greys; each of `colours` blended with white (9 steps) and
/// with black (3 steps); a 5 × 5 × 5 colour cube; for each of `shades` while room is left,
/// its shades (`render::SHADE_STEPS`, ambient to full light); white padding; the last
/// entry reserved for transparent pixels.
fn palette(colours: &[Rgb], shades: &[Rgb]) -> Vec<Rgb> {
    let mut out: Vec<Rgb> = Vec::with_capacity(256);
    for i in 0..=32u32 {
        let v = (i * 255 / 32) as u8;
        out.push([v, v, v]);
    }
    for c in colours {
        for i in 1..=9u32 {
            out.push(c.map(|a| (255 - (255 - a as u32) * i / 9) as u8));
        }
        for i in 1..=3u32 {
            out.push(c.map(|a| (a as u32 * (4 - i) / 4) as u8));
        }
    }
    for r in 0..5u32 {
        for g in 0..5u32 {
            for b in 0..5u32 {
                out.push([r, g, b].map(|v| (v * 255 / 4) as u8));
            }
        }
    }
    use super::render::SHADE_STEPS;
    for &c in shades {
        if out.len() + SHADE_STEPS > TRANSPARENT as usize {
            break;
        }
        for i in 0..SHADE_STEPS {
            let n_dot_l = i as f64 / (SHADE_STEPS - 1) as f64;
            out.push(super::render::shade(c, n_dot_l));
        }
    }
    out.truncate(TRANSPARENT as usize);
    while out.len() < 256 {
        out.push([255, 255, 255]);
    }
    out
}

/// Maps RGB pixels to palette indices through a table over 6 bits per channel, each cell
/// filled on first use with the entry nearest its centre (so results never depend on which
/// pixels were seen first).
struct Quantizer<'a> {
    palette: &'a [Rgb],
    table: Vec<u8>,
}

impl<'a> Quantizer<'a> {
    fn new(palette: &'a [Rgb]) -> Self {
        Quantizer {
            palette,
            table: vec![TRANSPARENT; 1 << 18],
        }
    }

    /// The nearest entry (not the transparent one), weighted like human sensitivity: green
    /// counts most.
    fn nearest(&self, c: Rgb) -> u8 {
        let mut best = (u32::MAX, 0u8);
        for (i, p) in self.palette[..TRANSPARENT as usize].iter().enumerate() {
            let d = |a: u8, b: u8| (a as i32 - b as i32).pow(2) as u32;
            let dist = 3 * d(p[0], c[0]) + 4 * d(p[1], c[1]) + 2 * d(p[2], c[2]);
            if dist < best.0 {
                best = (dist, i as u8);
            }
        }
        best.1
    }

    fn map_into(&mut self, rgb: &[u8], out: &mut [u8]) {
        // Runs of one colour are common (background, flat shapes): the last pixel's answer
        // serves the next when it is the same colour.
        let mut last: Option<([u8; 3], u8)> = None;
        for (px, o) in rgb.chunks_exact(3).zip(out) {
            let c = [px[0], px[1], px[2]];
            if let Some((lc, li)) = last
                && lc == c
            {
                *o = li;
                continue;
            }
            let key =
                ((c[0] as usize >> 2) << 12) | ((c[1] as usize >> 2) << 6) | (c[2] as usize >> 2);
            let mut i = self.table[key];
            if i == TRANSPARENT {
                i = self.nearest(c.map(|v| (v & !3) | 2));
                self.table[key] = i;
            }
            last = Some((c, i));
            *o = i;
        }
    }

    fn indices(&mut self, rgb: &[u8]) -> Vec<u8> {
        let mut out = vec![0; rgb.len() / 3];
        self.map_into(rgb, &mut out);
        out
    }
}

fn gif_err(e: gif::EncodingError) -> VizError {
    match e {
        gif::EncodingError::Io(source) => super::error::io_err(source),
        other => VizError::draw(other),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Proves the bytes do not depend on the number of threads (each thread re-renders the
    /// frame before its run), and that progress reaches every frame: a disc moving across a
    /// grey background over 40 frames, on 1, 2 and 3 threads.
    #[test]
    fn bytes_are_the_same_on_any_number_of_threads() {
        let (w, h) = (64u16, 48u16);
        let background = vec![200u8; 3 * w as usize * h as usize];
        let draw = |k: usize, c: &mut Canvas| {
            c.disc(
                4.0 + k as f64,
                20.0 + 0.3 * k as f64,
                5.5,
                [0xd6, 0x27, 0x28],
            );
            Ok(())
        };
        let frames = Frames {
            width: w,
            height: h,
            background: &background,
            delays: vec![3; 40],
            colours: &[[0xd6, 0x27, 0x28]],
            shades: &[],
            draw: &draw,
        };
        let encode = |threads| {
            let (mut out, mut last) = (Vec::new(), 0);
            write_frames_on(&mut out, &frames, threads, |done, n| {
                assert_eq!(n, 40);
                last = done;
            })
            .unwrap();
            assert_eq!(last, 40);
            out
        };
        let one = encode(1);
        assert_eq!(one, encode(2));
        assert_eq!(one, encode(3));
        // Every frame but the first is a small delta: far less than 40 whole frames.
        assert!(one.len() < 40 * 64 * 48 / 10, "{} bytes", one.len());
    }
}
