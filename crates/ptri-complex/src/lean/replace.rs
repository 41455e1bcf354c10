//! One change of a version made whole: the triangles removed and added, each touched vertex's
//! list built once from its old one and written once.

#[allow(clippy::wildcard_imports)]
use super::*;

/// One rotation's change in a [`Store::replace`]: in `vertex`'s list, the entry `second → third`
/// (with `data`) removed or added.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ListOp {
    /// The vertex whose list changes.
    pub vertex: u32,
    /// The entry's second vertex.
    pub second: u32,
    /// Its third vertex.
    pub third: u32,
    /// Its data (ignored by a store without data).
    pub data: u32,
    /// Added (else removed).
    pub added: bool,
}

/// One touched vertex of a [`Store::replace`]: its ops `ops[first..end]` and its old list's run.
#[derive(Clone, Copy, Debug)]
struct Group {
    vertex: u32,
    first: u32,
    end: u32,
    old_run: u32,
}

/// Buffers for [`Store::replace`], kept between calls.
#[derive(Default, Debug)]
pub struct ReplaceScratch {
    ops: Vec<ListOp>,
    list: Vec<u32>,
    groups: Vec<Group>,
}

impl Store {
    /// One change of a complex made for the callers that know it whole: the triangles `removed`
    /// (each present) go, the triangles `added` (`(t, data)`, each absent) come, and every
    /// vertex they touch gets its new list built once, from its old list and its changes, and
    /// written once. `scratch` is reused between calls (no allocation once it has grown).
    pub fn replace(
        &mut self,
        v: &mut Version,
        removed: &[[u32; 3]],
        added: &[([u32; 3], u32)],
        scratch: &mut ReplaceScratch,
    ) -> u64 {
        self.replace_cached(v, removed, added, scratch, None)
    }

    /// [`replace`](Store::replace) with the caller's table of each vertex's list run in `v`:
    /// `cache.0[cache.1(x)]` is vertex `x`'s run, [`NIL`] when `x` is not a vertex of `v` (the
    /// table is complete: it saves the trie walk that finds each old list, and the one that
    /// finds nothing for a new vertex); the runs written are put there. Valid only while `v` is
    /// changed through this table alone (a build's working version).
    ///
    /// Returns its key comparisons: trie nodes visited (a lookup the table did not save, and each
    /// write) and list entries compared.
    #[allow(clippy::type_complexity)]
    pub fn replace_cached(
        &mut self,
        v: &mut Version,
        removed: &[[u32; 3]],
        added: &[([u32; 3], u32)],
        scratch: &mut ReplaceScratch,
        cache: Option<(&mut [u32], &dyn Fn(u32) -> usize)>,
    ) -> u64 {
        scratch.plan(removed, added);
        self.replace_planned(v, removed.len(), added.len(), scratch, cache)
    }

    /// [`replace_cached`](Store::replace_cached) of the change planned in `scratch`
    /// ([`ReplaceScratch::plan`] here, or [`ReplaceScratch::set_ops`] with the ops another
    /// thread planned): `removed` triangles go, `added` come.
    #[allow(clippy::type_complexity)]
    pub fn replace_planned(
        &mut self,
        v: &mut Version,
        removed: usize,
        added: usize,
        scratch: &mut ReplaceScratch,
        mut cache: Option<(&mut [u32], &dyn Fn(u32) -> usize)>,
    ) -> u64 {
        let ReplaceScratch { ops, list, groups } = scratch;
        let mut keys = 0u64;
        // each vertex's old list first, all of them before any is read: their loads (from all
        // over the arena) go out together
        groups.clear();
        let mut words = 0;
        let mut i = 0;
        while i < ops.len() {
            let x = ops[i].vertex;
            let mut j = i + 1;
            while j < ops.len() && ops[j].vertex == x {
                j += 1;
            }
            let old = match cache.as_mut() {
                Some((c, at)) => c[at(x)],
                None => {
                    keys += v.depth();
                    self.run(v, x)
                }
            };
            words += self.lists.get(old).len();
            groups.push(Group { vertex: x, first: i as u32, end: j as u32, old_run: old });
            i = j;
        }
        list.reserve(words + ops.len() * 3);
        let stride = self.stride;
        // every old entry is compared with the vertex's removals; each list written walks the trie
        keys += (words / stride) as u64 + groups.len() as u64 * v.depth();
        for &Group { vertex: x, first, end, old_run: old } in groups.iter() {
            let group = &ops[first as usize..end as usize];
            list.clear();
            for e in self.lists.get(old).chunks_exact(stride) {
                if !group.iter().any(|o| !o.added && o.second == e[0] && o.third == e[1]) {
                    list.extend_from_slice(e);
                }
            }
            for o in group.iter().filter(|o| o.added) {
                list.extend_from_slice(&[o.second, o.third, o.data][..stride]);
            }
            let run = self.lists.put(list);
            let prev = self.set_run(v, x, run);
            self.lists.release(prev);
            if let Some((c, at)) = cache.as_mut() {
                c[at(x)] = run;
            }
        }
        v.triangles = v.triangles + added as u32 - removed as u32;
        keys
    }
}

impl ReplaceScratch {
    /// Plans replacing `removed` by `added`: every rotation's change of a list, grouped by
    /// vertex by a stable sort (a vertex's entries keep their order).
    pub fn plan(&mut self, removed: &[[u32; 3]], added: &[([u32; 3], u32)]) {
        let ops = &mut self.ops;
        ops.clear();
        let op = |vertex, second, third, data, added| ListOp { vertex, second, third, data, added };
        for &[a, b, c] in removed {
            ops.extend([op(a, b, c, 0, false), op(b, c, a, 0, false), op(c, a, b, 0, false)]);
        }
        for &([a, b, c], d) in added {
            ops.extend([op(a, b, c, d, true), op(b, c, a, d, true), op(c, a, b, d, true)]);
        }
        if ops.len() <= 64 {
            for i in 1..ops.len() {
                let o = ops[i];
                let mut j = i;
                while j > 0 && ops[j - 1].vertex > o.vertex {
                    ops[j] = ops[j - 1];
                    j -= 1;
                }
                ops[j] = o;
            }
        } else {
            ops.sort_by_key(|o| o.vertex);
        }
    }

    /// The changes planned, grouped by vertex.
    #[must_use]
    pub fn ops(&self) -> &[ListOp] {
        &self.ops
    }

    /// Sets the planned changes to `ops` (as [`plan`](Self::plan) made them, on another thread).
    pub fn set_ops(&mut self, ops: impl IntoIterator<Item = ListOp>) {
        self.ops.clear();
        self.ops.extend(ops);
    }
}
