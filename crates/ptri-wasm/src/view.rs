//! A viewer's copy of one shown version ([`ptri_hull::Cursor`]): the patches that move its buffers
//! from version to version, and what a step did, for a caption.

use crate::errors::Failure;
use crate::hull::{WasmConstruction, WasmHistory};
use crate::shapes::{WasmStepChange, WasmStepSummary};
use ptri_hull::{Cursor, Patch, PointState, Snapshot};
use wasm_bindgen::prelude::*;

/// The faces and point states of the versions a viewer shows, patched from one to the next.
#[wasm_bindgen]
#[derive(Default)]
pub struct WasmView {
    cursor: Cursor,
}

/// The key a pending point's face tints it by (0: not pending).
fn face_key(f: [u32; 3]) -> u32 {
    (f[0].wrapping_mul(73_856_093) ^ f[1].wrapping_mul(19_349_663) ^ f[2].wrapping_mul(83_492_791)) | 1
}

fn code(s: PointState) -> (u8, u32) {
    match s {
        PointState::Pending(f) => (0, face_key(f)),
        PointState::OnHull => (1, 0),
        PointState::Discarded => (2, 0),
        PointState::Removed => (3, 0),
    }
}

/// What to write to show the next version: see `ptri_hull::Patch`.
#[wasm_bindgen]
pub struct WasmPatch {
    p: Patch,
}

#[wasm_bindgen]
impl WasmPatch {
    /// The step shown.
    #[wasm_bindgen(getter)]
    pub fn step(&self) -> u32 {
        self.p.step as u32
    }
    /// Faces in use (slots `0..faceCount`).
    #[wasm_bindgen(getter, js_name = faceCount)]
    pub fn face_count(&self) -> u32 {
        self.p.face_count as u32
    }
    /// `faces` holds every slot.
    #[wasm_bindgen(getter)]
    pub fn full(&self) -> bool {
        self.p.full
    }
    /// Three indices per face: every slot's (`full`) or each changed slot's.
    pub fn faces(&self) -> Vec<u32> {
        self.p.faces.iter().flatten().copied().collect()
    }
    /// The changed slots (empty when `full`).
    pub fn slots(&self) -> Vec<u32> {
        self.p.slots.clone()
    }
    /// `states` covers every point.
    #[wasm_bindgen(getter, js_name = pointsFull)]
    pub fn points_full(&self) -> bool {
        self.p.points_full
    }
    /// The points whose state changed (empty when `pointsFull`).
    pub fn indices(&self) -> Vec<u32> {
        self.p.points.iter().map(|e| e.0).collect()
    }
    /// Their states (or every point's: `pointsFull`): 0 pending, 1 on the hull, 2 discarded, 3 removed.
    pub fn states(&self) -> Vec<u8> {
        if self.p.points_full {
            self.p.states.iter().map(|&s| code(s).0).collect()
        } else {
            self.p.points.iter().map(|e| code(e.1).0).collect()
        }
    }
    /// For each, a key of the face it waits on (0 when not pending).
    pub fn keys(&self) -> Vec<u32> {
        if self.p.points_full {
            self.p.states.iter().map(|&s| code(s).1).collect()
        } else {
            self.p.points.iter().map(|e| code(e.1).1).collect()
        }
    }
    /// The points are not those shown before.
    #[wasm_bindgen(getter, js_name = newPoints)]
    pub fn new_points(&self) -> bool {
        self.p.new_points
    }
    /// Not `newPoints` but the point set shown before edited (a fork's: points added or moved): the
    /// buffers stay, the positions change (`positions`), the patch is a patch.
    #[wasm_bindgen(getter)]
    pub fn edited(&self) -> bool {
        !self.p.moved.is_empty()
    }
    /// The input indices of the points added or moved by that edit, ascending.
    pub fn moved(&self) -> Vec<u32> {
        self.p.moved.iter().map(|e| e.0).collect()
    }
    /// With `newPoints` or `edited`: the shown version's points, xyz interleaved (else empty).
    pub fn positions(&self) -> Vec<f64> {
        self.p.positions.as_ref().map(|p| p.iter().flatten().copied().collect()).unwrap_or_default()
    }
}

#[wasm_bindgen]
impl WasmView {
    /// A view that shows nothing yet.
    #[wasm_bindgen(constructor)]
    #[must_use]
    pub fn new() -> WasmView {
        WasmView::default()
    }

    /// Shows version `step` of a history.
    ///
    /// # Errors
    /// A step out of range; a lower-dimensional hull.
    #[wasm_bindgen(js_name = showHistory)]
    pub fn show_history(&mut self, h: &WasmHistory, step: u32) -> Result<WasmPatch, Failure> {
        let s = h.polytope()?.snapshot(step as usize)?;
        Ok(WasmPatch { p: self.cursor.show(&s) })
    }

    /// Shows version `step` of a build in progress.
    ///
    /// # Errors
    /// A step not made yet; a finished construction.
    #[wasm_bindgen(js_name = showConstruction)]
    pub fn show_construction(&mut self, c: &WasmConstruction, step: u32) -> Result<WasmPatch, Failure> {
        let s = c.construction()?.snapshot(step as usize)?;
        Ok(WasmPatch { p: self.cursor.show(&s) })
    }

    /// Forgets the shown version (the next show lays everything out).
    pub fn reset(&mut self) {
        self.cursor.reset();
    }
}

/// What the step that made a version did: its change and its numbers.
#[wasm_bindgen]
pub struct WasmStepInfo {
    change: WasmStepChange,
    summary: Option<WasmStepSummary>,
    face_count: u32,
}

impl WasmStepInfo {
    fn of(s: &Snapshot) -> WasmStepInfo {
        let summary = s.step_summary().map(|m| WasmStepSummary::from(&m));
        WasmStepInfo { change: WasmStepChange::of(s), summary, face_count: s.face_count() as u32 }
    }
}

#[wasm_bindgen]
impl WasmStepInfo {
    /// The version's face count.
    #[wasm_bindgen(getter, js_name = faceCount)]
    pub fn face_count(&self) -> u32 {
        self.face_count
    }
    /// What the step changed.
    pub fn change(&self) -> WasmStepChange {
        self.change.clone()
    }
    /// Lit faces, horizon edges, tent faces, points reassigned, discarded, vertices buried
    /// (empty for version 0).
    pub fn summary(&self) -> Option<WasmStepSummary> {
        self.summary
    }
}

#[wasm_bindgen]
impl WasmHistory {
    /// What step `step` did (version 0: nothing).
    ///
    /// # Errors
    /// A step out of range; a lower-dimensional hull.
    #[wasm_bindgen(js_name = stepInfo)]
    pub fn step_info(&self, step: u32) -> Result<WasmStepInfo, Failure> {
        Ok(WasmStepInfo::of(&self.polytope()?.snapshot(step as usize)?))
    }
}

#[wasm_bindgen]
impl WasmConstruction {
    /// What step `step` of the build so far did.
    ///
    /// # Errors
    /// A step not made yet; a finished construction.
    #[wasm_bindgen(js_name = stepInfo)]
    pub fn step_info(&self, step: u32) -> Result<WasmStepInfo, Failure> {
        Ok(WasmStepInfo::of(&self.construction()?.snapshot(step as usize)?))
    }
}
