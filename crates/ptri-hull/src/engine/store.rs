//! Where a hull's faces live: the one trait the step, the history, its forks and its snapshots
//! are written over.
//!
//! Two stores implement it: [`Lean`](crate::Lean), the fast engine's record (12-byte entries in
//! shared arenas, point lists outside the complex, the filtered kernel), and
//! [`ComplexStore`](crate::ComplexStore), the paper's generic complex on any vertex-map backend
//! (each face's data its id and pending points, the exact kernel), whose dictionary operations
//! and key comparisons are those `ptri experiments` counts. The same seed gives the same steps,
//! faces, ids and pending lists on both: they share every choice, since they share the code that
//! makes it.

use super::{Lit, Tent};
use crate::kernel::Kernel;
use crate::{HullComplex, HullError};
use ptri_complex::backend::Backend;
use std::borrow::Cow;

/// The faces that differ between two versions (internal ids; a face whose data changed is in
/// both lists).
pub struct ChangedFaces {
    /// Faces of the first version only.
    pub removed: Vec<[u32; 3]>,
    /// Faces of the second version only.
    pub added: Vec<[u32; 3]>,
}

/// The faces across a face's three edges (those looked up): each one's third vertex and handle.
pub type Across<F> = [Option<(u32, F)>; 3];

/// How [`FaceStore::put_face`] writes a face.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Put {
    /// A face not yet in the surface.
    New,
    /// A face of the surface, given a new id and point list.
    Renumber,
}

/// What a step reads of the faces while it plans: the faces across a lit face's edges and a
/// face's pending points. A [`FaceStore`] is one; so is the working mirror of a build whose
/// store is written on another thread (`engine::mirror`), which holds only the current surface.
pub trait FaceRead: Send + Sync + 'static {
    /// One version of the surface.
    type Version: Clone + Send + Sync + 'static;
    /// A face's handle as found by [`FaceStore::find_edge`]: its id, and its points.
    type Face: Clone + Send + Sync + 'static;
    /// The plane test of a step on this store.
    type Kernel: Kernel;
    /// Buffers of the store's part of a step, reused from step to step, and its counters.
    type Scratch: Default + Send;

    /// The id of a face.
    fn face_id(face: &Self::Face) -> u32;
    /// The pending points of a face (internal indices).
    fn points<'a>(&'a self, face: &'a Self::Face) -> &'a [u32];
    /// [`FaceStore::find_edge`] on the edges `(v[k + 1], v[k])` of a face for which
    /// `probe[k]`, counted in `scratch` (the step's lookups, made together).
    ///
    /// # Errors
    /// An edge with no face: [`HullError::Internal`].
    fn find_across(
        &self,
        ver: &Self::Version,
        v: [u32; 3],
        probe: [bool; 3],
        scratch: &mut Self::Scratch,
    ) -> Result<Across<Self::Face>, HullError>;
    /// [`find_across`](Self::find_across) for the face `face` whose vertices are `v` (the step's
    /// search knows it): a store that keeps each face's neighbours reads them there.
    ///
    /// # Errors
    /// An edge with no face: [`HullError::Internal`].
    #[inline(always)]
    fn find_across_face(
        &self,
        ver: &Self::Version,
        _face: &Self::Face,
        v: [u32; 3],
        probe: [bool; 3],
        scratch: &mut Self::Scratch,
    ) -> Result<Across<Self::Face>, HullError> {
        self.find_across(ver, v, probe, scratch)
    }
    /// A hint that `face`'s neighbours will be looked up soon (a store that keeps them per face
    /// starts loading them). None by default.
    #[inline(always)]
    fn soon(&self, _face: &Self::Face) {}
    /// Starts counting a step's (or a set-up's) dictionary work.
    fn begin_count(scratch: &mut Self::Scratch);
}

/// What a step, a history and a fork need of the faces: the face across an edge, a face's
/// pending points, the lit faces replaced by the tent, and the store's own counters.
///
/// A `Version` is a complete, immutable surface: cloning it is O(1) and it stays valid while
/// the store (or a fork of it) lives; a store is shared by every version it holds.
pub trait FaceStore: FaceRead + Default + Sized {
    /// The backend of [`as_complex`](Self::as_complex).
    type Backend: Backend;

