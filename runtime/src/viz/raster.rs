//! A small antialiased rasterizer for the animation's moving shapes, drawn straight into an
//! RGB canvas at output resolution (no supersampling).
//!
//! Each shape has a coverage `a ∈ [0, 1]` per pixel from the signed distance `d` of the pixel's
//! centre to the shape's edge (positive inside): `a = clamp(d + 1/2, 0, 1)`, a one-pixel ramp
//! that gives the same smoothness as 2 × 2 supersampling. A pixel becomes
//! `round((1 − a)·old + a·colour)`. Every shape grows the canvas's dirty rectangle, so that a
//! frame is restored, quantized and compared only where something was drawn.

/// `⌊x⌋`, inlined: the target's baseline has no rounding instruction, so `f64::floor` is a
/// library call, and the rasterizer takes two per triangle row and edge. Below `2^52` in
/// magnitude the conversion to `i64` truncates toward zero exactly, and one step down corrects
/// negative non-integers; from `2^52` on every `f64` is an integer (and NaN and the infinities
/// are their own floor). Equal to `f64::floor` for every input except that `-0.0` may become
/// `+0.0`, which no caller can tell apart (they clamp and convert to integers).
#[inline(always)]
fn floor(x: f64) -> f64 {
    if x.abs() < 4_503_599_627_370_496.0 {
        let t = x as i64 as f64;
        if t > x { t - 1.0 } else { t }
    } else {
        x
    }
}

/// `⌈x⌉ = −⌊−x⌋`, inlined like [`floor`].
#[inline(always)]
fn ceil(x: f64) -> f64 {
    -floor(-x)
}

/// An RGB colour.
pub(crate) type Rgb = [u8; 3];

/// An RGB canvas with a background to restore and a dirty rectangle.
pub(crate) struct Canvas {
    pub width: usize,
    pub height: usize,
    /// Pixels, `3 · width · height` bytes, row-major.
    pub rgb: Vec<u8>,
    /// The pixel rectangle `[x0, x1) × [y0, y1)` drawn since the last [`Canvas::restore`].
    pub dirty: Rect,
    /// The rectangle of every shape drawn since then (their union is `dirty`).
    pub drawn: Vec<Rect>,
}

/// A pixel rectangle `[x0, x1) × [y0, y1)`; empty when `x0 >= x1` or `y0 >= y1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Rect {
    pub x0: usize,
    pub y0: usize,
    pub x1: usize,
    pub y1: usize,
}

impl Rect {
    pub(super) const EMPTY: Rect = Rect {
        x0: usize::MAX,
        y0: usize::MAX,
        x1: 0,
        y1: 0,
    };

    pub(super) fn is_empty(&self) -> bool {
        self.x0 >= self.x1 || self.y0 >= self.y1
    }

    /// The smallest rectangle holding both.
    pub(super) fn union(self, o: Rect) -> Rect {
        if self.is_empty() {
            return o;
        }
        if o.is_empty() {
            return self;
        }
        Rect {
            x0: self.x0.min(o.x0),
            y0: self.y0.min(o.y0),
            x1: self.x1.max(o.x1),
            y1: self.y1.max(o.y1),
        }
    }
}

impl Canvas {
    /// A canvas showing `background` (`3 · width · height` bytes).
    pub(super) fn new(background: &[u8], width: usize, height: usize) -> Canvas {
        Canvas {
            width,
            height,
            rgb: background.to_vec(),
            dirty: Rect::EMPTY,
            drawn: Vec::new(),
        }
    }

    /// Copies the dirty rectangle back from `background` and empties it.
    pub(super) fn restore(&mut self, background: &[u8]) {
        let r = self.dirty;
        if !r.is_empty() {
            for y in r.y0..r.y1 {
                let row = 3 * (y * self.width + r.x0)..3 * (y * self.width + r.x1);
                self.rgb[row.clone()].copy_from_slice(&background[row]);
            }
        }
        self.dirty = Rect::EMPTY;
        self.drawn.clear();
    }

    /// The pixel rectangle covering `[x0, x1] × [y0, y1]` (continuous coordinates, pixel
    /// `(i, j)` spans `[i, i + 1) × [j, j + 1)`), clipped to the canvas, marked dirty.
    fn region(&mut self, x0: f64, y0: f64, x1: f64, y1: f64) -> Rect {
        let clip = |v: f64, n: usize| v.clamp(0.0, n as f64) as usize;
        let r = Rect {
            x0: clip(floor(x0), self.width),
            y0: clip(floor(y0), self.height),
            x1: clip(ceil(x1) + 1.0, self.width),
            y1: clip(ceil(y1) + 1.0, self.height),
        };
        if !r.is_empty() {
            self.dirty = self.dirty.union(r);
            self.drawn.push(r);
        }
        r
    }

