//! Greedy insertion (Garland & Heckbert 1995, as Blelloch et al. use it in *Persistent
//! Triangulations*, Section 5): the Delaunay triangulation of the grid is refined by inserting the
//! worst-approximated sample again and again; each insertion is a version of a persistent complex.

use crate::grid::Grid;
use ptri_complex::backend::{Backend, Trie};
use ptri_complex::{Complex, OptionError, Simplex, Vertex, counters};
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::sync::Arc;

const NONE: u32 = u32::MAX;

/// The build clock (0 on wasm32-unknown-unknown, where the JavaScript caller times the build).
pub(crate) fn clock() -> ptri_geom::clock::Clock {
    ptri_geom::clock::Clock::now()
}
/// Milliseconds since `t`.
pub(crate) fn since(t: ptri_geom::clock::Clock) -> f64 {
    t.ms()
}

pub(crate) use crate::kernel::FLOPS_SAMPLE;

mod geo;
mod greedy;
pub(crate) use greedy::{Greedy, steps as greedy_steps};
mod summary;
pub use summary::Summary;

/// A triangle's data: its worst sample (the next to insert) and its squared error sum.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriInfo {
    /// The sample of largest error inside it, `u32::MAX` if none.
    pub cand: u32,
    /// That sample's error.
    pub err: f64,
    /// Sum of squared errors of the samples it owns (each sample owned by exactly one triangle).
    pub sse: f64,
    /// Valid (not NODATA) samples it owns.
    pub count: u32,
}

/// When to stop inserting.
#[derive(Clone, Copy, Debug)]
pub struct Limits {
    /// Stop once every sample is within this error.
    pub max_error: f64,
    /// Stop at this many points.
    pub max_points: usize,
    /// Stop before exceeding this many triangles.
    pub max_triangles: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits { max_error: 0.0, max_points: usize::MAX, max_triangles: usize::MAX }
    }
}

impl Limits {
    /// Limits, checked: `usize::MAX` for no limit on points or triangles.
    ///
    /// # Errors
    /// A max error that is negative or not finite.
    pub fn new(max_error: f64, max_points: usize, max_triangles: usize) -> Result<Limits, OptionError> {
        if !(max_error.is_finite() && max_error >= 0.0) {
            return Err(OptionError::range("max error", max_error, "a non-negative number"));
        }
        Ok(Limits { max_error, max_points, max_triangles })
    }
}

/// One resolution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Level {
    /// Points (vertices) of the mesh.
    pub points: usize,
    /// Triangles.
    pub triangles: usize,
    /// Largest error of any sample.
    pub max_error: f64,
    /// Root-mean-square error over the valid samples.
    pub rmse: f64,
    /// Floating-point operations of the build up to this version.
    pub flops: u64,
    /// Key comparisons of the build up to this version.
    pub key_comparisons: u64,
}

pub use crate::kernel::TinStats;

/// A triangle mesh at one resolution: positions `(x, y, z)` with y north, indices counter-clockwise
/// seen from above.
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh {
    /// xyz interleaved.
    pub positions: Vec<f64>,
    /// Three per triangle, into `positions`.
    pub indices: Vec<u32>,
    /// The grid sample of each vertex.
    pub samples: Vec<u32>,
    /// This resolution's figures.
    pub level: Level,
}

/// The shared geometry of a build: the grid, and the height used for a NODATA vertex (the
/// lowest valid height). Heights whose largest magnitude lies outside 2^±200 are scaled by an exact
/// power of two `2^k` for the build ([`Geo::for_build`]: the squared errors can then neither
/// overflow nor underflow; the choices are those of the unscaled heights, exactly), and the
/// figures it reports are scaled back.
#[derive(Clone)]
pub(crate) struct Geo {
    pub grid: Arc<Grid>,
    fill: f64,
    /// The heights scanned: `grid.heights` scaled by `2^k`, when `k != 0`.
    scaled: Option<Vec<f64>>,
    pub k: i32,
    /// Vertices off the grid (footnote 6's circumcenters): `(u, v, z)` in grid units and scanned
    /// heights, vertex id `samples + i`.
    pub extra: Vec<[f64; 3]>,
}

pub(crate) use ptri_geom::pow2::scale as pow2_scale;

