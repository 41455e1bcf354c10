//! Rounds of steps planned on several threads at once, committed exactly as the serial build
//! with [`Light::Priority`] takes them (Blelloch, Gu, Shun, Sun, *Randomized Incremental Convex
//! Hull is Highly Parallel*, SPAA 2020: a face depends only on the faces across its edges).
//!
//! A round takes the next `k` candidates by priority (each the lowest point of a face that has
//! points, lowest first) and plans each one's step on the current version, which a plan only
//! reads (its lit faces, arcs, pushed points and horizon: [`engine::plan`]). Then it takes the
//! serial build's steps one after another: the next is the pending point of lowest priority,
//! either the next candidate or a point on a face raised in this round (that step is made on the
//! spot). A candidate whose face a step of the round removed is dropped (its point is on a new
//! face, ranked). A candidate's plan still holds when none of its lit faces was removed or
//! bordered by a step of the round and none of the faces across its horizon was removed (a
//! step's new faces are reached only across its own horizon); else it is planned again on the
//! current version. So version `k` is the serial build's version `k`, face for face and id for
//! id, whatever the threads did; a plan's counters are charged only when it is committed, its
//! dictionary lookups counted again where the version they were counted on has changed under
//! them.

#[allow(clippy::wildcard_imports)]
use super::*;
use crate::engine::Stamps;

/// The buffers of a round: a scratch per planned step, how many steps the next round plans, and
/// what the round's steps changed.
pub(super) struct Round<S: FaceStore> {
    scratch: Vec<Scratch<S>>,
    /// The buffers of the round planned while this one is taken.
    spare: Vec<Scratch<S>>,
    k: usize,
    marks: Marks,
    /// Steps made on the spot (planned again, or not candidates).
    pub(super) on_the_spot: u64,
}

impl<S: FaceStore> Default for Round<S> {
    fn default() -> Self {
        Round { scratch: Vec::new(), spare: Vec::new(), k: 2, marks: Marks::default(), on_the_spot: 0 }
    }
}

/// The most steps a round plans.
const MOST: usize = 512;

/// A candidate: (priority, point, face id).
type Cand = (u64, u32, u32);

impl<S: FaceStore> Construction<S> {
    /// Sets the threads of the build: the same steps and versions as one thread. 1 (the
    /// default): one step at a time. More: on the lean store, each step planned on this thread
    /// and made on the store by a thread apart (a second core natively, a thread of the host's
    /// pool in WebAssembly; one thread where there is none, or with a memory budget); or, with
    /// [`set_rounds`](Self::set_rounds) or on the paper's complex, rounds of steps planned on the
    /// current rayon pool ([`Light::Priority`] only; natively; without the `parallel` feature
    /// one plan after another).
    pub fn set_threads(&mut self, threads: usize) {
        self.threads = threads.max(1);
    }

    /// With more than one thread ([`set_threads`](Self::set_threads)): plan rounds of steps in
    /// parallel ([`Light::Priority`] only) rather than write the lean store on a thread apart
    /// while this one plans each step on a mirror of the surface (the default, any light). The
    /// versions are the one-thread build's either way; on two cores the rounds are the slower.
    pub fn set_rounds(&mut self, rounds: bool) {
        self.rounds = rounds;
    }

