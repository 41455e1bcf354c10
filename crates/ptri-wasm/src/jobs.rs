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
//! requests, reads other histories. Nothing here blocks the caller: `done`, the progress and
//! [`WasmJob::cancel`] are atomics, and the result's lock is taken only once the job has let it
//! go.
//!
//! A job notes how far it got and looks whether it was cancelled as it builds: a hull's every
//! 256 steps ([`ptri_hull::Watch`]: one call, the store's thread never drained), a terrain's
//! every [`TERRAIN_CHUNK`] insertions (its record's thread lives across them), a Delaunay's
//! every 8192 (its progress callback). The steps are the same looked at or not. A cancelled job
//! ends with an error at its next look; what it had built is dropped there.

use crate::delaunay::{DelaunayInput, WasmDelaunay};
use crate::errors::Failure;
use crate::hull::{WasmBuildOptions, WasmEdit, WasmHistory};
use crate::terrain::{WasmTerrain, WasmTerrainOptions};
use ptri_hull::Watch;
use std::sync::atomic::{AtomicBool, AtomicI64, AtomicU32, Ordering};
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
    /// How far it got, for the caller's progress reports: of `total`, the points considered
    /// (a hull's: on the hull or discarded; a Delaunay's: inserted; a terrain's: inserted, of
    /// at most its point limit).
    done: AtomicU32,
    total: AtomicU32,
    /// A hull's: `offset + watch.considered()` is `done` (set once it is set up).
    offset: AtomicI64,
    hull: AtomicBool,
    /// Stopped by the caller (every job looks at it; a hull's build itself).
    watch: Arc<Watch>,
    out: Mutex<Option<Result<Built, Failure>>>,
}

/// A build running on a pool thread.
#[wasm_bindgen]
pub struct WasmJob {
    slot: Arc<Slot>,
}

/// Terrain insertions between two looks.
const TERRAIN_CHUNK: usize = 2048;

fn clamp(x: usize) -> u32 {
    u32::try_from(x).unwrap_or(u32::MAX)
}

impl Slot {
    /// Notes how far the job got; whether it may go on.
    fn report(&self, done: usize, total: usize) -> bool {
        self.total.store(clamp(total), Ordering::Relaxed);
        self.done.store(clamp(done), Ordering::Relaxed);
        !self.watch.is_stopped()
    }

    /// Notes where a hull's count starts (its build set up): its progress is its watch's from now.
    fn follow_hull(&self, offset: i64, total: usize) {
        self.offset.store(offset, Ordering::Relaxed);
        self.total.store(clamp(total), Ordering::Relaxed);
        self.hull.store(true, Ordering::Release);
    }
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
    start(move |s| {
        let mut note = |offset: i64, total: usize| s.follow_hull(offset, total);
        input.build_watched(Some((&s.watch, &mut note))).map(Built::Hull)
    })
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
            if s.report(done, total) { std::ops::ControlFlow::Continue(()) } else { std::ops::ControlFlow::Break(()) }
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
    let most = input.most_points();
    // set up on the pool thread: its record's job is queued behind this one, never before it
    start(move |s| {
        let mut go = |points: usize| s.report(points, most);
        let t = crate::terrain::run_terrain_watched(input.start()?, TERRAIN_CHUNK, &mut go)?;
        let points = t.points();
        s.report(points, points);
        Ok(Built::Terrain(Box::new(t)))
    })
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
    start(move |s| {
        let mut note = |offset: i64, total: usize| s.follow_hull(offset, total);
        crate::hull::fork_watched(&h, step, &edit, threads, Some((&s.watch, &mut note))).map(Built::Hull)
    })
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

    /// How far it got, of [`total`](Self::total): the points considered so far (0 before its
    /// first look; a Delaunay fork's stays 0).
    #[wasm_bindgen(getter)]
    #[must_use]
    pub fn inserted(&self) -> u32 {
        let s = &self.slot;
        if s.hull.load(Ordering::Acquire) {
            let done = s.offset.load(Ordering::Relaxed) + s.watch.considered() as i64;
            done.clamp(0, i64::from(s.total.load(Ordering::Relaxed))) as u32
        } else {
            s.done.load(Ordering::Relaxed)
        }
    }

    /// Asks the job to stop: it ends at its next look with an error, and what it had built is
    /// dropped (a job already done keeps its result until the handle is freed).
    pub fn cancel(&self) {
        self.slot.watch.stop();
    }

    /// The points the build considers (its input's, once it has started; a terrain's: at most
    /// its point limit; 0 before its first look).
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
