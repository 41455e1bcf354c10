//! # ptri-wasm
//!
//! JavaScript bindings of ptri. This crate only binds: every algorithm lives in the core crates.
//! Errors cross the boundary as JavaScript `Error`s with the core's message; no panic does.
//!
//! The hull (histories, constructions, snapshots, and views patched from version to version),
//! the terrain, the Delaunay triangulation, and a small persistent-complex demo.

#![deny(unsafe_code)]

mod alloc;
pub mod args;
mod delaunay;
pub mod errors;
mod hull;
#[cfg(feature = "threads")]
mod jobs;
mod shapes;
mod terrain;
#[cfg(feature = "threads")]
mod threads;
mod view;
pub use terrain::{WasmGrid, WasmMesh, WasmTerrain, WasmTerrainBuild, build_terrain, decode_dem, start_terrain};
pub use view::{WasmPatch, WasmStepInfo, WasmView};

#[cfg(target_arch = "wasm32")]
#[global_allocator]
static GLOBAL: alloc::Global = alloc::Global;
pub use delaunay::{WasmDelaunay, WasmDelaunaySnapshot, build_delaunay};
pub use hull::{WasmHistory, WasmSnapshot, build_hull};

use crate::errors::Failure;
use ptri_complex::{Complex, Simplex, Vertex};
use ptri_hull::Distribution;
use wasm_bindgen::prelude::*;

/// `n` points of a distribution (`on-sphere`, `eq-heavy`, `pol-heavy`, `in-ball`, `bord-heavy`),
/// xyz interleaved: the same bits as `ptri points --dist D -n N --seed S`.
///
/// # Errors
/// An unknown distribution name, as a JavaScript `Error` naming the valid ones; a seed that is not
/// an integer in `0..=2^53`.
#[wasm_bindgen]
pub fn points(dist: &str, n: u32, seed: f64) -> Result<Vec<f64>, Failure> {
    let d: Distribution = dist.parse()?;
    if !(seed.is_finite() && seed >= 0.0 && seed.fract() == 0.0 && seed <= 9_007_199_254_740_992.0) {
        return Err(Failure::range(format!("seed {seed} must be an integer from 0 to 2^53")));
    }
    Ok(d.points_flat(n as usize, seed as u64))
}

/// `n` 2D points of a family (`uniform`, `gaussian`, `grid`, `degenerate`), xy interleaved: the
/// same bits as `ptri delaunay --dist F -n N --seed S` triangulates.
///
/// # Errors
/// An unknown family, a bad seed.
#[wasm_bindgen(js_name = delaunayPoints)]
pub fn delaunay_points(family: &str, n: u32, seed: f64) -> Result<Vec<f64>, Failure> {
    let f: ptri_delaunay::Family = family.parse()?;
    let seed = args::seed_of(seed)?;
    Ok(f.points(n as usize, seed).into_iter().flatten().collect())
}

/// The version of the ptri crates this module was built from.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

/// The octahedron's eight outward-oriented triangles over vertices 0..6 (±x, ±y, ±z).
const OCTAHEDRON: [[u32; 3]; 8] =
    [[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];

fn tri(t: [u32; 3]) -> Result<Simplex, Failure> {
    Ok(Simplex::triangle(t[0].into(), t[1].into(), t[2].into())?)
}

/// Bytes the module's allocator has handed out and not had back: what the live objects hold
/// (WebAssembly memory itself only grows; this goes down when objects are freed).
#[wasm_bindgen(js_name = wasmLiveBytes)]
#[must_use]
pub fn live_bytes() -> f64 {
    alloc::net() as f64
}

/// Vertex positions of the octahedron, xyz interleaved.
#[wasm_bindgen(js_name = octahedronPositions)]
pub fn octahedron_positions() -> Vec<f64> {
    vec![1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -1.0]
}

/// Builds the octahedron one triangle at a time in the persistent complex, keeping every version,
/// and returns, for each version 0..=8, its triangle count, read after the last version was built
/// (so it shows that old versions are untouched).
///
/// # Errors
/// Never for this fixed input; a complex error would arrive as a JavaScript `Error`.
#[wasm_bindgen(js_name = octahedronVersionCounts)]
pub fn octahedron_version_counts() -> Result<Vec<u32>, Failure> {
    let mut versions: Vec<Complex<u32>> = vec![Complex::empty()];
    for (i, t) in OCTAHEDRON.iter().enumerate() {
        let next = versions[i].add(&tri(*t)?, i as u32)?;
        versions.push(next);
    }
    Ok(versions.iter().map(|c| c.len() as u32).collect())
}

/// The triangles of the finished octahedron as a flat index array (three vertex ids each), read
/// back from the complex.
///
/// # Errors
/// Never for this fixed input.
#[wasm_bindgen(js_name = octahedronIndices)]
pub fn octahedron_indices() -> Result<Vec<u32>, Failure> {
    let mut c: Complex<()> = Complex::empty();
    for t in OCTAHEDRON {
        c.add_mut(&tri(t)?, ())?;
    }
    let tris = c.simplices(2)?;
    Ok(tris.iter().flat_map(|t| t.vertices().iter().map(|v| Vertex::id(*v))).collect())
}

/// Adds the triangle `(a, b, c)` to the octahedron and returns the new triangle count; an invalid
/// triangle (a repeated vertex, an oriented edge already in use) throws an `Error` naming why.
///
/// # Errors
/// The complex's error, as a JavaScript `Error` with its message.
#[wasm_bindgen(js_name = octahedronAdd)]
pub fn octahedron_add(a: u32, b: u32, c: u32) -> Result<u32, Failure> {
    let mut oct: Complex<()> = Complex::empty();
    for t in OCTAHEDRON {
        oct.add_mut(&tri(t)?, ())?;
    }
    let t = tri([a, b, c])?;
    let next = oct.add(&t, ())?;
    Ok(next.len() as u32)
}

/// Points from the text of a qhull/rbox or `x y z` file (the CLI's reader), xyz interleaved.
///
/// # Errors
/// What is wrong and on which line (`line 2: 'five' is not a number`).
#[wasm_bindgen(js_name = parsePoints)]
pub fn parse_points(text: &str) -> Result<Vec<f64>, Failure> {
    let pts = ptri_hull::input::parse_points(text)?;
    Ok(pts.into_iter().flatten().collect())
}

/// 2D points from the text of an `x y` file (a qhull `2` / count header allowed: the CLI's
/// `ptri delaunay` reader), xy interleaved.
///
/// # Errors
/// What is wrong and on which line.
#[wasm_bindgen(js_name = parsePoints2)]
pub fn parse_points_2d(text: &str) -> Result<Vec<f64>, Failure> {
    let pts = ptri_delaunay::io::parse_points(text).map_err(Failure::range)?;
    Ok(pts.into_iter().flatten().collect())
}

/// A hull's faces (three indices each) over its points (xyz interleaved) as a `qhull-i`, `off`,
/// `obj` or `ply` file: the CLI's writers.
///
/// # Errors
/// An unknown format, a length that is not a multiple of 3, a face naming a missing point.
#[wasm_bindgen(js_name = exportHull)]
pub fn export_hull(xyz: &[f64], faces: &[u32], format: &str) -> Result<String, Failure> {
    let f: ptri_hull::export::HullFormat = format.parse()?;
    let pts = args::flat_points(xyz, "points")?;
    if !faces.len().is_multiple_of(3) {
        return Err(Failure::range(format!("faces: length {} is not a multiple of 3", faces.len())));
    }
    let tris: Vec<[u32; 3]> = faces.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    Ok(ptri_hull::export::write(f, &pts, &tris)?)
}
