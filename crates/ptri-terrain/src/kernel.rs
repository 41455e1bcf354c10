//! The terrain's geometric kernel, as the hull has one: the only place with the predicates'
//! arithmetic. Exact `orient2d` and `incircle` (robust's adaptive ones on doubles, and exact
//! integer forms on grid coordinates), each counted with its floating-point operations.

/// Counters of a build.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TinStats {
    /// Exact `orient2d` calls.
    pub orient_tests: u64,
    /// Exact `incircle` calls.
    pub incircle_tests: u64,
    /// Samples visited by scan conversion.
    pub samples_scanned: u64,
    /// Floating-point operations (see [`FLOPS_ORIENT2D`]).
    pub flops: u64,
    /// Dictionary operations on the complex.
    pub dict_ops: u64,
    /// Key comparisons on the complex.
    pub key_comparisons: u64,
    /// Edge flips.
    pub flips: u64,
    /// Steps that inserted a circumcenter ([`Insert::Circumcenter`](crate::Insert::Circumcenter)), not the worst sample.
    pub circumcenters: u64,
}

/// Floating-point operations charged per exact `orient2d`, per `incircle`, and per sample
/// interpolated during scan conversion (documented in docs/experiments.md).
pub const FLOPS_ORIENT2D: u64 = 14;
/// See [`FLOPS_ORIENT2D`].
pub const FLOPS_INCIRCLE: u64 = 48;
/// See [`FLOPS_ORIENT2D`].
pub const FLOPS_SAMPLE: u64 = 10;

#[inline]
fn c(p: (f64, f64)) -> robust::Coord<f64> {
    robust::Coord { x: p.0, y: p.1 }
}

/// `orient2d(a, b, c)`: positive when counter-clockwise, exact in sign. One orientation test.
#[inline]
pub fn orient(a: (f64, f64), b: (f64, f64), p: (f64, f64), st: &mut TinStats) -> f64 {
    st.orient_tests += 1;
    st.flops += FLOPS_ORIENT2D;
    robust::orient2d(c(a), c(b), c(p))
}

/// Positive when `d` is strictly inside the circle through the counter-clockwise `a, b, c`
/// (the sign of `orient3d` of the four points lifted to the paraboloid), exact in sign.
#[inline]
pub fn incircle(a: (f64, f64), b: (f64, f64), p: (f64, f64), d: (f64, f64), st: &mut TinStats) -> f64 {
    st.incircle_tests += 1;
    st.flops += FLOPS_INCIRCLE;
    robust::incircle(c(a), c(b), c(p), c(d))
}

/// `orient2d` on grid coordinates, exactly in integers (a grid with two rows and columns or more
/// has sides below 2^31: the products and their difference fit in `i64`): the sign of
/// [`orient`], counted the same.
#[inline]
pub fn orient_uv(pa: (i64, i64), pb: (i64, i64), pc: (i64, i64), st: &mut TinStats) -> i64 {
    st.orient_tests += 1;
    st.flops += FLOPS_ORIENT2D;
    ((pb.0 - pa.0) * (pc.1 - pa.1) - (pb.1 - pa.1) * (pc.0 - pa.0)).signum()
}

/// `incircle` on grid coordinates of a grid whose sides are below 2^24, exactly: in `i64` when
/// the sides are below 2^14 (every term below 2^58; `i128` is emulated in WASM), else in `i128`
/// (every term below 2^100). The sign of [`incircle`], counted the same; no adaptive slow path for
/// cocircular samples, which are common on grids.
#[inline]
pub fn incircle_uv(a: (i64, i64), b: (i64, i64), p: (i64, i64), d: (i64, i64), side: usize, st: &mut TinStats) -> i32 {
    st.incircle_tests += 1;
    st.flops += FLOPS_INCIRCLE;
    if side < 1 << 14 {
        let rel = |q: (i64, i64)| (q.0 - d.0, q.1 - d.1);
        let (a, b, c) = (rel(a), rel(b), rel(p));
        let lift = |q: (i64, i64)| q.0 * q.0 + q.1 * q.1;
        let det =
            lift(a) * (b.0 * c.1 - b.1 * c.0) - lift(b) * (a.0 * c.1 - a.1 * c.0) + lift(c) * (a.0 * b.1 - a.1 * b.0);
        return det.signum() as i32;
    }
    let rel = |q: (i64, i64)| (i128::from(q.0 - d.0), i128::from(q.1 - d.1));
    let (a, b, c) = (rel(a), rel(b), rel(p));
    let lift = |q: (i128, i128)| q.0 * q.0 + q.1 * q.1;
    let det = lift(a) * (b.0 * c.1 - b.1 * c.0) - lift(b) * (a.0 * c.1 - a.1 * c.0) + lift(c) * (a.0 * b.1 - a.1 * b.0);
    det.signum() as i32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_integer_forms_agree_with_the_adaptive_predicates() {
        let mut st = TinStats::default();
        let mut seed = 7u64;
        let mut r = |m: i64| {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 33) as i64) % m
        };
        for side in [5i64, 1 << 13, 1 << 20] {
            for _ in 0..2000 {
                let q: [(i64, i64); 4] = std::array::from_fn(|_| (r(side), r(side)));
                let f = |p: (i64, i64)| (p.0 as f64, p.1 as f64);
                let o = orient(f(q[0]), f(q[1]), f(q[2]), &mut st);
                assert_eq!(orient_uv(q[0], q[1], q[2], &mut st), o.partial_cmp(&0.0).map_or(0, |x| x as i64));
                let (a, b, c) = if o > 0.0 { (q[0], q[1], q[2]) } else { (q[0], q[2], q[1]) };
                let i = incircle(f(a), f(b), f(c), f(q[3]), &mut st);
                assert_eq!(
                    incircle_uv(a, b, c, q[3], side as usize, &mut st),
                    i.partial_cmp(&0.0).map_or(0, |x| x as i32)
                );
            }
        }
        assert_eq!(st.orient_tests, 2 * 6000);
    }
}
