//! The reference engine: the bulldozer on the paper's generic complex ([`Complex`] over any
//! vertex-map backend: red-black tree, B+tree, trie, ephemeral), every step an immutable snapshot,
//! futures forked from any step, unions, and futures built in parallel.
//!
//! This is the engine `ptri experiments` counts (its dictionary operations and key comparisons are
//! those of the complex the paper defines, on the backend chosen) and the one the fast engine
//! ([`crate::History`]) is checked against: the same seed gives the same steps, faces and pending
//! lists in both. The option and record types here are shared by both engines.
//!
//! [`Complex`]: ptri_complex::Complex

use crate::build::{
    Degenerate, FaceData, HullComplex, Scratch, StepRecord, apply_step, assign_initial, initial_simplex, tetrahedron,
    tri, validate,
};
use crate::dist::SplitMix64;
use crate::kernel::{self, orient};
use crate::{HullError, Point};
use ptri_complex::backend::{Backend, Trie};
use ptri_complex::{Vertex, counters};
#[cfg(feature = "parallel")]
use rayon::prelude::*;
use std::collections::HashMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicU32, Ordering};

/// A wall clock where the platform has one (`std::time::Instant` panics on wasm32-unknown-unknown,
/// where build times are measured by the JavaScript caller instead).
#[derive(Clone, Copy)]
pub(crate) struct Clock(#[cfg(not(all(target_arch = "wasm32", target_os = "unknown")))] std::time::Instant);

impl Clock {
    pub(crate) fn now() -> Clock {
        #[cfg(not(all(target_arch = "wasm32", target_os = "unknown")))]
        return Clock(std::time::Instant::now());
        #[cfg(all(target_arch = "wasm32", target_os = "unknown"))]
        return Clock();
    }
    pub(crate) fn ms(self) -> f64 {
        #[cfg(not(all(target_arch = "wasm32", target_os = "unknown")))]
        return self.0.elapsed().as_secs_f64() * 1e3;
        #[cfg(all(target_arch = "wasm32", target_os = "unknown"))]
        return 0.0;
    }
}

/// Which versions a history keeps. Versions in between are rebuilt on demand by replaying the
/// recorded steps (deterministic), so every step stays reachable.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Retention {
    /// Keep only the final version (and the first): the fastest build.
    None,
    /// Keep every `k`-th version (`Every(1)`: every version, O(1) access to each).
    Every(usize),
}

impl std::str::FromStr for Retention {
    type Err = String;
    /// `full`, `none` or `every:K` (K ≥ 1).
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "full" => Ok(Retention::FULL),
            "none" => Ok(Retention::None),
            _ => s
                .strip_prefix("every:")
                .and_then(|k| k.parse::<usize>().ok())
                .filter(|&k| k > 0)
                .map(Retention::Every)
                .ok_or_else(|| format!("history '{s}': expected 'full', 'none' or 'every:K' with K >= 1")),
        }
    }
}

impl Retention {
    /// Every version.
    pub const FULL: Retention = Retention::Every(1);

    pub(crate) fn keeps(self, step: usize) -> bool {
        match self {
            Retention::None => false,
            Retention::Every(k) => step.is_multiple_of(k.max(1)),
        }
    }
}

/// How to build.
#[derive(Clone, Debug)]
pub struct BuildOptions {
    /// Seed of the random choices (which face, which point). Same seed, same input: same history.
    pub seed: u64,
    /// Which versions to keep.
    pub retention: Retention,
    /// Which point of the random face is the light source (the fast engine; the reference engine
    /// always takes the paper's random point).
    pub light: Light,
}

impl Default for BuildOptions {
    fn default() -> Self {
        BuildOptions { seed: 1, retention: Retention::FULL, light: Light::Random }
    }
}

/// The light source of a step: a point of a random face that has points.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum Light {
    /// A random point of it: the paper's rule, whose expected-time analysis (backwards analysis
    /// over a random insertion order) the counts in `docs/experiments.md` follow. The default.
    #[default]
    Random,
    /// Its point furthest above its plane (qhull's rule; ties by list order): fewer point moves
    /// and discards in practice, but not the paper's analysis.
    Furthest,
}

impl std::str::FromStr for Light {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "random" => Ok(Light::Random),
            "furthest" => Ok(Light::Furthest),
            _ => Err(format!("light '{s}': expected 'random' or 'furthest'")),
        }
    }
}

/// The counters of one build (its own steps; a fork counts from its fork step).
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct HullStats {
    /// Steps taken.
    pub steps: u64,
    /// Exact plane-side tests (`orient3d` calls).
    pub plane_side_tests: u64,
    /// Floating-point operations: `kernel::FLOPS_ORIENT3D` per plane-side test plus the 2D
    /// tie-breaking tests.
    pub flops: u64,
    /// Dictionary operations on the complex.
    pub dict_ops: u64,
    /// Key comparisons in the complex (tree nodes plus association-list entries visited).
    pub key_comparisons: u64,
    /// Lit faces visited.
    pub faces_visited: u64,
    /// Points discarded as inside.
    pub points_discarded: u64,
    /// Pending points moved across a lit face.
    pub point_moves: u64,
    /// Faces created.
    pub faces_created: u64,
    /// Wall time of the build in milliseconds (after input checks).
    pub build_ms: f64,
}

pub(crate) static NEXT_FUTURE_ID: AtomicU32 = AtomicU32::new(1);

/// The build numbers points internally in a spatial (Morton) order, so that the vertices a step
/// touches are close in the vertex map (fewer nodes copied per version, better caching). Every
/// public index is an input index; this maps between the two.
pub(crate) struct Perm {
    pub(crate) to_input: Vec<u32>,
    pub(crate) to_internal: Vec<u32>,
}

impl Perm {
    pub(crate) fn input(&self, i: u32) -> u32 {
        self.to_input[i as usize]
    }
    pub(crate) fn internal(&self, i: u32) -> Option<u32> {
        self.to_internal.get(i as usize).copied()
    }
    pub(crate) fn face(&self, f: [u32; 3]) -> [u32; 3] {
        f.map(|i| self.input(i))
    }
    /// This permutation with `k` more points numbered the same in both orders.
    pub(crate) fn extended(&self, k: usize) -> Perm {
        let n = self.to_input.len() as u32;
        let mut p = Perm { to_input: self.to_input.clone(), to_internal: self.to_internal.clone() };
        p.to_input.extend(n..n + k as u32);
        p.to_internal.extend(n..n + k as u32);
        p
    }
}

