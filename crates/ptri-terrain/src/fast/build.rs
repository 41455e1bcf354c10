//! The build: the insertion loop, its budget, and its record.

#[allow(clippy::wildcard_imports)]
use super::*;

impl TerrainBuild {
    /// Sets up the build (the first version: the grid's two corner triangles).
    #[must_use]
    pub fn new(grid: Arc<Grid>, limits: Limits) -> Self {
        Self::with(grid, limits, Rules::default())
    }

    /// Sets up the build with the Delaunay step done by `method` (`None`: the one `insert`
    /// takes) and the point of each step chosen by `insert`: the flip step (the default), the
    /// paper's lifted hull step ([`Method::Lift`]), or footnote 6's circumcenters
    /// ([`Insert::Circumcenter`], which take the lifted step). The meshes, figures and counted
    /// tests are those of the reference build with the same rules.
    ///
    /// # Errors
    /// A pair that cannot be honoured ([`Insert::method`]: circumcenters with the flip step).
    pub fn with_rules(
        grid: Arc<Grid>,
        limits: Limits,
        method: Option<Method>,
        insert: Insert,
    ) -> Result<Self, ptri_complex::OptionError> {
        let method = insert.method(method)?;
        Ok(Self::with(grid, limits, Rules { method, insert }))
    }

    fn with(grid: Arc<Grid>, limits: Limits, rules: Rules) -> Self {
        let started = clock();
        let geo = Arc::new(Geo::for_build(grid));
        let limits = Limits { max_error: pow2_scale(limits.max_error, geo.k), ..limits };
        let ids = Ids::of(&geo, rules.insert);
        let rec = Recorder::new(
            Store::without_data(),
            Version::empty(),
            Vec::new(),
            Vec::new(),
            ids,
            vec![NIL; geo.grid.heights.len()],
        );
        let held = Arc::clone(&rec.held);
        let mut b = TerrainBuild {
            ids,
            valid: valid_count(&geo),
            geo,
            w: Work { heap: Heap::below(limits.max_error), ..Work::default() },
            sink: Sink::new(rec),
            batch: Batch::default(),
            made: 0,
            figures: Vec::new(),
            inserted: Vec::new(),
            points: 0,
            stats: TinStats::default(),
            limits,
            more: true,
            ms: 0.0,
            buf: Buffers::default(),
            max_bytes: None,
            held,
            rules,
        };
        b.more = b.start();
        b.ms = since(started);
        b
    }

    pub(super) fn start(&mut self) -> bool {
        let g = Arc::clone(&self.geo);
        let (w, h) = (g.grid.width as i64, g.grid.height as i64);
        if w < 2 || h < 2 {
            self.points = (w * h) as usize;
            self.snapshot();
            return false;
        }
        let (a, b, c, d) = (g.index(0, 0), g.index(w - 1, 0), g.index(w - 1, h - 1), g.index(0, h - 1));
        self.points = 4;
        let t0 = self.w.new_slot();
        let t1 = self.w.new_slot();
        self.w.tv[t0 as usize] = [a, b, c];
        self.w.adj[t0 as usize] = [NONE, NONE, t1];
        self.w.tv[t1 as usize] = [a, c, d];
        self.w.adj[t1 as usize] = [t0, NONE, NONE];
        let mut added = Vec::new();
        for s in [t0, t1] {
            let info = scan_rows(&g, self.w.tv[s as usize], &mut self.stats);
            self.w.info[s as usize] = info;
            self.w.sse.add(info.sse);
            self.w.heap.update(&self.w.info, s);
            added.push((self.ids.keys(self.w.tv[s as usize]), 0));
        }
        self.batch.added.extend_from_slice(&added);
        self.inserted.push(NONE);
        self.snapshot();
        true
    }

