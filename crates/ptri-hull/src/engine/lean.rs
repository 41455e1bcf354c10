//! The fast engine's store: the lean persistent record of `ptri_complex::lean` (a trie of
//! vertex lists in shared arenas, 12-byte entries `(second, third, face id)`, no reference
//! counts), the face table (face id → its points run) and the point lists, with the filtered
//! kernel.
//!
//! Its part of a step: the faces across a lit face's edges looked up together (each vertex's
//! list read once per step), and the tent raised with no sort, no validation and no undo log:
//! per touched vertex its list is built once from the old one (removals by `swap_remove`, then
//! the tent's rotations, in the order the complex store makes them) and written as one run. It
//! counts its own work: edge lookups and list writes as dictionary operations, trie nodes
//! visited and list entries compared as key comparisons (its trie has no search).

use super::store::{Across, ChangedFaces, FaceRead, FaceStore, Put};
use super::{Lit, NONE, SmallMap, Tent};
use crate::kernel::{Filtered, Kernel};
use crate::{HullComplex, HullError};
use ptri_complex::backend::Trie;
use ptri_complex::lean::{NIL, Pool, RunPool, Store, Version};
use ptri_complex::{Simplex, Vertex};
use std::borrow::Cow;
use std::sync::Arc;

/// The lean store: the complex, the face table (face id → its pending points) and the point
/// lists. Shared with forks chunk by chunk. `K` is the kernel its steps decide planes with: the
/// filtered kernel, or (inside the crate) the recording and replaying kernels of a compact
/// history file, which store exactly what this one stores.
#[derive(Clone, Debug, Default)]
pub struct Lean<K: Kernel = Filtered> {
    pub(crate) store: Store,
    pub(crate) faces: Pool<u32, 12>,
    pub(crate) points: RunPool,
    pub(crate) kernel: std::marker::PhantomData<K>,
}

impl<K: Kernel> Lean<K> {
    /// The same arenas under another kernel (nothing is copied).
    pub(crate) fn with_kernel<L: Kernel>(self) -> Lean<L> {
        Lean { store: self.store, faces: self.faces, points: self.points, kernel: std::marker::PhantomData }
    }

    /// The run of face `id`'s points.
    #[inline]
    pub(crate) fn face_run(&self, id: u32) -> u32 {
        if id < self.faces.len() { self.faces.get(id) } else { NIL }
    }

    /// The pending points of face `id`.
    #[inline]
    pub(crate) fn face_points(&self, id: u32) -> &[u32] {
        self.points.get(self.face_run(id))
    }

    /// Gives face `id` its points (ids are fresh: each is written once).
    pub(crate) fn set_face(&mut self, id: u32, pts: &[u32]) -> u32 {
        let run = self.points.put(pts);
        while self.faces.len() < id {
            self.faces.push(NIL);
        }
        if self.faces.len() == id {
            self.faces.push(run);
        } else {
            *self.faces.get_mut(id) = run;
        }
        run
    }
}

/// A vertex whose list a step changes: its ops, chained from `first_op` to `last_op`.
#[derive(Clone, Copy)]
struct Touched {
    vertex: u32,
    first_op: u32,
    last_op: u32,
}

/// One rotation's change to a vertex's list: the entry `second → third` removed (`data` is
/// [`NIL`]) or added with face id `data`; `next` is the vertex's next op ([`NONE`] at the end).
#[derive(Clone, Copy)]
struct ListOp {
    second: u32,
    third: u32,
    data: u32,
    next: u32,
}

