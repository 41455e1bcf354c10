//! The set-up before the first step (input checks, the first tetrahedron and its center, the
//! lower-dimensional results) and the types a step reports: a face's data on the complex, a
//! step's record, the work counts. The step itself is `engine`'s.

use crate::kernel::Center;
use crate::kernel::{self, orient};
use crate::{HullError, Point};
use ptri_complex::{Complex, Simplex};
use std::sync::Arc;

/// The data of a hull face: a stable id (unique within a history and its futures) and the pending
/// points whose ray from the center leaves the hull through this face.
#[derive(Clone, Debug)]
pub struct FaceData {
    /// The face's id.
    pub id: u32,
    /// Pending points above this face (input indices); `None` when there are none.
    pub points: Option<Arc<[u32]>>,
}

impl FaceData {
    /// The pending points, possibly empty.
    #[must_use]
    pub fn points(&self) -> &[u32] {
        self.points.as_deref().unwrap_or(&[])
    }
}

/// The complex of a hull: faces oriented counter-clockwise seen from outside.
pub type HullComplex<B> = Complex<FaceData, B>;

/// What one step did: enough to animate it, and to replay it exactly.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StepRecord {
    /// The light source (an input index), now a hull vertex.
    pub light: u32,
    /// The face the light source was kept on.
    pub first_face: [u32; 3],
    /// The faces removed (the lit faces), counter-clockwise from outside.
    pub removed: Vec<[u32; 3]>,
    /// The tent faces added, `(u, v, light)` for each horizon edge, in horizon order.
    pub added: Vec<[u32; 3]>,
    /// The id of the first added face; the others follow in order.
    pub first_face_id: u32,
    /// The horizon as a cycle of oriented edges `(u, v)`.
    pub horizon: Vec<[u32; 2]>,
    /// Points discarded in this step (inside the new hull).
    pub discarded: u32,
}

/// Per-build counts of the hull's own work.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct WorkCounts {
    /// Faces visited (lit faces processed).
    pub faces_visited: u64,
    /// Points discarded as inside.
    pub points_discarded: u64,
    /// Point moves (a pending point pushed across a lit face).
    pub point_moves: u64,
}

pub(crate) fn tri(v: [u32; 3]) -> Simplex {
    Simplex::from_ids(v).expect("hull faces have distinct vertices")
}

/// Checks every coordinate; the first bad one is reported by index. Every finite coordinate is
/// accepted: the predicates are exact on all of them ([`ptri_geom::exact`]).
pub(crate) fn validate(points: &[Point]) -> Result<(), HullError> {
    check_coordinates(points, u32::MAX as usize).map(|_| ())
}

/// Fewer than `limit` points, every coordinate finite ([`ptri_geom::coords::check`]): the
/// smallest nonzero and the largest magnitude.
pub(crate) fn check_coordinates<const D: usize>(points: &[[f64; D]], limit: usize) -> Result<(f64, f64), HullError> {
    Ok(ptri_geom::coords::check(points, limit)?)
}

/// The shape of a point set that has no 3D hull.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Degenerate {
    /// No points.
    Empty,
    /// All points equal: the first one's index.
    Point(u32),
    /// All points on a line: the two extreme points (lexicographically smallest, largest).
    Segment([u32; 2]),
    /// All points in a plane: the extreme points in counter-clockwise order when projected onto the
    /// coordinate plane `axes` (the two axes kept), no three collinear.
    Polygon {
        /// The hull's vertices, counter-clockwise in the projection.
        vertices: Vec<u32>,
        /// The two coordinate axes of the projection (`[0, 1]` = xy, `[1, 2]` = yz, `[2, 0]` = zx).
        axes: [usize; 2],
    },
}

impl Degenerate {
    /// The result's dimension: -1 empty, 0 a point, 1 a segment, 2 a polygon.
    #[must_use]
    pub fn dimension(&self) -> i32 {
        match self {
            Degenerate::Empty => -1,
            Degenerate::Point(_) => 0,
            Degenerate::Segment(_) => 1,
            Degenerate::Polygon { .. } => 2,
        }
    }

    /// Its vertices (input indices; a polygon's counter-clockwise in its projection).
    #[must_use]
    pub fn vertices(&self) -> &[u32] {
        match self {
            Degenerate::Empty => &[],
            Degenerate::Point(i) => std::slice::from_ref(i),
            Degenerate::Segment(s) => s,
            Degenerate::Polygon { vertices, .. } => vertices,
        }
    }

    /// Its kind in a word: `empty`, `point`, `segment` or `polygon`.
    #[must_use]
    pub fn kind(&self) -> &'static str {
        ["empty", "point", "segment", "polygon"][(self.dimension() + 1) as usize]
    }
}

fn lex_less(a: &Point, b: &Point) -> bool {
    a.partial_cmp(b) == Some(std::cmp::Ordering::Less)
}

