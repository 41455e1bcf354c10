//! The geometric kernel: exact orientation predicates (Shewchuk's adaptive `orient3d`/`orient2d`
//! from the `robust` crate, the ones spade uses, with the big-integer fallback of
//! [`ptri_geom::exact`] where doubles under- or overflow) and the symbolic perturbation that
//! breaks ties.
//!
//! `orient(a, b, c, d)` is the exact sign of `(d - a) · ((b - a) × (c - a))`: positive when `d` is
//! above the plane of the counter-clockwise triangle `(a, b, c)` (on the side its right-hand normal
//! points to). Every test the hull makes is one of these.
//!
//! ## Counting
//! Each 3D plane-side test counts as one test and [`FLOPS_ORIENT3D`] floating-point operations,
//! the cost of the predicate's filtered fast path (9 subtractions forming the difference vectors,
//! 6 products and 5 sums for the determinant, 8 products and sums for the error bound, 1 product
//! for the bound, 1 comparison = 30 + 2 absolute values: we count 32). The rare exact fallback is
//! not counted separately. A 2D test (tie-breaking only) counts [`FLOPS_ORIENT2D`].

use std::cell::Cell;

/// A point in 3D.
pub type Point = [f64; 3];

/// Floating-point operations charged per `orient3d` call.
pub const FLOPS_ORIENT3D: u64 = 32;
/// Floating-point operations charged per `orient2d` call.
pub const FLOPS_ORIENT2D: u64 = 14;

thread_local! {
    static TESTS: Cell<u64> = const { Cell::new(0) };
    static FLOPS: Cell<u64> = const { Cell::new(0) };
}

/// Plane-side tests and floating-point operations counted on this thread so far.
#[must_use]
pub fn counts() -> (u64, u64) {
    (TESTS.with(Cell::get), FLOPS.with(Cell::get))
}

/// Runs `f`, and gives back its plane-side tests and flops apart: this thread's counts are left
/// as they were (work done for a step committed on another thread, which charges them there).
pub(crate) fn counted_apart<R>(f: impl FnOnce() -> R) -> (R, (u64, u64)) {
    let before = counts();
    let r = f();
    let after = counts();
    TESTS.with(|t| t.set(before.0));
    FLOPS.with(|t| t.set(before.1));
    (r, (after.0 - before.0, after.1 - before.1))
}

/// Adds counts made for this thread on another.
pub(crate) fn add_counts(c: (u64, u64)) {
    charge(c.0, c.1);
}

#[inline(always)]
fn charge(tests: u64, flops: u64) {
    TESTS.with(|c| c.set(c.get() + tests));
    FLOPS.with(|c| c.set(c.get() + flops));
}

/// The exact sign of `(d - a) · ((b - a) × (c - a))`: 1, 0 or -1. One plane-side test.
#[inline]
#[must_use]
pub fn orient(a: &Point, b: &Point, c: &Point, d: &Point) -> i32 {
    charge(1, FLOPS_ORIENT3D);
    // exact's orient3d (robust's sign) is positive when d is *below* (a, b, c) counter-clockwise
    -ptri_geom::exact::orient3d(a, b, c, d)
}

/// The exact sign of the 2D orientation of `(a, b, c)` projected onto axes `(i, j)`:
/// `(b - a)_i (c - a)_j - (b - a)_j (c - a)_i`.
#[inline]
#[must_use]
pub fn orient2(a: &Point, b: &Point, c: &Point, i: usize, j: usize) -> i32 {
    FLOPS.with(|f| f.set(f.get() + FLOPS_ORIENT2D));
    ptri_geom::exact::orient2d(&[a[i], a[j]], &[b[i], b[j]], &[c[i], c[j]])
}

/// The bulldozer's center, strictly inside every version. Usually a double point inside the first
/// tetrahedron (`toward` is `None`). A sliver tetrahedron can hold no double point at all; then
/// the center is the symbolic point `a + γ(b - a) + γ²(c - a) + γ³(d - a)` of its vertices
/// (barycentric weights `1 - γ - γ² - γ³, γ, γ², γ³`, all positive for an infinitesimal `γ`):
/// `at = a`, `toward = [b, c, d]`. Every predicate the center enters is affine in it, so its sign
/// is the first nonzero one of the predicate at `a`, `b`, `c`, `d` (γ is the largest of the
/// infinitesimals, the light's ε and the pushed point's δ come after it): exact, in doubles.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Center {
    /// The center, or the vertex `a` it is infinitesimally close to.
    pub at: Point,
    /// The other three vertices of a sliver first tetrahedron (see above).
    pub toward: Option<[Point; 3]>,
}

