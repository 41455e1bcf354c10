//! Time travel, multiple futures, unions and parallel futures.

use ptri_complex::backend::RbTree;
use ptri_hull::verify::check_snapshot;
use ptri_hull::{
    BuildOptions, Distribution, Edit, History, Hull, HullError, Point, PointState, Retention, Snapshot, build,
};
use std::collections::BTreeSet;

fn polytope(pts: Vec<Point>, seed: u64, retention: Retention) -> History {
    match build(pts, &BuildOptions { seed, retention, ..BuildOptions::default() }).unwrap() {
        Hull::Polytope(h) => h,
        Hull::Degenerate(d) => panic!("degenerate {d:?}"),
    }
}

/// A snapshot's observable content: faces and pending points.
type Content = (Vec<[u32; 3]>, Vec<(u32, [u32; 3])>);

fn content(s: &Snapshot) -> Content {
    (s.faces(), s.pending())
}

/// Faces as sets of coordinates, to compare hulls of differently indexed point sets.
fn geometric_faces(s: &Snapshot) -> BTreeSet<[[u64; 3]; 3]> {
    s.faces()
        .iter()
        .map(|f| {
            let mut t = f.map(|i| s.points()[i as usize].map(f64::to_bits));
            let m = (0..3).min_by_key(|&k| t[k]).unwrap();
            t.rotate_left(m);
            t
        })
        .collect()
}

#[test]
fn sparse_retention_replays_exactly() {
    let pts = Distribution::BordHeavy.points(3000, 1);
    let full = polytope(pts.clone(), 3, Retention::FULL);
    let every7 = polytope(pts.clone(), 3, Retention::every(7).unwrap());
    assert_eq!(full.len(), every7.len());
    for k in (0..full.len()).step_by(5) {
        assert_eq!(content(&full.snapshot(k).unwrap()), content(&every7.snapshot(k).unwrap()), "step {k}");
    }
    let none = polytope(pts, 3, Retention::None);
    assert_eq!(content(&none.last()), content(&full.last()));
    assert_eq!(none.snapshot(full.len() / 2).unwrap().faces(), full.snapshot(full.len() / 2).unwrap().faces());
}

#[test]
fn snapshots_are_the_hulls_so_far_and_records_explain_them() {
    let h = polytope(Distribution::InBall.points(2000, 9), 1, Retention::FULL);
    for k in 1..h.len() {
        let (a, b) = (h.snapshot(k - 1).unwrap(), h.snapshot(k).unwrap());
        let r = h.record(k).unwrap();
        let d = h.diff(k - 1, k).unwrap();
        // applying the record's removed/added faces to version k-1 gives version k
        let mut faces: BTreeSet<[u32; 3]> = a.faces().into_iter().collect();
        for f in &r.removed {
            assert!(faces.remove(&ptri_hull::canon(*f)), "step {k} removes a face it does not have");
        }
        for f in &r.added {
            assert!(faces.insert(ptri_hull::canon(*f)));
            assert_eq!(f[2], r.light);
        }
        assert_eq!(faces.into_iter().collect::<Vec<_>>(), b.faces());
        assert_eq!(d.added.len(), r.added.len());
        assert!(b.vertices().contains(&r.light));
        assert_eq!(r.horizon.len(), r.added.len());
        for w in r.horizon.windows(2) {
            assert_eq!(w[0][1], w[1][0], "horizon is a cycle");
        }
        if k % 50 == 0 {
            check_snapshot(&b).unwrap();
        }
    }
    // a diff across many steps, both ways
    let (a, b) = (h.snapshot(10).unwrap(), h.snapshot(h.len() - 1).unwrap());
    let d = h.diff(10, h.len() - 1).unwrap();
    let mut f: BTreeSet<[u32; 3]> = a.faces().into_iter().collect();
    d.removed.iter().for_each(|x| assert!(f.remove(x)));
    f.extend(d.added.iter().copied());
    assert_eq!(f.into_iter().collect::<Vec<_>>(), b.faces());
    let back = h.diff(h.len() - 1, 10).unwrap();
    assert_eq!((back.added, back.removed), (d.removed, d.added));
    assert!(matches!(h.snapshot(h.len()), Err(HullError::StepOutOfRange { .. })));
    assert!(matches!(h.record(0), Err(HullError::StepOutOfRange { .. })));
}

