//! What a build is asked and what it reports, on any store: its options ([`BuildOptions`],
//! [`Light`], [`Retention`]), its counters ([`HullStats`], [`StepCounters`]), a point's state,
//! an edit at a fork ([`Edit`], planned in `edit`), the change between versions ([`Diff`]), and
//! a future's point sets in the two numberings ([`Frame`], [`Perm`]).

use crate::dist::SplitMix64;
use crate::kernel::Center;
use crate::setup::StepRecord;
use crate::{HullError, Point};
use ptri_complex::OptionError;
use std::collections::HashMap;
use std::sync::Arc;
use std::sync::atomic::AtomicU32;

mod edit;
pub(crate) use edit::{edited_lists, locate_all, named_points, plan_edit};

pub(crate) use ptri_geom::clock::Clock;

pub use ptri_geom::Retention;

/// How to build.
#[derive(Clone, Debug)]
pub struct BuildOptions {
    /// Seed of the random choices (which face, which point). Same seed, same input: same history.
    pub seed: u64,
    /// Which versions to keep.
    pub retention: Retention,
    /// Which point of the random face is the light source (every store, the same rule).
    pub light: Light,
}

impl Default for BuildOptions {
    fn default() -> Self {
        BuildOptions { seed: 1, retention: Retention::FULL, light: Light::Random }
    }
}

/// The light source of a step: a point of a random face that has points.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum Light {
    /// A random point of it: the paper's rule, whose expected-time analysis (backwards analysis
    /// over a random insertion order) the counts in `docs/experiments.md` follow. The default.
    #[default]
    Random,
    /// Its point furthest above its plane (qhull's rule; ties by list order): fewer point moves
    /// and discards in practice, but not the paper's analysis.
    Furthest,
    /// Not a face's point but the pending point of lowest priority, each point's priority a hash
    /// of (seed, input index) ([`priority`]): the random-order incremental hull (its order does
    /// not depend on the state, which the SPAA 2020 parallel bound covers; rounds of steps can
    /// then commit exactly the serial build's steps).
    Priority,
}

/// The priority of input point `i` in a build seeded `seed` ([`Light::Priority`]: lowest first,
/// ties by index): the `i + 1`-th output of the seeded generator, computed without its state.
#[must_use]
pub fn priority(seed: u64, i: u32) -> u64 {
    SplitMix64::new(seed.wrapping_add(u64::from(i).wrapping_mul(0x9e37_79b9_7f4a_7c15))).next_u64()
}

impl std::str::FromStr for Light {
    type Err = OptionError;
    fn from_str(s: &str) -> Result<Self, OptionError> {
        match s {
            "random" => Ok(Light::Random),
            "furthest" => Ok(Light::Furthest),
            "priority" => Ok(Light::Priority),
            _ => Err(OptionError::word("light", s, "'random', 'furthest' or 'priority'")),
        }
    }
}

/// The counters of one build (its own steps; a fork counts from its fork step).
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct HullStats {
    /// Steps taken.
    pub steps: u64,
    /// Exact plane-side tests (`orient3d` calls).
    pub plane_side_tests: u64,
    /// Floating-point operations: `kernel::FLOPS_ORIENT3D` per plane-side test plus the 2D
    /// tie-breaking tests.
    pub flops: u64,
    /// Dictionary operations on the complex.
    pub dict_ops: u64,
    /// Key comparisons in the complex (tree nodes plus association-list entries visited).
    pub key_comparisons: u64,
    /// Lit faces visited.
    pub faces_visited: u64,
    /// Points discarded as inside.
    pub points_discarded: u64,
    /// Pending points moved across a lit face.
    pub point_moves: u64,
    /// Faces created.
    pub faces_created: u64,
    /// Wall time of the build in milliseconds (after input checks).
    pub build_ms: f64,
}

pub(crate) static NEXT_FUTURE_ID: AtomicU32 = AtomicU32::new(1);