/// Spreads the low 21 bits of `x` to every third bit.
fn spread(x: u64) -> u64 {
    let mut x = x & 0x1f_ffff;
    x = (x | x << 32) & 0x1f_0000_0000_ffff;
    x = (x | x << 16) & 0x1f_0000_ff00_00ff;
    x = (x | x << 8) & 0x100f_00f0_0f00_f00f;
    x = (x | x << 4) & 0x10c3_0c30_c30c_30c3;
    (x | x << 2) & 0x1249_2492_4924_9249
}

/// Input indices in Morton order of the points' bounding box (21 bits per axis; ties by index).
/// A counting sort on the keys' top bits (buckets of about two points), then a sort of each
/// bucket: the same order as sorting all `(key, index)` pairs, in about half the time.
pub(crate) fn morton_order(pts: &[Point]) -> Vec<u32> {
    let mut lo = [f64::MAX; 3];
    let mut hi = [f64::MIN; 3];
    for p in pts {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let scale: [f64; 3] = std::array::from_fn(|k| if hi[k] > lo[k] { 2_097_151.0 / (hi[k] - lo[k]) } else { 0.0 });
    let q = |p: &Point, k: usize| (((p[k] - lo[k]) * scale[k]).clamp(0.0, 2_097_151.0)) as u64;
    let keys: Vec<u64> = pts.iter().map(|p| spread(q(p, 0)) | spread(q(p, 1)) << 1 | spread(q(p, 2)) << 2).collect();
    // the top `bits` of the 63-bit keys pick the bucket
    let bits = (usize::BITS - pts.len().leading_zeros()).saturating_sub(1).clamp(1, 22);
    let shift = 63 - bits;
    let mut start = vec![0u32; (1usize << bits) + 1];
    for &k in &keys {
        start[(k >> shift) as usize + 1] += 1;
    }
    for c in 0..1usize << bits {
        start[c + 1] += start[c];
    }
    let mut keyed = vec![(0u64, 0u32); pts.len()];
    let mut at = start.clone();
    for (i, &k) in keys.iter().enumerate() {
        let b = &mut at[(k >> shift) as usize];
        keyed[*b as usize] = (k, i as u32);
        *b += 1;
    }
    for w in start.windows(2) {
        let bucket = &mut keyed[w[0] as usize..w[1] as usize];
        if bucket.len() > 1 {
            bucket.sort_unstable();
        }
    }
    keyed.into_iter().map(|(_, i)| i).collect()
}

#[cfg(test)]
mod test {
    /// The bucketed sort gives the order of a plain sort of `(key, index)` pairs.
    #[test]
    fn morton_order_is_the_sorted_order() {
        for (n, seed) in [(1, 1), (7, 2), (1000, 3), (100_000, 4)] {
            let mut pts = crate::Distribution::InBall.points(n, seed);
            pts.extend_from_within(..n / 3); // duplicates: equal keys, ties by index
            let lo = [-1.0f64; 3];
            let _ = lo;
            let fast = super::morton_order(&pts);
            // the old way
            let mut lo = [f64::MAX; 3];
            let mut hi = [f64::MIN; 3];
            for p in &pts {
                for k in 0..3 {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
            let scale: [f64; 3] =
                std::array::from_fn(|k| if hi[k] > lo[k] { 2_097_151.0 / (hi[k] - lo[k]) } else { 0.0 });
            let q = |p: &crate::Point, k: usize| (((p[k] - lo[k]) * scale[k]).clamp(0.0, 2_097_151.0)) as u64;
            let mut keyed: Vec<(u64, u32)> = pts
                .iter()
                .enumerate()
                .map(|(i, p)| {
                    (super::spread(q(p, 0)) | super::spread(q(p, 1)) << 1 | super::spread(q(p, 2)) << 2, i as u32)
                })
                .collect();
            keyed.sort_unstable();
            assert_eq!(fast, keyed.into_iter().map(|(_, i)| i).collect::<Vec<_>>(), "n = {n}");
        }
    }
}

/// The input as the engines see it: scaled by `2^k` where it lies beyond 2^±100
/// ([`crate::kernel::scale_exponent`]; `k = 0` shares the input).
pub(crate) fn scaled_input(input: &Arc<[Point]>) -> (i32, Arc<[Point]>) {
    let k = crate::kernel::scale_exponent(input);
    if k == 0 { (0, Arc::clone(input)) } else { (k, input.iter().map(|p| crate::kernel::scale_point(p, k)).collect()) }
}

/// The points in internal (Morton) order, the first tetrahedron `t` renumbered, and the numbering.
pub(crate) fn internal_order(scaled: &[Point], t: [u32; 4]) -> (Arc<[Point]>, [u32; 4], Arc<Perm>) {
    let to_input = morton_order(scaled);
    let mut to_internal = vec![0u32; to_input.len()];
    for (k, &i) in to_input.iter().enumerate() {
        to_internal[i as usize] = k as u32;
    }
    let points: Arc<[Point]> = to_input.iter().map(|&i| scaled[i as usize]).collect();
    let t = t.map(|i| to_internal[i as usize]);
    (points, t, Arc::new(Perm { to_input, to_internal }))
}

pub(crate) fn map_record(r: &StepRecord, perm: &Perm) -> StepRecord {
    StepRecord {
        light: perm.input(r.light),
        first_face: perm.face(r.first_face),
        removed: r.removed.iter().map(|&f| perm.face(f)).collect(),
        added: r.added.iter().map(|&f| perm.face(f)).collect(),
        first_face_id: r.first_face_id,
        horizon: r.horizon.iter().map(|e| e.map(|i| perm.input(i))).collect(),
        discarded: r.discarded,
    }
}

/// The point sets of a future: internal order (what the algorithm sees) and input order.
#[derive(Clone)]
pub(crate) struct Frame {
    pub(crate) points: Arc<[Point]>,
    pub(crate) input_points: Arc<[Point]>,
    pub(crate) perm: Arc<Perm>,
    /// Points taken out by edits (internal indices, sorted).
    pub(crate) removed: Arc<[u32]>,
    pub(crate) center: Point,
    /// [`kernel::extent`](crate::kernel::extent) of the points and the center.
    pub(crate) ext: Point,
    /// `points` and `center` are the input scaled by `2^scale` ([`crate::kernel::scale_exponent`]).
    pub(crate) scale: i32,
}

struct Inner<B: Backend> {
    id: u32,
    parent: Option<(History<B>, usize)>,
    edit_summary: String,
    frame: Frame,
    /// The version at step `start` (0 for a root history, the fork step for a future).
    start: usize,
    base: HullComplex<B>,
    base_next_face: u32,
    records: Vec<Arc<StepRecord>>,
    kept: Vec<Option<HullComplex<B>>>,
    retention: Retention,
    seed: u64,
    stats: HullStats,
    /// Counters after each own step, cumulative from `start` (for charts).
    per_step: Vec<StepCounters>,
    initial_discarded: u64,
}

/// Cumulative counters after a step.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct StepCounters {
    /// Plane-side tests so far.
    pub plane_side_tests: u64,
    /// Key comparisons so far.
    pub key_comparisons: u64,
    /// Dictionary operations so far.
    pub dict_ops: u64,
}

/// The history of a hull build: versions 0 (the first tetrahedron) to `len() - 1` (the hull).
///
/// Cheap to clone (an `Arc`), `Send + Sync`. Forks share the versions before their fork step.
///
/// | operation | cost |
/// |---|---|
/// | [`snapshot(k)`](History::snapshot) | O(1) for a kept version; else O(k mod K) replayed steps |
/// | [`record(k)`](History::record) | O(fork depth) |
/// | [`fork(k, edit)`](History::fork) | O(n) set-up plus the build of the new future |
pub struct History<B: Backend = Trie> {
    inner: Arc<Inner<B>>,
}

impl<B: Backend> Clone for History<B> {
    fn clone(&self) -> Self {
        History { inner: Arc::clone(&self.inner) }
    }
}

/// One version of a hull: its faces (with their pending points) at one step. Immutable and cheap
/// to clone.
pub struct Snapshot<B: Backend = Trie> {
    complex: HullComplex<B>,
    step: usize,
    frame: Frame,
    record: Option<Arc<StepRecord>>,
}

impl<B: Backend> Clone for Snapshot<B> {
    fn clone(&self) -> Self {
        Snapshot {
            complex: self.complex.clone(),
            step: self.step,
            frame: self.frame.clone(),
            record: self.record.clone(),
        }
    }
}

/// The state of an input point in a snapshot.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum PointState {
    /// Not yet considered: waiting above this face.
    Pending([u32; 3]),
    /// A vertex of the hull.
    OnHull,
    /// Inside (or on) the hull: never a vertex again.
    Discarded,
    /// Taken out by the edit of a fork.
    Removed,
}

impl PointState {
    pub(crate) fn name(self) -> &'static str {
        match self {
            PointState::Pending(_) => "pending",
            PointState::OnHull => "on the hull",
            PointState::Discarded => "discarded",
            PointState::Removed => "removed",
        }
    }
}

