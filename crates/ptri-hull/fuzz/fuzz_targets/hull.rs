//! cargo fuzz target: arbitrary bytes -> points (small integers, halves, raw floats, duplicates),
//! build, and check every version exactly. A typed error is fine; a panic or a wrong hull is not.
#![no_main]

use libfuzzer_sys::fuzz_target;
use ptri_hull::verify::{check_brute, check_snapshot};
use ptri_hull::{BuildOptions, Hull, Retention, build};

fuzz_target!(|data: &[u8]| {
    let mut pts = Vec::new();
    let mut it = data.chunks_exact(4);
    while let Some(c) = it.next() {
        let coord = |b: u8| match b % 4 {
            0 => f64::from(b as i8 >> 3),
            1 => f64::from(b as i8 >> 3) * 0.5,
            2 => f64::from(b as i8) * 1e-9,
            _ => f64::from(b as i8) * 1e9,
        };
        match c[0] % 8 {
            0 if !pts.is_empty() => pts.push(pts[c[1] as usize % pts.len()]),
            _ => pts.push([coord(c[1]), coord(c[2]), coord(c[3])]),
        }
        if pts.len() >= 64 {
            break;
        }
    }
    if let Ok(Hull::Polytope(h)) = build(pts, &BuildOptions { seed: 1, retention: Retention::every(2).unwrap(), ..BuildOptions::default() }) {
        for k in 0..h.len() {
            let s = h.snapshot(k).expect("every step is reachable");
            check_snapshot(&s).unwrap_or_else(|e| panic!("step {k}: {e}"));
        }
        check_brute(&h.last()).unwrap();
    }
});
