//! One bulldozer step, and the set-up before the first one.
//!
//! The step follows G. E. Blelloch et al., *Persistent Triangulations* (JFP 2001), Section 3, as
//! made precise in `docs/bulldozer.md`:
//!
//! ```text
//!                 p  (light source)               the lit faces V (p on or above their planes)
//!               / | \                             are removed; each horizon edge (u, v) gets a
//!             /   |   \                           tent face (u, v, p). Points on lit faces are
//!    ------ u --- w --- v ------   horizon        walked across V in a topological order of the
//!          unlit   lit    unlit                   DAG of lit edges, away from p, to the horizon
//!                                                 edge whose tent face their ray now leaves by.
//!                  c  (center, strictly inside every hull)
//! ```

use crate::kernel::Center;
use crate::kernel::{self, orient, orient_perturbed, push_side};
use crate::{HullError, Point};
use ptri_complex::backend::Backend;
use ptri_complex::{Complex, Simplex, Vertex};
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

/// Marks per face id (reset per step by an epoch counter) and buffers reused from step to step.
#[derive(Default)]
pub(crate) struct Scratch {
    mark: Vec<u64>,
    epoch: u64,
    lit: Vec<Lit>,
    order: Vec<usize>,
    indeg: Vec<u8>,
}

const UNLIT: u64 = 0xffff_ffff;

fn mark_get(mark: &[u64], epoch: u64, id: u32) -> Option<u64> {
    let m = *mark.get(id as usize)?;
    (m >> 32 == epoch & 0xffff_ffff && m != 0).then_some(m & 0xffff_ffff)
}

fn mark_set(mark: &mut Vec<u64>, epoch: u64, id: u32, v: u64) {
    let i = id as usize;
    if i >= mark.len() {
        mark.resize((i + 1).max(mark.len() * 2), 0);
    }
    mark[i] = ((epoch & 0xffff_ffff) << 32) | (v & 0xffff_ffff);
}

#[derive(Default)]
struct Lit {
    v: [u32; 3],
    data: Option<FaceData>,
    /// Lit neighbour across edge k = (v[k], v[k+1]), or NONE.
    nbr: [u32; 3],
    /// +1: the arc across edge k leaves this face; -1: it enters.
    dir: [i8; 3],
    incoming: Vec<u32>,
    /// Points kept on the tent face over edge k (a horizon edge).
    tent: [Vec<u32>; 3],
}

impl Lit {
    fn reset(&mut self, v: [u32; 3], data: FaceData) {
        self.v = v;
        self.data = Some(data);
        self.nbr = [NONE; 3];
        self.dir = [0; 3];
        self.incoming.clear();
        for t in &mut self.tent {
            t.clear();
        }
    }
}

const NONE: u32 = u32::MAX;

/// How a lit face sends a point on: across its one outgoing edge, or by one or two tests.
enum Chooser {
    One(usize),
    /// Edges k and k+1 leave, sharing vertex w; points on v[k]'s side of (c, p, w) take edge k.
    Two {
        k: usize,
        w: Point,
        reference: i32,
    },
    /// The source face: sectors cut by the planes (c, p, x), (c, p, y), (c, p, z).
    Three {
        v: [Point; 3],
        r_xy: i32,
        r_yx: i32,
        r_zx: i32,
    },
}

impl Chooser {
    fn new(v: [&Point; 3], dir: [i8; 3], c: &Center, p: &Point) -> Chooser {
        let outs = [dir[0] > 0, dir[1] > 0, dir[2] > 0];
        match outs.iter().filter(|&&o| o).count() {
            1 => Chooser::One(outs.iter().position(|&o| o).unwrap_or(0)),
            2 => {
                let missing = outs.iter().position(|&o| !o).unwrap_or(0);
                let k = (missing + 1) % 3;
                let (x, w) = (v[k], v[(k + 1) % 3]);
                Chooser::Two { k, w: *w, reference: push_side(c, p, w, x) }
            }
            _ => Chooser::Three {
                v: [*v[0], *v[1], *v[2]],
                r_xy: push_side(c, p, v[0], v[1]),
                r_yx: push_side(c, p, v[1], v[0]),
                r_zx: push_side(c, p, v[2], v[0]),
            },
        }
    }

    fn edge(&self, c: &Center, p: &Point, q: &Point) -> usize {
        match self {
            Chooser::One(k) => *k,
            Chooser::Two { k, w, reference } => {
                if push_side(c, p, w, q) == *reference {
                    *k
                } else {
                    (k + 1) % 3
                }
            }
            Chooser::Three { v, r_xy, r_yx, r_zx } => {
                if push_side(c, p, &v[0], q) == *r_xy {
                    if push_side(c, p, &v[1], q) == *r_yx { 0 } else { 1 }
                } else if push_side(c, p, &v[2], q) == *r_zx {
                    2
                } else {
                    1
                }
            }
        }
    }
}

/// The outcome of one step, for the builder's bookkeeping.
pub(crate) struct StepOutcome {
    pub record: StepRecord,
    /// Ids of removed faces that had points.
    pub removed_ids: Vec<u32>,
    /// Added faces that have points, with their data.
    pub added_with_points: Vec<([u32; 3], FaceData)>,
    pub work: WorkCounts,
}

