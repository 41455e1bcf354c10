//! What crosses the boundary, by name: the core's counters, levels and step records as wasm
//! structs (fields and columns named as the core names them, declared by wasm-bindgen's generated
//! `.d.ts`), so that the facade reads no position of a flat array; and the core's lists of names.

use wasm_bindgen::prelude::*;

/// Declares a wasm struct of read-only numbers copied from the core struct's fields of the same
/// names (each as `$t`, JavaScript's name after `=`), and its `From` the core struct: one list of
/// names per shape, so the struct cannot drift from its conversion.
macro_rules! numbers_of {
    (
        $(#[$doc:meta])* $name:ident from $core:ty, each $t:ty {
            $($(#[$fdoc:meta])* $field:ident = $js:ident),* $(,)?
        }
    ) => {
        $(#[$doc])*
        #[wasm_bindgen]
        #[derive(Clone, Copy, Default)]
        pub struct $name {
            $($(#[$fdoc])* #[wasm_bindgen(readonly, js_name = $js)] pub $field: $t,)*
        }

        impl From<$core> for $name {
            #[allow(clippy::cast_possible_truncation, clippy::cast_precision_loss, clippy::unnecessary_cast)]
            fn from(s: $core) -> Self {
                $name { $($field: s.$field as $t,)* }
            }
        }
    };
}

numbers_of! {
    /// The counters of a hull build (`ptri_hull::HullStats`).
    WasmHullStats from ptri_hull::HullStats, each f64 {
        /// Steps taken.
        steps = steps,
        /// Exact plane-side tests.
        plane_side_tests = planeSideTests,
        /// Floating-point operations.
        flops = flops,
        /// Dictionary operations.
        dict_ops = dictOps,
        /// Key comparisons.
        key_comparisons = keyComparisons,
        /// Lit faces visited.
        faces_visited = facesVisited,
        /// Points discarded as inside.
        points_discarded = pointsDiscarded,
        /// Pending points moved across a lit face.
        point_moves = pointMoves,
        /// Faces created.
        faces_created = facesCreated,
        /// Build time in milliseconds.
        build_ms = buildMs,
    }
}

numbers_of! {
    /// The counters of a Delaunay build (`ptri_delaunay::DelaunayStats`).
    WasmDelaunayStats from ptri_delaunay::DelaunayStats, each f64 {
        /// `orient2d` tests.
        orient_tests = orientTests,
        /// `incircle` tests.
        incircle_tests = incircleTests,
        /// Triangles crossed by the walks.
        walk_steps = walkSteps,
        /// Faces replaced.
        faces_removed = facesRemoved,
        /// Faces made.
        faces_added = facesAdded,
        /// Points skipped as duplicates.
        duplicates = duplicates,
        /// Build time in milliseconds.
        build_ms = buildMs,
    }
}

numbers_of! {
    /// One terrain resolution's figures (`ptri_terrain::Level`).
    WasmLevel from ptri_terrain::Level, each f64 {
        /// Points.
        points = points,
        /// Triangles.
        triangles = triangles,
        /// Largest sample error.
        max_error = maxError,
        /// Root-mean-square error.
        rmse = rmse,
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

numbers_of! {
    /// What one hull step did, in numbers (`ptri_hull::StepSummary`).
    WasmStepSummary from &ptri_hull::StepSummary, each u32 {
        /// Lit faces.
        lit = lit,
        /// Horizon edges.
        horizon = horizon,
        /// Tent faces.
        tent = tent,
        /// Points moved onto the tent.
        reassigned = reassigned,
        /// Points found inside.
        discarded = discarded,
        /// Vertices buried.
        buried = buried,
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

/// What the step that made a version changed: its light source, the lit faces it removed, the
/// tent it added, its horizon (nothing for version 0). One type for a snapshot's step and a
/// step's info.
#[wasm_bindgen]
#[derive(Clone, Default)]
pub struct WasmStepChange {
    light: Option<u32>,
    removed: Vec<u32>,
    added: Vec<u32>,
    horizon: Vec<u32>,
}

impl WasmStepChange {
    pub(crate) fn of(s: &ptri_hull::Snapshot) -> WasmStepChange {
        let flat = |v: &[[u32; 3]]| v.iter().flatten().copied().collect::<Vec<u32>>();
        s.record().map_or_else(WasmStepChange::default, |r| WasmStepChange {
            light: Some(r.light),
            removed: flat(&r.removed),
            added: flat(&r.added),
            horizon: r.horizon.iter().flatten().copied().collect(),
        })
    }
}

#[wasm_bindgen]
impl WasmStepChange {
    /// The light source (`undefined` for version 0).
    #[wasm_bindgen(getter)]
    pub fn light(&self) -> Option<u32> {
        self.light
    }
    /// The lit faces it removed, three indices each.
    pub fn removed(&self) -> Vec<u32> {
        self.removed.clone()
    }
    /// The tent faces it added.
    pub fn added(&self) -> Vec<u32> {
        self.added.clone()
    }
    /// The horizon, two indices per edge.
    pub fn horizon(&self) -> Vec<u32> {
        self.horizon.clone()
    }
}