    /// [`advance`](Self::advance) by rounds of steps planned in parallel. With every version kept,
    /// while one round's steps are taken (on this thread) the next round is planned on a fork of
    /// the version the round began on (on the others): its plans are checked against both
    /// rounds' steps.
    pub(super) fn advance_rounds(&mut self, max_steps: usize) -> Result<usize, HullError> {
        if self.nonempty.ranked.is_none() {
            self.rank_all();
        }
        let mut taken = 0;
        let mut ready: Option<RoundPlan<S>> = None;
        let result = loop {
            if taken >= max_steps {
                break Ok(());
            }
            if self.looked() {
                break Err(HullError::Cancelled { steps: self.records.len() });
            }
            let now = match ready.take() {
                Some(r) => r,
                None => {
                    let (cands, jobs) = self.pop_candidates(self.round.k.min(max_steps - taken));
                    if cands.is_empty() {
                        self.finish_steps();
                        break Ok(());
                    }
                    let mut slots = std::mem::take(&mut self.round.scratch);
                    let plans = Planner::of(self).plan(&self.surface, &self.ver, &jobs, &mut slots);
                    // planned on the version its own steps begin from
                    RoundPlan { cands, plans, slots, since: self.round.marks.epoch + 1 }
                }
            };
            let room = max_steps - taken;
            // the next round is planned on a fork while this one is taken only where every
            // version is kept: elsewhere the store rewrites the nodes of versions not kept in
            // place, and each write to a chunk the fork shares would copy the chunk
            let next_k = if self.o.retention == Retention::FULL {
                self.round.k.min(room.saturating_sub(now.cands.len()))
            } else {
                0
            };
            // the next round's candidates lie above this round's: an entry below them (a point of a
            // face raised by the last round) stays in the ranking, where this round's steps find it
            let floor = now.cands.last().map_or((0, 0), |c| (c.0, c.1));
            let aside = self.pop_below(floor);
            let (next, jobs) = self.pop_candidates(next_k);
            for c in aside {
                self.nonempty.put_back(c);
            }
            let since = self.round.marks.epoch + 1;
            let (r, next) = if next.is_empty() {
                (self.take_round(now, room), None)
            } else {
                let fork = self.surface.fork();
                let ver = self.ver.clone();
                let mut slots = std::mem::take(&mut self.round.spare);
                let planner = Planner::of(self);
                // this round's steps are taken on whichever thread the pool gives them: their
                // plane-side tests are counted there and carried back here
                let ((r, counts), plans) = join(
                    || kernel::counted_apart(|| self.take_round(now, room)),
                    || planner.plan(&fork, &ver, &jobs, &mut slots),
                );
                kernel::add_counts(counts);
                (r, Some(RoundPlan { cands: next, plans, slots, since }))
            };
            match r {
                Ok((done, None)) => {
                    taken += done;
                    ready = next;
                }
                Ok((done, Some(e))) => {
                    taken += done;
                    ready = next;
                    break Err(e);
                }
                Err(e) => break Err(e),
            }
        };
        // a round planned and not taken: its candidates go back to the ranking
        if let Some(r) = ready {
            for &c in &r.cands {
                self.nonempty.put_back(c);
            }
            self.round.spare = r.slots;
        }
        result.map(|()| taken)
    }

    /// The entries of the ranking below `(priority, point)`, off it.
    fn pop_below(&mut self, floor: (u64, u32)) -> Vec<Cand> {
        let mut below = Vec::new();
        while let Some(e) = self.nonempty.peek_lowest()
            && (e.0, e.1) < floor
        {
            below.extend(self.nonempty.pop_lowest());
        }
        below
    }

    /// The next `k` candidates by priority, off the ranking, and their steps to plan.
    fn pop_candidates(&mut self, k: usize) -> (Vec<Cand>, Vec<Job<S>>) {
        let mut cands = Vec::with_capacity(k);
        let mut jobs = Vec::with_capacity(k);
        while cands.len() < k {
            let Some(c) = self.nonempty.pop_lowest() else { break };
            let (_, f, g) = self.nonempty.get(c.2).expect("a ranked face has points");
            jobs.push((c.1, *f, g.clone()));
            cands.push(c);
        }
        (cands, jobs)
    }

