//! The Delaunay history: every version exact, duplicates, degenerate sets, errors, forks, retention.

use super::*;
#[path = "../../shared/proptest_seed.rs"]
mod proptest_seed;

fn planar(pts: &[Point], r: Retention) -> Delaunay {
    match build(pts.to_vec(), r).unwrap() {
        Built::Planar(d) => d,
        Built::Degenerate(d) => panic!("degenerate: {d:?}"),
    }
}

/// Every circumcircle empty, by brute force (small sets).
fn empty_circles(pts: &[Point], tris: &[[u32; 3]]) {
    let mut n = 0;
    for t in tris {
        let (a, b, c) = (&pts[t[0] as usize], &pts[t[1] as usize], &pts[t[2] as usize]);
        for (i, p) in pts.iter().enumerate() {
            assert!(!in_circle(a, b, c, p, &mut n), "point {i} is inside the circle of {t:?}");
        }
    }
}

#[test]
fn every_family_every_version_is_delaunay() {
    for f in Family::ALL {
        let pts = f.points(300, 3);
        let d = planar(&pts, Retention::FULL);
        for k in 0..d.len() {
            let s = d.snapshot(k).unwrap();
            let tris = s.triangles();
            let verts = s.vertices();
            let sub: Vec<Point> = verts.iter().map(|&v| pts[v as usize]).collect();
            // renumbered to the version's own vertices
            let idx = |v: u32| verts.binary_search(&v).unwrap() as u32;
            let local: Vec<[u32; 3]> = tris.iter().map(|t| t.map(idx)).collect();
            verify(&sub, &local).unwrap_or_else(|e| panic!("{f:?} version {k}: {e}"));
            if k % 37 == 0 || k + 1 == d.len() {
                empty_circles(&sub, &local);
            }
            assert_eq!(s.triangle_count(), tris.len());
        }
        let last = d.last();
        verify(&pts, &last.triangles()).unwrap_or_else(|e| panic!("{f:?}: {e}"));
        // hull: a cycle over the boundary vertices, counter-clockwise
        let h = last.hull();
        assert!(h.len() >= 3);
        let mut n = 0;
        for k in 0..h.len() {
            let (a, b, c) = (h[k], h[(k + 1) % h.len()], h[(k + 2) % h.len()]);
            assert!(orient(&pts[a as usize], &pts[b as usize], &pts[c as usize], &mut n) >= 0);
        }
    }
}

#[test]
fn duplicates_are_skipped_and_named() {
    let pts = vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 0.0], [0.5, 0.5], [-0.0, 0.0]];
    let d = planar(&pts, Retention::FULL);
    assert_eq!(d.len(), 2, "three points, then one more distinct");
    // which of two equal points goes in first is the insertion order's choice
    let mut dups: Vec<(u32, u32)> = d.duplicates().iter().map(|&(a, b)| (a.min(b), a.max(b))).collect();
    dups.sort_unstable();
    assert_eq!(dups, vec![(0, 5), (1, 3)]);
    verify(&pts, &d.last().triangles()).unwrap();
}

#[test]
fn collinear_and_equal_sets_are_degenerate() {
    let line: Vec<Point> = (0..10).map(|i| [f64::from(i), 2.0 * f64::from(i)]).rev().collect();
    match build(line, Retention::FULL).unwrap() {
        Built::Degenerate(d) => {
            assert_eq!(d.dim, 1);
            assert_eq!(d.vertices, (0..10).rev().collect::<Vec<u32>>());
        }
        Built::Planar(_) => panic!("a line has no triangle"),
    }
    match build(vec![[1.0, 1.0]; 5], Retention::FULL).unwrap() {
        Built::Degenerate(d) => assert_eq!((d.dim, d.vertices.len()), (0, 1)),
        Built::Planar(_) => panic!(),
    }
    assert!(matches!(build(Vec::new(), Retention::FULL).unwrap(), Built::Degenerate(Degenerate { dim: 0, .. })));
}

#[test]
fn bad_input_is_an_error_naming_it() {
    let e = build(vec![[0.0, 0.0], [1.0, f64::NAN]], Retention::FULL).err().unwrap();
    assert_eq!(e, DelaunayError::NonFinite { index: 1, axis: 1 });
}