#[test]
fn forks_share_the_past_and_never_change_their_parent() {
    let pts = Distribution::OnSphere.points(3000, 2);
    let parent = polytope(pts.clone(), 1, Retention::FULL);
    let before: Vec<_> = (0..parent.len()).step_by(97).map(|k| content(&parent.snapshot(k).unwrap())).collect();
    let k = 400;
    let s = parent.snapshot(k).unwrap();
    let pending: Vec<u32> = s.pending().iter().map(|p| p.0).take(50).collect();
    // a reseed: the same points, another order
    let reseeded = parent.fork(k, &Edit { reseed: Some(99), ..Edit::default() }).unwrap();
    for j in [0, 100, k] {
        assert!(reseeded.snapshot(j).unwrap().shares_storage_with(&parent.snapshot(j).unwrap()), "step {j} shared");
    }
    assert_eq!(reseeded.last().faces(), parent.last().faces());
    assert_ne!(reseeded.record(k + 1).unwrap().light, parent.record(k + 1).unwrap().light);
    // removing pending points
    let removed = parent.fork(k, &Edit { remove_points: pending.clone(), ..Edit::default() }).unwrap();
    let kept: Vec<Point> = (0..pts.len() as u32).filter(|i| !pending.contains(i)).map(|i| pts[i as usize]).collect();
    let fresh = polytope(kept, 5, Retention::None);
    assert_eq!(geometric_faces(&removed.last()), geometric_faces(&fresh.last()));
    check_snapshot(&removed.last()).unwrap();
    // moving pending points outward and adding new points
    let moved_to: Vec<(u32, Point)> = pending.iter().take(10).map(|&i| (i, pts[i as usize].map(|x| x * 1.5))).collect();
    let extra = Distribution::InBall.points(200, 7).into_iter().map(|p| p.map(|x| x * 1.2)).collect::<Vec<_>>();
    let edited =
        parent.fork(k, &Edit { move_points: moved_to.clone(), add_points: extra.clone(), ..Edit::default() }).unwrap();
    let mut all = pts.clone();
    for &(i, p) in &moved_to {
        all[i as usize] = p;
    }
    all.extend(extra);
    assert_eq!(edited.points().len(), all.len());
    assert_eq!(edited.last().faces(), polytope(all, 5, Retention::None).last().faces());
    for j in (k..edited.len()).step_by(211) {
        check_snapshot(&edited.snapshot(j).unwrap()).unwrap_or_else(|e| panic!("fork step {j}: {e}"));
    }
    // futures form a tree with stable ids
    let grandchild = edited.fork(k + 50, &Edit { reseed: Some(3), ..Edit::default() }).unwrap();
    assert_eq!(grandchild.parent().map(|(p, s)| (p.id(), s)), Some((edited.id(), k + 50)));
    assert_eq!(edited.parent().map(|(p, s)| (p.id(), s)), Some((parent.id(), k)));
    assert_ne!(grandchild.id(), edited.id());
    assert_eq!(grandchild.last().faces(), edited.last().faces());
    assert_eq!(content(&grandchild.snapshot(k + 10).unwrap()), content(&edited.snapshot(k + 10).unwrap()));
    // the parent is exactly as it was
    let after: Vec<_> = (0..parent.len()).step_by(97).map(|k| content(&parent.snapshot(k).unwrap())).collect();
    assert_eq!(before, after);
}

