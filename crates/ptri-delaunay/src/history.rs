//! A Delaunay history's versions, forks and snapshots.

use super::*;

impl Delaunay {
    /// The number of versions (version 0, the first triangle, and one per inserted point).
    #[must_use]
    pub fn len(&self) -> usize {
        self.inner.start + self.inner.steps.len() + 1
    }

    /// Always false: there is version 0.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The input points of this future.
    #[must_use]
    pub fn points(&self) -> &Arc<[Point]> {
        &self.inner.points
    }

    /// Counts of this future's own build.
    #[must_use]
    pub fn stats(&self) -> DelaunayStats {
        self.inner.stats
    }

    /// The retention policy.
    #[must_use]
    pub fn retention(&self) -> Retention {
        self.inner.retention
    }

    /// The parent this future was forked from, and the version it shares.
    #[must_use]
    pub fn parent(&self) -> Option<(&Delaunay, usize)> {
        self.inner.parent.as_ref().map(|(p, s)| (p, *s))
    }

    /// Points skipped as equal to an inserted one, `(point, the inserted point)`, in this future's
    /// own steps (a fork's shared past has its parent's).
    #[must_use]
    pub fn duplicates(&self) -> &[(u32, u32)] {
        &self.inner.duplicates
    }

    /// Bytes held by this future's store (shared chunks counted in each future that holds them).
    #[must_use]
    pub fn store_bytes(&self) -> usize {
        self.inner.store.bytes()
    }

    fn check(&self, step: usize) -> Result<(), DelaunayError> {
        if step < self.len() { Ok(()) } else { Err(DelaunayError::StepOutOfRange { step, len: self.len() }) }
    }

    /// The input index of the point version `step` inserted (for version 0, the first triangle's
    /// third point).
    ///
    /// # Errors
    /// [`DelaunayError::StepOutOfRange`].
    pub fn inserted(&self, step: usize) -> Result<u32, DelaunayError> {
        self.check(step)?;
        let inner = &self.inner;
        if step == 0 && inner.parent.is_none() {
            return Ok(inner.first[2]);
        }
        if step <= inner.start {
            let (p, _) = inner.parent.as_ref().ok_or_else(|| DelaunayError::Internal("no parent".into()))?;
            return p.inserted(step);
        }
        Ok(inner.steps[step - inner.start - 1].point)
    }

    /// Version `step` (kept ones are read in place; others are rebuilt from the nearest kept one
    /// before them, in a copy that shares it).
    ///
    /// # Errors
    /// [`DelaunayError::StepOutOfRange`].
    pub fn snapshot(&self, step: usize) -> Result<Snapshot, DelaunayError> {
        self.check(step)?;
        let inner = &self.inner;
        if step < inner.start {
            let (p, _) = inner.parent.as_ref().ok_or_else(|| DelaunayError::Internal("no parent".into()))?;
            return p.snapshot(step);
        }
        if step == inner.start {
            if let Some((p, _)) = &inner.parent {
                return p.snapshot(step);
            }
            return Ok(Snapshot { owner: self.clone(), store: None, version: inner.base, step });
        }
        let i = step - inner.start - 1;
        if let Some(v) = inner.steps[i].version {
            return Ok(Snapshot { owner: self.clone(), store: None, version: v, step });
        }
        // rebuild from the nearest kept version before it
        let from = (0..i).rev().find(|&j| inner.steps[j].version.is_some());
        let (v, last, lo) = match from {
            Some(j) => (inner.steps[j].version.unwrap_or(inner.base), inner.steps[j].point + 1, inner.steps[j].pos + 1),
            None => (inner.base, self.base_last()?, 0),
        };
        let mut b = Builder::new(&inner.internal, inner.store.fork(), v, last, DelaunayStats::default());
        for &pt in &inner.order[lo as usize..=inner.steps[i].pos as usize] {
            b.insert(pt)?;
        }
        Ok(Snapshot { owner: self.clone(), store: Some(Arc::new(b.store)), version: b.v, step })
    }

