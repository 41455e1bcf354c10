//! The fast greedy core: the same insertions, flips and meshes as the reference build on the
//! paper's complex ([`crate::reference`]), with the working triangulation flat and each version a
//! persistent commit.
//!
//! - **Working state.** Triangles in flat arrays (vertices, the three neighbours across their
//!   edges, their scan figures); an indexed max-heap of the live triangles that have a candidate
//!   (no stale entries, no lookups to validate them); each insertion's new triangles scanned once
//!   its flips have settled (the reference scans every triangle it makes, also those the next
//!   flip destroys); scans by row spans with exact integer edge functions.
//! - **Versions.** After each insertion, the triangles it removed and those it made go into the
//!   lean record ([`ptri_complex::lean`], the one the hull uses) in one [`Store::replace`]: each
//!   touched vertex's association list is written once, and [`Store::freeze`] makes the version
//!   immutable. Every version is a complete complex (apex → `second → (third, data)`, three
//!   rotations per triangle; the data is the triangle's worst sample), answering `find_edge` in
//!   O(log n). A build resumed at version `k` ([`Terrain::resume`]) rebuilds its working state
//!   from version `k` and shares every version before it.
//! - **Exact figures.** The sum of squared errors of a version is kept as a double-double sum of
//!   its live triangles' sums: it does not drift over a million additions and subtractions.

use crate::grid::Grid;
use crate::tin::{
    FLOPS_SAMPLE, Geo, Greedy, Insert, Level, Limits, Mesh, Method, Summary, TinStats, TriInfo, clock, greedy_steps,
    pow2_scale, since,
};
use ptri_complex::lean::{NIL, ReplaceScratch, Store, Version};
use std::sync::Arc;

const NONE: u32 = u32::MAX;

mod build;
mod heap;
mod record;
mod scan;
use heap::*;
use record::*;
use scan::*;

/// 2^-90: below this fraction of its peak a pair-of-doubles sum may have lost digits.
const FADED: f64 = 1.0 / (1u128 << 90) as f64;

/// Children per node of the heap: 4 (shallower than binary; a node's four 16-byte entries fill
/// one cache line).
const ARITY: usize = 4;

/// The working triangulation of a build.
#[derive(Clone, Default)]
struct Work {
    /// Vertices of each triangle slot, counter-clockwise.
    tv: Vec<[u32; 3]>,
    /// `adj[t][k]`: the triangle across edge `(tv[t][k], tv[t][k+1])`, `NONE` on the border.
    adj: Vec<[u32; 3]>,
    /// Scan figures of each slot.
    info: Vec<TriInfo>,
    /// The insertion that made each slot's triangle (a slot made by the running insertion is not
    /// in the record yet).
    born: Vec<u32>,
    heap: Heap,
    sse: Sum,
}

/// Per-insertion buffers.
#[derive(Default)]
struct Buffers {
    check: Vec<u32>,
    made: Vec<u32>,
    removed: Vec<[u32; 3]>,
    removed_sse: Vec<f64>,
    added: Vec<([u32; 3], u32)>,
    /// The lifted step's cavity: its slots, the slots still to walk from (with the edge they were
    /// reached by), and the fan's edges `(u, v)` with the slot across each.
    lit: Vec<u32>,
    todo: Vec<(u32, usize)>,
    fan: Vec<(u32, u32, u32)>,
}

