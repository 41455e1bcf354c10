//! A persistent Delaunay triangulation of any 2D point set, from the lifting of the paper's
//! Section 5: the Delaunay triangulation is the lower convex hull of the points lifted to the
//! paraboloid `z = x² + y²`.
//!
//! ## The hull, seen from vertical infinity
//! Each insertion is one hull step on the lifted points, with the center of the bulldozer put at
//! the point at vertical infinity `(0, 0, +∞)`:
//! - the lifted faces are the Delaunay triangles, and the faces through the point at infinity
//!   (*ghost* triangles, one per convex-hull edge, vertex [`GHOST`]) close the surface, so every
//!   version is a closed triangulated surface of the paper's complex;
//! - a face is lit by a new point `p` (p is above its plane, on the outer side) exactly when `p`
//!   is strictly inside the triangle's circumcircle: `orient3d` of four lifted points is, in closed
//!   form, the `incircle` determinant of the points, so the test is exact for every double (the
//!   hull engine on rounded lifts `x² + y²` would not be); a ghost face is lit when `p` is strictly
//!   outside its hull edge, or on the edge's open segment;
//! - the lit faces are replaced by the tent of new faces from `p` to the horizon, as in the hull,
//!   in one change of the complex: one version.
//!
//! Where the bulldozer keeps each pending point on the face its ray from the center crosses, a
//! ray from vertical infinity is a vertical line: the face whose triangle contains the point.
//! Points are inserted in a spatial (Morton) order and each is found by a visibility walk from the
//! last one inserted (as spade and delaunator do), which keeps the walks short; the version
//! history is the same kind as the hull's: every version a complete, immutable complex in the
//! lean store, forks sharing their prefix.
//!
//! ## Ties
//! Lit means *strictly* inside a circumcircle, so cocircular points keep the triangles already
//! there: the triangulation is Delaunay, and which of the Delaunay triangulations a cocircular set
//! gets depends on the order. Points equal to an inserted one are skipped (reported as
//! duplicates); collinear points on the hull become hull vertices. A set with no three points off a
//! line has no triangle: [`Built::Degenerate`].

use crate::HullError;
use crate::reference::Retention;
use ptri_complex::lean::{NIL, ReplaceScratch, Store, Version};
use std::sync::Arc;

/// A point in the plane.
pub type Point2 = [f64; 2];

/// The vertex id of the point at (vertical) infinity; point `i` is vertex `i + 1`.
pub const GHOST: u32 = 0;

/// The most a point set's nonzero coordinate magnitudes may span, as a power of two: the
/// `incircle` determinant's products of four differences (and their rounding errors) stay above
/// the subnormals, where the exact predicate stays exact.
pub const MAX_SPAN_2D: i32 = 160;

/// Operation counts of a build.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct DelaunayStats {
    /// `orient2d` tests (walks, ghost faces).
    pub orient_tests: u64,
    /// `incircle` tests (lit solid faces).
    pub incircle_tests: u64,
    /// Triangles crossed by the walks.
    pub walk_steps: u64,
    /// Faces replaced (lit) over all insertions.
    pub faces_removed: u64,
    /// Faces made over all insertions.
    pub faces_added: u64,
    /// Points skipped as equal to an inserted one.
    pub duplicates: u64,
    /// Build time in milliseconds.
    pub build_ms: f64,
}

/// The lower-dimensional result of a set with no three points off a line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Degenerate2 {
    /// 0 (every point equal, or none) or 1 (all on a line).
    pub dim: u8,
    /// The distinct points, in order along the line (input indices; the first of equal ones).
    pub vertices: Vec<u32>,
}

/// What a build gives.
pub enum Built {
    /// At least three points off a line: a history of triangulations.
    Planar(Delaunay),
    /// None, one, or all on a line.
    Degenerate(Degenerate2),
}

/// Points to add to a fork, or pending ones to drop before they are inserted.
#[derive(Clone, Debug, Default)]
pub struct Edit2 {
    /// New points (they get the next input indices, in this order).
    pub add_points: Vec<Point2>,
    /// Pending points (not yet inserted in the version forked) that the fork leaves out.
    pub remove_points: Vec<u32>,
}

#[derive(Clone, Copy, Debug)]
struct Step {
    /// The input index of the point this step inserted.
    point: u32,
    /// Its position in the future's `order`.
    pos: u32,
    version: Option<Version>,
}

struct Inner {
    parent: Option<(Delaunay, usize)>,
    /// The version this future's own steps start from (`parent`'s step `start`, or version 0).
    start: usize,
    base: Version,
    /// Input points of this future (a fork's: its parent's, then the added ones).
    points: Arc<[Point2]>,
    /// The same scaled by a power of two, exactly: what the predicates read.
    internal: Arc<[Point2]>,
    /// The three points of version 0 (root) — or the parent's.
    first: [u32; 3],
    /// The points this future inserts after `start`, in order (duplicates included).
    order: Vec<u32>,
    steps: Vec<Step>,
    duplicates: Vec<(u32, u32)>,
    /// Points dropped by this fork's edit (pending ones left out).
    dropped: Vec<u32>,
    store: Store,
    retention: Retention,
    stats: DelaunayStats,
}

/// A history of Delaunay triangulations: version 0 is the first triangle, each later version one
/// more point. Cheap to clone (shared); every version stays readable while any clone lives.
#[derive(Clone)]
pub struct Delaunay {
    inner: Arc<Inner>,
}

/// One version: the triangulation after `step` insertions.
#[derive(Clone)]
pub struct Snapshot2 {
    owner: Delaunay,
    store: Option<Arc<Store>>,
    version: Version,
    step: usize,
}

fn orient(a: &Point2, b: &Point2, c: &Point2, n: &mut u64) -> i32 {
    *n += 1;
    let o = robust::orient2d(
        robust::Coord { x: a[0], y: a[1] },
        robust::Coord { x: b[0], y: b[1] },
        robust::Coord { x: c[0], y: c[1] },
    );
    if o > 0.0 {
        1
    } else if o < 0.0 {
        -1
    } else {
        0
    }
}

