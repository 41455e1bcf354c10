//! Futures of a history: forks from any step, unions, and futures built in parallel.

#[allow(clippy::wildcard_imports)]
use super::*;

impl<S: FaceStore> History<S> {
    /// A new future: versions `0..=step` shared with this history, then `edit` applied to the
    /// points not yet considered, then built to the end with this history's retention policy.
    ///
    /// # Errors
    /// [`HullError::StepOutOfRange`]; [`HullError::NotPending`] for an edit of a point that is not
    /// pending; input errors for bad new coordinates.
    pub fn fork(&self, step: usize, edit: &Edit) -> Result<History<S>, HullError> {
        self.fork_start(step, edit)?.finish()
    }

    /// Like [`fork`](Self::fork), but returns the construction of the future before its first
    /// step.
    ///
    /// # Errors
    /// As [`fork`](Self::fork).
    pub fn fork_start(&self, step: usize, edit: &Edit) -> Result<Construction<S>, HullError> {
        // O(k log n) for an edit of k points (plus copying the point arrays): nothing here visits
        // every face or every point of the version
        let snap = self.snapshot(step)?;
        let (store, sv) = (&*snap.surface, &snap.version);
        let start = store.first_face(sv).ok_or_else(|| HullError::Internal("empty hull".into()))?;
        let third = |v: &S::Version, a: u32, b: u32| store.find_edge(v, a, b).map(|(w, _)| w);
        let every_face = |v: &S::Version| {
            let mut all = Vec::with_capacity(S::face_count(v));
            store.for_each_face(v, &mut |t, _| all.push(t));
            all
        };
        let points_of = |f: [u32; 3]| -> Vec<u32> {
            match store.find_edge(sv, f[0], f[1]) {
                Some((w, g)) if w == f[2] => store.points(&g).to_vec(),
                _ => Vec::new(),
            }
        };
        // the faces of the pending points the edit names: a pending point waits on the face its
        // ray from the center leaves through
        let named = named_points(&snap.frame, edit, |i| store.is_vertex(sv, i));
        let faces = locate_all(
            &named,
            &snap.frame.points,
            &snap.frame.center,
            start,
            S::face_count(sv),
            |a, b| third(sv, a, b),
            || every_face(sv),
        )?;
        let state_of = |i: u32| -> PointState {
            if snap.frame.removed.binary_search(&i).is_ok() {
                return PointState::Removed;
            }
            if store.is_vertex(sv, i) {
                return PointState::OnHull;
            }
            let Ok(j) = named.binary_search(&i) else { return PointState::Discarded };
            let f = faces[j];
            let holds =
                |f: [u32; 3]| store.find_edge(sv, f[0], f[1]).is_some_and(|(_, g)| store.points(&g).contains(&i));
            if holds(f) {
                return PointState::Pending(f);
            }
            // a ray through an edge or a vertex: the point may wait on another face it meets
            let mut found = PointState::Discarded;
            store.for_each_face(sv, &mut |t, g| {
                if store.points(g).contains(&i) {
                    found = PointState::Pending(t);
                }
            });
            found
        };
        let EditPlan { frame, drop, insert } = plan_edit(&snap.frame, state_of, edit)?;
        let points = Arc::clone(&frame.points);
        let center = frame.center;
        let before = kernel::counts();
        let mut surface = snap.surface.fork();
        let mut ver = sv.clone();
        let mut next_face = self.next_face_after(step)?;
        let located =
            locate_all(&insert, &points, &center, start, S::face_count(sv), |a, b| third(sv, a, b), || every_face(sv))?;
        let (changed, discarded) = edited_lists(&points, &drop, &insert, &located, points_of);
        let mut scratch = S::Scratch::default();
        S::begin_count(&mut scratch);
        let mut edited = Vec::with_capacity(changed.len());
        for (f, l) in changed {
            // a face whose list changes gets a new id, so no two versions disagree on an id
            surface.put_face(&mut ver, (f, next_face, &l), Put::Renumber, &mut scratch)?;
            edited.push(f);
            next_face += 1;
        }
        let (dict_ops, key_comparisons) = S::counted(&scratch);
        surface.freeze();
        let nonempty = self.faces_with_points(step, &snap, &surface, &ver, &edited);
        let after = kernel::counts();
        let stats = HullStats {
            plane_side_tests: after.0 - before.0,
            flops: after.1 - before.1,
            dict_ops,
            key_comparisons,
            points_discarded: discarded,
            ..HullStats::default()
        };
        let seed = edit.reseed.unwrap_or_else(|| self.inner.o.seed ^ (step as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15));
        let mut c = Construction::new(
            Lineage::child(&snap.lineage),
            Some((self.clone(), step)),
            edit.summary(),
            frame,
            step,
            surface,
            ver.clone(),
            next_face,
            seed,
            self.inner.o.retention,
            stats,
            0,
            nonempty,
        );
        c.o.light = self.inner.o.light;
        c.o.base_is_parents = S::same_version(&ver, &snap.version)
            && edit.add_points.is_empty()
            && edit.remove_points.is_empty()
            && edit.move_points.is_empty();
        Ok(c)
    }

