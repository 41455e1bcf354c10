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
                check_brute(&h.last()).map_err(TestCaseError::fail)?;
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
