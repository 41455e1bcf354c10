//! The bulldozer on the paper's generic complex: [`crate::History`] and its companions on
//! [`ComplexStore`] (the persistent [`Complex`] over any vertex-map backend: red-black tree,
//! B+tree, trie, ephemeral), every test exact.
//!
//! Not a second engine: the same step, history, forks and snapshots as the fast one, on another
//! [`FaceStore`](crate::FaceStore). This is the store `ptri experiments` counts (its dictionary
//! operations and key comparisons are those of the complex the paper defines, on the backend
//! chosen) and the one the lean store is checked against: the same seed gives the same steps,
//! faces, ids and pending lists on both.
//!
//! [`Complex`]: ptri_complex::Complex

use crate::{BuildOptions, HullError, Point};
use ptri_complex::backend::{Backend, Trie};
use std::sync::Arc;

pub use crate::engine::complex::ComplexStore;

/// A history on the complex over backend `B`.
pub type History<B = Trie> = crate::History<ComplexStore<B>>;
/// A version on the complex over backend `B`.
pub type Snapshot<B = Trie> = crate::Snapshot<ComplexStore<B>>;
/// A build in progress on the complex over backend `B`.
pub type Construction<B = Trie> = crate::Construction<ComplexStore<B>>;
/// A built hull on the complex over backend `B`.
pub type Hull<B = Trie> = crate::Hull<ComplexStore<B>>;
/// A set-up build on the complex over backend `B`.
pub type Started<B = Trie> = crate::Started<ComplexStore<B>>;

/// [`crate::build`] on the complex over backend `B`.
///
/// # Errors
/// As [`crate::build`].
pub fn build<B: Backend>(points: impl Into<Arc<[Point]>>, opts: &BuildOptions) -> Result<Hull<B>, HullError> {
    crate::build_on::<ComplexStore<B>>(points, opts)
}

/// [`crate::start_build`] on the complex over backend `B`.
///
/// # Errors
/// As [`crate::build`].
pub fn start_build<B: Backend>(points: impl Into<Arc<[Point]>>, opts: &BuildOptions) -> Result<Started<B>, HullError> {
    crate::start_build_on::<ComplexStore<B>>(points, opts)
}

impl<B: Backend> crate::Snapshot<ComplexStore<B>> {
    /// The complex (faces with their pending points). Its vertex ids and point lists use the
    /// build's internal numbering; [`faces`](Self::faces), [`vertices`](Self::vertices) and the
    /// other accessors give input indices.
    #[must_use]
    pub fn complex(&self) -> &crate::HullComplex<B> {
        self.version()
    }
}
