//! The full version history of a build, on any [`FaceStore`]: every step an immutable snapshot,
//! futures forked from any step, unions, and futures built in parallel. Written once for both
//! stores: `History` (= `History<Lean>`, the fast engine) and `History<ComplexStore<B>>` (the
//! paper's complex on backend `B`, [`crate::reference`]).
//!
//! Representation: one store per history, frozen and shared once the build is done; each kept
//! version is a root into it (16 bytes on the lean store; a whole persistent complex sharing its
//! nodes on the complex store). A fork shares its parent's arenas chunk by chunk and writes its
//! own; dropping a history drops what only it holds. Steps are kept as lean records (a shared
//! `u32` buffer), expanded on demand.

use crate::dist::SplitMix64;
use crate::engine::{self, ChangedFaces, FaceRead, FaceStore, LeanRecord, Put, Scratch, lean::Lean};
use crate::kernel::{self, Center};
use crate::options::{
    BuildOptions, Clock, Diff, Edit, EditPlan, FaceIndex, Frame, HullStats, Light, NEXT_FUTURE_ID, PointState, Ranked,
    Retention, StepCounters, canon, edited_lists, internal_order, locate_all, map_record, named_points, plan_edit,
    scaled_input,
};
use crate::setup::{Degenerate, StepRecord, initial_simplex, tetrahedron, validate};
use crate::{HullComplex, HullError, Point};
use ptri_complex::backend::Trie;
#[cfg(feature = "parallel")]
use rayon::prelude::*;
use std::sync::Arc;
use std::sync::atomic::Ordering;

mod apart;
mod changes;
mod compact;
mod construction;
mod cursor;
mod file;
mod futures;
mod rounds;
mod tape;
#[cfg(test)]
mod tests;

pub use changes::StepSummary;
pub(crate) use changes::{Changes, Lineage};
pub use construction::{LOOK_EVERY, Watch};
pub use cursor::{Cursor, Patch};

/// The versions a history keeps: every `every`-th step's (dense, from `first`), and the last one.
struct Kept<V> {
    every: usize,
    first: usize,
    versions: Vec<V>,
    last: Option<(usize, V)>,
}

impl<V: Clone> Kept<V> {
    fn new(retention: Retention, start: usize) -> Kept<V> {
        let every = match retention {
            Retention::None => 0,
            Retention::Every(k) => k.get(),
        };
        let first = start.checked_div(every).map_or(usize::MAX, |q| (q + 1) * every);
        Kept { every, first, versions: Vec::new(), last: None }
    }

    /// The version kept at `step`, if any.
    fn get(&self, step: usize) -> Option<V> {
        if let Some((s, v)) = &self.last
            && *s == step
        {
            return Some(v.clone());
        }
        if self.every == 0 || step < self.first || !step.is_multiple_of(self.every) {
            return None;
        }
        self.versions.get((step - self.first) / self.every).cloned()
    }

    /// The nearest kept version before `step` (not the last one), with its step.
    fn before(&self, step: usize) -> Option<(usize, V)> {
        if self.every == 0 || step <= self.first {
            return None;
        }
        let j = (step - 1) / self.every * self.every;
        self.versions.get((j - self.first) / self.every).map(|v| (j, v.clone()))
    }
}

/// What a future is before its first own step, the same in its construction and its history.
struct Origin<S: FaceStore> {
    /// Which arenas its versions live in (what [`Snapshot::changes_to`] needs).
    lineage: Arc<Lineage>,
    parent: Option<(History<S>, usize)>,
    edit_summary: String,
    frame: Frame,
    /// The version at step `start` (0 for a root history, the fork step for a future).
    start: usize,
    base: S::Version,
    /// The fork changed no face at its start: version `start` is the parent's, shared.
    base_is_parents: bool,
    base_next_face: u32,
    seed: u64,
    retention: Retention,
    light: Light,
    initial_discarded: u64,
}

struct Inner<S: FaceStore> {
    id: u32,
    o: Origin<S>,
    /// Built to the end: its last version has no pending point.
    complete: bool,
    surface: Arc<S>,
    records: Vec<LeanRecord>,
    rec_buf: Vec<u32>,
    kept: Kept<S::Version>,
    stats: HullStats,
    per_step: Vec<StepCounters>,
}

