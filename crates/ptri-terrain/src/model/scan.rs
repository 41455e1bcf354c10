//! Exact grid predicates and the row-span scan of a triangle's samples.

#[allow(clippy::wildcard_imports)]
use super::*;

/// `orient2d` of three samples, exactly in integers ([`crate::kernel::orient_uv`]).
#[inline]
pub(crate) fn orient_grid(geo: &Geo, a: u32, b: u32, c: u32, st: &mut TinStats) -> i64 {
    crate::kernel::orient_uv(geo.uv(a), geo.uv(b), geo.uv(c), st)
}

/// `incircle` of four samples, exactly: in integers below sides of 2^24
/// ([`crate::kernel::incircle_uv`]), by the adaptive predicate beyond.
#[inline]
pub(crate) fn incircle_grid(geo: &Geo, a: u32, b: u32, c: u32, d: u32, st: &mut TinStats) -> i32 {
    let side = geo.grid.width.max(geo.grid.height);
    if side >= 1 << 24 {
        return geo.incircle(a, b, c, d, st).partial_cmp(&0.0).map_or(0, |o| o as i32);
    }
    crate::kernel::incircle_uv(geo.uv(a), geo.uv(b), geo.uv(c), geo.uv(d), side, st)
}

/// A triangle's three edge functions on the grid: edge `k` runs from `p[k+1]` to `p[k+2]`, and
/// `e_k(u, v) = du (v - a.v) - dv (u - a.u) >= need_k` holds inside (`need_k` 0 where the edge
/// owns its samples, by [`Geo::owns_zero`]'s rule, else 1).
struct Edges {
    p: [(i64, i64); 3],
    du: [i64; 3],
    dv: [i64; 3],
    need: [i64; 3],
}

impl Edges {
    #[inline(always)]
    fn new(p: [(i64, i64); 3], w: i64, h: i64) -> Edges {
        let on_border = |a: (i64, i64), b: (i64, i64)| {
            (a.0 == b.0 && (a.0 == 0 || a.0 == w - 1)) || (a.1 == b.1 && (a.1 == 0 || a.1 == h - 1))
        };
        let mut e = Edges { p, du: [0; 3], dv: [0; 3], need: [0; 3] };
        for k in 0..3 {
            let (a, b) = (p[(k + 1) % 3], p[(k + 2) % 3]);
            e.du[k] = b.0 - a.0;
            e.dv[k] = b.1 - a.1;
            let owns_zero = on_border(a, b) || (e.dv[k] == 0 && e.du[k] < 0) || e.dv[k] < 0;
            e.need[k] = i64::from(!owns_zero);
        }
        e
    }

    /// Row `v`'s span `lo..=hi` of samples inside the triangle, its vertices trimmed off (a
    /// sample on two edge lines is a vertex, with no error, and an end of the span), and the
    /// edge functions' constants `c_k` (`e_k(u) = c_k - dv_k u`); `None` if it is empty.
    #[inline(always)]
    fn row_span(&self, v: i64, umin: i64, umax: i64) -> Option<(i64, i64, [i64; 3])> {
        let (p, du, dv) = (&self.p, &self.du, &self.dv);
        let mut lo = umin;
        let mut hi = umax;
        let mut c = [0i64; 3];
        for k in 0..3 {
            let a = p[(k + 1) % 3];
            c[k] = du[k] * (v - a.1) + dv[k] * a.0;
            let r = c[k] - self.need[k]; // dv_k u <= r
            if dv[k] == 0 {
                if r < 0 {
                    hi = lo - 1;
                }
            } else if dv[k] > 0 {
                hi = hi.min(r.div_euclid(dv[k]));
            } else {
                // u >= r / dv_k, dv_k < 0
                lo = lo.max(-(r.div_euclid(-dv[k])));
            }
        }
        if lo > hi {
            return None;
        }
        for q in p {
            if q.1 == v {
                if q.0 == lo {
                    lo += 1;
                } else if q.0 == hi {
                    hi -= 1;
                }
            }
        }
        (lo <= hi).then_some((lo, hi, c))
    }
}

pub(crate) fn scan_rows(geo: &Geo, t: [u32; 3], st: &mut TinStats) -> TriInfo {
    // the same samples, order, ownership and arithmetic as `Geo::scan`, a row span at a time
    let p = t.map(|i| geo.uv(i));
    let (w, h) = (geo.grid.width as i64, geo.grid.height as i64);
    let area = (p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[1].1 - p[0].1) * (p[2].0 - p[0].0);
    let mut info = TriInfo { cand: NONE, err: -1.0, sse: 0.0, count: 0 };
    if area <= 0 {
        return info;
    }
    let edges = Edges::new(p, w, h);
    let z = t.map(|i| geo.z(i));
    let umin = p[0].0.min(p[1].0).min(p[2].0);
    let umax = p[0].0.max(p[1].0).max(p[2].0);
    let vmin = p[0].1.min(p[1].1).min(p[2].1);
    let vmax = p[0].1.max(p[1].1).max(p[2].1);
    let inv = 1.0 / area as f64;
    let heights = geo.heights();
    let dv = edges.dv;
    let mut scanned = 0u64;
    for v in vmin..=vmax {
        let Some((lo, hi, c)) = edges.row_span(v, umin, umax) else { continue };
        let row = (h - 1 - v) * w;
        // the edge functions as f64: integers below 2^53, so every step is exact and each value
        // is the reference's `e as f64`, bit for bit
        let mut e = [(c[0] - dv[0] * lo) as f64, (c[1] - dv[1] * lo) as f64, (c[2] - dv[2] * lo) as f64];
        let step = [dv[0] as f64, dv[1] as f64, dv[2] as f64];
        let cells = &heights[(row + lo) as usize..=(row + hi) as usize];
        scanned += cells.len() as u64;
        for (j, &hgt) in cells.iter().enumerate() {
            if !hgt.is_nan() {
                let interp = (e[0] * z[0] + e[1] * z[1] + e[2] * z[2]) * inv;
                let err = (hgt - interp).abs();
                info.sse += err * err;
                info.count += 1;
                if err > info.err {
                    info.err = err;
                    info.cand = (row + lo) as u32 + j as u32;
                }
            }
            e[0] -= step[0];
            e[1] -= step[1];
            e[2] -= step[2];
        }
    }
    st.samples_scanned += scanned;
    st.flops += FLOPS_SAMPLE * scanned;
    info
}

