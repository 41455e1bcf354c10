//! What a history holds, and that dropping a fork or a history gives its memory back (counted by
//! the allocator, exactly).

use ptri_hull::{BuildOptions, Distribution, Edit, Hull, Retention, build};
use stats_alloc::{INSTRUMENTED_SYSTEM, StatsAlloc};
use std::alloc::System;

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

fn live() -> isize {
    let s = GLOBAL.stats();
    // (reallocations are already in the allocated and deallocated totals)
    s.bytes_allocated as isize - s.bytes_deallocated as isize
}

#[test]
fn forks_share_their_past_and_dropping_gives_memory_back() {
    // one test in this binary, so no other thread allocates meanwhile
    let base = live();
    let pts = Distribution::OnSphere.points(20_000, 3);
    let Hull::Polytope(h) =
        build(pts, &BuildOptions { seed: 1, retention: Retention::FULL, ..BuildOptions::default() }).unwrap()
    else {
        panic!()
    };
    let held = live() - base;
    let steps = (h.len() - 1) as isize;
    // every version kept, at most ~1.6 KB a step here (the input and counters included)
    assert!(held / steps < 1_700, "{} bytes per step", held / steps);

    // a fork at the middle shares the first half: it holds about what its own steps need
    let before_fork = live();
    let f = h.fork(h.len() / 2, &Edit { reseed: Some(5), ..Edit::default() }).unwrap();
    let fork_held = live() - before_fork;
    let fork_steps = (f.len() - 1 - h.len() / 2) as isize;
    assert!(fork_held < held * 3 / 4, "a fork of half the steps held {fork_held} of {held}");
    assert!(fork_held / fork_steps < 2_000, "{} bytes per own step", fork_held / fork_steps);
    // the parent's versions are unchanged and the fork reads the shared past
    assert_eq!(f.snapshot(10).unwrap().faces(), h.snapshot(10).unwrap().faces());

    // dropping the fork gives back what it held, and dropping the history all the rest
    drop(f);
    let after_fork = live() - before_fork;
    assert!(after_fork.abs() < 4096, "{after_fork} bytes still held after dropping the fork");
    drop(h);
    let after = live() - base;
    assert!(after.abs() < 4096, "{after} bytes still held after dropping the history");

    // no history: records only, no copies
    let base = live();
    let pts = Distribution::OnSphere.points(20_000, 3);
    let Hull::Polytope(h) =
        build(pts, &BuildOptions { seed: 1, retention: Retention::None, ..BuildOptions::default() }).unwrap()
    else {
        panic!()
    };
    let none = live() - base;
    assert!(none < held / 3, "no history held {none}, full {held}");
    drop(h);
    assert!((live() - base).abs() < 4096, "{} bytes still held", live() - base);
}
