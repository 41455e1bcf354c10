//! Property-based fuzzing of the hull over arbitrary, often degenerate, coordinates (the cargo-fuzz
//! target in `fuzz/` runs the same check on raw bytes).

use proptest::prelude::*;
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
    #![proptest_config(ProptestConfig::with_cases(300))]
    #[test]
    fn any_points_give_an_exact_hull(pts in points(), seed in 0u64..4) {
        match build(pts.clone(), &BuildOptions { seed, retention: Retention::Every(3), ..BuildOptions::default() }).unwrap() {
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
                for q in &pts {
                    for e in 0..n {
                        let (a, b) = (&pts[vertices[e] as usize], &pts[vertices[(e + 1) % n] as usize]);
                        prop_assert!(kernel::orient2(a, b, q, i, j) >= 0, "point outside the polygon");
                    }
                }
            }
            Hull::Degenerate(Degenerate::Segment([a, b])) => {
                prop_assert!(pts[a as usize] != pts[b as usize]);
            }
            Hull::Degenerate(Degenerate::Point(i)) => prop_assert!(pts.iter().all(|p| *p == pts[i as usize])),
            Hull::Degenerate(Degenerate::Empty) => prop_assert!(pts.is_empty()),
        }
    }
}