/// A built list: `list[start..start + len]`.
#[derive(Clone, Copy)]
struct Span {
    start: u32,
    len: u32,
}
/// The lean store's buffers of a step, and its counters.
#[derive(Default)]
pub struct LeanScratch {
    verts: SmallMap,
    /// Vertex → its list run, as found in this step (each list looked up once).
    runs: SmallMap,
    touched: Vec<Touched>,
    /// Where each touched vertex's new list lies in `list`, once built.
    spans: Vec<Span>,
    ops: Vec<ListOp>,
    list: Vec<u32>,
    /// Operations on the record since the count began: edge lookups, list reads and writes.
    dict_ops: u64,
    /// Its key comparisons: trie nodes visited by its lookups and writes, list entries compared.
    key_comparisons: u64,
    /// The version's depth where the lists were read.
    depth: u64,
    /// Each lookup in a list: (list's vertex, entry's second vertex, its place).
    probed: Vec<(u32, u32, u32)>,
}

/// Appends vertex `x`'s op `(second, third, data)` to its chain.
#[inline(always)]
fn add_op(
    ops: &mut Vec<ListOp>,
    verts: &mut SmallMap,
    touched: &mut Vec<Touched>,
    x: u32,
    (second, third, data): (u32, u32, u32),
) {
    let o = ops.len() as u32;
    ops.push(ListOp { second, third, data, next: NONE });
    match verts.get(x) {
        Some(t) => {
            let last = touched[t as usize].last_op;
            ops[last as usize].next = o;
            touched[t as usize].last_op = o;
        }
        None => {
            verts.insert(x, touched.len() as u32);
            touched.push(Touched { vertex: x, first_op: o, last_op: o });
        }
    }
}

impl<K: Kernel + Default + Clone + std::fmt::Debug> FaceRead for Lean<K> {
    type Version = Version;
    type Face = u32;
    type Kernel = K;
    type Scratch = LeanScratch;

    #[inline(always)]
    fn face_id(face: &u32) -> u32 {
        *face
    }

    #[inline(always)]
    fn points<'a>(&'a self, face: &'a u32) -> &'a [u32] {
        self.face_points(*face)
    }

    /// The three lookups are independent: their loads go out together (the lists, then the
    /// entries), before the search's sequential bookkeeping.
    #[inline(always)]
    fn find_across(
        &self,
        ver: &Version,
        v: [u32; 3],
        probe: [bool; 3],
        sc: &mut LeanScratch,
    ) -> Result<Across<u32>, HullError> {
        let mut run = [NIL; 3];
        for k in 0..3 {
            if probe[k] {
                let b = v[(k + 1) % 3];
                run[k] = match sc.runs.get(b) {
                    Some(r) => r,
                    None => {
                        let r = self.store.run(ver, b);
                        sc.key_comparisons += ver.depth();
                        sc.depth = ver.depth();
                        sc.runs.insert(b, r);
                        r
                    }
                };
            }
        }
        let mut found = [None; 3];
        for k in 0..3 {
            if probe[k] {
                let (a, b) = (v[k], v[(k + 1) % 3]);
                sc.dict_ops += 1;
                let list = self.store.lists.get(run[k]);
                let at_entry = list
                    .chunks_exact(3)
                    .position(|e| e[0] == a)
                    .ok_or_else(|| HullError::Internal(format!("edge ({b}, {a}) has no face")))?;
                sc.key_comparisons += at_entry as u64 + 1;
                sc.probed.push((b, a, at_entry as u32));
                found[k] = Some((list[3 * at_entry + 1], list[3 * at_entry + 2]));
            }
        }
        Ok(found)
    }

    fn begin_count(sc: &mut LeanScratch) {
        sc.dict_ops = 0;
        sc.key_comparisons = 0;
        sc.runs.clear(16);
        sc.probed.clear();
    }
}

impl<K: Kernel + Default + Clone + std::fmt::Debug> FaceStore for Lean<K> {
    type Backend = Trie;

    fn empty_version() -> Version {
        Version::empty()
    }

    fn find_edge(&self, v: &Version, a: u32, b: u32) -> Option<(u32, u32)> {
        self.store.find_edge(v, a, b)
    }