/// The build numbers points internally in a spatial (Morton) order, so that the vertices a step
/// touches are close in the vertex map (fewer nodes copied per version, better caching). Every
/// public index is an input index; this maps between the two.
pub(crate) struct Perm {
    pub(crate) to_input: Vec<u32>,
    pub(crate) to_internal: Vec<u32>,
}

impl Perm {
    pub(crate) fn input(&self, i: u32) -> u32 {
        self.to_input[i as usize]
    }
    pub(crate) fn internal(&self, i: u32) -> Option<u32> {
        self.to_internal.get(i as usize).copied()
    }
    pub(crate) fn face(&self, f: [u32; 3]) -> [u32; 3] {
        f.map(|i| self.input(i))
    }
    /// This permutation with `k` more points numbered the same in both orders.
    pub(crate) fn extended(&self, k: usize) -> Perm {
        let n = self.to_input.len() as u32;
        let mut p = Perm { to_input: self.to_input.clone(), to_internal: self.to_internal.clone() };
        p.to_input.extend(n..n + k as u32);
        p.to_internal.extend(n..n + k as u32);
        p
    }
}

pub(crate) use ptri_geom::morton::order3 as morton_order;

/// The input as the engines see it: scaled by `2^k` where it lies beyond 2^±100
/// ([`crate::kernel::scale_exponent`]; `k = 0` shares the input).
pub(crate) fn scaled_input(input: &Arc<[Point]>) -> (i32, Arc<[Point]>) {
    let k = crate::kernel::scale_exponent(input);
    if k == 0 { (0, Arc::clone(input)) } else { (k, input.iter().map(|p| crate::kernel::scale_point(p, k)).collect()) }
}

/// The points in internal (Morton) order, the first tetrahedron `t` renumbered, and the numbering.
pub(crate) fn internal_order(scaled: &[Point], t: [u32; 4]) -> (Arc<[Point]>, [u32; 4], Arc<Perm>) {
    let to_input = morton_order(scaled);
    let mut to_internal = vec![0u32; to_input.len()];
    for (k, &i) in to_input.iter().enumerate() {
        to_internal[i as usize] = k as u32;
    }
    let points: Arc<[Point]> = to_input.iter().map(|&i| scaled[i as usize]).collect();
    let t = t.map(|i| to_internal[i as usize]);
    (points, t, Arc::new(Perm { to_input, to_internal }))
}

pub(crate) fn map_record(r: &StepRecord, perm: &Perm) -> StepRecord {
    StepRecord {
        light: perm.input(r.light),
        first_face: perm.face(r.first_face),
        removed: r.removed.iter().map(|&f| perm.face(f)).collect(),
        added: r.added.iter().map(|&f| perm.face(f)).collect(),
        first_face_id: r.first_face_id,
        horizon: r.horizon.iter().map(|e| e.map(|i| perm.input(i))).collect(),
        discarded: r.discarded,
    }
}

/// The point sets of a future: internal order (what the algorithm sees) and input order.
#[derive(Clone)]
pub(crate) struct Frame {
    pub(crate) points: Arc<[Point]>,
    pub(crate) input_points: Arc<[Point]>,
    pub(crate) perm: Arc<Perm>,
    /// Points taken out by edits (internal indices, sorted).
    pub(crate) removed: Arc<[u32]>,
    pub(crate) center: Center,
    /// [`kernel::extent`](crate::kernel::extent) of the points and the center.
    pub(crate) ext: Point,
    /// `points` and `center` are the input scaled by `2^scale` ([`crate::kernel::scale_exponent`]).
    pub(crate) scale: i32,
}

impl Frame {
    /// The point of `pts` furthest above face `f` (the furthest light, every store's rule: the
    /// plane's height in floating point, a choice and never a decision; ties by list order).
    pub(crate) fn furthest_above(&self, f: [u32; 3], pts: &[u32]) -> u32 {
        let at = |i: u32| &self.points[i as usize];
        let plane = crate::kernel::Plane::new(at(f[0]), at(f[1]), at(f[2]), &self.ext);
        let mut best = (f64::NEG_INFINITY, pts[0]);
        for &q in pts {
            let h = plane.height(at(q));
            if h > best.0 {
                best = (h, q);
            }
        }
        best.1
    }