    /// Blends `c` into pixel `(x, y)` with coverage `a`.
    fn blend(&mut self, x: usize, y: usize, c: Rgb, a: f64) {
        if a <= 0.0 {
            return;
        }
        let i = 3 * (y * self.width + x);
        let a = a.min(1.0);
        for (px, &ck) in self.rgb[i..i + 3].iter_mut().zip(&c) {
            let old = *px as f64;
            *px = (old + a * (ck as f64 - old) + 0.5) as u8;
        }
    }

    /// Fills the shape whose signed distance (pixels, positive inside) at a pixel centre is
    /// `sd(px, py)`, within `[x0, x1] × [y0, y1]`.
    fn fill_sdf(&mut self, bbox: [f64; 4], c: Rgb, sd: impl Fn(f64, f64) -> f64) {
        let r = self.region(bbox[0], bbox[1], bbox[2], bbox[3]);
        for y in r.y0..r.y1 {
            let py = y as f64 + 0.5;
            for x in r.x0..r.x1 {
                let a = sd(x as f64 + 0.5, py) + 0.5;
                self.blend(x, y, c, a);
            }
        }
    }

    /// A filled disc of radius `r` about `(cx, cy)`.
    pub(super) fn disc(&mut self, cx: f64, cy: f64, r: f64, c: Rgb) {
        let bbox = [cx - r - 1.0, cy - r - 1.0, cx + r + 1.0, cy + r + 1.0];
        self.fill_sdf(bbox, c, |x, y| {
            r - ((x - cx).powi(2) + (y - cy).powi(2)).sqrt()
        });
    }

    /// A circle line of width `w` whose outer edge has radius `r`.
    pub(super) fn ring(&mut self, cx: f64, cy: f64, r: f64, w: f64, c: Rgb) {
        let bbox = [cx - r - 1.0, cy - r - 1.0, cx + r + 1.0, cy + r + 1.0];
        let mid = r - 0.5 * w;
        self.fill_sdf(bbox, c, |x, y| {
            0.5 * w - (((x - cx).powi(2) + (y - cy).powi(2)).sqrt() - mid).abs()
        });
    }

