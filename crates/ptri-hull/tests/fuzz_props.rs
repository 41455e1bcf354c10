//! Property-based fuzzing of the hull over arbitrary, often degenerate, coordinates (the cargo-fuzz
//! target in `fuzz/` runs the same check on raw bytes).

use proptest::prelude::*;
#[path = "../../shared/proptest_seed.rs"]
mod proptest_seed;
use ptri_hull::verify::{check_brute, check_snapshot};
use ptri_hull::{BuildOptions, Degenerate, Hull, Point, Retention, build, kernel};

fn coord() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => (-3i32..=3).prop_map(f64::from),
        2 => (-3i32..=3).prop_map(|x| f64::from(x) * 0.5),
        1 => -1e3f64..1e3,
        1 => prop_oneof![Just(1e-9), Just(-1e-9), Just(1e9), Just(0.1), Just(1.0 / 3.0)],
    ]
}

fn points() -> impl Strategy<Value = Vec<Point>> {
    prop::collection::vec([coord(), coord(), coord()], 0..40).prop_flat_map(|v| {
        let n = v.len();
        // duplicate some of them
        (Just(v), prop::collection::vec(0..n.max(1), 0..8)).prop_map(|(mut v, d)| {
            for i in d {
                if let Some(&p) = v.get(i) {
                    v.push(p);
                }
            }
            v
        })
    })
}

proptest! {
    #![proptest_config(proptest_seed::seeded(300))]
    #[test]
    fn any_points_give_an_exact_hull(pts in points(), seed in 0u64..4) {
        match build(pts.clone(), &BuildOptions { seed, retention: Retention::every(3).unwrap(), ..BuildOptions::default() }).unwrap() {
            Hull::Polytope(h) => {
                for k in 0..h.len() {
                    let s = h.snapshot(k).unwrap();
                    check_snapshot(&s).map_err(|e| TestCaseError::fail(format!("step {k}: {e}")))?;
                }
                check_brute(&h.last()).map_err(|e| TestCaseError::fail(e.to_string()))?;
            }
            Hull::Degenerate(Degenerate::Polygon { vertices, axes }) => {
                // every point in the polygon's plane, every point inside or on it
                let [i, j] = axes;
                let n = vertices.len();
                prop_assert!(n >= 3);
                // really planar: every point on the plane of three of its vertices (no three of
                // them collinear), exactly; and every vertex a corner (a strict left turn)
                let (a, b, c) = (&pts[vertices[0] as usize], &pts[vertices[1] as usize], &pts[vertices[2] as usize]);
                for q in &pts {
                    prop_assert_eq!(kernel::orient(a, b, c, q), 0, "a point off the polygon's plane: the input is 3D");
                }
                for e in 0..n {
                    let (p0, p1, p2) = (&pts[vertices[e] as usize], &pts[vertices[(e + 1) % n] as usize], &pts[vertices[(e + 2) % n] as usize]);
                    prop_assert!(kernel::orient2(p0, p1, p2, i, j) > 0, "polygon vertex {} is not a corner", vertices[(e + 1) % n]);
                }
                for q in &pts {
                    for e in 0..n {
                        let (a, b) = (&pts[vertices[e] as usize], &pts[vertices[(e + 1) % n] as usize]);
                        prop_assert!(kernel::orient2(a, b, q, i, j) >= 0, "point outside the polygon");
                    }
                }
            }
            Hull::Degenerate(Degenerate::Segment([a, b])) => {
                let (a, b) = (pts[a as usize], pts[b as usize]);
                prop_assert!(a != b);
                // every point on the line through a and b (collinear in all three coordinate
                // projections, exactly) and between them (coordinate by coordinate)
                for q in &pts {
                    for (i, j) in [(0, 1), (1, 2), (2, 0)] {
                        prop_assert_eq!(kernel::orient2(&a, &b, q, i, j), 0, "a point off the segment's line: {:?}", q);
                    }
                    for k in 0..3 {
                        prop_assert!(q[k] >= a[k].min(b[k]) && q[k] <= a[k].max(b[k]), "a point beyond the segment's ends: {:?}", q);
                    }
                }
            }
            Hull::Degenerate(Degenerate::Point(i)) => prop_assert!(pts.iter().all(|p| *p == pts[i as usize])),
            Hull::Degenerate(Degenerate::Empty) => prop_assert!(pts.is_empty()),
        }
    }
}

