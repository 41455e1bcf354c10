//! The hull binding: histories and snapshots as JavaScript classes with typed-array accessors. The
//! JavaScript facade (`js/index.js`) turns them into the package's API.

use crate::errors::Failure;
use crate::shapes::{WasmDiff, WasmHullStats, WasmRecords, WasmStepChange, WasmStepCounters};
use ptri_hull::{BuildOptions, Construction, Degenerate, Edit, History, HullError, PointState, Started, start_build};
use std::sync::Arc;
use wasm_bindgen::prelude::*;

fn err(e: HullError) -> Failure {
    Failure::from(e)
}

enum Kind {
    Polytope(History),
    Degenerate(Degenerate, usize),
}

/// A built hull and its versions.
#[wasm_bindgen]
pub struct WasmHistory {
    kind: Kind,
    /// Bytes its build allocated and kept (structure shared with a parent not counted again).
    retained: i64,
    /// Why the build stopped early (its memory budget), if it did: the history holds the steps
    /// taken.
    budget_error: Option<String>,
}

/// Bytes of WebAssembly memory a build may still take: the 4 GiB a wasm32 module can address, less
/// what live allocations hold (memory freed by dropped histories counts as free: the allocator
/// reuses it) and 768 MiB of headroom (the allocator's fragmentation and the vectors' growth, the
/// input copies of a one-shot build), so that a build stops with an error before an allocation
/// would fail and trap the module.
pub(crate) fn wasm_room() -> Option<u64> {
    #[cfg(target_arch = "wasm32")]
    {
        let live = crate::alloc::net().max(0) as u64;
        Some((4u64 << 30).saturating_sub(768 << 20).saturating_sub(live))
    }
    #[cfg(not(target_arch = "wasm32"))]
    None
}

/// The budget of a build: the caller's `maxBytes` (a positive number; `Infinity` for none) and
/// what is left of WASM's address space, whichever is smaller.
pub(crate) fn budget_of(max_bytes: f64) -> Result<Option<u64>, Failure> {
    let user = crate::args::max_bytes(max_bytes)?;
    Ok(match (user, wasm_room()) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    })
}

/// A build's threads: an integer from 1 to 64 (2 or more: its store written on a thread of the
/// threaded build's pool; one thread where there is none).
pub(crate) fn threads_of(threads: f64) -> Result<usize, Failure> {
    if threads.fract() == 0.0 && (1.0..=64.0).contains(&threads) {
        Ok(threads as usize)
    } else {
        Err(Failure::range(format!("threads must be an integer from 1 to 64, got {threads}")))
    }
}

/// One version of a hull.
#[wasm_bindgen]
pub struct WasmSnapshot {
    faces: Vec<u32>,
    face_count: u32,
    vertex_count: u32,
    step: u32,
    change: WasmStepChange,
    states: Vec<u8>,
    pending_face: Vec<u32>,
    dimension: i32,
}

/// Builds the hull of `xyz` (interleaved coordinates).
///
/// # Errors
/// A wrong array length, a non-finite coordinate (naming the point), a bad seed or history policy.
#[wasm_bindgen(js_name = wasmBuildHull)]
pub fn build_hull(xyz: &[f64], options: &WasmBuildOptions) -> Result<WasmHistory, Failure> {
    HullInput::of(xyz, options)?.build()
}

/// How a hull is built, checked once where it is made: the seed, the history (`full`, `none`,
/// `every:K`), the light, the budget (`Infinity` for none), the threads.
#[wasm_bindgen]
pub struct WasmBuildOptions {
    opts: BuildOptions,
    budget: Option<u64>,
    threads: usize,
}

#[wasm_bindgen]
impl WasmBuildOptions {
    /// The options.
    ///
    /// # Errors
    /// A bad light, history, seed, budget or thread count.
    #[wasm_bindgen(constructor)]
    pub fn new(
        seed: f64,
        history: &str,
        light: &str,
        max_bytes: f64,
        threads: f64,
    ) -> Result<WasmBuildOptions, Failure> {
        Ok(WasmBuildOptions {
            opts: crate::args::build_options(seed, history, light)?,
            budget: budget_of(max_bytes)?,
            threads: threads_of(threads)?,
        })
    }
}

