//! The working mirror of a build whose lean store is written on a thread apart.
//!
//! A step plans on the current surface (its lit faces, arcs, pushed points and horizon) and then
//! writes it (the tent). Both read the same surface, but only the writes need the persistent
//! store: so a build on two threads plans every step on this mirror — the current surface only,
//! mutable, each vertex's list `(second, third, face id)` and each face's points, as the lean
//! store has them — and hands each planned step to the other thread, which makes the very same
//! step on the lean store (the same lookups, counted as the serial build counts them, then the
//! same tent) and keeps its version. The steps and their order are the serial build's (the
//! light is picked from the faces that have points, which the mirror tells as the store does),
//! so every version is the serial build's, word for word; the plane-side tests are made once,
//! here.
//!
//! [`encode`] and [`decode`] carry a planned step between the threads: its source, lit faces,
//! horizon, the tent faces' points and the lookups its search made, as `u32` words.

use super::store::{Across, FaceRead};
use super::{NONE, Planned, Scratch, Tent, push_lit};
use crate::HullError;
use crate::kernel::Filtered;
use crate::setup::WorkCounts;

/// The current surface of a build: per face id its vertices and the faces across its edges,
/// and its pending points (a run of one arena: no allocation per face; the runs of removed
/// faces are reclaimed when they outweigh the live ones). A lit face's neighbours are one load
/// away (its id is known), where a store of vertex lists reads a list per edge.
#[derive(Default)]
pub(crate) struct Mirror {
    faces: Vec<Face>,
    /// Per face id: where its points start in `arena`, and how many.
    runs: Vec<(u32, u32)>,
    arena: Vec<u32>,
    /// Points in the runs of live faces.
    live: usize,
}

/// A face of the mirror: its vertices (as the store's map lists them) and, across its edge
/// `k = (v[k], v[k + 1])`, the third vertex and id of the face there.
#[derive(Clone, Copy, Default)]
struct Face {
    v: [u32; 3],
    across: [[u32; 2]; 3],
}

impl Mirror {
    /// The mirror of version `ver` of the lean store `s`.
    ///
    /// # Errors
    /// An edge with no face across it: [`HullError::Internal`].
    pub(crate) fn of<K: crate::kernel::Kernel>(
        s: &super::lean::Lean<K>,
        ver: &ptri_complex::lean::Version,
    ) -> Result<Mirror, HullError> {
        let mut m = Mirror::default();
        let mut missing = None;
        s.store.for_each_triangle(ver, &mut |v, id| {
            let across = [0, 1, 2].map(|k| match s.store.find_edge(ver, v[(k + 1) % 3], v[k]) {
                Some((w, g)) => [w, g],
                None => {
                    missing = Some((v[(k + 1) % 3], v[k]));
                    [NONE; 2]
                }
            });
            m.put(id, Face { v, across });
            m.set_points(id, s.face_points(id));
        });
        match missing {
            Some((a, b)) => Err(HullError::Internal(format!("edge ({a}, {b}) has no face"))),
            None => Ok(m),
        }
    }

    fn put(&mut self, id: u32, f: Face) {
        let i = id as usize;
        if i >= self.faces.len() {
            self.faces.resize((i + 1).max(2 * self.faces.len()), Face::default());
        }
        self.faces[i] = f;
    }

    /// Face `id` and the rotation `r` taking its edge `k` of `v` to the stored edge `(k + r) % 3`.
    #[inline(always)]
    fn rotated(&self, id: u32, v: [u32; 3]) -> Result<(&Face, usize), HullError> {
        let f =
            self.faces.get(id as usize).ok_or_else(|| HullError::Internal(format!("face {id} is not in the hull")))?;
        let r = f.v.iter().position(|&x| x == v[0]).filter(|&r| f.v[(r + 1) % 3] == v[1]);
        r.map(|r| (f, r)).ok_or_else(|| HullError::Internal(format!("face {id} is not {v:?}")))
    }

    /// Gives face `id` (which has none) the points `pts`.
    fn set_points(&mut self, id: u32, pts: &[u32]) {
        let i = id as usize;
        if i >= self.runs.len() {
            self.runs.resize((i + 1).max(2 * self.runs.len()), (0, 0));
        }
        if !pts.is_empty() {
            self.runs[i] = (self.arena.len() as u32, pts.len() as u32);
            self.arena.extend_from_slice(pts);
            self.live += pts.len();
        }
    }

