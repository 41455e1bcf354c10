//! The greedy loop of Garland–Heckbert insertion, written once for both builds (the fast one and
//! the reference one on the paper's complex): while the limits allow, take the worst-approximated
//! sample (or, with [`Insert::Circumcenter`], its triangle's circumcenter), insert it by the
//! build's Delaunay step, and make a version.

use super::{Insert, Limits};

/// What the loop needs of a build.
pub(crate) trait Greedy {
    /// Where the worst sample lies, as the build names its triangles.
    type At: Copy;
    /// Why a build may stop before a step (its memory budget), if it can.
    type Stop;
    /// The current max error, points and triangles.
    fn figures(&mut self) -> (f64, usize, usize);
    /// The worst-approximated sample and its triangle, taken off the build's queue (`None`: no
    /// sample left).
    fn worst(&mut self) -> Option<(u32, Self::At)>;
    /// Whether the build must stop before its `i`-th step of this call.
    fn stop_before(&self, _i: usize) -> Option<Self::Stop> {
        None
    }
    /// The circumcenter of triangle `at` as a new vertex, where it lies inside the grid.
    fn circumcenter(&mut self, at: Self::At) -> Option<u32>;
    /// Inserts point `p`, which lies in (or on an edge of) triangle `at`, by the build's method.
    fn insert_at(&mut self, p: u32, at: Self::At);
    /// Makes the version that inserted `p`.
    fn commit(&mut self, p: u32);
}

impl Limits {
    /// Whether a build at max error `err`, with `points` points and `triangles` triangles, may
    /// insert one more point.
    pub(crate) fn allow(&self, err: f64, points: usize, triangles: usize) -> bool {
        !(err <= self.max_error || points >= self.max_points || triangles + 2 > self.max_triangles)
    }
}

/// Up to `max` insertions; `Ok(true)` while more may follow, `Ok(false)` at the limits or when
/// no sample is left.
///
/// # Errors
/// The build's reason to stop before a step ([`Greedy::stop_before`]).
pub(crate) fn steps<G: Greedy>(g: &mut G, limits: &Limits, insert: Insert, max: usize) -> Result<bool, G::Stop> {
    for i in 0..max {
        let (err, points, triangles) = g.figures();
        if !limits.allow(err, points, triangles) {
            return Ok(false);
        }
        let Some((cand, at)) = g.worst() else { return Ok(false) };
        if let Some(stop) = g.stop_before(i) {
            return Err(stop);
        }
        let p = match insert {
            Insert::Circumcenter => g.circumcenter(at).unwrap_or(cand),
            Insert::Sample => cand,
        };
        g.insert_at(p, at);
        g.commit(p);
    }
    Ok(true)
}
