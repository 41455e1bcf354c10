//! Benchmark of the complex's backends (a program, not a test): operations per second of `add`,
//! `rem` and `find` from 10^3 to 10^6 triangles, persistent and `_mut`, and bytes retained per
//! version when every version is kept. Prints a Markdown table.
//!
//! `cargo bench -p ptri-complex --bench complex [-- SIZES...]`, e.g. `-- 1000 100000`.
//! The workload: the triangles of a closed torus grid (each vertex of degree 6, as on a typical
//! triangulated surface), added, found and removed in one random order.

use ptri_complex::backend::{BTree, Backend, Ephemeral, RbTree, Trie};
use ptri_complex::{Complex, Simplex, Vertex, counters};
use stats_alloc::{INSTRUMENTED_SYSTEM, Region, StatsAlloc};
use std::alloc::System;
use std::hint::black_box;
use std::time::Instant;

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

/// A seeded shuffle (ptri's generator).
fn shuffle<T>(seed: u64, v: &mut [T]) {
    let mut rng = ptri_geom::SplitMix64::new(seed);
    for i in (1..v.len()).rev() {
        v.swap(i, rng.below(i + 1));
    }
}

/// The 2·w·h triangles of a w × h torus grid.
fn torus(n_triangles: usize) -> Vec<Simplex> {
    let w = ((n_triangles / 2) as f64).sqrt().ceil() as u32;
    let w = w.max(3);
    let h = ((n_triangles as u32 / 2).div_ceil(w)).max(3);
    let id = |x: u32, y: u32| Vertex::from_id((y % h) * w + (x % w));
    let mut out = Vec::with_capacity((2 * w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let (a, b, c, d) = (id(x, y), id(x + 1, y), id(x + 1, y + 1), id(x, y + 1));
            out.push(Simplex::triangle(a, b, c).unwrap());
            out.push(Simplex::triangle(a, c, d).unwrap());
        }
    }
    out
}

struct Row {
    backend: &'static str,
    n: usize,
    add: Option<f64>,
    add_mut: f64,
    find: f64,
    rem: Option<f64>,
    rem_mut: f64,
    bytes_per_version: Option<f64>,
    cmp_per_find: f64,
}

fn mops(ops: usize, secs: f64) -> f64 {
    ops as f64 / secs / 1e6
}

fn run<B: Backend>(tris: &[Simplex], keep_all_limit: usize) -> Row {
    let n = tris.len();
    // add_mut: in place, nothing shared
    let t0 = Instant::now();
    let mut c: Complex<u32, B> = Complex::empty();
    for (i, t) in tris.iter().enumerate() {
        c.add_mut(t, i as u32).unwrap();
    }
    let add_mut = mops(n, t0.elapsed().as_secs_f64());
    assert_eq!(c.len(), n);

    // add: persistent, each step a new version (the previous one dropped)
    let add = B::PERSISTENT.then(|| {
        let t0 = Instant::now();
        let mut p: Complex<u32, B> = Complex::empty();
        for (i, t) in tris.iter().enumerate() {
            p = p.add(t, i as u32).unwrap();
        }
        black_box(&p);
        mops(n, t0.elapsed().as_secs_f64())
    });

    // find: every oriented edge of every triangle
    let t0 = Instant::now();
    let before = counters::read();
    let mut hits = 0usize;
    for t in tris {
        let v = t.vertices();
        hits += usize::from(c.find_edge(v[0], v[1]).is_some());
    }
    let find = mops(n, t0.elapsed().as_secs_f64());
    let cmp_per_find = (counters::read() - before).key_comparisons as f64 / n as f64;
    assert_eq!(hits, n);

    // rem: persistent, then rem_mut, in reverse of the add order
    let rem = B::PERSISTENT.then(|| {
        let t0 = Instant::now();
        let mut p = c.clone();
        for t in tris.iter().rev() {
            p = p.rem(t).unwrap().0;
        }
        assert!(p.is_empty());
        mops(n, t0.elapsed().as_secs_f64())
    });
    let t0 = Instant::now();
    let mut m = c.clone();
    for t in tris.iter().rev() {
        m.rem_mut(t).unwrap();
    }
    let rem_mut = mops(n, t0.elapsed().as_secs_f64());
    assert!(m.is_empty());
    drop((c, m));

    // bytes retained per version when every version of a build is kept
    let bytes_per_version = (B::PERSISTENT && n <= keep_all_limit).then(|| {
        let region = Region::new(GLOBAL);
        let mut versions: Vec<Complex<u32, B>> = Vec::with_capacity(n + 1);
        versions.push(Complex::empty());
        for (i, t) in tris.iter().enumerate() {
            let next = versions[i].add(t, i as u32).unwrap();
            versions.push(next);
        }
        let s = region.change();
        let retained = s.bytes_allocated as f64
            - s.bytes_deallocated as f64
            - (versions.capacity() * std::mem::size_of::<Complex<u32, B>>()) as f64;
        black_box(&versions);
        retained / n as f64
    });

    Row { backend: B::NAME, n, add, add_mut, find, rem, rem_mut, bytes_per_version, cmp_per_find }
}

fn main() {
    let args: Vec<usize> = std::env::args().skip(1).filter_map(|a| a.parse().ok()).collect();
    let sizes = if args.is_empty() { vec![1_000, 10_000, 100_000, 1_000_000] } else { args };
    let keep_all_limit: usize =
        std::env::var("PTRI_BENCH_KEEP_ALL_MAX").ok().and_then(|s| s.parse().ok()).unwrap_or(1_000_000);
    println!(
        "ptri-complex backends: million operations per second (higher is better); counters {}",
        if counters::ENABLED { "on" } else { "off" }
    );
    println!();
    println!(
        "| backend | triangles | add | add_mut | find | rem | rem_mut | key cmp / find | bytes / version (all kept) |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|");
    for &n in &sizes {
        let mut tris = torus(n);
        shuffle(42, &mut tris);
        let rows = [
            run::<RbTree>(&tris, keep_all_limit),
            run::<BTree>(&tris, keep_all_limit),
            run::<Trie>(&tris, keep_all_limit),
            run::<Ephemeral>(&tris, keep_all_limit),
        ];
        for r in rows {
            let opt = |x: Option<f64>| x.map_or("n/a".to_string(), |v| format!("{v:.2}"));
            println!(
                "| {} | {} | {} | {:.2} | {:.2} | {} | {:.2} | {:.1} | {} |",
                r.backend,
                r.n,
                opt(r.add),
                r.add_mut,
                r.find,
                opt(r.rem),
                r.rem_mut,
                r.cmp_per_find,
                r.bytes_per_version.map_or("n/a".to_string(), |b| format!("{b:.0}")),
            );
        }
    }
    println!();
    println!("n/a: the ephemeral baseline's persistent operations copy the whole table (O(n) each).");
}
