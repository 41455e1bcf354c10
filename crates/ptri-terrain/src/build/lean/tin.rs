//! The lean store's edits of its flat triangulation: each writes the new triangles into slots
//! (reusing the replaced ones) and links their neighbours, so that the triangle across an edge is
//! one array read.

#[allow(clippy::wildcard_imports)]
use super::*;

impl Work {
    /// `p` on edge `k` = (x, y) of slot `t0`: triangles (y, z, p), (z, x, p), and across it
    /// (x, q, p), (q, y, p).
    pub(super) fn split_edge(
        &mut self,
        p: u32,
        t0: u32,
        k: usize,
        now: u32,
        buf: &mut Buffers,
    ) -> ([u32; 2], Option<[u32; 2]>) {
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
        if c == NONE {
            return ([a, b], None);
        }
        let j = w.edge_of(c, y, x);
        let q = w.tv[c as usize][(j + 2) % 3];
        let m = w.adj[c as usize];
        let (n_xq, n_qy) = (m[(j + 1) % 3], m[(j + 2) % 3]);
        w.set(c, [x, q, p], [n_xq, d, b], now, buf, false);
        w.set(d, [q, y, p], [n_qy, a, c], now, buf, true);
        w.relink(d, n_qy, q, y);
        ([a, b], Some([c, d]))
    }

    /// `p` strictly inside slot `t0` = (a, b, c): the fan (a, b, p), (b, c, p), (c, a, p).
    pub(super) fn split_triangle(&mut self, p: u32, t0: u32, now: u32, buf: &mut Buffers) -> [u32; 3] {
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
        [t0, s1, s2]
    }

    /// Flips edge (u, v) of slot `sa` = (u, v, p) with slot `sb` across it (its edge `j`, `q`
    /// its third corner): `sa` becomes (u, q, p), `sb` (q, v, p).
    pub(super) fn flip(&mut self, sa: u32, sb: u32, j: usize, now: u32, buf: &mut Buffers) -> [u32; 2] {
        let w = self;
        let [u, v, p] = w.tv[sa as usize];
        let q = w.tv[sb as usize][(j + 2) % 3];
        let na = w.adj[sa as usize];
        let (n_vp, n_pu) = (na[1], na[2]);
        let nb = w.adj[sb as usize];
        let (n_uq, n_qv) = (nb[(j + 1) % 3], nb[(j + 2) % 3]);
        w.set(sa, [u, q, p], [n_uq, sb, n_pu], now, buf, false);
        w.set(sb, [q, v, p], [n_qv, n_vp, sa], now, buf, false);
        w.relink(sa, n_uq, u, q);
        w.relink(sb, n_vp, v, p);
        [sa, sb]
    }

    /// Replaces the cavity `lit` by the fan from `p` to its boundary edges `fan` (each with the
    /// slot across it). The fan has more triangles than the cavity: its first ones take the
    /// cavity's slots.
    pub(super) fn fill(&mut self, p: u32, lit: &[u32], fan: &[(u32, u32, Option<u32>)], now: u32, buf: &mut Buffers) {
        let w = self;
        let mut slots = std::mem::take(&mut buf.slots);
        slots.clear();
        slots.extend((0..fan.len()).map(|i| lit.get(i).copied().unwrap_or_else(|| w.new_slot())));
        for (i, &(u, v, n)) in fan.iter().enumerate() {
            let n = n.unwrap_or(NONE);
            // across (v, p): the fan triangle from v; across (p, u): the one to u
            let next = fan.iter().position(|f| f.0 == v).map_or(NONE, |j| slots[j]);
            let prev = fan.iter().position(|f| f.1 == u).map_or(NONE, |j| slots[j]);
            w.set(slots[i], [u, v, p], [n, next, prev], now, buf, i >= lit.len());
            w.relink(slots[i], n, u, v);
        }
        buf.slots = slots;
    }
}
