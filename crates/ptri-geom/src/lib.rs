//! # ptri-geom
//!
//! The small geometry base the hull, the Delaunay triangulation and the terrain share, so that
//! `ptri-complex` holds topology only:
//!
//! - [`exact`]: `orient2d`, `orient3d` and `incircle`, exact in sign on every finite double
//!   (Shewchuk's adaptive predicates where their expansions stay exact, big integers beyond).
//! - [`pow2`]: exact power-of-two scaling (no bit lost, no sign changed).
//! - [`coords`]: the one check of a point set's coordinates (finite, how many, their range).
//! - [`morton`]: Z-order bit spreading in two and three dimensions, and a point set's Morton order.
//! - [`SplitMix64`]: the seeded generator behind every random choice.
//! - [`apart`]: work handed batch by batch to a thread apart (a second core, or a host's pool).
//! - [`clock`]: a wall clock where the platform has one (0 in WASM, where JavaScript times).
//! - [`Retention`]: which versions a history keeps, and its one grammar.
//! - [`file`]: the container of saved histories (header, checksum, checked reads).
//! - [`OptionError`]: the one error of every option of every crate.

#![forbid(unsafe_code)]

pub mod apart;
pub mod clock;
pub mod coords;
pub mod exact;
pub mod file;
pub mod morton;
mod options;
pub mod pow2;
mod retention;
mod rng;

pub use coords::CoordError;

/// The message of a build stopped at its memory budget after `steps` steps, holding `held` bytes
/// of `limit`, the points still pending needing about `need` more: the hull's and the Delaunay
/// triangulation's (the terrain counts versions, and says so in its own words).
#[must_use]
pub fn budget_message(steps: usize, held: u64, limit: u64, need: u64) -> String {
    format!(
        "out of memory budget: the build stopped after {steps} steps holding {held} bytes (budget {limit}); the \
         points still pending need about {need} bytes more at this rate. Keep fewer versions (history 'every:16' or \
         'none') or allow more memory"
    )
}
pub use options::OptionError;
pub use retention::Retention;
pub use rng::SplitMix64;
