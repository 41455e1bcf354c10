//! The terrain binding: every resolution of a greedy-insertion TIN, and DEM decoding from bytes.

use crate::errors::Failure;
use crate::shapes::{WasmLevel, WasmLevels};
use ptri_terrain::{Grid, Insert, Limits, Method, PngEncoding, Terrain, TerrainBuild, read_dem};
use std::sync::Arc;
use wasm_bindgen::prelude::*;

/// A terrain's versions.
#[wasm_bindgen]
pub struct WasmTerrain {
    t: Terrain,
    /// Why the build stopped short (its memory budget), empty if it did not.
    budget_error: Option<String>,
}

/// One resolution.
#[wasm_bindgen]
pub struct WasmMesh {
    positions: Vec<f64>,
    indices: Vec<u32>,
    /// Largest sample error.
    #[wasm_bindgen(js_name = maxError)]
    pub max_error: f64,
    /// Root-mean-square error.
    pub rmse: f64,
    /// Points.
    pub points: u32,
    /// Triangles.
    pub triangles: u32,
    /// The version's number.
    pub version: u32,
}

#[wasm_bindgen]
impl WasmMesh {
    /// xyz interleaved (x east, y north, z up).
    pub fn positions(&self) -> Vec<f64> {
        self.positions.clone()
    }
    /// Three per triangle, counter-clockwise seen from above.
    pub fn indices(&self) -> Vec<u32> {
        self.indices.clone()
    }
}

fn limits_of(max_error: f64, max_points: f64, max_triangles: f64) -> Result<Limits, Failure> {
    crate::args::limits_of(max_error, max_points, max_triangles)
}

/// How a terrain is built, checked once where it is made: the limits (max error, max points, max
/// triangles; `Infinity` for none), the memory budget, the Delaunay step (`method`: `flip` or
/// `lift`, empty for the one `insert` takes) and the insertion rule (`insert`: `sample` or
/// `circumcenter`, empty for `sample`).
#[wasm_bindgen]
pub struct WasmTerrainOptions {
    limits: Limits,
    budget: Option<u64>,
    method: Option<Method>,
    insert: Insert,
}

#[wasm_bindgen]
impl WasmTerrainOptions {
    /// The options.
    ///
    /// # Errors
    /// Bad limits or budget, an unknown method or insertion rule.
    #[wasm_bindgen(constructor)]
    pub fn new(
        max_error: f64,
        max_points: f64,
        max_triangles: f64,
        max_bytes: f64,
        method: &str,
        insert: &str,
    ) -> Result<WasmTerrainOptions, Failure> {
        let limits = limits_of(max_error, max_points, max_triangles)?;
        let method: Option<Method> = if method.is_empty() { None } else { Some(method.parse()?) };
        let insert: Insert = if insert.is_empty() { Insert::Sample } else { insert.parse()? };
        // what is left once the grid is in
        let budget = crate::hull::budget_of(max_bytes)?;
        Ok(WasmTerrainOptions { limits, budget, method, insert })
    }
}

/// A build set up from its checked input.
fn terrain_build(heights: &[f64], width: u32, height: u32, o: &WasmTerrainOptions) -> Result<TerrainBuild, Failure> {
    TerrainInput::of(heights, width, height, o)?.start()
}

/// A terrain build's input, checked: the grid and the options. (Its build is set up where it
/// runs: setting up starts its record's job, which must not wait on a pool for a build queued
/// behind it.)
pub(crate) struct TerrainInput {
    grid: Grid,
    limits: Limits,
    budget: Option<u64>,
    method: Option<Method>,
    insert: Insert,
}

impl TerrainInput {
    /// The grid of `heights` and the options.
    pub(crate) fn of(
        heights: &[f64],
        width: u32,
        height: u32,
        o: &WasmTerrainOptions,
    ) -> Result<TerrainInput, Failure> {
        let grid =
            Grid::new(width as usize, height as usize, heights.to_vec()).map_err(|e| Failure::range(e.to_string()))?;
        Ok(TerrainInput { grid, limits: o.limits, budget: o.budget, method: o.method, insert: o.insert })
    }

    /// The most points the build can insert: its point limit, or the grid's samples with a height.
    #[cfg(feature = "threads")]
    pub(crate) fn most_points(&self) -> usize {
        let samples = self.grid.heights.iter().filter(|z| !z.is_nan()).count();
        self.limits.max_points.min(samples)
    }

    /// The build, set up on this thread.
    pub(crate) fn start(self) -> Result<TerrainBuild, Failure> {
        let mut b = TerrainBuild::with_rules(Arc::new(self.grid), self.limits, self.method, self.insert)?;
        b.set_max_bytes(self.budget);
        Ok(b)
    }
}