/// Runs one step on `complex` (changed in place): light source `p`, kept on face `f0`. Four
/// phases: the lit faces ([`lit_faces`]), the DAG of arcs between them ([`orient_arcs`]), the
/// points pushed outward in the DAG's order ([`push_points`]), and the lit faces replaced by the
/// tent in one complex operation ([`raise_tent`]).
#[allow(clippy::too_many_arguments)]
pub(crate) fn apply_step<B: Backend>(
    complex: &mut HullComplex<B>,
    pts: &[Point],
    c: &Center,
    p: u32,
    f0: [u32; 3],
    first_face_id: u32,
    data0: Option<FaceData>,
    scratch: &mut Scratch,
) -> Result<StepOutcome, HullError> {
    let data0 = match data0 {
        Some(d) => d,
        None => complex
            .data(&tri(f0))
            .cloned()
            .ok_or_else(|| HullError::Internal(format!("face {f0:?} of light source {p} is not in the hull")))?,
    };
    scratch.epoch += 1;
    let Scratch { mark, epoch, lit, order, indeg } = scratch;
    let n = lit_faces(complex, pts, p, f0, data0, mark, *epoch, lit)?;
    let lit = &mut lit[..n];
    orient_arcs(lit, indeg, pts, c, p);
    let work = push_points(lit, order, indeg, pts, c, p)?;
    raise_tent(complex, lit, p, f0, first_face_id, work)
}

/// Phase 1: the lit faces, by a search from `f0` (`p` is on or above each of them), into `lit`;
/// returns how many. Each lit face's neighbour across edge `k` is noted in `nbr[k]`.
#[allow(clippy::too_many_arguments)]
fn lit_faces<B: Backend>(
    complex: &HullComplex<B>,
    pts: &[Point],
    p: u32,
    f0: [u32; 3],
    data0: FaceData,
    mark: &mut Vec<u64>,
    epoch: u64,
    lit: &mut Vec<Lit>,
) -> Result<usize, HullError> {
    let pp = &pts[p as usize];
    let at = |i: u32| &pts[i as usize];
    let mut n = 0usize;
    let push_lit = |lit: &mut Vec<Lit>, n: &mut usize, v: [u32; 3], d: FaceData| {
        if *n == lit.len() {
            lit.push(Lit::default());
        }
        lit[*n].reset(v, d);
        *n += 1;
    };
    mark_set(mark, epoch, data0.id, 0);
    push_lit(lit, &mut n, f0, data0);
    let mut i = 0;
    while i < n {
        let v = lit[i].v;
        for k in 0..3 {
            if lit[i].nbr[k] != NONE {
                continue; // the face it was reached from
            }
            let (a, b) = (v[k], v[(k + 1) % 3]);
            let (w, g) = complex
                .find_edge(Vertex::from_id(b), Vertex::from_id(a))
                .ok_or_else(|| HullError::Internal(format!("edge ({b}, {a}) has no face")))?;
            match mark_get(mark, epoch, g.id) {
                Some(UNLIT) => {}
                Some(j) => lit[i].nbr[k] = j as u32,
                None => {
                    let gv = [b, a, w.id()];
                    if orient(at(gv[0]), at(gv[1]), at(gv[2]), pp) >= 0 {
                        let j = n as u32;
                        mark_set(mark, epoch, g.id, u64::from(j));
                        let g = g.clone();
                        push_lit(lit, &mut n, gv, g);
                        lit[i].nbr[k] = j;
                        lit[j as usize].nbr[0] = i as u32;
                    } else {
                        mark_set(mark, epoch, g.id, UNLIT);
                    }
                }
            }
        }
        i += 1;
    }
    Ok(n)
}

/// Phase 2: the DAG: one test `orient(c, u, v, p)` per lit edge orients it away from `p`'s side;
/// `indeg` gets each face's incoming arcs.
fn orient_arcs(lit: &mut [Lit], indeg: &mut Vec<u8>, pts: &[Point], c: &Center, p: u32) {
    let pp = &pts[p as usize];
    let at = |i: u32| &pts[i as usize];
    let n = lit.len();
    indeg.clear();
    indeg.resize(n, 0);
    for i in 0..n {
        for k in 0..3 {
            let j = lit[i].nbr[k];
            if j == NONE {
                lit[i].dir[k] = 1; // horizon edges only receive arcs
                continue;
            }
            let j = j as usize;
            if j < i {
                let kj = (0..3).find(|&kk| lit[j].nbr[kk] == i as u32).unwrap_or(0);
                lit[i].dir[k] = -lit[j].dir[kj];
            } else {
                let (a, b) = (lit[i].v[k], lit[i].v[(k + 1) % 3]);
                lit[i].dir[k] = if orient_perturbed(c, at(a), at(b), pp) > 0 { 1 } else { -1 };
            }
            if lit[i].dir[k] < 0 {
                indeg[i] += 1;
            }
        }
    }
}

