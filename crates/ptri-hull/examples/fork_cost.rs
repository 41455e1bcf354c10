//! Times the parts of a fork that adds points to the last version of a history (profiling aid).
use ptri_hull::{BuildOptions, Distribution, Edit, Hull, Retention, build};
use std::time::Instant;

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(200_000);
    let k: usize = std::env::args().nth(2).and_then(|s| s.parse().ok()).unwrap_or(2_000);
    let scale: f64 = std::env::args().nth(3).and_then(|s| s.parse().ok()).unwrap_or(1.0);
    let pts = Distribution::OnSphere.points(n, 1);
    let opts = BuildOptions { retention: Retention::FULL, ..BuildOptions::default() };
    let t = Instant::now();
    let Ok(Hull::Polytope(h)) = build(pts.clone(), &opts) else { panic!() };
    let build_ms = t.elapsed().as_secs_f64() * 1e3;
    let add = Distribution::OnSphere.points(k, 7).iter().map(|p| [p[0] * scale, p[1] * scale, p[2] * scale]).collect();
    let edit = Edit { add_points: add, ..Edit::default() };
    for _ in 0..3 {
        let t = Instant::now();
        let c = h.fork_start(h.len() - 1, &edit).unwrap();
        let start_ms = t.elapsed().as_secs_f64() * 1e3;
        let t = Instant::now();
        let f = c.finish().unwrap();
        let fin_ms = t.elapsed().as_secs_f64() * 1e3;
        println!(
            "n {n} build {build_ms:.0} ms; fork +{k}: start {start_ms:.1} ms, steps {fin_ms:.1} ms ({} steps)",
            f.len() - h.len()
        );
    }
}
