//! The fast engine's step: the bulldozer step of [`crate::build`] on the lean persistent record
//! (`ptri_complex::lean`), with the same choices in the same order, so it makes the same faces,
//! ids and pending lists as the reference engine.
//!
//! What differs is the cost:
//! - **Numerics**: plane-side tests go through [`Plane`]: each plane a step tests many points
//!   against (the push planes `(c, p, w)` and each tent face's plane at the horizon) is computed
//!   once; a test is a dot product with a static error bound, and only tests inside the bound run
//!   the exact, perturbed predicates. The tests counted are the same tests.
//! - **The surface update**: no sort, no validation or undo log, no returned data: per touched
//!   vertex its list is built once from the old one (removals as `swap_remove`, in the reference's
//!   order, then the tent rotations) and written as one run.
//! - **Sets of the step**: lit faces and touched vertices are found in small open-addressing
//!   tables sized to the step, not in arrays indexed by every face id.
//! - **Point lists** live outside the complex, one run per face id, written once; the complex's
//!   entries are `(second, third, face id)`: 12 bytes, no reference counts.

use crate::build::{StepRecord, WorkCounts};
use crate::kernel::Center;
use crate::kernel::{self, Plane, orient, orient_perturbed_filtered, push_side_plane};
use crate::{HullError, Point};
use ptri_complex::lean::{NIL, Pool, RunPool, Store, Version};

/// The arenas of a history: the complex, the face table (face id → its pending points) and the
/// point lists. Shared with forks chunk by chunk.
#[derive(Clone, Debug, Default)]
pub(crate) struct Surface {
    pub store: Store,
    pub faces: Pool<u32, 12>,
    pub points: RunPool,
}

impl Surface {
    pub fn fork(&self) -> Surface {
        Surface { store: self.store.fork(), faces: self.faces.clone(), points: self.points.fork() }
    }

    /// Everything made so far belongs to kept versions from now on.
    pub fn freeze(&mut self) {
        self.store.freeze();
        self.points.freeze();
    }

    /// The run of face `id`'s points.
    #[inline]
    pub fn face_run(&self, id: u32) -> u32 {
        if id < self.faces.len() { self.faces.get(id) } else { NIL }
    }

    /// The pending points of face `id`.
    #[inline]
    pub fn face_points(&self, id: u32) -> &[u32] {
        self.points.get(self.face_run(id))
    }

    /// Gives face `id` its points (ids are fresh: each is written once).
    pub fn set_face(&mut self, id: u32, pts: &[u32]) -> u32 {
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

    /// Bytes held by the arenas.
    pub fn bytes(&self) -> usize {
        self.store.bytes() + self.faces.bytes() + self.points.bytes()
    }
}

/// A small open-addressing map `u32 → u32` cleared in O(1) per step by an epoch.
#[derive(Default)]
pub(crate) struct SmallMap {
    slots: Vec<(u32, u32, u32)>,
    epoch: u32,
    len: usize,
}

impl SmallMap {
    pub fn clear(&mut self, expect: usize) {
        let want = (expect * 4).next_power_of_two().max(64);
        if self.slots.len() < want || self.epoch == u32::MAX {
            self.slots = vec![(0, 0, 0); want];
            self.epoch = 0;
        }
        self.epoch += 1;
        self.len = 0;
    }

    #[inline]
    fn hash(k: u32, mask: usize) -> usize {
        (k.wrapping_mul(0x9e37_79b1) >> 7) as usize & mask
    }

    #[inline]
    pub fn get(&self, k: u32) -> Option<u32> {
        let mask = self.slots.len() - 1;
        let mut i = Self::hash(k, mask);
        loop {
            let (key, val, ep) = self.slots[i];
            if ep != self.epoch {
                return None;
            }
            if key == k {
                return Some(val);
            }
            i = (i + 1) & mask;
        }
    }

    #[inline]
    pub fn insert(&mut self, k: u32, v: u32) {
        if 2 * (self.len + 1) > self.slots.len() {
            self.grow();
        }
        let mask = self.slots.len() - 1;
        let mut i = Self::hash(k, mask);
        loop {
            let (key, _, ep) = self.slots[i];
            if ep != self.epoch {
                self.slots[i] = (k, v, self.epoch);
                self.len += 1;
                return;
            }
            if key == k {
                self.slots[i].1 = v;
                return;
            }
            i = (i + 1) & mask;
        }
    }

