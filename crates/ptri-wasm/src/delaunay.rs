//! The Delaunay binding: a history of triangulations of 2D points (the lifted hull seen from
//! vertical infinity, `ptri_delaunay`), its snapshots, forks and exact check.

use crate::errors::Failure;
use crate::shapes::WasmDelaunayStats;
use ptri_delaunay::DelaunayError;
use ptri_delaunay::{self as delaunay, Built, Degenerate, Delaunay, Edit};
use wasm_bindgen::prelude::*;

fn err(e: DelaunayError) -> Failure {
    Failure::from(e)
}

enum Kind {
    Planar(Delaunay),
    Degenerate(Degenerate, Vec<f64>),
}

#[wasm_bindgen]
extern "C" {
    /// A JavaScript function called as `f(inserted, total)` while a build runs.
    pub type Progress;
    #[wasm_bindgen(method, js_name = call)]
    fn report(this: &Progress, this_arg: &JsValue, done: f64, total: f64);
}

/// A built Delaunay triangulation and its versions.
#[wasm_bindgen]
pub struct WasmDelaunay {
    kind: Kind,
    /// Bytes its build allocated and kept (shared with a parent: not counted again).
    retained: i64,
    /// Why the build stopped before the end (its memory budget).
    budget_error: Option<String>,
}

/// One version.
#[wasm_bindgen]
pub struct WasmDelaunaySnapshot {
    triangles: Vec<u32>,
    hull: Vec<u32>,
    vertex_count: u32,
    step: u32,
    inserted: i64,
}

/// Builds the Delaunay triangulation of `xy` (interleaved), keeping versions as `history` says
/// (`full`, `none`, `every:K`).
///
/// Past `max_bytes` (or what is left of WebAssembly's 4 GiB) the build stops with the versions
/// that fit, and [`budget_error`](WasmDelaunay::budget_error) says so.
///
/// With `threads` of 2 or more (on the threaded build, its pool set up), each insertion is
/// planned on the calling thread and made on the store by a pool thread: the same versions.
///
/// # Errors
/// An odd length, a non-finite coordinate (naming the point), a bad history, budget or thread
/// count.
#[wasm_bindgen(js_name = wasmBuildDelaunay)]
pub fn build_delaunay(
    xy: &[f64],
    history: &str,
    progress: Option<Progress>,
    max_bytes: f64,
    threads: f64,
) -> Result<WasmDelaunay, Failure> {
    let input = DelaunayInput::of(xy, history, max_bytes, threads)?;
    input.build(&mut |done: usize, total: usize| {
        if let Some(f) = &progress {
            f.report(&JsValue::NULL, done as f64, total as f64);
        }
        std::ops::ControlFlow::Continue(())
    })
}

/// A Delaunay build's input, checked (here, or on a pool thread: `jobs`).
pub(crate) struct DelaunayInput {
    pts: std::sync::Arc<[[f64; 2]]>,
    retention: ptri_hull::Retention,
    budget: Option<u64>,
    threads: usize,
}

impl DelaunayInput {
    /// The checked arguments of `wasmBuildDelaunay`.
    pub(crate) fn of(xy: &[f64], history: &str, max_bytes: f64, threads: f64) -> Result<DelaunayInput, Failure> {
        Ok(DelaunayInput {
            pts: crate::args::flat_points2(xy, "points")?.into(),
            retention: crate::args::retention_of(history)?,
            budget: crate::hull::budget_of(max_bytes)?,
            threads: crate::hull::threads_of(threads)?,
        })
    }

    /// The build, calling `report(inserted, total)` as it goes (which may stop it).
    pub(crate) fn build(self, report: &mut delaunay::Progress) -> Result<WasmDelaunay, Failure> {
        let before = crate::alloc::net();
        let (built, stopped) =
            delaunay::build_on(std::sync::Arc::clone(&self.pts), self.retention, self.budget, self.threads, report)
                .map_err(err)?;
        let kind = match built {
            Built::Planar(d) => Kind::Planar(d),
            Built::Degenerate(g) => Kind::Degenerate(g, self.pts.iter().flatten().copied().collect()),
        };
        let budget_error = stopped.map(|e| e.to_string());
        Ok(WasmDelaunay { kind, retained: crate::alloc::net() - before, budget_error })
    }
}

