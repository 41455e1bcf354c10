//! The paper's second measure of Figure 6: a build's trace of complex operations, replayed alone
//! on a dictionary.
//!
//! The paper could not time its ML code against Quickhull's C directly, so it "instrumented [its]
//! code to dump out traces of all the operations on the simplicial complex" and replayed them in C
//! on balanced trees and linked lists, to set the cost of the complex beside Quickhull's whole
//! time. [`Trace::of`] records the same thing from a build on any store: per step, every edge lookup
//! the lit-face search made (in its order) and the one replacement of the lit faces by the tent.
//! [`Trace::replay`] runs exactly those operations on a [`Complex`] over any backend (the paper's
//! red-black tree, the trie, the ephemeral map), and [`Trace::replay_lean`] on the lean
//! store, each either keeping every version (full persistence) or only the newest.
//!
//! The lookups are those of the step's search (`engine::lit_faces`, phase 1): from the face
//! the light source was kept on, each lit face looks up the faces across its edges, except the
//! edge it was reached by, which is its first (`removed[j]` for `j > 0` starts with that edge).
//! `cargo test -p ptri-hull --test trace` checks that a replay on the red-black tree makes the
//! build's key comparisons exactly and ends at its hull.

use crate::{FaceStore, History, HullError};
use ptri_complex::backend::Backend;
use ptri_complex::lean::{ReplaceScratch, Store, Version};
use ptri_complex::{Complex, Simplex, Vertex};

/// One step's complex operations.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct TraceStep {
    /// The oriented edges looked up (`find_edge(a, b)`), in order.
    pub finds: Vec<[u32; 2]>,
    /// The faces the replacement removes.
    pub removed: Vec<[u32; 3]>,
    /// The faces it adds; the `i`-th gets data `first_id + i`.
    pub added: Vec<[u32; 3]>,
    /// The data (face id) of the first added face.
    pub first_id: u32,
}

/// A build's complex operations: the first tetrahedron's four faces, then each step's.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Trace {
    /// The faces of version 0 (data `0..4`).
    pub initial: Vec<[u32; 3]>,
    /// The steps, in order.
    pub steps: Vec<TraceStep>,
}

/// What a replay did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ReplayCounts {
    /// Edge lookups made.
    pub finds: u64,
    /// Lookups that found a face (all of them, on a faithful trace).
    pub found: u64,
    /// Replacements made.
    pub replaces: u64,
    /// Faces of the last version.
    pub faces: u64,
}

fn tri(v: [u32; 3]) -> Result<Simplex, HullError> {
    Simplex::from_ids(v).map_err(|e| HullError::Internal(e.to_string()))
}

/// The first tetrahedron's faces as the build added them, in order and rotation (the order the
/// dictionary's first keys went in): `[a, b, c], [a, d, b], [b, d, c], [c, d, a]`, face `k` having
/// data `k`, so `a` is the vertex not on face 2, `b` not on 3, `c` not on 1, `d` not on 0.
fn first_tetrahedron<S: FaceStore>(h: &History<S>) -> Result<Vec<[u32; 3]>, HullError> {
    let snap = h.snapshot(0)?;
    let mut faces = [[u32::MAX; 3]; 4];
    snap.for_each_face(&mut |v, id| {
        if let Some(f) = faces.get_mut(id as usize) {
            *f = v;
        }
    });
    let all: Vec<u32> = {
        let mut v: Vec<u32> = faces.iter().flatten().copied().collect();
        v.sort_unstable();
        v.dedup();
        v
    };
    let off = |k: usize| all.iter().copied().find(|x| !faces[k].contains(x));
    match (off(2), off(3), off(1), off(0)) {
        (Some(a), Some(b), Some(c), Some(d)) if all.len() == 4 => Ok(vec![[a, b, c], [a, d, b], [b, d, c], [c, d, a]]),
        _ => Err(HullError::Internal(format!("version 0 is not a tetrahedron: {faces:?}"))),
    }
}

