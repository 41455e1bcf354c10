//! The threaded build's pool (feature `threads`): rayon's threads are the host's workers.
//!
//! WebAssembly cannot start a thread itself (`std::thread::spawn` fails there), so the package
//! starts them: it calls [`threads_prepare`], then starts that many workers over the same module
//! and shared memory, each of which calls [`threads_work`] (it waits for a thread's body, then runs
//! it for as long as the module lives); then [`threads_build`] builds rayon's global pool with a
//! spawn handler that hands each body to a waiting worker (rayon waits until every thread runs,
//! so the workers must be there first). `wasm-bindgen-rayon` does the same with Web Workers only;
//! its glue fails in Node (no `self`, no global `Worker`), where the package's `worker_threads`
//! pool starts them instead: the same calls serve both.
//!
//! The hand-off waits on a condition variable, not a channel: the standard library's channels
//! park the waiting thread, and a worker parked in `recv` was never woken by the sends (measured
//! with the pinned nightly; condition variables, which rayon's own sleep uses, wake).

use crate::errors::Failure;
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::{Condvar, Mutex, MutexGuard};
use wasm_bindgen::prelude::*;

/// The pool's state: prepared (its size), the bodies handed out and not yet taken.
struct Pool {
    size: u32,
    built: bool,
    bodies: Vec<rayon::ThreadBuilder>,
}

static POOL: Mutex<Option<Pool>> = Mutex::new(None);
static HANDED: Condvar = Condvar::new();

/// The pool's thread count once built.
static BUILT: AtomicU32 = AtomicU32::new(0);

/// The most threads a pool may have.
const MOST: u32 = 64;

fn pool() -> MutexGuard<'static, Option<Pool>> {
    // poisoned only if a holder panicked, which aborts this build: the state is whole
    POOL.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Prepares a pool of `n` threads; the host then starts `n` workers that call `threadsWork`, and
/// then calls `threadsBuild`.
///
/// # Errors
/// `n` outside 1..=64; a pool already prepared.
#[wasm_bindgen(js_name = threadsPrepare)]
pub fn threads_prepare(n: u32) -> Result<(), Failure> {
    if n == 0 || n > MOST {
        return Err(Failure::range(format!("threads: {n} is not from 1 to {MOST}")));
    }
    let mut p = pool();
    if p.is_some() {
        return Err(Failure::range("threads: the pool is already started".to_string()));
    }
    *p = Some(Pool { size: n, built: false, bodies: Vec::new() });
    Ok(())
}

/// Builds rayon's global pool on the workers waiting in `threadsWork`; returns once every thread runs.
///
/// # Errors
/// No pool prepared, or built already; rayon's error.
#[wasm_bindgen(js_name = threadsBuild)]
pub fn threads_build() -> Result<(), Failure> {
    let n = {
        let mut p = pool();
        match p.as_mut() {
            Some(p) if !p.built => {
                p.built = true;
                p.size
            }
            _ => {
                return Err(Failure::range(
                    "threads: call threadsPrepare first (once), then threadsBuild once".to_string(),
                ));
            }
        }
    };
    rayon::ThreadPoolBuilder::new()
        .num_threads(n as usize)
        .thread_name(|i| format!("ptri-{i}"))
        .spawn_handler(|body| {
            if let Some(p) = pool().as_mut() {
                p.bodies.push(body);
            }
            HANDED.notify_one();
            Ok(())
        })
        .build_global()
        .map_err(|e| Failure::range(format!("threads: the pool could not be built: {e}")))?;
    BUILT.store(n, Ordering::Relaxed);
    ptri_terrain::set_record_spawner(spawn);
    Ok(())
}

/// Jobs handed to the pool by [`spawn`] so far.
static JOBS: AtomicU32 = AtomicU32::new(0);

/// A job on the pool (the terrain's record thread).
fn spawn(job: Box<dyn FnOnce() + Send + 'static>) -> bool {
    JOBS.fetch_add(1, Ordering::Relaxed);
    rayon::spawn(job);
    true
}

/// How many jobs builds have handed to the pool (one per terrain build whose record ran there).
#[wasm_bindgen(js_name = threadsJobs)]
#[must_use]
pub fn threads_jobs() -> u32 {
    JOBS.load(Ordering::Relaxed)
}

/// Waits for one of the pool's threads and runs it on the calling worker; returns only when the
/// pool ends.
///
/// # Errors
/// No pool prepared.
#[wasm_bindgen(js_name = threadsWork)]
pub fn threads_work() -> Result<(), Failure> {
    let body = {
        let mut p = pool();
        loop {
            match p.as_mut() {
                None => return Err(Failure::range("threads: call threadsPrepare first".to_string())),
                Some(q) => {
                    if let Some(b) = q.bodies.pop() {
                        break b;
                    }
                }
            }
            p = HANDED.wait(p).unwrap_or_else(std::sync::PoisonError::into_inner);
        }
    };
    body.run();
    Ok(())
}

/// The pool's thread count, or 0 before `threadsBuild`.
#[wasm_bindgen(js_name = threadsCount)]
#[must_use]
pub fn threads_count() -> u32 {
    BUILT.load(Ordering::Relaxed)
}
