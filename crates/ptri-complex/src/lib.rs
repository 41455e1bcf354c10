//! # ptri-complex
//!
//! A purely functional (persistent) oriented pure simplicial complex, after G. E. Blelloch,
//! H. Burch, K. Crary, R. Harper, G. L. Miller and N. J. Walkington, *Persistent Triangulations*,
//! Journal of Functional Programming 11(5), 2001: the signatures `VERTEX`, `SIMPLEX` and `SIMPCOMP`
//! of its Figures 1–3.
//!
//! ## Features
//! - [`Vertex`] ids and a [`Vertices`] table of locations (`new(point)`, `loc`); the complex itself
//!   never reads a coordinate.
//! - [`Simplex`]: oriented simplices of dimension 0 to 3 with `dim`, `vertices` (apex first),
//!   `simplex`, `down`, `join`, `orders`, `faces`, `flip`, `compare`.
//! - [`Complex`]: a 2-dimensional complex with data per triangle; every operation returns a new
//!   version and leaves the old one intact; `clone` is O(1); `Send + Sync`.
//! - Four interchangeable [`backend`]s for the vertex map: the paper's red-black tree, a B+tree,
//!   a radix trie, and an ephemeral baseline for measuring what persistence costs.
//! - Per-thread [`counters`] of dictionary operations and key comparisons, as the paper counts them.
//! - Typed errors ([`ComplexError`]); no operation panics on bad input.

#![forbid(unsafe_code)]

pub mod backend;
mod complex;
pub mod counters;
pub mod lean;
pub mod ncomplex;
mod simplex;
mod vertex;

pub use complex::Complex;
pub use ptri_geom::OptionError;
pub use simplex::{ComplexError, MAX_DIM, Simplex};
pub use vertex::{Vertex, Vertices};

/// The README's Rust example, compiled and run as a doc test (from the README itself, so the two
/// cannot drift).
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;
