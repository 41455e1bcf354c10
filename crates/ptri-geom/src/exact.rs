//! The exact predicates for every finite double: Shewchuk's adaptive `orient2d`, `orient3d` and
//! `incircle` (the `robust` crate, the ones spade uses) where their arithmetic is exact, and an
//! evaluation in big integers where it is not.
//!
//! Shewchuk's predicates are exact as long as no product underflows or overflows. Every finite
//! double is an integer times `2^-1074`; when all the nonzero coordinates of one call lie in
//! `[2^lo, 2^hi]`, every term of the determinant (and its expansion tails) is a multiple of
//! `2^(d (lo - 52))` for a determinant of degree `d`, and the error bounds of every stage stay
//! normal numbers: the adaptive predicate is exact. The ranges below keep those terms and bounds
//! above `2^-1022` and the largest products below `2^1023`:
//!
//! | predicate | degree | nonzero magnitudes |
//! |---|---:|---|
//! | `orient2d` | 2 | `[2^-400, 2^480]` |
//! | `orient3d` | 3 | `[2^-250, 2^300]` |
//! | `incircle` | 4 | `[2^-170, 2^200]` |
//!
//! A call with a coordinate outside its range (subnormals, 1e-300 beside 1, 1e300) is evaluated
//! in big integers: each coordinate as its exact integer multiple of the smallest power of two
//! among them. That is slow (microseconds) and rare; the range check is a few integer operations.
//!
//! Signs follow `robust`: `orient2d(a, b, c) > 0` when `a, b, c` turn counter-clockwise,
//! `orient3d(a, b, c, d) > 0` when `d` is below the plane of `a, b, c` (counter-clockwise seen from
//! above), `incircle(a, b, c, d) > 0` when `d` is inside the circle of the counter-clockwise
//! `a, b, c`.

use num_bigint::BigInt;

/// Whether every nonzero value of `xs` has its unbiased exponent in `[lo, hi]` (subnormals never).
#[inline(always)]
fn in_range<const N: usize>(xs: [f64; N], lo: i64, hi: i64) -> bool {
    let mut bad = false;
    for x in xs {
        let e = ((x.to_bits() >> 52) & 0x7ff) as i64 - 1023;
        bad |= ((e - lo) as u64 > (hi - lo) as u64) & (x != 0.0);
    }
    !bad
}

#[inline(always)]
fn sign(x: f64) -> i32 {
    (x > 0.0) as i32 - (x < 0.0) as i32
}

/// The sign of `(a - c) × (b - c)`: positive when `a, b, c` turn counter-clockwise. Exact.
#[inline]
#[must_use]
pub fn orient2d(a: &[f64; 2], b: &[f64; 2], c: &[f64; 2]) -> i32 {
    if in_range([a[0], a[1], b[0], b[1], c[0], c[1]], -400, 480) {
        let p = |q: &[f64; 2]| robust::Coord { x: q[0], y: q[1] };
        sign(robust::orient2d(p(a), p(b), p(c)))
    } else {
        big::orient2d(&[&[*a], &[*b], &[*c]])
    }
}

/// The sign of `det[a - d; b - d; c - d]`: positive when `d` is below the plane of `a, b, c`
/// (the side from which they turn clockwise). Exact.
#[inline]
#[must_use]
pub fn orient3d(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3], d: &[f64; 3]) -> i32 {
    if in_range([a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2], d[0], d[1], d[2]], -250, 300) {
        let p = |q: &[f64; 3]| robust::Coord3D { x: q[0], y: q[1], z: q[2] };
        sign(robust::orient3d(p(a), p(b), p(c), p(d)))
    } else {
        big::orient3d(&[&[*a], &[*b], &[*c], &[*d]])
    }
}

