//! The bulldozer step, written once: G. E. Blelloch et al., *Persistent Triangulations* (JFP
//! 2001), Section 3, as made precise in `docs/bulldozer.md`, generic over where the faces live
//! ([`FaceStore`]) and over the plane test ([`Kernel`]):
//!
//! ```text
//!                 p  (light source)               the lit faces V (p on or above their planes)
//!               / | \                             are removed; each horizon edge (u, v) gets a
//!             /   |   \                           tent face (u, v, p). Points on lit faces are
//!    ------ u --- w --- v ------   horizon        walked across V in a topological order of the
//!          unlit   lit    unlit                   DAG of lit edges, away from p, to the horizon
//!                                                 edge whose tent face their ray now leaves by.
//!                  c  (center, strictly inside every hull)
//! ```
//!
//! Five phases: the lit faces by a search from the light source's face ([`lit_faces`]), the DAG
//! of arcs between them ([`orient_arcs`]), the points pushed outward in the DAG's order
//! (`push::push_points`), the horizon as a cycle ([`horizon_cycle`]; found before the push, as it
//! reads only the lit faces), and the lit faces replaced by the tent ([`FaceStore::raise_tent`]).
//! Two stores implement the trait: [`lean::Lean`] (the fast engine: the filtered kernel, each
//! plane a step tests many points against made once; lit faces and touched vertices in small
//! open-addressing tables sized to the step; per touched vertex its list built once and written
//! as one run) and [`complex::ComplexStore`] (the paper's
//! complex on any backend, exact kernel, one `replace` per step).

use crate::kernel::{self, Center, Kernel, Plane, orient};
use crate::setup::{StepRecord, WorkCounts};
use crate::{HullError, Point};

pub mod complex;
pub mod lean;
pub(crate) mod mirror;
pub mod store;
pub use store::{ChangedFaces, FaceRead, FaceStore, Put};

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

/// Marks on small integers (face ids, vertices), each stamped with the round that made it: "marked
/// since round `r`" in O(1), with no clearing.
#[derive(Default)]
pub struct Stamps {
    stamp: Vec<u32>,
    epoch: u32,
    since: u32,
}

impl Stamps {
    /// Round `epoch` (counting from 1) begins: its marks are stamped `epoch`, and
    /// [`contains`](Self::contains) asks for marks made in round `since` or after.
    pub fn begin(&mut self, epoch: u32, since: u32) {
        self.epoch = epoch;
        self.since = since.max(1);
    }

    /// The first round [`contains`](Self::contains) looks at.
    #[must_use]
    pub fn since(&self) -> u32 {
        self.since
    }

    #[inline]
    pub fn insert(&mut self, k: u32) {
        let i = k as usize;
        if i >= self.stamp.len() {
            self.stamp.resize((i + 1).max(self.stamp.len() * 2), 0);
        }
        self.stamp[i] = self.epoch;
    }

    /// Whether `k` was marked in round `since` or after.
    #[inline]
    #[must_use]
    pub fn contains(&self, k: u32) -> bool {
        self.stamp.get(k as usize).is_some_and(|&e| e >= self.since)
    }
}

pub(crate) const NONE: u32 = u32::MAX;
const UNLIT: u32 = u32::MAX;

/// A lit face of a step: its vertices and handle, its lit neighbours, its arcs, the points
/// pushed into it and those kept on its tent faces.
pub struct Lit<F> {
    /// Its vertices, counter-clockwise from outside.
    pub(crate) v: [u32; 3],
    /// Its handle in the store.
    pub(crate) face: F,
    /// The lit neighbour across edge `k = (v[k], v[k+1])`, or `NONE`.
    pub(crate) nbr: [u32; 3],
    /// +1: the arc across edge `k` leaves this face; -1: it enters.
    pub(crate) dir: [i8; 3],
    pub(crate) incoming: Vec<u32>,
    /// Points kept on the tent face over edge `k` (a horizon edge).
    pub(crate) tent: [Vec<u32>; 3],
}

impl<F> Lit<F> {
    /// Its vertices.
    #[must_use]
    pub fn vertices(&self) -> [u32; 3] {
        self.v
    }
    /// Its handle.
    pub fn face(&self) -> &F {
        &self.face
    }
    /// The points kept on the tent face over its edge `k`.
    #[must_use]
    pub fn tent_points(&self, k: usize) -> &[u32] {
        &self.tent[k]
    }
}