impl Center {
    /// A double point as the center.
    #[must_use]
    pub fn point(at: Point) -> Center {
        Center { at, toward: None }
    }

    /// The first nonzero of `f` at the points the center is made of.
    #[inline(always)]
    fn first_nonzero(&self, f: impl Fn(&Point) -> i32) -> i32 {
        let o = f(&self.at);
        match &self.toward {
            Some(t) if o == 0 => t.iter().map(f).find(|&o| o != 0).unwrap_or(0),
            _ => o,
        }
    }

    /// `orient(c, u, v, q)` with `c` the center: exact.
    #[inline]
    #[must_use]
    pub fn orient(&self, u: &Point, v: &Point, q: &Point) -> i32 {
        self.first_nonzero(|c| orient(c, u, v, q))
    }

    /// `orient(a, b, c, center)`: which side of the plane of `(a, b, c)` the center is on.
    #[inline]
    #[must_use]
    pub fn side_of(&self, a: &Point, b: &Point, c: &Point) -> i32 {
        // moving the last row of the determinant to the top is three transpositions
        -self.orient(a, b, c)
    }

    /// [`orient2`] of `(c, u, v)` on axes `(i, j)` with `c` the center.
    #[inline]
    fn orient2(&self, u: &Point, v: &Point, i: usize, j: usize) -> i32 {
        self.first_nonzero(|c| orient2(c, u, v, i, j))
    }

    /// The sign of `w_k - c_k`.
    #[inline]
    fn below(&self, w: &Point, k: usize) -> i32 {
        self.first_nonzero(|c| w[k].partial_cmp(&c[k]).map_or(0, |o| o as i32))
    }

    /// The center scaled by `2^k` (see [`scale_exponent`]).
    #[must_use]
    pub fn scaled(&self, k: i32) -> Center {
        Center { at: scale_point(&self.at, k), toward: self.toward.map(|t| t.map(|p| scale_point(&p, k))) }
    }

    /// A double point for display: the center, or the sliver's centroid rounded (on or near it).
    #[must_use]
    pub fn approx(&self) -> Point {
        match &self.toward {
            None => self.at,
            Some([b, c, d]) => std::array::from_fn(|k| ((self.at[k] + b[k]) + (c[k] + d[k])) / 4.0),
        }
    }
}

/// The exact signs of the components of `(u - c) × (v - c)`, first non-zero one first: the
/// direction in which `orient(c, u, v, x + t e_k)` grows with `t`. `0` only if `c, u, v` are
/// collinear.
#[inline]
fn normal_sign(c: &Center, u: &Point, v: &Point) -> i32 {
    // ((u-c) × (v-c))_x is the orientation of (c, u, v) on axes (y, z), and so on.
    for (i, j) in [(1, 2), (2, 0), (0, 1)] {
        let s = c.orient2(u, v, i, j);
        if s != 0 {
            return s;
        }
    }
    0
}

/// `orient(c, u, v, x)` with `x` perturbed symbolically to `x + ε e_x + ε² e_y + ε³ e_z`: never 0
/// unless `c, u, v` are collinear. Used for the DAG arcs (`x` = the light source).
#[inline]
#[must_use]
pub fn orient_perturbed(c: &Center, u: &Point, v: &Point, x: &Point) -> i32 {
    let o = c.orient(u, v, x);
    if o != 0 { o } else { normal_sign(c, u, v) }
}

/// The side of the plane `(c, p, w)` that `q` is on, with the light source `p` perturbed as in
/// [`orient_perturbed`] and `q` perturbed the same way at a smaller scale (`δ ≪ ε³`). Never 0
/// when `w ≠ c`. Consistent: the same inputs always give the same side.
#[must_use]
pub fn push_side(c: &Center, p: &Point, w: &Point, q: &Point) -> i32 {
    let o = c.orient(p, w, q);
    if o != 0 {
        return o;
    }
    // d/dp orient(c, p, w, q) = (w - c) × (q - c)
    let s = normal_sign(c, w, q);
    if s != 0 {
        return s;
    }
    // q - c is parallel to W = w - c. Remaining terms in order of magnitude (δ ≪ ε³): the
    // q-terms δ^j P_j with P = (p - c) × W, interleaved with the mixed terms ε^i δ^j of
    // coefficient e_j · (e_i × W): δ P_x, ε²δ W_z, ε³δ (-W_y), δ² P_y, ε³δ² W_x, ...
    let wd = |k: usize| c.below(w, k);
    let px = c.orient2(p, w, 1, 2);
    if px != 0 {
        return px;
    }
    if wd(2) != 0 {
        return wd(2);
    }
    if wd(1) != 0 {
        return -wd(1);
    }
    let py = c.orient2(p, w, 2, 0);
    if py != 0 {
        return py;
    }
    wd(0)
}

