//! Hull correctness on the five distributions and on degenerate families, checked exactly, and
//! against qconvex's extreme points where qconvex is installed.

use ptri_complex::backend::{BTree, Backend, Ephemeral, RbTree, Trie};
use ptri_hull::dist::lattice;
use ptri_hull::verify::{check_brute, check_snapshot};
use ptri_hull::{BuildOptions, Degenerate, Distribution, History, Hull, HullError, Point, Retention, build};
use ptri_hull::{Edit, reference};
use std::collections::BTreeSet;
use std::process::{Command, Stdio};

fn polytope(pts: Vec<Point>, seed: u64) -> History {
    match build(pts, &BuildOptions { seed, retention: Retention::FULL, ..BuildOptions::default() }).unwrap() {
        Hull::Polytope(h) => h,
        Hull::Degenerate(d) => panic!("unexpectedly degenerate: {d:?}"),
    }
}

fn check_all_versions(h: &History, stride: usize, brute: bool) {
    for k in (0..h.len()).step_by(stride.max(1)).chain([h.len() - 1]) {
        let s = h.snapshot(k).unwrap();
        check_snapshot(&s).unwrap_or_else(|e| panic!("step {k}: {e}"));
        if brute {
            check_brute(&s).unwrap_or_else(|e| panic!("step {k}: {e}"));
        }
    }
    assert!(h.last().is_complete());
}

/// qconvex's extreme points (`qconvex Fx`), or None when qconvex is not installed.
fn qconvex_extremes(pts: &[Point]) -> Option<BTreeSet<u32>> {
    let mut child = Command::new("qconvex")
        .arg("Fx")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .ok()?;
    {
        use std::io::Write;
        let mut s = format!("3\n{}\n", pts.len());
        for p in pts {
            s += &format!("{:?} {:?} {:?}\n", p[0], p[1], p[2]);
        }
        child.stdin.take()?.write_all(s.as_bytes()).ok()?;
    }
    let out = child.wait_with_output().ok()?;
    if !out.status.success() {
        return None;
    }
    let text = String::from_utf8(out.stdout).ok()?;
    Some(text.split_whitespace().skip(1).map(|t| t.parse().unwrap()).collect())
}

fn compare_with_qconvex(h: &History) {
    if let Some(q) = qconvex_extremes(h.points()) {
        // compare points, not indices: with duplicates either copy may be reported
        let key = |i: &u32| h.points()[*i as usize].map(f64::to_bits);
        let ours: BTreeSet<[u64; 3]> = h.last().vertices().iter().map(key).collect();
        assert_eq!(ours.len(), h.last().vertex_count(), "two hull vertices at one point");
        let theirs: BTreeSet<[u64; 3]> = q.iter().map(key).collect();
        assert_eq!(ours, theirs, "vertex set differs from qconvex Fx");
    } else {
        // a missing peer fails the suite unless the run says it may skip (`npm test` installs it)
        assert!(
            std::env::var("PTRI_ALLOW_SKIP").as_deref() == Ok("1"),
            "qconvex is not installed (Debian: qhull-bin); PTRI_ALLOW_SKIP=1 skips this comparison"
        );
    }
}

#[test]
fn five_distributions_every_version() {
    for d in Distribution::ALL {
        for n in [4, 50, 2000] {
            let h = polytope(d.points(n, 11), 5);
            check_all_versions(&h, 13, n <= 50);
            compare_with_qconvex(&h);
        }
    }
}

#[test]
fn larger_builds_match_qconvex() {
    for d in [Distribution::OnSphere, Distribution::InBall, Distribution::BordHeavy] {
        let h = polytope(d.points(30_000, 2), 2);
        check_snapshot(&h.last()).unwrap();
        compare_with_qconvex(&h);
    }
}

/// Points on the faces and edges of a cube, plus its corners, interior points and duplicates.
fn cube_with_surface_points(m: i32) -> Vec<Point> {
    let mut v = Vec::new();
    let s = f64::from(m);
    for i in 0..=m {
        for j in 0..=m {
            let (a, b) = (f64::from(i), f64::from(j));
            for p in [[a, b, 0.0], [a, b, s], [a, 0.0, b], [a, s, b], [0.0, a, b], [s, a, b]] {
                v.push(p);
            }
        }
    }
    v.push([s / 2.0, s / 2.0, s / 2.0]);
    v.extend_from_within(0..20);
    v
}