/// Whether `d` is strictly inside the circumcircle of the counter-clockwise triangle `(a, b, c)`:
/// the sign of `orient3d` of the four points lifted to `z = x² + y²`, exactly.
fn in_circle(a: &Point2, b: &Point2, c: &Point2, d: &Point2, n: &mut u64) -> bool {
    *n += 1;
    let c2 = |p: &Point2| robust::Coord { x: p[0], y: p[1] };
    robust::incircle(c2(a), c2(b), c2(c), c2(d)) > 0.0
}

/// Whether `p`, on the line of `a` and `b`, lies strictly between them (exact: coordinate
/// comparisons along an axis where they differ).
fn strictly_between(a: &Point2, b: &Point2, p: &Point2) -> bool {
    let k = usize::from(a[0] == b[0]);
    (a[k] < p[k] && p[k] < b[k]) || (b[k] < p[k] && p[k] < a[k])
}

/// The Morton (Z-order) key of a point in a bounding box, 16 bits per axis.
fn morton(p: &Point2, lo: &Point2, span: &Point2) -> u32 {
    let q = |k: usize| -> u32 {
        if span[k] > 0.0 { (((p[k] - lo[k]) / span[k]) * 65535.0).clamp(0.0, 65535.0) as u32 } else { 0 }
    };
    let spread = |mut x: u32| {
        x = (x | (x << 8)) & 0x00ff_00ff;
        x = (x | (x << 4)) & 0x0f0f_0f0f;
        x = (x | (x << 2)) & 0x3333_3333;
        (x | (x << 1)) & 0x5555_5555
    };
    spread(q(0)) | (spread(q(1)) << 1)
}

fn morton_sorted(pts: &[Point2], idx: &mut [u32]) {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for &i in idx.iter() {
        for k in 0..2 {
            lo[k] = lo[k].min(pts[i as usize][k]);
            hi[k] = hi[k].max(pts[i as usize][k]);
        }
    }
    let span = [hi[0] - lo[0], hi[1] - lo[1]];
    // a biased randomized insertion order (Amenta, Choi, Rote 2003): rounds of doubling size, a
    // random sample each, Morton order within a round; the random rounds keep the cavities and
    // walks of ordered or cocircular inputs short, the spatial order the walks local
    let mut rng = crate::dist::SplitMix64::new(0x005e_ed0f_b410);
    let mut rank: Vec<u32> = (0..idx.len() as u32).collect();
    for i in (1..rank.len()).rev() {
        rank.swap(i, rng.below(i + 1));
    }
    let mut keyed: Vec<(u32, u32, u32)> =
        idx.iter().zip(&rank).map(|(&i, &r)| ((r + 1).ilog2(), morton(&pts[i as usize], &lo, &span), i)).collect();
    keyed.sort_unstable();
    for (d, k) in idx.iter_mut().zip(keyed) {
        *d = k.2;
    }
}

/// Checks every coordinate and the span; returns the exact scaling exponent.
fn validate(points: &[Point2]) -> Result<i32, HullError> {
    if points.len() >= (u32::MAX - 1) as usize {
        return Err(HullError::TooManyPoints(points.len()));
    }
    let (mut lo, mut hi) = ((f64::INFINITY, 0), (0.0f64, 0));
    for (index, p) in points.iter().enumerate() {
        for (axis, &x) in p.iter().enumerate() {
            if !x.is_finite() {
                return Err(HullError::NonFinite { index, axis });
            }
            let a = x.abs();
            if a > 0.0 && a < lo.0 {
                lo = (a, index);
            }
            if a > hi.0 {
                hi = (a, index);
            }
        }
    }
    if hi.0 > 0.0 && ptri_complex::pow2::exponent(hi.0) - ptri_complex::pow2::exponent(lo.0) > MAX_SPAN_2D {
        return Err(HullError::RangeTooWide { small: lo.1, large: hi.1 });
    }
    Ok(if hi.0 > 0.0 { ptri_complex::pow2::exponent_to_fit(hi.0, 0) } else { 0 })
}

fn scaled(points: &[Point2], k: i32) -> Arc<[Point2]> {
    points.iter().map(|p| [ptri_complex::pow2::scale(p[0], k), ptri_complex::pow2::scale(p[1], k)]).collect()
}

/// The working state of one future's build: the store, the newest version, and buffers.
struct Builder<'a> {
    pts: &'a [Point2],
    store: Store,
    v: Version,
    last: u32,
    scratch: ReplaceScratch,
    lit: Vec<[u32; 3]>,
    /// The lit faces' names when there are many (cocircular or collinear runs).
    big: std::collections::HashSet<[u32; 3]>,
    todo: Vec<[u32; 3]>,
    tent: Vec<([u32; 3], u32)>,
    /// Each vertex's list run in the working version `v` ([`UNKNOWN`] until first read; `NIL`:
    /// not a vertex): saves the trie walk of every lookup, and is what `replace_cached` keeps.
    runs: Vec<u32>,
    stats: DelaunayStats,
}

/// A vertex whose run in the working version has not been read yet.
const UNKNOWN: u32 = u32::MAX - 1;

/// What inserting one point did.
enum Inserted {
    Point,
    /// Equal to this inserted point (input index).
    Duplicate(u32),
}

fn rot(t: [u32; 3]) -> [u32; 3] {
    // the rotation with the smallest vertex first (a face's name)
    let k = (0..3).min_by_key(|&k| t[k]).unwrap_or(0);
    [t[k], t[(k + 1) % 3], t[(k + 2) % 3]]
}