/// The sign of the `incircle` determinant: positive when `d` is strictly inside the circle
/// through the counter-clockwise `a, b, c`. Exact.
#[inline]
#[must_use]
pub fn incircle(a: &[f64; 2], b: &[f64; 2], c: &[f64; 2], d: &[f64; 2]) -> i32 {
    if in_range([a[0], a[1], b[0], b[1], c[0], c[1], d[0], d[1]], -170, 200) {
        let p = |q: &[f64; 2]| robust::Coord { x: q[0], y: q[1] };
        sign(robust::incircle(p(a), p(b), p(c), p(d)))
    } else {
        big::incircle(&[&[*a], &[*b], &[*c], &[*d]])
    }
}

/// Whether every nonzero coordinate of `pts` lies where `incircle` (and so `orient2d`, whose range
/// holds it) is exact in doubles: a builder that checks its point set once can then call
/// [`incircle_in_range`] and [`orient2d_in_range`], which skip the per-call check.
#[must_use]
pub fn incircle_range_holds(pts: &[[f64; 2]]) -> bool {
    pts.iter().all(|p| in_range(*p, -170, 200))
}

/// [`incircle`] of points from a set for which [`incircle_range_holds`]: no per-call check.
#[inline]
#[must_use]
pub fn incircle_in_range(a: &[f64; 2], b: &[f64; 2], c: &[f64; 2], d: &[f64; 2]) -> i32 {
    debug_assert!(incircle_range_holds(&[*a, *b, *c, *d]));
    let p = |q: &[f64; 2]| robust::Coord { x: q[0], y: q[1] };
    sign(robust::incircle(p(a), p(b), p(c), p(d)))
}

/// [`orient2d`] of points from a set for which [`incircle_range_holds`]: no per-call check.
#[inline]
#[must_use]
pub fn orient2d_in_range(a: &[f64; 2], b: &[f64; 2], c: &[f64; 2]) -> i32 {
    debug_assert!(incircle_range_holds(&[*a, *b, *c]));
    let p = |q: &[f64; 2]| robust::Coord { x: q[0], y: q[1] };
    sign(robust::orient2d(p(a), p(b), p(c)))
}

/// The big-integer evaluations, public for tests and for checking the fast paths: each point is
/// given as the average of one, two or four points of doubles (a centroid is exact this way).
pub mod big {
    use super::BigInt;

    /// A finite double as `m 2^e` (`m` signed, `e >= -1074`).
    fn parts(x: f64) -> (i64, i32) {
        assert!(x.is_finite(), "exact predicates take finite coordinates, not {x}");
        let bits = x.to_bits();
        let biased = ((bits >> 52) & 0x7ff) as i32;
        let frac = (bits & ((1 << 52) - 1)) as i64;
        let (m, e) = if biased == 0 { (frac, -1074) } else { (frac | (1 << 52), biased - 1075) };
        (if x < 0.0 { -m } else { m }, e)
    }

    /// The points' coordinates as integers, all scaled by one power of two and by 4 (so that an
    /// average of 1, 2 or 4 points is an integer); the signs of the determinants are unchanged.
    fn integers<const D: usize>(pts: &[&[[f64; D]]]) -> Vec<[BigInt; D]> {
        let emin =
            pts.iter().flat_map(|p| p.iter().flatten()).filter(|x| **x != 0.0).map(|&x| parts(x).1).min().unwrap_or(0);
        pts.iter()
            .map(|terms| {
                assert!(matches!(terms.len(), 1 | 2 | 4), "a point is the average of 1, 2 or 4 points");
                let w = 4 / terms.len();
                std::array::from_fn(|k| {
                    terms.iter().fold(BigInt::from(0), |s, t| {
                        let (m, e) = parts(t[k]);
                        s + (BigInt::from(m) << ((e - emin) as usize))
                    }) * w
                })
            })
            .collect()
    }

    fn sign(x: &BigInt) -> i32 {
        match x.sign() {
            num_bigint::Sign::Plus => 1,
            num_bigint::Sign::Minus => -1,
            num_bigint::Sign::NoSign => 0,
        }
    }