    /// Takes the serial build's next steps from a round's plans (at most `room`); returns how
    /// many, and the memory budget's error if it stopped them. Candidates not reached go back.
    fn take_round(&mut self, round: RoundPlan<S>, room: usize) -> Result<(usize, Option<HullError>), HullError> {
        let RoundPlan { cands, plans, slots, since } = round;
        let cands = &cands[..];
        self.round.scratch = slots;
        self.round.marks.begin(since);
        let spot0 = self.round.on_the_spot;
        let mut done = 0;
        let mut stop = None;
        let mut plans = plans.into_iter().enumerate();
        let mut next = plans.next();
        'round: while let Some((i, r)) = next.take() {
            let c = cands[i];
            // the serial build's steps before this one: points of faces raised in this round
            loop {
                if done == room || {
                    stop = self.budget_check();
                    stop.is_some()
                } {
                    next = Some((i, r));
                    break 'round;
                }
                match self.nonempty.peek_lowest() {
                    Some(e) if (e.0, e.1) < (c.0, c.1) => {
                        let e = self.nonempty.pop_lowest().expect("peeked");
                        self.step_on_the_spot(e)?;
                        done += 1;
                    }
                    _ => break,
                }
            }
            if self.nonempty.get(c.2).is_none() {
                // its face is gone: its point is on a new face, ranked
                next = plans.next();
                continue;
            }
            let (plan, counts) = r?;
            let sc = &self.round.scratch[i];
            let holds = sc.lit[..plan.n].iter().all(|l| {
                let id = S::face_id(l.face());
                !self.round.marks.removed.contains(id) && !self.round.marks.bordered.contains(id)
            }) && sc.across.iter().all(|&id| !self.round.marks.removed.contains(id));
            if holds {
                self.commit_planned(i, &plan, counts)?;
            } else {
                self.step_on_the_spot(c)?;
            }
            done += 1;
            next = plans.next();
        }
        // candidates not reached go back to the ranking
        for (i, _) in next.into_iter().chain(plans) {
            self.nonempty.put_back(cands[i]);
        }
        // longer rounds while few steps are made on the spot, shorter when many are
        let spot = (self.round.on_the_spot - spot0) as usize;
        let k = self.round.k;
        self.round.k = if spot * 8 <= cands.len() { (k * 2).min(MOST) } else { (k / 2).max(2) };
        // this round's buffers serve the one after next
        self.round.spare = std::mem::take(&mut self.round.scratch);
        Ok((done, stop))
    }

    /// The memory budget's error, checked where the serial build checks it.
    fn budget_check(&self) -> Option<HullError> {
        if self.max_bytes.is_some() && self.records.len().is_multiple_of(64) { self.over_budget() } else { None }
    }

    /// Commits the plan in slot `i`, made on an earlier version of this round; `(tests, flops)`:
    /// its plane-side tests and flops, made on another thread.
    fn commit_planned(
        &mut self,
        i: usize,
        plan: &engine::Planned,
        (tests, flops): (u64, u64),
    ) -> Result<(), HullError> {
        let sc = &mut self.round.scratch[i];
        if self.round.marks.none() {
            S::attach_count(&mut sc.store);
        } else {
            engine::recount(&self.surface, &self.ver, sc, &self.round.marks.changed)?;
        }
        let t0 = kernel::counts();
        let rec = engine::commit::<S>(&mut self.surface, &mut self.ver, plan, self.next_face, sc, &mut self.rec_buf)?;
        let t1 = kernel::counts();
        self.stats.plane_side_tests += tests;
        self.stats.flops += flops;
        self.round.marks.mark(sc, plan.n);
        let counted = S::counted(&sc.store);
        let mut tent = std::mem::take(&mut sc.tent);
        self.after_step(rec, plan.work, &mut tent, counted, tests + (t1.0 - t0.0));
        self.round.scratch[i].tent = tent;
        Ok(())
    }

    /// The step of candidate `c` planned and committed here, on the current version.
    fn step_on_the_spot(&mut self, (_, q, id): Cand) -> Result<(), HullError> {
        let (_, f0, g) = self.nonempty.get(id).ok_or_else(|| HullError::Internal(format!("face {id} has left")))?;
        let (f0, g) = (*f0, g.clone());
        let points = Arc::clone(&self.o.frame.points);
        let t0 = kernel::counts().0;
        let sc = &mut self.scratch;
        let space = engine::Space { pts: &points, c: &self.o.frame.center, ext: &self.o.frame.ext };
        let plan = engine::plan::<S>(&self.surface, &self.ver, space, engine::Source { p: q, f0, face0: g }, sc)?;
        let rec = engine::commit::<S>(&mut self.surface, &mut self.ver, &plan, self.next_face, sc, &mut self.rec_buf)?;
        let tests = kernel::counts().0 - t0;
        self.round.marks.mark(sc, plan.n);
        let counted = S::counted(&sc.store);
        let mut tent = std::mem::take(&mut sc.tent);
        self.after_step(rec, plan.work, &mut tent, counted, tests);
        self.scratch.tent = tent;
        self.round.on_the_spot += 1;
        Ok(())
    }
}