    /// Ops per vertex in the complex store's order: removals (lit order, rotations), then
    /// additions (tent order, rotations); each touched vertex's new list is built once from its
    /// old one and written as one run. The tent faces get their point lists.
    #[inline(always)]
    fn raise_tent(
        &mut self,
        ver: &mut Version,
        lit: &[Lit<u32>],
        horizon: &[(usize, usize)],
        p: u32,
        first_id: u32,
        out: &mut Tent<u32>,
        sc: &mut LeanScratch,
    ) -> Result<(), HullError> {
        let LeanScratch { verts, runs, touched, spans, ops, list, dict_ops, key_comparisons, .. } = sc;
        verts.clear(3 * lit.len() + 1);
        touched.clear();
        ops.clear();
        for f in lit {
            let [a, b, cc] = f.v;
            for (x, y, z) in [(a, b, cc), (b, cc, a), (cc, a, b)] {
                add_op(ops, verts, touched, x, (y, z, NIL));
            }
            let run = self.face_run(f.face);
            if run != NIL {
                out.removed_with_points.push(f.face);
                self.points.release(run);
            }
        }
        for (t, &(i, k)) in horizon.iter().enumerate() {
            let (a, b) = (lit[i].v[k], lit[i].v[(k + 1) % 3]);
            let id = first_id + t as u32;
            for (x, y, z) in [(a, b, p), (b, p, a), (p, a, b)] {
                add_op(ops, verts, touched, x, (y, z, id));
            }
            let tl = &lit[i].tent[k];
            self.set_face(id, tl);
            if !tl.is_empty() {
                out.added_with_points.push(([a, b, p], id));
            }
        }
        *dict_ops += 2 * touched.len() as u64;
        rewrite_lists(self, ver, runs, touched, spans, ops, list, key_comparisons)?;
        ver.set_triangles(ver.triangles() + horizon.len() - lit.len());
        Ok(())
    }

    /// Counted as the writes of its rotations (three for a new face) plus its lookup (an edit).
    fn put_face(
        &mut self,
        ver: &mut Version,
        (f, id, pts): ([u32; 3], u32, &[u32]),
        how: Put,
        sc: &mut LeanScratch,
    ) -> Result<(), HullError> {
        self.set_face(id, pts);
        match how {
            Put::New => self.store.add_triangle(ver, f, id),
            Put::Renumber if self.store.update_data(ver, f, id) => {}
            Put::Renumber => return Err(HullError::Internal(format!("face {f:?} of an edit is not in the hull"))),
        }
        sc.dict_ops += if how == Put::New { 3 } else { 4 };
        Ok(())
    }

    /// At the same depth, each lookup in a list rewritten since is made again on `ver` (its
    /// entry's new place counted instead of its old one), and the list's new run kept.
    fn recount_changed(&self, ver: &Version, sc: &mut LeanScratch, changed: &super::Stamps) -> bool {
        if sc.depth != ver.depth() {
            return false;
        }
        for &(b, a, at) in &sc.probed {
            if changed.contains(b) {
                let r = self.store.run(ver, b);
                sc.runs.insert(b, r);
                let Some(now) = self.store.lists.get(r).chunks_exact(3).position(|e| e[0] == a) else {
                    return false;
                };
                sc.key_comparisons = sc.key_comparisons - u64::from(at) + now as u64;
            }
        }
        true
    }

    fn counted(sc: &LeanScratch) -> (u64, u64) {
        (sc.dict_ops, sc.key_comparisons)
    }

    fn for_each_face(&self, v: &Version, f: &mut dyn FnMut([u32; 3], &u32)) {
        self.store.for_each_triangle(v, &mut |t, id| f(t, &id));
    }

    fn face_count(v: &Version) -> usize {
        v.triangles()
    }

    fn vertex_count(v: &Version) -> usize {
        v.vertices()
    }

    fn vertex_ids(&self, v: &Version) -> Vec<u32> {
        self.store.vertex_ids(v)
    }

    fn is_vertex(&self, v: &Version, i: u32) -> bool {
        self.store.run(v, i) != NIL
    }

