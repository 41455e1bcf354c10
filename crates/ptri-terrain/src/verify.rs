//! Exact checks of a terrain version: a triangulation of the grid rectangle that is Delaunay
//! (`incircle` exact), and every sample within the version's max error.

use crate::tin::{Geo, Level, Terrain, TinStats};
use ptri_complex::Vertex;
use ptri_complex::backend::Backend;

/// Checks version `k` of a build: a consistent complex (every triangle under its three
/// rotations), triangles counter-clockwise, areas summing to the grid's, locally Delaunay at every
/// interior edge, and the max error and RMSE it reports, recomputed from the samples.
///
/// # Errors
/// A message naming the first violation.
pub fn check_version(t: &crate::Terrain, k: usize) -> Result<(), String> {
    let tris: Vec<[u32; 3]> = t.triangles(k);
    // the record's lists hold each triangle under its three rotations: find it from each vertex
    for tr in &tris {
        for e in 0..3 {
            let (a, b, c) = (tr[e], tr[(e + 1) % 3], tr[(e + 2) % 3]);
            if t.find_edge(k, a, b) != Some(c) {
                return Err(format!("triangle {tr:?} is missing from the list of {a}"));
            }
        }
    }
    check_parts(&t.geo, &tris, &|a, b| t.find_edge(k, a, b), &t.vertices(k), t.level(k))
}

/// [`check_version`] for the reference build.
///
/// # Errors
/// A message naming the first violation.
pub fn check_reference_version<B: Backend>(t: &Terrain<B>, k: usize) -> Result<(), String> {
    let c = t.complex(k);
    c.check_consistent()?;
    let tris: Vec<[u32; 3]> = c
        .simplices(2)
        .map_err(|e| e.to_string())?
        .iter()
        .map(|s| {
            let v = s.vertices();
            [v[0].id(), v[1].id(), v[2].id()]
        })
        .collect();
    let vertices: Vec<u32> = c.vertices().iter().map(|v| v.id()).collect();
    check_parts(
        &t.geo,
        &tris,
        &|a, b| c.find_edge(Vertex::from_id(a), Vertex::from_id(b)).map(|(q, _)| q.id()),
        &vertices,
        t.level(k),
    )
}

fn check_parts(
    geo: &Geo,
    tris: &[[u32; 3]],
    find_edge: &dyn Fn(u32, u32) -> Option<u32>,
    vertices: &[u32],
    l: Level,
) -> Result<(), String> {
    let g = &geo.grid;
    if g.width < 2 || g.height < 2 {
        return if tris.is_empty() { Ok(()) } else { Err("a 1 x N grid has triangles".into()) };
    }
    let mut st = TinStats::default();
    let mut area2 = 0i64;
    let mut max_err = 0.0f64;
    let mut sse = 0.0;
    let mut count = 0u32;
    for &t3 in tris {
        let p = t3.map(|i| geo.uv(i));
        let a = (p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[1].1 - p[0].1) * (p[2].0 - p[0].0);
        if a <= 0 {
            return Err(format!("triangle {t3:?} is not counter-clockwise"));
        }
        area2 += a;
        for e in 0..3 {
            let (x, y, z) = (t3[e], t3[(e + 1) % 3], t3[(e + 2) % 3]);
            if let Some(q) = find_edge(y, x)
                && geo.incircle(x, y, z, q, &mut st) > 0.0
            {
                return Err(format!("edge ({x}, {y}) is not Delaunay: {q} is inside the circle of {t3:?}"));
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
    if area2 != full {
        return Err(format!("the triangles cover {area2}/2 of the grid's {full}/2"));
    }
    let valid = g.heights.iter().filter(|h| !h.is_nan()).count() as u32;
    let vertices_valid = vertices.iter().filter(|&&v| !g.heights[v as usize].is_nan()).count() as u32;
    if count + vertices_valid != valid {
        return Err(format!("{count} samples owned by triangles + {vertices_valid} vertices != {valid} valid samples"));
    }
    // the build's figures are in the grid's units; the scans here in the build's (scaled) ones
    let max_err = geo.unscale(max_err);
    if (max_err - l.max_error).abs() > 1e-9 * (1.0 + max_err) {
        return Err(format!("the version reports max error {} but the samples give {max_err}", l.max_error));
    }
    let rmse = geo.unscale((sse / f64::from(valid.max(1))).sqrt());
    if (rmse - l.rmse).abs() > 1e-6 * (1.0 + rmse) {
        return Err(format!("the version reports RMSE {} but the samples give {rmse}", l.rmse));
    }
    Ok(())
}
