//! The history-file loaders (hull, terrain, Delaunay) on any bytes: a `FileError`, or histories whose
//! kept versions read without a panic. Past the checksum too (`load_all_unchecked`), so the mutations reach the
//! body's own checks. Seeds: saved histories (scripts/fuzz.sh writes them).
#![no_main]
use libfuzzer_sys::fuzz_target;
use ptri_hull::{History, HullError, Retention};

fuzz_target!(|data: &[u8]| {
    let _ = ptri_terrain::Terrain::load(data);
    if let Ok(t) = ptri_terrain::Terrain::load_unchecked(data) {
        for k in [0, t.len() / 2, t.len() - 1] {
            let _ = (t.triangles(k), t.vertices(k), t.level(k), t.inserted(k), t.mesh(k));
        }
    }
    let _ = ptri_delaunay::Delaunay::load_all(data);
    if let Ok(all) = ptri_delaunay::Delaunay::load_all_unchecked(data) {
        for d in all {
            // kept versions only (every version of a full history): a replay runs the geometry
            if d.retention() == Retention::FULL {
                for k in [0, d.len() / 2, d.len() - 1] {
                    if let Ok(s) = d.snapshot(k) {
                        let _ = (s.triangles(), s.hull(), s.vertices());
                    }
                    let _ = d.pending(k);
                }
            }
        }
    }
    match History::load_all(data) {
        Ok(_) | Err(HullError::File(_)) => {}
        Err(e) => panic!("not a file error: {e}"),
    }
    let Ok(all) = History::load_all_unchecked(data) else { return };
    for h in all {
        // the kept versions only: a replay of a deliberately changed file runs the geometry on
        // whatever it says
        let kept = |k: usize| match h.retention() {
            Retention::None => k == 0 || k + 1 == h.len(),
            Retention::Every(e) => k.is_multiple_of(e.get()) || k + 1 == h.len(),
        };
        let mut h = Some(h.clone());
        while let Some(f) = h {
            for k in (0..f.len()).filter(|&k| kept(k)) {
                if let Ok(s) = f.snapshot(k) {
                    let _ = (s.faces(), s.pending(), s.point_states(), s.vertices());
                }
                let _ = f.record(k);
            }
            let _ = (f.stats(), f.step_counters().len(), f.points().len(), f.center());
            h = f.parent().map(|(p, _)| p.clone());
        }
    }
});