#[test]
fn edits_of_points_that_are_not_pending_are_errors() {
    let parent = polytope(Distribution::InBall.points(500, 2), 1, Retention::FULL);
    let s = parent.snapshot(20).unwrap();
    let states = s.point_states();
    let on_hull = states.iter().position(|x| *x == PointState::OnHull).unwrap() as u32;
    let gone = states.iter().position(|x| *x == PointState::Discarded).unwrap() as u32;
    let e = parent.fork(20, &Edit { remove_points: vec![on_hull], ..Edit::default() }).err();
    assert_eq!(e, Some(HullError::NotPending { index: on_hull as usize, state: "on the hull" }));
    let e = parent.fork(20, &Edit { move_points: vec![(gone, [0.0; 3])], ..Edit::default() }).err();
    assert_eq!(e, Some(HullError::NotPending { index: gone as usize, state: "discarded" }));
    let e = parent.fork(20, &Edit { remove_points: vec![10_000], ..Edit::default() }).err();
    assert!(matches!(e, Some(HullError::NotPending { state: "not a point", .. })));
    let e = parent.fork(20, &Edit { add_points: vec![[f64::NAN, 0.0, 0.0]], ..Edit::default() }).err();
    assert_eq!(e, Some(HullError::NonFinite { index: 500, axis: 0 }));
    assert!(matches!(parent.fork(10_000, &Edit::default()), Err(HullError::StepOutOfRange { .. })));
}

#[test]
fn union_of_two_snapshots_is_the_hull_of_both_point_sets() {
    let a_pts = Distribution::InBall.points(2000, 1);
    let b_pts: Vec<Point> =
        Distribution::OnSphere.points(1500, 2).into_iter().map(|p| [p[0] + 0.8, p[1], p[2] * 0.5]).collect();
    let a = polytope(a_pts.clone(), 1, Retention::FULL);
    let b = polytope(b_pts.clone(), 1, Retention::FULL);
    // from the middle of a's build and the end of b's
    let (u, origin) = a.union_with(300, &b.last()).unwrap();
    let mut both = a_pts.clone();
    both.extend(b_pts.iter().copied());
    let fresh = polytope(both, 4, Retention::None);
    assert_eq!(geometric_faces(&u.last()), geometric_faces(&fresh.last()));
    assert_eq!(origin.len(), u.points().len() - a_pts.len());
    check_snapshot(&u.last()).unwrap();
    // and from a mid-build snapshot of b, whose pending points come along
    let (u2, _) = a.union_with(a.len() - 1, &b.snapshot(100).unwrap()).unwrap();
    assert_eq!(geometric_faces(&u2.last()), geometric_faces(&fresh.last()));
}

#[test]
fn futures_build_in_parallel_without_touching_the_shared_past() {
    fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<History>();
    assert_send_sync::<Snapshot>();
    assert_send_sync::<ptri_hull::reference::Snapshot<RbTree>>();
    let pts = Distribution::EqHeavy.points(4000, 3);
    let parent = polytope(pts, 2, Retention::FULL);
    let k = 1000;
    let shared = parent.snapshot(k).unwrap();
    let before = content(&shared);
    let edits: Vec<Edit> = (0..6u64)
        .map(|i| Edit {
            add_points: Distribution::OnSphere.points(300, 100 + i).into_iter().map(|p| p.map(|x| x * 1.1)).collect(),
            reseed: Some(i),
            ..Edit::default()
        })
        .collect();
    // read the shared version on this thread while the futures build on the pool
    let (futures, reads) = rayon::join(
        || parent.fork_many(k, &edits),
        || (0..50).all(|_| content(&parent.snapshot(k).unwrap()) == before),
    );
    assert!(reads);
    assert_eq!(content(&shared), before);
    for (f, e) in futures.iter().zip(&edits) {
        let f = f.as_ref().unwrap();
        assert!(f.snapshot(k).unwrap().face_count() == shared.face_count());
        let seq = parent.fork(k, e).unwrap();
        assert_eq!(f.last().faces(), seq.last().faces(), "parallel and sequential futures agree");
        check_snapshot(&f.last()).unwrap();
    }
}