/// Phase 3: the lit faces visited in topological order, each pushing its points (its own and
/// those pushed into it) across the edge their ray leaves by: to the next lit face, onto the tent
/// face over a horizon edge, or inside (discarded).
fn push_points(
    lit: &mut [Lit],
    order: &mut Vec<usize>,
    indeg: &mut [u8],
    pts: &[Point],
    c: &Center,
    p: u32,
) -> Result<WorkCounts, HullError> {
    let pp = &pts[p as usize];
    let at = |i: u32| &pts[i as usize];
    let n = lit.len();
    order.clear();
    order.extend((0..n).filter(|&i| indeg[i] == 0));
    if order.len() != 1 {
        return Err(HullError::Internal(format!("{} sources in the lit DAG of step {p}", order.len())));
    }
    let mut work = WorkCounts::default();
    let mut discarded = 0u32;
    let mut head = 0;
    while head < order.len() {
        let i = order[head];
        head += 1;
        work.faces_visited += 1;
        let v = lit[i].v;
        let dir = lit[i].dir;
        let nbr = lit[i].nbr;
        let chooser = Chooser::new([at(v[0]), at(v[1]), at(v[2])], dir, c, pp);
        let own = lit[i].data.as_ref().and_then(|d| d.points.clone());
        let incoming = std::mem::take(&mut lit[i].incoming);
        for &q in own.as_deref().unwrap_or(&[]).iter().chain(incoming.iter()) {
            if q == p {
                continue;
            }
            let qq = at(q);
            let k = chooser.edge(c, pp, qq);
            let j = nbr[k];
            if j != NONE {
                work.point_moves += 1;
                lit[j as usize].incoming.push(q);
            } else if orient(at(v[k]), at(v[(k + 1) % 3]), pp, qq) > 0 {
                lit[i].tent[k].push(q);
            } else {
                discarded += 1;
            }
        }
        lit[i].incoming = incoming; // keep the buffer
        for k in 0..3 {
            let j = nbr[k];
            if dir[k] > 0 && j != NONE {
                indeg[j as usize] -= 1;
                if indeg[j as usize] == 0 {
                    order.push(j as usize);
                }
            }
        }
    }
    if order.len() != n {
        return Err(HullError::Internal(format!("the lit DAG of step {p} has a cycle")));
    }
    work.points_discarded = u64::from(discarded);
    Ok(work)
}

/// Phase 4: the lit faces replaced by the tent, in horizon order: one complex operation.
fn raise_tent<B: Backend>(
    complex: &mut HullComplex<B>,
    lit: &mut [Lit],
    p: u32,
    f0: [u32; 3],
    first_face_id: u32,
    work: WorkCounts,
) -> Result<StepOutcome, HullError> {
    let discarded = work.points_discarded as u32;
    let removed: Vec<[u32; 3]> = lit.iter().map(|f| f.v).collect();
    let removed_ids: Vec<u32> =
        lit.iter().filter_map(|f| f.data.as_ref().filter(|d| d.points.is_some()).map(|d| d.id)).collect();
    let mut horizon_edges: Vec<(usize, usize)> = lit
        .iter()
        .enumerate()
        .flat_map(|(i, f)| (0..3).filter(move |&k| f.nbr[k] == NONE).map(move |k| (i, k)))
        .collect();
    order_cycle(lit, &mut horizon_edges);
    let mut added = Vec::with_capacity(horizon_edges.len());
    let mut horizon = Vec::with_capacity(horizon_edges.len());
    let mut added_with_points = Vec::new();
    let mut tent = Vec::with_capacity(horizon_edges.len());
    for (id, (i, k)) in (first_face_id..).zip(horizon_edges) {
        let (a, b) = (lit[i].v[k], lit[i].v[(k + 1) % 3]);
        let pts_k = &lit[i].tent[k];
        let face = [a, b, p];
        let data = FaceData { id, points: (!pts_k.is_empty()).then(|| Arc::from(pts_k.as_slice())) };
        if data.points.is_some() {
            added_with_points.push((face, data.clone()));
        }
        tent.push((tri(face), data));
        added.push(face);
        horizon.push([a, b]);
    }
    let rem: Vec<Simplex> = removed.iter().map(|&f| tri(f)).collect();
    complex.replace_mut(&rem, tent).map_err(|e| HullError::Internal(e.to_string()))?;
    let record = StepRecord { light: p, first_face: f0, removed, added, first_face_id, horizon, discarded };
    Ok(StepOutcome { record, removed_ids, added_with_points, work })
}

/// Sorts the horizon edges into a cycle (each edge starting where the previous one ended).
fn order_cycle(lit: &[Lit], edges: &mut [(usize, usize)]) {
    let start = |&(i, k): &(usize, usize)| lit[i].v[k];
    let end = |&(i, k): &(usize, usize)| lit[i].v[(k + 1) % 3];
    for n in 1..edges.len() {
        let want = end(&edges[n - 1]);
        if let Some(m) = (n..edges.len()).find(|&m| start(&edges[m]) == want) {
            edges.swap(n, m);
        }
    }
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
