//! Pixel-level drawing into a row-major `H × W × 3` RGB buffer.
//!
//! Shapes are first rasterised into a coverage [`Mask`] (one `f32` in `[0, 1]` per pixel, anti-aliased)
//! and then composited onto the [`Canvas`] in one colour, so that a polyline's overlapping segments
//! do not darken its joints and a translucent fill is blended once. Strokes are unions of capsules
//! (coverage `clamp(w/2 + ½ − d, 0, 1)` at distance `d` from the centre line, which gives round joins
//! and caps); polygons are filled by even-odd scanlines with 4 sub-rows per pixel and exact
//! horizontal coverage; circles are drawn from their distance field, so any radius is exact.
//! Work is clipped to the image first: an element far off-screen costs next to nothing.

use super::config::Rgb;

/// Sub-scanlines per pixel row in polygon fills.
const SUB_ROWS: usize = 4;
/// Polyline vertices closer than this to the previous drawn one are skipped `[px]`.
const MIN_STEP_PX: f64 = 0.3;

/// A continuous pixel position `[x, y]`.
pub(super) type Px = [f64; 2];

/// The output image.
pub(super) struct Canvas<'b> {
    w: usize,
    h: usize,
    px: &'b mut [u8],
}

impl<'b> Canvas<'b> {
    /// `px.len()` must be `w · h · 3` (checked by the caller).
    pub(super) fn new(w: usize, h: usize, px: &'b mut [u8]) -> Canvas<'b> {
        debug_assert_eq!(px.len(), w * h * 3);
        Canvas { w, h, px }
    }

    pub(super) fn width(&self) -> usize {
        self.w
    }

    pub(super) fn height(&self) -> usize {
        self.h
    }

    pub(super) fn clear(&mut self, c: Rgb) {
        for p in self.px.chunks_exact_mut(3) {
            p.copy_from_slice(&c);
        }
    }

    /// Fills the pixels `[x0, x1) × [y0, y1)`, clipped to the image.
    pub(super) fn fill_rect(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, c: Rgb) {
        let (x0, x1) = (
            x0.clamp(0, self.w as i64) as usize,
            x1.clamp(0, self.w as i64) as usize,
        );
        let (y0, y1) = (
            y0.clamp(0, self.h as i64) as usize,
            y1.clamp(0, self.h as i64) as usize,
        );
        for y in y0..y1 {
            let row = &mut self.px[(y * self.w + x0) * 3..(y * self.w + x1.max(x0)) * 3];
            for p in row.chunks_exact_mut(3) {
                p.copy_from_slice(&c);
            }
        }
    }
}

/// Anti-aliased coverage of the shape being drawn, with the dirty span of each row so that
/// compositing and clearing touch only what was drawn.
pub(super) struct Mask {
    w: usize,
    h: usize,
    cov: Vec<f32>,
    /// Per row, the dirty columns `[lo, hi)`; `lo ≥ hi` when the row is clean.
    lo: Vec<u32>,
    hi: Vec<u32>,
    /// Dirty rows `[y0, y1)`.
    y0: usize,
    y1: usize,
}

impl Mask {
    pub(super) fn new(w: usize, h: usize) -> Mask {
        Mask {
            w,
            h,
            cov: vec![0.0; w * h],
            lo: vec![u32::MAX; h],
            hi: vec![0; h],
            y0: h,
            y1: 0,
        }
    }

    #[inline]
    fn mark(&mut self, y: usize, x0: usize, x1: usize) {
        self.lo[y] = self.lo[y].min(x0 as u32);
        self.hi[y] = self.hi[y].max(x1 as u32);
        self.y0 = self.y0.min(y);
        self.y1 = self.y1.max(y + 1);
    }

    /// Blends `colour` with opacity `alpha · coverage` into every dirty pixel, then clears the mask.
    pub(super) fn composite(&mut self, canvas: &mut Canvas, colour: Rgb, alpha: f64) {
        let a = alpha.clamp(0.0, 1.0) as f32;
        let c = colour.map(|v| v as f32);
        for y in self.y0..self.y1 {
            let (lo, hi) = (self.lo[y] as usize, (self.hi[y] as usize).min(self.w));
            if lo >= hi {
                continue;
            }
            let cov = &mut self.cov[y * self.w + lo..y * self.w + hi];
            let row = &mut canvas.px[(y * self.w + lo) * 3..(y * self.w + hi) * 3];
            for (k, p) in cov.iter_mut().zip(row.chunks_exact_mut(3)) {
                let t = k.min(1.0) * a;
                *k = 0.0;
                if t > 0.0 {
                    for ch in 0..3 {
                        let d = p[ch] as f32;
                        p[ch] = (d + (c[ch] - d) * t + 0.5) as u8;
                    }
                }
            }
            self.lo[y] = u32::MAX;
            self.hi[y] = 0;
        }
        self.y0 = self.h;
        self.y1 = 0;
    }

