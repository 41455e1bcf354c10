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
    Degenerate, FaceData, HullComplex, Scratch, StepRecord, apply_step, initial_simplex, tetrahedron, tri, validate,
};
use crate::dist::SplitMix64;
use crate::kernel::Center;
use crate::kernel::{self, orient};
use crate::{HullError, Point};
use ptri_complex::backend::{Backend, Trie};
use ptri_complex::{OptionError, Vertex, counters};
#[cfg(feature = "parallel")]
use rayon::prelude::*;
use std::collections::HashMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicU32, Ordering};

mod construction;
mod edit;
mod history;
pub(crate) use edit::{edited_lists, locate_all, named_points, plan_edit};

pub(crate) use ptri_geom::clock::Clock;

pub use ptri_geom::Retention;

/// How to build.
#[derive(Clone, Debug)]
pub struct BuildOptions {
    /// Seed of the random choices (which face, which point). Same seed, same input: same history.
    pub seed: u64,
    /// Which versions to keep.
    pub retention: Retention,
    /// Which point of the random face is the light source (both engines, the same rule).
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
    type Err = OptionError;
    fn from_str(s: &str) -> Result<Self, OptionError> {
        match s {
            "random" => Ok(Light::Random),
            "furthest" => Ok(Light::Furthest),
            _ => Err(OptionError::word("light", s, "'random' or 'furthest'")),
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

pub(crate) use ptri_geom::morton::order3 as morton_order;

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
    pub(crate) center: Center,
    /// [`kernel::extent`](crate::kernel::extent) of the points and the center.
    pub(crate) ext: Point,
    /// `points` and `center` are the input scaled by `2^scale` ([`crate::kernel::scale_exponent`]).
    pub(crate) scale: i32,
}

impl Frame {
    /// The point of `pts` furthest above face `f` (the furthest light, both engines' rule: the
    /// plane's height in floating point, a choice and never a decision; ties by list order).
    pub(crate) fn furthest_above(&self, f: [u32; 3], pts: &[u32]) -> u32 {
        let at = |i: u32| &self.points[i as usize];
        let plane = crate::kernel::Plane::new(at(f[0]), at(f[1]), at(f[2]), &self.ext);
        let mut best = (f64::NEG_INFINITY, pts[0]);
        for &q in pts {
            let h = plane.height(at(q));
            if h > best.0 {
                best = (h, q);
            }
        }
        best.1
    }

    /// Internal pending points with their faces, in input indices, sorted.
    pub(crate) fn input_pending(&self, internal: Vec<(u32, [u32; 3])>) -> Vec<(u32, [u32; 3])> {
        let perm = &self.perm;
        let mut out: Vec<(u32, [u32; 3])> = internal.into_iter().map(|(q, f)| (perm.input(q), perm.face(f))).collect();
        out.sort_unstable();
        out
    }

    /// Every point's state in the internal numbering: removed by an edit, on the hull (`hull`),
    /// pending on a face (`pending`), or else discarded.
    pub(crate) fn internal_states(
        &self,
        hull: impl IntoIterator<Item = u32>,
        pending: Vec<(u32, [u32; 3])>,
    ) -> Vec<PointState> {
        let mut s = vec![PointState::Discarded; self.points.len()];
        for &r in self.removed.iter() {
            s[r as usize] = PointState::Removed;
        }
        for v in hull {
            s[v as usize] = PointState::OnHull;
        }
        for (q, f) in pending {
            s[q as usize] = PointState::Pending(f);
        }
        s
    }

    /// Internal states in input indices (pending faces renumbered too).
    pub(crate) fn input_states(&self, internal: Vec<PointState>) -> Vec<PointState> {
        let perm = &self.perm;
        let mut out = vec![PointState::Discarded; internal.len()];
        for (i, st) in internal.into_iter().enumerate() {
            out[perm.input(i as u32) as usize] = match st {
                PointState::Pending(f) => PointState::Pending(perm.face(f)),
                s => s,
            };
        }
        out
    }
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
    light: Light,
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
    pub fn center(&self) -> Center {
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
        self.frame.input_pending(self.internal_pending())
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
        self.frame.input_states(self.internal_states())
    }
    /// The state of every point in the internal numbering.
    #[must_use]
    pub fn internal_states(&self) -> Vec<PointState> {
        self.frame.internal_states(self.complex.vertices().into_iter().map(|v| v.id()), self.internal_pending())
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
/// finite coordinate is accepted and every test on it is exact: sets beyond 2^±100 are scaled by
/// an exact power of two, and tests whose products would under- or overflow are decided in big
/// integers); [`HullError::TooManyPoints`].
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
        let (faces, center) = tetrahedron(&points, t);
        // the first assignment, written once for both engines (its filtered tests charged as the
        // exact ones they stand for)
        let (lists, discarded) = crate::engine::assign_initial(&points, &faces, &center, &t);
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
    let ext = crate::kernel::extent(points.iter().chain([&center.at]));
    let frame = Frame { points, input_points, perm, removed: Arc::from([]), center, ext, scale: k };
    let mut c =
        Construction::new(None, String::from("root"), frame, 0, complex, 4, opts.seed, opts.retention, init, discarded);
    c.light = opts.light;
    Ok(Started::Construction(Box::new(c)))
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
    light: Light,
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

    /// A random face that has points, and a point of it by `light` (and the face's data): the
    /// fast engine's rule, so both engines take the same steps.
    fn pick(&mut self, light: Light, frame: &Frame) -> Option<(u32, [u32; 3], FaceData)> {
        let (_, f, d) = self.nonempty.random(&mut self.rng)?;
        let pts = d.points();
        let q = match light {
            Light::Random => pts[self.rng.below(pts.len())],
            Light::Furthest => frame.furthest_above(*f, pts),
        };
        Some((q, *f, d.clone()))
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

impl Diff {
    /// The change from version `a` to version `b` (either way round), from the records of the
    /// steps between them.
    pub(crate) fn between(
        a: usize,
        b: usize,
        record: impl Fn(usize) -> Result<StepRecord, HullError>,
    ) -> Result<Diff, HullError> {
        let (lo, hi) = (a.min(b), a.max(b));
        let mut count: HashMap<[u32; 3], i32> = HashMap::new();
        for s in lo + 1..=hi {
            let r = record(s)?;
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

/// An edit of the pending points, checked and laid out: the future's points in both numberings,
/// the pending points to drop from their faces (with the face each waits on) and the points to
/// insert (moved and added ones), internal indices.
pub(crate) struct EditPlan {
    pub(crate) frame: Frame,
    pub(crate) drop: Vec<(u32, [u32; 3])>,
    pub(crate) insert: Vec<u32>,
}

/// A face and its new point list.
pub(crate) type FaceList = ([u32; 3], Vec<u32>);
