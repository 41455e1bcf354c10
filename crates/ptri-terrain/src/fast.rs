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
use crate::tin::{FLOPS_SAMPLE, Geo, Level, Limits, Mesh, TinStats, TriInfo, clock, pow2_scale, since};
use ptri_complex::lean::{NIL, ReplaceScratch, Store, Version};
use std::sync::Arc;

const NONE: u32 = u32::MAX;

/// A sum kept as an unevaluated pair `hi + lo` (Knuth's two-sum): adding and subtracting the
/// same values leaves no residue, so the sum of a version is its live triangles' sum, not the
/// history of its changes.
#[derive(Clone, Copy, Debug, Default)]
struct Sum {
    hi: f64,
    lo: f64,
    /// The largest magnitude the sum has held since it was last summed afresh: a pair of doubles
    /// keeps about 2^-100 of it, so a sum that falls far below it is summed again from its terms.
    peak: f64,
}

/// 2^-90: below this fraction of its peak a pair-of-doubles sum may have lost digits.
const FADED: f64 = 1.0 / (1u128 << 90) as f64;

impl Sum {
    fn add(&mut self, x: f64) {
        let s = self.hi + x;
        let bp = s - self.hi;
        let err = (self.hi - (s - bp)) + (x - bp);
        self.hi = s;
        self.lo += err;
        // renormalise so `lo` stays small
        let s2 = self.hi + self.lo;
        self.lo -= s2 - self.hi;
        self.hi = s2;
        self.peak = self.peak.max(s2.abs()).max(x.abs());
    }
    /// Whether the value may have lost digits to the pair's precision (it is below 2^-90 of the
    /// largest magnitude it held): then the caller sums the terms again.
    fn faded(&self) -> bool {
        self.peak > 0.0 && self.value().abs() < self.peak * FADED
    }
    fn value(self) -> f64 {
        self.hi + self.lo
    }
}

/// Children per node of the heap: 4 (shallower than binary; a node's four 16-byte entries fill
/// one cache line).
const ARITY: usize = 4;

/// An entry of the heap: a slot's key (its error, then its candidate sample) kept inline, so
/// that sifting compares neighbouring entries instead of loading each slot's figures.
#[derive(Clone, Copy)]
struct Entry {
    err: f64,
    cand: u32,
    slot: u32,
}

impl Entry {
    /// Whether `self` comes before `o`: larger error first, ties by the smaller sample index
    /// (the order of the reference build's heap; live candidates are distinct, so the order is
    /// strict and the top does not depend on the heap's shape).
    #[inline]
    fn above(&self, o: &Entry) -> bool {
        match self.err.total_cmp(&o.err) {
            std::cmp::Ordering::Greater => true,
            std::cmp::Ordering::Less => false,
            std::cmp::Ordering::Equal => self.cand < o.cand,
        }
    }
}

/// An indexed 4-ary max-heap of triangle slots, by error. Only slots whose error is above
/// `floor` (the build's max-error limit) are in it: the others can never be the worst triangle
/// while the build goes on, so they cost no heap work at all.
#[derive(Clone)]
struct Heap {
    h: Vec<Entry>,
    pos: Vec<u32>,
    floor: f64,
}

impl Default for Heap {
    fn default() -> Self {
        Heap { h: Vec::new(), pos: Vec::new(), floor: f64::NEG_INFINITY }
    }
}

impl Heap {
    /// An empty heap for a build that stops at max error `limit`.
    fn below(limit: f64) -> Heap {
        Heap { floor: if limit.is_nan() { f64::NEG_INFINITY } else { limit }, ..Heap::default() }
    }
    fn up(&mut self, mut i: usize) {
        let e = self.h[i];
        while i > 0 {
            let parent = (i - 1) / ARITY;
            let q = self.h[parent];
            if !e.above(&q) {
                break;
            }
            self.h[i] = q;
            self.pos[q.slot as usize] = i as u32;
            i = parent;
        }
        self.h[i] = e;
        self.pos[e.slot as usize] = i as u32;
    }
    fn down(&mut self, mut i: usize) {
        let e = self.h[i];
        let n = self.h.len();
        loop {
            let first = ARITY * i + 1;
            if first >= n {
                break;
            }
            let mut c = first;
            for j in first + 1..(first + ARITY).min(n) {
                if self.h[j].above(&self.h[c]) {
                    c = j;
                }
            }
            if !self.h[c].above(&e) {
                break;
            }
            self.h[i] = self.h[c];
            self.pos[self.h[i].slot as usize] = i as u32;
            i = c;
        }
        self.h[i] = e;
        self.pos[e.slot as usize] = i as u32;
    }
    /// Puts slot `s` where its (new) figures belong: in, moved, or out when it has no candidate.
    fn update(&mut self, info: &[TriInfo], s: u32) {
        if self.pos.len() <= s as usize {
            self.pos.resize(s as usize + 1, NONE);
        }
        let at = self.pos[s as usize];
        let x = &info[s as usize];
        let has = x.cand != NONE && x.err > self.floor;
        let e = Entry { err: x.err, cand: x.cand, slot: s };
        match (at == NONE, has) {
            (true, false) => {}
            (true, true) => {
                self.h.push(e);
                self.up(self.h.len() - 1);
            }
            (false, true) => {
                self.h[at as usize] = e;
                self.up(at as usize);
                let at = self.pos[s as usize] as usize;
                self.down(at);
            }
            (false, false) => {
                self.pos[s as usize] = NONE;
                let last = self.h.pop().unwrap_or(e);
                if last.slot != s {
                    self.h[at as usize] = last;
                    self.pos[last.slot as usize] = at;
                    self.up(at as usize);
                    let at = self.pos[last.slot as usize] as usize;
                    self.down(at);
                }
            }
        }
    }
    fn top(&self) -> Option<u32> {
        self.h.first().map(|e| e.slot)
    }
}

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