    /// Strokes the segment `a → b` with width `2·hw` `[px]` (round caps).
    pub(super) fn segment(&mut self, a: Px, b: Px, hw: f64) {
        let reach = hw + 1.0;
        let Some((a, b)) = clip_segment(
            a,
            b,
            -reach,
            -reach,
            self.w as f64 + reach,
            self.h as f64 + reach,
        ) else {
            return;
        };
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len2 = dx * dx + dy * dy;
        let inv = if len2 > 1e-18 { 1.0 / len2 } else { 0.0 };
        let y_lo = (a[1].min(b[1]) - reach).floor().max(0.0) as usize;
        let y_hi = ((a[1].max(b[1]) + reach).ceil().max(0.0) as usize).min(self.h);
        for y in y_lo..y_hi {
            let yc = y as f64 + 0.5;
            // The part of the segment within `reach` of this row, as a parameter interval.
            let (t0, t1) = if dy.abs() < 1e-12 {
                if (a[1] - yc).abs() > reach {
                    continue;
                }
                (0.0, 1.0)
            } else {
                let (u, v) = ((yc - reach - a[1]) / dy, (yc + reach - a[1]) / dy);
                (u.min(v).max(0.0), u.max(v).min(1.0))
            };
            if t0 > t1 {
                continue;
            }
            let (xa, xb) = (a[0] + t0 * dx, a[0] + t1 * dx);
            let x_lo = (xa.min(xb) - reach).floor().max(0.0) as usize;
            let x_hi = ((xa.max(xb) + reach).ceil().max(0.0) as usize).min(self.w);
            if x_lo >= x_hi {
                continue;
            }
            self.mark(y, x_lo, x_hi);
            let row = &mut self.cov[y * self.w..(y + 1) * self.w];
            for (x, k) in row.iter_mut().enumerate().take(x_hi).skip(x_lo) {
                let (px, py) = (x as f64 + 0.5 - a[0], yc - a[1]);
                let t = ((px * dx + py * dy) * inv).clamp(0.0, 1.0);
                let (ex, ey) = (px - t * dx, py - t * dy);
                let c = (hw + 0.5 - (ex * ex + ey * ey).sqrt()).clamp(0.0, 1.0) as f32;
                if c > *k {
                    *k = c;
                }
            }
        }
    }

    /// Strokes a polyline; with `dash = Some([on, off])` `[px]`, dashed along its length (each dash,
    /// caps included, `on` long; gaps `off`).
    pub(super) fn polyline(
        &mut self,
        pts: impl IntoIterator<Item = Px>,
        hw: f64,
        dash: Option<[f64; 2]>,
    ) {
        let mut it = pts.into_iter().peekable();
        let Some(mut last) = it.next() else {
            return;
        };
        let mut phase = 0.0;
        let mut drew = false;
        while let Some(p) = it.next() {
            let is_last = it.peek().is_none();
            let d = (p[0] - last[0]).hypot(p[1] - last[1]);
            if d < MIN_STEP_PX && !is_last {
                continue;
            }
            match dash {
                None => self.segment(last, p, hw),
                Some(pattern) => self.dashed_segment(last, p, hw, pattern, &mut phase),
            }
            drew = true;
            last = p;
        }
        if !drew {
            self.segment(last, last, hw);
        }
    }

    /// One segment of a dashed line; `phase` `[px]` carries the pattern from segment to segment.
    fn dashed_segment(&mut self, a: Px, b: Px, hw: f64, [on, off]: [f64; 2], phase: &mut f64) {
        let period = on + off;
        let len = (b[0] - a[0]).hypot(b[1] - a[1]);
        let start = *phase;
        *phase = (start + len) % period;
        let reach = hw + 1.0;
        let Some((ca, cb)) = clip_segment(
            a,
            b,
            -reach,
            -reach,
            self.w as f64 + reach,
            self.h as f64 + reach,
        ) else {
            return;
        };
        if len <= 0.0 {
            return;
        }
        let at = |s: f64| {
            [
                a[0] + (b[0] - a[0]) * s / len,
                a[1] + (b[1] - a[1]) * s / len,
            ]
        };
        // Arc lengths of the visible part along the whole segment.
        let s0 = (ca[0] - a[0]).hypot(ca[1] - a[1]);
        let s1 = (cb[0] - a[0]).hypot(cb[1] - a[1]);
        // Walk the dashes that start at or before s1: dash k covers [k·period − start, … + on).
        let mut k = ((s0 + start) / period).floor();
        loop {
            let d0 = k * period - start;
            if d0 > s1 {
                break;
            }
            // Each dash is shortened by its round caps' reach so that it spans `on` px as drawn.
            let (u, v) = ((d0 + hw).max(s0), (d0 + on - hw).min(s1));
            if u < v {
                self.segment(at(u), at(v), hw);
            }
            k += 1.0;
        }
    }

