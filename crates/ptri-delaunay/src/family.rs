//! Point families for tests and benchmarks.

use super::Point;

/// Point families for tests and benchmarks of the Delaunay triangulation.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Family {
    /// Uniform in the unit square.
    Uniform,
    /// Standard normal in each coordinate (Box–Muller).
    Gaussian,
    /// The integer grid `⌈√n⌉` wide, row by row: every cell four cocircular points.
    Grid,
    /// The ties at once: a quarter grid points picked at random (repeats, four cocircular points
    /// per cell), a quarter on two lines through the center, a quarter the 108 integer points of
    /// the circle of radius 5^4 · 13 (exactly cocircular, repeated), up to 1,000 points on that
    /// circle in floating point (`cos`, `sin`), and the rest repeats.
    Degenerate,
}

impl Family {
    /// Every family.
    pub const ALL: [Family; 4] = [Family::Uniform, Family::Gaussian, Family::Grid, Family::Degenerate];

    /// The family's name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Family::Uniform => "uniform",
            Family::Gaussian => "gaussian",
            Family::Grid => "grid",
            Family::Degenerate => "degenerate",
        }
    }

    /// `n` points of the family from `seed`.
    #[must_use]
    pub fn points(self, n: usize, seed: u64) -> Vec<Point> {
        let mut r = ptri_geom::SplitMix64::new(seed);
        match self {
            Family::Uniform => (0..n).map(|_| [r.unit(), r.unit()]).collect(),
            Family::Gaussian => (0..n)
                .map(|_| {
                    let (u, v) = (1.0 - r.unit(), r.unit());
                    let m = (-2.0 * u.ln()).sqrt();
                    let a = std::f64::consts::TAU * v;
                    [m * a.cos(), m * a.sin()]
                })
                .collect(),
            Family::Grid => {
                let w = (n as f64).sqrt().ceil().max(1.0) as usize;
                (0..n).map(|i| [(i % w) as f64, (i / w) as f64]).collect()
            }
            Family::Degenerate => {
                let radius: i64 = 625 * 13;
                // the 108 integer points on the circle x^2 + y^2 = radius^2
                let mut ring = Vec::new();
                for x in -radius..=radius {
                    let y2 = radius * radius - x * x;
                    let y = (y2 as f64).sqrt().round() as i64;
                    if y * y == y2 {
                        ring.push([x as f64, y as f64]);
                        if y != 0 {
                            ring.push([x as f64, -y as f64]);
                        }
                    }
                }
                let q = n / 4;
                let w = ((q as f64).sqrt().ceil() as usize).max(1);
                let mut out = Vec::with_capacity(n);
                // grid points picked at random (repeats; four cocircular points per cell)
                for _ in 0..q {
                    out.push([r.below(w) as f64, r.below(w) as f64]);
                }
                // two lines through the center, corner to corner of the ring's box
                for k in 0..q {
                    let t = r.below(2 * radius as usize + 1) as f64 - radius as f64;
                    out.push(if k % 2 == 0 { [t, t * 0.5] } else { [t * 0.5, -t] });
                }
                // exactly cocircular points (repeats)
                for _ in 0..q {
                    out.push(ring[r.below(ring.len())]);
                }
                // points on the same circle in floating point (cos, sin: cocircular up to rounding)
                for _ in 0..q.min(1000) {
                    let a = std::f64::consts::TAU * r.unit();
                    out.push([radius as f64 * a.cos(), radius as f64 * a.sin()]);
                }
                while out.len() < n {
                    let k = if out.is_empty() { None } else { Some(r.below(out.len())) };
                    out.push(k.map_or([0.0, 0.0], |k| out[k]));
                }
                out
            }
        }
    }
}

impl std::str::FromStr for Family {
    type Err = ptri_complex::OptionError;
    fn from_str(s: &str) -> Result<Self, ptri_complex::OptionError> {
        Family::ALL
            .into_iter()
            .find(|f| f.name() == s)
            .ok_or_else(|| ptri_complex::OptionError::word("family", s, "one of uniform, gaussian, grid, degenerate"))
    }
}