impl Work {
    fn edge_of(&self, t: u32, a: u32, b: u32) -> usize {
        let v = &self.tv[t as usize];
        (0..3).find(|&k| v[k] == a && v[(k + 1) % 3] == b).unwrap_or(0)
    }
    /// Points `t`'s neighbour across edge `(a, b)` of `t` back to `t`.
    fn relink(&mut self, t: u32, n: u32, a: u32, b: u32) {
        if n != NONE {
            let k = self.edge_of(n, b, a);
            self.adj[n as usize][k] = t;
        }
    }
    fn new_slot(&mut self) -> u32 {
        self.tv.push([0; 3]);
        self.adj.push([NONE; 3]);
        self.info.push(TriInfo { cand: NONE, err: -1.0, sse: 0.0, count: 0 });
        self.born.push(0);
        (self.tv.len() - 1) as u32
    }
    /// Gives slot `s` the triangle `v` with neighbours `n`, made by insertion `now`; a triangle
    /// there from an earlier insertion goes to `buf.removed` (it is in the record).
    fn set(&mut self, s: u32, v: [u32; 3], n: [u32; 3], now: u32, buf: &mut Buffers, fresh: bool) {
        let i = s as usize;
        if !fresh && self.born[i] != now {
            buf.removed.push(self.tv[i]);
            buf.removed_sse.push(self.info[i].sse);
        }
        self.tv[i] = v;
        self.adj[i] = n;
        self.born[i] = now;
        buf.made.push(s);
    }
}

/// A version's own figures (its point and triangle counts follow from `k` and its root): 24 bytes
/// instead of a 48-byte [`Level`].
#[derive(Clone, Copy, Debug)]
struct Figures {
    max_error: f64,
    rmse: f64,
    flops: u64,
}