    pub(super) fn snapshot(&mut self) {
        if self.w.sse.faded() {
            // heights of very different magnitudes: the sum of the live triangles' squares again
            let mut fresh = Sum::default();
            for i in &self.w.info {
                fresh.add(i.sse);
            }
            fresh.peak = fresh.value().abs();
            self.w.sse = fresh;
        }
        let rmse = if self.valid > 0 { (self.w.sse.value().max(0.0) / self.valid as f64).sqrt() } else { 0.0 };
        // the figures in the grid's units (the build's are scaled by 2^k where heights are extreme)
        let (max_error, rmse) = (self.geo.unscale(max_error(&self.w)), self.geo.unscale(rmse));
        self.figures.push(Figures { max_error, rmse, flops: self.stats.flops });
        let b = &mut self.batch;
        b.ends.push((b.removed.len() as u32, b.added.len() as u32));
        self.made += 1;
        if b.ends.len() >= BATCH {
            let full = std::mem::take(b);
            self.sink.send(full);
        }
    }

    /// Sends the versions collected so far to the record.
    pub(super) fn flush(&mut self) {
        if !self.batch.ends.is_empty() {
            let b = std::mem::take(&mut self.batch);
            self.sink.send(b);
        }
    }

    /// Up to `max` more insertions; false once a limit is reached (the build is complete).
    ///
    /// # Errors
    /// [`OverBudget`] once the build holds more than its budget ([`set_max_bytes`]; checked
    /// before the first insertion of a call and every 64 after): the build stays as it was after
    /// its last insertion.
    ///
    /// [`set_max_bytes`]: TerrainBuild::set_max_bytes
    pub fn advance(&mut self, max: usize) -> Result<bool, OverBudget> {
        if !self.more {
            return Ok(false);
        }
        let started = clock();
        let r = self.advance_inner(max);
        self.ms += since(started);
        r
    }

    pub(super) fn advance_inner(&mut self, max: usize) -> Result<bool, OverBudget> {
        let (limits, insert) = (self.limits, self.rules.insert);
        self.more = greedy_steps(self, &limits, insert, max)?;
        Ok(self.more)
    }

    /// Every insertion to the end, or to the memory budget: the terrain of every version made, and
    /// the budget's error if that is where it stopped.
    #[must_use]
    pub fn run(mut self) -> (Terrain, Option<OverBudget>) {
        let stopped = self.advance(usize::MAX).err();
        (self.finish(), stopped)
    }

    /// Sets the memory budget: [`advance`](Self::advance) stops with [`OverBudget`] once the
    /// build holds more than `max` bytes. `None`: no budget.
    pub fn set_max_bytes(&mut self, max: Option<u64>) {
        self.max_bytes = max;
    }

    /// Bytes the build holds: its record (every version so far), the working triangulation and
    /// its heap, the figures, the versions not yet recorded (at the record's rate). The grid is
    /// the caller's and not counted.
    #[must_use]
    pub fn held_bytes(&self) -> u64 {
        use std::sync::atomic::Ordering::Relaxed;
        let w = &self.w;
        let work = w.tv.capacity() * 12
            + w.adj.capacity() * 12
            + w.info.capacity() * std::mem::size_of::<TriInfo>()
            + w.born.capacity() * 4
            + w.heap.h.capacity() * std::mem::size_of::<Entry>()
            + w.heap.pos.capacity() * 4;
        let own = self.figures.capacity() * std::mem::size_of::<Figures>()
            + self.inserted.capacity() * 4
            + self.batch.removed.capacity() * 12
            + self.batch.added.capacity() * 16
            + self.batch.ends.capacity() * 8;
        let (rec, recorded) = (self.held.bytes.load(Relaxed), self.held.versions.load(Relaxed));
        let pending = (self.made as u64).saturating_sub(recorded);
        // the record's rate per version past what it held at the start; 2 KB before it has one
        let start = self.held.start.load(Relaxed);
        let rate = if recorded > self.held.start_versions.load(Relaxed) {
            rec.saturating_sub(start) / (recorded - self.held.start_versions.load(Relaxed))
        } else {
            2048
        };
        (work + own) as u64 + rec + pending * rate
    }

    pub(super) fn over_budget(&self) -> Option<OverBudget> {
        let limit = self.max_bytes?;
        let held = self.held_bytes();
        (held > limit).then(|| OverBudget {
            versions: self.made,
            held,
            limit,
            per_version: held / (self.made as u64).max(1),
        })
    }