impl Builder<'_> {
    fn at(&self, v: u32) -> &Point2 {
        &self.pts[(v - 1) as usize]
    }

    /// Vertex `x`'s list run in the working version.
    #[inline]
    fn run_of(&mut self, x: u32) -> u32 {
        let r = self.runs[x as usize];
        if r != UNKNOWN {
            return r;
        }
        let r = self.store.run(&self.v, x);
        self.runs[x as usize] = r;
        r
    }

    /// The third vertex of the face on the oriented edge `(a, b)`.
    #[inline]
    fn third(&mut self, a: u32, b: u32) -> Result<u32, HullError> {
        let r = self.run_of(a);
        let s = self.store.stride();
        self.store
            .lists
            .get(r)
            .chunks_exact(s)
            .find(|e| e[0] == b)
            .map(|e| e[1])
            .ok_or_else(|| HullError::Internal(format!("delaunay: edge ({a}, {b}) has no face")))
    }

    fn lit(&mut self, t: [u32; 3], p: &Point2) -> bool {
        let mut k = 0;
        while k < 3 && t[k] != GHOST {
            k += 1;
        }
        if k == 3 {
            let (a, b, c) = (self.at(t[0]), self.at(t[1]), self.at(t[2]));
            let mut n = self.stats.incircle_tests;
            let r = in_circle(a, b, c, p, &mut n);
            self.stats.incircle_tests = n;
            return r;
        }
        // ghost (u, v, GHOST): the outside of hull edge u -> v is on its left
        let (u, v) = (t[(k + 1) % 3], t[(k + 2) % 3]);
        let (pu, pv) = (*self.at(u), *self.at(v));
        match orient(&pu, &pv, p, &mut self.stats.orient_tests) {
            1 => true,
            0 => strictly_between(&pu, &pv, p),
            _ => false,
        }
    }

    /// The face where a walk from the last point's faces to `p` stops: a solid face whose closed
    /// triangle holds `p`, or the ghost face of a hull edge `p` is strictly outside of.
    fn locate(&mut self, p: &Point2) -> Result<[u32; 3], HullError> {
        let r = self.run_of(self.last);
        let list = self.store.lists.get(r);
        let mut t = None;
        for e in list.chunks_exact(self.store.stride()) {
            if e[0] != GHOST && e[1] != GHOST {
                t = Some([self.last, e[0], e[1]]);
                break;
            }
        }
        let mut t =
            t.ok_or_else(|| HullError::Internal(format!("delaunay: vertex {} has no solid face", self.last)))?;
        let limit = 4 * (self.v.triangles() as u64 + 8);
        let mut steps = 0u64;
        'walk: loop {
            steps += 1;
            if steps > limit {
                return Err(HullError::Internal("delaunay: the walk does not end".into()));
            }
            // start at a different edge each step, so a walk cannot circle (a cheap remembering)
            let s = (steps % 3) as usize;
            for j in 0..3 {
                let k = (s + j) % 3;
                let (a, b) = (t[k], t[(k + 1) % 3]);
                let (pa, pb) = (*self.at(a), *self.at(b));
                if orient(&pa, &pb, p, &mut self.stats.orient_tests) < 0 {
                    let w = self.third(b, a)?;
                    self.stats.walk_steps += 1;
                    if w == GHOST {
                        return Ok([b, a, GHOST]);
                    }
                    t = [b, a, w];
                    continue 'walk;
                }
            }
            return Ok(t);
        }
    }

    /// Inserts point `i` (vertex `i + 1`): one hull step, one change of the complex.
    fn insert(&mut self, i: u32) -> Result<Inserted, HullError> {
        let pv = i + 1;
        let p = *self.at(pv);
        let start = self.locate(&p)?;
        if let Some(&d) = start.iter().find(|&&x| x != GHOST && *self.at(x) == p) {
            return Ok(Inserted::Duplicate(d - 1));
        }
        if !self.lit(start, &p) {
            return Err(HullError::Internal(format!("delaunay: the face {start:?} holding point {i} is not lit")));
        }
        self.lit.clear();
        self.todo.clear();
        self.tent.clear();
        self.lit.push(rot(start));
        self.todo.push(start);
        while let Some(t) = self.todo.pop() {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                let w = self.third(b, a)?;
                let g = [b, a, w];
                let name = rot(g);
                let seen = if self.lit.len() <= 32 { self.lit.contains(&name) } else { self.big.contains(&name) };
                if seen {
                    continue;
                }
                if self.lit(g, &p) {
                    self.lit.push(name);
                    if self.lit.len() == 33 {
                        self.big.clear();
                        self.big.extend(self.lit.iter().copied());
                    } else if self.lit.len() > 33 {
                        self.big.insert(name);
                    }
                    self.todo.push(g);
                } else {
                    self.tent.push(([a, b, pv], 0));
                }
            }
        }
        self.stats.faces_removed += self.lit.len() as u64;
        self.stats.faces_added += self.tent.len() as u64;
        // every vertex the change touches is read (the table must be complete for them)
        for t in &self.tent {
            for &x in &t.0 {
                if self.runs[x as usize] == UNKNOWN {
                    self.runs[x as usize] = self.store.run(&self.v, x);
                }
            }
        }
        let n = self.v.triangles() + self.tent.len() - self.lit.len();
        let runs = &mut self.runs;
        self.store.replace_cached(&mut self.v, &self.lit, &self.tent, &mut self.scratch, Some((runs, &|x| x as usize)));
        self.v.set_triangles(n);
        self.last = pv;
        Ok(Inserted::Point)
    }
}

