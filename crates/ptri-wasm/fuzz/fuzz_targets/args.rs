//! cargo fuzz target: the arguments the JS API passes to the module (raw doubles: NaN, ±Inf,
//! subnormals, huge; arbitrary strings), through the same checks the bindings make, and what
//! they accept used: a hull built and verified, an edit applied as a fork and verified, a grid and
//! limits built into a terrain and checked. A typed error is fine; a panic is not.
#![no_main]

use libfuzzer_sys::fuzz_target;
use ptri_hull::verify::check_snapshot;
use ptri_hull::{BuildOptions, Hull, build};
use ptri_wasm::args;
use std::sync::Arc;

fn doubles(b: &[u8]) -> Vec<f64> {
    b.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8]))).collect()
}

fuzz_target!(|data: &[u8]| {
    let Some((&which, rest)) = data.split_first() else { return };
    let (head, tail) = rest.split_at(rest.len().min(16));
    let d = doubles(tail);
    let word = |i: usize| head.get(i).copied().unwrap_or(0);
    match which % 4 {
        0 => {
            // points and options of a build
            let history = String::from_utf8_lossy(&head[..head.len().min(8)]).into_owned();
            let light = if word(9) % 2 == 0 { "random" } else { "furthest" };
            let seed = d.first().copied().unwrap_or(1.0);
            if let Ok((pts, opts)) = args::hull_input(&d[1.min(d.len())..], seed, &history, light) {
                if let Ok(Hull::Polytope(h)) = build(pts, &opts) {
                    check_snapshot(&h.last()).unwrap();
                }
            }
        }
        1 => {
            // a fork's edit on a small history
            let pts: Vec<[f64; 3]> = (0..40).map(|i| {
                let t = f64::from(i) * 0.7;
                [t.cos() * (1.0 + f64::from(i % 3)), t.sin(), (t * 0.3).cos()]
            }).collect();
            let Ok(Hull::Polytope(h)) = build(pts, &BuildOptions::default()) else { return };
            let n = d.len();
            let (a, b) = (n / 2, n / 2 + n / 4);
            let remove: Vec<u32> = head.iter().take(usize::from(word(0) % 4)).map(|&x| u32::from(x)).collect();
            let mv: Vec<u32> = head.iter().skip(4).take(usize::from(word(1) % 3)).map(|&x| u32::from(x) % 50).collect();
            let reseed = d.last().copied().unwrap_or(0.0);
            if let Ok(edit) = args::make_edit(&d[..a], &remove, &mv, &d[a..b], reseed, word(2) % 2 == 0) {
                let step = usize::from(word(3)) % h.len();
                if let Ok(f) = h.fork(step, &edit) {
                    check_snapshot(&f.last()).unwrap();
                }
            }
        }
        2 => {
            // a grid and limits: a terrain, checked
            let (w, hh) = (usize::from(word(0) % 12), usize::from(word(1) % 12));
            let limits = args::limits_of(
                d.first().copied().unwrap_or(0.0),
                d.get(1).copied().unwrap_or(f64::INFINITY),
                d.get(2).copied().unwrap_or(f64::INFINITY),
            );
            let heights: Vec<f64> = d.iter().skip(3).copied().collect();
            if let (Ok(limits), Ok(grid)) = (limits, ptri_terrain::Grid::new(w, hh, heights)) {
                let limits = ptri_terrain::Limits { max_points: limits.max_points.min(60), ..limits };
                let t = ptri_terrain::Terrain::build(Arc::new(grid), limits);
                ptri_terrain::verify::check_version(&t, t.len() - 1).unwrap();
            }
        }
        _ => {
            for &x in &d {
                let _ = args::max_bytes(x).map(|b| assert!(b.is_none_or(|b| b > 0 || x < 1.0)));
                let _ = args::seed_of(x).map(|s| assert!(s as f64 == x));
                let _ = args::count(x, "n").map(|c| assert!(c == usize::MAX || c as f64 == x));
            }
        }
    }
});
