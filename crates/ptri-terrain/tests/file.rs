//! Terrain histories as files: every version of the three bundled DEMs (and a footnote-6 build
//! with vertices off the grid, and heights beyond 2^±200) comes back, and bad files are named.

use ptri_geom::file::FileError;
use ptri_terrain::verify::check_version;
use ptri_terrain::{Grid, Insert, Limits, Method, PngEncoding, Terrain, read_asc, read_png};
use std::sync::Arc;

fn data(name: &str) -> Vec<u8> {
    std::fs::read(format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

/// Everything a user reads of the two, at every `every`-th version and the last.
fn same(a: &Terrain, b: &Terrain, what: &str, every: usize) {
    assert_eq!(a.len(), b.len(), "{what}: versions");
    assert_eq!(a.levels(), b.levels(), "{what}: every version's figures");
    assert_eq!(a.stats(), b.stats(), "{what}: counters");
    assert_eq!(a.build_ms().to_bits(), b.build_ms().to_bits(), "{what}");
    assert_eq!((a.method(), a.insert()), (b.method(), b.insert()), "{what}");
    assert_eq!(a.grid().heights.len(), b.grid().heights.len(), "{what}");
    assert!(a.grid().heights.iter().zip(&b.grid().heights).all(|(x, y)| x.to_bits() == y.to_bits()), "{what}: heights");
    for k in (0..a.len()).step_by(every).chain([a.len() - 1]) {
        assert_eq!(a.triangles(k), b.triangles(k), "{what}: triangles of version {k}");
        assert_eq!(a.inserted(k), b.inserted(k), "{what}: point of version {k}");
    }
    let last = a.len() - 1;
    assert_eq!(a.mesh(last), b.mesh(last), "{what}: the last mesh");
    check_version(b, last).unwrap();
}

#[test]
fn every_version_of_the_bundled_dems_comes_back() {
    let dems = [
        ("jacksboro.asc", read_asc(&String::from_utf8(data("jacksboro.asc")).unwrap()).unwrap(), 5.0, 13),
        ("bay.png", read_png(&data("bay.png"), PngEncoding::TerrainRgb).unwrap(), 2.0, 211),
        ("fuji.png", read_png(&data("fuji.png"), PngEncoding::TerrainRgb).unwrap(), 10.0, 401),
    ];
    for (name, grid, e, every) in dems {
        let t = Terrain::build(Arc::new(grid), Limits::new(e, usize::MAX, usize::MAX).unwrap());
        let file = t.save();
        let back = Terrain::load(&file).unwrap();
        same(&t, &back, name, every);
        assert_eq!(back.save(), file, "{name}: the loaded terrain's file");
    }
}

#[test]
fn circumcenters_and_huge_heights_come_back() {
    let w = 40;
    let v: Vec<f64> = (0..w * w).map(|i| ((i % w) as f64 * 0.3).sin() * ((i / w) as f64 * 0.2).cos() * 1e250).collect();
    let grid = Arc::new(Grid::new(w, w, v).unwrap());
    let limits = Limits::new(0.0, 300, usize::MAX).unwrap();
    for (method, insert) in [(Some(Method::Lift), Insert::Circumcenter), (Some(Method::Flip), Insert::Sample)] {
        let t = Terrain::build_rules(Arc::clone(&grid), limits, method, insert).unwrap();
        let back = Terrain::load(&t.save()).unwrap();
        same(&t, &back, &format!("{insert:?}"), 1);
    }
}

#[test]
fn bad_terrain_files_are_named() {
    let text = String::from_utf8(data("jacksboro.asc")).unwrap();
    let t = Terrain::build(Arc::new(read_asc(&text).unwrap()), Limits::new(20.0, usize::MAX, usize::MAX).unwrap());
    let file = t.save();
    let err = |b: &[u8]| Terrain::load(b).err().expect("a bad file loaded");
    assert!(matches!(err(&file[..file.len() - 3]), FileError::Truncated { .. }));
    assert_eq!(err(b"ncols 3\nnrows 3\n"), FileError::BadMagic);
    let mut hull = file.clone();
    hull[12] = 1;
    assert_eq!(err(&hull).to_string(), "a hull history file, not a terrain history");
    let mut flipped = file.clone();
    flipped[file.len() / 3] ^= 0x20;
    assert!(matches!(err(&flipped), FileError::Checksum { .. }));
    // changed bodies past the checksum: refused, or read without a panic
    let mut rng = ptri_geom::SplitMix64::new(5);
    let (mut refused, mut loaded) = (0, 0);
    for _ in 0..600 {
        let mut f = file.clone();
        for _ in 0..=rng.below(2) {
            let i = 28 + rng.below(f.len() - 32);
            f[i] = if rng.below(2) == 0 { f[i] ^ (1 << rng.below(8)) } else { rng.next_u64() as u8 };
        }
        match Terrain::load_unchecked(&f) {
            Err(_) => refused += 1,
            Ok(t) => {
                loaded += 1;
                for k in [0, t.len() / 2, t.len() - 1] {
                    let _ = (t.triangles(k), t.vertices(k), t.level(k), t.inserted(k), t.mesh(k));
                }
            }
        }
    }
    assert!(refused > 0 && loaded > 0, "refused {refused}, loaded {loaded}");
}