/// A candidate in the priority queue (largest error first; ties by sample index, for determinism).
#[derive(Clone, Copy)]
struct Cand {
    err: f64,
    cand: u32,
    tri: [u32; 3],
}
impl PartialEq for Cand {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Cand {}
impl PartialOrd for Cand {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Cand {
    fn cmp(&self, o: &Self) -> Ordering {
        self.err.total_cmp(&o.err).then_with(|| o.cand.cmp(&self.cand)).then_with(|| o.tri.cmp(&self.tri))
    }
}

fn tri(t: [u32; 3]) -> Simplex {
    Simplex::from_ids(t).expect("distinct vertices")
}

fn verts(s: &Simplex) -> [u32; 3] {
    s.ids().unwrap_or([0; 3])
}

/// Every resolution of a terrain: version `k` has the corners plus `k` inserted samples.
pub struct Terrain<B: Backend = Trie> {
    summary: Summary,
    versions: Vec<Complex<TriInfo, B>>,
    levels: Vec<Level>,
}

impl<B: Backend> std::ops::Deref for Terrain<B> {
    type Target = Summary;
    fn deref(&self) -> &Summary {
        &self.summary
    }
}

impl<B: Backend> Terrain<B> {
    /// Greedy insertion on `grid` until `limits`; every version kept.
    #[must_use]
    pub fn build(grid: Arc<Grid>, limits: Limits) -> Terrain<B> {
        Self::build_with(grid, limits, Method::Flip)
    }

    /// [`build`](Terrain::build) with the Delaunay step done by `method`.
    #[must_use]
    pub fn build_with(grid: Arc<Grid>, limits: Limits, method: Method) -> Terrain<B> {
        let mut b = TerrainBuild::<B>::with_method(grid, limits, method);
        while b.advance(usize::MAX) {}
        b.finish()
    }

    /// [`build`](Terrain::build) with the Delaunay step done by `method` and the point of each
    /// step chosen by `insert`.
    ///
    /// # Errors
    /// A pair that cannot be honoured ([`Insert::method`]).
    pub fn build_rules(
        grid: Arc<Grid>,
        limits: Limits,
        method: Method,
        insert: Insert,
    ) -> Result<Terrain<B>, OptionError> {
        let mut b = TerrainBuild::<B>::with_rules(grid, limits, method, insert)?;
        while b.advance(usize::MAX) {}
        Ok(b.finish())
    }

    /// The figures of version `k` (clamped to the last).
    #[must_use]
    pub fn level(&self, k: usize) -> Level {
        self.levels[k.min(self.levels.len() - 1)]
    }

    /// Every version's figures.
    #[must_use]
    pub fn levels(&self) -> &[Level] {
        &self.levels
    }

    /// The complex of version `k`.
    #[must_use]
    pub fn complex(&self, k: usize) -> &Complex<TriInfo, B> {
        &self.versions[k.min(self.versions.len() - 1)]
    }

    /// The mesh of version `k`.
    #[must_use]
    pub fn mesh(&self, k: usize) -> Mesh {
        let k = k.min(self.versions.len() - 1);
        let tris: Vec<[u32; 3]> = self.versions[k].simplices(2).unwrap_or_default().iter().map(verts).collect();
        self.geo.mesh(tris, self.levels[k])
    }
}

/// How each insertion restores the Delaunay property.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum Method {
    /// Split the triangle holding the sample, then flip edges by `incircle` (Lawson).
    #[default]
    Flip,
    /// The paper's method: the triangulation is the lower hull of the samples lifted to the
    /// paraboloid `z = u² + v²`, so an insertion is a hull step — the faces the lifted sample sees
    /// (the triangles whose circumcircle holds it, strictly: lifted `orient3d` is `incircle`)
    /// are replaced by the tent from it to their horizon.
    Lift,
}

impl std::str::FromStr for Method {
    type Err = OptionError;
    fn from_str(s: &str) -> Result<Self, OptionError> {
        match s {
            "flip" => Ok(Method::Flip),
            "lift" => Ok(Method::Lift),
            _ => Err(OptionError::word("method", s, "'flip' or 'lift'")),
        }
    }
}

/// Which point each greedy step inserts.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum Insert {
    /// The worst-approximated sample (Garland–Heckbert).
    #[default]
    Sample,
    /// The paper's footnote 6: the circumcenter of the triangle holding the worst sample
    /// (designed to avoid narrow triangles), a new vertex off the grid whose height is
    /// interpolated (bilinearly) from the four samples around it; the worst sample instead where
    /// the circumcenter is off the grid or by NODATA. Needs [`Method::Lift`]: the circumcenter
    /// need not lie in the worst triangle, only in its circumcircle, which makes that triangle lit.
    Circumcenter,
}

