//! What crosses the boundary, by name: the core's counters, levels and step records as wasm
//! structs (fields and columns named as the core names them, declared by wasm-bindgen's generated
//! `.d.ts`), so that the facade reads no position of a flat array; and the core's lists of names.

use wasm_bindgen::prelude::*;

/// The counters of a hull build (`ptri_hull::HullStats`).
#[wasm_bindgen]
#[derive(Clone, Copy, Default)]
pub struct WasmHullStats {
    /// Steps taken.
    #[wasm_bindgen(readonly)]
    pub steps: f64,
    /// Exact plane-side tests.
    #[wasm_bindgen(readonly, js_name = planeSideTests)]
    pub plane_side_tests: f64,
    /// Floating-point operations.
    #[wasm_bindgen(readonly)]
    pub flops: f64,
    /// Dictionary operations.
    #[wasm_bindgen(readonly, js_name = dictOps)]
    pub dict_ops: f64,
    /// Key comparisons.
    #[wasm_bindgen(readonly, js_name = keyComparisons)]
    pub key_comparisons: f64,
    /// Lit faces visited.
    #[wasm_bindgen(readonly, js_name = facesVisited)]
    pub faces_visited: f64,
    /// Points discarded as inside.
    #[wasm_bindgen(readonly, js_name = pointsDiscarded)]
    pub points_discarded: f64,
    /// Pending points moved across a lit face.
    #[wasm_bindgen(readonly, js_name = pointMoves)]
    pub point_moves: f64,
    /// Faces created.
    #[wasm_bindgen(readonly, js_name = facesCreated)]
    pub faces_created: f64,
    /// Build time in milliseconds.
    #[wasm_bindgen(readonly, js_name = buildMs)]
    pub build_ms: f64,
}

impl From<ptri_hull::HullStats> for WasmHullStats {
    fn from(s: ptri_hull::HullStats) -> Self {
        WasmHullStats {
            steps: s.steps as f64,
            plane_side_tests: s.plane_side_tests as f64,
            flops: s.flops as f64,
            dict_ops: s.dict_ops as f64,
            key_comparisons: s.key_comparisons as f64,
            faces_visited: s.faces_visited as f64,
            points_discarded: s.points_discarded as f64,
            point_moves: s.point_moves as f64,
            faces_created: s.faces_created as f64,
            build_ms: s.build_ms,
        }
    }
}

/// The counters of a Delaunay build (`ptri_delaunay::DelaunayStats`).
#[wasm_bindgen]
#[derive(Clone, Copy, Default)]
pub struct WasmDelaunayStats {
    /// `orient2d` tests.
    #[wasm_bindgen(readonly, js_name = orientTests)]
    pub orient_tests: f64,
    /// `incircle` tests.
    #[wasm_bindgen(readonly, js_name = incircleTests)]
    pub incircle_tests: f64,
    /// Triangles crossed by the walks.
    #[wasm_bindgen(readonly, js_name = walkSteps)]
    pub walk_steps: f64,
    /// Faces replaced.
    #[wasm_bindgen(readonly, js_name = facesRemoved)]
    pub faces_removed: f64,
    /// Faces made.
    #[wasm_bindgen(readonly, js_name = facesAdded)]
    pub faces_added: f64,
    /// Points skipped as duplicates.
    #[wasm_bindgen(readonly)]
    pub duplicates: f64,
    /// Build time in milliseconds.
    #[wasm_bindgen(readonly, js_name = buildMs)]
    pub build_ms: f64,
}

impl From<ptri_delaunay::DelaunayStats> for WasmDelaunayStats {
    fn from(s: ptri_delaunay::DelaunayStats) -> Self {
        WasmDelaunayStats {
            orient_tests: s.orient_tests as f64,
            incircle_tests: s.incircle_tests as f64,
            walk_steps: s.walk_steps as f64,
            faces_removed: s.faces_removed as f64,
            faces_added: s.faces_added as f64,
            duplicates: s.duplicates as f64,
            build_ms: s.build_ms,
        }
    }
}

