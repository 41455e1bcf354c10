//! The lean store (the default): the working triangulation flat, each version a persistent commit to the lean
//! record. The same insertions, flips and meshes as on the paper's complex
//! ([`crate::ComplexStore`]); the build is the one of [`crate::build`].
//!
//! - **Working state.** Triangles in flat arrays (vertices, the three neighbours across their
//!   edges, their scan figures); an indexed max-heap of the live triangles that have a candidate
//!   (no stale entries, no lookups to validate them); each insertion's new triangles scanned once
//!   its flips have settled (the complex store scans every triangle it makes, also those the next
//!   flip destroys); scans by row spans with exact integer edge functions.
//! - **Versions.** After each insertion, the triangles it removed and those it made go into the
//!   lean record ([`ptri_complex::lean`], the one the hull uses) in one [`LeanRecord::replace`]: each
//!   touched vertex's association list is written once, and freezing makes the version
//!   immutable. Every version is a complete complex (apex → `second → (third, data)`, three
//!   rotations per triangle; the data is the triangle's worst sample), answering `find_edge` in
//!   O(log n). A build resumed at version `k` ([`Terrain::resume`]) rebuilds its working state
//!   from version `k` and shares every version before it.
//! - **Exact figures.** The sum of squared errors of a version is kept as a double-double sum of
//!   its live triangles' sums: it does not drift over a million additions and subtractions.

use crate::build::{Terrain, TerrainBuild, smallest_first};
use crate::kernel::TinStats;
use crate::model::{Geo, Insert, Limits, NONE, TriInfo, clock, pow2_scale, scan, since};
use ptri_complex::lean::{NIL, ReplaceScratch, Store as LeanRecord, Version};
use std::sync::Arc;

mod file;
mod heap;
mod record;
mod resume;
mod tin;
use heap::*;
pub use record::record_apart;
use record::*;
#[cfg(feature = "pool")]
pub use record::{Spawner, set_record_spawner};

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

