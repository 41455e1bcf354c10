//! A build in progress on any store: advancing it, its budget, finishing it into a History.

#[allow(clippy::wildcard_imports)]
use super::*;
use crate::engine::Tent;
use crate::setup::WorkCounts;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// Steps between two looks of a watched build ([`Construction::set_watch`]).
pub const LOOK_EVERY: usize = 256;

/// Another thread's view of a build ([`Construction::set_watch`]): how far it got, and a request to
/// stop. Shared by an `Arc`; atomics only, so that reading it never waits on the build.
#[derive(Debug, Default)]
pub struct Watch {
    considered: AtomicU64,
    stop: AtomicBool,
}

impl Watch {
    /// A watch of a build not yet looked at.
    #[must_use]
    pub fn new() -> Arc<Watch> {
        Arc::default()
    }

    /// The points the build had considered at its last look: its steps (one point each) and the
    /// points it discarded, counted as its [`HullStats`] count them.
    #[must_use]
    pub fn considered(&self) -> u64 {
        self.considered.load(Ordering::Relaxed)
    }

    /// Asks the build to stop at its next look.
    pub fn stop(&self) {
        self.stop.store(true, Ordering::Relaxed);
    }

    /// Whether [`stop`](Self::stop) was called.
    #[must_use]
    pub fn is_stopped(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }
}

impl<S: FaceStore> Construction<S> {
    #[allow(clippy::too_many_arguments)]
    pub(super) fn new(
        lineage: Arc<Lineage>,
        parent: Option<(History<S>, usize)>,
        edit_summary: String,
        frame: Frame,
        start: usize,
        surface: S,
        base: S::Version,
        next_face: u32,
        seed: u64,
        retention: Retention,
        stats: HullStats,
        initial_discarded: u64,
        nonempty: Option<Vec<([u32; 3], S::Face)>>,
    ) -> Self {
        let mut c = Construction {
            o: Origin {
                lineage,
                parent,
                edit_summary,
                frame,
                start,
                base: base.clone(),
                base_is_parents: false,
                base_next_face: next_face,
                seed,
                retention,
                light: Light::Random,
                initial_discarded,
            },
            stats,
            surface,
            ver: base.clone(),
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
            threads: 1,
            round: rounds::Round::default(),
            rounds: false,
            mirrored: None,
            watch: None,
        };
        // the faces that have points, in map order (the order the random choices index)
        match nonempty {
            Some(faces) => {
                for (f, g) in faces {
                    c.nonempty.insert(S::face_id(&g), f, g);
                }
            }
            None => {
                let mut faces = Vec::new();
                let s = &c.surface;
                s.for_each_face(&c.ver, &mut |f, g| {
                    if !s.points(g).is_empty() {
                        faces.push((f, g.clone()));
                    }
                });
                for (f, g) in faces {
                    c.nonempty.insert(S::face_id(&g), f, g);
                }
            }
        }
        c
    }

    /// The light source and its face: a random face that has points and a random point of it
    /// (or its furthest), or the pending point of lowest priority.
    pub(super) fn pick(&mut self) -> Option<(u32, [u32; 3], S::Face)> {
        let Construction { o, nonempty, rng, surface, .. } = self;
        pick_on(o, nonempty, rng, surface)
    }

    /// Ranks every face that has points (on the first pick: by then the build's rule is known).
    pub(super) fn rank_all(&mut self) {
        rank_all_on(&self.o, &mut self.nonempty, &self.surface);
    }
    /// Bytes this build holds: its arenas (shared chunks counted in full), step records and
    /// per-step counters.
    #[must_use]
    pub fn held_bytes(&self) -> u64 {
        held_by(&self.surface, &self.records, &self.rec_buf, &self.per_step)
    }

    /// Sets the memory budget: [`advance`](Self::advance) stops with
    /// [`HullError::OverBudget`] before a step once the build holds more than `max` bytes
    /// (checked every 64 steps and before the first). `None`: no budget.
    pub fn set_max_bytes(&mut self, max: Option<u64>) {
        self.max_bytes = max;
    }

