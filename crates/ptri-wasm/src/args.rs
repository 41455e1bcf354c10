//! The JS-facing arguments, checked: plain Rust (errors are [`Failure`]s, each with the JavaScript
//! class it becomes), so that native tests and a fuzz target reach every check the module makes.

use crate::errors::Failure;
use ptri_hull::{BuildOptions, Edit, Light, Retention};
use ptri_terrain::Limits;

/// Interleaved `xyz` as points.
///
/// # Errors
/// A length that is not a multiple of 3.
pub fn flat_points(xyz: &[f64], what: &str) -> Result<Vec<[f64; 3]>, Failure> {
    if !xyz.len().is_multiple_of(3) {
        return Err(Failure::range(format!("{what}: length {} is not a multiple of 3 (xyz interleaved)", xyz.len())));
    }
    Ok(xyz.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect())
}

/// A seed: an integer from 0 to 2^53.
///
/// # Errors
/// Anything else.
pub fn seed_of(seed: f64) -> Result<u64, Failure> {
    if seed.is_finite() && seed >= 0.0 && seed.fract() == 0.0 && seed <= 9_007_199_254_740_992.0 {
        Ok(seed as u64)
    } else {
        Err(Failure::range(format!("seed {seed} must be an integer from 0 to 2^53")))
    }
}

/// The points and options of a hull build.
///
/// # Errors
/// A bad length, seed, history (`full`, `none`, `every:K`) or light (`random`, `furthest`, `priority`).
pub fn hull_input(
    xyz: &[f64],
    seed: f64,
    history: &str,
    light: &str,
) -> Result<(Vec<[f64; 3]>, BuildOptions), Failure> {
    let opts = build_options(seed, history, light)?;
    Ok((flat_points(xyz, "points")?, opts))
}

/// The options of a hull build.
///
/// # Errors
/// A bad light (`random`, `furthest`, `priority`), history (`full`, `none`, `every:K`) or seed.
pub fn build_options(seed: f64, history: &str, light: &str) -> Result<BuildOptions, Failure> {
    let light: Light = light.parse()?;
    let retention = retention_of(history)?;
    Ok(BuildOptions { seed: seed_of(seed)?, retention, light })
}

/// A fork's edit.
///
/// # Errors
/// Bad lengths or a bad seed.
pub fn make_edit(
    add_points: &[f64],
    remove_points: &[u32],
    move_indices: &[u32],
    move_points: &[f64],
    reseed: f64,
    has_reseed: bool,
) -> Result<Edit, Failure> {
    let add = flat_points(add_points, "addPoints")?;
    let mv = flat_points(move_points, "movePoints positions")?;
    if mv.len() != move_indices.len() {
        return Err(Failure::range(format!("movePoints: {} indices but {} positions", move_indices.len(), mv.len())));
    }
    Ok(Edit {
        add_points: add,
        remove_points: remove_points.to_vec(),
        move_points: move_indices.iter().copied().zip(mv).collect(),
        reseed: if has_reseed { Some(seed_of(reseed)?) } else { None },
    })
}

/// A count: a non-negative integer, or `Infinity` for none.
///
/// # Errors
/// Anything else.
pub fn count(x: f64, what: &str) -> Result<usize, Failure> {
    if x.is_infinite() && x > 0.0 {
        return Ok(usize::MAX);
    }
    if !(x.is_finite() && x >= 0.0 && x.fract() == 0.0) {
        return Err(Failure::range(format!("{what} {x} must be a non-negative integer")));
    }
    Ok(x as usize)
}

/// A terrain build's limits.
///
/// # Errors
/// A negative or non-finite max error, bad counts.
pub fn limits_of(max_error: f64, max_points: f64, max_triangles: f64) -> Result<Limits, Failure> {
    let (max_points, max_triangles) = (count(max_points, "maxPoints")?, count(max_triangles, "maxTriangles")?);
    Limits::new(max_error, max_points, max_triangles).map_err(|e| Failure::range(e.named("maxError")))
}

/// A memory budget: a positive number of bytes, `Infinity` for none.
///
/// # Errors
/// Zero, negative or NaN.
pub fn max_bytes(x: f64) -> Result<Option<u64>, Failure> {
    if x.is_nan() || x <= 0.0 {
        return Err(Failure::range(format!("maxBytes must be a positive number of bytes, got {x}")));
    }
    Ok(x.is_finite().then_some(x as u64))
}

/// Interleaved `xy` as 2D points.
///
/// # Errors
/// An odd length.
pub fn flat_points2(xy: &[f64], what: &str) -> Result<Vec<[f64; 2]>, Failure> {
    if !xy.len().is_multiple_of(2) {
        return Err(Failure::range(format!("{what}: length {} is not a multiple of 2 (xy interleaved)", xy.len())));
    }
    Ok(xy.chunks_exact(2).map(|c| [c[0], c[1]]).collect())
}

/// A history policy (`full`, `none`, `every:K`): the core's one grammar.
///
/// # Errors
/// Anything else, as a `TypeError`.
pub fn retention_of(history: &str) -> Result<Retention, Failure> {
    Ok(history.parse()?)
}
