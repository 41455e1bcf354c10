//! Delaunay histories as files: every version of the four families, a fork tree, and bad files.

use ptri_delaunay::{Built, Delaunay, DelaunayError, DelaunayStats, Edit, Family, Retention, build};
use ptri_geom::file::FileError;

fn planar(f: Family, n: usize, retention: Retention) -> Delaunay {
    match build(f.points(n, 3), retention).unwrap() {
        Built::Planar(d) => d,
        Built::Degenerate(_) => panic!("degenerate"),
    }
}

fn same(a: &Delaunay, b: &Delaunay, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}");
    assert_eq!(a.points()[..], b.points()[..], "{what}");
    // every counter (the build time of another build of the same steps differs)
    let counts = |d: &Delaunay| DelaunayStats { build_ms: 0.0, ..d.stats() };
    assert_eq!(counts(a), counts(b), "{what}");
    assert_eq!(a.duplicates(), b.duplicates(), "{what}");
    assert_eq!(a.dropped(), b.dropped(), "{what}");
    assert_eq!(a.parent().map(|p| p.1), b.parent().map(|p| p.1), "{what}");
    for k in 0..a.len() {
        let (x, y) = (a.snapshot(k).unwrap(), b.snapshot(k).unwrap());
        assert_eq!(x.triangles(), y.triangles(), "{what}: version {k}");
        assert_eq!(x.hull(), y.hull(), "{what}: version {k}");
        assert_eq!(a.pending(k).unwrap(), b.pending(k).unwrap(), "{what}: version {k}");
        assert_eq!(a.inserted(k).unwrap(), b.inserted(k).unwrap(), "{what}: version {k}");
    }
}

#[test]
fn every_version_of_the_four_families_comes_back() {
    for f in Family::ALL {
        for retention in [Retention::FULL, "every:5".parse().unwrap()] {
            let d = planar(f, 400, retention);
            let file = d.save();
            let back = Delaunay::load(&file).unwrap();
            same(&d, &back, &format!("{} {retention:?}", f.name()));
            assert_eq!(d.stats().build_ms.to_bits(), back.stats().build_ms.to_bits());
            assert_eq!(back.save(), file);
        }
    }
}

#[test]
fn a_fork_tree_comes_back_sharing_its_past() {
    let d = planar(Family::Uniform, 600, Retention::FULL);
    let pending = d.pending(200).unwrap();
    let a =
        d.fork(200, &Edit { add_points: vec![[0.5, 0.5], [2.0, 2.0]], remove_points: pending[..10].to_vec() }).unwrap();
    let b = a.fork(300, &Edit::default()).unwrap();
    let tree = [d.clone(), a.clone(), b.clone()];
    let file = Delaunay::save_all(&tree);
    let back = Delaunay::load_all(&file).unwrap();
    for (i, (x, y)) in tree.iter().zip(&back).enumerate() {
        same(x, y, &format!("future {i}"));
    }
    let apart: usize = tree.iter().map(|t| t.save().len()).sum();
    assert!(file.len() * 2 < apart, "tree {} bytes, apart {apart}", file.len());
    let again = back[0]
        .fork(200, &Edit { add_points: vec![[0.5, 0.5], [2.0, 2.0]], remove_points: pending[..10].to_vec() })
        .unwrap();
    same(&a, &again, "a fork of the loaded root");
}

#[test]
fn bad_delaunay_files_are_named() {
    let d = planar(Family::Gaussian, 300, Retention::FULL);
    let file = d.save();
    let err = |b: &[u8]| match Delaunay::load(b) {
        Err(DelaunayError::File(e)) => e,
        Err(e) => panic!("not a file error: {e}"),
        Ok(_) => panic!("a bad file loaded"),
    };
    assert!(matches!(err(&file[..file.len() / 2]), FileError::Truncated { .. }));
    assert_eq!(err(b"0 0\n1 1\n"), FileError::BadMagic);
    let mut k = file.clone();
    k[12] = 1;
    assert_eq!(err(&k).to_string(), "a hull history file, not a Delaunay history");
    let mut f = file.clone();
    f[file.len() / 2] ^= 8;
    assert!(matches!(err(&f), FileError::Checksum { .. }));
    let mut rng = ptri_geom::SplitMix64::new(9);
    let (mut refused, mut loaded) = (0, 0);
    for _ in 0..1500 {
        let mut f = file.clone();
        for _ in 0..=rng.below(2) {
            let i = 28 + rng.below(f.len() - 32);
            f[i] = if rng.below(2) == 0 { f[i] ^ (1 << rng.below(8)) } else { rng.next_u64() as u8 };
        }
        match Delaunay::load_all_unchecked(&f) {
            Err(DelaunayError::File(_)) => refused += 1,
            Err(e) => panic!("not a file error: {e}"),
            Ok(all) => {
                loaded += 1;
                for d in all {
                    for k in [0, d.len() / 2, d.len() - 1] {
                        if let Ok(s) = d.snapshot(k) {
                            let _ = (s.triangles(), s.hull(), s.vertices());
                        }
                        let _ = d.pending(k);
                    }
                }
            }
        }
    }
    assert!(refused > 0 && loaded > 0, "refused {refused}, loaded {loaded}");
}