impl Insert {
    /// The Delaunay step to use for this insertion rule with `asked` (`None`: none asked for):
    /// [`Insert::Circumcenter`] needs [`Method::Lift`] and takes it by default; asked together
    /// with [`Method::Flip`] it is refused (a pair that cannot be honoured), never overridden.
    ///
    /// # Errors
    /// [`OptionError`] for circumcenters with the flip step.
    pub fn method(self, asked: Option<Method>) -> Result<Method, OptionError> {
        match (self, asked) {
            (Insert::Circumcenter, Some(Method::Flip)) => Err(OptionError::word(
                "method",
                "flip",
                "'lift' with insert 'circumcenter' (a circumcenter need not lie in the triangle it improves: \
                 only the lifted step inserts it)",
            )),
            (Insert::Circumcenter, _) => Ok(Method::Lift),
            (Insert::Sample, m) => Ok(m.unwrap_or_default()),
        }
    }
}

impl std::str::FromStr for Insert {
    type Err = OptionError;
    fn from_str(s: &str) -> Result<Self, OptionError> {
        match s {
            "sample" => Ok(Insert::Sample),
            "circumcenter" => Ok(Insert::Circumcenter),
            _ => Err(OptionError::word("insert", s, "'sample' or 'circumcenter'")),
        }
    }
}

impl<B: Backend> Greedy for Builder<B> {
    type At = [u32; 3];
    type Stop = std::convert::Infallible;
    fn figures(&mut self) -> (f64, usize, usize) {
        (self.max_error(), self.points, self.complex.len())
    }
    fn worst(&mut self) -> Option<(u32, [u32; 3])> {
        self.heap.pop().map(|top| (top.cand, top.tri))
    }
    fn circumcenter(&mut self, t: [u32; 3]) -> Option<u32> {
        Arc::get_mut(&mut self.geo).and_then(|g| g.circumcenter_vertex(t, &mut self.stats))
    }
    fn insert_at(&mut self, p: u32, t: [u32; 3]) {
        match self.method {
            Method::Flip => self.insert(p, t),
            Method::Lift => self.insert_lifted(p, t),
        }
    }
    fn commit(&mut self, _: u32) {
        self.points += 1;
        self.snapshot();
    }
}

struct Builder<B: Backend> {
    insert: Insert,
    method: Method,
    geo: Arc<Geo>,
    complex: Complex<TriInfo, B>,
    heap: BinaryHeap<Cand>,
    versions: Vec<Complex<TriInfo, B>>,
    levels: Vec<Level>,
    sse: f64,
    valid: u64,
    points: usize,
    stats: TinStats,
    keys0: u64,
}

impl<B: Backend> Builder<B> {
    fn new(geo: Arc<Geo>) -> Self {
        let valid = geo.grid.heights.iter().filter(|h| !h.is_nan()).count() as u64;
        Builder {
            insert: Insert::Sample,
            method: Method::Flip,
            geo,
            complex: Complex::empty(),
            heap: BinaryHeap::new(),
            versions: Vec::new(),
            levels: Vec::new(),
            sse: 0.0,
            valid,
            points: 0,
            stats: TinStats::default(),
            keys0: counters::read().key_comparisons,
        }
    }

    fn add(&mut self, t: [u32; 3]) {
        let info = self.geo.scan(t, &mut self.stats);
        self.sse += info.sse;
        if info.cand != NONE {
            self.heap.push(Cand { err: info.err, cand: info.cand, tri: t });
        }
        // the triangle is new in this version: adding cannot fail
        let _ = self.complex.add_mut(&tri(t), info);
    }

    fn remove(&mut self, t: [u32; 3]) {
        if let Ok(info) = self.complex.rem_mut(&tri(t)) {
            self.sse -= info.sse;
        }
    }