    /// Fills the polygon `pts` (even-odd rule).
    pub(super) fn polygon(&mut self, pts: &[Px]) {
        if pts.len() < 3 {
            return;
        }
        let (mut y_min, mut y_max) = (f64::INFINITY, f64::NEG_INFINITY);
        for p in pts {
            y_min = y_min.min(p[1]);
            y_max = y_max.max(p[1]);
        }
        let y_lo = y_min.floor().max(0.0) as usize;
        let y_hi = (y_max.ceil().max(0.0) as usize).min(self.h);
        let wgt = 1.0 / SUB_ROWS as f32;
        let mut xs: Vec<f64> = Vec::with_capacity(pts.len());
        for y in y_lo..y_hi {
            let (mut row_lo, mut row_hi) = (self.w, 0);
            for sub in 0..SUB_ROWS {
                let sy = y as f64 + (sub as f64 + 0.5) / SUB_ROWS as f64;
                xs.clear();
                for (i, a) in pts.iter().enumerate() {
                    let b = pts[(i + 1) % pts.len()];
                    if (a[1] <= sy) != (b[1] <= sy) {
                        xs.push(a[0] + (sy - a[1]) * (b[0] - a[0]) / (b[1] - a[1]));
                    }
                }
                xs.sort_by(f64::total_cmp);
                for pair in xs.chunks_exact(2) {
                    let x0 = pair[0].clamp(0.0, self.w as f64);
                    let x1 = pair[1].clamp(0.0, self.w as f64);
                    if x1 <= x0 {
                        continue;
                    }
                    let (i0, i1) = (x0 as usize, (x1 as usize).min(self.w - 1));
                    let row = &mut self.cov[y * self.w..(y + 1) * self.w];
                    if i0 == i1 {
                        row[i0] += (x1 - x0) as f32 * wgt;
                    } else {
                        row[i0] += (i0 as f64 + 1.0 - x0) as f32 * wgt;
                        for k in &mut row[i0 + 1..i1] {
                            *k += wgt;
                        }
                        row[i1] += (x1 - i1 as f64) as f32 * wgt;
                    }
                    row_lo = row_lo.min(i0);
                    row_hi = row_hi.max(i1 + 1);
                }
            }
            if row_lo < row_hi {
                self.mark(y, row_lo, row_hi);
            }
        }
    }

    /// Strokes the circle of centre `c` and radius `r` `[px]`; dashed with `dash = Some([on, off])`
    /// (the pattern is stretched slightly so that a whole number of dashes closes the circle).
    pub(super) fn circle(&mut self, c: Px, r: f64, hw: f64, dash: Option<[f64; 2]>) {
        let reach = hw + 1.0;
        let (outer, inner) = (r + reach, (r - reach).max(0.0));
        let dashes = dash.map(|[on, off]| {
            let n = (std::f64::consts::TAU * r / (on + off)).round().max(1.0);
            (n, on / (on + off))
        });
        self.rows_of_disc(c, outer, |y, x0, x1, this| {
            let dy = y as f64 + 0.5 - c[1];
            // Pixels more than a pixel inside the inner circle are skipped: two column ranges.
            let (a1, b0) = if dy.abs() < inner {
                let hole = (inner * inner - dy * dy).sqrt() - 1.0;
                let a1 = (c[0] - hole).floor().clamp(x0 as f64, x1 as f64) as usize;
                let b0 = (c[0] + hole).ceil().clamp(a1 as f64, x1 as f64) as usize;
                (a1, b0)
            } else {
                (x1, x1)
            };
            let row = &mut this.cov[y * this.w..(y + 1) * this.w];
            for x in (x0..a1).chain(b0..x1) {
                let dx = x as f64 + 0.5 - c[0];
                let mut cov = (hw + 0.5 - (dx.hypot(dy) - r).abs()).clamp(0.0, 1.0);
                if let Some((n, duty)) = dashes {
                    if cov > 0.0 {
                        let turn = dy.atan2(dx) / std::f64::consts::TAU + 0.5;
                        if (turn * n).fract() >= duty {
                            cov = 0.0;
                        }
                    }
                }
                let cov = cov as f32;
                if cov > row[x] {
                    row[x] = cov;
                }
            }
        });
    }

    /// Fills the disc of centre `c` and radius `r` `[px]`.
    pub(super) fn disc(&mut self, c: Px, r: f64) {
        self.rows_of_disc(c, r + 0.5, |y, x0, x1, this| {
            let dy = y as f64 + 0.5 - c[1];
            let row = &mut this.cov[y * this.w..(y + 1) * this.w];
            for (x, k) in row.iter_mut().enumerate().take(x1).skip(x0) {
                let d = (x as f64 + 0.5 - c[0]).hypot(dy);
                let cov = (r + 0.5 - d).clamp(0.0, 1.0) as f32;
                if cov > *k {
                    *k = cov;
                }
            }
        });
    }