    /// The current version's figures.
    #[must_use]
    pub fn level(&self) -> Level {
        let k = self.made - 1;
        let f = &self.figures[k];
        Level {
            points: self.points,
            triangles: self.w.tv.len(),
            max_error: f.max_error,
            rmse: f.rmse,
            flops: f.flops,
            // what the record (perhaps on its own thread) has counted so far
            key_comparisons: self.held.keys.load(std::sync::atomic::Ordering::Relaxed),
        }
    }

    /// All versions made, as a [`Terrain`].
    #[must_use]
    pub fn finish(mut self) -> Terrain {
        let base = self.points + 1 - self.made;
        self.flush();
        let mut rec = std::mem::replace(&mut self.sink, Sink::Gone).join();
        rec.versions.shrink_to_fit();
        rec.keys.shrink_to_fit();
        self.stats.key_comparisons = rec.keys.last().copied().unwrap_or(0);
        self.figures.shrink_to_fit();
        self.inserted.shrink_to_fit();
        let summary = Summary::new(self.geo, base, self.figures.iter().map(|l| l.max_error), self.stats, self.ms);
        Terrain {
            summary,
            store: rec.store,
            versions: rec.versions,
            keys: rec.keys,
            figures: self.figures,
            inserted: self.inserted,
            base,
            ids: self.ids,
            rules: self.rules,
        }
    }

    /// Inserts sample `p`, which lies in (or on an edge of) triangle slot `t0`, and restores the
    /// Delaunay property by flips, in the order of the reference build.
    pub(super) fn insert(&mut self, p: u32, t0: u32) {
        let now = self.made as u32;
        let g = Arc::clone(&self.geo);
        let (w, buf, st) = (&mut self.w, &mut self.buf, &mut self.stats);
        buf.check.clear();
        buf.made.clear();
        buf.removed.clear();
        buf.removed_sse.clear();
        buf.added.clear();
        if self.rules.method == Method::Lift {
            w.lift(&g, p, t0, now, buf, st);
        } else {
            let t = w.tv[t0 as usize];
            let o: [i64; 3] = std::array::from_fn(|k| orient_grid(&g, t[k], t[(k + 1) % 3], p, st));
            match (0..3).find(|&k| o[k] == 0) {
                Some(k) => w.split_edge(p, t0, k, now, buf),
                None => w.split_triangle(p, t0, now, buf),
            }
            w.flip_to_delaunay(&g, p, now, buf, st);
        }
        // the insertion's triangles, settled: scanned once each, into the heap and the record
        for &old in &buf.removed_sse {
            w.sse.add(-old);
        }
        buf.made.sort_unstable();
        buf.made.dedup();
        for &s in &buf.made {
            let tv = w.tv[s as usize];
            let info = scan(&g, tv, st);
            w.info[s as usize] = info;
            w.sse.add(info.sse);
            w.heap.update(&w.info, s);
            buf.added.push((self.ids.keys(tv), 0));
        }
        let ids = self.ids;
        self.batch.removed.extend(buf.removed.iter().map(|&t| ids.keys(t)));
        self.batch.added.extend_from_slice(&buf.added);
        st.dict_ops += (buf.removed.len() + buf.added.len()) as u64 * 3;
    }
}