/// Counts `n` plane-side tests made by a filtered test that did not call [`orient`] (the counts
/// stay those of the exact test, so the paper's experiment counts the same tests).
#[inline]
pub(crate) fn charge_tests(n: u64) {
    charge(n, n * FLOPS_ORIENT3D);
}

/// The static error bound of a plane test, relative to its permanent: Shewchuk's bound for the
/// filtered `orient3d` is `(7 + 56ε)ε` with `ε = 2⁻⁵³`; we use `8ε`, above it.
const PLANE_ERR: f64 = 4.0 * f64::EPSILON;
/// Below this bound the products may have lost bits to underflow: always ask the exact test.
const PLANE_TINY: f64 = 1e-250;

/// The power of two, as an exponent `k`, that puts the largest coordinate magnitude of `pts` in
/// `[1, 2)` when it is outside `[2^-100, 2^100]`, else 0 (no scaling: the usual case), and never
/// so far down that the smallest nonzero magnitude would go subnormal: scaling by `2^k` is then
/// exact, and exact predicates are invariant under it, so a hull of the scaled points is the hull
/// of the points. Scaling keeps the predicates of sets at 2^±500, 2^±1000 or subnormal on their
/// fast path; sets spanning more than that (1e-300 beside 1e300) are exact too, through the
/// big-integer fallback of [`ptri_geom::exact`].
#[must_use]
pub fn scale_exponent(pts: &[Point]) -> i32 {
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for x in pts.iter().flatten() {
        let a = x.abs();
        if a > 0.0 && a < lo {
            lo = a;
        }
        hi = hi.max(a);
    }
    ptri_geom::pow2::exact_exponent_to_fit(lo, hi, 100)
}

/// `x * 2^k`, exactly when the result is normal.
pub use ptri_geom::pow2::scale;

/// A point scaled by `2^k` (see [`scale_exponent`]).
#[inline]
#[must_use]
pub fn scale_point(p: &Point, k: i32) -> Point {
    [scale(p[0], k), scale(p[1], k), scale(p[2], k)]
}