/// A build set up: its construction, or the lower-dimensional result and its point count.
type SetUp = Result<Construction, (Degenerate, usize)>;

/// A hull build's arguments, checked once for each way to build (here, step by step, on a pool
/// thread: `jobs`).
pub(crate) struct HullInput {
    pts: Vec<[f64; 3]>,
    opts: BuildOptions,
    budget: Option<u64>,
    threads: usize,
}

impl HullInput {
    /// The points and options of `wasmBuildHull`, checked.
    pub(crate) fn of(xyz: &[f64], o: &WasmBuildOptions) -> Result<HullInput, Failure> {
        let pts = crate::args::flat_points(xyz, "points")?;
        Ok(HullInput { pts, opts: o.opts.clone(), budget: o.budget, threads: o.threads })
    }

    /// Set up, no step taken: the construction (its budget and threads set) or the
    /// lower-dimensional result and its point count; the allocator's count before.
    fn start(self) -> Result<(SetUp, i64), Failure> {
        let n = self.pts.len();
        let before = crate::alloc::net();
        let c = match start_build(self.pts, &self.opts).map_err(err)? {
            Started::Construction(mut c) => {
                c.set_max_bytes(self.budget);
                c.set_threads(self.threads);
                Ok(*c)
            }
            Started::Degenerate(d) => Err((d, n)),
        };
        Ok((c, before))
    }

    /// Built to the end (or to the budget).
    pub(crate) fn build(self) -> Result<WasmHistory, Failure> {
        self.build_watched(None)
    }

    /// Built to the end (or to the budget), followed as [`finish_watched`] says.
    pub(crate) fn build_watched(self, follow: Option<Follow>) -> Result<WasmHistory, Failure> {
        let budget = self.budget;
        match self.start()? {
            (Ok(c), before) => finish_watched(c, before, budget, follow),
            (Err((d, n)), before) => Ok(WasmHistory {
                kind: Kind::Degenerate(d, n),
                retained: crate::alloc::net() - before,
                budget_error: None,
            }),
        }
    }

    /// Set up, to be advanced step by step.
    fn construction(self) -> Result<WasmConstruction, Failure> {
        Ok(match self.start()? {
            (Ok(c), before) => WasmConstruction { c: Some(c), degenerate: None, before, sent: 0 },
            (Err(d), before) => WasmConstruction { c: None, degenerate: Some(d), before, sent: 0 },
        })
    }
}

/// Reads a history file written by `save` (or `ptri hull --save`): every version, no step run.
///
/// # Errors
/// What is wrong with the file: truncated, not a history file, another version or kind, damaged.
#[wasm_bindgen(js_name = wasmLoadHistory)]
pub fn load_history(bytes: &[u8]) -> Result<WasmHistory, Failure> {
    let before = crate::alloc::net();
    let h = History::load(bytes).map_err(err)?;
    Ok(WasmHistory { kind: Kind::Polytope(h), retained: crate::alloc::net() - before, budget_error: None })
}

/// Histories gathered to be saved as one file (a fork tree: what they share written once).
#[wasm_bindgen]
#[derive(Default)]
pub struct WasmSaveSet {
    list: Vec<History>,
}

#[wasm_bindgen]
impl WasmSaveSet {
    /// An empty set.
    #[wasm_bindgen(constructor)]
    #[must_use]
    pub fn new() -> WasmSaveSet {
        WasmSaveSet::default()
    }
    /// Adds a history (a handle: the history stays the caller's).
    ///
    /// # Errors
    /// A lower-dimensional result.
    pub fn add(&mut self, h: &WasmHistory) -> Result<(), Failure> {
        self.list.push(h.polytope()?.clone());
        Ok(())
    }
    /// The file of every history added, in order.
    #[must_use]
    pub fn save(&self) -> Vec<u8> {
        History::save_all(&self.list)
    }
}

