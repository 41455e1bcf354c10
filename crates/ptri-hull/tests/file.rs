//! Histories as files: every version of a loaded history is the saved one's, forks come back as
//! a tree sharing its past, and every kind of bad file gets its message (never a panic).

use ptri_geom::file::FileError;
use ptri_hull::verify::check_snapshot;
use ptri_hull::{
    BuildOptions, Distribution, Edit, History, Hull, HullError, HullStats, Light, Point, Retention, build,
};

fn polytope(pts: Vec<Point>, seed: u64, retention: Retention, light: Light) -> History {
    match build(pts, &BuildOptions { seed, retention, light }).unwrap() {
        Hull::Polytope(h) => h,
        Hull::Degenerate(d) => panic!("degenerate {d:?}"),
    }
}

/// Everything a user can read of a history, version by version.
fn same_history(a: &History, b: &History, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: versions");
    assert_eq!(a.points()[..], b.points()[..], "{what}: points");
    assert_eq!(a.center().map(f64::to_bits), b.center().map(f64::to_bits), "{what}: center");
    assert_eq!(a.seed(), b.seed(), "{what}");
    assert_eq!(a.retention(), b.retention(), "{what}");
    assert_eq!(a.light(), b.light(), "{what}");
    assert_eq!(a.edit_summary(), b.edit_summary(), "{what}");
    // every counter; the build's wall time too, unless it is another build of the same steps
    let time = |h: &History| HullStats { build_ms: 0.0, ..h.stats() };
    assert_eq!(time(a), time(b), "{what}: counters");
    assert_eq!(a.step_counters(), b.step_counters(), "{what}: step counters");
    assert_eq!(a.initial_discarded(), b.initial_discarded(), "{what}");
    assert_eq!(a.parent().map(|(_, s)| s), b.parent().map(|(_, s)| s), "{what}: fork step");
    for k in 0..a.len() {
        let (x, y) = (a.snapshot(k).unwrap(), b.snapshot(k).unwrap());
        assert_eq!(x.faces(), y.faces(), "{what}: faces at step {k}");
        assert_eq!(x.pending(), y.pending(), "{what}: pending points at step {k}");
        assert_eq!(x.vertices(), y.vertices(), "{what}: vertices at step {k}");
        if k % 16 == 0 || k + 1 == a.len() {
            assert_eq!(x.point_states(), y.point_states(), "{what}: point states at step {k}");
        }
        if k > 0 {
            assert_eq!(a.record(k).unwrap(), b.record(k).unwrap(), "{what}: record {k}");
        }
    }
    assert_eq!(a.diff(0, a.len() - 1).unwrap(), b.diff(0, b.len() - 1).unwrap(), "{what}: diff");
}

#[test]
fn every_version_of_the_five_distributions_comes_back() {
    for (i, d) in Distribution::ALL.iter().enumerate() {
        for (retention, light) in [
            (Retention::FULL, Light::Random),
            ("every:7".parse().unwrap(), Light::Random),
            (Retention::None, Light::Priority),
        ] {
            let h = polytope(d.points(600, i as u64 + 1), 3, retention, light);
            let file = h.save();
            let back = History::load(&file).unwrap();
            same_history(&h, &back, &format!("{d:?} {retention:?}"));
            assert_eq!(h.stats().build_ms.to_bits(), back.stats().build_ms.to_bits());
            // saved again, the loaded history writes the very same bytes
            assert_eq!(back.save(), file, "{d:?}: the file of the loaded history");
            check_snapshot(&back.last()).unwrap();
        }
    }
}