impl Trace {
    /// The trace of a build's history on any store (its own steps and any shared past), in the
    /// build's internal vertex ids (those its dictionary was keyed by).
    ///
    /// # Errors
    /// Only an internal inconsistency of the history.
    pub fn of<S: FaceStore>(h: &History<S>) -> Result<Trace, HullError> {
        let initial = first_tetrahedron(h)?;
        let mut steps = Vec::with_capacity(h.len().saturating_sub(1));
        for s in 1..h.len() {
            let r = h.internal_record(s)?;
            let mut finds = Vec::with_capacity(2 * r.removed.len() + 1);
            for (j, f) in r.removed.iter().enumerate() {
                for k in usize::from(j > 0)..3 {
                    finds.push([f[(k + 1) % 3], f[k]]);
                }
            }
            steps.push(TraceStep {
                finds,
                removed: r.removed.clone(),
                added: r.added.clone(),
                first_id: r.first_face_id,
            });
        }
        Ok(Trace { initial, steps })
    }

    /// Edge lookups and replacements in the trace.
    #[must_use]
    pub fn ops(&self) -> (u64, u64) {
        (self.steps.iter().map(|s| s.finds.len() as u64).sum(), self.steps.len() as u64)
    }

    /// Replays the trace on a [`Complex`] over backend `B`: each step's lookups, then its
    /// replacement. With `keep`, every version is kept to the end (a full history: each change
    /// copies what a kept version shares); without, each version is dropped once the next is
    /// made (the backend may then change its nodes in place).
    ///
    /// # Errors
    /// A trace that does not fit the complex (a removed face absent, an added one present).
    pub fn replay<B: Backend>(&self, keep: bool) -> Result<(Complex<u32, B>, ReplayCounts), HullError> {
        let err = |e: ptri_complex::ComplexError| HullError::Internal(e.to_string());
        let mut c: Complex<u32, B> = Complex::empty();
        for (i, &f) in self.initial.iter().enumerate() {
            c.add_mut(&tri(f)?, i as u32).map_err(err)?;
        }
        let mut kept = Vec::with_capacity(if keep { self.steps.len() } else { 0 });
        let mut n = ReplayCounts::default();
        let mut rem = Vec::new();
        for s in &self.steps {
            for &[a, b] in &s.finds {
                n.finds += 1;
                n.found +=
                    u64::from(std::hint::black_box(c.find_edge(Vertex::from_id(a), Vertex::from_id(b))).is_some());
            }
            rem.clear();
            for &f in &s.removed {
                rem.push(tri(f)?);
            }
            let mut add = Vec::with_capacity(s.added.len());
            for (&f, id) in s.added.iter().zip(s.first_id..) {
                add.push((tri(f)?, id));
            }
            if keep {
                kept.push(c.clone());
            }
            c.replace_mut(&rem, add).map_err(err)?;
            n.replaces += 1;
        }
        n.faces = c.len() as u64;
        drop(std::hint::black_box(kept));
        Ok((c, n))
    }

    /// Replays the trace on the fast engine's store (a radix trie of list runs in arenas). With
    /// `keep`, every version is frozen when the next is begun, so each change copies its path and
    /// lists; without, the working version changes its own nodes in place.
    #[must_use]
    pub fn replay_lean(&self, keep: bool) -> (Store, Version, ReplayCounts) {
        let mut store = Store::new();
        let mut v = Version::empty();
        for (i, &f) in self.initial.iter().enumerate() {
            store.add_triangle(&mut v, f, i as u32);
        }
        let mut kept = Vec::with_capacity(if keep { self.steps.len() } else { 0 });
        let mut scratch = ReplaceScratch::default();
        let mut n = ReplayCounts::default();
        let mut add = Vec::new();
        for s in &self.steps {
            for &[a, b] in &s.finds {
                n.finds += 1;
                n.found += u64::from(std::hint::black_box(store.find_edge(&v, a, b)).is_some());
            }
            add.clear();
            add.extend(s.added.iter().copied().zip(s.first_id..));
            if keep {
                store.freeze();
                kept.push(v);
            }
            store.replace(&mut v, &s.removed, &add, &mut scratch);
            n.replaces += 1;
        }
        n.faces = v.triangles() as u64;
        drop(std::hint::black_box(kept));
        (store, v, n)
    }
}