impl WasmDelaunay {
    fn planar(&self) -> Result<&Delaunay, Failure> {
        match &self.kind {
            Kind::Planar(d) => Ok(d),
            Kind::Degenerate(..) => {
                Err(Failure::error("this point set has no triangle (all on a line, or fewer than three)"))
            }
        }
    }
}

/// Reads a Delaunay history file (`save`, `ptri delaunay --save`): every version, no insertion run.
///
/// # Errors
/// What is wrong with the file.
#[wasm_bindgen(js_name = wasmLoadDelaunay)]
pub fn load_delaunay(bytes: &[u8]) -> Result<WasmDelaunay, Failure> {
    let before = crate::alloc::net();
    let d = Delaunay::load(bytes).map_err(err)?;
    Ok(WasmDelaunay { kind: Kind::Planar(d), retained: crate::alloc::net() - before, budget_error: None })
}

#[wasm_bindgen]
impl WasmDelaunay {
    /// Every version (with the futures it was forked from) as a history file.
    ///
    /// # Errors
    /// A set with no triangle (nothing to save).
    pub fn save(&self) -> Result<Vec<u8>, Failure> {
        Ok(self.planar()?.save())
    }

    /// Number of versions (0 = the first triangle, one more per inserted point; 1 if degenerate).
    #[wasm_bindgen(getter)]
    pub fn length(&self) -> u32 {
        match &self.kind {
            Kind::Planar(d) => d.len() as u32,
            Kind::Degenerate(..) => 1,
        }
    }

    /// 2, or 1 (all on a line), 0 (one distinct point), -1 (no point).
    #[wasm_bindgen(getter)]
    pub fn dimension(&self) -> i32 {
        match &self.kind {
            Kind::Planar(_) => 2,
            Kind::Degenerate(g, _) if g.vertices.is_empty() => -1,
            Kind::Degenerate(g, _) => i32::from(g.dim),
        }
    }

    /// A degenerate set's distinct points in order along their line (empty when planar).
    #[wasm_bindgen(js_name = degenerateVertices)]
    pub fn degenerate_vertices(&self) -> Vec<u32> {
        match &self.kind {
            Kind::Planar(_) => Vec::new(),
            Kind::Degenerate(g, _) => g.vertices.clone(),
        }
    }

    /// The input points of this future, xy interleaved.
    #[wasm_bindgen(js_name = pointCoords)]
    pub fn point_coords(&self) -> Vec<f64> {
        match &self.kind {
            Kind::Planar(d) => d.points().iter().flatten().copied().collect(),
            Kind::Degenerate(_, xy) => xy.clone(),
        }
    }

    /// Bytes of WebAssembly memory this build holds.
    #[wasm_bindgen(getter, js_name = memoryBytes)]
    pub fn memory_bytes(&self) -> f64 {
        self.retained.max(0) as f64
    }

    /// Why the build stopped before the end (its memory budget), or an empty string.
    #[wasm_bindgen(getter, js_name = budgetError)]
    pub fn budget_error(&self) -> String {
        self.budget_error.clone().unwrap_or_default()
    }

    /// The step this future was forked from, `undefined` for a root.
    #[wasm_bindgen(getter, js_name = parentStep)]
    pub fn parent_step(&self) -> Option<u32> {
        match &self.kind {
            Kind::Planar(d) => d.parent().map(|(_, s)| s as u32),
            Kind::Degenerate(..) => None,
        }
    }

    /// The counters of the build.
    pub fn stats(&self) -> WasmDelaunayStats {
        match &self.kind {
            Kind::Planar(d) => d.stats().into(),
            Kind::Degenerate(..) => WasmDelaunayStats::default(),
        }
    }

    /// Points skipped as equal to an inserted one: `[point, inserted point]` pairs, flat.
    pub fn duplicates(&self) -> Vec<u32> {
        match &self.kind {
            Kind::Planar(d) => d.duplicates().iter().flat_map(|&(a, b)| [a, b]).collect(),
            Kind::Degenerate(..) => Vec::new(),
        }
    }

    /// The points not yet inserted in version `step`, in insertion order.
    ///
    /// # Errors
    /// A step out of range; a degenerate set.
    pub fn pending(&self, step: u32) -> Result<Vec<u32>, Failure> {
        self.planar()?.pending(step as usize).map_err(err)
    }

