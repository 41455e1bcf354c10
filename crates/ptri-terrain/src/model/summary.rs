//! What every terrain build reports beside its versions, written once for both builds (the fast
//! one and the reference one on the paper's complex): the grid's geometry, the running minimum of
//! the max error (for "the coarsest version within an error"), the counters and the time. Both
//! `Terrain`s dereference to it.

use super::Geo;
use crate::grid::Grid;
use crate::kernel::TinStats;
use std::sync::Arc;

/// A terrain build's figures beside its versions.
pub struct Summary {
    pub(crate) geo: Arc<Geo>,
    /// Running minimum of each version's max error (one entry per version).
    best: Vec<f64>,
    /// Points of version 0.
    base: usize,
    pub(crate) stats: TinStats,
    build_ms: f64,
}

impl Summary {
    /// The summary of a build whose versions have max errors `max_errors` (in order), version 0
    /// with `base` points.
    pub(crate) fn new(
        geo: Arc<Geo>,
        base: usize,
        max_errors: impl ExactSizeIterator<Item = f64>,
        stats: TinStats,
        build_ms: f64,
    ) -> Summary {
        let mut best = Vec::with_capacity(max_errors.len());
        let mut m = f64::INFINITY;
        for e in max_errors {
            m = m.min(e);
            best.push(m);
        }
        Summary { geo, best, base, stats, build_ms }
    }

    /// The number of versions.
    #[must_use]
    pub fn len(&self) -> usize {
        self.best.len()
    }

    /// Always false: version 0 exists (possibly with no triangles, for a 1 × N grid).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.best.is_empty()
    }

    /// The version with `points` points (the finest if there are fewer): O(1).
    #[must_use]
    pub fn at_points(&self, points: usize) -> usize {
        points.saturating_sub(self.base).min(self.len().saturating_sub(1))
    }

    /// The coarsest version whose max error is at most `e` (the finest if none is): O(log n).
    #[must_use]
    pub fn at_error(&self, e: f64) -> usize {
        let k = self.best.partition_point(|&m| m > e);
        k.min(self.len().saturating_sub(1))
    }

    /// The grid.
    #[must_use]
    pub fn grid(&self) -> &Arc<Grid> {
        &self.geo.grid
    }

    /// The counters of the build.
    #[must_use]
    pub fn stats(&self) -> TinStats {
        self.stats
    }

    /// Wall time of the build in milliseconds.
    #[must_use]
    pub fn build_ms(&self) -> f64 {
        self.build_ms
    }

    /// Bytes of the figures it holds.
    pub(crate) fn bytes(&self) -> usize {
        self.best.capacity() * 8
    }
}