/// Greedy insertion on a `width` × `height` grid of heights (row-major, NaN for NODATA).
///
/// # Errors
/// A length that is not `width * height`, an infinite height, circumcenters with the flip step.
#[wasm_bindgen(js_name = wasmBuildTerrain)]
pub fn build_terrain(
    heights: &[f64],
    width: u32,
    height: u32,
    options: &WasmTerrainOptions,
) -> Result<WasmTerrain, Failure> {
    Ok(run_terrain(terrain_build(heights, width, height, options)?))
}

/// A terrain build run to its end (here, or on a pool thread: `jobs`).
pub(crate) fn run_terrain(b: TerrainBuild) -> WasmTerrain {
    // at the budget, the versions that fit are kept: the error goes to the caller with them
    let (t, stopped) = b.run();
    WasmTerrain { t, budget_error: stopped.map(|e| e.to_string()) }
}

/// [`run_terrain`], `go(points)` asked every `chunk` insertions: false stops the build there
/// (nothing of it is kept).
///
/// # Errors
/// Stopped by `go`.
#[cfg(feature = "threads")]
pub(crate) fn run_terrain_watched(
    mut b: TerrainBuild,
    chunk: usize,
    go: &mut dyn FnMut(usize) -> bool,
) -> Result<WasmTerrain, Failure> {
    loop {
        if !go(b.level().points) {
            return Err(crate::errors::cancelled(b.level().points, "points inserted"));
        }
        match b.advance(chunk.max(1)) {
            Ok(true) => {}
            Ok(false) => return Ok(WasmTerrain { t: b.finish(), budget_error: None }),
            Err(e) => return Ok(WasmTerrain { t: b.finish(), budget_error: Some(e.to_string()) }),
        }
    }
}

/// A terrain build in progress (advanced a chunk of insertions at a time, for progress reports).
#[wasm_bindgen]
pub struct WasmTerrainBuild {
    b: Option<TerrainBuild>,
}

/// Sets up a terrain build without inserting.
///
/// # Errors
/// As `wasmBuildTerrain`.
#[wasm_bindgen(js_name = wasmStartTerrain)]
pub fn start_terrain(
    heights: &[f64],
    width: u32,
    height: u32,
    options: &WasmTerrainOptions,
) -> Result<WasmTerrainBuild, Failure> {
    let b = terrain_build(heights, width, height, options)?;
    Ok(WasmTerrainBuild { b: Some(b) })
}

#[wasm_bindgen]
impl WasmTerrainBuild {
    /// Up to `steps` more insertions; false once the build is complete.
    ///
    /// # Errors
    /// At the memory budget (the build stays as it was after its last insertion: finish it).
    pub fn advance(&mut self, steps: u32) -> Result<bool, Failure> {
        match self.b.as_mut() {
            None => Ok(false),
            Some(b) => b.advance(steps as usize).map_err(|e| Failure::budget(e.to_string())),
        }
    }
    /// The current points, triangles, max error and RMSE (`undefined` once finished).
    pub fn level(&self) -> Option<WasmLevel> {
        self.b.as_ref().map(|b| b.level().into())
    }
    /// The finished terrain.
    ///
    /// # Errors
    /// If already finished.
    pub fn finish(&mut self) -> Result<WasmTerrain, Failure> {
        let b = self.b.take().ok_or_else(|| Failure::error("this terrain build has already been finished"))?;
        Ok(WasmTerrain { t: b.finish(), budget_error: None })
    }
}

impl WasmTerrain {
    /// Points of its last version.
    #[cfg(feature = "threads")]
    pub(crate) fn points(&self) -> usize {
        self.t.level(self.t.len() - 1).points
    }
}