    fn grow(&mut self) {
        let old = std::mem::take(&mut self.slots);
        let epoch = self.epoch;
        self.slots = vec![(0, 0, 0); old.len() * 2];
        self.epoch = 1;
        self.len = 0;
        for (k, v, e) in old {
            if e == epoch {
                self.insert(k, v);
            }
        }
    }
}

const NONE: u32 = u32::MAX;
const UNLIT: u32 = u32::MAX;

#[derive(Default)]
struct Lit {
    v: [u32; 3],
    id: u32,
    nbr: [u32; 3],
    dir: [i8; 3],
    incoming: Vec<u32>,
    tent: [Vec<u32>; 3],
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

/// Buffers reused from step to step.
#[derive(Default)]
pub(crate) struct Scratch {
    lit: Vec<Lit>,
    faces: SmallMap,
    verts: SmallMap,
    /// Vertex → its list run, as found in this step (each list looked up once).
    runs: SmallMap,
    order: Vec<usize>,
    indeg: Vec<u8>,
    horizon: Vec<(usize, usize)>,
    touched: Vec<Touched>,
    /// Where each touched vertex's new list lies in `list`, once built.
    spans: Vec<Span>,
    ops: Vec<ListOp>,
    list: Vec<u32>,
    pub removed_with_points: Vec<u32>,
    /// New faces that have points: (face, id, points run).
    pub added_with_points: Vec<([u32; 3], u32, u32)>,
    /// Operations on the lean record in the last step: edge lookups, list reads and writes.
    pub dict_ops: u64,
    /// The lean record's key comparisons in the last step: trie nodes visited by its lookups and
    /// writes, and list entries compared (its trie has no search: no node compares a key).
    pub key_comparisons: u64,
}

/// A step's record, lean: the horizon cycle and the removed faces in one shared buffer.
#[derive(Copy, Clone, Debug)]
pub(crate) struct LeanRecord {
    pub light: u32,
    pub first_face: [u32; 3],
    pub first_face_id: u32,
    pub discarded: u32,
    /// Offset in the records' buffer: `horizon` vertex starts, then `3 * removed` face vertices.
    pub off: u32,
    pub horizon: u32,
    pub removed: u32,
}

impl LeanRecord {
    /// The full record, from the shared buffer.
    pub fn expand(&self, buf: &[u32]) -> StepRecord {
        let o = self.off as usize;
        let h = self.horizon as usize;
        let hv = &buf[o..o + h];
        let horizon: Vec<[u32; 2]> = (0..h).map(|i| [hv[i], hv[(i + 1) % h]]).collect();
        let added = horizon.iter().map(|e| [e[0], e[1], self.light]).collect();
        let removed =
            buf[o + h..o + h + 3 * self.removed as usize].chunks_exact(3).map(|f| [f[0], f[1], f[2]]).collect();
        StepRecord {
            light: self.light,
            first_face: self.first_face,
            removed,
            added,
            first_face_id: self.first_face_id,
            horizon,
            discarded: self.discarded,
        }
    }
}

/// Runs one step on version `ver` of `s` (changed in place): light source `p` on face `f0`
/// (face id `id0`), new faces numbered from `first_face_id`. Appends the record's variable part
/// to `rec_buf`. The phases are those of `crate::build`'s step, in its order.
#[allow(clippy::too_many_arguments)]
pub(crate) fn step(
    s: &mut Surface,
    ver: &mut Version,
    pts: &[Point],
    c: &Center,
    ext: &Point,
    p: u32,
    f0: [u32; 3],
    id0: u32,
    first_face_id: u32,
    scratch: &mut Scratch,
    rec_buf: &mut Vec<u32>,
) -> Result<(LeanRecord, WorkCounts), HullError> {
    scratch.dict_ops = 0;
    scratch.key_comparisons = 0;
    scratch.removed_with_points.clear();
    scratch.added_with_points.clear();
    let n = lit_faces(s, ver, pts, p, f0, id0, scratch)?;
    orient_arcs(&mut scratch.lit[..n], &mut scratch.indeg, pts, c, p);
    let (work, discarded) = push_points(s, pts, c, ext, p, n, scratch)?;
    let h = horizon_cycle(n, scratch);

    // the record: horizon starts, then the removed faces
    let off = rec_buf.len() as u32;
    let lit = &scratch.lit[..n];
    rec_buf.extend(scratch.horizon.iter().map(|&(i, k)| lit[i].v[k]));
    for f in lit {
        rec_buf.extend_from_slice(&f.v);
    }

    update_surface(s, ver, p, first_face_id, n, scratch)?;
    ver.set_triangles(ver.triangles() + h - n);
    let record =
        LeanRecord { light: p, first_face: f0, first_face_id, discarded, off, horizon: h as u32, removed: n as u32 };
    Ok((record, work))
}

/// Appends lit face `v` (face id `id`) to `lit[..n]`, reusing the slot's buffers.
#[inline]
fn push_lit(lit: &mut Vec<Lit>, n: &mut usize, v: [u32; 3], id: u32) {
    if *n == lit.len() {
        lit.push(Lit::default());
    }
    let l = &mut lit[*n];
    l.v = v;
    l.id = id;
    l.nbr = [NONE; 3];
    l.dir = [0; 3];
    l.incoming.clear();
    for t in &mut l.tent {
        t.clear();
    }
    *n += 1;
}

/// The faces across lit face `v`'s edges `k` with `probe[k]`: per edge the far vertex and face
/// id, and the filtered side of `pp` to that face (`None`: the exact test must decide). The three
/// probes are independent: their loads go out together (lists, then the far vertices and their
/// filtered tests), before the sequential bookkeeping of the search.
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
#[inline(always)]
fn probe_edges(
    s: &Surface,
    ver: &Version,
    pts: &[Point],
    pp: &Point,
    v: [u32; 3],
    probe: [bool; 3],
    runs: &mut SmallMap,
    dict_ops: &mut u64,
    keys: &mut u64,
) -> Result<([(u32, u32); 3], [Option<i32>; 3]), HullError> {
    let at = |i: u32| &pts[i as usize];
    let mut run = [NIL; 3];
    for k in 0..3 {
        if probe[k] {
            let b = v[(k + 1) % 3];
            run[k] = match runs.get(b) {
                Some(r) => r,
                None => {
                    let r = s.store.run(ver, b);
                    *keys += ver.depth();
                    runs.insert(b, r);
                    r
                }
            };
        }
    }
    let mut found = [(NIL, NIL); 3];
    let mut side = [None; 3];
    for k in 0..3 {
        if probe[k] {
            let (a, b) = (v[k], v[(k + 1) % 3]);
            *dict_ops += 1;
            let list = s.store.lists.get(run[k]);
            let at_entry = list
                .chunks_exact(3)
                .position(|e| e[0] == a)
                .ok_or_else(|| HullError::Internal(format!("edge ({b}, {a}) has no face")))?;
            *keys += at_entry as u64 + 1;
            found[k] = (list[3 * at_entry + 1], list[3 * at_entry + 2]);
            side[k] = Plane::side_once(at(b), at(a), at(found[k].0), pp);
        }
    }
    Ok((found, side))
}

/// Phase 1: the lit faces, by a search from `f0` (`p` is on or above each of them). Fills
/// `scratch.lit[..n]` with each face and its lit neighbours, `scratch.runs` with the lists it
/// read; returns `n`.
#[inline(always)]
fn lit_faces(
    s: &Surface,
    ver: &Version,
    pts: &[Point],
    p: u32,
    f0: [u32; 3],
    id0: u32,
    scratch: &mut Scratch,
) -> Result<usize, HullError> {
    let pp = &pts[p as usize];
    let at = |i: u32| &pts[i as usize];
    let Scratch { lit, faces, runs, dict_ops, key_comparisons, .. } = scratch;
    faces.clear(16);
    runs.clear(16);
    let mut n = 0usize;

    faces.insert(id0, 0);
    push_lit(lit, &mut n, f0, id0);
    let mut i = 0;
    let mut lit_filtered = 0u64;
    while i < n {
        let v = lit[i].v;
        let probe = [0, 1, 2].map(|k| lit[i].nbr[k] == NONE);
        let (found, side) = probe_edges(s, ver, pts, pp, v, probe, runs, dict_ops, key_comparisons)?;
        for k in 0..3 {
            if !probe[k] {
                continue;
            }
            let (a, b) = (v[k], v[(k + 1) % 3]);
            let (w, g) = found[k];
            match faces.get(g) {
                Some(UNLIT) => {}
                Some(j) => lit[i].nbr[k] = j,
                None => {
                    let o = match side[k] {
                        Some(sgn) => {
                            lit_filtered += 1;
                            sgn
                        }
                        None => orient(at(b), at(a), at(w), pp),
                    };
                    if o >= 0 {
                        let j = n as u32;
                        faces.insert(g, j);
                        push_lit(lit, &mut n, [b, a, w], g);
                        lit[i].nbr[k] = j;
                        lit[j as usize].nbr[0] = i as u32;
                    } else {
                        faces.insert(g, UNLIT);
                    }
                }
            }
        }
        i += 1;
    }
    kernel::charge_tests(lit_filtered);
    Ok(n)
}

/// Phase 2: the DAG, one test `orient(c, u, v, p)` per lit edge (shared by its two faces); the
/// in-degree of each lit face.
#[inline(always)]
fn orient_arcs(lit: &mut [Lit], indeg: &mut Vec<u8>, pts: &[Point], c: &Center, p: u32) {
    let pp = &pts[p as usize];
    let n = lit.len();
    indeg.clear();
    indeg.resize(n, 0);
    for i in 0..n {
        for k in 0..3 {
            let j = lit[i].nbr[k];
            if j == NONE {
                lit[i].dir[k] = 1;
                continue;
            }
            let j = j as usize;
            if j < i {
                let kj = (0..3).find(|&kk| lit[j].nbr[kk] == i as u32).unwrap_or(0);
                lit[i].dir[k] = -lit[j].dir[kj];
            } else {
                let (a, b) = (lit[i].v[k], lit[i].v[(k + 1) % 3]);
                let (a, b) = (&pts[a as usize], &pts[b as usize]);
                lit[i].dir[k] = if orient_perturbed_filtered(c, a, b, pp) > 0 { 1 } else { -1 };
            }
            if lit[i].dir[k] < 0 {
                indeg[i] += 1;
            }
        }
    }
}

/// Phase 4: the horizon as a cycle of (lit face, edge), in the reference's order. Returns its
/// length.
#[inline(always)]
fn horizon_cycle(n: usize, scratch: &mut Scratch) -> usize {
    let Scratch { lit, horizon, verts, .. } = scratch;
    let lit = &lit[..n];
    horizon.clear();
    for (i, f) in lit.iter().enumerate() {
        for k in 0..3 {
            if f.nbr[k] == NONE {
                horizon.push((i, k));
            }
        }
    }
    order_cycle(lit, horizon, verts);
    horizon.len()
}

/// Phase 5: the surface update. Ops per vertex, in the reference's order: removals (lit order,
/// rotations), then additions (tent order, rotations); each touched vertex's new list is built
/// once from its old one and written as one run. The tent faces get their point lists.
#[inline(always)]
fn update_surface(
    s: &mut Surface,
    ver: &mut Version,
    p: u32,
    first_face_id: u32,
    n: usize,
    scratch: &mut Scratch,
) -> Result<(), HullError> {
    let Scratch {
        lit,
        verts,
        runs,
        horizon,
        touched,
        spans,
        ops,
        list,
        removed_with_points,
        added_with_points,
        dict_ops,
        key_comparisons,
        ..
    } = scratch;
    let lit = &lit[..n];
    verts.clear(3 * n + 1);
    touched.clear();
    ops.clear();
    let mut add_op =
        |verts: &mut SmallMap, touched: &mut Vec<Touched>, x: u32, (second, third, data): (u32, u32, u32)| {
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
        };
    for f in lit {
        let [a, b, cc] = f.v;
        for (x, y, z) in [(a, b, cc), (b, cc, a), (cc, a, b)] {
            add_op(verts, touched, x, (y, z, NIL));
        }
        let run = s.face_run(f.id);
        if run != NIL {
            removed_with_points.push(f.id);
            s.points.release(run);
        }
    }
    for (t, &(i, k)) in horizon.iter().enumerate() {
        let (a, b) = (lit[i].v[k], lit[i].v[(k + 1) % 3]);
        let id = first_face_id + t as u32;
        for (x, y, z) in [(a, b, p), (b, p, a), (p, a, b)] {
            add_op(verts, touched, x, (y, z, id));
        }
        let tl = &lit[i].tent[k];
        let run = s.set_face(id, tl);
        if !tl.is_empty() {
            added_with_points.push(([a, b, p], id, run));
        }
    }
    *dict_ops += 2 * touched.len() as u64;
    rewrite_lists(s, ver, runs, touched, spans, ops, list, key_comparisons)
}

/// Every touched vertex's new list, built from its old one by its ops (removals by
/// `swap_remove`, additions appended), first all of them (the old lists' loads go out together),
/// then the writes.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn rewrite_lists(
    s: &mut Surface,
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

/// Sorts the horizon edges into a cycle, as the reference does (each edge starting where the
/// previous one ended): by a table of starts when every start is distinct (a simple cycle, the
/// usual case), else by the reference's own search.
fn order_cycle(lit: &[Lit], edges: &mut [(usize, usize)], starts: &mut SmallMap) {
    let start = |&(i, k): &(usize, usize)| lit[i].v[k];
    let end = |&(i, k): &(usize, usize)| lit[i].v[(k + 1) % 3];
    let m = edges.len();
    if m <= 8 {
        reference_order(edges, start, end);
        return;
    }
    starts.clear(m);
    for (j, e) in edges.iter().enumerate() {
        if starts.get(start(e)).is_some() {
            reference_order(edges, start, end);
            return;
        }
        starts.insert(start(e), j as u32);
    }
    let mut out = Vec::with_capacity(m);
    out.push(edges[0]);
    let mut cur = edges[0];
    for _ in 1..m {
        match starts.get(end(&cur)) {
            Some(j) if j != 0 => {
                cur = edges[j as usize];
                out.push(cur);
            }
            _ => {
                reference_order(edges, start, end);
                return;
            }
        }
    }
    edges.copy_from_slice(&out);
}

fn reference_order(
    edges: &mut [(usize, usize)],
    start: impl Fn(&(usize, usize)) -> u32,
    end: impl Fn(&(usize, usize)) -> u32,
) {
    for n in 1..edges.len() {
        let want = end(&edges[n - 1]);
        if let Some(m) = (n..edges.len()).find(|&m| start(&edges[m]) == want) {
            edges.swap(n, m);
        }
    }
}

/// Assigns each point to the face of the tetrahedron its ray from `c` leaves through, keeping it
/// only when strictly above that face; returns the point lists per face and the discard count.
/// Both engines' first step: the planes of the tetrahedron computed once, each filtered test
/// charged as the exact test it stands for (the same counts as the paper's exact tests).
pub(crate) fn assign_initial(
    pts: &[Point],
    faces: &[[u32; 3]; 4],
    c: &Center,
    skip: &[u32; 4],
) -> ([Vec<u32>; 4], u64) {
    let mut lists: [Vec<u32>; 4] = Default::default();
    let mut discarded = 0;
    let at = |i: u32| &pts[i as usize];
    let filtered = std::cell::Cell::new(0u64);
    // the filter's nonzero signs at `c.at` are the center's (see `kernel::Center`)
    let filter = |pl: &Plane, q: &Point| {
        let s = pl.side(q);
        filtered.set(filtered.get() + u64::from(s.is_some()));
        s
    };
    let cone_side = |pl: &Plane, u: &Point, v: &Point, q: &Point| filter(pl, q).unwrap_or_else(|| c.orient(u, v, q));
    let own_side =
        |pl: &Plane, f: &[u32; 3], q: &Point| filter(pl, q).unwrap_or_else(|| orient(at(f[0]), at(f[1]), at(f[2]), q));
    let ext = kernel::extent(pts.iter().chain([&c.at]));
    let cone: Vec<[Plane; 3]> =
        faces.iter().map(|f| std::array::from_fn(|k| Plane::new(&c.at, at(f[k]), at(f[(k + 1) % 3]), &ext))).collect();
    let own: Vec<Plane> = faces.iter().map(|f| Plane::new(at(f[0]), at(f[1]), at(f[2]), &ext)).collect();
    for (q, qq) in pts.iter().enumerate() {
        let q = q as u32;
        if skip.contains(&q) {
            continue;
        }
        let f = faces
            .iter()
            .enumerate()
            .position(|(j, f)| (0..3).all(|k| cone_side(&cone[j][k], at(f[k]), at(f[(k + 1) % 3]), qq) >= 0));
        match f {
            Some(k) if own_side(&own[k], &faces[k], qq) > 0 => lists[k].push(q),
            _ => discarded += 1,
        }
    }
    kernel::charge_tests(filtered.get());
    (lists, discarded)
}

mod push;
use push::push_points;

#[cfg(test)]
mod tests;