/// The histories of a file, taken one by one.
#[wasm_bindgen]
pub struct WasmLoaded {
    list: Vec<Option<History>>,
    retained: i64,
}

#[wasm_bindgen]
impl WasmLoaded {
    /// How many histories the file names.
    #[wasm_bindgen(getter)]
    #[must_use]
    pub fn count(&self) -> u32 {
        self.list.len() as u32
    }
    /// History `i` (once).
    ///
    /// # Errors
    /// Beyond the count, or taken already.
    pub fn take(&mut self, i: u32) -> Result<WasmHistory, Failure> {
        let h = self
            .list
            .get_mut(i as usize)
            .and_then(Option::take)
            .ok_or_else(|| Failure::range(format!("history {i} is not there to take")))?;
        let retained = if i == 0 { self.retained } else { 0 };
        Ok(WasmHistory { kind: Kind::Polytope(h), retained, budget_error: None })
    }
}

/// Reads every history of a file written by `saveHistories` (or `save`).
///
/// # Errors
/// As [`load_history`].
#[wasm_bindgen(js_name = wasmLoadHistories)]
pub fn load_histories(bytes: &[u8]) -> Result<WasmLoaded, Failure> {
    let before = crate::alloc::net();
    let list = History::load_all(bytes).map_err(err)?.into_iter().map(Some).collect();
    Ok(WasmLoaded { list, retained: crate::alloc::net() - before })
}

fn flat3(v: &[[u32; 3]]) -> Vec<u32> {
    v.iter().flatten().copied().collect()
}

#[wasm_bindgen]
impl WasmHistory {
    /// Bytes of WebAssembly memory this history's build allocated and still holds (versions it
    /// shares with its parent are counted with the parent).
    #[wasm_bindgen(getter, js_name = memoryBytes)]
    pub fn memory_bytes(&self) -> f64 {
        self.retained.max(0) as f64
    }

    /// Why the build stopped before the end (its memory budget), or an empty string.
    #[wasm_bindgen(getter, js_name = budgetError)]
    pub fn budget_error(&self) -> String {
        self.budget_error.clone().unwrap_or_default()
    }

    /// Number of versions (steps + 1); 1 for a lower-dimensional result.
    #[wasm_bindgen(getter)]
    pub fn length(&self) -> u32 {
        match &self.kind {
            Kind::Polytope(h) => h.len() as u32,
            Kind::Degenerate(..) => 1,
        }
    }

    /// 3 for a polytope, else 2 (polygon), 1 (segment), 0 (point), -1 (no points).
    #[wasm_bindgen(getter)]
    pub fn dimension(&self) -> i32 {
        match &self.kind {
            Kind::Polytope(_) => 3,
            Kind::Degenerate(d, _) => d.dimension(),
        }
    }

    /// The lower-dimensional hull's vertices (polygon counter-clockwise in its projection).
    #[wasm_bindgen(js_name = degenerateVertices)]
    pub fn degenerate_vertices(&self) -> Vec<u32> {
        match &self.kind {
            Kind::Polytope(_) => Vec::new(),
            Kind::Degenerate(d, _) => d.vertices().to_vec(),
        }
    }

    /// The future's stable id (0 for a lower-dimensional result).
    #[wasm_bindgen(getter)]
    pub fn id(&self) -> u32 {
        match &self.kind {
            Kind::Polytope(h) => h.id(),
            Kind::Degenerate(..) => 0,
        }
    }

    /// The parent future's id, `undefined` for a root.
    #[wasm_bindgen(getter, js_name = parentId)]
    pub fn parent_id(&self) -> Option<u32> {
        match &self.kind {
            Kind::Polytope(h) => h.parent().map(|(p, _)| p.id()),
            Kind::Degenerate(..) => None,
        }
    }

