//! # ptri-terrain
//!
//! Terrain models by Garland–Heckbert greedy insertion (M. Garland and P. Heckbert, *Fast
//! Polygonal Approximation of Terrains and Height Fields*, 1995) on the persistent complex of
//! `ptri-complex`, as in G. E. Blelloch et al., *Persistent Triangulations* (JFP 2001), Section 5:
//! every insertion is a version, so every resolution is available at once.
//!
//! ## Features
//! - Readers: ESRI ASCII grids, 8/16-bit grayscale PNG, Mapbox Terrain-RGB, Terrarium ([`grid`]).
//! - [`Terrain`]: the greedy insertion into a Delaunay triangulation kept by exact flips (`robust`
//!   `orient2d` and `incircle`), with per-version point count, triangle count, max error and RMSE;
//!   `at_points` in O(1) and `at_error` in O(log n).
//! - [`spade_baseline`]: the same algorithm on spade's ephemeral `DelaunayTriangulation`.
//! - [`verify`]: exact checks (Delaunay property, error bound).
//! - [`export`]: OBJ, binary STL, PLY and glTF binary, with skirts, a base and z exaggeration.

#![deny(unsafe_code)]

pub mod export;
mod fast;
pub mod grid;
pub mod kernel;
pub mod spade_baseline;
mod tin;
pub mod verify;

pub use export::MeshFormat;
pub use fast::{OverBudget, Terrain, TerrainBuild};
pub use grid::{Grid, GridError, PngEncoding, read_asc, read_dem, read_png};
pub use tin::{Insert, Level, Limits, Mesh, Method, Summary, TinStats, TriInfo};

/// The reference build: greedy insertion with every triangle change made on the paper's
/// persistent complex (`Complex<TriInfo, B>`), the operations Figure 9 counts. Same meshes as
/// [`Terrain`], slower.
pub mod reference {
    pub use crate::tin::{Insert, Method, Terrain, TerrainBuild};
}