    fn first_face(&self, v: &Version) -> Option<[u32; 3]> {
        self.store.first_triangle(v).map(|(f, _)| f)
    }

    fn map_position(&self, v: &Version, f: [u32; 3]) -> Option<u64> {
        self.store.map_position(v, f).map(|(a, i)| (u64::from(a) << 32) | u64::from(i))
    }

    fn same_version(a: &Version, b: &Version) -> bool {
        a == b
    }

    /// O(n log n): a new complex of the version's faces and points.
    fn as_complex<'a>(&'a self, v: &'a Version) -> Cow<'a, HullComplex<Trie>> {
        let mut c = HullComplex::<Trie>::empty();
        self.store.for_each_triangle(v, &mut |f, id| {
            let pts = self.face_points(id);
            let data = crate::FaceData { id, points: (!pts.is_empty()).then(|| Arc::from(pts)) };
            let t = Simplex::triangle(Vertex::from_id(f[0]), Vertex::from_id(f[1]), Vertex::from_id(f[2]));
            if let Ok(t) = t {
                let _ = c.add_mut(&t, data);
            }
        });
        Cow::Owned(c)
    }

    fn changed_faces(&self, a: &Version, b: &Version) -> Option<ChangedFaces> {
        let (mut removed, mut added) = (Vec::new(), Vec::new());
        self.store.for_each_changed_triangle(
            a,
            b,
            &mut |t, _| removed.push(t),
            &mut |t, _| added.push(t),
            &mut |_, _| {},
        );
        Some(ChangedFaces { removed, added })
    }

    fn written(&self) -> usize {
        self.store.node_slots() as usize
    }

    fn fork(&self) -> Lean<K> {
        Lean {
            store: self.store.fork(),
            faces: self.faces.clone(),
            points: self.points.fork(),
            kernel: std::marker::PhantomData,
        }
    }

    fn freeze(&mut self) {
        self.store.freeze();
        self.points.freeze();
    }

    fn bytes(&self) -> usize {
        self.store.bytes() + self.faces.bytes() + self.points.bytes()
    }
}

/// Every touched vertex's new list, built from its old one by its ops (removals by
/// `swap_remove`, additions appended), first all of them (the old lists' loads go out together),
/// then the writes.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn rewrite_lists<K: Kernel>(
    s: &mut Lean<K>,
    ver: &mut Version,
    runs: &SmallMap,
    touched: &[Touched],
    spans: &mut Vec<Span>,
    ops: &[ListOp],
    list: &mut Vec<u32>,
    keys: &mut u64,
) -> Result<(), HullError> {
    list.clear();
    spans.clear();
    for &Touched { vertex: x, first_op: first, .. } in touched {
        let start = list.len();
        let run = runs.get(x).unwrap_or_else(|| {
            *keys += ver.depth();
            s.store.run(ver, x)
        });
        list.extend_from_slice(s.store.lists.get(run));
        let mut o = first;
        while o != NONE {
            let ListOp { second: y, third: z, data: d, next } = ops[o as usize];
            if d == NIL {
                let pos = list[start..]
                    .chunks_exact(3)
                    .position(|e| e[0] == y && e[1] == z)
                    .ok_or_else(|| HullError::Internal(format!("face ({x}, {y}, {z}) is not in the hull")))?;
                *keys += pos as u64 + 1;
                let last = list.len() - 3;
                if start + 3 * pos != last {
                    list.copy_within(last..last + 3, start + 3 * pos);
                }
                list.truncate(last);
            } else {
                list.extend_from_slice(&[y, z, d]);
            }
            o = next;
        }
        spans.push(Span { start: start as u32, len: (list.len() - start) as u32 });
    }
    for (t, &Span { start, len }) in touched.iter().zip(spans.iter()) {
        s.store.set_list(ver, t.vertex, &list[start as usize..(start + len) as usize]);
    }
    *keys += touched.len() as u64 * ver.depth();
    Ok(())
}