    /// Takes face `id`'s points away; whether it had any.
    fn drop_points(&mut self, id: u32) -> bool {
        match self.runs.get_mut(id as usize) {
            Some(r) if r.1 > 0 => {
                self.live -= r.1 as usize;
                *r = (0, 0);
                true
            }
            _ => false,
        }
    }

    /// Copies the live runs into a fresh arena once the removed ones outweigh them.
    fn reclaim(&mut self) {
        if self.arena.len() < 2 * self.live + (1 << 16) {
            return;
        }
        let mut arena = Vec::with_capacity(2 * self.live + (1 << 16));
        for r in &mut self.runs {
            if r.1 > 0 {
                let at = arena.len() as u32;
                arena.extend_from_slice(&self.arena[r.0 as usize..(r.0 + r.1) as usize]);
                r.0 = at;
            }
        }
        self.arena = arena;
    }

    /// Replaces the planned step's lit faces by its tent (faces numbered from `first_id`), as
    /// the lean store does; notes in `out` the removed faces that had points and the added ones
    /// that have points, in the store's order.
    ///
    /// # Errors
    /// A lit face not in the surface: [`HullError::Internal`].
    pub(crate) fn raise(
        &mut self,
        sc: &Scratch<Mirror>,
        plan: &Planned,
        first_id: u32,
        out: &mut Tent<u32>,
    ) -> Result<(), HullError> {
        let lit = &sc.lit[..plan.n];
        let (h, p) = (sc.horizon.len(), plan.p);
        for t in 0..h {
            let (i, k) = sc.horizon[t];
            let (a, b) = (lit[i].v[k], lit[i].v[(k + 1) % 3]);
            let (f, r) = self.rotated(lit[i].face, lit[i].v)?;
            let [w, g] = f.across[(k + r) % 3];
            let (ni, nk) = sc.horizon[(t + 1) % h];
            let (pi, pk) = sc.horizon[(t + h - 1) % h];
            let (next_b, prev_a) = (lit[ni].v[(nk + 1) % 3], lit[pi].v[pk]);
            let id = first_id + t as u32;
            let next = first_id + ((t + 1) % h) as u32;
            let prev = first_id + ((t + h - 1) % h) as u32;
            self.put(id, Face { v: [a, b, p], across: [[w, g], [next_b, next], [prev_a, prev]] });
            // the face outside the horizon edge now borders the tent face
            let (_, j) = self.rotated(g, [b, a, w])?;
            self.faces[g as usize].across[j] = [p, id];
            let tl = &lit[i].tent[k];
            self.set_points(id, tl);
        }
        for f in lit {
            if self.drop_points(f.face) {
                out.removed_with_points(f.face);
            }
        }
        for (t, &(i, k)) in sc.horizon.iter().enumerate() {
            if !lit[i].tent[k].is_empty() {
                out.added_with_points([lit[i].v[k], lit[i].v[(k + 1) % 3], p], first_id + t as u32);
            }
        }
        self.reclaim();
        Ok(())
    }
}

impl FaceRead for Mirror {
    /// The mirror holds one surface, the current one.
    type Version = ();
    type Face = u32;
    type Kernel = Filtered;
    /// Its lookups are not counted: the store apart counts them as the serial build does.
    type Scratch = ();

    #[inline(always)]
    fn face_id(face: &u32) -> u32 {
        *face
    }

    #[inline(always)]
    fn points<'a>(&'a self, face: &'a u32) -> &'a [u32] {
        match self.runs.get(*face as usize) {
            Some(&(at, len)) => &self.arena[at as usize..(at + len) as usize],
            None => &[],
        }
    }

    /// Without the face's id: its edges' faces found by a scan (not the build's path: see
    /// [`find_across_face`](FaceRead::find_across_face)).
    fn find_across(&self, (): &(), v: [u32; 3], probe: [bool; 3], (): &mut ()) -> Result<Across<u32>, HullError> {
        let id = self
            .faces
            .iter()
            .zip(0u32..)
            .find(|(f, _)| (0..3).any(|r| f.v[r] == v[0] && f.v[(r + 1) % 3] == v[1] && f.v[(r + 2) % 3] == v[2]))
            .map(|(_, id)| id)
            .ok_or_else(|| HullError::Internal(format!("face {v:?} is not in the hull")))?;
        self.find_across_face(&(), &id, v, probe, &mut ())
    }

    #[inline(always)]
    fn find_across_face(
        &self,
        (): &(),
        face: &u32,
        v: [u32; 3],
        probe: [bool; 3],
        (): &mut (),
    ) -> Result<Across<u32>, HullError> {
        let (f, r) = self.rotated(*face, v)?;
        Ok([0, 1, 2].map(|k| probe[k].then(|| (f.across[(k + r) % 3][0], f.across[(k + r) % 3][1]))))
    }