/// Every finite coordinate is accepted and triangulated exactly, however wide the set: the
/// incircle products that underflow or overflow in doubles are decided in big integers.
#[test]
fn every_finite_coordinate_is_triangulated_exactly() {
    let t = 3.4211388289180104e-49; // about 2^-161: beside 1, incircle's products underflow
    let sets: Vec<Vec<Point>> = vec![
        vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [t, t]],
        vec![[1e-300, 0.0], [1e100, 1.0], [0.0, 1.0]],
        vec![[1e-300, 1e-300], [1e300, 0.0], [0.0, 1e300], [-1e300, -1e300], [1e-300, -1e-300], [0.0, 0.0], [1.0, 1.0]],
        vec![
            [f64::MAX, 0.0],
            [0.0, f64::MAX],
            [-f64::MAX, -f64::MAX],
            [f64::from_bits(1), 0.0],
            [0.0, f64::from_bits(1)],
        ],
        // cocircular at 1e300 (a square) with a point just off its circle, and subnormals
        vec![[1e300, 0.0], [0.0, 1e300], [-1e300, 0.0], [0.0, -1e300], [5e-324, 5e-324], [-1e-310, 2e-310]],
    ];
    for pts in sets {
        let d = planar(&pts, Retention::FULL);
        verify(&pts[..], &d.last().triangles()).unwrap_or_else(|e| panic!("{pts:?}: {e}"));
        let used: std::collections::BTreeSet<u32> = d.last().triangles().iter().flatten().copied().collect();
        let dup: std::collections::BTreeSet<u32> = d.duplicates().iter().map(|&(a, _)| a).collect();
        assert_eq!(used.len() + dup.len(), pts.len(), "{pts:?}: every distinct point a vertex");
    }
}

#[test]
fn the_verifier_rejects_what_is_not_delaunay() {
    // a square split along the wrong diagonal of a non-cocircular quad
    let pts = vec![[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.2]];
    assert!(verify(&pts, &[[0, 1, 3], [1, 2, 3]]).is_ok() || verify(&pts, &[[0, 1, 2], [0, 2, 3]]).is_ok());
    let both = [verify(&pts, &[[0, 1, 3], [1, 2, 3]]), verify(&pts, &[[0, 1, 2], [0, 2, 3]])];
    assert_eq!(both.iter().filter(|r| r.is_err()).count(), 1, "{both:?}");
    // the wrong diagonal: the invariant it breaks, by name
    assert!(both.iter().any(|r| matches!(r, Err(Violation::NotLocallyDelaunay { .. }))), "{both:?}");
    assert_eq!(verify(&pts, &[[0, 3, 1], [1, 3, 2]]), Err(Violation::NotCounterClockwise([0, 3, 1])));
    assert_eq!(verify(&pts, &[[0, 1, 2]]), Err(Violation::MissingPoint(3)));
    assert_eq!(verify(&pts, &[[0, 1, 9]]), Err(Violation::NoSuchPoint { vertex: 9, points: 4 }));
    assert!(verify(&pts, &[[0, 3, 1], [1, 3, 2]]).unwrap_err().to_string().contains("counter-clockwise"));
    // a non-convex boundary
    let pts = vec![[0.0, 0.0], [4.0, 0.0], [2.0, 1.0], [2.0, 4.0]];
    assert_eq!(verify(&pts, &[[0, 1, 2], [0, 2, 3]]), Err(Violation::TurnsRight(2)));
}

#[test]
fn forks_share_the_past_and_add_or_drop_pending_points() {
    let pts = Family::Uniform.points(400, 5);
    let d = planar(&pts, Retention::FULL);
    let k = 150;
    let before: Vec<Vec<[u32; 3]>> = (0..d.len()).map(|s| d.snapshot(s).unwrap().triangles()).collect();
    let pending = d.pending(k).unwrap();
    let drop: Vec<u32> = pending.iter().copied().step_by(3).collect();
    let edit = Edit { add_points: vec![[0.5, 0.5], [2.0, 2.0], [-1.0, 0.25]], remove_points: drop.clone() };
    let f = d.fork(k, &edit).unwrap();
    assert_eq!(f.points().len(), 403);
    for (s, b) in before.iter().enumerate().take(k + 1) {
        assert_eq!(&f.snapshot(s).unwrap().triangles(), b, "shared version {s}");
    }
    let last = f.last();
    let verts = last.vertices();
    for x in &drop {
        assert!(verts.binary_search(x).is_err(), "dropped point {x} was inserted");
    }
    for x in [400, 401, 402] {
        assert!(verts.binary_search(&x).is_ok(), "added point {x} is missing");
    }
    let sub: Vec<Point> = verts.iter().map(|&v| f.points()[v as usize]).collect();
    let idx = |v: u32| verts.binary_search(&v).unwrap() as u32;
    let local: Vec<[u32; 3]> = last.triangles().iter().map(|t| t.map(idx)).collect();
    verify(&sub, &local).unwrap();
    // the parent is unchanged
    for (s, b) in before.iter().enumerate() {
        assert_eq!(&d.snapshot(s).unwrap().triangles(), b);
    }
    assert!(matches!(
        d.fork(k, &Edit { remove_points: vec![d.inserted(3).unwrap()], ..Edit::default() }),
        Err(DelaunayError::NotPending { .. })
    ));
    assert!(matches!(d.fork(d.len(), &Edit::default()), Err(DelaunayError::StepOutOfRange { .. })));
    assert!(matches!(
        d.fork(3, &Edit { add_points: vec![[f64::INFINITY, 0.0]], ..Edit::default() }),
        Err(DelaunayError::NonFinite { index: 400, axis: 0 })
    ));
}

