//! Builds that run on a pool thread (feature `threads`), for the package's asynchronous
//! `buildHullParallel`, `buildDelaunayParallel` and `buildTerrainParallel`: the input is checked
//! on the calling thread (a bad argument is thrown there, at once), the build runs on one of the
//! pool's threads (and its store or record on another, as the synchronous build's would), and the
//! caller, which never waits, polls [`WasmJob::done`] and takes the history when it is.
//!
//! A build's second thread (its store's, its record's) is started by the build itself, on the pool
//! thread: a job that waits for a build must never be queued before that build.
//!
//! A page's worker or Node's main thread stays free meanwhile: it answers messages, serves
//! requests, reads other histories. Nothing here blocks the caller: `done` and the progress are
//! atomics, and the result's lock is taken only once the job has let it go.

use crate::delaunay::{DelaunayInput, WasmDelaunay};
use crate::errors::Failure;
use crate::hull::{WasmBuildOptions, WasmEdit, WasmHistory};
use crate::terrain::{WasmTerrain, WasmTerrainOptions};
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use std::sync::{Arc, Mutex};
use wasm_bindgen::prelude::*;

/// What a job builds.
enum Built {
    Hull(WasmHistory),
    Delaunay(WasmDelaunay),
    Terrain(Box<WasmTerrain>),
}

/// A job's state, shared by the caller's handle and the pool thread that runs it.
#[derive(Default)]
struct Slot {
    /// Set (release) once `out` holds the result and its lock is let go.
    finished: AtomicBool,
    /// How far it got, for the caller's progress reports (the Delaunay's insertions).
    done: AtomicU32,
    total: AtomicU32,
    out: Mutex<Option<Result<Built, Failure>>>,
}

/// A build running on a pool thread.
#[wasm_bindgen]
pub struct WasmJob {
    slot: Arc<Slot>,
}

/// Hands `work` to the pool; the handle the caller polls.
fn start(work: impl FnOnce(&Slot) -> Result<Built, Failure> + Send + 'static) -> Result<WasmJob, Failure> {
    if crate::threads::threads_count() == 0 {
        return Err(Failure::error("ptri: no thread pool: call initThreads first (the threaded build)"));
    }
    let slot = Arc::new(Slot::default());
    let s = Arc::clone(&slot);
    rayon::spawn(move || {
        let r = work(&s);
        *s.out.lock().unwrap_or_else(std::sync::PoisonError::into_inner) = Some(r);
        s.finished.store(true, Ordering::Release);
        // the caller may have dropped its handle: the last `Arc` (this one) frees the result
    });
    Ok(WasmJob { slot })
}

/// Starts a hull build (the arguments of `wasmBuildHull`) on a pool thread.
///
/// # Errors
/// As `wasmBuildHull`'s argument checks, at once; no pool.
#[wasm_bindgen(js_name = wasmHullJob)]
pub fn hull_job(xyz: &[f64], options: &WasmBuildOptions) -> Result<WasmJob, Failure> {
    let input = crate::hull::HullInput::of(xyz, options)?;
    start(move |_| input.build().map(Built::Hull))
}

/// Starts a Delaunay build (the arguments of `wasmBuildDelaunay`, no callback: the caller reads
/// [`WasmJob::inserted`]) on a pool thread.
///
/// # Errors
/// As `wasmBuildDelaunay`'s argument checks, at once; no pool.
#[wasm_bindgen(js_name = wasmDelaunayJob)]
pub fn delaunay_job(xy: &[f64], history: &str, max_bytes: f64, threads: f64) -> Result<WasmJob, Failure> {
    let input = DelaunayInput::of(xy, history, max_bytes, threads)?;
    start(move |s| {
        let mut report = |done: usize, total: usize| {
            s.total.store(u32::try_from(total).unwrap_or(u32::MAX), Ordering::Relaxed);
            s.done.store(u32::try_from(done).unwrap_or(u32::MAX), Ordering::Relaxed);
        };
        input.build(&mut report).map(Built::Delaunay)
    })
}

