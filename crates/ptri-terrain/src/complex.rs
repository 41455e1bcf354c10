//! The paper's store: every triangle change of the build made on the persistent complex of
//! `ptri-complex` (`Complex<TriInfo, B>` on any backend), the operations Figure 9 counts. The
//! triangle across an edge is a `find_edge` on the complex; every triangle an insertion makes is
//! scanned and queued as it is added (also those the next flip removes); the queue keeps stale
//! entries and checks each against the complex. Same meshes as the lean store, slower.

use crate::build::{Record, Store, Terrain, Tin, smallest_first};
use crate::kernel::TinStats;
use crate::model::{Geo, Insert, NONE, TriInfo, scan};
use ptri_complex::backend::Backend;
use ptri_complex::{Complex, Simplex, Vertex, counters};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// A triangle of the complex, by its corners: equal under rotation (the complex holds each
/// triangle under its three rotations), its rotation naming the edge it was reached by.
#[derive(Clone, Copy, Debug)]
pub struct Face([u32; 3]);

impl PartialEq for Face {
    fn eq(&self, o: &Face) -> bool {
        let [a, b, c] = self.0;
        o.0 == [a, b, c] || o.0 == [b, c, a] || o.0 == [c, a, b]
    }
}

/// A candidate in the queue (largest error first; ties by sample index, for determinism).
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

fn v(i: u32) -> Vertex {
    Vertex::from_id(i)
}

/// The complex store on backend `B`: the working complex, its queue, and every version.
pub struct ComplexStore<B: Backend> {
    complex: Complex<TriInfo, B>,
    heap: BinaryHeap<Cand>,
    sse: f64,
    versions: ComplexVersions<B>,
    /// The thread's counts when the build started.
    counts0: counters::Counts,
}

/// Every version of a build on the complex.
pub struct ComplexVersions<B: Backend> {
    versions: Vec<Complex<TriInfo, B>>,
    /// Key comparisons of the build up to each version.
    keys: Vec<u64>,
}

impl<B: Backend> ComplexStore<B> {
    fn add(&mut self, g: &Geo, st: &mut TinStats, t: [u32; 3]) -> Face {
        let info = scan(g, t, st);
        self.sse += info.sse;
        if info.cand != NONE {
            self.heap.push(Cand { err: info.err, cand: info.cand, tri: t });
        }
        // the triangle is new in this version: adding cannot fail
        let _ = self.complex.add_mut(&tri(t), info);
        Face(t)
    }

    fn remove(&mut self, t: [u32; 3]) {
        if let Ok(info) = self.complex.rem_mut(&tri(t)) {
            self.sse -= info.sse;
        }
    }
}

impl<B: Backend> Tin for ComplexStore<B> {
    type Tri = Face;
    fn corners(&self, t: Face) -> [u32; 3] {
        t.0
    }
    fn across(&mut self, t: Face, k: usize) -> Option<(Face, usize)> {
        let (a, b) = (t.0[k], t.0[(k + 1) % 3]);
        self.complex.find_edge(v(b), v(a)).map(|(q, _)| (Face([b, a, q.id()]), 0))
    }
    fn holds(&mut self, t: Face, p: u32) -> bool {
        t.0[2] == p && self.complex.find_edge(v(t.0[0]), v(t.0[1])).map(|x| x.0.id()) == Some(p)
    }
    fn split_triangle(&mut self, g: &Geo, st: &mut TinStats, t: Face, p: u32) -> [Face; 3] {
        let [a, b, c] = t.0;
        self.remove(t.0);
        [self.add(g, st, [a, b, p]), self.add(g, st, [b, c, p]), self.add(g, st, [c, a, p])]
    }
    fn split_edge(&mut self, g: &Geo, st: &mut TinStats, t: Face, k: usize, p: u32) -> ([Face; 2], Option<[Face; 2]>) {
        let t = t.0;
        let (x, y, z) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
        self.remove([x, y, z]);
        let near = [self.add(g, st, [y, z, p]), self.add(g, st, [z, x, p])];
        let far = self.complex.find_edge(v(y), v(x)).map(|(q, _)| q.id()).map(|q| {
            self.remove([y, x, q]);
            [self.add(g, st, [x, q, p]), self.add(g, st, [q, y, p])]
        });
        (near, far)
    }
    fn flip(&mut self, g: &Geo, st: &mut TinStats, a: Face, b: Face, j: usize) -> [Face; 2] {
        let [u, v, p] = a.0;
        let q = b.0[(j + 2) % 3];
        self.remove([u, v, p]);
        self.remove([v, u, q]);
        [self.add(g, st, [u, q, p]), self.add(g, st, [q, v, p])]
    }
    fn fill(&mut self, g: &Geo, st: &mut TinStats, p: u32, lit: &[Face], fan: &[(u32, u32, Option<Face>)]) {
        for f in lit {
            // by its smallest corner first, as the paper's complex names a triangle
            self.remove(smallest_first(f.0));
        }
        for &(u, v, _) in fan {
            self.add(g, st, [u, v, p]);
        }
    }
}