/// Builds the Delaunay triangulation of `points` with every version kept as `retention` says.
///
/// # Errors
/// [`HullError::NonFinite`] naming the first NaN or infinite coordinate;
/// [`HullError::RangeTooWide`] for nonzero magnitudes spanning more than 2^[`MAX_SPAN_2D`];
/// [`HullError::TooManyPoints`].
pub fn build(points: impl Into<Arc<[Point2]>>, retention: Retention) -> Result<Built, HullError> {
    let clock = crate::reference::Clock::now();
    let points: Arc<[Point2]> = points.into();
    let scale = validate(&points)?;
    let internal = scaled(&points, scale);
    let mut order: Vec<u32> = (0..points.len() as u32).collect();
    morton_sorted(&internal, &mut order);
    // the first triangle: the first point, the next distinct one, the next off their line
    let at = |i: u32| &internal[i as usize];
    let Some(&a) = order.first() else {
        return Ok(Built::Degenerate(Degenerate2 { dim: 0, vertices: Vec::new() }));
    };
    let Some(bpos) = order.iter().position(|&j| at(j) != at(a)) else {
        return Ok(Built::Degenerate(Degenerate2 { dim: 0, vertices: vec![a] }));
    };
    let b = order[bpos];
    let mut n = 0;
    let Some(cpos) = order.iter().position(|&j| orient(at(a), at(b), at(j), &mut n) != 0) else {
        return Ok(Built::Degenerate(Degenerate2 { dim: 1, vertices: along_line(&internal, &order) }));
    };
    let mut c = order[cpos];
    let mut b = b;
    if orient(at(a), at(b), at(c), &mut n) < 0 {
        std::mem::swap(&mut b, &mut c);
    }
    let first = [a, b, c];
    let rest: Vec<u32> = order.into_iter().filter(|j| !first.contains(j)).collect();
    let mut store = Store::without_data();
    let mut v = Version::empty();
    let [va, vb, vc] = first.map(|x| x + 1);
    for t in [[va, vb, vc], [vb, va, GHOST], [vc, vb, GHOST], [va, vc, GHOST]] {
        store.add_triangle(&mut v, t, 0);
    }
    let inner = Inner {
        parent: None,
        start: 0,
        base: v,
        points,
        internal,
        first,
        order: rest,
        steps: Vec::new(),
        duplicates: Vec::new(),
        dropped: Vec::new(),
        store,
        retention,
        stats: DelaunayStats { orient_tests: n, ..DelaunayStats::default() },
    };
    let mut d = run(inner, va)?;
    d.stats.build_ms = clock.ms();
    Ok(Built::Planar(Delaunay { inner: Arc::new(d) }))
}

/// The distinct points of a collinear set in order along their line.
fn along_line(pts: &[Point2], order: &[u32]) -> Vec<u32> {
    let mut v = order.to_vec();
    v.sort_by(|&i, &j| {
        let (p, q) = (pts[i as usize], pts[j as usize]);
        p[0].total_cmp(&q[0]).then(p[1].total_cmp(&q[1])).then(i.cmp(&j))
    });
    v.dedup_by(|j, i| pts[*i as usize] == pts[*j as usize]);
    v
}

/// Inserts `inner.order` from `inner.base`, recording versions.
fn run(mut inner: Inner, last: u32) -> Result<Inner, HullError> {
    let pts = Arc::clone(&inner.internal);
    let mut store = std::mem::take(&mut inner.store);
    store.freeze();
    let mut b = Builder {
        pts: &pts,
        store,
        v: inner.base,
        last,
        scratch: ReplaceScratch::default(),
        lit: Vec::new(),
        big: std::collections::HashSet::new(),
        todo: Vec::new(),
        tent: Vec::new(),
        runs: vec![UNKNOWN; pts.len() + 1],
        stats: inner.stats,
    };
    let total = inner.order.len();
    for (pos, &i) in inner.order.iter().enumerate() {
        match b.insert(i)? {
            Inserted::Duplicate(d) => {
                b.stats.duplicates += 1;
                inner.duplicates.push((i, d));
            }
            Inserted::Point => {
                let step = inner.start + inner.steps.len() + 1;
                let keep = inner.retention.keeps(step) || pos + 1 == total;
                inner.steps.push(Step { point: i, pos: pos as u32, version: keep.then_some(b.v) });
                if keep {
                    b.store.freeze();
                }
            }
        }
    }
    // the last version is always kept (also when the last points were duplicates)
    if let Some(s) = inner.steps.last_mut()
        && s.version.is_none()
    {
        s.version = Some(b.v);
        b.store.freeze();
    }
    inner.stats = b.stats;
    inner.store = b.store;
    Ok(inner)
}

impl Delaunay {
    /// The number of versions (version 0, the first triangle, and one per inserted point).
    #[must_use]
    pub fn len(&self) -> usize {
        self.inner.start + self.inner.steps.len() + 1
    }

    /// Always false: there is version 0.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The input points of this future.
    #[must_use]
    pub fn points(&self) -> &Arc<[Point2]> {
        &self.inner.points
    }

    /// Counts of this future's own build.
    #[must_use]
    pub fn stats(&self) -> DelaunayStats {
        self.inner.stats
    }

    /// The retention policy.
    #[must_use]
    pub fn retention(&self) -> Retention {
        self.inner.retention
    }

    /// The parent this future was forked from, and the version it shares.
    #[must_use]
    pub fn parent(&self) -> Option<(&Delaunay, usize)> {
        self.inner.parent.as_ref().map(|(p, s)| (p, *s))
    }

    /// Points skipped as equal to an inserted one, `(point, the inserted point)`, in this future's
    /// own steps (a fork's shared past has its parent's).
    #[must_use]
    pub fn duplicates(&self) -> &[(u32, u32)] {
        &self.inner.duplicates
    }

    /// Bytes held by this future's store (shared chunks counted in each future that holds them).
    #[must_use]
    pub fn store_bytes(&self) -> usize {
        self.inner.store.bytes()
    }

    fn check(&self, step: usize) -> Result<(), HullError> {
        if step < self.len() { Ok(()) } else { Err(HullError::StepOutOfRange { step, len: self.len() }) }
    }

    /// The input index of the point version `step` inserted (for version 0, the first triangle's
    /// third point).
    ///
    /// # Errors
    /// [`HullError::StepOutOfRange`].
    pub fn inserted(&self, step: usize) -> Result<u32, HullError> {
        self.check(step)?;
        let inner = &self.inner;
        if step == 0 && inner.parent.is_none() {
            return Ok(inner.first[2]);
        }
        if step <= inner.start {
            let (p, _) = inner.parent.as_ref().ok_or_else(|| HullError::Internal("no parent".into()))?;
            return p.inserted(step);
        }
        Ok(inner.steps[step - inner.start - 1].point)
    }