    fn det3(r: &[[BigInt; 3]; 3]) -> BigInt {
        &r[0][0] * (&r[1][1] * &r[2][2] - &r[1][2] * &r[2][1]) - &r[0][1] * (&r[1][0] * &r[2][2] - &r[1][2] * &r[2][0])
            + &r[0][2] * (&r[1][0] * &r[2][1] - &r[1][1] * &r[2][0])
    }

    /// [`orient2d`](super::orient2d) of three points, each an average of doubles.
    #[must_use]
    pub fn orient2d(p: &[&[[f64; 2]]; 3]) -> i32 {
        let q = integers(p);
        let d = |i: usize, k: usize| &q[i][k] - &q[2][k];
        sign(&(d(0, 0) * d(1, 1) - d(0, 1) * d(1, 0)))
    }

    /// [`orient3d`](super::orient3d) of four points, each an average of doubles.
    #[must_use]
    pub fn orient3d(p: &[&[[f64; 3]]; 4]) -> i32 {
        let q = integers(p);
        let r: [[BigInt; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|k| &q[i][k] - &q[3][k]));
        sign(&det3(&r))
    }

    /// [`incircle`](super::incircle) of four points, each an average of doubles.
    #[must_use]
    pub fn incircle(p: &[&[[f64; 2]]; 4]) -> i32 {
        let q = integers(p);
        let r: [[BigInt; 3]; 3] = std::array::from_fn(|i| {
            let (x, y) = (&q[i][0] - &q[3][0], &q[i][1] - &q[3][1]);
            let l = &x * &x + &y * &y;
            [x, y, l]
        });
        sign(&det3(&r))
    }
}

#[cfg(test)]
mod test {
    use super::*;

    /// Values at the edges of a fast path's range (`2^lo`, `2^hi` and their neighbours) beside
    /// ordinary ones and zero: many exact degeneracies, and products at the limits the fast path
    /// claims.
    fn edge_values(lo: i32, hi: i32) -> Vec<f64> {
        let up = |x: f64| f64::from_bits(x.to_bits() + 1);
        let (l, h) = (2f64.powi(lo), 2f64.powi(hi));
        let mut v = vec![0.0, 1.0, up(1.0), 3.0, l, up(l), 3.0 * l, h, up(h) * 1.5];
        let neg: Vec<f64> = v.iter().map(|x| -x).collect();
        v.extend(neg);
        v
    }