/// The history of a hull build: versions 0 (the first tetrahedron) to `len() - 1` (the hull).
///
/// Cheap to clone (an `Arc`), `Send + Sync`. Forks share the versions before their fork step.
///
/// | operation | cost |
/// |---|---|
/// | [`snapshot(k)`](History::snapshot) | O(1) for a kept version; else O(k mod K) replayed steps |
/// | [`record(k)`](History::record) | O(fork depth + size of the step) |
/// | [`fork(k, edit)`](History::fork) | O(n) set-up plus the build of the new future |
pub struct History<S: FaceStore = Lean> {
    inner: Arc<Inner<S>>,
}

impl<S: FaceStore> Clone for History<S> {
    fn clone(&self) -> Self {
        History { inner: Arc::clone(&self.inner) }
    }
}

/// One version of a hull: its faces (with their pending points) at one step. Immutable and cheap
/// to clone.
pub struct Snapshot<S: FaceStore = Lean> {
    surface: Arc<S>,
    lineage: Arc<Lineage>,
    version: S::Version,
    step: usize,
    frame: Frame,
    record: Option<Arc<StepRecord>>,
}

impl<S: FaceStore> Clone for Snapshot<S> {
    fn clone(&self) -> Self {
        Snapshot {
            surface: Arc::clone(&self.surface),
            lineage: Arc::clone(&self.lineage),
            version: self.version.clone(),
            step: self.step,
            frame: self.frame.clone(),
            record: self.record.clone(),
        }
    }
}

