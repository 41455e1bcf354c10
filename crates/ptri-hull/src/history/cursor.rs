//! A renderer's copy of one shown version: its faces in slots (an index buffer), every point's
//! state, moved from version to version by what changed ([`Snapshot::changes_to`]) — never by
//! walking the steps between — so a jump across a 500K-step history costs what differs.

#[allow(clippy::wildcard_imports)]
use super::*;
use ptri_complex::lean::NIL;

/// What to write to go from the version shown before to the one asked for.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Patch {
    /// The step shown now.
    pub step: usize,
    /// The number of faces (the slots in use are `0..face_count`).
    pub face_count: usize,
    /// `faces` is the whole layout (slot `i` holds `faces[i]`) rather than the changed slots
    /// (always with `new_points`).
    pub full: bool,
    /// `full`: every face, by slot; else the new face of each slot in `slots`.
    pub faces: Vec<[u32; 3]>,
    /// The slots whose face changed (empty when `full`), ascending.
    pub slots: Vec<u32>,
    /// `states` holds every point's state (by input index) rather than `points` the changed ones.
    pub points_full: bool,
    /// `(input index, state)` of each point whose state changed (pending faces smallest index
    /// first); empty when `points_full`.
    pub points: Vec<(u32, PointState)>,
    /// With `points_full`: every point's state, by input index (pending faces smallest first).
    pub states: Vec<PointState>,
    /// The input points are not those shown before (another future's): positions to load.
    pub new_points: bool,
    /// Not `new_points` but another point set all the same: the one shown before edited (a fork's:
    /// points added, some moved). The points whose position is new or changed, `(input index,
    /// position)`, ascending; their states are in `points`. The set now has `point_count` points.
    pub moved: Vec<(u32, Point)>,
    /// The number of input points of the shown version.
    pub point_count: usize,
    /// With `new_points` or `moved`: the shown version's input points (a fork's versions before
    /// its own steps are its parent's, over the parent's points).
    pub positions: Option<Arc<[Point]>>,
}

/// A shown version and its face layout. Cheap moves between versions one store can read
/// ([`Snapshot::changes_to`]): the faces and points that changed; a move to an unrelated version
/// lays everything out again.
///
/// | operation | cost |
/// |---|---|
/// | [`show(s)`](Cursor::show), `s` related to the shown version and near it | O(changed faces × log n + changed points) |
/// | [`show(s)`](Cursor::show), otherwise | O(faces + points) |
///
/// "Near": fewer steps apart than a sixth of `s`'s faces (a step changes a handful of faces, so
/// beyond that the change is about the whole surface).
#[derive(Default)]
pub struct Cursor {
    shown: Option<Snapshot>,
    /// Slot → face (input indices) and its face id.
    slots: Vec<([u32; 3], u32)>,
    /// Face id → slot (`NIL`: not shown).
    slot_of: Vec<u32>,
}

impl Cursor {
    /// A cursor that shows nothing yet.
    #[must_use]
    pub fn new() -> Cursor {
        Cursor::default()
    }

    /// The version shown.
    #[must_use]
    pub fn shown(&self) -> Option<&Snapshot> {
        self.shown.as_ref()
    }

    /// Forgets the shown version (and the arenas it keeps alive).
    pub fn reset(&mut self) {
        for &(_, id) in &self.slots {
            self.slot_of[id as usize] = NIL;
        }
        self.slots.clear();
        self.shown = None;
    }

