//! The exact check of a Delaunay triangulation.

use super::{Point, in_circle, orient, scaled, strictly_between, validate};
use std::collections::{HashMap, HashSet};

type Edges = HashMap<(u32, u32), u32>;

/// Checks, exactly, that `triangles` is a Delaunay triangulation of `points`: every triangle
/// counter-clockwise; every edge in one or two triangles, oppositely oriented; the boundary one
/// convex cycle (collinear vertices allowed) winding once; every point a vertex or equal to one;
/// and every interior edge locally Delaunay (the opposite vertex not strictly inside the
/// circumcircle), which for a triangulation of the hull means every circumcircle is empty. The
/// points are read scaled by the exact power of two a build uses.
///
/// # Errors
/// A line naming the first failure.
pub fn verify(points: &[Point], triangles: &[[u32; 3]]) -> Result<(), String> {
    // the tests read the points scaled by the build's exact power of two (tiny or huge
    // coordinates would underflow or overflow the determinants' products otherwise)
    let k = validate(points).map_err(|e| e.to_string())?;
    let scaled = scaled(points, k);
    let points: &[Point] = &scaled;
    let edges = oriented_edges(points, triangles)?;
    let next = locally_delaunay(points, &edges)?;
    if !triangles.is_empty() {
        convex_boundary(points, &next)?;
        covers(points, triangles, edges.len(), next.len())?;
    }
    Ok(())
}

fn at(points: &[Point], i: u32) -> Result<&Point, String> {
    points.get(i as usize).ok_or_else(|| format!("vertex {i} is not a point (of {})", points.len()))
}

/// Every triangle counter-clockwise, every oriented edge in one triangle: edge -> opposite vertex.
fn oriented_edges(points: &[Point], triangles: &[[u32; 3]]) -> Result<Edges, String> {
    let mut n = 0u64;
    let mut edges = Edges::with_capacity(triangles.len() * 3);
    for t in triangles {
        if orient(at(points, t[0])?, at(points, t[1])?, at(points, t[2])?, &mut n) <= 0 {
            return Err(format!("triangle {t:?} is not counter-clockwise"));
        }
        for k in 0..3 {
            if edges.insert((t[k], t[(k + 1) % 3]), t[(k + 2) % 3]).is_some() {
                return Err(format!("edge ({}, {}) is in two triangles the same way", t[k], t[(k + 1) % 3]));
            }
        }
    }
    Ok(edges)
}

/// Every interior edge locally Delaunay; returns the boundary edges (no twin) as start -> end.
fn locally_delaunay(points: &[Point], edges: &Edges) -> Result<HashMap<u32, u32>, String> {
    let mut n = 0u64;
    let mut next = HashMap::new();
    for (&(a, b), &c) in edges {
        match edges.get(&(b, a)) {
            Some(&d) => {
                if a < b && in_circle(at(points, a)?, at(points, b)?, at(points, c)?, at(points, d)?, &mut n) {
                    return Err(format!(
                        "edge ({a}, {b}) is not locally Delaunay: {d} is inside the circle of ({a}, {b}, {c})"
                    ));
                }
            }
            None => {
                if next.insert(a, b).is_some() {
                    return Err(format!("vertex {a} starts two boundary edges"));
                }
            }
        }
    }
    Ok(next)
}

/// The boundary is one cycle, turning left (or going straight on) at every vertex, winding once.
fn convex_boundary(points: &[Point], next: &HashMap<u32, u32>) -> Result<(), String> {
    let mut n = 0u64;
    let Some(&s) = next.keys().min() else { return Err("no boundary".into()) };
    let (mut x, mut count, mut turn) = (s, 0usize, 0i64);
    let mut prev: Option<u32> = None;
    loop {
        let y = *next.get(&x).ok_or_else(|| format!("the boundary stops at {x}"))?;
        if let Some(w) = prev {
            match orient(at(points, w)?, at(points, x)?, at(points, y)?, &mut n) {
                -1 => return Err(format!("the boundary turns right at {x}: not convex")),
                0 if !strictly_between(at(points, w)?, at(points, y)?, at(points, x)?) => {
                    return Err(format!("the boundary turns back at {x}"));
                }
                1 => turn += 1,
                _ => {}
            }
        }
        count += 1;
        prev = Some(x);
        x = y;
        if x == s || count > next.len() {
            break;
        }
    }
    // the turn at the start
    if let Some(w) = prev
        && orient(at(points, w)?, at(points, s)?, at(points, next[&s])?, &mut n) < 0
    {
        return Err(format!("the boundary turns right at {s}: not convex"));
    }
    if count != next.len() {
        return Err(format!("the boundary is {} edges, not one cycle of {count}", next.len()));
    }
    if turn < 2 {
        return Err("the boundary does not wind around".into());
    }
    Ok(())
}

/// A disk by Euler (V - E + F = 1), and every point a vertex or equal to one.
fn covers(points: &[Point], triangles: &[[u32; 3]], oriented: usize, boundary: usize) -> Result<(), String> {
    let mut verts: Vec<u32> = triangles.iter().flatten().copied().collect();
    verts.sort_unstable();
    verts.dedup();
    let e_count = (oriented + boundary) / 2;
    if verts.len() as i64 - e_count as i64 + triangles.len() as i64 != 1 {
        return Err(format!("not a disk: {} vertices, {e_count} edges, {} triangles", verts.len(), triangles.len()));
    }
    let key = |p: &Point| ((p[0] + 0.0).to_bits(), (p[1] + 0.0).to_bits());
    let mut have: HashSet<(u64, u64)> = HashSet::with_capacity(verts.len());
    for &v in &verts {
        have.insert(key(at(points, v)?));
    }
    if let Some(i) = points.iter().position(|p| !have.contains(&key(p))) {
        return Err(format!("point {i} is not a vertex"));
    }
    Ok(())
}
