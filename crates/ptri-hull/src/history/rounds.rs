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
use std::collections::HashSet;

/// The buffers of a round: a scratch per planned step, how many steps the next round plans, and
/// what the round's steps changed.
pub(super) struct Round<S: FaceStore> {
    scratch: Vec<Scratch<S>>,
    k: usize,
    marks: Marks,
    /// Steps planned in rounds, steps made on the spot (planned again or not candidates).
    pub(super) planned: u64,
    pub(super) on_the_spot: u64,
}

impl<S: FaceStore> Default for Round<S> {
    fn default() -> Self {
        Round { scratch: Vec::new(), k: 2, marks: Marks::default(), planned: 0, on_the_spot: 0 }
    }
}

thread_local! { static DBGT: std::cell::Cell<(f64,f64)> = const { std::cell::Cell::new((0.0,0.0)) }; }
/// The most steps a round plans.
const MOST: usize = 4096;

/// A candidate: (priority, point, face id).
type Cand = (u64, u32, u32);

impl<S: FaceStore> Construction<S> {
    /// Sets the threads that plan rounds of steps (with [`Light::Priority`]): the same steps and
    /// versions as one thread. 1 (the default): one step at a time. The rounds run on the
    /// current rayon pool (natively; without the `parallel` feature one plan after another).
    pub fn set_threads(&mut self, threads: usize) {
        self.threads = threads.max(1);
    }

    /// [`advance`](Self::advance) by rounds of steps planned in parallel.
    pub(super) fn advance_rounds(&mut self, max_steps: usize) -> Result<usize, HullError> {
        let points = Arc::clone(&self.o.frame.points);
        let (center, ext) = (self.o.frame.center, self.o.frame.ext);
        if self.nonempty.ranked.is_none() {
            self.rank_all();
        }
        let mut taken = 0;
        while taken < max_steps {
            let k = self.round.k.min(max_steps - taken);
            let mut cands = Vec::with_capacity(k);
            while cands.len() < k {
                let Some(c) = self.nonempty.pop_lowest() else { break };
                cands.push(c);
            }
            if cands.is_empty() {
                self.finish_steps();
                break;
            }
            let jobs: Vec<(u32, [u32; 3], S::Face)> = cands
                .iter()
                .map(|&(_, q, id)| {
                    let (_, f, g) = self.nonempty.get(id).expect("a ranked face has points");
                    (q, *f, g.clone())
                })
                .collect();
            while self.round.scratch.len() < jobs.len() {
                self.round.scratch.push(Scratch::default());
            }
            let (s, ver) = (&self.surface, &self.ver);
            let slots = &mut self.round.scratch[..jobs.len()];
            let plan_one = |(q, f, g): &(u32, [u32; 3], S::Face), sc: &mut Scratch<S>| {
                // the plan's own counts, taken off the thread that made it
                let before = kernel::counts();
                let r = engine::plan::<S>(s, ver, &points, &center, &ext, *q, *f, g.clone(), sc);
                S::detach_count(&mut sc.store);
                let after = kernel::counts();
                kernel::set_counts(before);
                r.map(|p| (p, (after.0 - before.0, after.1 - before.1)))
            };
            let t_plan = std::time::Instant::now();
            #[cfg(feature = "parallel")]
            let plans: Vec<_> = if jobs.len() > 1 {
                jobs.par_iter().zip(slots.par_iter_mut()).map(|(j, sc)| plan_one(j, sc)).collect()
            } else {
                jobs.iter().zip(slots.iter_mut()).map(|(j, sc)| plan_one(j, sc)).collect()
            };
            // without the thread pool the rounds are planned one step after another (the same
            // steps: a check of the rounds' bookkeeping, not a speed-up)
            #[cfg(not(feature = "parallel"))]
            let plans: Vec<_> = jobs.iter().zip(slots.iter_mut()).map(|(j, sc)| plan_one(j, sc)).collect();
            let t_take = std::time::Instant::now();
            DBGT.with(|d| d.set((d.get().0 + (t_take - t_plan).as_secs_f64(), d.get().1)));
            let spot0 = self.round.on_the_spot;
            let r = self.take_round(&cands, plans, max_steps - taken);
            let spot = (self.round.on_the_spot - spot0) as usize;
            self.round.planned += cands.len() as u64;
            DBGT.with(|d| d.set((d.get().0, d.get().1 + t_take.elapsed().as_secs_f64())));
            let (done, stop) = r?;
            taken += done;
            // longer rounds while few steps are made on the spot, shorter when many are
            self.round.k = if spot * 8 <= cands.len() { (k * 2).min(MOST) } else { (k / 2).max(2) };
            if let Some(e) = stop {
                return Err(e);
            }
        }
        if std::env::var_os("PTRI_ROUNDS_DEBUG").is_some() {
            eprintln!(
                "rounds: planned {} on the spot {} k {} times {:?}",
                self.round.planned,
                self.round.on_the_spot,
                self.round.k,
                DBGT.with(|d| d.get())
            );
        }
        Ok(taken)
    }

    /// Takes the serial build's next steps from a round's plans (at most `room`); returns how
    /// many, and the memory budget's error if it stopped them. Candidates not reached go back.
    #[allow(clippy::type_complexity)]
    fn take_round(
        &mut self,
        cands: &[Cand],
        plans: Vec<Result<(engine::Planned, (u64, u64)), HullError>>,
        room: usize,
    ) -> Result<(usize, Option<HullError>), HullError> {
        self.round.marks.clear();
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
                !self.round.marks.removed.contains(&id) && !self.round.marks.bordered.contains(&id)
            }) && sc.across.iter().all(|id| !self.round.marks.removed.contains(id));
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
        if self.round.marks.removed.is_empty() {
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
        let plan = engine::plan::<S>(
            &self.surface,
            &self.ver,
            &points,
            &self.o.frame.center,
            &self.o.frame.ext,
            q,
            f0,
            g,
            sc,
        )?;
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

/// What the round's steps changed.
#[derive(Default)]
struct Marks {
    /// Faces removed (their lit faces) and bordered (across their horizons).
    removed: HashSet<u32>,
    bordered: HashSet<u32>,
    /// Vertices whose lists were rewritten.
    changed: HashSet<u32>,
}

impl Marks {
    fn clear(&mut self) {
        self.removed.clear();
        self.bordered.clear();
        self.changed.clear();
    }

    /// A committed step: its lit faces removed, the faces across its horizon bordered, the lists
    /// of its lit faces' vertices rewritten.
    fn mark<S: FaceStore>(&mut self, sc: &Scratch<S>, n: usize) {
        for l in &sc.lit[..n] {
            self.removed.insert(S::face_id(l.face()));
            self.changed.extend(l.vertices());
        }
        self.bordered.extend(sc.across.iter().copied());
    }
}