impl<B: Backend> Snapshot<B> {
    /// The step number of this version.
    #[must_use]
    pub fn step(&self) -> usize {
        self.step
    }
    /// The complex (faces with their pending points). Its vertex ids and point lists use the
    /// build's internal numbering; [`faces`](Self::faces), [`vertices`](Self::vertices) and the
    /// other accessors give input indices.
    #[must_use]
    pub fn complex(&self) -> &HullComplex<B> {
        &self.complex
    }
    /// The input points of its history (indexed by input index).
    #[must_use]
    #[allow(clippy::misnamed_getters)] // `frame.points` is the internal order
    pub fn points(&self) -> &Arc<[Point]> {
        &self.frame.input_points
    }
    /// The points in the internal numbering of [`complex`](Self::complex).
    #[must_use]
    pub fn internal_points(&self) -> &Arc<[Point]> {
        &self.frame.points
    }
    /// The input index of internal vertex id `v`.
    #[must_use]
    pub fn input_index(&self, v: u32) -> u32 {
        self.frame.perm.input(v)
    }
    /// The center (strictly inside every version), in internal coordinates (those of
    /// `internal_points`: the input scaled by a power of two where it lies beyond 2^±100).
    #[must_use]
    pub fn center(&self) -> Point {
        self.frame.center
    }
    /// What the step that made this version did (`None` for version 0), in input indices.
    #[must_use]
    pub fn record(&self) -> Option<StepRecord> {
        self.record.as_deref().map(|r| map_record(r, &self.frame.perm))
    }
    /// The faces, counter-clockwise from outside, each once (smallest index first), sorted.
    #[must_use]
    pub fn faces(&self) -> Vec<[u32; 3]> {
        let mut f: Vec<[u32; 3]> = self
            .complex
            .simplices(2)
            .unwrap_or_default()
            .iter()
            .map(|s| {
                let v = s.vertices();
                canon(self.frame.perm.face([v[0].id(), v[1].id(), v[2].id()]))
            })
            .collect();
        f.sort_unstable();
        f
    }
    /// The number of faces.
    #[must_use]
    pub fn face_count(&self) -> usize {
        self.complex.len()
    }
    /// The hull's vertices (input indices), ascending.
    #[must_use]
    pub fn vertices(&self) -> Vec<u32> {
        let mut v: Vec<u32> = self.complex.vertices().into_iter().map(|v| self.frame.perm.input(v.id())).collect();
        v.sort_unstable();
        v
    }
    /// The number of hull vertices.
    #[must_use]
    pub fn vertex_count(&self) -> usize {
        self.complex.vertex_count()
    }
    /// Every pending point with the face it waits on (input indices), sorted.
    #[must_use]
    pub fn pending(&self) -> Vec<(u32, [u32; 3])> {
        let perm = &self.frame.perm;
        let mut out: Vec<(u32, [u32; 3])> =
            self.internal_pending().into_iter().map(|(q, f)| (perm.input(q), perm.face(f))).collect();
        out.sort_unstable();
        out
    }
    pub(crate) fn internal_pending(&self) -> Vec<(u32, [u32; 3])> {
        let mut out = Vec::new();
        for (s, d) in self.complex.triangles_with_data() {
            let v = s.vertices();
            let f = [v[0].id(), v[1].id(), v[2].id()];
            out.extend(d.points().iter().map(|&q| (q, f)));
        }
        out
    }
    /// The state of every input point, indexed by input index.
    #[must_use]
    pub fn point_states(&self) -> Vec<PointState> {
        let perm = &self.frame.perm;
        let internal = self.internal_states();
        let mut out = vec![PointState::Discarded; internal.len()];
        for (i, st) in internal.into_iter().enumerate() {
            out[perm.input(i as u32) as usize] = match st {
                PointState::Pending(f) => PointState::Pending(perm.face(f)),
                s => s,
            };
        }
        out
    }
    /// The state of every point in the internal numbering.
    #[must_use]
    pub fn internal_states(&self) -> Vec<PointState> {
        let mut s = vec![PointState::Discarded; self.frame.points.len()];
        for &r in self.frame.removed.iter() {
            s[r as usize] = PointState::Removed;
        }
        for v in self.complex.vertices() {
            s[v.id() as usize] = PointState::OnHull;
        }
        for (q, f) in self.internal_pending() {
            s[q as usize] = PointState::Pending(f);
        }
        s
    }
    /// Whether this is the final hull (no pending points).
    #[must_use]
    pub fn is_complete(&self) -> bool {
        self.complex.triangles_with_data().iter().all(|(_, d)| d.points.is_none())
    }
}

