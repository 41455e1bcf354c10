//! The paper's store: the generic persistent complex of `ptri-complex` ([`Complex`] over any
//! vertex-map backend: red-black tree, B+tree, trie, ephemeral), each face's data its id and
//! pending points ([`FaceData`]), every test exact. Each version is a whole complex (its nodes
//! shared by reference counts), so the store itself holds nothing.
//!
//! Its part of a step is the paper's: one `find_edge` per edge the search crosses and one
//! `replace` of the lit faces by the tent. Its counters are the complex's own (dictionary
//! operations and key comparisons of the backend chosen): what `ptri experiments` reports.
//!
//! [`Complex`]: ptri_complex::Complex

use super::store::{Across, FaceRead, FaceStore, Put};
use super::{Lit, Tent};
use crate::kernel::Exact;
use crate::setup::{FaceData, tri};
use crate::{HullComplex, HullError};
use ptri_complex::backend::Backend;
use ptri_complex::counters::{self, Counts};
use ptri_complex::{Simplex, Vertex};
use std::borrow::Cow;
use std::marker::PhantomData;
use std::sync::Arc;

/// The complex store on backend `B`.
pub struct ComplexStore<B: Backend> {
    backend: PhantomData<fn() -> B>,
}

impl<B: Backend> Default for ComplexStore<B> {
    fn default() -> Self {
        ComplexStore { backend: PhantomData }
    }
}

impl<B: Backend> Clone for ComplexStore<B> {
    fn clone(&self) -> Self {
        ComplexStore::default()
    }
}

/// The complex's counters when the count began.
#[derive(Default)]
pub struct ComplexScratch {
    from: Counts,
    /// Counts carried from the thread that planned the step ([`FaceStore::detach_count`]).
    carried: Counts,
}

fn internal(e: impl std::fmt::Display) -> HullError {
    HullError::Internal(e.to_string())
}

impl<B: Backend> FaceRead for ComplexStore<B> {
    type Version = HullComplex<B>;
    type Face = FaceData;
    type Kernel = Exact;
    type Scratch = ComplexScratch;

    fn face_id(face: &FaceData) -> u32 {
        face.id
    }

    fn points<'a>(&'a self, face: &'a FaceData) -> &'a [u32] {
        face.points()
    }

    fn find_across(
        &self,
        ver: &HullComplex<B>,
        v: [u32; 3],
        probe: [bool; 3],
        _: &mut ComplexScratch,
    ) -> Result<Across<FaceData>, HullError> {
        let mut found = [None, None, None];
        for k in 0..3 {
            if probe[k] {
                let (a, b) = (v[k], v[(k + 1) % 3]);
                found[k] = Some(
                    self.find_edge(ver, b, a)
                        .ok_or_else(|| HullError::Internal(format!("edge ({b}, {a}) has no face")))?,
                );
            }
        }
        Ok(found)
    }

    fn begin_count(sc: &mut ComplexScratch) {
        sc.from = counters::read();
    }
}

impl<B: Backend> FaceStore for ComplexStore<B> {
    type Backend = B;

    fn empty_version() -> HullComplex<B> {
        HullComplex::empty()
    }

    fn find_edge(&self, v: &HullComplex<B>, a: u32, b: u32) -> Option<(u32, FaceData)> {
        v.find_edge(Vertex::from_id(a), Vertex::from_id(b)).map(|(w, d)| (w.id(), d.clone()))
    }

    /// One complex operation: `replace` of the lit faces by the tent, in horizon order.
    fn raise_tent(
        &mut self,
        ver: &mut HullComplex<B>,
        lit: &[Lit<FaceData>],
        horizon: &[(usize, usize)],
        p: u32,
        first_id: u32,
        out: &mut Tent<FaceData>,
        _: &mut ComplexScratch,
    ) -> Result<(), HullError> {
        out.removed_with_points.extend(lit.iter().filter(|f| f.face.points.is_some()).map(|f| f.face.id));
        let mut tent = Vec::with_capacity(horizon.len());
        for (id, &(i, k)) in (first_id..).zip(horizon) {
            let (a, b) = (lit[i].v[k], lit[i].v[(k + 1) % 3]);
            let pts = &lit[i].tent[k];
            let face = [a, b, p];
            let data = FaceData { id, points: (!pts.is_empty()).then(|| Arc::from(pts.as_slice())) };
            if data.points.is_some() {
                out.added_with_points.push((face, data.clone()));
            }
            tent.push((tri(face), data));
        }
        let rem: Vec<Simplex> = lit.iter().map(|f| tri(f.v)).collect();
        ver.replace_mut(&rem, tent).map_err(internal)?;
        Ok(())
    }

    fn put_face(
        &mut self,
        ver: &mut HullComplex<B>,
        (f, id, pts): ([u32; 3], u32, &[u32]),
        how: Put,
        _: &mut ComplexScratch,
    ) -> Result<(), HullError> {
        let data = FaceData { id, points: (!pts.is_empty()).then(|| Arc::from(pts)) };
        match how {
            Put::New => ver.add_mut(&tri(f), data),
            Put::Renumber => ver.update_mut(&tri(f), data),
        }
        .map_err(internal)
    }

    fn detach_count(sc: &mut ComplexScratch) {
        sc.carried = counters::read() - sc.from;
        counters::set(sc.from);
    }

    fn attach_count(sc: &mut ComplexScratch) {
        sc.from = counters::read() - sc.carried;
    }

    fn counted(sc: &ComplexScratch) -> (u64, u64) {
        let c = counters::read() - sc.from;
        (c.dict_ops, c.key_comparisons)
    }

    fn for_each_face(&self, v: &HullComplex<B>, f: &mut dyn FnMut([u32; 3], &FaceData)) {
        for (s, d) in v.triangles_with_data() {
            let x = s.vertices();
            f([x[0].id(), x[1].id(), x[2].id()], d);
        }
    }

    fn face_count(v: &HullComplex<B>) -> usize {
        v.len()
    }

    fn vertex_count(v: &HullComplex<B>) -> usize {
        v.vertex_count()
    }

    fn vertex_ids(&self, v: &HullComplex<B>) -> Vec<u32> {
        v.vertices().into_iter().map(Vertex::id).collect()
    }

    fn is_vertex(&self, v: &HullComplex<B>, i: u32) -> bool {
        v.grep(0, &Simplex::vertex(Vertex::from_id(i))).is_ok_and(|t| !t.is_empty())
    }

    fn first_face(&self, v: &HullComplex<B>) -> Option<[u32; 3]> {
        let t = v.simplices(2).ok()?;
        let x = t.first()?.vertices();
        Some([x[0].id(), x[1].id(), x[2].id()])
    }

    fn same_version(a: &HullComplex<B>, b: &HullComplex<B>) -> bool {
        a.ptr_eq(b)
    }

    fn as_complex<'a>(&'a self, v: &'a HullComplex<B>) -> Cow<'a, HullComplex<B>> {
        Cow::Borrowed(v)
    }

    fn fork(&self) -> Self {
        ComplexStore::default()
    }

    fn freeze(&mut self) {}

    fn bytes(&self) -> usize {
        0
    }
}