    /// Internal pending points with their faces, in input indices, sorted.
    pub(crate) fn input_pending(&self, internal: Vec<(u32, [u32; 3])>) -> Vec<(u32, [u32; 3])> {
        let perm = &self.perm;
        let mut out: Vec<(u32, [u32; 3])> = internal.into_iter().map(|(q, f)| (perm.input(q), perm.face(f))).collect();
        out.sort_unstable();
        out
    }

    /// Every point's state in the internal numbering: removed by an edit, on the hull (`hull`),
    /// pending on a face (`pending`), or else discarded.
    pub(crate) fn internal_states(
        &self,
        hull: impl IntoIterator<Item = u32>,
        pending: Vec<(u32, [u32; 3])>,
    ) -> Vec<PointState> {
        let mut s = vec![PointState::Discarded; self.points.len()];
        for &r in self.removed.iter() {
            s[r as usize] = PointState::Removed;
        }
        for v in hull {
            s[v as usize] = PointState::OnHull;
        }
        for (q, f) in pending {
            s[q as usize] = PointState::Pending(f);
        }
        s
    }

    /// Internal states in input indices (pending faces renumbered too).
    pub(crate) fn input_states(&self, internal: Vec<PointState>) -> Vec<PointState> {
        let perm = &self.perm;
        let mut out = vec![PointState::Discarded; internal.len()];
        for (i, st) in internal.into_iter().enumerate() {
            out[perm.input(i as u32) as usize] = match st {
                PointState::Pending(f) => PointState::Pending(perm.face(f)),
                s => s,
            };
        }
        out
    }
}

/// Cumulative counters after a step.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct StepCounters {
    /// Plane-side tests so far.
    pub plane_side_tests: u64,
    /// Key comparisons so far.
    pub key_comparisons: u64,
    /// Dictionary operations so far.
    pub dict_ops: u64,
}

/// The state of an input point in a snapshot.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum PointState {
    /// Not yet considered: waiting above this face.
    Pending([u32; 3]),
    /// A vertex of the hull.
    OnHull,
    /// Inside (or on) the hull: never a vertex again.
    Discarded,
    /// Taken out by the edit of a fork.
    Removed,
}

impl PointState {
    pub(crate) fn name(self) -> &'static str {
        match self {
            PointState::Pending(_) => "pending",
            PointState::OnHull => "on the hull",
            PointState::Discarded => "discarded",
            PointState::Removed => "removed",
        }
    }
}

/// An edit of the points not yet considered, applied at a fork.
#[derive(Clone, Debug, Default)]
pub struct Edit {
    /// New points (they get the next indices, in order).
    pub add_points: Vec<Point>,
    /// Pending points to drop.
    pub remove_points: Vec<u32>,
    /// Pending points to move to a new position.
    pub move_points: Vec<(u32, Point)>,
    /// A new seed for the random choices of the future.
    pub reseed: Option<u64>,
}

impl Edit {
    /// A one-line description, for a futures tree.
    #[must_use]
    pub fn summary(&self) -> String {
        let mut parts = Vec::new();
        if !self.add_points.is_empty() {
            parts.push(format!("+{} points", self.add_points.len()));
        }
        if !self.remove_points.is_empty() {
            parts.push(format!("-{} points", self.remove_points.len()));
        }
        if !self.move_points.is_empty() {
            parts.push(format!("{} moved", self.move_points.len()));
        }
        if let Some(s) = self.reseed {
            parts.push(format!("reseed {s}"));
        }
        if parts.is_empty() { "no change".to_string() } else { parts.join(", ") }
    }
}

