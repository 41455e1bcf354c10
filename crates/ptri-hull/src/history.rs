//! The full version history of a build on the fast engine: every step an immutable snapshot,
//! futures forked from any step, unions, and futures built in parallel.
//!
//! Representation: one [`Surface`] per history (the lean record of `ptri_complex::lean`), frozen
//! and shared once the build is done; each kept version is a 16-byte root into it. A fork shares
//! its parent's arenas chunk by chunk and writes its own; dropping a history drops what only it
//! holds. Steps are kept as lean records (a shared `u32` buffer), expanded on demand.

use crate::build::{Degenerate, StepRecord, initial_simplex, tetrahedron, validate};
use crate::dist::SplitMix64;
use crate::engine::{self, LeanRecord, Scratch, Surface};
use crate::kernel;
use crate::reference::{
    BuildOptions, Clock, Diff, Edit, EditPlan, FaceIndex, Frame, HullStats, Light, NEXT_FUTURE_ID, PointState,
    Retention, StepCounters, canon, edited_lists, internal_order, locate_in, map_record, plan_edit, scaled_input,
};
use crate::{HullComplex, HullError, Point};
use ptri_complex::backend::Trie;
use ptri_complex::lean::{NIL, Version};
use ptri_complex::{Simplex, Vertex};
#[cfg(feature = "parallel")]
use rayon::prelude::*;
use std::collections::HashMap;
use std::sync::Arc;
use std::sync::atomic::Ordering;

/// The versions a history keeps: every `every`-th step's (dense, from `first`), and the last one.
#[derive(Default)]
struct Kept {
    every: usize,
    first: usize,
    versions: Vec<Version>,
    last: Option<(usize, Version)>,
}

impl Kept {
    fn new(retention: Retention, start: usize) -> Kept {
        let every = match retention {
            Retention::None => 0,
            Retention::Every(k) => k.max(1),
        };
        let first = start.checked_div(every).map_or(usize::MAX, |q| (q + 1) * every);
        Kept { every, first, versions: Vec::new(), last: None }
    }

    /// The version kept at `step`, if any.
    fn get(&self, step: usize) -> Option<Version> {
        if let Some((s, v)) = self.last
            && s == step
        {
            return Some(v);
        }
        if self.every == 0 || step < self.first || !step.is_multiple_of(self.every) {
            return None;
        }
        self.versions.get((step - self.first) / self.every).copied()
    }

    /// The nearest kept version before `step` (not the last one), with its step.
    fn before(&self, step: usize) -> Option<(usize, Version)> {
        if self.every == 0 || step <= self.first {
            return None;
        }
        let j = (step - 1) / self.every * self.every;
        self.versions.get((j - self.first) / self.every).map(|&v| (j, v))
    }
}

