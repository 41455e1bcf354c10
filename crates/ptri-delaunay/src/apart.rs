//! A build on two threads whose history is the serial one: this thread plans every insertion on
//! a mirror of the current triangulation (a mutable half-edge table: the walk, the lit faces, the
//! tent — every `orient2d` and `incircle` test, once, in the serial order), and a thread apart
//! ([`ptri_geom::apart`]) makes each insertion on the lean store — the same lit faces replaced by
//! the same tent, in the same order — and keeps its version. The store, and so every version,
//! is the one-thread build's, word for word; the two threads share only the batches of planned
//! insertions.

use super::{
    BUDGET_EVERY, DelaunayError, DelaunayStats, GHOST, Inner, Point, Retention, Step, UNKNOWN, orient_of, rot,
};
use ptri_complex::lean::{ChunkSupply, ListOp, NIL, ReplaceScratch, Store, Version};
use ptri_geom::apart;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

/// No half-edge.
const NONE: u32 = u32::MAX;

/// A face of the mirror in one rotation: vertex `k` is `tri[3 t + (r + k) % 3]`.
#[derive(Copy, Clone)]
struct Face {
    t: u32,
    r: u32,
}

impl Face {
    /// The half-edge of its edge `k` (from its vertex `k` to vertex `k + 1`).
    #[inline]
    fn edge(self, k: u32) -> u32 {
        3 * self.t + (self.r + k) % 3
    }
    /// The face holding half-edge `h`, rotated to start at the half-edge's first vertex.
    #[inline]
    fn of(h: u32) -> Face {
        Face { t: h / 3, r: h % 3 }
    }
}

/// The current triangulation, mutable (the newest version only): per triangle its vertices
/// (counter-clockwise; ghost faces hold [`GHOST`]) and across each edge the neighbour's
/// half-edge; per vertex a half-edge leaving it.
struct Mirror {
    tri: Vec<u32>,
    adj: Vec<u32>,
    out: Vec<u32>,
    free: Vec<u32>,
    /// Per triangle: the insertion that last lit it (the lit set's membership test).
    mark: Vec<u32>,
    epoch: u32,
    /// Per vertex: the tent face made in this insertion whose first vertex it is.
    first: Vec<u32>,
    triangles: usize,
}

impl Mirror {
    /// The mirror of version `v` of `store` (vertices below `verts`).
    fn of(store: &Store, v: &Version, verts: usize) -> Result<Mirror, DelaunayError> {
        let mut m = Mirror {
            tri: Vec::with_capacity(6 * verts),
            adj: Vec::new(),
            out: vec![NONE; verts],
            free: Vec::new(),
            mark: Vec::new(),
            epoch: 0,
            first: vec![NONE; verts],
            triangles: 0,
        };
        store.for_each_triangle(v, &mut |t, _| m.tri.extend_from_slice(&t));
        let n = m.tri.len() / 3;
        m.triangles = n;
        m.adj = vec![NONE; 3 * n];
        m.mark = vec![0; n];
        let mut at = std::collections::HashMap::with_capacity(3 * n);
        for h in 0..3 * n as u32 {
            let (a, b) = (m.tri[h as usize], m.tri[(h - h % 3 + (h + 1) % 3) as usize]);
            if a as usize >= verts || b as usize >= verts {
                return Err(DelaunayError::Internal(format!("delaunay: vertex {a} or {b} past the points")));
            }
            at.insert((a, b), h);
            m.out[a as usize] = h;
        }
        for h in 0..3 * n as u32 {
            let (a, b) = (m.tri[h as usize], m.tri[(h - h % 3 + (h + 1) % 3) as usize]);
            m.adj[h as usize] = *at
                .get(&(b, a))
                .ok_or_else(|| DelaunayError::Internal(format!("delaunay: edge ({b}, {a}) has no face")))?;
        }
        Ok(m)
    }

    /// Bytes it holds (for the build's memory budget).
    fn bytes(&self) -> u64 {
        let words = self.tri.capacity()
            + self.adj.capacity()
            + self.out.capacity()
            + self.free.capacity()
            + self.mark.capacity()
            + self.first.capacity();
        words as u64 * 4
    }

