//! cargo fuzz target: arbitrary bytes -> 2D points (small integers, halves, raw doubles of any
//! magnitude, duplicates), the persistent Delaunay triangulation, a fork of a middle version, and
//! the exact check of both last versions. A typed error is fine; a panic or a wrong triangulation
//! is not.
#![no_main]

use libfuzzer_sys::fuzz_target;
use ptri_delaunay::Retention;
use ptri_delaunay::{Built, Edit, build, verify};

fuzz_target!(|data: &[u8]| {
    let mut pts: Vec<[f64; 2]> = Vec::new();
    let mut it = data.chunks_exact(9);
    for c in it.by_ref() {
        let raw = f64::from_le_bytes(c[1..9].try_into().unwrap());
        let coord = |b: u8| match b % 3 {
            0 => f64::from(b as i8 >> 2),
            1 => f64::from(b as i8 >> 2) * 0.5,
            _ => raw,
        };
        match c[0] % 8 {
            0 if !pts.is_empty() => pts.push(pts[c[1] as usize % pts.len()]),
            k => pts.push([coord(c[0] >> 3), if k % 2 == 0 { coord(c[1]) } else { raw }]),
        }
        if pts.len() >= 48 {
            break;
        }
    }
    let (add, keep) = pts.split_at(pts.len() / 4);
    let keep = keep.to_vec();
    if let Ok(Built::Planar(d)) = build(keep.clone(), Retention::FULL) {
        verify(&keep, &d.last().triangles()).unwrap_or_else(|e| panic!("last version: {e}"));
        let step = d.len() / 2;
        if let Ok(f) = d.fork(step, &Edit { add_points: add.to_vec(), remove_points: Vec::new() }) {
            let mut all = keep.clone();
            all.extend_from_slice(add);
            verify(&all, &f.last().triangles()).unwrap_or_else(|e| panic!("fork of {step}: {e}"));
        }
    }
});