/// An edit of the points not yet considered, applied at a fork.
#[derive(Clone, Debug, Default)]
pub struct Edit {
    /// New points (they get the next indices, in order).
    pub add_points: Vec<Point>,
    /// Pending points to drop.
    pub remove_points: Vec<u32>,
    /// Pending points to move to a new position.
    pub move_points: Vec<(u32, Point)>,
    /// A new seed for the random choices of the future.
    pub reseed: Option<u64>,
}

impl Edit {
    /// A one-line description, for a futures tree.
    #[must_use]
    pub fn summary(&self) -> String {
        let mut parts = Vec::new();
        if !self.add_points.is_empty() {
            parts.push(format!("+{} points", self.add_points.len()));
        }
        if !self.remove_points.is_empty() {
            parts.push(format!("-{} points", self.remove_points.len()));
        }
        if !self.move_points.is_empty() {
            parts.push(format!("{} moved", self.move_points.len()));
        }
        if let Some(s) = self.reseed {
            parts.push(format!("reseed {s}"));
        }
        if parts.is_empty() { "no change".to_string() } else { parts.join(", ") }
    }
}

/// A built hull: a 3D polytope with its history, or the lower-dimensional result.
pub enum Hull<B: Backend = Trie> {
    /// At least four affinely independent points: a closed triangulated surface.
    Polytope(History<B>),
    /// Fewer than four distinct points, or all collinear or coplanar.
    Degenerate(Degenerate),
}

/// Builds the hull of `points` with the bulldozer algorithm.
///
/// # Errors
/// [`HullError::NonFinite`] naming the first point with a NaN or infinite coordinate (every
/// finite coordinate is accepted: sets beyond 2^±100 are scaled by an exact power of two);
/// [`HullError::TooManyPoints`]; [`HullError::NoInteriorPoint`] for coordinates at the limits of
/// `f64`.
pub fn build<B: Backend>(points: impl Into<Arc<[Point]>>, opts: &BuildOptions) -> Result<Hull<B>, HullError> {
    Ok(match start_build(points, opts)? {
        Started::Construction(c) => Hull::Polytope(c.finish()?),
        Started::Degenerate(d) => Hull::Degenerate(d),
    })
}

/// A build that has been set up: a [`Construction`] to advance, or the lower-dimensional result.
pub enum Started<B: Backend = Trie> {
    /// Four affinely independent points: steps to take.
    Construction(Box<Construction<B>>),
    /// Fewer than four distinct points, or all collinear or coplanar.
    Degenerate(Degenerate),
}

/// Like [`build`], but returns the construction before its first step, to be advanced a few steps
/// at a time (a viewer can show the steps made so far).
///
/// # Errors
/// As [`build`].
pub fn start_build<B: Backend>(points: impl Into<Arc<[Point]>>, opts: &BuildOptions) -> Result<Started<B>, HullError> {
    let input_points: Arc<[Point]> = points.into();
    validate(&input_points)?;
    let (k, scaled) = scaled_input(&input_points);
    let t = match initial_simplex(&scaled) {
        Ok(t) => t,
        Err(d) => return Ok(Started::Degenerate(d)),
    };
    let started = Clock::now();
    let (points, t, perm) = internal_order(&scaled, t);
    let before = kernel::counts();
    let (made, cmp) = counters::measure(|| -> Result<_, HullError> {
        let (faces, center) = tetrahedron(&points, t)?;
        let (lists, discarded) = assign_initial(&points, &faces, &center, &t);
        let mut c: HullComplex<B> = HullComplex::empty();
        for (k, (f, l)) in faces.iter().zip(lists).enumerate() {
            let data = FaceData { id: k as u32, points: (!l.is_empty()).then(|| Arc::from(l)) };
            c.add_mut(&tri(*f), data).map_err(|e| HullError::Internal(e.to_string()))?;
        }
        Ok((c, center, discarded))
    });
    let (complex, center, discarded) = made?;
    let after = kernel::counts();
    let mut init = HullStats {
        plane_side_tests: after.0 - before.0,
        flops: after.1 - before.1,
        dict_ops: cmp.dict_ops,
        key_comparisons: cmp.key_comparisons,
        points_discarded: discarded,
        faces_created: 4,
        ..HullStats::default()
    };
    init.build_ms = started.ms();
    let ext = crate::kernel::extent(points.iter().chain([&center]));
    let frame = Frame { points, input_points, perm, removed: Arc::from([]), center, ext, scale: k };
    Ok(Started::Construction(Box::new(Construction::new(
        None,
        String::from("root"),
        frame,
        0,
        complex,
        4,
        opts.seed,
        opts.retention,
        init,
        discarded,
    ))))
}

/// A build in progress: [`advance`](Construction::advance) it some steps at a time (a viewer shows
/// the steps made so far), then [`finish`](Construction::finish) it into a [`History`].
pub struct Construction<B: Backend = Trie> {
    parent: Option<(History<B>, usize)>,
    edit_summary: String,
    frame: Frame,
    start: usize,
    base: HullComplex<B>,
    base_next_face: u32,
    seed: u64,
    retention: Retention,
    stats: HullStats,
    initial_discarded: u64,
    builder: Builder<B>,
    records: Vec<Arc<StepRecord>>,
    kept: Vec<Option<HullComplex<B>>>,
    per_step: Vec<StepCounters>,
    cumulative: StepCounters,
    done: bool,
}

impl<B: Backend> Construction<B> {
    #[allow(clippy::too_many_arguments)]
    fn new(
        parent: Option<(History<B>, usize)>,
        edit_summary: String,
        frame: Frame,
        start: usize,
        base: HullComplex<B>,
        next_face: u32,
        seed: u64,
        retention: Retention,
        stats: HullStats,
        initial_discarded: u64,
    ) -> Self {
        let builder = Builder::new(base.clone(), next_face, seed);
        Construction {
            parent,
            edit_summary,
            frame,
            start,
            base,
            base_next_face: next_face,
            seed,
            retention,
            stats,
            initial_discarded,
            builder,
            records: Vec::new(),
            kept: Vec::new(),
            per_step: Vec::new(),
            cumulative: StepCounters::default(),
            done: false,
        }
    }