/// One terrain resolution's figures (`ptri_terrain::Level`).
#[wasm_bindgen]
#[derive(Clone, Copy)]
pub struct WasmLevel {
    /// Points.
    #[wasm_bindgen(readonly)]
    pub points: f64,
    /// Triangles.
    #[wasm_bindgen(readonly)]
    pub triangles: f64,
    /// Largest sample error.
    #[wasm_bindgen(readonly, js_name = maxError)]
    pub max_error: f64,
    /// Root-mean-square error.
    #[wasm_bindgen(readonly)]
    pub rmse: f64,
}

impl From<ptri_terrain::Level> for WasmLevel {
    fn from(l: ptri_terrain::Level) -> Self {
        WasmLevel { points: l.points as f64, triangles: l.triangles as f64, max_error: l.max_error, rmse: l.rmse }
    }
}

/// Every terrain resolution's figures, a column each.
#[wasm_bindgen]
pub struct WasmLevels {
    points: Vec<f64>,
    triangles: Vec<f64>,
    max_error: Vec<f64>,
    rmse: Vec<f64>,
}

impl WasmLevels {
    pub(crate) fn of(levels: &[ptri_terrain::Level]) -> WasmLevels {
        WasmLevels {
            points: levels.iter().map(|l| l.points as f64).collect(),
            triangles: levels.iter().map(|l| l.triangles as f64).collect(),
            max_error: levels.iter().map(|l| l.max_error).collect(),
            rmse: levels.iter().map(|l| l.rmse).collect(),
        }
    }
}

#[wasm_bindgen]
impl WasmLevels {
    /// Points of each version.
    pub fn points(&self) -> Vec<f64> {
        self.points.clone()
    }
    /// Triangles of each version.
    pub fn triangles(&self) -> Vec<f64> {
        self.triangles.clone()
    }
    /// Largest sample error of each version.
    #[wasm_bindgen(js_name = maxError)]
    pub fn max_error(&self) -> Vec<f64> {
        self.max_error.clone()
    }
    /// RMSE of each version.
    pub fn rmse(&self) -> Vec<f64> {
        self.rmse.clone()
    }
}

/// Steps' records (`ptri_hull::StepRecord`), a column each: step `first + i` has light
/// `lights[i]`, removed faces `removed[3 removedEnds[i-1] .. 3 removedEnds[i]]` (from 0 for the
/// first), and added faces likewise.
#[wasm_bindgen]
#[derive(Default)]
pub struct WasmRecords {
    /// The step of the first record.
    #[wasm_bindgen(readonly)]
    pub first: u32,
    lights: Vec<u32>,
    removed_ends: Vec<u32>,
    removed: Vec<u32>,
    added_ends: Vec<u32>,
    added: Vec<u32>,
}

impl WasmRecords {
    pub(crate) fn starting(first: usize) -> WasmRecords {
        WasmRecords { first: first as u32, ..WasmRecords::default() }
    }
    pub(crate) fn push(&mut self, r: &ptri_hull::StepRecord) {
        self.lights.push(r.light);
        self.removed.extend(r.removed.iter().flatten());
        self.removed_ends.push(r.removed.len() as u32 + self.removed_ends.last().copied().unwrap_or(0));
        self.added.extend(r.added.iter().flatten());
        self.added_ends.push(r.added.len() as u32 + self.added_ends.last().copied().unwrap_or(0));
    }
}

#[wasm_bindgen]
impl WasmRecords {
    /// Each step's light source.
    pub fn lights(&self) -> Vec<u32> {
        self.lights.clone()
    }
    /// Where each step's removed faces end (in faces, cumulative).
    #[wasm_bindgen(js_name = removedEnds)]
    pub fn removed_ends(&self) -> Vec<u32> {
        self.removed_ends.clone()
    }
    /// The removed faces of every step, three indices each.
    pub fn removed(&self) -> Vec<u32> {
        self.removed.clone()
    }
    /// Where each step's added faces end (in faces, cumulative).
    #[wasm_bindgen(js_name = addedEnds)]
    pub fn added_ends(&self) -> Vec<u32> {
        self.added_ends.clone()
    }
    /// The added faces of every step, three indices each.
    pub fn added(&self) -> Vec<u32> {
        self.added.clone()
    }
}

/// Cumulative counters after each of a future's own steps (`ptri_hull::StepCounters`), a column
/// each.
#[wasm_bindgen]
#[derive(Default)]
pub struct WasmStepCounters {
    plane_side_tests: Vec<f64>,
    key_comparisons: Vec<f64>,
    dict_ops: Vec<f64>,
}