    /// The faces of `ver` (version `step` edited, in `surface`) that have points, in map order, as
    /// `(face, id, run)`; `edited`: the faces the edit changed. In a complete history every face
    /// that has points at `step` goes at a later step (its points are outside the final hull), so
    /// the later steps' lit faces hold them all: read from the records when they are fewer than
    /// the faces, else `None` (a scan of every face).
    pub(super) fn faces_with_points(
        &self,
        step: usize,
        snap: &Snapshot<S>,
        surface: &S,
        ver: &S::Version,
        edited: &[[u32; 3]],
    ) -> Option<Vec<([u32; 3], S::Face)>> {
        let later = self.len() - 1 - step;
        if !self.inner.complete || later.saturating_mul(16) > S::face_count(ver) {
            return None;
        }
        // the map order of the faces, where the store tells it without a scan
        surface.first_face(ver).and_then(|f| surface.map_position(ver, f))?;
        let mut faces: Vec<[u32; 3]> = edited.to_vec();
        for s in step + 1..self.len() {
            let (r, buf) = self.lean_record(s).ok()?;
            for f in r.expand(buf).removed {
                // a face made after `step` is not a face of `step`'s version
                let (ss, sv) = (&*snap.surface, &snap.version);
                if ss.find_edge(sv, f[0], f[1]).is_some_and(|(w, g)| w == f[2] && !ss.points(&g).is_empty()) {
                    faces.push(canon(f));
                }
            }
        }
        faces.sort_unstable();
        faces.dedup();
        // keyed by map position: (smallest vertex, place in its list)
        let mut out = Vec::with_capacity(faces.len());
        for f in faces {
            let (_, g) = surface.find_edge(ver, f[0], f[1])?;
            if !surface.points(&g).is_empty() {
                out.push((surface.map_position(ver, f)?, (f, g)));
            }
        }
        out.sort_unstable_by_key(|(k, _)| *k);
        Some(out.into_iter().map(|(_, e)| e).collect())
    }

    /// Several futures of version `step` built at once on the rayon thread pool.
    #[must_use]
    pub fn fork_many(&self, step: usize, edits: &[Edit]) -> Vec<Result<History<S>, HullError>> {
        #[cfg(feature = "parallel")]
        let r = edits.par_iter().map(|e| self.fork(step, e)).collect();
        #[cfg(not(feature = "parallel"))]
        let r = edits.iter().map(|e| self.fork(step, e)).collect();
        r
    }

    fn next_face_after(&self, step: usize) -> Result<u32, HullError> {
        let inner = &self.inner;
        if step < inner.o.start {
            let (p, _) = inner.o.parent.as_ref().ok_or_else(|| HullError::Internal("no parent".into()))?;
            return p.next_face_after(step).map(|x| x.max(self.max_face_id_bound()));
        }
        if step == inner.o.start {
            return Ok(inner.o.base_next_face.max(self.max_face_id_bound()));
        }
        let r = &inner.records[step - inner.o.start - 1];
        Ok((r.first_face_id + r.horizon).max(self.max_face_id_bound()))
    }

    fn max_face_id_bound(&self) -> u32 {
        let inner = &self.inner;
        let own = inner.records.last().map_or(inner.o.base_next_face, |r| r.first_face_id + r.horizon);
        own.max(inner.o.base_next_face)
    }

    /// The hull of the union of the points of two snapshots, built from the first.
    ///
    /// # Errors
    /// As [`fork`](Self::fork).
    pub fn union_with(&self, step: usize, other: &Snapshot<S>) -> Result<(History<S>, Vec<u32>), HullError> {
        let (c, origin) = self.union_start(step, other)?;
        Ok((c.finish()?, origin))
    }

    /// Like [`union_with`](Self::union_with), but returns the construction before its first step
    /// (to build it within a memory budget, say).
    ///
    /// # Errors
    /// As [`union_with`](Self::union_with).
    pub fn union_start(&self, step: usize, other: &Snapshot<S>) -> Result<(Construction<S>, Vec<u32>), HullError> {
        let mut origin: Vec<u32> = other.vertices();
        origin.extend(other.pending().into_iter().map(|(q, _)| q));
        origin.sort_unstable();
        origin.dedup();
        let add_points = origin.iter().map(|&i| other.points()[i as usize]).collect();
        let c = self.fork_start(step, &Edit { add_points, ..Edit::default() })?;
        Ok((c, origin))
    }
}
