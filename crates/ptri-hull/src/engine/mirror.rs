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
use super::{Planned, Scratch, Tent, push_lit};
use crate::HullError;
use crate::kernel::Filtered;
use crate::setup::WorkCounts;

/// The current surface of a build: per vertex its list of `(second, third, face id)`, per face
/// id its pending points.
#[derive(Default)]
pub(crate) struct Mirror {
    lists: Vec<Vec<[u32; 3]>>,
    points: Vec<Vec<u32>>,
}

impl Mirror {
    /// The surface of `faces` (each face once: its vertices, id and points), on `n` points.
    pub(crate) fn new(n: usize, faces: &mut dyn FnMut(&mut dyn FnMut([u32; 3], u32, &[u32]))) -> Mirror {
        let mut m = Mirror { lists: vec![Vec::new(); n], points: Vec::new() };
        faces(&mut |[a, b, c], id, pts| {
            m.add([a, b, c], id);
            m.set_points(id, pts);
        });
        m
    }

    fn list(&mut self, x: u32) -> &mut Vec<[u32; 3]> {
        let x = x as usize;
        if x >= self.lists.len() {
            self.lists.resize(x + 1, Vec::new());
        }
        &mut self.lists[x]
    }

    fn add(&mut self, [a, b, c]: [u32; 3], id: u32) {
        for (x, y, z) in [(a, b, c), (b, c, a), (c, a, b)] {
            self.list(x).push([y, z, id]);
        }
    }

    fn set_points(&mut self, id: u32, pts: &[u32]) {
        let i = id as usize;
        if i >= self.points.len() {
            self.points.resize(i + 1, Vec::new());
        }
        self.points[i].clear();
        self.points[i].extend_from_slice(pts);
    }

    /// Replaces the planned step's lit faces by its tent (faces numbered from `first_id`), as
    /// the lean store does; notes in `out` the removed faces that had points and the added ones
    /// that have points, in the store's order.
    ///
    /// # Errors
    /// A lit face not in the surface: [`HullError::Internal`].
    pub(crate) fn raise(&mut self, sc: &Scratch<Mirror>, plan: &Planned, first_id: u32, out: &mut Tent<u32>) -> Result<(), HullError> {
        let lit = &sc.lit[..plan.n];
        for f in lit {
            let [a, b, c] = f.v;
            for (x, y, z) in [(a, b, c), (b, c, a), (c, a, b)] {
                let l = self.list(x);
                let at = l
                    .iter()
                    .position(|e| e[0] == y && e[1] == z)
                    .ok_or_else(|| HullError::Internal(format!("face ({x}, {y}, {z}) is not in the hull")))?;
                l.swap_remove(at);
            }
            if let Some(pts) = self.points.get_mut(f.face as usize)
                && !pts.is_empty()
            {
                out.removed_with_points(f.face);
                *pts = Vec::new();
            }
        }
        for (t, &(i, k)) in sc.horizon.iter().enumerate() {
            let (a, b) = (lit[i].v[k], lit[i].v[(k + 1) % 3]);
            let id = first_id + t as u32;
            self.add([a, b, plan.p], id);
            let tl = &lit[i].tent[k];
            self.set_points(id, tl);
            if !tl.is_empty() {
                out.added_with_points([a, b, plan.p], id);
            }
        }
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
        self.points.get(*face as usize).map_or(&[], Vec::as_slice)
    }

    #[inline(always)]
    fn find_across(&self, (): &(), v: [u32; 3], probe: [bool; 3], (): &mut ()) -> Result<Across<u32>, HullError> {
        let mut found = [None; 3];
        for k in 0..3 {
            if probe[k] {
                let (a, b) = (v[k], v[(k + 1) % 3]);
                let e = self
                    .lists
                    .get(b as usize)
                    .and_then(|l| l.iter().find(|e| e[0] == a))
                    .ok_or_else(|| HullError::Internal(format!("edge ({b}, {a}) has no face")))?;
                found[k] = Some((e[1], e[2]));
            }
        }
        Ok(found)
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
    let plan = Planned {
        p: w[0],
        f0: [w[1], w[2], w[3]],
        n,
        h,
        work: WorkCounts::default(),
        discarded: w[7],
    };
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
