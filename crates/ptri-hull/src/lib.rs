//! # ptri-hull
//!
//! The bulldozer 3D convex hull of G. E. Blelloch, H. Burch, K. Crary, R. Harper, G. L. Miller and
//! N. J. Walkington, *Persistent Triangulations* (J. Functional Programming 11(5), 2001), Section 3,
//! on the persistent complex of `ptri-complex`, with every step kept as an immutable version.
//!
//! ## Features
//! - Exact on every input: plane-side tests are Shewchuk's adaptive predicates (`robust`), ties
//!   are broken by a symbolic perturbation (see [`kernel`]); no general-position assumption. The
//!   result's vertices are exactly the extreme points.
//! - Lower-dimensional inputs give a typed [`Degenerate`] result (point, segment, polygon).
//! - A [`History`] of versions with O(1) access, forks into futures, unions, parallel futures.
//! - Counters of plane-side tests, floating-point operations, dictionary operations, key
//!   comparisons, faces visited and points discarded ([`HullStats`]).
//! - The paper's five point distributions ([`Distribution`]), bit-for-bit reproducible.
//!
//! ```
//! use ptri_hull::{build, BuildOptions, Distribution, Hull};
//! # fn main() -> Result<(), ptri_hull::HullError> {
//! let pts = Distribution::OnSphere.points(1000, 1);
//! let Hull::Polytope(h) = build(pts, &BuildOptions::default())? else { unreachable!() };
//! let last = h.last();
//! assert_eq!(last.vertex_count(), 1000);           // every point of a sphere is extreme
//! assert_eq!(last.face_count(), 2 * 1000 - 4);     // Euler: F = 2V - 4
//! assert_eq!(h.snapshot(10)?.step(), 10);           // time travel
//! # Ok(()) }
//! ```

#![forbid(unsafe_code)]

pub mod dist;
mod engine;
mod error;
pub mod export;
mod history;
pub mod input;
pub mod kernel;
mod options;
pub mod reference;
mod setup;
pub mod trace;
pub mod verify;

pub use dist::Distribution;
pub use engine::complex::ComplexStore;
pub use engine::lean::{Lean, LeanScratch};
pub use engine::store::{Across, ChangedFaces, FaceStore, Put};
pub use engine::{Lit, Tent};
pub use error::HullError;
pub use history::{
    Construction, Cursor, History, Hull, LOOK_EVERY, Patch, Snapshot, Started, StepSummary, Watch, build, build_on,
    start_build, start_build_on,
};
pub use kernel::Point;
pub use options::{BuildOptions, Diff, Edit, HullStats, Light, PointState, Retention, StepCounters, canon, priority};
pub use setup::{Degenerate, FaceData, HullComplex, StepRecord, WorkCounts};
