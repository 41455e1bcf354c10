//! Exact checks of a terrain version: a triangulation of the grid rectangle that is Delaunay
//! (`incircle` exact), and every sample within the version's max error.

use crate::build::{Store, Terrain};
use crate::model::{Geo, Level, TinStats};

/// The first invariant a terrain version breaks, by name (as rpds's `InvariantViolation`), so a
/// test can say which one; its `Display` is the line the CLI and the package print.
#[derive(Clone, Debug, PartialEq)]
pub enum Violation {
    /// The complex itself is inconsistent (a triangle missing a rotation).
    Inconsistent(String),
    /// A triangle is not in the list of one of its vertices.
    MissingRotation {
        /// The triangle.
        triangle: [u32; 3],
        /// The vertex whose list lacks it.
        vertex: u32,
    },
    /// A 1 × N grid has triangles.
    TrianglesOnALine,
    /// A triangle is clockwise or flat.
    NotCounterClockwise([u32; 3]),
    /// An edge whose opposite vertex is strictly inside the other triangle's circle.
    NotDelaunay {
        /// The edge.
        edge: (u32, u32),
        /// The vertex inside the circle.
        inside: u32,
        /// The triangle.
        triangle: [u32; 3],
    },
    /// The triangles do not cover the grid's rectangle (twice their area, of the grid's).
    Cover {
        /// Twice the area covered.
        covered: f64,
        /// Twice the grid's area.
        full: f64,
    },
    /// The samples owned by triangles and the vertices are not the valid samples.
    SampleCount {
        /// Samples owned by triangles.
        owned: u32,
        /// Valid vertices.
        vertices: u32,
        /// Valid samples.
        valid: u32,
    },
    /// A sample in no triangle.
    Uncovered(usize),
    /// The version's max error is not its samples'.
    MaxError {
        /// What the version reports.
        reported: f64,
        /// What its samples give.
        found: f64,
    },
    /// The version's RMSE is not its samples'.
    Rmse {
        /// What the version reports.
        reported: f64,
        /// What its samples give.
        found: f64,
    },
}

impl std::fmt::Display for Violation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Violation::Inconsistent(m) => f.write_str(m),
            Violation::MissingRotation { triangle, vertex } => {
                write!(f, "triangle {triangle:?} is missing from the list of {vertex}")
            }
            Violation::TrianglesOnALine => f.write_str("a 1 x N grid has triangles"),
            Violation::NotCounterClockwise(t) => write!(f, "triangle {t:?} is not counter-clockwise"),
            Violation::NotDelaunay { edge: (x, y), inside, triangle } => {
                write!(f, "edge ({x}, {y}) is not Delaunay: {inside} is inside the circle of {triangle:?}")
            }
            Violation::Cover { covered, full } => write!(f, "the triangles cover {covered}/2 of the grid's {full}/2"),
            Violation::SampleCount { owned, vertices, valid } => {
                write!(f, "{owned} samples owned by triangles + {vertices} vertices != {valid} valid samples")
            }
            Violation::Uncovered(i) => write!(f, "sample {i} is in no triangle"),
            Violation::MaxError { reported, found } => {
                write!(f, "the version reports max error {reported} but its samples give {found}")
            }
            Violation::Rmse { reported, found } => {
                write!(f, "the version reports RMSE {reported} but its samples give {found}")
            }
        }
    }
}

impl std::error::Error for Violation {}

/// The line a caller that speaks in strings prints.
impl From<Violation> for String {
    fn from(v: Violation) -> String {
        v.to_string()
    }
}

/// Checks version `k` of a build: a consistent complex (every triangle under its three
/// rotations), triangles counter-clockwise, areas summing to the grid's, locally Delaunay at every
/// interior edge, and the max error and RMSE it reports, recomputed from the samples.
///
/// # Errors
/// The first [`Violation`].
pub fn check_version<S: Store>(t: &Terrain<S>, k: usize) -> Result<(), Violation> {
    t.check_consistent(k).map_err(Violation::Inconsistent)?;
    let tris: Vec<[u32; 3]> = t.triangles(k);
    // the record's lists hold each triangle under its three rotations: find it from each vertex
    for tr in &tris {
        for e in 0..3 {
            let (a, b, c) = (tr[e], tr[(e + 1) % 3], tr[(e + 2) % 3]);
            if t.find_edge(k, a, b) != Some(c) {
                return Err(Violation::MissingRotation { triangle: *tr, vertex: a });
            }
        }
    }
    check_parts(&t.geo, &tris, &|a, b| t.find_edge(k, a, b), &t.vertices(k), t.level(k))
}