/// A coordinate anywhere in the doubles: zero, subnormals, 1e-300, ordinary, 1e300, ±MAX and
/// last-bit neighbours of each.
fn wide_coord() -> impl Strategy<Value = f64> {
    let base = prop_oneof![
        Just(0.0),
        Just(f64::from_bits(1)),
        Just(f64::MIN_POSITIVE),
        Just(1e-300),
        Just(1e-200),
        Just(1e-30),
        Just(0.5),
        Just(1.0),
        Just(3.0),
        Just(1e30),
        Just(1e200),
        Just(1e300),
        Just(f64::MAX),
        (-1e3f64..1e3),
        (-1074i32..1023).prop_map(|e| 2f64.powi(e.max(-1022)) * if e < -1022 { 2f64.powi(e + 1022) } else { 1.0 }),
    ];
    (base, -1i64..=1, any::<bool>()).prop_map(|(x, step, neg)| {
        let y = if x == 0.0 || x == f64::MAX { x } else { f64::from_bits((x.to_bits() as i64 + step) as u64) };
        if neg { -y } else { y }
    })
}

proptest! {
    #![proptest_config(proptest_seed::seeded(200))]
    /// Point sets mixing every magnitude (1e-300 beside 1e300, subnormals, ±MAX): an exact hull,
    /// every kept version checked, and the brute-force check of the last.
    #[test]
    fn coordinates_across_the_whole_exponent_range_give_an_exact_hull(
        pts in prop::collection::vec([wide_coord(), wide_coord(), wide_coord()], 4..24),
        seed in 0u64..4,
    ) {
        if let Hull::Polytope(h) = build(pts.clone(), &BuildOptions { seed, ..BuildOptions::default() }).unwrap() {
            for k in 0..h.len() {
                check_snapshot(&h.snapshot(k).unwrap()).map_err(|e| TestCaseError::fail(format!("step {k}: {e}")))?;
            }
            check_brute(&h.last()).map_err(|e| TestCaseError::fail(e.to_string()))?;
        }
    }

    /// Slivers: a near-segment `a, b` with a point a last bit off its line, and a far point; the
    /// first tetrahedron then often holds no double point, and the symbolic center is used.
    #[test]
    fn sliver_tetrahedra_give_their_four_faces(
        a in [-10.0f64..10.0, -10.0f64..10.0, -10.0f64..10.0],
        b in [-10.0f64..10.0, -10.0f64..10.0, -10.0f64..10.0],
        t in 0.05f64..0.95,
        nudge in [-2i64..=2, -2i64..=2, -2i64..=2],
        far in [-1e3f64..1e3, -1e3f64..1e3, -1e3f64..1e3],
        extra in prop::collection::vec(0.0f64..1.0, 0..4),
    ) {
        let mid: Point = std::array::from_fn(|k| f64::from_bits(((a[k] + t * (b[k] - a[k])).to_bits() as i64 + nudge[k]) as u64));
        let mut pts = vec![a, mid, far, b];
        // more points along the sliver's long edge: still one thin polytope
        pts.extend(extra.iter().map(|&s| -> Point { std::array::from_fn(|k| a[k] + s * (far[k] - a[k])) }));
        if let Hull::Polytope(h) = build(pts.clone(), &BuildOptions::default()).unwrap() {
            for k in 0..h.len() {
                check_snapshot(&h.snapshot(k).unwrap()).map_err(|e| TestCaseError::fail(format!("step {k}: {e}")))?;
            }
            check_brute(&h.last()).map_err(|e| TestCaseError::fail(e.to_string()))?;
            SYMBOLIC.with(|c| c.set(c.get() + u32::from(h.last().internal_center().toward.is_some())));
        }
    }
}

thread_local! {
    static SYMBOLIC: std::cell::Cell<u32> = const { std::cell::Cell::new(0) };
}

/// The sliver: no double point strictly inside its tetrahedron; four faces, exactly.
#[test]
fn the_sliver_without_a_double_interior_point_gives_four_faces() {
    let pts: Vec<Point> =
        vec![[0.0, 1.0, 1.0], [0.0, 0.3333333333333333, 0.0], [890.51, -2.0, -812.17], [0.0, -1.0, -2.0]];
    let Hull::Polytope(h) = build(pts.clone(), &BuildOptions::default()).unwrap() else { panic!("a tetrahedron") };
    assert!(h.last().internal_center().toward.is_some(), "this sliver needs the symbolic center");
    assert_eq!(h.last().faces().len(), 4);
    check_snapshot(&h.last()).unwrap();
    check_brute(&h.last()).unwrap();
    // the reference engine on the paper's complex: the same
    let Ok(ptri_hull::reference::Hull::Polytope(r)) =
        ptri_hull::reference::build::<ptri_complex::backend::Trie>(pts, &BuildOptions::default())
    else {
        panic!("a tetrahedron")
    };
    assert!(r.last().internal_center().toward.is_some());
    check_snapshot(&r.last()).unwrap();
    check_brute(&r.last()).unwrap();
    // and the slivers of the property test reach the symbolic center too
    sliver_tetrahedra_give_their_four_faces();
    assert!(SYMBOLIC.with(std::cell::Cell::get) > 0, "no random sliver needed the symbolic center");
}