    /// Loads the face's record now (its result unused), so that the search's later lookup finds it
    /// in cache: the loads of a step's lit faces overlap instead of following one another.
    #[inline(always)]
    fn soon(&self, face: &u32) {
        std::hint::black_box(self.faces.get(*face as usize).map(|f| f.v[0]));
    }

    fn begin_count((): &mut ()) {}
}

/// Words of a step's head: light, first face (3), first new id, lit faces, horizon edges,
/// discarded points, plane-side tests (2), lookups.
const HEAD: usize = 11;

/// Appends planned step `plan` (in `sc`, its new faces numbered from `first_id`, `tests` its
/// plane-side tests) to `out`.
pub(crate) fn encode(sc: &Scratch<Mirror>, plan: &Planned, first_id: u32, tests: u64, out: &mut Vec<u32>) {
    let lit = &sc.lit[..plan.n];
    out.extend_from_slice(&[
        plan.p,
        plan.f0[0],
        plan.f0[1],
        plan.f0[2],
        first_id,
        plan.n as u32,
        plan.h as u32,
        plan.discarded,
        tests as u32,
        (tests >> 32) as u32,
        sc.probes.len() as u32,
    ]);
    for f in lit {
        out.extend_from_slice(&[f.v[0], f.v[1], f.v[2], f.face]);
    }
    for &(i, k) in &sc.horizon {
        out.extend_from_slice(&[i as u32, k as u32]);
    }
    for &(i, k) in &sc.horizon {
        let t = &lit[i].tent[k];
        out.push(t.len() as u32);
        out.extend_from_slice(t);
    }
    for &(v, probe) in &sc.probes {
        let bits = u32::from(probe[0]) | u32::from(probe[1]) << 1 | u32::from(probe[2]) << 2;
        out.extend_from_slice(&[v[0], v[1], v[2], bits]);
    }
}

/// A step read back by [`decode`]: its plan, first new id and plane-side tests.
pub(crate) struct Decoded {
    pub plan: Planned,
    pub first_id: u32,
    pub tests: u64,
}

/// Reads the step at `words[*at..]` into `sc` (its lit faces, their tent points, the horizon and
/// the lookups), as the serial build's plan left them; moves `at` past it.
pub(crate) fn decode<S: FaceRead<Face = u32>>(words: &[u32], at: &mut usize, sc: &mut Scratch<S>) -> Decoded {
    let w = &words[*at..];
    let (n, h, probes) = (w[5] as usize, w[6] as usize, w[10] as usize);
    let plan = Planned { p: w[0], f0: [w[1], w[2], w[3]], n, h, work: WorkCounts::default(), discarded: w[7] };
    let (first_id, tests) = (w[4], u64::from(w[8]) | u64::from(w[9]) << 32);
    let mut o = HEAD;
    let mut m = 0;
    for _ in 0..n {
        push_lit::<u32>(&mut sc.lit, &mut m, [w[o], w[o + 1], w[o + 2]], w[o + 3]);
        o += 4;
    }
    sc.horizon.clear();
    for _ in 0..h {
        sc.horizon.push((w[o] as usize, w[o + 1] as usize));
        o += 2;
    }
    for &(i, k) in &sc.horizon {
        let len = w[o] as usize;
        sc.lit[i].tent[k].extend_from_slice(&w[o + 1..o + 1 + len]);
        o += 1 + len;
    }
    sc.probes.clear();
    for _ in 0..probes {
        let bits = w[o + 3];
        sc.probes.push(([w[o], w[o + 1], w[o + 2]], [bits & 1 != 0, bits & 2 != 0, bits & 4 != 0]));
        o += 4;
    }
    sc.tent.removed_with_points.clear();
    sc.tent.added_with_points.clear();
    *at += o;
    Decoded { plan, first_id, tests }
}

/// The lookups of a decoded step made again on `ver` of `s`, in the serial build's order, so
/// that they are counted as it counts them (and the store's buffers are those its tent expects).
///
/// # Errors
/// An edge with no face: [`HullError::Internal`].
pub(crate) fn look_up<S: super::FaceStore>(s: &S, ver: &S::Version, sc: &mut Scratch<S>) -> Result<(), HullError> {
    S::begin_count(&mut sc.store);
    for &(v, probe) in &sc.probes {
        s.find_across(ver, v, probe, &mut sc.store)?;
    }
    Ok(())
}
