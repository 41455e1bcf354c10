//! Greedy insertion (Garland & Heckbert 1995, as Blelloch et al. use it in *Persistent
//! Triangulations*, Section 5): the Delaunay triangulation of the grid is refined by inserting the
//! worst-approximated sample again and again; each insertion is a version of a persistent complex.

use crate::grid::Grid;
use ptri_complex::OptionError;
use std::sync::Arc;

pub(crate) const NONE: u32 = u32::MAX;

/// The build clock (0 on wasm32-unknown-unknown, where the JavaScript caller times the build).
pub(crate) fn clock() -> ptri_geom::clock::Clock {
    ptri_geom::clock::Clock::now()
}
/// Milliseconds since `t`.
pub(crate) fn since(t: ptri_geom::clock::Clock) -> f64 {
    t.ms()
}

pub(crate) use crate::kernel::FLOPS_SAMPLE;

mod geo;
mod scan;
mod summary;
pub(crate) use scan::{scan, scan_rows};
pub use summary::Summary;

/// A triangle's data: its worst sample (the next to insert) and its squared error sum.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriInfo {
    /// The sample of largest error inside it, `u32::MAX` if none.
    pub cand: u32,
    /// That sample's error.
    pub err: f64,
    /// Sum of squared errors of the samples it owns (each sample owned by exactly one triangle).
    pub sse: f64,
    /// Valid (not NODATA) samples it owns.
    pub count: u32,
}

/// When to stop inserting.
#[derive(Clone, Copy, Debug)]
pub struct Limits {
    /// Stop once every sample is within this error.
    pub max_error: f64,
    /// Stop at this many points.
    pub max_points: usize,
    /// Stop before exceeding this many triangles.
    pub max_triangles: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits { max_error: 0.0, max_points: usize::MAX, max_triangles: usize::MAX }
    }
}

impl Limits {
    /// Limits, checked: `usize::MAX` for no limit on points or triangles.
    ///
    /// # Errors
    /// A max error that is negative or not finite.
    pub fn new(max_error: f64, max_points: usize, max_triangles: usize) -> Result<Limits, OptionError> {
        if !(max_error.is_finite() && max_error >= 0.0) {
            return Err(OptionError::range("max error", max_error, "a non-negative number"));
        }
        Ok(Limits { max_error, max_points, max_triangles })
    }
}

/// One resolution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Level {
    /// Points (vertices) of the mesh.
    pub points: usize,
    /// Triangles.
    pub triangles: usize,
    /// Largest error of any sample.
    pub max_error: f64,
    /// Root-mean-square error over the valid samples.
    pub rmse: f64,
    /// Floating-point operations of the build up to this version.
    pub flops: u64,
    /// Key comparisons of the build up to this version.
    pub key_comparisons: u64,
}

pub use crate::kernel::TinStats;

/// A triangle mesh at one resolution: positions `(x, y, z)` with y north, indices counter-clockwise
/// seen from above.
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh {
    /// xyz interleaved.
    pub positions: Vec<f64>,
    /// Three per triangle, into `positions`.
    pub indices: Vec<u32>,
    /// The grid sample of each vertex.
    pub samples: Vec<u32>,
    /// This resolution's figures.
    pub level: Level,
}

/// The shared geometry of a build: the grid, and the height used for a NODATA vertex (the
/// lowest valid height). Heights whose largest magnitude lies outside 2^±200 are scaled by an exact
/// power of two `2^k` for the build ([`Geo::for_build`]: the squared errors can then neither
/// overflow nor underflow; the choices are those of the unscaled heights, exactly), and the
/// figures it reports are scaled back.
#[derive(Clone)]
pub struct Geo {
    pub(crate) grid: Arc<Grid>,
    fill: f64,
    /// The heights scanned: `grid.heights` scaled by `2^k`, when `k != 0`.
    scaled: Option<Vec<f64>>,
    pub(crate) k: i32,
    /// Vertices off the grid (footnote 6's circumcenters): `(u, v, z)` in grid units and scanned
    /// heights, vertex id `samples + i`.
    pub(crate) extra: Vec<[f64; 3]>,
}

pub(crate) use ptri_geom::pow2::scale as pow2_scale;

/// How each insertion restores the Delaunay property.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum Method {
    /// Split the triangle holding the sample, then flip edges by `incircle` (Lawson).
    #[default]
    Flip,
    /// The paper's method: the triangulation is the lower hull of the samples lifted to the
    /// paraboloid `z = u² + v²`, so an insertion is a hull step — the faces the lifted sample sees
    /// (the triangles whose circumcircle holds it, strictly: lifted `orient3d` is `incircle`)
    /// are replaced by the tent from it to their horizon.
    Lift,
}

impl std::str::FromStr for Method {
    type Err = OptionError;
    fn from_str(s: &str) -> Result<Self, OptionError> {
        match s {
            "flip" => Ok(Method::Flip),
            "lift" => Ok(Method::Lift),
            _ => Err(OptionError::word("method", s, "'flip' or 'lift'")),
        }
    }
}

/// Which point each greedy step inserts.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum Insert {
    /// The worst-approximated sample (Garland–Heckbert).
    #[default]
    Sample,
    /// The paper's footnote 6: the circumcenter of the triangle holding the worst sample
    /// (designed to avoid narrow triangles), a new vertex off the grid whose height is
    /// interpolated (bilinearly) from the four samples around it; the worst sample instead where
    /// the circumcenter is off the grid or by NODATA. Needs [`Method::Lift`]: the circumcenter
    /// need not lie in the worst triangle, only in its circumcircle, which makes that triangle lit.
    Circumcenter,
}

impl Insert {
    /// The Delaunay step to use for this insertion rule with `asked` (`None`: none asked for):
    /// [`Insert::Circumcenter`] needs [`Method::Lift`] and takes it by default; asked together
    /// with [`Method::Flip`] it is refused (a pair that cannot be honoured), never overridden.
    ///
    /// # Errors
    /// [`OptionError`] for circumcenters with the flip step.
    pub fn method(self, asked: Option<Method>) -> Result<Method, OptionError> {
        match (self, asked) {
            (Insert::Circumcenter, Some(Method::Flip)) => Err(OptionError::word(
                "method",
                "flip",
                "'lift' with insert 'circumcenter' (a circumcenter need not lie in the triangle it improves: \
                 only the lifted step inserts it)",
            )),
            (Insert::Circumcenter, _) => Ok(Method::Lift),
            (Insert::Sample, m) => Ok(m.unwrap_or_default()),
        }
    }
}

impl std::str::FromStr for Insert {
    type Err = OptionError;
    fn from_str(s: &str) -> Result<Self, OptionError> {
        match s {
            "sample" => Ok(Insert::Sample),
            "circumcenter" => Ok(Insert::Circumcenter),
            _ => Err(OptionError::word("insert", s, "'sample' or 'circumcenter'")),
        }
    }
}
