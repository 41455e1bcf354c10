//! The terrain build, written once over where its triangles live ([`Store`]): set-up, the greedy
//! loop ([`greedy`]), the insertions ([`insert`]), each version's figures, the memory budget, and
//! the finished [`Terrain`] with its queries.

use crate::grid::Grid;
use crate::kernel::TinStats;
use crate::model::{Geo, Insert, Level, Limits, Mesh, Method, NONE, Summary, clock, pow2_scale, since};
use ptri_complex::OptionError;
use std::sync::Arc;

mod greedy;
pub(crate) mod insert;
pub(crate) mod lean;
pub mod store;

pub(crate) use greedy::{Greedy, steps as greedy_steps};
use insert::Scratch;
pub use store::{Record, Store, Tin};

/// How a build inserts: the Delaunay step and the point of each step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Rules {
    pub(crate) method: Method,
    pub(crate) insert: Insert,
}

/// A version's own figures (its point and triangle counts follow from `k` and its record): 24
/// bytes instead of a 48-byte [`Level`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct Figures {
    pub(crate) max_error: f64,
    pub(crate) rmse: f64,
    pub(crate) flops: u64,
}

/// A terrain build stopped at its memory budget ([`TerrainBuild::set_max_bytes`]), between two
/// insertions: the build is as it was after its last one, every version intact; finish it (the
/// versions that fit), or raise the budget and go on.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OverBudget {
    /// Versions made.
    pub versions: usize,
    /// Bytes the build holds.
    pub held: u64,
    /// Its budget.
    pub limit: u64,
    /// Bytes per version so far.
    pub per_version: u64,
}

impl std::fmt::Display for OverBudget {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "out of memory budget: the terrain build stopped after {} versions holding {} bytes (budget {}), \
             about {} bytes per version; each further point needs about as much. Ask for fewer points \
             (maxPoints) or a larger max error, or allow more memory",
            self.versions, self.held, self.limit, self.per_version
        )
    }
}

impl std::error::Error for OverBudget {}

/// Every resolution of a terrain: version `k` has the corners plus `k` inserted points, each a
/// complete immutable triangulation in the store's record (the lean record by default; the
/// paper's complex with [`crate::ComplexStore`]).
pub struct Terrain<S: Store = crate::Lean> {
    pub(crate) summary: Summary,
    pub(crate) record: S::Record,
    pub(crate) figures: Vec<Figures>,
    /// The point each version inserted (`NONE` for version 0).
    pub(crate) inserted: Vec<u32>,
    /// Points of version 0.
    pub(crate) base: usize,
    pub(crate) rules: Rules,
}

impl<S: Store> std::ops::Deref for Terrain<S> {
    type Target = Summary;
    fn deref(&self) -> &Summary {
        &self.summary
    }
}

impl Terrain {
    /// Greedy insertion on `grid` until `limits`; every version kept.
    #[must_use]
    pub fn build(grid: Arc<Grid>, limits: Limits) -> Terrain {
        // no budget: nothing stops the build but its limits
        TerrainBuild::new(grid, limits).run().0
    }

    /// [`build`](Terrain::build) with the Delaunay step done by `method` (`None`: the one
    /// `insert` takes) and the point of each step chosen by `insert`.
    ///
    /// # Errors
    /// A pair that cannot be honoured ([`Insert::method`]).
    pub fn build_rules(
        grid: Arc<Grid>,
        limits: Limits,
        method: Option<Method>,
        insert: Insert,
    ) -> Result<Terrain, OptionError> {
        Terrain::build_on(grid, limits, method, insert)
    }
}

impl<S: Store> Terrain<S> {
    /// [`Terrain::build_rules`] on the store `S`.
    ///
    /// # Errors
    /// A pair that cannot be honoured ([`Insert::method`]).
    pub fn build_on(
        grid: Arc<Grid>,
        limits: Limits,
        method: Option<Method>,
        insert: Insert,
    ) -> Result<Self, OptionError> {
        Ok(TerrainBuild::<S>::start_on(grid, limits, method, insert)?.run().0)
    }

    /// The Delaunay step of this build.
    #[must_use]
    pub fn method(&self) -> Method {
        self.rules.method
    }

