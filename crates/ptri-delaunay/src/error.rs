//! The typed errors of the Delaunay triangulation.

use std::fmt;

/// What went wrong building or editing a Delaunay history. An existing history is never changed by
/// a call that returns an error.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum DelaunayError {
    /// A coordinate is NaN or infinite.
    NonFinite {
        /// The index of the first offending point.
        index: usize,
        /// Which coordinate (0 = x, 1 = y).
        axis: usize,
    },
    /// More points than a `u32` index can name.
    TooManyPoints(usize),
    /// A step number beyond the history.
    StepOutOfRange {
        /// The step asked for.
        step: usize,
        /// The number of versions (steps + 1).
        len: usize,
    },
    /// An edit names a point that is not pending (already inserted, a duplicate), or no point.
    NotPending {
        /// The point's index.
        index: usize,
        /// Its state at the fork step.
        state: &'static str,
    },
    /// An edit names a point twice.
    NamedTwice(usize),
    /// A build reached its memory budget ([`build_within`](crate::build_within), `maxBytes` in JS,
    /// `--max-bytes` in the CLI): it stopped before the insertion that would have gone over, every
    /// version made kept.
    OverBudget {
        /// Insertions made.
        steps: usize,
        /// Bytes the build holds.
        held: u64,
        /// Its budget.
        limit: u64,
        /// About how many more bytes the points still pending would take at this rate.
        need: u64,
    },
    /// A build asked to run on no thread ([`build_on`](crate::build_on) with `threads == 0`).
    NoThread,
    /// A build stopped by its caller (its progress callback asked to stop): nothing is kept.
    Cancelled {
        /// Points considered when it stopped.
        inserted: usize,
    },
    /// A saved history that cannot be read ([`Delaunay::load`](crate::Delaunay::load)).
    File(ptri_geom::file::FileError),
    /// An internal inconsistency: a bug. The message says where.
    Internal(String),
}

impl fmt::Display for DelaunayError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        const AXES: [&str; 2] = ["x", "y"];
        match self {
            DelaunayError::NonFinite { index, axis } => {
                write!(f, "point {index} has a non-finite {} coordinate (NaN or infinite)", AXES[*axis])
            }
            DelaunayError::TooManyPoints(n) => write!(f, "{n} points: at most {} are supported", u32::MAX - 2),
            DelaunayError::StepOutOfRange { step, len } => {
                write!(f, "step {step} is out of range: this history has steps 0 to {}", len.saturating_sub(1))
            }
            DelaunayError::NotPending { index, state } => {
                write!(f, "point {index} is not pending (it is {state}); only pending points can be edited")
            }
            DelaunayError::NamedTwice(i) => write!(f, "point {i} is named twice in one edit: remove it, once"),
            DelaunayError::OverBudget { steps, held, limit, need } => {
                f.write_str(&ptri_geom::budget_message(*steps, *held, *limit, *need))
            }
            DelaunayError::NoThread => f.write_str("threads 0: a build runs on at least one thread"),
            DelaunayError::Cancelled { inserted } => {
                write!(f, "the build was cancelled after {inserted} points (nothing of it is kept)")
            }
            DelaunayError::File(e) => e.fmt(f),
            DelaunayError::Internal(m) => write!(f, "internal error (a bug, please report): {m}"),
        }
    }
}

impl std::error::Error for DelaunayError {}

impl From<ptri_geom::CoordError> for DelaunayError {
    fn from(e: ptri_geom::CoordError) -> DelaunayError {
        match e {
            ptri_geom::CoordError::TooMany(n) => DelaunayError::TooManyPoints(n),
            ptri_geom::CoordError::NonFinite { index, axis } => DelaunayError::NonFinite { index, axis },
        }
    }
}

impl From<ptri_geom::file::FileError> for DelaunayError {
    fn from(e: ptri_geom::file::FileError) -> DelaunayError {
        DelaunayError::File(e)
    }
}
