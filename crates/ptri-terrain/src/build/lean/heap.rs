//! The per-triangle error sums and the heap of live candidates above the error limit.

#[allow(clippy::wildcard_imports)]
use super::*;

/// A sum kept as an unevaluated pair `hi + lo` (Knuth's two-sum): adding and subtracting the
/// same values leaves no residue, so the sum of a version is its live triangles' sum, not the
/// history of its changes.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Sum {
    pub(super) hi: f64,
    pub(super) lo: f64,
    /// The largest magnitude the sum has held since it was last summed afresh: a pair of doubles
    /// keeps about 2^-100 of it, so a sum that falls far below it is summed again from its terms.
    pub(super) peak: f64,
}

impl Sum {
    pub(super) fn add(&mut self, x: f64) {
        let s = self.hi + x;
        let bp = s - self.hi;
        let err = (self.hi - (s - bp)) + (x - bp);
        self.hi = s;
        self.lo += err;
        // renormalise so `lo` stays small
        let s2 = self.hi + self.lo;
        self.lo -= s2 - self.hi;
        self.hi = s2;
        self.peak = self.peak.max(s2.abs()).max(x.abs());
    }
    /// Whether the value may have lost digits to the pair's precision (it is below 2^-90 of the
    /// largest magnitude it held): then the caller sums the terms again.
    pub(super) fn faded(&self) -> bool {
        self.peak > 0.0 && self.value().abs() < self.peak * FADED
    }
    pub(super) fn value(self) -> f64 {
        self.hi + self.lo
    }
}

/// An entry of the heap: a slot's key (its error, then its candidate sample) kept inline, so
/// that sifting compares neighbouring entries instead of loading each slot's figures.
#[derive(Clone, Copy)]
pub(super) struct Entry {
    pub(super) err: f64,
    pub(super) cand: u32,
    pub(super) slot: u32,
}

impl Entry {
    /// Whether `self` comes before `o`: larger error first, ties by the smaller sample index
    /// (the order of the reference build's heap; live candidates are distinct, so the order is
    /// strict and the top does not depend on the heap's shape).
    #[inline]
    pub(super) fn above(&self, o: &Entry) -> bool {
        match self.err.total_cmp(&o.err) {
            std::cmp::Ordering::Greater => true,
            std::cmp::Ordering::Less => false,
            std::cmp::Ordering::Equal => self.cand < o.cand,
        }
    }
}

/// An indexed 4-ary max-heap of triangle slots, by error. Only slots whose error is above
/// `floor` (the build's max-error limit) are in it: the others can never be the worst triangle
/// while the build goes on, so they cost no heap work at all.
#[derive(Clone)]
pub(super) struct Heap {
    pub(super) h: Vec<Entry>,
    pub(super) pos: Vec<u32>,
    pub(super) floor: f64,
}

impl Default for Heap {
    fn default() -> Self {
        Heap { h: Vec::new(), pos: Vec::new(), floor: f64::NEG_INFINITY }
    }
}

impl Heap {
    /// An empty heap for a build that stops at max error `limit`.
    pub(super) fn below(limit: f64) -> Heap {
        Heap { floor: if limit.is_nan() { f64::NEG_INFINITY } else { limit }, ..Heap::default() }
    }
    pub(super) fn up(&mut self, mut i: usize) {
        let e = self.h[i];
        while i > 0 {
            let parent = (i - 1) / ARITY;
            let q = self.h[parent];
            if !e.above(&q) {
                break;
            }
            self.h[i] = q;
            self.pos[q.slot as usize] = i as u32;
            i = parent;
        }
        self.h[i] = e;
        self.pos[e.slot as usize] = i as u32;
    }
    pub(super) fn down(&mut self, mut i: usize) {
        let e = self.h[i];
        let n = self.h.len();
        loop {
            let first = ARITY * i + 1;
            if first >= n {
                break;
            }
            let mut c = first;
            for j in first + 1..(first + ARITY).min(n) {
                if self.h[j].above(&self.h[c]) {
                    c = j;
                }
            }
            if !self.h[c].above(&e) {
                break;
            }
            self.h[i] = self.h[c];
            self.pos[self.h[i].slot as usize] = i as u32;
            i = c;
        }
        self.h[i] = e;
        self.pos[e.slot as usize] = i as u32;
    }
    /// Puts slot `s` where its (new) figures belong: in, moved, or out when it has no candidate.
    pub(super) fn update(&mut self, info: &[TriInfo], s: u32) {
        if self.pos.len() <= s as usize {
            self.pos.resize(s as usize + 1, NONE);
        }
        let at = self.pos[s as usize];
        let x = &info[s as usize];
        let has = x.cand != NONE && x.err > self.floor;
        let e = Entry { err: x.err, cand: x.cand, slot: s };
        match (at == NONE, has) {
            (true, false) => {}
            (true, true) => {
                self.h.push(e);
                self.up(self.h.len() - 1);
            }
            (false, true) => {
                self.h[at as usize] = e;
                self.up(at as usize);
                let at = self.pos[s as usize] as usize;
                self.down(at);
            }
            (false, false) => {
                self.pos[s as usize] = NONE;
                let last = self.h.pop().unwrap_or(e);
                if last.slot != s {
                    self.h[at as usize] = last;
                    self.pos[last.slot as usize] = at;
                    self.up(at as usize);
                    let at = self.pos[last.slot as usize] as usize;
                    self.down(at);
                }
            }
        }
    }
    pub(super) fn top(&self) -> Option<u32> {
        self.h.first().map(|e| e.slot)
    }
}