fn degenerate_families() -> Vec<(&'static str, Vec<Point>)> {
    let mut fam =
        vec![("grid 5x5x5", lattice(5)), ("grid 8x8x8", lattice(8)), ("cube surface 6", cube_with_surface_points(6))];
    // points on a few planes (a triangular prism's sides) and on its edges
    let mut planes = Vec::new();
    // (dyadic coordinates, so that the points are exactly on the planes: qconvex is not exact)
    for i in 0..=8 {
        for j in 0..=8 {
            let (a, b) = (f64::from(i) / 8.0, f64::from(j) / 8.0);
            planes.push([a, 0.0, b]);
            planes.push([0.0, a, b]);
            planes.push([a, 1.0 - a, b]);
        }
    }
    fam.push(("prism sides", planes));
    // duplicates of everything
    let mut dup = Distribution::OnSphere.points(300, 4);
    dup.extend_from_within(..);
    dup.extend_from_within(0..100);
    fam.push(("duplicates", dup));
    // an octahedron with points on its edges and faces
    let mut oct =
        vec![[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, -1.0]];
    for i in 1..8 {
        let t = f64::from(i) / 8.0;
        oct.push([t, 1.0 - t, 0.0]);
        oct.push([-t, 0.0, 1.0 - t]);
        oct.push([t / 2.0, (1.0 - t) / 2.0, 0.5]);
    }
    fam.push(("octahedron with edge and face points", oct));
    fam
}

#[test]
fn degenerate_families_are_exact() {
    for (name, pts) in degenerate_families() {
        for seed in [1, 2, 3] {
            let h = polytope(pts.clone(), seed);
            check_all_versions(&h, 5, true);
            compare_with_qconvex(&h);
            let _ = name;
        }
    }
}

/// Points on the plane x + y + z = 1 as doubles round them (each a last-bit neighbour of the
/// plane, not on it), two above: the plane tests among them are far below the
/// rounding error of a floating-point orient3d, so only the filter's bound (and the exact test
/// behind it) gets them right. A hull that trusted doubles there would not pass the exact checks.
#[test]
fn nearly_coplanar_points_are_decided_exactly() {
    let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut pts: Vec<Point> = (0..3000)
        .map(|_| {
            let (a, b) = (next() * 0.5, next() * 0.5);
            [a, b, 1.0 - a - b]
        })
        .collect();
    // two points above the plane only: the patch of near-coplanar points is the bottom of the hull
    pts.extend([[0.3, 0.3, 0.5], [1.0, 1.0, 1.0]]);
    for seed in [1, 2, 3] {
        let h = polytope(pts.clone(), seed);
        check_all_versions(&h, 7, true);
        // (not against qconvex: with its default merging it takes points a last bit off the
        // patch's plane for coplanar ones, 23 vertices here where the exact hull has 34)
        assert!(h.last().vertex_count() > 30, "{} vertices", h.last().vertex_count());
    }
}

#[test]
fn scales_from_1e_minus_9_to_1e9() {
    for scale in [1e-9, 1e-3, 1.0, 1e3, 1e9] {
        for (name, pts) in
            degenerate_families().into_iter().take(3).chain([("sphere", Distribution::OnSphere.points(500, 8))])
        {
            let pts: Vec<Point> = pts.iter().map(|p| [p[0] * scale, p[1] * scale, p[2] * scale]).collect();
            let h = polytope(pts, 7);
            check_all_versions(&h, 17, false);
            check_brute(&h.last()).unwrap_or_else(|e| panic!("{name} x{scale}: {e}"));
            compare_with_qconvex(&h);
        }
    }
}