    /// Lets another thread follow the build and stop it: every [`LOOK_EVERY`] steps (and before
    /// the first of each [`advance`](Self::advance)) the build notes in `watch` how many points it
    /// has considered, and stops with [`HullError::Cancelled`] once [`Watch::stop`] was called.
    /// The steps are the same watched or not. `None`: unwatched.
    pub fn set_watch(&mut self, watch: Option<Arc<Watch>>) {
        self.watch = watch;
    }

    /// Notes how far the build got in its watch; whether it was asked to stop.
    pub(super) fn looked(&self) -> bool {
        self.watch.as_ref().is_some_and(|w| {
            w.considered.store(self.stats.steps + self.stats.points_discarded, Ordering::Relaxed);
            w.stop.load(Ordering::Relaxed)
        })
    }

    pub(super) fn over_budget(&self) -> Option<HullError> {
        self.over_budget_at(self.held_bytes())
    }

    /// [`HullError::OverBudget`] if `held` bytes are over the budget.
    pub(super) fn over_budget_at(&self, held: u64) -> Option<HullError> {
        let limit = self.max_bytes?;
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

    pub(super) fn advance_inner(&mut self, max_steps: usize) -> Result<usize, HullError> {
        let points = Arc::clone(&self.o.frame.points);
        if cfg!(not(target_arch = "wasm32")) && self.records.capacity() == 0 && max_steps > 1 {
            // a build takes at most one step per point: room for all of them up front costs only
            // address space natively (pages are touched as steps fill them), and saves copying
            // the records, counters and record buffer as they grow (`finish` trims them)
            let most = points.len().min(max_steps);
            self.records.reserve(most);
            self.per_step.reserve(most);
            self.rec_buf.reserve(most * 20);
        }
        if self.threads > 1 {
            if !self.rounds
                && ptri_geom::apart::available()
                && let Some(c) = (self as &mut dyn std::any::Any).downcast_mut::<Construction<Lean>>()
            {
                return c.advance_apart(max_steps);
            }
            if self.o.light == Light::Priority {
                return self.advance_rounds(max_steps);
            }
        }
        let center = self.o.frame.center;
        let mut taken = 0;
        while taken < max_steps {
            if self.max_bytes.is_some()
                && self.records.len().is_multiple_of(64)
                && let Some(e) = self.over_budget()
            {
                return Err(e);
            }
            if (taken == 0 || self.records.len().is_multiple_of(LOOK_EVERY)) && self.looked() {
                return Err(HullError::Cancelled { steps: self.records.len() });
            }
            let Some((p, f0, id0)) = self.pick() else {
                self.finish_steps();
                break;
            };
            let t0 = kernel::counts().0;
            let space = engine::Space { pts: &points, c: &center, ext: &self.o.frame.ext };
            let source = engine::Source { p, f0, face0: id0 };
            let (rec, work) = engine::step(
                &mut self.surface,
                &mut self.ver,
                space,
                source,
                self.next_face,
                &mut self.scratch,
                &mut self.rec_buf,
            )?;
            let t1 = kernel::counts().0 - t0;
            let counted = S::counted(&self.scratch.store);
            let mut tent = std::mem::take(&mut self.scratch.tent);
            self.after_step(rec, work, &mut tent, counted, t1);
            self.scratch.tent = tent;
            taken += 1;
        }
        Ok(taken)
    }

    /// A step's bookkeeping once it is made: the faces that have points, the counters, the
    /// record, the version kept. `tests`: its plane-side tests.
    pub(super) fn after_step(
        &mut self,
        rec: LeanRecord,
        work: WorkCounts,
        tent: &mut Tent<S::Face>,
        (ops, keys): (u64, u64),
        tests: u64,
    ) {
        let Construction { nonempty, stats, next_face, surface, .. } = self;
        index_step(nonempty, stats, next_face, rec.horizon, work, tent, surface);
        self.stats.dict_ops += ops;
        self.stats.key_comparisons += keys;
        let Construction { o, surface, ver, records, kept, per_step, cumulative, .. } = self;
        keep_step(o.start, o.retention, surface, ver, records, kept, per_step, cumulative, rec, (ops, keys, tests));
    }

    /// The last version kept, once every point has been considered.
    pub(super) fn finish_steps(&mut self) {
        self.done = true;
        let last = self.o.start + self.records.len();
        if !self.records.is_empty() && self.kept.get(last).is_none() {
            // the final version is always kept
            self.surface.freeze();
            self.kept.last = Some((last, self.ver.clone()));
        }
    }

    /// Whether every point has been considered.
    #[must_use]
    pub fn is_done(&self) -> bool {
        self.done
    }

    /// The number of versions made so far (steps + 1, counting the shared past of a fork).
    #[must_use]
    pub fn len(&self) -> usize {
        self.o.start + self.records.len() + 1
    }

    /// Always false: there is at least the first version.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Points still pending (not yet on the hull or discarded).
    #[must_use]
    pub fn pending_count(&self) -> usize {
        self.nonempty.entries.iter().map(|(_, _, g)| self.surface.points(g).len()).sum()
    }

    /// What step `step` did, in input indices, for a step this construction has made.
    #[must_use]
    pub fn record(&self, step: usize) -> Option<StepRecord> {
        let i = step.checked_sub(self.o.start + 1)?;
        self.records.get(i).map(|r| map_record(&r.expand(&self.rec_buf), &self.o.frame.perm))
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
        self.surface.for_each_face(&self.o.base, &mut |f, _| out.push(canon(self.o.frame.perm.face(f))));
        out
    }

    /// The input points of the future it builds (a fork's: its parent's, edited), by input
    /// index: what [`History::points`] will be.
    #[must_use]
    #[allow(clippy::misnamed_getters)]
    pub fn points(&self) -> &Arc<[Point]> {
        &self.o.frame.input_points
    }

    /// What the fork changed ("root" for a first build): what [`History::edit_summary`] will be.
    #[must_use]
    pub fn edit_summary(&self) -> &str {
        &self.o.edit_summary
    }

    /// The history it was forked from and the step, or `None` for a first build: what
    /// [`History::parent`] will be.
    #[must_use]
    pub fn parent(&self) -> Option<(&History<S>, usize)> {
        self.o.parent.as_ref().map(|(h, s)| (h, *s))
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
    pub fn finish(mut self) -> Result<History<S>, HullError> {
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
    pub fn finish_here(mut self) -> History<S> {
        let last = self.o.start + self.records.len();
        if !self.records.is_empty() && self.kept.get(last).is_none() {
            self.surface.freeze();
            self.kept.last = Some((last, self.ver.clone()));
        }
        self.into_history()
    }

    pub(super) fn into_history(mut self) -> History<S> {
        self.surface.freeze();
        self.records.shrink_to_fit();
        self.rec_buf.shrink_to_fit();
        self.kept.versions.shrink_to_fit();
        self.per_step.shrink_to_fit();
        History {
            inner: Arc::new(Inner {
                id: NEXT_FUTURE_ID.fetch_add(1, Ordering::Relaxed),
                o: self.o,
                complete: self.done,
                surface: Arc::new(self.surface),
                records: self.records,
                rec_buf: self.rec_buf,
                kept: self.kept,
                stats: self.stats,
                per_step: self.per_step,
            }),
        }
    }
}

/// The light source and its face (see [`Construction::pick`]), the faces' points read on `r`.
pub(super) fn pick_on<S: FaceStore, R: FaceRead<Face = S::Face>>(
    o: &Origin<S>,
    nonempty: &mut FaceIndex<S::Face>,
    rng: &mut SplitMix64,
    r: &R,
) -> Option<(u32, [u32; 3], S::Face)> {
    if o.light == Light::Priority {
        if nonempty.ranked.is_none() {
            rank_all_on(o, nonempty, r);
        }
        let (q, (_, f, g)) = nonempty.lowest()?;
        return Some((q, *f, g.clone()));
    }
    let (_, f, g) = nonempty.random(rng)?;
    let pts = r.points(g);
    let q = match o.light {
        Light::Furthest => o.frame.furthest_above(*f, pts),
        _ => pts[rng.below(pts.len())],
    };
    Some((q, *f, g.clone()))
}

/// Ranks every face that has points, their points read on `r`.
fn rank_all_on<S: FaceStore, R: FaceRead<Face = S::Face>>(o: &Origin<S>, nonempty: &mut FaceIndex<S::Face>, r: &R) {
    nonempty.ranked = Some(Ranked::new(o.seed, &o.frame.perm));
    let ids: Vec<u32> = nonempty.entries.iter().map(|e| e.0).collect();
    for id in ids {
        rank_face_on(nonempty, id, r);
    }
}

/// Ranks face `id` (which has points) by its point of lowest priority.
fn rank_face_on<F: Clone, R: FaceRead<Face = F>>(nonempty: &mut FaceIndex<F>, id: u32, r: &R) {
    let Some((_, _, g)) = nonempty.get(id) else { return };
    let g = g.clone();
    nonempty.rank(id, r.points(&g));
}

/// The part of a step's bookkeeping that reads the surface: the faces that have points (their
/// points read on `r`) and the step's work; the next face id.
pub(super) fn index_step<F: Clone, R: FaceRead<Face = F>>(
    nonempty: &mut FaceIndex<F>,
    st: &mut HullStats,
    next_face: &mut u32,
    horizon: u32,
    work: WorkCounts,
    tent: &mut Tent<F>,
    r: &R,
) {
    *next_face += horizon;
    for &id in &tent.removed_with_points {
        nonempty.remove(id);
    }
    let ranked = nonempty.ranked.is_some();
    for (f, g) in tent.added_with_points.drain(..) {
        let id = R::face_id(&g);
        nonempty.insert(id, f, g);
        if ranked {
            rank_face_on(nonempty, id, r);
        }
    }
    st.steps += 1;
    st.faces_visited += work.faces_visited;
    st.points_discarded += work.points_discarded;
    st.point_moves += work.point_moves;
    st.faces_created += u64::from(horizon);
}

/// The part of a step's bookkeeping that keeps it: its record, its counters (the store's own
/// counts — the lean record's operations and trie nodes visited, or the paper's complex's
/// dictionary operations and key comparisons on its backend — and its plane-side tests), the
/// version if the retention keeps it.
#[allow(clippy::too_many_arguments)]
pub(super) fn keep_step<S: FaceStore>(
    start: usize,
    retention: Retention,
    surface: &mut S,
    ver: &S::Version,
    records: &mut Vec<LeanRecord>,
    kept: &mut Kept<S::Version>,
    per_step: &mut Vec<StepCounters>,
    cumulative: &mut StepCounters,
    rec: LeanRecord,
    (ops, keys, tests): (u64, u64, u64),
) {
    records.push(rec);
    let step = start + records.len();
    if retention.keeps(step) {
        surface.freeze();
        kept.versions.push(ver.clone());
    }
    cumulative.plane_side_tests += tests;
    cumulative.dict_ops += ops;
    cumulative.key_comparisons += keys;
    per_step.push(*cumulative);
}

/// Bytes a build holds: its store's arenas (shared chunks counted in full), step records and
/// per-step counters.
pub(super) fn held_by<S: FaceStore>(
    surface: &S,
    records: &Vec<LeanRecord>,
    rec_buf: &Vec<u32>,
    per_step: &Vec<StepCounters>,
) -> u64 {
    // in WASM a vector's capacity is memory taken; natively the records are reserved up front
    // as address space only, and their length is what is used
    let wasm = cfg!(target_arch = "wasm32");
    let n = |len: usize, cap: usize| if wasm { cap } else { len };
    (surface.bytes()
        + n(records.len(), records.capacity()) * std::mem::size_of::<LeanRecord>()
        + n(rec_buf.len(), rec_buf.capacity()) * 4
        + n(per_step.len(), per_step.capacity()) * std::mem::size_of::<StepCounters>()) as u64
}