    /// The step this future was forked from, `undefined` for a root.
    #[wasm_bindgen(getter, js_name = parentStep)]
    pub fn parent_step(&self) -> Option<u32> {
        match &self.kind {
            Kind::Polytope(h) => h.parent().map(|(_, s)| s as u32),
            Kind::Degenerate(..) => None,
        }
    }

    /// What the fork changed.
    #[wasm_bindgen(js_name = editSummary)]
    pub fn edit_summary(&self) -> String {
        match &self.kind {
            Kind::Polytope(h) => h.edit_summary().to_string(),
            Kind::Degenerate(..) => "root".to_string(),
        }
    }

    /// Number of input points.
    #[wasm_bindgen(js_name = pointCount)]
    pub fn point_count(&self) -> u32 {
        match &self.kind {
            Kind::Polytope(h) => h.points().len() as u32,
            Kind::Degenerate(_, n) => *n as u32,
        }
    }

    /// The input points, xyz interleaved.
    #[wasm_bindgen(js_name = pointCoords)]
    pub fn point_coords(&self) -> Vec<f64> {
        match &self.kind {
            Kind::Polytope(h) => h.points().iter().flatten().copied().collect(),
            Kind::Degenerate(..) => Vec::new(),
        }
    }

    /// The counters of the build.
    pub fn stats(&self) -> WasmHullStats {
        match &self.kind {
            Kind::Polytope(h) => h.stats().into(),
            Kind::Degenerate(..) => WasmHullStats::default(),
        }
    }

    /// Version `step`.
    ///
    /// # Errors
    /// A step out of range (a `RangeError` in the facade).
    pub fn snapshot(&self, step: u32) -> Result<WasmSnapshot, Failure> {
        let h = match &self.kind {
            Kind::Polytope(h) => h,
            Kind::Degenerate(d, n) => {
                if step != 0 {
                    return Err(err(HullError::StepOutOfRange { step: step as usize, len: 1 }));
                }
                return Ok(WasmSnapshot {
                    faces: Vec::new(),
                    face_count: 0,
                    vertex_count: self.degenerate_vertices().len() as u32,
                    step: 0,
                    change: WasmStepChange::default(),
                    states: {
                        let mut s = vec![2u8; *n];
                        for v in self.degenerate_vertices() {
                            s[v as usize] = 1;
                        }
                        s
                    },
                    pending_face: Vec::new(),
                    dimension: d.dimension(),
                });
            }
        };
        let s = h.snapshot(step as usize).map_err(err)?;
        let mut states = Vec::with_capacity(s.points().len());
        let mut pending_face = Vec::new();
        for st in s.point_states() {
            match st {
                PointState::Pending(f) => {
                    states.push(0);
                    pending_face.extend_from_slice(&f);
                }
                PointState::OnHull => states.push(1),
                PointState::Discarded => states.push(2),
                PointState::Removed => states.push(3),
            }
        }
        Ok(WasmSnapshot {
            faces: flat3(&s.faces()),
            face_count: s.face_count() as u32,
            vertex_count: s.vertex_count() as u32,
            step,
            change: WasmStepChange::of(&s),
            states,
            pending_face,
            dimension: 3,
        })
    }

    /// Checks version `step` exactly with the Rust verifier (plus the quadratic all-points test
    /// for up to 3000 points).
    ///
    /// # Errors
    /// The first violation found, or a step out of range.
    pub fn verify(&self, step: u32) -> Result<(), Failure> {
        let Kind::Polytope(h) = &self.kind else { return Ok(()) };
        let s = h.snapshot(step as usize).map_err(err)?;
        ptri_hull::verify::check_snapshot(&s).map_err(|e| Failure::error(format!("step {step}: {e}")))?;
        if s.points().len() <= 3000 {
            ptri_hull::verify::check_brute(&s).map_err(|e| Failure::error(format!("step {step}: {e}")))?;
        }
        Ok(())
    }