/// The fast engine takes the reference engine's steps: the same records, faces, pending lists and
/// counted plane-side tests at every version, on every backend of the reference, and in a fork.
fn same_as_reference<B: Backend>(pts: &[Point], seed: u64, stride: usize) {
    same_as_reference_lit::<B>(pts, seed, stride, ptri_hull::Light::Random);
}

fn same_as_reference_lit<B: Backend>(pts: &[Point], seed: u64, stride: usize, light: ptri_hull::Light) {
    let opts = BuildOptions { seed, retention: Retention::FULL, light };
    let Ok(Hull::Polytope(fast)) = build(pts.to_vec(), &opts) else { panic!() };
    let Ok(reference::Hull::Polytope(slow)) = reference::build::<B>(pts.to_vec(), &opts) else { panic!() };
    assert_eq!(fast.len(), slow.len(), "{}", B::NAME);
    let (fs, ss) = (fast.stats(), slow.stats());
    assert_eq!(
        (fs.plane_side_tests, fs.flops, fs.point_moves, fs.faces_created),
        (ss.plane_side_tests, ss.flops, ss.point_moves, ss.faces_created)
    );
    for k in (0..fast.len()).step_by(stride).chain([fast.len() - 1]) {
        let (a, b) = (fast.snapshot(k).unwrap(), slow.snapshot(k).unwrap());
        assert_eq!(a.faces(), b.faces(), "{} step {k}", B::NAME);
        assert_eq!(a.pending(), b.pending(), "{} step {k}", B::NAME);
        if k > 0 {
            assert_eq!(fast.record(k).unwrap(), slow.record(k).unwrap(), "{} step {k}", B::NAME);
        }
    }
    // a fork: removed and added points, a new seed
    let step = fast.len() / 3;
    let pending: Vec<u32> = fast.snapshot(step).unwrap().pending().iter().map(|&(q, _)| q).take(5).collect();
    let edit = Edit {
        add_points: vec![[0.3, 1.7, -0.2], [0.0, 0.0, 0.1]],
        remove_points: pending,
        reseed: Some(4),
        ..Edit::default()
    };
    let (ff, sf) = (fast.fork(step, &edit).unwrap(), slow.fork(step, &edit).unwrap());
    assert_eq!(ff.len(), sf.len());
    for k in (step..ff.len()).step_by(stride).chain([ff.len() - 1]) {
        assert_eq!(ff.snapshot(k).unwrap().faces(), sf.snapshot(k).unwrap().faces(), "fork step {k}");
        assert_eq!(ff.snapshot(k).unwrap().pending(), sf.snapshot(k).unwrap().pending(), "fork step {k}");
    }
    // a late fork (its faces with points found from the later steps' records, not by a scan)
    let late = fast.len() - 3;
    let edit = Edit { add_points: vec![[0.9, 1.1, -0.4], [-1.2, 0.3, 0.8], [0.1, -1.5, 0.2]], ..Edit::default() };
    let (ff, sf) = (fast.fork(late, &edit).unwrap(), slow.fork(late, &edit).unwrap());
    assert_eq!(ff.len(), sf.len());
    for k in late..ff.len() {
        assert_eq!(ff.snapshot(k).unwrap().faces(), sf.snapshot(k).unwrap().faces(), "late fork step {k}");
        assert_eq!(ff.snapshot(k).unwrap().pending(), sf.snapshot(k).unwrap().pending(), "late fork step {k}");
    }
}

#[test]
fn the_fast_engine_takes_the_reference_engines_steps() {
    for d in Distribution::ALL {
        same_as_reference::<Trie>(&d.points(2000, 5), 9, 37);
    }
    let pts = Distribution::BordHeavy.points(3000, 5);
    same_as_reference::<RbTree>(&pts, 9, 101);
    // the furthest light (qhull's rule) is honoured by both engines, the same steps
    same_as_reference_lit::<Trie>(&Distribution::InBall.points(2000, 5), 9, 37, ptri_hull::Light::Furthest);
    same_as_reference::<BTree>(&pts, 9, 101);
    for (name, pts) in degenerate_families() {
        if pts.len() < 4000 {
            same_as_reference::<Trie>(&pts, 3, 53);
        }
        let _ = name;
    }
    // the ephemeral reference keeps no versions cheaply: compare the final hull
    let e = reference::build::<Ephemeral>(
        pts.clone(),
        &BuildOptions { seed: 9, retention: Retention::None, ..BuildOptions::default() },
    )
    .unwrap();
    let reference::Hull::Polytope(e) = e else { panic!() };
    assert_eq!(e.last().faces(), polytope(pts, 9).last().faces());
}