    /// Takes up to `max_steps` more steps; returns how many it took (fewer only at the end).
    ///
    /// # Errors
    /// An internal inconsistency ([`HullError::Internal`]): a bug.
    pub fn advance(&mut self, max_steps: usize) -> Result<usize, HullError> {
        let started = Clock::now();
        let before = kernel::counts();
        let (r, cmp) = counters::measure(|| self.advance_inner(max_steps));
        let after = kernel::counts();
        self.stats.plane_side_tests += after.0 - before.0;
        self.stats.flops += after.1 - before.1;
        self.stats.dict_ops += cmp.dict_ops;
        self.stats.key_comparisons += cmp.key_comparisons;
        self.stats.build_ms += started.ms();
        r
    }

    fn advance_inner(&mut self, max_steps: usize) -> Result<usize, HullError> {
        let points = Arc::clone(&self.frame.points);
        let center = self.frame.center;
        let mut taken = 0;
        while taken < max_steps {
            let b = &mut self.builder;
            let Some((p, f0, d0)) = b.pick() else {
                self.done = true;
                // the final version is always kept
                if let Some(last) = self.kept.last_mut()
                    && last.is_none()
                {
                    *last = Some(b.complex.clone());
                }
                break;
            };
            let t0 = kernel::counts();
            let c0 = counters::read();
            let out = apply_step(&mut b.complex, &points, &center, p, f0, b.next_face, Some(d0), &mut b.scratch)?;
            b.next_face += out.record.added.len() as u32;
            for id in &out.removed_ids {
                b.nonempty.remove(*id);
            }
            for (f, d) in out.added_with_points {
                b.nonempty.insert(d.id, f, d);
            }
            let st = &mut self.stats;
            st.steps += 1;
            st.faces_visited += out.work.faces_visited;
            st.points_discarded += out.work.points_discarded;
            st.point_moves += out.work.point_moves;
            st.faces_created += out.record.added.len() as u64;
            self.records.push(Arc::new(out.record));
            let step = self.start + self.records.len();
            self.kept.push(self.retention.keeps(step).then(|| b.complex.clone()));
            let c = counters::read() - c0;
            self.cumulative.plane_side_tests += kernel::counts().0 - t0.0;
            self.cumulative.key_comparisons += c.key_comparisons;
            self.cumulative.dict_ops += c.dict_ops;
            self.per_step.push(self.cumulative);
            taken += 1;
        }
        Ok(taken)
    }

    /// Whether every point has been considered.
    #[must_use]
    pub fn is_done(&self) -> bool {
        self.done
    }

    /// The number of versions made so far (steps + 1, counting the shared past of a fork).
    #[must_use]
    pub fn len(&self) -> usize {
        self.start + self.records.len() + 1
    }

    /// Always false: there is at least the first version.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Points still pending (not yet on the hull or discarded).
    #[must_use]
    pub fn pending_count(&self) -> usize {
        self.builder.nonempty.entries.iter().map(|(_, _, d)| d.points().len()).sum()
    }

    /// What step `step` did, in input indices, for a step this construction has made.
    #[must_use]
    pub fn record(&self, step: usize) -> Option<StepRecord> {
        let i = step.checked_sub(self.start + 1)?;
        self.records.get(i).map(|r| map_record(r, &self.frame.perm))
    }

    /// The counters so far.
    #[must_use]
    pub fn stats(&self) -> HullStats {
        self.stats
    }

    /// The faces of the version this construction started from (the first tetrahedron, or the
    /// fork step's version), in input indices.
    #[must_use]
    pub fn base_faces(&self) -> Vec<[u32; 3]> {
        self.base
            .simplices(2)
            .unwrap_or_default()
            .iter()
            .map(|t| {
                let v = t.vertices();
                canon(self.frame.perm.face([v[0].id(), v[1].id(), v[2].id()]))
            })
            .collect()
    }

    /// Runs to the end and returns the history.
    ///
    /// # Errors
    /// As [`advance`](Self::advance).
    pub fn finish(mut self) -> Result<History<B>, HullError> {
        if !self.done {
            self.advance(usize::MAX)?;
        }
        Ok(History {
            inner: Arc::new(Inner {
                id: NEXT_FUTURE_ID.fetch_add(1, Ordering::Relaxed),
                parent: self.parent,
                edit_summary: self.edit_summary,
                frame: self.frame,
                start: self.start,
                base: self.base,
                base_next_face: self.base_next_face,
                records: self.records,
                kept: self.kept,
                retention: self.retention,
                seed: self.seed,
                stats: self.stats,
                per_step: self.per_step,
                initial_discarded: self.initial_discarded,
            }),
        })
    }
}

/// The faces that have points, for picking one at random: entries `(face id, face, data)` in a
/// vector, and each id's slot in it, so a face leaves in O(1) (by swap-remove). Both engines pick
/// from it in the same order.
pub(crate) struct FaceIndex<D> {
    pub(crate) entries: Vec<(u32, [u32; 3], D)>,
    slot: Vec<u32>,
}

const NO_SLOT: u32 = u32::MAX;

impl<D> Default for FaceIndex<D> {
    fn default() -> Self {
        FaceIndex { entries: Vec::new(), slot: Vec::new() }
    }
}

impl<D> FaceIndex<D> {
    pub(crate) fn insert(&mut self, id: u32, f: [u32; 3], d: D) {
        let i = id as usize;
        if i >= self.slot.len() {
            self.slot.resize((i + 1).max(self.slot.len() * 2), NO_SLOT);
        }
        self.slot[i] = self.entries.len() as u32;
        self.entries.push((id, f, d));
    }

    pub(crate) fn remove(&mut self, id: u32) {
        let Some(&s) = self.slot.get(id as usize) else {
            return;
        };
        if s == NO_SLOT {
            return;
        }
        self.entries.swap_remove(s as usize);
        if let Some(&(moved, _, _)) = self.entries.get(s as usize) {
            self.slot[moved as usize] = s;
        }
        self.slot[id as usize] = NO_SLOT;
    }

    /// A uniformly random entry.
    pub(crate) fn random(&self, rng: &mut SplitMix64) -> Option<&(u32, [u32; 3], D)> {
        if self.entries.is_empty() { None } else { self.entries.get(rng.below(self.entries.len())) }
    }
}

/// The forward build: the working complex and the index of faces that have points.
struct Builder<B: Backend> {
    complex: HullComplex<B>,
    next_face: u32,
    rng: SplitMix64,
    nonempty: FaceIndex<FaceData>,
    scratch: Scratch,
}