/// What a tent raised: the removed faces that had points (ids), the added faces that have points.
pub struct Tent<F> {
    pub(crate) removed_with_points: Vec<u32>,
    pub(crate) added_with_points: Vec<([u32; 3], F)>,
}

impl<F> Default for Tent<F> {
    fn default() -> Self {
        Tent { removed_with_points: Vec::new(), added_with_points: Vec::new() }
    }
}

impl<F> Tent<F> {
    /// Notes a removed face that had points.
    pub fn removed_with_points(&mut self, id: u32) {
        self.removed_with_points.push(id);
    }
    /// Notes an added face that has points.
    pub fn added_with_points(&mut self, face: [u32; 3], handle: F) {
        self.added_with_points.push((face, handle));
    }
}

/// Buffers reused from step to step.
pub(crate) struct Scratch<S: FaceRead> {
    pub(crate) lit: Vec<Lit<S::Face>>,
    faces: SmallMap,
    starts: SmallMap,
    order: Vec<usize>,
    indeg: Vec<u8>,
    horizon: Vec<(usize, usize)>,
    /// The faces across the horizon (ids): what a step reads beside its lit faces, so that steps
    /// planned together can tell whether they touch.
    pub(crate) across: Vec<u32>,
    /// The lookups of the faces across lit faces' edges, in order (a step planned on an earlier
    /// version counts them again on the version it is committed to).
    probes: Vec<([u32; 3], [bool; 3])>,
    pub tent: Tent<S::Face>,
    /// The store's own buffers and counters.
    pub store: S::Scratch,
}

impl<S: FaceRead> Default for Scratch<S> {
    fn default() -> Self {
        Scratch {
            lit: Vec::new(),
            faces: SmallMap::default(),
            starts: SmallMap::default(),
            order: Vec::new(),
            indeg: Vec::new(),
            horizon: Vec::new(),
            across: Vec::new(),
            probes: Vec::new(),
            tent: Tent::default(),
            store: S::Scratch::default(),
        }
    }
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
/// (handle `face0`), new faces numbered from `first_face_id`. Appends the record's variable part
/// to `rec_buf`.
pub(crate) fn step<S: FaceStore>(
    s: &mut S,
    ver: &mut S::Version,
    space: Space<'_>,
    source: Source<S::Face>,
    first_face_id: u32,
    scratch: &mut Scratch<S>,
    rec_buf: &mut Vec<u32>,
) -> Result<(LeanRecord, WorkCounts), HullError> {
    let plan = plan::<S>(s, ver, space, source, scratch)?;
    let record = commit::<S>(s, ver, &plan, first_face_id, scratch, rec_buf)?;
    Ok((record, plan.work))
}

/// Where a step's points live: the input, the center, the extent of the coordinates.
#[derive(Clone, Copy)]
pub(crate) struct Space<'a> {
    pub pts: &'a [Point],
    pub c: &'a Center,
    pub ext: &'a Point,
}

/// A step's light source `p` and the face its ray from the center leaves through: `f0`, handle
/// `face0`.
pub(crate) struct Source<F> {
    pub p: u32,
    pub f0: [u32; 3],
    pub face0: F,
}

/// What a step will do, found on a version without changing it (phases 1 to 4): its light source
/// and first face, its lit faces and horizon (in the scratch), its work.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Planned {
    pub p: u32,
    pub f0: [u32; 3],
    /// Lit faces (`scratch.lit[..n]`).
    pub n: usize,
    /// Horizon edges (`scratch.horizon`).
    pub h: usize,
    pub work: WorkCounts,
    pub discarded: u32,
}

/// Phases 1 to 4 of a step on version `ver`, which they only read: the lit faces, their arcs, the
/// points pushed, the horizon. Its buffers are the scratch's, so steps planned on other threads
/// (each with its own scratch) can be committed one after the other.
pub(crate) fn plan<S: FaceRead>(
    s: &S,
    ver: &S::Version,
    Space { pts, c, ext }: Space<'_>,
    Source { p, f0, face0 }: Source<S::Face>,
    scratch: &mut Scratch<S>,
) -> Result<Planned, HullError> {
    S::begin_count(&mut scratch.store);
    scratch.tent.removed_with_points.clear();
    scratch.tent.added_with_points.clear();
    let n = lit_faces::<S>(s, ver, pts, p, f0, face0, scratch)?;
    orient_arcs::<S::Kernel, S::Face>(&mut scratch.lit[..n], &mut scratch.indeg, pts, c, p);
    let h = horizon_cycle(n, scratch);
    if !S::Kernel::GEOMETRIC {
        disk(n, scratch)?;
    }
    let (work, discarded) = push::push_points::<S>(s, pts, c, ext, p, n, scratch)?;
    Ok(Planned { p, f0, n, h, work, discarded })
}