    /// Faces added and removed going from version `a` to version `b`.
    ///
    /// # Errors
    /// A step out of range.
    pub fn diff(&self, a: u32, b: u32) -> Result<WasmDiff, Failure> {
        let h = self.polytope()?;
        let d = h.diff(a as usize, b as usize).map_err(err)?;
        Ok(WasmDiff::of(&d))
    }

    pub(crate) fn polytope(&self) -> Result<&History, Failure> {
        match &self.kind {
            Kind::Polytope(h) => Ok(h),
            Kind::Degenerate(..) => Err(err(HullError::NotPolytope)),
        }
    }

    /// A new future from version `step` with an edit of the pending points.
    ///
    /// # Errors
    /// A step out of range, an edit of a point that is not pending, bad coordinates.
    pub fn fork(&self, step: u32, edit: &WasmEdit, threads: f64) -> Result<WasmHistory, Failure> {
        fork_checked(self.polytope()?, step, &edit.edit, threads_of(threads)?)
    }

    /// The seed of this future's random choices (exact below 2^53).
    #[wasm_bindgen(getter)]
    #[must_use]
    pub fn seed(&self) -> f64 {
        match &self.kind {
            Kind::Polytope(h) => h.seed() as f64,
            Kind::Degenerate(..) => 0.0,
        }
    }

    /// The whole history (with the futures it was forked from) as a history file: `loadHistory`
    /// reads it back, here or natively (`ptri open`), every version as it is.
    ///
    /// # Errors
    /// A lower-dimensional result (no history of a 3D hull to save).
    pub fn save(&self) -> Result<Vec<u8>, Failure> {
        match &self.kind {
            Kind::Polytope(h) => Ok(h.save()),
            Kind::Degenerate(..) => {
                Err(Failure::error("save: the points are lower-dimensional: there is no history of a 3D hull to save"))
            }
        }
    }

    /// This history as a compact file (the input, the options and one bit per plane-side test,
    /// ~50 bytes a version): `loadHistory` replays it, evaluating no predicate.
    ///
    /// # Errors
    /// A lower-dimensional result, a future (it has a parent), a build whose light source is
    /// the furthest point.
    #[wasm_bindgen(js_name = saveCompact)]
    pub fn save_compact(&self) -> Result<Vec<u8>, Failure> {
        match &self.kind {
            Kind::Polytope(h) => Ok(h.save_compact()?),
            Kind::Degenerate(..) => Err(Failure::error(
                "saveCompact: the points are lower-dimensional: there is no history of a 3D hull to save",
            )),
        }
    }

    /// The hull of the union of version `step` of this history and version `other_step` of `other`.
    ///
    /// # Errors
    /// A step out of range; a lower-dimensional operand.
    pub fn union(&self, step: u32, other: &WasmHistory, other_step: u32) -> Result<WasmHistory, Failure> {
        let h = self.polytope()?;
        let o = other.polytope()?.snapshot(other_step as usize).map_err(err)?;
        let before = crate::alloc::net();
        let (c, _) = h.union_start(step as usize, &o).map_err(err)?;
        finish_within(c, before, wasm_room())
    }
}

/// The future of `h` from version `step` with `edit`, built on `threads` (here, or on a pool
/// thread: `jobs`).
pub(crate) fn fork_checked(h: &History, step: u32, edit: &Edit, threads: usize) -> Result<WasmHistory, Failure> {
    fork_watched(h, step, edit, threads, None)
}

/// [`fork_checked`], followed as [`finish_watched`] says.
pub(crate) fn fork_watched(
    h: &History,
    step: u32,
    edit: &Edit,
    threads: usize,
    follow: Option<Follow>,
) -> Result<WasmHistory, Failure> {
    let before = crate::alloc::net();
    let mut c = h.fork_start(step as usize, edit).map_err(err)?;
    c.set_threads(threads);
    finish_watched(c, before, wasm_room(), follow)
}

