//! What changed between two versions, read off the persistent record itself: both versions' tries
//! walked at once, every shared subtree skipped ([`Store::for_each_changed_triangle`]), so the cost
//! is that of the change, not of the distance in steps or of the versions' size.
//!
//! Two versions can be compared so when one store can read both: a store reads its own frozen
//! versions and every version of the stores it was forked from. [`Lineage`] records which store a
//! snapshot's version lives in and where that store came from.

#[allow(clippy::wildcard_imports)]
use super::*;
use crate::options::Perm;
use ptri_complex::lean::Store;
use std::sync::atomic::AtomicU64;

static NEXT_TOKEN: AtomicU64 = AtomicU64::new(1);

/// The arenas a version lives in: a token per store (a build's, shared by its construction, its
/// history and every snapshot of them that reads those arenas; a replay or a fork gets one of its
/// own) and the lineage of the store it was forked from.
#[derive(Debug)]
pub(crate) struct Lineage {
    token: u64,
    parent: Option<Arc<Lineage>>,
}

impl Lineage {
    /// A new build's store.
    pub(crate) fn root() -> Arc<Lineage> {
        Arc::new(Lineage { token: NEXT_TOKEN.fetch_add(1, Ordering::Relaxed), parent: None })
    }

    /// A store forked from one of `parent`'s.
    pub(crate) fn child(parent: &Arc<Lineage>) -> Arc<Lineage> {
        Arc::new(Lineage { token: NEXT_TOKEN.fetch_add(1, Ordering::Relaxed), parent: Some(Arc::clone(parent)) })
    }

    /// Whether `token`'s store is this one or one it descends from.
    fn reads(&self, token: u64) -> bool {
        let mut at = Some(self);
        while let Some(l) = at {
            if l.token == token {
                return true;
            }
            at = l.parent.as_deref();
        }
        false
    }
}

/// The faces (internal ids, smallest first, with their face ids) that differ between two versions,
/// and the vertices of only one of them, with the arenas that read both.
pub(crate) struct Changes {
    pub(crate) removed: Vec<([u32; 3], u32)>,
    pub(crate) added: Vec<([u32; 3], u32)>,
    /// Vertices of the target only (`true`) or of the source only (`false`).
    pub(crate) vertices: Vec<(u32, bool)>,
    pub(crate) through: Arc<Lean>,
}

/// Faces removed and added (internal ids, as a store reads them) as a [`Diff`] in input indices:
/// faces whose only change is their data (a fork's edit gave them new point lists) are no change
/// of the surface.
pub(crate) fn input_diff(removed: &[[u32; 3]], added: &[[u32; 3]], perm: &Perm) -> Diff {
    let faces = |v: &[[u32; 3]]| {
        let mut out: Vec<[u32; 3]> = v.iter().map(|f| canon(perm.face(*f))).collect();
        out.sort_unstable();
        out
    };
    let (removed, added) = (faces(removed), faces(added));
    let keep = |x: &Vec<[u32; 3]>, other: &Vec<[u32; 3]>| -> Vec<[u32; 3]> {
        x.iter().filter(|f| other.binary_search(f).is_err()).copied().collect()
    };
    Diff { added: keep(&added, &removed), removed: keep(&removed, &added) }
}

/// What one step did, in numbers (for a caption): its light source, the faces it saw, the horizon,
/// the tent, and what became of the points that waited on the lit faces.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct StepSummary {
    /// The light source (input index).
    pub light: u32,
    /// Lit faces (removed).
    pub lit: usize,
    /// Horizon edges.
    pub horizon: usize,
    /// Tent faces (added: one per horizon edge).
    pub tent: usize,
    /// Points of the lit faces that moved to a tent face.
    pub reassigned: usize,
    /// Points of the lit faces found inside the new hull.
    pub discarded: usize,
    /// Vertices inside the lit region (on no horizon edge): buried by the light source, no
    /// longer on the hull.
    pub buried: usize,
}

impl Snapshot<Lean> {
    /// What changed from this version to `other`, read off the stored versions without replaying
    /// a step: `None` when no one store reads both (versions of unrelated futures, or a replayed
    /// version against another replay), O(change × log n) otherwise.
    pub(crate) fn changes_to(&self, other: &Snapshot) -> Option<Changes> {
        let through = self.reader_with(other)?;
        let store: &Store = &through.store;
        let (mut removed, mut added, mut vertices) = (Vec::new(), Vec::new(), Vec::new());
        store.for_each_changed_triangle(
            &self.version,
            &other.version,
            &mut |t, id| removed.push((t, id)),
            &mut |t, id| added.push((t, id)),
            &mut |x, in_b| vertices.push((x, in_b)),
        );
        Some(Changes { removed, added, vertices, through: Arc::clone(through) })
    }
}