#[test]
fn lower_dimensional_inputs_are_typed_results() {
    let d = |pts: Vec<Point>| match build(pts, &BuildOptions::default()).unwrap() {
        Hull::Degenerate(d) => d,
        Hull::Polytope(_) => panic!("expected a degenerate result"),
    };
    assert_eq!(d(vec![]), Degenerate::Empty);
    assert_eq!(d(vec![[1.0, 2.0, 3.0]; 5]), Degenerate::Point(0));
    assert_eq!(
        d(vec![[0.0, 0.0, 0.0], [3.0, 3.0, 3.0], [1.0, 1.0, 1.0], [2.0, 2.0, 2.0]]),
        Degenerate::Segment([0, 1])
    );
    // a square with points inside and on its edges, tilted in space
    let sq = vec![
        [0.0, 0.0, 0.0],
        [2.0, 0.0, 2.0],
        [2.0, 2.0, 2.0],
        [0.0, 2.0, 0.0],
        [1.0, 1.0, 1.0],
        [1.0, 0.0, 1.0],
        [0.0, 1.0, 0.0],
    ];
    match d(sq) {
        Degenerate::Polygon { mut vertices, .. } => {
            vertices.sort_unstable();
            assert_eq!(vertices, vec![0, 1, 2, 3]);
        }
        other => panic!("expected a polygon, got {other:?}"),
    }
    // three points: a triangle
    assert!(matches!(d(vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]), Degenerate::Polygon { .. }));
    // the type says its dimension, vertices and kind (the CLI and WASM only translate them)
    let seg = Degenerate::Segment([4, 7]);
    assert_eq!((seg.dimension(), seg.vertices(), seg.kind()), (1, &[4u32, 7][..], "segment"));
    assert_eq!(
        (Degenerate::Empty.dimension(), Degenerate::Empty.vertices().len(), Degenerate::Empty.kind()),
        (-1, 0, "empty")
    );
    assert_eq!(
        (Degenerate::Point(3).dimension(), Degenerate::Point(3).vertices(), Degenerate::Point(3).kind()),
        (0, &[3u32][..], "point")
    );
    let poly = Degenerate::Polygon { vertices: vec![0, 2, 1], axes: [0, 1] };
    assert_eq!((poly.dimension(), poly.vertices(), poly.kind()), (2, &[0u32, 2, 1][..], "polygon"));
}

#[test]
fn bad_coordinates_are_errors_naming_the_point() {
    let mut pts = Distribution::InBall.points(10, 1);
    pts[7][1] = f64::NAN;
    pts[8][0] = f64::INFINITY;
    assert_eq!(build(pts.clone(), &BuildOptions::default()).err(), Some(HullError::NonFinite { index: 7, axis: 1 }));
    pts[7][1] = 0.0;
    assert_eq!(build(pts.clone(), &BuildOptions::default()).err(), Some(HullError::NonFinite { index: 8, axis: 0 }));
    // every finite coordinate is accepted and built exactly: one at 1e200 among unit points spans
    // 2^664, where the products of orient3d in doubles underflow (the big-integer fallback decides)
    for big in [1e80, 1e200, -f64::MAX] {
        pts[8][0] = big;
        let h = polytope(pts.clone(), 1);
        for j in 0..h.len() {
            check_snapshot(&h.snapshot(j).unwrap()).unwrap_or_else(|e| panic!("{big}: step {j}: {e}"));
        }
        assert!(h.last().vertices().contains(&8), "{big}: the far point is a vertex");
    }
    // and so is an edit that makes a history's set that wide, its base untouched
    pts[8][0] = 0.5;
    let h = polytope(pts.clone(), 1);
    let before = h.last().faces();
    let edit =
        ptri_hull::Edit { add_points: vec![[1e200, 0.0, 0.0], [0.0, 1e-300, 0.0]], ..ptri_hull::Edit::default() };
    let f = h.fork(0, &edit).expect("a wide edit is a valid edit");
    for j in 0..f.len() {
        check_snapshot(&f.snapshot(j).unwrap()).unwrap_or_else(|e| panic!("wide fork step {j}: {e}"));
    }
    assert!(f.last().vertices().contains(&(pts.len() as u32)), "1e200 is a vertex of the fork");
    assert_eq!(h.last().faces(), before);
}