fn level_of(base: usize, k: usize, ver: &Version, f: &Figures, keys: u64) -> Level {
    Level {
        points: base + k,
        triangles: ver.triangles(),
        max_error: f.max_error,
        rmse: f.rmse,
        flops: f.flops,
        key_comparisons: keys,
    }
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

/// Every resolution of a terrain, version `k` with the corners plus `k` inserted samples, each a
/// complete immutable complex in the lean record.
pub struct Terrain {
    summary: Summary,
    store: Store,
    versions: Vec<Version>,
    /// The record's key comparisons up to each version.
    keys: Vec<u64>,
    figures: Vec<Figures>,
    /// The sample each version inserted (`NONE` for version 0).
    inserted: Vec<u32>,
    /// Points of version 0.
    base: usize,
    ids: Ids,
    rules: Rules,
}

/// How a build inserts: the Delaunay step and the point of each step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
struct Rules {
    method: Method,
    insert: Insert,
}

impl std::ops::Deref for Terrain {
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
    ) -> Result<Terrain, ptri_complex::OptionError> {
        Ok(TerrainBuild::with_rules(grid, limits, method, insert)?.run().0)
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

    /// The figures of version `k` (clamped to the last).
    #[must_use]
    pub fn level(&self, k: usize) -> Level {
        let k = k.min(self.versions.len() - 1);
        level_of(self.base, k, &self.versions[k], &self.figures[k], self.keys[k])
    }

    /// Every version's figures.
    #[must_use]
    pub fn levels(&self) -> Vec<Level> {
        (0..self.versions.len()).map(|k| self.level(k)).collect()
    }

    /// Bytes held by the record of all versions (arenas, version roots and figures).
    #[must_use]
    pub fn bytes(&self) -> usize {
        self.store.bytes()
            + self.versions.capacity() * std::mem::size_of::<Version>()
            + self.figures.capacity() * std::mem::size_of::<Figures>()
            + self.keys.capacity() * 8
            + self.inserted.capacity() * 4
            + self.summary.bytes()
    }

    /// Bytes of the record's trie nodes and association lists, apart.
    #[must_use]
    pub fn record_bytes(&self) -> (usize, usize) {
        self.store.bytes_apart()
    }

    fn version(&self, k: usize) -> &Version {
        &self.versions[k.min(self.versions.len() - 1)]
    }

    /// The triangles of version `k` (grid samples, counter-clockwise), each once with its
    /// smallest vertex first.
    #[must_use]
    pub fn triangles(&self, k: usize) -> Vec<[u32; 3]> {
        let v = self.version(k);
        let ids = self.ids;
        let mut out = Vec::with_capacity(v.triangles());
        self.store.for_each_triangle(v, &mut |t, _| out.push(smallest_first(t.map(|x| ids.sample(x)))));
        out
    }

    /// The sample version `k` inserted (`None` for version 0, the corners, and past the last).
    #[must_use]
    pub fn inserted(&self, k: usize) -> Option<u32> {
        self.inserted.get(k).copied().filter(|&s| s != NONE)
    }

    /// In version `k`, the third vertex of the triangle on the oriented edge `(a, b)`: O(log n).
    #[must_use]
    pub fn find_edge(&self, k: usize, a: u32, b: u32) -> Option<u32> {
        let ids = self.ids;
        self.store.find_edge(self.version(k), ids.key(a), ids.key(b)).map(|(w, _)| ids.sample(w))
    }

    /// The vertices (grid samples) of version `k`, ascending.
    #[must_use]
    pub fn vertices(&self, k: usize) -> Vec<u32> {
        let ids = self.ids;
        let mut v: Vec<u32> = self.store.vertex_ids(self.version(k)).into_iter().map(|x| ids.sample(x)).collect();
        v.sort_unstable();
        v
    }

    /// The mesh of version `k` (as the reference build's: triangles sorted, vertices numbered in
    /// order of first use).
    #[must_use]
    pub fn mesh(&self, k: usize) -> Mesh {
        let k = k.min(self.versions.len() - 1);
        self.geo.mesh(self.triangles(k), self.level(k))
    }

    /// A build that goes on from version `k` with new `limits`: it shares versions `0..=k` with
    /// this terrain (their arenas, chunk by chunk) and rebuilds its working triangulation from
    /// version `k` (O(triangles + samples)). Its versions after `k` are its own.
    #[must_use]
    pub fn resume(&self, k: usize, limits: Limits) -> TerrainBuild {
        let limits = Limits { max_error: pow2_scale(limits.max_error, self.geo.k), ..limits };
        let k = k.min(self.versions.len() - 1);
        let started = clock();
        let mut store = self.store.fork();
        store.freeze();
        let ver = self.versions[k];
        let mut w = Work { heap: Heap::below(limits.max_error), ..Work::default() };
        let mut st = self.stats;
        // the working state from version k: its triangles, each turned as it was made (every
        // triangle made by an insertion ends at the sample it inserted, the newest of its three;
        // the corners' two start at the first corner, the smallest), so that the resumed build
        // takes its flips in the original order; their neighbours, their scans
        // a build that inserts circumcenters goes on with its own copy of the vertices off the
        // grid, those of versions 0..=k (the later ones are the original's)
        let geo = if self.rules.insert == Insert::Circumcenter {
            let n = self.geo.grid.heights.len() as u32;
            let mut g = Geo::clone(&self.geo);
            g.extra.truncate(self.inserted[..=k].iter().filter(|&&p| p != NONE && p >= n).count());
            Arc::new(g)
        } else {
            Arc::clone(&self.geo)
        };
        let vertices = geo.grid.heights.len() + geo.extra.len();
        let mut step = vec![0u32; vertices];
        for (j, &p) in self.inserted[..=k].iter().enumerate().skip(1) {
            step[p as usize] = j as u32;
        }
        // the corners' two triangles as the build made them, from the corner at (0, 0)
        let corner = geo.index(0, 0);
        let newest = |t: [u32; 3]| -> [u32; 3] {
            let r = t.map(|x| step[x as usize]);
            match (0..3).max_by_key(|&j| r[j]) {
                Some(m) if r[m] > 0 => [t[(m + 1) % 3], t[(m + 2) % 3], t[m]],
                _ => match (0..3).find(|&j| t[j] == corner) {
                    Some(m) => [t[m], t[(m + 1) % 3], t[(m + 2) % 3]],
                    None => t,
                },
            }
        };
        let mut tris = Vec::with_capacity(ver.triangles());
        let ids = self.ids;
        store.for_each_triangle(&ver, &mut |t, _| tris.push(newest(smallest_first(t.map(|x| ids.sample(x))))));
        let mut slot_of = std::collections::HashMap::with_capacity(tris.len() * 3);
        for (s, t) in tris.iter().enumerate() {
            for e in 0..3 {
                slot_of.insert((t[e], t[(e + 1) % 3]), s as u32);
            }
        }
        for t in &tris {
            let s = w.new_slot();
            w.tv[s as usize] = *t;
            w.adj[s as usize] = std::array::from_fn(|e| slot_of.get(&(t[(e + 1) % 3], t[e])).copied().unwrap_or(NONE));
            let info = scan(&geo, *t, &mut st);
            w.info[s as usize] = info;
            w.sse.add(info.sse);
            w.heap.update(&w.info, s);
        }
        // the record's table of each vertex's list run in version k (complete: NIL where none)
        let mut runs = vec![NIL; vertices];
        store.for_each_run(&ver, &mut |x, r| runs[ids.sample(x) as usize] = r);
        let points = self.base + k;
        let more = k + 1 == self.versions.len() || limits.allow(max_error(&w), points, ver.triangles());
        let rec = Recorder::new(store, ver, self.versions[..=k].to_vec(), self.keys[..=k].to_vec(), ids, runs);
        let held = Arc::clone(&rec.held);
        TerrainBuild {
            ids,
            rules: self.rules,
            geo,
            w,
            sink: Sink::new(rec),
            batch: Batch::default(),
            made: k + 1,
            figures: self.figures[..=k].to_vec(),
            inserted: self.inserted[..=k].to_vec(),
            valid: valid_count(&self.geo),
            points,
            stats: st,
            limits,
            more,
            ms: since(started),
            buf: Buffers::default(),
            max_bytes: None,
            held,
        }
    }
}

/// Vertex ids in the record: the Morton code of a sample's (column, row), so that the vertices
/// one insertion touches (near each other on the grid) share most of their trie path: fewer
/// nodes copied per version, fewer cache misses. Grids wider or taller than 2^16 keep sample
/// indices.
///
/// A build that inserts vertices off the grid (circumcenters, numbered from the sample count on)
/// keeps indices too, and grows its table of runs as they come.
#[derive(Clone, Copy)]
struct Ids {
    w: u32,
    morton: bool,
    off_grid: bool,
}

impl Ids {
    fn of(geo: &Geo, insert: Insert) -> Ids {
        let (w, h) = (geo.grid.width, geo.grid.height);
        let off_grid = insert == Insert::Circumcenter;
        Ids { w: w as u32, morton: w <= 1 << 16 && h <= 1 << 16 && !off_grid, off_grid }
    }
    #[inline]
    fn key(self, s: u32) -> u32 {
        if !self.morton {
            return s;
        }
        ptri_geom::morton::key2(s % self.w, s / self.w)
    }
    #[inline]
    fn sample(self, k: u32) -> u32 {
        if !self.morton {
            return k;
        }
        ptri_geom::morton::compact2(k >> 1) * self.w + ptri_geom::morton::compact2(k)
    }
    fn keys(self, t: [u32; 3]) -> [u32; 3] {
        t.map(|s| self.key(s))
    }
}

/// `t` rotated to start at its smallest vertex.
fn smallest_first(t: [u32; 3]) -> [u32; 3] {
    let m = (0..3).min_by_key(|&k| t[k]).unwrap_or(0);
    [t[m], t[(m + 1) % 3], t[(m + 2) % 3]]
}

/// A triangle's scan: by row spans on the grid, exactly as [`Geo::scan`] (a test checks it), which
/// scans a triangle with a vertex off the grid.
#[inline]
fn scan(geo: &Geo, t: [u32; 3], st: &mut TinStats) -> TriInfo {
    if geo.extra.is_empty() || !t.iter().any(|&i| geo.is_extra(i)) {
        scan_rows(geo, t, st)
    } else {
        geo.scan_off_grid(t, st)
    }
}

fn valid_count(geo: &Geo) -> u64 {
    geo.grid.heights.iter().filter(|h| !h.is_nan()).count() as u64
}

/// The working version's max error: the heap's top, or once the heap is empty (the build's
/// last version) the largest error below its floor, by a pass over the triangles.
fn max_error(w: &Work) -> f64 {
    match w.heap.top() {
        Some(s) => w.info[s as usize].err,
        None => w.info.iter().filter(|i| i.cand != NONE).map(|i| i.err).fold(0.0, f64::max),
    }
}

/// Versions a batch collects before it goes to the record thread.
const BATCH: usize = 256;

/// A terrain build in progress: [`advance`](TerrainBuild::advance) it some insertions at a time,
/// then [`finish`](TerrainBuild::finish) it into a [`Terrain`].
pub struct TerrainBuild {
    geo: Arc<Geo>,
    ids: Ids,
    w: Work,
    sink: Sink,
    batch: Batch,
    /// Versions made (committed or in a batch).
    made: usize,
    figures: Vec<Figures>,
    inserted: Vec<u32>,
    valid: u64,
    points: usize,
    stats: TinStats,
    limits: Limits,
    more: bool,
    ms: f64,
    buf: Buffers,
    max_bytes: Option<u64>,
    held: Arc<Held>,
    rules: Rules,
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn row_spans_scan_what_the_reference_scan_does() {
        let (w, h) = (23usize, 17usize);
        let heights: Vec<f64> =
            (0..w * h).map(|i| if i % 37 == 5 { f64::NAN } else { ((i * 7919) % 101) as f64 * 0.37 }).collect();
        let geo = Geo::new(Arc::new(Grid::new(w, h, heights).unwrap()));
        let mut rng = 12345u64;
        let mut next = |m: u64| {
            rng = rng.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (rng >> 33) % m
        };
        let mut tested = 0;
        for _ in 0..20000 {
            let t: [u32; 3] = std::array::from_fn(|_| next((w * h) as u64) as u32);
            if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
                continue;
            }
            let (mut s1, mut s2) = (TinStats::default(), TinStats::default());
            let a = geo.scan(t, &mut s1);
            let b = scan_rows(&geo, t, &mut s2);
            assert_eq!(
                (a.cand, a.err.to_bits(), a.sse.to_bits(), a.count),
                (b.cand, b.err.to_bits(), b.sse.to_bits(), b.count),
                "{t:?}"
            );
            assert_eq!(s1.samples_scanned, s2.samples_scanned, "{t:?}");
            tested += usize::from(a.count > 0);
        }
        assert!(tested > 1000);
    }

    #[test]
    fn grid_predicates_agree_with_robust() {
        let (w, h) = (300usize, 200usize);
        let geo = Geo::new(Arc::new(Grid::new(w, h, vec![0.0; w * h]).unwrap()));
        let mut rng = 99u64;
        let mut next = |m: u64| {
            rng = rng.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (rng >> 33) % m
        };
        let mut st = TinStats::default();
        let (mut zeros, mut cocircular) = (0, 0);
        for _ in 0..200_000 {
            // small neighbourhoods, so that collinear and cocircular cases are frequent
            let base = next((w * h) as u64) as i64;
            let q = |r: u64| {
                (base + (r % 7) as i64 - 3 + ((r / 7 % 7) as i64 - 3) * w as i64).clamp(0, (w * h - 1) as i64) as u32
            };
            let (a, b, c, d) = (q(next(49)), q(next(49)), q(next(49)), q(next(49)));
            let o = geo.orient(a, b, c, &mut st);
            assert_eq!(orient_grid(&geo, a, b, c, &mut st), o.partial_cmp(&0.0).unwrap() as i64);
            zeros += usize::from(o == 0.0);
            if o > 0.0 {
                let r = geo.incircle(a, b, c, d, &mut st);
                assert_eq!(
                    incircle_grid(&geo, a, b, c, d, &mut st),
                    r.partial_cmp(&0.0).unwrap() as i32,
                    "{a} {b} {c} {d}"
                );
                cocircular += usize::from(r == 0.0);
            }
        }
        assert!(zeros > 1000 && cocircular > 100, "{zeros} collinear, {cocircular} cocircular");
    }

    #[test]
    fn the_sum_does_not_drift() {
        let mut s = Sum::default();
        let xs: Vec<f64> = (0..100_000).map(|i| 1e11 / f64::from(i + 1) + 0.1).collect();
        for &x in &xs {
            s.add(x);
        }
        for &x in &xs {
            s.add(-x);
        }
        s.add(207.25);
        assert_eq!(s.value(), 207.25);
    }
}