    /// The newest version.
    #[must_use]
    pub fn last(&self) -> Snapshot {
        let inner = &self.inner;
        let version = inner.steps.last().and_then(|s| s.version).unwrap_or(inner.base);
        if inner.steps.is_empty()
            && let Some((p, s)) = &inner.parent
            && let Ok(snap) = p.snapshot(*s)
        {
            return snap;
        }
        Snapshot { owner: self.clone(), store: None, version, step: self.len() - 1 }
    }

    /// The vertex last inserted in version `start` (where a walk begins).
    fn base_last(&self) -> Result<u32, DelaunayError> {
        let inner = &self.inner;
        match &inner.parent {
            None => Ok(inner.first[0] + 1),
            Some((p, s)) => Ok(p.inserted(*s)? + 1),
        }
    }

    /// The points not yet inserted in version `step`, in the order this future would insert
    /// them (duplicates included).
    ///
    /// # Errors
    /// [`DelaunayError::StepOutOfRange`].
    pub fn pending(&self, step: usize) -> Result<Vec<u32>, DelaunayError> {
        self.check(step)?;
        let inner = &self.inner;
        if step < inner.start {
            // this future's pending at its base, and those its parent had before it
            let (p, _) = inner.parent.as_ref().ok_or_else(|| DelaunayError::Internal("no parent".into()))?;
            return p.pending(step);
        }
        let from = if step == inner.start { 0 } else { inner.steps[step - inner.start - 1].pos as usize + 1 };
        Ok(inner.order[from..].to_vec())
    }

    /// A future from version `step`: its pending points, less `edit.remove_points`, plus
    /// `edit.add_points`, inserted in this future's order (the added ones after, in Morton
    /// order). Shares every version up to `step`.
    ///
    /// # Errors
    /// [`DelaunayError::StepOutOfRange`]; [`DelaunayError::NonFinite`] for an added point (indices from
    /// this future's point count); [`DelaunayError::NotPending`] for a removed point that is not
    /// pending at `step`; [`DelaunayError::NamedTwice`].
    pub fn fork(&self, step: usize, edit: &Edit) -> Result<Delaunay, DelaunayError> {
        Ok(self.fork_within(step, edit, None)?.0)
    }

    /// [`fork`](Self::fork) within a memory budget for the fork's own versions (the shared past
    /// is its parent's): stopped as [`build_within`](super::build_within) is, with the
    /// [`DelaunayError::OverBudget`] that stopped it beside the future of the versions that fit.
    ///
    /// # Errors
    /// As [`fork`](Self::fork).
    pub fn fork_within(
        &self,
        step: usize,
        edit: &Edit,
        max_bytes: Option<u64>,
    ) -> Result<(Delaunay, Option<DelaunayError>), DelaunayError> {
        self.check(step)?;
        let inner = &self.inner;
        let mut pending = self.pending(step)?;
        let mut removed = edit.remove_points.clone();
        removed.sort_unstable();
        if let Some(w) = removed.windows(2).find(|w| w[0] == w[1]) {
            return Err(DelaunayError::NamedTwice(w[0] as usize));
        }
        let mut sorted_pending = pending.clone();
        sorted_pending.sort_unstable();
        for &r in &removed {
            if sorted_pending.binary_search(&r).is_err() {
                let state = if r as usize >= inner.points.len() {
                    "not a point"
                } else {
                    "inserted already, or a duplicate left out"
                };
                return Err(DelaunayError::NotPending { index: r as usize, state });
            }
        }
        pending.retain(|p| removed.binary_search(p).is_err());
        let mut points: Vec<Point> = inner.points.to_vec();
        let first_new = points.len() as u32;
        points.extend_from_slice(&edit.add_points);
        let scale = validate(&points)?;
        // added points may change the exact scaling: every coordinate is rescaled by a power of
        // two, which no predicate sees, and the shared versions read the same ids
        let internal = scaled(&points, scale);
        let mut added: Vec<u32> = (first_new..points.len() as u32).collect();
        morton_sorted(&internal, &mut added);
        pending.extend(added);
        let snap = self.snapshot(step)?;
        let store = match &snap.store {
            Some(s) => s.fork(),
            None => self.store_of(step).fork(),
        };
        let last = self.inserted(step)? + 1;
        let child = Inner {
            parent: Some((self.clone(), step)),
            start: step,
            base: snap.version,
            points: points.into(),
            internal,
            first: inner.first,
            order: pending,
            steps: Vec::new(),
            duplicates: Vec::new(),
            dropped: removed,
            store,
            retention: inner.retention,
            stats: DelaunayStats::default(),
        };
        let clock = ptri_geom::clock::Clock::now();
        let (mut d, stopped) = run(child, last, &mut super::no_progress, max_bytes)?;
        d.stats.build_ms = clock.ms();
        Ok((Delaunay { inner: Arc::new(d) }, stopped))
    }