    /// Version `step` (kept ones are read in place; others are rebuilt from the nearest kept one
    /// before them, in a copy that shares it).
    ///
    /// # Errors
    /// [`HullError::StepOutOfRange`].
    pub fn snapshot(&self, step: usize) -> Result<Snapshot2, HullError> {
        self.check(step)?;
        let inner = &self.inner;
        if step < inner.start {
            let (p, _) = inner.parent.as_ref().ok_or_else(|| HullError::Internal("no parent".into()))?;
            return p.snapshot(step);
        }
        if step == inner.start {
            if let Some((p, _)) = &inner.parent {
                return p.snapshot(step);
            }
            return Ok(Snapshot2 { owner: self.clone(), store: None, version: inner.base, step });
        }
        let i = step - inner.start - 1;
        if let Some(v) = inner.steps[i].version {
            return Ok(Snapshot2 { owner: self.clone(), store: None, version: v, step });
        }
        // rebuild from the nearest kept version before it
        let from = (0..i).rev().find(|&j| inner.steps[j].version.is_some());
        let (v, last, lo) = match from {
            Some(j) => (inner.steps[j].version.unwrap_or(inner.base), inner.steps[j].point + 1, inner.steps[j].pos + 1),
            None => (inner.base, self.base_last()?, 0),
        };
        let mut b = Builder {
            pts: &inner.internal,
            store: inner.store.fork(),
            v,
            last,
            scratch: ReplaceScratch::default(),
            lit: Vec::new(),
            big: std::collections::HashSet::new(),
            todo: Vec::new(),
            tent: Vec::new(),
            runs: vec![UNKNOWN; inner.internal.len() + 1],
            stats: DelaunayStats::default(),
        };
        for &pt in &inner.order[lo as usize..=inner.steps[i].pos as usize] {
            b.insert(pt)?;
        }
        Ok(Snapshot2 { owner: self.clone(), store: Some(Arc::new(b.store)), version: b.v, step })
    }

    /// The newest version.
    #[must_use]
    pub fn last(&self) -> Snapshot2 {
        let inner = &self.inner;
        let version = inner.steps.last().and_then(|s| s.version).unwrap_or(inner.base);
        if inner.steps.is_empty()
            && let Some((p, s)) = &inner.parent
            && let Ok(snap) = p.snapshot(*s)
        {
            return snap;
        }
        Snapshot2 { owner: self.clone(), store: None, version, step: self.len() - 1 }
    }

    /// The vertex last inserted in version `start` (where a walk begins).
    fn base_last(&self) -> Result<u32, HullError> {
        let inner = &self.inner;
        match &inner.parent {
            None => Ok(inner.first[0] + 1),
            Some((p, s)) => Ok(p.inserted(*s)? + 1),
        }
    }

    /// The points not yet inserted in version `step`, in the order this future would insert
    /// them (duplicates included).
    ///
    /// # Errors
    /// [`HullError::StepOutOfRange`].
    pub fn pending(&self, step: usize) -> Result<Vec<u32>, HullError> {
        self.check(step)?;
        let inner = &self.inner;
        if step < inner.start {
            // this future's pending at its base, and those its parent had before it
            let (p, _) = inner.parent.as_ref().ok_or_else(|| HullError::Internal("no parent".into()))?;
            return p.pending(step);
        }
        let from = if step == inner.start { 0 } else { inner.steps[step - inner.start - 1].pos as usize + 1 };
        Ok(inner.order[from..].to_vec())
    }

    /// A future from version `step`: its pending points, less `edit.remove_points`, plus
    /// `edit.add_points`, inserted in this future's order (the added ones after, in Morton
    /// order). Shares every version up to `step`.
    ///
    /// # Errors
    /// [`HullError::StepOutOfRange`]; [`HullError::NonFinite`] or [`HullError::RangeTooWide`] for
    /// an added point (indices from this future's point count); [`HullError::NotPending`] for a
    /// removed point that is not pending at `step`; [`HullError::NamedTwice`].
    pub fn fork(&self, step: usize, edit: &Edit2) -> Result<Delaunay, HullError> {
        self.check(step)?;
        let inner = &self.inner;
        let mut pending = self.pending(step)?;
        let mut removed = edit.remove_points.clone();
        removed.sort_unstable();
        if let Some(w) = removed.windows(2).find(|w| w[0] == w[1]) {
            return Err(HullError::NamedTwice(w[0] as usize));
        }
        let mut sorted_pending = pending.clone();
        sorted_pending.sort_unstable();
        for &r in &removed {
            if sorted_pending.binary_search(&r).is_err() {
                return Err(HullError::NotPending {
                    index: r as usize,
                    state: "not pending (inserted, left out, or no point)",
                });
            }
        }
        pending.retain(|p| removed.binary_search(p).is_err());
        let mut points: Vec<Point2> = inner.points.to_vec();
        let first_new = points.len() as u32;
        points.extend_from_slice(&edit.add_points);
        let scale = validate(&points)?;
        // added points may change the exact scaling: every coordinate is rescaled by a power of
        // two, which no predicate sees, and the shared versions read the same ids
        let internal = scaled(&points, scale);
        let mut added: Vec<u32> = (first_new..points.len() as u32).collect();
        morton_sorted(&internal, &mut added);
        pending.extend(added);
        let snap = self.snapshot(step)?;
        let store = match &snap.store {
            Some(s) => s.fork(),
            None => self.store_of(step).fork(),
        };
        let last = self.inserted(step)? + 1;
        let child = Inner {
            parent: Some((self.clone(), step)),
            start: step,
            base: snap.version,
            points: points.into(),
            internal,
            first: inner.first,
            order: pending,
            steps: Vec::new(),
            duplicates: Vec::new(),
            dropped: removed,
            store,
            retention: inner.retention,
            stats: DelaunayStats::default(),
        };
        let clock = crate::reference::Clock::now();
        let mut d = run(child, last)?;
        d.stats.build_ms = clock.ms();
        Ok(Delaunay { inner: Arc::new(d) })
    }

    /// The store holding version `step` (this future's, or an ancestor's for its shared past).
    fn store_of(&self, step: usize) -> &Store {
        let inner = &self.inner;
        if step < inner.start
            && let Some((p, _)) = &inner.parent
        {
            return p.store_of(step);
        }
        if step == inner.start
            && let Some((p, _)) = &inner.parent
        {
            return p.store_of(step);
        }
        &inner.store
    }

    /// Points a fork's edit left out.
    #[must_use]
    pub fn dropped(&self) -> &[u32] {
        &self.inner.dropped
    }
}

impl Snapshot2 {
    fn store(&self) -> &Store {
        match &self.store {
            Some(s) => s,
            None => self.owner.store_of(self.step),
        }
    }