    /// Calls `f(y, x0, x1, self)` for each image row the disc of radius `r` around `c` meets, with the
    /// columns `[x0, x1)` it spans there (clipped), after marking them dirty.
    fn rows_of_disc(&mut self, c: Px, r: f64, mut f: impl FnMut(usize, usize, usize, &mut Mask)) {
        let y_lo = (c[1] - r).floor().clamp(0.0, self.h as f64) as usize;
        let y_hi = (c[1] + r).ceil().clamp(0.0, self.h as f64) as usize;
        for y in y_lo..y_hi {
            let dy = y as f64 + 0.5 - c[1];
            // Widen by half a pixel so that pixels whose centres lie just outside are still visited.
            let half = (r * r - dy * dy).max(0.0).sqrt() + 1.0;
            let x0 = (c[0] - half).floor().clamp(0.0, self.w as f64) as usize;
            let x1 = (c[0] + half).ceil().clamp(0.0, self.w as f64) as usize;
            if x0 < x1 {
                self.mark(y, x0, x1);
                f(y, x0, x1, self);
            }
        }
    }
}

/// Liang-Barsky: the part of `a → b` inside `[x0, x1] × [y0, y1]`, if any.
fn clip_segment(a: Px, b: Px, x0: f64, y0: f64, x1: f64, y1: f64) -> Option<(Px, Px)> {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (p, q) in [
        (-dx, a[0] - x0),
        (dx, x1 - a[0]),
        (-dy, a[1] - y0),
        (dy, y1 - a[1]),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    Some((
        [a[0] + t0 * dx, a[1] + t0 * dy],
        [a[0] + t1 * dx, a[1] + t1 * dy],
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ink(mask: &mut Mask, w: usize, h: usize) -> Vec<u8> {
        let mut buf = vec![0u8; w * h * 3];
        let mut canvas = Canvas::new(w, h, &mut buf);
        mask.composite(&mut canvas, [255, 255, 255], 1.0);
        buf.chunks_exact(3).map(|p| p[0]).collect()
    }

    #[test]
    fn polygon_coverage_is_its_area() {
        // A 10 × 6 px rectangle at x ∈ [2.5, 12.5), y ∈ [3.25, 9.25): area 60 px².
        let (w, h) = (20, 16);
        let mut m = Mask::new(w, h);
        m.polygon(&[[2.5, 3.25], [12.5, 3.25], [12.5, 9.25], [2.5, 9.25]]);
        let total: f64 = m.cov.iter().map(|&c| c as f64).sum();
        assert!((total - 60.0).abs() < 1e-4, "{total}");
        // Interior pixel fully on, left edge column half on, a pixel outside off.
        assert_eq!(m.cov[5 * w + 6], 1.0);
        assert!((m.cov[5 * w + 2] - 0.5).abs() < 1e-6);
        let px = ink(&mut m, w, h);
        assert_eq!(px[5 * w + 6], 255);
        assert_eq!(px[12 * w + 6], 0);
        assert!(m.cov.iter().all(|&c| c == 0.0), "composite clears the mask");
    }

    #[test]
    fn segment_is_centred_on_its_line() {
        // A horizontal 3 px wide line along y = 5.5 (the centre of row 5) from x = 2 to x = 17.
        let (w, h) = (20, 12);
        let mut m = Mask::new(w, h);
        m.segment([2.0, 5.5], [17.0, 5.5], 1.5);
        let px = ink(&mut m, w, h);
        // Half-width 1.5: coverage is clamp(2 − d, 0, 1) at distance d. The centres of rows 4, 5, 6
        // lie 1, 0, 1 px from the line: fully covered; those of rows 3 and 7 lie 2 px away: nothing.
        for y in 4..=6 {
            assert_eq!(px[y * w + 10], 255, "row {y}");
        }
        assert_eq!(px[7 * w + 10], 0);
        assert_eq!(px[3 * w + 10], 0);
    }

    #[test]
    fn far_off_screen_segments_are_clipped() {
        let mut m = Mask::new(10, 10);
        m.segment([-1e12, -1e12], [1e12, 1e12], 1.0);
        // The diagonal crosses pixel (5, 5).
        assert_eq!(m.cov[5 * 10 + 5], 1.0);
        m.polyline([[-1e12, 5.0], [1e12, 5.0]], 1.0, Some([6.0, 4.0]));
        assert!(m.cov.iter().any(|&c| c > 0.0));
        assert!(clip_segment([-5.0, -5.0], [-1.0, -1.0], 0.0, 0.0, 10.0, 10.0).is_none());
    }
}