    /// Shows `s`: the patch from the version shown before.
    pub fn show(&mut self, s: &Snapshot) -> Patch {
        // another point set: a new one, or the shown one edited (a fork: added points, moved ones)
        let (new_points, moved) = match &self.shown {
            None => (true, Vec::new()),
            Some(p) if Arc::ptr_eq(p.points(), s.points()) => (false, Vec::new()),
            Some(p) => match edited(p.points(), s.points()) {
                Some(m) => (false, m),
                None => (true, Vec::new()),
            },
        };
        // a step changes a handful of faces: past about a face of the target per step apart, the
        // changes are the target's whole surface, and laying it out reads one version, not two
        let far = self.shown.as_ref().is_some_and(|p| p.step().abs_diff(s.step()).saturating_mul(6) > s.face_count());
        let changes = if far || new_points { None } else { self.shown.as_ref().and_then(|p| p.changes_to(s)) };
        // points taken out by one version's edits and not the other's: their state changed with no
        // face (internal indices; an edited set numbers its old points as before)
        let out_of_one = match &self.shown {
            Some(p) if !new_points && !Arc::ptr_eq(&p.frame.removed, &s.frame.removed) => {
                symmetric_difference(&p.frame.removed, &s.frame.removed)
            }
            _ => Vec::new(),
        };
        let patch = match changes {
            Some(c) => self.apply(s, &c, &moved, &out_of_one),
            None => None,
        };
        // laid out anew: every point's state, and the positions if the set changed at all
        let relaid = patch.is_none();
        let patch = patch.unwrap_or_else(|| self.lay_out(s));
        let changed_set = new_points || !moved.is_empty();
        self.shown = Some(s.clone());
        Patch {
            new_points: new_points || (relaid && changed_set),
            positions: changed_set.then(|| Arc::clone(s.points())),
            moved: if relaid { Vec::new() } else { moved },
            point_count: s.points().len(),
            ..patch
        }
    }

    fn set_slot(&mut self, slot: usize, face: [u32; 3], id: u32) {
        if id as usize >= self.slot_of.len() {
            self.slot_of.resize((id as usize + 1).max(2 * self.slot_of.len()), NIL);
        }
        self.slot_of[id as usize] = slot as u32;
        if slot == self.slots.len() {
            self.slots.push((face, id));
        } else {
            self.slots[slot] = (face, id);
        }
    }

    /// Every face of `s` in slots, every point's state: one walk of the version.
    fn lay_out(&mut self, s: &Snapshot) -> Patch {
        self.reset();
        let perm = &s.frame.perm;
        let mut states = vec![PointState::Discarded; s.frame.points.len()];
        for &r in s.frame.removed.iter() {
            states[perm.input(r) as usize] = PointState::Removed;
        }
        let mut faces = Vec::with_capacity(s.face_count());
        s.for_each_face(&mut |f, id| {
            let face = perm.face(f);
            let slot = self.slots.len();
            self.set_slot(slot, face, id);
            faces.push(face);
            let pending = PointState::Pending(canon(face));
            for &q in s.face_points(id) {
                states[perm.input(q) as usize] = pending;
            }
        });
        s.surface.store.for_each_run(&s.version, &mut |v, _| states[perm.input(v) as usize] = PointState::OnHull);
        Patch {
            step: s.step(),
            face_count: faces.len(),
            full: true,
            faces,
            slots: Vec::new(),
            points_full: true,
            points: Vec::new(),
            states,
            new_points: true,
            positions: None,
            moved: Vec::new(),
            point_count: 0,
        }
    }

    /// The changes `c` from the shown version to `s` applied to the slots (`None` if the slots do
    /// not hold what they should: then lay out anew).
    fn apply(&mut self, s: &Snapshot, c: &Changes, moved: &[(u32, Point)], out_of_one: &[u32]) -> Option<Patch> {
        let perm = &s.frame.perm;
        let mut touched: Vec<u32> = Vec::with_capacity(c.removed.len() + c.added.len());
        for &(_, id) in &c.removed {
            let slot = *self.slot_of.get(id as usize)?;
            if slot == NIL {
                return None;
            }
            let (moved, moved_id) = self.slots.pop()?;
            self.slot_of[id as usize] = NIL;
            if (slot as usize) < self.slots.len() {
                self.set_slot(slot as usize, moved, moved_id);
                touched.push(slot);
            }
        }
        for &(f, id) in &c.added {
            touched.push(self.slots.len() as u32);
            self.set_slot(self.slots.len(), perm.face(f), id);
        }
        let count = self.slots.len();
        touched.retain(|&t| (t as usize) < count);
        touched.sort_unstable();
        touched.dedup();
        // past half the faces the whole layout is the smaller message; another point set means
        // new buffers, which want every face
        let full = touched.len() > count / 2;
        let (faces, slots) = if full {
            (self.slots.iter().map(|&(f, _)| f).collect(), Vec::new())
        } else {
            (touched.iter().map(|&t| self.slots[t as usize].0).collect(), touched)
        };
        let (points_full, points, states) = (false, changed_points(s, c, moved, out_of_one), Vec::new());
        Some(Patch {
            step: s.step(),
            face_count: count,
            full,
            faces,
            slots,
            points_full,
            points,
            states,
            new_points: false,
            positions: None,
            moved: Vec::new(),
            point_count: 0,
        })
    }
}