    /// Which version this is.
    #[must_use]
    pub fn step(&self) -> usize {
        self.step
    }

    /// The Delaunay triangles, counter-clockwise, as input indices, each once (smallest first),
    /// sorted.
    #[must_use]
    pub fn triangles(&self) -> Vec<[u32; 3]> {
        let mut out = Vec::with_capacity(self.version.triangles());
        self.store().for_each_triangle(&self.version, &mut |t, _| {
            if t[0] != GHOST {
                out.push([t[0] - 1, t[1] - 1, t[2] - 1]);
            }
        });
        out.sort_unstable();
        out
    }

    /// The number of Delaunay triangles.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        // every ghost face is one hull edge; the ghost vertex's list has one entry per ghost face
        let ghosts = self.store().list(&self.version, GHOST).len() / self.store().stride();
        self.version.triangles() - ghosts
    }

    /// The vertices (input indices), ascending.
    #[must_use]
    pub fn vertices(&self) -> Vec<u32> {
        self.store().vertex_ids(&self.version).into_iter().filter(|&v| v != GHOST).map(|v| v - 1).collect()
    }

    /// The convex hull's boundary, counter-clockwise, collinear hull vertices included.
    #[must_use]
    pub fn hull(&self) -> Vec<u32> {
        let s = self.store();
        let ghost = s.list(&self.version, GHOST);
        // ghost face (GHOST, x, y) is hull edge y -> x (its list entry: (x, y)); walk the cycle
        let mut next = std::collections::HashMap::with_capacity(ghost.len() / 2);
        for e in ghost.chunks_exact(s.stride()) {
            next.insert(e[1], e[0]);
        }
        let Some(&start) = next.keys().min() else { return Vec::new() };
        let mut out = vec![start - 1];
        let mut x = start;
        while let Some(&y) = next.get(&x) {
            if y == start || out.len() > next.len() {
                break;
            }
            out.push(y - 1);
            x = y;
        }
        out
    }

    /// The face on the oriented edge `(a, b)` of input indices: its third point, or `None` on the
    /// hull's outside or off the triangulation.
    #[must_use]
    pub fn third(&self, a: u32, b: u32) -> Option<u32> {
        match self.store().find_edge(&self.version, a.checked_add(1)?, b.checked_add(1)?) {
            Some((w, _)) if w != GHOST && w != NIL => Some(w - 1),
            _ => None,
        }
    }
}