    #[inline]
    fn vertex(&self, f: Face, k: u32) -> u32 {
        self.tri[f.edge(k) as usize]
    }

    #[inline]
    fn verts(&self, f: Face) -> [u32; 3] {
        [self.vertex(f, 0), self.vertex(f, 1), self.vertex(f, 2)]
    }

    /// The face across edge `k` of `f`, starting at that edge's second vertex (the serial
    /// build's `[b, a, third(b, a)]`).
    #[inline]
    fn across(&self, f: Face, k: u32) -> Face {
        Face::of(self.adj[f.edge(k) as usize])
    }
}

/// One insertion as the store makes it: the lit faces' names and the tent, in the serial order.
struct Planned {
    lit: Vec<[u32; 3]>,
    tent: Vec<([u32; 3], u32)>,
}

/// The planning side: the mirror, the counters, the buffers.
struct Planner<'a> {
    pts: &'a [Point],
    m: Mirror,
    last: u32,
    stats: DelaunayStats,
    fast: bool,
    lit_t: Vec<u32>,
    todo: Vec<Face>,
    /// Per tent face, the half-edge across its horizon edge.
    across: Vec<u32>,
    out: Planned,
}

impl Planner<'_> {
    #[inline]
    fn at(&self, v: u32) -> &Point {
        &self.pts[(v - 1) as usize]
    }

    /// The serial build's test ([`super::lit`]).
    fn lit(&mut self, t: [u32; 3], p: &Point) -> bool {
        super::lit(self.pts, self.fast, t, p, &mut self.stats)
    }

    /// The serial build's walk, on the mirror: from the solid face `(last, x, y)` with the
    /// smallest `x`, the same edges tested in the same order.
    fn locate(&mut self, p: &Point) -> Result<Face, DelaunayError> {
        let m = &self.m;
        let h0 = m.out[self.last as usize];
        let mut best: Option<(u32, Face)> = None;
        let mut h = h0;
        let mut guard = 0usize;
        loop {
            let f = Face::of(h);
            let (x, y) = (m.vertex(f, 1), m.vertex(f, 2));
            if x != GHOST && y != GHOST && best.is_none_or(|(b, _)| x < b) {
                best = Some((x, f));
            }
            // the next half-edge around the vertex: across the edge that comes into it
            h = m.adj[f.edge(2) as usize];
            guard += 1;
            if h == h0 || guard > m.tri.len() {
                break;
            }
        }
        let Some((_, mut t)) = best else {
            return Err(DelaunayError::Internal(format!("delaunay: vertex {} has no solid face", self.last)));
        };
        let limit = 4 * (m.triangles as u64 + 8);
        let mut steps = 0u64;
        'walk: loop {
            steps += 1;
            if steps > limit {
                return Err(DelaunayError::Internal("delaunay: the walk does not end".into()));
            }
            let s = (steps % 3) as u32;
            for j in 0..3 {
                let k = (s + j) % 3;
                let (a, b) = (self.m.vertex(t, k), self.m.vertex(t, (k + 1) % 3));
                let (pa, pb) = (*self.at(a), *self.at(b));
                if orient_of(self.fast, &pa, &pb, p, &mut self.stats.orient_tests) < 0 {
                    let g = self.m.across(t, k);
                    self.stats.walk_steps += 1;
                    if self.m.vertex(g, 2) == GHOST {
                        return Ok(g);
                    }
                    t = g;
                    continue 'walk;
                }
            }
            return Ok(t);
        }
    }

    /// Plans inserting point `i` into `self.out` and makes it on the mirror; `Some(d)`: a
    /// duplicate of inserted point `d`.
    fn insert(&mut self, i: u32) -> Result<Option<u32>, DelaunayError> {
        let pv = i + 1;
        let p = *self.at(pv);
        let start = self.locate(&p)?;
        let sv = self.m.verts(start);
        if let Some(&d) = sv.iter().find(|&&x| x != GHOST && *self.at(x) == p) {
            return Ok(Some(d - 1));
        }
        if !self.lit(sv, &p) {
            return Err(DelaunayError::Internal(format!("delaunay: the face {sv:?} holding point {i} is not lit")));
        }
        self.m.epoch = self.m.epoch.wrapping_add(1);
        if self.m.epoch == 0 {
            self.m.mark.fill(0);
            self.m.epoch = 1;
        }
        let epoch = self.m.epoch;
        self.out.lit.clear();
        self.out.tent.clear();
        self.lit_t.clear();
        self.todo.clear();
        self.across.clear();
        self.m.mark[start.t as usize] = epoch;
        self.lit_t.push(start.t);
        self.out.lit.push(rot(sv));
        self.todo.push(start);
        while let Some(t) = self.todo.pop() {
            for k in 0..3 {
                let (a, b) = (self.m.vertex(t, k), self.m.vertex(t, (k + 1) % 3));
                let g = self.m.across(t, k);
                if self.m.mark[g.t as usize] == epoch {
                    continue;
                }
                let gv = self.m.verts(g);
                if self.lit(gv, &p) {
                    self.m.mark[g.t as usize] = epoch;
                    self.lit_t.push(g.t);
                    self.out.lit.push(rot(gv));
                    self.todo.push(g);
                } else {
                    self.out.tent.push(([a, b, pv], 0));
                    self.across.push(g.edge(0));
                }
            }
        }
        self.stats.faces_removed += self.out.lit.len() as u64;
        self.stats.faces_added += self.out.tent.len() as u64;
        self.raise(pv);
        self.last = pv;
        Ok(None)
    }

    /// Replaces the lit faces of the mirror by the tent (every horizon vertex is a tent face's
    /// first vertex: no vertex leaves the triangulation).
    fn raise(&mut self, pv: u32) {
        let m = &mut self.m;
        m.free.extend_from_slice(&self.lit_t);
        let mut made = std::mem::take(&mut self.lit_t);
        made.clear();
        for (j, (t, _)) in self.out.tent.iter().enumerate() {
            let f = match m.free.pop() {
                Some(f) => f,
                None => {
                    m.tri.extend_from_slice(&[0; 3]);
                    m.adj.extend_from_slice(&[NONE; 3]);
                    m.mark.push(0);
                    (m.mark.len() - 1) as u32
                }
            };
            let b = 3 * f as usize;
            m.tri[b..b + 3].copy_from_slice(t);
            let h = self.across[j];
            m.adj[b] = h;
            m.adj[h as usize] = b as u32;
            m.first[t[0] as usize] = f;
            m.out[t[0] as usize] = b as u32;
            made.push(f);
        }
        for &f in &made {
            let b = 3 * f as usize;
            let y = m.first[m.tri[b + 1] as usize];
            m.adj[b + 1] = 3 * y + 2;
            m.adj[3 * y as usize + 2] = b as u32 + 1;
        }
        if let Some(&f) = made.first() {
            m.out[pv as usize] = 3 * f + 2;
        }
        m.triangles = m.triangles + self.out.tent.len() - self.out.lit.len();
        self.lit_t = made;
    }
}