#[test]
fn the_furthest_light_source_gives_the_same_exact_hull() {
    for d in Distribution::ALL {
        let pts = d.points(3000, 8);
        let random = polytope(pts.clone(), 2, Retention::every(4).unwrap());
        let opts = BuildOptions { seed: 2, retention: Retention::every(4).unwrap(), light: ptri_hull::Light::Furthest };
        let Hull::Polytope(far) = build(pts, &opts).unwrap() else { panic!() };
        assert_eq!(far.light(), ptri_hull::Light::Furthest);
        assert_eq!(far.last().faces(), random.last().faces(), "{d}");
        for k in [1, far.len() / 3, far.len() / 2 + 1, far.len() - 1] {
            check_snapshot(&far.snapshot(k).unwrap()).unwrap_or_else(|e| panic!("{d} step {k}: {e}"));
        }
        // each light source is its face's point furthest above the face (in floating point)
        for k in 1..far.len().min(200) {
            let r = far.record(k).unwrap();
            let s = far.snapshot(k - 1).unwrap();
            let p = far.points();
            let height = |q: u32| {
                let [a, b, c] = r.first_face.map(|i| p[i as usize]);
                let n = [
                    (b[1] - a[1]) * (c[2] - a[2]) - (b[2] - a[2]) * (c[1] - a[1]),
                    (b[2] - a[2]) * (c[0] - a[0]) - (b[0] - a[0]) * (c[2] - a[2]),
                    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]),
                ];
                let q = p[q as usize];
                (q[0] - a[0]) * n[0] + (q[1] - a[1]) * n[1] + (q[2] - a[2]) * n[2]
            };
            let face = ptri_hull::canon(r.first_face);
            let best = s.pending().iter().filter(|(_, f)| *f == face).map(|&(q, _)| height(q)).fold(f64::MIN, f64::max);
            assert!(height(r.light) >= best * (1.0 - 1e-9), "{d} step {k}");
        }
        // forks keep the rule
        let f = far.fork(far.len() / 2, &Edit { reseed: Some(3), ..Edit::default() }).unwrap();
        assert_eq!(f.light(), ptri_hull::Light::Furthest);
        assert_eq!(f.last().faces(), random.last().faces());
    }
}

/// `Light::Priority`: each step's light source is the pending point of lowest priority (a hash
/// of the seed and its input index), whatever the state; the same exact hull as the paper's
/// rule; the same steps again from the same seed, other steps from another; a fork goes on by
/// the same rule.
#[test]
fn the_priority_light_takes_the_pending_point_of_lowest_priority() {
    let opts = |seed| BuildOptions { seed, retention: Retention::FULL, light: ptri_hull::Light::Priority };
    let lights = |h: &History| (1..h.len()).map(|k| h.record(k).unwrap().light).collect::<Vec<u32>>();
    for d in Distribution::ALL {
        let pts = d.points(2000, 5);
        let random = polytope(pts.clone(), 3, Retention::every(8).unwrap());
        let Hull::Polytope(h) = build(pts.clone(), &opts(3)).unwrap() else { panic!() };
        assert_eq!(h.light(), ptri_hull::Light::Priority);
        assert_eq!(h.last().faces(), random.last().faces(), "{d}");
        for k in 1..h.len() {
            let light = h.record(k).unwrap().light;
            let before = h.snapshot(k - 1).unwrap();
            let key = |q: u32| (ptri_hull::priority(3, q), q);
            let lowest = before.pending().iter().map(|&(q, _)| key(q)).min().unwrap();
            assert_eq!(key(light), lowest, "{d} step {k}: light {light}");
            if k % 97 == 0 || k + 1 == h.len() {
                check_snapshot(&h.snapshot(k).unwrap()).unwrap_or_else(|e| panic!("{d} step {k}: {e}"));
            }
        }
        let Hull::Polytope(again) = build(pts.clone(), &opts(3)).unwrap() else { panic!() };
        assert_eq!(lights(&again), lights(&h), "{d}: reproducible");
        let Hull::Polytope(other) = build(pts, &opts(4)).unwrap() else { panic!() };
        assert_ne!(lights(&other), lights(&h), "{d}: another seed, another order");
        // a fork that drops a pending point goes on by priority (its own seed's), skipping it
        let k = h.len() / 3;
        let pending = h.snapshot(k).unwrap().pending();
        if let Some(&(q, _)) = pending.first() {
            let f = h.fork(k, &Edit { remove_points: vec![q], ..Edit::default() }).unwrap();
            for j in k + 1..(k + 40).min(f.len()) {
                let before = f.snapshot(j - 1).unwrap();
                let lowest =
                    before.pending().iter().map(|&(p, _)| (ptri_hull::priority(f.seed(), p), p)).min().unwrap();
                assert_eq!(f.record(j).unwrap().light, lowest.1, "{d} fork step {j}");
                assert!(before.pending().iter().all(|&(p, _)| p != q), "{d}: the dropped point is gone");
            }
        }
    }
}
