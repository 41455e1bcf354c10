//! The shared geometry of a build: heights, vertex positions (samples and off-grid ones), exact predicates, the scan of a triangle's samples, meshes.

#[allow(clippy::wildcard_imports)]
use super::*;

impl Geo {
    pub fn new(grid: Arc<Grid>) -> Geo {
        let (lo, _) = grid.range();
        let fill = if lo == f64::MAX { 0.0 } else { lo };
        Geo { grid, fill, scaled: None, k: 0, extra: Vec::new() }
    }
    /// [`Geo::new`], with the heights scaled where they are beyond 2^±200.
    pub fn for_build(grid: Arc<Grid>) -> Geo {
        let mut g = Geo::new(grid);
        let m = g.grid.heights.iter().filter(|h| !h.is_nan()).fold(0.0f64, |m, &h| m.max(h.abs()));
        g.k = ptri_geom::pow2::exponent_to_fit(m, 200);
        if g.k != 0 {
            g.scaled = Some(g.grid.heights.iter().map(|&h| pow2_scale(h, g.k)).collect());
            g.fill = pow2_scale(g.fill, g.k);
        }
        g
    }
    /// The heights scanned (scaled by `2^k`).
    #[inline]
    pub fn heights(&self) -> &[f64] {
        self.scaled.as_deref().unwrap_or(&self.grid.heights)
    }
    /// A figure of the build (an error, an RMSE) back in the grid's units.
    #[inline]
    pub fn unscale(&self, x: f64) -> f64 {
        pow2_scale(x, -self.k)
    }
    /// The height of sample `i` as a vertex (NODATA filled), as scanned (scaled by `2^k`).
    #[inline]
    pub fn z(&self, i: u32) -> f64 {
        let Some(&h) = self.heights().get(i as usize) else {
            return self.extra[i as usize - self.heights().len()][2];
        };
        if h.is_nan() { self.fill } else { h }
    }
    /// Whether vertex `i` is off the grid (an inserted circumcenter).
    #[inline]
    pub fn is_extra(&self, i: u32) -> bool {
        i as usize >= self.grid.heights.len()
    }
    /// The position of vertex `i` in grid units (`uv` for a sample).
    #[inline]
    pub fn xy(&self, i: u32) -> (f64, f64) {
        if self.is_extra(i) {
            let e = self.extra[i as usize - self.grid.heights.len()];
            (e[0], e[1])
        } else {
            let (u, v) = self.uv(i);
            (u as f64, v as f64)
        }
    }
    /// The height of sample `i` as a vertex of an output mesh, in the grid's units.
    #[inline]
    pub fn z_out(&self, i: u32) -> f64 {
        self.unscale(self.z(i))
    }

    /// The mesh of triangles `tris` (each with its smallest vertex first): sorted, vertices
    /// numbered in order of first use, positions in the grid's units.
    pub fn mesh(&self, mut tris: Vec<[u32; 3]>, level: Level) -> Mesh {
        tris.sort_unstable();
        let cell = self.grid.cell_size;
        let mut index = std::collections::HashMap::with_capacity(tris.len() / 2 + 4);
        let mut positions = Vec::new();
        let mut samples = Vec::new();
        let mut indices = Vec::with_capacity(3 * tris.len());
        for t in tris {
            for s in t {
                let n = index.len() as u32;
                let id = *index.entry(s).or_insert_with(|| {
                    let (u, v) = self.xy(s);
                    positions.extend_from_slice(&[u * cell, v * cell, self.z_out(s)]);
                    samples.push(s);
                    n
                });
                indices.push(id);
            }
        }
        Mesh { positions, indices, samples, level }
    }
    /// (u, v) integer coordinates of sample `i`: u = column, v = rows from the bottom (north up).
    #[inline]
    pub fn uv(&self, i: u32) -> (i64, i64) {
        let w = self.grid.width as u32;
        (i64::from(i % w), (self.grid.height as i64 - 1) - i64::from(i / w))
    }
    #[inline]
    pub fn index(&self, u: i64, v: i64) -> u32 {
        ((self.grid.height as i64 - 1 - v) * self.grid.width as i64 + u) as u32
    }
    pub fn orient(&self, a: u32, b: u32, c: u32, st: &mut TinStats) -> f64 {
        crate::kernel::orient(self.xy(a), self.xy(b), self.xy(c), st)
    }
    /// Positive when `d` is strictly inside the circle through the counter-clockwise `a, b, c`.
    pub fn incircle(&self, a: u32, b: u32, c: u32, d: u32, st: &mut TinStats) -> f64 {
        crate::kernel::incircle(self.xy(a), self.xy(b), self.xy(c), self.xy(d), st)
    }

