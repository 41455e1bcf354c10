//! Where a build's triangles live, as the one build ([`super::TerrainBuild`]) asks for them: the
//! working triangulation an insertion edits ([`Tin`]), its queue of worst samples and its error
//! sum ([`Store`]), and the record of every version a finished build keeps ([`Record`]).
//!
//! Two stores: [`crate::Lean`] (flat triangle slots with their neighbours, versions committed to
//! the lean record, natively on a second thread) and [`crate::ComplexStore`] (every change made
//! on the paper's persistent complex, the operations Figure 9 counts). The insertions
//! ([`super::insert`]) are written once over [`Tin`]: each store says how the triangle across an
//! edge is found and how a split, a flip or a cavity's fan is written, never which test comes
//! next.

use crate::kernel::TinStats;
use crate::model::{Geo, Insert};

/// The working triangulation an insertion edits.
pub trait Tin {
    /// A triangle as the store names it: equal handles name the same triangle.
    type Tri: Copy + PartialEq;
    /// The corners of `t`, counter-clockwise; a triangle made by an insertion ends at the point it
    /// inserted.
    fn corners(&self, t: Self::Tri) -> [u32; 3];
    /// The triangle across edge `k` of `t` (from corner `k` to corner `k + 1`) and the index of
    /// that edge in it; `None` on the grid's border.
    fn across(&mut self, t: Self::Tri, k: usize) -> Option<(Self::Tri, usize)>;
    /// Whether `t` is still a triangle of the working triangulation with `p` at its third corner
    /// (a flip may have replaced it since it was queued).
    fn holds(&mut self, t: Self::Tri, p: u32) -> bool;
    /// `p` strictly inside `t = (a, b, c)`: the triangles `(a, b, p)`, `(b, c, p)`, `(c, a, p)`.
    fn split_triangle(&mut self, g: &Geo, st: &mut TinStats, t: Self::Tri, p: u32) -> [Self::Tri; 3];
    /// `p` on edge `k = (x, y)` of `t = (x, y, z)`: `(y, z, p)`, `(z, x, p)`, and across the edge
    /// (where it is not the border) `(x, q, p)`, `(q, y, p)`.
    fn split_edge(
        &mut self,
        g: &Geo,
        st: &mut TinStats,
        t: Self::Tri,
        k: usize,
        p: u32,
    ) -> ([Self::Tri; 2], Option<[Self::Tri; 2]>);
    /// Flips the edge `(u, v)` of `a = (u, v, p)` with `b`, the triangle across it (the edge
    /// being `b`'s edge `j`, `q` its third corner): `(u, q, p)`, `(q, v, p)`.
    fn flip(&mut self, g: &Geo, st: &mut TinStats, a: Self::Tri, b: Self::Tri, j: usize) -> [Self::Tri; 2];
    /// Replaces the triangles `lit` (a cavity) by the fan from `p` to its boundary: a triangle
    /// `(u, v, p)` for each boundary edge `(u, v)`, with the triangle across it.
    fn fill(&mut self, g: &Geo, st: &mut TinStats, p: u32, lit: &[Self::Tri], fan: &[(u32, u32, Option<Self::Tri>)]);
}

/// A store: the working triangulation with its queue and error sum, and the versions it records.
pub trait Store: Tin + Sized {
    /// What a finished build keeps of every version.
    type Record: Record;
    /// A store for a build on `geo` inserting by `insert`, which stops at max error `limit` (in
    /// the build's units).
    fn new(geo: &Geo, insert: Insert, limit: f64) -> Self;
    /// The first version's triangles (the grid's two corner triangles).
    fn begin(&mut self, g: &Geo, st: &mut TinStats, tris: [[u32; 3]; 2]);
    /// Before insertion number `now` (the version it makes).
    fn start_insert(&mut self, now: u32);
    /// After an insertion: its triangles, settled, scanned and queued as the store does it.
    fn settle(&mut self, g: &Geo, st: &mut TinStats);
    /// The worst-approximated sample and its triangle (`None`: none left above the limit).
    fn worst(&mut self) -> Option<(u32, Self::Tri)>;
    /// The working triangulation's max error.
    fn max_error(&mut self) -> f64;
    /// The working triangulation's sum of squared errors.
    fn sse(&mut self) -> f64;
    /// Triangles of the working triangulation.
    fn triangles(&self) -> usize;
    /// Makes a version of the working triangulation.
    fn commit(&mut self);
    /// The record's key comparisons so far (perhaps counted on another thread).
    fn keys_so_far(&self) -> u64;
    /// Bytes the store holds after `made` versions: its record, its working triangulation and
    /// queue, and the versions on their way to the record; `None` where the store does not
    /// measure them (then no budget stops its build).
    fn held_bytes(&self, made: usize) -> Option<u64>;
    /// The versions made, every one complete; the store's own counters added to `stats`.
    fn finish(self, stats: &mut TinStats) -> Self::Record;
}

/// Every version of a finished build, each a complete triangulation.
pub trait Record {
    /// Versions.
    fn len(&self) -> usize;
    /// Whether there is none.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Triangles of version `k`.
    fn triangles(&self, k: usize) -> usize;
    /// Key comparisons of the record up to version `k`.
    fn keys(&self, k: usize) -> u64;
    /// Each triangle of version `k` once (grid samples, counter-clockwise, any rotation).
    fn for_each_triangle(&self, k: usize, f: &mut dyn FnMut([u32; 3]));
    /// In version `k`, the third corner of the triangle on the oriented edge `(a, b)`.
    fn find_edge(&self, k: usize, a: u32, b: u32) -> Option<u32>;
    /// The vertices of version `k`, in any order.
    fn vertices(&self, k: usize) -> Vec<u32>;
    /// Bytes held by every version (0 where the store does not measure them).
    fn bytes(&self) -> usize;
    /// Bytes of the record's index nodes and association lists, apart (`(0, 0)` where the store
    /// does not measure them).
    fn bytes_apart(&self) -> (usize, usize) {
        (0, 0)
    }
    /// Whether version `k` is consistent as a complex (every triangle under its three
    /// rotations), by the store's own check: a message where it is not.
    fn check_consistent(&self, _k: usize) -> Result<(), String> {
        Ok(())
    }
}
