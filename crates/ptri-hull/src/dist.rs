//! The five point distributions of the paper's experiments, seeded and bit-for-bit reproducible on
//! every platform (WASM included): they use only `+ - * /` and `sqrt`, which IEEE 754 rounds
//! correctly everywhere, and a fixed generator (SplitMix64).
//!
//! | name | what |
//! |---|---|
//! | `on-sphere` | uniform on the unit sphere |
//! | `eq-heavy` | sphere points with x and y stretched by 100, scaled back to length 1 (crowd the equator) |
//! | `pol-heavy` | sphere points with z stretched by 100, scaled back to length 1 (crowd the poles) |
//! | `in-ball` | uniform in the unit ball |
//! | `bord-heavy` | ball points `(x, y, z)` mapped to `(x, y, x² + y² + z²)` |
//!
//! These are the paper's definitions (Section 4, "In our experiments we used the following 5
//! distributions"): EqHeavy stretches the equator "(x and y coordinates) by a factor of 100 ... and
//! then projecting the points back down onto a sphere by scaling their length to one"; PolHeavy
//! stretches "the poles (z coordinate) by a factor of 100"; BordHeavy maps each ball point
//! `(x, y, z)` to `(x, y, x² + y² + z²)`, whose hull has `Θ(n^{1/2})` expected size per the paper.

use crate::Point;
use std::fmt;
use std::str::FromStr;

pub use ptri_geom::SplitMix64;

/// One of the five distributions.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Distribution {
    /// Uniform on the unit sphere.
    OnSphere,
    /// On the sphere, x and y stretched by 100 and rescaled to length 1: crowds the equator.
    EqHeavy,
    /// On the sphere, z stretched by 100 and rescaled to length 1: crowds the poles.
    PolHeavy,
    /// Uniform in the unit ball.
    InBall,
    /// Ball points `(x, y, z)` mapped to `(x, y, x² + y² + z²)`.
    BordHeavy,
}

impl Distribution {
    /// All five, in the paper's order.
    pub const ALL: [Distribution; 5] = [
        Distribution::OnSphere,
        Distribution::EqHeavy,
        Distribution::PolHeavy,
        Distribution::InBall,
        Distribution::BordHeavy,
    ];

    /// The command-line name (`on-sphere`, ...).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Distribution::OnSphere => "on-sphere",
            Distribution::EqHeavy => "eq-heavy",
            Distribution::PolHeavy => "pol-heavy",
            Distribution::InBall => "in-ball",
            Distribution::BordHeavy => "bord-heavy",
        }
    }

    /// The paper's name (`OnSphere`, ...).
    #[must_use]
    pub fn paper_name(self) -> &'static str {
        match self {
            Distribution::OnSphere => "OnSphere",
            Distribution::EqHeavy => "EqHeavy",
            Distribution::PolHeavy => "PolHeavy",
            Distribution::InBall => "InBall",
            Distribution::BordHeavy => "BordHeavy",
        }
    }

    /// `n` points, reproducible from `seed`.
    #[must_use]
    pub fn points(self, n: usize, seed: u64) -> Vec<Point> {
        let mut rng = SplitMix64::new(seed);
        (0..n).map(|_| self.sample(&mut rng)).collect()
    }

    /// `n` points as xyz interleaved.
    #[must_use]
    pub fn points_flat(self, n: usize, seed: u64) -> Vec<f64> {
        self.points(n, seed).into_iter().flatten().collect()
    }

    fn sample(self, rng: &mut SplitMix64) -> Point {
        match self {
            Distribution::OnSphere => on_sphere(rng),
            Distribution::EqHeavy => {
                let [x, y, z] = on_sphere(rng);
                unit(100.0 * x, 100.0 * y, z)
            }
            Distribution::PolHeavy => {
                let [x, y, z] = on_sphere(rng);
                unit(x, y, 100.0 * z)
            }
            Distribution::InBall => in_ball(rng).0,
            Distribution::BordHeavy => {
                let ([x, y, _], r2) = in_ball(rng);
                [x, y, r2]
            }
        }
    }
}

/// `(x, y, z)` scaled to length 1 (not all zero).
fn unit(x: f64, y: f64, z: f64) -> Point {
    let s = 1.0 / (x * x + y * y + z * z).sqrt();
    [x * s, y * s, z * s]
}