#[wasm_bindgen]
impl WasmTerrain {
    /// Why the build stopped short of its limits (its memory budget); empty if it did not.
    #[wasm_bindgen(getter, js_name = budgetError)]
    pub fn budget_error(&self) -> String {
        self.budget_error.clone().unwrap_or_default()
    }
    /// Number of versions.
    #[wasm_bindgen(getter)]
    pub fn length(&self) -> u32 {
        self.t.len() as u32
    }
    /// Every version as a history file (`loadTerrain` reads it back, here or natively).
    #[must_use]
    pub fn save(&self) -> Vec<u8> {
        self.t.save()
    }
    /// Samples per row of the grid it was built from.
    #[wasm_bindgen(getter)]
    pub fn width(&self) -> u32 {
        self.t.grid().width as u32
    }
    /// Rows of the grid it was built from.
    #[wasm_bindgen(getter)]
    pub fn height(&self) -> u32 {
        self.t.grid().height as u32
    }
    /// The lowest and highest sample of the grid (NODATA left out): `[lo, hi]`.
    #[wasm_bindgen(js_name = heightRange)]
    pub fn height_range(&self) -> Vec<f64> {
        let (lo, hi) = self
            .t
            .grid()
            .heights
            .iter()
            .filter(|z| !z.is_nan())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &z| (lo.min(z), hi.max(z)));
        vec![lo, hi]
    }
    /// The Delaunay step of the build: `flip` or `lift`.
    #[wasm_bindgen(getter)]
    pub fn method(&self) -> String {
        match self.t.method() {
            Method::Flip => "flip".into(),
            Method::Lift => "lift".into(),
        }
    }
    /// The insertion rule of the build: `sample` or `circumcenter`.
    #[wasm_bindgen(getter)]
    pub fn insert(&self) -> String {
        match self.t.insert() {
            Insert::Sample => "sample".into(),
            Insert::Circumcenter => "circumcenter".into(),
        }
    }
    /// Steps that inserted a circumcenter (the others inserted the worst sample).
    #[wasm_bindgen(getter)]
    pub fn circumcenters(&self) -> f64 {
        self.t.stats().circumcenters as f64
    }
    /// Checks version `k` exactly (a triangulation of the grid, Delaunay by exact `incircle`,
    /// every sample within the max error it reports).
    ///
    /// # Errors
    /// What is wrong with it.
    pub fn verify(&self, k: u32) -> Result<(), Failure> {
        let k = (k as usize).min(self.t.len() - 1);
        ptri_terrain::verify::check_version(&self.t, k).map_err(|e| Failure::error(format!("version {k}: {e}")))
    }
    /// The version with this many points (the finest if fewer).
    #[wasm_bindgen(js_name = atPoints)]
    pub fn at_points(&self, points: u32) -> u32 {
        self.t.at_points(points as usize) as u32
    }
    /// The coarsest version within this error.
    #[wasm_bindgen(js_name = atError)]
    pub fn at_error(&self, e: f64) -> u32 {
        self.t.at_error(e) as u32
    }
    /// Every version's points, triangles, max error and RMSE, a column each.
    pub fn levels(&self) -> WasmLevels {
        WasmLevels::of(&self.t.levels())
    }
    /// Version `k` as a file: `obj`, `stl`, `ply` or `glb`, heights times `exaggerate`, with
    /// optional skirts and a base.
    ///
    /// # Errors
    /// An unknown format.
    pub fn export(&self, k: u32, format: &str, exaggerate: f64, skirt: bool, base: bool) -> Result<Vec<u8>, Failure> {
        let format: ptri_terrain::MeshFormat = format.parse()?;
        let m = self.t.mesh(k as usize);
        let o = ptri_terrain::export::ExportOptions { z_scale: exaggerate, skirt, base, ..Default::default() };
        Ok(format.write(&m, &o))
    }

    /// The mesh of version `k` (clamped to the last).
    pub fn mesh(&self, k: u32) -> WasmMesh {
        let k = (k as usize).min(self.t.len() - 1);
        let m = self.t.mesh(k);
        WasmMesh {
            positions: m.positions,
            indices: m.indices,
            max_error: m.level.max_error,
            rmse: m.level.rmse,
            points: m.level.points as u32,
            triangles: m.level.triangles as u32,
            version: k as u32,
        }
    }
}

/// A decoded DEM.
#[wasm_bindgen]
pub struct WasmGrid {
    /// Samples per row.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Sample spacing.
    #[wasm_bindgen(js_name = cellSize)]
    pub cell_size: f64,
    heights: Vec<f64>,
}

#[wasm_bindgen]
impl WasmGrid {
    /// Heights, row-major, NaN for NODATA.
    pub fn heights(&self) -> Vec<f64> {
        self.heights.clone()
    }
}

/// Decodes a DEM: an ESRI ASCII grid, or a PNG (`encoding` gray, terrain-rgb or terrarium; empty
/// for gray or terrain-rgb by colour type).
///
/// # Errors
/// A malformed or truncated file, naming what and where.
#[wasm_bindgen(js_name = decodeDem)]
pub fn decode_dem(bytes: &[u8], encoding: &str) -> Result<WasmGrid, Failure> {
    let encoding: Option<PngEncoding> = if encoding.is_empty() { None } else { Some(encoding.parse()?) };
    let g = read_dem(bytes, encoding).map_err(|x| Failure::error(x.to_string()))?;
    Ok(WasmGrid { width: g.width as u32, height: g.height as u32, cell_size: g.cell_size, heights: g.heights })
}

/// Reads a terrain history file (`save`, `ptri terrain --save`): every version, nothing rebuilt.
///
/// # Errors
/// What is wrong with the file: truncated, not a history file, another version or kind, damaged.
#[wasm_bindgen(js_name = wasmLoadTerrain)]
pub fn load_terrain(bytes: &[u8]) -> Result<WasmTerrain, Failure> {
    let t = Terrain::load(bytes).map_err(|e| Failure::error(e.to_string()))?;
    Ok(WasmTerrain { t, budget_error: None })
}