impl<S: FaceStore> Snapshot<S> {
    /// The step number of this version.
    #[must_use]
    pub fn step(&self) -> usize {
        self.step
    }
    /// The stored version itself (a root into the store, or the whole complex).
    #[must_use]
    pub fn version(&self) -> &S::Version {
        &self.version
    }
    /// The input points of its history (indexed by input index).
    #[must_use]
    #[allow(clippy::misnamed_getters)] // `frame.points` is the internal order
    pub fn points(&self) -> &Arc<[Point]> {
        &self.frame.input_points
    }
    /// The points in the internal numbering.
    #[must_use]
    pub fn internal_points(&self) -> &Arc<[Point]> {
        &self.frame.points
    }
    /// The input index of internal vertex id `v`.
    #[must_use]
    pub fn input_index(&self, v: u32) -> u32 {
        self.frame.perm.input(v)
    }
    /// The center (strictly inside every version), in input coordinates; for a sliver first
    /// tetrahedron's symbolic center ([`kernel::Center`]) a double point on or near it.
    #[must_use]
    pub fn center(&self) -> Point {
        kernel::scale_point(&self.frame.center.approx(), -self.frame.scale)
    }
    /// The center in internal coordinates (those of [`internal_points`](Self::internal_points):
    /// the input scaled by a power of two where it lies beyond 2^±100).
    #[must_use]
    pub fn internal_center(&self) -> Center {
        self.frame.center
    }
    /// What the step that made this version did (`None` for version 0), in input indices.
    #[must_use]
    pub fn record(&self) -> Option<StepRecord> {
        self.record.as_deref().map(|r| map_record(r, &self.frame.perm))
    }
    /// Whether `other` is the very same stored version (the same arenas and root): what a fork's
    /// shared past gives, without a copy.
    #[must_use]
    pub fn shares_storage_with(&self, other: &Snapshot<S>) -> bool {
        Arc::ptr_eq(&self.surface, &other.surface) && S::same_version(&self.version, &other.version)
    }
    /// The triangle on the oriented edge `(a, b)` (internal ids): its third vertex and face id.
    #[must_use]
    pub fn find_edge(&self, a: u32, b: u32) -> Option<(u32, u32)> {
        self.surface.find_edge(&self.version, a, b).map(|(w, f)| (w, S::face_id(&f)))
    }
    /// Calls `f(face, face id)` for every face (internal ids, smallest first), in map order.
    pub fn for_each_face(&self, f: &mut dyn FnMut([u32; 3], u32)) {
        self.surface.for_each_face(&self.version, &mut |t, g| f(t, S::face_id(g)));
    }
    /// Calls `f(face, its pending points)` for every face (internal ids), in map order.
    pub fn for_each_face_points(&self, f: &mut dyn FnMut([u32; 3], &[u32])) {
        let s = &*self.surface;
        s.for_each_face(&self.version, &mut |t, g| f(t, s.points(g)));
    }
    /// This version as the paper's generic complex (internal ids, each face's data its id and
    /// pending points), for the complex's own API and for the verifier: borrowed on the complex
    /// store, made in O(n log n) on the lean one.
    #[must_use]
    pub fn as_complex(&self) -> std::borrow::Cow<'_, HullComplex<S::Backend>> {
        self.surface.as_complex(&self.version)
    }
    /// The faces, counter-clockwise from outside, each once (smallest index first), sorted.
    #[must_use]
    pub fn faces(&self) -> Vec<[u32; 3]> {
        let perm = &self.frame.perm;
        let mut out = Vec::with_capacity(S::face_count(&self.version));
        self.for_each_face(&mut |f, _| out.push(canon(perm.face(f))));
        out.sort_unstable();
        out
    }
    /// The number of faces.
    #[must_use]
    pub fn face_count(&self) -> usize {
        S::face_count(&self.version)
    }
    /// The hull's vertices (input indices), ascending.
    #[must_use]
    pub fn vertices(&self) -> Vec<u32> {
        let mut v: Vec<u32> =
            self.surface.vertex_ids(&self.version).into_iter().map(|v| self.frame.perm.input(v)).collect();
        v.sort_unstable();
        v
    }
    /// The number of hull vertices.
    #[must_use]
    pub fn vertex_count(&self) -> usize {
        S::vertex_count(&self.version)
    }
    /// Every pending point with the face it waits on (input indices), sorted.
    #[must_use]
    pub fn pending(&self) -> Vec<(u32, [u32; 3])> {
        self.frame.input_pending(self.internal_pending())
    }
    /// Every pending point with its face, internal numbering, in map order.
    #[must_use]
    pub fn internal_pending(&self) -> Vec<(u32, [u32; 3])> {
        let mut out = Vec::new();
        self.for_each_face_points(&mut |f, pts| out.extend(pts.iter().map(|&q| (q, f))));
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
        self.frame.internal_states(self.surface.vertex_ids(&self.version), self.internal_pending())
    }
    /// Whether this is the final hull (no pending points).
    #[must_use]
    pub fn is_complete(&self) -> bool {
        let mut done = true;
        self.for_each_face_points(&mut |_, pts| done &= pts.is_empty());
        done
    }
}

impl Snapshot<Lean> {
    /// The pending points of face id `id` (internal numbering).
    #[must_use]
    pub fn face_points(&self, id: u32) -> &[u32] {
        self.surface.face_points(id)
    }
    /// This version as the paper's generic complex on the trie (see
    /// [`as_complex`](Snapshot::as_complex)). O(n log n).
    #[must_use]
    pub fn to_complex(&self) -> HullComplex<Trie> {
        self.as_complex().into_owned()
    }
}

/// Version `step` (after `start`, not kept) replayed from the nearest kept version before it on a
/// fork of `surface`: the fork and the version.
fn replay<S: FaceStore>(
    surface: &S,
    records: &[LeanRecord],
    kept: &Kept<S::Version>,
    start: usize,
    base: &S::Version,
    frame: &Frame,
    step: usize,
) -> Result<(S, S::Version), HullError> {
    let (from, mut ver) = kept.before(step).unwrap_or_else(|| (start, base.clone()));
    let mut surface = surface.fork();
    let mut scratch = Scratch::<S>::default();
    let mut buf = Vec::new();
    for r in &records[from - start..step - start] {
        let (_, id0) = surface
            .find_edge(&ver, r.first_face[0], r.first_face[1])
            .ok_or_else(|| HullError::Internal(format!("face {:?} of a replayed step", r.first_face)))?;
        buf.clear();
        let space = engine::Space { pts: &frame.points, c: &frame.center, ext: &frame.ext };
        let source = engine::Source { p: r.light, f0: r.first_face, face0: id0 };
        engine::step(&mut surface, &mut ver, space, source, r.first_face_id, &mut scratch, &mut buf)?;
    }
    surface.freeze();
    Ok((surface, ver))
}