/// `orient2d` on grid coordinates, exactly in integers (a grid with two rows and columns or more
/// has sides below 2^31: the products and their difference fit in `i64`): the sign of `robust::orient2d`, counted the same.
#[inline]
fn orient_grid(geo: &Geo, a: u32, b: u32, c: u32, st: &mut TinStats) -> i64 {
    st.orient_tests += 1;
    st.flops += crate::tin::FLOPS_ORIENT2D;
    let (pa, pb, pc) = (geo.uv(a), geo.uv(b), geo.uv(c));
    ((pb.0 - pa.0) * (pc.1 - pa.1) - (pb.1 - pa.1) * (pc.0 - pa.0)).signum()
}

/// `incircle` on grid coordinates, exactly in `i128` (sides below 2^24, so every term is below
/// 2^100; larger grids take `robust::incircle`): positive when `d` is strictly inside the circle through the counter-clockwise
/// `a, b, c`, as `robust::incircle`, counted the same. No adaptive slow path for cocircular
/// samples, which are common on grids.
#[inline]
fn incircle_grid(geo: &Geo, a: u32, b: u32, c: u32, d: u32, st: &mut TinStats) -> i32 {
    if geo.grid.width.max(geo.grid.height) >= 1 << 24 {
        // beyond i128 for the worst case: the adaptive predicate
        return geo.incircle(a, b, c, d, st).partial_cmp(&0.0).map_or(0, |o| o as i32);
    }
    st.incircle_tests += 1;
    st.flops += crate::tin::FLOPS_INCIRCLE;
    let pd = geo.uv(d);
    if geo.grid.width.max(geo.grid.height) < 1 << 14 {
        // differences below 2^14: every term below 2^58, the sum below 2^61, in i64 (i128 is
        // emulated in WASM)
        let rel = |x: u32| {
            let p = geo.uv(x);
            (p.0 - pd.0, p.1 - pd.1)
        };
        let (a, b, c) = (rel(a), rel(b), rel(c));
        let lift = |p: (i64, i64)| p.0 * p.0 + p.1 * p.1;
        let det =
            lift(a) * (b.0 * c.1 - b.1 * c.0) - lift(b) * (a.0 * c.1 - a.1 * c.0) + lift(c) * (a.0 * b.1 - a.1 * b.0);
        return det.signum() as i32;
    }
    let rel = |x: u32| {
        let p = geo.uv(x);
        (i128::from(p.0 - pd.0), i128::from(p.1 - pd.1))
    };
    let (a, b, c) = (rel(a), rel(b), rel(c));
    let lift = |p: (i128, i128)| p.0 * p.0 + p.1 * p.1;
    let det = lift(a) * (b.0 * c.1 - b.1 * c.0) - lift(b) * (a.0 * c.1 - a.1 * c.0) + lift(c) * (a.0 * b.1 - a.1 * b.0);
    det.signum() as i32
}