/// Exact predicates are invariant under scaling by a power of two, and so is the hull: points
/// scaled by 2^±500, 2^±1000 and onto subnormals give the vertex set of the unscaled points (and,
/// the build seeing the same scaled geometry, the same steps), checked exactly at every version.
#[test]
fn every_finite_scale_gives_the_same_exact_hull() {
    let scale = |pts: &[Point], k: i32| -> Vec<Point> { pts.iter().map(|p| p.map(|x| x * 2f64.powi(k))).collect() };
    for d in [Distribution::OnSphere, Distribution::InBall, Distribution::BordHeavy] {
        let pts = d.points(1500, 3);
        let base = polytope(pts.clone(), 1);
        let want: BTreeSet<u32> = base.last().vertices().into_iter().collect();
        for k in [500i32, -500, 1000, -1000] {
            // 2^±1000 as two exact steps (2^1000 overflows powi's intermediate for the small side)
            let scaled: Vec<Point> = if k.abs() == 1000 { scale(&scale(&pts, k / 2), k / 2) } else { scale(&pts, k) };
            let h = polytope(scaled, 1);
            let got: BTreeSet<u32> = h.last().vertices().into_iter().collect();
            assert_eq!(got, want, "{d:?} scaled by 2^{k}");
            assert_eq!(h.len(), base.len(), "{d:?} scaled by 2^{k}: the same steps");
            for j in (0..h.len()).step_by(97).chain([h.len() - 1]) {
                check_snapshot(&h.snapshot(j).unwrap()).unwrap_or_else(|e| panic!("{d:?} 2^{k} step {j}: {e}"));
            }
            let c = h.center();
            let c0 = base.center();
            let back =
                c.map(|x| if k.abs() == 1000 { x * 2f64.powi(-k / 2) * 2f64.powi(-k / 2) } else { x * 2f64.powi(-k) });
            assert_eq!(back, c0, "the center is reported in input coordinates");
            // and the reference engine reports the same center, in the same coordinates
            let Ok(reference::Hull::Polytope(r)) =
                reference::build::<Trie>(h.points().to_vec(), &BuildOptions { seed: 1, ..BuildOptions::default() })
            else {
                panic!()
            };
            assert_eq!(r.center(), c, "{d:?} 2^{k}: both engines report one center");
        }
    }
    // subnormal coordinates: integers times 2^-1074 against the same integers
    let ints: Vec<Point> =
        Distribution::InBall.points(800, 5).iter().map(|p| p.map(|x| (x * 1000.0).round())).collect();
    let tiny: Vec<Point> = ints.iter().map(|p| p.map(|x| x * f64::from_bits(1))).collect();
    assert!(tiny.iter().flatten().all(|&x| x == 0.0 || x.is_subnormal()));
    let a: BTreeSet<u32> = polytope(ints, 2).last().vertices().into_iter().collect();
    let h = polytope(tiny, 2);
    let b: BTreeSet<u32> = h.last().vertices().into_iter().collect();
    assert_eq!(a, b, "subnormal coordinates");
    check_snapshot(&h.last()).unwrap();
}

#[test]
fn same_seed_same_history() {
    let pts = Distribution::EqHeavy.points(2000, 3);
    let a = polytope(pts.clone(), 4);
    let b = polytope(pts.clone(), 4);
    let c = polytope(pts, 5);
    assert_eq!(a.len(), b.len());
    for k in 1..a.len() {
        assert_eq!(a.record(k).unwrap(), b.record(k).unwrap());
    }
    assert_eq!(a.last().faces(), c.last().faces(), "the hull does not depend on the seed");
    assert!((1..a.len().min(c.len())).any(|k| a.record(k).unwrap().light != c.record(k).unwrap().light));
}