/// A built hull: a 3D polytope with its history, or the lower-dimensional result.
pub enum Hull<S: FaceStore = Lean> {
    /// At least four affinely independent points: a closed triangulated surface.
    Polytope(History<S>),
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
pub fn build(points: impl Into<Arc<[Point]>>, opts: &BuildOptions) -> Result<Hull, HullError> {
    build_on::<Lean>(points, opts)
}

/// [`build`] on store `S` (the complex on a backend of its own, say: [`crate::reference`]).
///
/// # Errors
/// As [`build`].
pub fn build_on<S: FaceStore>(points: impl Into<Arc<[Point]>>, opts: &BuildOptions) -> Result<Hull<S>, HullError> {
    Ok(match start_build_on::<S>(points, opts)? {
        Started::Construction(c) => Hull::Polytope(c.finish()?),
        Started::Degenerate(d) => Hull::Degenerate(d),
    })
}

/// A build that has been set up: a [`Construction`] to advance, or the lower-dimensional result.
pub enum Started<S: FaceStore = Lean> {
    /// Four affinely independent points: steps to take.
    Construction(Box<Construction<S>>),
    /// Fewer than four distinct points, or all collinear or coplanar.
    Degenerate(Degenerate),
}

/// Like [`build`], but returns the construction before its first step.
///
/// # Errors
/// As [`build`].
pub fn start_build(points: impl Into<Arc<[Point]>>, opts: &BuildOptions) -> Result<Started, HullError> {
    start_build_on::<Lean>(points, opts)
}

/// [`start_build`] on store `S`.
///
/// # Errors
/// As [`build`].
pub fn start_build_on<S: FaceStore>(
    points: impl Into<Arc<[Point]>>,
    opts: &BuildOptions,
) -> Result<Started<S>, HullError> {
    Ok(match set_up(points.into())? {
        Ok(s) => Started::Construction(Box::new(s.construction(opts.seed, opts.retention, opts.light)?)),
        Err(d) => Started::Degenerate(d),
    })
}

/// What a build starts from, before its first step: the frame, the first tetrahedron's faces (as
/// the store is given them) with their point lists, and the counters of the set-up.
pub(crate) struct SetUp {
    pub(crate) frame: Frame,
    pub(crate) faces: [[u32; 3]; 4],
    pub(crate) lists: [Vec<u32>; 4],
    pub(crate) discarded: u64,
    pub(crate) init: HullStats,
}

/// The set-up of a build of `input_points` (the geometry before the first step), or the
/// lower-dimensional result.
pub(crate) fn set_up(input_points: Arc<[Point]>) -> Result<Result<SetUp, Degenerate>, HullError> {
    validate(&input_points)?;
    let (k, scaled) = scaled_input(&input_points);
    let t = match initial_simplex(&scaled) {
        Ok(t) => t,
        Err(d) => return Ok(Err(d)),
    };
    let started = Clock::now();
    let (points, t, perm) = internal_order(&scaled, t);
    let before = kernel::counts();
    let (faces, center) = tetrahedron(&points, t);
    let (lists, discarded) = engine::assign_initial(&points, &faces, &center, &t);
    let after = kernel::counts();
    let mut init = HullStats {
        plane_side_tests: after.0 - before.0,
        flops: after.1 - before.1,
        points_discarded: discarded,
        faces_created: 4,
        ..HullStats::default()
    };
    init.build_ms = started.ms();
    let ext = kernel::extent(points.iter().chain([&center.at]));
    let frame = Frame { points, input_points, perm, removed: Arc::from([]), center, ext, scale: k };
    Ok(Ok(SetUp { frame, faces, lists, discarded, init }))
}

impl SetUp {
    /// The construction of the build this set-up starts, on store `S`.
    pub(crate) fn construction<S: FaceStore>(
        self,
        seed: u64,
        retention: Retention,
        light: Light,
    ) -> Result<Construction<S>, HullError> {
        let started = Clock::now();
        let SetUp { frame, faces, lists, discarded, mut init } = self;
        let mut surface = S::default();
        let mut ver = S::empty_version();
        let mut scratch = S::Scratch::default();
        S::begin_count(&mut scratch);
        for (k, (f, l)) in faces.iter().zip(lists).enumerate() {
            surface.put_face(&mut ver, (*f, k as u32, &l), Put::New, &mut scratch)?;
        }
        surface.freeze();
        let (dict_ops, key_comparisons) = S::counted(&scratch);
        init.dict_ops = dict_ops;
        init.key_comparisons = key_comparisons;
        init.build_ms += started.ms();
        let mut c = Construction::new(
            Lineage::root(),
            None,
            String::from("root"),
            frame,
            0,
            surface,
            ver,
            4,
            seed,
            retention,
            init,
            discarded,
            None,
        );
        c.o.light = light;
        Ok(c)
    }
}

/// A build in progress: [`advance`](Construction::advance) it some steps at a time, then
/// [`finish`](Construction::finish) it into a [`History`].
pub struct Construction<S: FaceStore = Lean> {
    o: Origin<S>,
    stats: HullStats,
    surface: S,
    ver: S::Version,
    next_face: u32,
    rng: SplitMix64,
    /// Faces that have points, with their handles.
    nonempty: FaceIndex<S::Face>,
    scratch: Scratch<S>,
    records: Vec<LeanRecord>,
    rec_buf: Vec<u32>,
    kept: Kept<S::Version>,
    per_step: Vec<StepCounters>,
    cumulative: StepCounters,
    done: bool,
    /// Bytes this build may hold ([`set_max_bytes`](Self::set_max_bytes)).
    max_bytes: Option<u64>,
    /// Threads that plan rounds of steps ([`set_threads`](Self::set_threads)); 1: one step at a time.
    threads: usize,
    /// Steps a round plans, and a scratch for each.
    round: rounds::Round<S>,
    /// With threads: rounds of steps planned in parallel ([`set_rounds`](Self::set_rounds)) rather
    /// than the store written on a thread apart.
    rounds: bool,
    /// The mirror of a build whose store is written on a thread apart (lean store only).
    mirrored: Option<Box<apart::Mirrored>>,
    /// Another thread's view of the build ([`set_watch`](Self::set_watch)).
    watch: Option<Arc<Watch>>,
}

impl<S: FaceStore> History<S> {
    /// The number of versions (steps + 1).
    #[must_use]
    pub fn len(&self) -> usize {
        self.inner.o.start + self.inner.records.len() + 1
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
    pub fn parent(&self) -> Option<(&History<S>, usize)> {
        self.inner.o.parent.as_ref().map(|(h, s)| (h, *s))
    }

    /// What the fork changed ("root" for a first build).
    #[must_use]
    pub fn edit_summary(&self) -> &str {
        &self.inner.o.edit_summary
    }

    /// The input points of this future (the parent's, edited), indexed by input index.
    #[must_use]
    #[allow(clippy::misnamed_getters)]
    pub fn points(&self) -> &Arc<[Point]> {
        &self.inner.o.frame.input_points
    }

    /// The center point, in input coordinates.
    #[must_use]
    pub fn center(&self) -> Point {
        kernel::scale_point(&self.inner.o.frame.center.approx(), -self.inner.o.frame.scale)
    }

    /// The counters of this future's own build.
    #[must_use]
    pub fn stats(&self) -> HullStats {
        self.inner.stats
    }

    /// The seed this future's random choices use.
    #[must_use]
    pub fn seed(&self) -> u64 {
        self.inner.o.seed
    }

    /// The retention policy.
    #[must_use]
    pub fn retention(&self) -> Retention {
        self.inner.o.retention
    }

    /// The light-source rule (its forks use the same).
    #[must_use]
    pub fn light(&self) -> Light {
        self.inner.o.light
    }

    /// Points discarded when assigning points to the first tetrahedron (root histories).
    #[must_use]
    pub fn initial_discarded(&self) -> u64 {
        self.inner.o.initial_discarded
    }

    /// Cumulative counters after each of this future's own steps.
    #[must_use]
    pub fn step_counters(&self) -> &[StepCounters] {
        &self.inner.per_step
    }

    /// Bytes held by this history's arenas (chunks shared with a parent counted in full).
    #[must_use]
    pub fn surface_bytes(&self) -> usize {
        self.inner.surface.bytes()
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
        Ok(map_record(&r, &self.inner.o.frame.perm))
    }

    fn lean_record(&self, step: usize) -> Result<(LeanRecord, &[u32]), HullError> {
        self.check(step)?;
        if step == 0 {
            return Err(HullError::StepOutOfRange { step, len: self.len() });
        }
        let inner = &self.inner;
        if step <= inner.o.start {
            let (p, _) = inner.o.parent.as_ref().ok_or_else(|| HullError::Internal("no parent".into()))?;
            return p.lean_record(step);
        }
        Ok((inner.records[step - inner.o.start - 1], &inner.rec_buf))
    }

    pub(crate) fn internal_record(&self, step: usize) -> Result<StepRecord, HullError> {
        let (r, buf) = self.lean_record(step)?;
        Ok(r.expand(buf))
    }

    /// Version `step` of the hull.
    ///
    /// # Errors
    /// [`HullError::StepOutOfRange`] beyond the history.
    pub fn snapshot(&self, step: usize) -> Result<Snapshot<S>, HullError> {
        self.check(step)?;
        let inner = &self.inner;
        if step < inner.o.start || (step == inner.o.start && inner.o.base_is_parents) {
            let (p, _) = inner.o.parent.as_ref().ok_or_else(|| HullError::Internal("no parent".into()))?;
            return p.snapshot(step);
        }
        let record = if step == 0 { None } else { Some(Arc::new(self.internal_record(step)?)) };
        let make = |surface: Arc<S>, lineage: Arc<Lineage>, version: S::Version| Snapshot {
            surface,
            lineage,
            version,
            step,
            frame: inner.o.frame.clone(),
            record: record.clone(),
        };
        if step == inner.o.start {
            return Ok(make(Arc::clone(&inner.surface), Arc::clone(&inner.o.lineage), inner.o.base.clone()));
        }
        if let Some(v) = inner.kept.get(step) {
            return Ok(make(Arc::clone(&inner.surface), Arc::clone(&inner.o.lineage), v));
        }
        // replayed on a fork of the arenas: nodes of its own, so a lineage of its own
        let (surface, ver) =
            replay(&*inner.surface, &inner.records, &inner.kept, inner.o.start, &inner.o.base, &inner.o.frame, step)?;
        Ok(make(Arc::new(surface), Lineage::child(&inner.o.lineage), ver))
    }

    /// The final hull.
    #[must_use]
    pub fn last(&self) -> Snapshot<S> {
        self.snapshot(self.len() - 1).unwrap_or_else(|_| Snapshot {
            surface: Arc::clone(&self.inner.surface),
            lineage: Arc::clone(&self.inner.o.lineage),
            version: self.inner.o.base.clone(),
            step: self.inner.o.start,
            frame: self.inner.o.frame.clone(),
            record: None,
        })
    }

    /// The faces added and removed between versions `a` and `b` (in either direction).
    ///
    /// # Errors
    /// [`HullError::StepOutOfRange`] if either is beyond the history.
    pub fn diff(&self, a: usize, b: usize) -> Result<Diff, HullError> {
        self.check(a)?;
        self.check(b)?;
        let (sa, sb) = (self.snapshot(a)?, self.snapshot(b)?);
        match sa.changed_faces(&sb) {
            Some(d) => Ok(changes::input_diff(&d.removed, &d.added, &self.inner.o.frame.perm)),
            None => Diff::between(a, b, |s| self.record(s)),
        }
    }
}