impl WasmStepCounters {
    pub(crate) fn of(c: &[ptri_hull::StepCounters]) -> WasmStepCounters {
        WasmStepCounters {
            plane_side_tests: c.iter().map(|c| c.plane_side_tests as f64).collect(),
            key_comparisons: c.iter().map(|c| c.key_comparisons as f64).collect(),
            dict_ops: c.iter().map(|c| c.dict_ops as f64).collect(),
        }
    }
}

#[wasm_bindgen]
impl WasmStepCounters {
    /// Plane-side tests so far, after each step.
    #[wasm_bindgen(js_name = planeSideTests)]
    pub fn plane_side_tests(&self) -> Vec<f64> {
        self.plane_side_tests.clone()
    }
    /// Key comparisons so far, after each step.
    #[wasm_bindgen(js_name = keyComparisons)]
    pub fn key_comparisons(&self) -> Vec<f64> {
        self.key_comparisons.clone()
    }
    /// Dictionary operations so far, after each step.
    #[wasm_bindgen(js_name = dictOps)]
    pub fn dict_ops(&self) -> Vec<f64> {
        self.dict_ops.clone()
    }
}

/// What one hull step did, in numbers (`ptri_hull::StepSummary`).
#[wasm_bindgen]
#[derive(Clone, Copy)]
pub struct WasmStepSummary {
    /// Lit faces.
    #[wasm_bindgen(readonly)]
    pub lit: u32,
    /// Horizon edges.
    #[wasm_bindgen(readonly)]
    pub horizon: u32,
    /// Tent faces.
    #[wasm_bindgen(readonly)]
    pub tent: u32,
    /// Points moved onto the tent.
    #[wasm_bindgen(readonly)]
    pub reassigned: u32,
    /// Points found inside.
    #[wasm_bindgen(readonly)]
    pub discarded: u32,
    /// Vertices buried.
    #[wasm_bindgen(readonly)]
    pub buried: u32,
}

impl From<&ptri_hull::StepSummary> for WasmStepSummary {
    fn from(m: &ptri_hull::StepSummary) -> Self {
        WasmStepSummary {
            lit: m.lit as u32,
            horizon: m.horizon as u32,
            tent: m.tent as u32,
            reassigned: m.reassigned as u32,
            discarded: m.discarded as u32,
            buried: m.buried as u32,
        }
    }
}

/// Faces added and removed between two versions.
#[wasm_bindgen]
pub struct WasmDiff {
    added: Vec<u32>,
    removed: Vec<u32>,
}

impl WasmDiff {
    pub(crate) fn of(d: &ptri_hull::Diff) -> WasmDiff {
        WasmDiff {
            added: d.added.iter().flatten().copied().collect(),
            removed: d.removed.iter().flatten().copied().collect(),
        }
    }
}

#[wasm_bindgen]
impl WasmDiff {
    /// Faces added, three indices each.
    pub fn added(&self) -> Vec<u32> {
        self.added.clone()
    }
    /// Faces removed, three indices each.
    pub fn removed(&self) -> Vec<u32> {
        self.removed.clone()
    }
}

/// The paper's five distributions, as the core names them (`ptri_hull::Distribution::ALL`).
#[wasm_bindgen(js_name = distributionNames)]
pub fn distribution_names() -> Vec<String> {
    ptri_hull::Distribution::ALL.iter().map(|d| d.name().to_string()).collect()
}

/// The Delaunay point families (`ptri_delaunay::Family::ALL`).
#[wasm_bindgen(js_name = pointFamilyNames)]
pub fn point_family_names() -> Vec<String> {
    ptri_delaunay::Family::ALL.iter().map(|f| f.name().to_string()).collect()
}

/// The hull file formats (`ptri_hull::export::HullFormat::ALL`).
#[wasm_bindgen(js_name = hullFormatNames)]
pub fn hull_format_names() -> Vec<String> {
    ptri_hull::export::HullFormat::ALL.iter().map(|(n, _)| (*n).to_string()).collect()
}

/// The terrain mesh formats (`ptri_terrain::MeshFormat::ALL`).
#[wasm_bindgen(js_name = meshFormatNames)]
pub fn mesh_format_names() -> Vec<String> {
    ptri_terrain::MeshFormat::ALL.iter().map(|(n, _)| (*n).to_string()).collect()
}
