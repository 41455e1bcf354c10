//! The Delaunay on two threads (each insertion planned on a mirror of the triangulation, made on
//! the store by a thread apart) is the serial build, word for word.

use ptri_delaunay::{Built, Delaunay, DelaunayError, Family, Point, Retention, build_on};

fn planar(pts: &[Point], retention: Retention, threads: usize) -> Delaunay {
    match build_on(pts.to_vec(), retention, None, threads, &mut ptri_delaunay::no_progress).unwrap().0 {
        Built::Planar(d) => d,
        Built::Degenerate(_) => panic!("degenerate"),
    }
}

/// The saved file with the build time (the only figure that may differ) zeroed.
fn file_but_time(d: &Delaunay) -> Vec<u8> {
    let mut f = d.save();
    let t = d.stats().build_ms.to_bits().to_le_bytes();
    let at = f.windows(8).rposition(|w| w == t).expect("the build time is in the file");
    f[at..at + 8].fill(0);
    // the checksum covers the time
    f.truncate(f.len() - 4);
    f
}

/// Every family (the ties, duplicates and collinear runs of `degenerate` and `grid` included),
/// keeping every version, every fifth or only the last: the whole file (every kept version's
/// trie and lists, the steps, duplicates, every counter) equals the one-thread build's, and so
/// does every version read back, kept or rebuilt.
#[test]
fn the_store_written_apart_is_the_serial_builds_store() {
    assert!(ptri_geom::apart::available() || std::thread::available_parallelism().map_or(1, usize::from) == 1);
    let mut compared = 0;
    for f in Family::ALL {
        for n in [3, 50, 3000] {
            let pts = f.points(n, 11);
            if matches!(
                build_on(pts.clone(), Retention::None, None, 1, &mut ptri_delaunay::no_progress).unwrap().0,
                Built::Degenerate(_)
            ) {
                continue;
            }
            for retention in [Retention::FULL, "every:5".parse().unwrap(), Retention::None] {
                let (one, two) = (planar(&pts, retention, 1), planar(&pts, retention, 2));
                assert!(
                    file_but_time(&one) == file_but_time(&two),
                    "{} n={n} {retention:?}: the file of the build on two threads differs",
                    f.name()
                );
                for k in (0..one.len()).step_by(97).chain([one.len() - 1]) {
                    let (a, b) = (one.snapshot(k).unwrap(), two.snapshot(k).unwrap());
                    assert_eq!(a.triangles(), b.triangles(), "{} n={n} version {k}", f.name());
                }
                compared += 1;
            }
        }
    }
    assert!(compared >= 4 * 2 * 3, "only {compared} builds compared");
}

/// A fork of a two-thread build goes on as a fork of the serial one; a budget stops both with
/// the error that says so, every version made kept; zero threads is refused by name.
#[test]
fn forks_budgets_and_bad_thread_counts() {
    let pts = Family::Uniform.points(4000, 5);
    let (one, two) = (planar(&pts, Retention::FULL, 1), planar(&pts, Retention::FULL, 2));
    let edit = ptri_delaunay::Edit { add_points: vec![[0.5, 0.5], [0.25, 0.75]], remove_points: vec![3999] };
    let (a, b) = (one.fork(1000, &edit).unwrap(), two.fork(1000, &edit).unwrap());
    assert_eq!(a.last().triangles(), b.last().triangles());
    for max in [2_500_000u64, 4_500_000] {
        let (built, stopped) =
            build_on(pts.clone(), Retention::FULL, Some(max), 2, &mut ptri_delaunay::no_progress).unwrap();
        let Some(DelaunayError::OverBudget { steps, .. }) = stopped else { panic!("{max}: not stopped") };
        let Built::Planar(d) = built else { panic!("degenerate") };
        assert_eq!(d.len(), steps + 1);
        assert!(steps > 0 && steps < pts.len(), "{max}: {steps} steps");
        // every version it made is the serial build's
        for k in (0..d.len()).step_by(101) {
            assert_eq!(d.snapshot(k).unwrap().triangles(), one.snapshot(k).unwrap().triangles(), "{max}: {k}");
        }
    }
    let e = build_on(pts, Retention::FULL, None, 0, &mut ptri_delaunay::no_progress).err().unwrap();
    assert_eq!(e, DelaunayError::NoThread);
    assert!(e.to_string().contains("threads 0"), "{e}");
}

/// A progress callback that asks to stop ends the build there, on one thread and on two: the
/// error names how far it got, and the callback is not called again.
#[test]
fn progress_can_stop_a_build() {
    use std::ops::ControlFlow;
    let pts = Family::Gaussian.points(30_000, 3);
    for threads in [1, 2] {
        let mut calls = Vec::new();
        let r = build_on(pts.clone(), Retention::FULL, None, threads, &mut |done, total| {
            calls.push((done, total));
            if done >= 16_384 { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
        });
        let e = r.err().expect("stopped");
        assert_eq!(e, DelaunayError::Cancelled { inserted: 16_384 }, "{threads} threads");
        assert!(e.to_string().contains("cancelled after 16384 points"), "{e}");
        assert_eq!(calls.iter().map(|c| c.0).collect::<Vec<_>>(), [8192, 16_384], "{threads} threads");
        // a callback that never stops it sees the end
        let mut last = (0, 0);
        build_on(pts.clone(), Retention::None, None, threads, &mut |done, total| {
            last = (done, total);
            ControlFlow::Continue(())
        })
        .unwrap();
        assert_eq!(last.0, last.1);
        assert!(last.1 > 29_000, "{last:?}");
    }
}