    fn max_error(&mut self) -> f64 {
        while let Some(top) = self.heap.peek() {
            if self.complex.data(&tri(top.tri)).is_some_and(|d| d.cand == top.cand) {
                return top.err;
            }
            self.heap.pop();
        }
        0.0
    }

    fn snapshot(&mut self) {
        let max_error = self.max_error();
        let rmse = if self.valid > 0 { (self.sse.max(0.0) / self.valid as f64).sqrt() } else { 0.0 };
        let keys = counters::read().key_comparisons - self.keys0;
        self.levels.push(Level {
            points: self.points,
            triangles: self.complex.len(),
            max_error,
            rmse,
            flops: self.stats.flops,
            key_comparisons: keys,
        });
        self.versions.push(self.complex.clone());
    }

    /// The first version: the corners' two triangles (or a 1 x N grid's points).
    fn start(&mut self) -> bool {
        let (w, h) = (self.geo.grid.width as i64, self.geo.grid.height as i64);
        if w < 2 || h < 2 {
            // a 1 x N grid has no triangles: every sample is a point of the (flat) result
            self.points = (w * h) as usize;
            self.snapshot();
            return false;
        }
        let g = Arc::clone(&self.geo);
        let (a, b, c, d) = (g.index(0, 0), g.index(w - 1, 0), g.index(w - 1, h - 1), g.index(0, h - 1));
        self.points = 4;
        self.add([a, b, c]);
        self.add([a, c, d]);
        self.snapshot();
        true
    }

    /// Up to `max` insertions; false once a limit is reached.
    fn steps(&mut self, limits: Limits, max: usize) -> bool {
        let insert = self.insert;
        greedy_steps(self, &limits, insert, max).unwrap_or_else(|never: std::convert::Infallible| match never {})
    }

    /// Inserts sample `p`, which lies in (or on the boundary of) triangle `t`, then restores the
    /// Delaunay property by flips.
    fn insert(&mut self, p: u32, t: [u32; 3]) {
        let g = Arc::clone(&self.geo);
        let o: [f64; 3] = std::array::from_fn(|k| g.orient(t[k], t[(k + 1) % 3], p, &mut self.stats));
        let mut check: Vec<(u32, u32)> = Vec::new();
        if let Some(k) = (0..3).find(|&k| o[k] == 0.0) {
            // on edge (x, y) = (t[k], t[k+1])
            let (x, y, z) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
            self.remove([x, y, z]);
            self.add([y, z, p]);
            self.add([z, x, p]);
            check.extend([(y, z), (z, x)]);
            if let Some((q, _)) = self.complex.find_edge(Vertex::from_id(y), Vertex::from_id(x)) {
                let q = q.id();
                self.remove([y, x, q]);
                self.add([x, q, p]);
                self.add([q, y, p]);
                check.extend([(x, q), (q, y)]);
            }
        } else {
            let [a, b, c] = t;
            self.remove(t);
            self.add([a, b, p]);
            self.add([b, c, p]);
            self.add([c, a, p]);
            check.extend([(a, b), (b, c), (c, a)]);
        }
        while let Some((u, v)) = check.pop() {
            // triangle (u, v, p); is the vertex across (u, v) inside its circle?
            let Some((q, _)) = self.complex.find_edge(Vertex::from_id(v), Vertex::from_id(u)) else { continue };
            let q = q.id();
            if self.complex.find_edge(Vertex::from_id(u), Vertex::from_id(v)).map(|x| x.0.id()) != Some(p) {
                continue;
            }
            if g.incircle(u, v, p, q, &mut self.stats) > 0.0 {
                self.stats.flips += 1;
                self.remove([u, v, p]);
                self.remove([v, u, q]);
                self.add([u, q, p]);
                self.add([q, v, p]);
                check.extend([(u, q), (q, v)]);
            }
        }
    }
}

