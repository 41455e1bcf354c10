//! # ptri-terrain
//!
//! Terrain models by Garland–Heckbert greedy insertion (M. Garland and P. Heckbert, *Fast
//! Polygonal Approximation of Terrains and Height Fields*, 1995) on the persistent complex of
//! `ptri-complex`, as in G. E. Blelloch et al., *Persistent Triangulations* (JFP 2001), Section 5:
//! every insertion is a version, so every resolution is available at once.
//!
//! ## Features
//! - Readers: ESRI ASCII grids, 8/16-bit grayscale PNG, Mapbox Terrain-RGB, Terrarium ([`grid`]).
//! - [`Terrain`]: the greedy insertion (written once over where its triangles live: the lean
//!   store [`Lean`] by default, the paper's complex [`ComplexStore`]) into a Delaunay triangulation kept by exact flips (`robust`
//!   `orient2d` and `incircle`), with per-version point count, triangle count, max error and RMSE;
//!   `at_points` in O(1) and `at_error` in O(log n).
//! - [`spade_baseline`]: the same algorithm on spade's ephemeral `DelaunayTriangulation`.
//! - [`verify`]: exact checks (Delaunay property, error bound).
//! - [`export`]: OBJ, binary STL, PLY and glTF binary, with skirts, a base and z exaggeration.

#![deny(unsafe_code)]

pub mod build;
mod complex;
pub mod export;
pub mod grid;
pub mod kernel;
mod model;
pub mod spade_baseline;
pub mod verify;

pub use build::lean::{Lean, LeanVersions, record_apart};
#[cfg(feature = "pool")]
pub use build::lean::{Spawner, set_record_spawner};
pub use build::{OverBudget, Terrain, TerrainBuild};
pub use complex::{ComplexStore, ComplexVersions, Face};
pub use export::MeshFormat;
pub use grid::{Grid, GridError, PngEncoding, read_asc, read_dem, read_png};
pub use model::{Insert, Level, Limits, Mesh, Method, Summary, TinStats, TriInfo};

/// The build on the paper's persistent complex: the one [`Terrain`] and [`TerrainBuild`] on the
/// store [`ComplexStore`], every triangle change made on `Complex<TriInfo, B>`, the operations
/// Figure 9 counts. Same meshes as the default (lean) store, slower.
pub mod reference {
    pub use crate::{Insert, Method};
    use ptri_complex::backend::Trie;
    /// [`crate::Terrain`] on the paper's complex.
    pub type Terrain<B = Trie> = crate::Terrain<crate::ComplexStore<B>>;
    /// [`crate::TerrainBuild`] on the paper's complex.
    pub type TerrainBuild<B = Trie> = crate::TerrainBuild<crate::ComplexStore<B>>;
}