/// The extent of a point set for [`Plane::new`]: per axis, an upper bound on `|q - a|` as
/// computed in floating point for any two points `q`, `a` of the set (and of its bounding box):
/// `hi - lo` rounded, which rounding's monotonicity puts above every computed difference, with
/// a margin.
#[must_use]
pub fn extent<'a>(pts: impl IntoIterator<Item = &'a Point>) -> Point {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in pts {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    std::array::from_fn(|k| if hi[k] >= lo[k] { (hi[k] - lo[k]) * (1.0 + 4.0 * f64::EPSILON) } else { 0.0 })
}

/// The plane of a triangle `(a, b, c)`, kept to test many points against it: the normal
/// `(b - a) × (c - a)` and a static error bound, each computed once in floating point.
/// [`side`](Plane::side) is a dot product and a comparison; it answers only when the sign is
/// certain and leaves the rest to the exact, perturbed predicates.
///
/// The bound is that of the filtered stage of Shewchuk's `orient3d` (with the difference
/// vectors taken from `a`), `8ε Σ_k |q_k - a_k| perm_k` with `perm` the permanent of the normal,
/// made static by putting the point set's [`extent`] in place of `|q_k - a_k|`: larger, so still
/// sound for every `q` of the set, and one comparison instead of seven flops per test. Tests check
/// every answer against exact `orient` (`filter_check`).
#[derive(Copy, Clone, Debug)]
pub struct Plane {
    a: Point,
    n: Point,
    bound: f64,
    #[cfg(test)]
    pts: [Point; 3],
}

impl Plane {
    /// A placeholder that answers nothing (never tested).
    pub const ZERO: Plane = Plane {
        a: [0.0; 3],
        n: [0.0; 3],
        bound: f64::INFINITY,
        #[cfg(test)]
        pts: [[0.0; 3]; 3],
    };

    /// The plane of `(a, b, c)`, for testing points `q` with `|q_k - a_k| <= ext_k` (see [`extent`]).
    #[inline]
    #[must_use]
    pub fn new(a: &Point, b: &Point, c: &Point, ext: &Point) -> Plane {
        let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        let (yz, zy) = (u[1] * v[2], u[2] * v[1]);
        let (zx, xz) = (u[2] * v[0], u[0] * v[2]);
        let (xy, yx) = (u[0] * v[1], u[1] * v[0]);
        let perm = [yz.abs() + zy.abs(), zx.abs() + xz.abs(), xy.abs() + yx.abs()];
        let bound = PLANE_ERR * (ext[0] * perm[0] + ext[1] * perm[1] + ext[2] * perm[2]);
        Plane {
            a: *a,
            n: [yz - zy, zx - xz, xy - yx],
            // below `PLANE_TINY` the products may have lost bits to underflow: ask the exact test
            bound: if bound > PLANE_TINY { bound } else { f64::INFINITY },
            #[cfg(test)]
            pts: [*a, *b, *c],
        }
    }

    /// `(q - a) · n` in floating point: the height of `q` above the plane times `|n|` (for
    /// choosing a point, never for a decision that must be exact).
    #[inline]
    #[must_use]
    pub fn height(&self, q: &Point) -> f64 {
        (q[0] - self.a[0]) * self.n[0] + (q[1] - self.a[1]) * self.n[1] + (q[2] - self.a[2]) * self.n[2]
    }

    /// The sign of `orient(a, b, c, q)` when the floating-point value is certain, else `None`.
    #[inline]
    #[must_use]
    pub fn side(&self, q: &Point) -> Option<i32> {
        let det = self.height(q);
        let r = if det > self.bound {
            Some(1)
        } else if det < -self.bound {
            Some(-1)
        } else {
            None
        };
        #[cfg(test)]
        if let Some(s) = r {
            filter_check::record(&self.pts, q, s);
        }
        r
    }

    /// The sign of `orient(a, b, c, q)` through the filter for one point, when certain.
    #[inline]
    #[must_use]
    pub fn side_once(a: &Point, b: &Point, c: &Point, q: &Point) -> Option<i32> {
        Plane::new(a, b, c, &[(q[0] - a[0]).abs(), (q[1] - a[1]).abs(), (q[2] - a[2]).abs()]).side(q)
    }
}

/// `orient(a, b, c, d)` through the filter: the floating-point sign where certain, the exact
/// predicate otherwise. Counted as one test either way.
#[inline]
#[must_use]
pub fn orient_filtered(a: &Point, b: &Point, c: &Point, d: &Point) -> i32 {
    match Plane::side_once(a, b, c, d) {
        Some(s) => {
            charge_tests(1);
            s
        }
        None => orient(a, b, c, d),
    }
}

/// [`orient_perturbed`] through the filter.
#[inline]
#[must_use]
pub fn orient_perturbed_filtered(c: &Center, u: &Point, v: &Point, x: &Point) -> i32 {
    // a nonzero sign at `c.at` is the center's sign (see [`Center`])
    let o = orient_filtered(&c.at, u, v, x);
    let o = if o == 0 && c.toward.is_some() { c.orient(u, v, x) } else { o };
    if o != 0 { o } else { normal_sign(c, u, v) }
}

/// [`push_side`] with the plane `(c.at, p, w)` given (its nonzero signs are the center's): the filter first, the exact perturbed test
/// only where the filter cannot tell. Tests the filter answers are added to `filtered` (the
/// caller charges them with [`charge_tests`] in one go); the exact ones count themselves.
#[inline]
#[must_use]
pub fn push_side_plane(plane: &Plane, c: &Center, p: &Point, w: &Point, q: &Point, filtered: &mut u64) -> i32 {
    match plane.side(q) {
        Some(s) => {
            *filtered += 1;
            s
        }
        None => push_side(c, p, w, q),
    }
}

/// In tests every answer of the filter is checked against the exact predicate, on every call.
#[cfg(test)]
pub(crate) mod filter_check {
    use std::cell::Cell;
    thread_local! {
        static CHECKED: Cell<u64> = const { Cell::new(0) };
    }
    /// Filter answers checked on this thread so far.
    pub fn checked() -> u64 {
        CHECKED.with(Cell::get)
    }
    pub fn record(pts: &[super::Point; 3], q: &super::Point, s: i32) {
        let exact = -ptri_geom::exact::orient3d(&pts[0], &pts[1], &pts[2], q);
        assert_eq!(exact, s, "the plane filter said {s} for {q:?} against {pts:?}; the exact sign is {exact}");
        CHECKED.with(|c| c.set(c.get() + 1));
    }
}

/// How a step decides a plane side: [`Filtered`] (a static floating-point filter, the exact
/// predicate only where it cannot tell) or [`Exact`] (the exact predicate on every test, as the
/// paper counts them). Both give the same signs and count the same tests; the step is written
/// once over this trait (as geo's `Kernel`), and each [`FaceStore`](crate::FaceStore) names its
/// kernel.
pub trait Kernel: Send + Sync + 'static {
    /// A plane many points are tested against, made once.
    type Plane: Copy;
    /// The plane of `(a, b, c)` for points within `ext` of `a` (see [`extent`]).
    fn plane(a: &Point, b: &Point, c: &Point, ext: &Point) -> Self::Plane;
    /// A plane never tested (a placeholder).
    const NO_PLANE: Self::Plane;
    /// The sign of `orient(a, b, c, q)` when the kernel can tell without the exact predicate.
    fn side(plane: &Self::Plane, q: &Point) -> Option<i32>;
    /// [`side`](Self::side) for one point and a plane made for it alone.
    fn side_once(a: &Point, b: &Point, c: &Point, q: &Point) -> Option<i32>;
    /// [`orient_perturbed`] (the DAG's arcs).
    fn orient_perturbed(c: &Center, u: &Point, v: &Point, x: &Point) -> i32;
    /// Whether its signs are the geometry's (true but for the replay of a compact file, whose
    /// signs a changed file could make up: there each step checks the shape it is about to
    /// change, so that no sign can make the surface other than a sphere).
    const GEOMETRIC: bool = true;
    /// Told the sign an exact test gave where [`side`](Self::side) could not tell (the
    /// recording kernel of a compact history file keeps it; the others ignore it).
    #[inline(always)]
    fn note(_sign: i32) {}
}