/// Checks that the lit faces are a disk bounded by the horizon, a simple cycle: what the
/// geometry guarantees, checked where the signs are not the geometry's (a compact file's
/// replay), so that the tent keeps the surface a sphere whatever they say.
fn disk<S: FaceRead>(n: usize, scratch: &Scratch<S>) -> Result<(), HullError> {
    let lit = &scratch.lit[..n];
    let edges = &scratch.horizon;
    let h = edges.len();
    let start = |&(i, k): &(usize, usize)| lit[i].v[k];
    let end = |&(i, k): &(usize, usize)| lit[i].v[(k + 1) % 3];
    let mut starts: Vec<u32> = edges.iter().map(start).collect();
    starts.sort_unstable();
    let simple = h >= 3
        && starts.windows(2).all(|w| w[0] != w[1])
        && (0..h).all(|j| end(&edges[j]) == start(&edges[(j + 1) % h]));
    let mut vs: Vec<u32> = lit.iter().flat_map(|f| f.v).collect();
    vs.sort_unstable();
    vs.dedup();
    // a connected region (the search made it) with one simple boundary cycle and Euler
    // characteristic 1: V - E + F, E = (3F + h) / 2
    let twice_chi = 2 * vs.len() as i64 - (3 * n + h) as i64 + 2 * n as i64;
    if simple && twice_chi == 2 {
        Ok(())
    } else {
        Err(HullError::Internal(format!("a step whose {n} lit faces are not a disk under a simple horizon")))
    }
}

/// A step planned on an earlier version, to be committed to `ver`: its lookups counted again as
/// the serial build counts them there (the same faces are found: the plan's lit faces and the
/// faces across its horizon are untouched since), by the store where it can.
pub(crate) fn recount<S: FaceStore>(
    s: &S,
    ver: &S::Version,
    scratch: &mut Scratch<S>,
    changed: &Stamps,
) -> Result<(), HullError> {
    S::attach_count(&mut scratch.store);
    if s.recount_changed(ver, &mut scratch.store, changed) {
        return Ok(());
    }
    S::begin_count(&mut scratch.store);
    for &(v, probe) in &scratch.probes {
        s.find_across(ver, v, probe, &mut scratch.store)?;
    }
    Ok(())
}

/// Phase 5 of a planned step: its record, and the lit faces replaced by the tent (faces numbered
/// from `first_face_id`).
pub(crate) fn commit<S: FaceStore>(
    s: &mut S,
    ver: &mut S::Version,
    plan: &Planned,
    first_face_id: u32,
    scratch: &mut Scratch<S>,
    rec_buf: &mut Vec<u32>,
) -> Result<LeanRecord, HullError> {
    let Planned { p, f0, n, h, discarded, .. } = *plan;
    // the record: horizon starts, then the removed faces
    let off = rec_buf.len() as u32;
    let lit = &scratch.lit[..n];
    rec_buf.extend(scratch.horizon.iter().map(|&(i, k)| lit[i].v[k]));
    for f in lit {
        rec_buf.extend_from_slice(&f.v);
    }
    let Scratch { lit, horizon, tent, store, .. } = scratch;
    s.raise_tent(ver, &lit[..n], horizon, p, first_face_id, tent, store)?;
    Ok(LeanRecord { light: p, first_face: f0, first_face_id, discarded, off, horizon: h as u32, removed: n as u32 })
}

/// Appends lit face `v` (handle `face`) to `lit[..n]`, reusing the slot's buffers.
#[inline]
fn push_lit<F>(lit: &mut Vec<Lit<F>>, n: &mut usize, v: [u32; 3], face: F) {
    if *n == lit.len() {
        lit.push(Lit { v, face, nbr: [NONE; 3], dir: [0; 3], incoming: Vec::new(), tent: Default::default() });
    } else {
        let l = &mut lit[*n];
        l.v = v;
        l.face = face;
        l.nbr = [NONE; 3];
        l.dir = [0; 3];
        l.incoming.clear();
        for t in &mut l.tent {
            t.clear();
        }
    }
    *n += 1;
}