    /// The insertion rule of this build.
    #[must_use]
    pub fn insert(&self) -> Insert {
        self.rules.insert
    }

    fn at(&self, k: usize) -> usize {
        k.min(self.figures.len() - 1)
    }

    /// The figures of version `k` (clamped to the last).
    #[must_use]
    pub fn level(&self, k: usize) -> Level {
        let k = self.at(k);
        let f = &self.figures[k];
        Level {
            points: self.base + k,
            triangles: self.record.triangles(k),
            max_error: f.max_error,
            rmse: f.rmse,
            flops: f.flops,
            key_comparisons: self.record.keys(k),
        }
    }

    /// Every version's figures.
    #[must_use]
    pub fn levels(&self) -> Vec<Level> {
        (0..self.figures.len()).map(|k| self.level(k)).collect()
    }

    /// Bytes held by the record of all versions and the build's figures.
    #[must_use]
    pub fn bytes(&self) -> usize {
        self.record.bytes()
            + self.figures.capacity() * std::mem::size_of::<Figures>()
            + self.inserted.capacity() * 4
            + self.summary.bytes()
    }

    /// Bytes of the record's index nodes and association lists, apart ([`Record::bytes_apart`]).
    #[must_use]
    pub fn record_bytes(&self) -> (usize, usize) {
        self.record.bytes_apart()
    }

    /// The triangles of version `k` (counter-clockwise), each once with its smallest vertex first.
    #[must_use]
    pub fn triangles(&self, k: usize) -> Vec<[u32; 3]> {
        let k = self.at(k);
        let mut out = Vec::with_capacity(self.record.triangles(k));
        self.record.for_each_triangle(k, &mut |t| out.push(smallest_first(t)));
        out
    }

    /// The point version `k` inserted (`None` for version 0, the corners, and past the last).
    #[must_use]
    pub fn inserted(&self, k: usize) -> Option<u32> {
        self.inserted.get(k).copied().filter(|&s| s != NONE)
    }

    /// In version `k`, the third vertex of the triangle on the oriented edge `(a, b)`: O(log n).
    #[must_use]
    pub fn find_edge(&self, k: usize, a: u32, b: u32) -> Option<u32> {
        self.record.find_edge(self.at(k), a, b)
    }

    /// The vertices of version `k`, ascending.
    #[must_use]
    pub fn vertices(&self, k: usize) -> Vec<u32> {
        let mut v = self.record.vertices(self.at(k));
        v.sort_unstable();
        v
    }

    /// The mesh of version `k`: triangles sorted, vertices numbered in order of first use.
    #[must_use]
    pub fn mesh(&self, k: usize) -> Mesh {
        let k = self.at(k);
        self.geo.mesh(self.triangles(k), self.level(k))
    }

    /// Whether version `k` is consistent as its store's structure (a message where it is not).
    ///
    /// # Errors
    /// The store's own finding.
    pub fn check_consistent(&self, k: usize) -> Result<(), String> {
        self.record.check_consistent(self.at(k))
    }
}

/// `t` rotated to start at its smallest vertex.
pub(crate) fn smallest_first(t: [u32; 3]) -> [u32; 3] {
    let m = (0..3).min_by_key(|&k| t[k]).unwrap_or(0);
    [t[m], t[(m + 1) % 3], t[(m + 2) % 3]]
}

pub(crate) fn valid_count(geo: &Geo) -> u64 {
    geo.grid.heights.iter().filter(|h| !h.is_nan()).count() as u64
}

/// A terrain build in progress: [`advance`](TerrainBuild::advance) it some insertions at a time,
/// then [`finish`](TerrainBuild::finish) it into a [`Terrain`].
pub struct TerrainBuild<S: Store = crate::Lean> {
    pub(crate) geo: Arc<Geo>,
    pub(crate) s: S,
    pub(crate) scratch: Scratch<S::Tri>,
    /// Versions made (committed or on their way to the record).
    pub(crate) made: usize,
    pub(crate) figures: Vec<Figures>,
    pub(crate) inserted: Vec<u32>,
    pub(crate) valid: u64,
    pub(crate) points: usize,
    pub(crate) stats: TinStats,
    pub(crate) limits: Limits,
    pub(crate) more: bool,
    pub(crate) ms: f64,
    pub(crate) rules: Rules,
    /// The memory budget ([`TerrainBuild::set_max_bytes`]).
    pub(crate) max_bytes: Option<u64>,
}