/// A triangle's scan: by row spans on the grid, exactly as [`Geo::scan`] (a test checks it), which
/// scans a triangle with a vertex off the grid.
#[inline]
pub(crate) fn scan(geo: &Geo, t: [u32; 3], st: &mut TinStats) -> TriInfo {
    if geo.extra.is_empty() || !t.iter().any(|&i| geo.is_extra(i)) {
        scan_rows(geo, t, st)
    } else {
        geo.scan_off_grid(t, st)
    }
}

impl Geo {
    /// The sign of `orient2d(a, b, c)`, exactly: in integers on the grid, by the adaptive
    /// predicate once the build has vertices off it.
    #[inline]
    pub(crate) fn orient_sign(&self, a: u32, b: u32, c: u32, st: &mut TinStats) -> i64 {
        if self.extra.is_empty() {
            orient_grid(self, a, b, c, st)
        } else {
            self.orient(a, b, c, st).partial_cmp(&0.0).map_or(0, |o| o as i64)
        }
    }
    /// The sign of `incircle(a, b, c, d)` (positive: `d` strictly inside), exactly, as
    /// [`Geo::orient_sign`].
    #[inline]
    pub(crate) fn incircle_sign(&self, a: u32, b: u32, c: u32, d: u32, st: &mut TinStats) -> i32 {
        if self.extra.is_empty() {
            incircle_grid(self, a, b, c, d, st)
        } else {
            self.incircle(a, b, c, d, st).partial_cmp(&0.0).map_or(0, |o| o as i32)
        }
    }
}

#[cfg(test)]
mod test {
    use super::*;
    use crate::grid::Grid;

    #[test]
    fn row_spans_scan_what_the_reference_scan_does() {
        let (w, h) = (23usize, 17usize);
        let heights: Vec<f64> =
            (0..w * h).map(|i| if i % 37 == 5 { f64::NAN } else { ((i * 7919) % 101) as f64 * 0.37 }).collect();
        let geo = Geo::new(Arc::new(Grid::new(w, h, heights).unwrap()));
        let mut rng = 12345u64;
        let mut next = |m: u64| {
            rng = rng.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (rng >> 33) % m
        };
        let mut tested = 0;
        for _ in 0..20000 {
            let t: [u32; 3] = std::array::from_fn(|_| next((w * h) as u64) as u32);
            if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
                continue;
            }
            let (mut s1, mut s2) = (TinStats::default(), TinStats::default());
            let a = geo.scan(t, &mut s1);
            let b = scan_rows(&geo, t, &mut s2);
            assert_eq!(
                (a.cand, a.err.to_bits(), a.sse.to_bits(), a.count),
                (b.cand, b.err.to_bits(), b.sse.to_bits(), b.count),
                "{t:?}"
            );
            assert_eq!(s1.samples_scanned, s2.samples_scanned, "{t:?}");
            tested += usize::from(a.count > 0);
        }
        assert!(tested > 1000);
    }

    #[test]
    fn grid_predicates_agree_with_robust() {
        let (w, h) = (300usize, 200usize);
        let geo = Geo::new(Arc::new(Grid::new(w, h, vec![0.0; w * h]).unwrap()));
        let mut rng = 99u64;
        let mut next = |m: u64| {
            rng = rng.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (rng >> 33) % m
        };
        let mut st = TinStats::default();
        let (mut zeros, mut cocircular) = (0, 0);
        for _ in 0..200_000 {
            // small neighbourhoods, so that collinear and cocircular cases are frequent
            let base = next((w * h) as u64) as i64;
            let q = |r: u64| {
                (base + (r % 7) as i64 - 3 + ((r / 7 % 7) as i64 - 3) * w as i64).clamp(0, (w * h - 1) as i64) as u32
            };
            let (a, b, c, d) = (q(next(49)), q(next(49)), q(next(49)), q(next(49)));
            let o = geo.orient(a, b, c, &mut st);
            assert_eq!(orient_grid(&geo, a, b, c, &mut st), o.partial_cmp(&0.0).unwrap() as i64);
            zeros += usize::from(o == 0.0);
            if o > 0.0 {
                let r = geo.incircle(a, b, c, d, &mut st);
                assert_eq!(
                    incircle_grid(&geo, a, b, c, d, &mut st),
                    r.partial_cmp(&0.0).unwrap() as i32,
                    "{a} {b} {c} {d}"
                );
                cocircular += usize::from(r == 0.0);
            }
        }
        assert!(zeros > 1000 && cocircular > 100, "{zeros} collinear, {cocircular} cocircular");
    }
}
