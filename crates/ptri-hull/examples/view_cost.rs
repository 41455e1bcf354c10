//! Times a viewer's far jumps across a history (profiling aid for `Cursor`).
use ptri_hull::{BuildOptions, Cursor, Distribution, Hull, build};
use std::time::Instant;

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(500_000);
    let Ok(Hull::Polytope(h)) = build(Distribution::OnSphere.points(n, 1), &BuildOptions::default()) else { panic!() };
    let mut c = Cursor::new();
    let max = h.len() - 1;
    let mut s: u64 = 12345;
    for i in 0..10 {
        s = (s * 1103515245 + 12345) % (1 << 32);
        let step = if i % 2 == 1 { max / 2 + (s as usize % (max / 2)) } else { s as usize % (max / 4) };
        let snap = h.snapshot(step).unwrap();
        let t = Instant::now();
        let p = c.show(&snap);
        println!("step {step}: {} faces, full {}, {:.1} ms", p.face_count, p.full, t.elapsed().as_secs_f64() * 1e3);
    }
}
