//! The typed errors of the hull.

use std::fmt;

/// What went wrong building or editing a hull. An existing history is never changed by a call that
/// returns an error.
#[derive(Clone, Debug, PartialEq)]
pub enum HullError {
    /// A coordinate is NaN or infinite.
    NonFinite {
        /// The index of the first offending point.
        index: usize,
        /// Which coordinate (0 = x, 1 = y, 2 = z).
        axis: usize,
    },
    /// No longer produced: every finite coordinate is accepted (sets beyond 2^±100 are scaled by
    /// an exact power of two). Kept so that code matching on it still compiles.
    OutOfRange {
        /// The index of the first offending point.
        index: usize,
        /// Which coordinate (0 = x, 1 = y, 2 = z).
        axis: usize,
    },
    /// More points than a `u32` index can name.
    TooManyPoints(usize),
    /// A flat (xyz interleaved) coordinate array whose length is not a multiple of 3.
    BadLength(usize),
    /// A step number beyond the history.
    StepOutOfRange {
        /// The step asked for.
        step: usize,
        /// The number of versions (steps + 1).
        len: usize,
    },
    /// An edit names a point that is not pending (already on the hull or discarded), or no point.
    NotPending {
        /// The point's index.
        index: usize,
        /// Its state at the fork step.
        state: &'static str,
    },
    /// An edit names a point twice (removes and moves it, or moves it twice).
    NamedTwice(usize),
    /// An edit or operation that needs a 3D hull was given a lower-dimensional one.
    NotPolytope,
    /// A build reached its memory budget ([`Construction::set_max_bytes`](crate::Construction::set_max_bytes),
    /// `maxBytes` in JS, `--max-bytes` in the CLI, or what is left of WASM's 4 GiB). The
    /// construction stopped before the step that would have gone over: it can still be finished
    /// into the history of the steps taken, every version as it was.
    OverBudget {
        /// Steps taken.
        steps: usize,
        /// Bytes the build holds.
        held: u64,
        /// Its budget.
        limit: u64,
        /// About how many more bytes the points still pending would take at this rate.
        need: u64,
    },
    /// A build asked to stop through its [`Watch`](crate::Watch): it stopped after a whole step,
    /// and can still be finished into the history of the steps taken (or dropped).
    Cancelled {
        /// Steps taken.
        steps: usize,
    },
    /// A saved history that cannot be read ([`History::load`](crate::History::load)): what is
    /// wrong with the file.
    File(ptri_geom::file::FileError),
    /// A history the compact file variant cannot hold ([`History::save_compact`](crate::History::save_compact)):
    /// why; the full variant ([`History::save`](crate::History::save)) holds every history.
    NoCompact(String),
    /// An internal inconsistency: a bug. The message says where.
    Internal(String),
}

impl fmt::Display for HullError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        const AXES: [&str; 3] = ["x", "y", "z"];
        match self {
            HullError::NonFinite { index, axis } => {
                write!(f, "point {index} has a non-finite {} coordinate (NaN or infinite)", AXES[*axis])
            }
            HullError::OutOfRange { index, axis } => {
                write!(f, "point {index} has an {} coordinate out of range", AXES[*axis])
            }
            HullError::TooManyPoints(n) => {
                write!(f, "{n} points: at most {} are supported", u32::MAX - 1)
            }
            HullError::BadLength(n) => {
                write!(f, "coordinate array length {n} is not a multiple of 3")
            }
            HullError::StepOutOfRange { step, len } => {
                write!(f, "step {step} is out of range: this history has steps 0 to {}", len.saturating_sub(1))
            }
            HullError::NotPending { index, state } => {
                write!(f, "point {index} is not pending (it is {state}); only pending points can be edited")
            }
            HullError::NamedTwice(i) => write!(f, "point {i} is named twice in one edit: remove it or move it, once"),
            HullError::NotPolytope => write!(f, "the input is lower-dimensional: there is no 3D hull to edit"),
            HullError::OverBudget { steps, held, limit, need } => {
                f.write_str(&ptri_geom::budget_message(*steps, *held, *limit, *need))
            }
            HullError::Cancelled { steps } => write!(f, "the build was cancelled after {steps} steps"),
            HullError::File(e) => e.fmt(f),
            HullError::NoCompact(why) => {
                write!(f, "this history cannot be saved compactly: {why}; save it in full")
            }
            HullError::Internal(m) => write!(f, "internal error (a bug, please report): {m}"),
        }
    }
}

impl std::error::Error for HullError {}

impl From<ptri_geom::CoordError> for HullError {
    fn from(e: ptri_geom::CoordError) -> HullError {
        match e {
            ptri_geom::CoordError::TooMany(n) => HullError::TooManyPoints(n),
            ptri_geom::CoordError::NonFinite { index, axis } => HullError::NonFinite { index, axis },
        }
    }
}

impl From<ptri_geom::file::FileError> for HullError {
    fn from(e: ptri_geom::file::FileError) -> HullError {
        HullError::File(e)
    }
}