fn scan_rows(geo: &Geo, t: [u32; 3], st: &mut TinStats) -> TriInfo {
    // the same samples, order, ownership and arithmetic as `Geo::scan`, a row span at a time
    let p = t.map(|i| geo.uv(i));
    let (w, h) = (geo.grid.width as i64, geo.grid.height as i64);
    let area = (p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[1].1 - p[0].1) * (p[2].0 - p[0].0);
    let mut info = TriInfo { cand: NONE, err: -1.0, sse: 0.0, count: 0 };
    if area <= 0 {
        return info;
    }
    let on_border = |a: (i64, i64), b: (i64, i64)| {
        (a.0 == b.0 && (a.0 == 0 || a.0 == w - 1)) || (a.1 == b.1 && (a.1 == 0 || a.1 == h - 1))
    };
    // edge k runs from p[k+1] to p[k+2]: e_k(u, v) = du (v - a.v) - dv (u - a.u) >= need_k
    let mut need = [0i64; 3];
    let mut du = [0i64; 3];
    let mut dv = [0i64; 3];
    for k in 0..3 {
        let (a, b) = (p[(k + 1) % 3], p[(k + 2) % 3]);
        du[k] = b.0 - a.0;
        dv[k] = b.1 - a.1;
        let owns_zero = on_border(a, b) || (dv[k] == 0 && du[k] < 0) || dv[k] < 0;
        need[k] = i64::from(!owns_zero);
    }
    let z = t.map(|i| geo.z(i));
    let umin = p[0].0.min(p[1].0).min(p[2].0);
    let umax = p[0].0.max(p[1].0).max(p[2].0);
    let vmin = p[0].1.min(p[1].1).min(p[2].1);
    let vmax = p[0].1.max(p[1].1).max(p[2].1);
    let inv = 1.0 / area as f64;
    let heights = geo.heights();
    let mut scanned = 0u64;
    for v in vmin..=vmax {
        // e_k(u) = c_k - dv_k u
        let mut lo = umin;
        let mut hi = umax;
        let mut c = [0i64; 3];
        for k in 0..3 {
            let a = p[(k + 1) % 3];
            c[k] = du[k] * (v - a.1) + dv[k] * a.0;
            let r = c[k] - need[k]; // dv_k u <= r
            if dv[k] == 0 {
                if r < 0 {
                    hi = lo - 1;
                }
            } else if dv[k] > 0 {
                hi = hi.min(r.div_euclid(dv[k]));
            } else {
                // u >= r / dv_k, dv_k < 0
                lo = lo.max(-(r.div_euclid(-dv[k])));
            }
        }
        if lo > hi {
            continue;
        }
        // a sample on two edge lines is a vertex (no error): a vertex on this row is an end of
        // the span (the span is the row's cut through the triangle), so the ends are trimmed
        for q in p {
            if q.1 == v {
                if q.0 == lo {
                    lo += 1;
                } else if q.0 == hi {
                    hi -= 1;
                }
            }
        }
        if lo > hi {
            continue;
        }
        let row = (h - 1 - v) * w;
        // the edge functions as f64: integers below 2^53, so every step is exact and each value
        // is the reference's `e as f64`, bit for bit
        let mut e = [(c[0] - dv[0] * lo) as f64, (c[1] - dv[1] * lo) as f64, (c[2] - dv[2] * lo) as f64];
        let step = [dv[0] as f64, dv[1] as f64, dv[2] as f64];
        let cells = &heights[(row + lo) as usize..=(row + hi) as usize];
        scanned += cells.len() as u64;
        for (j, &hgt) in cells.iter().enumerate() {
            if !hgt.is_nan() {
                let interp = (e[0] * z[0] + e[1] * z[1] + e[2] * z[2]) * inv;
                let err = (hgt - interp).abs();
                info.sse += err * err;
                info.count += 1;
                if err > info.err {
                    info.err = err;
                    info.cand = (row + lo) as u32 + j as u32;
                }
            }
            e[0] -= step[0];
            e[1] -= step[1];
            e[2] -= step[2];
        }
    }
    st.samples_scanned += scanned;
    st.flops += FLOPS_SAMPLE * scanned;
    info
}

/// A version's own figures (its point and triangle counts follow from `k` and its root): 24 bytes
/// instead of a 48-byte [`Level`].
#[derive(Clone, Copy, Debug)]
struct Figures {
    max_error: f64,
    rmse: f64,
    flops: u64,
}