impl<B: Backend> Store for ComplexStore<B> {
    type Record = ComplexVersions<B>;
    fn new(_: &Geo, _: Insert, _: f64) -> Self {
        ComplexStore {
            complex: Complex::empty(),
            heap: BinaryHeap::new(),
            sse: 0.0,
            versions: ComplexVersions { versions: Vec::new(), keys: Vec::new() },
            counts0: counters::read(),
        }
    }
    fn begin(&mut self, g: &Geo, st: &mut TinStats, tris: [[u32; 3]; 2]) {
        for t in tris {
            self.add(g, st, t);
        }
    }
    fn start_insert(&mut self, _: u32) {}
    fn settle(&mut self, _: &Geo, _: &mut TinStats) {}
    fn worst(&mut self) -> Option<(u32, Face)> {
        // the top is live: `max_error` came first and dropped the stale entries above it
        self.heap.pop().map(|top| (top.cand, Face(top.tri)))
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
    fn sse(&mut self) -> f64 {
        self.sse
    }
    fn triangles(&self) -> usize {
        self.complex.len()
    }
    fn commit(&mut self) {
        let keys = counters::read().key_comparisons - self.counts0.key_comparisons;
        self.versions.keys.push(keys);
        self.versions.versions.push(self.complex.clone());
    }
    fn keys_so_far(&self) -> u64 {
        counters::read().key_comparisons - self.counts0.key_comparisons
    }
    fn held_bytes(&self, _: usize) -> Option<u64> {
        None
    }
    fn finish(self, stats: &mut TinStats) -> ComplexVersions<B> {
        let now = counters::read();
        stats.dict_ops += now.dict_ops - self.counts0.dict_ops;
        stats.key_comparisons += now.key_comparisons - self.counts0.key_comparisons;
        self.versions
    }
}

impl<B: Backend> ComplexVersions<B> {
    fn version(&self, k: usize) -> &Complex<TriInfo, B> {
        &self.versions[k.min(self.versions.len() - 1)]
    }
}

impl<B: Backend> Record for ComplexVersions<B> {
    fn len(&self) -> usize {
        self.versions.len()
    }
    fn triangles(&self, k: usize) -> usize {
        self.version(k).len()
    }
    fn keys(&self, k: usize) -> u64 {
        self.keys[k.min(self.keys.len() - 1)]
    }
    fn for_each_triangle(&self, k: usize, f: &mut dyn FnMut([u32; 3])) {
        for s in self.version(k).simplices(2).unwrap_or_default() {
            f(s.ids().unwrap_or([0; 3]));
        }
    }
    fn find_edge(&self, k: usize, a: u32, b: u32) -> Option<u32> {
        self.version(k).find_edge(v(a), v(b)).map(|(q, _)| q.id())
    }
    fn vertices(&self, k: usize) -> Vec<u32> {
        self.version(k).vertices().iter().map(|x| x.id()).collect()
    }
    fn bytes(&self) -> usize {
        0
    }
    fn check_consistent(&self, k: usize) -> Result<(), String> {
        self.version(k).check_consistent()
    }
}

impl<B: Backend> Terrain<ComplexStore<B>> {
    /// The complex of version `k`.
    #[must_use]
    pub fn complex(&self, k: usize) -> &Complex<TriInfo, B> {
        self.record.version(k)
    }
}