fn check_parts(
    geo: &Geo,
    tris: &[[u32; 3]],
    find_edge: &dyn Fn(u32, u32) -> Option<u32>,
    vertices: &[u32],
    l: Level,
) -> Result<(), Violation> {
    let g = &geo.grid;
    if g.width < 2 || g.height < 2 {
        return if tris.is_empty() { Ok(()) } else { Err(Violation::TrianglesOnALine) };
    }
    let mut st = TinStats::default();
    let mut area2 = 0i64;
    // triangles with a vertex off the grid (inserted circumcenters): their areas in floating
    // point, the cover then checked to a relative 1e-9
    let mut area_off = 0.0f64;
    let mut max_err = 0.0f64;
    let mut sse = 0.0;
    let mut count = 0u32;
    for &t3 in tris {
        if t3.iter().any(|&i| geo.is_extra(i)) {
            let p = t3.map(|i| geo.xy(i));
            let c = |q: (f64, f64)| robust::Coord { x: q.0, y: q.1 };
            if robust::orient2d(c(p[0]), c(p[1]), c(p[2])) <= 0.0 {
                return Err(Violation::NotCounterClockwise(t3));
            }
            area_off += (p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[1].1 - p[0].1) * (p[2].0 - p[0].0);
        } else {
            let p = t3.map(|i| geo.uv(i));
            let a = (p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[1].1 - p[0].1) * (p[2].0 - p[0].0);
            if a <= 0 {
                return Err(Violation::NotCounterClockwise(t3));
            }
            area2 += a;
        }
        for e in 0..3 {
            let (x, y, z) = (t3[e], t3[(e + 1) % 3], t3[(e + 2) % 3]);
            if let Some(q) = find_edge(y, x)
                && geo.incircle(x, y, z, q, &mut st) > 0.0
            {
                return Err(Violation::NotDelaunay { edge: (x, y), inside: q, triangle: t3 });
            }
        }
        let info = geo.scan(t3, &mut st);
        if info.cand != u32::MAX {
            max_err = max_err.max(info.err);
        }
        sse += info.sse;
        count += info.count;
    }
    let full = 2 * (g.width as i64 - 1) * (g.height as i64 - 1);
    if area_off == 0.0 && area2 != full {
        return Err(Violation::Cover { covered: area2 as f64, full: full as f64 });
    }
    let covered = area2 as f64 + area_off;
    if area_off != 0.0 && (covered - full as f64).abs() > 1e-9 * full as f64 {
        return Err(Violation::Cover { covered, full: full as f64 });
    }
    let valid = g.heights.iter().filter(|h| !h.is_nan()).count() as u32;
    let vertices_valid =
        vertices.iter().filter(|&&v| !geo.is_extra(v) && !g.heights[v as usize].is_nan()).count() as u32;
    if count + vertices_valid != valid {
        return Err(Violation::SampleCount { owned: count, vertices: vertices_valid, valid });
    }
    // the build's figures are in the grid's units; the scans here in the build's (scaled) ones
    let max_err = geo.unscale(max_err);
    if (max_err - l.max_error).abs() > 1e-9 * (1.0 + max_err) {
        return Err(Violation::MaxError { reported: l.max_error, found: max_err });
    }
    let rmse = geo.unscale((sse / f64::from(valid.max(1))).sqrt());
    if (rmse - l.rmse).abs() > 1e-6 * (1.0 + rmse) {
        return Err(Violation::Rmse { reported: l.rmse, found: rmse });
    }
    check_samples(geo, tris, vertices, l)
}