/// A construction (a build's, a fork's, a union's) built to the end within `budget` bytes: at
/// the budget, the steps that fit, with the error for the caller. `before`: the allocator's count
/// before the build, for the bytes it retained.
fn finish_within(c: Construction, before: i64, budget: Option<u64>) -> Result<WasmHistory, Failure> {
    finish_watched(c, before, budget, None)
}

/// How a job follows a build ([`finish_watched`]): the watch the build notes its progress in
/// (and looks at to stop), and `note(offset, points)`, called once the build is set up, before its
/// first step: `offset + watch.considered()` is then the points it has considered, of `points`.
pub(crate) type Follow<'a> = (&'a Arc<ptri_hull::Watch>, &'a mut dyn FnMut(i64, usize));

/// [`finish_within`], followed as `follow` says (the same steps: the build looks at its watch
/// between them); stopped through the watch, nothing of it is kept.
///
/// # Errors
/// As the build; stopped by the watch.
pub(crate) fn finish_watched(
    mut c: Construction,
    before: i64,
    budget: Option<u64>,
    follow: Option<Follow>,
) -> Result<WasmHistory, Failure> {
    c.set_max_bytes(budget);
    if let Some((watch, note)) = follow {
        // the points considered before: those not pending (one pass over the faces with points);
        // the watch counts steps and discards from the stats' count now
        let n = c.points().len();
        let counted = c.stats().steps + c.stats().points_discarded;
        note((n - c.pending_count()) as i64 - counted as i64, n);
        c.set_watch(Some(Arc::clone(watch)));
    }
    let (h, budget_error) = match c.advance(usize::MAX) {
        Ok(_) => (c.finish().map_err(err)?, None),
        Err(e @ HullError::OverBudget { .. }) => (c.finish_here(), Some(e.to_string())),
        Err(e) => return Err(err(e)),
    };
    Ok(WasmHistory { kind: Kind::Polytope(h), retained: crate::alloc::net() - before, budget_error })
}

#[wasm_bindgen]
impl WasmSnapshot {
    /// Triangles as input indices, three per face, counter-clockwise from outside.
    pub fn indices(&self) -> Vec<u32> {
        self.faces.clone()
    }
    /// Number of faces.
    #[wasm_bindgen(getter, js_name = faceCount)]
    pub fn face_count(&self) -> u32 {
        self.face_count
    }
    /// Number of hull vertices.
    #[wasm_bindgen(getter, js_name = vertexCount)]
    pub fn vertex_count(&self) -> u32 {
        self.vertex_count
    }
    /// The step number.
    #[wasm_bindgen(getter)]
    pub fn step(&self) -> u32 {
        self.step
    }
    /// The hull's dimension (3, or the lower-dimensional result's).
    #[wasm_bindgen(getter)]
    pub fn dimension(&self) -> i32 {
        self.dimension
    }
    /// What the step that made this version changed.
    pub fn change(&self) -> WasmStepChange {
        self.change.clone()
    }
    /// Per input point: 0 pending, 1 on the hull, 2 discarded, 3 removed by an edit.
    pub fn states(&self) -> Vec<u8> {
        self.states.clone()
    }
    /// For the pending points, in index order, the face each waits on (three indices each).
    #[wasm_bindgen(js_name = pendingFaces)]
    pub fn pending_faces(&self) -> Vec<u32> {
        self.pending_face.clone()
    }
}

/// A build in progress, advanced a few steps at a time (for a worker that streams steps to a viewer).
#[wasm_bindgen]
pub struct WasmConstruction {
    c: Option<Construction>,
    degenerate: Option<(Degenerate, usize)>,
    before: i64,
    /// Steps already handed out by `takeRecords`.
    sent: usize,
}

/// Sets up a build of `xyz` without taking a step.
///
/// # Errors
/// As `wasmBuildHull`.
#[wasm_bindgen(js_name = wasmStartHull)]
pub fn start_hull(xyz: &[f64], options: &WasmBuildOptions) -> Result<WasmConstruction, Failure> {
    HullInput::of(xyz, options)?.construction()
}

