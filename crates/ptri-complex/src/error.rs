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

/// A word or value the library does not take for one of its options (a history policy, a light
/// rule, a format, a limit): which option, what was given, and what it takes. Every option of
/// every crate is parsed and checked in the core with this one error; the CLI, the WASM binding
/// and the package only translate it (a CLI flag, a JavaScript `TypeError` or `RangeError`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OptionError {
    /// The option, as the core names it (`history`, `light`, `format`, `max error`, ...).
    pub option: &'static str,
    /// What was given.
    pub value: String,
    /// What the option takes.
    pub expected: String,
    /// A word the option did not take (`TypeError` in JavaScript), rather than a value out of its
    /// range (`RangeError`).
    pub word: bool,
}

impl OptionError {
    /// An unknown word for `option`.
    pub fn word(option: &'static str, value: &str, expected: impl Into<String>) -> OptionError {
        OptionError { option, value: value.to_string(), expected: expected.into(), word: true }
    }

    /// A value out of `option`'s range.
    pub fn range(option: &'static str, value: impl fmt::Display, expected: impl Into<String>) -> OptionError {
        OptionError { option, value: value.to_string(), expected: expected.into(), word: false }
    }

    /// The message with the option called `name` (an edge's own name for it: `--dist`, `maxError`).
    #[must_use]
    pub fn named(&self, name: &str) -> String {
        if self.word {
            format!("{name} '{}': expected {}", self.value, self.expected)
        } else {
            format!("{name} {} must be {}", self.value, self.expected)
        }
    }
}

impl fmt::Display for OptionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.named(self.option))
    }
}

impl std::error::Error for OptionError {}