/// The errors again, independently of the builder's scan: every valid sample is located in a
/// triangle by exact orientation (on its edges counts), interpolated on that triangle's
/// plane solved by Cramer's rule (not the scan's edge-function form), and the largest error and
/// the RMSE over the samples that are not vertices must be the version's (up to rounding).
fn check_samples(geo: &Geo, tris: &[[u32; 3]], vertices: &[u32], l: Level) -> Result<(), Violation> {
    let g = &geo.grid;
    let n = g.heights.len();
    let mut err = vec![f64::NAN; n];
    // the rounding of an interpolation on a triangle is some ulps of its largest vertex height,
    // whatever the method: the two computations may differ by that much
    let mut slack = 0.0f64;
    for &t in tris {
        // positions in grid units as doubles (integers, exactly, for samples); samples located
        // by exact orientation signs
        let p = t.map(|i| geo.xy(i));
        let z = t.map(|i| geo.z(i));
        let (d1, d2) = ((p[1].0 - p[0].0, p[1].1 - p[0].1), (p[2].0 - p[0].0, p[2].1 - p[0].1));
        let det = d1.0 * d2.1 - d1.1 * d2.0;
        let (dz1, dz2) = (z[1] - z[0], z[2] - z[0]);
        slack = slack.max(z.iter().fold(0.0f64, |m, x| m.max(x.abs())) * f64::powi(2.0, -44));
        let gx = (dz1 * d2.1 - dz2 * d1.1) / det;
        let gy = (d1.0 * dz2 - d2.0 * dz1) / det;
        let (w, h) = (g.width as f64, g.height as f64);
        let span = |k: usize, m: f64| {
            let c = |q: &(f64, f64)| if k == 0 { q.0 } else { q.1 };
            let lo = p.iter().map(c).fold(f64::INFINITY, f64::min).floor().clamp(0.0, m - 1.0) as i64;
            let hi = p.iter().map(c).fold(f64::NEG_INFINITY, f64::max).ceil().clamp(0.0, m - 1.0) as i64;
            lo..=hi
        };
        let rc = |q: (f64, f64)| robust::Coord { x: q.0, y: q.1 };
        for v in span(1, h) {
            for u in span(0, w) {
                let q = (u as f64, v as f64);
                let inside = (0..3).all(|k| robust::orient2d(rc(p[k]), rc(p[(k + 1) % 3]), rc(q)) >= 0.0);
                let i = geo.index(u, v) as usize;
                if inside && err[i].is_nan() {
                    let h = geo.heights()[i];
                    let at = z[0] + gx * (q.0 - p[0].0) + gy * (q.1 - p[0].1);
                    err[i] = if h.is_nan() { f64::INFINITY } else { (h - at).abs() };
                }
            }
        }
    }
    for &v in vertices.iter().filter(|&&v| !geo.is_extra(v)) {
        err[v as usize] = f64::NEG_INFINITY;
    }
    let (mut max, mut sse, mut valid) = (0.0f64, 0.0f64, 0u64);
    for (i, &e) in err.iter().enumerate() {
        if g.heights[i].is_nan() {
            continue;
        }
        valid += 1;
        if e.is_nan() {
            return Err(Violation::Uncovered(i));
        }
        if e.is_finite() {
            max = max.max(e);
            sse += e * e;
        }
    }
    let (max, rmse) = (geo.unscale(max), geo.unscale((sse / valid.max(1) as f64).sqrt()));
    let slack = geo.unscale(slack);
    if (max - l.max_error).abs() > 1e-9 * (1.0 + max) + slack {
        return Err(Violation::MaxError { reported: l.max_error, found: max });
    }
    // every error within `slack` of the other computation's: the RMSEs too (the triangle
    // inequality of the root mean square)
    if (rmse - l.rmse).abs() > 1e-6 * (1.0 + rmse) + slack {
        return Err(Violation::Rmse { reported: l.rmse, found: rmse });
    }
    Ok(())
}

#[cfg(test)]
mod test {
    use super::*;
    use crate::{Grid, Limits};
    use std::collections::HashMap;
    use std::sync::Arc;

    /// `check_parts` on a triangle list, its edges looked up in the list itself.
    fn check(t: &crate::Terrain, tris: &[[u32; 3]], vertices: &[u32], l: Level) -> Result<(), Violation> {
        let mut third = HashMap::new();
        for tr in tris {
            for e in 0..3 {
                third.insert((tr[e], tr[(e + 1) % 3]), tr[(e + 2) % 3]);
            }
        }
        check_parts(&t.geo, tris, &|a, b| third.get(&(a, b)).copied(), vertices, l)
    }