/// The store's side: the lean store, the working version, the steps kept.
struct Keeper {
    store: Store,
    v: Version,
    runs: Vec<u32>,
    scratch: ReplaceScratch,
    steps: Vec<Step>,
    start: usize,
    retention: Retention,
    total: usize,
    start_bytes: u64,
    /// The store's growth and the insertions applied, as of its last batch (for the budget).
    grown: Arc<AtomicU64>,
    applied: Arc<AtomicU64>,
}

/// Planned insertions, one after another: `point, pos, lit count, tent count, op count`, then the
/// store's list changes as [`ReplaceScratch::plan`] grouped them (`vertex, second, third,
/// added`): the grouping is done on the planning thread.
struct Insertions {
    words: Vec<u32>,
    spare: Arc<std::sync::Mutex<Vec<Vec<u32>>>>,
}

/// The insertions a batch carries at most.
const BATCH: usize = 64;

/// Chunks made ahead for the store apart (64 KiB each; a batch of insertions keeping every
/// version takes about two).
const SUPPLY_AHEAD: usize = 16;

impl apart::Batch<Keeper> for Insertions {
    fn apply(self, k: &mut Keeper) {
        let w = &self.words;
        let mut at = 0;
        let mut pos = 0;
        while at + 5 <= w.len() {
            let (point, p, nl, nt, no) = (w[at], w[at + 1], w[at + 2] as usize, w[at + 3] as usize, w[at + 4] as usize);
            at += 5;
            let ops = &w[at..at + 4 * no];
            at += 4 * no;
            k.scratch.set_ops(ops.chunks_exact(4).map(|o| ListOp {
                vertex: o[0],
                second: o[1],
                third: o[2],
                data: 0,
                added: o[3] != 0,
            }));
            k.make(point, p, nl, nt);
            pos = p;
        }
        k.grown.store((k.store.bytes() as u64).saturating_sub(k.start_bytes), Ordering::Relaxed);
        k.applied.store(u64::from(pos) + 1, Ordering::Relaxed);
        let mut words = self.words;
        words.clear();
        if let Ok(mut spare) = self.spare.lock() {
            spare.push(words);
        }
    }
}