/// Starts a terrain build (the arguments of `wasmBuildTerrain`) on a pool thread; its record runs
/// on another, as the synchronous build's does.
///
/// # Errors
/// As `wasmBuildTerrain`'s checks, at once; no pool.
#[wasm_bindgen(js_name = wasmTerrainJob)]
pub fn terrain_job(heights: &[f64], width: u32, height: u32, options: &WasmTerrainOptions) -> Result<WasmJob, Failure> {
    let input = crate::terrain::TerrainInput::of(heights, width, height, options)?;
    // set up on the pool thread: its record's job is queued behind this one, never before it
    start(move |_| Ok(Built::Terrain(Box::new(crate::terrain::run_terrain(input.start()?)))))
}

/// Starts the future of `history` from version `step` with `edit` (as `fork`) on a pool thread.
///
/// # Errors
/// A lower-dimensional history, a bad thread count, at once; no pool.
#[wasm_bindgen(js_name = wasmHullForkJob)]
pub fn hull_fork_job(history: &WasmHistory, step: u32, edit: &WasmEdit, threads: f64) -> Result<WasmJob, Failure> {
    let h = history.polytope()?.clone();
    let edit = edit.edit.clone();
    let threads = crate::hull::threads_of(threads)?;
    start(move |_| crate::hull::fork_checked(&h, step, &edit, threads).map(Built::Hull))
}

/// Starts the future of `d` from version `step` (as `fork`) on a pool thread.
///
/// # Errors
/// A history with no triangle, bad points or budget, at once; no pool.
#[wasm_bindgen(js_name = wasmDelaunayForkJob)]
pub fn delaunay_fork_job(
    d: &WasmDelaunay,
    step: u32,
    add_points: &[f64],
    remove_points: &[u32],
    max_bytes: f64,
) -> Result<WasmJob, Failure> {
    let from = d.planar_handle()?;
    let (edit, budget) = crate::delaunay::fork_input(add_points, remove_points, max_bytes)?;
    start(move |_| crate::delaunay::fork_checked(&from, step, &edit, budget).map(Built::Delaunay))
}

#[wasm_bindgen]
impl WasmJob {
    /// Whether the build has ended (its history, or its error, is ready to take).
    #[wasm_bindgen(getter)]
    #[must_use]
    pub fn done(&self) -> bool {
        self.slot.finished.load(Ordering::Acquire)
    }

    /// How far it got: points inserted so far (a Delaunay build's; 0 for the others).
    #[wasm_bindgen(getter)]
    #[must_use]
    pub fn inserted(&self) -> u32 {
        self.slot.done.load(Ordering::Relaxed)
    }

    /// Points to insert (a Delaunay build's, once it has started; 0 before and for the others).
    #[wasm_bindgen(getter)]
    #[must_use]
    pub fn total(&self) -> u32 {
        self.slot.total.load(Ordering::Relaxed)
    }

    /// The hull history a `wasmHullJob` built.
    ///
    /// # Errors
    /// The build's error; not done; taken already; another kind of job.
    #[wasm_bindgen(js_name = takeHull)]
    pub fn take_hull(&self) -> Result<WasmHistory, Failure> {
        match self.take()? {
            Built::Hull(h) => Ok(h),
            _ => Err(Failure::error("ptri: this job did not build a hull")),
        }
    }

    /// The Delaunay history a `wasmDelaunayJob` built.
    ///
    /// # Errors
    /// As `takeHull`.
    #[wasm_bindgen(js_name = takeDelaunay)]
    pub fn take_delaunay(&self) -> Result<WasmDelaunay, Failure> {
        match self.take()? {
            Built::Delaunay(d) => Ok(d),
            _ => Err(Failure::error("ptri: this job did not build a Delaunay triangulation")),
        }
    }

    /// The terrain a `wasmTerrainJob` built.
    ///
    /// # Errors
    /// As `takeHull`.
    #[wasm_bindgen(js_name = takeTerrain)]
    pub fn take_terrain(&self) -> Result<WasmTerrain, Failure> {
        match self.take()? {
            Built::Terrain(t) => Ok(*t),
            _ => Err(Failure::error("ptri: this job did not build a terrain")),
        }
    }

    fn take(&self) -> Result<Built, Failure> {
        if !self.done() {
            return Err(Failure::error("ptri: the build is still running (await it)"));
        }
        // let go before `finished` was set: never contended here (a wait would trap a page's main thread)
        let mut out = self.slot.out.try_lock().map_err(|_| Failure::error("ptri: the build's result is busy"))?;
        out.take().ok_or_else(|| Failure::error("ptri: this build's history has already been taken"))?
    }
}