    fn version() -> (crate::Terrain, usize) {
        let (w, h) = (17usize, 13usize);
        let heights = (0..w * h).map(|i| ((i * 7919) % 97) as f64 * 0.5 + (i % w) as f64).collect();
        let t = crate::Terrain::build(
            Arc::new(Grid::new(w, h, heights).unwrap()),
            Limits { max_points: 40, ..Limits::default() },
        );
        let k = t.len() - 1;
        (t, k)
    }

    #[test]
    fn the_terrain_verifier_rejects_each_defect_it_exists_to_catch() {
        let (t, k) = version();
        let (tris, vertices, l) = (t.triangles(k), t.vertices(k), t.level(k));
        check(&t, &tris, &vertices, l).unwrap();
        // the check fails with the violation `want` names (its variant), saying `words`
        let fails = |tris: &[[u32; 3]], vertices: &[u32], l: Level, want: fn(&Violation) -> bool, words: &str| {
            let e = check(&t, tris, vertices, l).expect_err(words);
            assert!(want(&e), "{e:?} is not the violation expected ({words})");
            assert!(e.to_string().contains(words), "'{e}' should say '{words}'");
        };
        // a triangle turned clockwise
        let mut cw = tris.clone();
        cw[3].swap(1, 2);
        fails(&cw, &vertices, l, |v| matches!(v, Violation::NotCounterClockwise(_)), "not counter-clockwise");
        // a hole
        fails(&tris[1..], &vertices, l, |v| matches!(v, Violation::Cover { .. }), "cover");
        // a non-Delaunay edge: an interior edge of a convex quadrilateral, strictly Delaunay,
        // flipped to the other diagonal
        let mut st = TinStats::default();
        let mut flipped = None;
        'find: for (i, a) in tris.iter().enumerate() {
            for e in 0..3 {
                let (x, y, z) = (a[e], a[(e + 1) % 3], a[(e + 2) % 3]);
                let Some(j) = tris.iter().position(|b| (0..3).any(|f| b[f] == y && b[(f + 1) % 3] == x)) else {
                    continue;
                };
                let b = tris[j];
                let f = (0..3).find(|&f| b[f] == y && b[(f + 1) % 3] == x).unwrap_or(0);
                let q = b[(f + 2) % 3];
                let ccw = |p: u32, r: u32, s: u32| {
                    let (a, b, c) = (t.geo.uv(p), t.geo.uv(r), t.geo.uv(s));
                    (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0) > 0
                };
                if t.geo.incircle(x, y, z, q, &mut st) < 0.0 && ccw(z, x, q) && ccw(q, y, z) {
                    let mut m = tris.clone();
                    m[i] = [z, x, q];
                    m[j] = [q, y, z];
                    flipped = Some(m);
                    break 'find;
                }
            }
        }
        let m = flipped.expect("a flippable edge");
        fails(&m, &vertices, l, |v| matches!(v, Violation::NotDelaunay { .. }), "not Delaunay");
        // a sample counted twice or missing: a vertex left out of the vertex list
        fails(&tris, &vertices[1..], l, |v| matches!(v, Violation::SampleCount { .. }), "valid samples");
        // misreported figures
        let max = |v: &Violation| matches!(v, Violation::MaxError { .. });
        fails(&tris, &vertices, Level { max_error: l.max_error * 1.01 + 0.01, ..l }, max, "max error");
        fails(
            &tris,
            &vertices,
            Level { rmse: l.rmse * 1.01 + 0.01, ..l },
            |v| matches!(v, Violation::Rmse { .. }),
            "RMSE",
        );
    }

    #[test]
    fn the_independent_sample_check_catches_what_the_scan_would_share() {
        // a wrong max error that the scan-based sum cannot see, because it is given the same
        // wrong figures: check_samples alone, on its own location and interpolation
        let (t, k) = version();
        let (tris, vertices, l) = (t.triangles(k), t.vertices(k), t.level(k));
        check_samples(&t.geo, &tris, &vertices, l).unwrap();
        assert!(check_samples(&t.geo, &tris, &vertices, Level { max_error: l.max_error + 0.5, ..l }).is_err());
        assert!(matches!(check_samples(&t.geo, &tris[1..], &vertices, l), Err(Violation::Uncovered(_))));
        assert!(check_samples(&t.geo, &tris[1..], &vertices, l).unwrap_err().to_string().contains("in no triangle"));
    }
}