struct Inner {
    id: u32,
    parent: Option<(History, usize)>,
    edit_summary: String,
    frame: Frame,
    start: usize,
    base: Version,
    /// The fork changed no face at its start: version `start` is the parent's, shared.
    base_is_parents: bool,
    base_next_face: u32,
    surface: Arc<Surface>,
    records: Vec<LeanRecord>,
    rec_buf: Vec<u32>,
    kept: Kept,
    retention: Retention,
    light: Light,
    seed: u64,
    stats: HullStats,
    per_step: Vec<StepCounters>,
    initial_discarded: u64,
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
pub struct History {
    inner: Arc<Inner>,
}

impl Clone for History {
    fn clone(&self) -> Self {
        History { inner: Arc::clone(&self.inner) }
    }
}

/// One version of a hull: its faces (with their pending points) at one step. Immutable and cheap
/// to clone.
#[derive(Clone)]
pub struct Snapshot {
    surface: Arc<Surface>,
    version: Version,
    step: usize,
    frame: Frame,
    record: Option<Arc<StepRecord>>,
}

impl Snapshot {
    /// The step number of this version.
    #[must_use]
    pub fn step(&self) -> usize {
        self.step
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
    /// The center (strictly inside every version), in input coordinates.
    #[must_use]
    pub fn center(&self) -> Point {
        kernel::scale_point(&self.frame.center, -self.frame.scale)
    }
    /// The center in internal coordinates (those of [`internal_points`](Self::internal_points):
    /// the input scaled by a power of two where it lies beyond 2^±100).
    #[must_use]
    pub fn internal_center(&self) -> Point {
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
    pub fn shares_storage_with(&self, other: &Snapshot) -> bool {
        Arc::ptr_eq(&self.surface, &other.surface) && self.version == other.version
    }
    /// The triangle on the oriented edge `(a, b)` (internal ids): its third vertex and face id.
    #[must_use]
    pub fn find_edge(&self, a: u32, b: u32) -> Option<(u32, u32)> {
        self.surface.store.find_edge(&self.version, a, b)
    }
    /// Calls `f(face, face id)` for every face (internal ids, smallest first), in map order.
    pub fn for_each_face(&self, f: &mut dyn FnMut([u32; 3], u32)) {
        self.surface.store.for_each_triangle(&self.version, f);
    }
    /// The pending points of face id `id` (internal numbering).
    #[must_use]
    pub fn face_points(&self, id: u32) -> &[u32] {
        self.surface.face_points(id)
    }
    /// This version as the paper's generic complex (internal ids, each face's data its id and
    /// pending points), for the complex's own API and for the verifier. O(n log n).
    #[must_use]
    pub fn to_complex(&self) -> HullComplex<Trie> {
        let mut c = HullComplex::<Trie>::empty();
        self.for_each_face(&mut |f, id| {
            let pts = self.face_points(id);
            let data = crate::FaceData { id, points: (!pts.is_empty()).then(|| Arc::from(pts)) };
            let t = Simplex::triangle(Vertex::from_id(f[0]), Vertex::from_id(f[1]), Vertex::from_id(f[2]));
            if let Ok(t) = t {
                let _ = c.add_mut(&t, data);
            }
        });
        c
    }
    /// The faces, counter-clockwise from outside, each once (smallest index first), sorted.
    #[must_use]
    pub fn faces(&self) -> Vec<[u32; 3]> {
        let perm = &self.frame.perm;
        let mut out = Vec::with_capacity(self.version.triangles());
        self.for_each_face(&mut |f, _| out.push(canon(perm.face(f))));
        out.sort_unstable();
        out
    }
    /// The number of faces.
    #[must_use]
    pub fn face_count(&self) -> usize {
        self.version.triangles()
    }
    /// The hull's vertices (input indices), ascending.
    #[must_use]
    pub fn vertices(&self) -> Vec<u32> {
        let mut v: Vec<u32> =
            self.surface.store.vertex_ids(&self.version).into_iter().map(|v| self.frame.perm.input(v)).collect();
        v.sort_unstable();
        v
    }
    /// The number of hull vertices.
    #[must_use]
    pub fn vertex_count(&self) -> usize {
        self.version.vertices()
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
    /// Every pending point with its face, internal numbering, in map order.
    #[must_use]
    pub fn internal_pending(&self) -> Vec<(u32, [u32; 3])> {
        let mut out = Vec::new();
        self.for_each_face(&mut |f, id| out.extend(self.face_points(id).iter().map(|&q| (q, f))));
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
        for v in self.surface.store.vertex_ids(&self.version) {
            s[v as usize] = PointState::OnHull;
        }
        for (q, f) in self.internal_pending() {
            s[q as usize] = PointState::Pending(f);
        }
        s
    }
    /// Whether this is the final hull (no pending points).
    #[must_use]
    pub fn is_complete(&self) -> bool {
        let mut done = true;
        self.for_each_face(&mut |_, id| done &= self.surface.face_run(id) == NIL);
        done
    }
}

/// A built hull: a 3D polytope with its history, or the lower-dimensional result.
pub enum Hull {
    /// At least four affinely independent points: a closed triangulated surface.
    Polytope(History),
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
pub fn build(points: impl Into<Arc<[Point]>>, opts: &BuildOptions) -> Result<Hull, HullError> {
    Ok(match start_build(points, opts)? {
        Started::Construction(c) => Hull::Polytope(c.finish()?),
        Started::Degenerate(d) => Hull::Degenerate(d),
    })
}

/// A build that has been set up: a [`Construction`] to advance, or the lower-dimensional result.
pub enum Started {
    /// Four affinely independent points: steps to take.
    Construction(Box<Construction>),
    /// Fewer than four distinct points, or all collinear or coplanar.
    Degenerate(Degenerate),
}

/// Like [`build`], but returns the construction before its first step.
///
/// # Errors
/// As [`build`].
pub fn start_build(points: impl Into<Arc<[Point]>>, opts: &BuildOptions) -> Result<Started, HullError> {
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
    let (faces, center) = tetrahedron(&points, t)?;
    let (lists, discarded) = engine::assign_initial(&points, &faces, &center, &t);
    let mut surface = Surface::default();
    let mut ver = Version::empty();
    for (k, (f, l)) in faces.iter().zip(lists).enumerate() {
        surface.store.add_triangle(&mut ver, *f, k as u32);
        surface.set_face(k as u32, &l);
    }
    surface.freeze();
    let after = kernel::counts();
    let mut init = HullStats {
        plane_side_tests: after.0 - before.0,
        flops: after.1 - before.1,
        dict_ops: 12,
        points_discarded: discarded,
        faces_created: 4,
        ..HullStats::default()
    };
    init.build_ms = started.ms();
    let ext = kernel::extent(points.iter().chain([&center]));
    let frame = Frame { points, input_points, perm, removed: Arc::from([]), center, ext, scale: k };
    let mut c = Construction::new(
        None,
        String::from("root"),
        frame,
        0,
        surface,
        ver,
        4,
        opts.seed,
        opts.retention,
        init,
        discarded,
    );
    c.light = opts.light;
    Ok(Started::Construction(Box::new(c)))
}

/// A build in progress: [`advance`](Construction::advance) it some steps at a time, then
/// [`finish`](Construction::finish) it into a [`History`].
pub struct Construction {
    parent: Option<(History, usize)>,
    edit_summary: String,
    frame: Frame,
    start: usize,
    base: Version,
    base_is_parents: bool,
    base_next_face: u32,
    seed: u64,
    retention: Retention,
    light: Light,
    stats: HullStats,
    initial_discarded: u64,
    surface: Surface,
    ver: Version,
    next_face: u32,
    rng: SplitMix64,
    /// Faces that have points, with their points runs.
    nonempty: FaceIndex<u32>,
    scratch: Scratch,
    records: Vec<LeanRecord>,
    rec_buf: Vec<u32>,
    kept: Kept,
    per_step: Vec<StepCounters>,
    cumulative: StepCounters,
    done: bool,
    /// Bytes this build may hold ([`set_max_bytes`](Self::set_max_bytes)).
    max_bytes: Option<u64>,
}

impl Construction {
    #[allow(clippy::too_many_arguments)]
    fn new(
        parent: Option<(History, usize)>,
        edit_summary: String,
        frame: Frame,
        start: usize,
        surface: Surface,
        base: Version,
        next_face: u32,
        seed: u64,
        retention: Retention,
        stats: HullStats,
        initial_discarded: u64,
    ) -> Self {
        let mut c = Construction {
            parent,
            edit_summary,
            frame,
            start,
            base,
            base_is_parents: false,
            base_next_face: next_face,
            seed,
            retention,
            light: Light::Random,
            stats,
            initial_discarded,
            surface,
            ver: base,
            next_face,
            rng: SplitMix64::new(seed),
            nonempty: FaceIndex::default(),
            scratch: Scratch::default(),
            records: Vec::new(),
            rec_buf: Vec::new(),
            kept: Kept::new(retention, start),
            per_step: Vec::new(),
            cumulative: StepCounters::default(),
            done: false,
            max_bytes: None,
        };
        let mut faces = Vec::new();
        c.surface.store.for_each_triangle(&c.ver, &mut |f, id| faces.push((f, id)));
        for (f, id) in faces {
            let run = c.surface.face_run(id);
            if run != NIL {
                c.nonempty.insert(id, f, run);
            }
        }
        c
    }

    /// A random face that has points, and a random point of it.
    fn pick(&mut self) -> Option<(u32, [u32; 3], u32)> {
        let &(id, f, run) = self.nonempty.random(&mut self.rng)?;
        let pts = self.surface.points.get(run);
        let q = match self.light {
            Light::Random => pts[self.rng.below(pts.len())],
            Light::Furthest => {
                let at = |i: u32| &self.frame.points[i as usize];
                let plane = kernel::Plane::new(at(f[0]), at(f[1]), at(f[2]), &self.frame.ext);
                let mut best = (f64::NEG_INFINITY, pts[0]);
                for &q in pts {
                    let h = plane.height(at(q));
                    if h > best.0 {
                        best = (h, q);
                    }
                }
                best.1
            }
        };
        Some((q, f, id))
    }

    /// Bytes this build holds: its arenas (shared chunks counted in full), step records and
    /// per-step counters.
    #[must_use]
    pub fn held_bytes(&self) -> u64 {
        // in WASM a vector's capacity is memory taken; natively the records are reserved up front
        // as address space only, and their length is what is used
        let wasm = cfg!(target_arch = "wasm32");
        let n = |len: usize, cap: usize| if wasm { cap } else { len };
        (self.surface.bytes()
            + n(self.records.len(), self.records.capacity()) * std::mem::size_of::<LeanRecord>()
            + n(self.rec_buf.len(), self.rec_buf.capacity()) * 4
            + n(self.per_step.len(), self.per_step.capacity()) * std::mem::size_of::<StepCounters>()) as u64
    }

    /// Sets the memory budget: [`advance`](Self::advance) stops with
    /// [`HullError::OverBudget`] before a step once the build holds more than `max` bytes
    /// (checked every 64 steps and before the first). `None`: no budget.
    pub fn set_max_bytes(&mut self, max: Option<u64>) {
        self.max_bytes = max;
    }

    fn over_budget(&self) -> Option<HullError> {
        let limit = self.max_bytes?;
        let held = self.held_bytes();
        if held <= limit {
            return None;
        }
        let steps = self.records.len();
        let per_step = held / (steps as u64).max(1);
        Some(HullError::OverBudget { steps, held, limit, need: per_step * self.pending_count() as u64 })
    }

    /// Takes up to `max_steps` more steps; returns how many it took (fewer only at the end).
    ///
    /// # Errors
    /// [`HullError::OverBudget`] at the memory budget (the construction stays as it was after its
    /// last step: finish it, or raise the budget and go on); an internal inconsistency
    /// ([`HullError::Internal`]): a bug.
    pub fn advance(&mut self, max_steps: usize) -> Result<usize, HullError> {
        let started = Clock::now();
        let before = kernel::counts();
        let r = self.advance_inner(max_steps);
        let after = kernel::counts();
        self.stats.plane_side_tests += after.0 - before.0;
        self.stats.flops += after.1 - before.1;
        self.stats.build_ms += started.ms();
        r
    }

    fn advance_inner(&mut self, max_steps: usize) -> Result<usize, HullError> {
        let points = Arc::clone(&self.frame.points);
        let center = self.frame.center;
        if cfg!(not(target_arch = "wasm32")) && self.records.capacity() == 0 && max_steps > 1 {
            // a build takes at most one step per point: room for all of them up front costs only
            // address space natively (pages are touched as steps fill them), and saves copying
            // the records, counters and record buffer as they grow (`finish` trims them)
            let most = points.len().min(max_steps);
            self.records.reserve(most);
            self.per_step.reserve(most);
            self.rec_buf.reserve(most * 20);
        }
        let mut taken = 0;
        while taken < max_steps {
            if self.max_bytes.is_some()
                && self.records.len().is_multiple_of(64)
                && let Some(e) = self.over_budget()
            {
                return Err(e);
            }
            let Some((p, f0, id0)) = self.pick() else {
                self.done = true;
                let last = self.start + self.records.len();
                if !self.records.is_empty() && self.kept.get(last).is_none() {
                    // the final version is always kept
                    self.surface.freeze();
                    self.kept.last = Some((last, self.ver));
                }
                break;
            };
            let t0 = kernel::counts().0;
            let (rec, work) = engine::step(
                &mut self.surface,
                &mut self.ver,
                &points,
                &center,
                &self.frame.ext,
                p,
                f0,
                id0,
                self.next_face,
                &mut self.scratch,
                &mut self.rec_buf,
            )?;
            self.next_face += rec.horizon;
            for k in 0..self.scratch.removed_with_points.len() {
                let id = self.scratch.removed_with_points[k];
                self.nonempty.remove(id);
            }
            for k in 0..self.scratch.added_with_points.len() {
                let (f, id, run) = self.scratch.added_with_points[k];
                self.nonempty.insert(id, f, run);
            }
            let st = &mut self.stats;
            st.steps += 1;
            st.faces_visited += work.faces_visited;
            st.points_discarded += work.points_discarded;
            st.point_moves += work.point_moves;
            st.faces_created += u64::from(rec.horizon);
            // operations on the lean record (its trie is not a search tree: no key comparisons;
            // the reference engine counts the paper's)
            let ops = self.scratch.dict_ops;
            st.dict_ops += ops;
            self.records.push(rec);
            let step = self.start + self.records.len();
            let keep = self.retention.keeps(step);
            if keep {
                self.surface.freeze();
                self.kept.versions.push(self.ver);
            }
            self.cumulative.plane_side_tests += kernel::counts().0 - t0;
            self.cumulative.dict_ops += ops;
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
        self.nonempty.entries.iter().map(|&(_, _, run)| self.surface.points.get(run).len()).sum()
    }

    /// What step `step` did, in input indices, for a step this construction has made.
    #[must_use]
    pub fn record(&self, step: usize) -> Option<StepRecord> {
        let i = step.checked_sub(self.start + 1)?;
        self.records.get(i).map(|r| map_record(&r.expand(&self.rec_buf), &self.frame.perm))
    }

    /// The counters so far.
    #[must_use]
    pub fn stats(&self) -> HullStats {
        self.stats
    }

    /// The faces of the version this construction started from, in input indices.
    #[must_use]
    pub fn base_faces(&self) -> Vec<[u32; 3]> {
        let mut out = Vec::new();
        self.surface.store.for_each_triangle(&self.base, &mut |f, _| out.push(canon(self.frame.perm.face(f))));
        out
    }

    /// Bytes held by this construction's arenas so far (shared chunks counted in full).
    #[must_use]
    pub fn surface_bytes(&self) -> usize {
        self.surface.bytes()
    }

    /// Runs to the end and returns the history.
    ///
    /// # Errors
    /// As [`advance`](Self::advance).
    pub fn finish(mut self) -> Result<History, HullError> {
        if !self.done {
            self.advance(usize::MAX)?;
        }
        Ok(self.into_history())
    }

    /// The history of the steps taken so far, without taking more (after
    /// [`HullError::OverBudget`], say): every version up to the last step, its last version kept;
    /// its last snapshot has the points still pending ([`Snapshot::is_complete`] is false until
    /// the build is done).
    #[must_use]
    pub fn finish_here(mut self) -> History {
        let last = self.start + self.records.len();
        if !self.records.is_empty() && self.kept.get(last).is_none() {
            self.surface.freeze();
            self.kept.last = Some((last, self.ver));
        }
        self.into_history()
    }

    fn into_history(mut self) -> History {
        self.surface.freeze();
        self.records.shrink_to_fit();
        self.rec_buf.shrink_to_fit();
        self.kept.versions.shrink_to_fit();
        self.per_step.shrink_to_fit();
        History {
            inner: Arc::new(Inner {
                id: NEXT_FUTURE_ID.fetch_add(1, Ordering::Relaxed),
                parent: self.parent,
                edit_summary: self.edit_summary,
                frame: self.frame,
                start: self.start,
                base: self.base,
                base_is_parents: self.base_is_parents,
                base_next_face: self.base_next_face,
                surface: Arc::new(self.surface),
                records: self.records,
                rec_buf: self.rec_buf,
                kept: self.kept,
                retention: self.retention,
                light: self.light,
                seed: self.seed,
                stats: self.stats,
                per_step: self.per_step,
                initial_discarded: self.initial_discarded,
            }),
        }
    }
}

impl History {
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
    pub fn parent(&self) -> Option<(&History, usize)> {
        self.inner.parent.as_ref().map(|(h, s)| (h, *s))
    }

    /// What the fork changed ("root" for a first build).
    #[must_use]
    pub fn edit_summary(&self) -> &str {
        &self.inner.edit_summary
    }

    /// The input points of this future (the parent's, edited), indexed by input index.
    #[must_use]
    #[allow(clippy::misnamed_getters)]
    pub fn points(&self) -> &Arc<[Point]> {
        &self.inner.frame.input_points
    }

    /// The center point, in input coordinates.
    #[must_use]
    pub fn center(&self) -> Point {
        kernel::scale_point(&self.inner.frame.center, -self.inner.frame.scale)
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

    /// The light-source rule (its forks use the same).
    #[must_use]
    pub fn light(&self) -> Light {
        self.inner.light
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
        Ok(map_record(&r, &self.inner.frame.perm))
    }

    fn lean_record(&self, step: usize) -> Result<(LeanRecord, &[u32]), HullError> {
        self.check(step)?;
        if step == 0 {
            return Err(HullError::StepOutOfRange { step, len: self.len() });
        }
        let inner = &self.inner;
        if step <= inner.start {
            let (p, _) = inner.parent.as_ref().ok_or_else(|| HullError::Internal("no parent".into()))?;
            return p.lean_record(step);
        }
        Ok((inner.records[step - inner.start - 1], &inner.rec_buf))
    }

    fn internal_record(&self, step: usize) -> Result<StepRecord, HullError> {
        let (r, buf) = self.lean_record(step)?;
        Ok(r.expand(buf))
    }

    /// Version `step` of the hull.
    ///
    /// # Errors
    /// [`HullError::StepOutOfRange`] beyond the history.
    pub fn snapshot(&self, step: usize) -> Result<Snapshot, HullError> {
        self.check(step)?;
        let inner = &self.inner;
        if step < inner.start || (step == inner.start && inner.base_is_parents) {
            let (p, _) = inner.parent.as_ref().ok_or_else(|| HullError::Internal("no parent".into()))?;
            return p.snapshot(step);
        }
        let record = if step == 0 { None } else { Some(Arc::new(self.internal_record(step)?)) };
        let make = |surface: Arc<Surface>, version: Version| Snapshot {
            surface,
            version,
            step,
            frame: inner.frame.clone(),
            record: record.clone(),
        };
        if step == inner.start {
            return Ok(make(Arc::clone(&inner.surface), inner.base));
        }
        let i = step - inner.start - 1;
        if let Some(v) = inner.kept.get(step) {
            return Ok(make(Arc::clone(&inner.surface), v));
        }
        // replay from the nearest kept version before it, on a fork of the arenas
        let (from, mut ver) = inner.kept.before(step).unwrap_or((inner.start, inner.base));
        let mut surface = inner.surface.fork();
        let mut scratch = Scratch::default();
        let mut buf = Vec::new();
        for r in &inner.records[from - inner.start..=i] {
            let (_, id0) = surface
                .store
                .find_edge(&ver, r.first_face[0], r.first_face[1])
                .ok_or_else(|| HullError::Internal(format!("face {:?} of a replayed step", r.first_face)))?;
            buf.clear();
            engine::step(
                &mut surface,
                &mut ver,
                &inner.frame.points,
                &inner.frame.center,
                &inner.frame.ext,
                r.light,
                r.first_face,
                id0,
                r.first_face_id,
                &mut scratch,
                &mut buf,
            )?;
        }
        surface.freeze();
        Ok(make(Arc::new(surface), ver))
    }

    /// The final hull.
    #[must_use]
    pub fn last(&self) -> Snapshot {
        self.snapshot(self.len() - 1).unwrap_or_else(|_| Snapshot {
            surface: Arc::clone(&self.inner.surface),
            version: self.inner.base,
            step: self.inner.start,
            frame: self.inner.frame.clone(),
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
    ///
    /// # Errors
    /// [`HullError::StepOutOfRange`]; [`HullError::NotPending`] for an edit of a point that is not
    /// pending; input errors for bad new coordinates.
    pub fn fork(&self, step: usize, edit: &Edit) -> Result<History, HullError> {
        self.fork_start(step, edit)?.finish()
    }

    /// Like [`fork`](Self::fork), but returns the construction of the future before its first
    /// step.
    ///
    /// # Errors
    /// As [`fork`](Self::fork).
    pub fn fork_start(&self, step: usize, edit: &Edit) -> Result<Construction, HullError> {
        let snap = self.snapshot(step)?;
        let EditPlan { frame, states, drop, insert } = plan_edit(&snap.frame, snap.internal_states(), edit)?;
        let points = Arc::clone(&frame.points);
        let center = frame.center;
        let before = kernel::counts();
        let mut surface = snap.surface.fork();
        let mut ver = snap.version;
        let mut next_face = self.next_face_after(step)?;
        let mut tris = Vec::with_capacity(ver.triangles());
        surface.store.for_each_triangle(&ver, &mut |t, _| tris.push(t));
        let (changed, discarded) = edited_lists(
            &points,
            &states,
            &drop,
            &insert,
            |f| {
                surface
                    .store
                    .find_edge(&ver, f[0], f[1])
                    .map(|(_, id)| surface.face_points(id).to_vec())
                    .unwrap_or_default()
            },
            |q| locate_in(&tris, |a, b| surface.store.find_edge(&ver, a, b).map(|(w, _)| w), &points, &center, q),
        )?;
        let mut dict_ops = 0;
        for (f, l) in changed {
            // a face whose list changes gets a new id, so no two versions disagree on an id
            surface.set_face(next_face, &l);
            if !surface.store.update_data(&mut ver, f, next_face) {
                return Err(HullError::Internal(format!("face {f:?} of an edit is not in the hull")));
            }
            next_face += 1;
            dict_ops += 4;
        }
        surface.freeze();
        let after = kernel::counts();
        let stats = HullStats {
            plane_side_tests: after.0 - before.0,
            flops: after.1 - before.1,
            dict_ops,
            points_discarded: discarded,
            ..HullStats::default()
        };
        let seed = edit.reseed.unwrap_or_else(|| self.inner.seed ^ (step as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15));
        let mut c = Construction::new(
            Some((self.clone(), step)),
            edit.summary(),
            frame,
            step,
            surface,
            ver,
            next_face,
            seed,
            self.inner.retention,
            stats,
            0,
        );
        c.light = self.inner.light;
        c.base_is_parents = ver == snap.version
            && edit.add_points.is_empty()
            && edit.remove_points.is_empty()
            && edit.move_points.is_empty();
        Ok(c)
    }

    /// Several futures of version `step` built at once on the rayon thread pool.
    #[must_use]
    pub fn fork_many(&self, step: usize, edits: &[Edit]) -> Vec<Result<History, HullError>> {
        #[cfg(feature = "parallel")]
        let r = edits.par_iter().map(|e| self.fork(step, e)).collect();
        #[cfg(not(feature = "parallel"))]
        let r = edits.iter().map(|e| self.fork(step, e)).collect();
        r
    }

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
        Ok((r.first_face_id + r.horizon).max(self.max_face_id_bound()))
    }

    fn max_face_id_bound(&self) -> u32 {
        let inner = &self.inner;
        let own = inner.records.last().map_or(inner.base_next_face, |r| r.first_face_id + r.horizon);
        own.max(inner.base_next_face)
    }

    /// The hull of the union of the points of two snapshots, built from the first.
    ///
    /// # Errors
    /// As [`fork`](Self::fork).
    pub fn union_with(&self, step: usize, other: &Snapshot) -> Result<(History, Vec<u32>), HullError> {
        let (c, origin) = self.union_start(step, other)?;
        Ok((c.finish()?, origin))
    }

    /// Like [`union_with`](Self::union_with), but returns the construction before its first step
    /// (to build it within a memory budget, say).
    ///
    /// # Errors
    /// As [`union_with`](Self::union_with).
    pub fn union_start(&self, step: usize, other: &Snapshot) -> Result<(Construction, Vec<u32>), HullError> {
        let mut origin: Vec<u32> = other.vertices();
        origin.extend(other.pending().into_iter().map(|(q, _)| q));
        origin.sort_unstable();
        origin.dedup();
        let add_points = origin.iter().map(|&i| other.points()[i as usize]).collect();
        let c = self.fork_start(step, &Edit { add_points, ..Edit::default() })?;
        Ok((c, origin))
    }
}
