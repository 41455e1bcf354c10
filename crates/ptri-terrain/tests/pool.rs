//! The record on a host's pool (feature `pool`, what the threaded WebAssembly build sets up): the
//! versions equal those recorded in line, and two builds taking turns on one thread while a pool of
//! one thread holds the first one's record never wait on each other (the second takes its record
//! back and records in line). Run: `cargo test -p ptri-terrain --features pool --test pool`.
#![cfg(feature = "pool")]

use ptri_terrain::{Grid, Limits, Terrain, TerrainBuild, read_asc, record_apart, set_record_spawner};
use std::sync::mpsc::{Sender, channel};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::Duration;

type Job = Box<dyn FnOnce() + Send + 'static>;

/// A pool of one thread, as a browser worker's pool of one: jobs run one after another.
fn one_thread() -> &'static Mutex<Sender<Job>> {
    static POOL: OnceLock<Mutex<Sender<Job>>> = OnceLock::new();
    POOL.get_or_init(|| {
        let (tx, rx) = channel::<Job>();
        std::thread::spawn(move || {
            while let Ok(job) = rx.recv() {
                job();
            }
        });
        Mutex::new(tx)
    })
}

fn spawn(job: Job) -> bool {
    one_thread().lock().unwrap().send(job).is_ok()
}

fn jacksboro() -> Arc<Grid> {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/jacksboro.asc")).unwrap();
    Arc::new(read_asc(&text).unwrap())
}

fn same(a: &Terrain, b: &Terrain) {
    assert_eq!(a.len(), b.len());
    for k in (0..a.len()).step_by(97).chain([a.len() - 1]) {
        let (x, y) = (a.mesh(k), b.mesh(k));
        assert_eq!((x.positions, x.indices), (y.positions, y.indices), "version {k}");
    }
}

#[test]
fn pooled_records_equal_inline_ones_and_never_wait_on_a_job_that_has_not_started() {
    // the work in a thread of its own, so that a wait that never ends fails the test
    let (done, finished) = channel();
    std::thread::spawn(move || {
        let g = jacksboro();
        let (la, lb) =
            (Limits { max_error: 5.0, ..Limits::default() }, Limits { max_error: 20.0, ..Limits::default() });
        record_apart(false);
        let (inline_a, inline_b) = (Terrain::build(Arc::clone(&g), la), Terrain::build(Arc::clone(&g), lb));
        record_apart(true);
        assert!(set_record_spawner(spawn));
        // one build alone on the pool
        same(&Terrain::build(Arc::clone(&g), lb), &inline_b);
        // two builds taking turns on this thread: the pool's one thread holds a's record (which waits
        // for a's batches) while b's job waits behind it
        let mut a = TerrainBuild::new(Arc::clone(&g), la);
        let mut b = TerrainBuild::new(Arc::clone(&g), lb);
        let (mut more_a, mut more_b) = (true, true);
        while more_a || more_b {
            if more_a {
                more_a = a.advance(500).unwrap();
            }
            if more_b {
                more_b = b.advance(500).unwrap();
            }
        }
        // b finished first while a's record still runs: b must not wait for its job
        same(&b.finish(), &inline_b);
        same(&a.finish(), &inline_a);
        done.send(()).unwrap();
    });
    finished.recv_timeout(Duration::from_secs(240)).expect("a pooled build waited for ever (or panicked)");
}