/// A build past its memory budget stops with a typed error before the step that would go over,
/// and leaves its work usable: the history of the steps it took (the same steps as a build
/// without a budget, every version checked), or, with more budget, the rest of the build.
#[test]
fn a_build_past_its_memory_budget_stops_with_its_steps_kept() {
    let pts = Distribution::OnSphere.points(20_000, 1);
    let start = || match ptri_hull::start_build(pts.clone(), &BuildOptions::default()).unwrap() {
        ptri_hull::Started::Construction(c) => c,
        ptri_hull::Started::Degenerate(d) => panic!("{d:?}"),
    };
    let mut c = start();
    c.set_max_bytes(Some(4_000_000));
    let e = c.advance(usize::MAX).unwrap_err();
    let HullError::OverBudget { steps, held, limit, need } = e.clone() else { panic!("{e}") };
    assert!(steps > 500 && steps < 19_000 && held > limit && need > 0, "{e}");
    assert!(e.to_string().contains("every:16") && e.to_string().contains(&format!("{steps} steps")), "{e}");
    assert!(matches!(c.advance(10), Err(HullError::OverBudget { steps: s, .. }) if s == steps), "still over");
    let h = c.finish_here();
    assert_eq!(h.len(), steps + 1);
    assert!(!h.last().is_complete());
    let full = polytope(pts.clone(), 1);
    for k in (1..=steps).step_by(257).chain([steps]) {
        assert_eq!(h.record(k).unwrap(), full.record(k).unwrap(), "step {k}");
        check_snapshot(&h.snapshot(k).unwrap()).unwrap();
    }
    // more budget: it goes on to the end, the same hull
    let mut c = start();
    c.set_max_bytes(Some(4_000_000));
    assert!(c.advance(usize::MAX).is_err());
    c.set_max_bytes(None);
    let rest = c.finish().unwrap();
    assert_eq!(rest.last().faces(), full.last().faces());
}