    /// Scan conversion of triangle `(a, b, c)` (counter-clockwise): its worst sample and its error
    /// sums. Each sample is owned by one triangle: samples on an interior edge go to the triangle
    /// for which the edge is a top or left edge; samples on the grid's boundary always count.
    pub fn scan(&self, t: [u32; 3], st: &mut TinStats) -> TriInfo {
        if t.iter().any(|&i| self.is_extra(i)) {
            return self.scan_off_grid(t, st);
        }
        let p = t.map(|i| self.uv(i));
        let area = (p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[1].1 - p[0].1) * (p[2].0 - p[0].0);
        let mut info = TriInfo { cand: NONE, err: -1.0, sse: 0.0, count: 0 };
        if area <= 0 {
            return info;
        }
        let owns_zero = self.owns_zero(p.map(|q| (q.0 as f64, q.1 as f64)));
        let z = t.map(|i| self.z(i));
        let (umin, umax) = (p.iter().map(|q| q.0).min().unwrap_or(0), p.iter().map(|q| q.0).max().unwrap_or(0));
        let (vmin, vmax) = (p.iter().map(|q| q.1).min().unwrap_or(0), p.iter().map(|q| q.1).max().unwrap_or(0));
        let inv = 1.0 / area as f64;
        let mut scanned = 0u64;
        for v in vmin..=vmax {
            for u in umin..=umax {
                let e: [i64; 3] = std::array::from_fn(|k| {
                    let (a, b) = (p[(k + 1) % 3], p[(k + 2) % 3]);
                    (b.0 - a.0) * (v - a.1) - (b.1 - a.1) * (u - a.0)
                });
                if (0..3).any(|k| e[k] < 0 || (e[k] == 0 && !owns_zero[k])) {
                    continue;
                }
                if (0..3).filter(|&k| e[k] == 0).count() >= 2 {
                    continue; // a vertex: no error
                }
                scanned += 1;
                self.take(&mut info, self.index(u, v), || {
                    (e[0] as f64 * z[0] + e[1] as f64 * z[1] + e[2] as f64 * z[2]) * inv
                });
            }
        }
        st.samples_scanned += scanned;
        st.flops += FLOPS_SAMPLE * scanned;
        info
    }

    /// [`scan`](Geo::scan) of a triangle with a vertex off the grid: the same ownership rule
    /// (exact `orient2d` signs in place of the integer edge functions), interpolated with the
    /// edge functions' values.
    pub(crate) fn scan_off_grid(&self, t: [u32; 3], st: &mut TinStats) -> TriInfo {
        let p = t.map(|i| self.xy(i));
        let c = |q: (f64, f64)| robust::Coord { x: q.0, y: q.1 };
        let (w, h) = (self.grid.width as f64, self.grid.height as f64);
        let mut info = TriInfo { cand: NONE, err: -1.0, sse: 0.0, count: 0 };
        if robust::orient2d(c(p[0]), c(p[1]), c(p[2])) <= 0.0 {
            return info;
        }
        let owns_zero = self.owns_zero(p);
        let z = t.map(|i| self.z(i));
        let lo = |k: usize, m: f64| {
            p.iter().map(|q| if k == 0 { q.0 } else { q.1 }).fold(f64::INFINITY, f64::min).floor().clamp(0.0, m - 1.0)
                as i64
        };
        let hi = |k: usize, m: f64| {
            p.iter()
                .map(|q| if k == 0 { q.0 } else { q.1 })
                .fold(f64::NEG_INFINITY, f64::max)
                .ceil()
                .clamp(0.0, m - 1.0) as i64
        };
        let mut scanned = 0u64;
        for v in lo(1, h)..=hi(1, h) {
            for u in lo(0, w)..=hi(0, w) {
                let q = (u as f64, v as f64);
                let e: [f64; 3] = std::array::from_fn(|k| robust::orient2d(c(p[(k + 1) % 3]), c(p[(k + 2) % 3]), c(q)));
                if (0..3).any(|k| e[k] < 0.0 || (e[k] == 0.0 && !owns_zero[k])) {
                    continue;
                }
                if (0..3).filter(|&k| e[k] == 0.0).count() >= 2 {
                    continue; // a vertex: no error
                }
                scanned += 1;
                self.take(&mut info, self.index(u, v), || {
                    (e[0] * z[0] + e[1] * z[1] + e[2] * z[2]) / (e[0] + e[1] + e[2])
                });
            }
        }
        st.samples_scanned += scanned;
        st.flops += FLOPS_SAMPLE * scanned;
        info
    }