    fn picker(v: Vec<f64>) -> impl FnMut() -> f64 {
        let mut s = 0x9e37_79b9_7f4a_7c15u64;
        move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            v[(s % v.len() as u64) as usize]
        }
    }

    /// The three public predicates against the big integers on 3000 draws each, the coordinates
    /// drawn from values at or beside 2^`lo` (orient2d, orient3d, incircle in that order); with
    /// `inside`, the draws must lie in orient2d's fast range (the edges of the ranges themselves).
    fn agree_with_big_integers(lo: [i32; 3], inside: bool) {
        let (mut p2, mut p3, mut pc) =
            (picker(edge_values(lo[0], 480)), picker(edge_values(lo[1], 299)), picker(edge_values(lo[2], 199)));
        for _ in 0..3000 {
            let a: [[f64; 2]; 3] = std::array::from_fn(|_| [p2(), p2()]);
            if inside {
                assert!(in_range(a.as_flattened().try_into().unwrap_or([0.0; 6]), -400, 480));
            }
            assert_eq!(orient2d(&a[0], &a[1], &a[2]), big::orient2d(&[&[a[0]], &[a[1]], &[a[2]]]), "{a:?}");
            let b: [[f64; 3]; 4] = std::array::from_fn(|_| [p3(), p3(), p3()]);
            assert_eq!(
                orient3d(&b[0], &b[1], &b[2], &b[3]),
                big::orient3d(&[&[b[0]], &[b[1]], &[b[2]], &[b[3]]]),
                "{b:?}"
            );
            let c: [[f64; 2]; 4] = std::array::from_fn(|_| [pc(), pc()]);
            assert_eq!(
                incircle(&c[0], &c[1], &c[2], &c[3]),
                big::incircle(&[&[c[0]], &[c[1]], &[c[2]], &[c[3]]]),
                "{c:?}"
            );
        }
    }

    #[test]
    fn fast_paths_agree_with_big_integers_at_the_edges_of_their_ranges() {
        agree_with_big_integers([-400, -250, -170], true);
    }

    /// Just outside each fast range the doubles go wrong (a range drawn too wide fails here): the
    /// public predicates still agree with the big integers there.
    #[test]
    fn just_outside_their_ranges_the_predicates_are_still_exact() {
        agree_with_big_integers([-560, -400, -330], false);
    }

    #[test]
    fn the_range_check_sends_subnormals_and_extremes_to_big_integers() {
        assert!(in_range([0.0, 1.0, -2f64.powi(-250), 2f64.powi(300)], -250, 300));
        assert!(!in_range([1.0, 2f64.powi(-251)], -250, 300));
        assert!(!in_range([1.0, -2f64.powi(301)], -250, 300));
        assert!(!in_range([f64::from_bits(1)], -1022, 1023));
        assert!(!in_range([f64::MAX], -250, 300));
    }

    #[test]
    fn signs_follow_robust() {
        assert_eq!(orient2d(&[0.0, 0.0], &[1.0, 0.0], &[0.0, 1.0]), 1);
        assert_eq!(big::orient2d(&[&[[0.0, 0.0]], &[[1.0, 0.0]], &[[0.0, 1.0]]]), 1);
        // d below the counter-clockwise (seen from +z) triangle
        let (a, b, c, d) = ([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.2, 0.2, -1.0]);
        assert_eq!(orient3d(&a, &b, &c, &d), 1);
        assert_eq!(big::orient3d(&[&[a], &[b], &[c], &[d]]), 1);
        assert_eq!(incircle(&[0.0, 0.0], &[1.0, 0.0], &[0.0, 1.0], &[0.4, 0.4]), 1);
        assert_eq!(big::incircle(&[&[[0.0, 0.0]], &[[1.0, 0.0]], &[[0.0, 1.0]], &[[0.4, 0.4]]]), 1);
    }

    #[test]
    fn where_doubles_fail_the_big_integers_decide() {
        // 1e-300 beside 1: the products underflow; the point (t, t) is just off the line y = x
        // through (0, 0) and (1, 1 + 2^-52) on its right side
        let t = 1e-300;
        assert_eq!(orient2d(&[0.0, 0.0], &[1.0, 1.0 + f64::EPSILON], &[t, t]), -1);
        assert_eq!(orient2d(&[0.0, 0.0], &[1.0, 1.0], &[t, t]), 0);
        // 1e300 overflows every product: a huge right triangle and a point just inside its circle
        let h = 1e300;
        assert_eq!(incircle(&[0.0, 0.0], &[h, 0.0], &[0.0, h], &[h, f64::from_bits(h.to_bits() - 1)]), 1);
        assert_eq!(incircle(&[0.0, 0.0], &[h, 0.0], &[0.0, h], &[h, h]), 0);
        assert_eq!(orient3d(&[0.0, 0.0, 0.0], &[h, 0.0, 0.0], &[0.0, h, 0.0], &[t, t, -t]), 1);
        // a centroid, exactly: the average of (0, 0), (1, 0), (0, 1), (1, 1) is (1/2, 1/2), on the
        // line x = y
        let sq = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]];
        assert_eq!(big::orient2d(&[&[[0.0, 0.0]], &[[3.0, 3.0]], &sq]), 0);
        assert_eq!(big::orient2d(&[&[[0.0, 0.0]], &[[3.0, 3.0 + 1e-15]], &sq]), -1);
    }
}