impl<B: Backend> Builder<B> {
    fn new(complex: HullComplex<B>, next_face: u32, seed: u64) -> Self {
        let mut b = Builder {
            complex,
            next_face,
            rng: SplitMix64::new(seed),
            nonempty: FaceIndex::default(),
            scratch: Scratch::default(),
        };
        let faces: Vec<([u32; 3], FaceData)> = b
            .complex
            .triangles_with_data()
            .into_iter()
            .filter(|(_, d)| d.points.is_some())
            .map(|(s, d)| {
                let v = s.vertices();
                ([v[0].id(), v[1].id(), v[2].id()], d.clone())
            })
            .collect();
        for (f, d) in faces {
            b.nonempty.insert(d.id, f, d);
        }
        b
    }

    /// A random face that has points, and a random point of it (and the face's data).
    fn pick(&mut self) -> Option<(u32, [u32; 3], FaceData)> {
        let (_, f, d) = self.nonempty.random(&mut self.rng)?;
        let pts = d.points();
        Some((pts[self.rng.below(pts.len())], *f, d.clone()))
    }
}

impl<B: Backend> History<B> {
    /// The number of versions (steps + 1).
    #[must_use]
    pub fn len(&self) -> usize {
        self.inner.start + self.inner.records.len() + 1
    }

    /// Always false: a history has at least its first version.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The stable id of this future (unique in the process).
    #[must_use]
    pub fn id(&self) -> u32 {
        self.inner.id
    }

    /// The future this one was forked from, and the fork step.
    #[must_use]
    pub fn parent(&self) -> Option<(&History<B>, usize)> {
        self.inner.parent.as_ref().map(|(h, s)| (h, *s))
    }

    /// What the fork changed ("root" for a first build).
    #[must_use]
    pub fn edit_summary(&self) -> &str {
        &self.inner.edit_summary
    }

    /// The input points of this future (the parent's, edited), indexed by input index.
    #[must_use]
    #[allow(clippy::misnamed_getters)] // `frame.points` is the internal order
    pub fn points(&self) -> &Arc<[Point]> {
        &self.inner.frame.input_points
    }

    /// The center point.
    #[must_use]
    pub fn center(&self) -> Point {
        self.inner.frame.center
    }

    /// The counters of this future's own build.
    #[must_use]
    pub fn stats(&self) -> HullStats {
        self.inner.stats
    }

    /// The seed this future's random choices use.
    #[must_use]
    pub fn seed(&self) -> u64 {
        self.inner.seed
    }

    /// The retention policy.
    #[must_use]
    pub fn retention(&self) -> Retention {
        self.inner.retention
    }

    /// Points discarded when assigning points to the first tetrahedron (root histories).
    #[must_use]
    pub fn initial_discarded(&self) -> u64 {
        self.inner.initial_discarded
    }

    /// Cumulative counters after each of this future's own steps.
    #[must_use]
    pub fn step_counters(&self) -> &[StepCounters] {
        &self.inner.per_step
    }

    fn check(&self, step: usize) -> Result<(), HullError> {
        if step < self.len() { Ok(()) } else { Err(HullError::StepOutOfRange { step, len: self.len() }) }
    }

    /// What step `step` (1-based: the step that made version `step`) did.
    ///
    /// # Errors
    /// [`HullError::StepOutOfRange`] for step 0 or beyond the history.
    pub fn record(&self, step: usize) -> Result<StepRecord, HullError> {
        let r = self.internal_record(step)?;
        Ok(map_record(&r, &self.inner.frame.perm))
    }

    pub(crate) fn internal_record(&self, step: usize) -> Result<Arc<StepRecord>, HullError> {
        self.check(step)?;
        if step == 0 {
            return Err(HullError::StepOutOfRange { step, len: self.len() });
        }
        let inner = &self.inner;
        if step <= inner.start {
            let (p, _) = inner.parent.as_ref().ok_or_else(|| HullError::Internal("no parent".into()))?;
            return p.internal_record(step);
        }
        Ok(Arc::clone(&inner.records[step - inner.start - 1]))
    }

    /// Version `step` of the hull.
    ///
    /// # Errors
    /// [`HullError::StepOutOfRange`] beyond the history.
    pub fn snapshot(&self, step: usize) -> Result<Snapshot<B>, HullError> {
        self.check(step)?;
        let inner = &self.inner;
        let record = if step == 0 { None } else { Some(self.internal_record(step)?) };
        let make =
            |complex: HullComplex<B>| Snapshot { complex, step, frame: inner.frame.clone(), record: record.clone() };
        if step < inner.start {
            let (p, _) = inner.parent.as_ref().ok_or_else(|| HullError::Internal("no parent".into()))?;
            // the shared past is the parent's, with the parent's points
            return p.snapshot(step);
        }
        if step == inner.start {
            return Ok(make(inner.base.clone()));
        }
        let i = step - inner.start - 1;
        if let Some(c) = &inner.kept[i] {
            return Ok(make(c.clone()));
        }
        // replay from the nearest kept version before it
        let from = (0..i).rev().find(|&j| inner.kept[j].is_some());
        let mut complex = match from {
            Some(j) => inner.kept[j].clone().ok_or_else(|| HullError::Internal("kept".into()))?,
            None => inner.base.clone(),
        };
        let mut scratch = Scratch::default();
        for r in &inner.records[from.map_or(0, |j| j + 1)..=i] {
            apply_step(
                &mut complex,
                &inner.frame.points,
                &inner.frame.center,
                r.light,
                r.first_face,
                r.first_face_id,
                None,
                &mut scratch,
            )?;
        }
        Ok(make(complex))
    }

    /// The final hull.
    #[must_use]
    pub fn last(&self) -> Snapshot<B> {
        self.snapshot(self.len() - 1).unwrap_or_else(|_| Snapshot {
            complex: self.inner.base.clone(),
            step: self.inner.start,
            frame: self.inner.frame.clone(),
            record: None,
        })
    }

    /// The faces added and removed between versions `a` and `b` (in either direction): what a
    /// viewer must change to go from `a` to `b`.
    ///
    /// # Errors
    /// [`HullError::StepOutOfRange`] if either is beyond the history.
    pub fn diff(&self, a: usize, b: usize) -> Result<Diff, HullError> {
        self.check(a)?;
        self.check(b)?;
        let (lo, hi) = (a.min(b), a.max(b));
        let mut count: HashMap<[u32; 3], i32> = HashMap::new();
        for s in lo + 1..=hi {
            let r = self.record(s)?;
            for f in &r.removed {
                *count.entry(canon(*f)).or_default() -= 1;
            }
            for f in &r.added {
                *count.entry(canon(*f)).or_default() += 1;
            }
        }
        let mut added: Vec<[u32; 3]> = count.iter().filter(|&(_, &c)| c > 0).map(|(f, _)| *f).collect();
        let mut removed: Vec<[u32; 3]> = count.iter().filter(|&(_, &c)| c < 0).map(|(f, _)| *f).collect();
        added.sort_unstable();
        removed.sort_unstable();
        if a > b {
            std::mem::swap(&mut added, &mut removed);
        }
        Ok(Diff { added, removed })
    }