/// The hard inputs: a lattice (coplanar and collinear runs), every point twice, and coordinates
/// beyond 2^±100 (scaled by a power of two inside).
fn hard_inputs() -> [(&'static str, Vec<Point>); 3] {
    let mut lattice = Vec::new();
    for i in 0..6 {
        for j in 0..6 {
            for k in 0..6 {
                lattice.push([f64::from(i), f64::from(j), f64::from(k)]);
            }
        }
    }
    let mut dup = Distribution::OnSphere.points(300, 4);
    dup.extend_from_within(..);
    let huge: Vec<Point> = Distribution::InBall.points(500, 2).into_iter().map(|p| p.map(|x| x * 1e200)).collect();
    [("lattice", lattice), ("duplicates", dup), ("1e200", huge)]
}

#[test]
fn the_degenerate_families_come_back() {
    for (name, pts) in hard_inputs() {
        let h = polytope(pts, 1, Retention::FULL, Light::Random);
        let back = History::load(&h.save()).unwrap();
        same_history(&h, &back, name);
    }
}

#[test]
fn a_fork_tree_comes_back_a_tree_sharing_its_past() {
    let pts = Distribution::OnSphere.points(1200, 2);
    let root = polytope(pts.clone(), 1, Retention::FULL, Light::Random);
    let k = 200;
    let pending: Vec<u32> = root.snapshot(k).unwrap().pending().iter().map(|p| p.0).take(40).collect();
    let reseeded = root.fork(k, &Edit { reseed: Some(9), ..Edit::default() }).unwrap();
    let extra: Vec<Point> = Distribution::InBall.points(100, 7).into_iter().map(|p| p.map(|x| x * 1.3)).collect();
    let edited =
        root.fork(k, &Edit { remove_points: pending[..20].to_vec(), add_points: extra, ..Edit::default() }).unwrap();
    let grandchild = edited.fork(k + 60, &Edit { reseed: Some(3), ..Edit::default() }).unwrap();
    let (union, _) = root.union_with(500, &edited.snapshot(k + 10).unwrap()).unwrap();
    let tree = [root.clone(), reseeded.clone(), edited.clone(), grandchild.clone(), union.clone()];
    let file = History::save_all(&tree);
    let back = History::load_all(&file).unwrap();
    assert_eq!(back.len(), tree.len());
    for (i, (a, b)) in tree.iter().zip(&back).enumerate() {
        same_history(a, b, &format!("future {i}"));
    }
    // the tree: parents are the loaded histories, the shared past the same stored versions
    let (p, s) = back[3].parent().unwrap();
    assert_eq!((p.id(), s), (back[2].id(), k + 60));
    assert_eq!(back[2].parent().map(|(p, _)| p.id()), Some(back[0].id()));
    for j in [0, 100, k] {
        assert!(back[1].snapshot(j).unwrap().shares_storage_with(&back[0].snapshot(j).unwrap()), "step {j}");
    }
    // the shared arenas are written once: the tree's file is far smaller than its five files
    let apart: usize = tree.iter().map(|h| h.save().len()).sum();
    assert!(file.len() * 2 < apart, "tree file {} bytes, apart {apart}", file.len());
    // a fork of a loaded history is the fork of the saved one
    let again = back[0].fork(k, &Edit { reseed: Some(9), ..Edit::default() }).unwrap();
    same_history(&reseeded, &again, "a fork of the loaded root");
    // a single future's file holds its ancestors
    let alone = History::load(&grandchild.save()).unwrap();
    same_history(&grandchild, &alone, "the grandchild alone");
    assert_eq!(alone.parent().unwrap().0.parent().map(|(_, s)| s), Some(k));
}

fn file_error(bytes: &[u8]) -> FileError {
    match History::load(bytes) {
        Err(HullError::File(e)) => e,
        Err(e) => panic!("not a file error: {e}"),
        Ok(_) => panic!("a bad file loaded"),
    }
}

#[test]
fn every_kind_of_bad_file_is_named() {
    let h = polytope(Distribution::InBall.points(400, 5), 1, Retention::FULL, Light::Random);
    let file = h.save();
    // truncated anywhere
    for cut in [0, 3, 8, 27, 31, file.len() / 2, file.len() - 1] {
        let e = file_error(&file[..cut]);
        assert!(matches!(e, FileError::Truncated { .. }), "cut at {cut}: {e}");
        assert!(e.to_string().starts_with("truncated history file"), "{e}");
    }
    // another file altogether
    assert_eq!(file_error(b"solid cube\nfacet normal 0 0 1\n endfacet\nendsolid"), FileError::BadMagic);
    assert!(file_error(b"OFF\n4 4 0\n").to_string().contains("not a ptri history file"));
    // another format version, another kind
    let mut v = file.clone();
    v[8] = 2;
    assert_eq!(file_error(&v).to_string(), "history file format version 2: this ptri reads version 1");
    let mut t = file.clone();
    t[12] = 2;
    assert_eq!(file_error(&t).to_string(), "a terrain history file, not a hull history");
    // a flipped byte anywhere in the body or the checksum
    for i in (28..file.len()).step_by(file.len() / 97 + 1).chain([file.len() - 1]) {
        let mut f = file.clone();
        f[i] ^= 0x04;
        let e = file_error(&f);
        assert!(matches!(e, FileError::Checksum { .. }), "byte {i}: {e}");
        assert!(e.to_string().contains("damaged history file"), "{e}");
    }
    // a valid header (and checksum) over garbage
    let mut rng = ptri_geom::SplitMix64::new(7);
    for len in [0usize, 4, 100, 5000] {
        let body: Vec<u8> = (0..len).map(|_| rng.next_u64() as u8).collect();
        let mut f = file[..20].to_vec();
        f.extend_from_slice(&(len as u64).to_le_bytes());
        f.extend_from_slice(&body);
        let c = ptri_geom::file::crc32(&f);
        f.extend_from_slice(&c.to_le_bytes());
        let e = file_error(&f);
        assert!(matches!(e, FileError::Malformed(_)), "garbage of {len} bytes: {e}");
    }
    // the history saved is unchanged by it all
    assert_eq!(h.save(), file);
}

/// Bytes changed past the checksum (as a deliberately made file would be): the body's own
/// checks refuse it or the history loads and reads without a panic.
#[test]
fn changed_bodies_are_refused_or_read_safely() {
    // every version kept: reading runs no step (a replay or a fork of a deliberately changed file
    // runs the geometry on whatever it says)
    let h = polytope(Distribution::BordHeavy.points(300, 3), 2, Retention::FULL, Light::Random);
    let file = h.save();
    let mut rng = ptri_geom::SplitMix64::new(11);
    let (mut refused, mut loaded) = (0, 0);
    for _ in 0..2000 {
        let mut f = file.clone();
        for _ in 0..=rng.below(3) {
            let i = 28 + rng.below(f.len() - 32);
            f[i] = match rng.below(4) {
                0 => 0,
                1 => 0xff,
                2 => f[i] ^ (1 << rng.below(8)),
                _ => rng.next_u64() as u8,
            };
        }
        match History::load_all_unchecked(&f) {
            Err(HullError::File(_)) => refused += 1,
            Err(e) => panic!("not a file error: {e}"),
            Ok(all) => {
                loaded += 1;
                for h in all {
                    for k in 0..h.len() {
                        if let Ok(s) = h.snapshot(k) {
                            let _ = (s.faces(), s.pending(), s.point_states());
                        }
                        let _ = h.record(k.max(1));
                        let _ = h.diff(0, k);
                    }
                }
            }
        }
    }
    assert!(refused > 0 && loaded > 0, "refused {refused}, loaded {loaded}");
}

/// The compact variant: the input, the options and one sign per plane-side test; read back by
/// replaying the build's dictionary work on those signs, it is the same history, word for word.
#[test]
fn compact_files_replay_every_version_word_for_word() {
    for (i, d) in Distribution::ALL.iter().enumerate() {
        for (retention, light) in [
            (Retention::FULL, Light::Random),
            ("every:7".parse().unwrap(), Light::Random),
            (Retention::None, Light::Priority),
        ] {
            let h = polytope(d.points(600, i as u64 + 1), 3, retention, light);
            let compact = h.save_compact().unwrap();
            let back = History::load(&compact).unwrap();
            let what = format!("compact {d:?} {retention:?}");
            same_history(&h, &back, &what);
            // the very store: its full file is the saved history's, byte for byte
            let full = h.save();
            assert_eq!(back.save(), full, "{what}: the full file of the replayed history");
            assert!(compact.len() * 4 < full.len(), "{what}: compact {} bytes, full {}", compact.len(), full.len());
            assert_eq!(back.save_compact().unwrap(), compact, "{what}: saved compactly again");
        }
    }
}

#[test]
fn compact_files_of_hard_inputs_and_partial_builds_replay() {
    for (name, pts) in hard_inputs() {
        let h = polytope(pts, 1, Retention::FULL, Light::Random);
        let back = History::load(&h.save_compact().unwrap()).unwrap();
        same_history(&h, &back, name);
        assert_eq!(back.save(), h.save(), "{name}");
    }
    // a build stopped part way (its last version has points pending)
    let pts = Distribution::EqHeavy.points(800, 6);
    let ptri_hull::Started::Construction(mut c) =
        ptri_hull::start_build(pts, &BuildOptions { seed: 4, ..BuildOptions::default() }).unwrap()
    else {
        panic!("degenerate")
    };
    c.advance(150).unwrap();
    let part = c.finish_here();
    assert!(!part.last().is_complete());
    let back = History::load(&part.save_compact().unwrap()).unwrap();
    same_history(&part, &back, "a partial build");
    assert!(!back.last().is_complete());
}

#[test]
fn what_the_compact_file_cannot_hold_is_named_and_bad_compact_files_are_refused() {
    let pts = Distribution::OnSphere.points(500, 2);
    let root = polytope(pts.clone(), 1, Retention::FULL, Light::Random);
    let fork = root.fork(100, &Edit { reseed: Some(9), ..Edit::default() }).unwrap();
    let e = fork.save_compact().unwrap_err();
    assert!(matches!(e, HullError::NoCompact(_)) && e.to_string().contains("future"), "{e}");
    let furthest = polytope(pts, 1, Retention::FULL, Light::Furthest);
    let e = furthest.save_compact().unwrap_err();
    assert!(e.to_string().contains("furthest"), "{e}");
    // truncated, flipped: named as for the full file
    let file = root.save_compact().unwrap();
    for cut in [31, file.len() / 2, file.len() - 1] {
        assert!(matches!(file_error(&file[..cut]), FileError::Truncated { .. }), "cut at {cut}");
    }
    let mut f = file.clone();
    f[file.len() / 2] ^= 1;
    assert!(matches!(file_error(&f), FileError::Checksum { .. }));
    // past the checksum: a changed sign, a lost sign, a changed count, every one refused with
    // its message or replayed into some history that reads without a panic
    let mut rng = ptri_geom::SplitMix64::new(5);
    let (mut refused, mut loaded) = (0, 0);
    for _ in 0..std::env::var("PTRI_FLIPS").map_or(300, |v| v.parse().unwrap()) {
        let mut f = file.clone();
        let i = 28 + rng.below(f.len() - 32);
        f[i] ^= 1 << rng.below(8);
        match History::load_all_unchecked(&f) {
            Err(HullError::File(e)) => {
                assert!(!e.to_string().is_empty());
                refused += 1;
            }
            Err(e) => panic!("not a file error: {e}"),
            Ok(all) => {
                for h in all {
                    let _ = h.last().faces();
                }
                loaded += 1;
            }
        }
    }
    assert!(refused > 0, "{refused} refused, {loaded} loaded");
}

/// What the fuzzer found in the compact loader, kept: each is refused with a file error (a tape
/// that made the surface non-manifold panicked in the push; a discard count overflowed).
#[test]
fn the_fuzzers_compact_findings_are_refused() {
    for name in ["compact-non-manifold-tape", "compact-discard-count-overflow"] {
        let bytes = std::fs::read(format!("{}/tests/fuzz-found/{name}.ptrih", env!("CARGO_MANIFEST_DIR"))).unwrap();
        match History::load_all_unchecked(&bytes) {
            Err(HullError::File(e)) => assert!(!e.to_string().is_empty(), "{name}"),
            Err(e) => panic!("{name}: not a file error: {e}"),
            Ok(_) => panic!("{name}: loaded"),
        }
    }
}
