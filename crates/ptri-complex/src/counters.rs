//! Operation counters, per thread.
//!
//! The paper measures the cost of the persistent complex in *dictionary operations* (one per lookup,
//! insertion or removal in the vertex map) and *key comparisons* (tree nodes visited plus
//! association-list entries visited). Every complex operation adds to the counters of the thread
//! that runs it, whatever version or backend it works on; [`measure`] reads what a closure did.
//!
//! The counters are plain thread-local cells (no atomics, no locks). With the default `counters`
//! feature off, every function here returns zeros and the increments compile to nothing.

use std::cell::Cell;
use std::ops::{Add, Sub};

/// A reading of the counters.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// Dictionary (vertex-map) operations: lookups, insertions and removals.
    pub dict_ops: u64,
    /// Key comparisons: map nodes visited plus association-list entries visited.
    pub key_comparisons: u64,
}

impl Sub for Counts {
    type Output = Counts;
    fn sub(self, o: Counts) -> Counts {
        Counts {
            dict_ops: self.dict_ops.wrapping_sub(o.dict_ops),
            key_comparisons: self.key_comparisons.wrapping_sub(o.key_comparisons),
        }
    }
}

impl Add for Counts {
    type Output = Counts;
    fn add(self, o: Counts) -> Counts {
        Counts {
            dict_ops: self.dict_ops.wrapping_add(o.dict_ops),
            key_comparisons: self.key_comparisons.wrapping_add(o.key_comparisons),
        }
    }
}

thread_local! {
    static COUNTS: Cell<Counts> = const { Cell::new(Counts { dict_ops: 0, key_comparisons: 0 }) };
}

/// Whether counting is compiled in (the `counters` feature).
pub const ENABLED: bool = cfg!(feature = "counters");

/// The counts of this thread since it started (or since [`reset`]).
#[must_use]
pub fn read() -> Counts {
    if ENABLED { COUNTS.with(Cell::get) } else { Counts::default() }
}

/// Sets this thread's counts (a thread that did work for another gives it back its counts).
pub fn set(c: Counts) {
    if ENABLED {
        COUNTS.with(|x| x.set(c));
    }
}

/// Resets this thread's counts to zero.
pub fn reset() {
    if ENABLED {
        COUNTS.with(|c| c.set(Counts::default()));
    }
}

/// Runs `f` and returns what it counted on this thread.
pub fn measure<R>(f: impl FnOnce() -> R) -> (R, Counts) {
    let before = read();
    let r = f();
    (r, read() - before)
}

#[inline(always)]
pub(crate) fn dict_op() {
    if ENABLED {
        COUNTS.with(|c| {
            let mut x = c.get();
            x.dict_ops += 1;
            c.set(x);
        });
    }
}

#[inline(always)]
pub(crate) fn compares(n: u64) {
    if ENABLED {
        COUNTS.with(|c| {
            let mut x = c.get();
            x.key_comparisons += n;
            c.set(x);
        });
    }
}