impl WasmConstruction {
    /// The construction, unless it was finished (or its input is lower-dimensional).
    pub(crate) fn construction(&self) -> Result<&Construction, Failure> {
        match &self.c {
            Some(c) => Ok(c),
            None if self.degenerate.is_some() => Err(err(HullError::NotPolytope)),
            None => Err(Failure::error("this construction has already been finished")),
        }
    }
}

#[wasm_bindgen]
impl WasmConstruction {
    /// Takes up to `steps` more steps; returns how many it took.
    ///
    /// # Errors
    /// An internal error (a bug), or a construction already finished.
    pub fn advance(&mut self, steps: u32) -> Result<u32, Failure> {
        match &mut self.c {
            Some(c) => Ok(c.advance(steps as usize).map_err(err)? as u32),
            None if self.degenerate.is_some() => Ok(0),
            None => Err(Failure::error("this construction has already been finished")),
        }
    }

    /// Whether every point has been considered.
    #[wasm_bindgen(getter)]
    pub fn done(&self) -> bool {
        self.c.as_ref().is_none_or(Construction::is_done)
    }

    /// Versions made so far.
    #[wasm_bindgen(getter)]
    pub fn length(&self) -> u32 {
        self.c.as_ref().map_or(1, |c| c.len() as u32)
    }

    /// The faces of the version the construction started from (three indices each).
    #[wasm_bindgen(js_name = baseFaces)]
    pub fn base_faces(&self) -> Vec<u32> {
        self.c.as_ref().map(|c| c.base_faces().iter().flatten().copied().collect()).unwrap_or_default()
    }

    /// Points still pending.
    #[wasm_bindgen(getter, js_name = pendingCount)]
    pub fn pending_count(&self) -> u32 {
        self.c.as_ref().map_or(0, |c| c.pending_count() as u32)
    }

    /// The records of the steps made since the last call.
    #[wasm_bindgen(js_name = takeRecords)]
    pub fn take_records(&mut self) -> WasmRecords {
        let Some(c) = &self.c else { return WasmRecords::default() };
        let base = c.len() - 1; // the last step made
        let from = self.sent_from(c);
        let mut out = WasmRecords::starting(from);
        for step in from..=base {
            if let Some(r) = c.record(step) {
                out.push(&r);
            }
        }
        self.sent = base;
        out
    }

    /// The parent future's id, `undefined` for a root (as the history it finishes into will say).
    #[wasm_bindgen(getter, js_name = parentId)]
    pub fn parent_id(&self) -> Option<u32> {
        self.c.as_ref().and_then(|c| c.parent().map(|(p, _)| p.id()))
    }

    /// The step this future was forked from, `undefined` for a root.
    #[wasm_bindgen(getter, js_name = parentStep)]
    pub fn parent_step(&self) -> Option<u32> {
        self.c.as_ref().and_then(|c| c.parent().map(|(_, s)| s as u32))
    }

    /// What the fork changed ("root" for a first build).
    #[wasm_bindgen(js_name = editSummary)]
    pub fn edit_summary(&self) -> String {
        self.c.as_ref().map_or_else(|| "root".to_string(), |c| c.edit_summary().to_string())
    }

    /// The input points of the future it builds (a fork's: its parent's, edited), xyz interleaved.
    #[wasm_bindgen(js_name = pointCoords)]
    pub fn point_coords(&self) -> Vec<f64> {
        self.c.as_ref().map(|c| c.points().iter().flatten().copied().collect()).unwrap_or_default()
    }

    /// The first step `takeRecords` will hand out next.
    #[wasm_bindgen(js_name = nextRecordStep)]
    pub fn next_record_step(&self) -> u32 {
        self.c.as_ref().map_or(0, |c| self.sent_from(c) as u32)
    }