    /// Version `step`.
    ///
    /// # Errors
    /// A step out of range; a degenerate set.
    pub fn snapshot(&self, step: u32) -> Result<WasmDelaunaySnapshot, Failure> {
        let d = self.planar()?;
        let s = d.snapshot(step as usize).map_err(err)?;
        Ok(WasmDelaunaySnapshot {
            triangles: s.triangles().into_iter().flatten().collect(),
            hull: s.hull(),
            vertex_count: s.vertices().len() as u32,
            step,
            inserted: d.inserted(step as usize).map_or(-1, i64::from),
        })
    }

    /// Checks version `step` exactly: counter-clockwise triangles, one convex boundary, every
    /// point inserted by then a vertex, every edge locally Delaunay.
    ///
    /// # Errors
    /// What is wrong (a bug), a step out of range.
    pub fn verify(&self, step: u32) -> Result<(), Failure> {
        let d = self.planar()?;
        let s = d.snapshot(step as usize).map_err(err)?;
        let verts = s.vertices();
        let pts = d.points();
        let sub: Vec<[f64; 2]> = verts.iter().map(|&v| pts[v as usize]).collect();
        let idx = |v: u32| verts.binary_search(&v).map_or(u32::MAX, |i| i as u32);
        let local: Vec<[u32; 3]> = s.triangles().iter().map(|t| t.map(idx)).collect();
        delaunay::verify(&sub, &local).map_err(|e| Failure::error(format!("version {step}: {e}")))
    }

    /// A future from version `step` with `add_points` (xy interleaved, new indices from the
    /// point count) inserted after the pending points, less `remove_points` (pending ones).
    ///
    /// # Errors
    /// A step out of range, a bad length, a non-finite point, a removed point not pending.
    pub fn fork(
        &self,
        step: u32,
        add_points: &[f64],
        remove_points: &[u32],
        max_bytes: f64,
    ) -> Result<WasmDelaunay, Failure> {
        let (edit, budget) = fork_input(add_points, remove_points, max_bytes)?;
        fork_checked(self.planar()?, step, &edit, budget)
    }
}

#[cfg(feature = "threads")]
impl WasmDelaunay {
    /// The history a fork starts from (a handle: cheap), for a fork on a pool thread.
    pub(crate) fn planar_handle(&self) -> Result<Delaunay, Failure> {
        self.planar().cloned()
    }
}

/// A fork's edit and budget, checked.
pub(crate) fn fork_input(
    add_points: &[f64],
    remove_points: &[u32],
    max_bytes: f64,
) -> Result<(Edit, Option<u64>), Failure> {
    let add = crate::args::flat_points2(add_points, "addPoints")?;
    let budget = crate::hull::budget_of(max_bytes)?;
    Ok((Edit { add_points: add, remove_points: remove_points.to_vec() }, budget))
}

/// The future of `d` from version `step` with `edit` (here, or on a pool thread: `jobs`).
pub(crate) fn fork_checked(d: &Delaunay, step: u32, edit: &Edit, budget: Option<u64>) -> Result<WasmDelaunay, Failure> {
    let before = crate::alloc::net();
    let (f, stopped) = d.fork_within(step as usize, edit, budget).map_err(err)?;
    let budget_error = stopped.map(|e| e.to_string());
    Ok(WasmDelaunay { kind: Kind::Planar(f), retained: crate::alloc::net() - before, budget_error })
}

#[wasm_bindgen]
impl WasmDelaunaySnapshot {
    /// Triangles, counter-clockwise, flat (three point indices each).
    pub fn triangles(&self) -> Vec<u32> {
        self.triangles.clone()
    }
    /// The convex hull, counter-clockwise (collinear hull points included).
    pub fn hull(&self) -> Vec<u32> {
        self.hull.clone()
    }
    /// Points that are vertices.
    #[wasm_bindgen(getter, js_name = vertexCount)]
    pub fn vertex_count(&self) -> u32 {
        self.vertex_count
    }
    /// Which version.
    #[wasm_bindgen(getter)]
    pub fn step(&self) -> u32 {
        self.step
    }
    /// The point this version inserted (for version 0, the first triangle's third point).
    #[wasm_bindgen(getter)]
    pub fn inserted(&self) -> f64 {
        self.inserted as f64
    }
}
