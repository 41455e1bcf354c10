//! Greedy insertion: the Delaunay property and the error figures checked exactly at many versions,
//! the persistent and spade backends agreeing, real and synthetic grids, and bad files.

use ptri_complex::backend::Trie;
use ptri_terrain::verify::check_version;
use ptri_terrain::{
    Grid, GridError, Insert, Limits, Method, PngEncoding, Terrain, TerrainBuild, read_asc, read_png, reference,
    spade_baseline,
};
use std::sync::Arc;

fn data(name: &str) -> Vec<u8> {
    std::fs::read(format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

fn check_many(t: &Terrain, every: usize) {
    for k in (0..t.len()).step_by(every.max(1)).chain([t.len() - 1]) {
        check_version(t, k).unwrap_or_else(|e| panic!("version {k}: {e}"));
    }
}

/// The three bundled DEMs, by file name.
fn dems() -> [(&'static str, Arc<Grid>); 3] {
    [
        ("jacksboro.asc", Arc::new(read_asc(&String::from_utf8(data("jacksboro.asc")).unwrap()).unwrap())),
        ("bay.png", Arc::new(read_png(&data("bay.png"), PngEncoding::TerrainRgb).unwrap())),
        ("fuji.png", Arc::new(read_png(&data("fuji.png"), PngEncoding::TerrainRgb).unwrap())),
    ]
}

fn synthetic(w: usize, h: usize, f: impl Fn(usize, usize) -> f64) -> Arc<Grid> {
    let v = (0..h).flat_map(|y| (0..w).map(move |x| (x, y))).map(|(x, y)| f(x, y)).collect();
    Arc::new(Grid::new(w, h, v).unwrap())
}

#[test]
fn jacksboro_every_version_is_delaunay_with_true_errors() {
    let g = Arc::new(read_asc(&String::from_utf8(data("jacksboro.asc")).unwrap()).unwrap());
    assert_eq!((g.width, g.height), (403, 344));
    let t = Terrain::build(Arc::clone(&g), Limits { max_error: 5.0, ..Limits::default() });
    check_many(&t, 97);
    let last = t.level(t.len() - 1);
    assert!(last.max_error <= 5.0);
    // monotone in points, and every resolution on demand
    for (k, l) in t.levels().iter().enumerate() {
        assert_eq!(l.points, 4 + k);
    }
    for e in [100.0, 50.0, 20.0, 10.0, 5.0] {
        let k = t.at_error(e);
        assert!(t.level(k).max_error <= e);
        assert!(k == 0 || t.levels()[..k].iter().all(|l| l.max_error > e), "coarsest within {e}");
    }
    assert_eq!(t.at_points(1000), 996);
    let m = t.mesh(500);
    assert_eq!(m.indices.len(), 3 * m.level.triangles);
    assert_eq!(m.positions.len(), 3 * m.level.points);
}

#[test]
fn persistent_and_spade_agree() {
    let g = Arc::new(read_png(&data("bay.png"), PngEncoding::TerrainRgb).unwrap());
    let (lo, hi) = g.range();
    assert!(lo > 10.0 && hi < 300.0, "heights {lo}..{hi}");
    for e in [5.0, 2.0] {
        let t = Terrain::build(Arc::clone(&g), Limits { max_error: e, ..Limits::default() });
        let s = spade_baseline::build(Arc::clone(&g), Limits { max_error: e, ..Limits::default() });
        let p = t.level(t.len() - 1).points as f64;
        // the same algorithm; ties between cocircular samples may be triangulated either way, so the
        // point counts agree closely rather than exactly
        assert!((p - s.points as f64).abs() / p < 0.03, "max error {e}: {p} points vs spade's {}", s.points);
        check_version(&t, t.len() - 1).unwrap();
    }
}

#[test]
fn spade_is_the_delaunay_oracle_on_a_generic_surface() {
    // heights with no symmetry: then the greedy choices coincide and the meshes are the same
    let g = synthetic(65, 49, |x, y| ((x * 7919 + y * 104_729) % 1009) as f64 * 0.01 + (x as f64 * 0.3).sin() * 5.0);
    let t = Terrain::build(Arc::clone(&g), Limits { max_points: 400, ..Limits::default() });
    let s = spade_baseline::build(Arc::clone(&g), Limits { max_points: 400, ..Limits::default() });
    let m = t.mesh(t.len() - 1);
    let mut ours: Vec<[u32; 3]> = m
        .indices
        .chunks_exact(3)
        .map(|c| {
            let mut f = [m.samples[c[0] as usize], m.samples[c[1] as usize], m.samples[c[2] as usize]];
            f.sort_unstable();
            f
        })
        .collect();
    ours.sort_unstable();
    let shared = ours.iter().filter(|f| s.faces.binary_search(f).is_ok()).count();
    assert!(shared as f64 >= 0.97 * ours.len() as f64, "{shared} of {} faces shared with spade", ours.len());
    check_many(&t, 37);
}

#[test]
fn synthetic_grids() {
    let flat = synthetic(33, 17, |_, _| 4.0);
    let t = Terrain::build(flat, Limits::default());
    assert_eq!(t.len(), 1, "a flat grid needs only the corners");
    check_many(&t, 1);
    let spike = synthetic(31, 31, |x, y| if (x, y) == (15, 15) { 100.0 } else { 0.0 });
    let t = Terrain::build(spike, Limits::default());
    check_many(&t, 1);
    assert_eq!(t.level(t.len() - 1).max_error, 0.0);
    let ramp = synthetic(40, 20, |x, y| x as f64 * 2.0 + y as f64);
    let t = Terrain::build(ramp, Limits::default());
    assert_eq!(t.len(), 1, "a plane is exact with two triangles");
    let holes = synthetic(50, 40, |x, y| {
        if (10..20).contains(&x) && (5..30).contains(&y) { f64::NAN } else { ((x * y) as f64).sqrt() }
    });
    let t = Terrain::build(holes, Limits { max_error: 0.5, ..Limits::default() });
    check_many(&t, 11);
    for (w, h) in [(1, 50), (50, 1), (1, 1)] {
        let line = synthetic(w, h, |x, y| (x + y) as f64);
        let t = Terrain::build(line, Limits::default());
        assert_eq!(t.level(0).triangles, 0);
        assert_eq!(t.level(0).points, w * h);
        check_version(&t, 0).unwrap();
    }
    // limits: points and triangles
    let g = synthetic(64, 64, |x, y| ((x as f64) * 0.2).sin() * ((y as f64) * 0.3).cos() * 10.0);
    let t = Terrain::build(Arc::clone(&g), Limits { max_points: 100, ..Limits::default() });
    assert_eq!(t.level(t.len() - 1).points, 100);
    let t = Terrain::build(g, Limits { max_triangles: 150, ..Limits::default() });
    assert!(t.level(t.len() - 1).triangles <= 150);
}

#[test]
fn bad_files_are_typed_errors_naming_where() {
    assert!(matches!(read_asc("ncols 3\nnrows 2\ncellsize 1\n1 2 3\n4 5\n"), Err(GridError::Ascii { line: 5, .. })));
    assert!(matches!(read_asc("ncols 3\nnrows 1\n1 x 3\n"), Err(GridError::Ascii { line: 3, .. })));
    assert!(matches!(read_asc("ncols 3\nbogus 1\n"), Err(GridError::Ascii { line: 2, .. })));
    assert!(matches!(read_asc("1 2 3\n"), Err(GridError::Ascii { line: 1, .. })));
    assert!(matches!(read_asc("ncols 2\nnrows 1\nNODATA_value -9999\n-9999 3\n"), Ok(g) if g.heights[0].is_nan()));
    let png = data("bay.png");
    assert!(matches!(read_png(&png[..png.len() / 2], PngEncoding::TerrainRgb), Err(GridError::Png(_))));
    assert!(matches!(read_png(b"not a png", PngEncoding::Gray), Err(GridError::Png(_))));
    assert!(matches!(read_png(&png, PngEncoding::Gray), Err(GridError::PngFormat(_))));
    assert!(matches!(Grid::new(3, 3, vec![0.0; 8]), Err(GridError::Shape(_))));
    assert!(matches!(Grid::new(2, 1, vec![0.0, f64::INFINITY]), Err(GridError::Shape(_))));
}

/// Found by cargo fuzz: a header whose ncols * nrows overflowed panicked.
#[test]
fn regression_huge_asc_header_is_an_error_not_an_overflow() {
    assert!(matches!(read_asc("ncols 99999999999\nnrows 99999999999\n1\n"), Err(GridError::Ascii { line: 1, .. })));
    assert!(matches!(read_asc("ncols 4294967296\nnrows 4294967296\n1\n"), Err(GridError::Ascii { line: 1, .. })));
    assert!(matches!(read_asc("ncols -3\nnrows 2\n1\n"), Err(GridError::Ascii { line: 1, .. })));
    assert!(matches!(read_asc("ncols 2.5\nnrows 2\n1\n"), Err(GridError::Ascii { line: 1, .. })));
}

/// spade as the Delaunay oracle: spade's triangulation of a version's points is the same mesh as
/// ours, except where four or more points are cocircular (where either diagonal is Delaunay); every
/// triangle we have that spade has not is checked to be such a tie.
#[test]
fn spade_triangulates_each_versions_points_into_the_same_mesh_up_to_cocircular_ties() {
    use spade::{DelaunayTriangulation, Point2, Triangulation};
    let g = Arc::new(read_asc(&String::from_utf8(data("jacksboro.asc")).unwrap()).unwrap());
    let t = Terrain::build(Arc::clone(&g), Limits { max_error: 15.0, ..Limits::default() });
    let uv = |s: u32| -> (f64, f64) { ((s as usize % g.width) as f64, (g.height - 1 - s as usize / g.width) as f64) };
    for k in [10, 200, t.len() / 2, t.len() - 1] {
        let m = t.mesh(k);
        let mut dt: DelaunayTriangulation<Point2<f64>> = DelaunayTriangulation::new();
        let mut sample_of = std::collections::HashMap::new();
        for &s in &m.samples {
            let (u, v) = uv(s);
            let h = dt.insert(Point2::new(u, v)).unwrap();
            sample_of.insert(h, s);
        }
        let key = |mut f: [u32; 3]| {
            f.sort_unstable();
            f
        };
        let theirs: std::collections::HashSet<[u32; 3]> =
            dt.inner_faces().map(|f| key(f.vertices().map(|v| sample_of[&v.fix()]))).collect();
        let ours: Vec<[u32; 3]> = m
            .indices
            .chunks_exact(3)
            .map(|c| [m.samples[c[0] as usize], m.samples[c[1] as usize], m.samples[c[2] as usize]])
            .collect();
        assert_eq!(ours.len(), theirs.len(), "version {k}: triangle counts");
        // our mesh's third vertex across each oriented edge
        let mut across = std::collections::HashMap::new();
        for f in &ours {
            for e in 0..3 {
                across.insert((f[e], f[(e + 1) % 3]), f[(e + 2) % 3]);
            }
        }
        let mut ties = 0;
        for f in &ours {
            if theirs.contains(&key(*f)) {
                continue;
            }
            ties += 1;
            let c = f.map(|s| {
                let (u, v) = uv(s);
                robust::Coord { x: u, y: v }
            });
            // a tie: across one of its edges (the diagonal spade took the other way) our
            // neighbour's far vertex is on this triangle's circle, exactly
            let cocircular = (0..3).any(|e| {
                across.get(&(f[(e + 1) % 3], f[e])).is_some_and(|&q| {
                    let (u, v) = uv(q);
                    robust::incircle(c[0], c[1], c[2], robust::Coord { x: u, y: v }) == 0.0
                })
            });
            assert!(
                cocircular,
                "version {k}: triangle {f:?} is not in spade's triangulation, and no neighbour across an edge \
                 is cocircular with it"
            );
        }
        assert!(ties * 10 < ours.len(), "version {k}: {ties} of {} triangles differ", ours.len());
    }
}

/// The one build on its two stores, the lean one and the paper's complex, takes the same
/// insertions and flips: the same mesh at every version, the same points, triangles and max
/// errors, RMSEs equal to rounding (the complex store's running sum drifts; the lean one's does
/// not), the same orient and incircle tests and flips.
#[test]
fn the_lean_store_makes_the_complex_stores_meshes() {
    let jacksboro = Arc::new(read_asc(&String::from_utf8(data("jacksboro.asc")).unwrap()).unwrap());
    let bay = Arc::new(read_png(&data("bay.png"), PngEncoding::TerrainRgb).unwrap());
    let holes = synthetic(50, 40, |x, y| {
        if (10..20).contains(&x) && (5..30).contains(&y) { f64::NAN } else { ((x * y) as f64).sqrt() }
    });
    let grid = synthetic(33, 33, |x, y| ((x / 4 + y / 4) % 3) as f64); // cocircular ties everywhere
    for (name, g, e) in [("jacksboro", jacksboro, 10.0), ("bay", bay, 2.0), ("holes", holes, 0.1), ("steps", grid, 0.0)]
    {
        let limits = Limits { max_error: e, ..Limits::default() };
        let f = Terrain::build(Arc::clone(&g), limits);
        let r = reference::Terrain::<Trie>::build_on(Arc::clone(&g), limits, None, Insert::Sample).unwrap();
        assert_eq!(f.len(), r.len(), "{name}: versions");
        for k in (0..f.len()).step_by((f.len() / 40).max(1)).chain([f.len() - 1]) {
            let (a, b) = (f.level(k), r.level(k));
            assert_eq!(
                (a.points, a.triangles, a.max_error),
                (b.points, b.triangles, b.max_error),
                "{name} version {k}"
            );
            // the reference's running sum of squares drifts by rounding, relative to the largest
            // sum it has held (version 0's): compared as squares, where that drift lives (the
            // square root magnifies it where the true RMSE is 0)
            let scale = r.level(0).rmse.powi(2);
            assert!(
                (a.rmse.powi(2) - b.rmse.powi(2)).abs() <= 1e-12 * (1.0 + scale),
                "{name} version {k}: rmse {} vs {}",
                a.rmse,
                b.rmse
            );
            assert_eq!(f.mesh(k).indices, r.mesh(k).indices, "{name} version {k}: mesh");
            assert_eq!(f.mesh(k).samples, r.mesh(k).samples, "{name} version {k}: mesh");
        }
        let (a, b) = (f.stats(), r.stats());
        assert_eq!((a.orient_tests, a.incircle_tests, a.flips), (b.orient_tests, b.incircle_tests, b.flips), "{name}");
        // the fast core's record counts its key comparisons too (trie nodes, list entries): per
        // version, growing, the last one the build's
        let last = f.level(f.len() - 1).key_comparisons;
        assert!(
            last > 0 && (1..f.len()).all(|k| f.level(k).key_comparisons >= f.level(k - 1).key_comparisons),
            "{name}"
        );
        assert_eq!(a.key_comparisons, last, "{name}");
        assert!(a.samples_scanned < b.samples_scanned, "{name}: deferred scans scan fewer samples");
        check_version(&f, f.len() - 1).unwrap();
        check_version(&r, r.len() / 2).unwrap();
    }
}

/// Every version is a complete complex of its own: checked exactly at many versions after the
/// build has gone far past them, and the working triangulation always equals the record's.
#[test]
fn versions_stay_complete_and_the_working_state_matches_the_record() {
    let g = Arc::new(read_png(&data("bay.png"), PngEncoding::TerrainRgb).unwrap());
    let mut b = TerrainBuild::new(Arc::clone(&g), Limits { max_error: 1.0, ..Limits::default() });
    while b.advance(97).unwrap() {
        assert!(b.working_matches_record());
    }
    assert!(b.working_matches_record());
    let t = b.finish();
    check_many(&t, (t.len() / 25).max(1));
}

/// A build resumed at version k rebuilds its working state from version k: with the same limits
/// it makes the same versions as the build that went on; with other limits it goes further, and
/// the original's versions are untouched.
#[test]
fn a_build_resumed_at_a_version_goes_on_from_it() {
    let g = Arc::new(read_asc(&String::from_utf8(data("jacksboro.asc")).unwrap()).unwrap());
    let coarse = Terrain::build(Arc::clone(&g), Limits { max_error: 20.0, ..Limits::default() });
    let fine = Terrain::build(Arc::clone(&g), Limits { max_error: 5.0, ..Limits::default() });
    let k = coarse.len() - 1;
    let before: Vec<_> = (0..coarse.len()).step_by(50).map(|j| coarse.mesh(j)).collect();
    let mut b = coarse.resume(k, Limits { max_error: 5.0, ..Limits::default() });
    while b.advance(1000).unwrap() {}
    let resumed = b.finish();
    assert_eq!(resumed.len(), fine.len());
    for j in [0, k / 2, k, k + 1, (k + fine.len()) / 2, fine.len() - 1] {
        assert_eq!(resumed.mesh(j).indices, fine.mesh(j).indices, "version {j}");
        assert_eq!(resumed.level(j).points, fine.level(j).points);
        assert!((resumed.level(j).rmse - fine.level(j).rmse).abs() <= 1e-12 * fine.level(j).rmse);
    }
    check_version(&resumed, resumed.len() - 1).unwrap();
    check_version(&resumed, k + 3).unwrap();
    // the original is as it was
    for (i, j) in (0..coarse.len()).step_by(50).enumerate() {
        assert_eq!(coarse.mesh(j), before[i]);
    }
    check_version(&coarse, k).unwrap();
}

/// The RMSE of a version is its samples' RMSE: the last version of fuji.png at max error 0.2,
/// reached through ~250,000 insertions, against a sum over its triangles from scratch.
#[test]
fn the_rmse_does_not_drift_over_a_long_build() {
    let g = Arc::new(read_png(&data("fuji.png"), PngEncoding::TerrainRgb).unwrap());
    let t = Terrain::build(Arc::clone(&g), Limits { max_error: 0.2, ..Limits::default() });
    let k = t.len() - 1;
    assert!(k > 200_000, "{k} insertions");
    let m = t.mesh(k);
    // from scratch: every valid sample's error against the mesh, by barycentric interpolation in
    // the triangle that owns it, summed in a compensated sum
    let mut sse = 0.0f64;
    let mut c = 0.0f64;
    let valid = g.heights.iter().filter(|h| !h.is_nan()).count() as f64;
    let (w, h) = (g.width as i64, g.height as i64);
    let uv = |s: u32| ((s as i64) % w, h - 1 - (s as i64) / w);
    let mut owned = vec![false; g.heights.len()];
    for f in m.indices.chunks_exact(3) {
        let s = [m.samples[f[0] as usize], m.samples[f[1] as usize], m.samples[f[2] as usize]];
        let p = s.map(uv);
        let z = s.map(|i| g.heights[i as usize]);
        let area = (p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[1].1 - p[0].1) * (p[2].0 - p[0].0);
        let (u0, u1) = (p.iter().map(|q| q.0).min().unwrap(), p.iter().map(|q| q.0).max().unwrap());
        let (v0, v1) = (p.iter().map(|q| q.1).min().unwrap(), p.iter().map(|q| q.1).max().unwrap());
        for v in v0..=v1 {
            for u in u0..=u1 {
                let e: [i64; 3] = std::array::from_fn(|k| {
                    let (a, b) = (p[(k + 1) % 3], p[(k + 2) % 3]);
                    (b.0 - a.0) * (v - a.1) - (b.1 - a.1) * (u - a.0)
                });
                if e.iter().any(|&x| x < 0) {
                    continue;
                }
                let i = ((h - 1 - v) * w + u) as usize;
                if owned[i] {
                    continue; // on a shared edge: counted once
                }
                owned[i] = true;
                let hgt = g.heights[i];
                if hgt.is_nan() {
                    continue;
                }
                let interp = (e[0] as f64 * z[0] + e[1] as f64 * z[1] + e[2] as f64 * z[2]) / area as f64;
                let d = (hgt - interp) * (hgt - interp);
                // Neumaier
                let t = sse + d;
                c += if sse.abs() >= d { (sse - t) + d } else { (d - t) + sse };
                sse = t;
            }
        }
    }
    assert_eq!(owned.iter().filter(|&&o| o).count(), g.heights.len(), "the mesh covers the grid");
    let rmse = ((sse + c) / valid).sqrt();
    let got = t.level(k).rmse;
    assert!((got - rmse).abs() <= 1e-9 * rmse, "rmse {got} against {rmse} from scratch");
}

/// Every finite height works: heights scaled by 2^±600 (and onto subnormals) give the same meshes
/// as the heights themselves, with the errors scaled by exactly the same power of two, and every
/// version checks out exactly.
#[test]
fn every_finite_height_scale_gives_the_same_terrain() {
    let g = Arc::new(read_asc(&String::from_utf8(data("jacksboro.asc")).unwrap()).unwrap());
    let base = Terrain::build(Arc::clone(&g), Limits { max_error: 8.0, ..Limits::default() });
    let last = base.len() - 1;
    for k in [600i32, -600, -1060] {
        let f = |x: f64| x * 2f64.powi(k / 2) * 2f64.powi(k - k / 2);
        let scaled = Arc::new(Grid::new(g.width, g.height, g.heights.iter().map(|&h| f(h)).collect()).unwrap());
        if k == -1060 {
            assert!(scaled.heights.iter().all(|h| *h == 0.0 || h.is_subnormal()));
        }
        let t = Terrain::build(Arc::clone(&scaled), Limits { max_error: f(8.0), ..Limits::default() });
        assert_eq!(t.len(), base.len(), "2^{k}: versions");
        for j in [0, last / 3, last] {
            let (m, m0) = (t.mesh(j), base.mesh(j));
            assert_eq!(m.indices, m0.indices, "2^{k} version {j}");
            // positions in the grid's units: heights as given
            let z: Vec<f64> = m.positions.chunks_exact(3).map(|p| p[2]).collect();
            let z0: Vec<f64> = m0.positions.chunks_exact(3).map(|p| f(p[2])).collect();
            assert_eq!(z, z0, "2^{k} version {j}: mesh heights");
            assert_eq!(t.level(j).max_error, f(base.level(j).max_error), "2^{k} version {j}");
            let (a, b) = (t.level(j).rmse, f(base.level(j).rmse));
            assert!((a - b).abs() <= 1e-12 * b.abs(), "2^{k} version {j}: rmse {a} vs {b}");
        }
        assert!(t.level(last).rmse.is_finite() && t.level(last).rmse > 0.0);
        check_version(&t, last).unwrap();
        check_version(&t, last / 2).unwrap();
    }
}

/// A build with a memory budget stops between two insertions once it holds more, with an error
/// that says how far it got; the versions made stay whole (the same as an unbudgeted build's),
/// and with the budget raised the same build goes on to the end.
#[test]
fn a_build_over_its_memory_budget_stops_and_keeps_what_fit() {
    let g = Arc::new(read_png(&data("bay.png"), PngEncoding::TerrainRgb).unwrap());
    let limits = Limits { max_error: 0.5, ..Limits::default() };
    let full = Terrain::build(Arc::clone(&g), limits);
    let mut b = TerrainBuild::new(Arc::clone(&g), limits);
    let limit = 6_000_000;
    b.set_max_bytes(Some(limit));
    let e = loop {
        match b.advance(50) {
            Ok(true) => {}
            Ok(false) => panic!("a {limit}-byte budget held the whole build ({} bytes)", b.held_bytes()),
            Err(e) => break e,
        }
    };
    assert!(e.held > limit && e.limit == limit && e.versions > 10 && e.versions < full.len(), "{e:?}");
    assert!(e.to_string().starts_with("out of memory budget"), "{e}");
    // still there, and still over: another call stops again at once, without inserting
    let made = b.level().points;
    assert!(b.advance(10).is_err());
    assert_eq!(b.level().points, made);
    // the versions so far, as a terrain: each one the unbudgeted build's
    let mut more = TerrainBuild::new(Arc::clone(&g), limits);
    more.set_max_bytes(Some(limit));
    while let Ok(true) = more.advance(50) {}
    let part = more.finish();
    // where it stops depends on how far the record thread has got (the budget counts what it
    // has recorded, and estimates the rest): about where the first one did
    assert!(part.len() > 10 && part.len() < full.len(), "{} versions", part.len());
    for k in [0, part.len() / 2, part.len() - 1] {
        assert_eq!(part.mesh(k), full.mesh(k), "version {k}");
    }
    check_version(&part, part.len() - 1).unwrap();
    // a raised budget lets the first build go on to the end
    b.set_max_bytes(None);
    while b.advance(1000).unwrap() {}
    let t = b.finish();
    assert_eq!(t.len(), full.len());
    assert_eq!(t.mesh(t.len() - 1), full.mesh(full.len() - 1));
}

/// Any positive cell size whose extent is a double: subnormal and 2^1000 spacings give the same
/// mesh with finite positions; one whose extent overflows is an error naming it.
#[test]
fn every_cell_size_with_a_finite_extent_works() {
    let text = String::from_utf8(data("jacksboro.asc")).unwrap();
    let base = read_asc(&text).unwrap();
    let t0 = Terrain::build(Arc::new(base.clone()), Limits { max_error: 30.0, ..Limits::default() });
    let m0 = t0.mesh(t0.len() - 1);
    for c in [5e-324, 2f64.powi(-1000), 2f64.powi(1000), 1e305] {
        let mut g = base.clone();
        g.set_cell_size(c).unwrap();
        let t = Terrain::build(Arc::new(g), Limits { max_error: 30.0, ..Limits::default() });
        let m = t.mesh(t.len() - 1);
        assert_eq!(m.indices, m0.indices, "cell {c:e}");
        assert!(m.positions.iter().all(|x| x.is_finite()), "cell {c:e}");
        let far = m.positions.chunks_exact(3).map(|p| p[0]).fold(0.0, f64::max);
        assert_eq!(far, 402.0 * c, "cell {c:e}: the east edge");
    }
    let mut g = base.clone();
    let e = g.set_cell_size(1e307).unwrap_err();
    assert!(e.contains("overflows"), "{e}");
    assert_eq!(g.cell_size, base.cell_size, "a refused spacing leaves the grid as it was");
    let header = text.lines().find(|l| l.starts_with("cellsize")).unwrap();
    let e = read_asc(&text.replace(header, "cellsize 1e307")).unwrap_err().to_string();
    assert!(e.contains("line 1") && e.contains("overflows"), "{e}");
}

/// Heights of very different magnitudes in one grid (1e-288 to 1e195, from the args fuzz target):
/// every version's RMSE is its samples' (the running sum, which keeps about 2^-100 of the largest
/// value it held, is summed again from its terms when it falls that far), every version checked.
#[test]
fn heights_of_every_magnitude_at_once_keep_exact_figures() {
    let heights = vec![
        1.1064099575180725e74,
        1.1063925361062641e74,
        1.1063927031522055e74,
        1.1063927031522055e74,
        156843810392.6196,
        -8.498464877048604e-45,
        32700761226715.74,
        6.425612121875732e-288,
        1.5291888123711106e73,
        1.1050123538843579e74,
        8.908746793428645e194,
        8.908746792757176e194,
        8.908741224051513e194,
        8.908747819951226e194,
        8.908746793437033e194,
    ];
    let g = Arc::new(Grid::new(5, 3, heights).unwrap());
    let t = Terrain::build(g, Limits { max_error: 1.1e74, max_points: 60, ..Limits::default() });
    for k in 0..t.len() {
        check_version(&t, k).unwrap_or_else(|e| panic!("version {k}: {e}"));
    }
    // one height 2^64 above the rest: interpolations on its triangles round by more than the
    // others' errors, and the verifier's independent interpolation allows for exactly that
    let heights = vec![
        8.908746793437033e194,
        8.908746793437033e194,
        8.908746793437033e194,
        8.908746793437033e194,
        8.654414204e-315,
        0.0,
        9.12488123524439e192,
        8.908746793437033e194,
        1.6433737211601355e214,
        8.911598318823046e194,
        -5.042913855846726e-195,
        8.909009581070645e194,
        -5.057127605304387e-195,
        1.0861850746338967e-306,
        9.12488123524439e192,
    ];
    let g = Arc::new(Grid::new(5, 3, heights).unwrap());
    let t = Terrain::build(g, Limits { max_error: 9.12488123524439e192, max_points: 60, ..Limits::default() });
    for k in 0..t.len() {
        check_version(&t, k).unwrap_or_else(|e| panic!("version {k}: {e}"));
    }
}

#[test]
fn the_papers_method_lifted_hull_steps_gives_delaunay_versions_with_true_errors_on_every_dem() {
    for (name, g) in dems() {
        let limits = Limits { max_points: 3000, ..Limits::default() };
        let lift =
            reference::Terrain::<Trie>::build_on(Arc::clone(&g), limits, Some(Method::Lift), Insert::Sample).unwrap();
        let flip =
            reference::Terrain::<Trie>::build_on(Arc::clone(&g), limits, Some(Method::Flip), Insert::Sample).unwrap();
        for k in (0..lift.len()).step_by(211).chain([lift.len() - 1]) {
            check_version(&lift, k).unwrap_or_else(|e| panic!("{name}, lift, version {k}: {e}"));
        }
        assert_eq!(lift.len(), flip.len(), "{name}");
        // the same meshes up to cocircular ties (a grid has many): the same errors where no tie
        // changed a choice, and close everywhere
        let (a, b) = (lift.level(lift.len() - 1), flip.level(flip.len() - 1));
        assert_eq!(a.points, b.points, "{name}");
        assert!(
            (a.max_error - b.max_error).abs() <= 0.25 * b.max_error,
            "{name}: {} against {}",
            a.max_error,
            b.max_error
        );
        assert!((a.rmse - b.rmse).abs() <= 0.05 * b.rmse, "{name}: rmse {} against {}", a.rmse, b.rmse);
        // one change per insertion, no flips
        assert_eq!(lift.stats().flips, 0);
        assert!(flip.stats().flips > 0);
    }
}

#[test]
fn footnote_6_circumcenter_insertion_gives_delaunay_versions_with_true_errors_on_every_dem() {
    for (name, g) in dems() {
        let limits = Limits { max_points: 3000, ..Limits::default() };
        let t = reference::Terrain::<Trie>::build_on(Arc::clone(&g), limits, Some(Method::Lift), Insert::Circumcenter)
            .unwrap();
        for k in (0..t.len()).step_by(307).chain([t.len() - 1]) {
            check_version(&t, k).unwrap_or_else(|e| panic!("{name}, circumcenter, version {k}: {e}"));
        }
        assert_eq!(t.level(t.len() - 1).points, 3000, "{name}");
        // most steps insert a circumcenter (the others, off the grid or by NODATA, the worst sample)
        assert!(t.stats().circumcenters > 2000, "{name}: {}", t.stats().circumcenters);
        // off-grid vertices, at positions no sample has, with heights within the samples' range
        let m = t.mesh(t.len() - 1);
        let cell = g.cell_size;
        let off: Vec<usize> = (0..m.samples.len()).filter(|&i| m.samples[i] as usize >= g.heights.len()).collect();
        assert!(off.len() > 1000, "{name}: {} off-grid vertices", off.len());
        let (lo, hi) = g.range();
        for &i in &off {
            let (x, y, z) = (m.positions[3 * i] / cell, m.positions[3 * i + 1] / cell, m.positions[3 * i + 2]);
            assert!(x.fract() != 0.0 || y.fract() != 0.0, "{name}: vertex {i} at a sample");
            assert!(z >= lo && z <= hi, "{name}: height {z} outside [{lo}, {hi}]");
        }
        let s =
            reference::Terrain::<Trie>::build_on(Arc::clone(&g), limits, Some(Method::Lift), Insert::Sample).unwrap();
        // a different mesh: the steps insert other samples
        assert_ne!(t.mesh(t.len() - 1).samples, s.mesh(s.len() - 1).samples, "{name}");
    }
}

/// The default build does the paper's method and footnote 6: with `--method lift` and with
/// `--insert circumcenter` it makes the reference build's meshes (vertices off the grid
/// included), figures and counted tests at every version, each checked version exactly Delaunay
/// with true errors; a build resumed at a version goes on as the fresh one.
#[test]
fn the_default_build_lifts_and_inserts_circumcenters_as_the_reference_does() {
    use ptri_terrain::{Insert, Method};
    let jacksboro = Arc::new(read_asc(&String::from_utf8(data("jacksboro.asc")).unwrap()).unwrap());
    let bay = Arc::new(read_png(&data("bay.png"), PngEncoding::TerrainRgb).unwrap());
    let holes = synthetic(50, 40, |x, y| {
        if (10..20).contains(&x) && (5..30).contains(&y) { f64::NAN } else { ((x * y) as f64).sqrt() }
    });
    let steps = synthetic(33, 33, |x, y| ((x / 4 + y / 4) % 3) as f64); // cocircular ties everywhere
    for (name, g, points) in
        [("jacksboro", jacksboro, 2500), ("bay", bay, 2500), ("holes", holes, 900), ("steps", steps, 700)]
    {
        let limits = Limits { max_points: points, ..Limits::default() };
        for insert in [Insert::Sample, Insert::Circumcenter] {
            let f = Terrain::build_rules(Arc::clone(&g), limits, Some(Method::Lift), insert).unwrap();
            let r = reference::Terrain::<Trie>::build_on(Arc::clone(&g), limits, Some(Method::Lift), insert).unwrap();
            assert_eq!((f.method(), f.insert()), (Method::Lift, insert));
            assert_eq!(f.len(), r.len(), "{name} {insert:?}: versions");
            for k in 0..f.len() {
                let (a, b) = (f.mesh(k), r.mesh(k));
                assert_eq!(a.samples, b.samples, "{name} {insert:?} version {k}: vertices");
                assert_eq!(a.indices, b.indices, "{name} {insert:?} version {k}: triangles");
                assert_eq!(a.positions, b.positions, "{name} {insert:?} version {k}: positions");
                assert_eq!(a.level.max_error, b.level.max_error, "{name} {insert:?} version {k}");
            }
            let (a, b) = (f.stats(), r.stats());
            assert_eq!(
                (a.orient_tests, a.incircle_tests, a.flips, a.circumcenters),
                (b.orient_tests, b.incircle_tests, b.flips, b.circumcenters),
                "{name} {insert:?}: counted tests"
            );
            assert_eq!(a.flips, 0);
            if insert == Insert::Circumcenter {
                assert!(a.circumcenters * 2 > f.len() as u64, "{name}: {} circumcenters", a.circumcenters);
            }
            check_many(&f, f.len() / 7);
            // resumed at a third: the same versions as the fresh build
            let k = f.len() / 3;
            let mut b = f.resume(k, Limits { max_points: points + 300, ..Limits::default() });
            while b.advance(100).unwrap() {}
            let resumed = b.finish();
            let longer = Terrain::build_rules(
                Arc::clone(&g),
                Limits { max_points: points + 300, ..Limits::default() },
                Some(Method::Lift),
                insert,
            )
            .unwrap();
            assert_eq!(resumed.len(), longer.len(), "{name} {insert:?}: resumed");
            for j in (0..longer.len()).step_by(37).chain([k, k + 1, longer.len() - 1]) {
                let (a, b) = (resumed.mesh(j), longer.mesh(j));
                let same = a.samples == b.samples && a.indices == b.indices && a.positions == b.positions;
                assert!(same && a.level.max_error == b.level.max_error, "{name} {insert:?}: resumed version {j}");
            }
            check_version(&resumed, resumed.len() - 1).unwrap();
            // the original is untouched by the resumed build's vertices
            check_version(&f, f.len() - 1).unwrap();
            assert!(f.mesh(f.len() - 1).positions == r.mesh(r.len() - 1).positions, "{name} {insert:?}");
        }
    }
    // circumcenters with the flip step are refused, not overridden
    let g = synthetic(9, 9, |x, y| (x * y) as f64);
    assert!(TerrainBuild::with_rules(g, Limits::default(), Some(Method::Flip), Insert::Circumcenter).is_err());
}
