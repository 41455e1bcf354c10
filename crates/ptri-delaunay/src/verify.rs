//! The exact check of a Delaunay triangulation.

use super::{Point, in_circle, orient, scaled, strictly_between, validate};
use std::collections::{HashMap, HashSet};

type Edges = HashMap<(u32, u32), u32>;

/// The first invariant a triangulation breaks, by name (as rpds's `InvariantViolation`), so a test
/// can say which one; its `Display` is the line the CLI and the package print.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Violation {
    /// The points themselves are bad (a non-finite coordinate, too many).
    Input(String),
    /// A triangle names a vertex that is no point.
    NoSuchPoint {
        /// The vertex.
        vertex: u32,
        /// How many points there are.
        points: usize,
    },
    /// A triangle is clockwise or flat.
    NotCounterClockwise([u32; 3]),
    /// An oriented edge is in two triangles.
    EdgeTwice(u32, u32),
    /// An interior edge whose opposite vertex is strictly inside the other triangle's circle.
    NotLocallyDelaunay {
        /// The edge.
        edge: (u32, u32),
        /// The triangle's third vertex.
        third: u32,
        /// The vertex inside its circle.
        inside: u32,
    },
    /// Two boundary edges start at one vertex.
    BoundaryBranches(u32),
    /// There is no boundary.
    NoBoundary,
    /// The boundary stops at a vertex.
    BoundaryStops(u32),
    /// The boundary turns right (not convex) at a vertex.
    TurnsRight(u32),
    /// The boundary turns back on itself at a vertex.
    TurnsBack(u32),
    /// The boundary edges are not one cycle.
    NotOneCycle {
        /// Boundary edges.
        edges: usize,
        /// The cycle's length.
        cycle: usize,
    },
    /// The boundary does not wind around once.
    DoesNotWind,
    /// Not a disk by Euler's formula.
    NotADisk {
        /// Vertices.
        vertices: usize,
        /// Edges.
        edges: usize,
        /// Triangles.
        triangles: usize,
    },
    /// A point is neither a vertex nor equal to one.
    MissingPoint(usize),
}

impl std::fmt::Display for Violation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Violation::Input(m) => f.write_str(m),
            Violation::NoSuchPoint { vertex, points } => write!(f, "vertex {vertex} is not a point (of {points})"),
            Violation::NotCounterClockwise(t) => write!(f, "triangle {t:?} is not counter-clockwise"),
            Violation::EdgeTwice(a, b) => write!(f, "edge ({a}, {b}) is in two triangles the same way"),
            Violation::NotLocallyDelaunay { edge: (a, b), third, inside } => {
                write!(
                    f,
                    "edge ({a}, {b}) is not locally Delaunay: {inside} is inside the circle of ({a}, {b}, {third})"
                )
            }
            Violation::BoundaryBranches(a) => write!(f, "vertex {a} starts two boundary edges"),
            Violation::NoBoundary => f.write_str("no boundary"),
            Violation::BoundaryStops(x) => write!(f, "the boundary stops at {x}"),
            Violation::TurnsRight(x) => write!(f, "the boundary turns right at {x}: not convex"),
            Violation::TurnsBack(x) => write!(f, "the boundary turns back at {x}"),
            Violation::NotOneCycle { edges, cycle } => {
                write!(f, "the boundary is {edges} edges, not one cycle of {cycle}")
            }
            Violation::DoesNotWind => f.write_str("the boundary does not wind around"),
            Violation::NotADisk { vertices, edges, triangles } => {
                write!(f, "not a disk: {vertices} vertices, {edges} edges, {triangles} triangles")
            }
            Violation::MissingPoint(i) => write!(f, "point {i} is not a vertex"),
        }
    }
}

impl std::error::Error for Violation {}