    /// A new future: versions `0..=step` shared with this history, then `edit` applied to the
    /// points not yet considered, then built to the end with this history's retention policy.
    /// This history is not changed.
    ///
    /// # Errors
    /// [`HullError::StepOutOfRange`]; [`HullError::NotPending`] for an edit of a point that is not
    /// pending; input errors for bad new coordinates (indices as in the new point array).
    pub fn fork(&self, step: usize, edit: &Edit) -> Result<History<B>, HullError> {
        self.fork_start(step, edit)?.finish()
    }

    /// Like [`fork`](Self::fork), but returns the construction of the future before its first
    /// step, to be advanced a few steps at a time.
    ///
    /// # Errors
    /// As [`fork`](Self::fork).
    pub fn fork_start(&self, step: usize, edit: &Edit) -> Result<Construction<B>, HullError> {
        let snap = self.snapshot(step)?;
        let EditPlan { frame, states, drop, insert } = plan_edit(&snap.frame, snap.internal_states(), edit)?;
        let points = Arc::clone(&frame.points);
        let center = frame.center;
        let before = kernel::counts();
        let (made, cmp) = counters::measure(|| -> Result<_, HullError> {
            let mut complex = snap.complex.clone();
            let mut next_face = self.next_face_after(step)?;
            let tris = triangles(&complex)?;
            let third = |a: u32, b: u32| complex.find_edge(Vertex::from_id(a), Vertex::from_id(b)).map(|(w, _)| w.id());
            let (changed, discarded) = edited_lists(
                &points,
                &states,
                &drop,
                &insert,
                |f| face_points(&complex, f),
                |q| locate_in(&tris, third, &points, &center, q),
            )?;
            for (f, l) in changed {
                // a face whose list changes gets a new id, so no two versions disagree on an id
                let data = FaceData { id: next_face, points: (!l.is_empty()).then(|| Arc::from(l)) };
                next_face += 1;
                complex.update_mut(&tri(f), data).map_err(|e| HullError::Internal(e.to_string()))?;
            }
            Ok((complex, next_face, discarded))
        });
        let (complex, next_face, discarded) = made?;
        let after = kernel::counts();
        let stats = HullStats {
            plane_side_tests: after.0 - before.0,
            flops: after.1 - before.1,
            dict_ops: cmp.dict_ops,
            key_comparisons: cmp.key_comparisons,
            points_discarded: discarded,
            ..HullStats::default()
        };
        let seed = edit.reseed.unwrap_or_else(|| self.inner.seed ^ (step as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15));
        Ok(Construction::new(
            Some((self.clone(), step)),
            edit.summary(),
            frame,
            step,
            complex,
            next_face,
            seed,
            self.inner.retention,
            stats,
            0,
        ))
    }

    /// Several futures of version `step` built at once on the rayon thread pool. The shared
    /// versions are not copied and not changed.
    #[must_use]
    pub fn fork_many(&self, step: usize, edits: &[Edit]) -> Vec<Result<History<B>, HullError>> {
        #[cfg(feature = "parallel")]
        let r = edits.par_iter().map(|e| self.fork(step, e)).collect();
        #[cfg(not(feature = "parallel"))]
        let r = edits.iter().map(|e| self.fork(step, e)).collect();
        r
    }

    /// The id the next face made after version `step` gets.
    fn next_face_after(&self, step: usize) -> Result<u32, HullError> {
        let inner = &self.inner;
        if step < inner.start {
            let (p, _) = inner.parent.as_ref().ok_or_else(|| HullError::Internal("no parent".into()))?;
            return p.next_face_after(step).map(|x| x.max(self.max_face_id_bound()));
        }
        if step == inner.start {
            return Ok(inner.base_next_face.max(self.max_face_id_bound()));
        }
        let r = &inner.records[step - inner.start - 1];
        Ok((r.first_face_id + r.added.len() as u32).max(self.max_face_id_bound()))
    }

    /// An id above every face id used anywhere in this history, so a fork's new ids are fresh.
    fn max_face_id_bound(&self) -> u32 {
        let inner = &self.inner;
        let own = inner.records.last().map_or(inner.base_next_face, |r| r.first_face_id + r.added.len() as u32);
        own.max(inner.base_next_face)
    }

    /// The hull of the union of the points of two snapshots, built from the first: the second's
    /// hull vertices and pending points (its only points that can be extreme in the union) are
    /// added to the first as new points. Returns the new history and, for each added point, its
    /// index in `other`'s point array.
    ///
    /// # Errors
    /// As [`fork`](Self::fork).
    pub fn union_with(&self, step: usize, other: &Snapshot<B>) -> Result<(History<B>, Vec<u32>), HullError> {
        let mut origin: Vec<u32> = other.vertices();
        origin.extend(other.pending().into_iter().map(|(q, _)| q));
        origin.sort_unstable();
        origin.dedup();
        let add_points = origin.iter().map(|&i| other.points()[i as usize]).collect();
        let h = self.fork(step, &Edit { add_points, ..Edit::default() })?;
        Ok((h, origin))
    }
}

/// Faces added and removed between two versions.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Diff {
    /// Faces in the target version and not in the source (smallest index first).
    pub added: Vec<[u32; 3]>,
    /// Faces in the source version and not in the target.
    pub removed: Vec<[u32; 3]>,
}

/// The rotation of a face with its smallest index first.
#[must_use]
pub fn canon(f: [u32; 3]) -> [u32; 3] {
    let i = (0..3).min_by_key(|&i| f[i]).unwrap_or(0);
    [f[i], f[(i + 1) % 3], f[(i + 2) % 3]]
}

fn face_points<B: Backend>(c: &HullComplex<B>, f: [u32; 3]) -> Vec<u32> {
    c.data(&tri(f)).map(|d| d.points().to_vec()).unwrap_or_default()
}

/// The face through which the ray from `c` through `q` leaves the hull: a walk across the faces
/// (each step towards the ray's side), falling back to a scan of all faces.
/// The faces of `complex` in map order.
fn triangles<B: Backend>(complex: &HullComplex<B>) -> Result<Vec<[u32; 3]>, HullError> {
    Ok(complex
        .simplices(2)
        .map_err(|e| HullError::Internal(e.to_string()))?
        .iter()
        .map(|t| {
            let v = t.vertices();
            [v[0].id(), v[1].id(), v[2].id()]
        })
        .collect())
}