/// Four affinely independent input points, or the lower-dimensional hull.
pub(crate) fn initial_simplex(pts: &[Point]) -> Result<[u32; 4], Degenerate> {
    if pts.is_empty() {
        return Err(Degenerate::Empty);
    }
    let (mut i0, mut i1) = (0usize, 0usize);
    for (i, p) in pts.iter().enumerate() {
        if lex_less(p, &pts[i0]) {
            i0 = i;
        }
        if lex_less(&pts[i1], p) {
            i1 = i;
        }
    }
    if pts[i0] == pts[i1] {
        return Err(Degenerate::Point(i0 as u32));
    }
    let (a, b) = (pts[i0], pts[i1]);
    let collinear = |q: &Point| (0..3).all(|i| kernel::orient2(&a, &b, q, i, (i + 1) % 3) == 0);
    // the point farthest from the line (a, b), in floating point, checked exactly
    let d = sub(&b, &a);
    let far = |q: &Point| norm2(&cross(&d, &sub(q, &a)));
    let i2 = argmax(pts, far).filter(|&i| !collinear(&pts[i])).or_else(|| pts.iter().position(|q| !collinear(q)));
    let Some(i2) = i2 else {
        return Err(Degenerate::Segment([i0 as u32, i1 as u32]));
    };
    let c = pts[i2];
    let n = cross(&d, &sub(&c, &a));
    let height = |q: &Point| dot(&n, &sub(q, &a)).abs();
    let i3 = argmax(pts, height)
        .filter(|&i| orient(&a, &b, &c, &pts[i]) != 0)
        .or_else(|| pts.iter().position(|q| orient(&a, &b, &c, q) != 0));
    match i3 {
        Some(i3) => Ok([i0 as u32, i1 as u32, i2 as u32, i3 as u32]),
        None => Err(planar_hull(pts, &a, &b, &c)),
    }
}

/// The convex polygon of coplanar points (Andrew's monotone chain with exact `orient2d`).
fn planar_hull(pts: &[Point], a: &Point, b: &Point, c: &Point) -> Degenerate {
    let axes =
        [[0, 1], [1, 2], [2, 0]].into_iter().find(|&[i, j]| kernel::orient2(a, b, c, i, j) != 0).unwrap_or([0, 1]);
    let [i, j] = axes;
    let mut idx: Vec<u32> = (0..pts.len() as u32).collect();
    let key = |k: &u32| (pts[*k as usize][i], pts[*k as usize][j]);
    idx.sort_by(|x, y| key(x).partial_cmp(&key(y)).unwrap_or(std::cmp::Ordering::Equal));
    idx.dedup_by(|x, y| key(x) == key(y));
    let turn = |o: u32, p: u32, q: u32| kernel::orient2(&pts[o as usize], &pts[p as usize], &pts[q as usize], i, j);
    let mut hull: Vec<u32> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &u32>> =
            if pass == 0 { Box::new(idx.iter()) } else { Box::new(idx.iter().rev()) };
        for &k in iter {
            while hull.len() >= start + 2 && turn(hull[hull.len() - 2], hull[hull.len() - 1], k) <= 0 {
                hull.pop();
            }
            hull.push(k);
        }
        hull.pop();
    }
    Degenerate::Polygon { vertices: hull, axes }
}

fn argmax(pts: &[Point], f: impl Fn(&Point) -> f64) -> Option<usize> {
    let mut best = None;
    let mut best_v = 0.0;
    for (i, p) in pts.iter().enumerate() {
        let v = f(p);
        if v > best_v {
            best_v = v;
            best = Some(i);
        }
    }
    best
}

pub(crate) fn sub(a: &Point, b: &Point) -> Point {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn cross(a: &Point, b: &Point) -> Point {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
fn dot(a: &Point, b: &Point) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn norm2(a: &Point) -> f64 {
    dot(a, a)
}

/// The four outward faces of the tetrahedron `t`, and a center strictly inside it: a double point
/// where one of a few candidates near the centroid is inside (checked exactly), else the symbolic
/// center of [`Center`] (a sliver can hold no double point: exact either way).
pub(crate) fn tetrahedron(pts: &[Point], t: [u32; 4]) -> ([[u32; 3]; 4], Center) {
    let [a, mut b, mut c, d] = t;
    let at = |i: u32| &pts[i as usize];
    if orient(at(a), at(b), at(c), at(d)) > 0 {
        std::mem::swap(&mut b, &mut c);
    }
    let faces = [[a, b, c], [a, d, b], [b, d, c], [c, d, a]];
    let (pa, pb, pc, pd) = (at(a), at(b), at(c), at(d));
    let mut candidates = vec![[
        ((pa[0] + pb[0]) + (pc[0] + pd[0])) / 4.0,
        ((pa[1] + pb[1]) + (pc[1] + pd[1])) / 4.0,
        ((pa[2] + pb[2]) + (pc[2] + pd[2])) / 4.0,
    ]];
    for w in [
        [0.25, 0.25, 0.25, 0.25],
        [0.4, 0.2, 0.2, 0.2],
        [0.2, 0.4, 0.2, 0.2],
        [0.2, 0.2, 0.4, 0.2],
        [0.2, 0.2, 0.2, 0.4],
    ] {
        candidates.push([0, 1, 2].map(|k| w[0] * pa[k] + w[1] * pb[k] + w[2] * pc[k] + w[3] * pd[k]));
    }
    // a sum may overflow near ±MAX: only finite candidates (the weighted ones do not overflow)
    for cen in candidates.into_iter().filter(|c| c.iter().all(|x| x.is_finite())) {
        if faces.iter().all(|f| orient(at(f[0]), at(f[1]), at(f[2]), &cen) < 0) {
            return (faces, Center::point(cen));
        }
    }
    let center = Center { at: *pa, toward: Some([*pb, *pc, *pd]) };
    debug_assert!(faces.iter().all(|f| center.side_of(at(f[0]), at(f[1]), at(f[2])) < 0));
    (faces, center)
}