impl Work {
    /// `p` on edge `k` = (x, y) of slot `t0`: triangles (y, z, p), (z, x, p), and across it
    /// (x, q, p), (q, y, p); the new edges queued for the flip check.
    fn split_edge(&mut self, p: u32, t0: u32, k: usize, now: u32, buf: &mut Buffers) {
        let w = self;
        let t = w.tv[t0 as usize];
        let (x, y, z) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
        let n = w.adj[t0 as usize];
        let (n_xy, n_yz, n_zx) = (n[k], n[(k + 1) % 3], n[(k + 2) % 3]);
        let a = t0;
        let b = w.new_slot();
        let (c, d) = if n_xy == NONE { (NONE, NONE) } else { (n_xy, w.new_slot()) };
        w.set(a, [y, z, p], [n_yz, b, d], now, buf, false);
        w.set(b, [z, x, p], [n_zx, c, a], now, buf, true);
        w.relink(b, n_zx, z, x);
        buf.check.extend([a, b]);
        if c != NONE {
            let j = w.edge_of(c, y, x);
            let q = w.tv[c as usize][(j + 2) % 3];
            let m = w.adj[c as usize];
            let (n_xq, n_qy) = (m[(j + 1) % 3], m[(j + 2) % 3]);
            w.set(c, [x, q, p], [n_xq, d, b], now, buf, false);
            w.set(d, [q, y, p], [n_qy, a, c], now, buf, true);
            w.relink(d, n_qy, q, y);
            buf.check.extend([c, d]);
        }
    }

    /// `p` strictly inside slot `t0` = (a, b, c): the fan (a, b, p), (b, c, p), (c, a, p).
    fn split_triangle(&mut self, p: u32, t0: u32, now: u32, buf: &mut Buffers) {
        let w = self;
        let [a, b, c] = w.tv[t0 as usize];
        let n = w.adj[t0 as usize];
        let s1 = w.new_slot();
        let s2 = w.new_slot();
        w.set(t0, [a, b, p], [n[0], s1, s2], now, buf, false);
        w.set(s1, [b, c, p], [n[1], s2, t0], now, buf, true);
        w.set(s2, [c, a, p], [n[2], t0, s1], now, buf, true);
        w.relink(s1, n[1], b, c);
        w.relink(s2, n[2], c, a);
        buf.check.extend([t0, s1, s2]);
    }

    /// Flips the queued edges opposite `p` while they fail the exact `incircle` test.
    fn flip_to_delaunay(&mut self, g: &Geo, p: u32, now: u32, buf: &mut Buffers, st: &mut TinStats) {
        let w = self;
        while let Some(sa) = buf.check.pop() {
            // triangle (u, v, p) in slot sa, unless a flip took it
            let [u, v, pp] = w.tv[sa as usize];
            if pp != p {
                continue;
            }
            let sb = w.adj[sa as usize][0];
            if sb == NONE {
                continue;
            }
            let j = w.edge_of(sb, v, u);
            let q = w.tv[sb as usize][(j + 2) % 3];
            if incircle_grid(g, u, v, p, q, st) > 0 {
                st.flips += 1;
                let na = w.adj[sa as usize];
                let (n_vp, n_pu) = (na[1], na[2]);
                let nb = w.adj[sb as usize];
                let (n_uq, n_qv) = (nb[(j + 1) % 3], nb[(j + 2) % 3]);
                w.set(sa, [u, q, p], [n_uq, sb, n_pu], now, buf, false);
                w.set(sb, [q, v, p], [n_qv, n_vp, sa], now, buf, false);
                w.relink(sa, n_uq, u, q);
                w.relink(sb, n_vp, v, p);
                buf.check.extend([sa, sb]);
            }
        }
    }
}