/// The face of `tris` (a closed hull, in map order) through which the ray from `c` through `q`
/// leaves: a walk from the first face, each step across an edge that the ray is beyond (chosen at
/// random among them), then a scan. `third(a, b)` is the third vertex of the face on edge `(a, b)`.
pub(crate) fn locate_in(
    tris: &[[u32; 3]],
    third: impl Fn(u32, u32) -> Option<u32>,
    pts: &[Point],
    c: &Point,
    q: &Point,
) -> Result<[u32; 3], HullError> {
    let at = |i: u32| &pts[i as usize];
    let mut f = *tris.first().ok_or_else(|| HullError::Internal("empty hull".into()))?;
    let mut rng = SplitMix64::new(u64::from(f[0]) ^ 0x5eed);
    for _ in 0..4 * tris.len() + 16 {
        let bad: Vec<usize> = (0..3).filter(|&k| orient(c, at(f[k]), at(f[(k + 1) % 3]), q) < 0).collect();
        if bad.is_empty() {
            return Ok(f);
        }
        let k = bad[rng.below(bad.len())];
        let (a, b) = (f[k], f[(k + 1) % 3]);
        let w = third(b, a).ok_or_else(|| HullError::Internal("open hull".into()))?;
        f = [b, a, w];
    }
    tris.iter()
        .copied()
        .find(|f| (0..3).all(|k| orient(c, at(f[k]), at(f[(k + 1) % 3]), q) >= 0))
        .ok_or_else(|| HullError::Internal("no face contains the ray".into()))
}

/// An edit of the pending points, checked and laid out: the future's points in both numberings,
/// the states of the old points at the fork step, the pending points to drop from their faces and
/// the points to insert (moved and added ones), internal indices.
pub(crate) struct EditPlan {
    pub(crate) frame: Frame,
    pub(crate) states: Vec<PointState>,
    pub(crate) drop: Vec<u32>,
    pub(crate) insert: Vec<u32>,
}

/// [`EditPlan`] for `edit` applied to the points of `base` whose states are `states`.
pub(crate) fn plan_edit(base: &Frame, states: Vec<PointState>, edit: &Edit) -> Result<EditPlan, HullError> {
    let old_n = base.input_points.len();
    let perm = base.perm.extended(edit.add_points.len());
    // both numberings of the edited points; edit indices are input indices
    let mut input_points: Vec<Point> = base.input_points.to_vec();
    let mut points: Vec<Point> = base.points.to_vec();
    for &(i, p) in &edit.move_points {
        if (i as usize) < old_n {
            input_points[i as usize] = p;
            points[perm.to_internal[i as usize] as usize] = crate::kernel::scale_point(&p, base.scale);
        }
    }
    input_points.extend_from_slice(&edit.add_points);
    points.extend(edit.add_points.iter().map(|p| crate::kernel::scale_point(p, base.scale)));
    validate(&input_points)?;
    {
        // a point named twice (removed and moved, or moved twice) has no one meaning
        let mut named: Vec<u32> =
            edit.remove_points.iter().chain(edit.move_points.iter().map(|(i, _)| i)).copied().collect();
        named.sort_unstable();
        if let Some(w) = named.windows(2).find(|w| w[0] == w[1]) {
            return Err(HullError::NamedTwice(w[0] as usize));
        }
    }
    // the edited set scaled as a build of it would be: a power of two is exact and the exact
    // predicates do not see it, so the base's surface is the same in the new scale, and points
    // far beyond the base's range cannot overflow (nor far below it underflow) its products
    let scale = crate::kernel::scale_exponent(&input_points);
    let center = if scale == base.scale {
        base.center
    } else {
        for (j, q) in points.iter_mut().enumerate() {
            *q = crate::kernel::scale_point(&input_points[perm.to_input[j] as usize], scale);
        }
        crate::kernel::scale_point(&base.center, scale - base.scale)
    };
    let internal = |i: u32| if (i as usize) < old_n { perm.internal(i) } else { None };
    let state_of = |i: u32| internal(i).and_then(|k| states.get(k as usize).copied());
    let mut drop: Vec<u32> = Vec::new();
    for &i in edit.remove_points.iter().chain(edit.move_points.iter().map(|(i, _)| i)) {
        match state_of(i) {
            Some(PointState::Pending(_)) => drop.extend(internal(i)),
            Some(s) => return Err(HullError::NotPending { index: i as usize, state: s.name() }),
            None => return Err(HullError::NotPending { index: i as usize, state: "not a point" }),
        }
    }
    let insert: Vec<u32> = edit
        .move_points
        .iter()
        .filter_map(|(i, _)| internal(*i))
        .chain((old_n..points.len()).map(|i| i as u32))
        .collect();
    let mut removed: Vec<u32> = base.removed.to_vec();
    removed.extend(edit.remove_points.iter().filter_map(|&i| internal(i)));
    removed.sort_unstable();
    removed.dedup();
    let ext = crate::kernel::extent(points.iter().chain([&center]));
    let frame = Frame {
        points: points.into(),
        input_points: input_points.into(),
        perm: Arc::new(perm),
        removed: removed.into(),
        center,
        ext,
        scale,
    };
    Ok(EditPlan { frame, states, drop, insert })
}

/// A face and its new point list.
pub(crate) type FaceList = ([u32; 3], Vec<u32>);

/// The new point lists of the faces an edit changes, sorted by face (smallest vertex first), and
/// the number of inserted points found inside the hull. `face_points(f)` is face `f`'s list now;
/// `locate(q)` the face `q`'s ray from the center leaves through.
pub(crate) fn edited_lists(
    points: &[Point],
    states: &[PointState],
    drop: &[u32],
    insert: &[u32],
    mut face_points: impl FnMut([u32; 3]) -> Vec<u32>,
    mut locate: impl FnMut(&Point) -> Result<[u32; 3], HullError>,
) -> Result<(Vec<FaceList>, u64), HullError> {
    let mut lists: HashMap<[u32; 3], Vec<u32>> = HashMap::new();
    for &i in drop {
        if let Some(PointState::Pending(f)) = states.get(i as usize).copied() {
            lists.entry(canon(f)).or_insert_with(|| face_points(f)).retain(|&q| q != i);
        }
    }
    let mut discarded = 0;
    let at = |i: u32| &points[i as usize];
    for &q in insert {
        let f = locate(at(q))?;
        if orient(at(f[0]), at(f[1]), at(f[2]), at(q)) > 0 {
            lists.entry(canon(f)).or_insert_with(|| face_points(f)).push(q);
        } else {
            discarded += 1;
        }
    }
    let mut changed: Vec<_> = lists.into_iter().collect();
    changed.sort_unstable_by_key(|(f, _)| *f);
    Ok((changed, discarded))
}