    /// The empty surface.
    fn empty_version() -> Self::Version;
    /// The face on the oriented edge `(a, b)`: its third vertex and handle.
    fn find_edge(&self, v: &Self::Version, a: u32, b: u32) -> Option<(u32, Self::Face)>;
    /// Replaces the lit faces `lit` by the tent over the horizon edges `horizon` (lit face,
    /// edge) with apex `p`, the `t`-th tent face getting id `first_id + t` and the points
    /// `lit[i].tent[k]`; notes in `out` the removed faces that had points and the added faces
    /// that have points.
    ///
    /// # Errors
    /// A face not in the surface: [`HullError::Internal`].
    #[allow(clippy::too_many_arguments)]
    fn raise_tent(
        &mut self,
        ver: &mut Self::Version,
        lit: &[Lit<Self::Face>],
        horizon: &[(usize, usize)],
        p: u32,
        first_id: u32,
        out: &mut Tent<Self::Face>,
        scratch: &mut Self::Scratch,
    ) -> Result<(), HullError>;
    /// Writes face `f` with id `id` and points `pts`: a new face ([`Put::New`], the first
    /// tetrahedron) or a face of the surface given a new id and list ([`Put::Renumber`], an edit
    /// at a fork).
    ///
    /// # Errors
    /// A new face already there, or a renumbered one not there: [`HullError::Internal`].
    fn put_face(
        &mut self,
        ver: &mut Self::Version,
        face: ([u32; 3], u32, &[u32]),
        how: Put,
        scratch: &mut Self::Scratch,
    ) -> Result<(), HullError>;
    /// A step planned on one thread and committed on another: its counts so far carried in the
    /// scratch, off the planning thread ([`attach_count`](Self::attach_count) on the other).
    fn detach_count(_scratch: &mut Self::Scratch) {}
    /// Goes on counting, on this thread, a step whose count was detached.
    fn attach_count(_scratch: &mut Self::Scratch) {}
    /// Brings the counts and buffers of a step planned on an earlier version (in `scratch`) to
    /// `ver`, where the lists of the vertices `changed` since were rewritten, if the store can;
    /// false: its lookups are counted again ([`find_across`](Self::find_across) once more). No
    /// by default.
    fn recount_changed(&self, _ver: &Self::Version, _scratch: &mut Self::Scratch, _changed: &super::Stamps) -> bool {
        false
    }
    /// The dictionary operations and key comparisons since [`begin_count`](Self::begin_count).
    fn counted(scratch: &Self::Scratch) -> (u64, u64);

    /// Calls `f(face, handle)` for every face (smallest vertex first), in map order: the order
    /// the random choices index.
    fn for_each_face(&self, v: &Self::Version, f: &mut dyn FnMut([u32; 3], &Self::Face));
    /// The number of faces.
    fn face_count(v: &Self::Version) -> usize;
    /// The number of vertices.
    fn vertex_count(v: &Self::Version) -> usize;
    /// The vertices (internal ids).
    fn vertex_ids(&self, v: &Self::Version) -> Vec<u32>;
    /// Whether `i` is a vertex of the surface.
    fn is_vertex(&self, v: &Self::Version, i: u32) -> bool;
    /// A face of the surface (a walk's start).
    fn first_face(&self, v: &Self::Version) -> Option<[u32; 3]>;
    /// Face `f`'s place in the map order, where the store can tell it without a scan.
    fn map_position(&self, _v: &Self::Version, _f: [u32; 3]) -> Option<u64> {
        None
    }
    /// Whether two versions are the very same stored version.
    fn same_version(a: &Self::Version, b: &Self::Version) -> bool;
    /// The version as the paper's complex (for the verifier).
    fn as_complex<'a>(&'a self, v: &'a Self::Version) -> Cow<'a, HullComplex<Self::Backend>>;

    /// The faces that differ between versions `a` and `b`, both readable through this store,
    /// where it can tell without replaying a step (`None`: the history reads them from its step
    /// records).
    fn changed_faces(&self, _a: &Self::Version, _b: &Self::Version) -> Option<ChangedFaces> {
        None
    }
    /// How much the store has written so far (of two snapshots of one store, the later one's
    /// reads both).
    fn written(&self) -> usize {
        0
    }

    /// A store for a fork: it shares what this one holds and writes its own.
    #[must_use]
    fn fork(&self) -> Self;
    /// Everything made so far belongs to kept versions from now on.
    fn freeze(&mut self);
    /// Bytes held by the store's arenas (0 where versions own their nodes, as the complex's do).
    fn bytes(&self) -> usize;
}