/// Checks, exactly, that `triangles` is a Delaunay triangulation of `points`: every triangle
/// counter-clockwise; every edge in one or two triangles, oppositely oriented; the boundary one
/// convex cycle (collinear vertices allowed) winding once; every point a vertex or equal to one;
/// and every interior edge locally Delaunay (the opposite vertex not strictly inside the
/// circumcircle), which for a triangulation of the hull means every circumcircle is empty. The
/// points are read scaled by the exact power of two a build uses.
///
/// # Errors
/// The first [`Violation`].
pub fn verify(points: &[Point], triangles: &[[u32; 3]]) -> Result<(), Violation> {
    // the tests read the points scaled by the build's exact power of two (tiny or huge
    // coordinates would underflow or overflow the determinants' products otherwise)
    let k = validate(points).map_err(|e| Violation::Input(e.to_string()))?;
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

fn at(points: &[Point], i: u32) -> Result<&Point, Violation> {
    points.get(i as usize).ok_or(Violation::NoSuchPoint { vertex: i, points: points.len() })
}

/// Every triangle counter-clockwise, every oriented edge in one triangle: edge -> opposite vertex.
fn oriented_edges(points: &[Point], triangles: &[[u32; 3]]) -> Result<Edges, Violation> {
    let mut n = 0u64;
    let mut edges = Edges::with_capacity(triangles.len() * 3);
    for t in triangles {
        if orient(at(points, t[0])?, at(points, t[1])?, at(points, t[2])?, &mut n) <= 0 {
            return Err(Violation::NotCounterClockwise(*t));
        }
        for k in 0..3 {
            if edges.insert((t[k], t[(k + 1) % 3]), t[(k + 2) % 3]).is_some() {
                return Err(Violation::EdgeTwice(t[k], t[(k + 1) % 3]));
            }
        }
    }
    Ok(edges)
}

/// Every interior edge locally Delaunay; returns the boundary edges (no twin) as start -> end.
fn locally_delaunay(points: &[Point], edges: &Edges) -> Result<HashMap<u32, u32>, Violation> {
    let mut n = 0u64;
    let mut next = HashMap::new();
    for (&(a, b), &c) in edges {
        match edges.get(&(b, a)) {
            Some(&d) => {
                if a < b && in_circle(at(points, a)?, at(points, b)?, at(points, c)?, at(points, d)?, &mut n) {
                    return Err(Violation::NotLocallyDelaunay { edge: (a, b), third: c, inside: d });
                }
            }
            None => {
                if next.insert(a, b).is_some() {
                    return Err(Violation::BoundaryBranches(a));
                }
            }
        }
    }
    Ok(next)
}

/// The boundary is one cycle, turning left (or going straight on) at every vertex, winding once.
fn convex_boundary(points: &[Point], next: &HashMap<u32, u32>) -> Result<(), Violation> {
    let mut n = 0u64;
    let Some(&s) = next.keys().min() else { return Err(Violation::NoBoundary) };
    let (mut x, mut count, mut turn) = (s, 0usize, 0i64);
    let mut prev: Option<u32> = None;
    loop {
        let y = *next.get(&x).ok_or(Violation::BoundaryStops(x))?;
        if let Some(w) = prev {
            match orient(at(points, w)?, at(points, x)?, at(points, y)?, &mut n) {
                -1 => return Err(Violation::TurnsRight(x)),
                0 if !strictly_between(at(points, w)?, at(points, y)?, at(points, x)?) => {
                    return Err(Violation::TurnsBack(x));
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
        return Err(Violation::TurnsRight(s));
    }
    if count != next.len() {
        return Err(Violation::NotOneCycle { edges: next.len(), cycle: count });
    }
    if turn < 2 {
        return Err(Violation::DoesNotWind);
    }
    Ok(())
}

/// A disk by Euler (V - E + F = 1), and every point a vertex or equal to one.
fn covers(points: &[Point], triangles: &[[u32; 3]], oriented: usize, boundary: usize) -> Result<(), Violation> {
    let mut verts: Vec<u32> = triangles.iter().flatten().copied().collect();
    verts.sort_unstable();
    verts.dedup();
    let e_count = (oriented + boundary) / 2;
    if verts.len() as i64 - e_count as i64 + triangles.len() as i64 != 1 {
        return Err(Violation::NotADisk { vertices: verts.len(), edges: e_count, triangles: triangles.len() });
    }
    let key = |p: &Point| ((p[0] + 0.0).to_bits(), (p[1] + 0.0).to_bits());
    let mut have: HashSet<(u64, u64)> = HashSet::with_capacity(verts.len());
    for &v in &verts {
        have.insert(key(at(points, v)?));
    }
    if let Some(i) = points.iter().position(|p| !have.contains(&key(p))) {
        return Err(Violation::MissingPoint(i));
    }
    Ok(())
}
