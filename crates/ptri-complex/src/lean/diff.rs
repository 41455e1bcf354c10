//! What changed between two versions of one store: a walk of both tries at once that skips every
//! subtree they share, so its cost is that of the change (times the trie's depth), not of the
//! versions.
//!
//! ```text
//!   version a ─► [n7]            version b ─► [n9]          shared nodes (n3, n4) are one node:
//!               /    \                       /    \         the walk does not enter them; it
//!            [n3]   [n5]                  [n3]   [n8]       compares n5 with n8, down to the
//!                     │                            │        lists that differ
//!                   run r2                       run r6
//! ```

use super::{NIL, Store, Version, W};

/// One side of the walk: no node, a node, or a level above a version's root (the trie of a
/// smaller version sits under the digit-0 chain of a taller one).
#[derive(Copy, Clone, PartialEq, Eq)]
enum Side {
    Nil,
    Node(u32),
    /// Above `root`, whose height is `height`.
    Above {
        root: u32,
        height: u32,
    },
}

impl Store {
    fn bitmap(&self, s: Side) -> u32 {
        match s {
            Side::Nil => 0,
            Side::Node(x) => self.nodes.pool.get(x),
            Side::Above { .. } => 1,
        }
    }

    /// The child of `s` (at `level`) for digit `d`: a node, or at level 0 a list run (`NIL`).
    fn child_side(&self, s: Side, d: u32, level: u32) -> (Side, u32) {
        match s {
            Side::Nil => (Side::Nil, NIL),
            Side::Node(x) => {
                let c = self.nodes.child(x, d);
                if level == 0 || c == NIL { (Side::Nil, c) } else { (Side::Node(c), c) }
            }
            Side::Above { root, height } => {
                if d != 0 {
                    (Side::Nil, NIL)
                } else if level - 1 == height {
                    (Side::Node(root), root)
                } else {
                    (Side::Above { root, height }, NIL)
                }
            }
        }
    }

    fn side_at(v: &Version, level: u32) -> Side {
        if v.root == NIL {
            Side::Nil
        } else if v.height == level {
            Side::Node(v.root)
        } else {
            Side::Above { root: v.root, height: v.height }
        }
    }

    /// Calls `f(vertex, run in a, run in b)` for every vertex whose list run differs between
    /// versions `a` and `b` (`NIL` where it is not a vertex), in ascending vertex order, without
    /// entering any subtree the two share. Cost: O(changed vertices × trie depth).
    ///
    /// Both versions must be readable in this store and **frozen** ([`freeze`](Store::freeze)d
    /// here, or in a store this one was forked from after they were made): then one node index
    /// is one node in both, and a node they share is a subtree they share.
    pub fn for_each_changed_run(&self, a: &Version, b: &Version, f: &mut dyn FnMut(u32, u32, u32)) {
        let top = a.height.max(b.height);
        if a.root == NIL && b.root == NIL {
            return;
        }
        self.walk_changes(Self::side_at(a, top), Self::side_at(b, top), top, 0, f);
    }

    fn walk_changes(&self, a: Side, b: Side, level: u32, base: u32, f: &mut dyn FnMut(u32, u32, u32)) {
        if a == b {
            return;
        }
        let mut bm = self.bitmap(a) | self.bitmap(b);
        while bm != 0 {
            let d = bm.trailing_zeros();
            bm &= bm - 1;
            let key = base | (u64::from(d) << (W * level)) as u32;
            let (ca, ra) = self.child_side(a, d, level);
            let (cb, rb) = self.child_side(b, d, level);
            if level == 0 {
                if ra != rb {
                    f(key, ra, rb);
                }
            } else if ca != cb {
                self.walk_changes(ca, cb, level - 1, key, f);
            }
        }
    }

    /// The triangles of `a` that are not in `b` (`removed(t, data)`) and of `b` that are not in
    /// `a` (`added(t, data)`), each once with its smallest vertex first, and the vertices of only
    /// one of them (`vertex(x, in_b)`). A triangle whose data differs is removed and added. Same
    /// cost and conditions as [`for_each_changed_run`](Store::for_each_changed_run), plus the
    /// changed lists.
    pub fn for_each_changed_triangle(
        &self,
        a: &Version,
        b: &Version,
        removed: &mut dyn FnMut([u32; 3], u32),
        added: &mut dyn FnMut([u32; 3], u32),
        vertex: &mut dyn FnMut(u32, bool),
    ) {
        let s = self.stride;
        let data = |e: &[u32]| if s == 3 { e[2] } else { NIL };
        self.for_each_changed_run(a, b, &mut |x, ra, rb| {
            if (ra == NIL) != (rb == NIL) {
                vertex(x, rb != NIL);
            }
            let (la, lb) = (self.lists.get(ra), self.lists.get(rb));
            for e in la.chunks_exact(s) {
                if x < e[0] && x < e[1] && !lb.chunks_exact(s).any(|g| g == e) {
                    removed([x, e[0], e[1]], data(e));
                }
            }
            for e in lb.chunks_exact(s) {
                if x < e[0] && x < e[1] && !la.chunks_exact(s).any(|g| g == e) {
                    added([x, e[0], e[1]], data(e));
                }
            }
        });
    }