/// Per-insertion buffers: the slots it wrote, the triangles it removed (with their error sums)
/// and those it made.
#[derive(Default)]
struct Buffers {
    made: Vec<u32>,
    removed: Vec<[u32; 3]>,
    removed_sse: Vec<f64>,
    added: Vec<([u32; 3], u32)>,
    slots: Vec<u32>,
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

/// The lean store: the working triangulation in flat slots ([`Work`]), its versions committed to
/// the lean record in batches, natively by a second thread.
pub struct Lean {
    ids: Ids,
    w: Work,
    buf: Buffers,
    sink: Sink,
    batch: Batch,
    held: Arc<Held>,
    /// The insertion running (the version it makes).
    now: u32,
}

/// Every version of a lean build: the record's arenas and each version's root.
pub struct LeanVersions {
    store: LeanRecord,
    versions: Vec<Version>,
    /// The record's key comparisons up to each version.
    keys: Vec<u64>,
    ids: Ids,
}

impl crate::build::Tin for Lean {
    /// A triangle slot of the working triangulation.
    type Tri = u32;
    #[inline]
    fn corners(&self, t: u32) -> [u32; 3] {
        self.w.tv[t as usize]
    }
    #[inline]
    fn across(&mut self, t: u32, k: usize) -> Option<(u32, usize)> {
        let n = self.w.adj[t as usize][k];
        if n == NONE {
            return None;
        }
        let c = self.w.tv[t as usize];
        Some((n, self.w.edge_of(n, c[(k + 1) % 3], c[k])))
    }
    #[inline]
    fn holds(&mut self, t: u32, p: u32) -> bool {
        self.w.tv[t as usize][2] == p
    }
    fn split_triangle(&mut self, _: &Geo, _: &mut TinStats, t: u32, p: u32) -> [u32; 3] {
        self.w.split_triangle(p, t, self.now, &mut self.buf)
    }
    fn split_edge(&mut self, _: &Geo, _: &mut TinStats, t: u32, k: usize, p: u32) -> ([u32; 2], Option<[u32; 2]>) {
        self.w.split_edge(p, t, k, self.now, &mut self.buf)
    }
    fn flip(&mut self, _: &Geo, _: &mut TinStats, a: u32, b: u32, j: usize) -> [u32; 2] {
        self.w.flip(a, b, j, self.now, &mut self.buf)
    }
    fn fill(&mut self, _: &Geo, _: &mut TinStats, p: u32, lit: &[u32], fan: &[(u32, u32, Option<u32>)]) {
        self.w.fill(p, lit, fan, self.now, &mut self.buf);
    }
}

impl crate::build::Store for Lean {
    type Record = LeanVersions;
    fn new(geo: &Geo, insert: Insert, limit: f64) -> Self {
        let ids = Ids::of(geo, insert);
        let rec = Recorder::new(
            LeanRecord::without_data(),
            Version::empty(),
            Vec::new(),
            Vec::new(),
            ids,
            vec![NIL; geo.grid.heights.len()],
        );
        Lean::on(ids, Work { heap: Heap::below(limit), ..Work::default() }, rec)
    }
    fn begin(&mut self, g: &Geo, st: &mut TinStats, tris: [[u32; 3]; 2]) {
        let w = &mut self.w;
        let t0 = w.new_slot();
        let t1 = w.new_slot();
        w.tv[t0 as usize] = tris[0];
        w.adj[t0 as usize] = [NONE, NONE, t1];
        w.tv[t1 as usize] = tris[1];
        w.adj[t1 as usize] = [t0, NONE, NONE];
        for s in [t0, t1] {
            let info = crate::model::scan_rows(g, w.tv[s as usize], st);
            w.info[s as usize] = info;
            w.sse.add(info.sse);
            w.heap.update(&w.info, s);
            self.batch.added.push((self.ids.keys(w.tv[s as usize]), 0));
        }
    }
    fn start_insert(&mut self, now: u32) {
        self.now = now;
        let buf = &mut self.buf;
        buf.made.clear();
        buf.removed.clear();
        buf.removed_sse.clear();
        buf.added.clear();
    }
    fn settle(&mut self, g: &Geo, st: &mut TinStats) {
        // the insertion's triangles, settled: scanned once each, into the heap and the record
        let (w, buf) = (&mut self.w, &mut self.buf);
        for &old in &buf.removed_sse {
            w.sse.add(-old);
        }
        buf.made.sort_unstable();
        buf.made.dedup();
        for &s in &buf.made {
            let tv = w.tv[s as usize];
            let info = scan(g, tv, st);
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
    #[inline]
    fn worst(&mut self) -> Option<(u32, u32)> {
        self.w.heap.top().map(|t| (self.w.info[t as usize].cand, t))
    }
    #[inline]
    fn max_error(&mut self) -> f64 {
        max_error(&self.w)
    }
    fn sse(&mut self) -> f64 {
        let w = &mut self.w;
        if w.sse.faded() {
            // heights of very different magnitudes: the sum of the live triangles' squares again
            let mut fresh = Sum::default();
            for i in &w.info {
                fresh.add(i.sse);
            }
            fresh.peak = fresh.value().abs();
            w.sse = fresh;
        }
        w.sse.value()
    }
    #[inline]
    fn triangles(&self) -> usize {
        self.w.tv.len()
    }
    fn commit(&mut self) {
        let b = &mut self.batch;
        b.ends.push((b.removed.len() as u32, b.added.len() as u32));
        if b.ends.len() >= BATCH {
            let full = std::mem::take(b);
            self.sink.send(full);
        }
    }
    fn keys_so_far(&self) -> u64 {
        self.held.keys.load(std::sync::atomic::Ordering::Relaxed)
    }
    fn held_bytes(&self, made: usize) -> Option<u64> {
        use std::sync::atomic::Ordering::Relaxed;
        let w = &self.w;
        let work = w.tv.capacity() * 12
            + w.adj.capacity() * 12
            + w.info.capacity() * std::mem::size_of::<TriInfo>()
            + w.born.capacity() * 4
            + w.heap.h.capacity() * std::mem::size_of::<Entry>()
            + w.heap.pos.capacity() * 4;
        let own =
            self.batch.removed.capacity() * 12 + self.batch.added.capacity() * 16 + self.batch.ends.capacity() * 8;
        let (rec, recorded) = (self.held.bytes.load(Relaxed), self.held.versions.load(Relaxed));
        let pending = (made as u64).saturating_sub(recorded);
        // the record's rate per version past what it held at the start; 2 KB before it has one
        let start = self.held.start.load(Relaxed);
        let rate = if recorded > self.held.start_versions.load(Relaxed) {
            rec.saturating_sub(start) / (recorded - self.held.start_versions.load(Relaxed))
        } else {
            2048
        };
        Some((work + own) as u64 + rec + pending * rate)
    }
    fn finish(mut self, stats: &mut TinStats) -> LeanVersions {
        self.flush();
        let mut rec = std::mem::replace(&mut self.sink, Sink::Gone).join();
        rec.versions.shrink_to_fit();
        rec.keys.shrink_to_fit();
        stats.key_comparisons = rec.keys.last().copied().unwrap_or(0);
        LeanVersions { store: rec.store, versions: rec.versions, keys: rec.keys, ids: self.ids }
    }
}

impl Lean {
    fn on(ids: Ids, w: Work, rec: Recorder) -> Lean {
        let held = Arc::clone(&rec.held);
        Lean { ids, w, buf: Buffers::default(), sink: Sink::new(rec), batch: Batch::default(), held, now: 0 }
    }
    /// Sends the versions collected so far to the record.
    fn flush(&mut self) {
        if !self.batch.ends.is_empty() {
            let b = std::mem::take(&mut self.batch);
            self.sink.send(b);
        }
    }
}

impl LeanVersions {
    fn version(&self, k: usize) -> &Version {
        &self.versions[k.min(self.versions.len() - 1)]
    }
}

impl crate::build::Record for LeanVersions {
    fn len(&self) -> usize {
        self.versions.len()
    }
    fn triangles(&self, k: usize) -> usize {
        self.version(k).triangles()
    }
    fn keys(&self, k: usize) -> u64 {
        self.keys[k.min(self.keys.len() - 1)]
    }
    fn for_each_triangle(&self, k: usize, f: &mut dyn FnMut([u32; 3])) {
        let ids = self.ids;
        self.store.for_each_triangle(self.version(k), &mut |t, _| f(t.map(|x| ids.sample(x))));
    }
    fn find_edge(&self, k: usize, a: u32, b: u32) -> Option<u32> {
        let ids = self.ids;
        self.store.find_edge(self.version(k), ids.key(a), ids.key(b)).map(|(w, _)| ids.sample(w))
    }
    fn vertices(&self, k: usize) -> Vec<u32> {
        let ids = self.ids;
        self.store.vertex_ids(self.version(k)).into_iter().map(|x| ids.sample(x)).collect()
    }
    fn bytes(&self) -> usize {
        self.store.bytes() + self.versions.capacity() * std::mem::size_of::<Version>() + self.keys.capacity() * 8
    }
    fn bytes_apart(&self) -> (usize, usize) {
        self.store.bytes_apart()
    }
}

impl TerrainBuild {
    /// A check used by tests: the working triangulation's triangles equal the
    /// current version's in the record.
    #[doc(hidden)]
    #[must_use]
    pub fn working_matches_record(&mut self) -> bool {
        let l = &mut self.s;
        // every version committed, the record thread joined (and started again after)
        l.flush();
        let r = std::mem::replace(&mut l.sink, Sink::Gone).join();
        let mut rec = Vec::new();
        let ids = l.ids;
        r.store.for_each_triangle(&r.ver, &mut |t, _| rec.push(smallest_first(t.map(|x| ids.sample(x)))));
        let all_there = r.versions.len() == self.made;
        l.sink = Sink::new(r);
        let mut work: Vec<[u32; 3]> = l.w.tv.iter().map(|&t| smallest_first(t)).collect();
        work.sort_unstable();
        rec.sort_unstable();
        all_there && work == rec
    }
}

#[cfg(test)]
mod test {
    use super::*;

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