/// A point of the unit ball by rejection from the cube, and its squared radius.
fn in_ball(rng: &mut SplitMix64) -> (Point, f64) {
    loop {
        let (x, y, z) = (rng.signed_unit(), rng.signed_unit(), rng.signed_unit());
        let r2 = x * x + y * y + z * z;
        if r2 <= 1.0 {
            return ([x, y, z], r2);
        }
    }
}

fn on_sphere(rng: &mut SplitMix64) -> Point {
    loop {
        let ([x, y, z], r2) = in_ball(rng);
        if r2 > 1e-12 {
            let s = 1.0 / r2.sqrt();
            return [x * s, y * s, z * s];
        }
    }
}

/// An unknown distribution name.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownDistribution(pub String);

impl fmt::Display for UnknownDistribution {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "unknown distribution '{}' (expected one of on-sphere, eq-heavy, pol-heavy, in-ball, bord-heavy)",
            self.0
        )
    }
}

impl std::error::Error for UnknownDistribution {}

impl FromStr for Distribution {
    type Err = UnknownDistribution;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Distribution::ALL
            .into_iter()
            .find(|d| d.name() == s || d.paper_name().eq_ignore_ascii_case(s))
            .ok_or_else(|| UnknownDistribution(s.to_string()))
    }
}

impl fmt::Display for Distribution {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The integer lattice `{0, …, k-1}³` in x-major order: the 8 corners extreme, every other point
/// on a face, an edge or inside, many of them coplanar and cocircular — a degenerate family for
/// tests and benchmarks of exactness.
#[must_use]
pub fn lattice(k: u32) -> Vec<Point> {
    let mut v = Vec::with_capacity((k as usize).pow(3));
    for x in 0..k {
        for y in 0..k {
            for z in 0..k {
                v.push([f64::from(x), f64::from(y), f64::from(z)]);
            }
        }
    }
    v
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn names_round_trip() {
        for d in Distribution::ALL {
            assert_eq!(d.name().parse::<Distribution>(), Ok(d));
            assert_eq!(d.paper_name().parse::<Distribution>(), Ok(d));
        }
        assert!("sphere".parse::<Distribution>().is_err());
    }

    #[test]
    fn reproducible_and_in_range() {
        for d in Distribution::ALL {
            let a = d.points(2000, 9);
            assert_eq!(a, d.points(2000, 9));
            assert_ne!(a, d.points(2000, 10));
            for p in &a {
                let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
                if d == Distribution::BordHeavy {
                    // (x, y, x² + y² + z²) of a ball point: z' in [0, 1], x² + y² <= z'
                    assert!((0.0..=1.0).contains(&p[2]) && p[0] * p[0] + p[1] * p[1] <= p[2] + 1e-15, "{d}: {p:?}");
                    continue;
                }
                assert!(r <= 1.0 + 1e-12, "{d}: radius {r}");
                if matches!(d, Distribution::OnSphere | Distribution::EqHeavy | Distribution::PolHeavy) {
                    assert!((r - 1.0).abs() < 1e-12, "{d}: radius {r}");
                }
            }
        }
    }

    #[test]
    fn heavy_distributions_lean_the_right_way() {
        let mean_abs_z = |d: Distribution| d.points(20_000, 3).iter().map(|p| p[2].abs()).sum::<f64>() / 20_000.0;
        let mean_r = |d: Distribution| {
            d.points(20_000, 3).iter().map(|p| (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt()).sum::<f64>() / 20_000.0
        };
        let uniform = mean_abs_z(Distribution::OnSphere);
        assert!((uniform - 0.5).abs() < 0.01);
        // stretched by 100: |z| ~ 1/100 of its share on the sphere, most points near the equator;
        // PolHeavy puts most points within a few degrees of the poles
        assert!(mean_abs_z(Distribution::EqHeavy) < 0.05);
        assert!(mean_abs_z(Distribution::PolHeavy) > 0.95);
        // BordHeavy: z' = r² of a uniform ball point has mean 3/5
        let mean_z = Distribution::BordHeavy.points(20_000, 3).iter().map(|p| p[2]).sum::<f64>() / 20_000.0;
        assert!((mean_z - 0.6).abs() < 0.01, "{mean_z}");
        assert!(mean_r(Distribution::InBall) > 0.7);
    }

    /// The first bits of the generator are a contract (the CLI and WASM print the same points).
    #[test]
    fn generator_is_pinned() {
        let mut r = SplitMix64::new(0);
        assert_eq!(r.next_u64(), 0xe220_a839_7b1d_cdaf);
        assert_eq!(r.next_u64(), 0x6e78_9e6a_a1b9_65f4);
    }
}