impl Keeper {
    /// The serial build's change of the store for one insertion, and its step kept.
    fn make(&mut self, point: u32, pos: u32, lit: usize, tent: usize) {
        // the new vertex is not one yet: no lookup finds that
        self.runs[point as usize + 1] = NIL;
        for o in self.scratch.ops() {
            let x = o.vertex as usize;
            if self.runs[x] == UNKNOWN {
                self.runs[x] = self.store.run(&self.v, o.vertex);
            }
        }
        let n = self.v.triangles() + tent - lit;
        let runs = &mut self.runs;
        self.store.replace_planned(&mut self.v, lit, tent, &mut self.scratch, Some((runs, &|x| x as usize)));
        self.v.set_triangles(n);
        let step = self.start + self.steps.len() + 1;
        let keep = self.retention.keeps(step) || pos as usize + 1 == self.total;
        self.steps.push(Step { point, pos, version: keep.then_some(self.v) });
        if keep {
            self.store.freeze();
        }
    }
}

/// [`super::run`] on two threads (in line where no thread apart takes the store): the same
/// history, the same counters; a memory budget checked every 64 insertions against what the
/// store apart last said it holds, projected over the insertions planned since.
pub(super) fn run(
    mut inner: Inner,
    last: u32,
    progress: &mut super::Progress,
    max_bytes: Option<u64>,
) -> Result<(Inner, Option<DelaunayError>), DelaunayError> {
    let pts = Arc::clone(&inner.internal);
    let mut store = std::mem::take(&mut inner.store);
    store.freeze();
    let m = Mirror::of(&store, &inner.base, pts.len() + 1)?;
    let total = inner.order.len();
    let mut steps = std::mem::take(&mut inner.steps);
    let fixed = if max_bytes.is_some() {
        steps.reserve_exact(total);
        (inner.points.len() * 2 * std::mem::size_of::<Point>() + (inner.order.capacity() + pts.len() + 1) * 4) as u64
    } else {
        0
    };
    let steps_bytes = (steps.capacity() * std::mem::size_of::<Step>()) as u64;
    let (grown, applied) = (Arc::new(AtomicU64::new(0)), Arc::new(AtomicU64::new(0)));
    // the store's new chunks made on this thread (their filling and first-touch page faults were
    // a quarter of the store's work), a few batches ahead
    let supply = ChunkSupply::new(Store::CHUNK_WORDS);
    store.set_supply(Some(Arc::clone(&supply)));
    let keeper = Keeper {
        start_bytes: store.bytes() as u64,
        store,
        v: inner.base,
        runs: vec![UNKNOWN; pts.len() + 1],
        scratch: ReplaceScratch::default(),
        steps,
        start: inner.start,
        retention: inner.retention,
        total,
        grown: Arc::clone(&grown),
        applied: Arc::clone(&applied),
    };
    let mut sink = apart::Sink::<Keeper, Insertions>::new(keeper, true, 8);
    let ahead_chunks = if sink.is_apart() { SUPPLY_AHEAD } else { 0 };
    supply.top_up(ahead_chunks);
    let mut pl = Planner {
        pts: &pts,
        m,
        last,
        stats: inner.stats,
        fast: ptri_geom::exact::incircle_range_holds(&pts),
        lit_t: Vec::new(),
        todo: Vec::new(),
        across: Vec::new(),
        out: Planned { lit: Vec::new(), tent: Vec::new() },
    };
    let spare = Arc::new(std::sync::Mutex::new(Vec::new()));
    let fresh = |spare: &std::sync::Mutex<Vec<Vec<u32>>>| {
        spare.lock().ok().and_then(|mut s| s.pop()).unwrap_or_else(|| Vec::with_capacity(BATCH * 160))
    };
    let mut words = fresh(&spare);
    let mut plan = ReplaceScratch::default();
    let mut in_batch = 0;
    let mut over = None;
    let mut result = Ok(());
    for (pos, &i) in inner.order.iter().enumerate() {
        if pos % super::PROGRESS_EVERY == 0 && pos > 0 && progress(pos, total).is_break() {
            result = Err(DelaunayError::Cancelled { inserted: pos });
            break;
        }
        if let Some(limit) = max_bytes
            && pos % BUDGET_EVERY == 0
        {
            let (g, done) = (grown.load(Ordering::Relaxed), applied.load(Ordering::Relaxed));
            // beside the store: the mirror, and the chunks made ahead
            let aside = pl.m.bytes() + (ahead_chunks * Store::CHUNK_WORDS * 4) as u64;
            let held = fixed + g + steps_bytes + aside;
            let per = g.checked_div(done).unwrap_or(0);
            // the insertions planned but not yet applied cost what the applied ones did
            let ahead = (pos as u64).saturating_sub(done);
            if held + per * (ahead + 2 * BUDGET_EVERY as u64) > limit {
                over = Some((limit, per));
                break;
            }
        }
        match pl.insert(i) {
            Ok(Some(d)) => {
                pl.stats.duplicates += 1;
                inner.duplicates.push((i, d));
            }
            Ok(None) => {
                let o = &pl.out;
                plan.plan(&o.lit, &o.tent);
                let ops = plan.ops();
                words.extend_from_slice(&[i, pos as u32, o.lit.len() as u32, o.tent.len() as u32, ops.len() as u32]);
                for op in ops {
                    words.extend_from_slice(&[op.vertex, op.second, op.third, u32::from(op.added)]);
                }
                in_batch += 1;
                if in_batch == BATCH {
                    let full = std::mem::replace(&mut words, fresh(&spare));
                    sink.send(Insertions { words: full, spare: Arc::clone(&spare) });
                    supply.top_up(ahead_chunks);
                    in_batch = 0;
                }
            }
            Err(e) => {
                result = Err(e);
                break;
            }
        }
    }
    if !words.is_empty() {
        sink.send(Insertions { words, spare: Arc::clone(&spare) });
    }
    let mut k = sink.join();
    k.store.set_supply(None);
    result?;
    let stopped = over.map(|(limit, per)| {
        let grown = (k.store.bytes() as u64).saturating_sub(k.start_bytes);
        let held = fixed + grown + steps_bytes + pl.m.bytes();
        let done = k.steps.last().map_or(0, |s| s.pos as usize + 1);
        DelaunayError::OverBudget { steps: k.steps.len(), held, limit, need: per * (total - done) as u64 }
    });
    if let Some(s) = k.steps.last_mut()
        && s.version.is_none()
    {
        s.version = Some(k.v);
        k.store.freeze();
    }
    // the last call cannot stop it: the build is made
    let _ = progress(total, total);
    inner.stats = pl.stats;
    inner.steps = k.steps;
    inner.store = k.store;
    Ok((inner, stopped))
}