impl<B: Backend> Builder<B> {
    /// Inserts sample `p`, which lies in (or on the boundary of) triangle `t`, as a hull step on
    /// the lifted samples: the lit faces (circumcircle strictly holding `p`, found from `t`
    /// across their edges) are replaced by the fan from `p` to the cavity's boundary. A boundary
    /// edge of the grid that `p` lies on is split (no face is made on it).
    fn insert_lifted(&mut self, p: u32, t: [u32; 3]) {
        let g = Arc::clone(&self.geo);
        let name = |t: [u32; 3]| {
            let k = (0..3).min_by_key(|&k| t[k]).unwrap_or(0);
            [t[k], t[(k + 1) % 3], t[(k + 2) % 3]]
        };
        let mut lit = vec![name(t)];
        let mut todo = vec![t];
        let mut fan = Vec::new();
        while let Some(f) = todo.pop() {
            for k in 0..3 {
                let (u, v) = (f[k], f[(k + 1) % 3]);
                match self.complex.find_edge(Vertex::from_id(v), Vertex::from_id(u)) {
                    Some((w, _)) => {
                        let h = [v, u, w.id()];
                        if lit.contains(&name(h)) {
                            continue;
                        }
                        if g.incircle(v, u, w.id(), p, &mut self.stats) > 0.0 {
                            lit.push(name(h));
                            todo.push(h);
                        } else {
                            fan.push([u, v, p]);
                        }
                    }
                    None => {
                        // the grid's boundary: split where p lies on it
                        if g.orient(u, v, p, &mut self.stats) != 0.0 {
                            fan.push([u, v, p]);
                        }
                    }
                }
            }
        }
        for f in lit {
            self.remove(f);
        }
        for f in fan {
            self.add(f);
        }
    }
}

/// A terrain build in progress: [`advance`](TerrainBuild::advance) it some insertions at a time (to
/// report progress), then [`finish`](TerrainBuild::finish) it.
pub struct TerrainBuild<B: Backend = Trie> {
    b: Builder<B>,
    limits: Limits,
    more: bool,
    ms: f64,
}

impl<B: Backend> TerrainBuild<B> {
    /// Sets up the build (the first version: the grid's two corner triangles).
    #[must_use]
    pub fn new(grid: Arc<Grid>, limits: Limits) -> Self {
        Self::with_method(grid, limits, Method::Flip)
    }

    /// Sets up the build with the Delaunay step done by `method`.
    #[must_use]
    pub fn with_method(grid: Arc<Grid>, limits: Limits, method: Method) -> Self {
        let started = clock();
        let mut b = Builder::<B>::new(Arc::new(Geo::new(grid)));
        b.method = method;
        let (more, cmp) = counters::measure(|| b.start());
        b.stats.dict_ops += cmp.dict_ops;
        b.stats.key_comparisons += cmp.key_comparisons;
        TerrainBuild { b, limits, more, ms: since(started) }
    }

    /// Sets up the build with the Delaunay step done by `method` and the point chosen by
    /// `insert`.
    ///
    /// # Errors
    /// A pair that cannot be honoured ([`Insert::method`]: circumcenters with the flip step).
    pub fn with_rules(grid: Arc<Grid>, limits: Limits, method: Method, insert: Insert) -> Result<Self, OptionError> {
        let method = insert.method(Some(method))?;
        let started = clock();
        let mut b = Builder::<B>::new(Arc::new(Geo::new(grid)));
        b.method = method;
        b.insert = insert;
        let (more, cmp) = counters::measure(|| b.start());
        b.stats.dict_ops += cmp.dict_ops;
        b.stats.key_comparisons += cmp.key_comparisons;
        Ok(TerrainBuild { b, limits, more, ms: since(started) })
    }

    /// Up to `max` more insertions; false once a limit is reached (the build is complete).
    pub fn advance(&mut self, max: usize) -> bool {
        if !self.more {
            return false;
        }
        let started = clock();
        let limits = self.limits;
        let b = &mut self.b;
        let (more, cmp) = counters::measure(|| b.steps(limits, max));
        b.stats.dict_ops += cmp.dict_ops;
        b.stats.key_comparisons += cmp.key_comparisons;
        self.more = more;
        self.ms += since(started);
        more
    }

    /// The current version's figures.
    #[must_use]
    pub fn level(&self) -> Level {
        self.b.levels[self.b.levels.len() - 1]
    }

    /// All versions made, as a [`Terrain`].
    #[must_use]
    pub fn finish(self) -> Terrain<B> {
        let b = self.b;
        let summary = Summary::new(b.geo, b.levels[0].points, b.levels.iter().map(|l| l.max_error), b.stats, self.ms);
        Terrain { summary, versions: b.versions, levels: b.levels }
    }
}
