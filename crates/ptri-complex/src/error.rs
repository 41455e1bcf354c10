//! The typed errors of the complex.

use crate::{Simplex, Vertex};
use std::fmt;

/// What went wrong in a complex or simplex operation. Nothing is ever changed by a call that
/// returns an error.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ComplexError {
    /// A simplex was given the same vertex twice.
    RepeatedVertex(Vertex),
    /// A simplex needs between 1 and `MAX_DIM + 1` vertices; this many were given.
    BadVertexCount(usize),
    /// The operation needs a simplex of dimension `expected` and was given one of dimension `found`.
    WrongDimension {
        /// The dimension the operation works on.
        expected: usize,
        /// The dimension of the simplex given.
        found: usize,
    },
    /// `add` of a triangle one of whose oriented edges already belongs to another triangle (in an
    /// oriented manifold each oriented edge bounds at most one triangle).
    EdgeInUse {
        /// The oriented edge, as given by the new triangle.
        edge: (Vertex, Vertex),
        /// The triangle already using it.
        by: Simplex,
    },
    /// `rem`, `update` or `data` of a simplex that is not in the complex.
    NotFound(Simplex),
}

impl fmt::Display for ComplexError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ComplexError::RepeatedVertex(v) => write!(f, "vertex {v} appears twice in a simplex"),
            ComplexError::BadVertexCount(n) => {
                write!(f, "a simplex needs 1 to {} vertices, got {n}", crate::MAX_DIM + 1)
            }
            ComplexError::WrongDimension { expected, found } => {
                write!(f, "expected a simplex of dimension {expected}, got dimension {found}")
            }
            ComplexError::EdgeInUse { edge, by } => {
                write!(f, "oriented edge ({}, {}) is already used by triangle {by}", edge.0, edge.1)
            }
            ComplexError::NotFound(s) => write!(f, "simplex {s} is not in the complex"),
        }
    }
}

impl std::error::Error for ComplexError {}
