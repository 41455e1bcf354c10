//! The one check of a point set's coordinates, for the hull and the Delaunay triangulation.

use std::fmt;

/// What is wrong with a point set's coordinates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CoordError {
    /// As many points as the limit, or more.
    TooMany(usize),
    /// A NaN or infinite coordinate: the first one, by point index and axis.
    NonFinite {
        /// The point's index.
        index: usize,
        /// Its axis (0 = x).
        axis: usize,
    },
}

impl fmt::Display for CoordError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CoordError::TooMany(n) => write!(f, "{n} points: too many"),
            CoordError::NonFinite { index, axis } => {
                write!(f, "point {index} has a non-finite coordinate (axis {axis})")
            }
        }
    }
}

impl std::error::Error for CoordError {}

/// Fewer than `limit` points, every coordinate finite; returns the smallest nonzero and the
/// largest magnitude (`(inf, 0)` for none), for an exact scaling
/// ([`crate::pow2::exact_exponent_to_fit`]). Every finite coordinate is accepted: the predicates
/// are exact on all of them ([`crate::exact`]).
///
/// # Errors
/// The first bad point, or too many.
pub fn check<const D: usize>(points: &[[f64; D]], limit: usize) -> Result<(f64, f64), CoordError> {
    if points.len() >= limit {
        return Err(CoordError::TooMany(points.len()));
    }
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for (index, p) in points.iter().enumerate() {
        for (axis, &x) in p.iter().enumerate() {
            if !x.is_finite() {
                return Err(CoordError::NonFinite { index, axis });
            }
            let a = x.abs();
            if a > 0.0 && a < lo {
                lo = a;
            }
            hi = hi.max(a);
        }
    }
    Ok((lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_bad_coordinate_is_named() {
        assert_eq!(check(&[[1.0, 2.0], [0.0, f64::NAN]], 10), Err(CoordError::NonFinite { index: 1, axis: 1 }));
        assert_eq!(check(&[[1.0, 2.0]; 3], 3), Err(CoordError::TooMany(3)));
        assert_eq!(check(&[[0.0, -3.0], [0.5, 2.0]], 10), Ok((0.5, 3.0)));
        assert_eq!(check::<3>(&[], 10), Ok((f64::INFINITY, 0.0)));
    }
}