impl Work {
    /// The paper's step on the lifted samples: the triangles whose circumcircle strictly holds
    /// `p` (lit: lifted `orient3d` is `incircle`), found from slot `t0` across their edges in the
    /// reference build's order (so the same tests are made and counted), are replaced by the fan
    /// from `p` to the cavity's boundary; a border edge of the grid that `p` lies on is split (no
    /// triangle on it). The fan has more triangles than the cavity: its first ones take the
    /// cavity's slots.
    fn lift(&mut self, g: &Geo, p: u32, t0: u32, now: u32, buf: &mut Buffers, st: &mut TinStats) {
        let w = self;
        let off_grid = !g.extra.is_empty();
        let orient = |a: u32, b: u32, c: u32, st: &mut TinStats| {
            if off_grid {
                g.orient(a, b, c, st).partial_cmp(&0.0).map_or(0, |o| o as i64)
            } else {
                orient_grid(g, a, b, c, st)
            }
        };
        let incircle = |a: u32, b: u32, c: u32, d: u32, st: &mut TinStats| {
            if off_grid {
                g.incircle(a, b, c, d, st).partial_cmp(&0.0).map_or(0, |o| o as i32)
            } else {
                incircle_grid(g, a, b, c, d, st)
            }
        };
        let (lit, todo, fan) = (&mut buf.lit, &mut buf.todo, &mut buf.fan);
        lit.clear();
        todo.clear();
        fan.clear();
        lit.push(t0);
        todo.push((t0, 0));
        while let Some((f, first)) = todo.pop() {
            for j in 0..3 {
                let k = (first + j) % 3;
                let (u, v) = (w.tv[f as usize][k], w.tv[f as usize][(k + 1) % 3]);
                let n = w.adj[f as usize][k];
                if n == NONE {
                    // the grid's border: split where p lies on it
                    if orient(u, v, p, st) != 0 {
                        fan.push((u, v, NONE));
                    }
                    continue;
                }
                if lit.contains(&n) {
                    continue;
                }
                let e = w.edge_of(n, v, u);
                let q = w.tv[n as usize][(e + 2) % 3];
                if incircle(v, u, q, p, st) > 0 {
                    lit.push(n);
                    todo.push((n, e));
                } else {
                    fan.push((u, v, n));
                }
            }
        }
        let (lit, fan) = (std::mem::take(&mut buf.lit), std::mem::take(&mut buf.fan));
        let slots: Vec<u32> = (0..fan.len()).map(|i| lit.get(i).copied().unwrap_or_else(|| w.new_slot())).collect();
        for (i, &(u, v, n)) in fan.iter().enumerate() {
            // across (v, p): the fan triangle from v; across (p, u): the one to u
            let next = fan.iter().position(|f| f.0 == v).map_or(NONE, |j| slots[j]);
            let prev = fan.iter().position(|f| f.1 == u).map_or(NONE, |j| slots[j]);
            w.set(slots[i], [u, v, p], [n, next, prev], now, buf, i >= lit.len());
            w.relink(slots[i], n, u, v);
        }
        (buf.lit, buf.fan) = (lit, fan);
    }
}

impl TerrainBuild {
    /// A check used by tests: the working triangulation's triangles equal the
    /// current version's in the record.
    #[doc(hidden)]
    #[must_use]
    pub fn working_matches_record(&mut self) -> bool {
        // every version committed, the record thread joined (and started again after)
        self.flush();
        let r = std::mem::replace(&mut self.sink, Sink::Gone).join();
        let mut rec = Vec::new();
        let ids = self.ids;
        r.store.for_each_triangle(&r.ver, &mut |t, _| rec.push(smallest_first(t.map(|x| ids.sample(x)))));
        let all_there = r.versions.len() == self.made;
        self.sink = Sink::new(r);
        let mut work: Vec<[u32; 3]> = self.w.tv.iter().map(|&t| smallest_first(t)).collect();
        work.sort_unstable();
        rec.sort_unstable();
        all_there && work == rec
    }
}

impl Greedy for TerrainBuild {
    /// A triangle slot of the working triangulation.
    type At = u32;
    type Stop = OverBudget;
    fn figures(&mut self) -> (f64, usize, usize) {
        (max_error(&self.w), self.points, self.w.tv.len())
    }
    fn worst(&mut self) -> Option<(u32, u32)> {
        self.w.heap.top().map(|t| (self.w.info[t as usize].cand, t))
    }
    fn stop_before(&self, i: usize) -> Option<OverBudget> {
        if self.max_bytes.is_some() && (i == 0 || self.made.is_multiple_of(64)) { self.over_budget() } else { None }
    }
    fn circumcenter(&mut self, t: u32) -> Option<u32> {
        // the build's own vertices (a resumed build copied its prefix's)
        let t = self.w.tv[t as usize];
        Arc::get_mut(&mut self.geo).and_then(|g| g.circumcenter_vertex(t, &mut self.stats))
    }
    fn insert_at(&mut self, p: u32, t: u32) {
        self.insert(p, t);
    }
    fn commit(&mut self, p: u32) {
        self.inserted.push(p);
        self.points += 1;
        self.snapshot();
    }
}