/// What the steps of the rounds changed, each mark stamped with its round: a plan made before
/// round `since` began holds where nothing it read was marked since.
#[derive(Default)]
struct Marks {
    /// Faces removed (their lit faces) and bordered (across their horizons).
    removed: Stamps,
    bordered: Stamps,
    /// Vertices whose lists were rewritten.
    changed: Stamps,
    /// The round being taken.
    epoch: u32,
    /// The round of the last mark.
    last: u32,
}

impl Marks {
    /// A round begins, taking plans made before round `since` began.
    fn begin(&mut self, since: u32) {
        self.epoch += 1;
        for s in [&mut self.removed, &mut self.bordered, &mut self.changed] {
            s.begin(self.epoch, since);
        }
    }

    /// Nothing marked since the plans were made.
    fn none(&self) -> bool {
        self.last < self.removed.since()
    }

    /// A committed step: its lit faces removed, the faces across its horizon bordered, the lists
    /// of its lit faces' vertices rewritten.
    fn mark<S: FaceStore>(&mut self, sc: &Scratch<S>, n: usize) {
        self.last = self.epoch;
        for l in &sc.lit[..n] {
            self.removed.insert(S::face_id(l.face()));
            for v in l.vertices() {
                self.changed.insert(v);
            }
        }
        for &id in &sc.across {
            self.bordered.insert(id);
        }
    }
}

/// A round's result: each candidate's plan and the counts it made (plane-side tests, flops).
type PlanResult = Result<(engine::Planned, (u64, u64)), HullError>;

/// A round planned: its candidates, their plans (in `slots`), and the first round whose steps it
/// must be checked against.
pub(super) struct RoundPlan<S: FaceStore> {
    cands: Vec<Cand>,
    plans: Vec<PlanResult>,
    slots: Vec<Scratch<S>>,
    since: u32,
}

/// What planning needs of a construction, apart from it (so that a round is planned while
/// another is taken).
struct Planner {
    points: Arc<[Point]>,
    center: Center,
    ext: Point,
}

/// A step to plan: its light source, first face and that face's handle.
type Job<S> = (u32, [u32; 3], <S as FaceRead>::Face);

impl Planner {
    fn of<S: FaceStore>(c: &Construction<S>) -> Planner {
        Planner { points: Arc::clone(&c.o.frame.points), center: c.o.frame.center, ext: c.o.frame.ext }
    }

    /// Plans `cands` on version `ver` of `surface`, in parallel where it can.
    fn plan<S: FaceStore>(
        &self,
        surface: &S,
        ver: &S::Version,
        cands: &[Job<S>],
        slots: &mut Vec<Scratch<S>>,
    ) -> Vec<PlanResult> {
        while slots.len() < cands.len() {
            slots.push(Scratch::default());
        }
        let slots = &mut slots[..cands.len()];
        let plan_one = |(q, f, g): &Job<S>, sc: &mut Scratch<S>| -> PlanResult {
            // the plan's own counts, taken off the thread that made it
            let (r, counts) = kernel::counted_apart(|| {
                let space = engine::Space { pts: &self.points, c: &self.center, ext: &self.ext };
                let source = engine::Source { p: *q, f0: *f, face0: g.clone() };
                engine::plan::<S>(surface, ver, space, source, sc)
            });
            S::detach_count(&mut sc.store);
            r.map(|p| (p, counts))
        };
        #[cfg(feature = "parallel")]
        let plans = if cands.len() > 1 {
            cands.par_iter().zip(slots.par_iter_mut()).map(|(c, sc)| plan_one(c, sc)).collect()
        } else {
            cands.iter().zip(slots.iter_mut()).map(|(c, sc)| plan_one(c, sc)).collect()
        };
        // without the thread pool the rounds are planned one step after another (the same
        // steps: a check of the rounds' bookkeeping, not a speed-up)
        #[cfg(not(feature = "parallel"))]
        let plans = cands.iter().zip(slots.iter_mut()).map(|(c, sc)| plan_one(c, sc)).collect();
        plans
    }
}

/// Both, at once where the thread pool can.
fn join<A: Send, B: Send>(a: impl FnOnce() -> A + Send, b: impl FnOnce() -> B + Send) -> (A, B) {
    #[cfg(feature = "parallel")]
    return rayon::join(a, b);
    #[cfg(not(feature = "parallel"))]
    return (a(), b());
}