/// The filtered kernel: [`Plane`]'s static filter, then the exact predicates.
#[derive(Copy, Clone, Debug, Default)]
pub struct Filtered;

/// The exact kernel: every test by the exact predicates (no filter).
#[derive(Copy, Clone, Debug, Default)]
pub struct Exact;

impl Kernel for Filtered {
    type Plane = Plane;
    const NO_PLANE: Plane = Plane::ZERO;
    #[inline(always)]
    fn plane(a: &Point, b: &Point, c: &Point, ext: &Point) -> Plane {
        Plane::new(a, b, c, ext)
    }
    #[inline(always)]
    fn side(plane: &Plane, q: &Point) -> Option<i32> {
        plane.side(q)
    }
    #[inline(always)]
    fn side_once(a: &Point, b: &Point, c: &Point, q: &Point) -> Option<i32> {
        Plane::side_once(a, b, c, q)
    }
    #[inline(always)]
    fn orient_perturbed(c: &Center, u: &Point, v: &Point, x: &Point) -> i32 {
        orient_perturbed_filtered(c, u, v, x)
    }
}

impl Kernel for Exact {
    type Plane = ();
    const NO_PLANE: () = ();
    #[inline(always)]
    fn plane(_: &Point, _: &Point, _: &Point, _: &Point) {}
    #[inline(always)]
    fn side((): &(), _: &Point) -> Option<i32> {
        None
    }
    #[inline(always)]
    fn side_once(_: &Point, _: &Point, _: &Point, _: &Point) -> Option<i32> {
        None
    }
    #[inline(always)]
    fn orient_perturbed(c: &Center, u: &Point, v: &Point, x: &Point) -> i32 {
        orient_perturbed(c, u, v, x)
    }
}

/// [`push_side`] through kernel `K` (see [`push_side_plane`]).
#[inline(always)]
pub(crate) fn push_side_with<K: Kernel>(
    plane: &K::Plane,
    c: &Center,
    p: &Point,
    w: &Point,
    q: &Point,
    filtered: &mut u64,
) -> i32 {
    match K::side(plane, q) {
        Some(s) => {
            *filtered += 1;
            s
        }
        None => {
            let s = push_side(c, p, w, q);
            K::note(s);
            s
        }
    }
}
