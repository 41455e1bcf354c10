//! The reference engine's histories: versions, snapshots, diffs, forks, unions.

#[allow(clippy::wildcard_imports)]
use super::*;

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

    /// The center (strictly inside every version), in input coordinates, as the fast engine's
    /// [`crate::History::center`] gives it; for a sliver first tetrahedron's symbolic center
    /// ([`crate::kernel::Center`]) a double point on or near it.
    #[must_use]
    pub fn center(&self) -> Point {
        crate::kernel::scale_point(&self.inner.frame.center.approx(), -self.inner.frame.scale)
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

    pub(super) fn check(&self, step: usize) -> Result<(), HullError> {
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
        Diff::between(a, b, |s| self.record(s))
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
        let states = snap.internal_states();
        let EditPlan { frame, drop, insert } = plan_edit(&snap.frame, |i| states[i as usize], edit)?;
        let points = Arc::clone(&frame.points);
        let center = frame.center;
        let before = kernel::counts();
        let (made, cmp) = counters::measure(|| -> Result<_, HullError> {
            let mut complex = snap.complex.clone();
            let mut next_face = self.next_face_after(step)?;
            let tris = triangles(&complex)?;
            let third = |a: u32, b: u32| complex.find_edge(Vertex::from_id(a), Vertex::from_id(b)).map(|(w, _)| w.id());
            let start = *tris.first().ok_or_else(|| HullError::Internal("empty hull".into()))?;
            let located = locate_all(&insert, &points, &center, start, tris.len(), third, || tris.clone())?;
            let (changed, discarded) = edited_lists(&points, &drop, &insert, &located, |f| face_points(&complex, f));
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
        let mut c = Construction::new(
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
        );
        c.light = self.inner.light;
        Ok(c)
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
    pub(super) fn next_face_after(&self, step: usize) -> Result<u32, HullError> {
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
    pub(super) fn max_face_id_bound(&self) -> u32 {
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