impl<S: FaceStore> Snapshot<S> {
    /// The store that reads both this version and `other`'s, if one does: a store reads its own
    /// versions and those of the stores it descends from; of two snapshots of one store at
    /// different times (a build in progress), the later one reads both.
    pub(crate) fn reader_with<'a>(&'a self, other: &'a Snapshot<S>) -> Option<&'a Arc<S>> {
        let (a, b) = (&self.lineage, &other.lineage);
        if a.token == b.token {
            Some(if other.surface.written() >= self.surface.written() { &other.surface } else { &self.surface })
        } else if b.reads(a.token) {
            Some(&other.surface)
        } else if a.reads(b.token) {
            Some(&self.surface)
        } else {
            None
        }
    }

    /// The faces that differ from this version to `other` (internal ids), read off the stores.
    pub(crate) fn changed_faces(&self, other: &Snapshot<S>) -> Option<ChangedFaces> {
        self.reader_with(other)?.changed_faces(&self.version, &other.version)
    }

    /// What the step that made this version did, in numbers (`None` for version 0).
    #[must_use]
    pub fn step_summary(&self) -> Option<StepSummary> {
        let r = self.record.as_deref()?;
        let s = &*self.surface;
        let reassigned = r
            .added
            .iter()
            .filter_map(|f| s.find_edge(&self.version, f[0], f[1]))
            .map(|(_, g)| s.points(&g).len())
            .sum::<usize>();
        let mut inside: Vec<u32> = r.removed.iter().flatten().copied().collect();
        inside.sort_unstable();
        inside.dedup();
        let buried = inside.iter().filter(|v| !r.horizon.iter().any(|e| e[0] == **v)).count();
        Some(StepSummary {
            buried,
            light: self.frame.perm.input(r.light),
            lit: r.removed.len(),
            horizon: r.horizon.len(),
            tent: r.added.len(),
            reassigned,
            discarded: r.discarded as usize,
        })
    }
}

impl<S: FaceStore> Construction<S> {
    /// Version `step` of the build so far (`step < len()`): the versions it shares with its parent,
    /// and its own, kept ones in O(chunks of its arenas) — a snapshot of the arenas as they are,
    /// which the build goes on writing apart from — and the others replayed from the nearest
    /// kept one, as [`History::snapshot`] does.
    ///
    /// # Errors
    /// [`HullError::StepOutOfRange`] beyond the steps made.
    pub fn snapshot(&self, step: usize) -> Result<Snapshot<S>, HullError> {
        if step >= self.len() {
            return Err(HullError::StepOutOfRange { step, len: self.len() });
        }
        if step < self.o.start || (step == self.o.start && self.o.base_is_parents) {
            let (p, _) = self.o.parent.as_ref().ok_or_else(|| HullError::Internal("no parent".into()))?;
            return p.snapshot(step);
        }
        let record = match step.checked_sub(self.o.start + 1) {
            Some(i) => Some(Arc::new(self.records[i].expand(&self.rec_buf))),
            // the fork step's own version: what the parent's step did (none for version 0)
            None if step > 0 => match &self.o.parent {
                Some((p, _)) => Some(Arc::new(p.internal_record(step)?)),
                None => None,
            },
            None => None,
        };
        let make = |surface: S, lineage: Arc<Lineage>, version: S::Version| Snapshot {
            surface: Arc::new(surface),
            lineage,
            version,
            step,
            frame: self.o.frame.clone(),
            record: record.clone(),
        };
        let kept = if step == self.o.start { Some(self.o.base.clone()) } else { self.kept.get(step) };
        match kept {
            Some(v) => Ok(make(self.surface.fork(), Arc::clone(&self.o.lineage), v)),
            None if step == self.len() - 1 => {
                // the working version, not kept: its nodes are still written in place, so the
                // copy reads it as a store of its own
                Ok(make(self.surface.fork(), Lineage::child(&self.o.lineage), self.ver.clone()))
            }
            None => {
                let (s, v) =
                    replay(&self.surface, &self.records, &self.kept, self.o.start, &self.o.base, &self.o.frame, step)?;
                Ok(make(s, Lineage::child(&self.o.lineage), v))
            }
        }
    }
}
