//! A reference build in progress: its steps, one at a time.

#[allow(clippy::wildcard_imports)]
use super::*;

impl<B: Backend> Construction<B> {
    #[allow(clippy::too_many_arguments)]
    pub(super) fn new(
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
            light: Light::Random,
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

    pub(super) fn advance_inner(&mut self, max_steps: usize) -> Result<usize, HullError> {
        let points = Arc::clone(&self.frame.points);
        let center = self.frame.center;
        let mut taken = 0;
        while taken < max_steps {
            let b = &mut self.builder;
            let Some((p, f0, d0)) = b.pick(self.light, &self.frame) else {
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
                light: self.light,
                stats: self.stats,
                per_step: self.per_step,
                initial_discarded: self.initial_discarded,
            }),
        })
    }
}