/// Rounds of steps planned on several threads commit exactly the serial priority build's steps:
/// at every step the same light source, the same removed and added faces, the same per-step
/// counters, the same faces at the versions kept and the same totals, on the five distributions
/// and the degenerate families, on the lean store and the paper's complex.
#[test]
fn rounds_on_threads_take_the_serial_priority_builds_steps() {
    use ptri_hull::{ComplexStore, FaceStore, Lean, Light, Started, start_build_on};
    fn run<S: FaceStore>(pts: &[Point], threads: usize) -> Option<History<S>> {
        // two threads keep every version (the next round planned while one is taken), four every
        // fifth (rounds one after another)
        let retention = if threads == 2 { Retention::FULL } else { Retention::every(5).unwrap() };
        let opts = BuildOptions { seed: 9, retention, light: Light::Priority };
        match start_build_on::<S>(pts.to_vec(), &opts).unwrap() {
            Started::Construction(mut c) => {
                c.set_threads(threads);
                c.set_rounds(true);
                Some(c.finish().unwrap())
            }
            Started::Degenerate(_) => None,
        }
    }
    fn same<S: FaceStore>(name: &str, pts: &[Point]) {
        let Some(serial) = run::<S>(pts, 1) else { return };
        for threads in [2, 4] {
            let par = run::<S>(pts, threads).unwrap();
            assert_eq!(par.len(), serial.len(), "{name} {threads} threads: steps");
            for k in 1..serial.len() {
                let (a, b) = (serial.record(k).unwrap(), par.record(k).unwrap());
                assert_eq!(
                    (a.light, &a.removed, &a.added),
                    (b.light, &b.removed, &b.added),
                    "{name} {threads}: step {k}"
                );
            }
            let (ca, cb) = (serial.step_counters(), par.step_counters());
            assert_eq!(ca.len(), cb.len(), "{name} {threads}: per-step counters");
            if let Some(k) = (0..ca.len()).find(|&k| ca[k] != cb[k]) {
                panic!("{name} {threads}: counters after step {k}: {:?} serial, {:?} in rounds", ca[k], cb[k]);
            }
            for k in (0..serial.len()).step_by(23).chain([serial.len() - 1]) {
                assert_eq!(
                    serial.snapshot(k).unwrap().faces(),
                    par.snapshot(k).unwrap().faces(),
                    "{name}: version {k}"
                );
            }
            let (a, b) = (serial.stats(), par.stats());
            assert_eq!(
                (
                    a.steps,
                    a.plane_side_tests,
                    a.flops,
                    a.dict_ops,
                    a.key_comparisons,
                    a.point_moves,
                    a.points_discarded
                ),
                (
                    b.steps,
                    b.plane_side_tests,
                    b.flops,
                    b.dict_ops,
                    b.key_comparisons,
                    b.point_moves,
                    b.points_discarded
                ),
                "{name} {threads}: totals"
            );
            check_snapshot(&par.last()).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
    }
    for d in Distribution::ALL {
        let pts = d.points(2500, 3);
        same::<Lean>(&d.to_string(), &pts);
    }
    for (name, pts) in degenerate_families() {
        same::<Lean>(name, &pts);
    }
    same::<ComplexStore<ptri_complex::backend::RbTree>>(
        "in-ball on the complex",
        &Distribution::InBall.points(3000, 4),
    );
    // a few steps at a time (rounds cut short by the steps asked for, their candidates put back)
    let pts = Distribution::OnSphere.points(3000, 5);
    let serial = run::<Lean>(&pts, 1).unwrap();
    let opts = BuildOptions { seed: 9, retention: Retention::every(5).unwrap(), light: Light::Priority };
    let Started::Construction(mut c) = start_build_on::<Lean>(pts.clone(), &opts).unwrap() else { panic!("3D") };
    c.set_threads(2);
    c.set_rounds(true);
    while c.advance(37).unwrap() > 0 {}
    let par = c.finish().unwrap();
    assert_eq!(par.len(), serial.len());
    for k in 1..serial.len() {
        assert_eq!(serial.record(k).unwrap().light, par.record(k).unwrap().light, "37 at a time: step {k}");
    }
    assert_eq!(serial.step_counters(), par.step_counters(), "37 at a time: counters");
}

/// A history's full file with its build time (the one figure a schedule may change) zeroed and
/// its checksum left off: the store, word for word.
fn file_but_time(h: &History) -> Vec<u8> {
    let mut f = h.save();
    let t = h.stats().build_ms.to_bits().to_le_bytes();
    let at = f.windows(8).rposition(|w| w == t).expect("the build time is in the file");
    f[at..at + 8].fill(0);
    f.truncate(f.len() - 4);
    f
}

/// On two threads (each step planned on a mirror of the surface, made on the store by a thread
/// apart) a build is the serial build, word for word: its full file (every version's trie and
/// lists, the point lists, records, per-step counters, totals) equals the one-thread build's,
/// for every light, on the five distributions and the degenerate families, keeping every
/// version, every fifth or none, built in one go or a few steps at a time.
#[test]
fn the_store_written_apart_is_the_serial_builds_store() {
    use ptri_hull::{Light, Started, start_build};
    fn run(pts: &[Point], light: Light, retention: Retention, threads: usize, slice: usize) -> Option<History> {
        let opts = BuildOptions { seed: 11, retention, light };
        match start_build(pts.to_vec(), &opts).unwrap() {
            Started::Construction(mut c) => {
                c.set_threads(threads);
                while c.advance(slice).unwrap() > 0 {}
                Some(c.finish().unwrap())
            }
            Started::Degenerate(_) => None,
        }
    }
    let mut sets: Vec<(String, Vec<Point>)> =
        Distribution::ALL.iter().map(|d| (d.to_string(), d.points(3000, 7))).collect();
    sets.extend(degenerate_families().into_iter().map(|(n, p)| (n.to_string(), p)));
    let mut checked = 0;
    for (name, pts) in &sets {
        for light in [Light::Random, Light::Priority, Light::Furthest] {
            for (retention, slice) in
                [(Retention::FULL, usize::MAX), (Retention::every(5).unwrap(), 37), (Retention::None, 1000)]
            {
                let Some(serial) = run(pts, light, retention, 1, usize::MAX) else { continue };
                let apart = run(pts, light, retention, 2, slice).unwrap();
                assert_eq!(apart.stats().plane_side_tests, serial.stats().plane_side_tests, "{name} {light:?}: tests");
                assert!(
                    file_but_time(&apart) == file_but_time(&serial),
                    "{name} {light:?} {retention:?}: the file of the build on two threads differs"
                );
                check_snapshot(&apart.last()).unwrap_or_else(|e| panic!("{name}: {e}"));
                checked += 1;
            }
        }
    }
    assert!(checked >= 3 * 3 * 5, "only {checked} builds compared");
}

/// A watched build (`Construction::set_watch`) is the unwatched build, word for word, on one
/// thread, with its store apart and in rounds; its watch counts the points it considered, and a
/// stop ends it after a whole step with `HullError::Cancelled` — from this thread before a call,
/// or from another while it builds — its steps so far the unwatched build's.
#[test]
fn a_watch_follows_a_build_and_stops_it() {
    use ptri_hull::{LOOK_EVERY, Light, Started, Watch, start_build};
    use std::sync::Arc;
    let pts = Distribution::OnSphere.points(20_000, 3);
    let start = |threads: usize, rounds: bool| {
        let opts = BuildOptions { seed: 5, retention: Retention::FULL, light: Light::Priority };
        let Started::Construction(mut c) = start_build(pts.clone(), &opts).unwrap() else { panic!("3D") };
        c.set_threads(threads);
        c.set_rounds(rounds);
        c
    };
    let plain = start(1, false).finish().unwrap();
    for (threads, rounds) in [(1, false), (2, false), (2, true)] {
        let how = format!("{threads} threads, rounds {rounds}");
        // watched to its end: the same file; every point considered
        let w = Watch::new();
        let mut c = start(threads, rounds);
        c.set_watch(Some(Arc::clone(&w)));
        let h = c.finish().unwrap();
        assert!(file_but_time(&h) == file_but_time(&plain), "{how}: a watched build differs");
        let st = h.stats();
        assert!(w.considered() > 0 && w.considered() <= st.steps + st.points_discarded, "{how}: {}", w.considered());
        // stopped between two calls: the next call stops before its first step
        let w = Watch::new();
        let mut c = start(threads, rounds);
        c.set_watch(Some(Arc::clone(&w)));
        assert_eq!(c.advance(1000).unwrap(), 1000);
        w.stop();
        assert_eq!(c.advance(usize::MAX), Err(HullError::Cancelled { steps: 1000 }), "{how}");
        let part = c.finish_here();
        assert_eq!(part.len(), 1001);
        for k in (0..part.len()).step_by(97) {
            assert_eq!(part.snapshot(k).unwrap().faces(), plain.snapshot(k).unwrap().faces(), "{how}: version {k}");
        }
        // stopped from another thread once it has considered 5,000 points
        let w = Watch::new();
        let mut c = start(threads, rounds);
        c.set_watch(Some(Arc::clone(&w)));
        let watcher = {
            let w = Arc::clone(&w);
            std::thread::spawn(move || {
                while w.considered() < 5000 {
                    std::thread::yield_now();
                }
                w.stop();
            })
        };
        let Err(HullError::Cancelled { steps }) = c.advance(usize::MAX) else { panic!("{how}: not stopped") };
        watcher.join().unwrap();
        assert!(steps >= 4000 && steps < plain.len() - 1, "{how}: {steps}");
        if !rounds {
            assert_eq!(steps % LOOK_EVERY, 0, "{how}: stopped between looks");
        }
        let part = c.finish_here();
        assert_eq!(part.last().faces(), plain.snapshot(steps).unwrap().faces(), "{how}");
        assert!(HullError::Cancelled { steps }.to_string().contains("cancelled after"));
    }
}