    /// A line of width `w` from `a` to `b` with round ends.
    pub(super) fn segment(&mut self, a: [f64; 2], b: [f64; 2], w: f64, c: Rgb) {
        let h = 0.5 * w;
        let bbox = [
            a[0].min(b[0]) - h - 1.0,
            a[1].min(b[1]) - h - 1.0,
            a[0].max(b[0]) + h + 1.0,
            a[1].max(b[1]) + h + 1.0,
        ];
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len2 = dx * dx + dy * dy;
        self.fill_sdf(bbox, c, |x, y| {
            let (px, py) = (x - a[0], y - a[1]);
            let s = if len2 > 0.0 {
                ((px * dx + py * dy) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            h - ((px - s * dx).powi(2) + (py - s * dy).powi(2)).sqrt()
        });
    }

    /// A filled triangle: every pixel whose centre is inside (or on the left/top edges, so
    /// that triangles sharing an edge neither overlap nor leave a gap). No antialiasing:
    /// meshes are drawn as many small triangles, whose blended edges would show seams.
    pub(super) fn triangle(&mut self, p: [[f64; 2]; 3], c: Rgb) {
        let [a, b, d] = p;
        let area = (b[0] - a[0]) * (d[1] - a[1]) - (b[1] - a[1]) * (d[0] - a[0]);
        if area.abs() < 1e-12 || !area.is_finite() {
            return;
        }
        // Counter-clockwise in pixel coordinates (y down) after this.
        let (b, d) = if area < 0.0 { (d, b) } else { (b, d) };
        let xs = [a[0], b[0], d[0]];
        let ys = [a[1], b[1], d[1]];
        let lo = |v: [f64; 3]| v[0].min(v[1]).min(v[2]);
        let hi = |v: [f64; 3]| v[0].max(v[1]).max(v[2]);
        let r = self.region(lo(xs) - 0.5, lo(ys) - 0.5, hi(xs) - 0.5, hi(ys) - 0.5);
        // Top-left rule: an edge owns its pixels when it is a top or a left edge.
        let owns = |p: [f64; 2], q: [f64; 2]| {
            let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
            dy > 0.0 || (dy == 0.0 && dx < 0.0)
        };
        let edges = [(a, b), (b, d), (d, a)];
        let own = edges.map(|(p, q)| owns(p, q));
        // Row by row, the span of pixel centres inside all three edges: the edge function
        // `e(x) = dx (y − p_y) − dy (x − p_x)` is linear in x, positive inside.
        for y in r.y0..r.y1 {
            let py = y as f64 + 0.5;
            let (mut lo, mut hi) = (r.x0 as i64, r.x1 as i64 - 1);
            for (&(p, q), &o) in edges.iter().zip(&own) {
                let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
                let k = dx * (py - p[1]) + dy * p[0];
                if dy == 0.0 {
                    if !(k > 0.0 || (k == 0.0 && o)) {
                        hi = lo - 1;
                    }
                    continue;
                }
                // Pixel i's centre is i + 1/2; the edge passes through x = c / dy.
                let xb = k / dy - 0.5;
                if dy > 0.0 {
                    let last = if o { floor(xb) } else { ceil(xb) - 1.0 };
                    hi = hi.min(last.max(-1.0).min(i64::MAX as f64 / 2.0) as i64);
                } else {
                    let first = if o { ceil(xb) } else { floor(xb) + 1.0 };
                    lo = lo.max(first.min(i64::MAX as f64 / 2.0).max(-1.0) as i64);
                }
            }
            if lo > hi {
                continue;
            }
            let row = 3 * y * self.width;
            for x in lo as usize..=hi as usize {
                self.rgb[row + 3 * x..row + 3 * x + 3].copy_from_slice(&c);
            }
        }
    }

    /// A filled axis-aligned rectangle `[x0, x1] × [y0, y1]`, coverage by area.
    pub(super) fn rect(&mut self, x0: f64, y0: f64, x1: f64, y1: f64, c: Rgb) {
        let r = self.region(x0, y0, x1, y1);
        let overlap = |lo: f64, hi: f64, i: usize| {
            let (p0, p1) = (i as f64, i as f64 + 1.0);
            (hi.min(p1) - lo.max(p0)).max(0.0)
        };
        for y in r.y0..r.y1 {
            let ay = overlap(y0, y1, y);
            if ay <= 0.0 {
                continue;
            }
            for x in r.x0..r.x1 {
                self.blend(x, y, c, ay * overlap(x0, x1, x));
            }
        }
    }

    /// The outline of `[x0, x1] × [y0, y1]`, a line of width `w` centred on the edge.
    pub(super) fn rect_outline(&mut self, x0: f64, y0: f64, x1: f64, y1: f64, w: f64, c: Rgb) {
        let h = 0.5 * w;
        self.rect(x0 - h, y0 - h, x1 + h, y0 + h, c);
        self.rect(x0 - h, y1 - h, x1 + h, y1 + h, c);
        self.rect(x0 - h, y0 + h, x0 + h, y1 - h, c);
        self.rect(x1 - h, y0 + h, x1 + h, y1 - h, c);
    }

    /// Blends `c` through a coverage mask (`mw × mh` bytes, 255 = full) placed at `(x, y)`.
    pub(super) fn mask(&mut self, x: usize, y: usize, mask: &[u8], mw: usize, c: Rgb) {
        let mh = mask.len() / mw.max(1);
        let r = self.region(
            x as f64,
            y as f64,
            (x + mw) as f64 - 1.0,
            (y + mh) as f64 - 1.0,
        );
        for py in r.y0..r.y1 {
            for px in r.x0..r.x1 {
                let m = mask[(py - y) * mw + (px - x)];
                if m > 0 {
                    self.blend(px, py, c, m as f64 / 255.0);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{ceil, floor};

    /// The inlined `floor` and `ceil` equal the library's on integers, halves, values next to
    /// integers, the `2^52` boundary, huge values, infinities and NaN (zero's sign aside).
    #[test]
    fn inlined_floor_and_ceil_equal_the_library_ones() {
        let big = 4_503_599_627_370_496.0_f64;
        let mut xs = vec![
            0.0,
            0.5,
            1.0,
            1.5,
            2.0 - f64::EPSILON,
            1e-300,
            123.456,
            7e15,
        ];
        xs.extend([
            big,
            big - 0.5,
            big + 1.0,
            2.0 * big,
            f64::MAX,
            f64::INFINITY,
        ]);
        xs.extend([
            f64::MIN_POSITIVE,
            0.999_999_999_999_999_9,
            1.0 + f64::EPSILON,
        ]);
        for &x in &xs.clone() {
            xs.push(-x);
        }
        for x in xs {
            assert_eq!(floor(x), x.floor(), "floor({x})");
            assert_eq!(ceil(x), x.ceil(), "ceil({x})");
        }
        assert!(floor(f64::NAN).is_nan() && ceil(f64::NAN).is_nan());
    }
}