/// The faces that have points, for picking one at random: entries `(face id, face, data)` in a
/// vector, and each id's slot in it, so a face leaves in O(1) (by swap-remove). Every store picks
/// from it in the same order.
/// An entry of [`FaceIndex`]: a face's id, vertices and data.
pub(crate) type Indexed<D> = (u32, [u32; 3], D);

pub(crate) struct FaceIndex<D> {
    pub(crate) entries: Vec<Indexed<D>>,
    slot: Vec<u32>,
    /// With [`Light::Priority`]: per face that has points, its lowest (priority, point), lowest
    /// first; an entry whose face has left is dropped when it comes up (a face's points do not
    /// change while it lives, and ids are not reused).
    pub(crate) ranked: Option<Ranked>,
}

/// The faces that have points ranked by their lowest point ([`Light::Priority`]).
pub(crate) struct Ranked {
    heap: Monotone,
    /// Each internal point's priority.
    prio: Vec<u64>,
}

impl Ranked {
    /// The ranking of points numbered by `perm` in a build seeded `seed`.
    pub(crate) fn new(seed: u64, perm: &Perm) -> Ranked {
        let prio: Vec<u64> = perm.to_input.iter().map(|&i| priority(seed, i)).collect();
        Ranked { heap: Monotone::new(prio.len()), prio }
    }
}

/// A priority queue of `(priority, point, face id)` whose least entry never goes down while it
/// is used (a step's new faces hold only points above its own priority, and entries put back
/// are at least the least one taken since): buckets by the priority's top bits, a bucket
/// sorted when the least entry reaches it. The priorities are uniform hashes, so the buckets
/// stay small; against `BinaryHeap` it saves the sift through a heap of every face with points.
struct Monotone {
    buckets: Vec<Vec<(u64, u32, u32)>>,
    shift: u32,
    /// No entry lies in a bucket below `cur`; buckets up to `sorted` are sorted, greatest first.
    cur: usize,
    sorted: usize,
}

impl Monotone {
    fn new(points: usize) -> Monotone {
        let bits = (points / 4).max(2).next_power_of_two().trailing_zeros().clamp(1, 20);
        Monotone { buckets: vec![Vec::new(); 1 << bits], shift: 64 - bits, cur: 0, sorted: 0 }
    }

    fn push(&mut self, e: (u64, u32, u32)) {
        let b = (e.0 >> self.shift) as usize;
        let v = &mut self.buckets[b];
        if b <= self.sorted {
            let at = v.partition_point(|x| *x > e);
            v.insert(at, e);
        } else {
            v.push(e);
        }
        self.cur = self.cur.min(b);
    }

    fn peek(&mut self) -> Option<&(u64, u32, u32)> {
        while self.buckets.get(self.cur)?.is_empty() {
            self.cur += 1;
        }
        if self.cur > self.sorted {
            self.buckets[self.cur].sort_unstable_by(|a, b| b.cmp(a));
            self.sorted = self.cur;
        }
        self.buckets[self.cur].last()
    }

    fn pop(&mut self) -> Option<(u64, u32, u32)> {
        self.peek()?;
        self.buckets[self.cur].pop()
    }
}

const NO_SLOT: u32 = u32::MAX;

impl<D> Default for FaceIndex<D> {
    fn default() -> Self {
        FaceIndex { entries: Vec::new(), slot: Vec::new(), ranked: None }
    }
}

impl<D> FaceIndex<D> {
    pub(crate) fn insert(&mut self, id: u32, f: [u32; 3], d: D) {
        let i = id as usize;
        if i >= self.slot.len() {
            self.slot.resize((i + 1).max(self.slot.len() * 2), NO_SLOT);
        }
        self.slot[i] = self.entries.len() as u32;
        self.entries.push((id, f, d));
    }

    pub(crate) fn remove(&mut self, id: u32) {
        let Some(&s) = self.slot.get(id as usize) else {
            return;
        };
        if s == NO_SLOT {
            return;
        }
        self.entries.swap_remove(s as usize);
        if let Some(&(moved, _, _)) = self.entries.get(s as usize) {
            self.slot[moved as usize] = s;
        }
        self.slot[id as usize] = NO_SLOT;
    }

