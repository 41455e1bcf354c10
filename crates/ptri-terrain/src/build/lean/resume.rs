//! A lean build resumed at a version: its working triangulation rebuilt from the record.

#[allow(clippy::wildcard_imports)]
use super::*;

fn r_len(t: &Terrain) -> usize {
    t.record.versions.len()
}

impl Terrain {
    /// A build that goes on from version `k` with new `limits`: it shares versions `0..=k` with
    /// this terrain (their arenas, chunk by chunk) and rebuilds its working triangulation from
    /// version `k` (O(triangles + samples)). Its versions after `k` are its own.
    #[must_use]
    pub fn resume(&self, k: usize, limits: Limits) -> TerrainBuild {
        let limits = Limits { max_error: pow2_scale(limits.max_error, self.geo.k), ..limits };
        let k = k.min(r_len(self) - 1);
        let started = clock();
        let r = &self.record;
        let mut store = r.store.fork();
        store.freeze();
        let ver = r.versions[k];
        let mut w = Work { heap: Heap::below(limits.max_error), ..Work::default() };
        let mut st = self.stats;
        // the working state from version k: its triangles, each turned as it was made (every
        // triangle made by an insertion ends at the sample it inserted, the newest of its three;
        // the corners' two start at the first corner, the smallest), so that the resumed build
        // takes its flips in the original order; their neighbours, their scans
        // a build that inserts circumcenters goes on with its own copy of the vertices off the
        // grid, those of versions 0..=k (the later ones are the original's)
        let geo = if self.rules.insert == Insert::Circumcenter {
            let n = self.geo.grid.heights.len() as u32;
            let mut g = Geo::clone(&self.geo);
            g.extra.truncate(self.inserted[..=k].iter().filter(|&&p| p != NONE && p >= n).count());
            Arc::new(g)
        } else {
            Arc::clone(&self.geo)
        };
        let vertices = geo.grid.heights.len() + geo.extra.len();
        let mut step = vec![0u32; vertices];
        for (j, &p) in self.inserted[..=k].iter().enumerate().skip(1) {
            step[p as usize] = j as u32;
        }
        // the corners' two triangles as the build made them, from the corner at (0, 0)
        let corner = geo.index(0, 0);
        let newest = |t: [u32; 3]| -> [u32; 3] {
            let r = t.map(|x| step[x as usize]);
            match (0..3).max_by_key(|&j| r[j]) {
                Some(m) if r[m] > 0 => [t[(m + 1) % 3], t[(m + 2) % 3], t[m]],
                _ => match (0..3).find(|&j| t[j] == corner) {
                    Some(m) => [t[m], t[(m + 1) % 3], t[(m + 2) % 3]],
                    None => t,
                },
            }
        };
        let mut tris = Vec::with_capacity(ver.triangles());
        let ids = r.ids;
        store.for_each_triangle(&ver, &mut |t, _| tris.push(newest(smallest_first(t.map(|x| ids.sample(x))))));
        let mut slot_of = std::collections::HashMap::with_capacity(tris.len() * 3);
        for (s, t) in tris.iter().enumerate() {
            for e in 0..3 {
                slot_of.insert((t[e], t[(e + 1) % 3]), s as u32);
            }
        }
        for t in &tris {
            let s = w.new_slot();
            w.tv[s as usize] = *t;
            w.adj[s as usize] = std::array::from_fn(|e| slot_of.get(&(t[(e + 1) % 3], t[e])).copied().unwrap_or(NONE));
            let info = scan(&geo, *t, &mut st);
            w.info[s as usize] = info;
            w.sse.add(info.sse);
            w.heap.update(&w.info, s);
        }
        // the record's table of each vertex's list run in version k (complete: NIL where none)
        let mut runs = vec![NIL; vertices];
        store.for_each_run(&ver, &mut |x, r| runs[ids.sample(x) as usize] = r);
        let points = self.base + k;
        let more = k + 1 == r.versions.len() || limits.allow(max_error(&w), points, ver.triangles());
        let rec = Recorder::new(store, ver, r.versions[..=k].to_vec(), r.keys[..=k].to_vec(), ids, runs);
        TerrainBuild {
            geo,
            s: Lean::on(ids, w, rec),
            scratch: crate::build::insert::Scratch::default(),
            made: k + 1,
            figures: self.figures[..=k].to_vec(),
            inserted: self.inserted[..=k].to_vec(),
            valid: crate::build::valid_count(&self.geo),
            points,
            stats: st,
            limits,
            more,
            ms: since(started),
            rules: self.rules,
            max_bytes: None,
        }
    }
}