/// Checks, exactly, that `triangles` is a Delaunay triangulation of `points`: every triangle
/// counter-clockwise; every edge in one or two triangles, oppositely oriented; the boundary one
/// convex cycle (collinear vertices allowed) winding once; every point a vertex or equal to one;
/// and every interior edge locally Delaunay (the opposite vertex not strictly inside the
/// circumcircle), which for a triangulation of the hull means every circumcircle is empty.
///
/// # Errors
/// A line naming the first failure.
pub fn verify(points: &[Point2], triangles: &[[u32; 3]]) -> Result<(), String> {
    use std::collections::HashMap;
    let mut n = 0u64;
    let at = |i: u32| -> Result<&Point2, String> {
        points.get(i as usize).ok_or_else(|| format!("vertex {i} is not a point (of {})", points.len()))
    };
    let mut edges: HashMap<(u32, u32), u32> = HashMap::with_capacity(triangles.len() * 3);
    for t in triangles {
        if orient(at(t[0])?, at(t[1])?, at(t[2])?, &mut n) <= 0 {
            return Err(format!("triangle {t:?} is not counter-clockwise"));
        }
        for k in 0..3 {
            if edges.insert((t[k], t[(k + 1) % 3]), t[(k + 2) % 3]).is_some() {
                return Err(format!("edge ({}, {}) is in two triangles the same way", t[k], t[(k + 1) % 3]));
            }
        }
    }
    // boundary: edges without a twin, as a map start -> end
    let mut next: HashMap<u32, u32> = HashMap::new();
    for (&(a, b), &c) in &edges {
        match edges.get(&(b, a)) {
            Some(&d) => {
                if a < b && in_circle(at(a)?, at(b)?, at(c)?, at(d)?, &mut n) {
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
    if !triangles.is_empty() {
        let Some(&s) = next.keys().min() else { return Err("no boundary".into()) };
        let (mut x, mut count, mut turn) = (s, 0usize, 0i64);
        let mut prev: Option<u32> = None;
        loop {
            let y = *next.get(&x).ok_or_else(|| format!("the boundary stops at {x}"))?;
            if let Some(w) = prev {
                match orient(at(w)?, at(x)?, at(y)?, &mut n) {
                    -1 => return Err(format!("the boundary turns right at {x}: not convex")),
                    0 if !strictly_between(at(w)?, at(y)?, at(x)?) => {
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
        if let Some(w) = prev {
            let y = next[&s];
            if orient(at(w)?, at(s)?, at(y)?, &mut n) < 0 {
                return Err(format!("the boundary turns right at {s}: not convex"));
            }
        }
        if count != next.len() {
            return Err(format!("the boundary is {} edges, not one cycle of {count}", next.len()));
        }
        if turn < 2 {
            return Err("the boundary does not wind around".into());
        }
        // Euler: a disk has V - E + F = 1
        let mut verts: Vec<u32> = triangles.iter().flatten().copied().collect();
        verts.sort_unstable();
        verts.dedup();
        let e_count = (edges.len() + next.len()) / 2;
        if verts.len() as i64 - e_count as i64 + triangles.len() as i64 != 1 {
            return Err(format!(
                "not a disk: {} vertices, {e_count} edges, {} triangles",
                verts.len(),
                triangles.len()
            ));
        }
        // every point is a vertex or equal to one
        let mut have: std::collections::HashSet<(u64, u64)> = std::collections::HashSet::with_capacity(verts.len());
        let key = |p: &Point2| ((p[0] + 0.0).to_bits(), (p[1] + 0.0).to_bits());
        for &v in &verts {
            have.insert(key(at(v)?));
        }
        if let Some(i) = points.iter().position(|p| !have.contains(&key(p))) {
            return Err(format!("point {i} is not a vertex"));
        }
    }
    Ok(())
}

/// Point families for tests and benchmarks of the Delaunay triangulation.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Family {
    /// Uniform in the unit square.
    Uniform,
    /// Standard normal in each coordinate (Box–Muller).
    Gaussian,
    /// The integer grid `⌈√n⌉` wide, row by row: every cell four cocircular points.
    Grid,
    /// The ties at once: a quarter grid points picked at random (repeats, four cocircular points
    /// per cell), a quarter on two lines through the center, a quarter the 108 integer points of
    /// the circle of radius 5^4 · 13 (exactly cocircular, repeated), up to 1,000 points on that
    /// circle in floating point (`cos`, `sin`), and the rest repeats.
    Degenerate,
}

impl Family {
    /// Every family.
    pub const ALL: [Family; 4] = [Family::Uniform, Family::Gaussian, Family::Grid, Family::Degenerate];

    /// The family's name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Family::Uniform => "uniform",
            Family::Gaussian => "gaussian",
            Family::Grid => "grid",
            Family::Degenerate => "degenerate",
        }
    }

    /// `n` points of the family from `seed`.
    #[must_use]
    pub fn points(self, n: usize, seed: u64) -> Vec<Point2> {
        let mut r = crate::dist::SplitMix64::new(seed);
        match self {
            Family::Uniform => (0..n).map(|_| [r.unit(), r.unit()]).collect(),
            Family::Gaussian => (0..n)
                .map(|_| {
                    let (u, v) = (1.0 - r.unit(), r.unit());
                    let m = (-2.0 * u.ln()).sqrt();
                    let a = std::f64::consts::TAU * v;
                    [m * a.cos(), m * a.sin()]
                })
                .collect(),
            Family::Grid => {
                let w = (n as f64).sqrt().ceil().max(1.0) as usize;
                (0..n).map(|i| [(i % w) as f64, (i / w) as f64]).collect()
            }
            Family::Degenerate => {
                let radius: i64 = 625 * 13;
                // the 108 integer points on the circle x^2 + y^2 = radius^2
                let mut ring = Vec::new();
                for x in -radius..=radius {
                    let y2 = radius * radius - x * x;
                    let y = (y2 as f64).sqrt().round() as i64;
                    if y * y == y2 {
                        ring.push([x as f64, y as f64]);
                        if y != 0 {
                            ring.push([x as f64, -y as f64]);
                        }
                    }
                }
                let q = n / 4;
                let w = ((q as f64).sqrt().ceil() as usize).max(1);
                let mut out = Vec::with_capacity(n);
                // grid points picked at random (repeats; four cocircular points per cell)
                for _ in 0..q {
                    out.push([r.below(w) as f64, r.below(w) as f64]);
                }
                // two lines through the center, corner to corner of the ring's box
                for k in 0..q {
                    let t = r.below(2 * radius as usize + 1) as f64 - radius as f64;
                    out.push(if k % 2 == 0 { [t, t * 0.5] } else { [t * 0.5, -t] });
                }
                // exactly cocircular points (repeats)
                for _ in 0..q {
                    out.push(ring[r.below(ring.len())]);
                }
                // points on the same circle in floating point (cos, sin: cocircular up to rounding)
                for _ in 0..q.min(1000) {
                    let a = std::f64::consts::TAU * r.unit();
                    out.push([radius as f64 * a.cos(), radius as f64 * a.sin()]);
                }
                while out.len() < n {
                    let k = if out.is_empty() { None } else { Some(r.below(out.len())) };
                    out.push(k.map_or([0.0, 0.0], |k| out[k]));
                }
                out
            }
        }
    }
}

impl std::str::FromStr for Family {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Family::ALL
            .into_iter()
            .find(|f| f.name() == s)
            .ok_or_else(|| format!("'{s}': expected one of uniform, gaussian, grid, degenerate"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn planar(pts: &[Point2], r: Retention) -> Delaunay {
        match build(pts.to_vec(), r).unwrap() {
            Built::Planar(d) => d,
            Built::Degenerate(d) => panic!("degenerate: {d:?}"),
        }
    }

    /// Every circumcircle empty, by brute force (small sets).
    fn empty_circles(pts: &[Point2], tris: &[[u32; 3]]) {
        let mut n = 0;
        for t in tris {
            let (a, b, c) = (&pts[t[0] as usize], &pts[t[1] as usize], &pts[t[2] as usize]);
            for (i, p) in pts.iter().enumerate() {
                assert!(!in_circle(a, b, c, p, &mut n), "point {i} is inside the circle of {t:?}");
            }
        }
    }

    #[test]
    fn every_family_every_version_is_delaunay() {
        for f in Family::ALL {
            let pts = f.points(300, 3);
            let d = planar(&pts, Retention::FULL);
            for k in 0..d.len() {
                let s = d.snapshot(k).unwrap();
                let tris = s.triangles();
                let verts = s.vertices();
                let sub: Vec<Point2> = verts.iter().map(|&v| pts[v as usize]).collect();
                // renumbered to the version's own vertices
                let idx = |v: u32| verts.binary_search(&v).unwrap() as u32;
                let local: Vec<[u32; 3]> = tris.iter().map(|t| t.map(idx)).collect();
                verify(&sub, &local).unwrap_or_else(|e| panic!("{f:?} version {k}: {e}"));
                if k % 37 == 0 || k + 1 == d.len() {
                    empty_circles(&sub, &local);
                }
                assert_eq!(s.triangle_count(), tris.len());
            }
            let last = d.last();
            verify(&pts, &last.triangles()).unwrap_or_else(|e| panic!("{f:?}: {e}"));
            // hull: a cycle over the boundary vertices, counter-clockwise
            let h = last.hull();
            assert!(h.len() >= 3);
            let mut n = 0;
            for k in 0..h.len() {
                let (a, b, c) = (h[k], h[(k + 1) % h.len()], h[(k + 2) % h.len()]);
                assert!(orient(&pts[a as usize], &pts[b as usize], &pts[c as usize], &mut n) >= 0);
            }
        }
    }

    #[test]
    fn duplicates_are_skipped_and_named() {
        let pts = vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 0.0], [0.5, 0.5], [-0.0, 0.0]];
        let d = planar(&pts, Retention::FULL);
        assert_eq!(d.len(), 2, "three points, then one more distinct");
        // which of two equal points goes in first is the insertion order's choice
        let mut dups: Vec<(u32, u32)> = d.duplicates().iter().map(|&(a, b)| (a.min(b), a.max(b))).collect();
        dups.sort_unstable();
        assert_eq!(dups, vec![(0, 5), (1, 3)]);
        verify(&pts, &d.last().triangles()).unwrap();
    }

    #[test]
    fn collinear_and_equal_sets_are_degenerate() {
        let line: Vec<Point2> = (0..10).map(|i| [f64::from(i), 2.0 * f64::from(i)]).rev().collect();
        match build(line, Retention::FULL).unwrap() {
            Built::Degenerate(d) => {
                assert_eq!(d.dim, 1);
                assert_eq!(d.vertices, (0..10).rev().collect::<Vec<u32>>());
            }
            Built::Planar(_) => panic!("a line has no triangle"),
        }
        match build(vec![[1.0, 1.0]; 5], Retention::FULL).unwrap() {
            Built::Degenerate(d) => assert_eq!((d.dim, d.vertices.len()), (0, 1)),
            Built::Planar(_) => panic!(),
        }
        assert!(matches!(build(Vec::new(), Retention::FULL).unwrap(), Built::Degenerate(Degenerate2 { dim: 0, .. })));
    }

    #[test]
    fn bad_input_is_an_error_naming_it() {
        let e = build(vec![[0.0, 0.0], [1.0, f64::NAN]], Retention::FULL).err().unwrap();
        assert_eq!(e, HullError::NonFinite { index: 1, axis: 1 });
        let e = build(vec![[1e-300, 0.0], [1e100, 1.0], [0.0, 1.0]], Retention::FULL).err().unwrap();
        assert!(matches!(e, HullError::RangeTooWide { small: 0, large: 1 }));
    }

    #[test]
    fn the_verifier_rejects_what_is_not_delaunay() {
        // a square split along the wrong diagonal of a non-cocircular quad
        let pts = vec![[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.2]];
        assert!(verify(&pts, &[[0, 1, 3], [1, 2, 3]]).is_ok() || verify(&pts, &[[0, 1, 2], [0, 2, 3]]).is_ok());
        let both = [verify(&pts, &[[0, 1, 3], [1, 2, 3]]), verify(&pts, &[[0, 1, 2], [0, 2, 3]])];
        assert_eq!(both.iter().filter(|r| r.is_err()).count(), 1, "{both:?}");
        assert!(verify(&pts, &[[0, 3, 1], [1, 3, 2]]).unwrap_err().contains("counter-clockwise"));
        assert!(verify(&pts, &[[0, 1, 2]]).unwrap_err().contains("not a vertex"));
        // a non-convex boundary
        let pts = vec![[0.0, 0.0], [4.0, 0.0], [2.0, 1.0], [2.0, 4.0]];
        assert!(verify(&pts, &[[0, 1, 2], [0, 2, 3]]).is_err());
    }

    #[test]
    fn forks_share_the_past_and_add_or_drop_pending_points() {
        let pts = Family::Uniform.points(400, 5);
        let d = planar(&pts, Retention::FULL);
        let k = 150;
        let before: Vec<Vec<[u32; 3]>> = (0..d.len()).map(|s| d.snapshot(s).unwrap().triangles()).collect();
        let pending = d.pending(k).unwrap();
        let drop: Vec<u32> = pending.iter().copied().step_by(3).collect();
        let edit = Edit2 { add_points: vec![[0.5, 0.5], [2.0, 2.0], [-1.0, 0.25]], remove_points: drop.clone() };
        let f = d.fork(k, &edit).unwrap();
        assert_eq!(f.points().len(), 403);
        for (s, b) in before.iter().enumerate().take(k + 1) {
            assert_eq!(&f.snapshot(s).unwrap().triangles(), b, "shared version {s}");
        }
        let last = f.last();
        let verts = last.vertices();
        for x in &drop {
            assert!(verts.binary_search(x).is_err(), "dropped point {x} was inserted");
        }
        for x in [400, 401, 402] {
            assert!(verts.binary_search(&x).is_ok(), "added point {x} is missing");
        }
        let sub: Vec<Point2> = verts.iter().map(|&v| f.points()[v as usize]).collect();
        let idx = |v: u32| verts.binary_search(&v).unwrap() as u32;
        let local: Vec<[u32; 3]> = last.triangles().iter().map(|t| t.map(idx)).collect();
        verify(&sub, &local).unwrap();
        // the parent is unchanged
        for (s, b) in before.iter().enumerate() {
            assert_eq!(&d.snapshot(s).unwrap().triangles(), b);
        }
        assert!(matches!(
            d.fork(k, &Edit2 { remove_points: vec![d.inserted(3).unwrap()], ..Edit2::default() }),
            Err(HullError::NotPending { .. })
        ));
        assert!(matches!(d.fork(d.len(), &Edit2::default()), Err(HullError::StepOutOfRange { .. })));
        assert!(matches!(
            d.fork(3, &Edit2 { add_points: vec![[f64::INFINITY, 0.0]], ..Edit2::default() }),
            Err(HullError::NonFinite { index: 400, axis: 0 })
        ));
    }

    #[test]
    fn a_history_that_keeps_few_versions_rebuilds_the_others_the_same() {
        let pts = Family::Gaussian.points(500, 9);
        let full = planar(&pts, Retention::FULL);
        let sparse = planar(&pts, Retention::Every(50));
        let none = planar(&pts, Retention::None);
        assert_eq!(full.len(), sparse.len());
        for s in [0, 1, 49, 50, 51, 333, full.len() - 1] {
            let t = full.snapshot(s).unwrap().triangles();
            assert_eq!(sparse.snapshot(s).unwrap().triangles(), t, "every:50, version {s}");
            assert_eq!(none.snapshot(s).unwrap().triangles(), t, "none, version {s}");
        }
    }
}