    /// The first triangle in map order ([`for_each_triangle`](Store::for_each_triangle)'s first)
    /// and its data, in O(trie depth): the smallest vertex's first entry.
    #[must_use]
    pub fn first_triangle(&self, v: &Version) -> Option<([u32; 3], u32)> {
        fn first(s: &Store, x: u32, base: u32, level: u32) -> Option<([u32; 3], u32)> {
            let mut bm = s.nodes.pool.get(x);
            while bm != 0 {
                let d = bm.trailing_zeros();
                bm &= bm - 1;
                let key = base | (u64::from(d) << (W * level)) as u32;
                let c = s.nodes.child(x, d);
                let found = if level == 0 {
                    // the smallest vertex is the smallest in each of its entries
                    s.lists
                        .get(c)
                        .chunks_exact(s.stride)
                        .next()
                        .map(|e| ([key, e[0], e[1]], if s.stride == 3 { e[2] } else { NIL }))
                } else {
                    first(s, c, key, level - 1)
                };
                if found.is_some() {
                    return found;
                }
            }
            None
        }
        if v.root == NIL { None } else { first(self, v.root, 0, v.height) }
    }

    /// The position of triangle `t` (smallest vertex first) in map order among the triangles of
    /// its smallest vertex: with that vertex, the key that sorts triangles as
    /// [`for_each_triangle`](Store::for_each_triangle) visits them. `None` if absent.
    #[must_use]
    pub fn map_position(&self, v: &Version, t: [u32; 3]) -> Option<(u32, u32)> {
        let s = self.stride;
        self.list(v, t[0]).chunks_exact(s).position(|e| e[0] == t[1] && e[1] == t[2]).map(|i| (t[0], i as u32))
    }

    /// The number of node slots handed out: a store forked later from the same one holds at
    /// least as many (what tells which of two such forks can read the other's versions).
    #[must_use]
    pub fn node_slots(&self) -> u32 {
        self.nodes.pool.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Random triangle sets as versions of one store, each frozen; the walk's changes equal the
    /// set differences, for every pair, forks included.
    #[test]
    fn changes_are_the_set_differences() {
        let mut s = Store::new();
        let mut rng = 0x1234_5678_9abc_def0u64;
        let mut next = || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            rng
        };
        type Set = Vec<([u32; 3], u32)>;
        let mut versions: Vec<(Version, Set)> = Vec::new();
        let mut v = Version::empty();
        let mut set: Set = Vec::new();
        for round in 0..60 {
            // add a few triangles over a spread of ids (some large, to grow the trie), drop some
            for _ in 0..(next() % 40) {
                let m = if round % 7 == 0 { 1 << 20 } else { 600 };
                let mut t = [(next() % m) as u32, (next() % m) as u32, (next() % m) as u32];
                if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
                    continue;
                }
                let i = (0..3).min_by_key(|&i| t[i]).unwrap_or(0);
                t = [t[i], t[(i + 1) % 3], t[(i + 2) % 3]];
                if set.iter().any(|(u, _)| u == &t) {
                    continue;
                }
                let d = (next() % 1000) as u32;
                s.add_triangle(&mut v, t, d);
                set.push((t, d));
            }
            for _ in 0..(next() % 10) {
                if set.is_empty() {
                    break;
                }
                let (t, _) = set.swap_remove((next() % set.len() as u64) as usize);
                s.replace(&mut v, &[t], &[], &mut super::super::ReplaceScratch::default());
            }
            if round % 5 == 3 && !set.is_empty() {
                let i = (next() % set.len() as u64) as usize;
                set[i].1 += 1;
                s.update_data(&mut v, set[i].0, set[i].1);
            }
            s.freeze();
            versions.push((v, set.clone()));
        }
        let fork = s.fork();
        for (i, (va, sa)) in versions.iter().enumerate() {
            for (vb, sb) in versions.iter().skip(i % 3).step_by(4) {
                for store in [&s, &fork] {
                    let (mut rem, mut add) = (Vec::new(), Vec::new());
                    let mut gained = Vec::new();
                    store.for_each_changed_triangle(
                        va,
                        vb,
                        &mut |t, d| rem.push((t, d)),
                        &mut |t, d| add.push((t, d)),
                        &mut |x, in_b| gained.push((x, in_b)),
                    );
                    let verts = |set: &Set| {
                        let mut v: Vec<u32> = set.iter().flat_map(|(t, _)| *t).collect();
                        v.sort_unstable();
                        v.dedup();
                        v
                    };
                    let (xa, xb) = (verts(sa), verts(sb));
                    let mut want_gained: Vec<(u32, bool)> =
                        xa.iter().filter(|x| !xb.contains(x)).map(|&x| (x, false)).collect();
                    want_gained.extend(xb.iter().filter(|x| !xa.contains(x)).map(|&x| (x, true)));
                    want_gained.sort_unstable();
                    gained.sort_unstable();
                    assert_eq!(gained, want_gained);
                    let mut want_rem: Vec<_> = sa.iter().filter(|x| !sb.contains(x)).copied().collect();
                    let mut want_add: Vec<_> = sb.iter().filter(|x| !sa.contains(x)).copied().collect();
                    for x in [&mut rem, &mut add, &mut want_rem, &mut want_add] {
                        x.sort_unstable();
                    }
                    assert_eq!((rem, add), (want_rem, want_add));
                }
            }
            // the first triangle and map positions agree with the walk
            let mut all = Vec::new();
            s.for_each_triangle(va, &mut |t, d| all.push((t, d)));
            assert_eq!(s.first_triangle(va), all.first().copied());
            let mut keyed: Vec<_> = all.iter().map(|&(t, d)| (s.map_position(va, t).unwrap(), t, d)).collect();
            keyed.sort_unstable();
            assert_eq!(keyed.into_iter().map(|(_, t, d)| (t, d)).collect::<Vec<_>>(), all);
        }
    }
}