#[test]
fn a_history_that_keeps_few_versions_rebuilds_the_others_the_same() {
    let pts = Family::Gaussian.points(500, 9);
    let full = planar(&pts, Retention::FULL);
    let sparse = planar(&pts, Retention::every(50).unwrap());
    let none = planar(&pts, Retention::None);
    assert_eq!(full.len(), sparse.len());
    for s in [0, 1, 49, 50, 51, 333, full.len() - 1] {
        let t = full.snapshot(s).unwrap().triangles();
        assert_eq!(sparse.snapshot(s).unwrap().triangles(), t, "every:50, version {s}");
        assert_eq!(none.snapshot(s).unwrap().triangles(), t, "none, version {s}");
    }
}

proptest::proptest! {
    #![proptest_config(proptest_seed::seeded(300))]

    /// Small sets on a tiny lattice (duplicates, collinear runs, cocircular quadruples
    /// everywhere), at several scales: every result exact, every fork too, never a panic.
    #[test]
    fn lattice_sets_are_exact_and_fork_exactly(
        raw in proptest::collection::vec((0i32..6, 0i32..6), 0..60),
        scale in proptest::prop_oneof![proptest::strategy::Just(1.0f64), proptest::strategy::Just(1e-200), proptest::strategy::Just(3e150)],
        k in 0usize..40,
        add in proptest::collection::vec((0i32..8, 0i32..8), 0..10),
    ) {
        let pts: Vec<Point> = raw.iter().map(|&(x, y)| [f64::from(x) * scale, f64::from(y) * scale]).collect();
        match build(pts.clone(), Retention::every(3).unwrap()).unwrap() {
            Built::Degenerate(g) => {
                // no three distinct points off a line
                let mut n = 0;
                for w in g.vertices.windows(3) {
                    let (a, b, c) = (&pts[w[0] as usize], &pts[w[1] as usize], &pts[w[2] as usize]);
                    proptest::prop_assert_eq!(orient(a, b, c, &mut n), 0);
                }
            }
            Built::Planar(d) => {
                verify(&pts, &d.last().triangles()).map_err(|e| proptest::test_runner::TestCaseError::fail(e.to_string()))?;
                let step = k % d.len();
                let edit = Edit {
                    add_points: add.iter().map(|&(x, y)| [f64::from(x) * scale, f64::from(y) * scale]).collect(),
                    remove_points: d.pending(step).unwrap().into_iter().step_by(2).collect(),
                };
                let f = d.fork(step, &edit).unwrap();
                let last = f.last();
                let verts = last.vertices();
                let all = f.points();
                let sub: Vec<Point> = verts.iter().map(|&v| all[v as usize]).collect();
                let idx = |v: u32| verts.binary_search(&v).unwrap() as u32;
                let local: Vec<[u32; 3]> = last.triangles().iter().map(|t| t.map(idx)).collect();
                verify(&sub, &local).map_err(|e| proptest::test_runner::TestCaseError::fail(e.to_string()))?;
                for x in &edit.remove_points {
                    proptest::prop_assert!(verts.binary_search(x).is_err());
                }
            }
        }
    }
}

/// A budget stops a build before it goes over, keeping the versions that fit, the points not
/// inserted pending in the last one; a fork from there inserts them, within its own budget.
#[test]
fn a_memory_budget_stops_the_build_and_keeps_what_fits() {
    let pts = Family::Uniform.points(20_000, 3);
    let full = planar(&pts, Retention::FULL);
    let limit = (full.store_bytes() / 4) as u64;
    let (built, stopped) = build_within(pts.clone(), Retention::FULL, Some(limit), &mut crate::no_progress).unwrap();
    let Built::Planar(d) = built else { panic!("planar") };
    let Some(DelaunayError::OverBudget { steps, held, limit: l, need }) = stopped else { panic!("{stopped:?}") };
    assert_eq!((steps + 1, l), (d.len(), limit));
    assert!(held <= limit && need > 0, "{held} {limit} {need}");
    assert!(d.len() > 100 && d.len() < full.len() / 2, "{} of {}", d.len(), full.len());
    // every kept version is the full build's (the same insertion order), and verifies
    for k in (0..d.len()).step_by(997).chain([d.len() - 1]) {
        assert_eq!(d.snapshot(k).unwrap().triangles(), full.snapshot(k).unwrap().triangles(), "version {k}");
    }
    let pending = d.pending(d.len() - 1).unwrap();
    assert_eq!(pending.len() + d.len() + 2 + d.duplicates().len(), pts.len(), "the rest is pending");
    // a fork from the last version takes them all in, and is the full triangulation
    let f = d.fork(d.len() - 1, &Edit::default()).unwrap();
    verify(&pts, &f.last().triangles()).unwrap();
    assert_eq!(f.last().triangle_count(), full.last().triangle_count());
    // and a fork within a budget stops too, its parent untouched
    let (g, stopped) = d.fork_within(d.len() - 1, &Edit::default(), Some(limit / 4)).unwrap();
    assert!(matches!(stopped, Some(DelaunayError::OverBudget { .. })));
    assert!(g.len() < f.len());
    assert_eq!(d.last().triangles(), d.snapshot(d.len() - 1).unwrap().triangles());
}