    /// The store holding version `step` (this future's, or an ancestor's for its shared past).
    fn store_of(&self, step: usize) -> &Store {
        let inner = &self.inner;
        if step < inner.start
            && let Some((p, _)) = &inner.parent
        {
            return p.store_of(step);
        }
        if step == inner.start
            && let Some((p, _)) = &inner.parent
        {
            return p.store_of(step);
        }
        &inner.store
    }

    /// Points a fork's edit left out.
    #[must_use]
    pub fn dropped(&self) -> &[u32] {
        &self.inner.dropped
    }
}

impl Snapshot {
    fn store(&self) -> &Store {
        match &self.store {
            Some(s) => s,
            None => self.owner.store_of(self.step),
        }
    }

    /// Which version this is.
    #[must_use]
    pub fn step(&self) -> usize {
        self.step
    }

    /// The Delaunay triangles, counter-clockwise, as input indices, each once (smallest first),
    /// sorted.
    #[must_use]
    pub fn triangles(&self) -> Vec<[u32; 3]> {
        let mut out = Vec::with_capacity(self.version.triangles());
        self.store().for_each_triangle(&self.version, &mut |t, _| {
            if t[0] != GHOST {
                out.push([t[0] - 1, t[1] - 1, t[2] - 1]);
            }
        });
        out.sort_unstable();
        out
    }

    /// The number of Delaunay triangles.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        // every ghost face is one hull edge; the ghost vertex's list has one entry per ghost face
        let ghosts = self.store().list(&self.version, GHOST).len() / self.store().stride();
        self.version.triangles().saturating_sub(ghosts)
    }

    /// The vertices (input indices), ascending.
    #[must_use]
    pub fn vertices(&self) -> Vec<u32> {
        self.store().vertex_ids(&self.version).into_iter().filter(|&v| v != GHOST).map(|v| v - 1).collect()
    }

    /// The convex hull's boundary, counter-clockwise, collinear hull vertices included.
    #[must_use]
    pub fn hull(&self) -> Vec<u32> {
        let s = self.store();
        let ghost = s.list(&self.version, GHOST);
        // ghost face (GHOST, x, y) is hull edge y -> x (its list entry: (x, y)); walk the cycle
        let mut next = std::collections::HashMap::with_capacity(ghost.len() / 2);
        // (a ghost entry names real vertices; one that names the ghost, as only a changed file
        // could, is no hull edge)
        for e in ghost.chunks_exact(s.stride()).filter(|e| e[0] != GHOST && e[1] != GHOST) {
            next.insert(e[1], e[0]);
        }
        let Some(&start) = next.keys().min() else { return Vec::new() };
        let mut out = vec![start - 1];
        let mut x = start;
        while let Some(&y) = next.get(&x) {
            if y == start || out.len() > next.len() {
                break;
            }
            out.push(y - 1);
            x = y;
        }
        out
    }

    /// The face on the oriented edge `(a, b)` of input indices: its third point, or `None` on the
    /// hull's outside or off the triangulation.
    #[must_use]
    pub fn third(&self, a: u32, b: u32) -> Option<u32> {
        match self.store().find_edge(&self.version, a.checked_add(1)?, b.checked_add(1)?) {
            Some((w, _)) if w != GHOST && w != NIL => Some(w - 1),
            _ => None,
        }
    }
}