    /// The entry of face `id`.
    pub(crate) fn get(&self, id: u32) -> Option<&Indexed<D>> {
        self.slot.get(id as usize).and_then(|&s| self.entries.get(s as usize))
    }

    /// Ranks face `id`, whose points are `pts`, by its lowest point (for [`Light::Priority`]).
    pub(crate) fn rank(&mut self, id: u32, pts: &[u32]) {
        if let Some(r) = &mut self.ranked
            && let Some(lowest) = pts.iter().map(|&q| (r.prio[q as usize], q)).min()
        {
            r.heap.push((lowest.0, lowest.1, id));
        }
    }

    /// The pending point of lowest priority and its face's entry ([`Light::Priority`]).
    pub(crate) fn lowest(&mut self) -> Option<(u32, &Indexed<D>)> {
        let h = &mut self.ranked.as_mut()?.heap;
        while let Some(&(_, q, id)) = h.peek() {
            if self.slot.get(id as usize).is_some_and(|&s| s != NO_SLOT) {
                let s = self.slot[id as usize] as usize;
                return Some((q, &self.entries[s]));
            }
            h.pop();
        }
        None
    }

    /// The ranking's lowest entry whose face is still here: `(priority, point, face id)`.
    pub(crate) fn peek_lowest(&mut self) -> Option<(u64, u32, u32)> {
        self.lowest()?;
        self.ranked.as_mut()?.heap.peek().copied()
    }

    /// [`lowest`](Self::lowest), taken off the ranking: `(priority, point, face id)`.
    pub(crate) fn pop_lowest(&mut self) -> Option<(u64, u32, u32)> {
        self.lowest()?;
        let h = &mut self.ranked.as_mut()?.heap;
        h.pop()
    }

    /// Puts back an entry [`pop_lowest`](Self::pop_lowest) took (dropped later if its face has
    /// left).
    pub(crate) fn put_back(&mut self, e: (u64, u32, u32)) {
        if let Some(r) = &mut self.ranked {
            r.heap.push(e);
        }
    }

    /// A uniformly random entry.
    pub(crate) fn random(&self, rng: &mut SplitMix64) -> Option<&(u32, [u32; 3], D)> {
        if self.entries.is_empty() { None } else { self.entries.get(rng.below(self.entries.len())) }
    }
}

/// Faces added and removed between two versions.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Diff {
    /// Faces in the target version and not in the source (smallest index first).
    pub added: Vec<[u32; 3]>,
    /// Faces in the source version and not in the target.
    pub removed: Vec<[u32; 3]>,
}

impl Diff {
    /// The change from version `a` to version `b` (either way round), from the records of the
    /// steps between them.
    pub(crate) fn between(
        a: usize,
        b: usize,
        record: impl Fn(usize) -> Result<StepRecord, HullError>,
    ) -> Result<Diff, HullError> {
        let (lo, hi) = (a.min(b), a.max(b));
        let mut count: HashMap<[u32; 3], i32> = HashMap::new();
        for s in lo + 1..=hi {
            let r = record(s)?;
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
}

/// The rotation of a face with its smallest index first.
#[must_use]
pub fn canon(f: [u32; 3]) -> [u32; 3] {
    let i = (0..3).min_by_key(|&i| f[i]).unwrap_or(0);
    [f[i], f[(i + 1) % 3], f[(i + 2) % 3]]
}

/// An edit of the pending points, checked and laid out: the future's points in both numberings,
/// the pending points to drop from their faces (with the face each waits on) and the points to
/// insert (moved and added ones), internal indices.
pub(crate) struct EditPlan {
    pub(crate) frame: Frame,
    pub(crate) drop: Vec<(u32, [u32; 3])>,
    pub(crate) insert: Vec<u32>,
}

/// A face and its new point list.
pub(crate) type FaceList = ([u32; 3], Vec<u32>);