    /// Which edges of the counter-clockwise triangle `p` own the samples on them (edge `k` runs
    /// from `p[k+1]` to `p[k+2]`): a top or left edge, or one on the grid's border (its samples
    /// always count). Grid coordinates are exact as doubles, so both scans share it.
    fn owns_zero(&self, p: [(f64, f64); 3]) -> [bool; 3] {
        let (w, h) = (self.grid.width as f64, self.grid.height as f64);
        let on_border = |a: (f64, f64), b: (f64, f64)| {
            (a.0 == b.0 && (a.0 == 0.0 || a.0 == w - 1.0)) || (a.1 == b.1 && (a.1 == 0.0 || a.1 == h - 1.0))
        };
        std::array::from_fn(|k| {
            let (a, b) = (p[(k + 1) % 3], p[(k + 2) % 3]);
            let (du, dv) = (b.0 - a.0, b.1 - a.1);
            on_border(a, b) || (dv == 0.0 && du < 0.0) || dv < 0.0
        })
    }

    /// Counts sample `i` in a triangle's figures, its height there `interp()` (a NODATA sample
    /// is scanned but has no error).
    #[inline]
    fn take(&self, info: &mut TriInfo, i: u32, interp: impl FnOnce() -> f64) {
        let hgt = self.heights()[i as usize];
        if hgt.is_nan() {
            return;
        }
        let err = (hgt - interp()).abs();
        info.sse += err * err;
        info.count += 1;
        if err > info.err {
            info.err = err;
            info.cand = i;
        }
    }

    /// The height at `(x, y)` (grid units) interpolated bilinearly from the four samples around
    /// it, as scanned; `None` where one of them is NODATA or the point is off the grid.
    pub fn height_at(&self, x: f64, y: f64) -> Option<f64> {
        let (w, h) = (self.grid.width as f64, self.grid.height as f64);
        if !(x >= 0.0 && y >= 0.0 && x <= w - 1.0 && y <= h - 1.0) {
            return None;
        }
        let (u0, v0) = (x.floor().min(w - 2.0).max(0.0), y.floor().min(h - 2.0).max(0.0));
        let (fx, fy) = (x - u0, y - v0);
        let at = |du: f64, dv: f64| {
            let i = self.index((u0 + du) as i64, (v0 + dv) as i64) as usize;
            self.heights()[i]
        };
        let (a, b, c, d) = (at(0.0, 0.0), at(1.0, 0.0), at(0.0, 1.0), at(1.0, 1.0));
        let z = (a * (1.0 - fx) + b * fx) * (1.0 - fy) + (c * (1.0 - fx) + d * fx) * fy;
        z.is_finite().then_some(z)
    }

    /// The circumcenter of the counter-clockwise `t` (its center computed from `t[0]`, so the
    /// same rotation gives the same bits in every build) as a new vertex off the grid, its height
    /// interpolated from the four samples around it, or the sample there when it falls on one;
    /// `None` (insert the worst sample) when it is off the grid, by NODATA, or not strictly inside
    /// `t`'s circumcircle once rounded (a needle's far-away center). Counted in
    /// [`TinStats::circumcenters`].
    pub fn circumcenter_vertex(&mut self, t: [u32; 3], st: &mut TinStats) -> Option<u32> {
        let p = t.map(|i| self.xy(i));
        let (bx, by) = (p[1].0 - p[0].0, p[1].1 - p[0].1);
        let (cx, cy) = (p[2].0 - p[0].0, p[2].1 - p[0].1);
        let d = 2.0 * (bx * cy - by * cx);
        if d == 0.0 {
            return None;
        }
        let (b2, c2) = (bx * bx + by * by, cx * cx + cy * cy);
        let x = p[0].0 + (cy * b2 - by * c2) / d;
        let y = p[0].1 + (bx * c2 - cx * b2) / d;
        let z = self.height_at(x, y)?;
        let n = self.grid.heights.len() as u32;
        let id = if x.fract() == 0.0 && y.fract() == 0.0 {
            self.index(x as i64, y as i64) // on a sample: that sample
        } else {
            self.extra.push([x, y, z]);
            n + self.extra.len() as u32 - 1
        };
        // strictly inside the circle: not a vertex (a Delaunay triangulation has none there)
        if self.incircle(t[0], t[1], t[2], id, st) <= 0.0 {
            if id >= n {
                self.extra.pop();
            }
            return None;
        }
        st.circumcenters += 1;
        Some(id)
    }
}