    /// Steps are numbered from the fork step + 1 (1 for a first build); `sent` starts there.
    fn sent_from(&self, _c: &Construction) -> usize {
        self.sent + 1
    }

    /// Runs to the end and returns the history.
    ///
    /// # Errors
    /// An internal error, or a construction already finished.
    pub fn finish(&mut self) -> Result<WasmHistory, Failure> {
        self.finish_with(Construction::finish)
    }

    /// The construction's history by `end` (the degenerate result as it is).
    fn finish_with(
        &mut self,
        end: impl FnOnce(Construction) -> Result<History, HullError>,
    ) -> Result<WasmHistory, Failure> {
        let kind = match self.degenerate.take() {
            Some((d, n)) => Kind::Degenerate(d, n),
            None => {
                let c = self.c.take().ok_or_else(|| Failure::error("this construction has already been finished"))?;
                Kind::Polytope(end(c).map_err(err)?)
            }
        };
        Ok(WasmHistory { kind, retained: crate::alloc::net() - self.before, budget_error: None })
    }

    /// The history of the steps taken so far, without taking more (after a budget error).
    ///
    /// # Errors
    /// A construction already finished.
    #[wasm_bindgen(js_name = finishHere)]
    pub fn finish_here(&mut self) -> Result<WasmHistory, Failure> {
        self.finish_with(|c| Ok(c.finish_here()))
    }
}

#[wasm_bindgen]
impl WasmHistory {
    /// Like `fork`, but returns the construction of the future before its first step.
    ///
    /// # Errors
    /// As `fork`.
    ///
    /// # Errors
    /// As `fork`.
    #[wasm_bindgen(js_name = forkStart)]
    pub fn fork_start(&self, step: u32, edit: &WasmEdit, threads: f64) -> Result<WasmConstruction, Failure> {
        let h = self.polytope()?;
        let threads = threads_of(threads)?;
        let before = crate::alloc::net();
        let mut c = h.fork_start(step as usize, &edit.edit).map_err(err)?;
        c.set_max_bytes(wasm_room());
        c.set_threads(threads);
        Ok(WasmConstruction { c: Some(c), degenerate: None, before, sent: step as usize })
    }

    /// Cumulative plane-side tests, key comparisons and dictionary operations after each of this
    /// future's own steps.
    #[wasm_bindgen(js_name = stepCounters)]
    pub fn step_counters(&self) -> WasmStepCounters {
        match &self.kind {
            Kind::Polytope(h) => WasmStepCounters::of(h.step_counters()),
            Kind::Degenerate(..) => WasmStepCounters::default(),
        }
    }

    /// The records of steps `from..=to` (version 0 has none: from 1 at the least).
    ///
    /// # Errors
    /// A step out of range.
    pub fn records(&self, from: u32, to: u32) -> Result<WasmRecords, Failure> {
        let h = self.polytope()?;
        let mut out = WasmRecords::starting(from.max(1) as usize);
        for step in from.max(1)..=to {
            out.push(&h.record(step as usize).map_err(err)?);
        }
        Ok(out)
    }
}

/// A fork's edit of the pending points, checked once where it is made: points added (xyz
/// interleaved), pending points removed, pending points moved, and a new seed.
#[wasm_bindgen]
pub struct WasmEdit {
    pub(crate) edit: Edit,
}

#[wasm_bindgen]
impl WasmEdit {
    /// The edit.
    ///
    /// # Errors
    /// Bad lengths, non-finite coordinates, a bad seed.
    #[wasm_bindgen(constructor)]
    pub fn new(
        add_points: &[f64],
        remove_points: &[u32],
        move_indices: &[u32],
        move_points: &[f64],
        reseed: Option<f64>,
    ) -> Result<WasmEdit, Failure> {
        let edit = crate::args::make_edit(
            add_points,
            remove_points,
            move_indices,
            move_points,
            reseed.unwrap_or(0.0),
            reseed.is_some(),
        )?;
        Ok(WasmEdit { edit })
    }
}