/// The new states (input indices) of the points whose state differs between the shown version and
/// `s`: the points of the faces that changed and the vertices of one version only. A point on a
/// face both versions have waits on it in both (a face's list is written once, and a face that
/// goes never comes back), so no other point changed.
fn changed_points(s: &Snapshot, c: &Changes, moved: &[(u32, Point)], out_of_one: &[u32]) -> Vec<(u32, PointState)> {
    let surface = &c.through;
    let perm = &s.frame.perm;
    let mut out: Vec<(u32, PointState)> = Vec::new();
    for &(f, id) in &c.added {
        let face = canon(perm.face(f));
        out.extend(surface.face_points(id).iter().map(|&q| (q, PointState::Pending(face))));
    }
    let mut others: Vec<u32> = c.removed.iter().flat_map(|&(_, id)| surface.face_points(id).iter().copied()).collect();
    others.extend(c.vertices.iter().map(|&(v, _)| v));
    // points added or moved by an edit: their state whatever it is (an added point found inside
    // is on no list)
    others.extend(moved.iter().filter_map(|&(i, _)| perm.internal(i)));
    others.extend_from_slice(out_of_one);
    others.sort_unstable();
    others.dedup();
    let mut pending: Vec<u32> = out.iter().map(|&(q, _)| q).collect();
    pending.sort_unstable();
    for q in others {
        if pending.binary_search(&q).is_ok() {
            continue;
        }
        let st = if surface.store.run(&s.version, q) != NIL {
            PointState::OnHull
        } else if s.frame.removed.binary_search(&q).is_ok() {
            PointState::Removed
        } else {
            PointState::Discarded
        };
        out.push((q, st));
    }
    for e in &mut out {
        e.0 = perm.input(e.0);
    }
    out.sort_unstable_by_key(|e| e.0);
    out
}

/// The points of `new` whose position is not `old`'s (`new` longer or as long: `old` edited, as a
/// fork edits its parent's points), or `None` when that is most of them (another set altogether).
fn edited(old: &[Point], new: &[Point]) -> Option<Vec<(u32, Point)>> {
    if new.len() < old.len() {
        return None;
    }
    let same = |a: &Point, b: &Point| a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
    let mut out: Vec<(u32, Point)> =
        old.iter().zip(new).enumerate().filter(|(_, (a, b))| !same(a, b)).map(|(i, (_, b))| (i as u32, *b)).collect();
    out.extend(new.iter().enumerate().skip(old.len()).map(|(i, p)| (i as u32, *p)));
    (out.len() <= new.len() / 4).then_some(out)
}

/// The elements of exactly one of two sorted lists, sorted.
fn symmetric_difference(a: &[u32], b: &[u32]) -> Vec<u32> {
    let (mut i, mut j, mut out) = (0, 0, Vec::new());
    while i < a.len() || j < b.len() {
        match (a.get(i), b.get(j)) {
            (Some(x), Some(y)) if x == y => (i, j) = (i + 1, j + 1),
            (Some(x), Some(y)) if x < y => {
                out.push(*x);
                i += 1;
            }
            (Some(x), None) => {
                out.push(*x);
                i += 1;
            }
            (_, Some(y)) => {
                out.push(*y);
                j += 1;
            }
            (None, None) => break,
        }
    }
    out
}