impl TerrainBuild {
    /// Sets up the build (the first version: the grid's two corner triangles).
    #[must_use]
    pub fn new(grid: Arc<Grid>, limits: Limits) -> Self {
        Self::with(grid, limits, Rules::default())
    }

    /// Sets up the build with the Delaunay step done by `method` (`None`: the one `insert`
    /// takes) and the point of each step chosen by `insert`: the flip step (the default), the
    /// paper's lifted hull step ([`Method::Lift`]), or footnote 6's circumcenters
    /// ([`Insert::Circumcenter`], which take the lifted step).
    ///
    /// # Errors
    /// A pair that cannot be honoured ([`Insert::method`]: circumcenters with the flip step).
    pub fn with_rules(
        grid: Arc<Grid>,
        limits: Limits,
        method: Option<Method>,
        insert: Insert,
    ) -> Result<Self, OptionError> {
        Self::start_on(grid, limits, method, insert)
    }
}

impl<S: Store> TerrainBuild<S> {
    /// [`TerrainBuild::with_rules`] on the store `S`.
    ///
    /// # Errors
    /// A pair that cannot be honoured ([`Insert::method`]).
    pub fn start_on(
        grid: Arc<Grid>,
        limits: Limits,
        method: Option<Method>,
        insert: Insert,
    ) -> Result<Self, OptionError> {
        let method = insert.method(method)?;
        Ok(Self::with(grid, limits, Rules { method, insert }))
    }

    fn with(grid: Arc<Grid>, limits: Limits, rules: Rules) -> Self {
        let started = clock();
        let geo = Arc::new(Geo::for_build(grid));
        let limits = Limits { max_error: pow2_scale(limits.max_error, geo.k), ..limits };
        let s = S::new(&geo, rules.insert, limits.max_error);
        let mut b = TerrainBuild {
            valid: valid_count(&geo),
            geo,
            s,
            scratch: Scratch::default(),
            made: 0,
            figures: Vec::new(),
            inserted: Vec::new(),
            points: 0,
            stats: TinStats::default(),
            limits,
            more: true,
            ms: 0.0,
            rules,
            max_bytes: None,
        };
        b.more = b.start();
        b.ms = since(started);
        b
    }

    /// The first version: the corners' two triangles (or a 1 x N grid's points, the last version).
    fn start(&mut self) -> bool {
        let g = Arc::clone(&self.geo);
        let (w, h) = (g.grid.width as i64, g.grid.height as i64);
        self.inserted.push(NONE);
        if w < 2 || h < 2 {
            // a 1 x N grid has no triangles: every sample is a point of the (flat) result
            self.points = (w * h) as usize;
            self.snapshot();
            return false;
        }
        let (a, b, c, d) = (g.index(0, 0), g.index(w - 1, 0), g.index(w - 1, h - 1), g.index(0, h - 1));
        self.points = 4;
        self.s.begin(&g, &mut self.stats, [[a, b, c], [a, c, d]]);
        self.snapshot();
        true
    }

    /// The working version's figures, then a version of it.
    fn snapshot(&mut self) {
        let sse = self.s.sse();
        let rmse = if self.valid > 0 { (sse.max(0.0) / self.valid as f64).sqrt() } else { 0.0 };
        // the figures in the grid's units (the build's are scaled by 2^k where heights are extreme)
        let (max_error, rmse) = (self.geo.unscale(self.s.max_error()), self.geo.unscale(rmse));
        self.figures.push(Figures { max_error, rmse, flops: self.stats.flops });
        self.s.commit();
        self.made += 1;
    }

    /// Up to `max` more insertions; false once a limit is reached (the build is complete).
    ///
    /// # Errors
    /// [`OverBudget`] once the build holds more than its budget ([`set_max_bytes`]; checked
    /// before the first insertion of a call and every 64 after): the build stays as it was after
    /// its last insertion.
    ///
    /// [`set_max_bytes`]: TerrainBuild::set_max_bytes
    pub fn advance(&mut self, max: usize) -> Result<bool, OverBudget> {
        if !self.more {
            return Ok(false);
        }
        let started = clock();
        let (limits, insert) = (self.limits, self.rules.insert);
        let r = greedy_steps(self, &limits, insert, max);
        self.more = *r.as_ref().unwrap_or(&true);
        self.ms += since(started);
        r
    }

