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

mod error;
pub use error::DelaunayError;
use ptri_complex::lean::{NIL, ReplaceScratch, Store, Version};
pub use ptri_geom::Retention;
use std::ops::ControlFlow;
use std::sync::Arc;

/// A point in the plane.
pub type Point = [f64; 2];

/// The vertex id of the point at (vertical) infinity; point `i` is vertex `i + 1`.
pub const GHOST: u32 = 0;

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
pub struct Degenerate {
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
    Degenerate(Degenerate),
}

/// Points to add to a fork, or pending ones to drop before they are inserted.
#[derive(Clone, Debug, Default)]
pub struct Edit {
    /// New points (they get the next input indices, in this order).
    pub add_points: Vec<Point>,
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
    points: Arc<[Point]>,
    /// The same scaled by a power of two, exactly: what the predicates read.
    internal: Arc<[Point]>,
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
pub struct Snapshot {
    owner: Delaunay,
    store: Option<Arc<Store>>,
    version: Version,
    step: usize,
}

fn orient(a: &Point, b: &Point, c: &Point, n: &mut u64) -> i32 {
    *n += 1;
    ptri_geom::exact::orient2d(a, b, c)
}

/// [`orient`] on a set checked once to lie in the fast range (`fast`: no per-call range check).
#[inline]
fn orient_of(fast: bool, a: &Point, b: &Point, c: &Point, n: &mut u64) -> i32 {
    if fast {
        *n += 1;
        ptri_geom::exact::orient2d_in_range(a, b, c)
    } else {
        orient(a, b, c, n)
    }
}

/// Whether `d` is strictly inside the circumcircle of the counter-clockwise triangle `(a, b, c)`:
/// the sign of `orient3d` of the four points lifted to `z = x² + y²`, exactly.
fn in_circle(a: &Point, b: &Point, c: &Point, d: &Point, n: &mut u64) -> bool {
    *n += 1;
    ptri_geom::exact::incircle(a, b, c, d) > 0
}

/// [`in_circle`] on a set checked once to lie in the fast range.
#[inline]
fn in_circle_of(fast: bool, a: &Point, b: &Point, c: &Point, d: &Point, n: &mut u64) -> bool {
    if fast {
        *n += 1;
        ptri_geom::exact::incircle_in_range(a, b, c, d) > 0
    } else {
        in_circle(a, b, c, d, n)
    }
}

/// Whether face `t` (vertex ids) is lit by `p`: strictly inside a solid face's circumcircle, or
/// outside a ghost face's hull edge (or on its open segment); counted in `stats`. The one test of
/// the serial build and of the mirror a build on two threads plans on.
fn lit(pts: &[Point], fast: bool, t: [u32; 3], p: &Point, stats: &mut DelaunayStats) -> bool {
    let at = |v: u32| &pts[(v - 1) as usize];
    let mut k = 0;
    while k < 3 && t[k] != GHOST {
        k += 1;
    }
    if k == 3 {
        return in_circle_of(fast, at(t[0]), at(t[1]), at(t[2]), p, &mut stats.incircle_tests);
    }
    // ghost (u, v, GHOST): the outside of hull edge u -> v is on its left
    let (u, v) = (t[(k + 1) % 3], t[(k + 2) % 3]);
    let (pu, pv) = (at(u), at(v));
    match orient_of(fast, pu, pv, p, &mut stats.orient_tests) {
        1 => true,
        0 => strictly_between(pu, pv, p),
        _ => false,
    }
}

/// Whether `p`, on the line of `a` and `b`, lies strictly between them (exact: coordinate
/// comparisons along an axis where they differ).
fn strictly_between(a: &Point, b: &Point, p: &Point) -> bool {
    let k = usize::from(a[0] == b[0]);
    (a[k] < p[k] && p[k] < b[k]) || (b[k] < p[k] && p[k] < a[k])
}

/// The Morton (Z-order) key of a point in a bounding box, 16 bits per axis.
fn morton(p: &Point, lo: &Point, span: &Point) -> u32 {
    let q = |k: usize| -> u32 {
        if span[k] > 0.0 { (((p[k] - lo[k]) / span[k]) * 65535.0).clamp(0.0, 65535.0) as u32 } else { 0 }
    };
    ptri_geom::morton::key2(q(0), q(1))
}

fn morton_sorted(pts: &[Point], idx: &mut [u32]) {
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
    let mut rng = ptri_geom::SplitMix64::new(0x005e_ed0f_b410);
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

/// Checks every coordinate (the hull's check); returns the exact scaling exponent: the largest
/// magnitude put in `[1, 2)` unless that would lose bits of the smallest (the predicates are exact
/// either way; scaling keeps most of them on the fast path).
fn validate(points: &[Point]) -> Result<i32, DelaunayError> {
    let (lo, hi) = ptri_geom::coords::check(points, (u32::MAX - 1) as usize)?;
    Ok(ptri_geom::pow2::exact_exponent_to_fit(lo, hi, 0))
}

fn scaled(points: &[Point], k: i32) -> Arc<[Point]> {
    points.iter().map(|p| [ptri_geom::pow2::scale(p[0], k), ptri_geom::pow2::scale(p[1], k)]).collect()
}

/// The working state of one future's build: the store, the newest version, and buffers.
struct Builder<'a> {
    pts: &'a [Point],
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
    /// Every coordinate in the predicates' fast range (checked once for the set: the usual case),
    /// so no test checks its own.
    fast: bool,
}

/// A vertex whose run in the working version has not been read yet.
const UNKNOWN: u32 = u32::MAX - 1;

impl<'a> Builder<'a> {
    /// A builder going on from version `v` of `store` (`last`: the newest vertex inserted).
    fn new(pts: &'a [Point], store: Store, v: Version, last: u32, stats: DelaunayStats) -> Builder<'a> {
        Builder {
            pts,
            store,
            v,
            last,
            scratch: ReplaceScratch::default(),
            lit: Vec::new(),
            big: std::collections::HashSet::new(),
            todo: Vec::new(),
            tent: Vec::new(),
            runs: vec![UNKNOWN; pts.len() + 1],
            stats,
            fast: ptri_geom::exact::incircle_range_holds(pts),
        }
    }
}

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
    fn at(&self, v: u32) -> &Point {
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
    fn third(&mut self, a: u32, b: u32) -> Result<u32, DelaunayError> {
        let r = self.run_of(a);
        let s = self.store.stride();
        self.store
            .lists
            .get(r)
            .chunks_exact(s)
            .find(|e| e[0] == b)
            .map(|e| e[1])
            .ok_or_else(|| DelaunayError::Internal(format!("delaunay: edge ({a}, {b}) has no face")))
    }

    fn lit(&mut self, t: [u32; 3], p: &Point) -> bool {
        lit(self.pts, self.fast, t, p, &mut self.stats)
    }

    /// The face where a walk from the last point's faces to `p` stops: a solid face whose closed
    /// triangle holds `p`, or the ghost face of a hull edge `p` is strictly outside of.
    fn locate(&mut self, p: &Point) -> Result<[u32; 3], DelaunayError> {
        let r = self.run_of(self.last);
        let list = self.store.lists.get(r);
        // the walk starts at the solid face (last, x, y) with the smallest x: a rule of the
        // triangulation alone (not of the store's list order), so a mirror of it starts there too
        let mut t: Option<[u32; 3]> = None;
        for e in list.chunks_exact(self.store.stride()) {
            if e[0] != GHOST && e[1] != GHOST && t.is_none_or(|t| e[0] < t[1]) {
                t = Some([self.last, e[0], e[1]]);
            }
        }
        let mut t =
            t.ok_or_else(|| DelaunayError::Internal(format!("delaunay: vertex {} has no solid face", self.last)))?;
        let limit = 4 * (self.v.triangles() as u64 + 8);
        let mut steps = 0u64;
        'walk: loop {
            steps += 1;
            if steps > limit {
                return Err(DelaunayError::Internal("delaunay: the walk does not end".into()));
            }
            // start at a different edge each step, so a walk cannot circle (a cheap remembering)
            let s = (steps % 3) as usize;
            for j in 0..3 {
                let k = (s + j) % 3;
                let (a, b) = (t[k], t[(k + 1) % 3]);
                let (pa, pb) = (*self.at(a), *self.at(b));
                if orient_of(self.fast, &pa, &pb, p, &mut self.stats.orient_tests) < 0 {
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
    fn insert(&mut self, i: u32) -> Result<Inserted, DelaunayError> {
        let pv = i + 1;
        let p = *self.at(pv);
        let start = self.locate(&p)?;
        if let Some(&d) = start.iter().find(|&&x| x != GHOST && *self.at(x) == p) {
            return Ok(Inserted::Duplicate(d - 1));
        }
        if !self.lit(start, &p) {
            return Err(DelaunayError::Internal(format!("delaunay: the face {start:?} holding point {i} is not lit")));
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
        // every vertex the change touches is read (the table must be complete for them); the
        // new one is not a vertex yet
        self.runs[pv as usize] = NIL;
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
/// Builds the persistent Delaunay triangulation of `points`, keeping the versions `retention`
/// names. Every finite coordinate is accepted, and every test on it is exact.
///
/// # Errors
/// [`DelaunayError::NonFinite`] naming the first NaN or infinite coordinate;
/// [`DelaunayError::TooManyPoints`].
pub fn build(points: impl Into<Arc<[Point]>>, retention: Retention) -> Result<Built, DelaunayError> {
    build_with_progress(points, retention, &mut no_progress)
}

/// A build's progress callback: `(inserted, total)`, called every few thousand insertions and at
/// the end; [`ControlFlow::Break`] stops the build there ([`DelaunayError::Cancelled`]: nothing
/// of it is kept, its memory is given back).
pub type Progress<'a> = dyn FnMut(usize, usize) -> ControlFlow<()> + 'a;

/// The progress callback of a build that nobody follows (`&mut no_progress`).
pub fn no_progress(_: usize, _: usize) -> ControlFlow<()> {
    ControlFlow::Continue(())
}

/// [`build`], calling `progress(inserted, total)` every few thousand insertions (and at the end),
/// for a viewer that shows how far a long build has got, and may stop it.
///
/// # Errors
/// As [`build`]; [`DelaunayError::Cancelled`] where `progress` stopped it.
pub fn build_with_progress(
    points: impl Into<Arc<[Point]>>,
    retention: Retention,
    progress: &mut Progress,
) -> Result<Built, DelaunayError> {
    Ok(build_within(points, retention, None, progress)?.0)
}

/// [`build_with_progress`] within a memory budget: a build that would hold more than `max_bytes`
/// stops before the insertions that would go over, and gives the history of the versions that
/// fit (the points not inserted stay pending in its last version: a fork can go on from there)
/// with the [`DelaunayError::OverBudget`] that stopped it.
///
/// # Errors
/// As [`build`].
pub fn build_within(
    points: impl Into<Arc<[Point]>>,
    retention: Retention,
    max_bytes: Option<u64>,
    progress: &mut Progress,
) -> Result<(Built, Option<DelaunayError>), DelaunayError> {
    build_on(points, retention, max_bytes, 1, progress)
}

/// [`build_within`] on `threads` threads: with two or more, each insertion is planned on this
/// thread (the walk, the lit faces, the tent, on a mirror of the newest triangulation) and made
/// on the persistent store by a second thread — where there is one (a second core, or the
/// WebAssembly host's pool); else in line. Every version, counter and saved file is the
/// one-thread build's, word for word (but the build time); a memory budget stops it a few
/// insertions later than on one thread (it reads what the store apart last said it holds).
///
/// # Errors
/// As [`build`]; [`DelaunayError::NoThread`] for `threads == 0`.
pub fn build_on(
    points: impl Into<Arc<[Point]>>,
    retention: Retention,
    max_bytes: Option<u64>,
    threads: usize,
    progress: &mut Progress,
) -> Result<(Built, Option<DelaunayError>), DelaunayError> {
    if threads == 0 {
        return Err(DelaunayError::NoThread);
    }
    let clock = ptri_geom::clock::Clock::now();
    let points: Arc<[Point]> = points.into();
    let scale = validate(&points)?;
    let internal = scaled(&points, scale);
    let mut order: Vec<u32> = (0..points.len() as u32).collect();
    morton_sorted(&internal, &mut order);
    // the first triangle: the first point, the next distinct one, the next off their line
    let at = |i: u32| &internal[i as usize];
    let Some(&a) = order.first() else {
        return Ok((Built::Degenerate(Degenerate { dim: 0, vertices: Vec::new() }), None));
    };
    let Some(bpos) = order.iter().position(|&j| at(j) != at(a)) else {
        return Ok((Built::Degenerate(Degenerate { dim: 0, vertices: vec![a] }), None));
    };
    let b = order[bpos];
    let mut n = 0;
    let Some(cpos) = order.iter().position(|&j| orient(at(a), at(b), at(j), &mut n) != 0) else {
        return Ok((Built::Degenerate(Degenerate { dim: 1, vertices: along_line(&internal, &order) }), None));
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
    let (mut d, stopped) = if threads > 1 && ptri_geom::apart::available() {
        apart::run(inner, va, progress, max_bytes)?
    } else {
        run(inner, va, progress, max_bytes)?
    };
    d.stats.build_ms = clock.ms();
    Ok((Built::Planar(Delaunay { inner: Arc::new(d) }), stopped))
}

/// The distinct points of a collinear set in order along their line.
fn along_line(pts: &[Point], order: &[u32]) -> Vec<u32> {
    let mut v = order.to_vec();
    v.sort_by(|&i, &j| {
        let (p, q) = (pts[i as usize], pts[j as usize]);
        p[0].total_cmp(&q[0]).then(p[1].total_cmp(&q[1])).then(i.cmp(&j))
    });
    v.dedup_by(|j, i| pts[*i as usize] == pts[*j as usize]);
    v
}

/// Insertions between two calls of a build's progress callback.
const PROGRESS_EVERY: usize = 8192;

/// Insertions between two checks of the memory budget.
const BUDGET_EVERY: usize = 64;

/// Inserts `inner.order` from `inner.base`, recording versions; within `max_bytes`, stops before
/// the insertions that would go over (returning the error that says so beside the history).
fn run(
    mut inner: Inner,
    last: u32,
    progress: &mut Progress,
    max_bytes: Option<u64>,
) -> Result<(Inner, Option<DelaunayError>), DelaunayError> {
    let pts = Arc::clone(&inner.internal);
    let mut store = std::mem::take(&mut inner.store);
    store.freeze();
    let mut b = Builder::new(&pts, store, inner.base, last, inner.stats);
    let total = inner.order.len();
    let start_bytes = b.store.bytes() as u64;
    // what the build holds beside its store's growth: its points (input and scaled), its order,
    // the builder's run cache and its step records (reserved once)
    let fixed = if max_bytes.is_some() {
        inner.steps.reserve_exact(total);
        (inner.points.len() * 2 * std::mem::size_of::<Point>() + (inner.order.capacity() + b.runs.capacity()) * 4)
            as u64
    } else {
        0
    };
    let mut stopped = None;
    for (pos, &i) in inner.order.iter().enumerate() {
        if pos % PROGRESS_EVERY == 0 && pos > 0 && progress(pos, total).is_break() {
            return Err(DelaunayError::Cancelled { inserted: pos });
        }
        if let Some(limit) = max_bytes
            && pos % BUDGET_EVERY == 0
        {
            // what this future holds: its own store's growth and its step records; the next
            // batch costs about what the last ones did (at least a chunk of the arena's)
            let grown = (b.store.bytes() as u64).saturating_sub(start_bytes);
            let held = fixed + grown + (inner.steps.capacity() * std::mem::size_of::<Step>()) as u64;
            let per = if pos > 0 { grown / pos as u64 } else { 0 };
            if held + per * 2 * BUDGET_EVERY as u64 > limit {
                let steps = inner.steps.len();
                stopped = Some(DelaunayError::OverBudget { steps, held, limit, need: per * (total - pos) as u64 });
                break;
            }
        }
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
    // the last version is always kept (also when the last points were duplicates, or the
    // budget stopped the build)
    if let Some(s) = inner.steps.last_mut()
        && s.version.is_none()
    {
        s.version = Some(b.v);
        b.store.freeze();
    }
    // the last call cannot stop it: the build is made
    let _ = progress(total, total);
    inner.stats = b.stats;
    inner.store = b.store;
    Ok((inner, stopped))
}

mod apart;
mod family;
mod file;
mod history;
pub mod io;
mod verify;
pub use family::Family;
pub use verify::{Violation, verify};

#[cfg(test)]
mod tests;