fn level_of(base: usize, k: usize, ver: &Version, f: &Figures) -> Level {
    Level {
        points: base + k,
        triangles: ver.triangles(),
        max_error: f.max_error,
        rmse: f.rmse,
        flops: f.flops,
        key_comparisons: 0,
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
    pub(crate) geo: Arc<Geo>,
    store: Store,
    versions: Vec<Version>,
    figures: Vec<Figures>,
    /// The sample each version inserted (`NONE` for version 0).
    inserted: Vec<u32>,
    /// Points of version 0.
    base: usize,
    best: Vec<f64>,
    stats: TinStats,
    build_ms: f64,
}

impl Terrain {
    /// Greedy insertion on `grid` until `limits`; every version kept.
    #[must_use]
    pub fn build(grid: Arc<Grid>, limits: Limits) -> Terrain {
        // no budget: nothing stops the build but its limits
        TerrainBuild::new(grid, limits).run().0
    }

    /// The number of versions.
    #[must_use]
    pub fn len(&self) -> usize {
        self.versions.len()
    }

    /// Always false: version 0 exists.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.versions.is_empty()
    }

    /// The figures of version `k` (clamped to the last).
    #[must_use]
    pub fn level(&self, k: usize) -> Level {
        let k = k.min(self.versions.len() - 1);
        level_of(self.base, k, &self.versions[k], &self.figures[k])
    }

    /// Every version's figures.
    #[must_use]
    pub fn levels(&self) -> Vec<Level> {
        (0..self.versions.len()).map(|k| self.level(k)).collect()
    }

    /// The version with `points` points (the finest if there are fewer): O(1).
    #[must_use]
    pub fn at_points(&self, points: usize) -> usize {
        points.saturating_sub(self.base).min(self.versions.len() - 1)
    }

    /// The coarsest version whose max error is at most `e` (the finest if none is): O(log n).
    #[must_use]
    pub fn at_error(&self, e: f64) -> usize {
        let k = self.best.partition_point(|&m| m > e);
        k.min(self.versions.len() - 1)
    }

    /// The grid.
    #[must_use]
    pub fn grid(&self) -> &Arc<Grid> {
        &self.geo.grid
    }

    /// The counters of the build.
    #[must_use]
    pub fn stats(&self) -> TinStats {
        self.stats
    }

    /// Wall time of the build in milliseconds.
    #[must_use]
    pub fn build_ms(&self) -> f64 {
        self.build_ms
    }

    /// Bytes held by the record of all versions (arenas, version roots and figures).
    #[must_use]
    pub fn bytes(&self) -> usize {
        self.store.bytes()
            + self.versions.capacity() * std::mem::size_of::<Version>()
            + self.figures.capacity() * std::mem::size_of::<Figures>()
            + self.inserted.capacity() * 4
            + self.best.capacity() * 8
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
        let ids = Ids::of(&self.geo);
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
        let ids = Ids::of(&self.geo);
        self.store.find_edge(self.version(k), ids.key(a), ids.key(b)).map(|(w, _)| ids.sample(w))
    }

    /// The vertices (grid samples) of version `k`, ascending.
    #[must_use]
    pub fn vertices(&self, k: usize) -> Vec<u32> {
        let ids = Ids::of(&self.geo);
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
        let mut step = vec![0u32; self.geo.grid.heights.len()];
        for (j, &p) in self.inserted[..=k].iter().enumerate().skip(1) {
            step[p as usize] = j as u32;
        }
        let newest = |t: [u32; 3]| -> [u32; 3] {
            let r = t.map(|x| step[x as usize]);
            match (0..3).max_by_key(|&j| r[j]) {
                Some(m) if r[m] > 0 => [t[(m + 1) % 3], t[(m + 2) % 3], t[m]],
                _ => t,
            }
        };
        let mut tris = Vec::with_capacity(ver.triangles());
        let ids = Ids::of(&self.geo);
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
            let info = scan_rows(&self.geo, *t, &mut st);
            w.info[s as usize] = info;
            w.sse.add(info.sse);
            w.heap.update(&w.info, s);
        }
        // the record's table of each vertex's list run in version k (complete: NIL where none)
        let mut runs = vec![NIL; self.geo.grid.heights.len()];
        store.for_each_run(&ver, &mut |x, r| runs[ids.sample(x) as usize] = r);
        let points = self.base + k;
        let more = k + 1 == self.versions.len() || limits_allow(&w, points, ver.triangles(), limits);
        let rec = Recorder::new(store, ver, self.versions[..=k].to_vec(), ids, runs);
        let held = Arc::clone(&rec.held);
        TerrainBuild {
            ids,
            geo: Arc::clone(&self.geo),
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
#[derive(Clone, Copy)]
struct Ids {
    w: u32,
    morton: bool,
}

impl Ids {
    fn of(geo: &Geo) -> Ids {
        let (w, h) = (geo.grid.width, geo.grid.height);
        Ids { w: w as u32, morton: w <= 1 << 16 && h <= 1 << 16 }
    }
    #[inline]
    fn key(self, s: u32) -> u32 {
        if !self.morton {
            return s;
        }
        fn spread(x: u32) -> u32 {
            let mut x = x & 0xffff;
            x = (x | x << 8) & 0x00ff_00ff;
            x = (x | x << 4) & 0x0f0f_0f0f;
            x = (x | x << 2) & 0x3333_3333;
            (x | x << 1) & 0x5555_5555
        }
        spread(s % self.w) | spread(s / self.w) << 1
    }
    #[inline]
    fn sample(self, k: u32) -> u32 {
        if !self.morton {
            return k;
        }
        fn compact(x: u32) -> u32 {
            let mut x = x & 0x5555_5555;
            x = (x | x >> 1) & 0x3333_3333;
            x = (x | x >> 2) & 0x0f0f_0f0f;
            x = (x | x >> 4) & 0x00ff_00ff;
            (x | x >> 8) & 0xffff
        }
        compact(k >> 1) * self.w + compact(k)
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

fn limits_allow(w: &Work, points: usize, triangles: usize, limits: Limits) -> bool {
    let err = max_error(w);
    !(err <= limits.max_error || points >= limits.max_points || triangles + 2 > limits.max_triangles)
}

/// The record side of a build: the lean store, the working version and every version made.
struct Recorder {
    store: Store,
    ver: Version,
    versions: Vec<Version>,
    ids: Ids,
    /// Each sample's list run in the working version (`NIL`: not a vertex).
    runs: Vec<u32>,
    scratch: ReplaceScratch,
    /// What the record holds and how many versions it has, for the build's memory budget (the
    /// record may be on another thread).
    held: Arc<Held>,
}

/// The record's bytes and versions, as the record side last saw them.
#[derive(Default, Debug)]
struct Held {
    bytes: std::sync::atomic::AtomicU64,
    versions: std::sync::atomic::AtomicU64,
    /// Bytes and versions when the build started (a resumed build starts with its prefix's).
    start: std::sync::atomic::AtomicU64,
    start_versions: std::sync::atomic::AtomicU64,
}

impl Recorder {
    /// A recorder going on from `ver` (the last of `versions`), its table of runs `runs`, with
    /// what it holds now published as the build's start.
    fn new(store: Store, ver: Version, versions: Vec<Version>, ids: Ids, runs: Vec<u32>) -> Recorder {
        use std::sync::atomic::Ordering::Relaxed;
        let rec =
            Recorder { store, ver, versions, ids, runs, scratch: ReplaceScratch::default(), held: Arc::default() };
        rec.publish();
        rec.held.start.store(rec.bytes(), Relaxed);
        rec.held.start_versions.store(rec.versions.len() as u64, Relaxed);
        rec
    }

    fn bytes(&self) -> u64 {
        (self.store.bytes() + self.versions.capacity() * std::mem::size_of::<Version>() + self.runs.capacity() * 4)
            as u64
    }
    fn publish(&self) {
        use std::sync::atomic::Ordering::Relaxed;
        self.held.bytes.store(self.bytes(), Relaxed);
        self.held.versions.store(self.versions.len() as u64, Relaxed);
    }
}

impl Recorder {
    /// One version: the triangles removed and added (keys), then frozen and kept.
    fn commit(&mut self, removed: &[[u32; 3]], added: &[([u32; 3], u32)]) {
        let ids = self.ids;
        let at = move |k: u32| ids.sample(k) as usize;
        self.store.replace_cached(&mut self.ver, removed, added, &mut self.scratch, Some((&mut self.runs, &at)));
        self.store.freeze();
        self.versions.push(self.ver);
    }
}

/// Versions waiting to be committed: each insertion's removed and added triangles, flat.
#[derive(Default)]
struct Batch {
    removed: Vec<[u32; 3]>,
    added: Vec<([u32; 3], u32)>,
    /// Per version, where its removed and added triangles end.
    ends: Vec<(u32, u32)>,
}

impl Batch {
    fn apply(&self, r: &mut Recorder) {
        let (mut a, mut b) = (0usize, 0usize);
        for &(ra, rb) in &self.ends {
            r.commit(&self.removed[a..ra as usize], &self.added[b..rb as usize]);
            (a, b) = (ra as usize, rb as usize);
        }
        r.publish();
    }
}

/// Versions a batch collects before it goes to the record thread.
const BATCH: usize = 256;

/// Where versions go: committed in line (WASM, one core), or by a second thread that commits
/// batches while this one goes on inserting (natively: versions are immutable once made, so the
/// two sides share nothing but the batches).
enum Sink {
    Inline(Box<Recorder>),
    #[cfg(not(target_arch = "wasm32"))]
    Thread {
        tx: std::sync::mpsc::SyncSender<Batch>,
        done: std::thread::JoinHandle<Option<Recorder>>,
    },
    /// Only while switching.
    Gone,
}

impl Sink {
    fn new(r: Recorder) -> Sink {
        #[cfg(not(target_arch = "wasm32"))]
        if std::thread::available_parallelism().map_or(1, usize::from) > 1 {
            let (tx, rx) = std::sync::mpsc::sync_channel::<Batch>(8);
            let (give, take) = std::sync::mpsc::channel::<Recorder>();
            let spawned = std::thread::Builder::new().name("ptri-terrain-record".into()).spawn(move || {
                let mut r = take.recv().ok();
                while let Ok(b) = rx.recv() {
                    if let Some(r) = r.as_mut() {
                        b.apply(r);
                    }
                }
                r
            });
            // the recorder goes to the thread only once it runs: if none could start, it stays
            if let Ok(done) = spawned {
                if let Err(back) = give.send(r) {
                    return Sink::Inline(Box::new(back.0));
                }
                return Sink::Thread { tx, done };
            }
        }
        Sink::Inline(Box::new(r))
    }

    fn send(&mut self, b: Batch) {
        match self {
            Sink::Inline(r) => b.apply(r),
            #[cfg(not(target_arch = "wasm32"))]
            Sink::Thread { tx, .. } => {
                if let Err(e) = tx.send(b) {
                    // the record thread is gone (it panicked): say so where it is joined
                    drop(e);
                }
            }
            Sink::Gone => {}
        }
    }

    /// Every version committed: the recorder back (the thread, if any, joined).
    fn join(self) -> Recorder {
        match self {
            Sink::Inline(r) => *r,
            #[cfg(not(target_arch = "wasm32"))]
            Sink::Thread { tx, done } => {
                drop(tx);
                match done.join() {
                    Ok(Some(r)) => r,
                    Ok(None) => unreachable_recorder(),
                    Err(e) => std::panic::resume_unwind(e),
                }
            }
            Sink::Gone => unreachable_recorder(),
        }
    }
}

#[cold]
fn unreachable_recorder() -> ! {
    // the recorder is sent before the thread's handle is kept, and kept by the thread until it
    // returns it: a bug if reached
    panic!("ptri-terrain: internal error: the record of a build was lost")
}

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
}

impl TerrainBuild {
    /// Sets up the build (the first version: the grid's two corner triangles).
    #[must_use]
    pub fn new(grid: Arc<Grid>, limits: Limits) -> Self {
        let started = clock();
        let geo = Arc::new(Geo::for_build(grid));
        let limits = Limits { max_error: pow2_scale(limits.max_error, geo.k), ..limits };
        let ids = Ids::of(&geo);
        let rec =
            Recorder::new(Store::without_data(), Version::empty(), Vec::new(), ids, vec![NIL; geo.grid.heights.len()]);
        let held = Arc::clone(&rec.held);
        let mut b = TerrainBuild {
            ids,
            valid: valid_count(&geo),
            geo,
            w: Work { heap: Heap::below(limits.max_error), ..Work::default() },
            sink: Sink::new(rec),
            batch: Batch::default(),
            made: 0,
            figures: Vec::new(),
            inserted: Vec::new(),
            points: 0,
            stats: TinStats::default(),
            limits,
            more: true,
            ms: 0.0,
            buf: Buffers::default(),
            max_bytes: None,
            held,
        };
        b.more = b.start();
        b.ms = since(started);
        b
    }

    fn start(&mut self) -> bool {
        let g = Arc::clone(&self.geo);
        let (w, h) = (g.grid.width as i64, g.grid.height as i64);
        if w < 2 || h < 2 {
            self.points = (w * h) as usize;
            self.snapshot();
            return false;
        }
        let (a, b, c, d) = (g.index(0, 0), g.index(w - 1, 0), g.index(w - 1, h - 1), g.index(0, h - 1));
        self.points = 4;
        let t0 = self.w.new_slot();
        let t1 = self.w.new_slot();
        self.w.tv[t0 as usize] = [a, b, c];
        self.w.adj[t0 as usize] = [NONE, NONE, t1];
        self.w.tv[t1 as usize] = [a, c, d];
        self.w.adj[t1 as usize] = [t0, NONE, NONE];
        let mut added = Vec::new();
        for s in [t0, t1] {
            let info = scan_rows(&g, self.w.tv[s as usize], &mut self.stats);
            self.w.info[s as usize] = info;
            self.w.sse.add(info.sse);
            self.w.heap.update(&self.w.info, s);
            added.push((self.ids.keys(self.w.tv[s as usize]), 0));
        }
        self.batch.added.extend_from_slice(&added);
        self.inserted.push(NONE);
        self.snapshot();
        true
    }

    fn snapshot(&mut self) {
        if self.w.sse.faded() {
            // heights of very different magnitudes: the sum of the live triangles' squares again
            let mut fresh = Sum::default();
            for i in &self.w.info {
                fresh.add(i.sse);
            }
            fresh.peak = fresh.value().abs();
            self.w.sse = fresh;
        }
        let rmse = if self.valid > 0 { (self.w.sse.value().max(0.0) / self.valid as f64).sqrt() } else { 0.0 };
        // the figures in the grid's units (the build's are scaled by 2^k where heights are extreme)
        let (max_error, rmse) = (self.geo.unscale(max_error(&self.w)), self.geo.unscale(rmse));
        self.figures.push(Figures { max_error, rmse, flops: self.stats.flops });
        let b = &mut self.batch;
        b.ends.push((b.removed.len() as u32, b.added.len() as u32));
        self.made += 1;
        if b.ends.len() >= BATCH {
            let full = std::mem::take(b);
            self.sink.send(full);
        }
    }

    /// Sends the versions collected so far to the record.
    fn flush(&mut self) {
        if !self.batch.ends.is_empty() {
            let b = std::mem::take(&mut self.batch);
            self.sink.send(b);
        }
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
        let r = self.advance_inner(max);
        self.ms += since(started);
        r
    }

    fn advance_inner(&mut self, max: usize) -> Result<bool, OverBudget> {
        for i in 0..max {
            if !limits_allow(&self.w, self.points, self.w.tv.len(), self.limits) {
                self.more = false;
                break;
            }
            let Some(top) = self.w.heap.top() else {
                self.more = false;
                break;
            };
            if self.max_bytes.is_some()
                && (i == 0 || self.made.is_multiple_of(64))
                && let Some(e) = self.over_budget()
            {
                return Err(e);
            }
            let p = self.w.info[top as usize].cand;
            self.insert(p, top);
            self.inserted.push(p);
            self.points += 1;
            self.snapshot();
        }
        Ok(self.more)
    }

    /// Every insertion to the end, or to the memory budget: the terrain of every version made, and
    /// the budget's error if that is where it stopped.
    #[must_use]
    pub fn run(mut self) -> (Terrain, Option<OverBudget>) {
        let stopped = self.advance(usize::MAX).err();
        (self.finish(), stopped)
    }

    /// Sets the memory budget: [`advance`](Self::advance) stops with [`OverBudget`] once the
    /// build holds more than `max` bytes. `None`: no budget.
    pub fn set_max_bytes(&mut self, max: Option<u64>) {
        self.max_bytes = max;
    }

    /// Bytes the build holds: its record (every version so far), the working triangulation and
    /// its heap, the figures, the versions not yet recorded (at the record's rate). The grid is
    /// the caller's and not counted.
    #[must_use]
    pub fn held_bytes(&self) -> u64 {
        use std::sync::atomic::Ordering::Relaxed;
        let w = &self.w;
        let work = w.tv.capacity() * 12
            + w.adj.capacity() * 12
            + w.info.capacity() * std::mem::size_of::<TriInfo>()
            + w.born.capacity() * 4
            + w.heap.h.capacity() * std::mem::size_of::<Entry>()
            + w.heap.pos.capacity() * 4;
        let own = self.figures.capacity() * std::mem::size_of::<Figures>()
            + self.inserted.capacity() * 4
            + self.batch.removed.capacity() * 12
            + self.batch.added.capacity() * 16
            + self.batch.ends.capacity() * 8;
        let (rec, recorded) = (self.held.bytes.load(Relaxed), self.held.versions.load(Relaxed));
        let pending = (self.made as u64).saturating_sub(recorded);
        // the record's rate per version past what it held at the start; 2 KB before it has one
        let start = self.held.start.load(Relaxed);
        let rate = if recorded > self.held.start_versions.load(Relaxed) {
            rec.saturating_sub(start) / (recorded - self.held.start_versions.load(Relaxed))
        } else {
            2048
        };
        (work + own) as u64 + rec + pending * rate
    }

    fn over_budget(&self) -> Option<OverBudget> {
        let limit = self.max_bytes?;
        let held = self.held_bytes();
        (held > limit).then(|| OverBudget {
            versions: self.made,
            held,
            limit,
            per_version: held / (self.made as u64).max(1),
        })
    }

    /// The current version's figures.
    #[must_use]
    pub fn level(&self) -> Level {
        let k = self.made - 1;
        let f = &self.figures[k];
        Level {
            points: self.points,
            triangles: self.w.tv.len(),
            max_error: f.max_error,
            rmse: f.rmse,
            flops: f.flops,
            key_comparisons: 0,
        }
    }

    /// All versions made, as a [`Terrain`].
    #[must_use]
    pub fn finish(mut self) -> Terrain {
        let mut best = Vec::with_capacity(self.figures.len());
        let mut m = f64::INFINITY;
        for l in &self.figures {
            m = m.min(l.max_error);
            best.push(m);
        }
        let base = self.points + 1 - self.made;
        self.flush();
        let mut rec = std::mem::replace(&mut self.sink, Sink::Gone).join();
        rec.versions.shrink_to_fit();
        self.figures.shrink_to_fit();
        self.inserted.shrink_to_fit();
        Terrain {
            geo: self.geo,
            store: rec.store,
            versions: rec.versions,
            figures: self.figures,
            inserted: self.inserted,
            base,
            best,
            stats: self.stats,
            build_ms: self.ms,
        }
    }

    /// Inserts sample `p`, which lies in (or on an edge of) triangle slot `t0`, and restores the
    /// Delaunay property by flips, in the order of the reference build.
    fn insert(&mut self, p: u32, t0: u32) {
        let now = self.made as u32;
        let g = Arc::clone(&self.geo);
        let w = &mut self.w;
        let buf = &mut self.buf;
        let st = &mut self.stats;
        buf.check.clear();
        buf.made.clear();
        buf.removed.clear();
        buf.removed_sse.clear();
        buf.added.clear();
        let t = w.tv[t0 as usize];
        let o: [i64; 3] = std::array::from_fn(|k| orient_grid(&g, t[k], t[(k + 1) % 3], p, st));
        if let Some(k) = (0..3).find(|&k| o[k] == 0) {
            // on edge (x, y): triangles (y, z, p), (z, x, p), and across it (x, q, p), (q, y, p)
            let (x, y, z) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
            let n = w.adj[t0 as usize];
            let (n_xy, n_yz, n_zx) = (n[k], n[(k + 1) % 3], n[(k + 2) % 3]);
            let a = t0;
            let b = w.new_slot();
            let (c, d) = if n_xy == NONE { (NONE, NONE) } else { (n_xy, w.new_slot()) };
            w.set(a, [y, z, p], [n_yz, b, d], now, buf, false);
            w.set(b, [z, x, p], [n_zx, c, a], now, buf, true);
            w.relink(b, n_zx, z, x);
            buf.check.extend([a, b]);
            if c != NONE {
                let j = w.edge_of(c, y, x);
                let q = w.tv[c as usize][(j + 2) % 3];
                let m = w.adj[c as usize];
                let (n_xq, n_qy) = (m[(j + 1) % 3], m[(j + 2) % 3]);
                w.set(c, [x, q, p], [n_xq, d, b], now, buf, false);
                w.set(d, [q, y, p], [n_qy, a, c], now, buf, true);
                w.relink(d, n_qy, q, y);
                buf.check.extend([c, d]);
            }
        } else {
            let [a, b, c] = t;
            let n = w.adj[t0 as usize];
            let s1 = w.new_slot();
            let s2 = w.new_slot();
            w.set(t0, [a, b, p], [n[0], s1, s2], now, buf, false);
            w.set(s1, [b, c, p], [n[1], s2, t0], now, buf, true);
            w.set(s2, [c, a, p], [n[2], t0, s1], now, buf, true);
            w.relink(s1, n[1], b, c);
            w.relink(s2, n[2], c, a);
            buf.check.extend([t0, s1, s2]);
        }
        while let Some(sa) = buf.check.pop() {
            // triangle (u, v, p) in slot sa, unless a flip took it
            let [u, v, pp] = w.tv[sa as usize];
            if pp != p {
                continue;
            }
            let sb = w.adj[sa as usize][0];
            if sb == NONE {
                continue;
            }
            let j = w.edge_of(sb, v, u);
            let q = w.tv[sb as usize][(j + 2) % 3];
            if incircle_grid(&g, u, v, p, q, st) > 0 {
                st.flips += 1;
                let na = w.adj[sa as usize];
                let (n_vp, n_pu) = (na[1], na[2]);
                let nb = w.adj[sb as usize];
                let (n_uq, n_qv) = (nb[(j + 1) % 3], nb[(j + 2) % 3]);
                w.set(sa, [u, q, p], [n_uq, sb, n_pu], now, buf, false);
                w.set(sb, [q, v, p], [n_qv, n_vp, sa], now, buf, false);
                w.relink(sa, n_uq, u, q);
                w.relink(sb, n_vp, v, p);
                buf.check.extend([sa, sb]);
            }
        }
        // the insertion's triangles, settled: scanned once each, into the heap and the record
        for &old in &buf.removed_sse {
            w.sse.add(-old);
        }
        buf.made.sort_unstable();
        buf.made.dedup();
        for &s in &buf.made {
            let tv = w.tv[s as usize];
            let info = scan_rows(&g, tv, st);
            w.info[s as usize] = info;
            w.sse.add(info.sse);
            w.heap.update(&w.info, s);
            buf.added.push((self.ids.keys(tv), 0));
        }
        let ids = self.ids;
        self.batch.removed.extend(buf.removed.iter().map(|&t| ids.keys(t)));
        self.batch.added.extend_from_slice(&buf.added);
        st.dict_ops += (buf.removed.len() + buf.added.len()) as u64 * 3;
    }
}

impl TerrainBuild {
    /// A check used by tests: the working triangulation's triangles equal the
    /// current version's in the record.
    #[doc(hidden)]
    #[must_use]
    pub fn working_matches_record(&mut self) -> bool {
        // every version committed, the record thread joined (and started again after)
        self.flush();
        let r = std::mem::replace(&mut self.sink, Sink::Gone).join();
        let mut rec = Vec::new();
        let ids = self.ids;
        r.store.for_each_triangle(&r.ver, &mut |t, _| rec.push(smallest_first(t.map(|x| ids.sample(x)))));
        let all_there = r.versions.len() == self.made;
        self.sink = Sink::new(r);
        let mut work: Vec<[u32; 3]> = self.w.tv.iter().map(|&t| smallest_first(t)).collect();
        work.sort_unstable();
        rec.sort_unstable();
        all_there && work == rec
    }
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