/// Phase 1: the lit faces, by a search from `f0` (`p` is on or above each of them). Fills
/// `scratch.lit[..n]` with each face and its lit neighbours; returns `n`. Per lit face the faces
/// across its unvisited edges are looked up together, then tested.
#[inline(always)]
fn lit_faces<S: FaceRead>(
    s: &S,
    ver: &S::Version,
    pts: &[Point],
    p: u32,
    f0: [u32; 3],
    face0: S::Face,
    scratch: &mut Scratch<S>,
) -> Result<usize, HullError> {
    let pp = &pts[p as usize];
    let at = |i: u32| &pts[i as usize];
    let Scratch { lit, faces, store, across, probes, .. } = scratch;
    faces.clear(16);
    across.clear();
    probes.clear();
    let mut n = 0usize;

    faces.insert(S::face_id(&face0), 0);
    push_lit(lit, &mut n, f0, face0);
    let mut i = 0;
    let mut lit_filtered = 0u64;
    while i < n {
        let v = lit[i].v;
        let probe = [0, 1, 2].map(|k| lit[i].nbr[k] == NONE);
        probes.push((v, probe));
        let found = s.find_across_face(ver, &lit[i].face, v, probe, store)?;
        let side: [Option<i32>; 3] = std::array::from_fn(|k| match &found[k] {
            Some((w, _)) => S::Kernel::side_once(at(v[(k + 1) % 3]), at(v[k]), at(*w), pp),
            None => None,
        });
        for (k, found) in found.into_iter().enumerate() {
            let Some((w, g)) = found else { continue };
            let (a, b) = (v[k], v[(k + 1) % 3]);
            let gid = S::face_id(&g);
            match faces.get(gid) {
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
                        s.soon(&g);
                        let j = n as u32;
                        faces.insert(gid, j);
                        push_lit(lit, &mut n, [b, a, w], g);
                        lit[i].nbr[k] = j;
                        lit[j as usize].nbr[0] = i as u32;
                    } else {
                        faces.insert(gid, UNLIT);
                        across.push(gid);
                    }
                }
            }
        }
        i += 1;
    }
    kernel::charge_tests(lit_filtered);
    Ok(n)
}

/// Phase 2: the DAG, one test `orient(c, u, v, p)` per lit edge (shared by its two faces) orients
/// it away from `p`'s side; `indeg` gets each face's incoming arcs.
#[inline(always)]
fn orient_arcs<K: Kernel, F>(lit: &mut [Lit<F>], indeg: &mut Vec<u8>, pts: &[Point], c: &Center, p: u32) {
    let pp = &pts[p as usize];
    let n = lit.len();
    indeg.clear();
    indeg.resize(n, 0);
    for i in 0..n {
        for k in 0..3 {
            let j = lit[i].nbr[k];
            if j == NONE {
                lit[i].dir[k] = 1; // horizon edges only receive arcs
                continue;
            }
            let j = j as usize;
            if j < i {
                let kj = (0..3).find(|&kk| lit[j].nbr[kk] == i as u32).unwrap_or(0);
                lit[i].dir[k] = -lit[j].dir[kj];
            } else {
                let (a, b) = (lit[i].v[k], lit[i].v[(k + 1) % 3]);
                let (a, b) = (&pts[a as usize], &pts[b as usize]);
                lit[i].dir[k] = if K::orient_perturbed(c, a, b, pp) > 0 { 1 } else { -1 };
            }
            if lit[i].dir[k] < 0 {
                indeg[i] += 1;
            }
        }
    }
}

/// Phase 4: the horizon as a cycle of (lit face, edge), each edge starting where the previous
/// one ended. Returns its length.
#[inline(always)]
fn horizon_cycle<S: FaceRead>(n: usize, scratch: &mut Scratch<S>) -> usize {
    let Scratch { lit, horizon, starts, .. } = scratch;
    let lit = &lit[..n];
    horizon.clear();
    for (i, f) in lit.iter().enumerate() {
        for k in 0..3 {
            if f.nbr[k] == NONE {
                horizon.push((i, k));
            }
        }
    }
    order_cycle(lit, horizon, starts);
    horizon.len()
}

/// Sorts the horizon edges into a cycle (each edge starting where the
/// previous one ended): by a table of starts when every start is distinct (a simple cycle, the
/// usual case), else by the reference's own search.
fn order_cycle<F>(lit: &[Lit<F>], edges: &mut [(usize, usize)], starts: &mut SmallMap) {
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
/// The first step on every store: the planes of the tetrahedron computed once, each filtered test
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

#[cfg(test)]
mod tests;