    /// Every insertion to the end, or to the memory budget: the terrain of every version made, and
    /// the budget's error if that is where it stopped.
    #[must_use]
    pub fn run(mut self) -> (Terrain<S>, Option<OverBudget>) {
        let stopped = self.advance(usize::MAX).err();
        (self.finish(), stopped)
    }

    /// The current version's figures.
    #[must_use]
    pub fn level(&self) -> Level {
        let f = &self.figures[self.made - 1];
        Level {
            points: self.points,
            triangles: self.s.triangles(),
            max_error: f.max_error,
            rmse: f.rmse,
            flops: f.flops,
            // what the record (perhaps on its own thread) has counted so far
            key_comparisons: self.s.keys_so_far(),
        }
    }

    /// All versions made, as a [`Terrain`].
    #[must_use]
    pub fn finish(mut self) -> Terrain<S> {
        let base = self.points + 1 - self.made;
        let record = self.s.finish(&mut self.stats);
        self.figures.shrink_to_fit();
        self.inserted.shrink_to_fit();
        let summary = Summary::new(self.geo, base, self.figures.iter().map(|l| l.max_error), self.stats, self.ms);
        Terrain { summary, record, figures: self.figures, inserted: self.inserted, base, rules: self.rules }
    }

    /// Bytes of the build's own figures (beside its store's).
    pub(crate) fn own_bytes(&self) -> usize {
        self.figures.capacity() * std::mem::size_of::<Figures>() + self.inserted.capacity() * 4
    }
}

impl<S: Store> Greedy for TerrainBuild<S> {
    type At = S::Tri;
    type Stop = OverBudget;
    fn figures(&mut self) -> (f64, usize, usize) {
        (self.s.max_error(), self.points, self.s.triangles())
    }
    fn worst(&mut self) -> Option<(u32, S::Tri)> {
        self.s.worst()
    }
    fn stop_before(&self, i: usize) -> Option<OverBudget> {
        if self.max_bytes.is_some() && (i == 0 || self.made.is_multiple_of(64)) { self.over_budget() } else { None }
    }
    fn circumcenter(&mut self, t: S::Tri) -> Option<u32> {
        // the build's own vertices (a resumed build copied its prefix's)
        let t = self.s.corners(t);
        Arc::get_mut(&mut self.geo).and_then(|g| g.circumcenter_vertex(t, &mut self.stats))
    }
    fn insert_at(&mut self, p: u32, t: S::Tri) {
        let g = Arc::clone(&self.geo);
        self.s.start_insert(self.made as u32);
        insert::insert(&mut self.s, &g, &mut self.stats, &mut self.scratch, self.rules.method, p, t);
        self.s.settle(&g, &mut self.stats);
    }
    fn commit(&mut self, p: u32) {
        self.inserted.push(p);
        self.points += 1;
        self.snapshot();
    }
}

impl<S: Store> TerrainBuild<S> {
    /// Sets the memory budget: [`advance`](Self::advance) stops with [`OverBudget`] once the
    /// build holds more than `max` bytes. `None`: no budget. Only a store that measures what it
    /// holds has one (the lean store; [`Store::held_bytes`]).
    pub fn set_max_bytes(&mut self, max: Option<u64>) {
        self.max_bytes = max;
    }

    /// Bytes the build holds: its store (the record of every version so far, the working
    /// triangulation and its queue) and its figures; 0 on a store that does not measure them.
    /// The grid is the caller's and not counted.
    #[must_use]
    pub fn held_bytes(&self) -> u64 {
        self.s.held_bytes(self.made).map_or(0, |s| s + self.own_bytes() as u64)
    }

    fn over_budget(&self) -> Option<OverBudget> {
        let limit = self.max_bytes?;
        self.s.held_bytes(self.made)?;
        let held = self.held_bytes();
        (held > limit).then(|| OverBudget {
            versions: self.made,
            held,
            limit,
            per_version: held / (self.made as u64).max(1),
        })
    }
}
